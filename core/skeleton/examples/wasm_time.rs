//! Timing the automatic skeleton in a browser engine: build with
//! `cargo build --release -p cagelab-skeleton --example wasm_time --target wasm32-unknown-unknown`
//! and run `node core/skeleton/examples/wasm_time.mjs <wasm> <mesh.obj>…` (V8, as in Chrome).
//! Exports: `alloc(n) -> ptr`, `load(ptr, n) -> faces` (OBJ bytes), `skeleton(res) -> nodes`,
//! `skeleton_voxel_only(res) -> nodes` (without the issue-12 steps: protrusion pruning and tip
//! reaching off, for before/after timing), `skeleton_no_refine(res) -> nodes` (without the finer
//! grids on thin parts, `auto::refine`), `leaves() -> leaves of the last skeleton`.

use cagelab_skeleton::{auto, branches, Skeleton};
use std::cell::RefCell;

thread_local! {
    static MESH: RefCell<Option<cagelab_mesh::TriMesh>> = const { RefCell::new(None) };
    static LAST: RefCell<Option<Skeleton>> = const { RefCell::new(None) };
}

#[no_mangle]
pub extern "C" fn alloc(n: usize) -> *mut u8 {
    let mut v = Vec::<u8>::with_capacity(n);
    let p = v.as_mut_ptr();
    std::mem::forget(v);
    p
}

/// # Safety
/// `ptr` must come from [`alloc`] with at least `n` initialised bytes.
#[no_mangle]
pub unsafe extern "C" fn load(ptr: *mut u8, n: usize) -> i32 {
    let bytes = unsafe { std::slice::from_raw_parts(ptr, n) };
    match cagelab_mesh::io::read_bytes(bytes, "mesh.obj") {
        Ok(m) => {
            let f = m.num_faces() as i32;
            MESH.with(|c| *c.borrow_mut() = Some(m));
            f
        }
        Err(_) => -1,
    }
}

#[no_mangle]
pub extern "C" fn skeleton(res: usize) -> i32 {
    run(auto::AutoOptions { resolution: res, ..Default::default() })
}

#[no_mangle]
pub extern "C" fn skeleton_voxel_only(res: usize) -> i32 {
    run(auto::AutoOptions { resolution: res, protrude: 0.0, reach_tips: false, refine: false, ..Default::default() })
}

#[no_mangle]
pub extern "C" fn skeleton_no_refine(res: usize) -> i32 {
    run(auto::AutoOptions { resolution: res, refine: false, ..Default::default() })
}

fn run(opts: auto::AutoOptions) -> i32 {
    MESH.with(|c| {
        let c = c.borrow();
        let Some(m) = c.as_ref() else { return -1 };
        match auto::skeletonize(m, &opts, &mut |_| {}) {
            Ok(s) => {
                let n = s.nodes.len() as i32;
                LAST.with(|l| *l.borrow_mut() = Some(s));
                n
            }
            Err(_) => -2,
        }
    })
}

#[no_mangle]
pub extern "C" fn leaves() -> i32 {
    LAST.with(|l| l.borrow().as_ref().map(|s| branches::node_kinds(s).0 as i32).unwrap_or(-1))
}
