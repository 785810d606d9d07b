//! The cage as the viewer shows and poses it: rest cage, pose + selection, the bound weights,
//! and the character it deforms. Pure Rust (no GPU), so the deformation path is tested natively.

use cagelab_coords::{deform, deform::DeformerF32, Cage, CoordsKind};
use glam::DVec3;

use crate::posing::Pose;

/// Handle colours (linear RGB): blue, red when selected.
pub const HANDLE_COLOR: [f32; 3] = [0.05, 0.25, 0.95];
pub const SELECTED_COLOR: [f32; 3] = [0.95, 0.08, 0.05];
pub const CAGE_LINE_COLOR: [f32; 3] = [0.10, 0.45, 1.0];

pub struct CageView {
    /// The rest cage (what the weights were bound to).
    pub cage: Cage,
    pub pose: Pose,
    /// Unique polygon edges (#E×2), for the wireframe.
    pub edges: Vec<u32>,
    /// Bound coordinates, if any.
    pub bound: Option<(CoordsKind, DeformerF32)>,
    /// Last controls and output, for delta updates while dragging (and how many deltas since
    /// the last full product, to bound f32 drift).
    last: Option<(Vec<DVec3>, Vec<f32>, u32)>,
    /// The GPU path's last controls and deltas since its last full product.
    gpu_last: Option<(Vec<DVec3>, u32)>,
}

/// A pose for the GPU path: all controls (#K×4 f32, x y z 0) or the few that changed.
pub enum GpuPose {
    Full(Vec<f32>),
    Delta(Vec<(u32, [f32; 3])>),
}

/// Full product after this many delta updates, so f32 round-off cannot accumulate.
const MAX_DELTAS: u32 = 64;

impl CageView {
    pub fn new(cage: Cage) -> CageView {
        let mut e: Vec<[u32; 2]> = Vec::new();
        for poly in &cage.polygons {
            for k in 0..poly.len() {
                let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
                e.push([a.min(b), a.max(b)]);
            }
        }
        e.sort_unstable();
        e.dedup();
        let pose = Pose::new(cage.positions.clone());
        CageView { cage, pose, edges: e.into_iter().flatten().collect(), bound: None, last: None, gpu_last: None }
    }

    /// Bind weights: `wt` column-major f32 (cols × rows). Checks the counts against the
    /// character (`rows`) and the cage for the given coordinates.
    pub fn bind(&mut self, kind: CoordsKind, rows: usize, cols: usize, wt: Vec<f32>, char_vertices: usize) -> Result<(), String> {
        let want = kind.columns(self.cage.num_vertices(), self.cage.num_triangles());
        if rows != char_vertices {
            return Err(format!("the weights have {rows} rows but the character has {char_vertices} vertices"));
        }
        if cols != want {
            return Err(format!("the {} weights have {cols} columns but this cage needs {want}", kind.name()));
        }
        let d = DeformerF32::from_columns(rows, cols, wt).map_err(|e| e.to_string())?;
        self.bound = Some((kind, d));
        self.last = None;
        self.gpu_last = None;
        Ok(())
    }

    /// Deformed character positions (#V×3 f32) for the current pose, or None when unbound.
    /// Full product W·K.
    pub fn deformed(&self) -> Option<Result<Vec<f32>, String>> {
        let (kind, d) = self.bound.as_ref()?;
        Some((|| {
            let k = deform::controls(*kind, &self.cage, &self.pose.current).map_err(|e| e.to_string())?;
            let kf: Vec<f32> = k.iter().flat_map(|p| [p.x as f32, p.y as f32, p.z as f32]).collect();
            let mut out = vec![0f32; d.rows() * 3];
            d.apply(&kf, &mut out).map_err(|e| e.to_string())?;
            Ok(out)
        })())
    }

    /// Forget the previous result so the next update is a full product (after undo / redo /
    /// reset, which must reproduce earlier poses bit for bit).
    pub fn invalidate(&mut self) {
        self.last = None;
        self.gpu_last = None;
    }

    /// The GPU path's next pose, chosen like [`CageView::deformed_incremental`]: a delta when
    /// few controls changed since the last call (a full product every `MAX_DELTAS` deltas).
    /// None when unbound.
    pub fn gpu_pose(&mut self) -> Option<Result<GpuPose, String>> {
        let (kind, _) = self.bound.as_ref()?;
        let k = match deform::controls(*kind, &self.cage, &self.pose.current) {
            Ok(k) => k,
            Err(e) => return Some(Err(e.to_string())),
        };
        let (pose, n) = match &self.gpu_last {
            Some((old, n)) if old.len() == k.len() && *n < MAX_DELTAS => {
                let ch = deform::changed_controls(old, &k);
                if ch.len() * 4 <= k.len() {
                    (GpuPose::Delta(ch), n + 1)
                } else {
                    (GpuPose::Full(vec4(&k)), 0)
                }
            }
            _ => (GpuPose::Full(vec4(&k)), 0),
        };
        self.gpu_last = Some((k, n));
        Some(Ok(pose))
    }

    /// Like [`CageView::deformed`], but when only a few controls changed since the last call it
    /// updates the previous result with those columns only (a drag of a few handles costs
    /// O(#V × changed) instead of O(#V × #controls)).
    pub fn deformed_incremental(&mut self) -> Option<Result<&[f32], String>> {
        let (kind, d) = self.bound.as_ref()?;
        let k = match deform::controls(*kind, &self.cage, &self.pose.current) {
            Ok(k) => k,
            Err(e) => return Some(Err(e.to_string())),
        };
        let delta = match &self.last {
            Some((old, _, n)) if old.len() == k.len() && *n < MAX_DELTAS => {
                let ch = deform::changed_controls(old, &k);
                (ch.len() * 4 <= k.len()).then_some(ch)
            }
            _ => None,
        };
        let result = match (delta, self.last.take()) {
            (Some(ch), Some((_, mut out, n))) => d.apply_delta(&ch, &mut out).map(|_| (out, n + 1)),
            _ => {
                let kf: Vec<f32> = k.iter().flat_map(|p| [p.x as f32, p.y as f32, p.z as f32]).collect();
                let mut out = vec![0f32; d.rows() * 3];
                d.apply(&kf, &mut out).map(|_| (out, 0))
            }
        };
        match result {
            Ok((out, n)) => {
                self.last = Some((k, out, n));
                Some(Ok(&self.last.as_ref().unwrap().1))
            }
            Err(e) => Some(Err(e.to_string())),
        }
    }

    /// Make the current pose the rest cage (after editing with no coordinates); drops the binding.
    pub fn rebase(&mut self) -> Result<(), String> {
        self.cage = self.cage.with_positions(self.pose.current.clone()).map_err(|e| e.to_string())?;
        self.pose.rebase();
        self.bound = None;
        self.last = None;
        self.gpu_last = None;
        Ok(())
    }

    /// Line overlay vertices (#C×6: position + colour).
    pub fn line_vertices(&self) -> Vec<f32> {
        let c = CAGE_LINE_COLOR;
        self.pose.current.iter().flat_map(|p| [p.x as f32, p.y as f32, p.z as f32, c[0], c[1], c[2]]).collect()
    }

    /// Sphere instances (#C×8: centre, radius, colour, pad).
    pub fn sphere_instances(&self, radius: f32) -> Vec<f32> {
        self.pose
            .current
            .iter()
            .zip(&self.pose.selected)
            .flat_map(|(p, s)| {
                let c = if *s { SELECTED_COLOR } else { HANDLE_COLOR };
                [p.x as f32, p.y as f32, p.z as f32, radius, c[0], c[1], c[2], 0.0]
            })
            .collect()
    }

    pub fn bbox_diagonal(&self) -> f64 {
        let (lo, hi) = self
            .pose
            .current
            .iter()
            .fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(l, h), p| (l.min(*p), h.max(*p)));
        (hi - lo).length()
    }
}

fn vec4(k: &[DVec3]) -> Vec<f32> {
    k.iter().flat_map(|p| [p.x as f32, p.y as f32, p.z as f32, 0.0]).collect()
}

/// Recompute #V×6 interleaved position+normal from #V×3 positions and #F×3 triangles.
pub fn interleave_with_normals(pos: &[f32], triangles: &[u32]) -> Vec<f32> {
    let nv = pos.len() / 3;
    let mut n = vec![[0f32; 3]; nv];
    for t in triangles.chunks_exact(3) {
        let p = |i: u32| glam::Vec3::from_slice(&pos[i as usize * 3..i as usize * 3 + 3]);
        let (a, b, c) = (p(t[0]), p(t[1]), p(t[2]));
        let f = (b - a).cross(c - a);
        for &i in t {
            let m = &mut n[i as usize];
            m[0] += f.x;
            m[1] += f.y;
            m[2] += f.z;
        }
    }
    let mut out = Vec::with_capacity(nv * 6);
    for i in 0..nv {
        let v = glam::Vec3::from_array(n[i]).normalize_or_zero();
        out.extend_from_slice(&[pos[i * 3], pos[i * 3 + 1], pos[i * 3 + 2], v.x, v.y, v.z]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::posing::PoseEdit;
    use cagelab_coords::mvc;

    /// Row-major f64 (rows × cols) to column-major f32, as the worker sends weights.
    fn columns(w: &[f64], rows: usize, cols: usize) -> Vec<f32> {
        let mut wt = vec![0f32; cols * rows];
        for r in 0..rows {
            for c in 0..cols {
                wt[c * rows + r] = w[r * cols + c] as f32;
            }
        }
        wt
    }

    fn cube_cage() -> Cage {
        let p: Vec<DVec3> = (0..8)
            .map(|i| DVec3::new((i & 1) as f64 * 2.0 - 1.0, ((i >> 1) & 1) as f64 * 2.0 - 1.0, ((i >> 2) & 1) as f64 * 2.0 - 1.0))
            .collect();
        let quads = vec![
            vec![0, 2, 3, 1],
            vec![4, 5, 7, 6],
            vec![0, 1, 5, 4],
            vec![2, 6, 7, 3],
            vec![0, 4, 6, 2],
            vec![1, 3, 7, 5],
        ];
        Cage::new(p, quads).unwrap()
    }

    #[test]
    fn translating_the_whole_cage_translates_the_character() {
        let mut v = CageView::new(cube_cage());
        assert_eq!(v.edges.len() / 2, 12, "quad edges only, no diagonals");
        let pts = vec![DVec3::new(0.1, -0.2, 0.3), DVec3::new(-0.5, 0.4, 0.0)];
        let w = mvc::mvc(&v.cage, &pts, &mut |_| {}).unwrap();
        let cols = v.cage.num_vertices();
        let wt = columns(&w, pts.len(), cols);
        assert!(v.bind(CoordsKind::Mvc, pts.len(), cols + 1, wt.clone(), pts.len()).is_err());
        assert!(v.bind(CoordsKind::Mvc, pts.len(), cols, wt.clone(), 99).is_err());
        v.bind(CoordsKind::Mvc, pts.len(), cols, wt, pts.len()).unwrap();
        v.pose.selected.iter_mut().for_each(|s| *s = true);
        v.pose.edit(PoseEdit::Translate(DVec3::new(1.0, 2.0, 3.0)));
        let out = v.deformed().unwrap().unwrap();
        for (i, p) in pts.iter().enumerate() {
            let q = DVec3::new(out[i * 3] as f64, out[i * 3 + 1] as f64, out[i * 3 + 2] as f64);
            assert!((q - (*p + DVec3::new(1.0, 2.0, 3.0))).length() < 1e-5);
        }
    }

    #[test]
    fn incremental_deformation_matches_the_full_product() {
        let mut v = CageView::new(cube_cage());
        let pts: Vec<DVec3> = (0..50).map(|i| DVec3::new((i as f64 * 0.37).sin() * 0.8, (i as f64 * 0.71).cos() * 0.8, (i as f64 * 0.13).sin() * 0.8)).collect();
        let w = mvc::mvc(&v.cage, &pts, &mut |_| {}).unwrap();
        let cols = v.cage.num_vertices();
        let wt = columns(&w, pts.len(), cols);
        v.bind(CoordsKind::Mvc, pts.len(), cols, wt, pts.len()).unwrap();
        v.pose.selected[3] = true;
        for step in 0..100 {
            v.pose.edit(PoseEdit::Translate(DVec3::new(0.01, -0.02, 0.015 * (step % 3) as f64)));
            let inc = v.deformed_incremental().unwrap().unwrap().to_vec();
            let full = v.deformed().unwrap().unwrap();
            let err = inc.iter().zip(&full).map(|(a, b)| (a - b).abs()).fold(0f32, f32::max);
            assert!(err < 1e-5, "step {step}: {err}");
        }
    }

    #[test]
    fn gpu_poses_are_a_full_product_then_deltas_that_add_up_to_the_controls() {
        let mut v = CageView::new(cube_cage());
        let pts = vec![DVec3::new(0.1, 0.2, 0.3)];
        let w = mvc::mvc(&v.cage, &pts, &mut |_| {}).unwrap();
        let cols = v.cage.num_vertices();
        v.bind(CoordsKind::Mvc, 1, cols, columns(&w, 1, cols), 1).unwrap();
        let Some(Ok(GpuPose::Full(mut k))) = v.gpu_pose() else { panic!("first pose must be full") };
        assert_eq!(k.len(), cols * 4);
        v.pose.selected[2] = true;
        let mut fulls = 0;
        for step in 0..(MAX_DELTAS + 5) {
            v.pose.edit(PoseEdit::Translate(DVec3::new(0.01, 0.02 * (step % 2) as f64, -0.01)));
            match v.gpu_pose().unwrap().unwrap() {
                GpuPose::Delta(ch) => {
                    assert_eq!(ch.len(), 1, "one handle moved");
                    for (c, d) in ch {
                        for a in 0..3 {
                            k[c as usize * 4 + a] += d[a];
                        }
                    }
                }
                GpuPose::Full(f) => {
                    fulls += 1;
                    k = f;
                }
            }
            let p = v.pose.current[2];
            assert!((k[8] - p.x as f32).abs() < 1e-5 && (k[9] - p.y as f32).abs() < 1e-5 && (k[10] - p.z as f32).abs() < 1e-5);
        }
        assert_eq!(fulls, 1, "a full product after MAX_DELTAS deltas bounds the drift");
        v.invalidate();
        assert!(matches!(v.gpu_pose(), Some(Ok(GpuPose::Full(_)))));
    }

    #[test]
    fn normals_of_a_flat_square_point_up() {
        let pos = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0];
        let v = interleave_with_normals(&pos, &[0, 1, 2, 0, 2, 3]);
        for k in 0..4 {
            assert_eq!(&v[k * 6 + 3..k * 6 + 6], &[0.0, 0.0, 1.0]);
        }
    }
}
