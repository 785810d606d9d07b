//! Shared helpers for the field tests and the bench example: analytic meshes, shared data, limbs.
#![allow(dead_code)]

use cagelab_mesh::{DVec3, TriMesh};
use cagelab_skeleton::Skeleton;

pub fn data_dir() -> Option<std::path::PathBuf> {
    let p = std::path::PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data"));
    if p.is_dir() {
        Some(p)
    } else {
        panic!("test data folder missing: the test data is part of the repo (data/)");
    }
}

pub fn load_model(name: &str) -> Option<(TriMesh, Skeleton)> {
    let d = data_dir()?;
    let m = cagelab_mesh::io::read_path(d.join(format!("meshes/{name}.obj"))).unwrap();
    let txt = std::fs::read_to_string(d.join(format!("skeletons/{name}.tgf"))).unwrap();
    let s = cagelab_skeleton::tgf::read(&txt).unwrap();
    Some((m, s))
}

pub const MODELS: [&str; 5] = ["animal", "arm", "cheburashka", "cow", "elephant"];

/// Icosphere of radius r centred at c, subdivided `level` times (20·4^level faces), outward.
pub fn icosphere(c: DVec3, r: f64, level: u32) -> TriMesh {
    let m = cagelab_testkit::icosphere(level);
    TriMesh::new(m.positions.iter().map(|p| c + *p * r).collect(), m.triangles)
}

#[allow(unused_imports)] // used by some of the test crates that include this module
pub use cagelab_testkit::cylinder;

/// Limbs: the skeleton's edges grouped into branches between nodes of valence ≠ 2.
/// Returns a limb id per edge (#E) and the number of limbs.
pub fn limbs(s: &Skeleton) -> (Vec<usize>, usize) {
    let val = s.valences();
    let mut adj: Vec<Vec<(usize, usize)>> = vec![Vec::new(); s.nodes.len()];
    for (k, e) in s.edges.iter().enumerate() {
        adj[e[0] as usize].push((e[1] as usize, k));
        adj[e[1] as usize].push((e[0] as usize, k));
    }
    let mut limb = vec![usize::MAX; s.edges.len()];
    let mut n = 0;
    for k0 in 0..s.edges.len() {
        if limb[k0] != usize::MAX {
            continue;
        }
        let mut stack = vec![k0];
        limb[k0] = n;
        while let Some(k) = stack.pop() {
            for &end in &s.edges[k] {
                let end = end as usize;
                if val[end] != 2 {
                    continue;
                }
                for &(_, k2) in &adj[end] {
                    if limb[k2] == usize::MAX {
                        limb[k2] = n;
                        stack.push(k2);
                    }
                }
            }
        }
        n += 1;
    }
    (limb, n)
}

pub fn seg_dist(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let d = b - a;
    let l2 = d.length_squared();
    let t = if l2 > 0.0 { ((p - a).dot(d) / l2).clamp(0.0, 1.0) } else { 0.0 };
    (p - (a + d * t)).length()
}

/// Per-model figures of the "seeds at every skeleton node reach their own limb's skin" check.
#[derive(Debug, Default)]
pub struct LimbReport {
    pub nodes: usize,
    pub traces: usize,
    pub reached: usize,
    pub own_limb: usize,
    pub max_surface_dist: f64,
    pub monotone_violations: usize,
}

/// Seeds (radius_frac, seeds) at every node of the field's skeleton; reach and own-limb counts.
pub fn limb_check(field: &cagelab_field::Field, radius_frac: f64, seeds: usize) -> LimbReport {
    let s = field.skeleton();
    let (limb, _) = limbs(s);
    let mut rep = LimbReport { nodes: s.nodes.len(), ..Default::default() };
    for node in 0..s.nodes.len() {
        let own: Vec<usize> = s
            .edges
            .iter()
            .enumerate()
            .filter(|(_, e)| e[0] as usize == node || e[1] as usize == node)
            .map(|(k, _)| limb[k])
            .collect();
        let traces = cagelab_field::cross_section::sample(field, s, node, radius_frac, seeds).unwrap();
        for t in traces {
            rep.traces += 1;
            let vals: Vec<f64> = t.path[..t.path.len().saturating_sub(1)].iter().map(|&p| field.value(p)).collect();
            if vals.windows(2).any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater)) {
                rep.monotone_violations += 1;
            }
            if t.status != cagelab_field::TraceStatus::Reached {
                if std::env::var("FIELD_DEBUG").is_ok() {
                    let last = *t.path.last().unwrap();
                    println!(
                        "    node {node} (input {:?}) {:?} after {} pts; start f {:.3} end f {:.3} |g| {:.3e} d_skin {:.3e}",
                        field.input_node(node),
                        t.status,
                        t.path.len(),
                        field.value(t.path[0]),
                        field.value(last),
                        field.gradient(last).length(),
                        field.mesh_query().distance(last)
                    );
                }
                continue;
            }
            rep.reached += 1;
            let d = field.mesh_query().distance(t.hit);
            rep.max_surface_dist = rep.max_surface_dist.max(d);
            let mut d_own = f64::INFINITY;
            let mut d_other = f64::INFINITY;
            for (k, e) in s.edges.iter().enumerate() {
                let dd = seg_dist(t.hit, s.nodes[e[0] as usize], s.nodes[e[1] as usize]);
                if own.contains(&limb[k]) {
                    d_own = d_own.min(dd);
                } else {
                    d_other = d_other.min(dd);
                }
            }
            if own.is_empty() || d_own <= d_other {
                rep.own_limb += 1;
            } else if std::env::var("FIELD_DEBUG").is_ok() {
                println!("    node {node} (input {:?}) hit {:?} d_own {d_own:.3} d_other {d_other:.3}", field.input_node(node), t.hit);
            }
        }
    }
    rep
}

/// Cells across the local radius at every node of the field's skeleton: (#N) rows
/// (node, r = local radius of the part (median distance to M within the cross-section,
/// `embed::section_radius`), r / spacing of the level answering there, leaf).
pub fn cells_across(field: &cagelab_field::Field) -> Vec<(usize, f64, f64, bool)> {
    let s = field.skeleton();
    let val = s.valences();
    (0..s.nodes.len())
        .map(|i| {
            let p = s.nodes[i];
            let t = cagelab_field::cross_section::tangent(s, i);
            let r = cagelab_field::embed::section_radius(field.mesh_query(), p, t, field.bbox_diagonal());
            (i, r, r / field.spacing_at(p), val[i] <= 1)
        })
        .collect()
}
