//! `cagelab section MESH SKELETON --node I [--radius-frac 0.2 --seeds 20] -o G.txt`:
//! the cutting-section point set G_p at skeleton node I (1-based, as in the skeleton file):
//! seeds on a circle orthogonal to the skeleton, traced to the skin (thesis §4.1.3).
//! Output: one line per seed, `x y z` or `nan nan nan <status>`.

use crate::args::Args;
use crate::cmd::trace::{build, write_hits};
use cagelab_field::cross_section;

pub fn run(a: Args) -> Result<(), String> {
    let out = a.out()?;
    let node: usize = a.flag("--node").ok_or("missing --node I")?.parse().map_err(|_| "--node: not a node id")?;
    let frac: f64 = a.num("--radius-frac", 0.2)?;
    let seeds: usize = a.num("--seeds", 20)?;
    if node == 0 {
        return Err("--node is 1-based (as in the skeleton file)".into());
    }
    let field = build(&a)?;
    // The field keeps the input nodes that are inside (moved if needed) first, in order.
    let k = (0..field.skeleton().nodes.len())
        .find(|&k| field.input_node(k) == Some(node - 1))
        .ok_or_else(|| format!("node {node} is not in the skeleton (or was excluded, see warnings)"))?;
    let traces = cross_section::sample(&field, field.skeleton(), k, frac, seeds).map_err(|e| e.to_string())?;
    let reached = write_hits(out, &traces)?;
    println!("node {node}: {reached}/{} seeds reached the skin; wrote {out}", traces.len());
    Ok(())
}
