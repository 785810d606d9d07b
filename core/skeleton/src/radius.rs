//! Radius function r(p) (thesis §4.2): the radius of the largest ball centred at p inside the
//! character, i.e. the distance from p to the skin.

use crate::{Skeleton, SkeletonError};
use cagelab_mesh::query::MeshQuery;

/// r at every node (#N): distance from each node to the mesh surface.
pub fn radii(s: &Skeleton, q: &MeshQuery) -> Vec<f64> {
    s.nodes.iter().map(|&p| q.distance(p)).collect()
}

/// The skeleton with `radii` filled from the mesh (replacing any present).
pub fn with_radii(s: &Skeleton, q: &MeshQuery) -> Skeleton {
    Skeleton { radii: Some(radii(s, q)), ..s.clone() }
}

/// Resample a rig's straight bones into polylines with spacing tied to the local radius
/// (issue 6: bending nodes can then sit anywhere along a bone), and fill the radii.
///
/// * `s`: rig (#N joints, #E bones); `q`: the mesh it animates.
/// * `spacing`: piece length as a multiple of the smaller end radius of each bone (e.g. 0.5).
/// * `min_len`: lower bound of the piece length (> 0; guards joints on or outside the skin).
///
/// Errors when a joint is far outside the mesh ([`crate::bounds::check_near_box`]).
pub fn resample_by_radius(s: &Skeleton, q: &MeshQuery, spacing: f64, min_len: f64) -> Result<Skeleton, SkeletonError> {
    let (lo, hi) = q.mesh().bbox();
    crate::bounds::check_near_box(s, lo, hi)?;
    let r0 = radii(s, q);
    // Radius by exact position (the resampler passes bone end positions): a map, not a scan per bone.
    let key = |p: glam::DVec3| p.to_array().map(f64::to_bits);
    let at: std::collections::HashMap<[u64; 3], f64> = s.nodes.iter().zip(&r0).map(|(&p, &r)| (key(p), r)).collect();
    let resampled = crate::resample::resample(s, |a, b| {
        let ra = at.get(&key(a)).copied().unwrap_or(0.0);
        let rb = at.get(&key(b)).copied().unwrap_or(0.0);
        (spacing * ra.min(rb)).max(min_len)
    });
    Ok(with_radii(&resampled, q))
}
