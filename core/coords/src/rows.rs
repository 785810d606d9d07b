//! Row ranges for the per-point coordinates: checking a requested range and walking it in blocks
//! with progress reports (shared by MVC, Green and QMVC).

use crate::CoordsError;
use std::ops::Range;

/// Errors unless `rows` lies within 0..n.
pub(crate) fn check_rows(n: usize, rows: &Range<usize>) -> Result<(), CoordsError> {
    if rows.start > rows.end || rows.end > n {
        return Err(CoordsError::Invalid(format!(
            "Row range {}..{} is outside the {} points",
            rows.start, rows.end, n
        )));
    }
    Ok(())
}

/// Fills `out` (rows.len() × cols, row-major) block by block: `f(first row, rows in block, out rows)`
/// with blocks of `block` rows (the last may be shorter); `progress` about every 1 % and 1.0 at the end.
pub(crate) fn for_blocks(
    rows: Range<usize>,
    cols: usize,
    block: usize,
    out: &mut [f64],
    progress: &mut dyn FnMut(f64),
    mut f: impl FnMut(usize, usize, &mut [f64]),
) {
    let n = rows.len();
    let step = (n / 100).max(block);
    let mut next_report = step;
    let mut start = 0;
    while start < n {
        let len = block.min(n - start);
        f(rows.start + start, len, &mut out[start * cols..(start + len) * cols]);
        start += len;
        if start >= next_report {
            progress(start as f64 / n as f64);
            next_report += step;
        }
    }
    progress(1.0);
}
