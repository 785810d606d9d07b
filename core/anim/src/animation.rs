//! An animation: K keyframes, each a cage pose stored as offsets from the rest cage (as CageLab saves it).
//!
//! Invariants (checked by [`Animation::new`]): K ≥ 1; every time finite and ≥ 0; times strictly
//! increasing (keys given out of order are sorted, stably; two keys at the same time are refused);
//! every keyframe has the same number of finite offsets.

use crate::AnimError;
use glam::DVec3;

#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    /// K keyframe times in seconds, strictly increasing.
    pub times: Vec<f64>,
    /// K × #C offsets from the rest cage vertices.
    pub offsets: Vec<Vec<DVec3>>,
}

impl Animation {
    /// Validate and sort by time. `times`: K; `offsets`: K × #C.
    pub fn new(times: Vec<f64>, offsets: Vec<Vec<DVec3>>) -> Result<Animation, AnimError> {
        if times.is_empty() {
            return Err(AnimError::invalid("the animation has no keyframes"));
        }
        if times.len() != offsets.len() {
            return Err(AnimError::invalid(format!(
                "the animation has {} keyframe times but {} keyframe poses",
                times.len(),
                offsets.len()
            )));
        }
        for (k, &t) in times.iter().enumerate() {
            if !t.is_finite() {
                return Err(AnimError::invalid(format!("keyframe {k} has a time that is not a finite number")));
            }
            if t < 0.0 {
                return Err(AnimError::invalid(format!("keyframe {k} has a negative time ({t} s)")));
            }
        }
        let n = offsets[0].len();
        for (k, o) in offsets.iter().enumerate() {
            if o.len() != n {
                return Err(AnimError::invalid(format!(
                    "keyframe {k} has {} cage vertices but keyframe 0 has {n}",
                    o.len()
                )));
            }
            if let Some(i) = o.iter().position(|d| !d.is_finite()) {
                return Err(AnimError::invalid(format!(
                    "keyframe {k}, cage vertex {i} has an offset that is not a finite number"
                )));
            }
        }
        let mut order: Vec<usize> = (0..times.len()).collect();
        order.sort_by(|&a, &b| times[a].total_cmp(&times[b])); // stable: equal times keep file order
        for w in order.windows(2) {
            if times[w[0]] == times[w[1]] {
                return Err(AnimError::invalid(format!(
                    "keyframes {} and {} have the same time ({} s); each keyframe needs its own time",
                    w[0].min(w[1]),
                    w[0].max(w[1]),
                    times[w[0]]
                )));
            }
        }
        let mut offsets: Vec<Option<Vec<DVec3>>> = offsets.into_iter().map(Some).collect();
        Ok(Animation {
            times: order.iter().map(|&k| times[k]).collect(),
            offsets: order.iter().map(|&k| offsets[k].take().unwrap_or_default()).collect(),
        })
    }

    /// From absolute poses (K × #C) and the rest cage (#C): offsets = pose − rest.
    pub fn from_poses(times: Vec<f64>, poses: &[Vec<DVec3>], rest: &[DVec3]) -> Result<Animation, AnimError> {
        let mut offsets = Vec::with_capacity(poses.len());
        for p in poses {
            check_count(p.len(), rest.len())?;
            offsets.push(p.iter().zip(rest).map(|(p, r)| *p - *r).collect());
        }
        Animation::new(times, offsets)
    }

    /// Number of keyframes K.
    pub fn num_keys(&self) -> usize {
        self.times.len()
    }

    /// Cage vertices per keyframe #C.
    pub fn num_vertices(&self) -> usize {
        self.offsets.first().map_or(0, |o| o.len())
    }

    /// Absolute poses K × #C: rest (#C) + offsets. Errors if the rest cage has another vertex count.
    pub fn poses(&self, rest: &[DVec3]) -> Result<Vec<Vec<DVec3>>, AnimError> {
        check_count(self.num_vertices(), rest.len())?;
        Ok(self.offsets.iter().map(|o| o.iter().zip(rest).map(|(d, r)| *r + *d).collect()).collect())
    }
}

/// The message CageLab users see when an animation does not fit the cage.
pub fn vertex_count_error(animation: usize, cage: usize) -> AnimError {
    AnimError::invalid(format!(
        "the animation has {animation} vertices per keyframe but the cage has {cage}"
    ))
}

fn check_count(found: usize, cage: usize) -> Result<(), AnimError> {
    if found != cage {
        return Err(vertex_count_error(found, cage));
    }
    Ok(())
}

/// Flat K×C×3 numbers to K × #C points. Errors if the length is not K·C·3.
pub fn unflatten(flat: &[f64], keys: usize, c: usize) -> Result<Vec<Vec<DVec3>>, AnimError> {
    if keys.checked_mul(c).and_then(|n| n.checked_mul(3)) != Some(flat.len()) {
        return Err(AnimError::invalid(format!(
            "the keyframe poses hold {} numbers but {keys} keyframes × {c} cage vertices × 3 = {} are needed",
            flat.len(),
            keys.saturating_mul(c).saturating_mul(3)
        )));
    }
    if c == 0 {
        return Ok(vec![Vec::new(); keys]);
    }
    Ok(flat
        .chunks_exact(3 * c)
        .map(|k| k.chunks_exact(3).map(|v| DVec3::new(v[0], v[1], v[2])).collect())
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64) -> Vec<DVec3> {
        vec![DVec3::splat(x); 2]
    }

    #[test]
    fn sorts_stably_and_refuses_duplicates() {
        let a = Animation::new(vec![2.0, 0.0, 1.0], vec![v(2.0), v(0.0), v(1.0)]).unwrap();
        assert_eq!(a.times, vec![0.0, 1.0, 2.0]);
        assert_eq!(a.offsets, vec![v(0.0), v(1.0), v(2.0)]);
        let e = Animation::new(vec![1.0, 0.0, 1.0], vec![v(0.0), v(1.0), v(2.0)]).unwrap_err();
        assert!(e.to_string().contains("Keyframes 0 and 2 have the same time"), "{e}");
    }

    #[test]
    fn refuses_bad_times_and_counts() {
        assert!(Animation::new(vec![], vec![]).is_err());
        assert!(Animation::new(vec![f64::NAN], vec![v(0.0)]).is_err());
        assert!(Animation::new(vec![-1.0], vec![v(0.0)]).is_err());
        assert!(Animation::new(vec![0.0, 1.0], vec![v(0.0), vec![DVec3::ZERO]]).is_err());
        assert!(Animation::new(vec![0.0], vec![vec![DVec3::new(f64::INFINITY, 0.0, 0.0)]]).is_err());
    }

    #[test]
    fn poses_and_offsets_are_inverse() {
        let rest = vec![DVec3::new(1.0, 2.0, 3.0), DVec3::new(-1.0, 0.5, 0.0)];
        let poses = vec![vec![DVec3::ZERO, DVec3::ONE], vec![DVec3::X, DVec3::Y]];
        let a = Animation::from_poses(vec![0.0, 0.5], &poses, &rest).unwrap();
        assert_eq!(a.offsets[0][0], -rest[0]);
        let back = a.poses(&rest).unwrap();
        for (p, q) in back.iter().flatten().zip(poses.iter().flatten()) {
            assert!((*p - *q).length() < 1e-15);
        }
        let e = a.poses(&rest[..1]).unwrap_err();
        assert_eq!(e.to_string(), "The animation has 2 vertices per keyframe but the cage has 1.");
    }

    #[test]
    fn unflatten_checks_length() {
        assert!(unflatten(&[0.0; 5], 1, 2).is_err());
        let p = unflatten(&[0., 1., 2., 3., 4., 5.], 2, 1).unwrap();
        assert_eq!(p, vec![vec![DVec3::new(0., 1., 2.)], vec![DVec3::new(3., 4., 5.)]]);
    }
}
