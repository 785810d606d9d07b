//! The skeleton as a Dirichlet-0 boundary on the grid: the union of capsules of radius ρ around
//! its edges (and balls around isolated nodes). Grid nodes within ρ are fixed to 0; edges from
//! the other nodes that enter a capsule are cut at the exact entry point (Shortley–Weller-type
//! rows), so "f = 0 on the skeleton" holds at distance ρ from it, not at the nearest node.
//! With ρ ≥ 0.75·h every skeleton point has a grid line within h/√2 < ρ, so no piece of
//! the skeleton slips between the nodes. A point skeleton thus acts as a ball of radius ρ,
//! whose analytic solution is known (tests compare with it).

use crate::classify::{Cut, INSIDE, TUBE};
use crate::grid::Grid;
use glam::DVec3;

/// Parameter interval [s0, s1] of o + s·e_axis inside the capsule (p0, p1, ρ), if any.
pub fn capsule_interval(o: DVec3, axis: usize, p0: DVec3, p1: DVec3, rho: f64) -> Option<(f64, f64)> {
    let mut e = DVec3::ZERO;
    e[axis] = 1.0;
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut sphere = |c: DVec3| {
        let m = o - c;
        let bq = m.dot(e);
        let cq = m.length_squared() - rho * rho;
        let disc = bq * bq - cq;
        if disc >= 0.0 {
            let r = disc.sqrt();
            lo = lo.min(-bq - r);
            hi = hi.max(-bq + r);
        }
    };
    sphere(p0);
    sphere(p1);
    let d = p1 - p0;
    let len2 = d.length_squared();
    if len2 > 0.0 {
        // Cylinder: |(o + s e − p0) − ((o + s e − p0)·d/len2) d|² ≤ ρ².
        let m = o - p0;
        let md = m.dot(d) / len2;
        let ed = e.dot(d) / len2;
        let u = m - d * md; // perpendicular part at s = 0
        let w = e - d * ed; // its rate
        let qa = w.length_squared();
        let qb = u.dot(w);
        let qc = u.length_squared() - rho * rho;
        let (s0, s1) = if qa > 1e-300 {
            let disc = qb * qb - qa * qc;
            if disc < 0.0 {
                (1.0, 0.0)
            } else {
                let r = disc.sqrt();
                ((-qb - r) / qa, (-qb + r) / qa)
            }
        } else if qc <= 0.0 {
            (f64::NEG_INFINITY, f64::INFINITY)
        } else {
            (1.0, 0.0)
        };
        if s0 <= s1 {
            // Slab 0 ≤ (md + s·ed) ≤ 1.
            let (mut a0, mut a1) = (f64::NEG_INFINITY, f64::INFINITY);
            if ed.abs() > 1e-300 {
                let (t0, t1) = ((0.0 - md) / ed, (1.0 - md) / ed);
                a0 = t0.min(t1);
                a1 = t0.max(t1);
            } else if !(0.0..=1.0).contains(&md) {
                a0 = 1.0;
                a1 = 0.0;
            }
            let (c0, c1) = (s0.max(a0), s1.min(a1));
            if c0 <= c1 {
                lo = lo.min(c0);
                hi = hi.max(c1);
            }
        }
    }
    (lo <= hi).then_some((lo, hi))
}

fn seg_dist2(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let d = b - a;
    let l2 = d.length_squared();
    let t = if l2 > 0.0 { ((p - a).dot(d) / l2).clamp(0.0, 1.0) } else { 0.0 };
    (p - (a + d * t)).length_squared()
}

/// Node range [lo, hi] (inclusive) of the box around a segment grown by `pad`.
fn node_range(grid: &Grid, a: DVec3, b: DVec3, pad: f64) -> Option<([usize; 3], [usize; 3])> {
    let mut lo = [0usize; 3];
    let mut hi = [0usize; 3];
    for k in 0..3 {
        let x0 = ((a[k].min(b[k]) - pad - grid.lo[k]) / grid.h).floor();
        let x1 = ((a[k].max(b[k]) + pad - grid.lo[k]) / grid.h).ceil();
        let x0 = x0.max(0.0);
        let x1 = x1.min((grid.n[k] - 1) as f64);
        if x0.is_nan() || x1.is_nan() || x0 > x1 {
            return None;
        }
        lo[k] = x0 as usize;
        hi[k] = x1 as usize;
    }
    Some((lo, hi))
}

/// Mark TUBE nodes (within ρ of a segment). `segs`: #S (end, end, ρ) (a == b for a point).
pub fn mark(grid: &Grid, segs: &[(DVec3, DVec3, f64)], flags: &mut [u8]) {
    for &(a, b, rho) in segs {
        let Some((lo, hi)) = node_range(grid, a, b, rho) else { continue };
        for k in lo[2]..=hi[2] {
            for j in lo[1]..=hi[1] {
                for i in lo[0]..=hi[0] {
                    let id = grid.id(i, j, k);
                    if seg_dist2(grid.pos([i, j, k]), a, b) < rho * rho {
                        flags[id] |= TUBE;
                    }
                }
            }
        }
    }
}

/// Tube cuts for every grid edge with a domain end (INSIDE, not TUBE) that enters a capsule.
pub fn cuts(grid: &Grid, segs: &[(DVec3, DVec3, f64)], flags: &[u8], out: &mut Vec<Cut>) {
    let h = grid.h;
    let domain = |id: usize| flags[id] & (INSIDE | TUBE) == INSIDE;
    for &(a, b, rho) in segs {
        let Some((lo, hi)) = node_range(grid, a, b, rho + h) else { continue };
        for k in lo[2]..=hi[2] {
            for j in lo[1]..=hi[1] {
                for i in lo[0]..=hi[0] {
                    let c = [i, j, k];
                    let id = grid.id(i, j, k);
                    let o = grid.pos(c);
                    for (axis, &ca) in c.iter().enumerate() {
                        if ca + 1 >= grid.n[axis] {
                            continue;
                        }
                        let id1 = id + grid.stride(axis);
                        let (d0, d1) = (domain(id), domain(id1));
                        if !d0 && !d1 {
                            continue;
                        }
                        let Some((s0, s1)) = capsule_interval(o, axis, a, b, rho) else { continue };
                        if s1 < 0.0 || s0 > h {
                            continue;
                        }
                        // A domain node on the capsule surface (rounding) gets a tiny θ, not none.
                        if d0 {
                            let th = (s0 / h).clamp(1e-4, 1.0) as f32;
                            out.push(Cut { key: id as u64 * 6 + 2 * axis as u64 + 1, theta: th, value: 0 });
                        }
                        if d1 {
                            let th = ((h - s1) / h).clamp(1e-4, 1.0) as f32;
                            out.push(Cut { key: id1 as u64 * 6 + 2 * axis as u64, theta: th, value: 0 });
                        }
                    }
                }
            }
        }
    }
}
