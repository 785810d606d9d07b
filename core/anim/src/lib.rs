//! The CageLab animator (thesis §5.3.5) without the UI: keyframes are cage poses at times.
//!
//! * [`animation`] — K keyframes: times (s) and #C offsets from the rest cage each.
//! * [`anim_text`] — CageLab's animation text format (`k <t>` lines, then `c <i> dx dy dz`).
//! * [`interp`] — the pose at any time: linear (CageLab) or Catmull-Rom (C1 cubic Hermite).
//! * [`bake`] — the deformed character at every keyframe (reuses `cagelab_coords::deform`).
//! * [`gltf_export`] — a `.glb` with the keyframes as morph targets and a weights animation.
//! * [`frames`] — one OBJ / PLY file per keyframe for the character and the cage.

pub mod anim_text;
pub mod animation;
pub mod bake;
pub mod error;
pub mod export;
pub mod frames;
pub mod gltf_export;
pub mod interp;

pub use animation::Animation;
pub use error::AnimError;
pub use interp::Interpolation;
pub use glam::DVec3;
