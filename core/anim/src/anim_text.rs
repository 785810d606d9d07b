//! CageLab's animation text format (thesis §5.3.5, "Save / Load Animation").
//!
//! ```text
//! k 0          one line per keyframe: its time in seconds, in keyframe order
//! k 1.5
//! c 0 dx dy dz then, for each keyframe i (0-based, counted in the order of the k lines),
//! c 0 dx dy dz one line per cage vertex, in cage vertex order: its offset from the rest cage
//! ...
//! c 1 dx dy dz
//! ```
//!
//! The thesis only says what the file holds (keyframe times and cage keyframes). The layout is
//! CageLab's own `saveAnimation` / `loadAnimation` (github.com/cordafab/Cagelab, common/exportFiles.cpp
//! and importFiles.cpp): all `k` lines first, then `c i dx dy dz` with i counted from 0, offsets =
//! posed − rest cage (common/animatorOperations.cpp), numbers written fixed with 6 decimals.
//! Reading also accepts `#` comments, blank lines, CRLF, any number syntax Rust parses, and `c` lines
//! of different keyframes interleaved (each keyframe's lines stay in vertex order). Keyframes whose
//! times are out of order are sorted by time; keyframes sharing a time (CageLab writes 1.0 for
//! every key) are re-timed one second apart by [`read_with_notes`]. Writing uses shortest round-trip numbers instead of 6 fixed decimals, so a
//! save / load cycle is exact.

use crate::animation::vertex_count_error;
use crate::{AnimError, Animation};
use glam::DVec3;
use std::fmt::Write;

/// Parse an animation for a cage with `cage_vertices` vertices. Errors (with line numbers) on a
/// malformed line, a non-finite number, an unknown keyframe index, no keyframes, or a vertex count
/// that does not match the cage.
pub fn read(text: &str, cage_vertices: usize) -> Result<Animation, AnimError> {
    read_with_notes(text, cage_vertices).map(|(a, _)| a)
}

/// [`read`], but files whose keyframes share a time are accepted and re-timed one second apart in
/// file order (CageLab's `addKeyframe` stamps every key 1.0 s, so its files often look like that);
/// the returned notes say so, for the user.
pub fn read_with_notes(text: &str, cage_vertices: usize) -> Result<(Animation, Vec<String>), AnimError> {
    let text = text.trim_start_matches('\u{feff}');
    let mut times: Vec<(f64, usize)> = Vec::new();
    // Per keyframe index: its offsets and the line of its first `c` (for messages).
    let mut offsets: Vec<Vec<DVec3>> = Vec::new();
    let mut pending: Vec<(usize, usize, DVec3)> = Vec::new(); // (line, keyframe, offset)
    for (n, raw) in text.lines().enumerate() {
        let line = n + 1;
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let mut tok = content.split_whitespace();
        let tag = tok.next().unwrap_or("");
        let err = |m: String| AnimError::Text { line, message: m };
        match tag {
            "k" => {
                let t = number(tok.next(), "the keyframe time").map_err(err)?;
                if t < 0.0 {
                    return Err(err(format!("the keyframe time {t} is negative")));
                }
                if let Some(extra) = tok.next() {
                    return Err(err(format!("unexpected `{extra}` after the keyframe time")));
                }
                times.push((t, line));
            }
            "c" => {
                let i = tok.next().ok_or_else(|| err("missing the keyframe index after `c`".into()))?;
                let i: usize = i
                    .parse()
                    .map_err(|_| err(format!("`{i}` is not a keyframe index (0, 1, 2, …)")))?;
                let mut d = [0.0; 3];
                for (axis, x) in d.iter_mut().zip(["dx", "dy", "dz"]) {
                    *axis = number(tok.next(), x).map_err(err)?;
                }
                if let Some(extra) = tok.next() {
                    return Err(err(format!("unexpected `{extra}` after dz")));
                }
                pending.push((line, i, DVec3::from_array(d)));
            }
            other => {
                return Err(err(format!(
                    "expected `k <time>` or `c <keyframe> dx dy dz`, found `{}`",
                    other.chars().take(40).collect::<String>()
                )))
            }
        }
    }
    if times.is_empty() {
        return Err(AnimError::invalid(if pending.is_empty() {
            "the animation file is empty (no `k <time>` keyframe lines)"
        } else {
            "the animation file has cage offsets but no `k <time>` keyframe lines"
        }));
    }
    let k = times.len();
    offsets.resize(k, Vec::new());
    for (line, i, d) in pending {
        if i >= k {
            return Err(AnimError::Text {
                line,
                message: format!(
                    "keyframe {i} does not exist (the file has {k} `k` lines, keyframes 0 to {})",
                    k - 1
                ),
            });
        }
        offsets[i].push(d);
    }
    for (i, o) in offsets.iter().enumerate() {
        if o.len() != cage_vertices {
            if o.is_empty() {
                return Err(AnimError::Text {
                    line: times[i].1,
                    message: format!(
                        "keyframe {i} has no `c {i} dx dy dz` lines (the cage has {cage_vertices} vertices)"
                    ),
                });
            }
            // All keyframes agree but the cage differs: the message CageLab users know.
            if offsets.iter().all(|p| p.len() == o.len()) {
                return Err(vertex_count_error(o.len(), cage_vertices));
            }
            return Err(AnimError::invalid(format!(
                "keyframe {i} has {} vertices but the cage has {cage_vertices}",
                o.len()
            )));
        }
    }
    let mut t: Vec<f64> = times.into_iter().map(|(t, _)| t).collect();
    let mut notes = Vec::new();
    let mut sorted = t.clone();
    sorted.sort_by(f64::total_cmp);
    if sorted.windows(2).any(|w| w[0] == w[1]) {
        let t0 = t[0];
        notes.push(format!(
            "keyframes share times in this file; they were re-timed one second apart in file order ({} s to {} s)",
            t0,
            t0 + (t.len() - 1) as f64
        ));
        for (i, x) in t.iter_mut().enumerate() {
            *x = t0 + i as f64;
        }
    }
    Animation::new(t, offsets).map(|a| (a, notes))
}

/// The animation as text. Numbers use Rust's shortest round-trip formatting, so [`read`] gives back
/// bit-identical times and offsets.
pub fn write(anim: &Animation) -> String {
    let c = anim.num_vertices();
    let mut s = String::with_capacity(16 * anim.num_keys() + 48 * anim.num_keys() * c);
    for t in &anim.times {
        let _ = writeln!(s, "k {t}");
    }
    for (i, o) in anim.offsets.iter().enumerate() {
        for d in o {
            let _ = writeln!(s, "c {i} {} {} {}", d.x, d.y, d.z);
        }
    }
    s
}

fn number(tok: Option<&str>, what: &str) -> Result<f64, String> {
    let t = tok.ok_or_else(|| format!("missing {what}"))?;
    let x: f64 = t.parse().map_err(|_| format!("`{t}` is not a number ({what})"))?;
    if !x.is_finite() {
        return Err(format!("{what} is `{t}`, not a finite number"));
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cagelab_files_with_equal_times_are_retimed() {
        let text = "k 1.000000\nk 1.000000\nk 1.000000\nc 0 0 0 0\nc 1 1 0 0\nc 2 2 0 0\n";
        let (a, notes) = read_with_notes(text, 1).unwrap();
        assert_eq!(a.times, vec![1.0, 2.0, 3.0]);
        // File order is kept: key i has offset i.
        assert_eq!(a.offsets.iter().map(|o| o[0].x).collect::<Vec<_>>(), vec![0.0, 1.0, 2.0]);
        assert_eq!(notes.len(), 1);
        let (_, none) = read_with_notes("k 0\nk 2\nc 0 0 0 0\nc 1 0 0 0\n", 1).unwrap();
        assert!(none.is_empty());
    }

    #[test]
    fn reads_the_documented_layout() {
        let a = read("# two keys\r\nk 0\r\nk 1.5\r\n\r\nc 0 1 2 3\r\nc 0 0 0 0\r\nc 1 -1 0.5 1e-3\r\nc 1 4 5 6 # last\r\n", 2).unwrap();
        assert_eq!(a.times, vec![0.0, 1.5]);
        assert_eq!(a.offsets[0], vec![DVec3::new(1.0, 2.0, 3.0), DVec3::ZERO]);
        assert_eq!(a.offsets[1], vec![DVec3::new(-1.0, 0.5, 0.001), DVec3::new(4.0, 5.0, 6.0)]);
    }

    #[test]
    fn reads_what_cagelab_writes() {
        // CageLab's saveAnimation: fixed, 6 decimals.
        let a = read("k 0.000000\nk 2.500000\nc 0 0.100000 -0.200000 0.000000\nc 1 -1.000000 0.000000 3.250000\n", 1).unwrap();
        assert_eq!(a.times, vec![0.0, 2.5]);
        assert_eq!(a.offsets, vec![vec![DVec3::new(0.1, -0.2, 0.0)], vec![DVec3::new(-1.0, 0.0, 3.25)]]);
    }

    #[test]
    fn out_of_order_keys_are_sorted_with_their_offsets() {
        let a = read("k 2\nk 1\nc 0 2 2 2\nc 1 1 1 1\n", 1).unwrap();
        assert_eq!(a.times, vec![1.0, 2.0]);
        assert_eq!(a.offsets, vec![vec![DVec3::ONE], vec![DVec3::splat(2.0)]]);
    }

    #[test]
    fn refusals_say_what_and_where() {
        let msg = |s: &str, c| read(s, c).unwrap_err().to_string();
        assert_eq!(msg("k 0\nc 0 1 2 3\n", 2), "The animation has 1 vertices per keyframe but the cage has 2.");
        assert!(msg("", 1).contains("empty"));
        assert!(msg("# only a comment\n\n", 1).contains("empty"));
        assert_eq!(msg("k 0\nc 0 1 nan 3\n", 1), "Could not read the animation: line 2: dy is `nan`, not a finite number.");
        assert!(msg("k inf\nc 0 1 2 3\n", 1).contains("line 1"));
        assert!(msg("k 0\nc 0 1 2\n", 1).contains("line 2: missing dz"));
        assert!(msg("k 0\nc 3 1 2 3\n", 1).contains("line 2: keyframe 3 does not exist"));
        assert!(msg("k 0\nk 1\nc 0 1 2 3\n", 1).contains("line 2: keyframe 1 has no"));
        assert!(msg("k 0\nx 1\n", 1).contains("line 2: expected"));
        assert!(msg("k -1\nc 0 0 0 0\n", 1).contains("negative"));
        assert!(msg("k 0\nk 1\nc 0 0 0 0\nc 0 0 0 0\nc 1 0 0 0\n", 2).contains("Keyframe 1 has 1 vertices"));
    }

    #[test]
    fn write_read_is_bit_exact() {
        let mut r = 0x9E3779B97F4A7C15u64;
        let mut next = || {
            r ^= r << 13;
            r ^= r >> 7;
            r ^= r << 17;
            f64::from_bits((r >> 12) | 0x3FF0_0000_0000_0000) - 1.5 // [-0.5, 0.5)
        };
        let times = vec![0.0, 1.0 / 3.0, 0.1 + 0.2, 7.25];
        let offsets: Vec<Vec<DVec3>> = (0..4)
            .map(|_| (0..5).map(|_| DVec3::new(next() * 1e-9, next() * 1e6, -0.0 + next())).collect())
            .collect();
        let a = Animation::new(times, offsets).unwrap();
        let b = read(&write(&a), 5).unwrap();
        for (x, y) in a.times.iter().zip(&b.times) {
            assert_eq!(x.to_bits(), y.to_bits());
        }
        for (p, q) in a.offsets.iter().flatten().zip(b.offsets.iter().flatten()) {
            for (x, y) in p.to_array().iter().zip(q.to_array()) {
                assert_eq!(x.to_bits(), y.to_bits());
            }
        }
        assert_eq!(write(&b), write(&a));
    }
}
