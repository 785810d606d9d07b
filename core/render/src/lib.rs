//! CageLab renderer: a turntable [`camera::Camera`] (plain math, tested natively) and, on wasm32,
//! the wgpu [`gpu::Gpu`] that draws what it is given into the page's canvas (WebGPU when the
//! browser has it, WebGL2 otherwise). The renderer owns GPU buffers only: the model lives elsewhere.

pub mod adjacency;
pub mod camera;
pub mod camera_move;
pub mod style;

#[cfg(target_arch = "wasm32")]
pub mod deform_gpu;
#[cfg(target_arch = "wasm32")]
pub mod gpu;
#[cfg(target_arch = "wasm32")]
mod gpu_deform;

pub use camera::Camera;
pub use style::{Shading, Style};
