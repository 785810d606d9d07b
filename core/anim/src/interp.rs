//! The cage pose at any time from the keyframes.
//!
//! * Linear — CageLab's: straight blend between the two keys around t.
//! * Catmull-Rom — cubic Hermite on non-uniform times, per-second tangents
//!   m_k = (p_{k+1} − p_{k−1}) / (t_{k+1} − t_{k−1}), one-sided (p_1 − p_0)/(t_1 − t_0) and
//!   (p_{K−1} − p_{K−2})/(t_{K−1} − t_{K−2}) at the ends. C1, passes through the keys, and reproduces a
//!   motion that is linear in time exactly. The glTF export writes exactly these tangents, so a glTF
//!   player shows the same curve.
//!
//! Outside [t_0, t_{K−1}] the pose is clamped to the first / last key.

use crate::AnimError;
use glam::DVec3;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    Linear,
    CatmullRom,
}

impl Interpolation {
    /// `linear` | `smooth` | `catmull-rom` (case-insensitive).
    pub fn parse(s: &str) -> Option<Interpolation> {
        match s.to_ascii_lowercase().as_str() {
            "linear" => Some(Interpolation::Linear),
            "smooth" | "catmull-rom" | "catmullrom" => Some(Interpolation::CatmullRom),
            _ => None,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Interpolation::Linear => "linear",
            Interpolation::CatmullRom => "smooth (Catmull-Rom)",
        }
    }
}

/// The tangent at key k as a combination of key values: m_k = Σ c_j p_j over the two returned
/// (key, coefficient) pairs (per second). K = 1 gives zero coefficients.
pub fn tangent_coefficients(times: &[f64], k: usize) -> [(usize, f64); 2] {
    let n = times.len();
    if n < 2 {
        return [(0, 0.0), (0, 0.0)];
    }
    let (a, b) = if k == 0 { (0, 1) } else if k + 1 >= n { (n - 2, n - 1) } else { (k - 1, k + 1) };
    let c = 1.0 / (times[b] - times[a]);
    [(a, -c), (b, c)]
}

/// The segment around t (k with t_k ≤ t ≤ t_{k+1}) and the local parameter u ∈ [0, 1]; clamped
/// outside the key range (NaN counts as before the first key).
pub fn locate(times: &[f64], t: f64) -> (usize, f64) {
    let n = times.len();
    if n < 2 || t.is_nan() || t <= times[0] {
        return (0, 0.0);
    }
    if t >= times[n - 1] {
        return (n - 2, 1.0);
    }
    let k = times.partition_point(|&x| x <= t) - 1;
    (k, (t - times[k]) / (times[k + 1] - times[k]))
}

/// The interpolated values at t. `times`: K strictly increasing; `poses`: K × #C (every key the same
/// length). Returns #C. Errors on empty input, mismatched counts, or times not strictly increasing.
pub fn sample(times: &[f64], poses: &[Vec<DVec3>], t: f64, interp: Interpolation) -> Result<Vec<DVec3>, AnimError> {
    check(times, poses.len())?;
    let c = poses[0].len();
    if let Some(k) = poses.iter().position(|p| p.len() != c) {
        return Err(AnimError::invalid(format!("keyframe {k} has {} cage vertices but keyframe 0 has {c}", poses[k].len())));
    }
    let mut out = vec![DVec3::ZERO; c];
    blend(times, t, interp, |key, w| {
        for (o, p) in out.iter_mut().zip(&poses[key]) {
            *o += *p * w;
        }
    });
    Ok(out)
}

/// [`sample`] on flat data: `poses_flat` K×C×3 (key-major, then vertex, then xyz). Returns C×3.
pub fn sample_flat(times: &[f64], poses_flat: &[f64], c: usize, t: f64, interp: Interpolation) -> Result<Vec<f64>, AnimError> {
    check(times, times.len())?;
    let stride = c.checked_mul(3).ok_or_else(|| AnimError::invalid("too many cage vertices"))?;
    if times.len().checked_mul(stride) != Some(poses_flat.len()) {
        return Err(AnimError::invalid(format!(
            "the keyframe poses hold {} numbers but {} keyframes × {c} cage vertices × 3 = {} are needed",
            poses_flat.len(),
            times.len(),
            times.len().saturating_mul(stride)
        )));
    }
    let mut out = vec![0.0; stride];
    blend(times, t, interp, |key, w| {
        for (o, p) in out.iter_mut().zip(&poses_flat[key * stride..(key + 1) * stride]) {
            *o += *p * w;
        }
    });
    Ok(out)
}

/// Calls `add(key, weight)` for the keys whose weighted sum is the value at t (weights sum to 1).
fn blend(times: &[f64], t: f64, interp: Interpolation, mut add: impl FnMut(usize, f64)) {
    if times.len() == 1 {
        add(0, 1.0);
        return;
    }
    let (k, u) = locate(times, t);
    match interp {
        Interpolation::Linear => {
            add(k, 1.0 - u);
            add(k + 1, u);
        }
        Interpolation::CatmullRom => {
            let h = times[k + 1] - times[k];
            let (u2, u3) = (u * u, u * u * u);
            let h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
            let h10 = u3 - 2.0 * u2 + u;
            let h01 = -2.0 * u3 + 3.0 * u2;
            let h11 = u3 - u2;
            add(k, h00);
            add(k + 1, h01);
            for (j, c) in tangent_coefficients(times, k) {
                add(j, h * h10 * c);
            }
            for (j, c) in tangent_coefficients(times, k + 1) {
                add(j, h * h11 * c);
            }
        }
    }
}

fn check(times: &[f64], keys: usize) -> Result<(), AnimError> {
    if times.is_empty() {
        return Err(AnimError::invalid("the animation has no keyframes"));
    }
    if keys != times.len() {
        return Err(AnimError::invalid(format!("the animation has {} keyframe times but {keys} keyframe poses", times.len())));
    }
    if let Some(k) = times.windows(2).position(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) || !w[0].is_finite() || !w[1].is_finite()) {
        return Err(AnimError::invalid(format!(
            "keyframe times must be finite and strictly increasing (keyframe {} at {} s, keyframe {} at {} s)",
            k,
            times[k],
            k + 1,
            times[k + 1]
        )));
    }
    if !times[0].is_finite() {
        return Err(AnimError::invalid("keyframe times must be finite numbers"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALL: [Interpolation; 2] = [Interpolation::Linear, Interpolation::CatmullRom];

    fn keys() -> (Vec<f64>, Vec<Vec<DVec3>>) {
        let times: Vec<f64> = vec![0.0, 0.4, 1.5, 2.0, 3.7];
        let poses = times
            .iter()
            .enumerate()
            .map(|(k, &t)| vec![DVec3::new(t.sin(), (k as f64).powi(2), -t), DVec3::new(1.0, k as f64 * 0.3, t * t)])
            .collect();
        (times, poses)
    }

    #[test]
    fn passes_through_keys_and_clamps() {
        let (times, poses) = keys();
        for i in ALL {
            for (k, &t) in times.iter().enumerate() {
                let p = sample(&times, &poses, t, i).unwrap();
                for (a, b) in p.iter().zip(&poses[k]) {
                    assert!((*a - *b).length() < 1e-12, "{i:?} key {k}");
                }
            }
            assert_eq!(sample(&times, &poses, -5.0, i).unwrap(), poses[0]);
            assert_eq!(sample(&times, &poses, f64::NAN, i).unwrap(), poses[0]);
            let last = sample(&times, &poses, 99.0, i).unwrap();
            for (a, b) in last.iter().zip(&poses[4]) {
                assert!((*a - *b).length() < 1e-12);
            }
        }
    }

    #[test]
    fn linear_midpoint() {
        let (times, poses) = keys();
        let p = sample(&times, &poses, 0.95, Interpolation::Linear).unwrap();
        for (j, q) in p.iter().enumerate() {
            assert!((*q - (poses[1][j] + poses[2][j]) * 0.5).length() < 1e-12);
        }
    }

    #[test]
    fn catmull_rom_is_c1_with_the_documented_tangents() {
        let (times, poses) = keys();
        let f = |t: f64| sample(&times, &poses, t, Interpolation::CatmullRom).unwrap();
        let e = 1e-6;
        for k in 1..times.len() - 1 {
            let t = times[k];
            let left: Vec<DVec3> = f(t).iter().zip(f(t - e)).map(|(a, b)| (*a - b) / e).collect();
            let right: Vec<DVec3> = f(t + e).iter().zip(f(t)).map(|(a, b)| (*a - b) / e).collect();
            for j in 0..2 {
                let m = (poses[k + 1][j] - poses[k - 1][j]) / (times[k + 1] - times[k - 1]);
                assert!((left[j] - m).length() < 1e-4, "left derivative at key {k}");
                assert!((right[j] - m).length() < 1e-4, "right derivative at key {k}");
            }
        }
        // One-sided at the ends.
        let d0 = (f(e)[0] - f(0.0)[0]) / e;
        assert!((d0 - (poses[1][0] - poses[0][0]) / 0.4).length() < 1e-4);
    }

    #[test]
    fn catmull_rom_reproduces_linear_motion() {
        let times = vec![0.0, 0.3, 1.0, 2.5, 2.6];
        let a = DVec3::new(1.0, -2.0, 0.5);
        let b = DVec3::new(0.25, 3.0, -1.0);
        let poses: Vec<Vec<DVec3>> = times.iter().map(|&t| vec![a + b * t]).collect();
        for s in 0..=100 {
            let t = -0.1 + 2.8 * s as f64 / 100.0;
            let p = sample(&times, &poses, t, Interpolation::CatmullRom).unwrap()[0];
            let tc = t.clamp(0.0, 2.6);
            assert!((p - (a + b * tc)).length() < 1e-12, "t = {t}");
        }
    }

    #[test]
    fn flat_matches_and_errors_are_clear() {
        let (times, poses) = keys();
        let flat: Vec<f64> = poses.iter().flatten().flat_map(|p| p.to_array()).collect();
        for i in ALL {
            let a = sample(&times, &poses, 1.7, i).unwrap();
            let b = sample_flat(&times, &flat, 2, 1.7, i).unwrap();
            for (p, q) in a.iter().flat_map(|p| p.to_array()).zip(b) {
                assert_eq!(p, q);
            }
        }
        assert!(sample_flat(&times, &flat[1..], 2, 0.0, Interpolation::Linear).is_err());
        assert!(sample_flat(&[], &[], 2, 0.0, Interpolation::Linear).is_err());
        assert!(sample_flat(&[1.0, 1.0], &[0.0; 6], 1, 0.0, Interpolation::Linear).is_err());
        assert_eq!(sample_flat(&[1.0], &[1.0, 2.0, 3.0], 1, 0.0, Interpolation::CatmullRom).unwrap(), vec![1.0, 2.0, 3.0]);
        assert_eq!(Interpolation::parse("Smooth"), Some(Interpolation::CatmullRom));
        assert_eq!(Interpolation::parse("cubic"), None);
    }
}
