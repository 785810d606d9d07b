//! Deformation: f64 and f32 paths agree, delta updates equal full products, and the shared beast pose.

mod common;
use cagelab_coords::{deform, enclosure, Cage, CoordsKind};
use common::*;
use glam::DVec3;

#[test]
fn f32_full_and_delta_match_f64() {
    let mut rng = Rng::new(31);
    let cage = star_cage(&mut rng, 1);
    let pts = star_points(&mut rng, &cage, 5000);
    for kind in [CoordsKind::Mvc, CoordsKind::Green, CoordsKind::Qmvc] {
        let w = cagelab_coords::bind(kind, &cage, &pts, &mut |_| {}).unwrap();
        let posed: Vec<DVec3> = cage.positions.iter().map(|p| *p + DVec3::new(rng.range(-0.1, 0.1), 0.0, p.z * 0.2)).collect();
        let k = deform::controls(kind, &cage, &posed).unwrap();
        let reference = deform::deform(&w, &k).unwrap();
        let d = deform::DeformerF32::new(&w, pts.len(), k.len()).unwrap();
        let kf: Vec<f32> = k.iter().flat_map(|v| [v.x as f32, v.y as f32, v.z as f32]).collect();
        let mut out = vec![0f32; pts.len() * 3];
        d.apply(&kf, &mut out).unwrap();
        let err = |out: &[f32]| {
            reference.iter().enumerate().map(|(i, p)| (DVec3::new(out[3 * i] as f64, out[3 * i + 1] as f64, out[3 * i + 2] as f64) - *p).length()).fold(0.0, f64::max)
        };
        assert!(err(&out) < 1e-4, "{kind:?} full f32 error {}", err(&out));
        // From the rest pose, a delta update of every changed control gives the same result.
        let k0 = deform::controls(kind, &cage, &cage.positions).unwrap();
        let k0f: Vec<f32> = k0.iter().flat_map(|v| [v.x as f32, v.y as f32, v.z as f32]).collect();
        let mut out2 = vec![0f32; pts.len() * 3];
        d.apply(&k0f, &mut out2).unwrap();
        let changed: Vec<(u32, [f32; 3])> = (0..k.len()).map(|c| (c as u32, [kf[3 * c] - k0f[3 * c], kf[3 * c + 1] - k0f[3 * c + 1], kf[3 * c + 2] - k0f[3 * c + 2]])).collect();
        d.apply_delta(&changed, &mut out2).unwrap();
        assert!(err(&out2) < 1e-4, "{kind:?} delta f32 error {}", err(&out2));
    }
}

#[test]
fn size_mismatches_are_errors() {
    let mut rng = Rng::new(32);
    let cage = star_cage(&mut rng, 0);
    let e = deform::controls(CoordsKind::Mvc, &cage, &cage.positions[1..]).unwrap_err().to_string();
    assert!(e.contains("expected 12, found 11"), "{e}");
    assert!(deform::deform(&[0.0; 10], &cage.positions).is_err());
    let d = deform::DeformerF32::new(&[0.0; 24], 2, 12).unwrap();
    assert!(d.apply(&[0.0; 33], &mut [0.0; 6]).is_err());
    assert!(d.apply(&[0.0; 36], &mut [0.0; 5]).is_err());
    assert!(d.apply_delta(&[(12, [0.0; 3])], &mut [0.0; 6]).is_err());
}

/// The shared beast with the QMVC deformed cage: finite everywhere, and the mesh vertices close to the
/// cage's unmoved handles move little compared with the typical motion (interpolation at the handles).
#[test]
fn beast_shared_pose() {
    let (Some(mp), Some(cp), Some(dp)) = (shared("meshes/beast.obj"), shared("cages/beast_cage.obj"), shared("cages/beast_cage_deformed.obj")) else {
        return;
    };
    let mesh = cagelab_mesh::io::read_path(mp).unwrap();
    let cage = Cage::read_path(cp).unwrap();
    let posed = Cage::read_path(dp).unwrap();
    let pts: Vec<DVec3> = mesh.positions.iter().step_by(7).copied().collect();
    let outside = enclosure::count_outside(&cage, &pts, &mut |_| {});
    assert!(outside > 0 && outside < pts.len() / 20, "{outside} outside (SOURCES.md: about 2 %)");
    let diag = cage.bbox_diagonal();
    let still: Vec<usize> = (0..cage.num_vertices()).filter(|&i| (cage.positions[i] - posed.positions[i]).length() == 0.0).collect();
    assert!(!still.is_empty());
    for kind in [CoordsKind::Mvc, CoordsKind::Green] {
        let w = cagelab_coords::bind(kind, &cage, &pts, &mut |_| {}).unwrap();
        let out = deform::deform_cage(kind, &w, &cage, &posed.positions).unwrap();
        assert!(out.iter().all(|p| p.is_finite()));
        let moves: Vec<f64> = out.iter().zip(&pts).map(|(a, b)| (*a - *b).length()).collect();
        let mut sorted = moves.clone();
        sorted.sort_by(f64::total_cmp);
        let median = sorted[sorted.len() / 2];
        let near: Vec<f64> = pts
            .iter()
            .zip(&moves)
            .filter(|(p, _)| still.iter().any(|&i| (cage.positions[i] - **p).length() < 0.03 * diag))
            .map(|(_, m)| *m)
            .collect();
        assert!(!near.is_empty());
        let near_mean = near.iter().sum::<f64>() / near.len() as f64;
        println!("{kind:?}: median move {median:.4}, mean move near unmoved handles {near_mean:.4} ({} pts)", near.len());
        assert!(near_mean < 0.35 * median, "{kind:?}: near unmoved handles {near_mean} vs median {median}");
    }
}
