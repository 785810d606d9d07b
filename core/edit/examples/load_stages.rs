//! Times the stages of loading a mesh for display (what the worker does), natively:
//! `cargo run --release -p cagelab-edit --example load_stages -- MESH`.
use std::time::Instant;

fn main() {
    let path = std::env::args().nth(1).expect("usage: load_stages MESH");
    let bytes = std::fs::read(&path).expect("read");
    let t = Instant::now();
    let mesh = cagelab_mesh::io::read_bytes(&bytes, &path).expect("parse");
    let parse = t.elapsed();
    let t = Instant::now();
    let topo = cagelab_mesh::topology::analyze(&mesh);
    let analyze = t.elapsed();
    let t = Instant::now();
    let p = cagelab_edit::mesh_payload::MeshPayload::new(&mesh);
    let payload = t.elapsed();
    println!(
        "{path}: {} faces; parse {:.1} ms, topology {:.1} ms, draw buffers {:.1} ms ({} edges)",
        topo.faces,
        parse.as_secs_f64() * 1e3,
        analyze.as_secs_f64() * 1e3,
        payload.as_secs_f64() * 1e3,
        p.edges.len() / 2
    );
}
