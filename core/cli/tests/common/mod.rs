//! Fixtures shared by the CLI tests.
#![allow(dead_code)]

use std::path::Path;

/// Writes `octa.obj` (an octahedron of radius 0.5) and `cage.obj` (the cube [-1, 1]³ as quads) into `d`.
pub fn octahedron_in_cube(d: &Path) {
    std::fs::write(
        d.join("octa.obj"),
        "v 0.5 0 0\nv -0.5 0 0\nv 0 0.5 0\nv 0 -0.5 0\nv 0 0 0.5\nv 0 0 -0.5\nf 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n",
    )
    .unwrap();
    let mut cage = String::new();
    for i in 0..8 {
        cage += &format!("v {} {} {}\n", (i & 1) * 2 - 1, ((i >> 1) & 1) * 2 - 1, ((i >> 2) & 1) * 2 - 1);
    }
    cage += "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
    std::fs::write(d.join("cage.obj"), cage).unwrap();
}
