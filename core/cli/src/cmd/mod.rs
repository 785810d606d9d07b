//! One module per subcommand.

pub mod info;
pub mod skeleton;
pub mod bending;
pub mod weights;
pub mod deform;
pub mod trace;
pub mod section;
pub mod export_gltf;
pub mod anim_frames;
pub mod cage;
pub mod table;
pub mod validate;
