//! Is a cage VALID for a mesh? The definition of issue 16, every geometric test exact:
//!
//! 1. the cage (polygons fan-triangulated) is a closed, consistently oriented 2-manifold with no
//!    degenerate triangle;
//! 2. no self-intersection: non-adjacent triangles share no point, adjacent ones only their
//!    shared edge or vertex ([`crate::intersect::adjacent_triangles_meet`]);
//! 3. no cage triangle touches or crosses a mesh triangle ([`crate::intersect::triangles_meet`]);
//! 4. every mesh vertex is strictly inside (generalized winding number > ½, i.e. ≈ 1 for a closed
//!    cage) at distance ≥ the clearance (default 1e-4 of the mesh's bbox diagonal);
//! 5. the genus equals the expected one (the base complex's), when one is given.
//!
//! Broad phase: the BVHs of `cagelab_mesh::query::MeshQuery` (boxes slightly enlarged so the
//! floating-point box tests can only keep too many candidates, never lose one).

use crate::intersect::{adjacent_triangles_meet, segment_meets_triangle, triangles_meet};
use cagelab_mesh::union_find::UnionFind;
use cagelab_mesh::TriMesh;
use std::collections::{HashMap, HashSet};
use crate::Cage;
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::{topology, DVec3};

/// Default clearance, as a fraction of the mesh's bbox diagonal.
pub const DEFAULT_CLEARANCE: f64 = 1e-4;

/// The JSON report lists at most this many offenders per list (the first ones, ascending; the
/// counts are exact): a cage far off a large mesh can leave every vertex outside.
pub const JSON_LIST_CAP: usize = 10_000;

/// Mirror symmetry of a cage: plane n·x = d (n unit) and the vertex pairs (i, j) that should be
/// mirror images (i = j for vertices on the plane).
#[derive(Clone, Debug, PartialEq)]
pub struct Mirror {
    pub normal: DVec3,
    pub offset: f64,
    pub pairs: Vec<[u32; 2]>,
}

impl Mirror {
    /// Per vertex (#C = `nv`) its mirror partner (itself on the plane), None when unpaired.
    pub fn partners(&self, nv: usize) -> Vec<Option<u32>> {
        let mut partner = vec![None; nv];
        for &[i, j] in &self.pairs {
            if (i as usize) < nv && (j as usize) < nv {
                partner[i as usize] = Some(j);
                partner[j as usize] = Some(i);
            }
        }
        partner
    }
    /// Reflection of `p` through the plane.
    pub fn reflect(&self, p: DVec3) -> DVec3 {
        p - 2.0 * (self.normal.dot(p) - self.offset) * self.normal
    }
    /// Max over the pairs of |reflect(p_i) − p_j| (0 with no pairs). positions: #C×3.
    pub fn error(&self, positions: &[DVec3]) -> f64 {
        self.pairs
            .iter()
            .filter(|[i, j]| (*i as usize) < positions.len() && (*j as usize) < positions.len())
            .map(|&[i, j]| (self.reflect(positions[i as usize]) - positions[j as usize]).length())
            .fold(0.0, f64::max)
    }
}

/// What to check against.
#[derive(Clone, Debug)]
pub struct ValidityOptions {
    /// Required distance from every mesh vertex to the cage, as a fraction of the mesh diagonal.
    pub clearance: f64,
    /// The base complex's genus; None: the genus is reported, not checked.
    pub expected_genus: Option<i64>,
    /// Symmetry to measure (reported, not part of VALID).
    pub mirror: Option<Mirror>,
}

impl Default for ValidityOptions {
    fn default() -> Self {
        ValidityOptions { clearance: DEFAULT_CLEARANCE, expected_genus: None, mirror: None }
    }
}

/// Every figure of the validity report. Indices are 0-based: cage triangles (of
/// `Cage::triangles`), cage polygons (of `Cage::polygons`, for drawing offenders), mesh vertices.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ValidityReport {
    pub valid: bool,
    /// One line per failed condition, saying what and where (empty when valid).
    pub problems: Vec<String>,
    pub closed: bool,
    pub manifold: bool,
    pub oriented: bool,
    /// Signed volume > 0 (faces point outward). An inward cage is still checked (|winding|).
    pub outward: bool,
    pub genus: Option<i64>,
    pub expected_genus: Option<i64>,
    pub components: usize,
    pub degenerate_triangles: Vec<u32>,
    /// Cage triangle pairs (i < j) that meet beyond their shared edge / vertex.
    pub self_intersections: Vec<[u32; 2]>,
    /// Cage polygons involved in a self-intersection, ascending.
    pub self_intersecting_polygons: Vec<u32>,
    /// Number of (cage triangle, mesh triangle) pairs that touch or cross.
    pub mesh_crossing_pairs: usize,
    /// Cage triangles touching or crossing the mesh, ascending.
    pub triangles_crossing_mesh: Vec<u32>,
    /// Cage polygons touching or crossing the mesh, ascending.
    pub polygons_crossing_mesh: Vec<u32>,
    /// Mesh vertices with winding number ≤ ½ (outside the cage), ascending.
    pub outside: Vec<u32>,
    /// Mesh vertices inside but closer to the cage than the clearance, ascending.
    pub too_close: Vec<u32>,
    /// Required clearance (absolute) and the smallest mesh-vertex-to-cage distance found.
    pub clearance: f64,
    pub min_clearance: f64,
    /// |volume(cage)| / |volume(mesh)|.
    pub volume_ratio: f64,
    /// Cage-vertex-to-mesh distances / mesh diagonal.
    pub mean_distance: f64,
    pub max_distance: f64,
    /// Max pair error of the mirror / mesh diagonal (None without a mirror).
    pub symmetry_error: Option<f64>,
    pub mesh_diagonal: f64,
    /// Vertices and faces of the mesh checked against (the full mesh, also when a proxy built the cage).
    pub mesh_vertices: usize,
    pub mesh_faces: usize,
    pub cage_vertices: usize,
    pub cage_polygons: usize,
    pub cage_triangles: usize,
}

/// Corner positions of cage triangle `t`.
pub fn tri(cage: &Cage, t: usize) -> [DVec3; 3] {
    cage.triangles[t].map(|i| cage.positions[i as usize])
}

/// Bounding box of `pts`, enlarged by a relative hair so float box tests stay conservative.
pub fn padded_box(pts: &[DVec3]) -> (DVec3, DVec3) {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for &p in pts {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    cagelab_mesh::query::pad_box(lo, hi)
}

/// Cage triangle pairs (i < j) meeting beyond what they share. `only`: restrict to pairs with
/// at least one triangle flagged true (#T flags), e.g. the triangles a step moved.
pub fn self_intersections(cage: &Cage, only: Option<&[bool]>) -> Vec<[u32; 2]> {
    let q = MeshQuery::new(&cage.trimesh());
    let mut out = Vec::new();
    let flagged = |t: usize| only.is_none_or(|f| f[t]);
    for i in 0..cage.triangles.len() {
        // Each meeting pair is found from both sides (both boxes hold a common point), so it is
        // taken from a flagged side only: from the lower one when both are (the inflation's steps
        // flag a few triangles; querying the others' boxes was a fifth of cow's time).
        if !flagged(i) {
            continue;
        }
        let ti = tri(cage, i);
        let (lo, hi) = padded_box(&ti);
        for j in q.triangles_intersecting_box(lo, hi) {
            let j = j as usize;
            if j == i || (j < i && flagged(j)) {
                continue;
            }
            // The lower triangle first, as the test always had it (degenerate triangles aside,
            // the exact test does not depend on the order).
            let (a, b) = (i.min(j), i.max(j));
            if adjacent_triangles_meet(cage.triangles[a], tri(cage, a), cage.triangles[b], tri(cage, b)) {
                out.push([a as u32, b as u32]);
            }
        }
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// (cage triangle, mesh triangle) pairs that touch or cross, sorted. `only`: as in
/// [`self_intersections`], restricts the cage triangles tested.
pub fn mesh_crossings(cage: &Cage, mesh: &MeshQuery, only: Option<&[bool]>) -> Vec<[u32; 2]> {
    let m = mesh.mesh();
    let mut out = Vec::new();
    for i in 0..cage.triangles.len() {
        if !only.is_none_or(|f| f[i]) {
            continue;
        }
        let ti = tri(cage, i);
        // One traversal with the triangle itself: a box query per piece of a large cage
        // triangle (up to 256 pieces of 0.02 of the diagonal) was most of tightening's time.
        for j in mesh.triangles_near_triangle(ti[0], ti[1], ti[2]) {
            if triangles_meet(ti, m.tri(j as usize)) {
                out.push([i as u32, j]);
            }
        }
    }
    out.sort_unstable();
    out
}

/// Winding numbers of `points` with respect to the cage, sign-corrected so inside ≈ +1 for
/// an inward-oriented cage too. points: #P×3 → #P.
pub fn winding_numbers(cage: &Cage, cage_q: &MeshQuery, points: &[DVec3]) -> Vec<f64> {
    let sign = if cage.signed_volume() < 0.0 { -1.0 } else { 1.0 };
    cage_q.winding_numbers(points).into_iter().map(|w| sign * w).collect()
}

/// Inside flags of the mesh vertices for a closed cage: its winding number is constant off the
/// cage, so mesh vertices joined by a mesh edge that no cage triangle touches (exact test, on the
/// edges of the mesh triangles in `crossings` only) share it; one exact solid-angle sum per
/// connected piece decides. #M flags.
fn inside_by_components(cage: &Cage, cage_q: &MeshQuery, m: &TriMesh, crossings: &[[u32; 2]]) -> Vec<bool> {
    let nv = m.positions.len();
    let mut cut: HashSet<(u32, u32)> = HashSet::new();
    for &[t, f] in crossings {
        let ct = tri(cage, t as usize);
        let mf = m.triangles[f as usize];
        for k in 0..3 {
            let (u, v) = (mf[k], mf[(k + 1) % 3]);
            let (pu, pv) = (m.positions[u as usize], m.positions[v as usize]);
            if segment_meets_triangle(pu, pv, ct[0], ct[1], ct[2]) {
                cut.insert((u.min(v), u.max(v)));
            }
        }
    }
    let mut uf = UnionFind::new(nv);
    for t in &m.triangles {
        if t.iter().any(|&v| v as usize >= nv) {
            continue;
        }
        for k in 0..3 {
            let (u, v) = (t[k], t[(k + 1) % 3]);
            if !cut.contains(&(u.min(v), u.max(v))) {
                uf.union(u as usize, v as usize);
            }
        }
    }
    let sign = if cage.signed_volume() < 0.0 { -1.0 } else { 1.0 };
    let mut verdict: HashMap<usize, bool> = HashMap::new();
    (0..nv)
        .map(|i| {
            let root = uf.find(i);
            *verdict.entry(root).or_insert_with(|| sign * cage_q.winding_number_exact(m.positions[i]) > 0.5)
        })
        .collect()
}

fn polygons_of(cage: &Cage, tris: impl Iterator<Item = u32>) -> Vec<u32> {
    let mut p: Vec<u32> = tris.map(|t| cage.triangle_polygon[t as usize]).collect();
    p.sort_unstable();
    p.dedup();
    p
}

/// The full report for `cage` around the mesh of `mesh` (a prebuilt query, so callers that check
/// often build it once). Never panics; an empty cage or mesh gives an INVALID report that says so.
pub fn check(cage: &Cage, mesh: &MeshQuery, opts: &ValidityOptions) -> ValidityReport {
    let m = mesh.mesh();
    let diag = m.bbox_diagonal();
    let mut r = ValidityReport {
        mesh_diagonal: diag,
        mesh_vertices: m.num_vertices(),
        mesh_faces: m.num_faces(),
        cage_vertices: cage.positions.len(),
        cage_polygons: cage.polygons.len(),
        cage_triangles: cage.triangles.len(),
        expected_genus: opts.expected_genus,
        clearance: opts.clearance * diag,
        ..Default::default()
    };
    if cage.triangles.is_empty() || m.triangles.is_empty() || !(diag > 0.0) {
        r.problems.push("the cage or the mesh has no faces".into());
        return r;
    }
    // 1. Topology.
    let tm = cage.trimesh();
    let topo = topology::analyze(&tm);
    r.closed = topo.closed;
    r.manifold = topo.manifold;
    r.oriented = topo.oriented;
    r.genus = topo.genus;
    r.components = topo.components;
    let vol = tm.signed_volume();
    r.outward = vol > 0.0;
    if !topo.closed {
        r.problems.push(format!("the cage is open ({} boundary edges)", topo.boundary_edges));
    }
    if !topo.manifold {
        r.problems.push(format!(
            "the cage is not a 2-manifold ({} non-manifold edges, {} pinched vertices)",
            topo.nonmanifold_edges, topo.nonmanifold_vertices
        ));
    }
    if !topo.oriented {
        r.problems.push(format!("the cage's faces are not consistently oriented ({} edges)", topo.misoriented_edges));
    }
    r.degenerate_triangles = (0..cage.triangles.len())
        .filter(|&t| {
            let [a, b, c] = tri(cage, t);
            crate::intersect::is_degenerate(a, b, c)
        })
        .map(|t| t as u32)
        .collect();
    if let Some(&t) = r.degenerate_triangles.first() {
        r.problems.push(format!(
            "{} degenerate cage triangles (first: triangle {t} of polygon {})",
            r.degenerate_triangles.len(),
            cage.triangle_polygon[t as usize]
        ));
    }
    if let (Some(want), got) = (opts.expected_genus, topo.genus) {
        if got != Some(want) {
            r.problems.push(format!("the cage's genus is {got:?}, the base complex's is {want}"));
        }
    }
    // 2. Self-intersections.
    r.self_intersections = self_intersections(cage, None);
    r.self_intersecting_polygons = polygons_of(cage, r.self_intersections.iter().flatten().copied());
    if let Some(&[a, b]) = r.self_intersections.first() {
        r.problems.push(format!(
            "{} pairs of cage triangles intersect (first: triangles {a} and {b}, polygons {} and {})",
            r.self_intersections.len(),
            cage.triangle_polygon[a as usize],
            cage.triangle_polygon[b as usize]
        ));
    }
    // 3. Cage against mesh.
    let crossings = mesh_crossings(cage, mesh, None);
    r.mesh_crossing_pairs = crossings.len();
    r.triangles_crossing_mesh = crossings.iter().map(|p| p[0]).collect();
    r.triangles_crossing_mesh.dedup();
    r.polygons_crossing_mesh = polygons_of(cage, r.triangles_crossing_mesh.iter().copied());
    if let Some(&[a, b]) = crossings.first() {
        r.problems.push(format!(
            "{} cage triangles touch or cross the mesh ({} pairs; first: cage polygon {} and mesh face {b})",
            r.triangles_crossing_mesh.len(),
            crossings.len(),
            cage.triangle_polygon[a as usize]
        ));
    }
    // 4. Mesh vertices inside, with clearance.
    let cage_q = MeshQuery::new(&tm);
    let inside: Vec<bool> = if topo.closed && topo.manifold && topo.oriented {
        inside_by_components(cage, &cage_q, m, &crossings)
    } else {
        winding_numbers(cage, &cage_q, &m.positions).into_iter().map(|w| w > 0.5).collect()
    };
    let mut min_d = f64::INFINITY;
    for (i, (&p, &ins)) in m.positions.iter().zip(&inside).enumerate() {
        if !ins {
            r.outside.push(i as u32);
        }
        // Bounded queries: only distances below the current minimum are searched for.
        let bound = if min_d.is_finite() { min_d.max(r.clearance) } else { f64::INFINITY };
        let d = if bound.is_finite() { cage_q.closest_point_within(p, bound).map(|c| c.distance) } else {
            Some(cage_q.distance(p))
        };
        if let Some(d) = d {
            min_d = min_d.min(d);
            if ins && d < r.clearance {
                r.too_close.push(i as u32);
            }
        }
    }
    r.min_clearance = min_d;
    if let Some(&v) = r.outside.first() {
        r.problems.push(format!("{} mesh vertices are outside the cage (first: vertex {v})", r.outside.len()));
    }
    if let Some(&v) = r.too_close.first() {
        r.problems.push(format!(
            "{} mesh vertices are closer to the cage than the clearance {:.3e} (first: vertex {v})",
            r.too_close.len(),
            r.clearance
        ));
    }
    // Figures.
    let mv = m.signed_volume().abs();
    r.volume_ratio = if mv > 0.0 { vol.abs() / mv } else { f64::INFINITY };
    let d: Vec<f64> = cage.positions.iter().map(|&p| mesh.distance(p) / diag).collect();
    r.mean_distance = d.iter().sum::<f64>() / d.len().max(1) as f64;
    r.max_distance = d.iter().copied().fold(0.0, f64::max);
    r.symmetry_error = opts.mirror.as_ref().map(|mi| mi.error(&cage.positions) / diag);
    r.valid = r.problems.is_empty();
    r
}

impl ValidityReport {
    /// Short one-line summary: VALID / INVALID and the main counts.
    pub fn summary(&self) -> String {
        format!(
            "{}: {} self-intersecting pairs, {} cage triangles crossing the mesh, {} mesh vertices outside, \
             {} too close; volume ratio {:.3}, mean/max distance {:.4}/{:.4} of the diagonal",
            if self.valid { "VALID" } else { "INVALID" },
            self.self_intersections.len(),
            self.triangles_crossing_mesh.len(),
            self.outside.len(),
            self.too_close.len(),
            self.volume_ratio,
            self.mean_distance,
            self.max_distance
        )
    }
}
