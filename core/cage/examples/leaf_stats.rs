//! Per model, the automatic skeleton's leaf branches as the cage pipeline sees them: length,
//! radius at the junction and mean radius. `cargo run --release -p cagelab-cage --example leaf_stats [MODEL…]`.
use cagelab_cage::pipeline::AutoOptions;
use cagelab_mesh::query::MeshQuery;
use cagelab_skeleton::{auto, branches};

fn main() {
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/meshes");
    let names: Vec<String> = std::env::args().skip(1).collect();
    for name in names {
        let mesh = cagelab_mesh::io::read_path(format!("{data}/{name}.obj")).unwrap();
        let q = MeshQuery::new(&mesh);
        let opts = AutoOptions::default();
        let s = auto::skeletonize_with(&mesh, &q, &opts.skeleton, &mut |_| {}).unwrap();
        let val = s.valences();
        let rr = s.radii.clone().unwrap();
        let bs = branches::branches(&s);
        let mut rows = Vec::new();
        for b in &bs {
            let (a, z) = (b.nodes[0] as usize, *b.nodes.last().unwrap() as usize);
            let (leaf, junc) = if val[a] == 1 && val[z] != 1 { (a, z) } else if val[z] == 1 && val[a] != 1 { (z, a) } else { continue };
            let mean = b.nodes.iter().map(|&v| rr[v as usize]).sum::<f64>() / b.nodes.len() as f64;
            rows.push((b.length() / rr[junc], b.length(), rr[junc], mean, rr[leaf]));
        }
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        let d = mesh.bbox_diagonal();
        println!("{name}: {} branches, {} leaves", bs.len(), rows.len());
        for (ratio, l, rj, m, _rl) in rows {
            println!("  L/r_j {ratio:6.2}  L {:.3}  r_j {:.3}  r_mean {:.3}  L/r_mean {:.2}", l / d, rj / d, m / d, l / m);
        }
    }
}
