//! `cagelab skeleton MESH -o OUT.{skel,cg,tgf} [--resolution N] [--prune S]`: automatic curve
//! skeleton of a closed mesh, with radii (kept in .skel).

use crate::args::Args;
use cagelab_skeleton::{auto, branches, io};

pub fn run(a: Args) -> Result<(), String> {
    let path = a.pos(0, "MESH")?;
    let out = a.out()?;
    let d = auto::AutoOptions::default();
    let opts = auto::AutoOptions {
        resolution: a.num("--resolution", d.resolution)?,
        prune: a.num("--prune", d.prune)?,
        ..d
    };
    // check the output name before the work
    io::write_str(&cagelab_skeleton::Skeleton::default(), out).map_err(|e| e.to_string())?;
    let mesh = cagelab_mesh::io::read_path(path).map_err(|e| e.to_string())?;
    let t0 = std::time::Instant::now();
    let s = auto::skeletonize(&mesh, &opts, &mut |_| {}).map_err(|e| e.to_string())?;
    let ms = t0.elapsed().as_secs_f64() * 1e3;
    io::write_path(&s, out).map_err(|e| e.to_string())?;
    let (leaves, branching) = branches::node_kinds(&s);
    let r = s.radii.as_deref().unwrap_or(&[]);
    println!("mesh        {path} ({} faces)", mesh.num_faces());
    println!("resolution  {}  prune {}", opts.resolution, opts.prune);
    println!("nodes       {}", s.nodes.len());
    println!("edges       {}", s.edges.len());
    println!("branches    {}", branches::branches(&s).len());
    println!("leaves      {leaves}");
    println!("branching   {branching}");
    println!("components  {}", s.components().1);
    if !r.is_empty() {
        let (lo, hi) = r.iter().fold((f64::INFINITY, 0.0f64), |(l, h), &x| (l.min(x), h.max(x)));
        println!("radius      {lo:.6} .. {hi:.6}");
    }
    println!("time        {ms:.1} ms");
    println!("wrote       {out}");
    Ok(())
}
