//! Parsers: shared TGF counts, malformed input → clear errors, write/read round trips.

use cagelab_skeleton::{cg, io, skel, tgf, Skeleton, SkeletonError};
use glam::DVec3;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/skeletons");

fn leaves(s: &Skeleton) -> usize {
    s.valences().iter().filter(|&&v| v == 1).count()
}

#[test]
fn shared_tgf_counts_match_sources_md() {
    if !std::path::Path::new(DATA).exists() {
        panic!("test data missing: the test data is part of the repo (data/)");
    }
    // (name, joints, bones, leaves) from SOURCES.md
    for (name, j, b, l) in [("animal", 26, 25, 7), ("arm", 5, 4, 2), ("cheburashka", 12, 11, 5), ("cow", 16, 15, 6), ("elephant", 25, 24, 5)] {
        let s = io::read_path(format!("{DATA}/{name}.tgf")).unwrap();
        assert_eq!((s.nodes.len(), s.edges.len(), leaves(&s)), (j, b, l), "{name}");
        let (_, comps) = s.components();
        assert_eq!(comps, 1, "{name} is one tree");
        // rigs are trees rooted at joint 1: every edge is parent→child, each joint has ≤ 1 parent
        let mut parents = vec![0; s.nodes.len()];
        for e in &s.edges {
            parents[e[1] as usize] += 1;
        }
        assert_eq!(parents[0], 0, "{name}: root has no parent");
        assert!(parents[1..].iter().all(|&p| p == 1), "{name}: one parent per joint");
    }
}

fn sample() -> Skeleton {
    Skeleton {
        nodes: vec![DVec3::new(0.0, 0.0, 0.0), DVec3::new(1.0, 0.5, -0.25), DVec3::new(0.1, 2.0, 1e-3), DVec3::new(-3.0, 0.3, 7.0)],
        edges: vec![[0, 1], [1, 2], [1, 3]],
        radii: Some(vec![0.5, 0.125, 0.3, 1.0 / 3.0]),
    }
}

fn same_graph(a: &Skeleton, b: &Skeleton) -> bool {
    let norm = |s: &Skeleton| {
        let mut e: Vec<[u32; 2]> = s.edges.iter().map(|e| [e[0].min(e[1]), e[0].max(e[1])]).collect();
        e.sort();
        e
    };
    a.nodes == b.nodes && norm(a) == norm(b)
}

#[test]
fn round_trips_are_exact() {
    let s = sample();
    let t = tgf::read(&tgf::write(&s)).unwrap();
    assert!(same_graph(&s, &t));
    assert_eq!(t.edges, s.edges, "TGF keeps edge direction");
    let c = cg::read(&cg::write(&s)).unwrap();
    assert!(same_graph(&s, &c));
    let k = skel::read(&skel::write(&s)).unwrap();
    assert!(same_graph(&s, &k));
    assert_eq!(k.radii, s.radii, "skel keeps radii exactly");
    for name in ["x.tgf", "x.cg", "x.skel"] {
        let txt = io::write_str(&s, name).unwrap();
        assert!(same_graph(&s, &io::read_str(&txt, name).unwrap()), "{name}");
        assert!(same_graph(&s, &io::read_str(&txt, "noext").unwrap()), "{name} sniffed");
    }
}

#[test]
fn skel_drops_isolated_points_and_remaps_ids() {
    let txt = "ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n4\n10 0 0 0 1 1 30\n20 5 5 5 1 0\n30 1 0 0 2 2 10 40\n40 2 0 0 3 1 30\n";
    let s = skel::read(txt).unwrap();
    assert_eq!(s.nodes, vec![DVec3::ZERO, DVec3::X, DVec3::new(2.0, 0.0, 0.0)]);
    assert_eq!(s.radii, Some(vec![1.0, 2.0, 3.0]));
    assert_eq!(s.edges, vec![[0, 1], [1, 2]]);
}

fn err(r: Result<Skeleton, SkeletonError>) -> String {
    let e = r.expect_err("should fail");
    let m = e.to_string();
    assert!(m.len() > 15 && m.ends_with('.'), "message is a sentence: {m}");
    m
}

#[test]
fn malformed_files_give_clear_errors() {
    // empty
    assert!(err(tgf::read("")).contains("no nodes"));
    assert!(err(tgf::read("#\n#\n")).contains("no nodes"));
    assert!(err(cg::read("")).contains("no nodes"));
    assert!(err(skel::read("")).contains("no nodes"));
    // 0-based ids
    assert!(err(tgf::read("1 0 0 0\n2 1 0 0\n#\n0 1\n#\n")).contains("1-based"));
    assert!(err(tgf::read("0 0 0 0\n1 1 0 0\n2 2 0 0\n#\n2 4\n#\n")).contains("ids start at 0"));
    assert!(err(cg::read("# D:3 NV:2 NE:1\nv 0 0 0\nv 1 0 0\ne 0 1\n")).contains("1-based"));
    // out of range
    assert!(err(tgf::read("1 0 0 0\n2 1 0 0\n#\n1 3\n#\n")).contains("out of range"));
    assert!(err(cg::read("# D:3 NV:2 NE:1\nv 0 0 0\nv 1 0 0\ne 1 3\n")).contains("out of range"));
    assert!(err(skel::read("ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n2\n0 0 0 0 1 1 5\n1 1 0 0 1 1 0\n")).contains("neighbour id 5"));
    // bad counts
    assert!(err(cg::read("# D:3 NV:3 NE:1\nv 0 0 0\nv 1 0 0\ne 1 2\n")).contains("announces 3 vertices"));
    assert!(err(skel::read("ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n3\n0 0 0 0 1 1 1\n1 1 0 0 1 1 0\n")).contains("announces 3 points"));
    assert!(err(skel::read("ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n2\n0 0 0 0 1 2 1\n1 1 0 0 1 1 0\n")).contains("2 neighbours"));
    assert!(err(skel::read("ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\nfoo\n")).contains("point count"));
    // NaN / garbage
    assert!(err(tgf::read("1 0 NaN 0\n#\n#\n")).contains("NaN"));
    assert!(err(tgf::read("1 0 inf 0\n#\n#\n")).contains("NaN"));
    assert!(err(cg::read("# D:3 NV:1 NE:0\nv 0 nan 0\n")).contains("NaN"));
    assert!(err(skel::read("ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n2\n0 0 0 0 NaN 1 1\n1 1 0 0 1 1 0\n")).contains("NaN"));
    assert!(err(tgf::read("1 0 x 0\n#\n#\n")).contains("not a number"));
    assert!(err(tgf::read("1 0 0\n#\n#\n")).contains("columns"));
    // self loops
    assert!(err(tgf::read("1 0 0 0\n#\n1 1\n#\n")).contains("itself"));
    // TGF extra columns are ignored (arm.tgf style)
    let s = tgf::read("1 0 0 0 2.8e+199 1 2 3\n2 1 0 0 0 0 0 0\n#\n1 2 1 0 0\n#\n").unwrap();
    assert_eq!((s.nodes.len(), s.edges.len()), (2, 1));
}
