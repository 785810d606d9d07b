//! Weight matrix layouts: the core's row-major f64 (#P×cols, one row per point) and the viewer's
//! column-major f32 (cols × #P, column c of row r at c·#P + r), which the bind writes directly.

/// Where a kernel's rows go (see [`crate::rows::for_blocks`]).
pub(crate) enum Out<'a> {
    /// Row-major f64, rows × cols, written in place.
    Rows(&'a mut [f64]),
    /// Column-major f32, cols × rows: rows are staged a tile at a time and transposed, so the
    /// f64 matrix (twice the size) is never held.
    Columns(&'a mut [f32]),
}

/// Row-major f64 `w` (rows × cols) to column-major f32 (cols × rows).
pub fn to_columns_f32(w: &[f64], rows: usize, cols: usize) -> Vec<f32> {
    let mut wt = vec![0f32; rows * cols];
    // In tiles of 32 rows: a plain loop writes with a stride of `rows` and misses the cache on every entry.
    for r0 in (0..rows).step_by(32) {
        let n = 32.min(rows - r0);
        transpose_tile(&w[r0 * cols..(r0 + n) * cols], n, cols, &mut wt, rows, r0);
    }
    wt
}

/// Rows `r0..r0 + n` of a column-major f32 matrix with `rows` rows (`wt`) from the row-major f64
/// tile `tile` (n × cols).
pub(crate) fn transpose_tile(tile: &[f64], n: usize, cols: usize, wt: &mut [f32], rows: usize, r0: usize) {
    for c in 0..cols {
        let col = &mut wt[c * rows + r0..c * rows + r0 + n];
        for (r, o) in col.iter_mut().enumerate() {
            *o = tile[r * cols + c] as f32;
        }
    }
}
