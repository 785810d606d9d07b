//! Distance-ordered homotopic thinning (Pudney 1998): inside voxels are deleted one at a time,
//! smallest distance-to-surface first, if they are *simple* (deleting them changes neither the
//! number of object components, cavities nor tunnels) and are not curve end points. Deleting in
//! distance order peels the shape like an onion, so what remains is a 1-voxel-thin curve set
//! along the ridge of the distance field, i.e. centred. Topology is preserved by construction.
//!
//! Simple-point test (Bertrand & Malandain 1994): x is simple for (26, 6) connectivity iff the
//! object voxels of its 26-neighbourhood form exactly one 26-component and the background voxels
//! of its 18-neighbourhood contain exactly one 6-component 6-adjacent to x.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Bit b = (dx+1) + 3(dy+1) + 9(dz+1) of a 3×3×3 neighbourhood; the centre is bit 13.
struct Masks {
    adj26: [u32; 27],
    adj6: [u32; 27],
    n18: u32,
    n6: u32,
}

fn masks() -> Masks {
    let pos = |b: usize| [(b % 3) as i32 - 1, ((b / 3) % 3) as i32 - 1, (b / 9) as i32 - 1];
    let mut m = Masks { adj26: [0; 27], adj6: [0; 27], n18: 0, n6: 0 };
    for a in 0..27 {
        let pa = pos(a);
        for b in 0..27 {
            if a == b || b == 13 {
                continue;
            }
            let pb = pos(b);
            let d: Vec<i32> = (0..3).map(|k| (pa[k] - pb[k]).abs()).collect();
            if d.iter().all(|&x| x <= 1) {
                m.adj26[a] |= 1 << b;
                if d.iter().sum::<i32>() == 1 {
                    m.adj6[a] |= 1 << b;
                }
            }
        }
        let l1: i32 = pa.iter().map(|x| x.abs()).sum();
        if a != 13 && l1 <= 2 {
            m.n18 |= 1 << a;
        }
        if l1 == 1 {
            m.n6 |= 1 << a;
        }
    }
    m
}

/// Number of components of `set` under adjacency `adj` that meet `need` (stops counting at 2).
fn components(set: u32, adj: &[u32; 27], need: u32) -> u32 {
    let mut rem = set;
    let mut count = 0;
    while rem != 0 {
        let mut comp = rem & rem.wrapping_neg();
        loop {
            let mut grow = comp;
            let mut bits = comp;
            while bits != 0 {
                let b = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                grow |= adj[b];
            }
            grow &= set;
            if grow == comp {
                break;
            }
            comp = grow;
        }
        rem &= !comp;
        if comp & need != 0 {
            count += 1;
            if count > 1 {
                return count;
            }
        }
    }
    count
}

/// Thin `fg` (1 = object, #cells of a grid with `dims`, object cells never on the grid border)
/// in place, in increasing order of `key` (e.g. squared distance to the surface).
/// End points (exactly one object neighbour) with `key ≥ keep_end_key` are kept.
/// `progress` gets fractions in [0, 1].
pub fn thin(fg: &mut [u8], dims: [usize; 3], key: &[f64], keep_end_key: f64, progress: &mut dyn FnMut(f64)) {
    let m = masks();
    let (nx, ny) = (dims[0] as isize, dims[1] as isize);
    let offs: Vec<isize> = (0..27)
        .map(|b| {
            let (dx, dy, dz) = ((b % 3) as isize - 1, ((b / 3) % 3) as isize - 1, (b / 9) as isize - 1);
            dx + nx * (dy + ny * dz)
        })
        .collect();
    let neigh = |fg: &[u8], i: usize| -> u32 {
        let mut s = 0u32;
        for (b, &o) in offs.iter().enumerate() {
            if b != 13 && fg[(i as isize + o) as usize] != 0 {
                s |= 1 << b;
            }
        }
        s
    };
    let mut queued = vec![false; fg.len()];
    let mut heap = BinaryHeap::new();
    let qkey = |k: f64| (k * 64.0) as u64;
    for i in 0..fg.len() {
        if fg[i] != 0 && neigh(fg, i) & m.n6 != m.n6 {
            queued[i] = true;
            heap.push(Reverse((qkey(key[i]), i)));
        }
    }
    let total = fg.iter().filter(|&&v| v != 0).count().max(1);
    let (mut deleted, mut next_report) = (0usize, total / 50 + 1);
    while let Some(Reverse((_, i))) = heap.pop() {
        queued[i] = false;
        if fg[i] == 0 {
            continue;
        }
        let nb = neigh(fg, i);
        let count = nb.count_ones();
        if count <= 1 && (count == 0 || key[i] >= keep_end_key) {
            continue; // isolated point or curve end: keep
        }
        if components(nb, &m.adj26, u32::MAX) != 1 {
            continue;
        }
        let bg = !nb & m.n18;
        if components(bg, &m.adj6, m.n6) != 1 {
            continue;
        }
        fg[i] = 0;
        deleted += 1;
        if deleted >= next_report {
            next_report += total / 50 + 1;
            progress((deleted as f64 / total as f64).min(1.0));
        }
        for (b, &o) in offs.iter().enumerate() {
            let j = (i as isize + o) as usize;
            if b != 13 && fg[j] != 0 && !queued[j] {
                queued[j] = true;
                heap.push(Reverse((qkey(key[j]), j)));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn simple(nb: u32) -> bool {
        let m = masks();
        components(nb, &m.adj26, u32::MAX) == 1 && components(!nb & m.n18, &m.adj6, m.n6) == 1
    }

    #[test]
    fn simple_point_cases() {
        let m = masks();
        // a voxel with one neighbour is simple (end of a line)
        assert!(simple(1 << 4));
        // middle of a line (two opposite face neighbours) is not simple
        assert!(!simple(1 << 4 | 1 << 22));
        // full neighbourhood: interior point, not simple
        assert!(!simple(((1u32 << 27) - 1) & !(1 << 13)));
        // middle of a plane z = 0 (all 8 in-plane neighbours) is not simple (would punch a hole)
        let mut plane = 0;
        for b in 9..18 {
            if b != 13 {
                plane |= 1 << b;
            }
        }
        assert!(!simple(plane));
        // the half space below (z = -1 layer full, plus plane): a border point, simple
        assert!(simple(plane | 0x1ff));
        assert_eq!(m.n6.count_ones(), 6);
        assert_eq!(m.n18.count_ones(), 18);
    }
}

#[cfg(test)]
mod box_tests {
    use super::*;

    fn cycles_of(fg: &[u8], dims: [usize; 3]) -> (usize, usize) {
        // Euler characteristic of the voxel set as a cubical complex would be better; here count
        // voxels and simple non-end points left.
        let m = masks();
        let (nx, ny) = (dims[0] as isize, dims[1] as isize);
        let mut left = 0;
        let mut simple_left = 0;
        for i in 0..fg.len() {
            if fg[i] == 0 {
                continue;
            }
            left += 1;
            let mut nb = 0u32;
            for b in 0..27 {
                let (dx, dy, dz) = ((b % 3) as isize - 1, ((b / 3) % 3) as isize - 1, (b / 9) as isize - 1);
                if b != 13 && fg[(i as isize + dx + nx * (dy + ny * dz)) as usize] != 0 {
                    nb |= 1 << b;
                }
            }
            if nb.count_ones() > 1 && components(nb, &m.adj26, u32::MAX) == 1 && components(!nb & m.n18, &m.adj6, m.n6) == 1 {
                simple_left += 1;
            }
        }
        (left, simple_left)
    }

    #[test]
    fn box_thins_to_a_thin_set() {
        let dims = [24, 12, 10];
        let mut fg = vec![0u8; dims[0] * dims[1] * dims[2]];
        let mut key = vec![0.0; fg.len()];
        for k in 2..8 {
            for j in 2..10 {
                for i in 2..22 {
                    let idx = i + dims[0] * (j + dims[1] * k);
                    fg[idx] = 1;
                    let d = [i - 1, 22 - i, j - 1, 10 - j, k - 1, 8 - k].into_iter().min().unwrap();
                    key[idx] = (d * d) as f64;
                }
            }
        }
        thin(&mut fg, dims, &key, 2.0, &mut |_| {});
        let (left, simple_left) = cycles_of(&fg, dims);
        assert_eq!(simple_left, 0, "no simple non-end point remains ({left} voxels)");
        assert!(left < 40, "{left}");
    }
}
