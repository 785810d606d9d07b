//! Cage files (polygons kept through OBJ/OFF/PLY and saved back) and weight files (round trip and
//! every malformed case with its message).

mod common;
use cagelab_coords::{weights_file, Cage, CoordsKind};
use common::*;

const QUAD_BOX_OBJ: &str = "# unit cube as quads\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

#[test]
fn obj_quads_are_kept_and_fan_triangulated() {
    let c = Cage::read_bytes(QUAD_BOX_OBJ.as_bytes(), "box.obj").unwrap();
    assert_eq!(c.num_vertices(), 8);
    assert_eq!(c.polygons.len(), 6);
    assert!(c.polygons.iter().all(|p| p.len() == 4));
    assert_eq!(c.num_triangles(), 12);
    assert_eq!(c.triangles[0], [0, 3, 2]);
    assert_eq!(c.triangles[1], [0, 2, 1]);
    assert_eq!(c.triangle_polygon[..4], [0, 0, 1, 1]);
    c.check_closed().unwrap();
    assert!((c.signed_volume() - 1.0).abs() < 1e-12);
}

#[test]
fn obj_off_round_trips_keep_polygons() {
    let c = Cage::read_bytes(QUAD_BOX_OBJ.as_bytes(), "box.obj").unwrap();
    let from_obj = Cage::read_bytes(c.to_obj().as_bytes(), "x.obj").unwrap();
    let from_off = Cage::read_bytes(c.to_off().as_bytes(), "x.off").unwrap();
    assert_eq!(from_obj, c);
    assert_eq!(from_off, c);
}

#[test]
fn flat_arrays_round_trip_and_bad_counts_are_refused() {
    let c = Cage::read_bytes(QUAD_BOX_OBJ.as_bytes(), "box.obj").unwrap();
    let (p, sizes, idx) = c.to_flat();
    assert_eq!((p.len(), sizes, idx.len()), (24, vec![4; 6], 24));
    assert_eq!(Cage::from_flat(&p, &[4; 6], &idx).unwrap(), c);
    let e = Cage::from_flat(&p[..23], &[4; 6], &idx).unwrap_err().to_string();
    assert!(e.contains("triples"), "{e}");
    let e = Cage::from_flat(&p, &[4; 5], &idx).unwrap_err().to_string();
    assert!(e.contains("indices"), "{e}");
    let mut bad = idx.clone();
    bad[3] = 8;
    let e = Cage::from_flat(&p, &[4; 6], &bad).unwrap_err().to_string();
    assert!(e.contains("vertex 9"), "{e}");
}

#[test]
fn obj_corner_syntax_and_negative_indices() {
    let src = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1/1/1 3/2/2 2/3/3\nf -4 -3 -1\nf 1//1 4//1 3//1\nf 2 3 4\n";
    let c = Cage::read_bytes(src.as_bytes(), "t.obj").unwrap();
    assert_eq!(c.polygons, vec![vec![0, 2, 1], vec![0, 1, 3], vec![0, 3, 2], vec![1, 2, 3]]);
    c.check_closed().unwrap();
}

#[test]
fn ascii_ply_polygons() {
    let src = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n\
element face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0 255\n1 0 0 0\n1 1 0 0\n0 1 0 0\n4 0 1 2 3\n3 0 2 1\n";
    let c = Cage::read_bytes(src.as_bytes(), "q.ply").unwrap();
    assert_eq!(c.polygons, vec![vec![0, 1, 2, 3], vec![0, 2, 1]]);
    assert_eq!(c.positions[2], glam::DVec3::new(1.0, 1.0, 0.0));
}

#[test]
fn off_with_comments_and_colours() {
    let src = "OFF\n# tetra\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1 255 0 0\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    let c = Cage::read_bytes(src.as_bytes(), "t.off").unwrap();
    assert_eq!(c.polygons.len(), 4);
    c.check_closed().unwrap();
}

#[test]
fn bad_cage_files_have_messages() {
    for (src, name, want) in [
        ("v 0 0 0\nv 1 0 0\nf 1 2 3\n", "a.obj", "does not exist"),
        ("v 0 0 x\n", "a.obj", "not a number"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\n", "a.obj", "no faces"),
        ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "a.off", "refers to vertex 8"),
        ("OFF\n3 1 0\n0 0 0\n1 0 0\n", "a.off", "ends inside vertex 3"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "a.obj", "only 2 vertices"),
    ] {
        let e = Cage::read_bytes(src.as_bytes(), name).unwrap_err().to_string();
        assert!(e.contains(want), "{name}: `{e}` should mention `{want}`");
    }
    // An open cage loads (it can be drawn and fixed) but is refused for coordinates.
    let open = Cage::read_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "tri.obj").unwrap();
    assert!(open.check_closed().unwrap_err().to_string().contains("open"));
}

#[test]
fn shared_poly_and_triangulated_cages_agree() {
    let (Some(p), Some(t)) = (shared("cages/beast_cage_poly.obj"), shared("cages/beast_cage.obj")) else { return };
    let poly = Cage::read_path(p).unwrap();
    let tri = Cage::read_path(t).unwrap();
    assert_eq!(poly.polygons.len(), 165);
    assert_eq!(poly.num_triangles(), 300);
    assert_eq!(poly.positions, tri.positions);
    // Same fan triangulation as the shared triangulated file (SOURCES.md: fan v0,vk,vk+1).
    assert_eq!(poly.triangles, tri.triangles);
    poly.check_closed().unwrap();
}

#[test]
fn weights_round_trip_exactly() {
    let mut rng = Rng::new(21);
    let w: Vec<f64> = (0..7 * 5).map(|_| rng.range(-1.0, 1.0) * 10f64.powf(rng.range(-20.0, 3.0))).collect();
    let text = weights_file::write(&w, 5);
    assert_eq!(text.lines().count(), 7);
    let back = weights_file::read(&text, 7, 5, CoordsKind::Mvc).unwrap();
    assert_eq!(back, w);
    // Comments, blank lines, tabs and CRLF are accepted.
    let loose = format!("# CageLab weights\n\n{}", text.replace(' ', "\t").replace('\n', "\r\n"));
    assert_eq!(weights_file::read(&loose, 7, 5, CoordsKind::Mvc).unwrap(), w);
}

#[test]
fn malformed_weight_files_are_refused_with_row_and_column() {
    let good = "0.5 0.5 0\n0 1 0\n";
    assert!(weights_file::read(good, 2, 3, CoordsKind::Mvc).is_ok());
    for (text, rows, cols, kind, want) in [
        ("0.5 0.5 0\n", 2, 3, CoordsKind::Mvc, "has 1 rows but the character has 2"),
        ("0.5 0.5 0\n0 1 0\n1 0 0\n", 2, 3, CoordsKind::Mvc, "has 3 rows but the character has 2"),
        ("0.5 0.5\n0 1 0\n", 2, 3, CoordsKind::Mvc, "row 1 (line 1) has 2 values"),
        ("0.5 0.5 0\n0 1 0 7\n", 2, 3, CoordsKind::Mvc, "row 2 (line 2) has 4 values"),
        ("0.5 abc 0\n0 1 0\n", 2, 3, CoordsKind::Mvc, "row 1, column 2 (line 1): `abc` is not a number"),
        ("0.5 0.5 0\n0 NaN 0\n", 2, 3, CoordsKind::Mvc, "row 2, column 2 (line 2): `NaN` is not a finite"),
        ("0.5 0.5 0\n0 1 inf\n", 2, 3, CoordsKind::Mvc, "row 2, column 3"),
        ("0.5 0.5 0\n0 1 0\n", 2, 5, CoordsKind::Green, "φ) then cage triangles (ψ)"),
        ("", 2, 3, CoordsKind::Mvc, "has 0 rows"),
    ] {
        let e = weights_file::read(text, rows, cols, kind).unwrap_err().to_string();
        assert!(e.contains(want), "`{e}` should contain `{want}`");
    }
}
