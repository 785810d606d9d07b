//! Pre-inflation (thesis §4.1.5, Fig. 4.9–4.11): pull the base complex's faces, which lie partly
//! inside the character, toward the skin along the guiding field.
//!
//! 1. Sample each cage face (its fan triangles on a barycentric grid); trace every sample that is
//!    inside the mesh along ∇f to the skin; the face's vector is the longest such displacement
//!    s_p − s (samples outside, or whose trace does not reach the skin, are ignored).
//! 2. A vertex moves along the normalised mean of its faces' vectors, by the largest projection
//!    of those vectors on that direction.
//! 3. Mirror partners take the longer of their two vectors (mirrored); vertices on the plane
//!    keep only the in-plane part, so a symmetric base complex stays symmetric.
//! 4. While some cage triangles intersect (exact test), every vertex of each intersecting pair
//!    moves back by `backtrack` of its vector (with its mirror partner); the base complex itself
//!    (all vertices back) is the worst case, so the loop ends.

use crate::inflate::{symmetrize_positions, symmetrize_steps, vertices_of_pairs};
use crate::validity::{self, Mirror};
use crate::Cage;
use cagelab_field::{Field, TraceStatus};
use cagelab_mesh::DVec3;

#[derive(Clone, Debug)]
pub struct PreInflateOptions {
    /// Samples per fan triangle edge (k gives (k+1)(k+2)/2 samples per triangle).
    pub samples_per_edge: usize,
    /// Fraction of a vertex's vector undone per intersection round (the thesis's "small step").
    pub backtrack: f64,
}

impl Default for PreInflateOptions {
    fn default() -> Self {
        PreInflateOptions { samples_per_edge: 4, backtrack: 0.1 }
    }
}

/// Result: the pre-inflated cage and what happened.
#[derive(Clone, Debug)]
pub struct PreInflated {
    pub cage: Cage,
    /// Per polygon: the face displacement vector (zero when no sample was inside).
    pub face_vectors: Vec<DVec3>,
    /// Per vertex: the full vertex vector and the fraction of it applied after backtracking.
    pub vertex_vectors: Vec<DVec3>,
    pub applied: Vec<f64>,
    /// Intersection rounds needed.
    pub rounds: usize,
    /// Samples traced / that reached the skin.
    pub traced: usize,
    pub reached: usize,
}

/// Pre-inflate `cage` with the guiding field of its mesh (the field's mesh query decides which
/// samples are inside). `mirror`: symmetric vertex pairs to keep symmetric.
pub fn pre_inflate(cage: &Cage, field: &Field, mirror: Option<&Mirror>, opts: &PreInflateOptions) -> PreInflated {
    let q = field.mesh_query();
    let k = opts.samples_per_edge.max(1);
    let mut face_vectors = vec![DVec3::ZERO; cage.polygons.len()];
    let (mut traced, mut reached) = (0, 0);
    for (t, tri) in cage.triangles.iter().enumerate() {
        let [a, b, c] = tri.map(|i| cage.positions[i as usize]);
        let f = cage.triangle_polygon[t] as usize;
        for i in 0..=k {
            for j in 0..=k - i {
                let (u, v) = (i as f64 / k as f64, j as f64 / k as f64);
                let s = a + (b - a) * u + (c - a) * v;
                if !(q.winding_number(s) > 0.5) {
                    continue;
                }
                traced += 1;
                let tr = field.trace(s);
                if tr.status != TraceStatus::Reached || !tr.hit.is_finite() {
                    continue;
                }
                reached += 1;
                let d = tr.hit - s;
                if d.length_squared() > face_vectors[f].length_squared() {
                    face_vectors[f] = d;
                }
            }
        }
    }
    // Vertex vectors from the faces around each vertex.
    let nv = cage.positions.len();
    let mut around: Vec<Vec<usize>> = vec![Vec::new(); nv];
    for (f, poly) in cage.polygons.iter().enumerate() {
        for &v in poly {
            around[v as usize].push(f);
        }
    }
    let mut vecs: Vec<DVec3> = around
        .iter()
        .map(|fs| {
            let sum: DVec3 = fs.iter().map(|&f| face_vectors[f]).sum();
            let Some(dir) = sum.try_normalize() else { return DVec3::ZERO };
            let mag = fs.iter().map(|&f| face_vectors[f].dot(dir)).fold(0.0, f64::max);
            dir * mag
        })
        .collect();
    if let Some(mi) = mirror {
        symmetrize_steps(&mut vecs, mi);
    }
    // Move, then back off intersecting pairs until none is left.
    let mut applied = vec![1.0f64; nv];
    let place = |applied: &[f64]| -> Vec<DVec3> {
        let mut p: Vec<DVec3> = (0..nv).map(|v| cage.positions[v] + vecs[v] * applied[v]).collect();
        if let Some(mi) = mirror {
            symmetrize_positions(&mut p, mi);
        }
        p
    };
    let mut out = cage.with_positions(place(&applied)).unwrap_or_else(|_| cage.clone());
    let mut rounds = 0;
    let max_rounds = (1.0 / opts.backtrack.clamp(1e-3, 1.0)).ceil() as usize + 2;
    loop {
        let bad = validity::self_intersections(&out, None);
        if bad.is_empty() || rounds > 4 * max_rounds {
            break;
        }
        rounds += 1;
        let hit = vertices_of_pairs(cage, &bad, mirror);
        let mut any = false;
        for v in 0..nv {
            if hit[v] && applied[v] > 0.0 {
                applied[v] = (applied[v] - opts.backtrack).max(0.0);
                any = true;
            }
        }
        if !any {
            break; // the remaining intersections are the base complex's own
        }
        out = cage.with_positions(place(&applied)).unwrap_or_else(|_| cage.clone());
    }
    PreInflated { cage: out, face_vectors, vertex_vectors: vecs, applied, rounds, traced, reached }
}
