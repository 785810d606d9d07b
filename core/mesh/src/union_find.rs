//! Disjoint sets with path halving (mesh components, fans around a vertex, skeleton voxels).

/// Disjoint sets over `0..n`.
///
/// ```
/// let mut u = cagelab_mesh::union_find::UnionFind::new(4);
/// u.union(0, 2);
/// assert!(u.same(0, 2) && !u.same(0, 1));
/// ```
pub struct UnionFind(Vec<usize>);

impl UnionFind {
    pub fn new(n: usize) -> Self {
        UnionFind((0..n).collect())
    }
    /// Start over with `n` singletons, reusing the buffer (for many small problems in a loop).
    pub fn reset(&mut self, n: usize) {
        self.0.clear();
        self.0.extend(0..n);
    }
    /// Representative of `x`'s set.
    pub fn find(&mut self, mut x: usize) -> usize {
        while self.0[x] != x {
            self.0[x] = self.0[self.0[x]];
            x = self.0[x];
        }
        x
    }
    /// Join the sets of `a` and `b`; false when they were one already.
    pub fn union(&mut self, a: usize, b: usize) -> bool {
        let (ra, rb) = (self.find(a), self.find(b));
        self.0[ra] = rb;
        ra != rb
    }
    pub fn same(&mut self, a: usize, b: usize) -> bool {
        self.find(a) == self.find(b)
    }
}
