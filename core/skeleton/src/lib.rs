//! Skeletons for CageLab: a graph of points inside the character (thesis §2.2, §4.1).
//!
//! * [`Skeleton`] — nodes (#N×3 positions, optional radii) and undirected edges (#E×2).
//! * [`io`] — read/write by file name: [`tgf`] (libigl rigs), [`skel`] (Livesu 2012, with radii),
//!   [`cg`] (Tagliasacchi 2012), [`gltf_skin`] (glTF skin joints).
//! * [`tree`] — rig checks (one tree, no cycles); [`branches`] — paths between leaf/branching
//!   nodes with arc-length parameterisation.
//! * [`auto`] — automatic curve skeleton of a closed mesh; [`radius`] — r(p) = distance to the skin.
//! * [`bending`] — bending nodes on branches; automatic suggestion (thesis §4.2).
//! * [`edit`] — move / delete / insert edits for the UI, outside-node flags.
//! * [`resample`] — split long straight bones into polylines; [`bounds`] — refuse nodes far from the character.
//! * [`pick`] — screen-space picking and dragging on branches; [`rebind`] — bending nodes follow edits.

// Index loops over parallel per-node arrays read better than zipped iterators here.
#![allow(clippy::needless_range_loop)]

pub mod auto;
pub mod bending;
pub mod bounds;
pub mod branches;
pub mod cg;
pub mod edit;
pub mod error;
pub mod gltf_skin;
pub mod io;
pub mod pick;
pub mod radius;
pub mod rebind;
pub mod resample;
pub mod skel;
pub mod tgf;
pub mod tree;

pub use error::SkeletonError;
use glam::DVec3;

/// A skeleton graph.
///
/// * `nodes`: #N×3 positions.
/// * `edges`: #E×2 node indices, undirected (for rigs: `[parent, child]`).
/// * `radii`: #N max-ball radii (distance to the skin) when known.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Skeleton {
    pub nodes: Vec<DVec3>,
    pub edges: Vec<[u32; 2]>,
    pub radii: Option<Vec<f64>>,
}

impl Skeleton {
    pub fn new(nodes: Vec<DVec3>, edges: Vec<[u32; 2]>) -> Self {
        Skeleton { nodes, edges, radii: None }
    }

    /// Number of edges at each node (#N).
    pub fn valences(&self) -> Vec<u32> {
        let mut v = vec![0u32; self.nodes.len()];
        for e in &self.edges {
            v[e[0] as usize] += 1;
            v[e[1] as usize] += 1;
        }
        v
    }

    /// Adjacency lists (#N lists of neighbour indices).
    pub fn adjacency(&self) -> Vec<Vec<u32>> {
        let mut adj = vec![Vec::new(); self.nodes.len()];
        for e in &self.edges {
            adj[e[0] as usize].push(e[1]);
            adj[e[1] as usize].push(e[0]);
        }
        adj
    }

    /// Connected components: a component id per node (#N) and the number of components.
    pub fn components(&self) -> (Vec<u32>, usize) {
        let adj = self.adjacency();
        let mut comp = vec![u32::MAX; self.nodes.len()];
        let mut n = 0u32;
        for s in 0..self.nodes.len() {
            if comp[s] != u32::MAX {
                continue;
            }
            let mut stack = vec![s as u32];
            comp[s] = n;
            while let Some(v) = stack.pop() {
                for &w in &adj[v as usize] {
                    if comp[w as usize] == u32::MAX {
                        comp[w as usize] = n;
                        stack.push(w);
                    }
                }
            }
            n += 1;
        }
        (comp, n as usize)
    }

    /// Checks indices are in range, no self loops, coordinates finite.
    pub fn validate(&self) -> Result<(), SkeletonError> {
        if self.nodes.is_empty() {
            return Err(SkeletonError::Empty);
        }
        if let Some(i) = self.nodes.iter().position(|p| !p.is_finite()) {
            return Err(SkeletonError::NonFinite { node: i });
        }
        let n = self.nodes.len();
        for (k, e) in self.edges.iter().enumerate() {
            for &i in e {
                if i as usize >= n {
                    return Err(SkeletonError::IndexOutOfRange { edge: k, index: i as usize, nodes: n });
                }
            }
            if e[0] == e[1] {
                return Err(SkeletonError::Invalid(format!("edge {} joins node {} to itself", k + 1, e[0] + 1)));
            }
        }
        if let Some(r) = &self.radii {
            if r.len() != n {
                return Err(SkeletonError::Invalid(format!("{} radii for {} nodes", r.len(), n)));
            }
        }
        Ok(())
    }
}
