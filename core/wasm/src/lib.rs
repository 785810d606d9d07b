//! wasm-bindgen bindings for the browser. One module serves both sides:
//! * [`viewer`] — main thread: camera + wgpu renderer on the page's canvas;
//! * [`worker`] — Web Worker: parsing and every heavy geometry computation.
//!
//! Glue only: the model code lives in plain crates (`cagelab-edit` for posing, skeleton editing and
//! the cage view; `cagelab-anim` for exports), tested natively.
//!
//! Panics: the hook stores the panic message; JS reads it with `last_panic()` after catching
//! the trap, shows it, and (in the worker) restarts the instance.

#[cfg(target_arch = "wasm32")]
mod panic;
#[cfg(target_arch = "wasm32")]
pub mod viewer;
#[cfg(target_arch = "wasm32")]
pub mod worker;
#[cfg(target_arch = "wasm32")]
pub mod bind_rows;
#[cfg(target_arch = "wasm32")]
mod cage_arg;
#[cfg(target_arch = "wasm32")]
pub mod results;
#[cfg(target_arch = "wasm32")]
pub mod reports;
#[cfg(target_arch = "wasm32")]
pub mod cage_gen;
#[cfg(target_arch = "wasm32")]
pub mod cage_valid;
#[cfg(target_arch = "wasm32")]
pub mod anim;
#[cfg(target_arch = "wasm32")]
pub mod camera;
#[cfg(target_arch = "wasm32")]
pub mod pose_edit;
#[cfg(target_arch = "wasm32")]
pub mod skeleton_edit;
