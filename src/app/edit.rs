//! Edits: commands applied to the document, and the undo history.
//!
//! Every change the editor makes to a [`Drawing`] is an [`Edit`] applied by
//! [`Edit::apply`], which validates everything first and leaves the drawing
//! untouched when it fails. The [`History`] records each applied edit with a
//! snapshot of the drawing before it: undo restores the snapshot exactly, redo
//! applies the same edit again. A *gesture* (a whole drag) is recorded as one
//! step: its edits must be absolute (each one, applied to the state before the
//! gesture, gives the state after it), which holds for [`Edit::SetPnp`] and
//! [`Edit::SetPnps`].

use serde_json::Value;
use thiserror::Error;

use super::cache::Change;
use crate::doc::{Curve, Drawing, Levels};
use crate::geom::{self, DVec2, GeomError, Pnp, Scheme};

pub use crate::doc::BACKGROUND_KEY;

/// A line in canvas space, for reflections.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    /// A point on the line.
    pub point_canvas: DVec2,
    /// The direction of the line (any length but zero).
    pub dir_canvas: DVec2,
}

impl Line {
    /// The horizontal line through `point_canvas` (reflecting across it flips
    /// up and down).
    #[must_use]
    pub fn horizontal(point_canvas: DVec2) -> Self {
        Self {
            point_canvas,
            dir_canvas: DVec2::X,
        }
    }

    /// The vertical line through `point_canvas` (reflecting across it flips
    /// left and right).
    #[must_use]
    pub fn vertical(point_canvas: DVec2) -> Self {
        Self {
            point_canvas,
            dir_canvas: DVec2::Y,
        }
    }

    /// Reflects a direction vector (a normal) across the line's direction.
    /// Horizontal and vertical lines flip one coordinate's sign exactly.
    #[must_use]
    pub fn reflect_vector(&self, v: DVec2) -> DVec2 {
        let d = self.dir_canvas;
        if d.y == 0.0 {
            return DVec2::new(v.x, -v.y);
        }
        if d.x == 0.0 {
            return DVec2::new(-v.x, v.y);
        }
        let d = d.normalize_or_zero();
        2.0 * v.dot(d) * d - v
    }

    /// Reflects a point across the line. For a horizontal or vertical line
    /// the other coordinate is kept bit for bit.
    #[must_use]
    pub fn reflect_point(&self, p_canvas: DVec2) -> DVec2 {
        let (c, d) = (self.point_canvas, self.dir_canvas);
        if d.y == 0.0 {
            return DVec2::new(p_canvas.x, 2.0 * c.y - p_canvas.y);
        }
        if d.x == 0.0 {
            return DVec2::new(2.0 * c.x - p_canvas.x, p_canvas.y);
        }
        c + self.reflect_vector(p_canvas - c)
    }
}

/// Why an edit was refused. The drawing is unchanged.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum EditError {
    /// There is no curve with this index.
    #[error("there is no polygon {0}")]
    NoSuchCurve(usize),
    /// There is no point with this index in the curve.
    #[error("polygon {curve} has no point {index}")]
    NoSuchPoint {
        /// The curve.
        curve: usize,
        /// The missing point.
        index: usize,
    },
    /// A coordinate is NaN or infinite, or a normal is zero.
    #[error("invalid point or normal: {0}")]
    Invalid(GeomError),
    /// The reflection line has no direction.
    #[error("the reflection line needs two distinct points")]
    DegenerateLine,
    /// The naive normals could not be computed.
    #[error("naive normals: {0}")]
    Naive(GeomError),
    /// Not a curve's own scheme ([`SchemeInfo::own`](crate::geom::SchemeInfo::own)),
    /// or a degree `m` outside its range.
    #[error("not a curve's scheme, or its degree m is not between 1 and 8")]
    BadScheme,
}

/// One change of the document.
#[derive(Debug, Clone, PartialEq)]
pub enum Edit {
    /// Replace one pair (drag a point, rotate a normal, the inspector).
    SetPnp {
        /// The curve.
        curve: usize,
        /// The pair's index.
        index: usize,
        /// The new pair (its normal is normalised).
        pnp: Pnp,
    },
    /// Replace all pairs of a curve (move a whole polygon).
    SetPnps {
        /// The curve.
        curve: usize,
        /// The new pairs.
        pnps: Vec<Pnp>,
    },
    /// Insert a pair before `index` (`index == len` appends).
    InsertPnp {
        /// The curve.
        curve: usize,
        /// Where the new pair goes.
        index: usize,
        /// The new pair.
        pnp: Pnp,
    },
    /// Delete some pairs of a curve.
    DeletePnps {
        /// The curve.
        curve: usize,
        /// The pairs to delete (any order, duplicates ignored).
        indices: Vec<usize>,
    },
    /// Insert a whole curve before `index` (`index == len` appends).
    AddCurve {
        /// Where the curve goes.
        index: usize,
        /// The curve (its normals are normalised).
        curve: Curve,
    },
    /// Delete a whole curve.
    DeleteCurve {
        /// The curve.
        curve: usize,
    },
    /// Rename a polygon.
    Rename {
        /// The curve.
        curve: usize,
        /// The new name (may be empty).
        name: String,
    },
    /// Close or open a polygon.
    SetClosed {
        /// The curve.
        curve: usize,
        /// Whether it is closed.
        closed: bool,
    },
    /// Set the scheme of a curve (one of [`SchemeKind::own`](crate::geom::SchemeKind::own), `m` in its range).
    SetScheme {
        /// The curve.
        curve: usize,
        /// The modified scheme.
        scheme: Scheme,
    },
    /// Set the refinement levels of a curve.
    SetLevels {
        /// The curve.
        curve: usize,
        /// The levels.
        levels: Levels,
    },
    /// Reflect a polygon across a line: points and normals are mirrored.
    Reflect {
        /// The curve.
        curve: usize,
        /// The mirror line, in canvas space.
        line: Line,
    },
    /// Translate a polygon.
    Translate {
        /// The curve.
        curve: usize,
        /// The offset, in canvas units.
        delta_canvas: DVec2,
    },
    /// Set the naive normals (paper, section 3.3) of a whole polygon
    /// (`indices: None`) or of some of its points.
    NaiveNormals {
        /// The curve.
        curve: usize,
        /// The points whose normals change, or all.
        indices: Option<Vec<usize>>,
    },
    /// Set or clear a top-level key of [`Drawing::extra`] (the background
    /// image lives under [`BACKGROUND_KEY`]).
    SetExtra {
        /// The key.
        key: String,
        /// The value, or `None` to remove the key.
        value: Option<Value>,
    },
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
    /// At most pair `index` of curve `curve` changed; the curve has the same
    /// length and settings, and no other curve changed.
    Pair {
        /// The curve.
        curve: usize,
        /// The pair.
        index: usize,
    },
    /// Only this curve changed (in any way, its length and settings included).
    Curve(usize),
    /// Anything may have changed, curves added or removed included.
    Anything,
}

impl Touched {
    /// What is known of how curve `curve` changed.
    #[must_use]
    pub fn change_of(self, curve: usize) -> Change {
        match self {
            Self::Nothing => Change::Nothing,
            Self::Pair { curve: c, index } if c == curve => Change::Pair(index),
            Self::Pair { curve: c, .. } | Self::Curve(c) if c != curve => Change::Nothing,
            Self::Pair { .. } | Self::Curve(_) | Self::Anything => Change::Unknown,
        }
    }

    /// What `self` and then `other` may have changed together.
    #[must_use]
    pub fn and(self, other: Self) -> Self {
        use Touched::{Anything, Curve, Nothing, Pair};
        let curve_of = |t: Self| match t {
            Pair { curve, .. } | Curve(curve) => Some(curve),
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

fn checked(pnp: Pnp) -> Result<Pnp, EditError> {
    Pnp::new(pnp.p, pnp.n).map_err(EditError::Invalid)
}

fn curve_mut(drawing: &mut Drawing, curve: usize) -> Result<&mut Curve, EditError> {
    drawing
        .curves
        .get_mut(curve)
        .ok_or(EditError::NoSuchCurve(curve))
}

impl Edit {
    /// What applying the edit may change (whether or not it succeeds).
    #[must_use]
    pub fn touches(&self) -> Touched {
        match self {
            Self::SetPnp { curve, index, .. } => Touched::Pair {
                curve: *curve,
                index: *index,
            },
            Self::SetPnps { curve, .. }
            | Self::InsertPnp { curve, .. }
            | Self::DeletePnps { curve, .. }
            | Self::Rename { curve, .. }
            | Self::SetClosed { curve, .. }
            | Self::SetScheme { curve, .. }
            | Self::SetLevels { curve, .. }
            | Self::Reflect { curve, .. }
            | Self::Translate { curve, .. }
            | Self::NaiveNormals { curve, .. } => Touched::Curve(*curve),
            Self::AddCurve { .. } | Self::DeleteCurve { .. } => Touched::Anything,
            Self::SetExtra { .. } => Touched::Nothing,
        }
    }

    /// Applies the edit to `drawing`, or changes nothing and says why not.
    ///
    /// # Errors
    /// See [`EditError`].
    pub fn apply(&self, drawing: &mut Drawing) -> Result<(), EditError> {
        match self {
            Self::SetPnp { curve, index, pnp } => {
                let pnp = checked(*pnp)?;
                let c = curve_mut(drawing, *curve)?;
                let slot = c.pnps.get_mut(*index).ok_or(EditError::NoSuchPoint {
                    curve: *curve,
                    index: *index,
                })?;
                *slot = pnp;
            }
            Self::SetPnps { curve, pnps } => {
                let pnps = pnps
                    .iter()
                    .map(|q| checked(*q))
                    .collect::<Result<Vec<_>, _>>()?;
                curve_mut(drawing, *curve)?.pnps = pnps;
            }
            Self::InsertPnp { curve, index, pnp } => {
                let pnp = checked(*pnp)?;
                let c = curve_mut(drawing, *curve)?;
                if *index > c.pnps.len() {
                    return Err(EditError::NoSuchPoint {
                        curve: *curve,
                        index: *index,
                    });
                }
                c.pnps.insert(*index, pnp);
            }
            Self::DeletePnps { curve, indices } => {
                let c = curve_mut(drawing, *curve)?;
                if let Some(&bad) = indices.iter().find(|&&i| i >= c.pnps.len()) {
                    return Err(EditError::NoSuchPoint {
                        curve: *curve,
                        index: bad,
                    });
                }
                let mut keep = vec![true; c.pnps.len()];
                for &i in indices {
                    keep[i] = false;
                }
                let mut k = keep.iter();
                c.pnps.retain(|_| k.next().copied().unwrap_or(true));
            }
            Self::AddCurve { index, curve } => {
                if *index > drawing.curves.len() {
                    return Err(EditError::NoSuchCurve(*index));
                }
                let mut curve = curve.clone();
                curve.pnps = curve
                    .pnps
                    .iter()
                    .map(|q| checked(*q))
                    .collect::<Result<_, _>>()?;
                drawing.curves.insert(*index, curve);
            }
            Self::DeleteCurve { curve } => {
                if *curve >= drawing.curves.len() {
                    return Err(EditError::NoSuchCurve(*curve));
                }
                drawing.curves.remove(*curve);
            }
            Self::Rename { curve, name } => curve_mut(drawing, *curve)?.name.clone_from(name),
            Self::SetClosed { curve, closed } => curve_mut(drawing, *curve)?.closed = *closed,
            Self::SetScheme { curve, scheme } => {
                let info = scheme.info();
                let m_fits = match (scheme.degree(), &info.m_range) {
                    (Some(m), Some(range)) => range.contains(&m),
                    (None, None) => true,
                    (Some(_), None) | (None, Some(_)) => false,
                };
                if !info.own || !m_fits {
                    return Err(EditError::BadScheme);
                }
                curve_mut(drawing, *curve)?.scheme = *scheme;
            }
            Self::SetLevels { curve, levels } => curve_mut(drawing, *curve)?.levels = *levels,
            Self::Reflect { curve, line } => {
                if !line.point_canvas.is_finite()
                    || !line.dir_canvas.is_finite()
                    || line.dir_canvas.length_squared() == 0.0
                {
                    return Err(EditError::DegenerateLine);
                }
                let c = curve_mut(drawing, *curve)?;
                let pnps = c
                    .pnps
                    .iter()
                    .map(|q| {
                        checked(Pnp {
                            p: line.reflect_point(q.p),
                            n: line.reflect_vector(q.n),
                        })
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                c.pnps = pnps;
            }
            Self::Translate {
                curve,
                delta_canvas,
            } => {
                let c = curve_mut(drawing, *curve)?;
                let pnps = c
                    .pnps
                    .iter()
                    .map(|q| {
                        checked(Pnp {
                            p: q.p + *delta_canvas,
                            n: q.n,
                        })
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                c.pnps = pnps;
            }
            Self::NaiveNormals { curve, indices } => {
                let c = curve_mut(drawing, *curve)?;
                let points: Vec<DVec2> = c.pnps.iter().map(|q| q.p).collect();
                let normals = geom::naive_normals(&points, c.closed).map_err(EditError::Naive)?;
                if normals.len() != c.pnps.len() {
                    return Err(EditError::Naive(GeomError::ZeroLengthEdge { index: 0 }));
                }
                match indices {
                    None => {
                        for (q, n) in c.pnps.iter_mut().zip(normals) {
                            q.n = n;
                        }
                    }
                    Some(indices) => {
                        if let Some(&bad) = indices.iter().find(|&&i| i >= c.pnps.len()) {
                            return Err(EditError::NoSuchPoint {
                                curve: *curve,
                                index: bad,
                            });
                        }
                        for &i in indices {
                            c.pnps[i].n = normals[i];
                        }
                    }
                }
            }
            Self::SetExtra { key, value } => match value {
                Some(v) => {
                    drawing.extra.insert(key.clone(), v.clone());
                }
                None => {
                    drawing.extra.remove(key);
                }
            },
        }
        Ok(())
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

    fn pnp(x: f64, y: f64, nx: f64, ny: f64) -> Pnp {
        Pnp::new(DVec2::new(x, y), DVec2::new(nx, ny)).unwrap()
    }

    fn square() -> Drawing {
        Drawing {
            curves: vec![Curve::new(
                true,
                vec![
                    pnp(0.0, 0.0, -1.0, -1.0),
                    pnp(1.0, 0.0, 1.0, -1.0),
                    pnp(1.0, 1.0, 1.0, 1.0),
                    pnp(0.0, 1.0, -1.0, 1.0),
                ],
            )],
            ..Drawing::default()
        }
    }

    #[test]
    fn reflection_mirrors_points_and_normals() {
        let line = Line::vertical(DVec2::new(2.0, 0.0));
        assert_eq!(
            line.reflect_point(DVec2::new(3.0, 5.0)),
            DVec2::new(1.0, 5.0)
        );
        assert_eq!(
            line.reflect_vector(DVec2::new(1.0, 0.0)),
            DVec2::new(-1.0, 0.0)
        );
        let diag = Line {
            point_canvas: DVec2::ZERO,
            dir_canvas: DVec2::new(1.0, 1.0),
        };
        let r = diag.reflect_point(DVec2::new(1.0, 0.0));
        assert!((r - DVec2::new(0.0, 1.0)).length() < 1e-15);
    }

    #[test]
    fn failed_edits_change_nothing() {
        let mut d = square();
        let before = d.clone();
        let bad = Edit::SetPnp {
            curve: 0,
            index: 1,
            pnp: Pnp {
                p: DVec2::new(f64::NAN, 0.0),
                n: DVec2::X,
            },
        };
        assert!(bad.apply(&mut d).is_err());
        assert!(
            Edit::DeletePnps {
                curve: 0,
                indices: vec![1, 9]
            }
            .apply(&mut d)
            .is_err()
        );
        assert!(Edit::DeleteCurve { curve: 3 }.apply(&mut d).is_err());
        assert_eq!(d, before);
    }

    #[test]
    fn delete_removes_the_named_points() {
        let mut d = square();
        Edit::DeletePnps {
            curve: 0,
            indices: vec![3, 1, 1],
        }
        .apply(&mut d)
        .unwrap();
        let xs: Vec<_> = d.curves[0].pnps.iter().map(|q| q.p).collect();
        assert_eq!(xs, vec![DVec2::new(0.0, 0.0), DVec2::new(1.0, 1.0)]);
    }

    #[test]
    fn undo_redo_and_gestures_are_exact() {
        let mut d = square();
        let mut h = History::default();
        let start = d.clone();
        h.apply(
            &mut d,
            Edit::Translate {
                curve: 0,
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
                    curve: 0,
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
                curve: 1,
                index: 2,
                pnp: pnp(0.5, 0.5, 1.0, 0.0),
            },
            Edit::SetPnps {
                curve: 0,
                pnps: vec![pnp(0.0, 0.0, 0.0, 1.0); 4],
            },
            Edit::InsertPnp {
                curve: 1,
                index: 0,
                pnp: pnp(-1.0, 0.0, 0.0, 1.0),
            },
            Edit::DeletePnps {
                curve: 0,
                indices: vec![1],
            },
            Edit::SetClosed {
                curve: 1,
                closed: false,
            },
            Edit::Rename {
                curve: 0,
                name: "renamed".into(),
            },
            Edit::SetScheme {
                curve: 0,
                scheme: Scheme::M4pt,
            },
            Edit::SetLevels {
                curve: 1,
                levels: Levels::Fixed(2),
            },
            Edit::Reflect { curve: 0, line },
            Edit::Translate {
                curve: 1,
                delta_canvas: DVec2::new(1.0, 2.0),
            },
            Edit::NaiveNormals {
                curve: 0,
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
            let touched = edit.touches();
            assert_ne!(touched, Touched::Anything, "{edit:?}");
            for (i, (before, after)) in two.curves.iter().zip(&d.curves).enumerate() {
                assert!(
                    allowed(before, after, touched.change_of(i)),
                    "{edit:?} changed curve {i} beyond {touched:?}"
                );
            }
        }
        // Adding or removing curves shifts indices: anything.
        let add = Edit::AddCurve {
            index: 0,
            curve: two.curves[0].clone(),
        };
        assert_eq!(add.touches(), Touched::Anything);
        assert_eq!(Edit::DeleteCurve { curve: 0 }.touches(), Touched::Anything);
    }

    #[test]
    fn touched_records_combine_conservatively() {
        let p = |curve, index| Touched::Pair { curve, index };
        assert_eq!(Touched::Nothing.and(p(1, 2)), p(1, 2));
        assert_eq!(p(1, 2).and(p(1, 2)), p(1, 2));
        assert_eq!(p(1, 2).and(p(1, 3)), Touched::Curve(1));
        assert_eq!(p(1, 2).and(Touched::Curve(1)), Touched::Curve(1));
        assert_eq!(p(1, 2).and(p(0, 2)), Touched::Anything);
        assert_eq!(Touched::Curve(0).and(Touched::Nothing), Touched::Curve(0));
        assert_eq!(Touched::Anything.and(Touched::Nothing), Touched::Anything);
        assert_eq!(p(1, 2).change_of(1), Change::Pair(2));
        assert_eq!(p(1, 2).change_of(0), Change::Nothing);
        assert_eq!(Touched::Curve(1).change_of(1), Change::Unknown);
        assert_eq!(Touched::Curve(1).change_of(2), Change::Nothing);
        assert_eq!(Touched::Anything.change_of(0), Change::Unknown);
        assert_eq!(Touched::Nothing.change_of(0), Change::Nothing);
    }
}
