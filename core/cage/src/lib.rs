//! Skeleton-driven cage generation (S. Casti, *Cages and Skeletons in Digital Animation*, ch. 4).
//!
//! One module per step of the thesis, in pipeline order, so a reader of the paper finds each:
//! * base complex (§4.1.2–§4.1.4): [`control_nodes`] → [`section`] (G_p, PCA, n-gon) →
//!   [`symmetry`] → [`tube`] + [`branch_joint`] (hull on a sphere, [`hull`], exact
//!   [`predicates`]) → [`assemble`]; figures in [`report`];
//! * valid cage (§4.1.5 and beyond): [`pre_inflate`] (along the field, thesis §4.1.5) →
//!   [`inflate`] (our guarded push-out) → [`validity`] (exact report, with [`intersect`]);
//!   [`proxy`] (quadric decimation for large meshes, §4.3.2).
//!
//! The cage type is [`cagelab_coords::Cage`] (positions + polygons + their fan triangulation),
//! the same one the app binds coordinates on, so every stage's output can be drawn, saved and bound.
//!
//! ```no_run
//! # use cagelab_cage::{base_complex, BaseOptions};
//! # let (mesh, skel) = (cagelab_mesh::TriMesh::default(), cagelab_skeleton::Skeleton::default());
//! let field = cagelab_field::Field::build(&mesh, &skel, &Default::default(), &mut |_| {}).unwrap();
//! let bending = cagelab_skeleton::bending::suggest(&skel, &Default::default()).unwrap();
//! let bc = base_complex(&mesh, &skel, &field, &bending, &BaseOptions::default(), &mut |_, _| {}).unwrap();
//! println!("{} vertices, {} faces", bc.cage.num_vertices(), bc.cage.polygons.len());
//! ```
//!
//! # What the base complex gives the later stages
//! [`BaseComplex`]: the cage; the sections (vertex k of section s is cage vertex s·n + k);
//! per vertex its section ([`BaseComplex::vertex_section`]) and control node; the mirror vertex
//! of every vertex when symmetry is on ([`BaseComplex::mirror`]: `mirror[i] = Some(j)`, with
//! `j == i` for a vertex on the plane) and the plane; the report.

// Index loops over small fixed arrays read better than zipped iterators; `!(x > 0.0)` is the
// deliberate NaN-rejecting form.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

pub mod assemble;
pub mod box_tree;
pub mod branch_joint;
pub mod control_nodes;
pub mod disjoint;
pub mod error;
pub mod hull;
pub mod inflate;
pub mod intersect;
mod memo;
pub(crate) mod par;
pub mod pca;
pub mod pipeline;
pub mod pre_inflate;
pub mod predicates;
pub mod proxy;
pub mod refine;
pub mod report;
pub mod section;
pub mod stubs;
pub mod side;
pub mod symmetry;
pub mod tighten;
pub mod tube;
pub mod untangle;
pub mod validity;
pub mod validity_json;

pub use cagelab_coords::Cage;
pub use control_nodes::{ControlKind, ControlNode};
pub use error::CageError;
pub use report::BaseReport;
pub use section::Section;
pub use symmetry::Plane;

use cagelab_field::Field;
use cagelab_mesh::TriMesh;
use cagelab_skeleton::bending::BendingNode;
use cagelab_skeleton::{branches, Skeleton};

/// What [`cut`] gives: control nodes, nodes per branch, sections, symmetry matching.
type Cut = (Vec<ControlNode>, Vec<control_nodes::BranchNodes>, Vec<Section>, Option<symmetry::Matching>);

/// *Symmetry* setting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SymmetryMode {
    /// Detect a reflection plane; use it when its error is ≤ `BaseOptions::symmetry_threshold`.
    Auto,
    Off,
    /// Use this plane (e.g. detected once per mesh and kept while the user edits).
    Plane(Plane),
}

/// Settings of [`base_complex`]. `Default` is the thesis's setup with quads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseOptions {
    /// Polygon sides of every section (3..=12). Default 4 (the thesis's quads).
    pub sides: usize,
    /// Seeds per section (thesis: 20) and their circle radius as a fraction of r(p) (thesis: 0.2).
    pub seeds: usize,
    pub radius_frac: f64,
    pub symmetry: SymmetryMode,
    /// Largest plane error (mean distance of the reflected surface / bbox diagonal) accepted in
    /// `Auto` mode. Default 0.01.
    pub symmetry_threshold: f64,
    /// Quads (and leaf caps) stay single polygons when non-planar by at most this fraction of
    /// their size; 0 triangulates everything (the thesis's cages). Default 0.05.
    pub flatness: f64,
    /// Bending nodes within `min_gap`·r of a leaf or branching node are ignored (warned). Default 0.1.
    pub min_gap: f64,
}

impl Default for BaseOptions {
    fn default() -> Self {
        BaseOptions {
            sides: 4,
            seeds: 20,
            radius_frac: 0.2,
            symmetry: SymmetryMode::Auto,
            symmetry_threshold: 0.01,
            flatness: 0.05,
            min_gap: 0.1,
        }
    }
}

/// The base complex and everything later stages need (see the crate docs).
#[derive(Clone, Debug, PartialEq)]
pub struct BaseComplex {
    pub cage: Cage,
    pub control_nodes: Vec<ControlNode>,
    /// One per control node, same order; vertex k of section s is cage vertex s·n + k.
    pub sections: Vec<Section>,
    /// #C: section (= control node) of each cage vertex; `u32::MAX` for a kept Steiner vertex.
    pub vertex_section: Vec<u32>,
    /// #C: mirror vertex under the symmetry plane (itself on the plane); None without symmetry
    /// or for a vertex whose section has no partner.
    pub mirror: Vec<Option<u32>>,
    pub plane: Option<Plane>,
    pub report: BaseReport,
}

impl BaseComplex {
    /// Symmetric vertex pairs (i < j), from [`BaseComplex::mirror`].
    pub fn symmetric_pairs(&self) -> Vec<[u32; 2]> {
        self.mirror
            .iter()
            .enumerate()
            .filter_map(|(i, m)| m.filter(|&j| (i as u32) < j).map(|j| [i as u32, j]))
            .collect()
    }
}

/// Build the base complex (thesis §4.1.3–§4.1.4).
///
/// * `mesh`: the skin M (V: #V×3, F: #F×3), the one `field` was built on;
/// * `skel`: the skeleton the bending nodes refer to (#N nodes; its branches are
///   `cagelab_skeleton::branches::branches(skel)`), inside M;
/// * `field`: the guiding field built for `skel` on `mesh`;
/// * `bending`: bending nodes (branch id, t) — the user's set or `bending::suggest`'s;
/// * `progress(stage, fraction)`: called at each stage with the overall fraction done; stages
///   "symmetry plane", "control nodes", "sections", "symmetry", "tubes", "branch joints",
///   "assemble", "done" (the middle ones again when a bending node is dropped).
///
/// Errors name the node, branch or branching node at fault (see [`CageError`]); the returned
/// cage is always closed, consistently oriented, 2-manifold and of the skeleton's genus.
pub fn base_complex(
    mesh: &TriMesh,
    skel: &Skeleton,
    field: &Field,
    bending: &[BendingNode],
    opts: &BaseOptions,
    progress: &mut dyn FnMut(&str, f64),
) -> Result<BaseComplex, CageError> {
    use report::now_ms;
    check_options(opts)?;
    skel.validate().map_err(|e| CageError::Skeleton(e.to_string().trim_end_matches('.').to_string()))?;
    let mut rep = BaseReport { sides: opts.sides, ..Default::default() };
    let mut clock = now_ms();
    let mut lap = |rep: &mut BaseReport, name: &str| {
        let t = now_ms();
        rep.stage_ms.push((name.to_string(), t - clock));
        clock = t;
    };
    let diag = field.bbox_diagonal();

    progress("symmetry plane", 0.0);
    let bs = branches::branches(skel);
    let (detected, plane) = symmetry_plane(mesh, field, opts);
    rep.symmetry_plane = detected.map(|d| d.plane);
    rep.symmetry_error = detected.map(|d| d.error);
    lap(&mut rep, "symmetry_plane");
    // Sections are cut, symmetrised and checked for contact; a bending node whose section touches
    // another one is dropped (warned) and the rest redone (sections come from a cache).
    let so = section::SectionOptions { sides: opts.sides, seeds: opts.seeds, radius_frac: opts.radius_frac };
    let mut cache: std::collections::HashMap<(u32, u64), Section> = std::collections::HashMap::new();
    let (_, ncomp) = skel.components();
    let cycles = skel.edges.len() as i64 - skel.nodes.len() as i64 + ncomp as i64;
    let mut joint_min = 1;
    let (nodes, sections, matching, asm) = loop {
        let (nodes, per, sections, matching) =
            cut(skel, &bs, field, bending, &so, opts.min_gap, joint_min, plane, &mut cache, &mut rep.warnings, progress)?;
        match assemble::assemble(&sections, &per, &skel.nodes, cycles, opts.flatness, progress) {
            Ok(asm) => break (nodes, sections, matching, asm),
            Err(CageError::Topology(m)) if joint_min == 1 => {
                joint_min = 2;
                rep.warnings.push(format!(
                    "the first assembly was not a valid cage ({m}); retried with two sections on every branch between \
                     two branching nodes"
                ));
            }
            Err(e) => return Err(e),
        }
    };
    rep.control_nodes = nodes.len();
    rep.bending_nodes = nodes.iter().filter(|c| matches!(c.kind, ControlKind::Bending(_))).count();
    rep.leaves = nodes.iter().filter(|c| matches!(c.kind, ControlKind::Leaf(_))).count();
    rep.middle_sections = nodes.iter().filter(|c| matches!(c.kind, ControlKind::Middle)).count();
    rep.branches = bs.len();
    rep.branching_nodes = skel.valences().iter().filter(|&&d| d >= 3).count();
    rep.sections = sections.len();
    for s in &sections {
        rep.traces += s.seeds;
        rep.traces_reached += s.hits.len();
    }
    let n = opts.sides;
    let mut mirror = Vec::new();
    if let (Some(pl), Some(m)) = (plane, matching) {
        rep.symmetry_plane = Some(pl);
        rep.symmetry_used = true;
        rep.sections_paired = 2 * m.pairs.len();
        rep.sections_self_symmetric = m.selfs.len();
        mirror = m.mirror.iter().flat_map(|v| v.iter().map(|x| x.map(|(s, k)| s * n as u32 + k))).collect::<Vec<_>>();
    }
    lap(&mut rep, "sections_symmetry_assembly");
    mirror.resize(asm.cage.num_vertices(), None);
    if let Some(pl) = plane {
        rep.symmetry_residual = mirror
            .iter()
            .enumerate()
            .filter_map(|(i, m)| {
                m.map(|j| (pl.reflect(asm.cage.positions[i]) - asm.cage.positions[j as usize]).length())
            })
            .fold(0.0, f64::max)
            / diag;
    }
    rep.steiner_added = asm.steiner_added;
    rep.steiner_removed = asm.steiner_removed;
    rep.vertices = asm.cage.num_vertices();
    rep.faces = asm.cage.polygons.len();
    rep.triangles = asm.cage.polygons.iter().filter(|p| p.len() == 3).count();
    rep.quads = asm.cage.polygons.iter().filter(|p| p.len() == 4).count();
    rep.ngons = rep.faces - rep.triangles - rep.quads;
    rep.genus = asm.genus;
    rep.skeleton_cycles = cycles;
    rep.components = asm.components;
    progress("done", 1.0);
    Ok(BaseComplex {
        cage: asm.cage,
        control_nodes: nodes,
        sections,
        vertex_section: asm.vertex_section,
        mirror,
        plane,
        report: rep,
    })
}

/// The plane `opts.symmetry` asks for: (the detected plane in `Auto` mode, the plane used —
/// the detected one only when its error is ≤ `opts.symmetry_threshold`).
fn symmetry_plane(mesh: &TriMesh, field: &Field, opts: &BaseOptions) -> (Option<symmetry::Detected>, Option<Plane>) {
    match opts.symmetry {
        SymmetryMode::Off => (None, None),
        SymmetryMode::Plane(p) => (None, Some(p)),
        SymmetryMode::Auto => {
            let d = symmetry::detect(mesh, field.mesh_query(), 400);
            (d, d.filter(|d| d.error <= opts.symmetry_threshold).map(|d| d.plane))
        }
    }
}

/// The sections [`base_complex`] cuts for these settings, without assembling them: what the app
/// draws while the user adjusts Sides, the seeds or the bending nodes. Same inputs as
/// [`base_complex`] (`opts.flatness` unused); these are the sections of its first assembly
/// attempt (if that one fails it retries with two sections on branches between branching nodes).
pub fn preview_sections(
    mesh: &TriMesh,
    skel: &Skeleton,
    field: &Field,
    bending: &[BendingNode],
    opts: &BaseOptions,
) -> Result<SectionPreview, CageError> {
    check_options(opts)?;
    skel.validate().map_err(|e| CageError::Skeleton(e.to_string().trim_end_matches('.').to_string()))?;
    let (_, plane) = symmetry_plane(mesh, field, opts);
    let so = section::SectionOptions { sides: opts.sides, seeds: opts.seeds, radius_frac: opts.radius_frac };
    let mut warnings = Vec::new();
    let bs = branches::branches(skel);
    let (control_nodes, _, sections, _) =
        cut(skel, &bs, field, bending, &so, opts.min_gap, 1, plane, &mut Default::default(), &mut warnings, &mut |_, _| {})?;
    Ok(SectionPreview { control_nodes, sections, plane, warnings })
}

/// What [`preview_sections`] gives: #S control nodes and their sections (same order), the
/// symmetry plane used, the warnings (dropped bending nodes, moved leaves).
#[derive(Clone, Debug, PartialEq)]
pub struct SectionPreview {
    pub control_nodes: Vec<ControlNode>,
    pub sections: Vec<Section>,
    pub plane: Option<Plane>,
    pub warnings: Vec<String>,
}

/// Control nodes and their sections (symmetrised about `plane` when given), the loop of
/// [`base_complex`] before assembly: a bending node whose section touches another section is
/// dropped and a touching leaf section moves inward, each warned into `warnings`, until no pair
/// touches (or nothing is left to move). `cache`: sections by (branch, t), reused across calls.
/// Returns (control nodes #S, nodes per branch, sections #S, the symmetry matching).
#[allow(clippy::too_many_arguments)]
fn cut(
    skel: &Skeleton,
    bs: &[branches::Branch],
    field: &Field,
    bending: &[BendingNode],
    so: &section::SectionOptions,
    min_gap: f64,
    joint_min: usize,
    plane: Option<Plane>,
    cache: &mut std::collections::HashMap<(u32, u64), Section>,
    warnings: &mut Vec<String>,
    progress: &mut dyn FnMut(&str, f64),
) -> Result<Cut, CageError> {
    let mut skip = vec![false; bending.len()];
    let mut leaf_steps: std::collections::HashMap<u32, u32> = std::collections::HashMap::new();
    // a leaf's section moves inward (10 % of the gap to its neighbour per step) at most this often,
    // whether it touched another section or found no room at the tip
    const MAX_LEAF_STEPS: u32 = 5;
    let can_step = |steps: &std::collections::HashMap<u32, u32>, v: u32| steps.get(&v).copied().unwrap_or(0) < MAX_LEAF_STEPS;
    loop {
        progress("control nodes", 0.1);
        let kept: Vec<usize> = (0..bending.len()).filter(|&i| !skip[i]).collect();
        let list: Vec<BendingNode> = kept.iter().map(|&i| bending[i]).collect();
        let radius = |p: glam::DVec3| field.max_ball_radius(p);
        let (mut nodes, per, warns) =
            control_nodes::control_nodes(skel, bs, &list, &radius, min_gap, joint_min)?;
        for cn in nodes.iter_mut() {
            if let ControlKind::Bending(i) = cn.kind {
                cn.kind = ControlKind::Bending(kept[i as usize] as u32);
            }
        }
        let mut warns = warns;
        slide_leaves_inside(&mut nodes, skel, bs, field, &mut warns)?;
        // leaves whose section touched another one move inward by steps of 10 % of the gap to
        // their neighbouring control node
        for bn in &per {
            let m = bn.nodes.len();
            let ends: &[(usize, Option<usize>)] =
                if m == 1 { &[(0, None)] } else { &[(0, Some(1)), (m - 1, Some(m - 2))] };
            for &(pos_in, nb) in ends {
                let k = bn.nodes[pos_in];
                let ControlKind::Leaf(v) = nodes[k as usize].kind else { continue };
                let Some(&steps) = leaf_steps.get(&v) else { continue };
                let t0 = nodes[k as usize].t;
                let other = nb.map_or(if t0 < 0.5 { 1.0 } else { 0.0 }, |j| nodes[bn.nodes[j] as usize].t);
                let cn = &mut nodes[k as usize];
                cn.t += 0.1 * steps as f64 * (other - cn.t);
                let b = &bs[cn.branch as usize];
                cn.position = b.point_at(skel, cn.t);
                cn.tangent = control_nodes::smooth_tangent(skel, b, cn.t, field.max_ball_radius(cn.position));
            }
        }
        // Sections not in the cache are cut in parallel (each traces its own seeds); the first
        // error in node order is the one reported, as a serial loop would.
        progress("sections", 0.15);
        let key = |cn: &ControlNode| (cn.branch, cn.t.to_bits());
        let mut todo: Vec<usize> = Vec::new();
        for (i, cn) in nodes.iter().enumerate() {
            if !cache.contains_key(&key(cn)) && todo.iter().all(|&j| key(&nodes[j]) != key(cn)) {
                todo.push(i);
            }
        }
        let made = par::map(&todo, |&i| section::section(field, i as u32, &nodes[i], so));
        // a leaf at the very end of a thin tip can leave no room for a section (every seed's
        // trace leaves the field's volume there): it moves inward as a touching one does
        let mut retry = Vec::new();
        for (&i, s) in todo.iter().zip(made) {
            match (s, nodes[i].kind) {
                (Ok(s), _) => {
                    cache.insert(key(&nodes[i]), s);
                }
                (Err(e), ControlKind::Leaf(v)) if can_step(&leaf_steps, v) => retry.push((v, e)),
                (Err(e), _) => return Err(e),
            }
        }
        if !retry.is_empty() {
            for (v, e) in retry {
                *leaf_steps.entry(v).or_insert(0) += 1;
                warnings.push(format!("{e} Leaf node {}'s section moved inward", v + 1));
            }
            continue;
        }
        progress("sections", 0.7);
        let mut sections = Vec::with_capacity(nodes.len());
        for (i, cn) in nodes.iter().enumerate() {
            let mut s = cache[&key(cn)].clone();
            s.node = i as u32;
            sections.push(s);
        }
        let matching = plane.as_ref().map(|pl| {
            progress("symmetry", 0.7);
            symmetry::symmetrize(&mut sections, pl)
        });
        let polys: Vec<&[glam::DVec3]> = sections.iter().map(|s| s.points.as_slice()).collect();
        let touching = disjoint::touching_pairs(&polys);
        let drop = touching.iter().find_map(|&(i, j)| {
            [j, i].into_iter().find_map(|k| match nodes[k].kind {
                ControlKind::Bending(b) => Some((b as usize, i, j)),
                _ => None,
            })
        });
        match drop {
            Some((b, i, j)) => {
                skip[b] = true;
                warnings.push(format!(
                    "the sections at {} and {} intersect; bending node {} dropped",
                    nodes[i].describe(),
                    nodes[j].describe(),
                    b + 1
                ));
            }
            None => {
                let leaf = touching.iter().find_map(|&(i, j)| {
                    [j, i].into_iter().find_map(|k| match nodes[k].kind {
                        ControlKind::Leaf(v) if can_step(&leaf_steps, v) => Some((v, i, j)),
                        _ => None,
                    })
                });
                if let Some((v, i, j)) = leaf {
                    *leaf_steps.entry(v).or_insert(0) += 1;
                    warnings.push(format!(
                        "the sections at {} and {} intersect; leaf node {}'s section moved inward",
                        nodes[i].describe(),
                        nodes[j].describe(),
                        v + 1
                    ));
                    continue;
                }
                for &(i, j) in &touching {
                    warns.push(format!(
                        "the sections at {} and {} intersect",
                        nodes[i].describe(),
                        nodes[j].describe()
                    ));
                }
                warnings.extend(warns);
                return Ok((nodes, per, sections, matching));
            }
        }
    }
}

/// A leaf joint on or outside the skin (common in rigs): its section slides inward along the
/// branch (warned); an error names the leaf when the whole branch is outside.
fn slide_leaves_inside(
    nodes: &mut [ControlNode],
    skel: &Skeleton,
    bs: &[branches::Branch],
    field: &Field,
    warnings: &mut Vec<String>,
) -> Result<(), CageError> {
    let q = field.mesh_query();
    let diag = field.bbox_diagonal();
    let ok = |p: glam::DVec3| q.winding_number(p).abs() > 0.5 && field.max_ball_radius(p) > 1e-6 * diag;
    for cn in nodes.iter_mut() {
        let ControlKind::Leaf(v) = cn.kind else { continue };
        if ok(cn.position) {
            continue;
        }
        let b = &bs[cn.branch as usize];
        let dir = if cn.t < 0.5 { 1.0 } else { -1.0 };
        let Some(t) = (1..=32).map(|k| cn.t + dir * 0.5 * k as f64 / 32.0).find(|&t| ok(b.point_at(skel, t))) else {
            return Err(CageError::Section {
                node: cn.describe(),
                reason: format!("branch {} lies outside the mesh", cn.branch),
            });
        };
        cn.t = t;
        cn.position = b.point_at(skel, t);
        cn.tangent = control_nodes::smooth_tangent(skel, b, t, field.max_ball_radius(cn.position));
        warnings.push(format!(
            "leaf node {} lies on or outside the skin; its section moved inward (t {:.3})",
            v + 1,
            t
        ));
    }
    Ok(())
}

fn check_options(o: &BaseOptions) -> Result<(), CageError> {
    if !(3..=12).contains(&o.sides) {
        return Err(CageError::Options(format!("sides must be 3 to 12 (got {})", o.sides)));
    }
    if o.seeds < o.sides || o.seeds > 10_000 {
        return Err(CageError::Options(format!("seeds must be {} to 10000 (got {})", o.sides, o.seeds)));
    }
    if !(o.radius_frac > 0.0 && o.radius_frac < 1.0) {
        return Err(CageError::Options(format!("the seed radius fraction must be in (0, 1) (got {})", o.radius_frac)));
    }
    for (name, v) in
        [("symmetry threshold", o.symmetry_threshold), ("flatness", o.flatness), ("minimum gap", o.min_gap)]
    {
        if !(v.is_finite() && v >= 0.0) {
            return Err(CageError::Options(format!("the {name} must be a finite number ≥ 0 (got {v})")));
        }
    }
    if let SymmetryMode::Plane(p) = o.symmetry {
        if !(p.normal.is_finite() && (p.normal.length() - 1.0).abs() < 1e-6 && p.offset.is_finite()) {
            return Err(CageError::Options("the symmetry plane needs a unit normal and a finite offset".into()));
        }
    }
    Ok(())
}
