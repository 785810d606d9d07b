//! The Cartesian grid the field lives on: nodes at `lo + h·(i, j, k)`, linear id
//! `i + nx·(j + ny·k)`. Direction codes: 0 = −x, 1 = +x, 2 = −y, 3 = +y, 4 = −z, 5 = +z.

use glam::DVec3;

#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Position of node (0, 0, 0).
    pub lo: DVec3,
    /// Spacing (world units).
    pub h: f64,
    /// Nodes per axis.
    pub n: [usize; 3],
}

impl Grid {
    /// Grid covering [lo, hi] with `margin` extra nodes on every side.
    pub fn covering(lo: DVec3, hi: DVec3, h: f64, margin: usize) -> Grid {
        let ext = hi - lo;
        let m = margin as f64 * h;
        let n = [0, 1, 2].map(|a| (ext[a] / h).ceil() as usize + 1 + 2 * margin);
        Grid { lo: lo - DVec3::splat(m), h, n }
    }
    pub fn len(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    #[inline]
    pub fn id(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.n[0] * (j + self.n[1] * k)
    }
    #[inline]
    pub fn ijk(&self, id: usize) -> [usize; 3] {
        let i = id % self.n[0];
        let r = id / self.n[0];
        [i, r % self.n[1], r / self.n[1]]
    }
    #[inline]
    pub fn pos(&self, c: [usize; 3]) -> DVec3 {
        self.lo + DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64) * self.h
    }
    #[inline]
    pub fn stride(&self, axis: usize) -> usize {
        match axis {
            0 => 1,
            1 => self.n[0],
            _ => self.n[0] * self.n[1],
        }
    }
    /// Neighbour of `id` in direction `dir` (0..6), or None at the grid border.
    #[inline]
    pub fn neighbour(&self, id: usize, c: [usize; 3], dir: usize) -> Option<usize> {
        let a = dir / 2;
        if dir.is_multiple_of(2) {
            (c[a] > 0).then(|| id - self.stride(a))
        } else {
            (c[a] + 1 < self.n[a]).then(|| id + self.stride(a))
        }
    }
    /// Cell containing p (lower corner index) and local coordinates in \[0, 1\]³, or None outside.
    #[inline]
    pub fn cell(&self, p: DVec3) -> Option<([usize; 3], DVec3)> {
        let q = (p - self.lo) / self.h;
        let mut c = [0usize; 3];
        let mut t = DVec3::ZERO;
        for a in 0..3 {
            if q[a].is_nan() || q[a] < 0.0 || q[a] > (self.n[a] - 1) as f64 {
                return None;
            }
            let f = q[a].floor().min((self.n[a] - 2) as f64);
            c[a] = f as usize;
            t[a] = q[a] - f;
        }
        Some((c, t))
    }
}
