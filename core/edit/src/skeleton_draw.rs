//! Draw buffers of a skeleton document ([`crate::skeleton_edit::Doc`]) as the app's state says:
//! its selection and hover highlight, and whether the Nodes sub-mode of the Skeleton tool is on
//! (then every node is drawn). The viewer is given these and draws them (x-ray layers).

use crate::skeleton_edit::{Doc, Item};
use cagelab_skeleton::branches::Branch;
use glam::DVec3;

/// How the app wants the document drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Look {
    pub selected: Option<Item>,
    pub hover: Option<Item>,
    /// The Skeleton tool is on in the Nodes sub-mode: valence-2 nodes are drawn too.
    pub all_nodes: bool,
}

const LINE: [f32; 3] = [0.98, 0.55, 0.05];
const CYAN: [f32; 3] = [0.1, 0.95, 1.0];

/// Line layer: #E×2 vertices of x y z r g b (edges of the hovered branch lighter, of the
/// selected branch cyan) and their indices. `bs`: the document's branches.
pub fn line_buffers(doc: &Doc, bs: &[Branch], look: &Look) -> (Vec<f32>, Vec<u32>) {
    let pairs = |it: Option<Item>| -> Vec<(u32, u32)> {
        match it {
            Some(Item::Branch(b)) => bs.get(b as usize).map(|b| b.nodes.windows(2).map(|w| (w[0].min(w[1]), w[0].max(w[1]))).collect()).unwrap_or_default(),
            _ => Vec::new(),
        }
    };
    let (sel, hov) = (pairs(look.selected), pairs(look.hover));
    let mut v = Vec::with_capacity(doc.skel.edges.len() * 12);
    let mut idx = Vec::with_capacity(doc.skel.edges.len() * 2);
    for e in &doc.skel.edges {
        let key = (e[0].min(e[1]), e[0].max(e[1]));
        let c = if sel.contains(&key) {
            CYAN
        } else if hov.contains(&key) {
            [1.0, 0.9, 0.6]
        } else {
            LINE
        };
        for &i in e {
            let p = doc.skel.nodes[i as usize];
            idx.push((v.len() / 6) as u32);
            v.extend_from_slice(&[p.x as f32, p.y as f32, p.z as f32, c[0], c[1], c[2]]);
        }
    }
    (v, idx)
}

/// Node spheres (#S×8: centre, radius `r`, rgb, 0): leaves green, branching yellow, bending
/// magenta, outside nodes red, isolated nodes grey; valence-2 nodes small orange dots with
/// `look.all_nodes`.
pub fn sphere_instances(doc: &Doc, r: f32, look: &Look) -> Vec<f32> {
    let val = doc.skel.valences();
    let mut inst = Vec::new();
    let mut put = |p: DVec3, r: f32, c: [f32; 3]| inst.extend_from_slice(&[p.x as f32, p.y as f32, p.z as f32, r, c[0], c[1], c[2], 0.0]);
    for (i, p) in doc.skel.nodes.iter().enumerate() {
        if doc.outside.get(i).copied().unwrap_or(false) {
            put(*p, r * 1.3, [1.0, 0.05, 0.05]);
            continue;
        }
        match val[i] {
            // an isolated node (left by deletions) grey, so it can still be picked and deleted
            0 => put(*p, r, [0.6, 0.6, 0.6]),
            1 => put(*p, r, [0.05, 0.8, 0.1]),
            2 if look.all_nodes => put(*p, r * 0.6, LINE),
            2 => {}
            _ => put(*p, r, [0.95, 0.85, 0.05]),
        }
    }
    for n in &doc.bending {
        put(n.position, r * 1.4, [0.9, 0.05, 0.8]);
    }
    inst
}

/// Highlight spheres drawn on top: the hovered item white, the selected one cyan.
pub fn highlight_instances(doc: &Doc, r: f32, look: &Look) -> Vec<f32> {
    let mut inst = Vec::new();
    for (it, c) in [(look.hover, [1.0f32, 1.0, 1.0]), (look.selected, CYAN)] {
        let (p, s) = match it {
            Some(Item::Node(i)) => match doc.skel.nodes.get(i as usize) {
                Some(p) => (*p, 1.8),
                None => continue,
            },
            Some(Item::Bending(i)) => match doc.bending.get(i) {
                Some(n) => (n.position, 2.0),
                None => continue,
            },
            _ => continue,
        };
        inst.extend_from_slice(&[p.x as f32, p.y as f32, p.z as f32, r * s, c[0], c[1], c[2], 0.0]);
    }
    inst
}
