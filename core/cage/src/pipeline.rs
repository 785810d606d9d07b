//! *Auto cage* in one call: automatic skeleton → suggested bending nodes → field → base complex →
//! pre-inflation → inflation → validity, with the fallback ladder of issue 16:
//! 1. `Direct`: inflation reached VALID (with the first margin, or a wider one: each base
//!    complex is inflated with `margins` in turn until one gives VALID);
//! 2. `BendingAdded(k)`: it did not; bending nodes were added (the thesis's manual remedy,
//!    §6.1, made automatic) — halfway through each tube segment whose triangles blocked the last
//!    step, and on the skeleton next to the persistent violations — and the cage regenerated,
//!    k nodes in all;
//! 3. `Invalid`: still not VALID after `fallback_rounds`; the report says what and where.
//!
//! Large meshes (more faces than `proxy_faces`) go through a quadric-decimated proxy for the
//! skeleton, field, base complex and pre-inflation; inflation and validity use the full mesh.

use crate::inflate::{inflate, inflate_with_patience, InflateOptions, Inflated};
use crate::pre_inflate::{pre_inflate, PreInflateOptions};
use crate::report::now_ms;
use crate::tighten::{tighten, tighten_loose, LooseOptions, TightenOptions};
use crate::untangle::untangle;
use crate::validity::{self, Mirror, ValidityOptions, ValidityReport};
use crate::memo::{self, Memo};
use crate::{base_complex, proxy, refine, BaseComplex, BaseOptions, Cage, CageError};
use cagelab_field::{Field, FieldOptions};
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::{DVec3, TriMesh};
use cagelab_skeleton::bending::{self, BendingNode, SuggestOptions};
use cagelab_skeleton::{auto, branches, Skeleton};

/// Which rung of the fallback ladder produced the result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FallbackPath {
    Direct,
    BendingAdded(usize),
    /// VALID after splitting cage edges where the inflation was stuck (bending nodes added before,
    /// vertices added by the splits).
    Refined { bending: usize, vertices: usize },
    Invalid,
}

impl FallbackPath {
    pub fn describe(&self) -> String {
        match self {
            FallbackPath::Direct => "direct".into(),
            FallbackPath::BendingAdded(k) => format!("{k} bending node(s) added"),
            FallbackPath::Refined { bending: 0, vertices } => format!("{vertices} vertices added by local refinement"),
            FallbackPath::Refined { bending, vertices } => {
                format!("{bending} bending node(s) and {vertices} vertices (local refinement) added")
            }
            FallbackPath::Invalid => "invalid".into(),
        }
    }
}

/// Settings of every stage.
#[derive(Clone, Debug)]
pub struct AutoOptions {
    pub skeleton: auto::AutoOptions,
    pub suggest: SuggestOptions,
    pub field: FieldOptions,
    pub base: BaseOptions,
    pub pre: PreInflateOptions,
    pub inflate: InflateOptions,
    /// Meshes with more faces go through a decimated proxy (this many faces). 0: never.
    pub proxy_faces: usize,
    /// Rounds of "add bending nodes and regenerate" before giving up.
    pub fallback_rounds: usize,
    /// Rounds of local refinement (rung 3), and edges split per round (before mirroring).
    pub refine_rounds: usize,
    pub refine_edges: usize,
    /// Tightening of a VALID result ([`crate::tighten`]); None: off.
    pub tighten: Option<TightenOptions>,
    /// Refinement where the tightened cage stays loose ([`crate::tighten::tighten_loose`]);
    /// None: off. Needs `tighten`.
    pub loose: Option<LooseOptions>,
    /// Inflation margins (fractions of the diagonal) tried in order on each base complex before
    /// the next rung: a wider one gives the pushes more room to clear a thin gap (homer_simple
    /// VALID at 5e-3, not at 2e-3), at the cost of tightness.
    pub margins: Vec<f64>,
    /// A skeleton to start from instead of the automatic one (radii measured; `cagelab cage
    /// --skeleton`). None: automatic.
    pub given_skeleton: Option<Skeleton>,
    /// Bending nodes to start from instead of the suggestion (`--bending FILE|none`). None: suggested.
    pub given_bending: Option<Vec<BendingNode>>,
    /// Leaf branches sticking out of their junction's ball by less than this many of their own radii get no tube
    /// ([`crate::stubs`]); 0: keep all. Not applied to a given skeleton.
    pub stub_ratio: f64,
    /// Last rung: when still INVALID, the leaf branches that own the persistent violations get
    /// no tube of their own (their limb goes into the neighbouring tube) and the cage is cut
    /// again, this many times. 0: off.
    pub merge_rounds: usize,
    /// After that, when still INVALID and the bending nodes were suggested: the same skeleton
    /// without the bending nodes on the branches owning the violations, then without any
    /// (straight tubes between the joints), each kept only if it ends VALID.
    pub straight_rung: bool,
    /// The merging rung first shortens the stuck leaf branches by this fraction of their length
    /// at the tip ([`crate::stubs::trim_leaf_branches`]) before it drops them. 0: off.
    pub trim_frac: f64,
    /// When the direct pass is INVALID, first try it once more with its stuck leaf branches
    /// shortened at the tip (`trim_frac`), kept only if VALID directly, before the bending-node
    /// rungs (cow: 12.6 s of ladder before the trimmed pass that was VALID in 0.9 s).
    pub trim_first: bool,
    /// Inflation patience of the rungs after the main pass (shortened / merged limbs, straight
    /// tubes; at most `inflate.patience`). Each is a try on another skeleton or other bending
    /// nodes, kept only if it does better, so one that stalls is given up sooner than the main
    /// pass (25). 12 against 25 on the 18 shared meshes: the same cages but armadillo's (2.229 ->
    /// 2.303) and elephant's (2.707 -> 1.996, 126 -> 80 vertices, 147 -> 70 s); the table 212 ->
    /// 160 s. 12 everywhere was faster still (134 s) but sent knight past its bending-node rung
    /// (1.8 -> 11 s); 16 gave 194 s. Armadillo on the finer field alone needs 25.
    pub rung_patience: usize,
    /// The whole ladder runs first on a field of at most this many coarse unknowns (cheaper, and
    /// tighter on 15 of the 18 shared meshes: ogre 3.135 -> 1.971, cow 3.043 -> 2.778), then on
    /// `field` when that ends INVALID (elephant). 0: `field` only.
    pub coarse_field_unknowns: usize,
}

impl Default for AutoOptions {
    fn default() -> Self {
        AutoOptions {
            // The skeleton's tip walk (issue 12) puts leaf sections at the tips, where inflation
            // does not cope yet: horse goes VALID (92 vertices) → INVALID (144, 80 self-intersecting
            // pairs). The cage keeps the leaves where thinning leaves them until it does. The
            // finer grids on thin parts (fingers, toes) do the same: dinopet goes VALID → INVALID
            // (296 vertices, 7 self-intersecting pairs, 130 mesh vertices outside).
            skeleton: auto::AutoOptions { reach_tips: false, refine: false, sheets: false, ..auto::AutoOptions::default() },
            suggest: SuggestOptions::default(),
            field: FieldOptions::default(),
            base: BaseOptions::default(),
            pre: PreInflateOptions::default(),
            inflate: InflateOptions::default(),
            proxy_faces: proxy::DEFAULT_PROXY_FACES,
            fallback_rounds: 2,
            refine_rounds: 4,
            refine_edges: 16,
            tighten: Some(TightenOptions::default()),
            loose: Some(LooseOptions::default()),
            margins: vec![InflateOptions::default().margin, 5e-3],
            given_skeleton: None,
            given_bending: None,
            // The arm's thumb and a knuckle stick out 0.5 and 1.3 of their radii: INVALID with
            // them (859 mesh vertices outside), VALID without (direct, 36 vertices, 1.969).
            stub_ratio: 1.5,
            merge_rounds: 2,
            straight_rung: true,
            trim_frac: 0.3,
            coarse_field_unknowns: 150_000,
            trim_first: true,
            rung_patience: 12,
        }
    }
}

/// Everything *Auto cage* produced, each stage's result kept so it stays editable.
#[derive(Clone, Debug)]
pub struct AutoCage {
    /// The final cage (VALID unless `path == Invalid`; `report.valid` is the word).
    pub cage: Cage,
    pub report: ValidityReport,
    pub path: FallbackPath,
    pub skeleton: Skeleton,
    /// The inflation margin of the result (one of `AutoOptions::margins`).
    pub margin: f64,
    /// Bending nodes used for the final base complex (suggested + added by the fallback).
    pub bending: Vec<BendingNode>,
    pub added_bending: Vec<BendingNode>,
    /// Suggested bending nodes dropped because the tube folded there (untangling could not
    /// separate the sections next to them).
    pub dropped_bending: Vec<BendingNode>,
    /// Limbs (leaf branches) merged into their neighbours' tubes by the last rung.
    pub merged_limbs: usize,
    /// Suggested bending nodes dropped by the straight-tube rung (0: not taken).
    pub straightened: usize,
    /// Limbs (leaf branches) shortened at their tips by the merging rung.
    pub trimmed_limbs: usize,
    /// The coarse field's ladder ended INVALID and this result is the finer field's.
    pub finer_field: bool,
    /// Cage vertices added by local refinement (the cage has the base complex's plus these),
    /// the loose refinement's included.
    pub refined_vertices: usize,
    /// Of those, the vertices added where the VALID cage stayed loose ([`crate::tighten::tighten_loose`]).
    pub loose_vertices: usize,
    /// The cage's mirror (vertex pairs extended to the added vertices); None: not symmetric.
    pub mirror: Option<Mirror>,
    pub base: BaseComplex,
    pub pre_inflated: Cage,
    pub inflate_iterations: usize,
    pub blocked_moves: usize,
    /// Cage triangle pairs that blocked the last inflation step.
    pub blocked_pairs: Vec<[u32; 2]>,
    /// Per inflation iteration: (violations, largest move).
    pub inflate_log: Vec<(usize, f64)>,
    /// Faces of the proxy the skeleton/field/base complex came from (None: the full mesh).
    pub proxy_faces: Option<usize>,
    /// (stage, milliseconds), in order.
    pub stage_ms: Vec<(String, f64)>,
}

impl AutoCage {
    /// Put `earlier`'s stage times (the passes a rung ran before this result's) in front of this
    /// result's own, which are named "`tag`: stage".
    fn after_stages(&mut self, earlier: Vec<(String, f64)>, tag: &str) {
        let mut ms = earlier;
        ms.extend(self.stage_ms.iter().map(|(n, t)| (format!("{tag}: {n}"), *t)));
        self.stage_ms = ms;
    }

    /// The path taken, with the inflation margin when it was not the first one tried, e.g.
    /// "direct, margin 5.0e-3 of the diagonal".
    pub fn path_text(&self) -> String {
        let mut d = self.path.describe();
        if self.straightened > 0 {
            d += &format!(", straight tubes ({} suggested bending node(s) dropped)", self.straightened);
        }
        if self.finer_field {
            d += ", on the finer field";
        }
        if self.trimmed_limbs > 0 {
            d += &format!(", {} limb(s) shortened at the tip", self.trimmed_limbs);
        }
        if self.merged_limbs > 0 {
            d += &format!(", {} limb(s) merged into the neighbouring tubes", self.merged_limbs);
        }
        if self.loose_vertices > 0 {
            d += &format!(", {} vertices added where the cage was loose", self.loose_vertices);
        }
        if !self.dropped_bending.is_empty() {
            d += &format!(", {} folding bending node(s) dropped", self.dropped_bending.len());
        }
        if self.margin != InflateOptions::default().margin && self.path != FallbackPath::Invalid {
            format!("{d}, margin {:.1e} of the diagonal", self.margin)
        } else {
            d
        }
    }
}

/// The skeleton *Auto cage* cuts the cage from: the automatic one (`opts.skeleton`) without its
/// stubs (`opts.stub_ratio`, [`crate::stubs`]). `mesh` (V: #V×3, F: #F×3) with its query `q`.
pub fn auto_skeleton(mesh: &TriMesh, q: &MeshQuery, opts: &AutoOptions) -> Result<Skeleton, CageError> {
    auto::skeletonize_with(mesh, q, &opts.skeleton, &mut |_| {})
        .map(|s| crate::stubs::drop_stubs(&s, opts.stub_ratio).0)
        .map_err(|e| CageError::Skeleton(e.to_string().trim_end_matches('.').to_string()))
}

/// The cage's mirror (plane + vertex pairs, self-pairs on the plane) from the base complex.
pub fn mirror_of(bc: &BaseComplex) -> Option<Mirror> {
    let pl = bc.plane?;
    let pairs: Vec<[u32; 2]> =
        bc.mirror.iter().enumerate().filter_map(|(i, m)| m.filter(|&j| i as u32 <= j).map(|j| [i as u32, j])).collect();
    Some(Mirror { normal: pl.normal, offset: pl.offset, pairs })
}

/// Run the pipeline on `mesh` (V: #V×3, F: #F×3, closed). `progress(stage, fraction of the
/// whole)`; `cancel()` true aborts between stages (and between inflation iterations) with
/// `Err(CageError::Options("cancelled"))`, so the caller keeps its previous state.
pub fn auto_cage(
    mesh: &TriMesh,
    opts: &AutoOptions,
    progress: &mut dyn FnMut(&str, f64),
    cancel: &dyn Fn() -> bool,
) -> Result<AutoCage, CageError> {
    let memo = Memo::default();
    let memo = &memo;
    let coarse = opts.coarse_field_unknowns;
    if coarse == 0 || coarse >= opts.field.max_unknowns {
        return auto_cage_ladder(mesh, opts, memo, progress, cancel);
    }
    // The whole ladder on the coarser field first; the finer one only when that ends INVALID.
    let o = AutoOptions { field: FieldOptions { max_unknowns: coarse, ..opts.field.clone() }, coarse_field_unknowns: 0, ..opts.clone() };
    let r = auto_cage_ladder(mesh, &o, memo, progress, cancel)?;
    if r.report.valid {
        return Ok(r);
    }
    progress("finer field", 0.3);
    let o = AutoOptions { coarse_field_unknowns: 0, ..opts.clone() };
    let mut r2 = auto_cage_ladder(mesh, &o, memo, progress, cancel)?;
    r2.finer_field = true;
    r2.after_stages(r.stage_ms, "finer field");
    Ok(r2)
}

/// Inflation patience of the tries before the full ladder ([`AutoOptions::trim_first`]): the
/// direct pass and the same with its stuck limbs shortened. An inflation that reaches VALID seldom
/// stalls; one that does not would spend its whole patience there.
const TRY_PATIENCE: usize = 8;

/// `opts.inflate` with its patience at most `p` (the tries' [`TRY_PATIENCE`], the later rungs'
/// [`AutoOptions::rung_patience`]).
fn inflate_patience_at_most(opts: &AutoOptions, p: usize) -> InflateOptions {
    InflateOptions { patience: opts.inflate.patience.min(p), ..opts.inflate.clone() }
}

/// [`auto_cage`] with one field: the ladder from *direct* to *straight tubes*.
fn auto_cage_ladder(
    mesh: &TriMesh,
    opts: &AutoOptions,
    memo: &Memo,
    progress: &mut dyn FnMut(&str, f64),
    cancel: &dyn Fn() -> bool,
) -> Result<AutoCage, CageError> {
    let mut spent = Vec::new();
    if opts.trim_first && opts.trim_frac > 0.0 && opts.merge_rounds > 0 && opts.given_bending.is_none() {
        // A quick try: with the short patience a direct pass that stalls stops early, and the
        // full ladder's direct pass below goes on from where it stopped (the memo), so nothing
        // is run twice. Cow 2.9 -> 2.1 s, homer 2.0 -> 1.3 s, the same cages.
        let o = AutoOptions { fallback_rounds: 0, refine_rounds: 0, inflate: inflate_patience_at_most(opts, TRY_PATIENCE), ..opts.clone() };
        let d = auto_cage_once(mesh, &o, memo, progress, cancel)?;
        if d.report.valid {
            return Ok(d);
        }
        let limbs = stuck_limbs(mesh, &d, &opts.field, memo);
        if !limbs.is_empty() {
            progress("shortening limbs", 0.4);
            let skel = crate::stubs::trim_leaf_branches(&d.skeleton, &limbs, opts.trim_frac);
            // Kept only if VALID, so it need not wait long for progress either (the same short
            // patience as the direct try's).
            let o = AutoOptions { given_skeleton: Some(skel), ..o };
            let mut t = auto_cage_once(mesh, &o, memo, &mut |_, _| {}, cancel)?;
            if t.report.valid {
                t.trimmed_limbs = limbs.len();
                t.after_stages(d.stage_ms, "trimmed first");
                return Ok(t);
            }
            spent = d.stage_ms.into_iter().chain(t.stage_ms).map(|(n, ms)| (format!("tried trimmed first: {n}"), ms)).collect();
        }
    }
    let mut r = auto_cage_once(mesh, opts, memo, progress, cancel)?;
    spent.append(&mut r.stage_ms);
    r.stage_ms = spent;
    let r = merge_stuck_limbs(mesh, opts, memo, r, progress, cancel)?;
    let is_added = |b: &BendingNode| r.added_bending.iter().any(|a| a.branch == b.branch && a.t == b.t);
    let sugg: Vec<BendingNode> = r.bending.iter().filter(|b| !is_added(b)).cloned().collect();
    let suggested = sugg.len();
    if r.report.valid || !opts.straight_rung || opts.given_bending.is_some() || suggested == 0 {
        return Ok(r);
    }
    // Last rung: the same skeleton with fewer bending nodes — first none on the branches that own
    // the persistent violations, then none at all (straight tubes between the joints). Fewer
    // sections fold less: beast and cow INVALID -> VALID, elephant with merged limbs too.
    let owners = violation_owners(mesh, &r, &opts.field, memo);
    let targeted: Vec<BendingNode> = sugg.iter().filter(|b| !owners.contains(&b.branch)).cloned().collect();
    let mut tries = vec![Vec::new()];
    if !targeted.is_empty() && targeted.len() < suggested {
        tries.insert(0, targeted);
    }
    for keep in tries {
        progress("straight tubes", 0.92);
        let o = AutoOptions { given_skeleton: Some(r.skeleton.clone()), given_bending: Some(keep.clone()), inflate: inflate_patience_at_most(opts, opts.rung_patience), ..opts.clone() };
        let r2 = auto_cage_once(mesh, &o, memo, &mut |_, _| {}, cancel)?;
        let mut r2 = merge_stuck_limbs(mesh, &o, memo, r2, progress, cancel)?;
        if r2.report.valid {
            r2.straightened = suggested - keep.len();
            r2.after_stages(r.stage_ms, "straight");
            return Ok(r2);
        }
    }
    Ok(r)
}

/// The merging rung of [`auto_cage`] on the result `r` of one pass with `opts`.
fn merge_stuck_limbs(
    mesh: &TriMesh,
    opts: &AutoOptions,
    memo: &Memo,
    r: AutoCage,
    progress: &mut dyn FnMut(&str, f64),
    cancel: &dyn Fn() -> bool,
) -> Result<AutoCage, CageError> {
    // Violations left: a round that does not end VALID but leaves fewer is kept for the next.
    let left = |r: &AutoCage| {
        let p = &r.report;
        p.outside.len() + p.too_close.len() + p.triangles_crossing_mesh.len() + p.self_intersections.len()
    };
    let orig = r;
    let mut r = orig.clone();
    for _ in 0..opts.merge_rounds {
        if r.report.valid {
            break;
        }
        let limbs = stuck_limbs(mesh, &r, &opts.field, memo);
        if limbs.is_empty() {
            break;
        }
        // First shorten the stuck limbs at their tips (their leaf sections leave the crowded
        // ends: toes, claws), then give them no tube at all.
        let mut tries = Vec::new();
        if opts.trim_frac > 0.0 {
            tries.push((true, crate::stubs::trim_leaf_branches(&r.skeleton, &limbs, opts.trim_frac)));
        }
        tries.push((false, crate::stubs::drop_leaf_branches(&r.skeleton, &limbs)));
        let mut best: Option<AutoCage> = None;
        for (trimmed, skel) in tries {
            progress(if trimmed { "shortening limbs" } else { "merging limbs" }, 0.9);
            let o = AutoOptions { given_skeleton: Some(skel), given_bending: None, merge_rounds: 0, inflate: inflate_patience_at_most(opts, opts.rung_patience), ..opts.clone() };
            let mut r2 = auto_cage_once(mesh, &o, memo, &mut |_, _| {}, cancel)?;
            r2.merged_limbs = r.merged_limbs + if trimmed { 0 } else { limbs.len() };
            r2.trimmed_limbs = r.trimmed_limbs + if trimmed { limbs.len() } else { 0 };
            let tag = if trimmed { "trimmed" } else { "merged" };
            r2.after_stages(r.stage_ms.clone(), tag);
            let better = best.as_ref().map_or(left(&r2) < left(&r), |b| left(&r2) < left(b));
            let valid = r2.report.valid;
            if valid || better {
                best = Some(r2);
            }
            if valid {
                break;
            }
        }
        match best {
            Some(b) => r = b,
            None => break,
        }
    }
    // An INVALID end keeps the skeleton the user had (and the time spent).
    if r.report.valid {
        return Ok(r);
    }
    let mut o = orig;
    o.stage_ms = r.stage_ms;
    Ok(o)
}

/// Per branch of `branches(&r.skeleton)` how many of the persistent violations of an INVALID
/// result it owns (mesh vertices outside or too close, centroids of cage triangles crossing the
/// mesh, each owned by the branch nearest to the end of its way in along −∇f), and the total.
fn violation_counts(mesh: &TriMesh, r: &AutoCage, field: &FieldOptions, memo: &Memo) -> (Vec<branches::Branch>, Vec<usize>, usize) {
    let s = &r.skeleton;
    let rep = &r.report;
    let m = mesh.positions.as_slice();
    let mut pts: Vec<DVec3> = rep.outside.iter().chain(&rep.too_close).map(|&i| m[i as usize]).collect();
    for &t in &rep.triangles_crossing_mesh {
        if let Some(tri) = r.cage.triangles.get(t as usize) {
            pts.push(tri.iter().map(|&v| r.cage.positions[v as usize]).sum::<DVec3>() / 3.0);
        }
    }
    let bs = branches::branches(s);
    let mut count = vec![0usize; bs.len()];
    if pts.is_empty() {
        return (bs, count, 0);
    }
    let ends: Vec<DVec3> = match memo.field(memo::fingerprint(mesh), s, field, || Field::build(mesh, s, field, &mut |_| {})) {
        Ok(f) => ways_in(s, &f.field, &pts).into_iter().map(|w| *w.last().unwrap_or(&DVec3::ZERO)).collect(),
        Err(_) => skeleton_anchors(s, &pts),
    };
    for e in ends {
        if let Some((b, _)) = branches::nearest_on_any(s, &bs, e) {
            count[b as usize] += 1;
        }
    }
    (bs, count, pts.len())
}

/// Branches owning at least 5 % (and 3) of the persistent violations ([`violation_counts`]).
fn violation_owners(mesh: &TriMesh, r: &AutoCage, field: &FieldOptions, memo: &Memo) -> Vec<u32> {
    let (_, count, total) = violation_counts(mesh, r, field, memo);
    let min = (total / 20).max(3);
    (0..count.len() as u32).filter(|&b| count[b as usize] >= min).collect()
}

/// Leaf branches (ids into `branches(&r.skeleton)`) that own at least 5 % (and 3) of the
/// persistent violations ([`violation_counts`]). At most leaves − 2 are returned (a skeleton
/// keeps two leaves).
fn stuck_limbs(mesh: &TriMesh, r: &AutoCage, field: &FieldOptions, memo: &Memo) -> Vec<u32> {
    let (bs, count, total) = violation_counts(mesh, r, field, memo);
    if total == 0 {
        return Vec::new();
    }
    let val = r.skeleton.valences();
    let is_leaf = |b: &branches::Branch| val[b.nodes[0] as usize] == 1 || val[*b.nodes.last().unwrap_or(&b.nodes[0]) as usize] == 1;
    let leaves = val.iter().filter(|&&v| v == 1).count();
    let min = (total / 20).max(3);
    let mut out: Vec<(usize, u32)> =
        bs.iter().enumerate().filter(|(i, b)| is_leaf(b) && count[*i] >= min).map(|(i, _)| (count[i], i as u32)).collect();
    out.sort_unstable_by(|a, b| b.cmp(a));
    out.truncate(leaves.saturating_sub(2));
    out.into_iter().map(|(_, i)| i).collect()
}

fn auto_cage_once(
    mesh: &TriMesh,
    opts: &AutoOptions,
    memo: &Memo,
    progress: &mut dyn FnMut(&str, f64),
    cancel: &dyn Fn() -> bool,
) -> Result<AutoCage, CageError> {
    let cancelled = || CageError::Options("cancelled".into());
    mesh.validate().map_err(|e| CageError::Skeleton(format!("the mesh cannot be used: {e}")))?;
    let mut stage_ms = Vec::new();
    let mut clock = now_ms();
    let mut lap = |name: &str, stage_ms: &mut Vec<(String, f64)>| {
        let t = now_ms();
        stage_ms.push((name.to_string(), t - clock));
        clock = t;
    };
    progress("proxy", 0.0);
    let use_proxy = opts.proxy_faces > 0 && mesh.num_faces() > opts.proxy_faces;
    let work: TriMesh = if use_proxy { proxy::decimate(mesh, opts.proxy_faces) } else { mesh.clone() };
    let full_q = MeshQuery::new(mesh);
    // Without a proxy the skeleton's mesh is the full one: one BVH for both.
    let proxy_q = use_proxy.then(|| MeshQuery::new(&work));
    let work_q = proxy_q.as_ref().unwrap_or(&full_q);
    let work_fp = memo::fingerprint(&work);
    lap("proxy", &mut stage_ms);
    if cancel() {
        return Err(cancelled());
    }
    progress("skeleton", 0.05);
    let skel = match &opts.given_skeleton {
        Some(s) => s.clone(),
        None => memo.skeleton(work_fp, format!("{:?} {}", opts.skeleton, opts.stub_ratio), || auto_skeleton(&work, work_q, opts))?,
    };
    lap("skeleton", &mut stage_ms);
    progress("bending nodes", 0.3);
    let mut bn = match &opts.given_bending {
        Some(b) => b.clone(),
        None => bending::suggest_inside(&skel, work_q, &opts.suggest)
            .map_err(|e| CageError::Bending(e.to_string().trim_end_matches('.').to_string()))?,
    };
    lap("bending", &mut stage_ms);
    if cancel() {
        return Err(cancelled());
    }
    progress("field", 0.35);
    let solved = memo
        .field(work_fp, &skel, &opts.field, || Field::build(&work, &skel, &opts.field, &mut |_| {}))
        .map_err(|e| CageError::Skeleton(format!("the guiding field failed: {e}")))?;
    let field = &solved.field;
    lap("field", &mut stage_ms);
    let ways_in = solved.ways_in(|f| ways_in(&skel, f, &crate::inflate::test_points(mesh, opts.inflate.face_samples)));
    lap("ways_in", &mut stage_ms);
    let mut added = Vec::new();
    let mut dropped: Vec<BendingNode> = Vec::new();
    let mut unfold_rounds = 0;
    let mut round = 0;
    loop {
        if cancel() {
            return Err(cancelled());
        }
        progress("base complex", 0.55);
        let bc = base_complex(&work, &skel, &field, &bn, &opts.base, &mut |_, _| {})?;
        lap("base", &mut stage_ms);
        progress("pre-inflation", 0.6);
        let mirror = mirror_of(&bc);
        let mut pre = pre_inflate(&bc.cage, &field, mirror.as_ref(), &opts.pre);
        lap("pre_inflate", &mut stage_ms);
        // Crowded sections can leave the cage intersecting itself; the inflation needs a clean start.
        // Per vertex its section's skeleton point; a joint's hull vertices have no section and
        // shrink toward their nearest skeleton point (left in place, they kept beast's joints
        // tangled: 41 pairs after 40 rounds).
        let nearest = skeleton_anchors(&skel, &pre.cage.positions);
        let anchors: Vec<DVec3> = (0..pre.cage.positions.len())
            .map(|v| {
                let s = bc.vertex_section.get(v).and_then(|&s| bc.control_nodes.get(s as usize));
                s.map(|n| n.position).unwrap_or(nearest[v])
            })
            .collect();
        let un = untangle(&pre.cage, &anchors, mirror.as_ref(), 0.7, 40);
        if un.pairs_before > 0 {
            lap("untangle", &mut stage_ms);
        }
        // A tube folding at a bending node stays tangled: drop the node and cut again.
        let folds = if unfold_rounds < 4 { folding_bending(&bc, &un.left) } else { Vec::new() };
        if !folds.is_empty() {
            unfold_rounds += 1;
            let mut idx = folds;
            idx.sort_unstable_by(|a, b| b.cmp(a));
            for i in idx {
                dropped.push(bn.remove(i));
            }
            continue;
        }
        if un.pairs_before > 0 {
            pre.cage = un.cage;
        }
        if cancel() {
            return Err(cancelled());
        }
        progress("inflation", 0.7);
        let margins = if opts.margins.is_empty() { vec![opts.inflate.margin] } else { opts.margins.clone() };
        // The first (tightest) attempt tells the ladder where it got stuck.
        let mut first: Option<Inflated> = None;
        let mut r: Option<(Inflated, f64)> = None;
        for &margin in &margins {
            let io = InflateOptions { expected_genus: Some(bc.report.genus), margin, ..opts.inflate.clone() };
            // The same start, mirror and options on the same field inflate the same way.
            let key_opts = InflateOptions { patience: 0, ..io.clone() };
            let what = format!("{:?} {:?} {:?} {:?}", pre.cage.positions, pre.cage.polygons, mirror, key_opts);
            let a = memo.inflation(&solved, what, io.patience, |earlier| {
                let mut tick = |f: f64| progress("inflation", 0.7 + 0.25 * f);
                let (m, w) = (mirror.as_ref(), Some(ways_in));
                earlier
                    .and_then(|e| inflate_with_patience(e, &pre.cage, &full_q, m, w, &io, &mut tick, cancel))
                    .unwrap_or_else(|| inflate(&pre.cage, &full_q, m, w, &io, &mut tick, cancel))
            });
            if a.cancelled {
                return Err(cancelled());
            }
            let valid = a.report.valid;
            if first.is_none() {
                first = Some(a.clone());
            }
            r = Some((a, margin));
            if valid {
                break;
            }
        }
        lap("inflate", &mut stage_ms);
        let (r, margin) = r.expect("at least one margin");
        let first = first.unwrap_or_else(|| r.clone());
        let done = r.report.valid || round >= opts.fallback_rounds;
        let new_nodes = if done {
            Vec::new()
        } else {
            let mut nodes = split_blocked(&skel, &bc, &first.cage, &first.blocked_pairs, &bn, &field);
            nodes.extend(bending_near(&skel, &bn, &nodes, &first.stuck, &field));
            nodes
        };
        if done || new_nodes.is_empty() {
            let (mut r, mut margin, mut refined_vertices, mut loose_vertices) = (r, margin, 0, 0);
            let mut refined_mirror: Option<Mirror> = None;
            if !r.report.valid {
                // Rung 3: split edges where it is stuck and go on from the least bad result.
                let score = |a: &Inflated| a.report.outside.len() + a.report.too_close.len() + a.report.triangles_crossing_mesh.len();
                if score(&first) < score(&r) {
                    r = first.clone();
                    margin = margins[0];
                }
                let mut mirror = mirror.clone();
                for _ in 0..opts.refine_rounds {
                    progress("refinement", 0.9);
                    let m = mesh.positions.as_slice();
                    let rep = &r.report;
                    let pts: Vec<DVec3> = rep.outside.iter().chain(&rep.too_close).map(|&i| m[i as usize]).collect();
                    let tris: Vec<u32> =
                        rep.triangles_crossing_mesh.iter().copied().chain(r.blocked_pairs.iter().flatten().copied()).collect();
                    let edges = refine::stuck_edges(&r.cage, mirror.as_ref(), &tris, &pts, opts.refine_edges);
                    let rf = refine::split_edges(&r.cage, &edges, mirror.as_ref());
                    if rf.added == 0 {
                        break;
                    }
                    let io = InflateOptions { expected_genus: Some(bc.report.genus), margin, ..opts.inflate.clone() };
                    let a = inflate(&rf.cage, &full_q, rf.mirror.as_ref(), Some(ways_in), &io, &mut |_| {}, cancel);
                    if a.cancelled {
                        return Err(cancelled());
                    }
                    refined_vertices += rf.added;
                    mirror = rf.mirror;
                    refined_mirror = mirror.clone();
                    r = a;
                    if r.report.valid {
                        break;
                    }
                }
                lap("refine", &mut stage_ms);
            }
            if let (true, Some(to)) = (r.report.valid, &opts.tighten) {
                progress("tightening", 0.95);
                // Back toward the skin (each vertex's closest mesh point): toward the pre-inflated
                // cage instead gave animal 2.049, cat 2.090 (toward the skin 1.950, 2.065).
                let toward: Vec<DVec3> = r.cage.positions.iter().map(|&p| full_q.closest_point(p).point).collect();
                let points = crate::inflate::test_points(mesh, opts.inflate.face_samples);
                let mirror_now = if refined_vertices > 0 { refined_mirror.as_ref() } else { mirror.as_ref() };
                let t = tighten(&r.cage, &toward, &full_q, &points, mirror_now, to, cancel);
                let vo = ValidityOptions { clearance: opts.inflate.clearance, expected_genus: Some(bc.report.genus), mirror: mirror_now.cloned() };
                let rep = validity::check(&t.cage, &full_q, &vo);
                if rep.valid {
                    r.cage = t.cage;
                    r.report = rep;
                }
                lap("tighten", &mut stage_ms);
                // Still loose (merged limbs in one coarse tube): split there and tighten again.
                if let Some(lo) = opts.loose.as_ref().filter(|lo| r.report.valid && r.report.volume_ratio > lo.above) {
                    progress("loose refinement", 0.97);
                    if let Some(l) = tighten_loose(&r.cage, &r.report, mirror_now, &full_q, &points, &vo, lo, to, cancel) {
                        r.cage = l.cage;
                        r.report = l.report;
                        loose_vertices = l.added;
                        refined_vertices += l.added;
                        refined_mirror = l.mirror;
                    }
                    lap("loose", &mut stage_ms);
                }
            }
            let mirror = if refined_vertices > 0 { refined_mirror } else { mirror };
            let path = if r.report.valid && refined_vertices > loose_vertices {
                FallbackPath::Refined { bending: added.len(), vertices: refined_vertices - loose_vertices }
            } else if r.report.valid {
                if added.is_empty() {
                    FallbackPath::Direct
                } else {
                    FallbackPath::BendingAdded(added.len())
                }
            } else {
                FallbackPath::Invalid
            };
            progress("done", 1.0);
            return Ok(AutoCage {
                cage: r.cage,
                report: r.report,
                path,
                margin,
                skeleton: skel,
                bending: bn,
                added_bending: added,
                dropped_bending: dropped,
                merged_limbs: 0,
                straightened: 0,
                trimmed_limbs: 0,
                finer_field: false,
                refined_vertices,
                loose_vertices,
                mirror,
                base: bc,
                pre_inflated: pre.cage,
                inflate_iterations: r.iterations,
                blocked_moves: r.blocked_moves,
                blocked_pairs: r.blocked_pairs.clone(),
                inflate_log: r.log,
                proxy_faces: use_proxy.then_some(work.num_faces()),
                stage_ms,
            });
        }
        round += 1;
        added.extend(new_nodes.iter().copied());
        bn.extend(new_nodes);
    }
}

/// Bending nodes (indices into the list the base complex was cut with) where the tube folds:
/// per branch, the bending node whose section owns the most corners of the `tangled` triangle
/// pairs (#P) the untangling left.
fn folding_bending(bc: &BaseComplex, tangled: &[[u32; 2]]) -> Vec<usize> {
    let mut hits: std::collections::HashMap<usize, usize> = std::collections::HashMap::new();
    for &t in tangled.iter().flatten() {
        let Some(tri) = bc.cage.triangles.get(t as usize) else { continue };
        for &v in tri {
            let s = bc.vertex_section.get(v as usize).and_then(|&s| bc.control_nodes.get(s as usize));
            if let Some(crate::control_nodes::ControlNode { kind: crate::control_nodes::ControlKind::Bending(i), .. }) = s {
                *hits.entry(*i as usize).or_default() += 1;
            }
        }
    }
    let mut best: std::collections::BTreeMap<u32, (usize, usize)> = std::collections::BTreeMap::new();
    for (&i, &n) in &hits {
        let Some(b) = bc.control_nodes.iter().find(|c| c.kind == crate::control_nodes::ControlKind::Bending(i as u32)) else { continue };
        let e = best.entry(b.branch).or_insert((i, n));
        if n > e.1 || (n == e.1 && i < e.0) {
            *e = (i, n);
        }
    }
    best.values().map(|&(i, _)| i).collect()
}

/// Where two tube parts block each other's inflation, each is too coarse to fit the room it
/// has: split the tube segment each blocking cage triangle belongs to (a bending node halfway
/// between its two sections, when both lie on one branch). At most 8 per round, each at least
/// half a local radius from the other nodes.
fn split_blocked(
    skel: &Skeleton,
    bc: &BaseComplex,
    cage: &Cage,
    blocked: &[[u32; 2]],
    existing: &[BendingNode],
    field: &Field,
) -> Vec<BendingNode> {
    let bs = branches::branches(skel);
    let mut out: Vec<BendingNode> = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for &t in blocked.iter().flatten() {
        let Some(tri) = cage.triangles.get(t as usize) else { continue };
        let mut secs: Vec<u32> = tri.iter().filter_map(|&v| bc.vertex_section.get(v as usize).copied()).collect();
        secs.sort_unstable();
        secs.dedup();
        let nodes: Vec<_> = secs.iter().filter_map(|&s| bc.control_nodes.get(s as usize)).collect();
        let [a, b] = nodes[..] else { continue };
        if a.branch != b.branch || !seen.insert((a.branch, a.t.to_bits(), b.t.to_bits())) {
            continue;
        }
        let Some(br) = bs.get(a.branch as usize) else { continue };
        let tm = 0.5 * (a.t + b.t);
        let n = BendingNode { branch: a.branch, t: tm, position: br.point_at(skel, tm) };
        let r = field.max_ball_radius(n.position).max(1e-9 * field.bbox_diagonal());
        let far = existing.iter().chain(out.iter()).all(|e| (e.position - n.position).length() > 0.5 * r);
        if far && tm > 0.02 && tm < 0.98 {
            out.push(n);
            if out.len() >= 8 {
                break;
            }
        }
    }
    out
}

/// New bending nodes on the skeleton nearest to the persistent violations (at most 4 per round,
/// each at least two local radii from the existing ones and `also`, so a node is not added twice).
fn bending_near(skel: &Skeleton, existing: &[BendingNode], also: &[BendingNode], stuck: &[DVec3], field: &Field) -> Vec<BendingNode> {
    let bs = branches::branches(skel);
    let mut out: Vec<BendingNode> = Vec::new();
    for &p in stuck {
        let Some(n) = bending::nearest_on_branch(skel, &bs, p) else { continue };
        let r = field.max_ball_radius(n.position).max(1e-9 * field.bbox_diagonal());
        let far = existing.iter().chain(also).chain(out.iter()).all(|e| (e.position - n.position).length() > 2.0 * r);
        let t_ok = n.t > 0.05 && n.t < 0.95;
        if far && t_ok {
            out.push(n);
            if out.len() >= 4 {
                break;
            }
        }
    }
    out
}

/// Per point (#P×3, on the skin) its way in for [`inflate`]'s ownership rule: the integral line
/// of −∇f down to f = 0.1 (the harmonic field decides which limb a skin point belongs to, not
/// mere distance), continued by the segment to the nearest skeleton point; where the field
/// gives no line, that segment alone.
pub fn ways_in(skel: &Skeleton, field: &Field, points: &[DVec3]) -> Vec<Vec<DVec3>> {
    let down: Vec<Vec<DVec3>> = crate::par::map(points, |&p| field.trace_down(p, 0.1));
    let ends: Vec<DVec3> = down.iter().map(|w| *w.last().unwrap_or(&DVec3::ZERO)).collect();
    let anchors = skeleton_anchors(skel, &ends);
    down.into_iter()
        .zip(anchors)
        .map(|(mut w, a)| {
            w.push(a);
            w
        })
        .collect()
}

/// For each point (#P×3), the nearest point on the skeleton's edges (#P×3): the interior point it
/// belongs to, for [`inflate`]'s ownership rule. O(P·E), fine for a few hundred edges.
pub fn skeleton_anchors(skel: &Skeleton, points: &[DVec3]) -> Vec<DVec3> {
    let segs: Vec<(DVec3, DVec3)> = skel.edges.iter().map(|e| (skel.nodes[e[0] as usize], skel.nodes[e[1] as usize])).collect();
    points
        .iter()
        .map(|&p| {
            let mut best = (f64::INFINITY, p);
            for &(a, b) in &segs {
                let ab = b - a;
                let t = if ab.length_squared() > 0.0 { ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0) } else { 0.0 };
                let q = a + ab * t;
                let d = (q - p).length_squared();
                if d < best.0 {
                    best = (d, q);
                }
            }
            if segs.is_empty() {
                skel.nodes.iter().copied().min_by(|a, b| (*a - p).length_squared().total_cmp(&(*b - p).length_squared())).unwrap_or(p)
            } else {
                best.1
            }
        })
        .collect()
}
