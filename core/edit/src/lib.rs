//! The app's editing model, in plain Rust (no wasm, no GPU), tested natively. The browser's viewer
//! (core/wasm) holds these and draws them:
//! * [`posing`] — a cage's pose and handle selection, edits of the selection, undo / redo;
//! * [`cage_view`] — the posed cage with its bound weights, deforming the character;
//! * [`skeleton_edit`] — the Skeleton edit tool: picking, drags, edits, undo / redo;
//! * [`skeleton_pose`] — the skeleton drawn posed with the character (same coordinates);
//! * [`history`] — the one snapshot undo / redo both editors use;
//! * [`mesh_payload`], [`field_view`] — draw buffers for a mesh and for a field slice;
//! * [`validity_view`] — the offenders of a validity report drawn red, and where to frame them.

pub mod cage_view;
pub mod field_view;
pub mod history;
pub mod mesh_payload;
pub mod posing;
pub mod skeleton_edit;
pub mod skeleton_pose;
pub mod validity_view;

pub use history::History;
