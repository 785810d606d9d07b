//! Skeleton-driven cage generation (S. Casti, *Cages and Skeletons in Digital Animation*, ch. 4).
//!
//! One module per step of the thesis, in pipeline order, so a reader of the paper finds each:
//! * base complex (§4.1.2–§4.1.4): control nodes, sections, tubes, branch joints, symmetry, assembly;
//! * valid cage (§4.1.5 and beyond): pre-inflation, inflation, validity.
//!
//! The cage type is [`cagelab_coords::Cage`] (positions + polygons + their fan triangulation),
//! the same one the app binds coordinates on, so every stage's output can be drawn, saved and bound.

pub use cagelab_coords::Cage;

pub mod predicates;
pub mod validity;
pub mod inflate;
pub mod pre_inflate;
pub mod proxy;
