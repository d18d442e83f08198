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
//! * [`chain`]: a bounding-box tree over the polyline, in its order, for
//!   self-intersections and distances;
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
//! `Q` and the control polygon `C` (both closed or both open). Each `sup` is
//! measured at the polyline's vertices and at points bisecting its edges
//! down to pieces no longer than `e^L` (the longest refined edge), skipping
//! what provably cannot raise it; since `d(·, X)` is 1-Lipschitz the value is
//! within `e^L / 2` of the continuous one, and never above it. A single
//! control point is its own polygon; with no points the distance is 0.

pub mod chain;
pub mod levels;
pub mod samples;

use glam::DVec2;
use serde::Serialize;

pub use chain::{ChainTree, point_segment_distance, segments_cross};
pub use levels::{Bounds, LevelRow, level_row, normal_angle};
pub use samples::{CombTooth, Samples, circle_tangent, menger_curvature};

use super::pnp::validated;
use super::{GeomError, Pnp, Scheme, refine_visiting};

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
    /// The refined pairs, exactly as [`refine`](crate::geom::refine) returns them.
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

/// How far [`ChainTree::walk`] goes from the last nearest segment.
const WALK_STEPS: usize = 8;

/// `sup d(·, tree)` over the polyline `points` in one ordered pass.
///
/// Every point measured gets an upper bound `u ≥ d` first, cheaply: the
/// distance to a segment near the last point's nearest one
/// ([`ChainTree::walk`]). Only where `u` exceeds the largest distance found
/// so far, `worst`, is the exact distance looked up in the tree (and `worst`
/// raised). So all vertices are covered; an edge longer than `step` is
/// bisected while `(u_a + u_b + length)/2 > worst` (the distance is
/// 1-Lipschitz along it), down to pieces of length `step`. The result is an
/// attained distance, so never above the continuous supremum, and at most
/// `step / 2` below it.
struct Directed<'a> {
    tree: &'a ChainTree,
    step: f64,
    worst: f64,
    /// The stretches of an edge still to cover (kept to reuse its memory).
    stack: Vec<(Probe, Probe)>,
}

/// A point measured, its bound `u ≥ d` and the segment it was found at.
type Probe = (DVec2, f64, usize);

impl Directed<'_> {
    /// An upper bound of `d(p, tree)`, exact where it could raise `worst`,
    /// searched from segment `hint`; with the segment it was found at.
    fn bound(&mut self, p: DVec2, hint: usize) -> (f64, usize) {
        // Most points are no farther from the hinted segment than `worst`:
        // one distance settles them.
        let at_hint = self.tree.segment_distance(p, hint);
        if at_hint <= self.worst {
            return (at_hint, hint);
        }
        let (u, near) = self.tree.walk(p, hint, WALK_STEPS);
        if u <= self.worst {
            return (u, near);
        }
        let (d, nearest) = self.tree.nearest(p, Some(near));
        self.worst = self.worst.max(d);
        (d, nearest)
    }

    /// The segment halfway between segments `i` and `j` along the tree's
    /// polyline (the shorter way round when it is closed).
    fn middle_segment(&self, i: usize, j: usize) -> usize {
        let count = self.tree.len();
        let (lo, hi) = (i.min(j), i.max(j));
        if self.tree.is_closed() && hi - lo > count / 2 {
            (hi + (count - (hi - lo)) / 2) % count
        } else {
            lo + (hi - lo) / 2
        }
    }

    /// Covers the edge `a → b` whose ends have the bounds `ua`, `ub`, found
    /// at segments `ha`, `hb`.
    fn edge(&mut self, a: Probe, b: Probe) {
        let mut stack = std::mem::take(&mut self.stack);
        stack.push((a, b));
        while let Some((a, b)) = stack.pop() {
            let len2 = (b.0 - a.0).length_squared();
            if len2 <= self.step * self.step {
                // Short enough (every edge of a refined curve is).
                continue;
            }
            let len = len2.sqrt();
            if 0.5 * (a.1 + b.1 + len) <= self.worst || !len.is_finite() {
                continue;
            }
            let m = a.0.lerp(b.0, 0.5);
            // Where the ends' nearest segments meet halfway, the middle's
            // nearest usually is.
            let (um, hm) = self.bound(m, self.middle_segment(a.2, b.2));
            let middle = (m, um, hm);
            stack.push((middle, b));
            stack.push((a, middle));
        }
        self.stack = stack;
    }
}

/// The directed distance `sup_{x ∈ P} d(x, tree)` over the polyline `P`
/// through `points` (see [`Directed`]).
fn directed_distance(points: &[DVec2], closed: bool, tree: &ChainTree, step: f64) -> f64 {
    let n = points.len();
    if n == 0 || tree.is_empty() {
        return 0.0;
    }
    let (_, hint) = tree.nearest(points[0], None);
    let mut pass = Directed {
        tree,
        step,
        worst: 0.0,
        stack: Vec::new(),
    };
    let (u, h) = pass.bound(points[0], hint);
    let first = (points[0], u, h);
    let mut last = first;
    for &p in &points[1..] {
        let (u, h) = pass.bound(p, last.2);
        let here = (p, u, h);
        pass.edge(last, here);
        last = here;
    }
    if closed && n >= 2 {
        pass.edge(last, first);
    }
    pass.worst
}

/// The Hausdorff distance between the polylines through `a` and `b` (both
/// `closed` or both open), found to within `step / 2` and never above it
/// (see [`Directed`]); 0 when either is empty.
#[must_use]
pub fn hausdorff_distance(a: &[DVec2], b: &[DVec2], closed: bool, step: f64) -> f64 {
    if a.is_empty() || b.is_empty() {
        return 0.0;
    }
    let to_b = directed_distance(a, closed, &ChainTree::new(b, closed), step);
    let to_a = directed_distance(b, closed, &ChainTree::new(a, closed), step);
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
    let (step, _) = levels::level_extent(refined, closed);
    // The crossings and the two directions of the distance are independent:
    // on two threads where rayon has them.
    let (tree, control_tree) = rayon::join(
        || ChainTree::new(&points, closed),
        || ChainTree::new(&control_points, closed),
    );
    let (self_intersections, distance_to_polygon) = rayon::join(
        || tree.self_intersections(),
        || {
            if points.is_empty() || control_points.is_empty() {
                return 0.0;
            }
            let (to_control, to_curve) = rayon::join(
                || directed_distance(&points, closed, &control_tree, step),
                || directed_distance(&control_points, closed, &tree, step),
            );
            to_control.max(to_curve)
        },
    );
    Summary {
        length: samples.length,
        area: closed.then(|| polygon_area(refined)),
        max_abs_curvature: max_k,
        bending_energy: energy,
        max_abs_normal_deviation: max_dev,
        self_intersections,
        distance_to_polygon,
    }
}

/// Refines `control` by `levels` levels of `scheme` and measures the result:
/// the refined pairs (the same as [`refine`](crate::geom::refine)'s), their [`Samples`], the
/// per-level table of levels `0..=levels` and the [`Summary`].
///
/// The table's rows are measured on the levels [`refine_visiting`] hands
/// over while it refines, so the curve is refined once; the last row is
/// measured on the refined pairs returned.
///
/// # Errors
/// Whatever [`refine`](crate::geom::refine) returns for these arguments.
pub fn analyze(
    control: &[Pnp],
    closed: bool,
    scheme: Scheme,
    levels: u32,
) -> Result<Analysis, GeomError> {
    let start = validated(control)?;
    let mut rows = Vec::with_capacity(levels as usize + 1);
    rows.push(level_row(0, &start, None, closed, scheme));
    let refined = refine_visiting(control, closed, scheme, levels, |level, before, after| {
        rows.push(level_row(level, after, Some(before), closed, scheme));
    })?;
    // Fewer than two pairs are not refined: their levels are all alike.
    for level in rows.len() as u32..=levels {
        rows.push(level_row(level, &refined, Some(&refined), closed, scheme));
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

#[cfg(test)]
mod tests {
    use super::*;

    /// `sup d(x, B)` over `A`'s vertices and points spaced at most `step` on
    /// its edges, against every segment of `B`: the definition, slowly.
    fn brute_directed(a: &[DVec2], b: &[DVec2], closed: bool, step: f64) -> f64 {
        let seg_count = |n: usize| if closed { n } else { n - 1 };
        let to_b = |p: DVec2| {
            (0..seg_count(b.len()))
                .map(|k| point_segment_distance(p, b[k], b[(k + 1) % b.len()]))
                .fold(f64::INFINITY, f64::min)
        };
        let mut worst = a.iter().map(|&p| to_b(p)).fold(0.0, f64::max);
        for k in 0..seg_count(a.len()) {
            let (p, q) = (a[k], a[(k + 1) % a.len()]);
            let pieces = ((q - p).length() / step).ceil() as usize;
            for t in 1..pieces {
                worst = worst.max(to_b(p.lerp(q, t as f64 / pieces as f64)));
            }
        }
        worst
    }

    /// Two wiggly curves, one far coarser than the other, and a polyline
    /// with a spike: the best-first search agrees with dense sampling to
    /// within `step / 2` in both directions.
    #[test]
    fn hausdorff_agrees_with_dense_sampling() {
        let curve = |n: usize, wiggle: f64, phase: f64| -> Vec<DVec2> {
            (0..n)
                .map(|i| {
                    let t = i as f64 / n as f64 * std::f64::consts::TAU;
                    (1.0 + wiggle * (5.0 * t + phase).sin()) * DVec2::from_angle(t)
                })
                .collect()
        };
        let mut spike = curve(40, 0.0, 0.0);
        spike[17] *= 1.7;
        let cases = [
            (curve(400, 0.05, 0.0), curve(23, 0.2, 1.0)),
            (curve(300, 0.1, 0.3), spike),
        ];
        let step = 1e-3;
        for (a, b) in cases {
            for closed in [true, false] {
                let fast = hausdorff_distance(&a, &b, closed, step);
                let slow =
                    brute_directed(&a, &b, closed, step).max(brute_directed(&b, &a, closed, step));
                assert!(slow > 0.05, "{slow}");
                assert!(
                    (fast - slow).abs() <= step / 2.0 + 1e-12,
                    "{fast} vs {slow}"
                );
            }
        }
    }
}
