//! Fitting: the fewest point-normal pairs whose refined curve stays within a
//! tolerance of a target curve given by samples.
//!
//!
//! Corners (samples where the target turns abruptly) cut it into open
//! pieces, each fitted as a smooth target (`corners.rs`).
//!
//! The problem, the noise, the fit at a fixed count, the search for the
//! count, the corners, the work budget and the decided degenerate targets
//! are in the docs of [`fit()`], which render
//! (this module is private; `geom::fit` is the public path).

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};
use thiserror::Error;

use crate::geom::analysis::{ChainTree, hausdorff_distance};
use std::sync::atomic::{AtomicBool, AtomicU64};

use crate::geom::{
    Corner, DVec2, GeomError, Pnp, Polygon, Scheme, SegmentFoot, refine, refine_update,
    refined_len, segment_foot,
};

mod corner_finder;
mod corners;
mod problem;
mod refit;
mod search;
mod stroke;
mod stroke_corners;
mod target;

pub use corner_finder::{
    CORNER_EXCESS_DEGREES, HOOK_TURN_DEGREES, MAX_REACH_FRACTION, MIN_REACH_STEPS,
    NOISE_REACH_FACTOR, TOLERANCE_REACH_FACTOR, corner_reach, corners_at_scale, stroke_noise,
    trim_hooks,
};
pub use refit::{REFIT_MAX_LEVELS, RefitError, refit, refit_levels};
pub use stroke::{
    CLOSE_MIN_LENGTH_FACTOR, StrokeError, StrokeOptions, StrokePolygon, StrokeSamples,
    TANGENT_REACH, polygon_from_stroke, stroke_samples,
};
pub use stroke_corners::{
    CorneredStroke, SHARP_TURN_DEGREES, SHARP_TURN_REACH, sharp_turns, stroke_target,
};
pub use target::working_depth;

use problem::*;
use search::*;
use target::*;

/// The least working depth `L` (see [`working_depth`]).
pub const MIN_WORKING_DEPTH: u32 = 5;

/// The greatest working depth `L` (see [`working_depth`]).
pub const MAX_WORKING_DEPTH: u32 = 6;

/// The default of [`FitOptions::max_pairs`].
pub const DEFAULT_MAX_PAIRS: usize = 64;

/// The weight `λ` of the residual `λ (x_j − x_j⁰)` that ties each unknown
/// to its start, in units of the normalised target (diagonal 1): small
/// enough to move the optimum by far less than any tolerance.
pub const REGULARISATION: f64 = 1e-4;

/// The weight of the normal-deviation residuals, as a multiple of the
/// normalised tolerance (see [`fit()`]).
pub const DEVIATION_WEIGHT: f64 = 10.0;

/// How many of the best-scored pairs the removal step refits before it
/// gives up (see [`fit()`], step 3).
pub const REMOVAL_TRIES: usize = 2;

/// How many normal-deviation residuals each control edge gets, about (see
/// `deviation_stride`).
const DEVIATIONS_PER_EDGE: usize = 8;

/// The solver's `ftol`: it stops once a step lowers the sum of squares by
/// less than this fraction (and predicts no more). A millionth moves the
/// distance by far less than any tolerance; the `1e-10` this was first
/// took several more evaluations a fit for digits that the distance did
/// not show.
const SOLVER_FTOL: f64 = 1e-6;

/// The forward-difference step of the Jacobian's columns, in normalised
/// units (points) and radians (angles).
const DIFF_STEP: f64 = 1e-7;

/// The residual given to every sample when the scheme fails on the unknowns
/// tried (opposite normals met): far above any distance in the normalised
/// target, so that the solver refuses the step.
const PENALTY: f64 = 10.0;

/// The solver's evaluations per unknown (and one), in the final polish.
const PATIENCE: usize = 5;

/// The solver's evaluations per unknown (and one), at the counts the search
/// passes through (see [`fit()`]).
const CLIMB_PATIENCE: usize = 1;

/// The most target samples the residuals read at the counts the search
/// passes through: every `⌈N/200⌉`-th sample (and an open target's last).
const CLIMB_SAMPLES: usize = 200;

/// The most target samples the residuals of the full fits (the polish, and
/// a climbing fit near `ε`) read: every `⌈N/2000⌉`-th sample (and an open
/// target's last); the distance is measured on every sample all the same.
const POLISH_SAMPLES: usize = 2000;

/// A climbing fit within this multiple of `ε` that misses it is polished
/// with full patience on every sample before the search moves on.
const NEAR: f64 = 2.0;

/// The most pairs a fit gives each distinct sample of its target: two, so
/// that a sparse target (a fast stroke of a few dozen samples) may get
/// pairs between its samples, where its polyline bends.
const PAIRS_PER_SAMPLE: usize = 2;

/// The turning, radians, that each pair beyond the least count is given by
/// the start count (see `start_count`): 60°.
const TURN_PER_PAIR: f64 = std::f64::consts::FRAC_PI_3;

/// The default of [`FitOptions::work_budget`]: 2·10⁷ units, sized so that a
/// fit of 10,000 samples ends within about a second in a release build on
/// this project's machines (see [`FitOptions::work_budget`]).
pub const DEFAULT_WORK_BUDGET: u64 = 20_000_000;

/// What [`fit`] is asked for.
///
/// `'a` is the lifetime of the borrowed corner list, cancel flag and
/// progress counter; [`FitOptions::new`] borrows nothing.
#[derive(Debug, Clone, Copy)]
pub struct FitOptions<'a> {
    /// The scheme whose curve must follow the target.
    pub scheme: Scheme,
    /// Whether the target is a closed curve (its last sample joins its
    /// first).
    pub closed: bool,
    /// The tolerance `ε` of the two-sided distance, in the target's units
    /// (to the target smoothed at its noise, see [`fit()`]).
    pub tolerance: f64,
    /// The most pairs the search tries (at least 2 open, 3 closed; never
    /// more than twice the target's distinct samples).
    pub max_pairs: usize,
    /// The corner samples: indices into the samples where the target turns
    /// abruptly, any order (see [`fit()`], "Corners"). Empty: one smooth
    /// curve.
    pub corners: &'a [usize],
    /// The target's noise `σ` in its units when the caller knows it
    /// (`Some(0.0)`: exact samples, never smoothed); `None` (the default)
    /// estimates it (see [`fit()`], "Noise").
    pub noise: Option<f64>,
    /// The work the fit may spend, in units of one refined pair or target
    /// sample processed (a refine, a foot search, a Jacobian column's
    /// rewritten span, a distance measure each count theirs). Once spent,
    /// the solver stops between rounds and the search returns the best fit
    /// so far with [`Fit::budget_reached`] set. A count, not a clock, so that
    /// the same input gives the same answer on any machine and under any
    /// load; [`DEFAULT_WORK_BUDGET`] is sized to end within about a second
    /// for 10,000 samples.
    pub work_budget: u64,
    /// Set from another thread to stop the fit: it is read between solver
    /// rounds, and the fit then returns [`FitError::Cancelled`] (within a
    /// solver round of the flag being set: a few milliseconds).
    pub cancel: Option<&'a AtomicBool>,
    /// The work units spent so far, stored as the fit goes (from 0): the
    /// fit's progress is at most `progress / work_budget`, and it ends
    /// sooner when the tolerance is met.
    pub progress: Option<&'a AtomicU64>,
}

impl<'a> FitOptions<'a> {
    /// Options for `scheme` and tolerance `tolerance`, with
    /// [`DEFAULT_MAX_PAIRS`], no corners, the noise estimated,
    /// [`DEFAULT_WORK_BUDGET`], no cancel flag and no progress counter.
    #[must_use]
    pub fn new(scheme: Scheme, closed: bool, tolerance: f64) -> Self {
        Self {
            scheme,
            closed,
            tolerance,
            max_pairs: DEFAULT_MAX_PAIRS,
            corners: &[],
            noise: None,
            work_budget: DEFAULT_WORK_BUDGET,
            cancel: None,
            progress: None,
        }
    }

    /// These options with the corner samples `corners`.
    #[must_use]
    pub fn with_corners(self, corners: &'a [usize]) -> Self {
        Self { corners, ..self }
    }
}

/// A fitted control polygon.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The control pairs, with unit normals, in the target's units and
    /// order (at a corner, the incoming normal).
    pub pnps: Vec<Pnp>,
    /// Whether the polygon is closed (as the target, except a closed
    /// target whose samples all lie on one line, see [`fit()`]).
    pub closed: bool,
    /// The corners of the polygon, sorted by index, one per corner sample
    /// (empty without corner samples).
    pub corners: Vec<Corner>,
    /// The scheme it was fitted for.
    pub scheme: Scheme,
    /// The working depth the curve was fitted and measured at
    /// ([`working_depth`]; with corners the largest of the pieces').
    pub levels: u32,
    /// The two-sided (Hausdorff) distance between the curve refined
    /// `levels` times and the followed target (the target polyline,
    /// smoothed at its noise when noise was found; see [`fit()`]), in the
    /// target's units (measured to within `tolerance / 400`, never above
    /// the true value; with corners the largest of the pieces').
    pub distance: f64,
    /// The noise `σ` found in the target (or given in
    /// [`FitOptions::noise`]), in the target's units: 0 for exact samples.
    pub noise: f64,
    /// The tolerance asked for.
    pub tolerance: f64,
    /// Whether [`FitOptions::work_budget`] ran out: the fit is the best
    /// found by then, and a fit with more work might have fewer pairs or
    /// meet the tolerance.
    pub budget_reached: bool,
}

impl Fit {
    /// Whether the distance is within the tolerance.
    #[must_use]
    pub fn meets_tolerance(&self) -> bool {
        self.distance <= self.tolerance
    }
}

/// Why a target cannot be fitted (see [`fit()`]'s degenerate targets).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FitError {
    /// Fewer than two samples: no curve to follow.
    #[error("the target has {count} sample(s); fitting needs at least two distinct ones")]
    TooFewSamples {
        /// How many samples there were.
        count: usize,
    },
    /// Two or more samples, all at one point.
    #[error("all {count} samples of the target lie on one point")]
    OnePoint {
        /// How many samples there were.
        count: usize,
    },
    /// A coordinate of a sample is NaN or infinite.
    #[error("target sample {index} is not finite")]
    NonFinite {
        /// The offending sample.
        index: usize,
    },
    /// The tolerance is zero, negative, NaN or infinite.
    #[error("the fit tolerance must be a positive finite number, not {tolerance}")]
    BadTolerance {
        /// The tolerance given.
        tolerance: f64,
    },
    /// The scheme cannot refine any polygon (`m = 0`), or refused every
    /// polygon the search tried.
    #[error("the scheme cannot refine the fit's polygons: {0}")]
    Scheme(GeomError),
    /// A corner index past the last sample.
    #[error("corner sample {index} is out of range (the target has {len} samples)")]
    CornerOutOfRange {
        /// The corner index given.
        index: usize,
        /// How many samples the target has.
        len: usize,
    },
    /// A corner index given more than once.
    #[error("corner sample {index} is given twice")]
    CornerTwice {
        /// The repeated index.
        index: usize,
    },
    /// A corner at an end of an open target, which is an end already.
    #[error("corner sample {index} is an end of the open target, not a corner")]
    CornerAtEnd {
        /// The corner index given.
        index: usize,
    },
    /// One piece between corners cannot be fitted.
    #[error("the piece from sample {start} to sample {end}: {source}")]
    Piece {
        /// The piece's first sample.
        start: usize,
        /// The piece's last sample.
        end: usize,
        /// Why the piece cannot be fitted.
        #[source]
        source: Box<FitError>,
    },
    /// [`FitOptions::cancel`] was set.
    #[error("the fit was cancelled")]
    Cancelled,
}

/// Fits the fewest pairs whose curve under `options.scheme`, refined
/// to the working depth ([`working_depth`]), stays within `options.tolerance`
/// of the polyline through `samples`, smoothed at its noise; with corners
/// at `options.corners`, piece by piece.
///
/// # The problem
///
/// The target is a polyline `T` through samples `t_0 … t_{N−1}` (closed or
/// open), a scheme `S` and a tolerance `ε` in the target's units. The answer
/// is a control polygon `P_0 … P_{n−1}`, `P_i = (p_i, n_i)`, whose curve
/// `C = S^L(P)` at the **working depth** `L` ([`working_depth`])
/// satisfies
///
/// ```text
/// d_H(C, T̃) = max( sup_{x∈C} d(x, T̃), sup_{y∈T̃} d(y, C) ) ≤ ε
/// ```
///
/// with `n` as small as the search below finds, where `T̃` is `T` smoothed
/// at its noise (below; `T̃ = T` for a target without noise). [`Fit::levels`]
/// is `L`, so the curve measured is the one a drawing with those levels
/// shows; [`Fit::distance`] is `d_H(C, T̃)` and [`Fit::noise`] the noise
/// found. Samples need no normals.
///
/// # Noise
///
/// A drawn or digitised target has noise: jitter, whole-pixel positions. A
/// tolerance below it would be met only by a curve that follows the noise,
/// pair after pair. So the fit first **estimates** the noise: at each
/// sample `t_k` the offset `r_k`, across the chord `t_{k+3} − t_{k−3}`, of
/// `t_k` from the quadratic through its seven neighbours (Savitzky–Golay
/// weights `(−2, 3, 6, 7, 6, 3, −2)/21`, so that `Var r_k = (2/3) σ²` for
/// white noise of deviation `σ` on each coordinate, and a smooth curve
/// leaves only its fourth-order term); the estimate is
///
/// ```text
/// σ = median_k |r_k| / (0.6745 √(2/3))
/// ```
///
/// (robust: a corner moves only the few residuals next to it). A target of
/// fewer than 16 distinct samples is taken as noise-free, and
/// [`FitOptions::noise`] overrides the estimate. Then it **smooths** the
/// samples out at the tolerance's scale: each sample is replaced by the
/// value at its arc length of the quadratic fitted to its neighbours under
/// Gaussian weights of deviation `h_k` (arc length of the samples averaged
/// over five, so that jitter does not inflate it), with
///
/// ```text
/// h   = (8 σ / ε)² Δ / 2,  at most Λ/16 (Δ the mean spacing, Λ the length)
/// h_k = min(h, (ε ρ_k³)^¼)
/// ```
///
/// `h` averages about `(8σ/ε)²` samples, which brings the noise to about
/// `ε/8`; `ρ_k`, the least radius of curvature within `h` of the sample on
/// the target smoothed at `h`, lowers it where the target bends, so that
/// the smoothing (which moves a circle of radius `ρ` by about `h⁴/8ρ³`)
/// does not move the target by more than `ε/8` either. When `h` is under
/// one spacing nothing is smoothed. The tolerance is thus **the distance to
/// the target smoothed at its noise**: pairs go to the shape, never to the
/// noise measured.
///
/// A target of fewer than 128 samples gets points added along its edges
/// (the polyline is the same), so that the fit holds the curve between its
/// samples, and a fit may have up to two pairs per distinct sample (pairs
/// between them, where the polyline bends).
///
/// # The fit at a fixed count
///
/// The unknowns are the points `p_i` and the normal angles `φ_i`
/// (`n_i = (cos φ_i, sin φ_i)`); an open target keeps `p_0 = t_0` and
/// `p_{n−1} = t_{N−1}` (every scheme here interpolates the end points of an
/// open polygon), and a scheme whose points do not read the normals
/// ([`SchemeInfo::reads_normals`](super::SchemeInfo::reads_normals)) has no
/// angle unknowns (its normals are the target's, see below). The residuals,
/// one per target sample, are signed foot-point distances:
///
/// ```text
/// c_k   = the point of C nearest to t_k, on segment j_k at parameter u_k
/// g_k   = (t_k − c_k)/|t_k − c_k|      (the segment's left normal ν_k if t_k = c_k)
/// r_k   = sign(g_k · ν_k) |t_k − c_k|
/// ∂r_k  = −sign(g_k · ν_k) g_k · ((1 − u_k) ∂q_{j_k} + u_k ∂q_{j_k + 1})
/// ```
///
/// (the derivative holds the foot fixed, which is exact to first order
/// since `t_k − c_k` is normal to the curve there); then one residual per
/// `s`-th refined pair `q_j` (`j = 0, s, 2s, …`, `s = 2^L / 8`: about 8
/// a control edge, see `deviation_stride`), `w (n_j · t_j)` with `t_j`
/// the unit chord of its neighbours, the sine of its normal's deviation
/// from the polyline's normal, weighted by
/// `w = DEVIATION_WEIGHT · ε · √(N/M′)` (`M′` such rows, so that
/// their sum of squares does not depend on `s`): without it the points
/// alone carry the fit and the normals drift to nearly parallel (a
/// B-spline-like polygon whose refined normals miss the curve's by tens of
/// degrees); plus one tiny Tikhonov
/// residual `λ (x_j − x_j⁰)`, `λ` = [`REGULARISATION`], per unknown, which
/// keeps the problem determined when the target has few samples. They are
/// minimised in the least-squares sense by Levenberg–Marquardt (the
/// `levenberg-marquardt` crate, MINPACK's trust-region algorithm on
/// nalgebra).
///
/// **The Jacobian is local.** A control pair moves only the refined pairs in
/// its support: each column `∂q/∂x_j` is a forward difference whose
/// perturbed curve comes from [`refine_update`] (a window of the polygon,
/// not a full refine, once the polygon is longer than the window), and only
/// the residuals whose foot segment touches the rewritten span get an entry.
///
/// Everything runs on the target moved and scaled to a bounding-box diagonal
/// of 1 (every scheme here commutes with similarities), so that points and
/// angles have comparable sizes; the answer is scaled back, and its distance
/// measured again in the target's own units.
///
/// # The count
///
/// 1. **Start coarse**: `n₀` pairs (`start_count`: the least count, 3
///    closed and 2 open, plus one pair per 60° of the turning the target
///    has beyond what that count makes alone, measured on its
///    Ramer–Douglas–Peucker simplification at `ε`), placed at equal
///    steps of the measure `s/Λ + τ/Θ` along the target (arc length `s` of
///    total `Λ`, plus the turning `τ` of its smoothed tangent of total `Θ`;
///    arc length alone on a straight target), so that bends get more pairs
///    than straight runs. Each normal is the target's smoothed tangent
///    turned a quarter counter-clockwise (left of the target's direction:
///    inward on a counter-clockwise loop). The tangent at `t_k` is the
///    central difference `t_{k+w} − t_{k−w}` over `w = clamp(N/50, 1, 8)`
///    samples, which averages the noise of a digitised or drawn curve.
/// 2. **Insert** where the error is largest: at the target sample farthest
///    from `C`, or, when `C` runs farther from `T` than any sample from `C`,
///    at the sample nearest to the worst point of `C`; the new pair goes
///    between the pairs whose samples bracket it, and everything is fitted
///    again from there. When that misses `ε` (the solver may settle in a
///    poor local minimum from there), a fresh start of step 1's placement
///    at the same count is fitted too, and the better of the two goes on.
/// 3. **Stop** at the first count that meets `ε`, then **remove**: each pair
///    but an open polygon's ends is scored by the distance without it (no
///    refit), and the best [`REMOVAL_TRIES`] are refitted in turn; one that
///    still meets `ε` is dropped, and the step repeats.
/// 4. **Polish**: the answer is fitted once more with full patience
///    (`PATIENCE`) on every sample (every `⌈N/2000⌉`-th beyond 2,000
///    samples, `POLISH_SAMPLES`), and kept when it comes no farther.
///
/// The fits of steps 1–3 are cheap ones: their residuals read at most
/// `CLIMB_SAMPLES` of the samples (every `⌈N/200⌉`-th), the solver
/// gets `CLIMB_PATIENCE`, and from `2 n₀` pairs on they refine one level
/// less than the working depth (`Search::climb_levels`: still the
/// `n₀ · 2^L` refined edges the depth gives the least count); each is measured against every
/// sample at the working depth, and one that misses `ε` by less than
/// `NEAR``·ε` is fitted again in full before the search decides on it,
/// so that the cheap fit does not cost a pair (step 2's fresh start only
/// when its cheap fit comes closer than the insertion's). Every solve
/// stops once a step gains less than `SOLVER_FTOL` of the sum of
/// squares.
///
/// When [`FitOptions::max_pairs`] pairs do not meet `ε`, the best fit found
/// comes back with [`Fit::meets_tolerance`] false.
///
/// # Corners
///
/// With corner samples ([`FitOptions::corners`]),
/// Given target samples `t₀ … t_{N−1}` and corner samples
/// `k₀ < k₁ < … < k_{c−1}` (indices into the samples, any order on input),
/// [`fit`] cuts the target into **open pieces** the way
/// [`refine`](crate::geom::refine) cuts a polygon with corners:
///
/// * **open** target: `t₀ … t_{k₀}`, `t_{k₀} … t_{k₁}`, …,
///   `t_{k_{c−1}} … t_{N−1}`;
/// * **closed** target: `t_{k₀} … t_{k₁}`, …, `t_{k_{c−1}} … t_{k₀}`,
///   running on through sample 0 where they wrap (one corner: one piece round
///   the whole loop, from the corner back to it).
///
/// Each piece is fitted open as above (with the noise of the whole target) and the curve's
/// scheme and tolerance, except a **straight piece** — one whose every
/// sample lies within the tolerance of the chord `t_a t_b` between its end
/// samples (`t_a ≠ t_b`) — which becomes the chord itself: the two pairs
/// `(t_a, ν)`, `(t_b, ν)` with `ν = R(90°)(t_b − t_a)/|t_b − t_a|`, left of
/// the drawing direction as the fit puts its normals. Every
/// scheme refines two pairs with one normal perpendicular to their chord to
/// points of the chord, so such a side comes out straight, and its distance
/// to the piece's polyline is exactly the largest sample distance to the
/// chord (the polyline runs from `t_a` to `t_b`, so its projection covers
/// the chord).
///
/// The pieces are assembled into one polygon: each piece's end points are
/// set to its end samples **exactly** (the fit keeps them up to rounding),
/// each corner's point is stored once, its pair's normal is the **incoming**
/// piece's last normal, and its [`Corner::out`] the **outgoing** piece's
/// first normal. A closed polygon starts at the first corner, `k₀`. The
/// distance is the largest of the pieces' distances (the polylines of the
/// pieces make up the target's), and [`Fit::levels`] the largest of their
/// working depths.
///
/// # Work, cancel and progress
///
/// The fit counts its work in units (one refined pair or target sample
/// processed; see [`FitOptions::work_budget`]). Between solver rounds,
/// and between the search's steps, it stops when the budget is spent —
/// returning the best fit found so far with [`Fit::budget_reached`] — or
/// when [`FitOptions::cancel`] is set — returning [`FitError::Cancelled`].
/// [`FitOptions::progress`] receives the units spent. A budget of work, not
/// of time, keeps the answer the same on every machine and under any load;
/// [`DEFAULT_WORK_BUDGET`] is sized so that a fit of 10,000 samples ends
/// within about a second in a release build.
///
/// # Degenerate targets
///
/// A target is refused only when it cannot be a curve: fewer than two
/// samples ([`FitError::TooFewSamples`]); samples all on one point
/// ([`FitError::OnePoint`]); a NaN or infinite coordinate
/// ([`FitError::NonFinite`]). The options can be refused: a tolerance that
/// is not a positive finite number ([`FitError::BadTolerance`]), a scheme
/// that cannot refine (`m = 0`, [`FitError::Scheme`]), a corner index past
/// the last sample ([`FitError::CornerOutOfRange`]), given twice
/// ([`FitError::CornerTwice`]) or at an end of an open target
/// ([`FitError::CornerAtEnd`]); a piece between corners that is itself
/// degenerate is [`FitError::Piece`], naming its first and last sample.
///
/// Everything else is the fit's to solve:
///
/// * repeated consecutive samples (whole-pixel pointer positions repeat)
///   are dropped, and a closed target's last sample when it repeats the
///   first;
/// * a target that goes back over its own path (a pen reversing at a
///   star's tip) is fitted as any other: where two neighbouring pairs of a
///   polygon the search tries have opposite normals, which no circle
///   average joins, the later normal is turned to 150° from the one before
///   it (towards the side the polygon turns), and a polygon the scheme
///   still refuses is passed by with an infinite distance;
/// * a straight open target whose samples all lie between its ends gets
///   two pairs at its ends with parallel normals (left of the chord),
///   whose curve is the segment, exactly; a **closed** target whose
///   samples all lie on one line gets the two pairs at its extreme samples,
///   and comes back open ([`Fit::closed`] false): a closed polyline on one
///   line covers that segment twice, and no loop is closer to it.
///
/// [`FitError::Scheme`] remains for a scheme that refuses every polygon
/// the search tries.
///
/// ```
/// use pnp_sketch::geom::{fit, DVec2, FitOptions, Scheme};
/// // A quarter of a circle of radius 2, sampled: two pairs make it.
/// let arc: Vec<DVec2> = (0..=50)
///     .map(|k| 2.0 * DVec2::from_angle(f64::from(k) / 50.0 * std::f64::consts::FRAC_PI_2))
///     .collect();
/// let done = fit(&arc, FitOptions::new(Scheme::mlr(3), false, 1e-3))?;
/// assert_eq!(done.pnps.len(), 2);
/// assert!(done.meets_tolerance());
/// # Ok::<(), pnp_sketch::geom::FitError>(())
/// ```
///
/// With corners: an "L", two straight sides meeting at sample 10.
///
/// ```
/// use pnp_sketch::geom::{fit, DVec2, FitOptions, Scheme};
/// let l: Vec<DVec2> = (0..=20)
///     .map(|k| if k <= 10 { DVec2::new(0.0, f64::from(10 - k)) } else { DVec2::new(f64::from(k - 10), 0.0) })
///     .collect();
/// let done = fit(&l, FitOptions::new(Scheme::mlr(3), false, 1e-3).with_corners(&[10]))?;
/// assert_eq!(done.pnps.len(), 3);
/// assert_eq!(done.pnps[1].p, DVec2::ZERO);
/// assert_eq!(done.corners[0].index, 1);
/// # Ok::<(), pnp_sketch::geom::FitError>(())
/// ```
///
/// # Errors
/// A [`FitError`] for a degenerate target, tolerance or corner list, a
/// scheme that cannot refine, or a cancel.
pub fn fit(samples: &[DVec2], options: FitOptions<'_>) -> Result<Fit, FitError> {
    let tolerance = options.tolerance;
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(FitError::BadTolerance { tolerance });
    }
    if options.scheme.degree() == Some(0) {
        return Err(FitError::Scheme(GeomError::InvalidDegree));
    }
    let work = Work::new(&options);
    let mut done = if options.corners.is_empty() {
        fit_smooth(samples, options, options.noise, &work)?
    } else {
        corners::fit_pieces(samples, options, &work)?
    };
    if work.cancelled() {
        return Err(FitError::Cancelled);
    }
    done.budget_reached = work.spent();
    Ok(done)
}

/// [`fit`] of one smooth curve (no corners), with the noise `noise`
/// (estimated when `None`), spending `work`.
fn fit_smooth(
    samples: &[DVec2],
    options: FitOptions<'_>,
    noise: Option<f64>,
    work: &Work<'_>,
) -> Result<Fit, FitError> {
    let tolerance = options.tolerance;
    let target = target(samples, options.closed, tolerance, noise)?;
    if target.straight
        && let Some(done) = straight_fit(&target, options)
    {
        return Ok(done);
    }
    let min_pairs = if target.closed { 3 } else { 2 };
    let max_pairs = options
        .max_pairs
        .max(min_pairs)
        .min((PAIRS_PER_SAMPLE * target.followed.len()).max(min_pairs));
    let start_pairs = min_pairs.min(target.points.len());
    let climb = climb_target(&target);
    let polish = thin_target(&target, POLISH_SAMPLES);
    let search = Search {
        target: &target,
        work,
        climb: &climb,
        polish: &polish,
        options,
        levels: working_depth(
            target.length,
            target.turning,
            tolerance / target.scale,
            start_pairs,
        ),
        start_pairs,
    };
    let first = start_count(&target, tolerance / target.scale, start_pairs, max_pairs);
    let (mut poly, mut distance) = search.solve_climb(search.start(first), f64::INFINITY)?;
    let mut best = (poly.clone(), distance);
    while distance > tolerance && poly.pnps.len() < max_pairs && !work.out() {
        let count = poly.pnps.len() + 1;
        let mut next: Option<(Candidate, f64)> = None;
        if let Some(inserted) = search.insert(&poly) {
            next = Some(search.solve_climb(inserted, f64::INFINITY)?);
        }
        // Where the insertion left the solver in a poor minimum, a fresh
        // start at this count (step 1's placement) may do better; it is
        // refitted in full only when its cheap fit already beats the
        // insertion's (refitted) one.
        if next.as_ref().is_none_or(|(_, d)| *d > tolerance)
            && count <= target.points.len()
            && !work.out()
        {
            let bar = next.as_ref().map_or(f64::INFINITY, |(_, d)| *d);
            let (fresh, d) = search.solve_climb(search.start(count), bar)?;
            if next.as_ref().is_none_or(|(_, best)| d < *best) {
                next = Some((fresh, d));
            }
        }
        let Some((fitted, d)) = next else {
            break;
        };
        poly = fitted;
        distance = d;
        if distance < best.1 {
            best = (poly.clone(), distance);
        }
    }
    let (mut poly, mut distance) = if distance <= tolerance {
        (poly, distance)
    } else {
        best
    };
    if !distance.is_finite() {
        // Every polygon tried was refused by the scheme.
        let err = refine(
            Polygon::new(&poly.pnps, target.closed),
            options.scheme,
            search.levels,
        )
        .err()
        .unwrap_or(GeomError::NonFinite { index: 0 });
        return Err(FitError::Scheme(err));
    }
    if distance <= tolerance {
        while !work.out()
            && let Some((fewer, d)) = search.remove_one(&poly)?
        {
            poly = fewer;
            distance = d;
        }
    }
    // The final polish: full patience on every sample, kept when it is
    // no farther (it starts from the answer, so it rarely is).
    if !work.out() {
        let polished = search.solve(poly.clone())?;
        let d = search.measure(&polished.pnps);
        if d <= distance {
            (poly, distance) = (polished, d);
        }
    }
    let pnps = poly
        .pnps
        .iter()
        .map(|q| Pnp {
            p: target.to_target(q.p),
            n: q.n,
        })
        .collect();
    Ok(Fit {
        pnps,
        closed: target.closed,
        corners: Vec::new(),
        scheme: options.scheme,
        levels: search.levels,
        distance,
        noise: target.noise,
        tolerance,
        budget_reached: false,
    })
}

/// The fit of a target whose samples all lie on one line: two pairs with
/// the normal left of the line, whose curve is the segment between them.
/// An open target's are its ends, when every sample lies between them
/// (`None` otherwise: the pen went back along the line, and the search
/// fits it); a closed target's are its extreme samples, and the fit is
/// open (a closed polyline on one line covers that segment twice, and no
/// loop is closer to it).
fn straight_fit(target: &Target, options: FitOptions<'_>) -> Option<Fit> {
    let pts = &target.followed;
    let a = pts[0];
    let far = pts
        .iter()
        .copied()
        .max_by(|p, q| p.distance_squared(a).total_cmp(&q.distance_squared(a)))
        .unwrap_or(a);
    let dir = (far - a).normalize_or(DVec2::X);
    let along = |p: DVec2| (p - a).dot(dir);
    let (lo, hi) = pts.iter().fold((a, a), |(lo, hi), &p| {
        (
            if along(p) < along(lo) { p } else { lo },
            if along(p) > along(hi) { p } else { hi },
        )
    });
    let (first, last) = if target.closed {
        (lo, hi)
    } else {
        let (first, last) = (pts[0], pts[pts.len() - 1]);
        let (s0, s1) = (along(first).min(along(last)), along(first).max(along(last)));
        if along(lo) < s0 || along(hi) > s1 {
            return None;
        }
        (first, last)
    };
    let n = (last - first).perp().normalize_or(dir.perp());
    let ends = [Pnp { p: first, n }, Pnp { p: last, n }];
    let distance = pts
        .iter()
        .map(|&p| crate::geom::analysis::point_segment_distance(p, first, last))
        .fold(0.0, f64::max);
    let levels = working_depth(target.length, 0.0, 1.0, 2);
    Some(Fit {
        pnps: ends.to_vec(),
        closed: false,
        corners: Vec::new(),
        scheme: options.scheme,
        levels,
        distance,
        noise: target.noise,
        tolerance: options.tolerance,
        budget_reached: false,
    })
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::geom::Polygon;

    /// A wavy closed or open target of 400 samples.
    fn wavy(closed: bool) -> Target {
        let samples: Vec<DVec2> = (0..400)
            .map(|k| {
                let t = f64::from(k) / 400.0 * if closed { std::f64::consts::TAU } else { 5.0 };
                (2.0 + 0.3 * (3.0 * t).sin()) * DVec2::from_angle(t)
            })
            .collect();
        target(&samples, closed, 1.0, Some(0.0)).unwrap()
    }

    /// The Jacobian built from `refine_update` windows equals, column by
    /// column, the difference quotient of the residuals themselves (each
    /// from a full refine and fresh feet), for a polygon longer than the
    /// update's window, open and closed, with and without angle unknowns.
    #[test]
    fn the_local_jacobian_is_the_difference_quotient_of_the_residuals() {
        for closed in [true, false] {
            let t = wavy(closed);
            let work = Work::new(&FitOptions::new(Scheme::m4pt(), closed, 1.0));
            for scheme in [Scheme::mlr(3), Scheme::m4pt(), Scheme::Llr { m: 2 }] {
                let search = Search {
                    target: &t,
                    work: &work,
                    climb: &t,
                    polish: &t,
                    options: FitOptions::new(scheme, closed, 0.01),
                    levels: 5,
                    start_pairs: 3,
                };
                let start = search.start(14);
                let problem = Problem::new(&t, &work, scheme, 5, 0.01, start.pnps).unwrap();
                let jac = problem.jacobian().unwrap();
                let r0 = problem.residuals().unwrap();
                let x = problem.params();
                let mut moved =
                    Problem::new(&t, &work, scheme, 5, 0.01, problem.pnps.clone()).unwrap();
                let mut nonzero = 0;
                for j in 0..x.len() {
                    let h = 1e-6;
                    let mut xh = x.clone();
                    xh[j] += h;
                    moved.set_params(&xh);
                    let rh = moved.residuals().unwrap();
                    for k in 0..t.points.len() {
                        // At a refined vertex (a control point of an
                        // interpolating scheme sits on its sample) the
                        // distance has a kink: no derivative to compare.
                        let u = problem.feet[k].u;
                        if u <= 1e-6 || u >= 1.0 - 1e-6 {
                            continue;
                        }
                        let quotient = (rh[k] - r0[k]) / h;
                        assert!(
                            (jac[(k, j)] - quotient).abs() <= 1e-3 * (1.0 + quotient.abs()),
                            "{scheme} closed={closed} column {j} sample {k}: {} vs {quotient}",
                            jac[(k, j)]
                        );
                        if quotient.abs() > 1e-3 {
                            nonzero += 1;
                        }
                    }
                    // The normal-deviation rows, which read the refined
                    // normals and their neighbours' points.
                    let samples = t.points.len();
                    for q in samples..samples + problem.deviation_rows() {
                        let quotient = (rh[q] - r0[q]) / h;
                        assert!(
                            (jac[(q, j)] - quotient).abs() <= 1e-3 * (1e-3 + quotient.abs()),
                            "{scheme} closed={closed} column {j} deviation {q}: {} vs {quotient}",
                            jac[(q, j)]
                        );
                    }
                }
                // Each column has entries only near its pair: far fewer
                // than a full column each.
                assert!(
                    nonzero > 0 && nonzero < x.len() * t.points.len() / 2,
                    "{nonzero}"
                );
            }
        }
    }

    /// A deterministic jitter in `[−1, 1]` (a hash of `k`).
    fn jitter(k: usize) -> f64 {
        let mut x = (k as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ 0x5851_f42d_4c95_7f2d;
        x ^= x >> 29;
        x = x.wrapping_mul(0xbf58_476d_1ce4_e5b9);
        x ^= x >> 32;
        (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// The closed stroke of `benches/fit.rs`: 1,000 samples round a circle
    /// of radius 150 px, ±0.5 px of jitter.
    fn bench_circle() -> Vec<DVec2> {
        (0..1000)
            .map(|k| {
                let t = k as f64 / 1000.0 * std::f64::consts::TAU;
                (150.0 + 0.5 * jitter(k)) * DVec2::from_angle(t)
            })
            .collect()
    }

    /// The open stroke of `benches/fit.rs`: 1,000 samples along one and a
    /// half waves of amplitude 60 px over 600 px, ±0.5 px of jitter.
    fn bench_wave() -> Vec<DVec2> {
        (0..1000)
            .map(|k| {
                let x = 600.0 * k as f64 / 999.0;
                DVec2::new(
                    x,
                    60.0 * (x / 600.0 * 3.0 * std::f64::consts::PI).sin() + 0.5 * jitter(k),
                )
            })
            .collect()
    }

    /// The start count reads the turning that stands out of the tolerance,
    /// not the wobble: on 1,000 jittered samples (±0.5 px) a circle of
    /// radius 150 px starts at 3 pairs, and one and a half waves of
    /// amplitude 60 px over 600 px, which turn by `3 · 2 · atan(0.3π)`
    /// ≈ 259°, start at `1 + ⌊259/60⌋ = 5`; a straight stroke at 2. The
    /// smoothed tangents of the same samples turn by far more (which would
    /// start at dozens).
    #[test]
    fn the_start_count_follows_the_turning_beyond_the_noise() {
        let tolerance = 1.5;
        let circle = bench_circle();
        let wave = bench_wave();
        let line: Vec<DVec2> = (0..1000)
            .map(|k| DVec2::new(k as f64 * 0.6, 0.5 * jitter(k)))
            .collect();
        for (samples, closed, min, want) in [
            (&circle, true, 3, 3),
            (&wave, false, 2, 5),
            (&line, false, 2, 2),
        ] {
            let t = target(samples, closed, tolerance, Some(0.0)).unwrap();
            let count = start_count(&t, tolerance / t.scale, min, 64);
            assert_eq!(count, want, "closed={closed}");
            assert!(t.turning > 4.0 * std::f64::consts::TAU, "{}", t.turning);
        }
        let wave = target(&wave, false, tolerance, Some(0.0)).unwrap();
        // Capped at the most pairs asked for.
        assert_eq!(start_count(&wave, tolerance / wave.scale, 2, 4), 4);
    }

    /// The deviation rows are about eight a control edge at any depth
    /// (one per refined pair below depth 3), and the climb refines one
    /// level less from twice the least count on: on a 14-pair closed
    /// polygon at depth 5 (`M = 14 · 32 = 448` refined pairs, stride 4)
    /// there are 112 deviation rows among `N + 112 + 42` residuals.
    #[test]
    fn deviations_are_read_eight_an_edge_and_the_climb_one_level_coarser() {
        assert_eq!([1, 2, 3, 4, 5, 6].map(deviation_stride), [1, 1, 1, 2, 4, 8]);
        let t = wavy(true);
        let work = Work::new(&FitOptions::new(Scheme::m4pt(), true, 1.0));
        let search = Search {
            target: &t,
            work: &work,
            climb: &t,
            polish: &t,
            options: FitOptions::new(Scheme::mlr(3), true, 0.01),
            levels: 5,
            start_pairs: 3,
        };
        assert_eq!(
            [3, 5, 6, 14].map(|count| search.climb_levels(count)),
            [5, 5, 4, 4]
        );
        let problem =
            Problem::new(&t, &work, Scheme::mlr(3), 5, 0.01, search.start(14).pnps).unwrap();
        assert_eq!(problem.refined_count(), 448);
        assert_eq!(problem.deviation_rows(), 112);
        let r = problem.residuals().unwrap();
        assert_eq!(r.len(), 400 + 112 + 42);
        // Row `i` is the deviation of refined pair `4 i`, recomputed here
        // from the refined polygon.
        let refined = refine(Polygon::new(&problem.pnps, true), Scheme::mlr(3), 5)
            .unwrap()
            .pnps;
        for i in [0, 1, 57, 111] {
            let q = 4 * i;
            let (a, b) = (refined[(q + 447) % 448].p, refined[(q + 1) % 448].p);
            let want = refined[q].n.dot((b - a).normalize());
            assert!(
                (r[400 + i] - problem.deviation_weight * want).abs() < 1e-12,
                "row {i}"
            );
        }
    }

    /// The two strokes of `benches/fit.rs` (1,000 samples, ±0.5 px of
    /// jitter, tolerance 1.5 px) keep the counts they had before the
    /// climb got cheaper: 3 pairs for the circle of radius 150 px, 8 for
    /// one and a half waves of amplitude 60 px over 600 px, each within
    /// the tolerance.
    #[test]
    fn the_bench_strokes_keep_their_counts() {
        let circle = bench_circle();
        let wave = bench_wave();
        for (samples, closed, pairs) in [(&circle, true, 3), (&wave, false, 8)] {
            let done = fit(samples, FitOptions::new(Scheme::mlr(3), closed, 1.5)).unwrap();
            assert!(done.pnps.len() <= pairs, "{}", done.pnps.len());
            assert!(done.meets_tolerance(), "{}", done.distance);
        }
    }

    /// The climb's target keeps every fifth of 1,000 samples, the open
    /// target's last one too, each with its own normal.
    #[test]
    fn the_climb_reads_every_fifth_sample_and_the_open_end() {
        for closed in [true, false] {
            let samples: Vec<DVec2> = (0..1000)
                .map(|k| DVec2::from_angle(k as f64 / 1000.0 * 5.0))
                .collect();
            let t = target(&samples, closed, 1.0, Some(0.0)).unwrap();
            let climb = climb_target(&t);
            let want = if closed { 200 } else { 201 };
            assert_eq!(climb.points.len(), want, "closed={closed}");
            assert_eq!(climb.points[1], t.points[5]);
            assert_eq!(climb.normals[199], t.normals[995]);
            if !closed {
                assert_eq!(climb.points[200], t.points[999]);
            }
        }
    }

    /// A target of a few samples and a tolerance no count meets: the search
    /// goes up to two pairs per sample (pairs between the samples too) and
    /// returns its best, without a panic.
    #[test]
    fn a_few_samples_and_a_tight_tolerance_end_at_two_pairs_per_sample() {
        let samples: Vec<DVec2> = (0..8)
            .map(|k| {
                let t = f64::from(k) / 8.0 * std::f64::consts::TAU;
                DVec2::new(3.0 * t.cos() + (3.0 * t).sin(), 2.0 * t.sin())
            })
            .collect();
        for closed in [true, false] {
            let done = fit(&samples, FitOptions::new(Scheme::mlr(3), closed, 1e-9)).unwrap();
            assert!(!done.meets_tolerance());
            assert!(done.pnps.len() <= 16);
            assert!(done.distance.is_finite());
        }
    }

    /// A new pair goes where the error is largest: on a straight open
    /// target of 201 samples with one bump (a Gaussian of height 0.2 at
    /// sample 150, x = 0.75), the two-pair chord's worst sample is the
    /// bump's top, and the inserted pair stands there, between the ends,
    /// with that sample's point and normal.
    #[test]
    fn a_pair_is_inserted_at_the_worst_sample() {
        let samples: Vec<DVec2> = (0..=200)
            .map(|k| {
                let x = f64::from(k) / 200.0;
                DVec2::new(x, 0.2 * (-((x - 0.75) / 0.05).powi(2)).exp())
            })
            .collect();
        let t = target(&samples, false, 1e-3, Some(0.0)).unwrap();
        let work = Work::new(&FitOptions::new(Scheme::mlr(3), false, 1e-3));
        let search = Search {
            target: &t,
            work: &work,
            climb: &t,
            polish: &t,
            options: FitOptions::new(Scheme::mlr(3), false, 1e-3),
            levels: 5,
            start_pairs: 2,
        };
        let chord = search.start(2);
        assert_eq!(chord.anchors, [0, 200]);
        let next = search.insert(&chord).unwrap();
        assert_eq!(next.anchors, [0, 150, 200]);
        assert_eq!(next.pnps[1].p, t.points[150]);
        assert_eq!(next.pnps[1].n, t.normals[150]);
    }

    /// A noise-free circle needs three pairs, on it with radial normals, up
    /// to the target polyline's own sagitta (`4·(1 − cos(π/200)) ≈ 5·10⁻⁴`),
    /// and a working depth deep enough that its chords do not count.
    #[test]
    fn a_circle_is_three_pairs_on_it() {
        let samples: Vec<DVec2> = (0..200)
            .map(|k| 4.0 * DVec2::from_angle(f64::from(k) / 200.0 * std::f64::consts::TAU))
            .collect();
        let done = fit(&samples, FitOptions::new(Scheme::mlr(3), true, 1e-3)).unwrap();
        assert_eq!(done.pnps.len(), 3);
        for q in &done.pnps {
            assert!((q.p.length() - 4.0).abs() < 1e-3, "{q:?}");
            assert!(q.n.perp_dot(-q.p.normalize()).abs() < 1e-3, "{q:?}");
            assert!(q.n.dot(-q.p.normalize()) > 0.0, "{q:?}");
        }
        assert!(done.meets_tolerance(), "{}", done.distance);
        assert!(done.levels > MIN_WORKING_DEPTH, "{}", done.levels);
    }
}
