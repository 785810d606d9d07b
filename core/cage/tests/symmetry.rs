//! Symmetry-plane detection on the shared characters that are modelled left–right symmetric
//! about x = const (an independent fact about the files: their x-mirror matches them): the
//! detected plane's normal is within 8° of ±x with an error under 0.015 of the diagonal. The
//! ogre is the case where refining only the best unrefined principal plane picks a wrong axis.
mod common;

use cagelab_cage::symmetry;
use cagelab_mesh::query::MeshQuery;

#[test]
fn characters_symmetric_about_x() {
    for name in ["animal", "armadillo", "beast", "cat", "cow", "elephant", "homer", "lion", "ogre", "spot"] {
        let mesh = common::load(name);
        let q = MeshQuery::new(&mesh);
        let d = symmetry::detect(&mesh, &q, 400).expect("a plane");
        let deg = d.plane.normal.x.abs().clamp(-1.0, 1.0).acos().to_degrees();
        println!("{name:<10} normal {:?} ({deg:.1}° from x), error {:.5}", d.plane.normal, d.error);
        assert!(deg < 8.0, "{name}: plane normal {:?} is {deg:.1}° from x", d.plane.normal);
        assert!(d.error < 0.015, "{name}: error {}", d.error);
        // the error is the mean distance of the reflected samples, recomputed here
        let stride = mesh.num_vertices().div_ceil(400).max(1);
        let pts: Vec<_> = mesh.positions.iter().step_by(stride).collect();
        let mean = pts.iter().map(|&&p| q.distance(d.plane.reflect(p))).sum::<f64>() / pts.len() as f64;
        assert!((mean / mesh.bbox_diagonal() - d.error).abs() < 1e-12, "{name}: error {} vs {}", d.error, mean);
    }
}
