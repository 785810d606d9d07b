//! What one *Auto cage* run computes more than once: the rungs of the fallback ladder cut the
//! same skeleton again (straight tubes, trimmed first then the full ladder), so they would build
//! the same guiding field and run the same inflation from the same start. Every step is
//! deterministic, so a hit returns what the recomputation would; the memo lives for one run.
//!
//! Fields are large (15–31 MB on the shared meshes), so only the last two are kept.

use crate::inflate::Inflated;
use cagelab_field::{Field, FieldOptions};
use cagelab_mesh::{DVec3, TriMesh};
use cagelab_skeleton::Skeleton;
use std::cell::RefCell;
use std::rc::Rc;

const FIELDS_KEPT: usize = 2;

/// A guiding field and, once asked for, the ways in (integral lines of −∇f) of the inflation's
/// test points (the same points for the whole run).
pub(crate) struct Solved {
    /// Unique within the memo (keys the inflations run on this field).
    id: u64,
    pub field: Field,
    ways_in: std::cell::OnceCell<Vec<Vec<DVec3>>>,
}

impl Solved {
    pub fn ways_in(&self, trace: impl FnOnce(&Field) -> Vec<Vec<DVec3>>) -> &[Vec<DVec3>] {
        self.ways_in.get_or_init(|| trace(&self.field))
    }
}

type FieldKey = (u64, Skeleton, FieldOptions);
type InflationKey = (u64, String);

#[derive(Default)]
pub(crate) struct Memo {
    fields: RefCell<Vec<(FieldKey, Rc<Solved>)>>,
    next_id: std::cell::Cell<u64>,
    skeletons: RefCell<Vec<((u64, String), Skeleton)>>,
    inflations: RefCell<Vec<(InflationKey, Inflated)>>,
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
        if let Some((_, s)) = self.fields.borrow().iter().find(|(k, _)| *k == key) {
            return Ok(s.clone());
        }
        let field = build()?;
        let id = self.next_id.get();
        self.next_id.set(id + 1);
        let s = Rc::new(Solved { id, field, ways_in: Default::default() });
        let mut f = self.fields.borrow_mut();
        if f.len() >= FIELDS_KEPT {
            f.remove(0);
        }
        f.push((key, s.clone()));
        Ok(s)
    }

    /// The inflation described by `what` (every input that decides it, e.g. the start cage, its
    /// mirror and the options, written out) for the field `solved`, from the memo or from `run`.
    /// A cancelled run is not kept.
    pub fn inflation(&self, solved: &Solved, what: String, run: impl FnOnce() -> Inflated) -> Inflated {
        let key = (solved.id, what);
        if let Some((_, a)) = self.inflations.borrow().iter().find(|(k, _)| *k == key) {
            return a.clone();
        }
        let a = run();
        if !a.cancelled {
            self.inflations.borrow_mut().push((key, a.clone()));
        }
        a
    }
}
