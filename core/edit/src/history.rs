//! Snapshot undo / redo, shared by every editor (cage posing, skeleton editing): the state before
//! each edit is pushed; undo swaps it with the current state.

/// Snapshot undo/redo: stacks of whole states (a pose or a skeleton is small), at most `limit` undo steps.
#[derive(Clone, Debug)]
pub struct History<T> {
    undo: Vec<T>,
    redo: Vec<T>,
    limit: usize,
}

impl<T> History<T> {
    pub fn new(limit: usize) -> Self {
        History { undo: Vec::new(), redo: Vec::new(), limit: limit.max(1) }
    }
    /// Record the state before an edit; clears redo. Keeps at most `limit` steps.
    pub fn push(&mut self, before: T) {
        self.undo.push(before);
        self.redo.clear();
        if self.undo.len() > self.limit {
            self.undo.remove(0);
        }
    }
    /// The state to go back to (`current` goes to redo), or None.
    pub fn undo(&mut self, current: T) -> Result<T, T> {
        match self.undo.pop() {
            Some(prev) => {
                self.redo.push(current);
                Ok(prev)
            }
            None => Err(current),
        }
    }
    pub fn redo(&mut self, current: T) -> Result<T, T> {
        match self.redo.pop() {
            Some(next) => {
                self.undo.push(current);
                Ok(next)
            }
            None => Err(current),
        }
    }
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }
}

impl<T> Default for History<T> {
    /// No limit on the number of steps.
    fn default() -> Self {
        History::new(usize::MAX)
    }
}

#[cfg(test)]
mod tests {
    use super::History;

    #[test]
    fn history_undoes_and_redoes_in_order_and_a_new_edit_clears_redo() {
        let mut h = History::new(10);
        h.push(1);
        h.push(2);
        assert_eq!(h.undo(3), Ok(2));
        assert_eq!(h.undo(2), Ok(1));
        assert_eq!(h.undo(1), Err(1));
        assert_eq!(h.redo(1), Ok(2));
        h.push(2);
        assert!(!h.can_redo());
        let mut h = History::new(2);
        for i in 0..5 {
            h.push(i);
        }
        assert_eq!(h.undo(5), Ok(4));
        assert_eq!(h.undo(4), Ok(3));
        assert!(!h.can_undo(), "limit");
    }

    #[test]
    fn default_has_no_steps() {
        let mut h: History<u8> = History::default();
        assert!(!h.can_undo() && !h.can_redo());
        assert_eq!(h.undo(1), Err(1));
    }
}
