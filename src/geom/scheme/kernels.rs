//! The two binary averages the schemes are built from, the circle average
//! and the linear one, behind the trait [`Average`], with the interleaved
//! recurrences ("lanes") that sample one edge at dyadic weights.

use super::super::average::{
    circle_half_with, circle_minus_one_with, conj, geodesic_with, half_angle, rotation_between,
};
use super::Pnp;

/// The binary averages a scheme is built from; `None` means opposite normals.
pub(super) trait Average {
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
pub(super) struct EighthChain {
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
pub(super) struct Circle;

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
pub(super) struct Linear;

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
