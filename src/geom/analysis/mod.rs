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
//! * [`smoothness`](mod@smoothness): the curvature jumps `D_j`, their rates and the G0/G1/G2
//!   verdict from the levels;
//! * [`chain`]: a bounding-box tree over the polyline, in its order, for
//!   self-intersections and distances;
//! * [`fence`], [`robust_range`], [`robust_max_abs`],
//!   [`comb_curvature_limit`]: spans of values that a spike does not set
//!   (the plot's value axis, the combs' scale);
//! * this module: [`Summary`] and [`analyze`], which refines and measures in
//!   one go; [`analyze_with_corners`] and [`level_table_with_corners`] for a
//!   polygon with corners, whose levels are measured as their pieces
//!   ([`chain_pieces`]).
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
pub mod smoothness;

use glam::DVec2;
use serde::Serialize;

pub use chain::{ChainTree, point_segment_distance, segments_cross};
pub use levels::{Bounds, LevelRow, Pieces, level_row, level_row_after, normal_angle, pieces_row};
pub use samples::{
    CombTooth, STRAIGHT_TURN, Samples, circle_tangent, menger_curvature, thin_teeth,
};
pub use smoothness::{
    Continuity, Smoothness, curvature_jump_rate, max_curvature_jump, max_curvature_jump_of,
    smoothness,
};

mod robust;
pub use robust::{comb_curvature_limit, fence, robust_max_abs, robust_range};

use super::pnp::validated;
use super::{Corner, CornerRefined, GeomError, Pnp, Scheme, refine_visiting, refine_with_corners};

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
    /// The summary of the refined curve (length, area, curvature, normal
    /// deviation, self-intersections, distance to the polygon).
    pub summary: Summary,
    /// The smoothness verdict from the level table ([`smoothness()`]).
    pub smoothness: Option<Smoothness>,
    /// The indices in `refined` of the curve's corners, sorted (where
    /// `samples` has no curvature, as at an open end); empty for a smooth
    /// curve.
    pub corners: Vec<usize>,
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

/// The most polyline vertices [`ChainTree::vertices_within`] looks at for
/// one stretch of an edge.
const CHAIN_CAP: usize = 1024;

/// `sup d(·, tree)` over the polyline `points` in one ordered pass.
///
/// The algorithm is in [`directed_distance`]'s docs.
struct Directed<'a> {
    tree: &'a ChainTree,
    step: f64,
    /// `worst²`.
    worst2: f64,
    /// The stretches of an edge still to cover (kept to reuse its memory).
    stack: Vec<(Probe, Probe)>,
}

/// A point measured, its squared bound `u² ≥ d²` and the segment it was
/// found at (`u` is the distance to that segment).
type Probe = (DVec2, f64, usize);

impl Directed<'_> {
    /// A squared upper bound of `d(p, tree)²`, exact where it could raise
    /// `worst`, searched from segment `hint`; with the segment it was found
    /// at.
    fn bound(&mut self, p: DVec2, hint: usize) -> (f64, usize) {
        // Most points are no farther from the hinted segment than `worst`:
        // one test settles them, and `worst²` is their bound.
        if self.tree.segment_within2(p, hint, self.worst2) {
            return (self.worst2, hint);
        }
        let (u, near) = self.tree.walk2(p, hint, WALK_STEPS);
        if u <= self.worst2 {
            return (u, near);
        }
        let (d, nearest) = self.tree.nearest2(p, Some(near));
        self.worst2 = self.worst2.max(d);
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

    /// Covers the edge `a → b` between two measured points.
    #[inline]
    fn edge(&mut self, a: Probe, b: Probe) {
        // Short enough (every edge of a refined curve is).
        if (b.0 - a.0).length_squared() > self.step * self.step {
            self.long_edge(a, b);
        }
    }

    /// [`Directed::edge`] for an edge longer than `step`.
    fn long_edge(&mut self, a: Probe, b: Probe) {
        let mut stack = std::mem::take(&mut self.stack);
        stack.push((a, b));
        while let Some((a, b)) = stack.pop() {
            let len2 = (b.0 - a.0).length_squared();
            if len2 <= self.step * self.step {
                // Short enough (every edge of a refined curve is).
                continue;
            }
            let len = len2.sqrt();
            let worst = self.worst2.sqrt();
            if 0.5 * (a.1.sqrt() + b.1.sqrt() + len) <= worst || !len.is_finite() {
                continue;
            }
            let chain = self
                .tree
                .vertices_within((a.0, b.0), (a.2, b.2), worst, CHAIN_CAP);
            if chain == Some(true) {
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

/// `max(floor, sup_{x ∈ P} d(x, tree))` over the polyline `P` through
/// `points` (see below); `floor` only spares the work of proving
/// smaller values. Long polylines are cut in two, measured on two threads
/// where rayon has them.
///
/// Every point measured gets an upper bound `u ≥ d` first, cheaply: the
/// distance to a segment near the last point's nearest one
/// ([`ChainTree::walk`]). Only where `u` exceeds the largest distance found
/// so far, `worst`, is the exact distance looked up in the tree (and `worst`
/// raised). So all vertices are covered. An edge longer than `step` is
/// covered stretch by stretch: a stretch `ab` whose ends have the bounds
/// `u_a`, `u_b` (at segments `h_a`, `h_b`) is done when `(u_a + u_b +
/// |ab|)/2 ≤ worst` (the distance is 1-Lipschitz along it), or when the
/// tree's vertices between `h_a` and `h_b` all lie within `worst` of `ab`
/// (then every point of `ab` does, [`ChainTree::vertices_within`]);
/// otherwise it is bisected, down to pieces of length `step`. The result is
/// an attained distance, so never above the continuous supremum, and at
/// most `step / 2` below it. Distances are compared squared.
pub fn directed_distance(
    points: &[DVec2],
    closed: bool,
    tree: &ChainTree,
    step: f64,
    floor: f64,
) -> f64 {
    let n = points.len();
    if n == 0 || tree.is_empty() {
        return floor;
    }
    let closing = (closed && n >= 2).then_some(points[0]);
    if n >= PARALLEL_MIN_POINTS && rayon::current_num_threads() > 1 {
        // Both halves hold the vertex `mid`, so the edges into and out of it
        // are covered.
        let mid = n / 2;
        let (first, second) = rayon::join(
            || directed_run(&points[..=mid], None, tree, step, floor),
            || directed_run(&points[mid..], closing, tree, step, floor),
        );
        first.max(second)
    } else {
        directed_run(points, closing, tree, step, floor)
    }
}

/// Polylines with at least this many points are measured on two threads.
const PARALLEL_MIN_POINTS: usize = 1 << 16;

/// [`directed_distance`] over the open run `points`, and the edge from its
/// last point to `close_to` when given.
fn directed_run(
    points: &[DVec2],
    close_to: Option<DVec2>,
    tree: &ChainTree,
    step: f64,
    floor: f64,
) -> f64 {
    let Some(&start) = points.first() else {
        return floor;
    };
    let (_, hint) = tree.nearest2(start, None);
    let mut pass = Directed {
        tree,
        step,
        worst2: floor * floor,
        stack: Vec::new(),
    };
    let (u, h) = pass.bound(start, hint);
    let mut last = (start, u, h);
    // The nearest segment moves along the tree about as far from point to
    // point as it did last time: the next hint is extrapolated.
    let mut stride = 0;
    let measure = |pass: &mut Directed, p: DVec2, last: Probe, stride: usize| {
        let hint = tree.advance(last.2, stride);
        let (u, h) = pass.bound(p, hint);
        (p, u, h)
    };
    for &p in &points[1..] {
        let here = measure(&mut pass, p, last, stride);
        stride = tree.offset(last.2, here.2);
        pass.edge(last, here);
        last = here;
    }
    if let Some(end) = close_to {
        let here = measure(&mut pass, end, last, stride);
        pass.edge(last, here);
    }
    floor.max(pass.worst2.sqrt())
}

/// The Hausdorff distance between the polylines through `a` and `b` (both
/// `closed` or both open), found to within `step / 2` and never above it
/// (see [`directed_distance`]); 0 when either is empty. The second direction starts
/// from the first's value: only a larger one matters.
#[must_use]
pub fn hausdorff_distance(a: &[DVec2], b: &[DVec2], closed: bool, step: f64) -> f64 {
    if a.is_empty() || b.is_empty() {
        return 0.0;
    }
    let to_b = directed_distance(a, closed, &ChainTree::new(b, closed), step, 0.0);
    directed_distance(b, closed, &ChainTree::new(a, closed), step, to_b)
}

/// Samples per block of [`curvature_sums`].
const SUM_BLOCK: usize = 1 << 14;

/// `max |κ_i|`, `Σ κ_i² · (s_{i+1} − s_{i−1})/2` and `max |δ_i|` over the
/// samples; the sum block by block in index order (the same value whatever
/// the threads), each edge measured once.
fn curvature_sums(refined: &[Pnp], samples: &Samples) -> (f64, f64, f64) {
    let n = refined.len().min(samples.len());
    let closed = samples.closed;
    let block = |b: usize| {
        let range = b * SUM_BLOCK..((b + 1) * SUM_BLOCK).min(n);
        let edge = |i: usize| -> f64 {
            // The edge from `i` to `i + 1` (wrapping when closed; 0 past an
            // open end).
            match (i + 1 < n, closed && n >= 2) {
                (true, _) => (refined[i + 1].p - refined[i].p).length(),
                (false, true) => (refined[0].p - refined[i].p).length(),
                (false, false) => 0.0,
            }
        };
        let mut behind = match range.start {
            0 if closed && n >= 2 => edge(n - 1),
            0 => 0.0,
            i => edge(i - 1),
        };
        let (mut max_k, mut energy, mut max_dev) = (0.0_f64, 0.0, 0.0_f64);
        for i in range {
            let ahead = edge(i);
            if let Some(k) = samples.curvature[i] {
                max_k = max_k.max(k.abs());
                energy += k * k * (0.5 * (behind + ahead));
            }
            if let Some(d) = samples.normal_deviation[i] {
                max_dev = max_dev.max(d.abs());
            }
            behind = ahead;
        }
        (max_k, energy, max_dev)
    };
    let blocks = n.div_ceil(SUM_BLOCK);
    let parts: Vec<(f64, f64, f64)> = if blocks > 1 && rayon::current_num_threads() > 1 {
        use rayon::prelude::*;
        (0..blocks).into_par_iter().map(block).collect()
    } else {
        (0..blocks).map(block).collect()
    };
    parts.iter().fold((0.0, 0.0, 0.0), |(k, e, d), p| {
        (k.max(p.0), e + p.1, d.max(p.2))
    })
}

/// The summary of the refined polygon `refined` with its `samples`, against
/// the control polygon `control`.
#[must_use]
pub fn summarize(refined: &[Pnp], samples: &Samples, control: &[Pnp]) -> Summary {
    let closed = samples.closed;
    let (step, _) = levels::level_extent(refined, closed);
    // The curvature sums, the crossings and the distance are independent:
    // on two threads where rayon has them.
    let ((max_k, energy, max_dev), (self_intersections, distance_to_polygon)) = rayon::join(
        || curvature_sums(refined, samples),
        || {
            let points: Vec<DVec2> = refined.iter().map(|q| q.p).collect();
            let control_points: Vec<DVec2> = control.iter().map(|q| q.p).collect();
            let (tree, control_tree) = rayon::join(
                || ChainTree::from_vec(points, closed),
                || ChainTree::from_vec(control_points, closed),
            );
            rayon::join(
                || tree.self_intersections(),
                || {
                    if tree.points().is_empty() || control_tree.points().is_empty() {
                        return 0.0;
                    }
                    // The curve's vertices first: their sup is usually most
                    // of the distance, and it spares the control polygon's
                    // edges most of their bisection.
                    let to_control =
                        directed_distance(tree.points(), closed, &control_tree, step, 0.0);
                    directed_distance(control_tree.points(), closed, &tree, step, to_control)
                },
            )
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

/// The refined pairs and their [`Samples`]: the part of an [`Analysis`] a
/// per-sample listing needs.
#[derive(Debug, Clone, PartialEq)]
pub struct Sampled {
    /// The refined pairs, exactly as [`refine`](crate::geom::refine) returns them.
    pub refined: Vec<Pnp>,
    /// Per-sample quantities of `refined`.
    pub samples: Samples,
    /// The indices in `refined` of the curve's corners, sorted; empty for a
    /// smooth curve ([`Analysis::corners`]).
    pub corners: Vec<usize>,
}

/// Refines `control` by `levels` levels of `scheme` and samples the result:
/// [`analyze`]'s `refined` and `samples`, bit for bit, without its level
/// table and summary (the self-intersections and the Hausdorff distance are
/// most of its cost).
///
/// # Errors
/// Whatever [`refine`](crate::geom::refine) returns for these arguments.
pub fn sample(
    control: &[Pnp],
    closed: bool,
    scheme: Scheme,
    levels: u32,
) -> Result<Sampled, GeomError> {
    let refined = crate::geom::refine(control, closed, scheme, levels)?;
    let samples = Samples::compute(&refined, closed);
    Ok(Sampled {
        refined,
        samples,
        corners: Vec::new(),
    })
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
    let mut last = level_row(0, &start, None, closed, scheme);
    rows.push(last);
    // The last level's curvature jump is taken from its samples below:
    // they hold its curvatures already.
    let mut deferred = false;
    let refined = refine_visiting(control, closed, scheme, levels, |level, before, after| {
        let jump = if level == levels {
            deferred = true;
            None
        } else {
            max_curvature_jump(after, closed, level)
        };
        last = levels::level_row_with_jump(&last, level, after, before, closed, scheme, jump);
        rows.push(last);
    })?;
    // Fewer than two pairs are not refined: their levels are all alike.
    for level in rows.len() as u32..=levels {
        last = level_row_after(&last, level, &refined, &refined, closed, scheme);
        rows.push(last);
    }
    let samples = Samples::compute(&refined, closed);
    if deferred {
        let jump = smoothness::max_curvature_jump_of(&refined, &samples.curvature, closed, levels);
        let before = rows
            .len()
            .checked_sub(2)
            .and_then(|b| rows.get(b))
            .map(|r| r.max_curvature_jump);
        if let Some(row) = rows.last_mut() {
            row.max_curvature_jump = jump;
            row.curvature_jump_rate = curvature_jump_rate(before.flatten(), jump);
        }
    }
    Ok(finish(refined, samples, rows, control))
}

/// [`sample`] of a polygon with corners: refined as the chain of pieces
/// between them ([`refine_with_corners`]),
/// and the corners' samples treated as ends ([`Samples::end_at_corners`]).
/// Without corners, [`sample`].
///
/// # Errors
/// Whatever [`refine_with_corners`]
/// returns.
pub fn sample_with_corners(
    control: &[Pnp],
    closed: bool,
    corners: &[Corner],
    scheme: Scheme,
    levels: u32,
) -> Result<Sampled, GeomError> {
    if corners.is_empty() {
        return sample(control, closed, scheme, levels);
    }
    let chain = refine_with_corners(control, closed, corners, scheme, levels)?;
    let mut samples = Samples::compute(&chain.pnps, closed);
    let at: Vec<usize> = chain.corners.iter().map(|c| c.index).collect();
    samples.end_at_corners(&chain.pnps, &at);
    Ok(Sampled {
        refined: chain.pnps,
        samples,
        corners: at,
    })
}

/// [`analyze`] of a polygon with corners: every level refined as the chain
/// of pieces between them (so the table's levels are the chain's, each made
/// from the control pairs), the samples with the corners treated as ends
/// ([`Samples::end_at_corners`]), so no curvature and no bending energy is
/// taken across a corner. Without corners, [`analyze`].
///
/// The table is [`level_table_with_corners`]'s: each level measured as its
/// open pieces between the corners, so `θ^j`, the paper's bounds and `D_j`
/// take nothing across a corner.
///
/// # Errors
/// Whatever [`refine_with_corners`]
/// returns.
pub fn analyze_with_corners(
    control: &[Pnp],
    closed: bool,
    corners: &[Corner],
    scheme: Scheme,
    levels: u32,
) -> Result<Analysis, GeomError> {
    if corners.is_empty() {
        return analyze(control, closed, scheme, levels);
    }
    let mut rows = Vec::with_capacity(levels as usize + 1);
    let chain = level_table_with_corners(control, closed, corners, scheme, levels, |row, _| {
        rows.push(*row);
    })?;
    let refined = chain.pnps;
    let mut samples = Samples::compute(&refined, closed);
    let at: Vec<usize> = chain.corners.iter().map(|c| c.index).collect();
    samples.end_at_corners(&refined, &at);
    Ok(Analysis {
        corners: at,
        ..finish(refined, samples, rows, control)
    })
}

/// The per-level table of a polygon with corners, levels `0..=levels`:
/// each level refined through the corners from the control pairs
/// ([`refine_with_corners`]) and measured
/// as its open pieces between them ([`chain_pieces`],
/// [`levels::pieces_row`]: `e^j`, `θ^j` and `D_j` the largest of the
/// pieces', each bound the largest of the pieces' own, each piece an open
/// polygon). `visit` gets each row, in order, with the refined chain it was
/// measured on; the last level's chain is returned. Without corners the one
/// piece is the whole polygon, and the rows are [`analyze`]'s.
///
/// # Errors
/// Whatever [`refine_with_corners`]
/// returns at the first level that fails (the rows before it were visited).
pub fn level_table_with_corners(
    control: &[Pnp],
    closed: bool,
    corners: &[Corner],
    scheme: Scheme,
    levels: u32,
    mut visit: impl FnMut(&LevelRow, &CornerRefined),
) -> Result<CornerRefined, GeomError> {
    let mut chain = refine_with_corners(control, closed, corners, scheme, 0)?;
    let mut prev = chain_pieces(&chain, closed);
    let mut last = levels::pieces_row(None, 0, &prev, scheme);
    visit(&last, &chain);
    for level in 1..=levels {
        chain = refine_with_corners(control, closed, corners, scheme, level)?;
        let cur = chain_pieces(&chain, closed);
        last = levels::pieces_row(Some((&last, &prev)), level, &cur, scheme);
        visit(&last, &chain);
        prev = cur;
    }
    Ok(chain)
}

/// The [`Analysis`] of the refined pairs, their samples and the level
/// table: the summary against the control pairs and the smoothness verdict
/// from the table, as [`analyze`] and [`analyze_with_corners`] end.
fn finish(refined: Vec<Pnp>, samples: Samples, rows: Vec<LevelRow>, control: &[Pnp]) -> Analysis {
    let summary = summarize(&refined, &samples, control);
    let smoothness = smoothness::smoothness(&rows);
    Analysis {
        refined,
        samples,
        levels: rows,
        summary,
        smoothness,
        corners: Vec::new(),
    }
}

/// A refined chain cut into the pieces its level row is measured on: with
/// corners, the open pieces from one corner (or an open chain's end) to the
/// next, each starting with its corner's refined outgoing normal
/// ([`RefinedCorner::out`](crate::geom::RefinedCorner::out)) and ending
/// with the next corner's incoming one (the pair stored there); a closed
/// chain's last piece runs on through index 0, its first corner. Without
/// corners, the whole chain, `closed` or open.
#[must_use]
pub fn chain_pieces(chain: &CornerRefined, closed: bool) -> Pieces {
    let q = &chain.pnps;
    let n = q.len();
    if chain.corners.is_empty() || n < 2 {
        return Pieces::whole(q.clone(), closed);
    }
    // Where the pieces start, each with its outgoing normal when it is a
    // corner.
    let mut cuts: Vec<(usize, Option<DVec2>)> = chain
        .corners
        .iter()
        .map(|c| (c.index, Some(c.out)))
        .collect();
    if !closed {
        cuts.insert(0, (0, None));
        cuts.push((n - 1, None));
    }
    cuts.dedup_by_key(|c| c.0);
    let count = if closed { cuts.len() } else { cuts.len() - 1 };
    let pieces = (0..count)
        .map(|k| {
            let (a, out) = cuts[k];
            let mut piece: Vec<Pnp> = match cuts.get(k + 1) {
                Some(&(b, _)) if b > a => q[a..=b].to_vec(),
                // A closed chain's last piece runs on through index 0.
                _ => q[a..].iter().chain(q.first()).copied().collect(),
            };
            if let (Some(out), Some(first)) = (out, piece.first_mut()) {
                first.n = out;
            }
            piece
        })
        .collect();
    Pieces::open(pieces)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`sample`] gives [`analyze`]'s refined pairs and samples, open and
    /// closed, for a non-linear and a linear scheme; and its errors.
    #[test]
    fn sample_is_the_analysis_without_table_and_summary() {
        let control: Vec<Pnp> = (0..9)
            .map(|i| {
                let t = f64::from(i) * 0.7;
                Pnp::new(
                    DVec2::new(t.cos() * (2.0 + t.sin()), t.sin() * 1.5 + 0.1 * t),
                    DVec2::from_angle(1.3 * t),
                )
                .unwrap()
            })
            .collect();
        for closed in [false, true] {
            for scheme in [Scheme::Mlr { m: 3 }, Scheme::M4pt, Scheme::L4pt] {
                let a = analyze(&control, closed, scheme, 4).unwrap();
                let s = sample(&control, closed, scheme, 4).unwrap();
                assert_eq!(s.refined, a.refined);
                assert_eq!(s.samples, a.samples);
                assert_eq!(s.samples.closed, closed);
            }
        }
        let mut bad = control.clone();
        bad[4].n = DVec2::ZERO;
        assert_eq!(
            sample(&bad, true, Scheme::M4pt, 3).unwrap_err(),
            analyze(&bad, true, Scheme::M4pt, 3).unwrap_err()
        );
    }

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
