//! The one error type of [`crate::geom`].

use thiserror::Error;

/// Everything that can go wrong in the geometry core.
///
/// Each variant says which functions return it. Indices are 0-based.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeomError {
    /// A coordinate of a point or a normal is NaN or infinite
    /// ([`Pnp::new`](super::Pnp::new), [`refine`](super::refine),
    /// [`naive_normals`](super::naive_normals)).
    #[error("non-finite number in pair {index}")]
    NonFinite {
        /// Index of the offending pair or point (0 for a lone [`Pnp::new`](super::Pnp::new)).
        index: usize,
    },
    /// A normal has zero length, so it has no direction
    /// ([`Pnp::new`](super::Pnp::new), [`refine`](super::refine)).
    #[error("zero normal in pair {index}")]
    ZeroNormal {
        /// Index of the offending pair (0 for a lone [`Pnp::new`](super::Pnp::new)).
        index: usize,
    },
    /// The two normals are opposite (θ = π), where the circle average and the
    /// geodesic average are undefined
    /// ([`circle_average`](super::circle_average),
    /// [`geodesic_average`](super::geodesic_average)).
    #[error("opposite normals (θ = π): the circle average is undefined")]
    OppositeNormals,
    /// Opposite normals met during [`refine`](super::refine).
    ///
    /// `level` is 1 for the first refinement of the control pairs. `index` is
    /// the position, in that level's input, of the first pair of the offending
    /// edge (`index` to `index + 1`, cyclically for a closed polygon). For MLR
    /// with `m ≥ 2`, `step` is the smoothing step (0 is the midpoint insertion,
    /// and for `step ≥ 1` the index counts the intermediate pairs of that step).
    #[error("opposite normals (θ = π) at level {level}, step {step}, between pairs {index} and {next}", next = index + 1)]
    RefineOppositeNormals {
        /// Refinement level, starting at 1.
        level: u32,
        /// Smoothing step within the level (0 for the midpoint/4-point step).
        step: u32,
        /// Index of the first pair of the offending edge in that step's input.
        index: usize,
    },
    /// The normal-consistent average
    /// ([`normal_consistent_average`](super::normal_consistent_average)) is
    /// undefined on an edge during [`refine`](super::refine) with
    /// [`Average::NormalConsistent`](super::Average::NormalConsistent): the
    /// normals are opposite or their bisector lies along the chord, the
    /// points coincide with different normals, or the curve has a cusp
    /// there. Level, step and index as for
    /// [`GeomError::RefineOppositeNormals`].
    #[error(
        "the normal-consistent average is undefined at level {level}, step {step}, between pairs {index} and {next} (opposite normals, normals whose bisector lies along the chord, or coincident points with different normals)",
        next = index + 1
    )]
    RefineNormalConsistent {
        /// Refinement level, starting at 1.
        level: u32,
        /// Smoothing step within the level (0 for the midpoint/4-point step).
        step: u32,
        /// Index of the first pair of the offending edge in that step's input.
        index: usize,
    },
    /// [`normal_consistent_average`](super::normal_consistent_average) of
    /// two pairs has no value: see [`NormalConsistentFailure`](super::NormalConsistentFailure).
    #[error("the normal-consistent average is undefined: {0}")]
    NormalConsistent(super::NormalConsistentFailure),
    /// Yang's point-normal rule ([`yang_average`](super::yang_average)) met
    /// weighted normals that cancel during [`refine`](super::refine) with
    /// [`Scheme::YangLr`](super::Scheme::YangLr) or
    /// [`Scheme::Yang4pt`](super::Scheme::Yang4pt): `|Σ wᵢ nᵢ|` is at most
    /// [`OPPOSITE_TOLERANCE`](super::OPPOSITE_TOLERANCE), so the new pair has
    /// no normal.
    #[error(
        "the weighted normals cancel at level {level}, new pair {index}: Yang's new normal is undefined"
    )]
    YangCancelledNormals {
        /// Refinement level, starting at 1.
        level: u32,
        /// Index of the new pair in that level's output.
        index: usize,
    },
    /// Yang's point-normal rule met an old normal opposite to the new one
    /// during [`refine`](super::refine): no circular arc turns from one to the
    /// other (see [`yang_average`](super::yang_average)).
    #[error(
        "the normal of pair {pair} is opposite to the new normal at level {level}, new pair {index}: no arc joins them (Yang's rule)"
    )]
    YangOppositeNormal {
        /// Refinement level, starting at 1.
        level: u32,
        /// Index of the new pair in that level's output.
        index: usize,
        /// Index of the old pair in that level's input.
        pair: usize,
    },
    /// A polygon edge has zero length, so it has no normal
    /// ([`naive_normals`](super::naive_normals)).
    #[error("zero-length edge between points {index} and {next}", next = index + 1)]
    ZeroLengthEdge {
        /// Index of the edge's first point (the last edge of a closed polygon
        /// runs from `len − 1` to 0, and `next` is then shown as `len`).
        index: usize,
    },
    /// The polygon folds back by exactly 180° at a vertex, so the two edge
    /// normals there are opposite ([`naive_normals`](super::naive_normals)).
    #[error("the polygon folds back by 180° at point {index}")]
    FoldBack {
        /// Index of the vertex.
        index: usize,
    },
    /// Two points that the Dodgson–Sabin scheme needs apart coincide:
    /// neighbours, or two apart along the polygon, so that no circle passes
    /// through the three ([`refine`](super::refine) with
    /// [`Scheme::Ds4pt`](super::Scheme::Ds4pt)).
    #[error(
        "points {index} and {other} coincide at level {level} (level 0: the control points), so no circle passes through them and their neighbour"
    )]
    CoincidentPoints {
        /// The level whose points they are: 0 for the control points, `k`
        /// for the output of `k` levels.
        level: u32,
        /// The first point's index in that level.
        index: usize,
        /// The second point's index.
        other: usize,
    },
    /// MLR or LLR with `m = 0` ([`refine`](super::refine)).
    #[error("the Lane–Riesenfeld degree m must be at least 1")]
    InvalidDegree,
    /// The refined polygon would exceed [`MAX_REFINED_PAIRS`](super::MAX_REFINED_PAIRS)
    /// ([`refine`](super::refine)).
    #[error("refining would produce {requested} pairs, more than the limit of {limit}")]
    TooManyPairs {
        /// How many pairs the refinement would produce (saturating).
        requested: usize,
        /// The limit, [`MAX_REFINED_PAIRS`](super::MAX_REFINED_PAIRS).
        limit: usize,
    },
    /// The changed index passed to [`refine_update`](super::refine_update)
    /// is not an index of the control polygon.
    #[error("changed index {index} is out of range for {len} pairs")]
    ChangedIndexOutOfRange {
        /// The index given.
        index: usize,
        /// The number of control pairs.
        len: usize,
    },
    /// The refined polygon passed to [`refine_update`](super::refine_update)
    /// has the wrong length for the control polygon, scheme and levels, so it
    /// cannot be their refinement.
    #[error("refined polygon has {actual} pairs, expected {expected}")]
    RefinedLenMismatch {
        /// [`refined_len`](super::refined_len) of the inputs.
        expected: usize,
        /// The length given.
        actual: usize,
    },
    /// A tolerance that is not a finite positive number
    /// ([`limit_reference`](super::limit_reference) and the outlines).
    #[error("the tolerance must be a positive number, not {tolerance}")]
    BadTolerance {
        /// The tolerance given.
        tolerance: f64,
    },
    /// No outline of the primitives asked for came within the tolerance of
    /// the limit curve ([`outline`](super::outline()),
    /// [`bezier_outline_with`](super::bezier_outline_with)).
    #[error(
        "no path came within the tolerance {tolerance} of the limit curve (nearest: {distance})"
    )]
    ToleranceNotMet {
        /// The smallest distance measured (∞ when nothing could be measured).
        distance: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
    /// A corner's index is not an index of the polygon
    /// ([`refine`](super::refine)).
    #[error("corner at index {index} is out of range for {len} points")]
    CornerOutOfRange {
        /// The corner's index as given.
        index: usize,
        /// The number of control pairs.
        len: usize,
    },
    /// The same index is given as a corner twice
    /// ([`refine`](super::refine)).
    #[error("point {index} is listed as a corner twice")]
    CornerTwice {
        /// The index listed twice.
        index: usize,
    },
    /// A corner at the first or last point of an open polygon, which is an
    /// end already ([`refine`](super::refine)).
    #[error("point {index} is an end of the open polygon and cannot be a corner")]
    CornerAtEnd {
        /// The end point's index.
        index: usize,
    },
    /// A corner's outgoing normal is zero or not finite
    /// ([`refine`](super::refine)).
    #[error("the outgoing normal of the corner at point {index} is zero or not finite")]
    CornerNormal {
        /// The corner's index.
        index: usize,
    },
    /// One piece between corners failed to refine
    /// ([`refine`](super::refine)); the indices of
    /// `source` count within the piece, from its first pair.
    #[error("in the piece starting at point {start}: {source}")]
    InPiece {
        /// The control index where the piece starts (a corner, or 0).
        start: usize,
        /// The piece's own error.
        #[source]
        source: Box<GeomError>,
    },
    /// [`refine_visiting`](super::refine_visiting) was given a polygon with
    /// corners, whose refinement is a chain of pieces rather than one
    /// polyline per level.
    #[error(
        "cannot hand over the levels of a polygon with {count} corner(s): refine it as a chain"
    )]
    VisitingCorners {
        /// The number of corners given.
        count: usize,
    },
}
