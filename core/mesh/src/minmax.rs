//! `f64::min` / `f64::max` for hot loops. On wasm32, LLVM has no instruction for IEEE minNum /
//! maxNum (wasm's `f64.min` propagates NaN), so every `f64::min` / `max` (and glam's `DVec3::min` /
//! `max`) becomes a call of libm's `fmin` / `fmax`: 15 % of dinopet's *Auto cage* in V8, mostly in
//! BVH queries. These give the same results (a NaN operand is ignored, the other returned) with a
//! compare and a select, inlined.
//!
//! ```
//! use cagelab_mesh::minmax::{max, min};
//! assert_eq!(min(1.0, f64::NAN), 1.0);
//! assert_eq!(max(f64::NAN, -2.0), -2.0);
//! ```

use glam::DVec3;

/// The smaller of `a` and `b`; a NaN operand is ignored (as `f64::min`).
#[inline(always)]
pub fn min(a: f64, b: f64) -> f64 {
    if b < a || a.is_nan() { b } else { a }
}

/// The larger of `a` and `b`; a NaN operand is ignored (as `f64::max`).
#[inline(always)]
pub fn max(a: f64, b: f64) -> f64 {
    if b > a || a.is_nan() { b } else { a }
}

/// Component-wise [`min`].
#[inline(always)]
pub fn vmin(a: DVec3, b: DVec3) -> DVec3 {
    DVec3::new(min(a.x, b.x), min(a.y, b.y), min(a.z, b.z))
}

/// Component-wise [`max`].
#[inline(always)]
pub fn vmax(a: DVec3, b: DVec3) -> DVec3 {
    DVec3::new(max(a.x, b.x), max(a.y, b.y), max(a.z, b.z))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_max_agree_with_std_on_every_kind_of_value() {
        let vals = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, 1.0, -1.0, 1e-300, -3.5e200, f64::MIN_POSITIVE, 2.0];
        for &a in &vals {
            for &b in &vals {
                let (m, mx) = (min(a, b), max(a, b));
                // == treats ±0 as equal (std leaves the sign of a zero result open); NaN only when both are.
                assert!(m == a.min(b) || (m.is_nan() && a.min(b).is_nan()), "min({a}, {b}) = {m}");
                assert!(mx == a.max(b) || (mx.is_nan() && a.max(b).is_nan()), "max({a}, {b}) = {mx}");
            }
        }
        let (a, b) = (DVec3::new(1.0, -2.0, f64::NAN), DVec3::new(0.5, 3.0, 4.0));
        assert_eq!(vmin(a, b), DVec3::new(0.5, -2.0, 4.0));
        assert_eq!(vmax(a, b), DVec3::new(1.0, 3.0, 4.0));
    }
}
