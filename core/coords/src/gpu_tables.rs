//! Flat f32 tables for binding MVC and Green coordinates in a compute shader (the WebGPU bind,
//! web/src/gpu-bind.wgsl). The cage is moved to its bounding-box centre and scaled to a unit
//! diagonal first, so f32 keeps ~7 digits of every difference v − x; MVC and φ are invariant under
//! that similarity, ψ scales with it (the shader multiplies ψ by `diag`).
//!
//! Layouts (all row-major, 16-byte rows as WGSL's vec4 wants):
//! * vertices: #C×8 — normalised position as f32 (hi) and the f32 of what that rounding lost (lo), each
//!   padded with a 0: hi + lo carries ~14 digits, so the shader's v − x stays accurate to f32's
//!   relative precision of |v − x| even for points 1e-6 from a vertex (not of |x|).
//! * triangles: #F×4 — the outward triangle (`Cage::outward_triangles`, so in `Cage::triangles`
//!   order, the ψ column order), 0.
//! * faces (Green): #F×24 — n.xyz, 2A | m_0.xyz, ℓ_0 | m_1.xyz, ℓ_1 | m_2.xyz, ℓ_2 | lb_0..2, 0 |
//!   c01, c12, c20, 0; with edge l from corner l to l+1, m_l its in-plane outward unit normal, ℓ_l its
//!   length, and lb, c as in [`crate::green`]'s closed form.

use crate::green::GreenCage;
use crate::{Cage, CoordsError};
use glam::DVec3;

/// f32 floats per face in [`GpuTables::faces`].
pub const FACE_FLOATS: usize = 24;

/// The tables of one cage (see the module doc for the layouts).
pub struct GpuTables {
    /// Bounding-box centre of the cage: shader positions are (x − centre) / diag.
    pub centre: DVec3,
    /// Bounding-box diagonal of the cage.
    pub diag: f64,
    /// #C×8 (hi xyz 0, lo xyz 0).
    pub vertices: Vec<f32>,
    /// #F×4.
    pub triangles: Vec<u32>,
    /// #F×[`FACE_FLOATS`] (Green's per-face constants).
    pub faces: Vec<f32>,
}

/// The tables for `cage`. Errors: open / non-manifold / degenerate cage (as the CPU binds).
pub fn gpu_tables(cage: &Cage) -> Result<GpuTables, CoordsError> {
    cage.check_closed()?;
    let (lo, hi) = cage
        .positions
        .iter()
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), &p| (lo.min(p), hi.max(p)));
    let centre = (lo + hi) * 0.5;
    let diag = (hi - lo).length();
    let unit = cage.with_positions(cage.positions.iter().map(|&p| (p - centre) / diag).collect())?;
    let vertices = unit
        .positions
        .iter()
        .flat_map(|p| {
            let hi = p.as_vec3();
            let lo = (*p - hi.as_dvec3()).as_vec3();
            [hi.x, hi.y, hi.z, 0.0, lo.x, lo.y, lo.z, 0.0]
        })
        .collect();
    let triangles = unit.outward_triangles().iter().flat_map(|t| [t[0], t[1], t[2], 0]).collect();
    let gc = GreenCage::new(&unit);
    let mut faces = Vec::with_capacity(gc.faces.len() * FACE_FLOATS);
    for f in &gc.faces {
        let p = f.v.map(|i| unit.positions[i as usize]);
        faces.extend([f.n.x, f.n.y, f.n.z, f.two_a]);
        for l in 0..3 {
            let m = f.m[l];
            faces.extend([m.x, m.y, m.z, (p[(l + 1) % 3] - p[l]).length()]);
        }
        faces.extend([f.lb[0], f.lb[1], f.lb[2], 0.0]);
        faces.extend([f.c[0], f.c[1], f.c[2], 0.0]);
    }
    let faces = faces.into_iter().map(|x| x as f32).collect();
    Ok(GpuTables { centre, diag, vertices, triangles, faces })
}
