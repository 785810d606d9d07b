//! Row ranges for the per-point coordinates: checking a requested range and walking it in blocks
//! with progress reports (shared by MVC, Green and QMVC).

use crate::layout::{transpose_tile, Out};
use crate::{Cage, CoordsError};
use std::ops::Range;

/// Rows staged before a transposition into column-major output (a tile of 64 rows × 452 Green
/// columns is 231 KB, within L2).
const TILE: usize = 64;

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

/// Errors unless `rows` lies within the `n` points and the cage is closed (every kernel's input).
pub(crate) fn check_input(cage: &Cage, n: usize, rows: &Range<usize>) -> Result<(), CoordsError> {
    check_rows(n, rows)?;
    cage.check_closed()
}

/// Row-major f64 weights (#rows × cols) from a kernel writing through [`Out`], its input checked
/// before the matrix is allocated.
pub(crate) fn row_major(
    cage: &Cage,
    n: usize,
    rows: &Range<usize>,
    cols: usize,
    into: impl FnOnce(Out) -> Result<(), CoordsError>,
) -> Result<Vec<f64>, CoordsError> {
    check_input(cage, n, rows)?;
    let mut w = vec![0.0; rows.len() * cols];
    into(Out::Rows(&mut w))?;
    Ok(w)
}

/// Fills `out` (rows.len() × cols) block by block: `f(first row, rows in block, out rows)` with
/// blocks of `block` rows (the last may be shorter) writing row-major f64 rows; `progress` about
/// every 1 % and 1.0 at the end. Column-major output goes through a staged tile of rows.
pub(crate) fn for_blocks(
    rows: Range<usize>,
    cols: usize,
    block: usize,
    out: Out,
    progress: &mut dyn FnMut(f64),
    mut f: impl FnMut(usize, usize, &mut [f64]),
) {
    let n = rows.len();
    let step = (n / 100).max(block);
    let mut next_report = step;
    // Rows s..e (of 0..n) into `buf` (its first row is row s).
    let mut walk = |s: usize, e: usize, buf: &mut [f64]| {
        let mut start = s;
        while start < e {
            let len = block.min(e - start);
            f(rows.start + start, len, &mut buf[(start - s) * cols..(start - s + len) * cols]);
            start += len;
            if start >= next_report {
                progress(start as f64 / n as f64);
                next_report += step;
            }
        }
    };
    match out {
        Out::Rows(w) => walk(0, n, w),
        Out::Columns(wt) => {
            let tile = TILE.div_ceil(block) * block;
            let mut stage = vec![0.0; tile.min(n) * cols];
            for s in (0..n).step_by(tile) {
                let e = (s + tile).min(n);
                walk(s, e, &mut stage);
                transpose_tile(&stage[..(e - s) * cols], e - s, cols, wt, n, s);
            }
        }
    }
    progress(1.0);
}
