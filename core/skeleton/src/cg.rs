//! `.cg` curve skeletons (Tagliasacchi et al. 2012, starlab-mcfskel / CGAL MCF output):
//!
//! ```text
//! # D:3 NV:<nv> NE:<ne>
//! v <x> <y> <z>      nv lines
//! e <i> <j>          ne lines, 1-based vertex indices
//! ```
//!
//! No radii.
//!
//! ```
//! let s = cagelab_skeleton::cg::read("# D:3 NV:2 NE:1\nv 0 0 0\nv 1 0 0\ne 1 2\n").unwrap();
//! assert_eq!(s.edges, vec![[0, 1]]);
//! ```

use crate::{Skeleton, SkeletonError};
use glam::DVec3;

fn perr(line: usize, message: impl Into<String>) -> SkeletonError {
    SkeletonError::Parse { format: "CG", line, message: message.into() }
}

fn header_field(h: &str, key: &str, lno: usize) -> Result<usize, SkeletonError> {
    let tok = h
        .split_whitespace()
        .find_map(|t| t.strip_prefix(key))
        .ok_or_else(|| perr(lno, format!("the header `# D:3 NV:<nv> NE:<ne>` lacks {key}")))?;
    tok.parse().map_err(|_| perr(lno, format!("{key}`{tok}` is not a count")))
}

/// Parse `.cg` text. The vertex/edge counts of the header must match the body.
pub fn read(text: &str) -> Result<Skeleton, SkeletonError> {
    let mut nodes = Vec::new();
    let mut edges = Vec::new();
    let mut counts: Option<(usize, usize, usize)> = None;
    for (ln, raw) in text.lines().enumerate() {
        let lno = ln + 1;
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if let Some(h) = line.strip_prefix('#') {
            if counts.is_none() && h.contains("NV:") {
                counts = Some((header_field(h, "NV:", lno)?, header_field(h, "NE:", lno)?, lno));
            }
            continue;
        }
        let c: Vec<&str> = line.split_whitespace().collect();
        match c[0] {
            "v" => {
                if c.len() < 4 {
                    return Err(perr(lno, "a vertex line needs `v x y z`"));
                }
                let mut p = [0.0; 3];
                for k in 0..3 {
                    p[k] = c[k + 1].parse::<f64>().map_err(|_| perr(lno, format!("`{}` is not a number", c[k + 1])))?;
                    if !p[k].is_finite() {
                        return Err(perr(lno, "a coordinate is NaN or infinite"));
                    }
                }
                nodes.push(DVec3::from_array(p));
            }
            "e" => {
                if c.len() < 3 {
                    return Err(perr(lno, "an edge line needs `e i j`"));
                }
                let mut ids = [0u32; 2];
                for k in 0..2 {
                    let v: i64 = c[k + 1].parse().map_err(|_| perr(lno, format!("`{}` is not a vertex index", c[k + 1])))?;
                    if v == 0 {
                        return Err(perr(lno, "vertex index 0: .cg indices are 1-based (is this a 0-based file?)"));
                    }
                    let nv = counts.map(|c| c.0).unwrap_or(nodes.len()).max(nodes.len());
                    if v < 0 || v as usize > nv {
                        return Err(perr(lno, format!("vertex index {v} is out of range 1..{nv}")));
                    }
                    ids[k] = (v - 1) as u32;
                }
                if ids[0] == ids[1] {
                    return Err(perr(lno, "an edge joins a vertex to itself"));
                }
                edges.push(ids);
            }
            other => return Err(perr(lno, format!("unknown record `{other}` (expected v or e)"))),
        }
    }
    if nodes.is_empty() {
        return Err(SkeletonError::Empty);
    }
    if let Some((nv, ne, lno)) = counts {
        if nv != nodes.len() || ne != edges.len() {
            return Err(perr(
                lno,
                format!("the header announces {nv} vertices and {ne} edges but the file has {} and {}", nodes.len(), edges.len()),
            ));
        }
    }
    let s = Skeleton::new(nodes, edges);
    s.validate()?;
    Ok(s)
}

/// Write `.cg` text (1-based indices).
pub fn write(s: &Skeleton) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let _ = writeln!(out, "# D:3 NV:{} NE:{}", s.nodes.len(), s.edges.len());
    for p in &s.nodes {
        let _ = writeln!(out, "v {:?} {:?} {:?}", p.x, p.y, p.z);
    }
    for e in &s.edges {
        let _ = writeln!(out, "e {} {}", e[0] + 1, e[1] + 1);
    }
    out
}
