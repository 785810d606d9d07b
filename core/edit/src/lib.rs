//! The app's editing model, in plain Rust (no wasm, no GPU), tested natively. The browser's viewer
//! (core/wasm) draws what they compute; the app (web/src/app) keeps the state and the one undo history:
//! * [`posing`] — a cage's pose and handle selection, edits of the selection (undo is the app's);
//! * [`cage_view`] — the posed cage with its bound weights, deforming the character;
//! * [`skeleton_edit`] — the Skeleton edit tool as pure functions: picking, drags, edits (the
//!   app keeps the document and its undo history);
//! * [`skeleton_draw`] — draw buffers of a skeleton document, its selection and hover;
//! * [`skeleton_pose`] — the skeleton drawn posed with the character (same coordinates);
//! * [`mesh_payload`], [`field_view`] — draw buffers for a mesh and for a field slice;
//! * [`validity_view`] — the offenders of a validity report drawn red, and where to frame them.

pub mod cage_view;
pub mod field_view;
pub mod mesh_payload;
pub mod posing;
pub mod skeleton_draw;
pub mod skeleton_edit;
pub mod skeleton_pose;
pub mod validity_view;
