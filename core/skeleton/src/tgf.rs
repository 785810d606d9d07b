//! TGF (trivial graph format) as read by libigl `readTGF`:
//!
//! ```text
//! <id> <x> <y> <z> [extra columns]   one line per joint; id 1-based, ignored
//! #
//! <a> <b> [flags]                    one line per bone, 1-based joint ids
//! #
//! ```
//!
//! ```
//! let s = cagelab_skeleton::tgf::read("1 0 0 0\n2 0 1 0\n#\n1 2\n#\n").unwrap();
//! assert_eq!((s.nodes.len(), s.edges, ), (2, vec![[0, 1]]));
//! ```

use crate::{Skeleton, SkeletonError};
use glam::DVec3;

fn perr(line: usize, message: impl Into<String>) -> SkeletonError {
    SkeletonError::Parse { format: "TGF", line, message: message.into() }
}

/// Parse TGF text. Columns after `id x y z` and after `a b` are ignored (libigl legacy values).
/// Edge ids are 1-based; a 0 id is reported as a 0-based/1-based mix-up.
pub fn read(text: &str) -> Result<Skeleton, SkeletonError> {
    let mut nodes = Vec::new();
    let mut edges = Vec::new();
    let mut section = 0; // 0 = joints, 1 = edges, 2 = done
    let mut zero_based_ids = false; // the first joint's id column is 0: a 0-based writer
    for (ln, raw) in text.lines().enumerate() {
        let line = raw.trim();
        let lno = ln + 1;
        if line.is_empty() {
            continue;
        }
        if line.starts_with('#') {
            section += 1;
            continue;
        }
        let cols: Vec<&str> = line.split_whitespace().collect();
        match section {
            0 => {
                if cols.len() < 4 {
                    return Err(perr(lno, format!("a joint line needs `id x y z`, found {} columns", cols.len())));
                }
                let mut p = [0.0; 3];
                for k in 0..3 {
                    p[k] = cols[k + 1]
                        .parse::<f64>()
                        .map_err(|_| perr(lno, format!("`{}` is not a number", cols[k + 1])))?;
                    if !p[k].is_finite() {
                        return Err(perr(lno, "a coordinate is NaN or infinite"));
                    }
                }
                if nodes.is_empty() && cols[0] == "0" {
                    zero_based_ids = true;
                }
                nodes.push(DVec3::from_array(p));
            }
            1 => {
                if cols.len() < 2 {
                    return Err(perr(lno, "an edge line needs two joint ids"));
                }
                let mut ids = [0u32; 2];
                for k in 0..2 {
                    let v: i64 = cols[k].parse().map_err(|_| perr(lno, format!("`{}` is not a joint id", cols[k])))?;
                    if v == 0 {
                        return Err(perr(lno, "joint id 0: TGF ids are 1-based (is this a 0-based file?)"));
                    }
                    if v < 0 || v as usize > nodes.len() {
                        let hint = if zero_based_ids { " (the joint ids start at 0: TGF ids are 1-based)" } else { "" };
                        return Err(perr(lno, format!("joint id {v} is out of range 1..{}{hint}", nodes.len())));
                    }
                    ids[k] = (v - 1) as u32;
                }
                if ids[0] == ids[1] {
                    return Err(perr(lno, "an edge joins a joint to itself"));
                }
                edges.push(ids);
            }
            _ => {}
        }
    }
    if nodes.is_empty() {
        return Err(SkeletonError::Empty);
    }
    let s = Skeleton::new(nodes, edges);
    s.validate()?;
    Ok(s)
}

/// Write TGF text (1-based ids).
pub fn write(s: &Skeleton) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    for (i, p) in s.nodes.iter().enumerate() {
        let _ = writeln!(out, "{} {:?} {:?} {:?}", i + 1, p.x, p.y, p.z);
    }
    out.push_str("#\n");
    for e in &s.edges {
        let _ = writeln!(out, "{} {}", e[0] + 1, e[1] + 1);
    }
    out.push_str("#\n");
    out
}
