//! Write a shared mesh subdivided k times (midpoint, 4^k × the faces, the same surface): the
//! large inputs of the proxy measurements. `cargo run --release -p cagelab-cage --example
//! subdivide -- IN.obj K OUT.obj`
fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let [inp, k, out] = &a[..] else {
        eprintln!("usage: subdivide IN K OUT.obj");
        std::process::exit(2)
    };
    let mut mesh = cagelab_mesh::io::read_path(inp).unwrap_or_else(|e| panic!("{inp}: {e}"));
    for _ in 0..k.parse::<usize>().expect("K: a number") {
        mesh = cagelab_testkit::subdivide(&mesh);
    }
    std::fs::write(out, cagelab_mesh::io::obj::write(&mesh)).expect("write");
    println!("{out}: {} vertices, {} faces", mesh.num_vertices(), mesh.num_faces());
}
