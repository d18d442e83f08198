//! Refining a control polygon: the one entry point, [`refine`], for a
//! polygon with or without corners, with [`refined_len`] and
//! [`refine_visiting`]. A smooth polygon goes to the schemes' levels
//! (`scheme/`), a polygon with corners to the chain of pieces between them
//! (`corners.rs`); this file sits above both, so neither imports the other.

use super::corners::{chain_len, refine_chain};
use super::scheme::{RefineBuffers, refine_smooth, refine_smooth_into, visiting_smooth};
use super::{GeomError, Pnp, Polygon, Refined, Scheme};

/// The number of pairs [`refine`] returns for `polygon` (saturating at
/// `usize::MAX`). It depends on the number of pairs, `closed` and the
/// corners' indices only; the corners are taken as checked (distinct, in
/// range), as [`refine`] checks them. With corners, the sum over the open
/// pieces less one pair per shared corner (see [`refine`]).
///
/// ```
/// use pnp_sketch::geom::{refined_len, DVec2, Pnp, Polygon, Scheme};
/// let five = [Pnp::new(DVec2::ZERO, DVec2::Y)?; 5];
/// assert_eq!(refined_len(Polygon::new(&five, true), Scheme::mlr(3), 2), 20);
/// assert_eq!(refined_len(Polygon::new(&five, false), Scheme::m4pt(), 2), 17);
/// assert_eq!(refined_len(Polygon::new(&five, false), Scheme::mlr(3), 1), 11);
/// # Ok::<(), pnp_sketch::geom::GeomError>(())
/// ```
#[must_use]
pub fn refined_len(polygon: Polygon<'_>, scheme: Scheme, levels: u32) -> usize {
    chain_len(polygon, scheme, levels)
}

/// Refines `polygon` by `levels` levels of `scheme`: its pairs, or, with
/// corners, the chain of pieces between them (see *Corners* below).
///
/// The normals are normalised first. Each scheme's level is in the docs
/// of [`Scheme`]; the rule at the ends of an open polygon follows.
///
/// # Closed and open polygons
///
/// A closed polygon of `n` pairs is periodic (indices mod `n`) and has `n`
/// edges; each level doubles it to `2n` pairs. Under MLR the smoothing steps
/// shift the parametrisation by half an edge each, so the first refined pair is
/// not the first control pair; the curve is the same.
///
/// The paper treats bi-infinite data only. For an **open** polygon of `n ≥ 2`
/// pairs this crate uses the following rule, which keeps both ends and never
/// leaves a circle:
///
/// * **MLR/LLR:** before every smoothing step the end pairs are repeated, so
///   the step keeps `Q₀` and `Q_last` and averages every neighbouring couple in
///   between. A level maps `n` pairs to `2n − 1 + (m − 1)`. The first and last
///   refined pairs are always `P₀` and `Pₙ₋₁`, so the limit curve starts at the
///   first control point and ends at the last, tangent to the first and last
///   edge's arc. Every new pair is a circle average of pairs, so data sampled
///   from a circle stays on it, for every `m`.
/// * **M4Pt/L4Pt:** each level adds a ghost pair beyond each end,
///   `P₋₁ = P₀ ⊙_{−1} P₁` and `Pₙ = Pₙ₋₁ ⊙_{−1} Pₙ₋₂`: the neighbour reflected
///   through the end pair along their circle (for the linear twin,
///   `2P₀ − P₁`). Ghosts of circle data lie on that circle. A level maps `n`
///   pairs to `2n − 1`, and the scheme interpolates, so the ends stay.
/// * **Conic:** the patches stop at the ends (the first and last edges have
///   one neighbour only). A level maps `n` pairs to `2n − 1`; the scheme
///   interpolates.
/// * **DS4Pt:** the first and last edges use the circle through the three end
///   points with `λ = 0` (the midpoint of that circle's arc over the edge), and
///   the end normals that circle's. A level maps `n` pairs to `2n − 1`.
/// * **Yang-LR/Yang-4Pt:** the linear twin's rule at the ends, as weights:
///   every new pair is [`yang_average`](crate::geom::yang_average) of the old
///   pairs with the weights LLR (repeated ends) or L4Pt (ghosts `2P₀ − P₁`,
///   `2Pₙ₋₁ − Pₙ₋₂`, substituted into the mask) gives that new point, so
///   the lengths are the twins' (`2n − 1 + (m − 1)` and `2n − 1`), the end
///   pairs stay, and circle data stays on its circle (the rule is affine:
///   any weights summing to 1 keep it).
///
/// Fewer than two pairs cannot be refined: they come back unchanged (but
/// validated and normalised).
///
/// # Cost and limits
///
/// [`refine`] allocates the output once (the levels before it alternate
/// between the output and a buffer each thread keeps, up to 2²⁰ pairs);
/// [`refine_into`] reuses a caller's memory instead. [`refined_len`]
/// predicts the length.
/// Outputs above [`MAX_REFINED_PAIRS`](crate::geom::MAX_REFINED_PAIRS) are refused with
/// [`GeomError::TooManyPairs`] instead of exhausting memory.
///
/// ```
/// use pnp_sketch::geom::{refine, DVec2, Pnp, Polygon, Scheme};
/// // Six pairs on a circle of radius 2, with radial normals.
/// let circle: Vec<Pnp> = (0..6)
///     .map(|i| {
///         let n = DVec2::from_angle(i as f64 * std::f64::consts::TAU / 6.0);
///         Pnp::new(2.0 * n, n)
///     })
///     .collect::<Result<_, _>>()?;
/// for scheme in [Scheme::mlr(3), Scheme::m4pt()] {
///     let fine = refine(Polygon::new(&circle, true), scheme, 4)?.pnps;
///     assert_eq!(fine.len(), 6 * 16);
///     // Circles are reproduced.
///     assert!(fine.iter().all(|q| (q.p.length() - 2.0).abs() < 1e-12));
/// }
/// # Ok::<(), pnp_sketch::geom::GeomError>(())
/// ```
///
/// # Corners
///
/// A polygon with [`Polygon::corners`] is refined by `levels` levels of
/// `scheme` as the chain of open pieces between the corners.
///
/// A **corner** is a control point where the curve arrives with one normal
/// and leaves with another. The pair `Pᵢ = (pᵢ, nᵢ)` of the polygon holds the
/// *incoming* normal (for the piece that ends at `pᵢ`); the [`Corner`](crate::geom::Corner) holds
/// the index `i` and the *outgoing* normal (for the piece that starts there).
///
/// ## The chain of pieces
///
/// With corners `c₀ < c₁ < … < c_{k−1}` the polygon is refined as the chain
/// of **open pieces** between consecutive corners, each with the curve's
/// scheme and that scheme's open-end rules (above):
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
/// ## The output
///
/// [`refine`] returns one polyline ([`Refined::pnps`]):
/// the refined pieces in order, each corner's point stored **once** (shared
/// between the piece that ends there and the one that starts there). The pair
/// stored at a corner is the *incoming* piece's last refined pair, so its
/// normal is the refined **incoming** normal, as in the control polygon; the
/// refined **outgoing** normal (the next piece's first refined normal) is in
/// [`RefinedCorner::out`](crate::geom::RefinedCorner::out). A consumer finds the corners in the output through
/// [`Refined::corners`], sorted by position.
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
/// ## Decided cases for corners
///
/// * No corners: the smooth refinement above, with no corners out.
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
///   [`MAX_REFINED_PAIRS`](crate::geom::MAX_REFINED_PAIRS) as a whole before any
///   piece is refined ([`GeomError::TooManyPairs`]).
///
/// ```
/// use pnp_sketch::geom::{refine, Corner, DVec2, Pnp, Polygon, Scheme};
/// // A closed triangle with a corner at each vertex is the triangle itself.
/// let p = [DVec2::ZERO, DVec2::X, DVec2::Y];
/// let edge = |a: DVec2, b: DVec2| { let d = b - a; DVec2::new(d.y, -d.x) };
/// let pnps: Vec<Pnp> = (0..3)
///     .map(|i| Pnp::new(p[i], edge(p[(i + 2) % 3], p[i])))
///     .collect::<Result<_, _>>()?;
/// let corners: Vec<Corner> =
///     (0..3).map(|i| Corner { index: i, out: edge(p[i], p[(i + 1) % 3]) }).collect();
/// let fine = refine(Polygon::new(&pnps, true).with_corners(&corners), Scheme::m4pt(), 3)?;
/// assert_eq!(fine.pnps.len(), 24);
/// assert_eq!(fine.corners.iter().map(|c| c.index).collect::<Vec<_>>(), [0, 8, 16]);
/// assert_eq!(fine.pnps[8].p, DVec2::X);
/// # Ok::<(), pnp_sketch::geom::GeomError>(())
/// ```
///
/// # Errors
/// * [`GeomError::NonFinite`] or [`GeomError::ZeroNormal`] for a bad input
///   pair, with its index;
/// * [`GeomError::InvalidDegree`] for `m = 0`;
/// * [`GeomError::TooManyPairs`] when the output would exceed
///   [`MAX_REFINED_PAIRS`](crate::geom::MAX_REFINED_PAIRS);
/// * [`GeomError::RefineOppositeNormals`] where a circle average meets
///   opposite normals, with the level, step and index. The linear twins never
///   return it;
/// * for a polygon with corners, the corner errors of
///   [`checked_corners`](crate::geom::checked_corners) and [`GeomError::InPiece`]
///   for a piece that fails to refine.
pub fn refine(polygon: Polygon<'_>, scheme: Scheme, levels: u32) -> Result<Refined, GeomError> {
    if polygon.corners.is_empty() {
        return Ok(Refined {
            pnps: refine_smooth(polygon.pnps, polygon.closed, scheme, levels)?,
            corners: Vec::new(),
        });
    }
    refine_chain(polygon, scheme, levels)
}

/// [`refine`] into `out` (whatever it held is replaced), with the working
/// memory of `buffers` (see [`RefineBuffers`]): the same result, bit for
/// bit, and the same errors.
///
/// `out` and `buffers` keep their memory, so refining a polygon without
/// corners into them again allocates nothing once they have grown to the
/// size of the refinement ([`refine`] allocates its result each time, and
/// keeps the level before the last in a buffer per thread, up to 2²⁰
/// pairs). A polygon with corners still allocates its result.
///
/// # Errors
/// As [`refine`]; `out` is then empty.
pub fn refine_into(
    polygon: Polygon<'_>,
    scheme: Scheme,
    levels: u32,
    buffers: &mut RefineBuffers,
    out: &mut Refined,
) -> Result<(), GeomError> {
    out.corners.clear();
    if polygon.corners.is_empty() {
        return refine_smooth_into(
            polygon.pnps,
            polygon.closed,
            scheme,
            levels,
            buffers,
            &mut out.pnps,
        );
    }
    match refine_chain(polygon, scheme, levels) {
        Ok(refined) => {
            *out = refined;
            Ok(())
        }
        Err(e) => {
            out.pnps.clear();
            Err(e)
        }
    }
}

/// [`refine`], handing each level to `visit(j, level j − 1, level j)` as it
/// is made, for `j = 1..=levels`, in order; returns what [`refine`] returns
/// (the same pairs, bit for bit) and fails as it does.
///
/// Analysing every level so costs no second refinement. MLR/LLR with
/// `m ≥ 2`, M4Pt and L4Pt build their result level by level and hand over
/// exactly those levels (each is one level of the scheme from the one before;
/// [`refine`] of the level before agrees with it to rounding, as it
/// normalises its input's normals again). MLR/LLR with `m = 1` and
/// Dodgson–Sabin compute the result otherwise; for them the levels handed
/// over are [`refine`]s by one level of the level before, and the last is
/// the result itself.
///
/// A polygon with corners refines as a chain of pieces, whose levels are
/// not one polyline each: it is refused with
/// [`GeomError::VisitingCorners`] before anything is refined (the per-level
/// table of such a polygon refines it level by level, see
/// [`analysis::level_table`](crate::geom::analysis::level_table)).
///
/// # Errors
/// As [`refine`], and [`GeomError::VisitingCorners`] for a polygon with
/// corners.
pub fn refine_visiting(
    polygon: Polygon<'_>,
    scheme: Scheme,
    levels: u32,
    mut visit: impl FnMut(u32, &[Pnp], &[Pnp]),
) -> Result<Refined, GeomError> {
    if !polygon.corners.is_empty() {
        return Err(GeomError::VisitingCorners {
            count: polygon.corners.len(),
        });
    }
    let Polygon { pnps, closed, .. } = polygon;
    Ok(Refined {
        pnps: visiting_smooth(pnps, closed, scheme, levels, &mut visit)?,
        corners: Vec::new(),
    })
}
