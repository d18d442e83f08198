//! Corners: sharp points inside a smooth curve, and refining a polygon that
//! has them.
//!
//! What a corner is, the chain of pieces, the output and the decided cases
//! are in the docs of [`refine_with_corners`], which render (this module is
//! private; `geom::refine_with_corners` is the public path).

use glam::DVec2;

use super::pnp::validated;
use super::{
    GeomError, MAX_REFINED_PAIRS, NormalsMethod, Pnp, Scheme, initial_normals, refine, refined_len,
};

/// A corner of a control polygon: the index of its control pair and the
/// outgoing normal there (the pair itself holds the incoming one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corner {
    /// The index of the corner's control pair.
    pub index: usize,
    /// The outgoing normal, for the piece that starts at the corner (unit
    /// after [`refine_with_corners`] normalises it).
    pub out: DVec2,
}

/// A corner in a refined polyline ([`CornerRefined`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefinedCorner {
    /// The corner's index in [`CornerRefined::pnps`]; the pair there holds the
    /// refined incoming normal.
    pub index: usize,
    /// The index of the corner's control pair.
    pub control: usize,
    /// The refined outgoing normal: the first normal of the piece that starts
    /// at the corner (unit).
    pub out: DVec2,
}

/// What [`refine_with_corners`] returns: the refined chain as one polyline
/// and where its corners are in it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CornerRefined {
    /// The refined pairs, each corner point once (see
    /// [`refine_with_corners`]).
    pub pnps: Vec<Pnp>,
    /// The corners in the output, sorted by [`RefinedCorner::index`].
    pub corners: Vec<RefinedCorner>,
}

/// The corners' control indices, sorted, after checking them against a
/// polygon of `n` pairs (see [`refine_with_corners`]'s decided cases).
///
/// # Errors
/// [`GeomError::CornerOutOfRange`], [`GeomError::CornerTwice`],
/// [`GeomError::CornerAtEnd`] and [`GeomError::CornerNormal`].
pub fn checked_corners(
    n: usize,
    closed: bool,
    corners: &[Corner],
) -> Result<Vec<Corner>, GeomError> {
    let mut sorted = Vec::with_capacity(corners.len());
    for c in corners {
        if c.index >= n {
            return Err(GeomError::CornerOutOfRange {
                index: c.index,
                len: n,
            });
        }
        if !closed && (c.index == 0 || c.index + 1 == n) {
            return Err(GeomError::CornerAtEnd { index: c.index });
        }
        let out =
            Pnp::new(DVec2::ZERO, c.out).map_err(|_| GeomError::CornerNormal { index: c.index })?;
        sorted.push(Corner {
            index: c.index,
            out: out.n,
        });
    }
    sorted.sort_by_key(|c| c.index);
    if let Some(w) = sorted.windows(2).find(|w| w[0].index == w[1].index) {
        return Err(GeomError::CornerTwice { index: w[0].index });
    }
    Ok(sorted)
}

/// The pieces of a polygon of `n ≥ 2` pairs with the sorted corner indices
/// `corners`: `(start, count)`, the piece running over the control indices
/// `start, start + 1, …` (mod `n`), `count` pairs in all.
fn pieces(n: usize, closed: bool, corners: &[usize]) -> Vec<(usize, usize)> {
    if closed {
        match corners {
            [] => vec![(0, n)],
            _ => (0..corners.len())
                .map(|j| {
                    let start = corners[j];
                    let end = corners[(j + 1) % corners.len()];
                    // From one corner to the next, wrapping; a lone corner
                    // runs round the whole polygon (n edges, n + 1 pairs).
                    let edges = if end > start {
                        end - start
                    } else {
                        end + n - start
                    };
                    (start, edges + 1)
                })
                .collect(),
        }
    } else {
        let mut bounds = Vec::with_capacity(corners.len() + 2);
        bounds.push(0);
        bounds.extend_from_slice(corners);
        bounds.push(n - 1);
        bounds.windows(2).map(|w| (w[0], w[1] - w[0] + 1)).collect()
    }
}

/// The number of pairs [`refine_with_corners`] returns for `n` control pairs
/// with corners at the (checked, distinct) indices `corners` (saturating at
/// `usize::MAX`). Without corners, [`refined_len`].
#[must_use]
pub fn refined_len_with_corners(
    n: usize,
    closed: bool,
    corners: &[usize],
    scheme: Scheme,
    levels: u32,
) -> usize {
    if corners.is_empty() || n < 2 {
        return refined_len(n, closed, scheme, levels);
    }
    let mut sorted = corners.to_vec();
    sorted.sort_unstable();
    let pieces = pieces(n, closed, &sorted);
    let total = pieces
        .iter()
        .map(|&(_, count)| refined_len(count, false, scheme, levels))
        .fold(0usize, usize::saturating_add);
    // Each corner is shared: one pair less per joint (a closed chain has as
    // many joints as pieces, an open one one fewer).
    let joints = if closed {
        pieces.len()
    } else {
        pieces.len() - 1
    };
    total.saturating_sub(joints)
}

/// Refines the polygon `pnps` with `corners` by `levels` levels of `scheme`,
/// as the chain of open pieces between the corners.
///
/// A **corner** is a control point where the curve arrives with one normal
/// and leaves with another. The pair `Pᵢ = (pᵢ, nᵢ)` of the polygon holds the
/// *incoming* normal (for the piece that ends at `pᵢ`); the [`Corner`] holds
/// the index `i` and the *outgoing* normal (for the piece that starts there).
///
/// # The chain of pieces
///
/// With corners `c₀ < c₁ < … < c_{k−1}` the polygon is refined as the chain
/// of **open pieces** between consecutive corners, each with the curve's
/// scheme and that scheme's open-end rules (see [`refine`](super::refine)):
///
/// * **open** polygon of `n` pairs: the pieces `0…c₀`, `c₀…c₁`, …,
///   `c_{k−1}…n−1`;
/// * **closed** polygon: the pieces `c₀…c₁`, …, `c_{k−1}…c₀` (running on
///   through index 0 where they wrap); with one corner, the one piece runs
///   from the corner round the whole polygon back to it (`n + 1` pairs whose
///   first and last points coincide).
///
/// A piece's first pair is `(p_c, out)` when it starts at a corner, and its
/// last pair is `(p_c, n_c)` when it ends at one. Every scheme keeps the end
/// points of an open polygon, so the refined curve passes **exactly** through
/// each corner point; no piece rounds it off.
///
/// # The output
///
/// [`refine_with_corners`] returns one polyline ([`CornerRefined::pnps`]):
/// the refined pieces in order, each corner's point stored **once** (shared
/// between the piece that ends there and the one that starts there). The pair
/// stored at a corner is the *incoming* piece's last refined pair, so its
/// normal is the refined **incoming** normal, as in the control polygon; the
/// refined **outgoing** normal (the next piece's first refined normal) is in
/// [`RefinedCorner::out`]. A consumer finds the corners in the output through
/// [`CornerRefined::corners`], sorted by position.
///
/// An open polygon's output starts at control point 0 and ends at `n − 1`. A
/// closed polygon's output is closed too (its last pair joins its first) and
/// **starts at the first corner** `c₀`, which is therefore at output index 0.
///
/// The refined normals of the open-end rules: MLR, LLR, M4Pt and L4Pt keep
/// the end normals as given, so `RefinedCorner::out` is the corner's `out`
/// (normalised) and the stored normal is `n_c`; DS4Pt gives each end the
/// normal of its end circle, turned to the side of the given one.
///
/// # Decided cases
///
/// * No corners: exactly [`refine`](super::refine), with no corners out.
/// * Fewer than two pairs: returned unchanged (validated); a polygon of one
///   or no pairs has no corners to speak of, but the corners are still
///   checked.
/// * A corner index `≥ n` is [`GeomError::CornerOutOfRange`], an index given
///   twice [`GeomError::CornerTwice`], a corner at the first or last point of
///   an open polygon (an end already) [`GeomError::CornerAtEnd`], a zero or
///   non-finite outgoing normal [`GeomError::CornerNormal`]. The corners may
///   come in any order.
/// * A piece that fails to refine is [`GeomError::InPiece`], naming the
///   control index where the piece starts and holding the piece's own error
///   (whose indices count within the piece).
/// * The output's length is checked against
///   [`MAX_REFINED_PAIRS`](super::MAX_REFINED_PAIRS) as a whole before any
///   piece is refined ([`GeomError::TooManyPairs`]).
///
/// ```
/// use pnp_sketch::geom::{refine_with_corners, Corner, DVec2, Pnp, Scheme};
/// // A closed triangle with a corner at each vertex is the triangle itself.
/// let p = [DVec2::ZERO, DVec2::X, DVec2::Y];
/// let edge = |a: DVec2, b: DVec2| { let d = b - a; DVec2::new(d.y, -d.x) };
/// let pnps: Vec<Pnp> = (0..3)
///     .map(|i| Pnp::new(p[i], edge(p[(i + 2) % 3], p[i])))
///     .collect::<Result<_, _>>()?;
/// let corners: Vec<Corner> =
///     (0..3).map(|i| Corner { index: i, out: edge(p[i], p[(i + 1) % 3]) }).collect();
/// let fine = refine_with_corners(&pnps, true, &corners, Scheme::M4pt, 3)?;
/// assert_eq!(fine.pnps.len(), 24);
/// assert_eq!(fine.corners.iter().map(|c| c.index).collect::<Vec<_>>(), [0, 8, 16]);
/// assert_eq!(fine.pnps[8].p, DVec2::X);
/// # Ok::<(), pnp_sketch::geom::GeomError>(())
/// ```
///
/// # Errors
/// * what [`refine`] returns for the whole polygon's pairs
///   ([`GeomError::NonFinite`], [`GeomError::ZeroNormal`] with the control
///   index, [`GeomError::InvalidDegree`], [`GeomError::TooManyPairs`]);
/// * the corner errors of [`checked_corners`];
/// * [`GeomError::InPiece`] for a piece that fails to refine.
pub fn refine_with_corners(
    pnps: &[Pnp],
    closed: bool,
    corners: &[Corner],
    scheme: Scheme,
    levels: u32,
) -> Result<CornerRefined, GeomError> {
    // Validated here for the errors' control indices; the pieces are cut
    // from the pairs as given, which `refine` normalises once (so that no
    // corners is `refine` bit for bit).
    validated(pnps)?;
    let n = pnps.len();
    let corners = checked_corners(n, closed, corners)?;
    if corners.is_empty() || n < 2 {
        return Ok(CornerRefined {
            pnps: refine(pnps, closed, scheme, levels)?,
            corners: Vec::new(),
        });
    }
    if scheme.degree() == Some(0) {
        return Err(GeomError::InvalidDegree);
    }
    let indices: Vec<usize> = corners.iter().map(|c| c.index).collect();
    let total = refined_len_with_corners(n, closed, &indices, scheme, levels);
    if total > MAX_REFINED_PAIRS {
        return Err(GeomError::TooManyPairs {
            requested: total,
            limit: MAX_REFINED_PAIRS,
        });
    }
    let out_of = |index: usize| corners.iter().find(|c| c.index == index).map(|c| c.out);
    let mut out = CornerRefined {
        pnps: Vec::with_capacity(total + 1),
        corners: Vec::with_capacity(corners.len()),
    };
    for (start, piece) in cut_pieces(pnps, closed, &corners) {
        let refined = refine(&piece, false, scheme, levels).map_err(|e| GeomError::InPiece {
            start,
            source: Box::new(e),
        })?;
        let Some((first, rest)) = refined.split_first() else {
            continue;
        };
        if out.pnps.is_empty() {
            // The very first pair: an open polygon's start, or a closed
            // chain's first corner (whose incoming normal the last piece
            // brings, below).
            out.pnps.push(*first);
        }
        if out_of(start).is_some() {
            out.corners.push(RefinedCorner {
                index: out.pnps.len() - 1,
                control: start,
                out: first.n,
            });
        }
        out.pnps.extend_from_slice(rest);
    }
    if closed {
        // The last pair is the first corner again, with the refined incoming
        // normal: store that at index 0 and drop the duplicate.
        if let Some(last) = out.pnps.pop()
            && let Some(first) = out.pnps.first_mut()
        {
            first.n = last.n;
        }
    }
    Ok(out)
}

/// The open control pieces of `pnps` between the (checked, sorted) corners,
/// each with the control index it starts at: a piece's first pair carries
/// its corner's outgoing normal, its last pair the next corner's incoming one
/// (see [`refine_with_corners`] for the pieces).
fn cut_pieces(pnps: &[Pnp], closed: bool, corners: &[Corner]) -> Vec<(usize, Vec<Pnp>)> {
    let n = pnps.len();
    let indices: Vec<usize> = corners.iter().map(|c| c.index).collect();
    let out_of = |index: usize| corners.iter().find(|c| c.index == index).map(|c| c.out);
    pieces(n, closed, &indices)
        .into_iter()
        .map(|(start, count)| {
            let mut piece: Vec<Pnp> = (0..count).map(|k| pnps[(start + k) % n]).collect();
            if let (Some(o), Some(first)) = (out_of(start), piece.first_mut()) {
                first.n = o;
            }
            (start, piece)
        })
        .collect()
}

/// The open pieces a polygon with corners is refined as (see
/// [`refine_with_corners`]): the control pairs of each, in order, a piece's
/// first pair with its corner's outgoing normal. A consumer that works on
/// open curves only (the outlines of the exports) handles each piece and
/// joins them at the corners, sharply. Without corners (or with fewer than
/// two pairs), `None`: the polygon is one smooth curve.
///
/// # Errors
/// The corner errors of [`checked_corners`].
pub fn corner_pieces(
    pnps: &[Pnp],
    closed: bool,
    corners: &[Corner],
) -> Result<Option<Vec<Vec<Pnp>>>, GeomError> {
    let corners = checked_corners(pnps.len(), closed, corners)?;
    if corners.is_empty() || pnps.len() < 2 {
        return Ok(None);
    }
    Ok(Some(
        cut_pieces(pnps, closed, &corners)
            .into_iter()
            .map(|(_, piece)| piece)
            .collect(),
    ))
}

/// Initial normals for the points of a polygon with corners at the control
/// indices `corners`: the naive normals
/// ([`naive_normals`](super::naive_normals)) of each piece as an open
/// polygon, so each side of a corner gets the naive end normal of its
/// own piece, the normal of its end edge. [`initial_corner_normals`] with
/// [`NormalsMethod::Naive`].
///
/// Returns the normal of every point (at a corner, the incoming one) and the
/// outgoing normal of each corner, in the order of `corners`. Without
/// corners, [`naive_normals`](super::naive_normals) of the whole polygon.
///
/// ```
/// use pnp_sketch::geom::{naive_corner_normals, DVec2};
/// // An open L: the corner at (1, 0) gets (0, −1) coming in, (1, 0) going out.
/// let l = [DVec2::ZERO, DVec2::X, DVec2::new(1.0, 1.0)];
/// let (normals, out) = naive_corner_normals(&l, false, &[1])?;
/// assert_eq!(normals, [DVec2::NEG_Y, DVec2::NEG_Y, DVec2::X]);
/// assert_eq!(out, [DVec2::X]);
/// # Ok::<(), pnp_sketch::geom::GeomError>(())
/// ```
///
/// # Errors
/// As [`initial_corner_normals`].
pub fn naive_corner_normals(
    points: &[DVec2],
    closed: bool,
    corners: &[usize],
) -> Result<(Vec<DVec2>, Vec<DVec2>), GeomError> {
    initial_corner_normals(points, closed, corners, NormalsMethod::Naive)
}

/// Initial normals by `method` ([`initial_normals`]) for the points of a
/// polygon with corners at the control indices `corners`: each piece's own,
/// as an open polygon, so nothing is estimated across a corner and each
/// side of a corner gets its own piece's end normal (naive: the normal of
/// its end edge; circle: the normal of the circle through the piece's three
/// end points, exact on circle samples).
///
/// Returns the normal of every point (at a corner, the incoming one) and the
/// outgoing normal of each corner, in the order of `corners`. Without
/// corners, [`initial_normals`] of the whole polygon.
///
/// ```
/// use pnp_sketch::geom::{initial_corner_normals, DVec2, NormalsMethod};
/// // A quarter of the unit circle and back along the x axis, corners at
/// // both ends of the arc: the arc's points get radial normals, its ends
/// // included, and the straight piece the normal of its line.
/// let arc: Vec<DVec2> = (0..4).map(|k| DVec2::from_angle(f64::from(k) * 0.5236)).collect();
/// let points = [arc.clone(), vec![DVec2::new(0.5, 0.8), DVec2::ZERO]].concat();
/// let (normals, out) = initial_corner_normals(&points, true, &[0, 3], NormalsMethod::Circle)?;
/// assert!((out[0] - points[0]).length() < 1e-12);
/// assert!((normals[3] - points[3]).length() < 1e-12);
/// # Ok::<(), pnp_sketch::geom::GeomError>(())
/// ```
///
/// # Errors
/// The corner errors of [`checked_corners`] (the outgoing normals play no
/// part); what [`initial_normals`] returns for a piece, with control indices
/// ([`GeomError::NonFinite`], [`GeomError::ZeroLengthEdge`],
/// [`GeomError::FoldBack`]; a fold back *at* a corner is no error: it is a
/// cusp).
pub fn initial_corner_normals(
    points: &[DVec2],
    closed: bool,
    corners: &[usize],
    method: NormalsMethod,
) -> Result<(Vec<DVec2>, Vec<DVec2>), GeomError> {
    if let Some(index) = points.iter().position(|p| !p.is_finite()) {
        return Err(GeomError::NonFinite { index });
    }
    let n = points.len();
    let given: Vec<Corner> = corners
        .iter()
        .map(|&index| Corner {
            index,
            out: DVec2::Y,
        })
        .collect();
    let sorted: Vec<usize> = checked_corners(n, closed, &given)?
        .iter()
        .map(|c| c.index)
        .collect();
    if sorted.is_empty() || n < 2 {
        return Ok((initial_normals(points, closed, method)?, Vec::new()));
    }
    let mut normals = vec![DVec2::Y; n];
    let mut outs = vec![DVec2::Y; n];
    for (start, count) in pieces(n, closed, &sorted) {
        let piece: Vec<DVec2> = (0..count).map(|k| points[(start + k) % n]).collect();
        let local = initial_normals(&piece, false, method).map_err(|e| match e {
            GeomError::ZeroLengthEdge { index } => GeomError::ZeroLengthEdge {
                index: (start + index) % n,
            },
            GeomError::FoldBack { index } => GeomError::FoldBack {
                index: (start + index) % n,
            },
            other => other,
        })?;
        for (k, v) in local.into_iter().enumerate() {
            let i = (start + k) % n;
            if k == 0 && sorted.binary_search(&i).is_ok() {
                outs[i] = v;
            } else {
                normals[i] = v;
            }
        }
    }
    Ok((normals, corners.iter().map(|&i| outs[i]).collect()))
}
