//! Timing the base complex in a browser engine: build with
//! `cargo build --release -p cagelab-cage --example cage_wasm_time --target wasm32-unknown-unknown`
//! and run `node core/cage/examples/cage_wasm_time.mjs <wasm> <mesh.obj>…` (V8, as in Chrome).
//! Exports: `alloc(n) -> ptr`, `load(ptr, n) -> faces` (OBJ bytes), `setup() -> bending nodes`
//! (automatic skeleton, suggestion, field: not timed), `base(sides) -> cage vertices` (< 0 on
//! error), `faces() -> faces of the last cage`, `field() -> unknowns` (the field again, for timing
//! it), `auto() -> cage vertices` (*Auto cage* end to end on the loaded mesh; < 0 when INVALID).

use cagelab_cage::{base_complex, BaseComplex, BaseOptions};
use cagelab_field::{Field, FieldOptions};
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::TriMesh;
use cagelab_skeleton::bending::{self, BendingNode};
use cagelab_skeleton::{auto, Skeleton};
use std::cell::RefCell;

type Setup = (TriMesh, Skeleton, Vec<BendingNode>, Field);

thread_local! {
    static MESH: RefCell<Option<TriMesh>> = const { RefCell::new(None) };
    static SETUP: RefCell<Option<Setup>> = const { RefCell::new(None) };
    static LAST: RefCell<Option<BaseComplex>> = const { RefCell::new(None) };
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
pub extern "C" fn setup() -> i32 {
    let Some(mesh) = MESH.with(|c| c.borrow_mut().take()) else { return -1 };
    let q = MeshQuery::new(&mesh);
    let Ok(s) = auto::skeletonize_with(&mesh, &q, &auto::AutoOptions::default(), &mut |_| {}) else { return -2 };
    let Ok(bn) = bending::suggest_inside(&s, &q, &bending::SuggestOptions::default()) else { return -3 };
    let Ok(field) = Field::build(&mesh, &s, &FieldOptions::default(), &mut |_| {}) else { return -4 };
    let k = bn.len() as i32;
    SETUP.with(|c| *c.borrow_mut() = Some((mesh, s, bn, field)));
    k
}

#[no_mangle]
pub extern "C" fn base(sides: usize) -> i32 {
    SETUP.with(|c| {
        let c = c.borrow();
        let Some((mesh, s, bn, field)) = c.as_ref() else { return -1 };
        let opts = BaseOptions { sides, ..Default::default() };
        match base_complex(mesh, s, field, bn, &opts, &mut |_, _| {}) {
            Ok(bc) => {
                let v = bc.cage.num_vertices() as i32;
                LAST.with(|l| *l.borrow_mut() = Some(bc));
                v
            }
            Err(_) => -2,
        }
    })
}

#[no_mangle]
pub extern "C" fn faces() -> i32 {
    LAST.with(|l| l.borrow().as_ref().map(|b| b.cage.polygons.len() as i32).unwrap_or(-1))
}

#[no_mangle]
pub extern "C" fn field() -> i32 {
    SETUP.with(|c| {
        let c = c.borrow();
        let Some((mesh, s, _, _)) = c.as_ref() else { return -1 };
        match Field::build(mesh, s, &FieldOptions::default(), &mut |_| {}) {
            Ok(f) => (f.stats().unknowns + f.stats().patch_unknowns) as i32,
            Err(_) => -2,
        }
    })
}

#[no_mangle]
pub extern "C" fn auto() -> i32 {
    use cagelab_cage::pipeline::{auto_cage, AutoOptions};
    SETUP.with(|c| {
        let c = c.borrow();
        let Some((mesh, ..)) = c.as_ref() else { return i32::MIN };
        match auto_cage(mesh, &AutoOptions::default(), &mut |_, _| {}, &|| false) {
            Ok(a) if a.report.valid => a.cage.num_vertices() as i32,
            Ok(a) => -(a.cage.num_vertices() as i32),
            Err(_) => i32::MIN,
        }
    })
}
