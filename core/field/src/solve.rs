//! The discrete Laplace problem and its solver.
//!
//! Rows (scaled by h²): for an unknown node a and each of its 6 grid edges,
//! * the neighbour is an unknown → `diag += 1`, coupling −1;
//! * the edge is cut by a Dirichlet boundary (skin value 1, tube value 0) at θ·h →
//!   `diag += 1/θ`, `rhs += value/θ`.
//!
//! This is the symmetric embedded-boundary discretisation of Gibou, Fedkiw, Cheng & Kang
//! (JCP 176, 2002): it equals Shortley–Weller with the ghost value obtained by linear
//! extrapolation through the exact boundary point, and is second-order accurate in f
//! (measured in `tests/analytic.rs`). It is a symmetric M-matrix, so the discrete maximum
//! principle holds and CG applies. Solver: CG preconditioned with SSOR (grid order, ω from the
//! size: `ssor_omega`) in Eisenstat's form, stopping at ‖r‖₂ ≤ tol·‖b‖₂; sequential and
//! deterministic.

/// Matrix-free system on the unknowns (#U rows).
pub struct System {
    /// Unknown index of the 6 neighbours (u32::MAX = not coupled), dirs −x,+x,−y,+y,−z,+z.
    pub nbr: Vec<[u32; 6]>,
    pub diag: Vec<f64>,
    pub rhs: Vec<f64>,
}

impl System {
    pub fn len(&self) -> usize {
        self.diag.len()
    }
    pub fn is_empty(&self) -> bool {
        self.diag.is_empty()
    }
    pub fn bytes(&self) -> usize {
        self.len() * (24 + 16)
    }
    /// y = A x; returns x·y (CG's pᵀAp, in the same pass).
    fn apply(&self, x: &[f64], y: &mut [f64]) -> f64 {
        let mut xy = 0.0;
        for (u, nb) in self.nbr.iter().enumerate() {
            let mut s = self.diag[u] * x[u];
            for &v in nb {
                if v != u32::MAX {
                    s -= x[v as usize];
                }
            }
            y[u] = s;
            xy += x[u] * s;
        }
        xy
    }
    /// Solve (D̂ + L) y = v forward in unknown order (L: the − direction couplings, −1 each);
    /// `inv`: 1/D̂ = ω/D (#U).
    fn lower_solve(&self, inv: &[f64], v: &[f64], y: &mut [f64]) {
        for u in 0..self.len() {
            let nb = &self.nbr[u];
            let mut s = v[u];
            for d in [0, 2, 4] {
                let w = nb[d];
                if w != u32::MAX {
                    s += y[w as usize];
                }
            }
            y[u] = s * inv[u];
        }
    }
    /// Solve (D̂ + U) y = v backward (U = Lᵀ: the + direction couplings).
    fn upper_solve(&self, inv: &[f64], v: &[f64], y: &mut [f64]) {
        for u in (0..self.len()).rev() {
            let nb = &self.nbr[u];
            let mut s = v[u];
            for d in [1, 3, 5] {
                let w = nb[d];
                if w != u32::MAX {
                    s += y[w as usize];
                }
            }
            y[u] = s * inv[u];
        }
    }
}

/// Result of [`pcg`].
pub struct Solution {
    pub x: Vec<f64>,
    pub iterations: usize,
    pub residual: f64,
    pub converged: bool,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// SSOR relaxation factor for n unknowns: the optimum moves toward 2 as the grid grows
/// (ω* ≈ 2 − O(h)); 2 − 10/∛n fits the measured best on the shared models (coarse grids of
/// ~300k unknowns: ω 1.85 takes 20–23 CG iterations where 1.6 took 29; small patches do best
/// near 1.6–1.75, so it is clamped there).
pub(crate) fn ssor_omega(n: usize) -> f64 {
    (2.0 - 10.0 / (n.max(1) as f64).cbrt()).clamp(1.6, 1.85)
}

/// CG preconditioned with SSOR(ω) from `x0`, stopping at ‖b − Ax‖₂ ≤ tol·‖b‖₂. `progress` gets
/// the fraction of log-residual reduction done.
///
/// Eisenstat's trick (SIAM J. Sci. Stat. Comput. 2, 1981): with W = D̂ + L (D̂ = D/ω) the SSOR
/// preconditioner is M ∝ W D̂⁻¹ Wᵀ, and PCG on A with M is PCG on Â = W⁻¹AW⁻ᵀ with the
/// diagonal preconditioner D̂⁻¹ (the same iterates in exact arithmetic). Since
/// A = W + Wᵀ + (D − 2D̂), Â p̂ = t + W⁻¹(p̂ + (D − 2D̂) t) with t = W⁻ᵀ p̂: one backward and one
/// forward sweep per iteration and no product with A. x moves by α·t; the true residual
/// r = W r̂ is formed in the update pass (a half product) for the stopping rule.
pub fn pcg(sys: &System, x0: Vec<f64>, tol: f64, max_iters: usize, progress: &mut dyn FnMut(f64)) -> Solution {
    let n = sys.len();
    let omega = ssor_omega(n);
    let dhat: Vec<f64> = sys.diag.iter().map(|d| d / omega).collect();
    let inv: Vec<f64> = dhat.iter().map(|d| 1.0 / d).collect();
    let mut x = x0;
    let mut r = vec![0.0; n];
    sys.apply(&x, &mut r);
    for (ri, b) in r.iter_mut().zip(&sys.rhs) {
        *ri = b - *ri;
    }
    let bnorm = dot(&sys.rhs, &sys.rhs).sqrt().max(1e-300);
    let mut res = dot(&r, &r).sqrt() / bnorm;
    // r̂ = W⁻¹ r, ẑ = D̂ r̂, p̂ = ẑ
    let mut rh = vec![0.0; n];
    sys.lower_solve(&inv, &r, &mut rh);
    drop(r);
    let mut p: Vec<f64> = rh.iter().zip(&dhat).map(|(a, d)| a * d).collect();
    let mut rz = dot(&rh, &p);
    let (mut t, mut s, mut w) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let res0 = res.max(tol);
    let mut it = 0;
    let mut last_report = 0.0;
    while res > tol && it < max_iters {
        sys.upper_solve(&inv, &p, &mut t);
        for u in 0..n {
            s[u] = p[u] + (sys.diag[u] - 2.0 * dhat[u]) * t[u];
        }
        sys.lower_solve(&inv, &s, &mut w);
        // q̂ = t + w (kept in w)
        let mut pq = 0.0;
        for u in 0..n {
            w[u] += t[u];
            pq += p[u] * w[u];
        }
        if pq.is_nan() || pq <= 0.0 {
            break;
        }
        let alpha = rz / pq;
        let (mut rr, mut rz1) = (0.0, 0.0);
        for u in 0..n {
            x[u] += alpha * t[u];
            rh[u] -= alpha * w[u];
            // (W r̂)_u: the lower neighbours' r̂ are already updated
            let mut ru = dhat[u] * rh[u];
            let nb = &sys.nbr[u];
            for d in [0, 2, 4] {
                let v = nb[d];
                if v != u32::MAX {
                    ru -= rh[v as usize];
                }
            }
            rr += ru * ru;
            rz1 += rh[u] * rh[u] * dhat[u];
        }
        it += 1;
        res = rr.sqrt() / bnorm;
        let frac = ((res0 / res.max(tol)).ln() / (res0 / tol).ln()).clamp(0.0, 1.0);
        if frac - last_report >= 0.02 {
            last_report = frac;
            progress(frac);
        }
        if res <= tol {
            break;
        }
        let beta = rz1 / rz;
        rz = rz1;
        for u in 0..n {
            p[u] = rh[u] * dhat[u] + beta * p[u];
        }
    }
    Solution { x, iterations: it, residual: res, converged: res <= tol }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 3D Poisson on an n³ box with Dirichlet data through the rhs (the field's row shape):
    /// the solution satisfies the stopping rule when the residual is recomputed from scratch.
    #[test]
    fn eisenstat_pcg_meets_the_true_residual() {
        let m = 14usize;
        let id = |i: usize, j: usize, k: usize| (i + m * (j + m * k)) as u32;
        let n = m * m * m;
        let mut sys = System { nbr: vec![[u32::MAX; 6]; n], diag: vec![0.0; n], rhs: vec![0.0; n] };
        for k in 0..m {
            for j in 0..m {
                for i in 0..m {
                    let u = id(i, j, k) as usize;
                    let c = [i, j, k];
                    for dir in 0..6 {
                        let a = dir / 2;
                        let mut q = c;
                        let inside = if dir % 2 == 0 { q[a] > 0 } else { q[a] + 1 < m };
                        if inside {
                            if dir % 2 == 0 { q[a] -= 1 } else { q[a] += 1 }
                            sys.nbr[u][dir] = id(q[0], q[1], q[2]);
                            sys.diag[u] += 1.0;
                        } else {
                            // boundary cut at θ = 0.5 + 0.04·(i mod 5), value from x
                            let th = 0.5 + 0.04 * ((i + 2 * j) % 5) as f64;
                            sys.diag[u] += 1.0 / th;
                            sys.rhs[u] += (i as f64 / m as f64) / th;
                        }
                    }
                }
            }
        }
        let tol = 1e-10;
        let sol = pcg(&sys, vec![0.5; n], tol, 1000, &mut |_| {});
        assert!(sol.converged, "{} iterations, residual {}", sol.iterations, sol.residual);
        let mut ax = vec![0.0; n];
        sys.apply(&sol.x, &mut ax);
        let r: f64 = (0..n).map(|u| (sys.rhs[u] - ax[u]).powi(2)).sum::<f64>().sqrt();
        let b: f64 = sys.rhs.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!(r <= 1.1 * tol * b, "true residual {} vs reported {}", r / b, sol.residual);
        assert!((r / b - sol.residual).abs() <= 0.1 * tol, "tracked {} vs true {}", sol.residual, r / b);
        // PCG with SSOR converges far faster than plain CG would (~m² iterations)
        assert!(sol.iterations < 40, "{} iterations", sol.iterations);
    }
}
