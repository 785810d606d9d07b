//! The app's slice sampling: NaN outside M and in the tube, f in [0, 1] inside, and isolines of
//! the point-source field in a sphere are circles of the analytic radius.
mod common;

use cagelab_field::{slice, Field, FieldOptions};
use cagelab_mesh::DVec3;
use cagelab_skeleton::Skeleton;

#[test]
fn sphere_slice_and_isolines() {
    let mesh = common::icosphere(DVec3::ZERO, 1.0, 4);
    let skel = Skeleton::new(vec![DVec3::ZERO], vec![]);
    let o = FieldOptions { spacing: Some(0.05), tube_radius: Some(0.15), ..Default::default() };
    let f = Field::build(&mesh, &skel, &o, &mut |_| {}).unwrap();
    let (w, h) = (120, 120);
    let origin = DVec3::new(-1.2, -1.2, 0.01);
    let vals = slice::plane(&f, origin, DVec3::X * 2.4, DVec3::Y * 2.4, w, h);
    assert_eq!(vals.len(), w * h);
    let px = |i: usize, j: usize| origin + DVec3::new((i as f64 + 0.5) / w as f64 * 2.4, (j as f64 + 0.5) / h as f64 * 2.4, 0.0);
    let mut inside = 0;
    for j in 0..h {
        for i in 0..w {
            let (v, r) = (vals[j * w + i], px(i, j).length());
            if !(0.1..=1.05).contains(&r) {
                assert!(v.is_nan(), "pixel at r {r} has {v}");
            }
            if !v.is_nan() {
                inside += 1;
                assert!((0.0..=1.0).contains(&v));
            }
        }
    }
    assert!(inside > 7000, "{inside}"); // disk area π / 0.02² ≈ 7850 pixels
    // The f = 0.5 isoline of (1/a − 1/r)/(1/a − 1) is the circle r = 2a/(1 + a).
    let a = 0.15;
    let r_exact = 2.0 * a / (1.0 + a);
    let segs = slice::isolines(&vals, w, h, &[0.5]);
    assert!(segs.len() > 20);
    let mut worst = 0.0f64;
    for (_, s) in &segs {
        for &(x, y) in s {
            let p = origin + DVec3::new((x + 0.5) / w as f64 * 2.4, (y + 0.5) / h as f64 * 2.4, 0.0);
            worst = worst.max((DVec3::new(p.x, p.y, 0.0).length() - r_exact).abs());
        }
    }
    println!("isoline f=0.5: {} segments, max radius error {worst:.4} (pixel 0.02)", segs.len());
    assert!(worst < 0.03);
}
