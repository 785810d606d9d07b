//! Numbering a grid's domain nodes for an embedded-boundary system: unknowns first, then (for a
//! patch) the fixed nodes of the grid's outer layer. Shared by the guiding field's levels and the
//! harmonic coordinates' levels (cagelab_coords::harmonic).

use crate::grid::Grid;

/// No slot: the node is not in the domain.
pub const NONE: u32 = u32::MAX;

/// Slots of the domain nodes (`domain(flags[id])`): unknown u gets slot u (#U of them, in node
/// order); with `border` (a patch), a domain node on the grid's outer layer is not an unknown but,
/// if `border(id)` keeps it, fixed node k with slot #U + k. Returns (slot per node, NONE elsewhere;
/// node of each unknown; node of each fixed node).
pub fn number_nodes(
    grid: &Grid,
    flags: &[u8],
    domain: impl Fn(u8) -> bool,
    mut border: Option<&mut dyn FnMut(usize) -> bool>,
) -> (Vec<u32>, Vec<u32>, Vec<u32>) {
    let on_border = |c: [usize; 3]| (0..3).any(|a| c[a] == 0 || c[a] + 1 == grid.n[a]);
    let mut slot = vec![NONE; grid.len()];
    let mut unknowns = Vec::new();
    let mut fixed = Vec::new();
    for (id, &f) in flags.iter().enumerate() {
        if !domain(f) {
            continue;
        }
        if let Some(keep) = border.as_mut() {
            if on_border(grid.ijk(id)) {
                if keep(id) {
                    fixed.push(id as u32);
                }
                continue;
            }
        }
        slot[id] = unknowns.len() as u32;
        unknowns.push(id as u32);
    }
    for (k, &id) in fixed.iter().enumerate() {
        slot[id as usize] = (unknowns.len() + k) as u32;
    }
    (slot, unknowns, fixed)
}
