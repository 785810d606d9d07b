//! Build options, statistics, warnings and errors of the guiding field.

use std::fmt;

/// Parameters of [`crate::Field::build`]. `Default` is what the app uses.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldOptions {
    /// Grid cells across the thinnest skeleton radius (k in h = r_thin / k). Default 4.
    pub cells_per_radius: f64,
    /// Upper bound on the number of unknowns (interior grid nodes) of the coarse grid (patches
    /// have their own budget, `patch_unknowns`); h grows to respect it.
    /// Default 300 000 (≈ 0.3 s native build, ≈ 22 MB); at most 20 M; the grid itself is capped
    /// at 24× this (and 10⁸ nodes).
    pub max_unknowns: usize,
    /// Fixed grid spacing (world units), overriding the radius rule (tests, experts). Still clamped
    /// by `max_unknowns`.
    pub spacing: Option<f64>,
    /// Radius of the Dirichlet-0 tube around the skeleton in cells; clamped to ≥ 0.75 so every
    /// skeleton point cuts a grid edge (a grid line passes within h/√2 of any point). Default 0.75.
    pub tube_cells: f64,
    /// Absolute tube radius (world units); the effective radius is max(this, tube_cells·h).
    pub tube_radius: Option<f64>,
    /// CG stopping rule: ‖r‖₂ ≤ tol·‖b‖₂. Default 1e-8.
    pub tol: f64,
    /// CG iteration cap (a warning is issued if reached). Default 4000.
    pub max_iters: usize,
    /// Tracing step in cells (RK4 along the normalised gradient). Default 0.5.
    pub step_cells: f64,
    /// Fine grid patches around parts whose local radius (`embed::section_radius`) is under
    /// (`cells_per_radius` − ½) coarse cells, spacing = thinnest local radius / `cells_per_radius`
    /// (at least h/16, coarser if `patch_unknowns` requires), two-way coupled to the coarse grid
    /// by the overlapping Schwarz alternating method; queries blend patch and coarse values over
    /// the outer coarse cell of a patch so f and ∇f stay continuous. Default true.
    pub refine: bool,
    /// Unknown budget of all patches together. Default 250 000.
    pub patch_unknowns: usize,
    /// Schwarz iterations at most (each: patch solves, then a coarse solve with the nodes under
    /// the patches pinned to them). Default 1: on the shared rigs more passes change reach and
    /// own-limb figures by ≤ 0.06 % but double the build time (cow 0.46 → 0.97 s native);
    /// raise it to converge the coupling to `schwarz_tol`.
    pub schwarz_iters: usize,
    /// Schwarz stopping rule: largest change of f at patch border nodes. Default 1e-4.
    pub schwarz_tol: f64,
}

impl Default for FieldOptions {
    fn default() -> Self {
        FieldOptions {
            cells_per_radius: 4.0,
            max_unknowns: 300_000,
            spacing: None,
            tube_cells: 0.75,
            tube_radius: None,
            tol: 1e-8,
            max_iters: 4000,
            step_cells: 0.5,
            refine: true,
            patch_unknowns: 250_000,
            schwarz_iters: 1,
            schwarz_tol: 1e-4,
        }
    }
}

/// Figures about one build (for the UI panel and the benchmark).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FieldStats {
    /// Grid nodes per axis.
    pub dims: [usize; 3],
    /// Grid spacing (world units).
    pub h: f64,
    /// h the radius rule asked for before the `max_unknowns` clamp.
    pub h_wanted: f64,
    /// Thinnest skeleton radius used by the rule (world units).
    pub r_thin: f64,
    /// Radius of the Dirichlet-0 tube around the skeleton.
    pub tube_radius: f64,
    pub unknowns: usize,
    /// Grid edges cut by the skin / by the skeleton tube (Shortley–Weller-type rows).
    pub skin_cuts: usize,
    pub tube_cuts: usize,
    /// Edges whose end classification disagreed with the crossings (treated as cut at h/2).
    pub inconsistent_edges: usize,
    pub cg_iterations: usize,
    /// Final ‖r‖₂/‖b‖₂.
    pub residual: f64,
    /// Bytes held by the finished field (grid arrays, values, gradients; not the mesh query).
    pub memory_bytes: usize,
    /// Peak bytes of the solver arrays during the build.
    pub solver_bytes: usize,
    /// Nodes of the processed (projected + resampled) skeleton.
    pub skeleton_nodes: usize,
    /// Fine patches, their unknowns and CG iterations (summed), and the finest spacing used.
    pub patches: usize,
    pub patch_unknowns: usize,
    pub patch_iterations: usize,
    pub h_fine: f64,
    /// Schwarz iterations done (0 without patches).
    pub schwarz_iterations: usize,
    /// Fewest grid cells across the local radius (`embed::section_radius`) along the skeleton,
    /// patches included.
    pub min_cells_across: f64,
}

/// Something the user should know; the field was still built.
#[derive(Clone, Debug, PartialEq)]
pub enum FieldWarning {
    /// Input skeleton nodes (0-based ids) outside the skin, moved inside along their bone.
    NodesProjected(Vec<usize>),
    /// Input skeleton nodes (0-based ids) outside the skin with no inside neighbour: excluded.
    NodesExcluded(Vec<usize>),
    /// The skeleton has this many connected components.
    Disconnected(usize),
    /// The mesh has boundary edges (inside/outside still decided by winding numbers).
    OpenMesh(usize),
    /// Degenerate (zero-area or repeated-index) triangles, ignored by the grid.
    DegenerateFaces(usize),
    /// Faces point inward (negative signed volume); inside is decided by |winding|.
    InwardOrientation,
    /// Grid spacing had to be larger than the radius rule asked and, patches included, the
    /// thinnest part still gets fewer than `cells_per_radius` − ½ cells across its local radius.
    Coarsened { wanted: f64, used: f64, cells_across_thinnest: f64 },
    /// CG stopped at the iteration cap with this relative residual.
    NotConverged { iterations: usize, residual: f64 },
}

impl fmt::Display for FieldWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let ids = |v: &Vec<usize>| v.iter().map(|i| (i + 1).to_string()).collect::<Vec<_>>().join(", ");
        match self {
            FieldWarning::NodesProjected(v) => write!(
                f,
                "skeleton node(s) {} lie outside the skin; moved inside along their bone",
                ids(v)
            ),
            FieldWarning::NodesExcluded(v) => write!(
                f,
                "skeleton node(s) {} lie outside the skin and have no inside neighbour; excluded",
                ids(v)
            ),
            FieldWarning::Disconnected(n) => write!(f, "the skeleton has {n} disconnected parts"),
            FieldWarning::OpenMesh(n) => {
                write!(f, "the mesh is open ({n} boundary edges); inside/outside from winding numbers")
            }
            FieldWarning::DegenerateFaces(n) => write!(f, "{n} degenerate triangle(s) ignored"),
            FieldWarning::InwardOrientation => write!(f, "the mesh faces point inward; inside decided by |winding|"),
            FieldWarning::Coarsened { wanted, used, cells_across_thinnest } => write!(
                f,
                "grid spacing {used:.4} instead of {wanted:.4} (unknown limit); the thinnest part gets \
                 {cells_across_thinnest:.1} cells across its radius"
            ),
            FieldWarning::NotConverged { iterations, residual } => {
                write!(f, "the solver stopped after {iterations} iterations at relative residual {residual:.1e}")
            }
        }
    }
}

/// Why no field could be built.
#[derive(Clone, Debug, PartialEq)]
pub enum FieldError {
    /// The mesh is unusable (message from validation).
    Mesh(String),
    /// The skeleton is unusable (message from validation).
    Skeleton(String),
    /// No skeleton node lies inside the mesh.
    SkeletonOutside,
    /// The grid would be too large even at the coarsest allowed spacing, or has no interior node.
    Grid(String),
    /// A query argument is out of range (e.g. a node id).
    Argument(String),
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FieldError::Mesh(m) => write!(f, "Cannot build the field on this mesh: {}.", m.trim_end_matches('.')),
            FieldError::Skeleton(m) => {
                write!(f, "Cannot build the field with this skeleton: {}.", m.trim_end_matches('.'))
            }
            FieldError::SkeletonOutside => {
                write!(f, "No skeleton node lies inside the mesh; is the skeleton in the mesh's frame?")
            }
            FieldError::Grid(m) => write!(f, "Cannot build the field grid: {m}."),
            FieldError::Argument(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for FieldError {}
