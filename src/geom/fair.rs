//! Fair normals: the normal angles of a polygon with its points fixed,
//! chosen to make its curve fair under guarantees.
//!
//! The objective, the guarantees, the solver and the decided cases are in
//! the docs of [`fair_normals`], which render (this module is private;
//! `geom::fair_normals` is the public path).

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};
use thiserror::Error;

use super::analysis::{
    ChainTree, circle_tangent, hausdorff_distance, menger_curvature, normal_angle,
};
use super::corners::{checked_corners, pieces};
use super::{
    DVec2, GeomError, NormalsMethod, Pnp, Polygon, Scheme, initial_normals, refine, refine_update,
};

/// The most the curve of fair normals may be from its control polygon, as a
/// factor of the distance of the reference curve (see [`fair_normals`]).
pub const FAIR_DISTANCE_FACTOR: f64 = 1.25;

/// The largest angle `θ` between the two normals of an edge that fair
/// normals may reach, in radians (`0.9·π`, 162°), unless the reference
/// normals already have more on that edge (see [`fair_normals`]).
pub const FAIR_MAX_EDGE_TURN: f64 = 0.9 * std::f64::consts::PI;

/// The finest working level of the energy (see [`fair_normals`]).
pub const FAIR_WORKING_LEVEL: u32 = 4;

/// The most refined samples the working level is chosen to give (see
/// [`fair_normals`]).
pub const FAIR_WORKING_SAMPLES: usize = 512;

/// Which fairness energy [`fair_normals`] minimises; both are invariant
/// under scaling the polygon.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FairEnergy {
    /// The scale-invariant spread of the curvature about its mean,
    /// `L·∫(κ − κ̄)²ds` with `κ̄ = ∫κds / L` (the default, see
    /// [`fair_normals`] for why). For a closed curve it is
    /// `L·∫κ²ds − (∫κds)²`, the bending energy less a constant of the
    /// turning number.
    #[default]
    Spread,
    /// The scale-invariant bending energy `L·∫κ²ds`.
    Bending,
    /// The scale-invariant curvature variation `L³·∫(dκ/ds)²ds`.
    Variation,
}

/// Where the free normals start (see [`fair_normals`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FairStart {
    /// The naive normals ([`initial_normals`] with [`NormalsMethod::Naive`]).
    #[default]
    Naive,
    /// The polygon's own normals (a warm start, as while dragging), when
    /// they meet the guarantees; the naive ones otherwise.
    Given,
}

/// What [`fair_normals`] is asked.
#[derive(Debug, Clone, PartialEq)]
pub struct FairOptions {
    /// The scheme the curve is refined with.
    pub scheme: Scheme,
    /// The level the guarantees are measured at: the level the curve is
    /// drawn and analysed at.
    pub levels: u32,
    /// The indices whose normals may change (`None`: all). Every other
    /// normal, and every corner's two, stays bit for bit.
    pub free: Option<Vec<usize>>,
    /// Where the free normals start.
    pub start: FairStart,
    /// The energy minimised.
    pub energy: FairEnergy,
}

impl FairOptions {
    /// All normals free, from the naive ones, the bending energy.
    #[must_use]
    pub fn new(scheme: Scheme, levels: u32) -> Self {
        Self {
            scheme,
            levels,
            free: None,
            start: FairStart::Naive,
            energy: FairEnergy::Spread,
        }
    }
}

/// Fair normals and what they achieved: what [`fair_normals`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct Fair {
    /// The normal of every pair, in order (at a corner, its incoming one,
    /// unchanged). The corners' outgoing normals are unchanged.
    pub normals: Vec<DVec2>,
    /// The reference normals (the polygon's, naive at the free indices).
    pub reference: Vec<DVec2>,
    /// The objective `E` at the working level, of the reference normals.
    pub energy_reference: f64,
    /// The objective `E` at the working level, of the result.
    pub energy: f64,
    /// The bending energy `∫κ²ds` at the guarantee level, as
    /// [`analyze`](super::analysis::analyze) sums it, of the reference.
    pub bending_reference: f64,
    /// The same of the result.
    pub bending: f64,
    /// The self-intersections of the reference curve at the guarantee level.
    pub crossings_reference: usize,
    /// The same of the result (never more than the reference's).
    pub crossings: usize,
    /// The distance to the control polygon of the reference curve.
    pub distance_reference: f64,
    /// The same of the result (at most [`FAIR_DISTANCE_FACTOR`] times the
    /// reference's).
    pub distance: f64,
    /// The working level the energy was measured at.
    pub working_level: u32,
    /// How many configurations the solver evaluated.
    pub evaluations: usize,
}

/// Why [`fair_normals`] gave no normals.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FairError {
    /// A free index is not an index of the polygon.
    #[error("free normal index {index} is out of range: the polygon has {len} pairs")]
    FreeOutOfRange {
        /// The index given.
        index: usize,
        /// The number of pairs.
        len: usize,
    },
    /// The naive normals, the corners or the reference curve failed (the
    /// error names the index).
    #[error(transparent)]
    Geom(#[from] GeomError),
}

/// The residual of every row of a configuration that breaks a guarantee,
/// far above any fair one (the residuals are normalised by the reference
/// energy), so that the solver refuses the step.
const PENALTY: f64 = 1e3;

/// The forward-difference step of the Jacobian's columns, in radians.
const DIFF_STEP: f64 = 1e-7;

/// Fair normals for `polygon` with its points fixed: the normal angles that
/// minimise a scale-invariant fairness energy of the curve, never with more
/// self-intersections than the naive normals' curve, never more than
/// [`FAIR_DISTANCE_FACTOR`] as far from the control polygon, and never
/// opposite normals on an edge.
///
/// # Objective
///
/// The unknowns are the angles `φᵢ` of the free normals `nᵢ = (cos φᵢ, sin φᵢ)`.
/// The curve is refined by `options.scheme` to the **working level**
/// `W = min(FAIR_WORKING_LEVEL, ⌊log₂(FAIR_WORKING_SAMPLES / n)⌋)` (at
/// least 2), samples `q_j` with the Menger curvature `κ_j` of
/// [`menger_curvature`](super::analysis::menger_curvature) and edges
/// `e_j = |q_{j+1} − q_j|`, weights `w_j = (e_{j−1} + e_j)/2` (the
/// analysis' bending-energy weights) and `L = Σ e_j`. With
/// [`FairEnergy::Spread`], the default,
///
/// ```text
/// κ̄ = Σ_j κ_j w_j / Σ_j w_j
/// E = L · Σ_j (κ_j − κ̄)² w_j  +  μ² / L · Σ_j (n_j · t_j)² w_j
///   ≈ L·∫(κ − κ̄)²ds            +  μ² · mean of sin²(normal deviation)
/// ```
///
/// with `t_j` the tangent of the circle through `q_{j−1}, q_j, q_{j+1}`
/// and `n_j` the refined normal, `μ = 1`. The first term is the curvature's
/// spread about its mean; for a closed curve it equals `L·∫κ²ds − (∫κds)²`,
/// the scale-invariant bending energy less a constant of the turning
/// number. The second term, the mean squared normal deviation, is what makes
/// the minimum unique where the first has many (normals rotated along a
/// circle still give points on it). [`FairEnergy::Bending`] uses
/// `L·Σκ_j²w_j` instead of the spread, [`FairEnergy::Variation`]
/// `L³·Σ_j ((κ_{j+1} − κ_j)/e_j)² e_j` (`≈ L³·∫(dκ/ds)²ds`), each with the
/// same deviation term. All are dimensionless, so the result does not
/// depend on the polygon's scale, and all are sums of squares: one energy
/// row and one deviation row per sample (zero where a sample has no
/// curvature: an open end, a corner), divided by `√E_start`.
///
/// **Why the curvature spread.** Measured with M4Pt at level 6 on Figure
/// 10's polygon and on twenty random 9-gons around a wobbly ellipse (the
/// `table` of `tests/geom_fair.rs`), the spread and `L·∫κ²ds` give the same
/// bending energies to a few per cent (Figure 10: 1,115 → 35 for both;
/// median ratio to naive 0.26), while `L³·∫(dκ/ds)²ds` lowers it less on
/// most of them (median about 0.4, several above the others by 2–10×):
/// M4Pt's curve is C¹ with a curvature that need not be continuous, so the
/// discrete `dκ/ds` of a working level weighs the sampling more than the
/// shape. Between the two bending energies the spread is chosen for the
/// exact case: its minimum on a circle is exactly the circle's normals,
/// where the discrete `L·Σκ²w` prefers normals about 1e-4 off them. The
/// plain `∫κ²ds` is not scale-invariant and inflates the curve; the factor
/// `L` stops that, and the guarantees below stop the loops and bulges the
/// energy still makes alone.
///
/// # Guarantees
///
/// The **reference** normals are the polygon's own with the free ones
/// replaced by its naive normals ([`initial_normals`] with
/// [`NormalsMethod::Naive`], corners respected). The reference curve and
/// every configuration the solver accepts are refined to `options.levels`
/// (through the corners, as [`refine`] does) and measured as
/// [`analyze`](super::analysis::analyze) does:
///
/// * its self-intersections are never more than the reference's;
/// * its `distance_to_polygon` is at most [`FAIR_DISTANCE_FACTOR`] times the
///   reference's;
/// * on every edge the scheme sees, the normals' angle `θ` stays at most
///   `max(FAIR_MAX_EDGE_TURN, θ_ref)` on that edge, so never π;
/// * its bending energy `∫κ²ds` is never above the reference's: the
///   objective is measured at the working level, so a near-cusp that only
///   a finer level shows could slip through. This one is checked on the
///   solver's end point, not on every step (the way down may pass above):
///   an end point above it gives way to the configuration with the least
///   bending energy among the feasible ones the solver evaluated, or to the
///   start.
///
/// These are constraints, not penalties: a configuration breaking one has
/// every residual set far above the start's, so the solver refuses the step
/// and shrinks its trust region (backtracking); only feasible steps are
/// accepted, and the start is feasible, so the result is.
///
/// # Solver
///
/// Levenberg–Marquardt (the `levenberg-marquardt` crate) on the angles,
/// from the start of `options.start`. Each column of the Jacobian is a
/// forward difference of one angle, recomputed from the changed control
/// pair's window only ([`refine_update`]), not by a full refine: the rows
/// it touches are the rewritten samples and their neighbours, plus the
/// dense term of the changed length `L`.
///
/// # Decided cases
///
/// * **Points on a circle**, closed, get the circle's normals (to about
///   1e-9): with them every scheme reproduces the circle, whose curvature
///   is constant, so the spread and the deviation rows are all zero, the
///   objective's least value, and no other normals give zero (the
///   deviation rows vanish only for normals perpendicular to the curve).
///   (`L·∫κ²ds` alone has its discrete minimum slightly off the circle
///   normals, about 1e-4 on uneven samples: a polyline's length depends on
///   how the samples fall.) **Open**, the circle's normals make a curve
///   about 1.4× as far from the polygon as the naive ones (whose end
///   normals are the end edges' and hug them), so the distance guarantee
///   wins and the result is the best within it, not the circle.
/// * **Points on a line** keep the line's normal: the naive normals give the
///   line itself, `E = 0`, and the start is returned bit for bit.
/// * A start whose energy is 0, or no free normal, returns the start normals
///   bit for bit.
/// * A scheme that reads no normals (the linear twins) returns the
///   reference normals: the curve does not depend on them.
/// * Fewer than three pairs: the reference normals.
/// * Corners: a corner's incoming and outgoing normals never change; the
///   pieces between corners are refined as [`refine`] does.
/// * With [`FairStart::Given`], the polygon's normals are the start when
///   they meet the guarantees against the reference; the reference
///   otherwise.
///
/// ```
/// use pnp_sketch::geom::{fair_normals, DVec2, FairOptions, Pnp, Polygon, Scheme, naive_normals};
/// // Seven points unevenly spaced on a circle of radius 3.
/// let pts: Vec<DVec2> = [0.0f64, 0.3, 1.4, 1.9, 3.0, 4.4, 5.0]
///     .iter().map(|&a| 3.0 * DVec2::from_angle(a)).collect();
/// let (naive, _) = naive_normals(&pts, true, &[])?;
/// let pnps: Vec<Pnp> = pts.iter().zip(&naive).map(|(&p, &n)| Pnp { p, n }).collect();
/// let fair = fair_normals(Polygon::new(&pnps, true), &FairOptions::new(Scheme::m4pt(), 5))?;
/// for (p, n) in pts.iter().zip(&fair.normals) {
///     assert!((*n - *p / 3.0).length() < 1e-9);
/// }
/// assert!(fair.bending < fair.bending_reference);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`FairError::FreeOutOfRange`] for a free index past the polygon;
/// [`FairError::Geom`] for what [`initial_normals`], the corners' checks
/// ([`checked_corners`](super::checked_corners)) or refining the reference
/// return.
pub fn fair_normals(polygon: Polygon<'_>, options: &FairOptions) -> Result<Fair, FairError> {
    let n = polygon.pnps.len();
    if let Some(free) = &options.free
        && let Some(&index) = free.iter().find(|&&i| i >= n)
    {
        return Err(FairError::FreeOutOfRange { index, len: n });
    }
    let points: Vec<DVec2> = polygon.pnps.iter().map(|q| q.p).collect();
    let sorted: Vec<usize> = checked_corners(n, polygon.closed, polygon.corners)?
        .iter()
        .map(|c| c.index)
        .collect();
    let mut is_free = vec![options.free.is_none(); n];
    if let Some(free) = &options.free {
        for &i in free {
            is_free[i] = true;
        }
    }
    for &c in &sorted {
        is_free[c] = false;
    }
    let (naive, _) = initial_normals(&points, polygon.closed, &sorted, NormalsMethod::Naive)?;
    let reference: Vec<DVec2> = (0..n)
        .map(|i| {
            if is_free[i] {
                naive[i]
            } else {
                polygon.pnps[i].n
            }
        })
        .collect();
    let given: Vec<DVec2> = polygon.pnps.iter().map(|q| q.n).collect();
    let mut solver = Solver::new(polygon, &sorted, options, &reference)?;
    let reference_result = solver.measure(&reference)?;
    let start = match options.start {
        FairStart::Given if solver.feasible(&given, &reference_result) => given.clone(),
        _ => reference.clone(),
    };
    solver.limits = Some(reference_result.limits());
    let energy_reference = solver.energy_of(&reference).unwrap_or(0.0);
    let done = |normals: Vec<DVec2>, solver: &Solver, energy: f64, m: &Measured| Fair {
        normals,
        reference: reference.clone(),
        energy_reference,
        energy,
        bending_reference: reference_result.bending,
        bending: m.bending,
        crossings_reference: reference_result.crossings,
        crossings: m.crossings,
        distance_reference: reference_result.distance,
        distance: m.distance,
        working_level: solver.working,
        evaluations: solver.evaluations,
    };
    let start_measured = solver.measure(&start)?;
    let start_energy = solver.energy_of(&start).unwrap_or(0.0);
    let vars: Vec<usize> = (0..n).filter(|&i| is_free[i]).collect();
    if vars.is_empty()
        || n < 3
        || !options.scheme.info().reads_normals
        || start_energy <= 0.0
        || !start_energy.is_finite()
    {
        return Ok(done(start, &solver, start_energy, &start_measured));
    }
    let problem = Problem::new(solver, start.clone(), vars, start_energy);
    let (problem, _report) = LevenbergMarquardt::new()
        .with_patience(40)
        .with_ftol(1e-12)
        .with_xtol(1e-12)
        .with_gtol(1e-14)
        .minimize(problem);
    let Problem {
        mut solver,
        normals,
        x,
        x0,
        ..
    } = problem;
    if x == x0 {
        return Ok(done(start, &solver, start_energy, &start_measured));
    }
    let measured = solver.measure(&normals)?;
    let energy = solver.energy_of(&normals);
    match energy {
        Some(e)
            if solver.feasible(&normals, &reference_result)
                && e <= start_energy
                && measured.bending <= reference_result.bending =>
        {
            Ok(done(normals, &solver, e, &measured))
        }
        _ => match solver.best.take() {
            Some((best, m)) => {
                let e = solver.energy_of(&best).unwrap_or(f64::NAN);
                Ok(done(best, &solver, e, &m))
            }
            None => Ok(done(start, &solver, start_energy, &start_measured)),
        },
    }
}

/// One open or closed piece of the polygon the scheme refines on its own.
struct Piece {
    /// Global index of the piece's first pair.
    start: usize,
    /// Number of pairs.
    len: usize,
    closed: bool,
    /// Whether its first pair is a corner (its normal the corner's `out`).
    starts_at_corner: bool,
}

/// The guarantees' measures of a configuration.
#[derive(Debug, Clone, Copy)]
struct Measured {
    crossings: usize,
    distance: f64,
    bending: f64,
}

/// The limits a configuration must meet.
#[derive(Debug, Clone)]
struct Limits {
    crossings: usize,
    distance: f64,
    bending: f64,
}

impl Measured {
    fn limits(&self) -> Limits {
        Limits {
            crossings: self.crossings,
            distance: FAIR_DISTANCE_FACTOR * self.distance,
            bending: self.bending,
        }
    }
}

/// The rows of a configuration: the energy rows `g` (centred), the
/// deviation rows `h`, the mean's weights `a`, the mean `κ̄` and `L`.
struct Rows {
    g: Vec<f64>,
    h: Vec<f64>,
    a: Vec<f64>,
    mean: f64,
    length: f64,
}

/// What the objective and the guarantees need of the polygon.
struct Solver<'a> {
    polygon: Polygon<'a>,
    scheme: Scheme,
    levels: u32,
    working: u32,
    energy: FairEnergy,
    pieces: Vec<Piece>,
    corner_out: Vec<Option<DVec2>>,
    control: Vec<DVec2>,
    limits: Option<Limits>,
    turn_limits: Vec<f64>,
    evaluations: usize,
    /// The feasible configuration met with the least bending energy below
    /// the reference's, and its measures.
    best: Option<(Vec<DVec2>, Measured)>,
}

impl<'a> Solver<'a> {
    fn new(
        polygon: Polygon<'a>,
        sorted: &[usize],
        options: &FairOptions,
        reference: &[DVec2],
    ) -> Result<Self, FairError> {
        let n = polygon.pnps.len();
        let mut corner_out = vec![None; n];
        for c in polygon.corners {
            corner_out[c.index] = Some(c.out);
        }
        let pieces: Vec<Piece> = if sorted.is_empty() || n < 2 {
            vec![Piece {
                start: 0,
                len: n,
                closed: polygon.closed,
                starts_at_corner: false,
            }]
        } else {
            pieces(n, polygon.closed, sorted)
                .into_iter()
                .map(|(start, len)| Piece {
                    start,
                    len,
                    closed: false,
                    starts_at_corner: corner_out[start].is_some(),
                })
                .collect()
        };
        let mut working = FAIR_WORKING_LEVEL;
        while working > 2 && (n << working) > FAIR_WORKING_SAMPLES {
            working -= 1;
        }
        let mut solver = Self {
            polygon,
            scheme: options.scheme,
            levels: options.levels,
            working,
            energy: options.energy,
            pieces,
            corner_out,
            control: polygon.pnps.iter().map(|q| q.p).collect(),
            limits: None,
            turn_limits: Vec::new(),
            evaluations: 0,
            best: None,
        };
        solver.turn_limits = solver
            .turns(reference)
            .into_iter()
            .map(|t| t.max(FAIR_MAX_EDGE_TURN))
            .collect();
        Ok(solver)
    }

    /// The pairs of piece `k` with the normals `normals`.
    fn piece_pnps(&self, k: usize, normals: &[DVec2]) -> Vec<Pnp> {
        let piece = &self.pieces[k];
        let n = self.polygon.pnps.len();
        (0..piece.len)
            .map(|l| {
                let i = (piece.start + l) % n;
                let normal = match (l, self.corner_out[i]) {
                    (0, Some(out)) if piece.starts_at_corner => out,
                    _ => normals[i],
                };
                Pnp {
                    p: self.polygon.pnps[i].p,
                    n: normal,
                }
            })
            .collect()
    }

    /// The normals' angle of every edge the scheme sees.
    fn turns(&self, normals: &[DVec2]) -> Vec<f64> {
        let mut out = Vec::new();
        for k in 0..self.pieces.len() {
            let q = self.piece_pnps(k, normals);
            let m = q.len();
            let edges = if self.pieces[k].closed {
                m
            } else {
                m.saturating_sub(1)
            };
            out.extend((0..edges).map(|e| normal_angle(q[e].n, q[(e + 1) % m].n)));
        }
        out
    }

    /// The guarantees' measures of `normals`, at the guarantee level.
    fn measure(&mut self, normals: &[DVec2]) -> Result<Measured, GeomError> {
        self.evaluations += 1;
        let pnps: Vec<Pnp> = self
            .polygon
            .pnps
            .iter()
            .zip(normals)
            .map(|(q, &n)| Pnp { p: q.p, n })
            .collect();
        let polygon = Polygon {
            pnps: &pnps,
            ..self.polygon
        };
        let chain = refine(polygon, self.scheme, self.levels)?;
        if let Some(index) = chain.pnps.iter().position(|q| !q.is_finite()) {
            return Err(GeomError::NonFinite { index });
        }
        let closed = self.polygon.closed;
        let pts: Vec<DVec2> = chain.pnps.iter().map(|q| q.p).collect();
        // The longest refined edge, as the analysis steps its distance.
        let m = pts.len();
        let edges = if closed { m } else { m.saturating_sub(1) };
        let step = (0..edges)
            .map(|j| (pts[(j + 1) % m] - pts[j]).length())
            .fold(0.0, f64::max);
        let distance = hausdorff_distance(&pts, &self.control, closed, step);
        let crossings = ChainTree::new(&pts, closed).self_intersections();
        let ends: Vec<usize> = chain.corners.iter().map(|c| c.index).collect();
        let bending = bending_sum(&pts, closed, &ends);
        Ok(Measured {
            crossings,
            distance,
            bending,
        })
    }

    /// Whether `normals` meet the limits measured on `reference`.
    fn feasible(&mut self, normals: &[DVec2], reference: &Measured) -> bool {
        let limits = reference.limits();
        self.meets(normals, &limits)
    }

    fn meets(&mut self, normals: &[DVec2], limits: &Limits) -> bool {
        let turns = self.turns(normals);
        if turns
            .iter()
            .zip(&self.turn_limits)
            .any(|(t, limit)| t.is_nan() || t > limit)
        {
            return false;
        }
        match self.measure(normals) {
            Ok(m) => {
                let ok = m.crossings <= limits.crossings && m.distance <= limits.distance;
                if ok && m.bending < self.best.as_ref().map_or(limits.bending, |b| b.1.bending) {
                    self.best = Some((normals.to_vec(), m));
                }
                ok
            }
            Err(_) => false,
        }
    }

    /// The objective `E` of `normals` at the working level, `None` where the
    /// scheme fails.
    fn energy_of(&self, normals: &[DVec2]) -> Option<f64> {
        let mut refined = Vec::new();
        for k in 0..self.pieces.len() {
            let q = self.piece_pnps(k, normals);
            let r = refine(
                Polygon::new(&q, self.pieces[k].closed),
                self.scheme,
                self.working,
            )
            .ok()?
            .pnps;
            refined.push(r);
        }
        let rows = self.rows(&refined);
        let (s, t) = (self.scale(rows.length), deviation_scale(rows.length));
        Some(
            rows.g.iter().map(|x| (s * x).powi(2)).sum::<f64>()
                + rows.h.iter().map(|x| (t * x).powi(2)).sum::<f64>(),
        )
    }

    /// The unscaled rows `g` of every piece's refined samples, and the total
    /// length `L`.
    fn rows(&self, refined: &[Vec<Pnp>]) -> Rows {
        let mut g = Vec::new();
        let mut h = Vec::new();
        let mut a = Vec::new();
        let mut length = 0.0;
        for (k, r) in refined.iter().enumerate() {
            let closed = self.pieces[k].closed;
            length += piece_length(r, closed);
            g.extend((0..r.len()).map(|j| row(self.energy, r, closed, j)));
            h.extend((0..r.len()).map(|j| deviation_row(r, closed, j)));
            a.extend((0..r.len()).map(|j| mean_weight(self.energy, r, closed, j)));
        }
        let (mean, _) = mean_of(&a, &g);
        // The energy rows about the mean: `g_j − κ̄ a_j`.
        for (g, a) in g.iter_mut().zip(&a) {
            *g -= mean * a;
        }
        Rows {
            g,
            h,
            a,
            mean,
            length,
        }
    }

    /// The factor `√L` (bending) or `L^{3/2}` (variation).
    fn scale(&self, length: f64) -> f64 {
        match self.energy {
            FairEnergy::Spread | FairEnergy::Bending => length.sqrt(),
            FairEnergy::Variation => length * length.sqrt(),
        }
    }

    /// `d scale / dL`.
    fn scale_slope(&self, length: f64) -> f64 {
        match self.energy {
            FairEnergy::Spread | FairEnergy::Bending => 0.5 / length.sqrt(),
            FairEnergy::Variation => 1.5 * length.sqrt(),
        }
    }
}

/// `Σ κ_j² (e_{j−1} + e_j)/2` over the samples with a curvature (not an open
/// end, not at `ends`), as the analysis sums the bending energy.
fn bending_sum(pts: &[DVec2], closed: bool, ends: &[usize]) -> f64 {
    let m = pts.len();
    if m < 3 {
        return 0.0;
    }
    (0..m)
        .filter(|j| ends.binary_search(j).is_err())
        .filter_map(|j| {
            let (a, c) = if closed {
                ((j + m - 1) % m, (j + 1) % m)
            } else if j == 0 || j + 1 == m {
                return None;
            } else {
                (j - 1, j + 1)
            };
            let k = menger_curvature(pts[a], pts[j], pts[c])?;
            Some(k * k * 0.5 * ((pts[j] - pts[a]).length() + (pts[c] - pts[j]).length()))
        })
        .sum()
}

/// The length of a refined piece.
fn piece_length(r: &[Pnp], closed: bool) -> f64 {
    let m = r.len();
    let edges = if closed { m } else { m.saturating_sub(1) };
    (0..edges)
        .map(|j| (r[(j + 1) % m].p - r[j].p).length())
        .sum()
}

/// The curvature at sample `j` of the refined piece `r`, `None` at an open
/// end or where it has none.
fn kappa(r: &[Pnp], closed: bool, j: usize) -> Option<f64> {
    let m = r.len();
    if m < 3 {
        return None;
    }
    let (a, c) = if closed {
        ((j + m - 1) % m, (j + 1) % m)
    } else if j == 0 || j + 1 >= m {
        return None;
    } else {
        (j - 1, j + 1)
    };
    menger_curvature(r[a].p, r[j].p, r[c].p)
}

/// The weight `a_j = √w_j` of sample `j` in the mean curvature `κ̄`
/// (0 where it has no curvature or the energy is not centred).
fn mean_weight(energy: FairEnergy, r: &[Pnp], closed: bool, j: usize) -> f64 {
    if energy != FairEnergy::Spread || kappa(r, closed, j).is_none() {
        return 0.0;
    }
    let m = r.len();
    let (a, c) = ((j + m - 1) % m, (j + 1) % m);
    (0.5 * ((r[j].p - r[a].p).length() + (r[c].p - r[j].p).length())).sqrt()
}

/// `κ̄ = Σ a_j g_j / Σ a_j²` and `Σ a_j²` (0 and 0 without weights).
fn mean_of(a: &[f64], g: &[f64]) -> (f64, f64) {
    let aa: f64 = a.iter().map(|x| x * x).sum();
    if aa > 0.0 {
        (a.iter().zip(g).map(|(x, y)| x * y).sum::<f64>() / aa, aa)
    } else {
        (0.0, 0.0)
    }
}

/// The weight `μ` of the normal deviation rows (see [`fair_normals`]).
const DEVIATION_WEIGHT: f64 = 1.0;

/// The factor `μ/√L` of the deviation rows.
fn deviation_scale(length: f64) -> f64 {
    DEVIATION_WEIGHT / length.sqrt()
}

/// `d (μ/√L) / dL`.
fn deviation_slope(length: f64) -> f64 {
    -0.5 * DEVIATION_WEIGHT / (length * length.sqrt())
}

/// The unscaled deviation row `h_j = (n_j · t_j)·√w_j` of sample `j`, with
/// `t_j` the tangent of the circle through it and its neighbours (0 at an
/// open end or where there is none).
fn deviation_row(r: &[Pnp], closed: bool, j: usize) -> f64 {
    let m = r.len();
    if m < 3 || (!closed && (j == 0 || j + 1 >= m)) {
        return 0.0;
    }
    let (a, c) = ((j + m - 1) % m, (j + 1) % m);
    let Some(t) = circle_tangent(r[a].p, r[j].p, r[c].p) else {
        return 0.0;
    };
    let w = 0.5 * ((r[j].p - r[a].p).length() + (r[c].p - r[j].p).length());
    r[j].n.dot(t) * w.sqrt()
}

/// The unscaled row `g_j` of sample `j` (see [`fair_normals`]).
fn row(energy: FairEnergy, r: &[Pnp], closed: bool, j: usize) -> f64 {
    let m = r.len();
    match energy {
        FairEnergy::Spread | FairEnergy::Bending => {
            let Some(k) = kappa(r, closed, j) else {
                return 0.0;
            };
            let (a, c) = ((j + m - 1) % m, (j + 1) % m);
            let w = 0.5 * ((r[j].p - r[a].p).length() + (r[c].p - r[j].p).length());
            k * w.sqrt()
        }
        FairEnergy::Variation => {
            let next = (j + 1) % m;
            if !closed && next == 0 {
                return 0.0;
            }
            let (Some(k0), Some(k1)) = (kappa(r, closed, j), kappa(r, closed, next)) else {
                return 0.0;
            };
            let e = (r[next].p - r[j].p).length();
            if e > 0.0 { (k1 - k0) / e.sqrt() } else { 0.0 }
        }
    }
}

/// The least-squares problem of the angles.
struct Problem<'a> {
    solver: Solver<'a>,
    /// The current normals of every pair.
    normals: Vec<DVec2>,
    /// Free index of each unknown.
    vars: Vec<usize>,
    /// Per unknown, its piece and its index there.
    places: Vec<(usize, usize)>,
    x: DVector<f64>,
    x0: DVector<f64>,
    /// Per piece, its refined pairs at the working level (`None`: the
    /// configuration breaks a guarantee or the scheme failed).
    refined: Option<Vec<Vec<Pnp>>>,
    /// The energy rows `g`, deviation rows `h` and the length `L` of
    /// `refined`.
    rows_now: Option<Rows>,
    /// `1/√E_start`: the rows are normalised by the start's energy.
    norm: f64,
    rows: usize,
}

impl<'a> Problem<'a> {
    fn new(solver: Solver<'a>, start: Vec<DVec2>, vars: Vec<usize>, start_energy: f64) -> Self {
        let n = start.len();
        let places = vars
            .iter()
            .map(|&i| {
                solver
                    .pieces
                    .iter()
                    .enumerate()
                    .find_map(|(k, piece)| {
                        let l = (i + n - piece.start) % n;
                        let inner = if piece.closed {
                            true
                        } else {
                            l < piece.len && !(l == 0 && piece.starts_at_corner)
                        };
                        inner.then_some((k, l))
                    })
                    .unwrap_or((0, i))
            })
            .collect();
        let x = DVector::from_iterator(
            vars.len(),
            vars.iter().map(|&i| start[i].y.atan2(start[i].x)),
        );
        let mut problem = Self {
            solver,
            normals: start,
            vars,
            places,
            x0: x.clone(),
            x,
            refined: None,
            rows_now: None,
            norm: 1.0 / start_energy.sqrt(),
            rows: 0,
        };
        problem.evaluate(false);
        problem.rows = problem.rows_now.as_ref().map_or(0, |r| r.g.len());
        problem
    }

    /// Refines the current normals at the working level; when `check`, also
    /// tests the guarantees.
    fn evaluate(&mut self, check: bool) {
        if check {
            let limits = self.solver.limits.clone();
            let normals = self.normals.clone();
            if let Some(limits) = limits
                && !self.solver.meets(&normals, &limits)
            {
                self.refined = None;
                return;
            }
        }
        let mut refined = Vec::with_capacity(self.solver.pieces.len());
        for k in 0..self.solver.pieces.len() {
            let q = self.solver.piece_pnps(k, &self.normals);
            match refine(
                Polygon::new(&q, self.solver.pieces[k].closed),
                self.solver.scheme,
                self.solver.working,
            ) {
                Ok(r) if r.pnps.iter().all(Pnp::is_finite) => refined.push(r.pnps),
                _ => {
                    self.refined = None;
                    return;
                }
            }
        }
        self.rows_now = Some(self.solver.rows(&refined));
        self.refined = Some(refined);
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.x.copy_from(x);
        for (j, &i) in self.vars.iter().enumerate() {
            self.normals[i] = DVec2::from_angle(x[j]);
        }
        self.evaluate(true);
    }

    fn params(&self) -> DVector<f64> {
        self.x.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let rows = self.rows;
        let mut r = DVector::from_element(2 * rows.max(1), PENALTY);
        if let (Some(_), Some(now)) = (&self.refined, &self.rows_now)
            && now.g.len() == rows
        {
            let s = self.solver.scale(now.length) * self.norm;
            let t = deviation_scale(now.length) * self.norm;
            for (k, (g, h)) in now.g.iter().zip(&now.h).enumerate() {
                r[k] = s * g;
                r[rows + k] = t * h;
            }
        }
        Some(r)
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let rows = self.rows;
        let mut jac = DMatrix::zeros(2 * rows.max(1), self.vars.len());
        let (Some(refined), Some(now)) = (&self.refined, &self.rows_now) else {
            return Some(jac);
        };
        if now.g.len() != rows {
            return Some(jac);
        }
        let solver = &self.solver;
        let s = solver.scale(now.length) * self.norm;
        let slope = solver.scale_slope(now.length) * self.norm;
        let t = deviation_scale(now.length) * self.norm;
        let t_slope = deviation_slope(now.length) * self.norm;
        let (_, aa) = mean_of(&now.a, &now.g);
        // Row offset of each piece.
        let mut offsets = Vec::with_capacity(refined.len());
        let mut acc = 0;
        for r in refined {
            offsets.push(acc);
            acc += r.len();
        }
        let mut works: Vec<Vec<Pnp>> = refined.clone();
        let mut piece_pnps: Vec<Vec<Pnp>> = (0..solver.pieces.len())
            .map(|k| solver.piece_pnps(k, &self.normals))
            .collect();
        // Per touched sample: the changes of the raw row `κ_j a_j`, of the
        // deviation row and of the weight `a_j`.
        let mut dg: Vec<(usize, f64, f64, f64)> = Vec::new();
        for (col, &(k, l)) in self.places.iter().enumerate() {
            let closed = solver.pieces[k].closed;
            let saved = piece_pnps[k][l];
            piece_pnps[k][l].n = DVec2::from_angle(self.x[col] + DIFF_STEP);
            let span = refine_update(
                &piece_pnps[k],
                closed,
                solver.scheme,
                solver.working,
                l,
                &mut works[k],
            );
            piece_pnps[k][l] = saved;
            let work = &mut works[k];
            let old = &refined[k];
            let Ok(span) = span else {
                work.copy_from_slice(old);
                continue;
            };
            let m = old.len();
            dg.clear();
            let mut dlength = 0.0;
            for range in span.ranges().into_iter().filter(|r| !r.is_empty()) {
                // Edges touching the range: from the one before it.
                let lo = range.start as isize - 2;
                let hi = range.end as isize + 2;
                for q in lo..hi {
                    let j = if closed {
                        q.rem_euclid(m as isize) as usize
                    } else if q < 0 || q >= m as isize {
                        continue;
                    } else {
                        q as usize
                    };
                    let d =
                        row(solver.energy, work, closed, j) - row(solver.energy, old, closed, j);
                    let e = deviation_row(work, closed, j) - deviation_row(old, closed, j);
                    let da = mean_weight(solver.energy, work, closed, j)
                        - mean_weight(solver.energy, old, closed, j);
                    dg.push((j, d, e, da));
                }
                let elo = range.start as isize - 1;
                for q in elo..range.end as isize {
                    let (a, b) = if closed {
                        (
                            q.rem_euclid(m as isize) as usize,
                            (q + 1).rem_euclid(m as isize) as usize,
                        )
                    } else if q < 0 || q + 1 >= m as isize {
                        continue;
                    } else {
                        (q as usize, q as usize + 1)
                    };
                    dlength += (work[b].p - work[a].p).length() - (old[b].p - old[a].p).length();
                }
            }
            // A range and its wrap may share an edge; the ranges of a span
            // meet only when it is everything, where the sum is redone.
            if span.is_everything() {
                dlength = piece_length(work, closed) - piece_length(old, closed);
            }
            // A touched sample is listed once per range it is near; keep
            // the first.
            dg.sort_by_key(|x| x.0);
            dg.dedup_by_key(|x| x.0);
            let dl = dlength / DIFF_STEP;
            // The mean's change: d(Σ a g_raw)/Σa² − 2κ̄ Σ a da/Σa², with
            // `g_raw = g + κ̄ a`.
            let dmean = if aa > 0.0 {
                let mut num = 0.0;
                for &(j, d, _, da) in &dg {
                    let ri = offsets[k] + j;
                    let a = now.a[ri];
                    let raw = now.g[ri] + now.mean * a;
                    num += da * raw + a * d - 2.0 * now.mean * a * da;
                }
                num / aa / DIFF_STEP
            } else {
                0.0
            };
            if dl != 0.0 || dmean != 0.0 {
                for (ri, (g, h)) in now.g.iter().zip(&now.h).enumerate() {
                    jac[(ri, col)] = slope * dl * g - s * dmean * now.a[ri];
                    jac[(rows + ri, col)] = t_slope * dl * h;
                }
            }
            for &(j, d, e, da) in &dg {
                let ri = offsets[k] + j;
                jac[(ri, col)] = slope * dl * now.g[ri] - s * dmean * now.a[ri]
                    + s * (d - now.mean * da) / DIFF_STEP;
                jac[(rows + ri, col)] = t_slope * dl * now.h[ri] + t * e / DIFF_STEP;
            }
            for range in span.ranges() {
                for q in range {
                    work[q] = old[q];
                }
            }
        }
        Some(jac)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pnps_of(points: &[DVec2], closed: bool) -> Vec<Pnp> {
        let (naive, _) = initial_normals(points, closed, &[], NormalsMethod::Naive).unwrap();
        points
            .iter()
            .zip(&naive)
            .map(|(&p, &n)| Pnp { p, n })
            .collect()
    }

    #[test]
    fn circle_points_get_the_circle_normals() {
        let pts: Vec<DVec2> = [0.0f64, 0.3, 1.4, 1.9, 3.0, 4.4, 5.0]
            .iter()
            .map(|&a| DVec2::new(1.0, 2.0) + 3.0 * DVec2::from_angle(a))
            .collect();
        let pnps = pnps_of(&pts, true);
        for scheme in [Scheme::m4pt(), Scheme::mlr(3)] {
            let fair =
                fair_normals(Polygon::new(&pnps, true), &FairOptions::new(scheme, 5)).unwrap();
            for (p, n) in pts.iter().zip(&fair.normals) {
                let radial = (*p - DVec2::new(1.0, 2.0)) / 3.0;
                assert!((*n - radial).length() < 1e-9, "{scheme:?} {n:?} {radial:?}");
            }
        }
    }
}
