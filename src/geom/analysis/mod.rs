//! The quality of a refined curve: curvature, normal deviation, the
//! per-level table with the paper's bounds, and a summary.
//!
//! Everything is computed on a refined polygon `q_0 … q_{N−1}` with its
//! refined normals `n_i` (a closed one wraps around):
//!
//! * [`samples`]: arc length, signed Menger curvature, the three-point-circle
//!   tangent, normal deviation and the curvature comb's teeth, per sample,
//!   recomputable over an index range ([`Samples::update`]);
//! * [`levels`]: `e^j`, `θ^j`, their ratios and the bounds of eq. 12, 13 and
//!   23 per level;
//! * [`grid`]: a uniform segment grid for self-intersections and distances;
//! * this module: [`Summary`] and [`analyze`], which refines and measures in
//!   one go.
//!
//! # Summary
//!
//! ```text
//! length                    s_N (closed: the closing edge included)
//! area                      |½ Σ q_i × q_{i+1}|, closed only
//! max_abs_curvature         max |κ_i| (0 where no sample has a curvature)
//! bending_energy            Σ κ_i² · (s_{i+1} − s_{i−1})/2
//! max_abs_normal_deviation  max |δ_i| (0 where no sample has one)
//! self_intersections        crossing pairs of non-adjacent segments
//! distance_to_polygon       Hausdorff distance, refined polyline ↔ control polygon
//! ```
//!
//! `bending_energy` sums over the samples that have a curvature, with
//! `(s_{i+1} − s_{i−1})/2` the mean of the two edges at `q_i` (wrapping when
//! closed). `distance_to_polygon` is
//! `max(sup_{x ∈ Q} d(x, C), sup_{y ∈ C} d(y, Q))` for the refined polyline
//! `Q` and the control polygon `C` (both closed or both open); each `sup` is
//! taken over points spaced at most `e^L` (the longest refined edge) along
//! the polyline, the vertices included, so since `d(·, X)` is 1-Lipschitz the
//! value is within `e^L / 2` of the continuous one, and never above it. A
//! single control point is its own polygon; with no points the distance is 0.

pub mod grid;
pub mod levels;
pub mod samples;

use glam::DVec2;
use serde::Serialize;

pub use grid::SegmentGrid;
pub use levels::{Bounds, LevelRow, level_row, normal_angle};
pub use samples::{CombTooth, Samples, circle_tangent, menger_curvature};

use super::pnp::validated;
use super::{GeomError, Pnp, Scheme, refine};

/// The summary of one refined curve (see the [module documentation](self)).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Summary {
    /// The length of the refined polyline.
    pub length: f64,
    /// The enclosed area, absolute (`None` for an open curve).
    pub area: Option<f64>,
    /// `max |κ_i|`.
    pub max_abs_curvature: f64,
    /// `Σ κ_i² · (s_{i+1} − s_{i−1})/2`.
    pub bending_energy: f64,
    /// `max |δ_i|`, radians.
    pub max_abs_normal_deviation: f64,
    /// Crossing pairs of non-adjacent segments of the refined polyline.
    pub self_intersections: usize,
    /// Hausdorff distance between the refined polyline and the control
    /// polygon.
    pub distance_to_polygon: f64,
}

/// Everything [`analyze`] measures for one curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The refined pairs, exactly as [`refine`] returns them.
    pub refined: Vec<Pnp>,
    /// Per-sample quantities of `refined`.
    pub samples: Samples,
    /// One row per level `0..=levels`.
    pub levels: Vec<LevelRow>,
    /// The summary.
    pub summary: Summary,
}

/// The absolute area of the closed polygon through `q` (shoelace).
#[must_use]
pub fn polygon_area(q: &[Pnp]) -> f64 {
    let n = q.len();
    let twice: f64 = (0..n).map(|i| q[i].p.perp_dot(q[(i + 1) % n].p)).sum();
    (0.5 * twice).abs()
}

/// The directed distance `sup_{x ∈ P} d(x, grid)` over the polyline `P`
/// through `points`, sampled at spacing at most `step` (vertices included).
fn directed_distance(points: &[DVec2], closed: bool, grid: &SegmentGrid, step: f64) -> f64 {
    let n = points.len();
    let mut worst = points.iter().map(|&p| grid.distance(p)).fold(0.0, f64::max);
    let edges = if closed && n >= 2 {
        n
    } else {
        n.saturating_sub(1)
    };
    if step > 0.0 && step.is_finite() {
        for k in 0..edges {
            let (a, b) = (points[k], points[(k + 1) % n]);
            let pieces = ((b - a).length() / step).ceil();
            if pieces > 1.0 && pieces < 1e9 {
                for t in 1..pieces as usize {
                    worst = worst.max(grid.distance(a.lerp(b, t as f64 / pieces)));
                }
            }
        }
    }
    worst
}

/// The Hausdorff distance between the polylines through `a` and `b` (both
/// `closed` or both open), each sampled at spacing at most `step`; 0 when
/// either is empty.
#[must_use]
pub fn hausdorff_distance(a: &[DVec2], b: &[DVec2], closed: bool, step: f64) -> f64 {
    if a.is_empty() || b.is_empty() {
        return 0.0;
    }
    let grid_of = |pts: &[DVec2]| {
        if pts.len() == 1 {
            // A lone point: the degenerate segment from it to itself.
            SegmentGrid::new(&[pts[0], pts[0]], false)
        } else {
            SegmentGrid::new(pts, closed)
        }
    };
    let to_b = directed_distance(a, closed, &grid_of(b), step);
    let to_a = directed_distance(b, closed, &grid_of(a), step);
    to_a.max(to_b)
}

/// The summary of the refined polygon `refined` with its `samples`, against
/// the control polygon `control`.
#[must_use]
pub fn summarize(refined: &[Pnp], samples: &Samples, control: &[Pnp]) -> Summary {
    let closed = samples.closed;
    let mut max_k = 0.0_f64;
    let mut energy = 0.0;
    for (i, k) in samples.curvature.iter().enumerate() {
        if let Some(k) = *k {
            max_k = max_k.max(k.abs());
            energy += k * k * samples.half_span(refined, i);
        }
    }
    let max_dev = samples
        .normal_deviation
        .iter()
        .flatten()
        .fold(0.0_f64, |m, d| m.max(d.abs()));
    let points: Vec<DVec2> = refined.iter().map(|q| q.p).collect();
    let control_points: Vec<DVec2> = control.iter().map(|q| q.p).collect();
    let grid = SegmentGrid::new(&points, closed);
    let (step, _) = levels::level_extent(refined, closed);
    Summary {
        length: samples.length,
        area: closed.then(|| polygon_area(refined)),
        max_abs_curvature: max_k,
        bending_energy: energy,
        max_abs_normal_deviation: max_dev,
        self_intersections: grid.self_intersections(closed),
        distance_to_polygon: hausdorff_distance(&points, &control_points, closed, step),
    }
}

/// Refines `control` by `levels` levels of `scheme` and measures the result:
/// the refined pairs (the same as [`refine`]'s), their [`Samples`], the
/// per-level table of levels `0..=levels` and the [`Summary`].
///
/// The table's levels `0..levels` are refined one level at a time; its last
/// row is measured on the refined pairs returned.
///
/// # Errors
/// Whatever [`refine`] returns for these arguments.
pub fn analyze(
    control: &[Pnp],
    closed: bool,
    scheme: Scheme,
    levels: u32,
) -> Result<Analysis, GeomError> {
    let refined = refine(control, closed, scheme, levels)?;
    let mut rows = Vec::with_capacity(levels as usize + 1);
    let mut cur = validated(control)?;
    rows.push(level_row(0, &cur, None, closed, scheme));
    for level in 1..levels {
        let next = refine(&cur, closed, scheme, 1)?;
        rows.push(level_row(level, &next, Some(&cur), closed, scheme));
        cur = next;
    }
    if levels > 0 {
        rows.push(level_row(levels, &refined, Some(&cur), closed, scheme));
    }
    let samples = Samples::compute(&refined, closed);
    let summary = summarize(&refined, &samples, control);
    Ok(Analysis {
        refined,
        samples,
        levels: rows,
        summary,
    })
}
