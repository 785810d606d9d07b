//! The skeleton drawn with the posed character: its points get the same coordinates (MVC or Green,
//! w.r.t. the same rest cage) as the character's vertices, so they follow the cage exactly as the
//! skin does instead of staying in the rest pose.

use std::collections::HashMap;

use cagelab_coords::{deform, Cage, CoordsError, CoordsKind};
use glam::DVec3;

/// Coordinate rows of drawn points, computed once per point and kept until the rest cage or the
/// coordinates change (a skeleton has a few hundred points; a drag re-poses them every frame).
#[derive(Default)]
pub struct PointBinding {
    key: Option<(CoordsKind, Vec<DVec3>)>,
    rows: HashMap<[u64; 3], Vec<f64>>,
}

fn bits(p: DVec3) -> [u64; 3] {
    [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()]
}

impl PointBinding {
    /// Posed positions of `points` (#P×3, rest pose) for the cage `rest` posed to `posed` (#C×3)
    /// under `kind`. Returns #P×3. Errors: open cage, `posed` of another vertex count.
    pub fn pose(&mut self, kind: CoordsKind, rest: &Cage, posed: &[DVec3], points: &[DVec3]) -> Result<Vec<DVec3>, CoordsError> {
        if self.key.as_ref().is_none_or(|(k, r)| *k != kind || r != &rest.positions) {
            self.key = Some((kind, rest.positions.clone()));
            self.rows.clear();
        }
        let mut missing: Vec<DVec3> = points.iter().copied().filter(|p| !self.rows.contains_key(&bits(*p))).collect();
        missing.sort_by_key(|p| bits(*p));
        missing.dedup();
        if !missing.is_empty() {
            let w = cagelab_coords::bind(kind, rest, &missing, &mut |_| {})?;
            let cols = w.len() / missing.len();
            for (p, row) in missing.iter().zip(w.chunks_exact(cols)) {
                self.rows.insert(bits(*p), row.to_vec());
            }
        }
        let k = deform::controls(kind, rest, posed)?;
        Ok(points
            .iter()
            .map(|p| self.rows[&bits(*p)].iter().zip(&k).fold(DVec3::ZERO, |acc, (w, c)| acc + *c * *w))
            .collect())
    }

    /// Pose the positions held in interleaved f32 `buffers` (each a list of records of `stride`
    /// floats with x y z first), in place. Same inputs and errors as [`PointBinding::pose`].
    pub fn pose_buffers(&mut self, kind: CoordsKind, rest: &Cage, posed: &[DVec3], buffers: &mut [(&mut Vec<f32>, usize)]) -> Result<(), CoordsError> {
        let pts: Vec<DVec3> = buffers
            .iter()
            .flat_map(|(b, s)| b.chunks_exact(*s).map(|r| DVec3::new(r[0] as f64, r[1] as f64, r[2] as f64)).collect::<Vec<_>>())
            .collect();
        let out = self.pose(kind, rest, posed, &pts)?;
        let mut it = out.into_iter();
        for (b, s) in buffers.iter_mut() {
            for r in b.chunks_exact_mut(*s) {
                let p = it.next().expect("one posed point per record");
                r[0] = p.x as f32;
                r[1] = p.y as f32;
                r[2] = p.z as f32;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cagelab_coords::{green::green, mvc::mvc};
    use glam::DQuat;

    /// An octahedron around the origin, scaled by `s`.
    fn octa(s: f64) -> Cage {
        let p = [[1., 0., 0.], [-1., 0., 0.], [0., 1., 0.], [0., -1., 0.], [0., 0., 1.], [0., 0., -1.]];
        let f = [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
        Cage::new(p.iter().map(|q| DVec3::from_array(*q) * s).collect(), f.iter().map(|t| t.to_vec()).collect()).unwrap()
    }

    fn pts() -> Vec<DVec3> {
        vec![DVec3::new(0.1, 0.2, -0.1), DVec3::new(-0.3, 0.05, 0.2), DVec3::ZERO, DVec3::new(0.1, 0.2, -0.1)]
    }

    fn close(a: &[DVec3], b: &[DVec3], tol: f64) {
        assert_eq!(a.len(), b.len());
        for (p, q) in a.iter().zip(b) {
            assert!((*p - *q).length() < tol, "{p} vs {q}");
        }
    }

    #[test]
    fn both_coordinates_carry_points_with_a_rigid_motion_of_the_cage() {
        // MVC reproduce affine maps and Green coordinates rotations + translations (with the
        // stretch factors, also uniform scales): a rigidly moved cage moves the points rigidly.
        let cage = octa(2.0);
        let q = DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 0.5).normalize(), 0.7);
        let t = DVec3::new(0.3, -1.0, 2.0);
        let posed: Vec<DVec3> = cage.positions.iter().map(|p| q * *p * 1.5 + t).collect();
        for kind in [CoordsKind::Mvc, CoordsKind::Green] {
            let mut b = PointBinding::default();
            let got = b.pose(kind, &cage, &posed, &pts()).unwrap();
            let want: Vec<DVec3> = pts().iter().map(|p| q * *p * 1.5 + t).collect();
            close(&got, &want, 1e-9);
            // The rest pose gives the points back.
            close(&b.pose(kind, &cage, &cage.positions, &pts()).unwrap(), &pts(), 1e-9);
        }
    }

    #[test]
    fn the_same_rows_as_the_character_bound_in_one_go() {
        // A non-rigid pose: one corner pulled. Rows computed point by point (cached) give what the
        // whole-set binding gives.
        let cage = octa(2.0);
        let mut posed = cage.positions.clone();
        posed[0] += DVec3::new(1.0, 0.5, 0.0);
        for kind in [CoordsKind::Mvc, CoordsKind::Green] {
            let w = match kind {
                CoordsKind::Mvc => mvc(&cage, &pts(), &mut |_| {}).unwrap(),
                CoordsKind::Green => green(&cage, &pts(), &mut |_| {}).unwrap(),
                _ => unreachable!("the loop takes MVC and Green"),
            };
            let want = deform::deform_cage(kind, &w, &cage, &posed).unwrap();
            let mut b = PointBinding::default();
            b.pose(kind, &cage, &cage.positions, &pts()[..2]).unwrap();
            close(&b.pose(kind, &cage, &posed, &pts()).unwrap(), &want, 1e-12);
        }
    }

    #[test]
    fn a_new_rest_cage_or_coordinates_recompute_the_rows() {
        let mut b = PointBinding::default();
        let small = octa(1.0);
        let big = octa(3.0);
        let p = vec![DVec3::new(0.2, 0.1, 0.0)];
        b.pose(CoordsKind::Mvc, &small, &small.positions, &p).unwrap();
        // Posing the big cage by doubling it doubles the point: rows of the big cage, not stale ones.
        let doubled: Vec<DVec3> = big.positions.iter().map(|q| *q * 2.0).collect();
        close(&b.pose(CoordsKind::Mvc, &big, &doubled, &p).unwrap(), &[p[0] * 2.0], 1e-9);
        close(&b.pose(CoordsKind::Green, &big, &doubled, &p).unwrap(), &[p[0] * 2.0], 1e-9);
    }

    #[test]
    fn buffers_are_posed_in_place_keeping_the_other_fields() {
        let cage = octa(2.0);
        let t = DVec3::new(1.0, 2.0, 3.0);
        let posed: Vec<DVec3> = cage.positions.iter().map(|p| *p + t).collect();
        let mut lines = vec![0.1f32, 0.2, 0.3, 9.0, 8.0, 7.0, -0.1, 0.0, 0.1, 6.0, 5.0, 4.0];
        let mut spheres = vec![0.0f32, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0, 0.0];
        let mut b = PointBinding::default();
        b.pose_buffers(CoordsKind::Mvc, &cage, &posed, &mut [(&mut lines, 6), (&mut spheres, 8)]).unwrap();
        let want = [1.1f32, 2.2, 3.3, 9.0, 8.0, 7.0, 0.9, 2.0, 3.1, 6.0, 5.0, 4.0];
        for (a, b) in lines.iter().zip(want) {
            assert!((a - b).abs() < 1e-5, "{lines:?}");
        }
        assert!((spheres[0] - 1.0).abs() < 1e-5 && (spheres[2] - 3.0).abs() < 1e-5);
        assert_eq!(&spheres[3..], &[0.5, 1.0, 1.0, 1.0, 0.0]);
    }

    #[test]
    fn an_open_cage_is_an_error_not_a_panic() {
        let c = octa(1.0);
        let open = Cage::new(c.positions.clone(), c.polygons[..7].to_vec()).unwrap();
        let mut b = PointBinding::default();
        assert!(b.pose(CoordsKind::Mvc, &open, &open.positions, &pts()).is_err());
    }
}
