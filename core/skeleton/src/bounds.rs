//! Is a skeleton anywhere near its character? A node far outside the mesh's box means a file for
//! another model, other units, or a hostile file; refusing it early keeps every later step
//! (resampling bones into pieces, radii, bending nodes) proportional to the character.

use crate::{Skeleton, SkeletonError};
use glam::DVec3;

/// Check that every node of `s` lies within one box diagonal of the box `lo`..`hi` (the
/// character's bounding box, #3 each). Errors name the first node outside that margin.
pub fn check_near_box(s: &Skeleton, lo: DVec3, hi: DVec3) -> Result<(), SkeletonError> {
    let diag = (hi - lo).length();
    for (i, &p) in s.nodes.iter().enumerate() {
        // Distance from p to the box (0 inside).
        let d = (lo - p).max(p - hi).max(DVec3::ZERO).length();
        // NaN-safe: a NaN distance (huge coordinates) is "far" too.
        if d.is_nan() || d > diag {
            return Err(SkeletonError::Invalid(format!(
                "node {} at ({:.4e}, {:.4e}, {:.4e}) is far outside the character ({:.3e} from its bounding box, \
                 whose diagonal is {:.3e}): the skeleton belongs to another model or uses other units",
                i + 1,
                p.x,
                p.y,
                p.z,
                d,
                diag
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn margin_is_one_diagonal() {
        let (lo, hi) = (DVec3::ZERO, DVec3::new(3.0, 4.0, 0.0)); // diagonal 5
        let s = |p: DVec3| Skeleton::new(vec![DVec3::ONE, p], vec![[0, 1]]);
        assert!(check_near_box(&s(DVec3::new(8.0, 4.0, 0.0)), lo, hi).is_ok()); // 5 from the box
        let e = check_near_box(&s(DVec3::new(8.1, 4.0, 0.0)), lo, hi).unwrap_err().to_string();
        assert!(e.contains("node 2") && e.contains("far outside"), "{e}");
        assert!(check_near_box(&s(DVec3::new(1.0, 1.0, -5.01)), lo, hi).is_err());
    }
}
