//! Pure geometry of point-normal pairs: no GUI, no I/O.
//!
//! Everything here works on [`glam::DVec2`] in `f64`, in whatever coordinate
//! space the caller's data lives in (the editor calls it *canvas* space).
//! Orientation conventions, used throughout:
//!
//! * `a × b = a.x·b.y − a.y·b.x` (glam's `perp_dot`), positive when `b` is
//!   counter-clockwise from `a`;
//! * `R(α)` rotates a vector counter-clockwise by `α`;
//! * `σ(n₀, n₁) = atan2(n₀ × n₁, n₀ · n₁) ∈ (−π, π]` is the signed angle from
//!   `n₀` to `n₁`, and `θ = |σ|` is the paper's angle between the normals.
//!
//! Everything is reached through the flat re-exports here (`geom::Pnp`,
//! `geom::refine`, …), as in kurbo; the files behind them are private, one
//! concept each:
//!
//! * `pnp.rs`: the point-normal pair [`Pnp`];
//! * `polygon.rs`: the control polygon as one value, [`Polygon`]: its pairs,
//!   whether it closes and its corners, what the geometry takes;
//! * `average.rs`: the circle average `P₀ ⊙_ω P₁` ([`circle_average`]), the
//!   geodesic average of normals ([`geodesic_average`]), and the linear
//!   average used by the linear twins ([`linear_average`]);
//! * `normal_consistent.rs`: Lipovetsky's normal-consistent average
//!   ([`normal_consistent_average`], [`ConsistentCurve`]), the second
//!   [`Average`] of MLR and M4Pt;
//! * `construction.rs`: the circle average as the paper draws it, its
//!   candidate circles and special cases by name ([`average_construction`]);
//! * `naive.rs`: initial normals, the paper's naive ones (section 3.3,
//!   [`naive_normals`]) and two alternatives ([`NormalsMethod`],
//!   [`initial_normals`]), each piece's own between corners;
//! * `describe.rs`: schemes as data, [`SchemeKind`] and its [`SchemeInfo`],
//!   and the averages as data, [`Average`] and its [`AverageInfo`];
//! * `scheme/`: the subdivision schemes MLR, M4Pt, LLR, L4Pt, DS4Pt, Conic and
//!   Yang's point-normal LR and 4-point ([`Scheme`], [`yang_average`]), and
//!   [`refine`];
//! * `fair.rs`: fair normals, the normal angles that make a polygon's curve
//!   fairest with its points fixed, under guarantees ([`fair_normals`],
//!   [`FairOptions`], [`Fair`], [`FairError`]);
//! * `incremental.rs`: [`refine_update`], which recomputes only the part of a
//!   refined polygon that one changed control pair affects;
//! * `segment.rs`: the foot of a point on a segment ([`segment_foot`]), the
//!   one projection every nearest-point search uses;
//! * `corners.rs`: corners, sharp points inside a smooth curve ([`Corner`]),
//!   and the polygon with corners refined as a chain of open pieces (see
//!   [`refine`], [`Refined`]);
//! * `fit/`, the fitting room: the fewest pairs whose curve follows sampled
//!   targets within a tolerance ([`fit()`], [`FitOptions`], [`Fit`],
//!   [`FitError`]; the target, the pair-count search and the least-squares
//!   problem each a file), fitting piece by piece between corners
//!   ([`FitOptions::with_corners`]), freehand strokes to samples and polygons
//!   ([`stroke_target`], [`polygon_from_stroke`]) and the
//!   editor's Simplify polygon ([`refit`]);
//! * `outline/`, the outline room: a curve's outline in lines and arcs
//!   ([`outline`], [`ArcSeg`], the biarcs and arc spline of a polygon of
//!   pairs), cubic Béziers fitted with kurbo, or its dense polyline, within a
//!   tolerance of the limit curve, measured against a refined reference;
//! * `error.rs`: the typed error [`GeomError`].
//!
//! One sub-namespace stays public because it has many items of its own:
//! [`analysis`], curvature, normal deviation, the per-level table with the
//! paper's bounds and a summary of a refined curve.
//!
//! The private files' own docs do not render, so each file's formulas and
//! decided cases are in the docs of the item it exports, named above (the
//! schemes' levels on [`Scheme`], their open ends on [`refine`], the fit on
//! [`fit()`], …).

pub mod analysis;
mod average;
mod construction;
mod corners;
mod describe;
mod error;
mod fair;
mod fit;
mod incremental;
mod naive;
mod normal_consistent;
mod outline;
mod pnp;
mod polygon;
mod refine;
mod scheme;
mod segment;

pub use average::{OPPOSITE_TOLERANCE, circle_average, geodesic_average, linear_average};
pub use construction::{
    AverageCase, AverageConstruction, Circle, ConicBranch, average_construction, conic_branch,
};
pub use corners::{Corner, Refined, RefinedCorner, checked_corners, corner_pieces};
pub use describe::{
    Average, AverageInfo, AverageParamError, DEFAULT_M, LevelSupport, MAX_M, SchemeInfo,
    SchemeKind, SchemeParamError,
};
pub use error::GeomError;
pub use fair::{
    FAIR_DISTANCE_FACTOR, FAIR_MAX_EDGE_TURN, FAIR_WORKING_LEVEL, FAIR_WORKING_SAMPLES, Fair,
    FairEnergy, FairError, FairOptions, FairStart, fair_normals,
};
pub use fit::{
    CLOSE_MIN_LENGTH_FACTOR, StrokeError, StrokeOptions, StrokePolygon, StrokeSamples,
    TANGENT_REACH, polygon_from_stroke, stroke_samples,
};
pub use fit::{
    CORNER_EXCESS_DEGREES, HOOK_TURN_DEGREES, MAX_REACH_FRACTION, MIN_REACH_STEPS,
    NOISE_REACH_FACTOR, TOLERANCE_REACH_FACTOR, corner_reach, corners_at_scale, stroke_noise,
    trim_hooks,
};
pub use fit::{CorneredStroke, SHARP_TURN_DEGREES, SHARP_TURN_REACH, sharp_turns, stroke_target};
pub use fit::{
    DEFAULT_MAX_PAIRS, DEFAULT_WORK_BUDGET, Fit, FitError, FitOptions, MAX_WORKING_DEPTH,
    MIN_WORKING_DEPTH, REGULARISATION, REMOVAL_TRIES, fit, working_depth,
};
pub use fit::{REFIT_MAX_LEVELS, RefitError, refit, refit_levels};
pub use glam::DVec2;
pub use incremental::{RefinedSpan, refine_update};
pub use naive::{NormalsMethod, initial_normals, naive_normals};
pub use normal_consistent::{ConsistentCurve, NormalConsistentFailure, normal_consistent_average};
pub use outline::bezier_outline_with;
pub use outline::{ArcSeg, Carrier, FLAT_BULGE};
pub use outline::{Biarc, arc_spline, biarc, merge_arcs, sample_segments, tangents};
pub use outline::{
    LimitReference, Outline, PathSeg, Primitives, REFERENCE_MAX_PAIRS, arc_outline_with,
    limit_reference, measure, outline,
};
pub use pnp::Pnp;
pub use polygon::Polygon;
pub use refine::{refine, refine_into, refine_visiting, refined_len};
pub use scheme::conic::{EdgeConic, EdgeConicError, EdgeRule, Fallback, ImplicitConic, edge_conic};
/// [`refined_len`] from a count of pairs alone, for the auto levels.
pub(crate) use scheme::smooth_len;
pub use scheme::{
    MAX_REFINED_PAIRS, RefineBuffers, Scheme, YangArc, YangConstruction, YangFailure,
    four_point_floor, yang_average, yang_edge_construction,
};
pub use segment::{SegmentFoot, segment_foot};
