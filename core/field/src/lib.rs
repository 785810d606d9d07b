//! cagelab-field
