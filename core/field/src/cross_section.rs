//! Cutting-surface sampling at a skeleton node (thesis §4.1.3): seeds on a circle centred at
//! the node, orthogonal to the local skeleton direction, with radius a fraction of the
//! max-ball radius; each seed is traced to the skin, giving the point set G_p.
//! (Seeding on a circle instead of at p itself avoids the poor lines that start right on S.)

use crate::field::Field;
use crate::options::FieldError;
use crate::trace::Trace;
// The section frame lives in its own module (embed.rs uses it too, without depending on this one).
pub use crate::section_frame::{circle, tangent};
use cagelab_skeleton::Skeleton;

/// G_p at node `node` of `skeleton` (usually [`Field::skeleton`]): `seeds` traces (#seeds) from
/// a circle of radius `radius_frac`·max_ball_radius(p). Thesis values: 0.2 and 20.
pub fn sample(
    field: &Field,
    skeleton: &Skeleton,
    node: usize,
    radius_frac: f64,
    seeds: usize,
) -> Result<Vec<Trace>, FieldError> {
    if node >= skeleton.nodes.len() {
        return Err(FieldError::Argument(format!(
            "node {} does not exist (the skeleton has {} nodes)",
            node + 1,
            skeleton.nodes.len()
        )));
    }
    if !(radius_frac > 0.0 && radius_frac < 1.0) {
        return Err(FieldError::Argument(format!("radius fraction {radius_frac} must be in (0, 1)")));
    }
    if seeds == 0 || seeds > 100_000 {
        return Err(FieldError::Argument(format!("seed count {seeds} must be in 1..100000")));
    }
    let p = skeleton.nodes[node];
    let r = radius_frac * field.max_ball_radius(p);
    let pts = circle(p, tangent(skeleton, node), r, seeds);
    Ok(field.trace_all(&pts))
}
