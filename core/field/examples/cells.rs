//! Cells across the local radius at every skeleton node, per shared model (resolution check).
#[path = "../tests/common/mod.rs"]
mod common;
use cagelab_field::{Field, FieldOptions};
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let models: Vec<String> = if args.is_empty() { common::MODELS.iter().map(|s| s.to_string()).collect() } else { args };
    for name in models {
        let Some((mesh, skel)) = common::load_model(&name) else { return };
        let o = FieldOptions { refine: std::env::var("REFINE").map_or(true, |v| v != "0"), ..Default::default() };
        let f = Field::build(&mesh, &skel, &o, &mut |_| {}).unwrap();
        for w in f.warnings() {
            println!("  warning: {w}");
        }
        println!("  stats.min_cells_across {:.2}", f.stats().min_cells_across);
        let mut rows = common::cells_across(&f);
        rows.sort_by(|a, b| a.2.total_cmp(&b.2));
        let med = rows[rows.len() / 2].2;
        println!("{name}: {} nodes, min cells {:.2}, median {:.2}", rows.len(), rows[0].2, med);
        for r in rows.iter().take(12) {
            println!("   node {} (input {:?}) r {:.4} cells {:.2} leaf {}", r.0, f.input_node(r.0), r.1, r.2, r.3);
        }
    }
}
