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
//! principle holds and CG applies. Solver: CG preconditioned with SSOR (ω = 1.6, grid order),
//! stopping at ‖r‖₂ ≤ tol·‖b‖₂; sequential and deterministic.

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
    fn apply(&self, x: &[f64], y: &mut [f64]) {
        for (u, nb) in self.nbr.iter().enumerate() {
            let mut s = self.diag[u] * x[u];
            for &v in nb {
                if v != u32::MAX {
                    s -= x[v as usize];
                }
            }
            y[u] = s;
        }
    }
    /// z = M⁻¹ r for SSOR(ω) in unknown order (lower neighbours are the − directions).
    fn ssor(&self, omega: f64, r: &[f64], z: &mut [f64]) {
        let n = self.len();
        let c = omega * (2.0 - omega);
        for u in 0..n {
            let nb = &self.nbr[u];
            let mut s = c * r[u];
            for d in [0, 2, 4] {
                let v = nb[d];
                if v != u32::MAX {
                    s += omega * z[v as usize];
                }
            }
            z[u] = s / self.diag[u];
        }
        for u in (0..n).rev() {
            let nb = &self.nbr[u];
            let mut s = 0.0;
            for d in [1, 3, 5] {
                let v = nb[d];
                if v != u32::MAX {
                    s += z[v as usize];
                }
            }
            z[u] += omega * s / self.diag[u];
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

/// Preconditioned CG from `x0`. `progress` gets the fraction of log-residual reduction done.
pub fn pcg(sys: &System, x0: Vec<f64>, tol: f64, max_iters: usize, progress: &mut dyn FnMut(f64)) -> Solution {
    let n = sys.len();
    let omega = 1.6;
    let mut x = x0;
    let mut r = vec![0.0; n];
    sys.apply(&x, &mut r);
    for i in 0..n {
        r[i] = sys.rhs[i] - r[i];
    }
    let bnorm = dot(&sys.rhs, &sys.rhs).sqrt().max(1e-300);
    let mut z = vec![0.0; n];
    sys.ssor(omega, &r, &mut z);
    let mut p = z.clone();
    let mut rz = dot(&r, &z);
    let mut ap = vec![0.0; n];
    let mut res = dot(&r, &r).sqrt() / bnorm;
    let res0 = res.max(tol);
    let mut it = 0;
    let mut last_report = 0.0;
    while res > tol && it < max_iters {
        sys.apply(&p, &mut ap);
        let pap = dot(&p, &ap);
        if !(pap > 0.0) {
            break;
        }
        let alpha = rz / pap;
        for i in 0..n {
            x[i] += alpha * p[i];
            r[i] -= alpha * ap[i];
        }
        it += 1;
        res = dot(&r, &r).sqrt() / bnorm;
        let frac = ((res0 / res.max(tol)).ln() / (res0 / tol).ln()).clamp(0.0, 1.0);
        if frac - last_report >= 0.02 {
            last_report = frac;
            progress(frac);
        }
        if res <= tol {
            break;
        }
        sys.ssor(omega, &r, &mut z);
        let rz1 = dot(&r, &z);
        let beta = rz1 / rz;
        rz = rz1;
        for i in 0..n {
            p[i] = z[i] + beta * p[i];
        }
    }
    Solution { x, iterations: it, residual: res, converged: res <= tol }
}
