//! The harmonic guiding field of the cage generator (thesis §4.1.1, used in §4.1.3 and §4.1.5):
//! f with Δf = 0 inside the skin M, f = 0 on the skeleton S, f = 1 on M, and its integral
//! lines traced from the inside to the skin.
//!
//! ```no_run
//! # use cagelab_field::{Field, FieldOptions, cross_section};
//! # let (mesh, skel) = (cagelab_mesh::TriMesh::default(), cagelab_skeleton::Skeleton::default());
//! let field = Field::build(&mesh, &skel, &FieldOptions::default(), &mut |_| {}).unwrap();
//! for w in field.warnings() { eprintln!("warning: {w}"); }
//! let g_p = cross_section::sample(&field, field.skeleton(), 3, 0.2, 20).unwrap();
//! ```
//!
//! # Discretisation (why not tetrahedra)
//! The thesis uses a conforming tetrahedral mesh (TetGen). A constrained tetrahedraliser is a
//! large, fragile dependency for wasm, so we use an **embedded-boundary Cartesian grid**:
//! * nodes inside M are decided per node by signed ray crossings along the three grid axes
//!   (6 votes; ties from holes go to the generalized winding number) — [`classify`];
//! * where a grid edge crosses the skin, the exact crossing distance θh enters the row
//!   (symmetric Shortley–Weller / Gibou et al. 2002), so f = 1 holds **at the true surface**;
//! * the skeleton is the union of capsules of radius ρ = 0.75h around its (resampled) edges,
//!   treated the same way with f = 0 ([`tube`]); ρ ≥ h/√2 guarantees no bone slips between nodes;
//! * solve: CG with an SSOR preconditioner, ‖r‖ ≤ 1e-8‖b‖ by default, deterministic ([`solve`]).
//!
//! # Resolution
//! h = r_thin / k with r_thin the 5th percentile of the distance from skeleton samples to the
//! skin (samples within two radii of a leaf joint are skipped: rig leaf joints often sit on the
//! skin; a percentile because single joints may touch it too) and
//! k = `cells_per_radius` (4). h is then raised to keep the unknowns ≤ `max_unknowns`
//! (a [`FieldWarning::Coarsened`] says so). Skin crossings are exact at any h, and lines from a
//! thin limb's bone stay in that limb because both its bone (f = 0) and its skin (f = 1) are
//! sampled exactly; only the field's detail inside the limb gets coarser.
//! Parts whose local radius ([`embed::section_radius`]) is under 3.5 coarse cells get fine
//! patches (≈ 4 cells across), two-way coupled to the coarse grid by the overlapping Schwarz
//! alternating method (`FieldOptions::refine`, on by default; see the README).
//!
//! # Interpolation and tracing
//! f is trilinear per cell; ∇f is the trilinear interpolation of boundary-aware node gradients
//! (quadratic fits through the exact boundary points), continuous across cells so integral lines
//! do not zig-zag. Tracing ([`trace`]) uses RK4 on ∇f/|∇f| and finishes with an exact
//! segment/mesh intersection.

pub mod classify;
pub mod cross_section;
pub mod embed;
pub mod field;
pub mod grid;
pub mod level;
pub mod nodes;
pub mod options;
pub mod section_frame;
pub mod slice;
pub mod solve;
pub mod solve_pair;
pub mod trace;
pub mod tube;

pub use field::Field;
pub use grid::Grid;
pub use options::{FieldError, FieldOptions, FieldStats, FieldWarning};
pub use trace::{Trace, TraceStatus};
