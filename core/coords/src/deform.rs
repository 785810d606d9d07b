//! Deformed points from weights and a posed cage.
//!
//! Both coordinates are a matrix–vector product P' = W · K with a per-pose "control" list K:
//! * MVC: K = C' (#C×3, the posed cage vertices);
//! * Green: K = [C'; s_j n'_j] (#C+#F rows), n'_j the posed face's unit normal and s_j its stretch
//!   factor (Lipman et al. 2008, eq. for s_j) so rotations and uniform scales are reproduced exactly.
//!
//! [`deform`] is the f64 path (CLI, tests); [`DeformerF32`] is the per-frame path (column-major f32
//! weights, a full product or a delta update for only the handles that moved).

use crate::green::face_normals;
use crate::{Cage, CoordsError, CoordsKind};
use glam::DVec3;

/// Per-face stretch factors s_j for Green coordinates: rest cage → posed positions `posed` (#C×3).
/// s_j = sqrt(|u'|²|v|² − 2(u'·v')(u·v) + |v'|²|u|²) / (√8 · area(t_j)), u, v the edges of t_j at its
/// first corner. Returns #F.
pub fn stretch_factors(rest: &Cage, posed: &[DVec3]) -> Vec<f64> {
    rest.outward_triangles()
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| rest.positions[i as usize]);
            let [a2, b2, c2] = t.map(|i| posed[i as usize]);
            let (u, v) = (b - a, c - a);
            let (u2, v2) = (b2 - a2, c2 - a2);
            let area = 0.5 * u.cross(v).length();
            let num = u2.length_squared() * v.length_squared() - 2.0 * u2.dot(v2) * u.dot(v)
                + v2.length_squared() * u.length_squared();
            num.max(0.0).sqrt() / (8f64.sqrt() * area)
        })
        .collect()
}

/// The control list K for a pose: MVC → #C rows (the posed vertices); Green → #C + #F rows
/// (posed vertices, then s_j n'_j). Errors if `posed` does not have the rest cage's vertex count.
pub fn controls(kind: CoordsKind, rest: &Cage, posed: &[DVec3]) -> Result<Vec<DVec3>, CoordsError> {
    if posed.len() != rest.num_vertices() {
        return Err(CoordsError::CountMismatch {
            what: "posed cage vertices (must match the rest cage)".into(),
            expected: rest.num_vertices(),
            found: posed.len(),
        });
    }
    let mut k = posed.to_vec();
    if kind == CoordsKind::Green {
        let tris = rest.outward_triangles();
        let n = face_normals(posed, &tris);
        let s = stretch_factors(rest, posed);
        k.extend(n.iter().zip(&s).map(|(n, s)| *n * *s));
    }
    Ok(k)
}

/// P' = W · K in f64. W: #P×cols row-major, K: cols×3. Returns #P×3. Errors on size mismatch.
pub fn deform(weights: &[f64], controls: &[DVec3]) -> Result<Vec<DVec3>, CoordsError> {
    let cols = controls.len();
    if cols == 0 || !weights.len().is_multiple_of(cols) {
        return Err(CoordsError::CountMismatch {
            what: "weight matrix entries (a multiple of the number of controls)".into(),
            expected: cols,
            found: weights.len(),
        });
    }
    Ok(weights
        .chunks_exact(cols)
        .map(|row| row.iter().zip(controls).fold(DVec3::ZERO, |acc, (w, k)| acc + *k * *w))
        .collect())
}

/// Deform points bound to `rest` with weights of `kind` to the pose `posed` (#C×3). Returns #P×3.
pub fn deform_cage(kind: CoordsKind, weights: &[f64], rest: &Cage, posed: &[DVec3]) -> Result<Vec<DVec3>, CoordsError> {
    let k = controls(kind, rest, posed)?;
    deform(weights, &k)
}

/// Per-frame deformation in f32: weights stored column-major (one contiguous column per control) so a
/// full product streams each column once, and a drag that moves a few handles only touches their columns.
pub struct DeformerF32 {
    rows: usize,
    cols: usize,
    /// cols × rows, column-major.
    wt: Vec<f32>,
}

/// Rows per tile of the full product (its x/y/z accumulators stay in L1).
const TILE: usize = 2048;

impl DeformerF32 {
    /// From a row-major #rows×cols f64 weight matrix.
    pub fn new(weights: &[f64], rows: usize, cols: usize) -> Result<Self, CoordsError> {
        if weights.len() != rows * cols {
            return Err(CoordsError::CountMismatch {
                what: "weight matrix entries (rows × columns)".into(),
                expected: rows * cols,
                found: weights.len(),
            });
        }
        let mut wt = vec![0f32; rows * cols];
        for r in 0..rows {
            for c in 0..cols {
                wt[c * rows + r] = weights[r * cols + c] as f32;
            }
        }
        Ok(DeformerF32 { rows, cols, wt })
    }
    /// From an already column-major f32 matrix (cols × rows), e.g. assembled from worker results.
    pub fn from_columns(rows: usize, cols: usize, wt: Vec<f32>) -> Result<Self, CoordsError> {
        if wt.len() != rows * cols {
            return Err(CoordsError::CountMismatch {
                what: "weight matrix entries (rows × columns)".into(),
                expected: rows * cols,
                found: wt.len(),
            });
        }
        Ok(DeformerF32 { rows, cols, wt })
    }
    pub fn rows(&self) -> usize {
        self.rows
    }
    pub fn cols(&self) -> usize {
        self.cols
    }
    /// All of W, column-major (cols × rows), e.g. to upload it to the GPU.
    pub fn data(&self) -> &[f32] {
        &self.wt
    }
    /// Column `c` of W (#rows), e.g. for the weight view (sum over the selected handles).
    pub fn column(&self, c: usize) -> &[f32] {
        &self.wt[c * self.rows..(c + 1) * self.rows]
    }

    /// out = W · K. `controls`: cols×3 interleaved xyz; `out`: rows×3 interleaved xyz (overwritten).
    pub fn apply(&self, controls: &[f32], out: &mut [f32]) -> Result<(), CoordsError> {
        self.check(controls.len() / 3, controls.len() % 3, out.len())?;
        let mut ax = [0f32; TILE];
        let mut ay = [0f32; TILE];
        let mut az = [0f32; TILE];
        let mut r0 = 0;
        while r0 < self.rows {
            let n = TILE.min(self.rows - r0);
            let (ax, ay, az) = (&mut ax[..n], &mut ay[..n], &mut az[..n]);
            ax.fill(0.0);
            ay.fill(0.0);
            az.fill(0.0);
            // Eight columns per pass, so each accumulator load/store serves eight weights.
            let mut c = 0;
            while c + 8 <= self.cols {
                let k: [[f32; 3]; 8] = std::array::from_fn(|q| {
                    [controls[3 * (c + q)], controls[3 * (c + q) + 1], controls[3 * (c + q) + 2]]
                });
                let cols: [&[f32]; 8] =
                    std::array::from_fn(|q| &self.wt[(c + q) * self.rows + r0..(c + q) * self.rows + r0 + n]);
                for i in 0..n {
                    let (mut x, mut y, mut z) = (ax[i], ay[i], az[i]);
                    for q in 0..8 {
                        let w = cols[q][i];
                        x += w * k[q][0];
                        y += w * k[q][1];
                        z += w * k[q][2];
                    }
                    ax[i] = x;
                    ay[i] = y;
                    az[i] = z;
                }
                c += 8;
            }
            for c in c..self.cols {
                let (kx, ky, kz) = (controls[3 * c], controls[3 * c + 1], controls[3 * c + 2]);
                let col = &self.wt[c * self.rows + r0..c * self.rows + r0 + n];
                for i in 0..n {
                    let w = col[i];
                    ax[i] += w * kx;
                    ay[i] += w * ky;
                    az[i] += w * kz;
                }
            }
            for i in 0..n {
                out[3 * (r0 + i)] = ax[i];
                out[3 * (r0 + i) + 1] = ay[i];
                out[3 * (r0 + i) + 2] = az[i];
            }
            r0 += n;
        }
        Ok(())
    }

    /// out += Σ_c W[:, c] · δ_c for the changed controls only (`changed`: (column, δxyz)). For MVC a handle
    /// moved by δ has δ as its control change; for Green, also pass the faces around it (their s n' change).
    pub fn apply_delta(&self, changed: &[(u32, [f32; 3])], out: &mut [f32]) -> Result<(), CoordsError> {
        self.check(self.cols, 0, out.len())?;
        for &(c, [dx, dy, dz]) in changed {
            let c = c as usize;
            if c >= self.cols {
                return Err(CoordsError::Invalid(format!("Control {c} does not exist (there are {})", self.cols)));
            }
            let col = &self.wt[c * self.rows..(c + 1) * self.rows];
            for (o, &w) in out.chunks_exact_mut(3).zip(col) {
                o[0] += w * dx;
                o[1] += w * dy;
                o[2] += w * dz;
            }
        }
        Ok(())
    }

    fn check(&self, cols: usize, rem: usize, out_len: usize) -> Result<(), CoordsError> {
        if cols != self.cols || rem != 0 {
            return Err(CoordsError::CountMismatch {
                what: "controls (cage vertices, plus faces for Green)".into(),
                expected: self.cols,
                found: cols,
            });
        }
        if out_len != 3 * self.rows {
            return Err(CoordsError::CountMismatch {
                what: "output coordinates (3 per character vertex)".into(),
                expected: 3 * self.rows,
                found: out_len,
            });
        }
        Ok(())
    }
}

/// The controls that differ between two control lists (same length), as (column, new − old) for
/// [`DeformerF32::apply_delta`]. Cheap (#C + #F comparisons): compute the pose's controls each frame,
/// diff with the previous frame's, apply only those columns.
pub fn changed_controls(old: &[DVec3], new: &[DVec3]) -> Vec<(u32, [f32; 3])> {
    old.iter()
        .zip(new)
        .enumerate()
        .filter(|(_, (a, b))| a != b)
        .map(|(c, (a, b))| {
            let d = *b - *a;
            (c as u32, [d.x as f32, d.y as f32, d.z as f32])
        })
        .collect()
}
