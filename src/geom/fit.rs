//! Fitting: the fewest point-normal pairs whose refined curve stays within a
//! tolerance of a target curve given by samples.
//!
//!
//! Corners (samples where the target turns abruptly) are not treated apart:
//! the caller fits the pieces between them as open targets.
//!
//! The problem, the fit at a fixed count, the search for the count and the
//! decided degenerate targets are in the docs of [`fit()`], which render
//! (this module is private; `geom::fit` is the public path).

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};
use thiserror::Error;

use super::analysis::{ChainTree, hausdorff_distance};
use super::{DVec2, GeomError, Pnp, Scheme, refine, refine_update};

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

/// A climbing fit within this multiple of `ε` that misses it is polished
/// with full patience on every sample before the search moves on.
const NEAR: f64 = 2.0;

/// The turning, radians, that each pair beyond the least count is given by
/// the start count (see `start_count`): 60°.
const TURN_PER_PAIR: f64 = std::f64::consts::FRAC_PI_3;

/// What [`fit`] is asked for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// The scheme whose curve must follow the target.
    pub scheme: Scheme,
    /// Whether the target is a closed curve (its last sample joins its
    /// first).
    pub closed: bool,
    /// The tolerance `ε` of the two-sided distance, in the target's units.
    pub tolerance: f64,
    /// The most pairs the search tries (at least 2 open, 3 closed; never
    /// more than the target has distinct samples).
    pub max_pairs: usize,
}

impl FitOptions {
    /// Options for `scheme` and tolerance `tolerance`, with
    /// [`DEFAULT_MAX_PAIRS`].
    #[must_use]
    pub fn new(scheme: Scheme, closed: bool, tolerance: f64) -> Self {
        Self {
            scheme,
            closed,
            tolerance,
            max_pairs: DEFAULT_MAX_PAIRS,
        }
    }
}

/// A fitted control polygon.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The control pairs, with unit normals, in the target's units and
    /// order.
    pub pnps: Vec<Pnp>,
    /// Whether the polygon is closed (as the target).
    pub closed: bool,
    /// The scheme it was fitted for.
    pub scheme: Scheme,
    /// The working depth the curve was fitted and measured at
    /// ([`working_depth`]).
    pub levels: u32,
    /// The two-sided (Hausdorff) distance between the curve refined
    /// `levels` times and the target polyline, in the target's units
    /// (measured to within `tolerance / 400`, never above the true value).
    pub distance: f64,
    /// The tolerance asked for.
    pub tolerance: f64,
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
    /// A closed target whose samples all lie on one line.
    #[error("a closed target needs samples off one line (these all lie on one line)")]
    ClosedStraight,
    /// The scheme cannot refine the start (`m = 0`, or the target folds so
    /// that its first pairs have opposite normals).
    #[error("the scheme cannot refine the fit's first polygon: {0}")]
    Scheme(GeomError),
}

/// The target after the checks: its samples moved and scaled to a
/// bounding-box diagonal of 1, with their tangents.
struct Target {
    /// The samples, repeats dropped, normalised.
    points: Vec<DVec2>,
    closed: bool,
    /// The left normals of the smoothed tangents, per sample.
    normals: Vec<DVec2>,
    /// The polyline's length (normalised).
    length: f64,
    /// The total turning of the smoothed tangents, radians.
    turning: f64,
    /// The bounding box's centre, in the target's units.
    center: DVec2,
    /// The bounding box's diagonal, in the target's units.
    scale: f64,
}

impl Target {
    /// The point `p` of the normalised space in the target's units.
    fn to_target(&self, p: DVec2) -> DVec2 {
        self.center + p * self.scale
    }
}

/// Checks `samples` and builds the normalised [`Target`].
fn target(samples: &[DVec2], closed: bool) -> Result<Target, FitError> {
    if let Some(index) = samples.iter().position(|p| !p.is_finite()) {
        return Err(FitError::NonFinite { index });
    }
    if samples.len() < 2 {
        return Err(FitError::TooFewSamples {
            count: samples.len(),
        });
    }
    let mut points: Vec<DVec2> = Vec::with_capacity(samples.len());
    for &p in samples {
        if points.last() != Some(&p) {
            points.push(p);
        }
    }
    if closed {
        while points.len() > 1 && points.last() == points.first() {
            points.pop();
        }
    }
    if points.len() < 2 {
        return Err(FitError::OnePoint {
            count: samples.len(),
        });
    }
    let (lo, hi) = points.iter().fold((points[0], points[0]), |(lo, hi), &p| {
        (lo.min(p), hi.max(p))
    });
    let center = 0.5 * (lo + hi);
    let scale = (hi - lo).length();
    if !(scale > 0.0 && scale.is_finite()) {
        // Finite samples whose box overflows: too large to measure.
        return Err(FitError::NonFinite { index: 0 });
    }
    for p in &mut points {
        *p = (*p - center) / scale;
    }
    if closed && is_straight(&points) {
        return Err(FitError::ClosedStraight);
    }
    let normals: Vec<DVec2> = (0..points.len())
        .map(|k| smoothed_tangent(&points, closed, k).perp())
        .collect();
    let n = points.len();
    let edges = if closed { n } else { n - 1 };
    let (mut length, mut turning) = (0.0, 0.0);
    for k in 0..edges {
        let next = (k + 1) % n;
        length += points[k].distance(points[next]);
        turning += signed_turn(normals[k], normals[next]).abs();
    }
    Ok(Target {
        points,
        closed,
        normals,
        length,
        turning,
        center,
        scale,
    })
}

/// `n_j · t_j` of refined pair `j`, `t_j` the unit chord from its neighbours
/// (one-sided at an open end; 0 where the chord vanishes): the sine of the
/// pair's normal deviation from the polyline's own normal.
fn deviation(refined: &[Pnp], closed: bool, j: usize) -> f64 {
    let m = refined.len();
    let (a, b) = if closed {
        ((j + m - 1) % m, (j + 1) % m)
    } else {
        (j.saturating_sub(1), (j + 1).min(m - 1))
    };
    (refined[b].p - refined[a].p)
        .try_normalize()
        .map_or(0.0, |t| refined[j].n.dot(t))
}

/// The signed angle `σ(a, b) = atan2(a × b, a · b)` from `a` to `b`.
fn signed_turn(a: DVec2, b: DVec2) -> f64 {
    a.perp_dot(b).atan2(a.dot(b))
}

/// The working depth `L` for a target of length `Λ` and total turning `Θ`
/// (normalised), tolerance `ε` (normalised) and `n₀` starting pairs: the
/// least `L` in [`MIN_WORKING_DEPTH`]`..=`[`MAX_WORKING_DEPTH`] with
///
/// ```text
/// n₀ · 2^L ≥ 2 √(Λ Θ / ε)
/// ```
///
/// `M` refined edges that share the turning evenly each turn by `Θ/M` over
/// a length `Λ/M`, so their chords lie within a sagitta of about
/// `Λ Θ / (8 M²)` of the arcs: the bound keeps that below `ε/32`, so that
/// the refined polygon is as good as its limit for the tolerance.
#[must_use]
pub fn working_depth(length: f64, turning: f64, tolerance: f64, start_pairs: usize) -> u32 {
    let edges = 2.0 * (length * turning / tolerance).sqrt();
    let start = start_pairs.max(1) as f64;
    (MIN_WORKING_DEPTH..=MAX_WORKING_DEPTH)
        .find(|&l| start * f64::from(1u32 << l) >= edges)
        .unwrap_or(MAX_WORKING_DEPTH)
}

/// Whether the normalised `points` all lie on one line (to rounding): within
/// `1e-12` of the line through the first point and the one farthest from it.
fn is_straight(points: &[DVec2]) -> bool {
    let a = points[0];
    let far = points
        .iter()
        .copied()
        .max_by(|p, q| p.distance_squared(a).total_cmp(&q.distance_squared(a)))
        .unwrap_or(a);
    let dir = (far - a).normalize_or_zero();
    points.iter().all(|&p| (p - a).perp_dot(dir).abs() <= 1e-12)
}

/// The unit tangent of the sampled target at `k`: the central difference
/// over `w = clamp(N/50, 1, 8)` samples either side (cyclic when closed;
/// open, it shrinks to the samples there are and is one-sided at the ends).
/// The chord of the whole target where that vanishes.
fn smoothed_tangent(points: &[DVec2], closed: bool, k: usize) -> DVec2 {
    let n = points.len();
    let w = (n / 50).clamp(1, 8);
    let d = if closed {
        let w = w.min(n / 2).max(1);
        points[(k + w) % n] - points[(k + n - w) % n]
    } else {
        let lo = k.saturating_sub(w);
        let hi = (k + w).min(n - 1);
        points[hi] - points[lo]
    };
    let chord = points[n - 1] - points[0];
    d.try_normalize()
        .or_else(|| chord.try_normalize())
        .unwrap_or(DVec2::X)
}

/// The target the climb's residuals read: every `s`-th sample,
/// `s = ⌈N/``CLIMB_SAMPLES``⌉`, with its normal, plus an open target's
/// last sample (the polygon's end is pinned there); the target itself
/// (a copy) when `s = 1`. Its length and turning are the full target's.
fn climb_target(target: &Target) -> Target {
    let n = target.points.len();
    let stride = n.div_ceil(CLIMB_SAMPLES).max(1);
    let mut keep: Vec<usize> = (0..n).step_by(stride).collect();
    if !target.closed && keep.last() != Some(&(n - 1)) {
        keep.push(n - 1);
    }
    Target {
        points: keep.iter().map(|&k| target.points[k]).collect(),
        closed: target.closed,
        normals: keep.iter().map(|&k| target.normals[k]).collect(),
        length: target.length,
        turning: target.turning,
        center: target.center,
        scale: target.scale,
    }
}

/// The count the search starts from: the least count (3 closed, 2 open)
/// plus one pair per `TURN_PER_PAIR` of the turning `Θ′` the target has
/// beyond what that count makes alone,
///
/// ```text
/// n₀ = 3 + ⌊max(0, Θ′ − 2π) / 60°⌋   closed
/// n₀ = 1 + ⌊Θ′ / 60°⌋, at least 2    open
/// ```
///
/// (a closed target turns at least 2π, which three pairs of a
/// circle-preserving scheme make as a circle; the two pairs of an open
/// polygon are given the first 120°, an arc they make alone), capped at
/// `max_pairs`. `Θ′` is
/// the turning of the Ramer–Douglas–Peucker simplification of the samples
/// at the tolerance: the smoothed tangents' own turning adds up every
/// wobble of a drawn stroke (thousands of degrees on a 1,000-sample one),
/// the simplified polyline's only what stands out of `ε`.
fn start_count(target: &Target, tolerance: f64, min_pairs: usize, max_pairs: usize) -> usize {
    let pts = &target.points;
    let keep = super::stroke::simplify(pts, target.closed, tolerance);
    let corners: Vec<DVec2> = keep.iter().map(|&k| pts[k]).collect();
    let m = corners.len();
    let mut turning = 0.0;
    if m >= 3 {
        let (first, last) = if target.closed { (0, m) } else { (1, m - 1) };
        for i in first..last {
            let a = corners[(i + m - 1) % m];
            let b = corners[i];
            let c = corners[(i + 1) % m];
            turning += signed_turn(b - a, c - b).abs();
        }
    }
    let extra = if target.closed {
        (turning - std::f64::consts::TAU).max(0.0) / TURN_PER_PAIR
    } else {
        turning / TURN_PER_PAIR - 1.0
    };
    // `extra` is finite, at least 0 and below the sample count; the cast
    // floors it.
    let extra = extra.max(0.0).floor() as usize;
    (min_pairs + extra).min(max_pairs).max(min_pairs)
}

/// Fits the fewest pairs whose curve under `options.scheme`, refined
/// to the working depth ([`working_depth`]), stays within `options.tolerance` of the polyline
/// through `samples`.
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
/// d_H(C, T) = max( sup_{x∈C} d(x, T), sup_{y∈T} d(y, C) ) ≤ ε
/// ```
///
/// with `n` as small as the search below finds. [`Fit::levels`] is `L`, so
/// the curve measured is the one a drawing with those levels shows.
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
///    (`PATIENCE`) on every sample, and kept when it comes no farther.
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
/// # Degenerate targets
///
/// Each is a [`FitError`], never a panic or a NaN: fewer than two samples
/// ([`FitError::TooFewSamples`]); samples all on one point
/// ([`FitError::OnePoint`]); a NaN or infinite coordinate
/// ([`FitError::NonFinite`]); a tolerance that is not a positive finite
/// number ([`FitError::BadTolerance`]); a closed target whose samples all
/// lie on one line, which has no inside to loop round
/// ([`FitError::ClosedStraight`]); and a scheme the geometry refuses
/// (`m = 0`, [`FitError::Scheme`]). Repeated consecutive samples are
/// dropped first, and a closed target's last sample when it repeats the
/// first. A straight open target gets two pairs at its ends with parallel
/// normals (its tangent's), whose curve is the segment, exactly.
///
/// ```
/// use pnp_sketch::geom::{fit, DVec2, FitOptions, Scheme};
/// // A quarter of a circle of radius 2, sampled: two pairs make it.
/// let arc: Vec<DVec2> = (0..=50)
///     .map(|k| 2.0 * DVec2::from_angle(f64::from(k) / 50.0 * std::f64::consts::FRAC_PI_2))
///     .collect();
/// let done = fit(&arc, FitOptions::new(Scheme::Mlr { m: 3 }, false, 1e-3))?;
/// assert_eq!(done.pnps.len(), 2);
/// assert!(done.meets_tolerance());
/// # Ok::<(), pnp_sketch::geom::FitError>(())
/// ```
///
/// # Errors
/// A [`FitError`] for a degenerate target or tolerance, or a scheme that
/// cannot refine.
pub fn fit(samples: &[DVec2], options: FitOptions) -> Result<Fit, FitError> {
    let tolerance = options.tolerance;
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(FitError::BadTolerance { tolerance });
    }
    if options.scheme.degree() == Some(0) {
        return Err(FitError::Scheme(GeomError::InvalidDegree));
    }
    let target = target(samples, options.closed)?;
    let min_pairs = if target.closed { 3 } else { 2 };
    let max_pairs = options
        .max_pairs
        .max(min_pairs)
        .min(target.points.len().max(min_pairs));
    let start_pairs = min_pairs.min(target.points.len());
    let climb = climb_target(&target);
    let search = Search {
        target: &target,
        climb: &climb,
        samples,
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
    while distance > tolerance && poly.pnps.len() < max_pairs {
        let count = poly.pnps.len() + 1;
        let mut next: Option<(Candidate, f64)> = None;
        if let Some(inserted) = search.insert(&poly) {
            next = Some(search.solve_climb(inserted, f64::INFINITY)?);
        }
        // Where the insertion left the solver in a poor minimum, a fresh
        // start at this count (step 1's placement) may do better; it is
        // refitted in full only when its cheap fit already beats the
        // insertion's (refitted) one.
        if next.as_ref().is_none_or(|(_, d)| *d > tolerance) && count <= target.points.len() {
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
    if distance <= tolerance {
        while let Some((fewer, d)) = search.remove_one(&poly)? {
            poly = fewer;
            distance = d;
        }
    }
    // The final polish: full patience on every sample, kept when it is
    // no farther (it starts from the answer, so it rarely is).
    let polished = search.solve(poly.clone())?;
    let d = search.measure(&polished.pnps)?;
    if d <= distance {
        (poly, distance) = (polished, d);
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
        scheme: options.scheme,
        levels: search.levels,
        distance,
        tolerance,
    })
}

/// A control polygon in the normalised space, with each pair's sample (the
/// index of the target sample it stands for, increasing along the polygon).
#[derive(Debug, Clone)]
struct Candidate {
    pnps: Vec<Pnp>,
    anchors: Vec<usize>,
}

/// The count search over one target.
struct Search<'a> {
    target: &'a Target,
    /// The target the climb's residuals read (`climb_target`).
    climb: &'a Target,
    /// The samples as given, for the final measure.
    samples: &'a [DVec2],
    options: FitOptions,
    /// The working depth.
    levels: u32,
    /// The least count `n₀` the working depth was chosen for.
    start_pairs: usize,
}

impl Search<'_> {
    /// The depth of the climb's fits at `count` pairs: `L − 1` once
    /// `count ≥ 2 n₀`, whose refined polygon then still has at least the
    /// `n₀ · 2^L` edges that [`working_depth`] gives the least count `n₀`
    /// (the edges its chord bound is reckoned on), so that its chords are
    /// as close to the limit; `L` below that. Each refine
    /// of the climb then costs half; the distance that decides is measured
    /// at `L` all the same.
    fn climb_levels(&self, count: usize) -> u32 {
        if count >= 2 * self.start_pairs && self.levels > 1 {
            self.levels - 1
        } else {
            self.levels
        }
    }

    /// `count` pairs at equal steps of arc length plus turning (see
    /// [`fit()`], step 1).
    fn start(&self, count: usize) -> Candidate {
        let pts = &self.target.points;
        let n = pts.len();
        let closed = self.target.closed;
        let edges = if closed { n } else { n - 1 };
        let mut length = vec![0.0; edges + 1];
        let mut turning = vec![0.0; edges + 1];
        for k in 0..edges {
            let next = (k + 1) % n;
            length[k + 1] = length[k] + pts[k].distance(pts[next]);
            let (a, b) = (self.target.normals[k], self.target.normals[next]);
            turning[k + 1] = turning[k] + signed_turn(a, b).abs();
        }
        let (total_s, total_t) = (length[edges], turning[edges]);
        let measure = |k: usize| {
            let s = length[k] / total_s;
            if total_t > 1e-9 {
                0.5 * (s + turning[k] / total_t)
            } else {
                s
            }
        };
        let steps = if closed { count } else { count - 1 };
        let mut anchors: Vec<usize> = Vec::with_capacity(count);
        let mut k = 0;
        for i in 0..count {
            let want = i as f64 / steps as f64;
            while k < edges && measure(k) < want {
                k += 1;
            }
            let at = k.min(n - 1);
            let at = match anchors.last() {
                Some(&last) if at <= last => last + 1,
                _ => at,
            };
            anchors.push(at);
        }
        // Bumped past the last sample: pulled back, keeping them apart
        // (`count ≤ n`, so they fit).
        for i in (0..count).rev() {
            let cap = if i + 1 < count {
                anchors[i + 1].saturating_sub(1)
            } else {
                n - 1
            };
            anchors[i] = anchors[i].min(cap);
        }
        if !closed {
            // The ends are the target's ends.
            anchors[count - 1] = n - 1;
            for i in (0..count - 1).rev() {
                if anchors[i] >= anchors[i + 1] {
                    anchors[i] = anchors[i + 1] - 1;
                }
            }
        }
        let mut pnps: Vec<Pnp> = anchors
            .iter()
            .map(|&a| Pnp {
                p: pts[a],
                n: self.target.normals[a],
            })
            .collect();
        if !closed && count == 2 {
            // Two pairs: the chord's normal, which makes a straight target
            // exact.
            let n = (pts[n - 1] - pts[0]).perp().normalize_or(DVec2::Y);
            pnps[0].n = n;
            pnps[1].n = n;
        }
        Candidate { pnps, anchors }
    }

    /// Levenberg–Marquardt on `poly`'s unknowns with full patience on every
    /// sample, and the anchors moved to the samples nearest to the new
    /// points.
    fn solve(&self, poly: Candidate) -> Result<Candidate, FitError> {
        self.solve_on(poly, self.target, PATIENCE, self.levels)
    }

    /// A fit at a count the search passes through, with its distance: the
    /// solver on the climb's samples with `CLIMB_PATIENCE` at
    /// `Self::climb_levels`, then, when that misses `ε` by less than
    /// `NEAR``·ε` and comes closer than `bar` (another fit's distance
    /// at this count), `Self::solve` from there (kept when it comes
    /// closer).
    fn solve_climb(&self, poly: Candidate, bar: f64) -> Result<(Candidate, f64), FitError> {
        let levels = self.climb_levels(poly.pnps.len());
        let quick = self.solve_on(poly, self.climb, CLIMB_PATIENCE, levels)?;
        let d = self.measure(&quick.pnps)?;
        let tolerance = self.options.tolerance;
        if d <= tolerance || d > NEAR * tolerance || d >= bar {
            return Ok((quick, d));
        }
        let full = self.solve(quick.clone())?;
        let d_full = self.measure(&full.pnps)?;
        Ok(if d_full < d {
            (full, d_full)
        } else {
            (quick, d)
        })
    }

    /// Levenberg–Marquardt on `poly`'s unknowns, its residuals read at the
    /// samples of `residuals` (the target or its climb's), with `patience`;
    /// the anchors moved to the target's samples nearest to the new points.
    fn solve_on(
        &self,
        poly: Candidate,
        residuals: &Target,
        patience: usize,
        levels: u32,
    ) -> Result<Candidate, FitError> {
        let problem = Problem::new(
            residuals,
            self.options.scheme,
            levels,
            self.options.tolerance / self.target.scale,
            poly.pnps,
        )?;
        let (problem, _report) = LevenbergMarquardt::new()
            .with_patience(patience)
            .with_ftol(SOLVER_FTOL)
            .with_xtol(1e-10)
            .with_gtol(1e-10)
            .minimize(problem);
        let pnps = problem.pnps;
        let anchors = self.reanchor(&pnps, poly.anchors);
        Ok(Candidate { pnps, anchors })
    }

    /// Each pair's anchor moved to the sample nearest to its point, between
    /// its neighbours' anchors (an open polygon's ends stay).
    fn reanchor(&self, pnps: &[Pnp], mut anchors: Vec<usize>) -> Vec<usize> {
        let pts = &self.target.points;
        let n = pts.len();
        let count = anchors.len();
        let closed = self.target.closed;
        for i in 0..count {
            if !closed && (i == 0 || i + 1 == count) {
                continue;
            }
            let lo = if i == 0 { 0 } else { anchors[i - 1] + 1 };
            let hi = if i + 1 == count { n } else { anchors[i + 1] };
            if lo >= hi {
                continue;
            }
            let p = pnps[i].p;
            if let Some(k) = (lo..hi).min_by(|&a, &b| {
                pts[a]
                    .distance_squared(p)
                    .total_cmp(&pts[b].distance_squared(p))
            }) {
                anchors[i] = k;
            }
        }
        anchors
    }

    /// The distance in the target's units of the curve of the normalised
    /// `pnps` to the samples as given.
    fn measure(&self, pnps: &[Pnp]) -> Result<f64, FitError> {
        let t = self.target;
        let control: Vec<Pnp> = pnps
            .iter()
            .map(|q| Pnp {
                p: t.to_target(q.p),
                n: q.n,
            })
            .collect();
        let curve = refine(&control, t.closed, self.options.scheme, self.levels)
            .map_err(FitError::Scheme)?;
        let points: Vec<DVec2> = curve.iter().map(|q| q.p).collect();
        if points.iter().any(|p| !p.is_finite()) {
            return Err(FitError::Scheme(GeomError::NonFinite { index: 0 }));
        }
        let step = self.options.tolerance / 200.0;
        Ok(hausdorff_distance(&points, self.samples, t.closed, step))
    }

    /// `poly` with one more pair where the error is largest (step 2), or
    /// `None` when every sample already has a pair.
    fn insert(&self, poly: &Candidate) -> Option<Candidate> {
        let t = self.target;
        let pts = &t.points;
        let n = pts.len();
        if poly.anchors.len() >= n {
            return None;
        }
        let curve = refine(&poly.pnps, t.closed, self.options.scheme, self.levels).ok()?;
        let curve_pts: Vec<DVec2> = curve.iter().map(|q| q.p).collect();
        let curve_tree = ChainTree::new(&curve_pts, t.closed);
        let mut worst = (f64::NEG_INFINITY, 0usize);
        let mut hint = None;
        for (k, &p) in pts.iter().enumerate() {
            let (d2, seg) = curve_tree.nearest2(p, hint);
            hint = Some(seg);
            if d2 > worst.0 {
                worst = (d2, k);
            }
        }
        let target_tree = ChainTree::new(pts, t.closed);
        let mut hint = None;
        for &q in &curve_pts {
            let (d2, seg) = target_tree.nearest2(q, hint);
            hint = Some(seg);
            if d2 > worst.0 {
                // The sample nearest to this point of the curve.
                let (a, b) = (seg, (seg + 1) % n);
                let k = if pts[a].distance_squared(q) <= pts[b].distance_squared(q) {
                    a
                } else {
                    b
                };
                worst = (d2, k);
            }
        }
        let k = self.free_sample(&poly.anchors, worst.1)?;
        let at = poly.anchors.partition_point(|&a| a < k);
        let mut next = poly.clone();
        next.anchors.insert(at, k);
        next.pnps.insert(
            at,
            Pnp {
                p: pts[k],
                n: t.normals[k],
            },
        );
        Some(next)
    }

    /// `k`, or when a pair already stands for it, the sample halfway to
    /// the farther of its neighbouring anchors; `None` when there is none.
    fn free_sample(&self, anchors: &[usize], k: usize) -> Option<usize> {
        let n = self.target.points.len();
        let Ok(i) = anchors.binary_search(&k) else {
            return Some(k);
        };
        let count = anchors.len();
        let closed = self.target.closed;
        // Samples from anchor i to the next one (cyclic when closed), and
        // from the previous one to anchor i.
        let gap_after = if i + 1 < count {
            anchors[i + 1] - anchors[i]
        } else if closed {
            n - anchors[i] + anchors[0]
        } else {
            0
        };
        let gap_before = if i > 0 {
            anchors[i] - anchors[i - 1]
        } else if closed {
            n - anchors[count - 1] + anchors[0]
        } else {
            0
        };
        let (gap, forward) = if gap_after >= gap_before {
            (gap_after, true)
        } else {
            (gap_before, false)
        };
        if gap < 2 {
            return None;
        }
        Some(if forward {
            (anchors[i] + gap / 2) % n
        } else {
            (anchors[i] + n - gap / 2) % n
        })
    }

    /// `poly` without one pair, refitted, if that still meets the tolerance
    /// (step 3), with its distance.
    fn remove_one(&self, poly: &Candidate) -> Result<Option<(Candidate, f64)>, FitError> {
        let closed = self.target.closed;
        let count = poly.pnps.len();
        let min_pairs = if closed { 3 } else { 2 };
        if count <= min_pairs {
            return Ok(None);
        }
        let removable = if closed { 0..count } else { 1..count - 1 };
        let without = |i: usize| {
            let mut fewer = poly.clone();
            fewer.pnps.remove(i);
            fewer.anchors.remove(i);
            fewer
        };
        let mut scored: Vec<(f64, usize)> = removable
            .filter_map(|i| self.measure(&without(i).pnps).ok().map(|d| (d, i)))
            .collect();
        scored.sort_by(|a, b| a.0.total_cmp(&b.0));
        for &(_, i) in scored.iter().take(REMOVAL_TRIES) {
            let (fewer, d) = self.solve_climb(without(i), f64::INFINITY)?;
            if d <= self.options.tolerance {
                return Ok(Some((fewer, d)));
            }
        }
        Ok(None)
    }
}

/// The stride `s = max(1, 2^L / DEVIATIONS_PER_EDGE)` of the refined pairs
/// whose normal deviations are residuals at working depth `L`: about
/// `DEVIATIONS_PER_EDGE` a control edge, which the smooth deviations
/// need no more of, and far fewer rows for the solver's QR than one per
/// refined pair.
fn deviation_stride(levels: u32) -> usize {
    (1usize << levels.min(16))
        .div_ceil(DEVIATIONS_PER_EDGE)
        .max(1)
}

/// Which number of a pair an unknown is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Slot {
    X,
    Y,
    Angle,
}

/// Where a target sample's nearest point on the curve is.
#[derive(Debug, Clone, Copy)]
struct Foot {
    /// The segment, from refined pair `seg` to the next.
    seg: usize,
    /// The parameter on it, `0 ≤ u ≤ 1`.
    u: f64,
    /// `sign(g · ν) g`, the residual's direction (see
    /// [`fit()`]).
    dir: DVec2,
    /// The signed distance.
    r: f64,
}

/// The least-squares problem at one count, for the solver.
struct Problem<'a> {
    target: &'a Target,
    scheme: Scheme,
    /// The working depth.
    levels: u32,
    /// The control pairs at the current unknowns.
    pnps: Vec<Pnp>,
    /// The unknowns: which pair and which number.
    slots: Vec<(usize, Slot)>,
    /// The current unknowns.
    x: DVector<f64>,
    /// The unknowns at the start, for the regularisation.
    x0: DVector<f64>,
    /// The refined curve at the current unknowns, `None` where the scheme
    /// failed.
    refined: Option<Vec<Pnp>>,
    /// Per sample, its foot on `refined`.
    feet: Vec<Foot>,
    /// Per refined pair, `n_j · t_j` (see [`deviation`]).
    deviations: Vec<f64>,
    /// The weight `w` of the deviation residuals.
    deviation_weight: f64,
    /// The stride `s` of the refined pairs whose deviations are residuals
    /// (`deviation_stride`).
    deviation_stride: usize,
    /// The samples by foot segment: those of segment `j` are
    /// `by_segment[seg_start[j]..seg_start[j + 1]]`.
    seg_start: Vec<usize>,
    by_segment: Vec<usize>,
}

impl<'a> Problem<'a> {
    /// The problem for the start `pnps`.
    fn new(
        target: &'a Target,
        scheme: Scheme,
        levels: u32,
        tolerance: f64,
        pnps: Vec<Pnp>,
    ) -> Result<Self, FitError> {
        let count = pnps.len();
        let reads_normals = scheme.info().reads_normals;
        let mut slots = Vec::with_capacity(3 * count);
        for i in 0..count {
            let end = !target.closed && (i == 0 || i + 1 == count);
            if !end {
                slots.push((i, Slot::X));
                slots.push((i, Slot::Y));
            }
            if reads_normals {
                slots.push((i, Slot::Angle));
            }
        }
        let x = DVector::from_iterator(
            slots.len(),
            slots.iter().map(|&(i, slot)| match slot {
                Slot::X => pnps[i].p.x,
                Slot::Y => pnps[i].p.y,
                Slot::Angle => pnps[i].n.y.atan2(pnps[i].n.x),
            }),
        );
        let mut problem = Self {
            target,
            scheme,
            levels,
            pnps,
            slots,
            x0: x.clone(),
            x,
            refined: None,
            feet: Vec::new(),
            deviations: Vec::new(),
            deviation_weight: 0.0,
            deviation_stride: deviation_stride(levels),
            seg_start: Vec::new(),
            by_segment: Vec::new(),
        };
        let rows = problem.deviation_rows().max(1);
        problem.deviation_weight =
            DEVIATION_WEIGHT * tolerance * (target.points.len() as f64 / rows as f64).sqrt();
        problem.evaluate();
        if problem.refined.is_none() {
            let err = refine(&problem.pnps, target.closed, scheme, levels)
                .err()
                .unwrap_or(GeomError::NonFinite { index: 0 });
            return Err(FitError::Scheme(err));
        }
        Ok(problem)
    }

    /// The number of refined pairs at the working depth.
    fn refined_count(&self) -> usize {
        super::refined_len(
            self.pnps.len(),
            self.target.closed,
            self.scheme,
            self.levels,
        )
    }

    /// The number of deviation residuals: one per `s`-th refined pair
    /// (`0, s, 2s, …`).
    fn deviation_rows(&self) -> usize {
        self.refined_count().div_ceil(self.deviation_stride)
    }

    /// The number of residuals: one per sample, one per `s`-th refined pair
    /// and one per unknown.
    fn residual_count(&self) -> usize {
        self.target.points.len() + self.deviation_rows() + self.slots.len()
    }

    /// Refines the current pairs and finds every sample's foot.
    fn evaluate(&mut self) {
        let closed = self.target.closed;
        self.refined = refine(&self.pnps, closed, self.scheme, self.levels)
            .ok()
            .filter(|r| r.len() >= 2 && r.iter().all(Pnp::is_finite));
        let Some(refined) = &self.refined else {
            return;
        };
        self.deviations.clear();
        self.deviations
            .extend((0..refined.len()).map(|j| deviation(refined, closed, j)));
        let points: Vec<DVec2> = refined.iter().map(|q| q.p).collect();
        let m = points.len();
        let segments = if closed { m } else { m - 1 };
        let tree = ChainTree::from_vec(points, closed);
        self.feet.clear();
        let mut hint = None;
        for &t in &self.target.points {
            let (_, seg) = tree.nearest2(t, hint);
            hint = Some(seg);
            let (a, b) = (refined[seg].p, refined[(seg + 1) % m].p);
            let e = b - a;
            let len2 = e.length_squared();
            let u = if len2 > 0.0 {
                ((t - a).dot(e) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let c = a + u * e;
            let nu = e.perp().normalize_or(DVec2::Y);
            let g = (t - c).try_normalize().unwrap_or(nu);
            let dir = if g.dot(nu) >= 0.0 { g } else { -g };
            self.feet.push(Foot {
                seg,
                u,
                dir,
                r: (t - c).dot(dir),
            });
        }
        // Counting sort of the samples by segment.
        self.seg_start.clear();
        self.seg_start.resize(segments + 1, 0);
        for f in &self.feet {
            self.seg_start[f.seg + 1] += 1;
        }
        for j in 0..segments {
            self.seg_start[j + 1] += self.seg_start[j];
        }
        let mut fill = self.seg_start.clone();
        self.by_segment.clear();
        self.by_segment.resize(self.feet.len(), 0);
        for (k, f) in self.feet.iter().enumerate() {
            self.by_segment[fill[f.seg]] = k;
            fill[f.seg] += 1;
        }
    }

    /// `pnps` with unknown `j` set to `value`.
    fn apply(pnps: &mut [Pnp], slot: (usize, Slot), value: f64) {
        let (i, which) = slot;
        match which {
            Slot::X => pnps[i].p.x = value,
            Slot::Y => pnps[i].p.y = value,
            Slot::Angle => pnps[i].n = DVec2::from_angle(value),
        }
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.x.copy_from(x);
        for (j, &slot) in self.slots.iter().enumerate() {
            Self::apply(&mut self.pnps, slot, x[j]);
        }
        self.evaluate();
    }

    fn params(&self) -> DVector<f64> {
        self.x.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let samples = self.target.points.len();
        let mut r = DVector::from_element(self.residual_count(), PENALTY);
        if self.refined.is_some() {
            for (k, f) in self.feet.iter().enumerate() {
                r[k] = f.r;
            }
            let stride = self.deviation_stride;
            for (row, d) in self.deviations.iter().step_by(stride).enumerate() {
                r[samples + row] = self.deviation_weight * d;
            }
            let reg = samples + self.deviation_rows();
            for j in 0..self.slots.len() {
                r[reg + j] = REGULARISATION * (self.x[j] - self.x0[j]);
            }
        }
        Some(r)
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let samples = self.target.points.len();
        let mut jac = DMatrix::zeros(self.residual_count(), self.slots.len());
        let Some(refined) = &self.refined else {
            return Some(jac);
        };
        let closed = self.target.closed;
        let m = refined.len();
        let segments = self.seg_start.len() - 1;
        let mut pert = self.pnps.clone();
        let mut work = refined.clone();
        let mut dq = vec![DVec2::ZERO; m];
        let stride = self.deviation_stride;
        let reg = samples + self.deviation_rows();
        for (j, &slot) in self.slots.iter().enumerate() {
            jac[(reg + j, j)] = REGULARISATION;
            let (i, _) = slot;
            Self::apply(&mut pert, slot, self.x[j] + DIFF_STEP);
            let span = refine_update(&pert, closed, self.scheme, self.levels, i, &mut work);
            pert[i] = self.pnps[i];
            let Ok(span) = span else {
                // The scheme failed a hair away: leave the column at zero.
                work.copy_from_slice(refined);
                continue;
            };
            let ranges = span.ranges();
            for range in ranges.iter().cloned() {
                for q in range {
                    dq[q] = (work[q].p - refined[q].p) / DIFF_STEP;
                }
            }
            // The deviations that read a rewritten pair: those of the span
            // and of its two neighbours.
            for range in ranges.iter().filter(|r| !r.is_empty()) {
                let before = if range.start > 0 {
                    range.start - 1
                } else {
                    m - 1
                };
                let after = if range.end < m { range.end } else { 0 };
                for q in range.clone().chain([before, after]) {
                    if q % stride != 0 {
                        continue;
                    }
                    let changed = deviation(&work, closed, q);
                    jac[(samples + q / stride, j)] =
                        self.deviation_weight * (changed - self.deviations[q]) / DIFF_STEP;
                }
            }
            // The segments with an end in the span: each from the one before
            // its first pair to its last.
            for range in ranges.iter().filter(|r| !r.is_empty()) {
                let first = if range.start > 0 {
                    range.start - 1
                } else if closed {
                    m - 1
                } else {
                    0
                };
                let mut visit = |seg: usize| {
                    if seg >= segments {
                        return;
                    }
                    for &k in &self.by_segment[self.seg_start[seg]..self.seg_start[seg + 1]] {
                        let f = self.feet[k];
                        let d = (1.0 - f.u) * dq[seg] + f.u * dq[(seg + 1) % m];
                        jac[(k, j)] = -f.dir.dot(d);
                    }
                };
                // Entries are set, not added, so a segment met twice (the
                // first of a range, or where two ranges meet) is harmless.
                visit(first);
                for seg in range.clone() {
                    visit(seg);
                }
            }
            for range in ranges {
                for q in range {
                    dq[q] = DVec2::ZERO;
                    work[q] = refined[q];
                }
            }
        }
        Some(jac)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    /// A wavy closed or open target of 400 samples.
    fn wavy(closed: bool) -> Target {
        let samples: Vec<DVec2> = (0..400)
            .map(|k| {
                let t = f64::from(k) / 400.0 * if closed { std::f64::consts::TAU } else { 5.0 };
                (2.0 + 0.3 * (3.0 * t).sin()) * DVec2::from_angle(t)
            })
            .collect();
        target(&samples, closed).unwrap()
    }

    /// The Jacobian built from `refine_update` windows equals, column by
    /// column, the difference quotient of the residuals themselves (each
    /// from a full refine and fresh feet), for a polygon longer than the
    /// update's window, open and closed, with and without angle unknowns.
    #[test]
    fn the_local_jacobian_is_the_difference_quotient_of_the_residuals() {
        for closed in [true, false] {
            let t = wavy(closed);
            for scheme in [Scheme::Mlr { m: 3 }, Scheme::M4pt, Scheme::Llr { m: 2 }] {
                let search = Search {
                    target: &t,
                    climb: &t,
                    samples: &[],
                    options: FitOptions::new(scheme, closed, 0.01),
                    levels: 5,
                    start_pairs: 3,
                };
                let start = search.start(14);
                let problem = Problem::new(&t, scheme, 5, 0.01, start.pnps).unwrap();
                let jac = problem.jacobian().unwrap();
                let r0 = problem.residuals().unwrap();
                let x = problem.params();
                let mut moved = Problem::new(&t, scheme, 5, 0.01, problem.pnps.clone()).unwrap();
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
            let t = target(samples, closed).unwrap();
            let count = start_count(&t, tolerance / t.scale, min, 64);
            assert_eq!(count, want, "closed={closed}");
            assert!(t.turning > 4.0 * std::f64::consts::TAU, "{}", t.turning);
        }
        let wave = target(&wave, false).unwrap();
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
        let search = Search {
            target: &t,
            climb: &t,
            samples: &[],
            options: FitOptions::new(Scheme::Mlr { m: 3 }, true, 0.01),
            levels: 5,
            start_pairs: 3,
        };
        assert_eq!(
            [3, 5, 6, 14].map(|count| search.climb_levels(count)),
            [5, 5, 4, 4]
        );
        let problem =
            Problem::new(&t, Scheme::Mlr { m: 3 }, 5, 0.01, search.start(14).pnps).unwrap();
        assert_eq!(problem.refined_count(), 448);
        assert_eq!(problem.deviation_rows(), 112);
        let r = problem.residuals().unwrap();
        assert_eq!(r.len(), 400 + 112 + 42);
        // Row `i` is the deviation of refined pair `4 i`, recomputed here
        // from the refined polygon.
        let refined = refine(&problem.pnps, true, Scheme::Mlr { m: 3 }, 5).unwrap();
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
            let done = fit(samples, FitOptions::new(Scheme::Mlr { m: 3 }, closed, 1.5)).unwrap();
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
            let t = target(&samples, closed).unwrap();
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

    /// A closed target of a few samples and a tolerance no count meets: the
    /// search goes up to a pair per sample (every start placement fits in
    /// the samples) and returns its best, without a panic.
    #[test]
    fn a_few_samples_and_a_tight_tolerance_end_at_a_pair_per_sample() {
        let samples: Vec<DVec2> = (0..8)
            .map(|k| {
                let t = f64::from(k) / 8.0 * std::f64::consts::TAU;
                DVec2::new(3.0 * t.cos() + (3.0 * t).sin(), 2.0 * t.sin())
            })
            .collect();
        for closed in [true, false] {
            let done = fit(
                &samples,
                FitOptions::new(Scheme::Mlr { m: 3 }, closed, 1e-9),
            )
            .unwrap();
            assert!(!done.meets_tolerance());
            assert!(done.pnps.len() <= 8);
            assert!(done.distance.is_finite());
        }
    }

    /// A noise-free circle needs three pairs, on it with radial normals, up
    /// to the target polyline's own sagitta (`4·(1 − cos(π/200)) ≈ 5·10⁻⁴`),
    /// and a working depth deep enough that its chords do not count.
    #[test]
    fn a_circle_is_three_pairs_on_it() {
        let samples: Vec<DVec2> = (0..200)
            .map(|k| 4.0 * DVec2::from_angle(f64::from(k) / 200.0 * std::f64::consts::TAU))
            .collect();
        let done = fit(&samples, FitOptions::new(Scheme::Mlr { m: 3 }, true, 1e-3)).unwrap();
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
