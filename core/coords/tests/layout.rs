//! The column-major f32 bind (the viewer's layout, written tile by tile): for every kind, row r of
//! its range and column c hold what the row-major f64 bind holds there, rounded to f32, and each
//! row still sums to 1 (partition of unity); ranges that cross tile boundaries at odd places.

mod common;
use cagelab_coords::{bind_rows, bind_rows_columns, layout::to_columns_f32, CoordsKind};
use common::*;

#[test]
fn columns_hold_the_rows_of_every_kind_rounded_to_f32() {
    let mut rng = Rng::new(11);
    let tri = star_cage(&mut rng, 1);
    let quads = quad_cube(&mut rng, 0.1);
    for (kind, cage) in [(CoordsKind::Mvc, &tri), (CoordsKind::Green, &tri), (CoordsKind::Qmvc, &quads)] {
        let pts = if kind == CoordsKind::Qmvc {
            (0..300).map(|_| glam::DVec3::new(rng.range(-0.8, 0.8), rng.range(-0.8, 0.8), rng.range(-0.8, 0.8))).collect()
        } else {
            star_points(&mut rng, cage, 300)
        };
        let cols = kind.columns(cage.num_vertices(), cage.num_triangles());
        for rows in [0..300, 37..250, 5..6, 64..128] {
            let n = rows.len();
            let w = bind_rows(kind, cage, &pts, rows.clone(), &mut |_| {}).unwrap();
            let wt = bind_rows_columns(kind, cage, &pts, rows.clone(), &mut |_| {}).unwrap();
            assert_eq!(wt.len(), n * cols);
            for r in 0..n {
                for c in 0..cols {
                    assert_eq!(wt[c * n + r], w[r * cols + c] as f32, "{kind:?} rows {rows:?}: row {r} column {c}");
                }
                // Σ φ (the first #C columns) = 1 for every kind.
                let sum: f64 = (0..cage.num_vertices()).map(|c| wt[c * n + r] as f64).sum();
                assert!((sum - 1.0).abs() < 1e-5, "{kind:?}: row {r} sums to {sum}");
            }
        }
    }
}

#[test]
fn to_columns_transposes_any_shape() {
    for (rows, cols) in [(0, 3), (1, 1), (33, 5), (70, 40)] {
        let w: Vec<f64> = (0..rows * cols).map(|i| i as f64 * 0.5).collect();
        let wt = to_columns_f32(&w, rows, cols);
        for r in 0..rows {
            for c in 0..cols {
                assert_eq!(wt[c * rows + r], ((r * cols + c) as f64 * 0.5) as f32);
            }
        }
    }
}

#[test]
fn a_range_outside_the_points_is_refused_before_any_work() {
    let mut rng = Rng::new(12);
    let cage = star_cage(&mut rng, 1);
    let pts = star_points(&mut rng, &cage, 10);
    let e = bind_rows_columns(CoordsKind::Green, &cage, &pts, 5..usize::MAX / 8, &mut |_| {}).unwrap_err();
    assert!(e.to_string().contains("outside the 10 points"), "{e}");
}
