//! cagelab-coords
