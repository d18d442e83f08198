//! The document: the drawing being edited, the file it is bound to, the
//! state last saved, and the undo history.
//!
//! The drawing changes only through [`Document::drawing_mut`] and
//! [`Document::edit_mut`], which record what may have changed (a
//! [`Touched`]); the curve caches read that record once a frame
//! ([`Document::take_touched`]), so that the commands ([`Edit`]) never need
//! to know the caches.
//!
//! The [`History`] records each applied edit with a snapshot of the drawing
//! before it: undo restores the snapshot exactly, redo applies the same edit
//! again. A *gesture* (a whole drag) is recorded as one step: its edits must
//! be absolute (each one, applied to the state before the gesture, gives the
//! state after it), which holds for [`Edit::SetPnp`] and [`Edit::SetPnps`].

use std::path::PathBuf;

use super::edit::{Edit, EditError};
use crate::drawing::Drawing;

/// The drawing with its file and the state last saved.
///
/// The drawing is changed only through [`Document::drawing_mut`] and
/// [`Document::edit_mut`], which record what may have changed (a
/// [`Touched`]) for the curve caches.
#[derive(Debug, Clone)]
pub struct Document {
    drawing: Drawing,
    /// The file it is bound to (Ctrl+S writes there).
    pub path: Option<PathBuf>,
    saved: Drawing,
    touched: Touched,
}

impl Document {
    /// A clean document.
    #[must_use]
    pub fn new(drawing: Drawing, path: Option<PathBuf>) -> Self {
        Self {
            saved: drawing.clone(),
            drawing,
            path,
            touched: Touched::Anything,
        }
    }

    /// The drawing being edited.
    #[must_use]
    pub fn drawing(&self) -> &Drawing {
        &self.drawing
    }

    /// The drawing, for a change that may touch anything (undo, redo, a
    /// recovered file).
    pub fn drawing_mut(&mut self) -> &mut Drawing {
        self.touched = Touched::Anything;
        &mut self.drawing
    }

    /// The drawing, for applying `edit` (which is recorded as touching what
    /// [`Touched::by`] says).
    pub fn edit_mut(&mut self, edit: &Edit) -> &mut Drawing {
        self.touched = self.touched.and(Touched::by(edit));
        &mut self.drawing
    }

    /// What may have changed since the last call (then: nothing).
    pub fn take_touched(&mut self) -> Touched {
        std::mem::take(&mut self.touched)
    }

    /// Whether the drawing differs from the state last saved or opened.
    #[must_use]
    pub fn is_dirty(&self) -> bool {
        self.drawing != self.saved
    }

    /// Records the drawing as saved.
    pub(crate) fn mark_saved(&mut self) {
        self.saved = self.drawing.clone();
    }
}

/// Which part of a drawing some edits may have changed: what the curve caches
/// need to know to avoid comparing every pair of every polygon each frame.
///
/// It is conservative: it may name more than changed, never less. Combining
/// two records with [`Touched::and`] names everything either names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Touched {
    /// No curve changed (the drawing's `extra` keys may have).
    #[default]
    Nothing,
    /// At most pair `index` of curve `curve_ix` changed; the curve has the same
    /// length and settings, and no other curve changed.
    Pair {
        /// The polygon that changed: its index in `Drawing::curves`.
        curve_ix: usize,
        /// The pair that changed: its index in that polygon's pairs.
        index: usize,
    },
    /// Only this curve changed (in any way, its length and settings included).
    Curve(usize),
    /// Anything may have changed, curves added or removed included.
    Anything,
}

impl Touched {
    /// What applying `edit` may change (whether or not it succeeds).
    #[must_use]
    pub fn by(edit: &Edit) -> Self {
        match edit {
            Edit::SetPnp {
                curve_ix, index, ..
            } => Touched::Pair {
                curve_ix: *curve_ix,
                index: *index,
            },
            Edit::SetPnps { curve_ix, .. }
            | Edit::InsertPnp { curve_ix, .. }
            | Edit::DeletePnps { curve_ix, .. }
            | Edit::Rename { curve_ix, .. }
            | Edit::SetClosed { curve_ix, .. }
            | Edit::SetScheme { curve_ix, .. }
            | Edit::SetComparison { curve_ix, .. }
            | Edit::SetLevels { curve_ix, .. }
            | Edit::Reflect { curve_ix, .. }
            | Edit::Translate { curve_ix, .. }
            | Edit::NaiveNormals { curve_ix, .. }
            | Edit::InitialNormals { curve_ix, .. }
            | Edit::SetCorners { curve_ix, .. }
            | Edit::Refit { curve_ix, .. }
            | Edit::SetCurveExtra { curve_ix, .. } => Touched::Curve(*curve_ix),
            Edit::AddCurve { .. }
            | Edit::AddCurves { .. }
            | Edit::MoveCurve { .. }
            | Edit::DeleteCurve { .. } => Touched::Anything,
            Edit::SetExtra { .. } => Touched::Nothing,
        }
    }

    /// What `self` and then `other` may have changed together.
    #[must_use]
    pub fn and(self, other: Self) -> Self {
        use Touched::{Anything, Curve, Nothing, Pair};
        let curve_of = |t: Self| match t {
            Pair { curve_ix, .. } | Curve(curve_ix) => Some(curve_ix),
            Nothing | Anything => None,
        };
        match (self, other) {
            (Nothing, t) | (t, Nothing) => t,
            (Anything, _) | (_, Anything) => Anything,
            (a, b) if a == b => a,
            (a, b) => match (curve_of(a), curve_of(b)) {
                (Some(x), Some(y)) if x == y => Curve(x),
                _ => Anything,
            },
        }
    }
}

/// One recorded step: the edit and the drawing just before it.
#[derive(Debug, Clone)]
struct Step {
    edit: Edit,
    before: Drawing,
}

/// A gesture in progress: the state before it and its latest edit.
#[derive(Debug, Clone)]
struct Gesture {
    before: Drawing,
    last: Option<Edit>,
}

/// Undo and redo stacks.
#[derive(Debug, Clone, Default)]
pub struct History {
    undo: Vec<Step>,
    redo: Vec<Step>,
    gesture: Option<Gesture>,
}

impl History {
    /// How many steps undo keeps.
    pub const LIMIT: usize = 1000;

    /// Applies `edit` to `drawing` and records it as one undo step.
    ///
    /// # Errors
    /// Whatever [`Edit::apply`] returns; nothing is recorded then.
    pub fn apply(&mut self, drawing: &mut Drawing, edit: Edit) -> Result<(), EditError> {
        self.end_gesture(drawing);
        let before = drawing.clone();
        edit.apply(drawing)?;
        if *drawing != before {
            self.push(Step { edit, before });
        }
        Ok(())
    }

    fn push(&mut self, step: Step) {
        self.undo.push(step);
        if self.undo.len() > Self::LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// Starts a gesture: the edits until [`History::end_gesture`] become one
    /// undo step.
    pub fn begin_gesture(&mut self, drawing: &Drawing) {
        self.end_gesture(drawing);
        self.gesture = Some(Gesture {
            before: drawing.clone(),
            last: None,
        });
    }

    /// Applies an absolute edit within the current gesture (starting one if
    /// needed).
    ///
    /// # Errors
    /// Whatever [`Edit::apply`] returns; the drawing is unchanged then.
    pub fn gesture_edit(&mut self, drawing: &mut Drawing, edit: Edit) -> Result<(), EditError> {
        if self.gesture.is_none() {
            self.begin_gesture(drawing);
        }
        edit.apply(drawing)?;
        if let Some(g) = self.gesture.as_mut() {
            g.last = Some(edit);
        }
        Ok(())
    }

    /// Whether a gesture is in progress.
    #[must_use]
    pub fn in_gesture(&self) -> bool {
        self.gesture.is_some()
    }

    /// Ends the current gesture, recording it as one step if it changed the
    /// drawing.
    pub fn end_gesture(&mut self, drawing: &Drawing) {
        if let Some(Gesture {
            before,
            last: Some(edit),
        }) = self.gesture.take()
            && before != *drawing
        {
            self.push(Step { edit, before });
        }
    }

    /// Undoes the last step. Returns whether there was one.
    pub fn undo(&mut self, drawing: &mut Drawing) -> bool {
        self.end_gesture(drawing);
        match self.undo.pop() {
            Some(step) => {
                *drawing = step.before.clone();
                self.redo.push(step);
                true
            }
            None => false,
        }
    }

    /// Redoes the last undone step. Returns whether there was one.
    pub fn redo(&mut self, drawing: &mut Drawing) -> bool {
        self.end_gesture(drawing);
        match self.redo.pop() {
            Some(step) => {
                let mut after = step.before.clone();
                if step.edit.apply(&mut after).is_err() {
                    // Cannot happen: the edit succeeded on this very state.
                    self.redo.push(step);
                    return false;
                }
                *drawing = after;
                self.undo.push(step);
                true
            }
            None => false,
        }
    }

    /// Whether there is something to undo.
    #[must_use]
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty() || self.gesture.as_ref().is_some_and(|g| g.last.is_some())
    }

    /// Whether there is something to redo.
    #[must_use]
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Forgets everything (a new document was opened).
    pub fn clear(&mut self) {
        self.undo.clear();
        self.redo.clear();
        self.gesture = None;
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::app::cache::Change;
    use crate::app::edit::Line;
    use crate::app::edit::tests::{pnp, square};
    use crate::drawing::{Curve, Levels};
    use crate::geom::{DVec2, Scheme};
    use serde_json::Value;

    #[test]
    fn undo_redo_and_gestures_are_exact() {
        let mut d = square();
        let mut h = History::default();
        let start = d.clone();
        h.apply(
            &mut d,
            Edit::Translate {
                curve_ix: 0,
                delta_canvas: DVec2::new(0.1, 0.2),
            },
        )
        .unwrap();
        let moved = d.clone();
        // A gesture of many absolute edits is one step.
        for k in 1..=10 {
            let pnp = pnp(1.0 + 0.01 * f64::from(k), 0.0, 1.0, -1.0);
            h.gesture_edit(
                &mut d,
                Edit::SetPnp {
                    curve_ix: 0,
                    index: 1,
                    pnp,
                },
            )
            .unwrap();
        }
        h.end_gesture(&d);
        let dragged = d.clone();
        assert_eq!(d.curves[0].pnps[1].p, DVec2::new(1.1, 0.0));
        assert!(h.undo(&mut d));
        assert_eq!(d, moved);
        assert!(h.undo(&mut d));
        assert_eq!(d, start);
        assert!(!h.undo(&mut d));
        assert!(h.redo(&mut d));
        assert_eq!(d, moved);
        assert!(h.redo(&mut d));
        assert_eq!(d, dragged);
        assert!(!h.redo(&mut d));
    }

    /// Whether `after` differs from `before` only as `change` allows.
    fn allowed(before: &Curve, after: &Curve, change: Change) -> bool {
        match change {
            Change::Unknown => true,
            Change::Nothing => before == after,
            Change::Pair(k) => {
                let mut b = before.clone();
                if let (Some(slot), Some(q)) = (b.pnps.get_mut(k), after.pnps.get(k)) {
                    *slot = *q;
                }
                b == *after
            }
        }
    }

    #[test]
    fn every_edit_touches_at_most_what_it_says() {
        let mut two = square();
        let mut second = two.curves[0].clone();
        second.name = "second".into();
        two.curves.push(second);
        let line = Line::horizontal(DVec2::new(0.0, 0.3));
        let edits = [
            Edit::SetPnp {
                curve_ix: 1,
                index: 2,
                pnp: pnp(0.5, 0.5, 1.0, 0.0),
            },
            Edit::SetPnps {
                curve_ix: 0,
                pnps: vec![pnp(0.0, 0.0, 0.0, 1.0); 4],
            },
            Edit::InsertPnp {
                curve_ix: 1,
                index: 0,
                pnp: pnp(-1.0, 0.0, 0.0, 1.0),
            },
            Edit::DeletePnps {
                curve_ix: 0,
                indices: vec![1],
            },
            Edit::SetClosed {
                curve_ix: 1,
                closed: false,
            },
            Edit::Rename {
                curve_ix: 0,
                name: "renamed".into(),
            },
            Edit::SetScheme {
                curve_ix: 0,
                scheme: Scheme::m4pt(),
            },
            Edit::SetLevels {
                curve_ix: 1,
                levels: Levels::Fixed(2),
            },
            Edit::Reflect { curve_ix: 0, line },
            Edit::Translate {
                curve_ix: 1,
                delta_canvas: DVec2::new(1.0, 2.0),
            },
            Edit::NaiveNormals {
                curve_ix: 0,
                indices: None,
            },
            Edit::SetExtra {
                key: "note".into(),
                value: Some(Value::from("hello")),
            },
        ];
        for edit in &edits {
            let mut d = two.clone();
            edit.apply(&mut d).unwrap();
            assert_ne!(d, two, "{edit:?} changed nothing: a useless case");
            let touched = Touched::by(edit);
            assert_ne!(touched, Touched::Anything, "{edit:?}");
            for (i, (before, after)) in two.curves.iter().zip(&d.curves).enumerate() {
                assert!(
                    allowed(before, after, Change::of(touched, i)),
                    "{edit:?} changed curve {i} beyond {touched:?}"
                );
            }
        }
        // Adding or removing curves shifts indices: anything.
        let add = Edit::AddCurve {
            index: 0,
            curve: two.curves[0].clone(),
        };
        assert_eq!(Touched::by(&add), Touched::Anything);
        assert_eq!(
            Touched::by(&Edit::DeleteCurve { curve_ix: 0 }),
            Touched::Anything
        );
    }

    #[test]
    fn touched_records_combine_conservatively() {
        let p = |curve_ix, index| Touched::Pair { curve_ix, index };
        assert_eq!(Touched::Nothing.and(p(1, 2)), p(1, 2));
        assert_eq!(p(1, 2).and(p(1, 2)), p(1, 2));
        assert_eq!(p(1, 2).and(p(1, 3)), Touched::Curve(1));
        assert_eq!(p(1, 2).and(Touched::Curve(1)), Touched::Curve(1));
        assert_eq!(p(1, 2).and(p(0, 2)), Touched::Anything);
        assert_eq!(Touched::Curve(0).and(Touched::Nothing), Touched::Curve(0));
        assert_eq!(Touched::Anything.and(Touched::Nothing), Touched::Anything);
        assert_eq!(Change::of(p(1, 2), 1), Change::Pair(2));
        assert_eq!(Change::of(p(1, 2), 0), Change::Nothing);
        assert_eq!(Change::of(Touched::Curve(1), 1), Change::Unknown);
        assert_eq!(Change::of(Touched::Curve(1), 2), Change::Nothing);
        assert_eq!(Change::of(Touched::Anything, 0), Change::Unknown);
        assert_eq!(Change::of(Touched::Nothing, 0), Change::Nothing);
    }
}
