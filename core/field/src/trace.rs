//! Integral lines of ∇f from an interior point to the skin (thesis §4.1.1: "a robust way to
//! project points from the inner volume to the surface").
//!
//! RK4 along the normalised gradient with a fixed step (`step_cells`·h). Whenever a step
//! starts or ends in a cell near the skin, the step segment is intersected with M exactly
//! (MeshQuery::ray_hit), so the hit point lies on a triangle up to rounding.

use crate::field::Field;
use glam::DVec3;

/// How a trace ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TraceStatus {
    /// Reached the skin; `hit` is on M.
    Reached,
    /// The gradient vanished or f stopped increasing (a saddle, e.g. near a branching node).
    Stuck,
    /// The line left the region where f is defined without crossing M (e.g. through a hole)
    /// or the start point is outside.
    LeftVolume,
}

impl TraceStatus {
    pub fn as_str(&self) -> &'static str {
        match self {
            TraceStatus::Reached => "reached",
            TraceStatus::Stuck => "stuck",
            TraceStatus::LeftVolume => "left_volume",
        }
    }
}

/// One integral line.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    /// Point on M (NaN unless `status == Reached`).
    pub hit: DVec3,
    /// Polyline from the seed to the hit (#P points, seed first).
    pub path: Vec<DVec3>,
    pub status: TraceStatus,
}

/// g normalised; None where it vanishes or is undefined.
fn unit(g: DVec3) -> Option<DVec3> {
    let l = g.length();
    (l.is_finite() && l > 1e-12).then(|| g / l)
}

impl Field {
    fn direction(&self, p: DVec3) -> Option<DVec3> {
        unit(self.gradient(p))
    }

    /// Follow +∇f from `p` to the skin (see [`Trace`]).
    pub fn trace(&self, p: DVec3) -> Trace {
        self.trace_from(p, true)
    }

    /// [`Self::trace`] for a seed the caller knows is inside M, e.g. closer to an inside point
    /// than that point's distance to M (a cross-section seed within the max ball): skips the
    /// winding-number test, the costliest part of a short trace.
    pub fn trace_inside(&self, p: DVec3) -> Trace {
        self.trace_from(p, false)
    }

    fn trace_from(&self, p: DVec3, check_inside: bool) -> Trace {
        let cells = self.opts.step_cells.clamp(0.05, 2.0);
        let mut path = vec![p];
        let nan = DVec3::splat(f64::NAN);
        let done = |path: Vec<DVec3>, status| Trace { hit: nan, path, status };
        let mut f = self.value(p);
        if !f.is_finite() || (check_inside && self.query.winding_number(p).abs() <= 0.5) {
            return done(path, TraceStatus::LeftVolume);
        }
        let max_steps = (4.0 * self.diag / (cells * self.stats().h_fine)).ceil() as usize + 16;
        if f >= 1.0 {
            // Already at the skin level (within interpolation error of M).
            let d = self.direction(p).unwrap_or(DVec3::ZERO);
            return self.finish(p, d, path);
        }
        let mut x = p;
        let mut s = cells * self.spacing_at(p);
        let mut step = s;
        let mut d = DVec3::ZERO;
        let mut n = 0;
        // Direction and clear-cell test at x, carried over from the step that reached x (and kept
        // while a step is retried shorter): each step probes the field at its end point only.
        let (_, g0, l0) = self.probe(x);
        let mut at_x = (unit(g0), l0.clear_cell(x));
        while n < max_steps {
            n += 1;
            let Some(k1) = at_x.0 else { return self.stuck(x, d, path) };
            let k2 = self.direction(x + k1 * (0.5 * step)).unwrap_or(k1);
            let k3 = self.direction(x + k2 * (0.5 * step)).unwrap_or(k2);
            let k4 = self.direction(x + k3 * step).unwrap_or(k3);
            d = ((k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0).normalize_or(k1);
            let y = x + d * step;
            let (fy, gy, ly) = self.probe(y);
            let clear_y = ly.clear_cell(y);
            if !(at_x.1 && clear_y) {
                if let Some(hit) = self.query.ray_hit(x, y - x, 1.0) {
                    path.push(hit.point);
                    return Trace { hit: hit.point, path, status: TraceStatus::Reached };
                }
            }
            if !fy.is_finite() {
                return done(path, TraceStatus::LeftVolume);
            }
            if fy >= 1.0 {
                // f reached 1 a little before M (extrapolated corners): finish along the line.
                if fy > f {
                    path.push(y);
                    return self.finish(y, d, path);
                }
                return self.finish(x, d, path);
            }
            if fy <= f {
                // Overshoot near a steep spot or a saddle: retry with smaller steps.
                if step > s / 16.0 {
                    step *= 0.5;
                    continue;
                }
                return self.stuck(x, d, path);
            }
            path.push(y);
            x = y;
            f = fy;
            at_x = (unit(gy), clear_y);
            s = cells * self.spacing_at(x);
            step = (step * 2.0).min(s);
        }
        done(path, TraceStatus::Stuck)
    }

    /// From a point where f ≥ 1 but M was not crossed yet: a ray along the last direction, else
    /// the closest point on M if it is near.
    fn finish(&self, y: DVec3, d: DVec3, mut path: Vec<DVec3>) -> Trace {
        let h = self.spacing_at(y);
        if let Some(hit) = (d != DVec3::ZERO).then(|| self.query.ray_hit(y, d, 4.0 * h)).flatten() {
            path.push(hit.point);
            return Trace { hit: hit.point, path, status: TraceStatus::Reached };
        }
        let cp = self.query.closest_point(y);
        if cp.distance <= 4.0 * h {
            path.push(cp.point);
            return Trace { hit: cp.point, path, status: TraceStatus::Reached };
        }
        Trace { hit: DVec3::splat(f64::NAN), path, status: TraceStatus::Stuck }
    }

    /// Where f stops increasing within two cells of the skin (an under-resolved thin part), the
    /// line is finished along its last direction; elsewhere it is Stuck.
    fn stuck(&self, x: DVec3, d: DVec3, path: Vec<DVec3>) -> Trace {
        if d != DVec3::ZERO && !self.clear_cell(x) && self.query.distance(x) <= 2.0 * self.spacing_at(x) {
            let t = self.finish(x, d, path);
            if t.status == TraceStatus::Reached {
                return t;
            }
            return Trace { status: TraceStatus::Stuck, ..t };
        }
        Trace { hit: DVec3::splat(f64::NAN), path, status: TraceStatus::Stuck }
    }

    /// Follow −∇f from `p` (typically a skin point) down toward the skeleton, until f ≤ `f_stop`
    /// or the line stalls (a saddle, a flat spot, the edge of the domain). Returns the polyline
    /// (#P points, `p` first); a single point when the field gives no direction at `p`.
    /// Used to tell which part of the character a skin point belongs to (its integral line's
    /// way in), e.g. by the cage inflation.
    pub fn trace_down(&self, p: DVec3, f_stop: f64) -> Vec<DVec3> {
        let cells = self.opts.step_cells.clamp(0.05, 2.0);
        let mut path = vec![p];
        let mut x = p;
        let mut f = self.value(p).min(1.0);
        if !f.is_finite() {
            return path;
        }
        let max_steps = (4.0 * self.diag / (cells * self.stats().h_fine)).ceil() as usize + 16;
        let mut step = cells * self.spacing_at(p);
        // the direction at x comes from the probe that reached x
        let mut k1x = self.direction(x);
        for _ in 0..max_steps {
            if f <= f_stop {
                break;
            }
            let Some(k1) = k1x else { break };
            let k2 = self.direction(x - k1 * (0.5 * step)).unwrap_or(k1);
            let d = k2;
            let y = x - d * step;
            let (fy, gy, _) = self.probe(y);
            if !fy.is_finite() {
                break;
            }
            if fy >= f {
                if step > cells * self.spacing_at(x) / 16.0 {
                    step *= 0.5;
                    continue;
                }
                break;
            }
            path.push(y);
            x = y;
            f = fy;
            k1x = unit(gy);
            step = (step * 2.0).min(cells * self.spacing_at(x));
        }
        path
    }

    /// Trace many seeds (#P) in order.
    pub fn trace_all(&self, seeds: &[DVec3]) -> Vec<Trace> {
        seeds.iter().map(|&p| self.trace(p)).collect()
    }
}
