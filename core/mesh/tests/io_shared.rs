//! Every shared mesh loads with the V/F counts and topology listed in data/SOURCES.md
//! (the table is parsed from that file, so the expectation is independent of our code).

use cagelab_mesh::{io, topology};

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data");

struct Row {
    file: String,
    v: usize,
    f: usize,
    closed: bool,
    manifold: bool,
    oriented: bool,
    comps: usize,
    genus: i64,
}

/// Rows of the "## Meshes" table: `| meshes/x.obj | repo | path | commit | V | F | closed | manifold | oriented | comps | genus | ...`.
fn table() -> Option<Vec<Row>> {
    let text = std::fs::read_to_string(format!("{DATA}/SOURCES.md")).ok()?;
    let yes = |s: &str| s == "yes";
    let rows = text
        .lines()
        .filter(|l| l.starts_with("| meshes/"))
        .filter_map(|l| {
            let c: Vec<&str> = l.split('|').map(str::trim).collect();
            // c[0] is empty (before the first '|'); the license table also has "| meshes/" rows,
            // with 2 columns only, and is skipped here.
            if c.len() < 13 {
                return None;
            }
            Some(Row {
                file: c[1].to_string(),
                v: c[5].parse().ok()?,
                f: c[6].parse().ok()?,
                closed: yes(c[7]),
                manifold: yes(c[8]),
                oriented: yes(c[9]),
                comps: c[10].parse().ok()?,
                genus: c[11].parse().ok()?,
            })
        })
        .collect();
    Some(rows)
}

#[test]
fn shared_meshes_match_sources_table() {
    let Some(rows) = table() else {
        panic!("test data missing at {DATA}: the test data is part of the repo (data/)");
    };
    assert_eq!(rows.len(), 18, "SOURCES.md lists 18 meshes");
    for r in &rows {
        let m = io::read_path(format!("{DATA}/{}", r.file)).unwrap_or_else(|e| panic!("{}: {e}", r.file));
        assert_eq!((m.num_vertices(), m.num_faces()), (r.v, r.f), "{}: V/F", r.file);
        let t = topology::analyze(&m);
        assert_eq!(t.closed, r.closed, "{}: closed", r.file);
        assert_eq!(t.manifold, r.manifold, "{}: manifold", r.file);
        assert_eq!(t.oriented, r.oriented, "{}: oriented", r.file);
        assert_eq!(t.components, r.comps, "{}: components", r.file);
        assert_eq!(t.genus, Some(r.genus), "{}: genus", r.file);
        assert!(m.signed_volume() > 0.0, "{}: SOURCES.md says outward orientation", r.file);
    }
}

#[test]
fn shared_cages_load_with_listed_counts() {
    // Cages: V and triangulated F from the cage table; poly versions have the same V.
    let cases = [
        ("beast_cage", 152, 300),
        ("beast_cage_deformed", 152, 300),
        ("ogre_cage", 118, 232),
        ("ogre_cage_deformed", 118, 232),
    ];
    for (name, v, f) in cases {
        let path = format!("{DATA}/cages/{name}.obj");
        if !std::path::Path::new(&path).exists() {
            panic!("missing {path}: the test data is part of the repo (data/)");
        }
        let m = io::read_path(&path).unwrap();
        assert_eq!((m.num_vertices(), m.num_faces()), (v, f), "{name}");
        let poly = io::read_path(format!("{DATA}/cages/{name}_poly.obj")).unwrap();
        assert_eq!(poly.num_vertices(), v, "{name}_poly V");
        let t = topology::analyze(&poly);
        assert!(t.closed && t.manifold && t.genus == Some(0), "{name}_poly fan-triangulated topology: {t:?}");
        // Fan triangulation of 3- and 4-gons gives F(tri) = #3-gons + 2·#4-gons, the same count.
        assert_eq!(poly.num_faces(), f, "{name}_poly triangulated F");
    }
}
