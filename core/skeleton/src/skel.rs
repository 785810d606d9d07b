//! `.skel` curve skeletons (Livesu et al. 2012, as read by cinolib `read_LIVESU2012`):
//!
//! ```text
//! ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST
//! <N>
//! <id> <x> <y> <z> <r> <k> <n1> … <nk>     N lines; arcs are undirected adjacency
//! ```
//!
//! Points with k = 0 are dropped and ids are remapped to 0..N'-1 in file order (as cinolib does).
//! Radii (max-ball radius, the thesis' r(p)) are kept in [`Skeleton::radii`].
//!
//! ```
//! let s = cagelab_skeleton::skel::read("ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n2\n0 0 0 0 0.5 1 1\n1 1 0 0 0.25 1 0\n").unwrap();
//! assert_eq!(s.edges, vec![[0, 1]]);
//! assert_eq!(s.radii, Some(vec![0.5, 0.25]));
//! ```

use crate::{Skeleton, SkeletonError};
use glam::DVec3;
use std::collections::{BTreeSet, HashMap};

/// First line of every `.skel` file.
pub const HEADER: &str = "ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST";

fn perr(line: usize, message: impl Into<String>) -> SkeletonError {
    SkeletonError::Parse { format: "SKEL", line, message: message.into() }
}

/// Parse `.skel` text into a skeleton with radii (#N'), dropping isolated points.
pub fn read(text: &str) -> Result<Skeleton, SkeletonError> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim())).filter(|(_, l)| !l.is_empty());
    let Some((_, first)) = lines.next() else { return Err(SkeletonError::Empty) };
    // The header is optional in practice; if the first line is a bare integer take it as N.
    let (nline, ntext) = if first.starts_with("ID") {
        lines.next().ok_or_else(|| perr(1, "the point count (line 2) is missing"))?
    } else if first.split_whitespace().count() == 1 {
        (1, first)
    } else {
        return Err(perr(1, format!("expected the header `{HEADER}`")));
    };
    let n: usize = ntext.parse().map_err(|_| perr(nline, format!("`{ntext}` is not a point count")))?;
    if n == 0 {
        return Err(SkeletonError::Empty);
    }
    let mut raw: Vec<(i64, DVec3, f64, Vec<i64>, usize)> = Vec::with_capacity(n.min(1 << 20));
    for _ in 0..n {
        let Some((lno, line)) = lines.next() else {
            return Err(perr(nline, format!("the file announces {n} points but has only {}", raw.len())));
        };
        let c: Vec<&str> = line.split_whitespace().collect();
        if c.len() < 6 {
            return Err(perr(lno, format!("a point line needs `id x y z r k n1..nk`, found {} columns", c.len())));
        }
        let id: i64 = c[0].parse().map_err(|_| perr(lno, format!("`{}` is not a point id", c[0])))?;
        let mut v = [0.0; 4];
        for k in 0..4 {
            v[k] = c[k + 1].parse::<f64>().map_err(|_| perr(lno, format!("`{}` is not a number", c[k + 1])))?;
            if !v[k].is_finite() {
                return Err(perr(lno, "a coordinate or radius is NaN or infinite"));
            }
        }
        if v[3] < 0.0 {
            return Err(perr(lno, "the radius is negative"));
        }
        let k: usize = c[5].parse().map_err(|_| perr(lno, format!("`{}` is not a neighbour count", c[5])))?;
        // `k` comes from the file: compare it with the ids present (no `6 + k`, no allocation from it).
        if k > c.len() - 6 {
            return Err(perr(lno, format!("the point has {k} neighbours but only {} ids follow", c.len() - 6)));
        }
        let mut nb = Vec::with_capacity(k); // k ≤ the columns on the line
        for s in &c[6..6 + k] {
            nb.push(s.parse::<i64>().map_err(|_| perr(lno, format!("`{s}` is not a neighbour id")))?);
        }
        raw.push((id, DVec3::new(v[0], v[1], v[2]), v[3], nb, lno));
    }
    let mut map = HashMap::new();
    let mut all_ids = HashMap::new();
    let mut nodes = Vec::new();
    let mut radii = Vec::new();
    for (id, p, r, nb, lno) in &raw {
        if all_ids.insert(*id, *lno).is_some() {
            return Err(perr(*lno, format!("point id {id} appears twice")));
        }
        if !nb.is_empty() {
            map.insert(*id, nodes.len() as u32);
            nodes.push(*p);
            radii.push(*r);
        }
    }
    let mut arcs = BTreeSet::new();
    for (id, _, _, nb, lno) in &raw {
        for &m in nb {
            if m == *id {
                return Err(perr(*lno, format!("point {id} lists itself as a neighbour")));
            }
            let Some(&j) = map.get(&m) else {
                return Err(perr(*lno, format!("neighbour id {m} is not a point of the file (or has no neighbours)")));
            };
            let i = map[id];
            arcs.insert((i.min(j), i.max(j)));
        }
    }
    let s = Skeleton { nodes, edges: arcs.into_iter().map(|(a, b)| [a, b]).collect(), radii: Some(radii) };
    s.validate()?;
    Ok(s)
}

/// Write `.skel` text (ids 0..N-1). Missing radii are written as 0.
pub fn write(s: &Skeleton) -> String {
    use std::fmt::Write;
    let adj = s.adjacency();
    let mut out = String::new();
    let _ = writeln!(out, "{HEADER}");
    let _ = writeln!(out, "{}", s.nodes.len());
    for (i, p) in s.nodes.iter().enumerate() {
        let r = s.radii.as_ref().and_then(|r| r.get(i)).copied().unwrap_or(0.0);
        let _ = write!(out, "{} {:?} {:?} {:?} {:?} {}", i, p.x, p.y, p.z, r, adj[i].len());
        for n in &adj[i] {
            let _ = write!(out, " {n}");
        }
        out.push('\n');
    }
    out
}
