//! What one *Auto cage* run computes more than once: the rungs of the fallback ladder cut the
//! same skeleton again (straight tubes, trimmed first then the full ladder), so they would build
//! the same guiding field and run the same inflation from the same start. Every step is
//! deterministic, so a hit returns what the recomputation would; the memo lives for one run.
//!
//! Fields are large (15–31 MB on the shared meshes), so only the last one is kept, and dropped
//! before the next is built (keeping two raised the cow's peak RSS 88 → 129 MB); the inflations
//! are keyed by what their field was built from, so they outlive it.

use crate::inflate::Inflated;
use cagelab_field::{Field, FieldOptions};
use cagelab_mesh::{DVec3, TriMesh};
use cagelab_skeleton::Skeleton;
use std::cell::RefCell;
use std::rc::Rc;

/// A guiding field and, once asked for, the ways in (integral lines of −∇f) of the inflation's
/// test points (the same points for the whole run).
pub(crate) struct Solved {
    /// What the field was built from (keys the inflations run on it).
    key: FieldKey,
    pub field: Field,
    ways_in: std::cell::OnceCell<Vec<Vec<DVec3>>>,
}

impl Solved {
    pub fn ways_in(&self, trace: impl FnOnce(&Field) -> Vec<Vec<DVec3>>) -> &[Vec<DVec3>] {
        self.ways_in.get_or_init(|| trace(&self.field))
    }
}

type FieldKey = (u64, Skeleton, FieldOptions);
type InflationKey = (FieldKey, String);

#[derive(Default)]
pub(crate) struct Memo {
    field: RefCell<Option<Rc<Solved>>>,
    skeletons: RefCell<Vec<((u64, String), Skeleton)>>,
    inflations: RefCell<Vec<(InflationKey, usize, Inflated)>>,
}

/// A fingerprint of a mesh's vertices and triangles (FNV-1a over their bits).
pub(crate) fn fingerprint(m: &TriMesh) -> u64 {
    let mut h = 0xcbf29ce484222325u64;
    let mut eat = |x: u64| {
        h ^= x;
        h = h.wrapping_mul(0x100000001b3);
    };
    eat(m.positions.len() as u64);
    for p in &m.positions {
        eat(p.x.to_bits());
        eat(p.y.to_bits());
        eat(p.z.to_bits());
    }
    for t in &m.triangles {
        eat(((t[0] as u64) << 32) | t[1] as u64);
        eat(t[2] as u64);
    }
    h
}

impl Memo {
    /// The automatic skeleton of the mesh with fingerprint `mesh` and settings `what` (written
    /// out), from the memo or from `make`.
    pub fn skeleton<E>(&self, mesh: u64, what: String, make: impl FnOnce() -> Result<Skeleton, E>) -> Result<Skeleton, E> {
        let key = (mesh, what);
        if let Some((_, s)) = self.skeletons.borrow().iter().find(|(k, _)| *k == key) {
            return Ok(s.clone());
        }
        let s = make()?;
        self.skeletons.borrow_mut().push((key, s.clone()));
        Ok(s)
    }

    /// The field of `skel` on the mesh with fingerprint `mesh`, from the memo or from `build`.
    pub fn field<E>(
        &self,
        mesh: u64,
        skel: &Skeleton,
        opts: &FieldOptions,
        build: impl FnOnce() -> Result<Field, E>,
    ) -> Result<Rc<Solved>, E> {
        let key = (mesh, skel.clone(), opts.clone());
        if let Some(s) = self.field.borrow().as_ref().filter(|s| s.key == key) {
            return Ok(s.clone());
        }
        *self.field.borrow_mut() = None;
        let field = build()?;
        let s = Rc::new(Solved { key, field, ways_in: Default::default() });
        *self.field.borrow_mut() = Some(s.clone());
        Ok(s)
    }

    /// The inflation described by `what` (every input that decides it but the patience, e.g. the
    /// start cage, its mirror and the other options, written out) with `patience` for the field
    /// `solved`: from the memo, or from `run`, which is handed the longest earlier run of the
    /// same inputs with another patience, if any (to return or continue it, see
    /// [`crate::inflate::inflate_with_patience`]: a quick try that stalls thus costs nothing
    /// when the longer run follows). A cancelled run is not kept.
    pub fn inflation(&self, solved: &Solved, what: String, patience: usize, run: impl FnOnce(Option<&Inflated>) -> Inflated) -> Inflated {
        let key = (solved.key.clone(), what);
        let earlier = {
            let list = self.inflations.borrow();
            if let Some((_, _, a)) = list.iter().find(|(k, p, _)| *k == key && *p == patience) {
                return a.clone();
            }
            list.iter().filter(|(k, _, _)| *k == key).max_by_key(|(_, _, a)| a.iterations).map(|(_, _, a)| a.clone())
        };
        let a = run(earlier.as_ref());
        if !a.cancelled {
            self.inflations.borrow_mut().push((key, patience, a.clone()));
        }
        a
    }
}
