//! [`crate::solve::pcg`] for two right-hand sides of the same system at once (harmonic
//! coordinates solve one system for every cage vertex): each lane has its own CG scalars, and
//! every matrix row, neighbour index and SSOR sweep is read once for both. A lane that has met the
//! tolerance is frozen (no further updates), so each lane's iterates are those of `pcg` alone.

use crate::solve::System;

const NONE: u32 = u32::MAX;
type P = [f64; 2];

/// Result of [`pcg_pair`]: #U×2 values, iterations and final ‖r‖/‖b‖ per lane.
pub struct PairSolution {
    pub x: Vec<P>,
    pub iterations: [usize; 2],
    pub residual: [f64; 2],
}

fn apply(sys: &System, x: &[P], y: &mut [P]) {
    for (u, nb) in sys.nbr.iter().enumerate() {
        let d = sys.diag[u];
        let mut s = [d * x[u][0], d * x[u][1]];
        for &v in nb {
            if v != NONE {
                let xv = x[v as usize];
                s[0] -= xv[0];
                s[1] -= xv[1];
            }
        }
        y[u] = s;
    }
}

/// z = M⁻¹ r, SSOR(ω) in unknown order, both lanes (the same sweeps as `System::ssor`).
fn ssor(sys: &System, omega: f64, r: &[P], z: &mut [P]) {
    let n = sys.len();
    let c = omega * (2.0 - omega);
    for u in 0..n {
        let nb = &sys.nbr[u];
        let mut s = [c * r[u][0], c * r[u][1]];
        for d in [0, 2, 4] {
            let v = nb[d];
            if v != NONE {
                let zv = z[v as usize];
                s[0] += omega * zv[0];
                s[1] += omega * zv[1];
            }
        }
        let dg = sys.diag[u];
        z[u] = [s[0] / dg, s[1] / dg];
    }
    for u in (0..n).rev() {
        let nb = &sys.nbr[u];
        let mut s = [0.0; 2];
        for d in [1, 3, 5] {
            let v = nb[d];
            if v != NONE {
                let zv = z[v as usize];
                s[0] += zv[0];
                s[1] += zv[1];
            }
        }
        let dg = sys.diag[u];
        z[u][0] += omega * s[0] / dg;
        z[u][1] += omega * s[1] / dg;
    }
}

fn dot(a: &[P], b: &[P]) -> P {
    let mut s = [0.0; 2];
    for (x, y) in a.iter().zip(b) {
        s[0] += x[0] * y[0];
        s[1] += x[1] * y[1];
    }
    s
}

/// Preconditioned CG from 0 for `rhs` (#U×2; `sys.rhs` is not used), stopping each lane at
/// ‖r‖₂ ≤ tol·‖b‖₂ or `max_iters`.
pub fn pcg_pair(sys: &System, rhs: &[P], tol: f64, max_iters: usize) -> PairSolution {
    let n = sys.len();
    let omega = crate::solve::ssor_omega(n);
    let mut x = vec![[0.0; 2]; n];
    let mut r = rhs.to_vec();
    let bb = dot(rhs, rhs);
    let bnorm = bb.map(|b| b.sqrt().max(1e-300));
    let mut z = vec![[0.0; 2]; n];
    ssor(sys, omega, &r, &mut z);
    let mut p = z.clone();
    let mut rz = dot(&r, &z);
    let mut ap = vec![[0.0; 2]; n];
    let rr = dot(&r, &r);
    let mut res = [rr[0].sqrt() / bnorm[0], rr[1].sqrt() / bnorm[1]];
    let mut it = [0usize; 2];
    let mut live = [res[0] > tol, res[1] > tol];
    while (live[0] || live[1]) && it[0].max(it[1]) < max_iters {
        apply(sys, &p, &mut ap);
        let pap = dot(&p, &ap);
        let mut alpha = [0.0; 2];
        for l in 0..2 {
            // Not positive (breakdown, or NaN): stop this lane, as pcg does.
            if live[l] && pap[l].partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                live[l] = false;
            }
            if live[l] {
                alpha[l] = rz[l] / pap[l];
            }
        }
        if !(live[0] || live[1]) {
            break;
        }
        for i in 0..n {
            for l in 0..2 {
                x[i][l] += alpha[l] * p[i][l];
                r[i][l] -= alpha[l] * ap[i][l];
            }
        }
        let rr = dot(&r, &r);
        for l in 0..2 {
            if live[l] {
                it[l] += 1;
                res[l] = rr[l].sqrt() / bnorm[l];
                if res[l] <= tol || it[l] >= max_iters {
                    live[l] = false;
                }
            }
        }
        if !(live[0] || live[1]) {
            break;
        }
        ssor(sys, omega, &r, &mut z);
        let rz1 = dot(&r, &z);
        let mut beta = [0.0; 2];
        for l in 0..2 {
            if live[l] {
                beta[l] = rz1[l] / rz[l];
                rz[l] = rz1[l];
            }
        }
        for i in 0..n {
            for l in 0..2 {
                if live[l] {
                    p[i][l] = z[i][l] + beta[l] * p[i][l];
                }
            }
        }
    }
    PairSolution { x, iterations: it, residual: res }
}
