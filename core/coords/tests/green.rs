//! Green Coordinates: reproduction of the linear functions, of similarities (quasi-conformality of the
//! stretch factors), and agreement with brute-force quadrature of the defining integrals.

mod common;
use cagelab_coords::{deform, green, Cage, CoordsKind};
use common::*;
use glam::DVec3;
use std::f64::consts::PI;

fn noop() -> impl FnMut(f64) {
    |_| {}
}

fn normals(cage: &Cage) -> Vec<DVec3> {
    green::face_normals(&cage.positions, &cage.outward_triangles())
}

/// Σφ = 1 and Σ φ_i v_i + Σ ψ_j n_j = η, inside and (with the exterior extension) outside.
fn check_linear_reproduction(cage: &Cage, pts: &[DVec3], tol: f64) {
    let w = green::green(cage, pts, &mut noop()).unwrap();
    let (nc, nf) = (cage.num_vertices(), cage.num_triangles());
    let n = normals(cage);
    for (r, &x) in pts.iter().enumerate() {
        let row = &w[r * (nc + nf)..(r + 1) * (nc + nf)];
        assert!(row.iter().all(|v| v.is_finite()));
        let s: f64 = row[..nc].iter().sum();
        let p: DVec3 = (0..nc).map(|i| cage.positions[i] * row[i]).sum::<DVec3>() + (0..nf).map(|j| n[j] * row[nc + j]).sum::<DVec3>();
        assert!((s - 1.0).abs() < tol, "x={x:?}: Σφ = {s}");
        assert!((p - x).length() < tol, "x={x:?}: reproduced {p:?} (err {:e})", (p - x).length());
    }
}

#[test]
fn linear_reproduction_random_star_cages() {
    let mut rng = Rng::new(11);
    for _ in 0..4 {
        let cage = star_cage(&mut rng, 1);
        let pts = star_points(&mut rng, &cage, 200);
        check_linear_reproduction(&cage, &pts, 1e-9);
    }
}

#[test]
fn linear_reproduction_outside_with_exterior_extension() {
    let mut rng = Rng::new(12);
    let cage = star_cage(&mut rng, 1);
    let pts: Vec<DVec3> = (0..100).map(|_| rng.unit() * rng.range(1.6, 3.0)).collect();
    check_linear_reproduction(&cage, &pts, 1e-9);
}

#[test]
fn identity_cage_gives_identity() {
    let mut rng = Rng::new(13);
    let cage = star_cage(&mut rng, 2);
    let pts = star_points(&mut rng, &cage, 300);
    let w = green::green(&cage, &pts, &mut noop()).unwrap();
    let out = deform::deform_cage(CoordsKind::Green, &w, &cage, &cage.positions).unwrap();
    let err = out.iter().zip(&pts).map(|(a, b)| (*a - *b).length()).fold(0.0, f64::max);
    assert!(err < 1e-9, "identity error {err:e}");
    // Stretch factors of the rest pose are exactly 1.
    assert!(deform::stretch_factors(&cage, &cage.positions).iter().all(|s| (s - 1.0).abs() < 1e-12));
}

#[test]
fn similarity_of_the_cage_is_reproduced() {
    let mut rng = Rng::new(14);
    for _ in 0..3 {
        let cage = star_cage(&mut rng, 1);
        let pts = star_points(&mut rng, &cage, 200);
        let w = green::green(&cage, &pts, &mut noop()).unwrap();
        let rot = random_rotation(&mut rng);
        let k = rng.range(0.3, 3.0);
        let t = DVec3::new(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0), rng.range(-5.0, 5.0));
        let map = |p: DVec3| rot * p * k + t;
        let posed: Vec<DVec3> = cage.positions.iter().map(|p| map(*p)).collect();
        let out = deform::deform_cage(CoordsKind::Green, &w, &cage, &posed).unwrap();
        let err = out.iter().zip(&pts).map(|(a, b)| (*a - map(*b)).length()).fold(0.0, f64::max);
        assert!(err < 1e-9 * k.max(1.0), "similarity error {err:e} (scale {k})");
    }
}

/// φ_i = ∫ Γ_i(ξ) ∂G/∂n(ξ,η) dξ with ∂G/∂n = n·(ξ−η)/(4π|ξ−η|³), ψ_j = ∫_{t_j} 1/(4π|ξ−η|) dξ.
fn green_quadrature(cage: &Cage, eta: DVec3) -> (Vec<f64>, Vec<f64>) {
    let mut phi = vec![0.0; cage.num_vertices()];
    let mut psi = vec![0.0; cage.num_triangles()];
    surface_quadrature(cage, 48, |f, b, p, n, w| {
        let d = p - eta;
        let r = d.length();
        let dg = n.dot(d) / (4.0 * PI * r * r * r);
        for k in 0..3 {
            phi[cage.triangles[f][k] as usize] += w * b[k] * dg;
        }
        psi[f] += w / (4.0 * PI * r);
    });
    (phi, psi)
}

#[test]
fn matches_quadrature_of_the_definition() {
    for (cage, pts) in [
        (octahedron(), vec![DVec3::new(0.1, -0.2, 0.15), DVec3::new(0.3, 0.25, -0.1), DVec3::new(-0.05, 0.02, -0.4)]),
        (tetrahedron(), vec![DVec3::new(0.4, 0.3, 0.25), DVec3::new(0.5, 0.2, 0.1), DVec3::new(0.35, 0.4, 0.4)]),
    ] {
        let (nc, nf) = (cage.num_vertices(), cage.num_triangles());
        let w = green::green(&cage, &pts, &mut noop()).unwrap();
        for (r, &x) in pts.iter().enumerate() {
            let row = &w[r * (nc + nf)..(r + 1) * (nc + nf)];
            let (qphi, qpsi) = green_quadrature(&cage, x);
            for i in 0..nc {
                assert!((row[i] - qphi[i]).abs() < 1e-7, "x={x:?} φ_{i}: {} vs quadrature {}", row[i], qphi[i]);
            }
            for j in 0..nf {
                assert!((row[nc + j] - qpsi[j]).abs() < 1e-7, "x={x:?} ψ_{j}: {} vs quadrature {}", row[nc + j], qpsi[j]);
            }
        }
    }
}

#[test]
fn shared_cages_reproduce_and_beast_pose_is_sane() {
    for name in ["beast", "ogre"] {
        let (Some(mp), Some(cp), Some(dp)) = (
            shared(&format!("meshes/{name}.obj")),
            shared(&format!("cages/{name}_cage.obj")),
            shared(&format!("cages/{name}_cage_deformed.obj")),
        ) else {
            return;
        };
        let mesh = cagelab_mesh::io::read_path(mp).unwrap();
        let cage = Cage::read_path(cp).unwrap();
        let posed = Cage::read_path(dp).unwrap();
        let pts: Vec<DVec3> = mesh.positions.iter().step_by(mesh.num_vertices() / 1500).copied().collect();
        let scale = cage.bbox_diagonal();
        check_linear_reproduction(&cage, &pts, 1e-9 * scale.max(1.0));
        let w = green::green(&cage, &pts, &mut noop()).unwrap();
        let out = deform::deform_cage(CoordsKind::Green, &w, &cage, &posed.positions).unwrap();
        assert!(out.iter().all(|p| p.is_finite()));
        // Every deformed point stays within the posed cage's neighbourhood.
        let (lo, hi) = posed.trimesh().bbox();
        let margin = 0.25 * scale;
        assert!(out.iter().all(|p| p.cmpge(lo - margin).all() && p.cmple(hi + margin).all()));
    }
}

#[test]
fn tetrahedron_psi_is_positive_and_phi_sums_to_one() {
    let cage = tetrahedron();
    let w = green::green(&cage, &[DVec3::new(0.4, 0.3, 0.25)], &mut noop()).unwrap();
    assert!(w[4..].iter().all(|&p| p > 0.0));
    assert!((w[..4].iter().sum::<f64>() - 1.0).abs() < 1e-12);
}

#[test]
fn fast_path_matches_the_papers_algorithm() {
    let mut rng = Rng::new(15);
    let cage = star_cage(&mut rng, 1);
    let mut pts = star_points(&mut rng, &cage, 200);
    pts.extend((0..50).map(|_| rng.unit() * rng.range(1.6, 3.0)));
    let w = green::green(&cage, &pts, &mut noop()).unwrap();
    let reference = green::green_reference(&cage, &pts, &mut noop()).unwrap();
    let (nc, nf) = (cage.num_vertices(), cage.num_triangles());
    let mesh = cage.trimesh();
    let q = cagelab_mesh::query::MeshQuery::new(&mesh);
    let (mut err_far, mut err_all): (f64, f64) = (0.0, 0.0);
    for (r, &x) in pts.iter().enumerate() {
        let row = &w[r * (nc + nf)..(r + 1) * (nc + nf)];
        let e = row.iter().zip(&reference[r * (nc + nf)..]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        err_all = err_all.max(e);
        if q.distance(x) > 0.05 {
            err_far = err_far.max(e);
        }
    }
    // Which is nearer the truth: the reproduction error Σφ v + Σψ n − η of each.
    let n = normals(&cage);
    let repro = |w: &[f64]| {
        (0..pts.len())
            .map(|r| {
                let row = &w[r * (nc + nf)..(r + 1) * (nc + nf)];
                let p: DVec3 = (0..nc).map(|i| cage.positions[i] * row[i]).sum::<DVec3>()
                    + (0..nf).map(|j| n[j] * row[nc + j]).sum::<DVec3>();
                (p - pts[r]).length()
            })
            .fold(0.0, f64::max)
    };
    let (rf, rr) = (repro(&w), repro(&reference));
    eprintln!("Green fast vs paper: max |Δ| = {err_all:e} (points ≥ 0.05 from the cage: {err_far:e}); reproduction error fast {rf:e}, paper {rr:e}");
    // Same integrals, different closed forms. The paper's GCTriInt loses digits to cancellation
    // (1 − cos of small angles when η projects near a face's edge line), so the two agree to ~1e-10 and
    // the fast one is the accurate one: it reproduces η to rounding, the paper's to ~1e-11.
    assert!(err_all < 1e-9, "fast vs paper: {err_all:e}");
    assert!(rf < 1e-13 && rf <= rr, "reproduction error fast {rf:e}, paper {rr:e}");
}

/// Points near and on the cage (faces, edges, vertices): Green coordinates stay finite and still
/// reproduce the point (the exterior extension takes over on the outside of each face).
#[test]
fn near_and_on_the_cage_stay_finite() {
    let mut rng = Rng::new(16);
    let cage = star_cage(&mut rng, 1);
    let mut pts = Vec::new();
    for _ in 0..100 {
        for s in points_on_cage(&mut rng, &cage) {
            pts.push(s);
            pts.push(s + rng.unit() * 10f64.powf(rng.range(-10.0, -6.0)));
        }
    }
    let w = green::green(&cage, &pts, &mut noop()).unwrap();
    let bad = w.iter().filter(|v| !v.is_finite()).count();
    assert_eq!(bad, 0, "{bad} non-finite Green weights");
    // Near the cage the closed forms (and the fallback's inner point) are accurate to ~1e-8 only.
    check_linear_reproduction(&cage, &pts, 1e-7);
}
