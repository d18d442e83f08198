//! The subdivision schemes: the modified Lane–Riesenfeld algorithm (MLR), the
//! modified 4-point scheme (M4Pt), and their linear twins LLR and L4Pt.
//!
//! # One level of each scheme
//!
//! Write `⊙` for the circle average (modified schemes) or the linear average
//! (linear twins, see [`linear_average`](super::linear_average)); the two
//! families run the very same code with the average swapped.
//!
//! **MLR / LLR of degree `m ≥ 1`** (the paper's Algorithm 1). From the pairs
//! `Pᵢ` of one level:
//!
//! ```text
//! Q⁰₂ᵢ = Pᵢ,   Q⁰₂ᵢ₊₁ = Pᵢ ⊙_½ Pᵢ₊₁                (midpoint insertion)
//! Qᵏᵢ  = Qᵏ⁻¹ᵢ ⊙_½ Qᵏ⁻¹ᵢ₊₁,   k = 1, …, m − 1      (smoothing steps)
//! ```
//!
//! and the next level is `Qᵐ⁻¹`. LLR of degree `m` is the uniform B-spline of
//! degree `m`; `m = 1` keeps the polygon, `m = 3` is the cubic B-spline.
//!
//! **M4Pt / L4Pt** (Algorithm 2):
//!
//! ```text
//! P'₂ᵢ = Pᵢ,   P'₂ᵢ₊₁ = (Pᵢ ⊙_{−⅛} Pᵢ₋₁) ⊙_½ (Pᵢ₊₁ ⊙_{−⅛} Pᵢ₊₂)
//! ```
//!
//! With the linear average this is the classic 4-point scheme with weights
//! `(−1/16, 9/16, 9/16, −1/16)`.
//!
//! # Closed and open polygons
//!
//! A closed polygon of `n` pairs is periodic (indices mod `n`) and has `n`
//! edges; each level doubles it to `2n` pairs. Under MLR the smoothing steps
//! shift the parametrisation by half an edge each, so the first refined pair is
//! not the first control pair; the curve is the same.
//!
//! The paper treats bi-infinite data only. For an **open** polygon of `n ≥ 2`
//! pairs this crate uses the following rule, which keeps both ends and never
//! leaves a circle:
//!
//! * **MLR/LLR:** before every smoothing step the end pairs are repeated, so
//!   the step keeps `Q₀` and `Q_last` and averages every neighbouring couple in
//!   between. A level maps `n` pairs to `2n − 1 + (m − 1)`. The first and last
//!   refined pairs are always `P₀` and `Pₙ₋₁`, so the limit curve starts at the
//!   first control point and ends at the last, tangent to the first and last
//!   edge's arc. Every new pair is a circle average of pairs, so data sampled
//!   from a circle stays on it, for every `m`.
//! * **M4Pt/L4Pt:** each level adds a ghost pair beyond each end,
//!   `P₋₁ = P₀ ⊙_{−1} P₁` and `Pₙ = Pₙ₋₁ ⊙_{−1} Pₙ₋₂`: the neighbour reflected
//!   through the end pair along their circle (for the linear twin,
//!   `2P₀ − P₁`). Ghosts of circle data lie on that circle. A level maps `n`
//!   pairs to `2n − 1`, and the scheme interpolates, so the ends stay.
//!
//! Fewer than two pairs cannot be refined: they come back unchanged (but
//! validated and normalised).
//!
//! # Cost and limits
//!
//! [`refine`] allocates the output once; [`refined_len`] predicts its length.
//! Outputs above [`MAX_REFINED_PAIRS`] are refused with
//! [`GeomError::TooManyPairs`] instead of exhausting memory.

use std::fmt;

use super::average::{
    circle_half_with, circle_minus_one_with, conj, geodesic_with, half_angle, rotation_between,
};
use super::pnp::validated;
use super::{GeomError, Pnp};

/// The largest refined polygon [`refine`] will build: 2²⁶ pairs (2 GiB).
pub const MAX_REFINED_PAIRS: usize = 1 << 26;

/// A subdivision scheme for point-normal pairs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Scheme {
    /// The modified Lane–Riesenfeld algorithm of degree `m ≥ 1` (circle average).
    Mlr {
        /// Degree: 1 inserts arc midpoints, each further step smooths once.
        m: u32,
    },
    /// The modified 4-point scheme (circle average), interpolating.
    M4pt,
    /// The linear Lane–Riesenfeld algorithm of degree `m ≥ 1`: the uniform
    /// B-spline of degree `m`.
    Llr {
        /// Degree of the B-spline.
        m: u32,
    },
    /// The linear 4-point scheme of Dyn, Levin and Gregory, weights
    /// `(−1/16, 9/16, 9/16, −1/16)`.
    L4pt,
}

impl Scheme {
    /// The scheme it is compared with by default ([`SchemeInfo::twin`](super::SchemeInfo::twin)):
    /// MLR ↔ LLR (same `m`) and M4Pt ↔ L4Pt.
    ///
    /// ```
    /// use pnp_sketch::geom::Scheme;
    /// assert_eq!(Scheme::Mlr { m: 3 }.twin(), Scheme::Llr { m: 3 });
    /// assert_eq!(Scheme::L4pt.twin(), Scheme::M4pt);
    /// ```
    #[must_use]
    pub fn twin(self) -> Self {
        // The twin keeps the degree where it has one.
        self.info()
            .twin
            .scheme(self.degree().unwrap_or(super::DEFAULT_M))
    }

    /// Whether this is a linear twin (LLR or L4Pt).
    #[must_use]
    pub fn is_linear(self) -> bool {
        self.info().linear
    }

    /// The lowercase name used by the file format and the CLI
    /// ([`SchemeInfo::name`](super::SchemeInfo::name)).
    #[must_use]
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// The degree `m` of a Lane–Riesenfeld scheme, `None` for the 4-point ones.
    #[must_use]
    pub fn degree(self) -> Option<u32> {
        match self {
            Self::Mlr { m } | Self::Llr { m } => Some(m),
            Self::M4pt | Self::L4pt => None,
        }
    }
}

impl fmt::Display for Scheme {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.info().label)?;
        match self.degree() {
            Some(m) => write!(f, " m={m}"),
            None => Ok(()),
        }
    }
}

/// The number of pairs [`refine`] returns for `n` control pairs (saturating at
/// `usize::MAX`).
///
/// ```
/// use pnp_sketch::geom::{refined_len, Scheme};
/// assert_eq!(refined_len(5, true, Scheme::Mlr { m: 3 }, 2), 20);
/// assert_eq!(refined_len(5, false, Scheme::M4pt, 2), 17);
/// assert_eq!(refined_len(5, false, Scheme::Mlr { m: 3 }, 1), 11);
/// ```
#[must_use]
pub fn refined_len(n: usize, closed: bool, scheme: Scheme, levels: u32) -> usize {
    if n < 2 {
        return n;
    }
    let mut len = n;
    for _ in 0..levels {
        len = scheme.level_len(len, closed);
        if len == usize::MAX {
            break;
        }
    }
    len
}

/// Refines the polygon `pnps` by `levels` levels of `scheme`.
///
/// The normals are normalised first. See the [module documentation](self)
/// for the schemes and the rule at the ends of an open polygon.
///
/// ```
/// use pnp_sketch::geom::{refine, DVec2, Pnp, Scheme};
/// // Six pairs on a circle of radius 2, with radial normals.
/// let circle: Vec<Pnp> = (0..6)
///     .map(|i| {
///         let n = DVec2::from_angle(i as f64 * std::f64::consts::TAU / 6.0);
///         Pnp::new(2.0 * n, n)
///     })
///     .collect::<Result<_, _>>()?;
/// for scheme in [Scheme::Mlr { m: 3 }, Scheme::M4pt] {
///     let fine = refine(&circle, true, scheme, 4)?;
///     assert_eq!(fine.len(), 6 * 16);
///     // Circles are reproduced.
///     assert!(fine.iter().all(|q| (q.p.length() - 2.0).abs() < 1e-12));
/// }
/// # Ok::<(), pnp_sketch::geom::GeomError>(())
/// ```
///
/// # Errors
/// * [`GeomError::NonFinite`] or [`GeomError::ZeroNormal`] for a bad input
///   pair, with its index;
/// * [`GeomError::InvalidDegree`] for `m = 0`;
/// * [`GeomError::TooManyPairs`] when the output would exceed
///   [`MAX_REFINED_PAIRS`];
/// * [`GeomError::RefineOppositeNormals`] where a circle average meets
///   opposite normals, with the level, step and index. The linear twins never
///   return it.
pub fn refine(
    pnps: &[Pnp],
    closed: bool,
    scheme: Scheme,
    levels: u32,
) -> Result<Vec<Pnp>, GeomError> {
    if scheme.degree() == Some(0) {
        return Err(GeomError::InvalidDegree);
    }
    let mut cur = validated(pnps)?;
    let total = refined_len(cur.len(), closed, scheme, levels);
    if total > MAX_REFINED_PAIRS {
        return Err(GeomError::TooManyPairs {
            requested: total,
            limit: MAX_REFINED_PAIRS,
        });
    }
    if cur.len() < 2 || levels == 0 {
        return Ok(cur);
    }
    if let Some(1) = scheme.degree() {
        // m = 1 needs no level-by-level recursion: see `arc_samples`.
        let mut out = Vec::with_capacity(total);
        let result = if scheme.is_linear() {
            sample_edges::<Linear>(&cur, closed, levels, &mut out)
        } else {
            sample_edges::<Circle>(&cur, closed, levels, &mut out)
        };
        result.map_err(|index| GeomError::RefineOppositeNormals {
            level: 1,
            step: 0,
            index,
        })?;
        return Ok(out);
    }
    cur.reserve(total - cur.len());
    let mut next = Vec::with_capacity(total);
    for level in 1..=levels {
        let result = match scheme {
            Scheme::Mlr { m } => lane_riesenfeld_fused::<Circle>(&cur, closed, m, &mut next),
            Scheme::Llr { m } => lane_riesenfeld_fused::<Linear>(&cur, closed, m, &mut next),
            Scheme::M4pt => four_point_level::<Circle>(&cur, closed, &mut next),
            Scheme::L4pt => four_point_level::<Linear>(&cur, closed, &mut next),
        };
        result.map_err(|(step, index)| GeomError::RefineOppositeNormals { level, step, index })?;
        std::mem::swap(&mut cur, &mut next);
    }
    Ok(cur)
}

/// The binary averages a scheme is built from; `None` means opposite normals.
trait Average {
    /// `a ⊙_½ b`.
    fn half(a: &Pnp, b: &Pnp) -> Option<Pnp>;
    /// `a ⊙_{−1} b`, the ghost beyond `a`.
    fn minus_one(a: &Pnp, b: &Pnp) -> Option<Pnp>;
    /// What `a ⊙_{−⅛} b` and `b ⊙_{−⅛} a` share for the edge `a → b`, so
    /// that the 4-point scheme works out each edge's half-angle chain once.
    fn eighth_chain(a: &Pnp, b: &Pnp) -> Option<EighthChain>;
    /// `a ⊙_{−⅛} b` from the chain of the edge `a → b`.
    fn minus_eighth_forward(a: &Pnp, b: &Pnp, chain: &EighthChain) -> Pnp;
    /// `b ⊙_{−⅛} a` from the chain of the edge `a → b`: the same values
    /// conjugated, since reversing an edge negates `σ`.
    fn minus_eighth_backward(a: &Pnp, b: &Pnp, chain: &EighthChain) -> Pnp;
    /// Writes `a ⊙_{k/N} b` to `out[k]` for `k = 0, …, N − 1`, where
    /// `N = out.len() = 2^levels`: what `levels` levels of midpoint insertion
    /// (m = 1) make of the edge `a → b`.
    ///
    /// Two independent recurrences run side by side, one from `k = 0` and
    /// one from the edge's midpoint `k = N/2`, so that the processor overlaps
    /// them (each step depends on the one before).
    fn edge_samples(a: &Pnp, b: &Pnp, levels: u32, out: &mut [Pnp]) -> Option<()>;
}

/// The parts of `⊙_{−⅛}` along the edge `a → b` with `e = e(σ)`
/// (see [`average`](super::average)): `e₁ = e(σ/2)`, …, `e₄ = e(σ/16)`.
#[derive(Clone, Copy)]
struct EighthChain {
    /// `−1 / (8 cos(σ/16) cos(σ/8) cos(σ/4))`.
    bracket: f64,
    /// `e(−σ/2 − σ/16)`, the chord rotation `R(−(1−ω)σ/2)` at `ω = −⅛`.
    rot: glam::DVec2,
    /// `e(−σ/8)`, the normal's rotation `R(ωσ)`; `None` for the linear
    /// average of opposite normals (the normal stays `a`'s).
    normal_rot: Option<glam::DVec2>,
}

impl EighthChain {
    #[inline]
    fn of(e: glam::DVec2) -> Self {
        let e1 = half_angle(e);
        let e2 = half_angle(e1);
        let e3 = half_angle(e2);
        let e4 = half_angle(e3);
        Self {
            bracket: -1.0 / (8.0 * e4.x * e3.x * e2.x),
            rot: conj(e1.rotate(e4)),
            normal_rot: Some(conj(e3)),
        }
    }
}

/// How many recurrences [`Average::edge_samples`] runs side by side along
/// one edge (when the edge has at least that many samples): enough to keep
/// the processor busy, few enough to stay in registers (measured: 8 circle
/// lanes spill and run slower than 4).
const LANES: usize = 4;

/// The rotations along one edge for [`Average::edge_samples`], from
/// `e = e(σ)` at `levels` levels (`N = 2^levels` samples, `L` lanes).
#[derive(Clone, Copy)]
struct DyadicChain {
    /// `e(σ/2)`.
    first: glam::DVec2,
    /// `e(σ/N)`, one sample step.
    step: glam::DVec2,
    /// `e(σ/2N)`.
    half_step: glam::DVec2,
    /// `e(σL/N)`, one lane step (`L` samples).
    lane_step: glam::DVec2,
    /// `Π_{k=2}^{L+1} cos(σ/2^k)` (with `L` here the levels).
    cos_product: f64,
    /// `e(σL/2N)`, half a lane step.
    lane_half: glam::DVec2,
    /// `Π_{k=2}^{q+1} cos(σ/2^k)` with `2^q = N/L`, the bracket of a lane
    /// step's chord.
    lane_cos_product: f64,
}

/// [`DyadicChain`] by half-angle steps: `e(σ/2), e(σ/4), …` (no trigonometry).
#[inline(always)]
fn dyadic_chain(e: glam::DVec2, levels: u32, lanes: usize) -> DyadicChain {
    let first = half_angle(e);
    let mut step = first;
    let mut cos_product = 1.0;
    // e(σ·L/N) = e(σ / 2^(levels − log2 L)).
    let lane_level = levels.saturating_sub(lanes.trailing_zeros());
    let mut lane_step = if lane_level == 0 { e } else { first };
    let (mut lane_half, mut lane_cos_product) = (first, 1.0);
    for level in 2..=levels {
        step = half_angle(step);
        cos_product *= step.x;
        if level == lane_level {
            lane_step = step;
        }
        if level == lane_level + 1 {
            (lane_half, lane_cos_product) = (step, cos_product);
        }
    }
    let half_step = half_angle(step);
    DyadicChain {
        first,
        step,
        half_step,
        lane_step,
        cos_product: cos_product * half_step.x,
        lane_half,
        lane_cos_product,
    }
}

/// The circle average.
struct Circle;

impl Average for Circle {
    #[inline]
    fn half(a: &Pnp, b: &Pnp) -> Option<Pnp> {
        rotation_between(a.n, b.n).map(|e| circle_half_with(a, b, e))
    }
    #[inline]
    fn minus_one(a: &Pnp, b: &Pnp) -> Option<Pnp> {
        rotation_between(a.n, b.n).map(|e| circle_minus_one_with(a, b, e))
    }
    #[inline]
    fn eighth_chain(a: &Pnp, b: &Pnp) -> Option<EighthChain> {
        rotation_between(a.n, b.n).map(EighthChain::of)
    }
    #[inline]
    fn minus_eighth_forward(a: &Pnp, b: &Pnp, c: &EighthChain) -> Pnp {
        Pnp {
            p: a.p + c.bracket * c.rot.rotate(b.p - a.p),
            n: c.normal_rot.map_or(a.n, |r| r.rotate(a.n)),
        }
    }
    #[inline]
    fn minus_eighth_backward(a: &Pnp, b: &Pnp, c: &EighthChain) -> Pnp {
        Pnp {
            p: b.p + c.bracket * conj(c.rot).rotate(a.p - b.p),
            n: c.normal_rot.map_or(b.n, |r| conj(r).rotate(b.n)),
        }
    }
    /// The arc sampled by rotation (the consistency property, eq. (2)): with
    /// `δ = σ/N`, consecutive samples are `δ` apart on the circle, so the
    /// chord `Δₖ = p_{k+1} − p_k` and the normal both turn by `R(δ)` per step,
    /// and `Δ₀ = [sin(δ/2)/sin(σ/2)]·R(−(1 − 1/N)σ/2)·(p₁ − p₀)`, whose
    /// bracket is `1 / (N·Π_{k=2}^{L+1} cos(σ/2^k))` (by
    /// `sin x = 2^L sin(x/2^L) Π_{k=1}^{L} cos(x/2^k)`): no trigonometry, and
    /// exact at `σ = 0`.
    #[inline(always)]
    fn edge_samples(a: &Pnp, b: &Pnp, levels: u32, out: &mut [Pnp]) -> Option<()> {
        let e = rotation_between(a.n, b.n)?;
        let count = out.len();
        let lanes = LANES.min(count);
        let chain = dyadic_chain(e, levels, lanes);
        let bracket = 1.0 / (count as f64 * chain.cos_product);
        let chord = bracket * conj(chain.first).rotate(chain.half_step).rotate(b.p - a.p);
        // Lane l runs through samples l, l + L, l + 2L, …: it starts at
        // sample l (reached by l single steps) and moves by the chord of L
        // steps, `C₀ = Δ₀ + … + Δ_{L−1}` turned by `R(lδ)`; its chord and
        // normal turn by `R(Lδ)` per move.
        // C₀, the chord of an arc of Lδ = σ/2^q from p₀, in closed form:
        // [sin(σ/2^(q+1)) / sin(σ/2)]·R(−σ/2 + σ/2^(q+1))·(p₁ − p₀), whose
        // bracket is 1 / (2^q Π_{k=2}^{q+1} cos(σ/2^k)).
        let lane_bracket = lanes as f64 / (count as f64 * chain.lane_cos_product);
        let first = Lane {
            p: a.p,
            n: a.n,
            chord: lane_bracket * conj(chain.first).rotate(chain.lane_half).rotate(b.p - a.p),
        };
        let mut lane = [first; LANES];
        let mut single = chord;
        for l in 1..lanes {
            let prev = lane[l - 1];
            lane[l] = Lane {
                p: prev.p + single,
                n: chain.step.rotate(prev.n),
                chord: chain.step.rotate(prev.chord),
            };
            single = chain.step.rotate(single);
        }
        if lanes == LANES {
            arc_lanes(lane, chain.lane_step, out);
        } else {
            for (slot, l) in out.iter_mut().zip(&lane) {
                *slot = Pnp { p: l.p, n: l.n };
            }
        }
        Some(())
    }
}

/// One recurrence along an arc: a sample, its normal, and the chord to the
/// next sample.
#[derive(Clone, Copy)]
struct Lane {
    p: glam::DVec2,
    n: glam::DVec2,
    chord: glam::DVec2,
}

/// Fills `out` (of `L·k` samples) with `L` interleaved recurrences, lane
/// `l` writing samples `l, l + L, l + 2L, …`: each move adds the lane's chord
/// to its point and turns the chord and the normal by `lane_step`. The lanes
/// are kept coordinates apart (struct of arrays) so that the compiler can
/// hold one quantity of all lanes in vector registers, and each move writes
/// `L` consecutive samples. The arithmetic is `lane_step.rotate(v)` term for
/// term.
#[inline(always)]
fn arc_lanes<const L: usize>(lanes: [Lane; L], lane_step: glam::DVec2, out: &mut [Pnp]) {
    let (c, s) = (lane_step.x, lane_step.y);
    let mut px = lanes.map(|l| l.p.x);
    let mut py = lanes.map(|l| l.p.y);
    let mut nx = lanes.map(|l| l.n.x);
    let mut ny = lanes.map(|l| l.n.y);
    let mut cx = lanes.map(|l| l.chord.x);
    let mut cy = lanes.map(|l| l.chord.y);
    for chunk in out.chunks_exact_mut(L) {
        for l in 0..L {
            chunk[l] = Pnp {
                p: glam::DVec2::new(px[l], py[l]),
                n: glam::DVec2::new(nx[l], ny[l]),
            };
        }
        for l in 0..L {
            px[l] += cx[l];
            py[l] += cy[l];
            (cx[l], cy[l]) = (c * cx[l] - s * cy[l], s * cx[l] + c * cy[l]);
            (nx[l], ny[l]) = (c * nx[l] - s * ny[l], s * nx[l] + c * ny[l]);
        }
    }
}

/// [`arc_lanes`] for a straight edge: the chord stays, the normals turn.
/// (Kept apart: one function for both, with a per-lane chord that the line
/// does not turn, measured LLR m=1 20 % slower.)
#[inline(always)]
fn line_lanes<const L: usize>(
    lanes: [(glam::DVec2, glam::DVec2); L],
    chord: glam::DVec2,
    lane_step: glam::DVec2,
    out: &mut [Pnp],
) {
    let (c, s) = (lane_step.x, lane_step.y);
    let mut px = lanes.map(|l| l.0.x);
    let mut py = lanes.map(|l| l.0.y);
    let mut nx = lanes.map(|l| l.1.x);
    let mut ny = lanes.map(|l| l.1.y);
    for chunk in out.chunks_exact_mut(L) {
        for l in 0..L {
            chunk[l] = Pnp {
                p: glam::DVec2::new(px[l], py[l]),
                n: glam::DVec2::new(nx[l], ny[l]),
            };
        }
        for l in 0..L {
            px[l] += chord.x;
            py[l] += chord.y;
            (nx[l], ny[l]) = (c * nx[l] - s * ny[l], s * nx[l] + c * ny[l]);
        }
    }
}

/// The linear average, with geodesic (or first-pair) normals.
struct Linear;

impl Linear {
    #[inline]
    fn normal(a: &Pnp, b: &Pnp, w: f64) -> glam::DVec2 {
        match rotation_between(a.n, b.n) {
            Some(e) => geodesic_with(a.n, b.n, w, e),
            None => a.n,
        }
    }
}

impl Average for Linear {
    #[inline]
    fn half(a: &Pnp, b: &Pnp) -> Option<Pnp> {
        Some(Pnp {
            p: (a.p + b.p) * 0.5,
            n: Self::normal(a, b, 0.5),
        })
    }
    #[inline]
    fn minus_one(a: &Pnp, b: &Pnp) -> Option<Pnp> {
        Some(Pnp {
            p: 2.0 * a.p - b.p,
            n: Self::normal(a, b, -1.0),
        })
    }
    #[inline]
    fn eighth_chain(a: &Pnp, b: &Pnp) -> Option<EighthChain> {
        Some(EighthChain {
            bracket: 0.0,
            rot: glam::DVec2::ZERO,
            normal_rot: rotation_between(a.n, b.n)
                .map(|e| conj(half_angle(half_angle(half_angle(e))))),
        })
    }
    #[inline]
    fn minus_eighth_forward(a: &Pnp, b: &Pnp, c: &EighthChain) -> Pnp {
        Pnp {
            p: 1.125 * a.p - 0.125 * b.p,
            n: c.normal_rot.map_or(a.n, |r| r.rotate(a.n)),
        }
    }
    #[inline]
    fn minus_eighth_backward(a: &Pnp, b: &Pnp, c: &EighthChain) -> Pnp {
        Pnp {
            p: 1.125 * b.p - 0.125 * a.p,
            n: c.normal_rot.map_or(b.n, |r| conj(r).rotate(b.n)),
        }
    }
    /// Points evenly along the chord (`a.p + k·(b.p − a.p)/N`, accumulated),
    /// normals turned by `R(σ/N)` per step (all `a`'s normal where the normals
    /// are opposite, as the recursion gives).
    #[inline(always)]
    fn edge_samples(a: &Pnp, b: &Pnp, levels: u32, out: &mut [Pnp]) -> Option<()> {
        let count = out.len();
        let lanes = LANES.min(count);
        // Opposite normals: a's normal all along, as the recursion gives.
        let (step, lane_step) =
            rotation_between(a.n, b.n).map_or((glam::DVec2::X, glam::DVec2::X), |e| {
                let chain = dyadic_chain(e, levels, lanes);
                (chain.step, chain.lane_step)
            });
        let chord = (b.p - a.p) / count as f64;
        // As for the circle: lane l starts at sample l and moves by L chords.
        let mut lane = [(a.p, a.n); LANES];
        for l in 1..lanes {
            let (p, n) = lane[l - 1];
            lane[l] = (p + chord, step.rotate(n));
        }
        if lanes == LANES {
            line_lanes(lane, chord * LANES as f64, lane_step, out);
        } else {
            for (slot, &(p, n)) in out.iter_mut().zip(&lane) {
                *slot = Pnp { p, n };
            }
        }
        Some(())
    }
}

/// Levels at least this long are built by several threads when rayon has
/// more than one: closed MLR/LLR levels with m ≥ 2 and all 4-point levels
/// (measured faster on 2 cores for both averages). The m = 1 sampling stays
/// on one thread: it needs its output filled up front to split it, which
/// costs more than the threads save.
const PARALLEL_MIN_PAIRS: usize = 1 << 16;

/// MLR/LLR with `m = 1` at `levels ≥ 1` in one pass: each edge sampled at
/// `2^levels` dyadic weights, then (open) the last pair. `Err(index)` names
/// the first edge with opposite normals.
fn sample_edges<A: Average>(
    src: &[Pnp],
    closed: bool,
    levels: u32,
    out: &mut Vec<Pnp>,
) -> Result<(), usize> {
    sample_edges_on::<A>(pulp::Arch::new(), src, closed, levels, out)
}

/// [`sample_edges`] compiled for the instruction set of `arch`.
fn sample_edges_on<A: Average>(
    arch: pulp::Arch,
    src: &[Pnp],
    closed: bool,
    levels: u32,
    out: &mut Vec<Pnp>,
) -> Result<(), usize> {
    let n = src.len();
    let edges = if closed { n } else { n - 1 };
    let count = 1usize << levels;
    // One thread: splitting the edges across threads needs the whole output
    // filled first, which costs more than the threads save here (measured).
    // Compiled for the widest vector instructions this processor has
    // (pulp's runtime dispatch), so the lanes of `arc_lanes`/`line_lanes`
    // fill whole vector registers. Only exact operations are used (no fused
    // multiply-add), so every processor gets the same bits.
    arch.dispatch(SampleEdges::<A> {
        src,
        edges,
        levels,
        count,
        out,
        average: std::marker::PhantomData,
    })?;
    if !closed {
        out.push(src[n - 1]);
    }
    Ok(())
}

/// The edge loop of [`sample_edges`], as a [`pulp::WithSimd`] operation so
/// that it is compiled once per instruction set and inlined into each.
struct SampleEdges<'a, A> {
    src: &'a [Pnp],
    edges: usize,
    levels: u32,
    count: usize,
    out: &'a mut Vec<Pnp>,
    average: std::marker::PhantomData<A>,
}

impl<A: Average> pulp::WithSimd for SampleEdges<'_, A> {
    type Output = Result<(), usize>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Self::Output {
        let n = self.src.len();
        for (i, a) in self.src[..self.edges].iter().enumerate() {
            let b = &self.src[if i + 1 == n { 0 } else { i + 1 }];
            // Room for the edge's samples, filled while it is in cache.
            let start = self.out.len();
            self.out.resize(start + self.count, *a);
            A::edge_samples(a, b, self.levels, &mut self.out[start..]).ok_or(i)?;
        }
        Ok(())
    }
}

/// A failed average: (step, index in that step's input).
type StepError = (u32, usize);

/// One level of MLR/LLR in a single pass over the memory, with exactly the
/// arithmetic of [`lane_riesenfeld_level`] (so bit for bit the same pairs).
///
/// The midpoint insertion and the `m − 1` smoothing steps run as a pipeline:
/// each inserted pair `Q⁰ⱼ` flows through the steps, each of which keeps only
/// its previous input, so every pair is written once instead of `m` times.
/// A closed polygon feeds the first `m − 1` pairs of `Q⁰` again at the end
/// (the cyclic wrap); an open one lets each step pass its first input through
/// and repeat its last (the repeated ends). On opposite normals it re-runs
/// the multi-pass level, whose error names the step and index exactly.
fn lane_riesenfeld_fused<A: Average>(
    src: &[Pnp],
    closed: bool,
    m: u32,
    out: &mut Vec<Pnp>,
) -> Result<(), StepError> {
    if fused_level::<A>(src, closed, m, out).is_none() {
        return lane_riesenfeld_level::<A>(src, closed, m, out);
    }
    Ok(())
}

/// The pipeline of [`lane_riesenfeld_fused`]; `None` on opposite normals.
fn fused_level<A: Average>(src: &[Pnp], closed: bool, m: u32, out: &mut Vec<Pnp>) -> Option<()> {
    let n = src.len();
    out.clear();
    if closed {
        let len = 2 * n;
        if len >= PARALLEL_MIN_PAIRS && rayon::current_num_threads() > 1 {
            use rayon::prelude::*;
            // Blocks of output, each from its own stretch of Q⁰ with exactly
            // the serial arithmetic, so the result does not depend on threads.
            const BLOCK: usize = 8192;
            out.resize(len, src[0]);
            return out
                .par_chunks_mut(BLOCK)
                .enumerate()
                .try_for_each(|(b, chunk)| {
                    let mut slots = chunk.iter_mut();
                    let start = b * BLOCK;
                    let put = &mut |q| {
                        if let Some(slot) = slots.next() {
                            *slot = q;
                        }
                    };
                    fused_closed_range::<A>(src, m, start..(start + BLOCK).min(len), put)
                });
        }
        return fused_closed_range::<A>(src, m, 0..len, &mut |q| out.push(q));
    }
    let stages = m.saturating_sub(1) as usize;
    // The previous input of each smoothing step.
    let mut prev: Vec<Option<Pnp>> = vec![None; stages];
    // Feeds `v` into step `from` and on; the last step's output goes to
    // `out`. An open step passes its first input through.
    let feed = |from: usize, mut v: Pnp, prev: &mut [Option<Pnp>], out: &mut Vec<Pnp>| {
        for slot in &mut prev[from..] {
            if let Some(before) = slot.replace(v) {
                v = A::half(&before, &v)?;
            }
        }
        out.push(v);
        Some(())
    };
    for i in 0..n - 1 {
        feed(0, src[i], &mut prev, out)?;
        feed(0, A::half(&src[i], &src[i + 1])?, &mut prev, out)?;
    }
    feed(0, src[n - 1], &mut prev, out)?;
    // Each step repeats its last input once, through the later steps.
    for k in 0..stages {
        let last = prev[k]?;
        feed(k + 1, last, &mut prev, out)?;
    }
    Some(())
}

/// Pairs `range` of one closed MLR/LLR level, through `put`: the pipeline
/// fed with `Q⁰` from `range.start` to `range.end + m − 2`, cyclically. A
/// closed step emits nothing until it has two inputs.
fn fused_closed_range<A: Average>(
    src: &[Pnp],
    m: u32,
    range: std::ops::Range<usize>,
    put: Put<'_>,
) -> Option<()> {
    let n = src.len();
    let stages = m.saturating_sub(1) as usize;
    let mut prev: Vec<Option<Pnp>> = vec![None; stages];
    'feed: for j in range.start..range.end + stages {
        let j = j % (2 * n);
        let i = j / 2;
        let mut v = if j.is_multiple_of(2) {
            src[i]
        } else {
            A::half(&src[i], &src[if i + 1 == n { 0 } else { i + 1 }])?
        };
        for slot in &mut prev {
            match slot.replace(v) {
                Some(before) => v = A::half(&before, &v)?,
                None => continue 'feed,
            }
        }
        put(v);
    }
    Some(())
}

/// One level of MLR/LLR from `src` (at least 2 pairs) into `out`.
fn lane_riesenfeld_level<A: Average>(
    src: &[Pnp],
    closed: bool,
    m: u32,
    out: &mut Vec<Pnp>,
) -> Result<(), StepError> {
    let n = src.len();
    out.clear();
    // Midpoint insertion.
    let edges = if closed { n } else { n - 1 };
    for i in 0..edges {
        let a = &src[i];
        let b = &src[if i + 1 == n { 0 } else { i + 1 }];
        out.push(*a);
        out.push(A::half(a, b).ok_or((0, i))?);
    }
    if !closed {
        out.push(src[n - 1]);
    }
    // Smoothing steps.
    for step in 1..m {
        let len = out.len();
        if closed {
            let first = out[0];
            for i in 0..len - 1 {
                out[i] = A::half(&out[i], &out[i + 1]).ok_or((step, i))?;
            }
            out[len - 1] = A::half(&out[len - 1], &first).ok_or((step, len - 1))?;
        } else {
            // Ends repeated: keep Q₀ and Q_last, average the couples between.
            let last = out[len - 1];
            for i in (1..len).rev() {
                out[i] = A::half(&out[i - 1], &out[i]).ok_or((step, i - 1))?;
            }
            out.push(last);
        }
    }
    Ok(())
}

/// One level of M4Pt/L4Pt from `src` (at least 2 pairs) into `out`.
///
/// Each edge's `⊙_{−⅛}` chain is worked out once and used by both new pairs
/// that need it (in opposite directions).
fn four_point_level<A: Average>(
    src: &[Pnp],
    closed: bool,
    out: &mut Vec<Pnp>,
) -> Result<(), StepError> {
    let n = src.len();
    out.clear();
    let (ghost_before, ghost_after) = if closed {
        (src[n - 1], src[0])
    } else {
        (
            A::minus_one(&src[0], &src[1]).ok_or((0, 0))?,
            A::minus_one(&src[n - 1], &src[n - 2]).ok_or((0, n - 2))?,
        )
    };
    // P_k for k ∈ [−1, n + 1], cyclic when closed, with ghosts when open.
    let at = |k: isize| -> &Pnp {
        if k < 0 {
            &ghost_before
        } else if (k as usize) < n {
            &src[k as usize]
        } else if closed {
            &src[k as usize - n]
        } else {
            &ghost_after
        }
    };
    let edges = if closed { n } else { n - 1 };
    // Edges `range`, written as two pairs each through `put`; `Err(i)` names
    // the first edge whose averages meet opposite normals.
    let run = |range: std::ops::Range<usize>, put: Put<'_>| -> Result<(), usize> {
        // The chain of edge P_k → P_{k+1}, from k = range.start − 1 on.
        let first = range.start as isize;
        let mut before = A::eighth_chain(at(first - 1), at(first));
        let mut this = A::eighth_chain(at(first), at(first + 1));
        for i in range {
            let k = i as isize;
            let (p_prev, p_i, p_next, p_next2) = (at(k - 1), at(k), at(k + 1), at(k + 2));
            let after = A::eighth_chain(p_next, p_next2);
            put(*p_i);
            let left = A::minus_eighth_backward(p_prev, p_i, &before.ok_or(i)?);
            let right = A::minus_eighth_forward(p_next, p_next2, &after.ok_or(i)?);
            put(A::half(&left, &right).ok_or(i)?);
            before = this;
            this = after;
        }
        Ok(())
    };
    if 2 * edges >= PARALLEL_MIN_PAIRS && rayon::current_num_threads() > 1 {
        use rayon::prelude::*;
        // Blocks of edges, each worked out whole by one thread with exactly
        // the serial arithmetic, so the result does not depend on threads.
        const BLOCK: usize = 4096;
        out.resize(2 * edges, src[0]);
        let first_error = out
            .par_chunks_mut(2 * BLOCK)
            .enumerate()
            .filter_map(|(b, chunk)| {
                let start = b * BLOCK;
                let mut slots = chunk.iter_mut();
                let put = &mut |q| {
                    if let Some(slot) = slots.next() {
                        *slot = q;
                    }
                };
                run(start..(start + BLOCK).min(edges), put).err()
            })
            .min();
        if let Some(i) = first_error {
            return Err((0, i));
        }
    } else {
        run(0..edges, &mut |q| out.push(q)).map_err(|i| (0, i))?;
    }
    if !closed {
        out.push(src[n - 1]);
    }
    Ok(())
}

/// Where a kernel writes its pairs, in order.
type Put<'a> = &'a mut dyn FnMut(Pnp);

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;
    use std::f64::consts::TAU;

    fn circle(k: usize, radius: f64, from: f64, to: f64) -> Vec<Pnp> {
        (0..k)
            .map(|i| {
                let t = from + (to - from) * i as f64 / (k - 1) as f64;
                let n = DVec2::from_angle(t);
                Pnp {
                    p: radius * n + DVec2::new(1.0, -2.0),
                    n,
                }
            })
            .collect()
    }

    fn on_circle(q: &[Pnp], radius: f64) -> bool {
        q.iter().all(|q| {
            let r = q.p - DVec2::new(1.0, -2.0);
            (r.length() - radius).abs() < 1e-12 && (q.n - r.normalize()).length() < 1e-12
        })
    }

    /// A wobbly polygon with normals turning by up to ±1.4 rad per vertex.
    fn wobbly(k: usize, seed: u64) -> Vec<Pnp> {
        let mut state = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut angle = next() * TAU;
        (0..k)
            .map(|_| {
                angle += (next() - 0.5) * 2.8;
                Pnp {
                    p: DVec2::new(next() * 20.0 - 10.0, next() * 20.0 - 10.0),
                    n: DVec2::from_angle(angle),
                }
            })
            .collect()
    }

    /// `levels` levels of the recursive m = 1 step, the reference for the
    /// direct edge sampling.
    fn recursive_m1<A: Average>(data: &[Pnp], closed: bool, levels: u32) -> Vec<Pnp> {
        let mut cur = data.to_vec();
        let mut next = Vec::new();
        for _ in 0..levels {
            lane_riesenfeld_level::<A>(&cur, closed, 1, &mut next).unwrap();
            std::mem::swap(&mut cur, &mut next);
        }
        cur
    }

    #[test]
    fn m1_direct_sampling_equals_the_recursion() {
        for seed in 0..40 {
            let data = wobbly(3 + seed as usize % 6, seed);
            for closed in [false, true] {
                for levels in 1..=10 {
                    for (direct, reference) in [
                        (
                            refine(&data, closed, Scheme::Mlr { m: 1 }, levels).unwrap(),
                            recursive_m1::<Circle>(&data, closed, levels),
                        ),
                        (
                            refine(&data, closed, Scheme::Llr { m: 1 }, levels).unwrap(),
                            recursive_m1::<Linear>(&data, closed, levels),
                        ),
                    ] {
                        assert_eq!(direct.len(), reference.len());
                        for (j, (x, y)) in direct.iter().zip(&reference).enumerate() {
                            assert!(
                                (x.p - y.p).length() < 1e-12 * 10.0 && (x.n - y.n).length() < 1e-12,
                                "seed {seed} closed {closed} level {levels} pair {j}: {x:?} vs {y:?}"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn m1_sampling_gives_the_same_bits_with_and_without_vector_instructions() {
        for closed in [false, true] {
            let data = wobbly(37, 11);
            for levels in 1..=8 {
                let run = |arch: pulp::Arch, linear: bool| {
                    let mut out = Vec::new();
                    let r = if linear {
                        sample_edges_on::<Linear>(arch, &data, closed, levels, &mut out)
                    } else {
                        sample_edges_on::<Circle>(arch, &data, closed, levels, &mut out)
                    };
                    r.unwrap();
                    out.iter()
                        .map(|q| [q.p.x, q.p.y, q.n.x, q.n.y].map(f64::to_bits))
                        .collect::<Vec<_>>()
                };
                for linear in [false, true] {
                    assert_eq!(
                        run(pulp::Arch::new(), linear),
                        run(pulp::Arch::Scalar, linear),
                        "closed={closed} levels={levels} linear={linear}"
                    );
                }
            }
        }
    }

    #[test]
    fn fused_lane_riesenfeld_equals_the_multi_pass_level_bit_for_bit() {
        for seed in 0..30 {
            let data = validated(&wobbly(2 + seed as usize % 7, seed)).unwrap();
            for closed in [false, true] {
                for m in 1..=7 {
                    let (mut fused, mut multi) = (Vec::new(), Vec::new());
                    let a = lane_riesenfeld_fused::<Circle>(&data, closed, m, &mut fused);
                    let b = lane_riesenfeld_level::<Circle>(&data, closed, m, &mut multi);
                    assert_eq!(a, b);
                    if a.is_ok() {
                        assert_eq!(fused, multi, "seed {seed} closed {closed} m {m}");
                    }
                    let (mut fused, mut multi) = (Vec::new(), Vec::new());
                    lane_riesenfeld_fused::<Linear>(&data, closed, m, &mut fused).unwrap();
                    lane_riesenfeld_level::<Linear>(&data, closed, m, &mut multi).unwrap();
                    assert_eq!(fused, multi, "linear seed {seed} closed {closed} m {m}");
                }
            }
        }
    }

    /// Long enough for the threaded paths (above `PARALLEL_MIN_PAIRS`).
    fn long_polygon() -> Vec<Pnp> {
        let k = PARALLEL_MIN_PAIRS / 2 + 1234;
        (0..k)
            .map(|i| {
                let t = i as f64 / k as f64 * TAU;
                Pnp {
                    p: (10.0 + (37.0 * t).sin()) * DVec2::from_angle(t),
                    n: DVec2::from_angle(t + 0.3 * (11.0 * t).cos()),
                }
            })
            .collect()
    }

    /// The first index where two refined polygons differ (or their lengths).
    fn first_difference(a: &[Pnp], b: &[Pnp]) -> Option<usize> {
        (a.len() != b.len())
            .then_some(usize::MAX)
            .or_else(|| a.iter().zip(b).position(|(x, y)| x != y))
    }

    #[test]
    fn threaded_paths_equal_the_serial_kernels() {
        let data = long_polygon();
        // refine normalises its input; the serial references get it normalised.
        let normalised = validated(&data).unwrap();
        for closed in [false, true] {
            for m in [2, 3] {
                let mut serial = Vec::new();
                lane_riesenfeld_level::<Circle>(&normalised, closed, m, &mut serial).unwrap();
                let threaded = refine(&data, closed, Scheme::Mlr { m }, 1).unwrap();
                assert_eq!(first_difference(&threaded, &serial), None, "m={m}");
                let mut serial = Vec::new();
                lane_riesenfeld_level::<Linear>(&normalised, closed, m, &mut serial).unwrap();
                let threaded = refine(&data, closed, Scheme::Llr { m }, 1).unwrap();
                assert_eq!(first_difference(&threaded, &serial), None, "LLR m={m}");
            }
            let threaded = refine(&data, closed, Scheme::L4pt, 1).unwrap();
            let serial = four_point_reference(&normalised, closed, true);
            assert_eq!(first_difference(&threaded, &serial), None, "L4Pt");
            let threaded = refine(&data, closed, Scheme::M4pt, 1).unwrap();
            let serial = four_point_reference(&normalised, closed, false);
            assert_eq!(first_difference(&threaded, &serial), None, "M4Pt");
            let direct = refine(&data, closed, Scheme::Mlr { m: 1 }, 2).unwrap();
            let reference = recursive_m1::<Circle>(&normalised, closed, 2);
            assert_eq!(direct.len(), reference.len());
            for (x, y) in direct.iter().zip(&reference) {
                assert!((x.p - y.p).length() < 1e-12 && (x.n - y.n).length() < 1e-12);
            }
        }
    }

    #[test]
    fn threaded_paths_report_the_first_opposite_normals() {
        let mut data = long_polygon();
        for i in [30_000, 20_000] {
            data[i + 1].n = -data[i].n;
        }
        for scheme in [Scheme::Mlr { m: 1 }, Scheme::Mlr { m: 3 }, Scheme::M4pt] {
            let Err(GeomError::RefineOppositeNormals { level, step, index }) =
                refine(&data, true, scheme, 1)
            else {
                panic!("{scheme}: no error");
            };
            assert_eq!((level, step), (1, 0), "{scheme}");
            // M4Pt meets edge 20 000 → 20 001 first from the new pair of
            // edge 19 999 (its right −⅛ average).
            let expected = if scheme == Scheme::M4pt {
                19_999
            } else {
                20_000
            };
            assert_eq!(index, expected, "{scheme}");
        }
    }

    #[test]
    fn m1_direct_sampling_reports_opposite_normals_like_the_recursion() {
        let mut data = wobbly(5, 7);
        data[3].n = -data[2].n;
        assert_eq!(
            refine(&data, false, Scheme::Mlr { m: 1 }, 3),
            Err(GeomError::RefineOppositeNormals {
                level: 1,
                step: 0,
                index: 2
            })
        );
        // The linear twin keeps the first pair's normal along that edge.
        let fine = refine(&data, false, Scheme::Llr { m: 1 }, 3).unwrap();
        let reference = recursive_m1::<Linear>(&data, false, 3);
        assert!(fine[16..24].iter().all(|q| q.n == data[2].n));
        for (x, y) in fine.iter().zip(&reference) {
            assert!((x.p - y.p).length() < 1e-12 && (x.n - y.n).length() < 1e-12);
        }
    }

    /// One 4-point level from the public averages, the reference for the
    /// shared-chain kernel.
    fn four_point_reference(src: &[Pnp], closed: bool, linear: bool) -> Vec<Pnp> {
        use crate::geom::{circle_average, linear_average};
        let avg = |a: Pnp, b: Pnp, w: f64| {
            if linear {
                linear_average(a, b, w)
            } else {
                circle_average(a, b, w).unwrap()
            }
        };
        let n = src.len();
        let at = |k: isize| -> Pnp {
            if k < 0 {
                if closed {
                    src[n - 1]
                } else {
                    avg(src[0], src[1], -1.0)
                }
            } else if (k as usize) < n {
                src[k as usize]
            } else if closed {
                src[k as usize - n]
            } else {
                avg(src[n - 1], src[n - 2], -1.0)
            }
        };
        let edges = if closed { n } else { n - 1 };
        let mut out = Vec::new();
        for i in 0..edges as isize {
            out.push(at(i));
            let left = avg(at(i), at(i - 1), -0.125);
            let right = avg(at(i + 1), at(i + 2), -0.125);
            out.push(avg(left, right, 0.5));
        }
        if !closed {
            out.push(src[n - 1]);
        }
        out
    }

    #[test]
    fn four_point_kernel_equals_the_public_averages_bit_for_bit() {
        for seed in 0..40 {
            // refine normalises its input; so does the reference's input.
            let data = wobbly(2 + seed as usize % 7, seed);
            let normalised = validated(&data).unwrap();
            for closed in [false, true] {
                for (scheme, linear) in [(Scheme::M4pt, false), (Scheme::L4pt, true)] {
                    let Ok(fine) = refine(&data, closed, scheme, 1) else {
                        continue;
                    };
                    assert_eq!(fine, four_point_reference(&normalised, closed, linear));
                }
            }
        }
    }

    #[test]
    fn lengths_match_refined_len() {
        let data = circle(7, 1.0, 0.0, 3.0);
        for closed in [false, true] {
            for scheme in [
                Scheme::Mlr { m: 1 },
                Scheme::Mlr { m: 4 },
                Scheme::M4pt,
                Scheme::Llr { m: 2 },
                Scheme::L4pt,
            ] {
                for levels in 0..4 {
                    let out = refine(&data, closed, scheme, levels).unwrap();
                    assert_eq!(out.len(), refined_len(7, closed, scheme, levels));
                }
            }
        }
    }

    #[test]
    fn open_ends_are_kept_and_arcs_reproduced() {
        let data = circle(5, 3.0, 0.2, 2.5);
        for scheme in [
            Scheme::Mlr { m: 1 },
            Scheme::Mlr { m: 2 },
            Scheme::Mlr { m: 5 },
            Scheme::M4pt,
        ] {
            let out = refine(&data, false, scheme, 5).unwrap();
            // The ends are the (normalised) end pairs, bit for bit.
            let first = Pnp::new(data[0].p, data[0].n).unwrap();
            let last = Pnp::new(data[4].p, data[4].n).unwrap();
            assert_eq!(out[0], first, "{scheme}");
            assert_eq!(out[out.len() - 1], last, "{scheme}");
            assert!(on_circle(&out, 3.0), "{scheme}");
        }
    }

    #[test]
    fn closed_circles_reproduced() {
        let data: Vec<Pnp> = circle(9, 2.0, 0.0, TAU)[..8].to_vec();
        for m in 1..=6 {
            assert!(on_circle(
                &refine(&data, true, Scheme::Mlr { m }, 4).unwrap(),
                2.0
            ));
        }
        assert!(on_circle(
            &refine(&data, true, Scheme::M4pt, 4).unwrap(),
            2.0
        ));
    }

    #[test]
    fn two_pair_polygons() {
        let data = circle(2, 1.0, 0.0, 1.0);
        for closed in [false, true] {
            for scheme in [Scheme::Mlr { m: 3 }, Scheme::M4pt, Scheme::L4pt] {
                let out = refine(&data, closed, scheme, 3).unwrap();
                assert!(out.iter().all(Pnp::is_finite));
            }
        }
        assert!(on_circle(
            &refine(&data, false, Scheme::M4pt, 3).unwrap(),
            1.0
        ));
    }

    #[test]
    fn errors() {
        let data = circle(4, 1.0, 0.0, 1.0);
        assert_eq!(
            refine(&data, true, Scheme::Mlr { m: 0 }, 1),
            Err(GeomError::InvalidDegree)
        );
        let mut bad = data.clone();
        bad[2].n = DVec2::ZERO;
        assert_eq!(
            refine(&bad, true, Scheme::M4pt, 1),
            Err(GeomError::ZeroNormal { index: 2 })
        );
        bad[2].n = DVec2::new(f64::NAN, 1.0);
        assert_eq!(
            refine(&bad, true, Scheme::M4pt, 1),
            Err(GeomError::NonFinite { index: 2 })
        );
        assert!(matches!(
            refine(&data, true, Scheme::Mlr { m: 1 }, 40),
            Err(GeomError::TooManyPairs { .. })
        ));
        // Opposite normals on edge 1 → 2.
        let mut opp = data.clone();
        opp[2].n = -opp[1].n;
        assert_eq!(
            refine(&opp, false, Scheme::Mlr { m: 3 }, 2),
            Err(GeomError::RefineOppositeNormals {
                level: 1,
                step: 0,
                index: 1
            })
        );
        assert!(refine(&opp, false, Scheme::Llr { m: 3 }, 2).is_ok());
        assert!(refine(&opp, false, Scheme::L4pt, 2).is_ok());
        assert!(matches!(
            refine(&opp, false, Scheme::M4pt, 2),
            Err(GeomError::RefineOppositeNormals { level: 1, .. })
        ));
    }

    #[test]
    fn linear_points_ignore_normals() {
        let pts = [
            DVec2::ZERO,
            DVec2::new(1.0, 2.0),
            DVec2::new(3.0, 1.0),
            DVec2::new(4.0, -1.0),
        ];
        let with = |angles: [f64; 4]| -> Vec<DVec2> {
            let data: Vec<Pnp> = pts
                .iter()
                .zip(angles)
                .map(|(&p, a)| Pnp {
                    p,
                    n: DVec2::from_angle(a),
                })
                .collect();
            refine(&data, false, Scheme::L4pt, 3)
                .unwrap()
                .iter()
                .map(|q| q.p)
                .collect()
        };
        assert_eq!(with([0.0, 1.0, 2.0, 3.0]), with([3.0, -1.0, 0.5, 0.0]));
    }

    #[test]
    fn l4pt_weights() {
        let pts = [0.0, 1.0, 5.0, 2.0].map(|y| Pnp {
            p: DVec2::new(0.0, y),
            n: DVec2::X,
        });
        let out = refine(&pts, true, Scheme::L4pt, 1).unwrap();
        // Edge 1 → 2: −1/16·0 + 9/16·1 + 9/16·5 − 1/16·2.
        assert_eq!(out[3].p.y, (9.0 + 45.0 - 2.0) / 16.0);
    }
}
