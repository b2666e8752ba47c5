//! Undo and redo of design edits.
//!
//! The history watches the design once per frame. A change becomes one undo step when the
//! editing gesture that made it is over (the pointer released, the number field left), so one
//! slider drag is one step however many frames it took.

use airbag_core::Design;

/// Most undo steps kept.
const MAX_STEPS: usize = 500;

/// Undo and redo stacks of whole designs (a design is a few hundred bytes).
#[derive(Clone, Debug)]
pub struct History {
    undo: Vec<Design>,
    redo: Vec<Design>,
    /// The design after the last committed step.
    stable: Design,
}

impl History {
    /// A history with no steps, starting at `design`.
    pub fn new(design: &Design) -> Self {
        Self {
            undo: Vec::new(),
            redo: Vec::new(),
            stable: design.clone(),
        }
    }

    /// Forgets every step (after opening another design).
    pub fn reset(&mut self, design: &Design) {
        *self = Self::new(design);
    }

    /// Commits the change since the last step, if any, unless a gesture is still `editing`.
    /// Returns true when a step was added.
    pub fn observe(&mut self, design: &Design, editing: bool) -> bool {
        if editing || *design == self.stable {
            return false;
        }
        self.commit(design);
        true
    }

    fn commit(&mut self, design: &Design) {
        let previous = std::mem::replace(&mut self.stable, design.clone());
        self.undo.push(previous);
        if self.undo.len() > MAX_STEPS {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// Steps back: `design` becomes the state before the last step. False if there is none.
    pub fn undo(&mut self, design: &mut Design) -> bool {
        if *design != self.stable {
            // An edit still in progress is a step of its own.
            self.commit(design);
        }
        let Some(previous) = self.undo.pop() else {
            return false;
        };
        self.redo
            .push(std::mem::replace(&mut self.stable, previous));
        design.clone_from(&self.stable);
        true
    }

    /// Steps forward again after [`Self::undo`]. False if there is nothing to redo.
    pub fn redo(&mut self, design: &mut Design) -> bool {
        if *design != self.stable {
            return false;
        }
        let Some(next) = self.redo.pop() else {
            return false;
        };
        self.undo.push(std::mem::replace(&mut self.stable, next));
        design.clone_from(&self.stable);
        true
    }

    /// True when there is a step to undo.
    pub fn can_undo(&self, design: &Design) -> bool {
        !self.undo.is_empty() || *design != self.stable
    }

    /// True when there is a step to redo.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_gesture_is_one_step_and_undo_redo_round_trip() {
        let mut d = Design::default();
        let mut h = History::new(&d);
        for m in [610.0, 620.0, 630.0] {
            d.payload.mass_kg = m;
            assert!(!h.observe(&d, true));
        }
        assert!(h.observe(&d, false));
        d.payload.mass_kg = 700.0;
        h.observe(&d, false);
        assert!(h.undo(&mut d));
        assert_eq!(d.payload.mass_kg, 630.0);
        assert!(h.undo(&mut d));
        assert_eq!(d.payload.mass_kg, 600.0);
        assert!(!h.undo(&mut d));
        assert!(h.redo(&mut d));
        assert_eq!(d.payload.mass_kg, 630.0);
        d.payload.mass_kg = 1.0;
        h.observe(&d, false);
        assert!(!h.can_redo());
    }
}
