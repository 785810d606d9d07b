//! The CageLab weight file: plain text, one row per character vertex, one column per cage vertex
//! (MVC, QMVC: column i is cage vertex i in the cage file's order), values separated by spaces; for
//! Green coordinates the #C φ columns come first, then the #F ψ columns (one per cage triangle of the
//! fan triangulation, in polygon order). Blank lines and lines starting with `#` are ignored.

use crate::{CoordsError, CoordsKind};

/// Weights as text (shortest round-trip decimals, so reading back gives the same f64 values).
/// W: #rows×cols row-major.
pub fn write(weights: &[f64], cols: usize) -> String {
    use std::fmt::Write;
    let mut s = String::with_capacity(weights.len() * 22);
    if cols == 0 {
        return s;
    }
    for row in weights.chunks(cols) {
        for (c, w) in row.iter().enumerate() {
            if c > 0 {
                s.push(' ');
            }
            let _ = write!(s, "{w:?}");
        }
        s.push('\n');
    }
    s
}

/// Read a weight file and check it against what it must fit: `rows` character vertices and `cols`
/// columns (MVC, QMVC: #C; Green: #C + #F, see [`CoordsKind::columns`]). Returns #rows×cols row-major.
/// `kind` only words the messages.
pub fn read(text: &str, rows: usize, cols: usize, kind: CoordsKind) -> Result<Vec<f64>, CoordsError> {
    let err = |m: String| CoordsError::WeightsFile(m);
    let cols_what = match kind {
        CoordsKind::Mvc | CoordsKind::Qmvc | CoordsKind::Harmonic => "one per cage vertex".to_string(),
        CoordsKind::Green => "cage vertices (φ) then cage triangles (ψ)".to_string(),
    };
    // Each value takes at least two bytes of text (a digit and a separator): reserve no more.
    let mut out = Vec::with_capacity(rows.saturating_mul(cols).min(text.len() / 2 + 1));
    let mut r = 0;
    for (ln, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        if r == rows {
            let extra = text.lines().skip(ln).filter(|l| !l.trim().is_empty() && !l.trim().starts_with('#')).count();
            return Err(err(format!(
                "it has {} rows but the character has {rows} vertices (one row per vertex)",
                rows + extra
            )));
        }
        let mut c = 0;
        for tok in t.split_whitespace() {
            if c == cols {
                let n = t.split_whitespace().count();
                return Err(err(format!(
                    "row {} (line {}) has {n} values but {} {} needs {cols} ({cols_what})",
                    r + 1,
                    ln + 1,
                    kind.name(),
                    "for this cage"
                )));
            }
            let v: f64 = tok.parse().map_err(|_| {
                err(format!("row {}, column {} (line {}): `{tok}` is not a number", r + 1, c + 1, ln + 1))
            })?;
            if !v.is_finite() {
                return Err(err(format!(
                    "row {}, column {} (line {}): `{tok}` is not a finite number",
                    r + 1,
                    c + 1,
                    ln + 1
                )));
            }
            out.push(v);
            c += 1;
        }
        if c != cols {
            return Err(err(format!(
                "row {} (line {}) has {c} values but {} for this cage needs {cols} ({cols_what})",
                r + 1,
                ln + 1,
                kind.name()
            )));
        }
        r += 1;
    }
    if r != rows {
        return Err(err(format!("it has {r} rows but the character has {rows} vertices (one row per vertex)")));
    }
    Ok(out)
}
