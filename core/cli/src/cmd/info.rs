//! `cagelab info MESH`: the facts the viewer's panel shows.

use crate::args::Args;
use cagelab_mesh::{io, topology};

pub fn run(a: Args) -> Result<(), String> {
    let path = a.pos(0, "MESH")?;
    let t0 = std::time::Instant::now();
    let mesh = io::read_path(path).map_err(|e| e.to_string())?;
    let ms = t0.elapsed().as_secs_f64() * 1e3;
    let t = topology::analyze(&mesh);
    let (lo, hi) = mesh.bbox();
    let yn = |b: bool| if b { "yes" } else { "no" };
    println!("file        {path}");
    println!("vertices    {}", t.vertices);
    println!("faces       {}", t.faces);
    println!("edges       {}", t.edges);
    println!("bbox min    {:.6} {:.6} {:.6}", lo.x, lo.y, lo.z);
    println!("bbox max    {:.6} {:.6} {:.6}", hi.x, hi.y, hi.z);
    println!("bbox size   {:.6} {:.6} {:.6}", hi.x - lo.x, hi.y - lo.y, hi.z - lo.z);
    println!("closed      {}", yn(t.closed));
    println!("manifold    {}", yn(t.manifold));
    println!("oriented    {}", yn(t.oriented));
    println!("components  {}", t.components);
    match t.genus {
        Some(g) => println!("genus       {g}"),
        None => println!("genus       n/a (open or non-manifold)"),
    }
    println!("volume      {:.6}", mesh.signed_volume());
    println!("load time   {ms:.1} ms");
    for w in t.warnings() {
        println!("warning     {w}");
    }
    Ok(())
}
