//! The per-level table: the longest edge `e^j`, the largest normal angle
//!
//! Its math and decided cases are in the docs of `geom::analysis`,
//! section "Levels" (this module is private).

use glam::DVec2;
use serde::Serialize;

use super::smoothness::{curvature_jump_rate, max_curvature_jump};
use crate::geom::{Average, Pnp, Scheme};

/// One row of the per-level table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LevelRow {
    /// The level `j`, 0 for the control polygon.
    pub level: u32,
    /// `e^j`, the longest edge.
    pub max_edge: f64,
    /// `θ^j`, the largest angle between neighbouring normals (radians).
    pub max_normal_angle: f64,
    /// `e^j / e^{j−1}`.
    pub edge_ratio: Option<f64>,
    /// `θ^j / θ^{j−1}`.
    pub angle_ratio: Option<f64>,
    /// The paper's bounds for this level.
    pub bounds: Bounds,
    /// `D_j`, the largest jump of the Menger curvature between neighbouring
    /// vertices, ends excluded ([`max_curvature_jump`]).
    pub max_curvature_jump: Option<f64>,
    /// `r_j = log2(D_{j−1}/D_j)` ([`curvature_jump_rate`]; `None` at level 0).
    pub curvature_jump_rate: Option<f64>,
}

/// The paper's bounds for one level, computed from the level before (see
/// the [module documentation](crate::geom::analysis#levels)). A bound the paper does not give for
/// the scheme is `None` and left out of JSON.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Bounds {
    /// MLR, eq. 12: `θ^{j−1}/2`, a bound on `max_normal_angle`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eq12_max_normal_angle: Option<f64>,
    /// MLR, eq. 13: `½·sec(θ^{j−1}/4)^m`, a bound on `edge_ratio`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eq13_edge_ratio: Option<f64>,
    /// M4Pt, eq. 23: `η^{j−1}`, a bound on `edge_ratio`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eq23_edge_ratio: Option<f64>,
}

/// The angle `θ(a, b) ∈ [0, π]` between two unit normals.
#[must_use]
pub fn normal_angle(a: DVec2, b: DVec2) -> f64 {
    a.perp_dot(b).atan2(a.dot(b)).abs()
}

/// The edges of a polygon: `(i, i + 1)`, and `(n − 1, 0)` when closed with
/// `n ≥ 2`.
fn edges(len: usize, closed: bool) -> impl ExactSizeIterator<Item = (usize, usize)> {
    let count = match (closed, len) {
        (_, 0 | 1) => 0,
        (true, _) => len,
        (false, _) => len - 1,
    };
    (0..count).map(move |i| (i, (i + 1) % len))
}

/// `e^j` and `θ^j` of one level (0 for fewer than two pairs).
///
/// The largest angle is found through the chord `|n_{i+1} − n_i| =
/// 2·sin(θ/2)`, which grows with `θ` on `[0, π]`, and converted once, so the
/// scan needs no trigonometry per edge.
#[must_use]
pub fn level_extent(pnps: &[Pnp], closed: bool) -> (f64, f64) {
    let n = pnps.len();
    // The edges `(i, i + 1)` of `pnps[range]` and its next pair.
    let extent = |start: usize, end: usize| {
        let fold = |(e, c): (f64, f64), (a, b): (&Pnp, &Pnp)| {
            (
                e.max((b.p - a.p).length_squared()),
                c.max((b.n - a.n).length_squared()),
            )
        };
        pnps[start..end]
            .iter()
            .zip(&pnps[start + 1..=end])
            .fold((0.0_f64, 0.0_f64), fold)
    };
    let count = edges(n, closed).len();
    if count == 0 {
        return (0.0, 0.0);
    }
    // The open edges `0..n−1`, then the closing one.
    let open = n - 1;
    let (mut edge2, mut chord2) = if open >= PARALLEL_MIN_EDGES && rayon::current_num_threads() > 1
    {
        use rayon::prelude::*;
        let chunk = 1 << 14;
        (0..open.div_ceil(chunk))
            .into_par_iter()
            .map(|b| extent(b * chunk, ((b + 1) * chunk).min(open)))
            .reduce(|| (0.0, 0.0), |a, b| (a.0.max(b.0), a.1.max(b.1)))
    } else {
        extent(0, open)
    };
    if count > open {
        edge2 = edge2.max((pnps[0].p - pnps[n - 1].p).length_squared());
        chord2 = chord2.max((pnps[0].n - pnps[n - 1].n).length_squared());
    }
    let theta = 2.0 * (0.5 * chord2.sqrt()).min(1.0).asin();
    (edge2.sqrt(), theta)
}

/// Levels with at least this many edges are measured by several threads
/// when rayon has more than one (the maxima and the bracket of eq. 23 do
/// not depend on the order).
const PARALLEL_MIN_EDGES: usize = 1 << 16;

/// `f(α) = sin(α/16)/sin(α/2)` of eq. 21, with its limit `1/8` at `α → 0`.
fn eighth_chord(alpha: f64) -> f64 {
    if alpha < 1e-6 {
        // Taylor: 1/8 · (1 + (1/4 − 1/1024)·α²/6 + …); the α² term is
        // below 1e-13 here.
        0.125
    } else {
        (alpha / 16.0).sin() / (alpha / 2.0).sin()
    }
}

/// `f(α)` of eq. 21 for the angle `α` between the unit normals `a` and `b`.
///
/// From `sin(α/2) = 8·sin(α/16)·cos(α/16)·cos(α/8)·cos(α/4)` (the double
/// angle three times), `f(α) = 1 / (8·cos(α/4)·cos(α/8)·cos(α/16))`, and the
/// cosines follow from the chord `c = |b − a| = 2·sin(α/2)` by halving:
/// `cos(α/2) = √(1 − c²/4)`, `cos(x/2) = √((1 + cos x)/2)`. No trigonometry,
/// and no cancellation while `α ≤ π/2` (`c² ≤ 2`, so `1 − c²/4 ≥ ½`); wider
/// angles take [`eighth_chord`] of [`normal_angle`]. `f(0) = 1/8` exactly.
fn eighth_chord_between(a: DVec2, b: DVec2) -> f64 {
    let c2 = (b - a).length_squared();
    if c2 <= 2.0 {
        let half = (1.0 - 0.25 * c2).sqrt();
        let quarter = (0.5 * (1.0 + half)).sqrt();
        let eighth = (0.5 * (1.0 + quarter)).sqrt();
        let sixteenth = (0.5 * (1.0 + eighth)).sqrt();
        1.0 / (8.0 * quarter * eighth * sixteenth)
    } else {
        eighth_chord(normal_angle(a, b))
    }
}

/// The bracket of eq. 23 maximised over the edges of level `j − 1`.
fn eq23(prev: &[Pnp], closed: bool, theta: f64) -> f64 {
    let n = prev.len();
    let count = edges(n, closed).len();
    let f_of =
        |i: usize| eighth_chord_between(prev[i].n, prev[if i + 1 == n { 0 } else { i + 1 }].n);
    let f: Vec<f64> = if count >= PARALLEL_MIN_EDGES && rayon::current_num_threads() > 1 {
        use rayon::prelude::*;
        (0..count)
            .into_par_iter()
            .with_min_len(1 << 14)
            .map(f_of)
            .collect()
    } else {
        (0..count).map(f_of).collect()
    };
    let a_max = f.iter().copied().fold(0.0_f64, f64::max);
    // `f(α_{i−1}) + f(α_{i+1})` over the edges `i`; past the ends, a closed
    // polygon wraps and an open one's ghost pairs copy the end angles.
    let worst = match count {
        0 => 0.25,
        1 => 2.0 * f[0],
        _ => {
            let last = count - 1;
            let (before_first, after_last) = if closed {
                (f[last], f[0])
            } else {
                (f[0], f[last])
            };
            let inner = f.windows(3).map(|w| w[0] + w[2]).fold(0.25_f64, f64::max);
            inner.max(before_first + f[1]).max(f[last - 1] + after_last)
        }
    };
    0.5 * (1.0 + worst) / (5.0 * theta / 16.0).cos() + a_max
}

/// The bounds for the level after `prev`, by `scheme`.
#[must_use]
pub fn bounds_after(prev: &[Pnp], closed: bool, scheme: Scheme) -> Bounds {
    let (_, theta) = level_extent(prev, closed);
    bounds_from(prev, closed, scheme, theta)
}

/// [`bounds_after`], given `θ` of `prev`.
fn bounds_from(prev: &[Pnp], closed: bool, scheme: Scheme, theta: f64) -> Bounds {
    match PaperBounds::of(scheme) {
        Some(PaperBounds::Mlr { m }) => Bounds {
            eq12_max_normal_angle: Some(theta / 2.0),
            eq13_edge_ratio: Some(0.5 * (1.0 / (theta / 4.0).cos()).powi(m as i32)),
            eq23_edge_ratio: None,
        },
        Some(PaperBounds::M4pt) => Bounds {
            eq23_edge_ratio: Some(eq23(prev, closed, theta)),
            ..Bounds::default()
        },
        None => Bounds::default(),
    }
}

/// The schemes the paper bounds: MLR (eq. 12 and 13) and M4Pt (eq. 23),
/// with the circle average only. The one place that decides it, for the
/// level table's values and the editor's bound columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PaperBounds {
    /// MLR of degree `m` with the circle average: eq. 12 and 13.
    Mlr {
        /// The degree.
        m: u32,
    },
    /// M4Pt with the circle average: eq. 23.
    M4pt,
}

impl PaperBounds {
    /// The paper's bounds of `scheme`, `None` for a scheme they are not
    /// about (the linear twins, DS4Pt, Conic, Yang's, and MLR and M4Pt with
    /// the normal-consistent average).
    #[must_use]
    pub fn of(scheme: Scheme) -> Option<Self> {
        match scheme {
            Scheme::Mlr {
                m,
                average: Average::Circle,
            } => Some(Self::Mlr { m }),
            Scheme::M4pt {
                average: Average::Circle,
            } => Some(Self::M4pt),
            Scheme::Mlr {
                average: Average::NormalConsistent,
                ..
            }
            | Scheme::M4pt {
                average: Average::NormalConsistent,
            }
            | Scheme::Llr { .. }
            | Scheme::L4pt
            | Scheme::Ds4pt
            | Scheme::Conic
            | Scheme::YangLr { .. }
            | Scheme::Yang4pt => None,
        }
    }
}

/// The row of level `level` with pairs `cur`, after the level `prev`.
#[must_use]
pub fn level_row(
    level: u32,
    cur: &[Pnp],
    prev: Option<&[Pnp]>,
    closed: bool,
    scheme: Scheme,
) -> LevelRow {
    match prev {
        None => first_row(
            level,
            level_extent(cur, closed),
            max_curvature_jump(cur, closed, level),
        ),
        Some(prev) => {
            let before = LevelRow {
                bounds: Bounds::default(),
                ..level_row(level.saturating_sub(1), prev, None, closed, scheme)
            };
            level_row_after(&before, level, cur, prev, closed, scheme)
        }
    }
}

/// The row of a level with nothing before it, given its `(e, θ)` and `D_j`:
/// no ratios, no bounds, no rate. The one builder of a table's first row,
/// for [`level_row`] and [`pieces_row`].
fn first_row(level: u32, (max_edge, max_normal_angle): (f64, f64), jump: Option<f64>) -> LevelRow {
    LevelRow {
        level,
        max_edge,
        max_normal_angle,
        edge_ratio: None,
        angle_ratio: None,
        bounds: Bounds::default(),
        max_curvature_jump: jump,
        curvature_jump_rate: None,
    }
}

/// [`level_row`] of level `level` with pairs `cur` after the level `prev`,
/// whose row `before` is at hand: its `e` and `θ` are taken from there, so
/// that a table built level by level measures each level once.
#[must_use]
pub fn level_row_after(
    before: &LevelRow,
    level: u32,
    cur: &[Pnp],
    prev: &[Pnp],
    closed: bool,
    scheme: Scheme,
) -> LevelRow {
    let jump = max_curvature_jump(cur, closed, level);
    level_row_with_jump(before, level, cur, prev, closed, scheme, jump)
}

/// [`level_row_after`] with `D_j` at hand (`jump`, as
/// [`max_curvature_jump`] gives it for `cur`).
#[must_use]
pub(crate) fn level_row_with_jump(
    before: &LevelRow,
    level: u32,
    cur: &[Pnp],
    prev: &[Pnp],
    closed: bool,
    scheme: Scheme,
    jump: Option<f64>,
) -> LevelRow {
    let (max_edge, max_normal_angle) = level_extent(cur, closed);
    let ratio = |now: f64, before: f64| (before > 0.0).then(|| now / before);
    LevelRow {
        level,
        max_edge,
        max_normal_angle,
        edge_ratio: ratio(max_edge, before.max_edge),
        angle_ratio: ratio(max_normal_angle, before.max_normal_angle),
        bounds: bounds_from(prev, closed, scheme, before.max_normal_angle),
        max_curvature_jump: jump,
        curvature_jump_rate: curvature_jump_rate(before.max_curvature_jump, jump),
    }
}

/// One level of a polygon cut into the pieces its row is measured on (see
/// the [module documentation](crate::geom::analysis#levels)): the whole polygon as one piece, or the
/// open pieces between its corners; with each piece's `e` and `θ`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Pieces {
    /// The pieces' pairs, in order along the polygon.
    pieces: Vec<Vec<Pnp>>,
    /// Whether the one piece is a closed polygon (never with several).
    closed: bool,
    /// `(e, θ)` of each piece ([`level_extent`]).
    extents: Vec<(f64, f64)>,
}

impl Pieces {
    /// The whole polygon `pnps` as one piece, `closed` or open: a smooth
    /// curve's level.
    #[must_use]
    pub fn whole(pnps: Vec<Pnp>, closed: bool) -> Self {
        let extents = vec![level_extent(&pnps, closed)];
        Self {
            pieces: vec![pnps],
            closed,
            extents,
        }
    }

    /// The open pieces `pieces`, in order: a level of a polygon with
    /// corners, each piece from one corner (or end) to the next.
    #[must_use]
    pub fn open(pieces: Vec<Vec<Pnp>>) -> Self {
        let extents = pieces.iter().map(|p| level_extent(p, false)).collect();
        Self {
            pieces,
            closed: false,
            extents,
        }
    }

    /// The pieces' pairs, in order.
    #[must_use]
    pub fn pieces(&self) -> &[Vec<Pnp>] {
        &self.pieces
    }

    /// `e` and `θ` of the level: the largest of its pieces' (0 for none).
    #[must_use]
    pub fn extent(&self) -> (f64, f64) {
        self.extents
            .iter()
            .fold((0.0_f64, 0.0_f64), |(e, t), &(pe, pt)| {
                (e.max(pe), t.max(pt))
            })
    }

    /// `D_j` of the level: the largest [`max_curvature_jump`] of its pieces,
    /// each measured as it is (open pieces leave their ends out, so no jump
    /// is taken across a corner); `None` when no piece has two neighbouring
    /// vertices measured.
    #[must_use]
    pub fn max_curvature_jump(&self, level: u32) -> Option<f64> {
        self.pieces
            .iter()
            .filter_map(|p| max_curvature_jump(p, self.closed, level))
            .reduce(f64::max)
    }

    /// The bounds for the level after this one, by `scheme`: each piece's
    /// (as [`bounds_after`] gives it, from the piece's own `θ`), and of each
    /// bound the largest over the pieces.
    fn bounds_after(&self, scheme: Scheme) -> Bounds {
        let max = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        };
        self.pieces
            .iter()
            .zip(&self.extents)
            .map(|(p, &(_, theta))| bounds_from(p, self.closed, scheme, theta))
            .fold(Bounds::default(), |acc, b| Bounds {
                eq12_max_normal_angle: max(acc.eq12_max_normal_angle, b.eq12_max_normal_angle),
                eq13_edge_ratio: max(acc.eq13_edge_ratio, b.eq13_edge_ratio),
                eq23_edge_ratio: max(acc.eq23_edge_ratio, b.eq23_edge_ratio),
            })
    }
}

/// The row of level `level` measured on its [`Pieces`] `cur` (see the
/// [module documentation](crate::geom::analysis#levels)); `before` is the level before, its row and
/// its pieces (`None` at level 0: no ratios, no bounds, no rate).
#[must_use]
pub fn pieces_row(
    before: Option<(&LevelRow, &Pieces)>,
    level: u32,
    cur: &Pieces,
    scheme: Scheme,
) -> LevelRow {
    let (max_edge, max_normal_angle) = cur.extent();
    let jump = cur.max_curvature_jump(level);
    let ratio = |now: f64, before: f64| (before > 0.0).then(|| now / before);
    match before {
        None => first_row(level, (max_edge, max_normal_angle), jump),
        Some((row, prev)) => LevelRow {
            level,
            max_edge,
            max_normal_angle,
            edge_ratio: ratio(max_edge, row.max_edge),
            angle_ratio: ratio(max_normal_angle, row.max_normal_angle),
            bounds: prev.bounds_after(scheme),
            max_curvature_jump: jump,
            curvature_jump_rate: curvature_jump_rate(row.max_curvature_jump, jump),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The chord form of `f` agrees with `sin(α/16)/sin(α/2)` over `[0, π]`
    /// (both branches), and is `1/8` at `α = 0`.
    #[test]
    fn eighth_chord_between_matches_the_sines() {
        for k in 0..=2000 {
            let alpha = std::f64::consts::PI * f64::from(k) / 2000.0;
            let (a, b) = (DVec2::from_angle(0.3), DVec2::from_angle(0.3 + alpha));
            let want = if alpha == 0.0 {
                0.125
            } else {
                (alpha / 16.0).sin() / (alpha / 2.0).sin()
            };
            let got = eighth_chord_between(a, b);
            assert!((got - want).abs() < 4e-16, "α = {alpha}: {got} vs {want}");
        }
        assert_eq!(eighth_chord_between(DVec2::Y, DVec2::Y), 0.125);
    }

    #[test]
    fn eighth_chord_is_continuous_at_zero() {
        assert!((eighth_chord(1e-6) - eighth_chord(0.9e-6)).abs() < 1e-13);
        assert!(
            (eighth_chord(std::f64::consts::PI) - (std::f64::consts::PI / 16.0).sin()).abs()
                < 1e-15
        );
    }

    #[test]
    fn straight_data_gives_the_limit_bounds() {
        let prev: Vec<Pnp> = (0..5)
            .map(|i| Pnp {
                p: DVec2::new(i as f64, 0.0),
                n: DVec2::Y,
            })
            .collect();
        let b = bounds_after(&prev, false, Scheme::m4pt());
        // eq. 24: η* = ½(1 + ⅛ + ⅛) + ⅛ = 3/4.
        assert!((b.eq23_edge_ratio.unwrap() - 0.75).abs() < 1e-15);
        let b = bounds_after(&prev, false, Scheme::mlr(3));
        assert_eq!(b.eq13_edge_ratio, Some(0.5));
        assert_eq!(b.eq12_max_normal_angle, Some(0.0));
        assert_eq!(bounds_after(&prev, false, Scheme::L4pt), Bounds::default());
    }
}
