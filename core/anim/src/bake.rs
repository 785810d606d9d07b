//! The deformed character at every keyframe: P'_k = W · K(pose_k), with the app's f32 deformer so the
//! exported frames are the ones on screen.

use crate::AnimError;
use cagelab_coords::deform::{controls, DeformerF32};
use cagelab_coords::{Cage, CoordsKind};
use glam::DVec3;

/// `mvc` | `green` → bound coordinates; `none` → the character does not follow the cage (CageLab's
/// "No Coords"). Errors on anything else.
pub fn parse_coords(s: &str) -> Result<Option<CoordsKind>, AnimError> {
    if s.eq_ignore_ascii_case("none") {
        return Ok(None);
    }
    CoordsKind::parse(s)
        .map(Some)
        .ok_or_else(|| AnimError::invalid(format!("unknown coordinates `{s}` (use mvc, green, qmvc, harmonic or none)")))
}

/// Weights for [`bake`]: the app's matrix, or compute them here.
pub enum Weights {
    /// Column-major f32, cols × rows (one contiguous column per control), as the app holds them.
    Columns(Vec<f32>),
    /// Bind the character to the rest cage now (MVC or Green; the cage must be closed).
    Compute,
}

/// Deformed character positions per keyframe.
/// * `positions`: #V rest character positions; `cage`: the rest cage (#C vertices, #F triangles);
/// * `kind`: None → every frame is the rest character;
/// * `poses`: K × #C posed cage vertices.
///
/// Returns K × #V. Progress: binding (when computed) then one step per key.
pub fn bake(
    positions: &[DVec3],
    cage: &Cage,
    kind: Option<CoordsKind>,
    weights: Weights,
    poses: &[Vec<DVec3>],
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<Vec<DVec3>>, AnimError> {
    let c = cage.num_vertices();
    if let Some(k) = poses.iter().position(|p| p.len() != c) {
        return Err(AnimError::invalid(format!(
            "keyframe {k} has {} cage vertices but the cage has {c}",
            poses[k].len()
        )));
    }
    let Some(kind) = kind else {
        progress(1.0);
        return Ok(vec![positions.to_vec(); poses.len()]);
    };
    let rows = positions.len();
    let cols = kind.columns(c, cage.num_triangles());
    let (deformer, bind_share) = match weights {
        Weights::Columns(wt) => {
            if wt.len() != rows * cols {
                return Err(AnimError::invalid(format!(
                    "the weights hold {} numbers but {rows} character vertices × {cols} {} columns = {} are needed \
                     (bind the character to this cage again)",
                    wt.len(),
                    kind.name(),
                    rows * cols
                )));
            }
            (DeformerF32::from_columns(rows, cols, wt)?, 0.0)
        }
        Weights::Compute => {
            cage.check_closed()?;
            let mut bind_progress = |x: f64| progress(0.9 * x);
            let w = cagelab_coords::bind(kind, cage, positions, &mut bind_progress)?;
            (DeformerF32::new(&w, rows, cols)?, 0.9)
        }
    };
    let mut out = Vec::with_capacity(poses.len());
    let mut buf = vec![0f32; 3 * rows];
    for (k, pose) in poses.iter().enumerate() {
        let ctl: Vec<f32> = controls(kind, cage, pose)?.iter().flat_map(|p| p.as_vec3().to_array()).collect();
        deformer.apply(&ctl, &mut buf)?;
        out.push(buf.chunks_exact(3).map(|v| DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64)).collect());
        progress(bind_share + (1.0 - bind_share) * (k + 1) as f64 / poses.len() as f64);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Unit cube cage (quads) around the origin and a few points inside.
    pub(crate) fn cube() -> Cage {
        let p: Vec<DVec3> = (0..8)
            .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64) * 2.0 - 1.0)
            .collect();
        let f = vec![
            vec![0, 2, 3, 1],
            vec![4, 5, 7, 6],
            vec![0, 1, 5, 4],
            vec![2, 6, 7, 3],
            vec![0, 4, 6, 2],
            vec![1, 3, 7, 5],
        ];
        Cage::new(p, f).unwrap()
    }

    #[test]
    fn affine_pose_moves_points_affinely() {
        // MVC and Green both reproduce affine maps: a translated + scaled cage moves every point the same way.
        let cage = cube();
        let pts = vec![DVec3::new(0.1, -0.2, 0.3), DVec3::ZERO, DVec3::new(-0.5, 0.5, 0.5)];
        let map = |p: DVec3| p * 1.5 + DVec3::new(0.3, -1.0, 2.0);
        let poses = vec![cage.positions.clone(), cage.positions.iter().map(|&p| map(p)).collect()];
        for kind in [CoordsKind::Mvc, CoordsKind::Green] {
            let out = bake(&pts, &cage, Some(kind), Weights::Compute, &poses, &mut |_| {}).unwrap();
            assert_eq!(out.len(), 2);
            for (a, b) in out[0].iter().zip(&pts) {
                assert!((*a - *b).length() < 1e-5, "{kind:?} rest");
            }
            for (a, b) in out[1].iter().zip(&pts) {
                assert!((*a - map(*b)).length() < 1e-5, "{kind:?} posed");
            }
        }
    }

    #[test]
    fn given_columns_equal_computed_weights() {
        let cage = cube();
        let pts = vec![DVec3::new(0.1, -0.2, 0.3), DVec3::new(0.7, 0.1, -0.6)];
        let w = cagelab_coords::mvc::mvc(&cage, &pts, &mut |_| {}).unwrap();
        let (rows, cols) = (2, 8);
        let mut wt = vec![0f32; rows * cols];
        for r in 0..rows {
            for c in 0..cols {
                wt[c * rows + r] = w[r * cols + c] as f32;
            }
        }
        let mut pose = cage.positions.clone();
        pose[7] += DVec3::new(0.5, 0.2, -0.1);
        let a = bake(&pts, &cage, Some(CoordsKind::Mvc), Weights::Columns(wt), &[pose.clone()], &mut |_| {}).unwrap();
        let b = bake(&pts, &cage, Some(CoordsKind::Mvc), Weights::Compute, &[pose.clone()], &mut |_| {}).unwrap();
        assert_eq!(a, b);
        // Independent: P' = Σ_j w_j C'_j in f64.
        for (r, p) in a[0].iter().enumerate() {
            let e = (0..cols).fold(DVec3::ZERO, |s, c| s + pose[c] * w[r * cols + c]);
            assert!((*p - e).length() < 1e-5);
        }
        let bad = bake(&pts, &cage, Some(CoordsKind::Green), Weights::Columns(vec![0.0; 16]), &[pose.clone()], &mut |_| {});
        assert!(bad.unwrap_err().to_string().contains("bind the character"));
        let none = bake(&pts, &cage, None, Weights::Compute, &[pose.clone()], &mut |_| {}).unwrap();
        assert_eq!(none[0], pts);
        assert!(bake(&pts, &cage, None, Weights::Compute, &[pose[..3].to_vec()], &mut |_| {}).is_err());
        assert!(parse_coords("bogus").unwrap_err().to_string().contains("harmonic"));
        assert_eq!(parse_coords("QMVC").unwrap(), Some(CoordsKind::Qmvc));
        assert_eq!(parse_coords("harmonic").unwrap(), Some(CoordsKind::Harmonic));
    }
}
