//! Bind timings inside wasm (run by `examples/wasm_bench.mjs` under Node):
//! `cargo build --release --example wasm_bench --target wasm32-unknown-unknown`
//! (add `RUSTFLAGS="-C target-feature=+simd128"` for the SIMD build), then
//! `node core/coords/examples/wasm_bench.mjs <path to wasm_bench.wasm> <shared data dir>`.
//! No bindings: the page-side harness copies positions into linear memory through `alloc`.

use cagelab_coords::{bind_rows_columns, green, mvc, Cage, CoordsKind};
use glam::DVec3;

/// Flat xyz (#P×3) as points.
fn dvec3s(xyz: &[f64]) -> Vec<DVec3> {
    xyz.chunks_exact(3).map(|q| DVec3::new(q[0], q[1], q[2])).collect()
}

/// Allocates `n` bytes (8-aligned) that the caller fills; never freed (bench only).
#[no_mangle]
pub extern "C" fn alloc(n: usize) -> *mut u8 {
    let v = vec![0u64; n.div_ceil(8)];
    Box::leak(v.into_boxed_slice()).as_mut_ptr() as *mut u8
}

/// kind 0: mvc_reference, 1: mvc, 2: green, 4 / 5: mvc / green as the app's workers bind (f32 columns). Returns the sum of all weights (a checksum) or −1 on error.
///
/// # Safety
/// The pointers must point to `np`×3 / `nv`×3 f64 and `nt`×3 u32 values written by the caller.
#[no_mangle]
pub unsafe extern "C" fn bind(kind: u32, pts: *const f64, np: usize, cv: *const f64, nv: usize, tris: *const u32, nt: usize) -> f64 {
    let p = std::slice::from_raw_parts(pts, np * 3);
    let c = std::slice::from_raw_parts(cv, nv * 3);
    let t = std::slice::from_raw_parts(tris, nt * 3);
    let (points, pos) = (dvec3s(p), dvec3s(c));
    let polys: Vec<Vec<u32>> = t.chunks_exact(3).map(|q| q.to_vec()).collect();
    let Ok(cage) = Cage::new(pos, polys) else { return -1.0 };
    // 4 and 5: the app's worker path (f32 columns written tile by tile).
    let columns = |k: CoordsKind| bind_rows_columns(k, &cage, &points, 0..points.len(), &mut |_| {}).map(|w| w.iter().map(|&x| x as f64).collect::<Vec<f64>>());
    let r = match kind {
        0 => mvc::mvc_reference(&cage, &points, &mut |_| {}),
        1 => mvc::mvc(&cage, &points, &mut |_| {}),
        4 => columns(CoordsKind::Mvc),
        5 => columns(CoordsKind::Green),
        _ => green::green(&cage, &points, &mut |_| {}),
    };
    match r {
        Ok(w) => w.iter().sum(),
        Err(_) => -1.0,
    }
}

/// QMVC of the `np` points in the cage of `nv` vertices and `nf` polygons (`sizes[f]` corners each,
/// `idx` their corners in order). Returns the sum of all weights or −1 on error.
///
/// # Safety
/// The pointers must point to `np`×3 / `nv`×3 f64, `nf` u32 sizes and sum(sizes) u32 corners.
#[no_mangle]
pub unsafe extern "C" fn bind_qmvc(pts: *const f64, np: usize, cv: *const f64, nv: usize, idx: *const u32, sizes: *const u32, nf: usize) -> f64 {
    let p = std::slice::from_raw_parts(pts, np * 3);
    let c = std::slice::from_raw_parts(cv, nv * 3);
    let sz = std::slice::from_raw_parts(sizes, nf);
    let corners = std::slice::from_raw_parts(idx, sz.iter().map(|&k| k as usize).sum());
    let (points, pos) = (dvec3s(p), dvec3s(c));
    let mut polys = Vec::with_capacity(nf);
    let mut at = 0;
    for &k in sz {
        polys.push(corners[at..at + k as usize].to_vec());
        at += k as usize;
    }
    let Ok(cage) = Cage::new(pos, polys) else { return -1.0 };
    match cagelab_coords::qmvc::qmvc(&cage, &points, &mut |_| {}) {
        Ok(w) => w.iter().sum(),
        Err(_) => -1.0,
    }
}

/// Runs `frames` full f32 products of a rows×cols random weight matrix; returns a checksum.
/// (The JS side times it.) `mode` 0: full product, 1: delta update of 10 columns.
#[no_mangle]
pub extern "C" fn deform_frames(rows: usize, cols: usize, frames: usize, mode: u32) -> f64 {
    use cagelab_coords::deform::DeformerF32;
    thread_local!(static D: std::cell::RefCell<Option<DeformerF32>> = const { std::cell::RefCell::new(None) });
    D.with(|d| {
        let mut d = d.borrow_mut();
        if d.as_ref().map(|x| (x.rows(), x.cols())) != Some((rows, cols)) {
            let mut s = 1u32;
            let wt: Vec<f32> = (0..rows * cols)
                .map(|_| {
                    s ^= s << 13;
                    s ^= s >> 17;
                    s ^= s << 5;
                    (s as f32 / u32::MAX as f32) / cols as f32
                })
                .collect();
            *d = Some(DeformerF32::from_columns(rows, cols, wt).unwrap());
            return 0.0; // setup call, not timed
        }
        let d = d.as_ref().unwrap();
        let ctrl: Vec<f32> = (0..cols * 3).map(|i| (i as f32 * 0.37).sin()).collect();
        let mut out = vec![0f32; rows * 3];
        let ten: Vec<(u32, [f32; 3])> = (0..10).map(|c| (c * 17 % cols as u32, [0.01f32, 0.0, -0.02])).collect();
        for _ in 0..frames {
            if mode == 0 {
                d.apply(&ctrl, &mut out).unwrap();
            } else {
                d.apply_delta(&ten, &mut out).unwrap();
            }
        }
        out.iter().map(|v| *v as f64).sum()
    })
}
