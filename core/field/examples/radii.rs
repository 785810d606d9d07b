//! Prints the skeleton radius distribution per shared model (what the resolution rule sees).
#[path = "../tests/common/mod.rs"]
mod common;
fn main() {
    for name in common::MODELS {
        let Some((mesh, skel)) = common::load_model(name) else { return };
        let q = cagelab_mesh::query::MeshQuery::new(&mesh);
        let mut w = Vec::new();
        let e = cagelab_field::embed::fit_inside(&skel, &q, &mut w).unwrap();
        let s = cagelab_field::embed::radius_samples(&e.skeleton, &q, mesh.bbox_diagonal() / 64.0);
        let mut r: Vec<f64> = s.iter().filter(|x| !x.2).map(|x| x.1).collect();
        r.sort_by(|a, b| a.total_cmp(b));
        let p = |f: f64| r[((r.len() - 1) as f64 * f) as usize];
        println!("{name:<12} n {:>4}  min {:.4}  p5 {:.4}  p10 {:.4}  p50 {:.4}  (diag {:.3})", r.len(), p(0.0), p(0.05), p(0.1), p(0.5), mesh.bbox_diagonal());
    }
}
