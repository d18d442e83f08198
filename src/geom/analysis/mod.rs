//! The quality of a refined curve: curvature, normal deviation, the
//! per-level table with the paper's bounds, and a summary.
//!
//! Everything is computed on a refined polygon `q_0 … q_{N−1}` with its
//! refined normals `n_i` (a closed one wraps around):
//!
//! * [samples](#samples): arc length, signed Menger curvature, the three-point-circle
//!   tangent, normal deviation and the curvature comb's teeth, per sample,
//!   recomputable over an index range ([`Samples::update`]);
//! * [levels](#levels): `e^j`, `θ^j`, their ratios and the bounds of eq. 12, 13 and
//!   23 per level;
//! * [smoothness](#smoothness): the curvature jumps `D_j`, their rates and the G0/G1/G2
//!   verdict from the levels;
//! * [chain](#chain): a bounding-box tree over the polyline, in its order, for
//!   self-intersections and distances;
//! * [`fence`], [`robust_range`], [`robust_max_abs`],
//!   [`comb_curvature_limit`]: spans of values that a spike does not set
//!   (the plot's value axis, the combs' scale);
//! * this module: [`Summary`] and [`analyze`], which refines and measures in
//!   one go, and [`level_table`]; a polygon with corners has its levels
//!   measured as their pieces ([`chain_pieces`]).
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
//!
//! # Samples
//!
//! Per-sample quantities of a refined polygon: arc length `s_i`, signed
//! Menger curvature `κ_i`, the three-point-circle tangent `t_i`, its left
//! normal `N_i` and the normal deviation `δ_i`.
//!
//! ## Definitions
//!
//! For the samples `q_0 … q_{N−1}` (a closed polygon wraps around) with the
//! edges `u = q_i − q_{i−1}` and `v = q_{i+1} − q_i`:
//!
//! ```text
//! s_0 = 0,  s_i = s_{i−1} + |q_i − q_{i−1}|
//! κ_i = 2·(u × v) / (|u|·|v|·|u + v|)              (signed Menger curvature)
//! t_i = (u·|v|² + v·|u|²) / |u·|v|² + v·|u|²|      (tangent of the circle through the three)
//! N_i = R(π/2)·t_i                                  (left normal)
//! δ_i = asin(n_i · t_i)                             (normal deviation, radians)
//! ```
//!
//! `κ_i > 0` where the polyline turns counter-clockwise; `1/|κ_i|` is the
//! radius of the circle through `q_{i−1}, q_i, q_{i+1}`, so both `κ` and `t`
//! are exact on circle samples however unevenly they are spaced. `δ_i = 0`
//! means the refined normal is perpendicular to the curve.
//!
//! ## Degenerate cases (decided)
//!
//! * **Ends of an open polygon:** `κ` is `None` at `q_0` and `q_{N−1}`; `t` is
//!   the direction of the one edge there.
//! * **Coincident points:** where `u` or `v` is zero, or `u + v` is zero (the
//!   polyline returns to `q_{i−1}`), `κ_i` is `None`. The tangent then falls
//!   back to the one non-zero edge; with none (or at a cusp where
//!   `u·|v|² + v·|u|² = 0`) `t_i`, `N_i` and `δ_i` are `None`.
//! * **Fewer than three samples:** an open polygon of two has only ends; a
//!   closed polygon of two has `q_{i−1} = q_{i+1}`, so no curvature either. A
//!   single sample has neither tangent nor curvature.
//! * A value that overflows to a non-finite number is `None`, never NaN.
//! * **Inflections on straight stretches** ([`Samples::comb`]): on collinear
//!   samples `κ` is rounding, `±1e-15`-ish of either sign. A sample whose
//!   turning angle `asin(|κ_i|·|q_{i+1} − q_{i−1}|/2)` is below
//!   [`STRAIGHT_TURN`] has no sign; an inflection is a change of sign between
//!   two signed samples, marked in the middle of the unsigned ones between
//!   them (a straight stretch between a left and a right turn has one, in its
//!   middle; a straight line has none).
//!
//! ## Recomputing a part
//!
//! Sample `i` depends on `q_{i−1}, q_i, q_{i+1}` and `n_i` only, so
//! [`Samples::update`] recomputes the samples of an index range (widened by
//! one on each side) and the arc lengths from there on, and leaves the rest.
//!
//! # Levels
//!
//! The per-level table: the longest edge `e^j`, the largest normal angle
//! `θ^j`, their ratios to the level before, and the paper's bounds.
//!
//! ## Measured quantities (the paper's eq. 3 and 4)
//!
//! For the pairs `P_i^j = (p_i^j, n_i^j)` of level `j` (a closed polygon
//! includes its closing edge):
//!
//! ```text
//! e^j = max_i |p_{i+1}^j − p_i^j|            (max_edge)
//! θ^j = max_i θ(n_i^j, n_{i+1}^j)             (max_normal_angle, radians in [0, π])
//! ```
//!
//! and, for `j ≥ 1`, `edge_ratio = e^j / e^{j−1}` and
//! `angle_ratio = θ^j / θ^{j−1}` (`None` at level 0, and where the level
//! before has `e = 0` or `θ = 0`). Each row also has the curvature jump
//! `D_j` and its rate `r_j` of the smoothness verdict (see
//! [smoothness](#smoothness)).
//!
//! ## The bounds, each computed from the data of level `j − 1`
//!
//! For row `j ≥ 1` (none at level 0, and none for the linear twins, which the
//! paper does not bound):
//!
//! * **MLR, eq. 12** (Lemma 3.1): `θ^j ≤ θ^{j−1} / 2`. Given as
//!   [`Bounds::eq12_max_normal_angle`] `= θ^{j−1}/2`, a bound on `max_normal_angle`.
//! * **MLR of degree m, eq. 13**: `e^j ≤ η^j e^{j−1}` with
//!   `η^j ≤ ½·(1 / cos(θ^{j−1}/4))^m`. Given as [`Bounds::eq13_edge_ratio`],
//!   a bound on `edge_ratio`.
//! * **M4Pt, eq. 23** (Lemma 3.4): `e^j ≤ η e^{j−1}` with
//!   `η = ½·(1 + f(α_{i−1}) + f(α_{i+1})) / cos(5θ^{j−1}/16) + A`, where
//!   `α_i = θ(n_i^{j−1}, n_{i+1}^{j−1})`, `f(α) = sin(α/16) / sin(α/2)`
//!   (`f(0) = 1/8`, its limit) and `A = max_i f(α_i)`. The paper's proof
//!   bounds the two children of edge `i` by the bracket for that `i`; the
//!   value given, [`Bounds::eq23_edge_ratio`], is its maximum over the edges
//!   `i`, so it bounds `edge_ratio`.
//!
//! The paper proves these for bi-infinite data. For an open polygon the
//! ends follow this crate's rule (see [`refine`](crate::geom::refine)): the
//! MLR end pairs are repeated, and the M4Pt ghost pairs copy the end angles,
//! so `α_{−1} = α_0` and `α_{n−1} = α_{n−2}` here.
//!
//! ## A level in pieces: a polygon with corners
//!
//! A polygon with corners is refined as the chain of open pieces between
//! them (see [`refine`](crate::geom::refine)), and
//! at a corner the normal turns by the corner's angle at every level: taken
//! across a corner, `θ^j` would never halve. So a level is measured as its
//! [`Pieces`]: one piece, the whole polygon (open or closed), for a smooth
//! curve; the open pieces from one corner to the next, each starting with
//! its corner's outgoing normal and ending with the next one's incoming
//! normal, for a curve with corners. Then ([`pieces_row`])
//!
//! ```text
//! e^j = max_k e^j(piece k)        θ^j = max_k θ^j(piece k)
//! bound^j = max_k bound(piece k of level j − 1, as an open polygon, with its own θ)
//! D_j = max_k D_j(piece k)        (each piece open: its ends left out)
//! ```
//!
//! for each of the bounds above. Every edge of the chain is in exactly one
//! piece, so `e^j` is the whole chain's; and since each piece's `e` and `θ`
//! obey its own bound, the maxima obey the maximum of the bounds. With one
//! piece, the whole polygon, the row is [`level_row`]'s, bit for bit.
//!
//! # Smoothness
//!
//! A smoothness verdict from the levels: how the largest jump of the
//! curvature between neighbouring refined vertices changes from level to
//! level.
//!
//! ## Definitions
//!
//! At level `j`, with `κ_i^j` the signed Menger curvature at refined vertex
//! `i` (see [samples](#samples)):
//!
//! ```text
//! D_j = max_i |κ_{i+1}^j − κ_i^j|         (max_curvature_jump, over neighbouring vertices)
//! r_j = log2(D_{j−1} / D_j)               (curvature_jump_rate, j ≥ 1)
//! r̄   = (r_{L−1} + r_L) / 2               (the mean rate of the last two levels)
//! ```
//!
//! and the verdict at the last level `L ≥ 2`:
//!
//! | `r̄` | verdict | reading |
//! |---|---|---|
//! | `≥ 0.5` | **G2** | the jumps halve with each level: curvature continuous |
//! | `(−0.5, 0.5)` | **G1** | the jumps stay: the curvature jumps, the tangent does not |
//! | `≤ −0.5` | **G0** | the jumps double (the curvature grows like `1/h` at a tangent break) |
//!
//! Why these rates: on a curve whose curvature is Lipschitz, neighbouring
//! vertices `h` apart differ by `O(h)` in curvature and `h` halves per
//! level, so `r → 1`; where the curvature has a jump, `D_j` tends to the
//! jump, `r → 0`; at a tangent break of angle `φ` the Menger curvature of the
//! vertex there is about `φ / h`, so `D_j` doubles and `r → −1`.
//!
//! **It is an estimate from finitely many levels, not a proof.** Rates settle
//! slowly for some schemes (with naive normals, MLR m=2 climbs from −0.9
//! towards 0 over levels 5–9), a scheme whose curvature is continuous but not
//! Lipschitz (Hölder exponent below 1) reads between G1 and G2, and a curve
//! may be smooth everywhere but one place, which alone sets `D_j`.
//!
//! ## What is measured, and the degenerate cases (decided)
//!
//! * **Ends:** on an open polygon the vertices within `2^j` of either end at
//!   level `j` (what the first and last control edge became) are left out:
//!   this crate's end rules are not the scheme's interior rule. At level 0
//!   that leaves out just the two end vertices, which have no curvature.
//!   A closed polygon is measured all round (the closing edge included).
//! * **Corners:** the crate marks none. A vertex without a curvature
//!   (coincident neighbours, see [`menger_curvature`])
//!   breaks the chain: no jump is measured into or out of it. A tangent
//!   break the scheme makes (MLR m=1 at the control points) is *not*
//!   excluded: it is what the verdict is to find.
//! * **Rounding:** the Menger curvature of `a, b, c` with the edges `u, v`
//!   carries a rounding error of about `4ε·P/(|u|·|v|)` (`P` the size of the
//!   coordinates, `ε` the machine epsilon), which grows 4× per level. A jump
//!   not above `ROUNDING_SAFETY` times the two vertices' errors counts as
//!   0, so data on a circle or a line has `D_j = 0` instead of noise.
//! * `D_j` is `None` when no two neighbouring vertices are measured (too few
//!   pairs); `r_j` is `None` unless `D_{j−1} > 0` and `D_j > 0`.
//! * The verdict is `None` below 2 levels, and when `D_L` is `None`. When
//!   `D_L = 0` the curvature is constant to rounding: **G2**, with no rate.
//!   When a rate of the last two levels is missing otherwise (jumps that
//!   appear after a level without any), there is no verdict.
//!
//! # Chain
//!
//! A bounding-box tree over a polyline's segments, kept in their order along
//! the polyline: crossings of the polyline with itself, and the distance from
//! a point to it.
//!
//! ## The tree
//!
//! The segments are cut, in order, into blocks of `LEAF`; the blocks are the
//! leaves of a complete binary tree whose every node holds the bounding box
//! of its contiguous run of segments. Building it is `O(N)`.
//!
//! ## Crossings, and why most of the tree is never visited
//!
//! Let the *turning* of a run of segments be `Σ |φ_v|` over its inner
//! vertices, `φ_v` the angle between the two edges at `v`. **A run whose
//! turning is less than `π` has no crossing pair of non-adjacent segments.**
//! Suppose segments `i < j` of the run met at a point `X`. The path from `X`
//! along segment `i`, through the vertices `i+1 … j`, back along segment `j`
//! to `X` is a closed polygon, and a closed polygon turns by at least `2π` in
//! all (Fenchel's theorem, which holds for polygons). At `X` it turns by at
//! most `π`, so the vertices `i+1 … j` turn by at least `π`.
//!
//! So the count visits a node, or a pair of nodes, only when its boxes meet
//! and it is not a run (one node, or two neighbouring nodes) that turns by
//! less than `TURN_LIMIT` `= π/2`; the margin absorbs rounding. The turning
//! of a vertex between the edges `u`, `v` is over-estimated, cheaply and
//! safely, by `(π/2)·|u × v| / (|u|·|v|) = (π/2)·sin φ` where `u·v > 0` (then
//! `φ < π/2`, where `sin φ ≥ 2φ/π`), and taken as `π` elsewhere: where
//! `u·v ≤ 0`, or an edge has no length. A refined curve turns slowly
//! along most of its length, so the count costs about `O(N)` rather than the
//! `O(N²)` of all pairs; leaves whose boxes meet are compared pair by pair.
//!
//! ## Distances
//!
//! [`ChainTree::distance`] descends the tree nearer child first and skips
//! every node whose box is farther than the best segment found: the result is
//! the exact minimum over all segments.

mod chain;
mod levels;
mod samples;
mod smoothness;

use glam::DVec2;
use serde::Serialize;

pub use chain::{ChainTree, point_segment_distance, segments_cross};
pub use levels::{
    Bounds, LevelRow, PaperBounds, Pieces, bounds_after, level_row, level_row_after, normal_angle,
    pieces_row,
};
pub use samples::{
    CombTooth, STRAIGHT_TURN, Samples, circle_tangent, menger_curvature, thin_teeth,
};
pub use smoothness::{
    Continuity, Smoothness, curvature_jump_rate, max_curvature_jump, max_curvature_jump_of,
    smoothness,
};

mod distance;
mod robust;
pub use distance::{directed_distance, hausdorff_distance};
pub use robust::{comb_curvature_limit, fence, robust_max_abs, robust_range};

use super::pnp::validated;
use super::{GeomError, Pnp, Polygon, Refined, Scheme, refine_visiting};

/// The summary of one refined curve (see the [module documentation](crate::geom::analysis)).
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

/// Refines `polygon` by `levels` levels of `scheme` and samples the result:
/// [`analyze`]'s `refined` and `samples`, bit for bit, without its level
/// table and summary (the self-intersections and the Hausdorff distance are
/// most of its cost).
///
/// A polygon with corners is refined as the chain of pieces between them
/// ([`refine`](crate::geom::refine)), and the corners' samples are treated
/// as ends ([`Samples::end_at_corners`]).
///
/// # Errors
/// Whatever [`refine`](crate::geom::refine) returns for these arguments.
pub fn sample(polygon: Polygon<'_>, scheme: Scheme, levels: u32) -> Result<Sampled, GeomError> {
    let closed = polygon.closed;
    let chain = super::refine(polygon, scheme, levels)?;
    let mut samples = Samples::compute(&chain.pnps, closed);
    let at: Vec<usize> = chain.corners.iter().map(|c| c.index).collect();
    if !polygon.corners.is_empty() {
        samples.end_at_corners(&chain.pnps, &at);
    }
    Ok(Sampled {
        refined: chain.pnps,
        samples,
        corners: at,
    })
}

/// Refines `polygon` by `levels` levels of `scheme` and measures the result:
/// the refined pairs (the same as [`refine`](crate::geom::refine)'s), their [`Samples`], the
/// per-level table of levels `0..=levels` and the [`Summary`].
///
/// Without corners, the table's rows are measured on the levels
/// [`refine_visiting`] hands over while it
/// refines, so the curve is refined once; the last row is measured on the
/// refined pairs returned.
///
/// A polygon with corners has every level refined as the chain of pieces
/// between them (so the table's levels are the chain's, each made from the
/// control pairs), the samples with the corners treated as ends
/// ([`Samples::end_at_corners`]), so no curvature and no bending energy is
/// taken across a corner. Its table is [`level_table`]'s: each level
/// measured as its open pieces between the corners, so `θ^j`, the paper's
/// bounds and `D_j` take nothing across a corner.
///
/// # Errors
/// Whatever [`refine`](crate::geom::refine) returns for these arguments.
pub fn analyze(polygon: Polygon<'_>, scheme: Scheme, levels: u32) -> Result<Analysis, GeomError> {
    if polygon.corners.is_empty() {
        return analyze_smooth(polygon, scheme, levels);
    }
    let closed = polygon.closed;
    let mut rows = Vec::with_capacity(levels as usize + 1);
    let chain = level_table(polygon, scheme, levels, |row, _| {
        rows.push(*row);
    })?;
    let refined = chain.pnps;
    let mut samples = Samples::compute(&refined, closed);
    let at: Vec<usize> = chain.corners.iter().map(|c| c.index).collect();
    samples.end_at_corners(&refined, &at);
    Ok(Analysis {
        corners: at,
        ..finish(refined, samples, rows, polygon.pnps)
    })
}

/// [`analyze`] of a polygon without corners, refined once.
fn analyze_smooth(
    polygon: Polygon<'_>,
    scheme: Scheme,
    levels: u32,
) -> Result<Analysis, GeomError> {
    let Polygon {
        pnps: control,
        closed,
        ..
    } = polygon;
    let start = validated(control)?;
    let mut rows = Vec::with_capacity(levels as usize + 1);
    let mut last = level_row(0, &start, None, closed, scheme);
    rows.push(last);
    // The last level's curvature jump is taken from its samples below:
    // they hold its curvatures already.
    let mut deferred = false;
    let refined = refine_visiting(polygon, scheme, levels, |level, before, after| {
        let jump = if level == levels {
            deferred = true;
            None
        } else {
            max_curvature_jump(after, closed, level)
        };
        last = levels::level_row_with_jump(&last, level, after, before, closed, scheme, jump);
        rows.push(last);
    })?
    .pnps;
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

/// The per-level table of `polygon`, levels `0..=levels`: each level
/// refined from the control pairs ([`refine`](crate::geom::refine), through
/// the corners) and measured as its open pieces between the corners
/// ([`chain_pieces`], [`pieces_row`]: `e^j`, `θ^j` and `D_j` the largest of
/// the pieces', each bound the largest of the pieces' own, each piece an
/// open polygon). `visit` gets each row, in order, with the refined chain it
/// was measured on; the last level's chain is returned. Without corners the
/// one piece is the whole polygon, and the rows are [`analyze`]'s.
///
/// # Errors
/// Whatever [`refine`](crate::geom::refine) returns at the first level that
/// fails (the rows before it were visited).
pub fn level_table(
    polygon: Polygon<'_>,
    scheme: Scheme,
    levels: u32,
    mut visit: impl FnMut(&LevelRow, &Refined),
) -> Result<Refined, GeomError> {
    let closed = polygon.closed;
    let mut chain = super::refine(polygon, scheme, 0)?;
    let mut prev = chain_pieces(&chain, closed);
    let mut last = levels::pieces_row(None, 0, &prev, scheme);
    visit(&last, &chain);
    for level in 1..=levels {
        chain = super::refine(polygon, scheme, level)?;
        let cur = chain_pieces(&chain, closed);
        last = levels::pieces_row(Some((&last, &prev)), level, &cur, scheme);
        visit(&last, &chain);
        prev = cur;
    }
    Ok(chain)
}

/// The [`Analysis`] of the refined pairs, their samples and the level
/// table: the summary against the control pairs and the smoothness verdict
/// from the table, as [`analyze`] ends.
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
pub fn chain_pieces(chain: &Refined, closed: bool) -> Pieces {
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
            for scheme in [Scheme::mlr(3), Scheme::m4pt(), Scheme::L4pt] {
                let a = analyze(Polygon::new(&control, closed), scheme, 4).unwrap();
                let s = sample(Polygon::new(&control, closed), scheme, 4).unwrap();
                assert_eq!(s.refined, a.refined);
                assert_eq!(s.samples, a.samples);
                assert_eq!(s.samples.closed, closed);
            }
        }
        let mut bad = control.clone();
        bad[4].n = DVec2::ZERO;
        assert_eq!(
            sample(Polygon::new(&bad, true), Scheme::m4pt(), 3).unwrap_err(),
            analyze(Polygon::new(&bad, true), Scheme::m4pt(), 3).unwrap_err()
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
