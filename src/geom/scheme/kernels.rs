//! The two binary averages the schemes are built from, the circle average
//! and the linear one, behind the trait [`Average`], with the interleaved
//! recurrences ("lanes") that sample one edge at dyadic weights.

use super::super::average::{
    circle_half_with, circle_minus_one_with, conj, geodesic_with, half_angle, rotation_between,
};
use super::numbers::Numbers;
use super::{PARALLEL_MIN_PAIRS, Pnp};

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
    /// `k·e(−σ/2 − σ/16)`, the chord's map: the chord rotation
    /// `R(−(1−ω)σ/2)` at `ω = −⅛` scaled by the bracket
    /// `k = −1 / (8 cos(σ/16) cos(σ/8) cos(σ/4))`, one complex number, so
    /// that an average takes one product for both.
    chord: glam::DVec2,
    /// `e(−σ/8)`, the normal's rotation `R(ωσ)`; `None`: the normal stays
    /// `a`'s (the linear average of opposite normals now takes the identity).
    normal_rot: Option<glam::DVec2>,
}

impl EighthChain {
    /// No chain: a zero chord map, the normal kept (for averages that need
    /// none).
    pub(super) const NONE: Self = Self {
        chord: glam::DVec2::ZERO,
        normal_rot: None,
    };

    #[inline]
    fn of(e: glam::DVec2) -> Self {
        let e1 = half_angle(e);
        let e2 = half_angle(e1);
        let e3 = half_angle(e2);
        let e4 = half_angle(e3);
        let bracket = -1.0 / (8.0 * e4.x * e3.x * e2.x);
        Self {
            chord: conj(e1.rotate(e4)) * bracket,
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

/// `v = (1 − n_a · n_b)/2 = sin²(σ/2)`, which chooses a pair's arithmetic
/// (see [`series_terms`]), with exactly the arithmetic of the block loops.
#[inline(always)]
fn v_of(a: glam::DVec2, b: glam::DVec2) -> f64 {
    (1.0 - (a.x * b.x + a.y * b.y)) * 0.5
}

impl EighthChain {
    /// The chain of [`LaneAverage::chain_lane`]'s numbers.
    #[inline(always)]
    fn from_lane(c: ChainLane) -> Self {
        Self {
            chord: glam::DVec2::new(c.cx, c.cy),
            normal_rot: Some(glam::DVec2::new(c.nrx, c.nry)),
        }
    }
}

/// The pair-by-pair `⊙_{−⅛}` chains take the small-angle series exactly
/// where the block loops do (by the pair's own angle, [`series_terms`]),
/// with the same arithmetic (the lane functions themselves), so that both
/// kernels give the same bits and a pair comes out the same in any block or
/// window. `⊙_½` keeps the exact half-angle chain (its series measured
/// slower on this machine: one square root and two divisions are cheap
/// next to three series and the blocks' tier scan).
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
        let (an, bn) = (a.n, b.n);
        let series = |c: (ChainLane, u64)| Some(EighthChain::from_lane(c.0));
        match series_terms(v_of(an, bn)) {
            2 => series(Self::chain_lane_series::<2>(an.x, an.y, bn.x, bn.y)),
            3 => series(Self::chain_lane_series::<3>(an.x, an.y, bn.x, bn.y)),
            6 => series(Self::chain_lane_series::<6>(an.x, an.y, bn.x, bn.y)),
            _ => rotation_between(an, bn).map(EighthChain::of),
        }
    }
    #[inline]
    fn minus_eighth_forward(a: &Pnp, b: &Pnp, c: &EighthChain) -> Pnp {
        Pnp {
            p: a.p + c.chord.rotate(b.p - a.p),
            n: c.normal_rot.map_or(a.n, |r| r.rotate(a.n)),
        }
    }
    #[inline]
    fn minus_eighth_backward(a: &Pnp, b: &Pnp, c: &EighthChain) -> Pnp {
        Pnp {
            p: b.p + conj(c.chord).rotate(a.p - b.p),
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

/// As for [`Circle`]: the chains' series where the block loops take them.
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
        let (an, bn) = (a.n, b.n);
        let series = |c: (ChainLane, u64)| Some(EighthChain::from_lane(c.0));
        match series_terms(v_of(an, bn)) {
            2 => return series(Self::chain_lane_series::<2>(an.x, an.y, bn.x, bn.y)),
            3 => return series(Self::chain_lane_series::<3>(an.x, an.y, bn.x, bn.y)),
            6 => return series(Self::chain_lane_series::<6>(an.x, an.y, bn.x, bn.y)),
            _ => {}
        }
        Some(EighthChain {
            chord: glam::DVec2::ZERO,
            // Opposite normals: the identity rotation (the first pair's
            // normal), as the block loops make it.
            normal_rot: Some(rotation_between(a.n, b.n).map_or(glam::DVec2::X, |e| {
                conj(half_angle(half_angle(half_angle(e))))
            })),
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

/// Pairs kept coordinates apart (struct of arrays), for the block kernels of
/// the by-level schemes: `x[i], y[i]` is pair `i`'s point, `nx[i], ny[i]` its
/// normal. A block of a few hundred pairs stays in the first-level cache, and
/// the loops over it work on several pairs at once in vector registers.
#[derive(Default, Clone, Debug)]
pub(super) struct Lanes {
    pub(super) x: Numbers,
    pub(super) y: Numbers,
    pub(super) nx: Numbers,
    pub(super) ny: Numbers,
}

impl Lanes {
    /// Empties the lanes, keeping their memory.
    #[inline]
    pub(super) fn clear(&mut self) {
        self.x.clear();
        self.y.clear();
        self.nx.clear();
        self.ny.clear();
    }

    /// The number of pairs.
    #[inline]
    pub(super) fn len(&self) -> usize {
        self.x.len()
    }

    /// Appends the pairs of `src`.
    #[inline(always)]
    pub(super) fn extend_from(&mut self, src: &[Pnp]) {
        let at = self.len();
        self.resize(at + src.len());
        self.load(at, src);
    }

    /// Overwrites pairs `at, at + 1, …` with those of `src`.
    #[inline(always)]
    pub(super) fn load(&mut self, at: usize, src: &[Pnp]) {
        let count = src.len();
        let (x, y) = (&mut self.x[at..at + count], &mut self.y[at..at + count]);
        let (nx, ny) = (&mut self.nx[at..at + count], &mut self.ny[at..at + count]);
        for (i, q) in src.iter().enumerate() {
            x[i] = q.p.x;
            y[i] = q.p.y;
            nx[i] = q.n.x;
            ny[i] = q.n.y;
        }
    }

    /// Overwrites pairs `0 … count − 1` with pairs `start, start + 1, …` of
    /// `src`, cyclically, after [`Lanes::room`] for them (longer lanes keep
    /// their length, so that lanes reused for levels of several lengths are
    /// not written with zeros each time they grow back).
    #[inline(always)]
    pub(super) fn load_cyclic(&mut self, src: &[Pnp], start: usize, count: usize) {
        self.room(count);
        let n = src.len();
        let mut from = start % n;
        let mut at = 0;
        while at < count {
            let take = (count - at).min(n - from);
            self.load(at, &src[from..from + take]);
            at += take;
            from = 0;
        }
    }

    /// Pair `k`.
    #[inline(always)]
    pub(super) fn pair(&self, k: usize) -> Pnp {
        Pnp {
            p: glam::DVec2::new(self.x[k], self.y[k]),
            n: glam::DVec2::new(self.nx[k], self.ny[k]),
        }
    }

    /// Overwrites pair `k` with `q`.
    #[inline(always)]
    pub(super) fn set(&mut self, k: usize, q: &Pnp) {
        (self.x[k], self.y[k], self.nx[k], self.ny[k]) = (q.p.x, q.p.y, q.n.x, q.n.y);
    }

    /// Makes room for at least `len` pairs: grows the lanes (new entries
    /// 0) where they are shorter, and keeps them where they are longer, so
    /// that buffers reused from call to call are not written twice.
    #[inline(always)]
    pub(super) fn room(&mut self, len: usize) {
        if self.len() < len {
            for lane in [&mut self.x, &mut self.y, &mut self.nx, &mut self.ny] {
                lane.reserve_exact(len - lane.len());
                lane.resize(len, 0.0);
            }
        }
    }

    /// Resizes every lane to `len` (new entries 0).
    #[inline(always)]
    pub(super) fn resize(&mut self, len: usize) {
        self.x.resize(len, 0.0);
        self.y.resize(len, 0.0);
        self.nx.resize(len, 0.0);
        self.ny.resize(len, 0.0);
    }
}

/// `e(α/2)` from `e(α) = (x, y)` on plain numbers, with exactly the
/// arithmetic of [`half_angle`]. `WIDE = false` is for callers that know
/// `x ≥ 0` (then only the first branch is taken); `WIDE = true` works out
/// both branches and picks one, so that a loop of them has no branch.
#[inline(always)]
pub(super) fn half_angle_lane<const WIDE: bool>(x: f64, y: f64) -> (f64, f64) {
    let c = ((1.0 + x) * 0.5).max(0.0).sqrt();
    let s_pos = y / (2.0 * c);
    if WIDE {
        let s_neg = ((1.0 - x) * 0.5).max(0.0).sqrt().copysign(y);
        (c, if x >= 0.0 { s_pos } else { s_neg })
    } else {
        (c, s_pos)
    }
}

/// `(n₀ · n₁, n₀ × n₁)` and whether the normals are opposite, as
/// [`rotation_between`] decides it, for a pass with the half angle's
/// branches as `WIDE` says ([`half_angle_lane`]). A narrow pass
/// (`WIDE = false`) never says opposite: opposite normals are obtuse
/// (`n₀ · n₁ < 0`), and a narrow pass that meets an obtuse pair is run
/// again wide, whose flags decide (so its values for obtuse pairs are
/// never kept, and it spares each pair the test).
#[inline(always)]
fn rotation_lane<const WIDE: bool>(anx: f64, any: f64, bnx: f64, bny: f64) -> (f64, f64, bool) {
    let d = anx * bnx + any * bny;
    let c = anx * bny - any * bnx;
    (
        d,
        c,
        WIDE && (d < 0.0) & (c.abs() <= super::super::average::OPPOSITE_TOLERANCE),
    )
}

/// `x` as `S`'s vectors, to write (of a length that is a multiple of
/// theirs).
#[inline(always)]
pub(super) fn vectors_mut<S: pulp::Simd>(x: &mut [f64]) -> &mut [S::f64s] {
    S::as_mut_simd_f64s(x).0
}

/// Whether some pairs of a loop in explicit vectors had opposite and obtuse
/// normals, gathered vector by vector as masks.
pub(super) struct VectorFlags<S: pulp::Simd> {
    opposite: S::m64s,
    obtuse: S::m64s,
}

/// A mask of `S`'s vectors with no lane set.
#[inline(always)]
pub(super) fn no_lanes<S: pulp::Simd>(simd: S) -> S::m64s {
    let zero = simd.splat_f64s(0.0);
    simd.less_than_f64s(zero, zero)
}

impl<S: pulp::Simd> VectorFlags<S> {
    /// None yet.
    #[inline(always)]
    pub(super) fn new(simd: S) -> Self {
        let none = no_lanes(simd);
        Self {
            opposite: none,
            obtuse: none,
        }
    }

    /// Adds one vector's masks.
    #[inline(always)]
    pub(super) fn add(&mut self, simd: S, opposite: S::m64s, obtuse: S::m64s) {
        self.opposite = simd.or_m64s(self.opposite, opposite);
        self.obtuse = simd.or_m64s(self.obtuse, obtuse);
    }

    /// `(some opposite, some obtuse)`.
    #[inline(always)]
    pub(super) fn any(&self, simd: S) -> (bool, bool) {
        (
            simd.first_true_m64s(self.opposite) < S::F64_LANES,
            simd.first_true_m64s(self.obtuse) < S::F64_LANES,
        )
    }
}

/// The numbers of some of `S`'s vectors, vector after vector.
#[inline(always)]
fn numbers<S: pulp::Simd>(v: &[S::f64s]) -> &[f64] {
    pulp::bytemuck::cast_slice::<S::f64s, f64>(v)
}

/// `x` as `S`'s vectors (of a length that is a multiple of theirs).
#[inline(always)]
pub(super) fn vectors<S: pulp::Simd>(x: &[f64]) -> &[S::f64s] {
    S::as_simd_f64s(x).0
}

/// `(rx·x − ry·y, ry·x + rx·y)` in `simd`'s vectors (the rotation of the
/// lane functions, same order).
#[inline(always)]
fn rotate_simd<S: pulp::Simd>(
    simd: S,
    (rx, ry): (S::f64s, S::f64s),
    (x, y): (S::f64s, S::f64s),
) -> (S::f64s, S::f64s) {
    (
        simd.sub_f64s(simd.mul_f64s(rx, x), simd.mul_f64s(ry, y)),
        simd.add_f64s(simd.mul_f64s(ry, x), simd.mul_f64s(rx, y)),
    )
}

/// `−v` in `simd`'s vectors.
#[inline(always)]
fn neg_simd<S: pulp::Simd>(simd: S, v: S::f64s) -> S::f64s {
    simd.xor_f64s(v, simd.splat_f64s(-0.0))
}

/// [`rotation_lane`] in `simd`'s vectors: `(d, c, opposite)`.
#[inline(always)]
fn rotation_simd<S: pulp::Simd, const WIDE: bool>(
    simd: S,
    anx: S::f64s,
    any: S::f64s,
    bnx: S::f64s,
    bny: S::f64s,
) -> (S::f64s, S::f64s, S::m64s) {
    let d = simd.add_f64s(simd.mul_f64s(anx, bnx), simd.mul_f64s(any, bny));
    let c = simd.sub_f64s(simd.mul_f64s(anx, bny), simd.mul_f64s(any, bnx));
    if !WIDE {
        return (d, c, no_lanes(simd));
    }
    let tolerance = simd.splat_f64s(super::super::average::OPPOSITE_TOLERANCE);
    let opposite = simd.and_m64s(
        simd.less_than_f64s(d, simd.splat_f64s(0.0)),
        simd.less_than_or_equal_f64s(simd.abs_f64s(c), tolerance),
    );
    (d, c, opposite)
}

/// [`half_angle_lane`] in `simd`'s vectors.
#[inline(always)]
fn half_angle_simd<S: pulp::Simd, const WIDE: bool>(
    simd: S,
    x: S::f64s,
    y: S::f64s,
) -> (S::f64s, S::f64s) {
    let (zero, half, one) = (
        simd.splat_f64s(0.0),
        simd.splat_f64s(0.5),
        simd.splat_f64s(1.0),
    );
    let root = |v| simd.sqrt_f64s(simd.max_f64s(simd.mul_f64s(v, half), zero));
    let c = root(simd.add_f64s(one, x));
    let s_pos = simd.div_f64s(y, simd.mul_f64s(simd.splat_f64s(2.0), c));
    if WIDE {
        // `copysign` of a number ≥ 0: its sign bit is clear.
        let sign = simd.and_f64s(y, simd.splat_f64s(-0.0));
        let s_neg = simd.or_f64s(root(simd.sub_f64s(one, x)), sign);
        (
            c,
            simd.select_f64s(simd.greater_than_or_equal_f64s(x, zero), s_pos, s_neg),
        )
    } else {
        (c, s_pos)
    }
}

/// The two pairs of one `⊙_{−⅛}` average and their edge's chain (`[cx, cy,
/// nrx, nry]`), in `S`'s vectors (see
/// [`LaneAverage::eighths_simd`]).
pub(super) type EighthLanes<S> = (
    [<S as pulp::Simd>::f64s; 4],
    [<S as pulp::Simd>::f64s; 4],
    [<S as pulp::Simd>::f64s; 4],
);

/// A pair on plain numbers: point `x, y`, normal `nx, ny`.
pub(super) type Lane4 = [f64; 4];

/// A lane average's flag: the normals were opposite (no circle average).
pub(super) const OPPOSITE: u64 = 1;
/// A lane average's flag: `n_a · n_b < 0`, where the half angle needs its
/// second branch (`WIDE`).
pub(super) const OBTUSE: u64 = 2;

/// A lane average's flag: the series pass met an angle too wide for its
/// series (or a non-finite one), so the block is redone exactly.
pub(super) const SERIES_MISS: u64 = 4;

/// How a block pass works out its averages: by the small-angle series with
/// `2`, `3` or `6` terms (see [`series_terms`]), exactly with the half
/// angle's first branch only (`BY_NARROW`), or exactly with both branches
/// (`BY_WIDE`, see [`half_angle_lane`]).
pub(super) const BY_NARROW: usize = 100;
/// See [`BY_NARROW`].
pub(super) const BY_WIDE: usize = 101;

/// The largest `v = sin²(σ/2) = (1 − n_a · n_b)/2` at which the series of
/// `terms` terms are taken: there their truncation error (checked against
/// 40-digit values of the functions) is below `5·10⁻¹⁷` relative, so they
/// agree with the exact half-angle chains to rounding. Six terms reach
/// `|σ| ≤ 0.0566` (about 3.2°), three `|σ| ≤ 2.8·10⁻³`, two
/// `|σ| ≤ 1.4·10⁻⁴`.
pub(super) const fn series_max(terms: usize) -> f64 {
    match terms {
        2 => 5e-9,
        3 => 2e-6,
        _ => 8e-4,
    }
}

/// The fewest series terms that take every `v ≤ v_max` (see
/// [`series_max`]), or `0` where none do (the exact chains).
#[inline(always)]
pub(super) fn series_terms(v_max: f64) -> usize {
    if v_max <= series_max(2) {
        2
    } else if v_max <= series_max(3) {
        3
    } else if v_max <= series_max(6) {
        6
    } else {
        0
    }
}

/// One series of a pair with `v = sin²(σ/2)`, `u = sin²σ`: `k₀ + k₁u +
/// … + k_{t−1}u^{t−1}` for the `t = series_terms(v)` terms the pair takes,
/// in a pass of `T ≥ t` terms (2, 3 or 6). The sums are nested (the three
/// terms extend the two, the six the three) and each pair picks its own
/// (a select, no branch), so a pair gets the same bits in a pass of any
/// `T` that takes it: a block runs the pass of its widest angle's tier.
#[inline(always)]
fn series<const T: usize>(k: &[f64; 6], u: f64, u2: f64, v: f64) -> f64 {
    let two = k[0] + u * k[1];
    if T == 2 {
        return two;
    }
    let three = two + u2 * k[2];
    let three = if v <= series_max(2) { two } else { three };
    if T == 3 {
        return three;
    }
    let six = (two + u2 * k[2]) + (u2 * u) * ((k[3] + u * k[4]) + u2 * k[5]);
    if v <= series_max(3) { three } else { six }
}

/// The series of the `⊙_{−⅛}` chain in `u = c² = sin²σ` (with
/// `c = n_a × n_b = sin σ`), each to `u⁵`: the exact rationals of their
/// Taylor coefficients (from `σ = asin c`, worked out with sympy) rounded to
/// `f64`. In `u` rather than in `1 − cos σ`, the rotations they make stay
/// unit where the normals' lengths are off by rounding.
///
/// `cos(σ/8)`: `1, −1/128, −85/32768, …`.
const COS_EIGHTH: [f64; 6] = [
    1.0,
    -0.0078125,
    -0.002593994140625,
    -0.0013821125030517578,
    -0.0008881152607500553,
    -0.0006313944431894924,
];
/// `sin(σ/8) / c`: `1/8, 21/1024, 2415/262144, …`.
const SIN_EIGHTH: [f64; 6] = [
    0.125,
    0.0205078125,
    0.009212493896484375,
    0.0054802000522613525,
    0.003728391311597079,
    0.0027449221829556336,
];
/// `k·cos(9σ/16)`, the chord map's first number (see [`EighthChain`]):
/// the bracket `k = −1 / (8 cos(σ/16) cos(σ/8) cos(σ/4)) = −sin(σ/16) /
/// sin(σ/2)` (`−1/8, −21/4096, …`) times the chord rotation's cosine
/// (`1, −81/512, …`), as one series: `−1/8, 15/1024, 1317/262144, …`. Its
/// truncation error, and that of [`CHORD_SIN`], is below `3·10⁻¹⁷`
/// relative at the bounds of [`series_max`] (checked against 40-digit
/// values), no more than the factors' own.
const CHORD_COS: [f64; 6] = [
    -0.125,
    0.0146484375,
    0.005023956298828125,
    0.00270196795463562,
    0.0017437725909985602,
    0.0012428033919604786,
];
/// `−k·sin(9σ/16) / c`, the chord map's second number over `c` (the
/// bracket times `−sin(9σ/16) / c`, `−9/16, −525/8192, …`): `9/128,
/// 357/32768, 20349/4194304, …`.
const CHORD_SIN: [f64; 6] = [
    0.0703125,
    0.010894775390625,
    0.004851579666137695,
    0.0028764219023287296,
    0.001953529044840252,
    0.0014366931743694522,
];

/// `c = n_a × n_b`, `u = c²`, `u²` and `v = (1 − n_a · n_b)/2`, and the
/// flag [`SERIES_MISS`] unless `v ≤` [`series_max`]`(T)` (so also for NaN).
#[inline(always)]
fn series_lane<const T: usize>(anx: f64, any: f64, bnx: f64, bny: f64) -> (f64, [f64; 3], u64) {
    let d = anx * bnx + any * bny;
    let c = anx * bny - any * bnx;
    let v = (1.0 - d) * 0.5;
    let u = c * c;
    let u2 = u * u;
    // Taken only where `v ≤ bound` holds, so NaN is declined too.
    let taken = v <= series_max(T);
    let miss = u64::from(!taken) * SERIES_MISS;
    (c, [u, u2, v], miss)
}

/// The pass for the pairs of normals `(a[t], b[t])`: the series tier
/// ([`series_terms`]) of the widest angle, whose pass also takes the
/// narrower angles' shorter series ([`series`]); `0` where every pair needs
/// the exact chains, and [`MIXED`] where some do and some take series. Each
/// pair's arithmetic is chosen by its own `v` alone, never by its block's,
/// so that a pair comes out the same whatever block it is made in
/// (`refine_update` gives `refine`'s bits). NaN is ignored here; the series
/// passes flag it.
#[inline(always)]
pub(super) fn block_terms<S: pulp::Simd>(
    simd: S,
    anx: &[f64],
    any: &[f64],
    bnx: &[f64],
    bny: &[f64],
) -> usize {
    let len = anx.len();
    let (any, bnx, bny) = (&any[..len], &bnx[..len], &bny[..len]);
    // Running minima and maxima in explicit vectors (`min(d, m)` is `d < m ?
    // d : m`, so a NaN `d` is passed over, as below). The compiler's own
    // loop, with one number or eight side by side, kept a dependency from
    // vector to vector (the scalar one took 8 % of M4Pt's time, measured).
    let whole = len - len % S::F64_LANES;
    let (a, b) = (vectors::<S>(&anx[..whole]), vectors::<S>(&any[..whole]));
    let (c, e) = (vectors::<S>(&bnx[..whole]), vectors::<S>(&bny[..whole]));
    let (mut least, mut most) = (simd.splat_f64s(1.0), simd.splat_f64s(-1.0));
    for (((anx, any), bnx), bny) in a.iter().zip(b).zip(c).zip(e) {
        let d = simd.add_f64s(simd.mul_f64s(*anx, *bnx), simd.mul_f64s(*any, *bny));
        least = simd.min_f64s(d, least);
        most = simd.max_f64s(d, most);
    }
    let (mut least, mut most) = (simd.reduce_min_f64s(least), simd.reduce_max_f64s(most));
    for t in whole..len {
        let d = anx[t] * bnx[t] + any[t] * bny[t];
        least = if d < least { d } else { least };
        most = if d > most { d } else { most };
    }
    // The widest angle has the least `d`, the narrowest the most.
    let (widest, narrowest) = (
        series_terms((1.0 - least) * 0.5),
        series_terms((1.0 - most) * 0.5),
    );
    if widest == 0 && narrowest != 0 {
        MIXED
    } else {
        widest
    }
}

/// A block pass whose pairs take series or the exact chains, each by its
/// own `v`: both are worked out and each pair picks its own (a select), so
/// the loop has no branch.
pub(super) const MIXED: usize = 102;

/// The flags of `(n_a · n_b, opposite)`, as plain bits so that a loop can
/// gather them with an `or`.
#[inline(always)]
fn flags(d: f64, opposite: bool) -> u64 {
    (u64::from(d < 0.0) << 1) | u64::from(opposite)
}

/// The chain of one edge for the 4-point block kernel on plain numbers (the
/// fields of [`EighthChain`]): the chord map (the bracket times the chord
/// rotation, one complex number), the normal rotation.
#[derive(Clone, Copy, Default)]
pub(super) struct ChainLane {
    pub(super) cx: f64,
    pub(super) cy: f64,
    pub(super) nrx: f64,
    pub(super) nry: f64,
}

/// The averages of [`Average`] on plain numbers, for the loops of the block
/// kernels, each with exactly the arithmetic of its [`Average`] counterpart
/// (so the same bits). Each also says whether its normals were opposite,
/// where the circle average has no value (the block is then redone by the
/// pair-by-pair kernel, which names the error).
pub(super) trait LaneAverage: Average {
    /// `a ⊙_½ b`, with `WIDE` as in [`half_angle_lane`] for `n_a · n_b`,
    /// and the flags [`OPPOSITE`] (the circle average only) and [`OBTUSE`].
    fn half_lane<const WIDE: bool>(a: Lane4, b: Lane4) -> (Lane4, u64);
    /// [`Average::eighth_chain`] of the edge with normals `a → b`, and its
    /// flags as for [`LaneAverage::half_lane`].
    fn chain_lane<const WIDE: bool>(anx: f64, any: f64, bnx: f64, bny: f64) -> (ChainLane, u64);
    /// [`LaneAverage::chain_lane`] by small-angle series (no square root or
    /// division), equal to it to rounding (`10⁻¹⁶` relative) where
    /// `sin²(σ/2) ≤` [`series_max`]`(TERMS)` (`TERMS` = 2, 3 or 6; the
    /// narrower angles take their own shorter series, see [`series`]);
    /// elsewhere it flags [`SERIES_MISS`] and the block is redone by
    /// `chain_lane`. The default is `chain_lane` with both branches (for
    /// averages without series: a series pass is not run again wide).
    #[inline(always)]
    fn chain_lane_series<const TERMS: usize>(
        anx: f64,
        any: f64,
        bnx: f64,
        bny: f64,
    ) -> (ChainLane, u64) {
        Self::chain_lane::<true>(anx, any, bnx, bny)
    }
    /// Whether [`LaneAverage::half_simd`] and [`LaneAverage::eighths_simd`]
    /// are this average's own (else the kernels' loops leave vectors to the
    /// compiler).
    const VECTOR_FORMS: bool = false;
    /// Whether the chains' point terms (`cx`, `cy` of
    /// [`ChainLane`]) are read; where not (the linear average's are 0), the
    /// chain loops do not store them.
    const CHAIN_POINTS: bool = true;
    /// Whether the 4-point kernels work out the edges' chains at all
    /// (where not, the chains' lanes are only given room, and the
    /// average's lane functions do not read them: the pipeline's floor,
    /// `floor.rs`).
    const CHAINS: bool = true;
    /// [`LaneAverage::half_lane`] on `S::F64_LANES` pairs at once in
    /// `simd`'s explicit vectors (coordinates apart), with the same
    /// operations in the same order, so with the same bits; and the masks of
    /// the pairs whose normals were opposite and obtuse. The default goes
    /// lane by lane through `half_lane` (right, but no faster than the
    /// compiler's own loops, which the kernels then use: see
    /// [`LaneAverage::VECTOR_FORMS`]).
    #[inline(always)]
    fn half_simd<S: pulp::Simd, const WIDE: bool>(
        simd: S,
        a: [S::f64s; 4],
        b: [S::f64s; 4],
    ) -> ([S::f64s; 4], S::m64s, S::m64s) {
        let zero = simd.splat_f64s(0.0);
        let (mut q, mut flagged) = ([zero; 4], [zero; 2]);
        {
            let (a, b) = (numbers::<S>(&a), numbers::<S>(&b));
            let lanes = S::F64_LANES;
            let q = pulp::bytemuck::cast_slice_mut::<S::f64s, f64>(&mut q);
            let flagged = pulp::bytemuck::cast_slice_mut::<S::f64s, f64>(&mut flagged);
            let pair =
                |v: &[f64], l: usize| [v[l], v[lanes + l], v[2 * lanes + l], v[3 * lanes + l]];
            for l in 0..lanes {
                let (r, f) = Self::half_lane::<WIDE>(pair(a, l), pair(b, l));
                for (k, r) in r.into_iter().enumerate() {
                    q[k * lanes + l] = r;
                }
                flagged[l] = f64::from(u8::from(f & OPPOSITE != 0));
                flagged[lanes + l] = f64::from(u8::from(f & OBTUSE != 0));
            }
        }
        let half = simd.splat_f64s(0.5);
        (
            q,
            simd.greater_than_f64s(flagged[0], half),
            simd.greater_than_f64s(flagged[1], half),
        )
    }
    /// [`LaneAverage::forward_lane`] and [`LaneAverage::backward_lane`] on
    /// `S::F64_LANES` pairs at once in `simd`'s explicit vectors, with the
    /// same operations in the same order; the chains as `[cx, cy, nrx,
    /// nry]`. The default goes lane by lane, as for
    /// [`LaneAverage::half_simd`].
    #[inline(always)]
    fn eighths_simd<S: pulp::Simd>(
        simd: S,
        (a, b, c): EighthLanes<S>,
        (fa, fb, fc): EighthLanes<S>,
    ) -> ([S::f64s; 4], [S::f64s; 4]) {
        let zero = simd.splat_f64s(0.0);
        let (mut left, mut right) = ([zero; 4], [zero; 4]);
        {
            let lanes = S::F64_LANES;
            let (a, b, c) = (numbers::<S>(&a), numbers::<S>(&b), numbers::<S>(&c));
            let (fa, fb, fc) = (numbers::<S>(&fa), numbers::<S>(&fb), numbers::<S>(&fc));
            let left = pulp::bytemuck::cast_slice_mut::<S::f64s, f64>(&mut left);
            let right = pulp::bytemuck::cast_slice_mut::<S::f64s, f64>(&mut right);
            let pair =
                |v: &[f64], l: usize| [v[l], v[lanes + l], v[2 * lanes + l], v[3 * lanes + l]];
            let chain = |v: &[f64], l: usize| ChainLane {
                cx: v[l],
                cy: v[lanes + l],
                nrx: v[2 * lanes + l],
                nry: v[3 * lanes + l],
            };
            for l in 0..lanes {
                let q = Self::backward_lane(pair(a, l), pair(b, l), &chain(c, l));
                let r = Self::forward_lane(pair(fa, l), pair(fb, l), &chain(fc, l));
                for k in 0..4 {
                    left[k * lanes + l] = q[k];
                    right[k * lanes + l] = r[k];
                }
            }
        }
        (left, right)
    }
    /// [`Average::minus_eighth_forward`].
    fn forward_lane(a: Lane4, b: Lane4, c: &ChainLane) -> Lane4;
    /// [`Average::minus_eighth_backward`].
    fn backward_lane(a: Lane4, b: Lane4, c: &ChainLane) -> Lane4;
}

impl LaneAverage for Circle {
    const VECTOR_FORMS: bool = true;
    #[inline(always)]
    fn eighths_simd<S: pulp::Simd>(
        simd: S,
        (a, b, [cx, cy, nrx, nry]): EighthLanes<S>,
        (fa, fb, [fcx, fcy, fnrx, fnry]): EighthLanes<S>,
    ) -> ([S::f64s; 4], [S::f64s; 4]) {
        // `backward_lane`: the chain conjugated, from `b` back past it.
        let (vx, vy) = (simd.sub_f64s(a[0], b[0]), simd.sub_f64s(a[1], b[1]));
        let (px, py) = rotate_simd(simd, (cx, neg_simd(simd, cy)), (vx, vy));
        let (lnx, lny) = rotate_simd(simd, (nrx, neg_simd(simd, nry)), (b[2], b[3]));
        let left = [simd.add_f64s(b[0], px), simd.add_f64s(b[1], py), lnx, lny];
        // `forward_lane`.
        let (vx, vy) = (simd.sub_f64s(fb[0], fa[0]), simd.sub_f64s(fb[1], fa[1]));
        let (px, py) = rotate_simd(simd, (fcx, fcy), (vx, vy));
        let (rnx, rny) = rotate_simd(simd, (fnrx, fnry), (fa[2], fa[3]));
        let right = [simd.add_f64s(fa[0], px), simd.add_f64s(fa[1], py), rnx, rny];
        (left, right)
    }
    #[inline(always)]
    fn half_simd<S: pulp::Simd, const WIDE: bool>(
        simd: S,
        a: [S::f64s; 4],
        b: [S::f64s; 4],
    ) -> ([S::f64s; 4], S::m64s, S::m64s) {
        let [ax, ay, anx, any] = a;
        let [bx, by, bnx, bny] = b;
        let (d, c, opposite) = rotation_simd::<S, WIDE>(simd, anx, any, bnx, bny);
        let (c1, s1) = half_angle_simd::<S, WIDE>(simd, d, c);
        let (half, one) = (simd.splat_f64s(0.5), simd.splat_f64s(1.0));
        let tan_quarter = simd.div_f64s(s1, simd.add_f64s(one, c1));
        let (vx, vy) = (simd.sub_f64s(bx, ax), simd.sub_f64s(by, ay));
        let k = simd.mul_f64s(half, tan_quarter);
        let minus_vy = simd.xor_f64s(vy, simd.splat_f64s(-0.0));
        let mid = |p, q| simd.mul_f64s(simd.add_f64s(p, q), half);
        (
            [
                simd.sub_f64s(mid(ax, bx), simd.mul_f64s(k, minus_vy)),
                simd.sub_f64s(mid(ay, by), simd.mul_f64s(k, vx)),
                simd.sub_f64s(simd.mul_f64s(c1, anx), simd.mul_f64s(s1, any)),
                simd.add_f64s(simd.mul_f64s(s1, anx), simd.mul_f64s(c1, any)),
            ],
            opposite,
            simd.less_than_f64s(d, simd.splat_f64s(0.0)),
        )
    }
    /// The chord map `k·e(−9σ/16)` and `e(−σ/8)` by their series.
    #[inline(always)]
    fn chain_lane_series<const T: usize>(
        anx: f64,
        any: f64,
        bnx: f64,
        bny: f64,
    ) -> (ChainLane, u64) {
        let (c, [u, u2, v], miss) = series_lane::<T>(anx, any, bnx, bny);
        (
            ChainLane {
                cx: series::<T>(&CHORD_COS, u, u2, v),
                cy: c * series::<T>(&CHORD_SIN, u, u2, v),
                nrx: series::<T>(&COS_EIGHTH, u, u2, v),
                nry: -(c * series::<T>(&SIN_EIGHTH, u, u2, v)),
            },
            miss,
        )
    }
    #[inline(always)]
    fn half_lane<const WIDE: bool>(a: Lane4, b: Lane4) -> (Lane4, u64) {
        let [ax, ay, anx, any] = a;
        let [bx, by, _, _] = b;
        let (d, c, opposite) = rotation_lane::<WIDE>(anx, any, b[2], b[3]);
        let (c1, s1) = half_angle_lane::<WIDE>(d, c);
        let tan_quarter = s1 / (1.0 + c1);
        let (vx, vy) = (bx - ax, by - ay);
        let k = 0.5 * tan_quarter;
        (
            [
                (ax + bx) * 0.5 - k * -vy,
                (ay + by) * 0.5 - k * vx,
                c1 * anx - s1 * any,
                s1 * anx + c1 * any,
            ],
            flags(d, opposite),
        )
    }
    #[inline(always)]
    fn chain_lane<const WIDE: bool>(anx: f64, any: f64, bnx: f64, bny: f64) -> (ChainLane, u64) {
        let (d, c, opposite) = rotation_lane::<WIDE>(anx, any, bnx, bny);
        let (c1, s1) = half_angle_lane::<WIDE>(d, c);
        let (c2, s2) = half_angle_lane::<false>(c1, s1);
        let (c3, s3) = half_angle_lane::<false>(c2, s2);
        let (c4, s4) = half_angle_lane::<false>(c3, s3);
        let bracket = -1.0 / (8.0 * c4 * c3 * c2);
        (
            ChainLane {
                // conj(e1.rotate(e4)) * bracket.
                cx: (c1 * c4 - s1 * s4) * bracket,
                cy: -(s1 * c4 + c1 * s4) * bracket,
                nrx: c3,
                nry: -s3,
            },
            flags(d, opposite),
        )
    }
    #[inline(always)]
    fn forward_lane(a: Lane4, b: Lane4, c: &ChainLane) -> Lane4 {
        let (vx, vy) = (b[0] - a[0], b[1] - a[1]);
        [
            a[0] + (c.cx * vx - c.cy * vy),
            a[1] + (c.cy * vx + c.cx * vy),
            c.nrx * a[2] - c.nry * a[3],
            c.nry * a[2] + c.nrx * a[3],
        ]
    }
    #[inline(always)]
    fn backward_lane(a: Lane4, b: Lane4, c: &ChainLane) -> Lane4 {
        let (vx, vy) = (a[0] - b[0], a[1] - b[1]);
        let (cx, cy) = (c.cx, -c.cy);
        let (nrx, nry) = (c.nrx, -c.nry);
        [
            b[0] + (cx * vx - cy * vy),
            b[1] + (cy * vx + cx * vy),
            nrx * b[2] - nry * b[3],
            nry * b[2] + nrx * b[3],
        ]
    }
}

impl LaneAverage for Linear {
    const VECTOR_FORMS: bool = true;
    const CHAIN_POINTS: bool = false;
    #[inline(always)]
    fn eighths_simd<S: pulp::Simd>(
        simd: S,
        (a, b, [_, _, nrx, nry]): EighthLanes<S>,
        (fa, fb, [_, _, fnrx, fnry]): EighthLanes<S>,
    ) -> ([S::f64s; 4], [S::f64s; 4]) {
        let (nine, one) = (simd.splat_f64s(1.125), simd.splat_f64s(0.125));
        let line = |p, q| simd.sub_f64s(simd.mul_f64s(nine, p), simd.mul_f64s(one, q));
        // `backward_lane`: the chain conjugated.
        let (lnx, lny) = rotate_simd(simd, (nrx, neg_simd(simd, nry)), (b[2], b[3]));
        let left = [line(b[0], a[0]), line(b[1], a[1]), lnx, lny];
        let (rnx, rny) = rotate_simd(simd, (fnrx, fnry), (fa[2], fa[3]));
        let right = [line(fa[0], fb[0]), line(fa[1], fb[1]), rnx, rny];
        (left, right)
    }
    #[inline(always)]
    fn half_simd<S: pulp::Simd, const WIDE: bool>(
        simd: S,
        a: [S::f64s; 4],
        b: [S::f64s; 4],
    ) -> ([S::f64s; 4], S::m64s, S::m64s) {
        let [ax, ay, anx, any] = a;
        let [bx, by, bnx, bny] = b;
        let (d, c, opposite) = rotation_simd::<S, WIDE>(simd, anx, any, bnx, bny);
        let (c1, s1) = half_angle_simd::<S, WIDE>(simd, d, c);
        let nx = simd.sub_f64s(simd.mul_f64s(c1, anx), simd.mul_f64s(s1, any));
        let ny = simd.add_f64s(simd.mul_f64s(s1, anx), simd.mul_f64s(c1, any));
        let half = simd.splat_f64s(0.5);
        let zero = simd.splat_f64s(0.0);
        (
            [
                simd.mul_f64s(simd.add_f64s(ax, bx), half),
                simd.mul_f64s(simd.add_f64s(ay, by), half),
                // Opposite normals: the first pair's normal.
                simd.select_f64s(opposite, anx, nx),
                simd.select_f64s(opposite, any, ny),
            ],
            no_lanes(simd),
            simd.less_than_f64s(d, zero),
        )
    }
    /// `e(−σ/8)` by its series.
    #[inline(always)]
    fn chain_lane_series<const T: usize>(
        anx: f64,
        any: f64,
        bnx: f64,
        bny: f64,
    ) -> (ChainLane, u64) {
        let (c, [u, u2, v], miss) = series_lane::<T>(anx, any, bnx, bny);
        (
            ChainLane {
                cx: 0.0,
                cy: 0.0,
                nrx: series::<T>(&COS_EIGHTH, u, u2, v),
                nry: -(c * series::<T>(&SIN_EIGHTH, u, u2, v)),
            },
            miss,
        )
    }
    #[inline(always)]
    fn half_lane<const WIDE: bool>(a: Lane4, b: Lane4) -> (Lane4, u64) {
        let [ax, ay, anx, any] = a;
        let (d, c, opposite) = rotation_lane::<WIDE>(anx, any, b[2], b[3]);
        let (c1, s1) = half_angle_lane::<WIDE>(d, c);
        let (nx, ny) = (c1 * anx - s1 * any, s1 * anx + c1 * any);
        // Opposite normals: the first pair's normal, as `Linear::normal`.
        let (nx, ny) = if opposite { (anx, any) } else { (nx, ny) };
        (
            [(ax + b[0]) * 0.5, (ay + b[1]) * 0.5, nx, ny],
            flags(d, false),
        )
    }
    #[inline(always)]
    fn chain_lane<const WIDE: bool>(anx: f64, any: f64, bnx: f64, bny: f64) -> (ChainLane, u64) {
        let (d, c, opposite) = rotation_lane::<WIDE>(anx, any, bnx, bny);
        let (c1, s1) = half_angle_lane::<WIDE>(d, c);
        let (c2, s2) = half_angle_lane::<false>(c1, s1);
        let (c3, s3) = half_angle_lane::<false>(c2, s2);
        // Opposite normals: the first pair's normal, as the identity
        // rotation (`1·x − 0·y = x`), so that the loops need no branch.
        let (nrx, nry) = if opposite { (1.0, 0.0) } else { (c3, -s3) };
        (
            ChainLane {
                cx: 0.0,
                cy: 0.0,
                nrx,
                nry,
            },
            flags(d, false),
        )
    }
    #[inline(always)]
    fn forward_lane(a: Lane4, b: Lane4, c: &ChainLane) -> Lane4 {
        let (nx, ny) = (c.nrx * a[2] - c.nry * a[3], c.nry * a[2] + c.nrx * a[3]);
        [
            1.125 * a[0] - 0.125 * b[0],
            1.125 * a[1] - 0.125 * b[1],
            nx,
            ny,
        ]
    }
    #[inline(always)]
    fn backward_lane(a: Lane4, b: Lane4, c: &ChainLane) -> Lane4 {
        let (nrx, nry) = (c.nrx, -c.nry);
        let (nx, ny) = (nrx * b[2] - nry * b[3], nry * b[2] + nrx * b[3]);
        [
            1.125 * b[0] - 0.125 * a[0],
            1.125 * b[1] - 0.125 * a[1],
            nx,
            ny,
        ]
    }
}

/// Some lanes' pairs `from, from + 1, …, from + len − 1`, coordinates apart.
#[derive(Clone, Copy)]
pub(super) struct View<'a> {
    pub(super) x: &'a [f64],
    pub(super) y: &'a [f64],
    pub(super) nx: &'a [f64],
    pub(super) ny: &'a [f64],
}

impl Lanes {
    /// Pairs `from … from + len − 1`.
    #[inline(always)]
    pub(super) fn view(&self, from: usize, len: usize) -> View<'_> {
        View {
            x: &self.x[from..from + len],
            y: &self.y[from..from + len],
            nx: &self.nx[from..from + len],
            ny: &self.ny[from..from + len],
        }
    }
}

impl View<'_> {
    /// The number of pairs.
    #[inline(always)]
    pub(super) fn len(&self) -> usize {
        self.x.len()
    }
}

/// `out[t] = a[t] ⊙_½ b[t]` for every `t` (`a` and `b` of one length), one
/// loop over the lanes; returns whether some normals were opposite (only
/// ever for the circle average). The loop takes the half angle's first
/// branch only; where some `n_a · n_b < 0` it runs again with both.
///
/// Where the average has them ([`LaneAverage::VECTOR_FORMS`]), the loop works
/// in `simd`'s explicit vectors ([`LaneAverage::half_simd`], eight pairs
/// at once with AVX-512) and the last few pairs one by one, with the same
/// operations in the same order, so with the same bits.
#[inline(always)]
pub(super) fn half_into<S: pulp::Simd, A: LaneAverage>(
    simd: S,
    a: View<'_>,
    b: View<'_>,
    out: &mut Lanes,
) -> bool {
    let found = half_into_as::<S, A, false>(simd, a, b, out);
    let found = if found & OBTUSE != 0 {
        half_into_as::<S, A, true>(simd, a, b, out)
    } else {
        found
    };
    found & OPPOSITE != 0
}

/// [`half_into`] with the half angle's branches as `WIDE` says; returns
/// the flags of all the averages.
#[inline(always)]
fn half_into_as<S: pulp::Simd, A: LaneAverage, const WIDE: bool>(
    simd: S,
    a: View<'_>,
    b: View<'_>,
    out: &mut Lanes,
) -> u64 {
    let len = a.len();
    out.resize(len);
    let (ax, ay, anx, any) = (&a.x[..len], &a.y[..len], &a.nx[..len], &a.ny[..len]);
    let (bx, by, bnx, bny) = (&b.x[..len], &b.y[..len], &b.nx[..len], &b.ny[..len]);
    let (ox, oy) = (&mut out.x[..len], &mut out.y[..len]);
    let (onx, ony) = (&mut out.nx[..len], &mut out.ny[..len]);
    // Two flags apart: an `or` of the bits as one number kept the loop
    // from vectorising (measured).
    let (mut opposite, mut obtuse) = (false, false);
    let mut first = 0;
    if A::VECTOR_FORMS {
        let whole = len - len % S::F64_LANES;
        let (vax, vay, vanx, vany) = (
            vectors::<S>(&ax[..whole]),
            vectors::<S>(&ay[..whole]),
            vectors::<S>(&anx[..whole]),
            vectors::<S>(&any[..whole]),
        );
        let (vbx, vby, vbnx, vbny) = (
            vectors::<S>(&bx[..whole]),
            vectors::<S>(&by[..whole]),
            vectors::<S>(&bnx[..whole]),
            vectors::<S>(&bny[..whole]),
        );
        let vecs = vax.len();
        let (vax, vay, vanx, vany) = (&vax[..vecs], &vay[..vecs], &vanx[..vecs], &vany[..vecs]);
        let (vbx, vby, vbnx, vbny) = (&vbx[..vecs], &vby[..vecs], &vbnx[..vecs], &vbny[..vecs]);
        let (vox, voy) = (
            &mut vectors_mut::<S>(&mut ox[..whole])[..vecs],
            &mut vectors_mut::<S>(&mut oy[..whole])[..vecs],
        );
        let (vonx, vony) = (
            &mut vectors_mut::<S>(&mut onx[..whole])[..vecs],
            &mut vectors_mut::<S>(&mut ony[..whole])[..vecs],
        );
        let mut flags = VectorFlags::new(simd);
        for t in 0..vecs {
            let (q, o, w) = A::half_simd::<S, WIDE>(
                simd,
                [vax[t], vay[t], vanx[t], vany[t]],
                [vbx[t], vby[t], vbnx[t], vbny[t]],
            );
            (vox[t], voy[t], vonx[t], vony[t]) = (q[0], q[1], q[2], q[3]);
            flags.add(simd, o, w);
        }
        (opposite, obtuse) = flags.any(simd);
        first = whole;
    }
    for t in first..len {
        let (q, f) = A::half_lane::<WIDE>(
            [ax[t], ay[t], anx[t], any[t]],
            [bx[t], by[t], bnx[t], bny[t]],
        );
        ox[t] = q[0];
        oy[t] = q[1];
        onx[t] = q[2];
        ony[t] = q[3];
        opposite |= f & OPPOSITE != 0;
        obtuse |= f & OBTUSE != 0;
    }
    u64::from(opposite) | (u64::from(obtuse) << 1)
}

/// A placeholder pair for the room a kernel then fills.
const NO_PAIR: Pnp = Pnp {
    p: glam::DVec2::ZERO,
    n: glam::DVec2::ZERO,
};

/// Where a block kernel writes: appended to a vector through a [`Gather`],
/// or into a slice (one thread's stretch of a level made in parallel).
///
/// Appending, each [`put`](Self::put) interleaves its pairs into the
/// gather's block, in the cache (so that the interleaving loop is compiled
/// with the kernel's vector instructions), and the block goes to the
/// vector in one copy: when it would grow past [`GATHER_PAIRS`], before
/// pairs [`put_pairs`](Self::put_pairs) appends as they are, and at
/// [`flush`](Self::flush), which the sink's maker calls once it is done.
pub(super) enum Sink<'a> {
    Vec(&'a mut Vec<Pnp>, &'a mut Gather),
    Slice(&'a mut [Pnp]),
}

/// The block of pairs a [`Sink::Vec`] gathers its pairs in, `fill` of them,
/// kept from call to call so that appending allocates nothing.
#[derive(Default)]
pub(super) struct Gather {
    pairs: Vec<Pnp>,
    fill: usize,
}

/// The most pairs a [`Gather`] holds before they go to the vector: 256 KB,
/// in the second-level cache, a Lane–Riesenfeld tile's last level
/// (`TILE_PAIRS`; [`by_tiles`] appends after each tile, so a 4-point tile's
/// 4,096 pairs go in one copy too). One copy a 4-point block (256 pairs,
/// 8 KB) took M4Pt 1.10×, L4Pt 1.09×, MLR m = 3 1.04× the time of one a
/// tile on one thread; one copy every two 4-point tiles took the same as
/// one a tile, and one every four 1.02–1.03× (each measured in one
/// binary, 10,000 × 6: docs/benchmarks.md, tenth pass).
pub(super) const GATHER_PAIRS: usize = 8192;

impl<'a> Sink<'a> {
    /// Appends to `out` through `gather`, whatever it held before.
    pub(super) fn append_to(out: &'a mut Vec<Pnp>, gather: &'a mut Gather) -> Self {
        gather.fill = 0;
        Self::Vec(out, gather)
    }
}

impl Sink<'_> {
    /// Writes `count` pairs at `at` (a vector is appended to, in order):
    /// `even[0], odd[0], even[1], odd[1], …`.
    #[inline(always)]
    pub(super) fn put(&mut self, even: View<'_>, odd: View<'_>, at: usize, count: usize) {
        match self {
            Self::Vec(v, gather) => {
                if gather.fill + count > GATHER_PAIRS {
                    gather.flush_into(v);
                }
                let (from, to) = (gather.fill, gather.fill + count);
                interleave(even, odd, &mut gather.room(to)[from..]);
                gather.fill = to;
            }
            Self::Slice(s) => interleave(even, odd, &mut s[at..at + count]),
        }
    }

    /// Appends what an appending sink has gathered (a slice is written
    /// already).
    #[inline]
    pub(super) fn flush(&mut self) {
        if let Self::Vec(v, gather) = self {
            gather.flush_into(v);
        }
    }

    /// Writes `pairs` at `at` (a vector is appended to).
    #[inline]
    pub(super) fn put_pairs(&mut self, pairs: &[Pnp], at: usize) {
        match self {
            Self::Vec(v, gather) => {
                gather.flush_into(v);
                v.extend_from_slice(pairs);
            }
            Self::Slice(s) => s[at..at + pairs.len()].copy_from_slice(pairs),
        }
    }

    /// The same sink, borrowed for a while.
    #[inline]
    pub(super) fn reborrow(&mut self) -> Sink<'_> {
        match self {
            Self::Vec(v, gather) => Sink::Vec(v, gather),
            Self::Slice(s) => Sink::Slice(s),
        }
    }
}

impl Gather {
    /// An empty gather (for the thread-local block).
    const fn new() -> Self {
        Self {
            pairs: Vec::new(),
            fill: 0,
        }
    }

    /// The block's first `len` pairs, the block grown to `len` where it is
    /// shorter.
    #[inline]
    fn room(&mut self, len: usize) -> &mut [Pnp] {
        if self.pairs.len() < len {
            self.pairs.resize(len, NO_PAIR);
        }
        &mut self.pairs[..len]
    }

    /// The pairs its block has room for.
    #[cfg(test)]
    pub(super) fn held(&self) -> usize {
        self.pairs.len()
    }

    /// The gathered pairs appended to `out`, and none left.
    #[inline]
    fn flush_into(&mut self, out: &mut Vec<Pnp>) {
        out.extend_from_slice(&self.pairs[..self.fill]);
        self.fill = 0;
    }
}

/// `out = even[0], odd[0], even[1], odd[1], …` as pairs: with AVX-512 in
/// whole registers ([`interleave_v4`]; M4Pt and L4Pt 0.94×, MLR m = 3
/// 0.97× the time of the AVX2 loop on one thread, both paths measured in
/// one binary), else compiled for AVX2 at most (for AVX-512 the compiler
/// makes the plain loop of scatter instructions, with which M4Pt took
/// 1.15× the time: measured).
#[inline(always)]
fn interleave(even: View<'_>, odd: View<'_>, out: &mut [Pnp]) {
    #[cfg(target_arch = "x86_64")]
    if let Some(v4) = pulp::x86::V4::try_new() {
        struct Interleave<'a, 'b> {
            v4: pulp::x86::V4,
            even: View<'a>,
            odd: View<'a>,
            out: &'b mut [Pnp],
        }
        impl pulp::NullaryFnOnce for Interleave<'_, '_> {
            type Output = ();
            #[inline(always)]
            fn call(self) {
                // `vectorize` compiles this for `v4`'s instructions.
                interleave_v4(self.v4, self.even, self.odd, self.out);
            }
        }
        return v4.vectorize(Interleave { v4, even, odd, out });
    }
    #[cfg(target_arch = "x86_64")]
    if let Some(v3) = pulp::x86::V3::try_new() {
        struct Interleave<'a, 'b> {
            even: View<'a>,
            odd: View<'a>,
            out: &'b mut [Pnp],
        }
        impl pulp::WithSimd for Interleave<'_, '_> {
            type Output = ();
            #[inline(always)]
            fn with_simd<S: pulp::Simd>(self, _simd: S) {
                interleave_pairs(self.even, self.odd, self.out);
            }
        }
        return pulp::Simd::vectorize(v3, Interleave { even, odd, out });
    }
    interleave_pairs(even, odd, out);
}

/// [`interleave`] with AVX-512: eight even and eight odd pairs at a time,
/// from their coordinates' eight registers to the sixteen pairs' eight
/// (each register two pairs, `e_k, o_k`), in 24 shuffles, the rest as
/// [`interleave_pairs`] does. The same numbers in the same places as
/// [`interleave_pairs`]: only moved.
///
/// With `x₀…x₇` a register of even `x`s (`X` odd) and `[a, b]` the 128-bit
/// halves of pair `k`, `a = (x, y)` and `b = (n_x, n_y)`: `unpacklo(x, y)`
/// holds the `a` of the even pairs `0, 2, 4, 6`, `unpackhi` of `1, 3, 5,
/// 7`; two 128-bit shuffles of `a`s and `b`s give `[a₀, a₂, b₀, b₂]`, and
/// two of those (even, odd) give `[a₀, b₀, A₀, B₀] = e₀, o₀`.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn interleave_v4(v4: pulp::x86::V4, even: View<'_>, odd: View<'_>, out: &mut [Pnp]) {
    let avx = v4.avx512f;
    let half = out.len() / 2;
    let blocks = half / 8;
    let (e, o) = (even.view_to(half + out.len() % 2), odd.view_to(half));
    let numbers: &mut [f64] = bytemuck::cast_slice_mut(&mut out[..16 * blocks]);
    let regs = vectors_mut::<pulp::x86::V4>(numbers);
    for (b, to) in regs.chunks_exact_mut(8).enumerate() {
        let (ev, od) = (quads_v4(v4, &e, b), quads_v4(v4, &o, b));
        // `ev[0] = [a₀, a₂, b₀, b₂]` of the even pairs 0 and 2, `ev[2]`
        // the same of 1 and 3, and so on.
        for (q, (ev, od)) in ev.into_iter().zip(od).enumerate() {
            // Pairs `k` and `k + 2` of the eight (`k` = 0, 4, 1, 5).
            let k = [0, 4, 1, 5][q];
            to[k] = pulp::cast(avx._mm512_shuffle_f64x2::<0b10_00_10_00>(ev, od));
            to[k + 2] = pulp::cast(avx._mm512_shuffle_f64x2::<0b11_01_11_01>(ev, od));
        }
    }
    let done = 8 * blocks;
    interleave_pairs(e.skip(done), o.skip(done), &mut out[2 * done..]);
}

/// The halves `a`, `b` of the pairs `8·block + (0, 2, 4, 6)` and `+ (1, 3,
/// 5, 7)` of `v` as `[a₀, a₂, b₀, b₂]`, `[a₄, a₆, b₄, b₆]`, `[a₁, a₃, b₁,
/// b₃]`, `[a₅, a₇, b₅, b₇]` (see [`interleave_v4`]; a function, not a
/// closure, so that it is compiled for AVX-512).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn quads_v4(v4: pulp::x86::V4, v: &View<'_>, block: usize) -> [core::arch::x86_64::__m512d; 4] {
    let avx = v4.avx512f;
    let at = 8 * block..8 * block + 8;
    let load = |v: &[f64]| -> core::arch::x86_64::__m512d {
        pulp::cast(vectors::<pulp::x86::V4>(&v[at.clone()])[0])
    };
    let (x, y, nx, ny) = (load(v.x), load(v.y), load(v.nx), load(v.ny));
    let (a_lo, a_hi) = (avx._mm512_unpacklo_pd(x, y), avx._mm512_unpackhi_pd(x, y));
    let (b_lo, b_hi) = (
        avx._mm512_unpacklo_pd(nx, ny),
        avx._mm512_unpackhi_pd(nx, ny),
    );
    [
        avx._mm512_shuffle_f64x2::<0b01_00_01_00>(a_lo, b_lo),
        avx._mm512_shuffle_f64x2::<0b11_10_11_10>(a_lo, b_lo),
        avx._mm512_shuffle_f64x2::<0b01_00_01_00>(a_hi, b_hi),
        avx._mm512_shuffle_f64x2::<0b11_10_11_10>(a_hi, b_hi),
    ]
}

/// [`interleave`] for the instruction set of its caller.
#[inline(always)]
fn interleave_pairs(even: View<'_>, odd: View<'_>, out: &mut [Pnp]) {
    let half = out.len() / 2;
    let pair = |v: &View<'_>, t: usize| Pnp {
        p: glam::DVec2::new(v.x[t], v.y[t]),
        n: glam::DVec2::new(v.nx[t], v.ny[t]),
    };
    let (e, o) = (even.view_to(half + out.len() % 2), odd.view_to(half));
    let mut two = out.chunks_exact_mut(2);
    for (t, q) in (&mut two).enumerate() {
        q[0] = pair(&e, t);
        q[1] = pair(&o, t);
    }
    if let [last] = two.into_remainder() {
        *last = pair(&e, half);
    }
}

impl<'a> View<'a> {
    /// The first `len` pairs.
    #[inline(always)]
    pub(super) fn view_to(&self, len: usize) -> View<'a> {
        View {
            x: &self.x[..len],
            y: &self.y[..len],
            nx: &self.nx[..len],
            ny: &self.ny[..len],
        }
    }

    /// The pairs from `from` on.
    #[inline(always)]
    pub(super) fn skip(&self, from: usize) -> View<'a> {
        View {
            x: &self.x[from..],
            y: &self.y[from..],
            nx: &self.nx[from..],
            ny: &self.ny[from..],
        }
    }
}

/// Where one stretch of a level made in lanes writes: the next level's
/// coordinates (`x, y, nx, ny`, from the stretch's first pair on), or pairs.
pub(super) enum StretchOut<'a> {
    Lanes([&'a mut [f64]; 4]),
    Pairs(Sink<'a>),
}

/// `v` as pairs of numbers (an odd last number left out).
#[inline(always)]
pub(super) fn two(v: &mut [f64]) -> &mut [[f64; 2]] {
    v.as_chunks_mut::<2>().0
}

/// `to = even[0], odd[0], even[1], odd[1], …` coordinate by coordinate
/// (`to`'s four lanes of one length, `even` the longer where it is odd).
#[inline(always)]
pub(super) fn interleave_lanes(even: View<'_>, odd: View<'_>, to: &mut [&mut [f64]; 4]) {
    let [x, y, nx, ny] = to;
    for (e, o, to) in [
        (even.x, odd.x, &mut **x),
        (even.y, odd.y, &mut **y),
        (even.nx, odd.nx, &mut **nx),
        (even.ny, odd.ny, &mut **ny),
    ] {
        let len = to.len();
        let half = len / 2;
        let (e, o) = (&e[..half + len % 2], &o[..half]);
        if len % 2 == 1 {
            to[len - 1] = e[half];
        }
        let pairs = &mut two(to)[..half];
        for t in 0..half {
            pairs[t] = [e[t], o[t]];
        }
    }
}

/// Runs `f` with this thread's value in `kept` (a thread-local kept from
/// call to call, so that a kernel's buffers are allocated once), or with a
/// fresh one where the thread's is in use (a refinement within a
/// refinement, as a fallback may start).
pub(super) fn with_kept<T: Default + 'static, R>(
    kept: &'static std::thread::LocalKey<std::cell::RefCell<T>>,
    f: impl FnOnce(&mut T) -> R,
) -> R {
    kept.with(|cell| match cell.try_borrow_mut() {
        Ok(mut value) => f(&mut value),
        Err(_) => f(&mut T::default()),
    })
}

/// The last level of a refinement by `levels` levels, tile by tile, into
/// `out`: `tile(stretch, sink)` writes the `2^levels` pairs of each of the
/// control edges (or pairs) `stretch` (with `levels` 0, the result's own
/// pairs `stretch`, as the open Lane–Riesenfeld tiles take them), `per` of
/// them a tile out of `items`, through `sink`. `None` where a tile said so.
/// `out` ends with the level's pairs and room for `extra` more (what the
/// caller appends after): room for one pair more than the caller had
/// reserved made the 20 MB result of 10,000 × 6 move at every call, with
/// 5,000 page faults, 5× the time.
///
/// On one thread the tiles append in order, each gathered in a block kept
/// per thread ([`TILE_BLOCK`]) and appended in one copy: copied from the
/// cache, the block's pairs reach memory faster than the kernels' own
/// stores would, even into a kept result (L4Pt 1.05–1.07× the time in
/// place, measured). Where the level is long enough and rayon has threads,
/// each tile is made in its thread's block and copied into its own stretch
/// of `out`: over the pairs of a kept result that holds at least the level
/// and has room for `extra` (as `refine_into` gets it back from the editor,
/// a fit or the fair normals), otherwise over copies of a placeholder
/// filled first ([`fill_in_parallel`]). Every pair is written over.
pub(super) fn by_tiles(
    out: &mut Vec<Pnp>,
    items: usize,
    per: usize,
    levels: u32,
    extra: usize,
    tile: impl Fn(std::ops::Range<usize>, Sink<'_>) -> Option<()> + Sync,
) -> Option<()> {
    let (made, per_tile) = (items << levels, per << levels);
    let tile = |t: usize, sink: Sink<'_>| tile(t * per..((t + 1) * per).min(items), sink);
    if made >= PARALLEL_MIN_PAIRS && rayon::current_num_threads() > 1 {
        use rayon::prelude::*;
        room_to_write_over(out, made, extra, NO_PAIR, true);
        // Each tile made in the thread's block and copied into its stretch
        // at once (written in place, M4Pt took 1.12×, L4Pt 1.09×, MLR
        // m = 3 1.07× the time on two threads: measured in one binary).
        out.par_chunks_mut(per_tile)
            .enumerate()
            .try_for_each(|(t, chunk)| {
                with_kept(&TILE_BLOCK, |gather| {
                    let block = gather.room(chunk.len());
                    tile(t, Sink::Slice(block))?;
                    chunk.copy_from_slice(block);
                    Some(())
                })
            })
    } else {
        out.clear();
        out.reserve(made + extra);
        with_kept(&TILE_BLOCK, |gather| {
            // One copy a tile.
            let mut sink = Sink::append_to(out, gather);
            for t in 0..made.div_ceil(per_tile) {
                tile(t, sink.reborrow())?;
                sink.flush();
            }
            Some(())
        })
    }
}

thread_local! {
    /// The block of pairs [`by_tiles`] writes through on each thread, kept
    /// so that a refinement into kept buffers allocates nothing.
    static TILE_BLOCK: std::cell::RefCell<Gather> = const { std::cell::RefCell::new(Gather::new()) };
}

/// Whether `out` is a kept result that can be written over in place for a
/// result of `len` pairs and `extra` appended after: it holds at least `len`
/// pairs, with room for `extra` more.
pub(super) fn holds_room(out: &Vec<Pnp>, len: usize, extra: usize) -> bool {
    out.len() >= len && out.capacity() >= len + extra
}

/// `out` made `len` pairs long, for a caller that writes over every one of
/// them (with room for `extra` more, which it appends after): a kept result
/// that long already (as `refine_into` gets it back) is cut to length as it
/// is, anything else holds `len` copies of `q`, written by rayon's threads
/// where `parallel` (see [`fill_in_parallel`]).
pub(super) fn room_to_write_over(
    out: &mut Vec<Pnp>,
    len: usize,
    extra: usize,
    q: Pnp,
    parallel: bool,
) {
    if holds_room(out, len, extra) {
        out.truncate(len);
    } else {
        out.clear();
        out.reserve(len + extra);
        if parallel {
            fill_in_parallel(out, len, q);
        } else {
            out.resize(len, q);
        }
    }
}

/// `out` made `len` copies of `q` (it is empty), both threads writing: the
/// room a level made in parallel then fills (`resize` is one thread
/// writing the whole level, which cost M4Pt's last level more than the
/// level's own arithmetic on two threads).
pub(super) fn fill_in_parallel(out: &mut Vec<Pnp>, len: usize, q: Pnp) {
    use rayon::prelude::*;
    out.clear();
    out.par_extend(rayon::iter::repeat_n(q, len));
}
