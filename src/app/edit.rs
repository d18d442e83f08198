//! Edits: the commands that change a drawing.
//!
//! Every change the editor makes to a [`Drawing`] is an [`Edit`] applied by
//! [`Edit::apply`], which validates everything first and leaves the drawing
//! untouched when it fails. The commands know nothing of the undo history
//! ([`super::document::History`]) or of the curve caches: the document
//! records what an edit may have changed ([`super::document::Touched`]), and
//! the caches learn it from there.

use serde_json::Value;
use thiserror::Error;

use crate::drawing::{Curve, Drawing, Levels};
use crate::geom::{self, DVec2, GeomError, MAX_M, NormalsMethod, Pnp, Scheme};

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
    #[error("polygon {curve_ix} has no point {index}")]
    NoSuchPoint {
        /// The polygon asked for: its index in `Drawing::curves`.
        curve_ix: usize,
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
    #[error("not a curve's scheme, or its degree m is not between 1 and {MAX_M}")]
    BadScheme,
    /// A comparison scheme whose degree `m` does not fit it (outside its
    /// range, or given to a scheme without one).
    #[error("the comparison scheme's degree m does not fit it (1 to {MAX_M}, MLR and LLR only)")]
    BadComparison,
    /// The initial normals of this method could not be computed.
    #[error("{} normals: {error}", method.name())]
    InitialNormals {
        /// The method that could not make them (naive, average or circle).
        method: NormalsMethod,
        /// Why the geometry refused (coincident points, a fold-back).
        error: GeomError,
    },
}

/// One change of the document.
#[derive(Debug, Clone, PartialEq)]
pub enum Edit {
    /// Replace one pair (drag a point, rotate a normal, the inspector).
    SetPnp {
        /// The polygon it changes: its index in `Drawing::curves`.
        curve_ix: usize,
        /// The pair's index.
        index: usize,
        /// The new pair (its normal is normalised).
        pnp: Pnp,
    },
    /// Replace all pairs of a curve (move a whole polygon).
    SetPnps {
        /// The polygon it changes: its index in `Drawing::curves`.
        curve_ix: usize,
        /// The new pairs.
        pnps: Vec<Pnp>,
    },
    /// Insert a pair before `index` (`index == len` appends).
    InsertPnp {
        /// The polygon it changes: its index in `Drawing::curves`.
        curve_ix: usize,
        /// Where the new pair goes.
        index: usize,
        /// The new pair.
        pnp: Pnp,
    },
    /// Delete some pairs of a curve.
    DeletePnps {
        /// The polygon it changes: its index in `Drawing::curves`.
        curve_ix: usize,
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
    /// Insert several whole curves before `index`, in their order (a
    /// paste: one undo step for them all).
    AddCurves {
        /// Where the first curve goes (`len` appends).
        index: usize,
        /// The curves (their normals are normalised).
        curves: Vec<Curve>,
    },
    /// Move a curve to another place in the drawing order (the side panel's
    /// list): it is taken out at `from` and put back at `to`, so that it then
    /// has index `to`.
    MoveCurve {
        /// Its index now.
        from: usize,
        /// Its index afterwards.
        to: usize,
    },
    /// Delete a whole curve.
    DeleteCurve {
        /// The polygon it changes: its index in `Drawing::curves`.
        curve_ix: usize,
    },
    /// Rename a polygon.
    Rename {
        /// The polygon it changes: its index in `Drawing::curves`.
        curve_ix: usize,
        /// The new name (may be empty).
        name: String,
    },
    /// Close or open a polygon.
    SetClosed {
        /// The polygon it changes: its index in `Drawing::curves`.
        curve_ix: usize,
        /// Whether it is closed.
        closed: bool,
    },
    /// Set the scheme of a curve (one of [`SchemeKind::own`](crate::geom::SchemeKind::own), `m` in its range).
    SetScheme {
        /// The polygon it changes: its index in `Drawing::curves`.
        curve_ix: usize,
        /// The modified scheme.
        scheme: Scheme,
    },
    /// Set the comparison scheme of a curve ([`Curve::comparison`]): any
    /// scheme with `m` in its range, or `None` for its own scheme's twin.
    SetComparison {
        /// The polygon it changes: its index in `Drawing::curves`.
        curve_ix: usize,
        /// The comparison scheme, `None` for the twin.
        comparison: Option<Scheme>,
    },
    /// Set the refinement levels of a curve.
    SetLevels {
        /// The polygon it changes: its index in `Drawing::curves`.
        curve_ix: usize,
        /// How deep to refine: a fixed number of levels, or Auto (from the zoom).
        levels: Levels,
    },
    /// Reflect a polygon across a line: points and normals are mirrored.
    Reflect {
        /// The polygon it changes: its index in `Drawing::curves`.
        curve_ix: usize,
        /// The mirror line, in canvas space.
        line: Line,
    },
    /// Translate a polygon.
    Translate {
        /// The polygon it changes: its index in `Drawing::curves`.
        curve_ix: usize,
        /// The offset, in canvas units.
        delta_canvas: DVec2,
    },
    /// Set the naive normals (paper, section 3.3) of a whole polygon
    /// (`indices: None`) or of some of its points. On a curve with corners,
    /// each piece between them gets its own ([`geom::naive_normals`]):
    /// a corner's incoming and outgoing normals are its two end edges'.
    NaiveNormals {
        /// The polygon it changes: its index in `Drawing::curves`.
        curve_ix: usize,
        /// The points whose normals change, or all.
        indices: Option<Vec<usize>>,
    },
    /// Set the initial normals of a whole polygon (`indices: None`) or of
    /// some of its points, by `method` ([`geom::initial_normals`]; on a curve
    /// with corners each piece between them its own,
    /// [`geom::initial_normals`]).
    InitialNormals {
        /// The polygon it changes: its index in `Drawing::curves`.
        curve_ix: usize,
        /// The points whose normals change, or all.
        indices: Option<Vec<usize>>,
        /// How the normals are estimated.
        method: NormalsMethod,
    },
    /// Set a curve's corners ([`Curve::corners`]) and, with them, some
    /// incoming normals: making points corners or smooth again, one undo
    /// step. The corners are checked as the file readers check them
    /// ([`geom::checked_corners`]) and kept sorted; the pairs not named in
    /// `normals` keep theirs (so a corner made smooth keeps its incoming
    /// normal).
    SetCorners {
        /// The polygon it changes: its index in `Drawing::curves`.
        curve_ix: usize,
        /// All the curve's corners afterwards.
        corners: Vec<geom::Corner>,
        /// `(index, incoming normal)` to set with them (normalised).
        normals: Vec<(usize, DVec2)>,
    },
    /// Replace all pairs of a curve and its corners together (Simplify
    /// polygon on a polygon with corners), one undo step. The pairs are
    /// checked as [`Edit::SetPnps`] checks them and the corners as
    /// [`Edit::SetCorners`] does, against the new pairs.
    Refit {
        /// The polygon it changes: its index in `Drawing::curves`.
        curve_ix: usize,
        /// The new pairs.
        pnps: Vec<Pnp>,
        /// All the curve's corners afterwards.
        corners: Vec<geom::Corner>,
    },
    /// Set or clear a key of one curve's [`Curve::extra`] (Keep normals
    /// fair and its pinned normals, `crate::app::commands` `KEEP_FAIR_KEY`
    /// and `PINNED_KEY`).
    SetCurveExtra {
        /// The polygon it changes: its index in `Drawing::curves`.
        curve_ix: usize,
        /// The curve key to set or remove.
        key: String,
        /// The value, or `None` to remove the key.
        value: Option<Value>,
    },
    /// Set or clear a top-level key of [`Drawing::extra`] (the background
    /// image lives under [`crate::drawing::BACKGROUND_KEY`]).
    SetExtra {
        /// The top-level key of the drawing file to set or remove.
        key: String,
        /// The value, or `None` to remove the key.
        value: Option<Value>,
    },
}

fn checked(pnp: Pnp) -> Result<Pnp, EditError> {
    Pnp::new(pnp.p, pnp.n).map_err(EditError::Invalid)
}

/// `pnps`, each changed by `f` and checked (the first invalid one is the
/// error).
fn mapped(pnps: &[Pnp], f: impl Fn(Pnp) -> Pnp) -> Result<Vec<Pnp>, EditError> {
    pnps.iter().map(|q| checked(f(*q))).collect()
}

/// Every index in `indices` is a point of `c` (curve `curve_ix`), or the first
/// that is not is the error.
fn check_indices(curve_ix: usize, c: &Curve, indices: &[usize]) -> Result<(), EditError> {
    match indices.iter().find(|&&i| i >= c.pnps.len()) {
        Some(&bad) => Err(EditError::NoSuchPoint {
            curve_ix,
            index: bad,
        }),
        None => Ok(()),
    }
}

/// Sets the initial normals by `method` of the points `indices` of `c`
/// (curve `curve_ix`), or of all its points when `indices` is `None`. A failure
/// of the naive normals is [`EditError::Naive`], of the others
/// [`EditError::InitialNormals`].
fn set_initial_normals(
    curve_ix: usize,
    c: &mut Curve,
    indices: Option<&[usize]>,
    method: NormalsMethod,
) -> Result<(), EditError> {
    let fail = |e| match method {
        NormalsMethod::Naive => EditError::Naive(e),
        NormalsMethod::Average | NormalsMethod::Circle => {
            EditError::InitialNormals { method, error: e }
        }
    };
    let points: Vec<DVec2> = c.pnps.iter().map(|q| q.p).collect();
    let at: Vec<usize> = c.corners.iter().map(|k| k.index).collect();
    // With corners, each piece between them its own normals by the method,
    // as an open polygon: nothing is estimated across a corner, and each
    // side of a corner takes its own piece's end normal (the CLI's rule for
    // a file without normals).
    let (normals, outs) = geom::initial_normals(&points, c.closed, &at, method).map_err(fail)?;

    if normals.len() != c.pnps.len() {
        return Err(fail(GeomError::ZeroLengthEdge { index: 0 }));
    }
    match indices {
        None => {
            for (q, n) in c.pnps.iter_mut().zip(normals) {
                q.n = n;
            }
        }
        Some(indices) => {
            check_indices(curve_ix, c, indices)?;
            for &i in indices {
                c.pnps[i].n = normals[i];
            }
        }
    }
    // The corners' outgoing normals, once the indices are known good.
    let wanted = |i: usize| indices.is_none_or(|ix| ix.contains(&i));
    for (corner, &out) in c.corners.iter_mut().zip(&outs) {
        if wanted(corner.index) {
            corner.out = out;
        }
    }
    Ok(())
}

fn curve_mut(drawing: &mut Drawing, curve_ix: usize) -> Result<&mut Curve, EditError> {
    drawing
        .curves
        .get_mut(curve_ix)
        .ok_or(EditError::NoSuchCurve(curve_ix))
}

impl Edit {
    /// Applies the edit to `drawing`, or changes nothing and says why not.
    ///
    /// # Errors
    /// See [`EditError`].
    pub fn apply(&self, drawing: &mut Drawing) -> Result<(), EditError> {
        match self {
            Self::SetPnp {
                curve_ix,
                index,
                pnp,
            } => {
                let pnp = checked(*pnp)?;
                let c = curve_mut(drawing, *curve_ix)?;
                let slot = c.pnps.get_mut(*index).ok_or(EditError::NoSuchPoint {
                    curve_ix: *curve_ix,
                    index: *index,
                })?;
                *slot = pnp;
            }
            Self::SetPnps { curve_ix, pnps } => {
                let c = curve_mut(drawing, *curve_ix)?;
                c.pnps = mapped(pnps, |q| q)?;
                // The corners stay where they are, as far as the new pairs go.
                c.drop_stray_corners();
            }
            Self::InsertPnp {
                curve_ix,
                index,
                pnp,
            } => {
                let pnp = checked(*pnp)?;
                let c = curve_mut(drawing, *curve_ix)?;
                if *index > c.pnps.len() {
                    return Err(EditError::NoSuchPoint {
                        curve_ix: *curve_ix,
                        index: *index,
                    });
                }
                c.pnps.insert(*index, pnp);
                c.corners_after_insert(*index);
            }
            Self::DeletePnps { curve_ix, indices } => {
                let c = curve_mut(drawing, *curve_ix)?;
                check_indices(*curve_ix, c, indices)?;
                let mut keep = vec![true; c.pnps.len()];
                for &i in indices {
                    keep[i] = false;
                }
                let mut k = keep.iter();
                c.pnps.retain(|_| k.next().copied().unwrap_or(true));
                c.corners_after_delete(&keep);
            }
            Self::AddCurve { index, curve } => {
                if *index > drawing.curves.len() {
                    return Err(EditError::NoSuchCurve(*index));
                }
                let mut curve = curve.clone();
                curve.pnps = mapped(&curve.pnps, |q| q)?;
                drawing.curves.insert(*index, curve);
            }
            Self::AddCurves { index, curves } => {
                if *index > drawing.curves.len() {
                    return Err(EditError::NoSuchCurve(*index));
                }
                let checked: Vec<Curve> = curves
                    .iter()
                    .map(|c| {
                        let mut c = c.clone();
                        c.pnps = mapped(&c.pnps, |q| q)?;
                        Ok(c)
                    })
                    .collect::<Result<_, EditError>>()?;
                drawing.curves.splice(*index..*index, checked);
            }
            Self::MoveCurve { from, to } => {
                let n = drawing.curves.len();
                if let Some(&bad) = [*from, *to].iter().find(|&&i| i >= n) {
                    return Err(EditError::NoSuchCurve(bad));
                }
                let curve = drawing.curves.remove(*from);
                drawing.curves.insert(*to, curve);
            }
            Self::DeleteCurve { curve_ix } => {
                if *curve_ix >= drawing.curves.len() {
                    return Err(EditError::NoSuchCurve(*curve_ix));
                }
                drawing.curves.remove(*curve_ix);
            }
            Self::Rename { curve_ix, name } => curve_mut(drawing, *curve_ix)?.name.clone_from(name),
            Self::SetClosed { curve_ix, closed } => {
                let c = curve_mut(drawing, *curve_ix)?;
                c.closed = *closed;
                // Opening makes points 0 and n − 1 ends: no corners there.
                c.drop_stray_corners();
            }
            Self::SetScheme { curve_ix, scheme } => {
                let info = scheme.info();
                let m_fits = match (scheme.degree(), &info.m_range) {
                    (Some(m), Some(range)) => range.contains(&m),
                    (None, None) => true,
                    (Some(_), None) | (None, Some(_)) => false,
                };
                if !info.own || !m_fits {
                    return Err(EditError::BadScheme);
                }
                curve_mut(drawing, *curve_ix)?.scheme = *scheme;
            }
            Self::SetComparison {
                curve_ix,
                comparison,
            } => {
                let fits = comparison.is_none_or(|s| match (s.degree(), s.info().m_range) {
                    (Some(m), Some(range)) => range.contains(&m),
                    (None, None) => true,
                    (Some(_), None) | (None, Some(_)) => false,
                });
                if !fits {
                    return Err(EditError::BadComparison);
                }
                curve_mut(drawing, *curve_ix)?.comparison = *comparison;
            }
            Self::SetLevels { curve_ix, levels } => curve_mut(drawing, *curve_ix)?.levels = *levels,
            Self::Reflect { curve_ix, line } => {
                if !line.point_canvas.is_finite()
                    || !line.dir_canvas.is_finite()
                    || line.dir_canvas.length_squared() == 0.0
                {
                    return Err(EditError::DegenerateLine);
                }
                let c = curve_mut(drawing, *curve_ix)?;
                c.pnps = mapped(&c.pnps, |q| Pnp {
                    p: line.reflect_point(q.p),
                    n: line.reflect_vector(q.n),
                })?;
                for corner in &mut c.corners {
                    corner.out = line.reflect_vector(corner.out);
                }
            }
            Self::Translate {
                curve_ix,
                delta_canvas,
            } => {
                let c = curve_mut(drawing, *curve_ix)?;
                c.pnps = mapped(&c.pnps, |q| Pnp {
                    p: q.p + *delta_canvas,
                    n: q.n,
                })?;
            }
            Self::NaiveNormals { curve_ix, indices } => {
                set_initial_normals(
                    *curve_ix,
                    curve_mut(drawing, *curve_ix)?,
                    indices.as_deref(),
                    NormalsMethod::Naive,
                )?;
            }
            Self::InitialNormals {
                curve_ix,
                indices,
                method,
            } => {
                set_initial_normals(
                    *curve_ix,
                    curve_mut(drawing, *curve_ix)?,
                    indices.as_deref(),
                    *method,
                )?;
            }
            Self::SetCorners {
                curve_ix,
                corners,
                normals,
            } => {
                let c = curve_mut(drawing, *curve_ix)?;
                let corners = geom::checked_corners(c.pnps.len(), c.closed, corners)
                    .map_err(EditError::Invalid)?;
                let mut pnps = c.pnps.clone();
                for &(index, n) in normals {
                    let slot = pnps.get_mut(index).ok_or(EditError::NoSuchPoint {
                        curve_ix: *curve_ix,
                        index,
                    })?;
                    *slot = checked(Pnp { p: slot.p, n })?;
                }
                c.pnps = pnps;
                c.corners = corners;
            }
            Self::Refit {
                curve_ix,
                pnps,
                corners,
            } => {
                let c = curve_mut(drawing, *curve_ix)?;
                let pnps = mapped(pnps, |q| q)?;
                let corners = geom::checked_corners(pnps.len(), c.closed, corners)
                    .map_err(EditError::Invalid)?;
                c.pnps = pnps;
                c.corners = corners;
            }
            Self::SetCurveExtra {
                curve_ix,
                key,
                value,
            } => {
                let c = curve_mut(drawing, *curve_ix)?;
                match value {
                    Some(v) => {
                        c.extra.insert(key.clone(), v.clone());
                    }
                    None => {
                        c.extra.shift_remove(key);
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

#[cfg(test)]
#[allow(clippy::unwrap_used)]
pub(crate) mod tests {
    use super::*;

    /// A pair from four numbers (test data; the normal is normalised).
    pub(crate) fn pnp(x: f64, y: f64, nx: f64, ny: f64) -> Pnp {
        Pnp::new(DVec2::new(x, y), DVec2::new(nx, ny)).unwrap()
    }

    /// A closed unit square with diagonal normals, shared with the document's tests.
    pub(crate) fn square() -> Drawing {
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

    /// The edits that change the pairs' count, closedness or normals keep the
    /// corners true to the pairs.
    #[test]
    fn edits_keep_the_corners_true_to_the_pairs() {
        use crate::geom::Corner;
        let mut d = square();
        d.curves[0].corners = vec![Corner {
            index: 2,
            out: DVec2::X,
        }];
        let at = |d: &Drawing| {
            d.curves[0]
                .corners
                .iter()
                .map(|c| c.index)
                .collect::<Vec<_>>()
        };
        Edit::InsertPnp {
            curve_ix: 0,
            index: 1,
            pnp: pnp(0.5, 0.0, 0.0, -1.0),
        }
        .apply(&mut d)
        .unwrap();
        assert_eq!(at(&d), [3]);
        assert_eq!(d.curves[0].pnps[3].p, DVec2::ONE);
        Edit::DeletePnps {
            curve_ix: 0,
            indices: vec![0],
        }
        .apply(&mut d)
        .unwrap();
        assert_eq!(at(&d), [2]);
        assert_eq!(d.curves[0].pnps[2].p, DVec2::ONE);
        // Reflected across x = 0: the outgoing normal turns with the pairs.
        Edit::Reflect {
            curve_ix: 0,
            line: Line::vertical(DVec2::ZERO),
        }
        .apply(&mut d)
        .unwrap();
        assert_eq!(d.curves[0].corners[0].out, DVec2::NEG_X);
        // Opened, the corner at the new last point goes.
        Edit::DeletePnps {
            curve_ix: 0,
            indices: vec![3],
        }
        .apply(&mut d)
        .unwrap();
        assert_eq!(at(&d), [2]);
        Edit::SetClosed {
            curve_ix: 0,
            closed: false,
        }
        .apply(&mut d)
        .unwrap();
        assert!(d.curves[0].corners.is_empty());
        assert!(d.curves[0].refine(false, 2).is_ok());
    }

    /// The naive normals of a curve with corners: each side of a corner its
    /// own end edge's normal, a fold back at a corner no error.
    #[test]
    fn naive_normals_with_corners_are_each_pieces() {
        use crate::geom::Corner;
        // Out along x to (2, 0) and back to (1, 0): a cusp at 1.
        let mut d = Drawing {
            curves: vec![Curve::new(
                false,
                vec![
                    pnp(0.0, 0.0, 1.0, 1.0),
                    pnp(2.0, 0.0, 1.0, 1.0),
                    pnp(1.0, 0.0, 1.0, 1.0),
                ],
            )],
            ..Drawing::default()
        };
        d.curves[0].corners = vec![Corner {
            index: 1,
            out: DVec2::X,
        }];
        Edit::NaiveNormals {
            curve_ix: 0,
            indices: None,
        }
        .apply(&mut d)
        .unwrap();
        let c = &d.curves[0];
        let normals: Vec<DVec2> = c.pnps.iter().map(|q| q.n).collect();
        assert_eq!(normals, [DVec2::NEG_Y, DVec2::NEG_Y, DVec2::Y]);
        assert_eq!(c.corners[0].out, DVec2::Y);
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
            curve_ix: 0,
            index: 1,
            pnp: Pnp {
                p: DVec2::new(f64::NAN, 0.0),
                n: DVec2::X,
            },
        };
        assert!(bad.apply(&mut d).is_err());
        assert!(
            Edit::DeletePnps {
                curve_ix: 0,
                indices: vec![1, 9]
            }
            .apply(&mut d)
            .is_err()
        );
        assert!(Edit::DeleteCurve { curve_ix: 3 }.apply(&mut d).is_err());
        assert_eq!(d, before);
    }

    #[test]
    fn the_comparison_takes_any_scheme_with_a_fitting_degree() {
        let mut d = square();
        for scheme in Scheme::every(MAX_M) {
            Edit::SetComparison {
                curve_ix: 0,
                comparison: Some(scheme),
            }
            .apply(&mut d)
            .unwrap();
            assert_eq!(d.curves[0].comparison_scheme(), scheme);
        }
        let before = d.clone();
        for bad in [
            Scheme::Llr { m: 0 },
            Scheme::mlr(MAX_M + 1),
            Scheme::Llr { m: MAX_M + 1 },
        ] {
            let edit = Edit::SetComparison {
                curve_ix: 0,
                comparison: Some(bad),
            };
            assert_eq!(edit.apply(&mut d), Err(EditError::BadComparison));
        }
        assert_eq!(
            Edit::SetComparison {
                curve_ix: 1,
                comparison: None
            }
            .apply(&mut d),
            Err(EditError::NoSuchCurve(1))
        );
        assert_eq!(d, before);
        Edit::SetComparison {
            curve_ix: 0,
            comparison: None,
        }
        .apply(&mut d)
        .unwrap();
        assert_eq!(d.curves[0].comparison_scheme(), Scheme::Llr { m: 3 });
    }

    #[test]
    fn initial_normals_follow_the_method() {
        // Three points of the unit circle, unevenly spaced, with +x normals.
        let pts = [0.0f64, 0.5, 2.0].map(DVec2::from_angle);
        let mut d = Drawing {
            curves: vec![Curve::new(
                false,
                pts.iter().map(|&p| Pnp { p, n: DVec2::X }).collect(),
            )],
            ..Drawing::default()
        };
        for method in NormalsMethod::ALL {
            Edit::InitialNormals {
                curve_ix: 0,
                indices: Some(vec![1]),
                method,
            }
            .apply(&mut d)
            .unwrap();
            let want = geom::initial_normals(&pts, false, &[], method).unwrap().0;
            assert_eq!(d.curves[0].pnps[1].n, want[1], "{method:?}");
            // The others are left alone.
            assert_eq!(d.curves[0].pnps[0].n, DVec2::X);
        }
        // Circle: radial at the middle point.
        assert!((d.curves[0].pnps[1].n - pts[1]).length() < 1e-15);
        let dup = Edit::AddCurve {
            index: 1,
            curve: Curve::new(
                false,
                vec![pnp(0.0, 0.0, 0.0, 1.0), pnp(0.0, 0.0, 0.0, 1.0)],
            ),
        };
        dup.apply(&mut d).unwrap();
        let err = Edit::InitialNormals {
            curve_ix: 1,
            indices: None,
            method: NormalsMethod::Circle,
        }
        .apply(&mut d)
        .unwrap_err();
        assert_eq!(
            err.to_string(),
            "circle normals: zero-length edge between points 0 and 1"
        );
    }

    #[test]
    fn curves_are_added_together_and_moved_in_the_drawing_order() {
        let mut d = square();
        let base = d.curves[0].clone();
        let named = |name: &str| Curve {
            name: name.into(),
            ..base.clone()
        };
        let (a, b) = (named("a"), named("b"));
        Edit::AddCurves {
            index: 0,
            curves: vec![a, b],
        }
        .apply(&mut d)
        .unwrap();
        let names = |d: &Drawing| d.curves.iter().map(|c| c.name.clone()).collect::<Vec<_>>();
        assert_eq!(names(&d), ["a", "b", ""]);
        Edit::MoveCurve { from: 0, to: 2 }.apply(&mut d).unwrap();
        assert_eq!(names(&d), ["b", "", "a"]);
        Edit::MoveCurve { from: 2, to: 1 }.apply(&mut d).unwrap();
        assert_eq!(names(&d), ["b", "a", ""]);
        // Refused whole: an index past the end, a bad pair in any curve.
        let before = d.clone();
        assert_eq!(
            Edit::MoveCurve { from: 1, to: 3 }.apply(&mut d),
            Err(EditError::NoSuchCurve(3))
        );
        let mut bad = named("bad");
        bad.pnps[2].p.x = f64::INFINITY;
        let edit = Edit::AddCurves {
            index: 3,
            curves: vec![named("ok"), bad],
        };
        assert!(matches!(edit.apply(&mut d), Err(EditError::Invalid(_))));
        assert!(
            Edit::AddCurves {
                index: 4,
                curves: vec![]
            }
            .apply(&mut d)
            .is_err()
        );
        assert_eq!(d, before);
    }

    #[test]
    fn delete_removes_the_named_points() {
        let mut d = square();
        Edit::DeletePnps {
            curve_ix: 0,
            indices: vec![3, 1, 1],
        }
        .apply(&mut d)
        .unwrap();
        let xs: Vec<_> = d.curves[0].pnps.iter().map(|q| q.p).collect();
        assert_eq!(xs, vec![DVec2::new(0.0, 0.0), DVec2::new(1.0, 1.0)]);
    }
}
