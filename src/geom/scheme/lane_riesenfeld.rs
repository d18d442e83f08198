//! The Lane–Riesenfeld levels (MLR and LLR): the direct edge sampling for
//! `m = 1`, the fused single-pass level and the multi-pass reference level.

use super::kernels::{
    Average, Gather, LaneAverage, Lanes, Sink, StretchOut, View, by_tiles, half_into, holds_room,
    interleave_lanes, with_kept,
};
use super::{PARALLEL_MIN_PAIRS, Pnp, Scheme, StepError};

/// MLR/LLR with `m = 1` at `levels ≥ 1` in one pass: each edge sampled at
/// `2^levels` dyadic weights, then (open) the last pair. `Err(index)` names
/// the first edge with opposite normals.
pub(super) fn sample_edges<A: Average>(
    src: &[Pnp],
    closed: bool,
    levels: u32,
    out: &mut Vec<Pnp>,
) -> Result<(), usize> {
    sample_edges_on::<A>(arcs_arch(), src, closed, levels, out)
}

/// The instruction set the edge sampling is compiled for: AVX2 at most.
/// Its lanes (`arc_lanes`, `line_lanes`) are left to the compiler, which
/// on an AVX-512 processor took 1.3× the time of the AVX2 build (measured).
fn arcs_arch() -> pulp::Arch {
    #[cfg(target_arch = "x86_64")]
    if let Some(v3) = pulp::x86::V3::try_new() {
        return pulp::Arch::V3(v3);
    }
    pulp::Arch::new()
}

/// [`sample_edges`] compiled for the instruction set of `arch`.
///
/// Where `out` already holds at least the edges' samples, with room for the
/// last pair (a kept result, as `refine_into` gets it back), each edge
/// writes over its own stretch in place, and where there are at least
/// [`PARALLEL_MIN_PAIRS`] samples, rayon's threads take stretches of edges.
/// Otherwise `out` is emptied and each edge is appended on this thread:
/// splitting the edges across threads would need the whole output filled
/// first, which costs more than the threads save here (measured). Every
/// edge's samples are the same bits either way.
pub(super) fn sample_edges_on<A: Average>(
    arch: pulp::Arch,
    src: &[Pnp],
    closed: bool,
    levels: u32,
    out: &mut Vec<Pnp>,
) -> Result<(), usize> {
    let n = src.len();
    let edges = if closed { n } else { n - 1 };
    let count = 1usize << levels;
    let made = edges * count;
    // Compiled for the widest vector instructions this processor has
    // (pulp's runtime dispatch), so the lanes of `arc_lanes`/`line_lanes`
    // fill whole vector registers. Only exact operations are used (no fused
    // multiply-add), so every processor gets the same bits.
    if holds_room(out, made, usize::from(!closed)) {
        out.truncate(made);
        let stretch = |first: usize, out: &mut [Pnp]| {
            arch.dispatch(SampleInPlace::<A> {
                src,
                first,
                levels,
                out,
                average: std::marker::PhantomData,
            })
        };
        if made >= PARALLEL_MIN_PAIRS && rayon::current_num_threads() > 1 {
            use rayon::prelude::*;
            // The first edge with opposite normals, whichever thread met it.
            if let Some(i) = out
                .par_chunks_mut(count * EDGES_PER_JOB)
                .enumerate()
                .filter_map(|(t, chunk)| stretch(t * EDGES_PER_JOB, chunk).err())
                .min()
            {
                return Err(i);
            }
        } else {
            stretch(0, out)?;
        }
    } else {
        out.clear();
        out.reserve(made + usize::from(!closed));
        arch.dispatch(SampleEdges::<A> {
            src,
            edges,
            levels,
            count,
            out,
            average: std::marker::PhantomData,
        })?;
    }
    if !closed {
        out.push(src[n - 1]);
    }
    Ok(())
}

/// Control edges per job of [`sample_edges_on`] on rayon's threads.
const EDGES_PER_JOB: usize = 256;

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

/// The edge loop of [`sample_edges`] over the samples of the edges `first …`
/// already in `out` (`2^levels` each), written over in place.
struct SampleInPlace<'a, A> {
    src: &'a [Pnp],
    first: usize,
    levels: u32,
    out: &'a mut [Pnp],
    average: std::marker::PhantomData<A>,
}

impl<A: Average> pulp::WithSimd for SampleInPlace<'_, A> {
    type Output = Result<(), usize>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Self::Output {
        let n = self.src.len();
        for (k, samples) in self.out.chunks_exact_mut(1 << self.levels).enumerate() {
            let i = self.first + k;
            let (a, b) = (&self.src[i], &self.src[if i + 1 == n { 0 } else { i + 1 }]);
            A::edge_samples(a, b, self.levels, samples).ok_or(i)?;
        }
        Ok(())
    }
}

/// One level of MLR/LLR in a single pass over the memory, with exactly the
/// arithmetic of [`lane_riesenfeld_level`] (so bit for bit the same pairs).
///
/// The level is made block by block ([`lr_block`]): each block of output
/// pairs gathers the control pairs it depends on into [`Lanes`] that stay in
/// the first-level cache, inserts the midpoints and runs the `m − 1`
/// smoothing steps there, each as one loop over the block's coordinates
/// (compiled for the widest vector instructions the processor has), then
/// writes its pairs once. A closed polygon's level is one level of
/// [`lane_riesenfeld_tiles`]; an open one takes its first and last `m − 1`
/// pairs (where the repeated ends act) from the multi-pass level of a few
/// end pairs. Where a block meets normals opposite within
/// [`OPPOSITE_TOLERANCE`](crate::geom::OPPOSITE_TOLERANCE) (the circle
/// average's error, or the linear twin's kept normal) the whole level is
/// made again by the multi-pass level, which names the step and index
/// exactly.
pub(super) fn lane_riesenfeld_fused<A: LaneAverage>(
    src: &[Pnp],
    closed: bool,
    m: u32,
    out: &mut Vec<Pnp>,
) -> Result<(), StepError> {
    if lr_blocks::<A>(src, closed, m, out).is_none() {
        #[cfg(test)]
        super::tests::FALLBACKS.with(|n| n.set(n.get() + 1));
        return lane_riesenfeld_level::<A>(src, closed, m, out);
    }
    Ok(())
}

/// Source pairs per block of [`lr_block`]: a block's lanes (`2·BLOCK + m`
/// pairs of four numbers, in a few arrays) stay within the first-level
/// cache.
const BLOCK: usize = 128;

/// The lanes one block of [`lr_block`] works in, kept from block to block
/// (and, through [`with_scratch`], from call to call).
#[derive(Default)]
pub(super) struct LrScratch {
    /// The control pairs a block depends on: the even pairs of `Q⁰`.
    src: Lanes,
    /// The even and odd pairs of the steps, two steps' worth.
    even: [Lanes; 2],
    odd: [Lanes; 2],
    /// The end pairs of an open level.
    ends: Vec<Pnp>,
    /// The pairs those are made from, in an open tile.
    end_src: Vec<Pnp>,
    /// A block's output pairs, on their way to the level (see [`Sink`]).
    pairs: Gather,
    /// A tile's levels, one after the other (see [`lane_riesenfeld_tiles`]).
    tile: [Lanes; 2],
}

thread_local! {
    /// Each thread's block lanes, so that a refinement allocates none.
    static SCRATCH: std::cell::RefCell<LrScratch> = std::cell::RefCell::new(LrScratch::default());
}

/// Runs `f` with this thread's [`LrScratch`] (see [`with_kept`]).
fn with_scratch<R>(f: impl FnOnce(&mut LrScratch) -> R) -> R {
    with_kept(&SCRATCH, f)
}

/// One block of an MLR/LLR level of degree `m`: from the control pairs
/// `src` (`P_s, P_{s+1}, …`, at least [`block_sources`]`(w, m)` of them),
/// the `w` pairs of `Qᵐ⁻¹` whose windows start at `Q⁰_{2s}, …,
/// Q⁰_{2s+w−1}` (each is `m − 1` smoothings of `m` consecutive `Q⁰`), as
/// their even and odd pairs, in `even` and `odd` (or `src`). Returns `None`
/// where some normals were opposite.
///
/// Each step is kept as its even and odd pairs, `Eₜ = Q₂ₜ` and
/// `Oₜ = Q₂ₜ₊₁`, so that a step is two loops over contiguous lanes:
/// `E'ₜ = Eₜ ⊙_½ Oₜ` and `O'ₜ = Oₜ ⊙_½ Eₜ₊₁`. For `Q⁰`, `E` is the control
/// pairs and `O` their midpoints `Pₜ ⊙_½ Pₜ₊₁`.
#[inline(always)]
fn lr_block<'a, S: pulp::Simd, A: LaneAverage>(
    simd: S,
    src: View<'a>,
    even: &'a mut [Lanes; 2],
    odd: &'a mut [Lanes; 2],
    m: u32,
    w: usize,
) -> Option<(View<'a>, View<'a>)> {
    let [e0, e1] = even;
    let [o0, o1] = odd;
    // Q⁰: `w + m − 1` pairs, the even ones the control pairs.
    let q0 = w + m as usize - 1;
    let (mut ne, mut no) = (q0.div_ceil(2), q0 / 2);
    let mut rare = half_into::<S, A>(simd, src.view_to(no), src.skip(1).view_to(no), o0);
    let (mut e_to, mut o_to) = ((e0, o0), (e1, o1));
    let mut from_src = true;
    for _ in 1..m {
        let (e, o) = if from_src {
            (src.view_to(ne), e_to.1.view(0, no))
        } else {
            (e_to.0.view(0, ne), e_to.1.view(0, no))
        };
        let (ee, oo) = (&mut *o_to.0, &mut *o_to.1);
        rare |= half_into::<S, A>(simd, e.view_to(no), o, ee);
        rare |= half_into::<S, A>(simd, o.view_to(ne - 1), e.skip(1), oo);
        (ne, no) = (no, ne - 1);
        std::mem::swap(&mut e_to, &mut o_to);
        from_src = false;
    }
    if rare {
        return None;
    }
    let (e, o) = (e_to.0, e_to.1);
    Some(if from_src {
        (src.view_to(ne), o.view(0, no))
    } else {
        (e.view(0, ne), o.view(0, no))
    })
}

/// [`lr_block`] of the control pairs in `scratch.src`, written to `out` at
/// `at`.
#[inline(always)]
fn lr_block_put<S: pulp::Simd, A: LaneAverage>(
    simd: S,
    scratch: &mut LrScratch,
    m: u32,
    w: usize,
    out: &mut Sink<'_>,
    at: usize,
) -> Option<()> {
    let LrScratch { src, even, odd, .. } = scratch;
    let (e, o) = lr_block::<S, A>(simd, src.view(0, src.len()), even, odd, m, w)?;
    out.put(e, o, at, w);
    Some(())
}

/// How many control pairs from `P_s` the block of `w` windows needs.
#[inline(always)]
fn block_sources(w: usize, m: u32) -> usize {
    (w + m as usize - 2).div_ceil(2) + 1
}

/// The level of [`lane_riesenfeld_fused`] by blocks; `None` where some
/// normals were opposite (or, open, the polygon is too short for blocks).
fn lr_blocks<A: LaneAverage>(src: &[Pnp], closed: bool, m: u32, out: &mut Vec<Pnp>) -> Option<()> {
    let n = src.len();
    out.clear();
    if closed {
        // One level of the tiles.
        return lane_riesenfeld_tiles::<A>(src, m, 1, out);
    }
    if !open_blocks_fit(n, m) {
        return None;
    }
    with_scratch(|scratch| {
        pulp::Arch::new().dispatch(LrOpen::<A> {
            src,
            m,
            ends: end_sources(m),
            out,
            scratch,
            average: std::marker::PhantomData,
        })
    })
}

/// `levels ≥ 1` closed levels of MLR/LLR of degree `m ≥ 1` (refinements
/// by MLR/LLR of degree 1 come this way only with the normal-consistent
/// average, or a level at a time: the others are sampled in closed form)
/// from the validated pairs `src` (at least 2) into `out`, tile by tile, as
/// the 4-point levels go (`four_point_tiles`): the same pairs, bit for bit,
/// as one level after another ([`lane_riesenfeld_fused`]); `None` where
/// some normals were opposite (the caller then goes level by level, which
/// names the first).
///
/// A tile is a stretch of control pairs `s₀ … s₁ − 1`, whose pairs at the
/// last level are `2^L·[s₀, s₁)`. A level's output pairs `[P, Q)` come
/// from the blocks of output `2⌊P/2⌋ …`, which read the pairs
/// `⌊P/2⌋ …` of the level before, [`block_sources`] of them, and so back
/// to the control pairs, which alone wrap round.
pub(super) fn lane_riesenfeld_tiles<A: LaneAverage>(
    src: &[Pnp],
    m: u32,
    levels: u32,
    out: &mut Vec<Pnp>,
) -> Option<()> {
    // Control pairs per tile: about `TILE_PAIRS` pairs at the last level.
    let per = (TILE_PAIRS >> levels).max(1);
    by_tiles(out, src.len(), per, levels, 0, |stretch, sink| {
        with_scratch(|scratch| {
            let mut lanes = std::mem::take(&mut scratch.tile);
            let done = lr_tile::<A>(src, m, levels, stretch, &mut lanes, scratch, sink);
            scratch.tile = lanes;
            done
        })
    })
}

/// Pairs per tile at the last level of [`lane_riesenfeld_tiles`] (the
/// level before in lanes, `16·TILE_PAIRS` bytes, stays in the second-level
/// cache). At 10,000 × 5, MLR m = 3 took 1.10× this one's time with half
/// of it; at 10,000 × 6 the two were even (measured).
const TILE_PAIRS: usize = 8192;

/// One tile of [`lane_riesenfeld_tiles`]: the control pairs `stretch`
/// through `levels` levels in `lanes`, the last level's pairs into `out`
/// (each level a dispatch of its own, as in `four_point::tile`).
fn lr_tile<A: LaneAverage>(
    src: &[Pnp],
    m: u32,
    levels: u32,
    stretch: std::ops::Range<usize>,
    [a, b]: &mut [Lanes; 2],
    scratch: &mut LrScratch,
    out: Sink<'_>,
) -> Option<()> {
    let (n, last) = (src.len() as i64, levels as usize);
    // The pairs `[P, Q)` of each level the tile needs (unwrapped), from the
    // last level's back.
    let mut ranges = [(0_i64, 0_i64); u64::BITS as usize + 1];
    ranges[last] = ((stretch.start as i64) << last, (stretch.end as i64) << last);
    for j in (0..last).rev() {
        let (p, q) = ranges[j + 1];
        let lo = p.div_euclid(2);
        ranges[j] = (lo, lo + block_sources((q - 2 * lo) as usize, m) as i64);
    }
    let (p, q) = ranges[0];
    a.load_cyclic(src, p.rem_euclid(n) as usize, (q - p) as usize);
    // `a`'s pair `k` is the level's pair `base + k`.
    let mut base = p;
    let mut out = Some(out);
    for j in 0..last {
        let ((p, _), (_, q)) = (ranges[j], ranges[j + 1]);
        // The outputs `2P … Q − 1`, from the pair `P` on.
        let (first, made) = ((p - base) as usize, (q - 2 * p) as usize);
        let level_out = if j + 1 < last {
            b.room(made);
            StretchOut::Lanes([
                &mut b.x[..made],
                &mut b.y[..made],
                &mut b.nx[..made],
                &mut b.ny[..made],
            ])
        } else {
            StretchOut::Pairs(out.take()?)
        };
        pulp::Arch::new().dispatch(LrLanes::<A> {
            src: a,
            m,
            first,
            end: 2 * first + made,
            out: level_out,
            at: 0,
            skip: false,
            scratch,
            average: std::marker::PhantomData,
        })?;
        std::mem::swap(a, b);
        base = 2 * p;
    }
    Some(())
}

/// The repeated ends of an open level reach `m − 1` pairs in from each
/// end; this many control pairs from an end make those exactly (see
/// [`LrOpen`]).
const fn end_sources(m: u32) -> usize {
    m as usize / 2 + 2
}

/// Whether an open polygon of `n` pairs is long enough for the blocks of
/// degree `m` (its ends' sources apart from the windows between).
const fn open_blocks_fit(n: usize, m: u32) -> bool {
    n >= m as usize + 4
}

/// `levels ≥ 1` open levels of MLR/LLR of degree `m ≥ 1` from the
/// validated pairs `src` into `out`, tile by tile, as the closed ones go
/// ([`lane_riesenfeld_tiles`]): the same pairs, bit for bit, as one open
/// level after another ([`lane_riesenfeld_fused`], [`LrOpen`]); `None`
/// where some normals were opposite, or where the polygon is too short
/// for the blocks (`n < m + 4`; the caller then goes level by level).
///
/// An open level of `nⱼ` pairs has `nⱼ₊₁ = 2nⱼ + m − 2`: output `k` is
/// window `k − (m − 1)` for `m − 1 ≤ k < 2nⱼ − 1`, and the `m − 1` pairs
/// at either end, where the repeated end pairs act, come from the
/// multi-pass level of the `ends` pairs at that end (as [`LrOpen`] makes
/// them). A tile is a stretch of the last level's pairs; going back a
/// level, its windows need the pairs [`block_sources`] says, and its ends
/// (the first and the last tile) the end pairs.
pub(super) fn lane_riesenfeld_open_tiles<A: LaneAverage>(
    src: &[Pnp],
    m: u32,
    levels: u32,
    out: &mut Vec<Pnp>,
) -> Option<()> {
    let n = src.len();
    if !open_blocks_fit(n, m) {
        return None;
    }
    // Each level's length (LLR's levels are as long as MLR's).
    let mut lens = [0_usize; u64::BITS as usize + 1];
    lens[0] = n;
    for j in 0..levels as usize {
        lens[j + 1] = Scheme::mlr(m).level_len(lens[j], false);
    }
    let total = lens[levels as usize];
    by_tiles(out, total, TILE_PAIRS, 0, 0, |stretch, sink| {
        with_scratch(|scratch| {
            let mut lanes = std::mem::take(&mut scratch.tile);
            let done = lr_open_tile::<A>(
                src,
                m,
                &lens[..=levels as usize],
                stretch,
                &mut lanes,
                scratch,
                sink,
            );
            scratch.tile = lanes;
            done
        })
    })
}

/// One tile of [`lane_riesenfeld_open_tiles`]: the last level's pairs
/// `stretch` (of the levels of lengths `lens`, the control pairs first),
/// through every level in `lanes`, into `out`.
///
/// Each level's windows start at an even window, so that a block reads its
/// control pairs from the first (as the closed blocks do): where a tile's
/// first window is odd, a level between makes one pair more before it, and
/// the last level leaves that pair out.
fn lr_open_tile<A: LaneAverage>(
    src: &[Pnp],
    m: u32,
    lens: &[usize],
    stretch: std::ops::Range<usize>,
    [a, b]: &mut [Lanes; 2],
    scratch: &mut LrScratch,
    mut out: Sink<'_>,
) -> Option<()> {
    let last = lens.len() - 1;
    let (reach, ends) = (m as usize - 1, end_sources(m));
    // The pairs `[P, Q)` each level makes (level 0: the control pairs it
    // reads), from the last level's back; and the windows `[W, V)` that
    // make each level's pairs between its ends (`W` even; empty where a
    // tile is all ends).
    let mut ranges = [(0_usize, 0_usize); u64::BITS as usize + 1];
    let mut windows = [(0_usize, 0_usize); u64::BITS as usize + 1];
    ranges[last] = (stretch.start, stretch.end);
    for j in (0..last).rev() {
        let (p, q) = ranges[j + 1];
        let (nj, inner_end) = (lens[j], 2 * lens[j] - 1);
        let (mut lo, mut hi) = (nj, 0);
        if p < reach {
            (lo, hi) = (0, ends);
        }
        if q > inner_end {
            (lo, hi) = (lo.min(nj - ends), nj);
        }
        let (wa, wb) = (p.max(reach) - reach, q.min(inner_end).saturating_sub(reach));
        if wa < wb {
            let even = wa & !1;
            windows[j + 1] = (even, wb);
            lo = lo.min(even / 2);
            hi = hi.max(even / 2 + block_sources(wb - even, m));
            if j + 1 < last {
                ranges[j + 1].0 = p.min(even + reach);
            }
        }
        ranges[j] = (lo, hi.min(nj));
    }
    let (lo, hi) = ranges[0];
    a.room(hi - lo);
    a.load(0, &src[lo..hi]);
    // `a`'s pair `k` is the level's pair `base + k`.
    let mut base = lo;
    for j in 0..last {
        let (p, q) = ranges[j + 1];
        let (nj, inner_end) = (lens[j], 2 * lens[j] - 1);
        let to_pairs = j + 1 == last;
        if !to_pairs {
            b.room(q - p);
        }
        if p < reach {
            let head = open_ends::<A>(a, base, 0, m, scratch)?;
            put_ends(&head[p..reach.min(q)], p, p, to_pairs, b, &mut out);
            scratch.ends = head;
        }
        let (even, wb) = windows[j + 1];
        if even < wb {
            let offset = (even + reach).max(p) - p;
            let first = even / 2 - base;
            let level_out = if to_pairs {
                StretchOut::Pairs(out.reborrow())
            } else {
                let span = offset..offset + (wb - even);
                StretchOut::Lanes([
                    &mut b.x[span.clone()],
                    &mut b.y[span.clone()],
                    &mut b.nx[span.clone()],
                    &mut b.ny[span],
                ])
            };
            pulp::Arch::new().dispatch(LrLanes::<A> {
                src: a,
                m,
                first,
                end: 2 * first + (wb - even),
                out: level_out,
                at: offset,
                skip: even + reach < p,
                scratch,
                average: std::marker::PhantomData,
            })?;
        }
        if q > inner_end {
            let tail = open_ends::<A>(a, base, nj - ends, m, scratch)?;
            let from = p.max(inner_end);
            let pairs = &tail[tail.len() - reach..][from - inner_end..q - inner_end];
            put_ends(pairs, from, p, to_pairs, b, &mut out);
            scratch.ends = tail;
        }
        std::mem::swap(a, b);
        base = p;
    }
    Some(())
}

/// The multi-pass open level of the level's pairs `start … start + ends −
/// 1` (`a`'s pair `k` the level's `base + k`), whose first (last) `m − 1`
/// pairs are the whole level's where `start` is its first (last `ends`)
/// pair; in `scratch.ends`' room, taken out (the caller puts it back).
fn open_ends<A: LaneAverage>(
    a: &Lanes,
    base: usize,
    start: usize,
    m: u32,
    scratch: &mut LrScratch,
) -> Option<Vec<Pnp>> {
    scratch.end_src.clear();
    scratch
        .end_src
        .extend((start..start + end_sources(m)).map(|k| a.pair(k - base)));
    let mut pairs = std::mem::take(&mut scratch.ends);
    lane_riesenfeld_level::<A>(&scratch.end_src, false, m, &mut pairs).ok()?;
    Some(pairs)
}

/// The end pairs `pairs`, the level's pairs `from, from + 1, …`, into the
/// level's lanes `b` (pair `k` at `k − p`) or, at the last level, `out`.
fn put_ends(
    pairs: &[Pnp],
    from: usize,
    p: usize,
    to_pairs: bool,
    b: &mut Lanes,
    out: &mut Sink<'_>,
) {
    if to_pairs {
        out.put_pairs(pairs, from - p);
    } else {
        for (i, q) in pairs.iter().enumerate() {
            b.set(from - p + i, q);
        }
    }
}

/// The blocks of a closed MLR/LLR level from control pair `first` on, for
/// the output pairs `2·first … end − 1`, from the lanes `src` (as
/// [`lane_riesenfeld_tiles`] keeps them) into `out`, as a
/// [`pulp::WithSimd`] operation (see [`LrClosed`]).
struct LrLanes<'a, A> {
    src: &'a Lanes,
    m: u32,
    first: usize,
    end: usize,
    out: StretchOut<'a>,
    /// Where the first pair goes in a sink that is a slice.
    at: usize,
    /// Whether the first output pair is left out (an open tile's last
    /// level whose first window is odd, see [`lr_open_tile`]).
    skip: bool,
    scratch: &'a mut LrScratch,
    average: std::marker::PhantomData<A>,
}

impl<A: LaneAverage> pulp::WithSimd for LrLanes<'_, A> {
    type Output = Option<()>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) -> Self::Output {
        let Self {
            src,
            m,
            first,
            end,
            mut out,
            at: offset,
            skip,
            scratch,
            ..
        } = self;
        let LrScratch { even, odd, .. } = scratch;
        let mut s = first;
        while 2 * s < end {
            let w = (2 * BLOCK).min(end - 2 * s);
            let at = 2 * (s - first);
            let (e, o) = lr_block::<S, A>(simd, src.view(s, block_sources(w, m)), even, odd, m, w)?;
            match &mut out {
                StretchOut::Lanes([x, y, nx, ny]) => {
                    let span = at..at + w;
                    let mut to = [
                        &mut x[span.clone()],
                        &mut y[span.clone()],
                        &mut nx[span.clone()],
                        &mut ny[span],
                    ];
                    interleave_lanes(e, o, &mut to);
                }
                StretchOut::Pairs(sink) => {
                    // With the first pair left out, the first block is
                    // `o₀, e₁, o₁, …` and every pair one place earlier.
                    let (e, o, at, w) = if skip && at == 0 {
                        (o, e.skip(1), offset, w - 1)
                    } else {
                        (e, o, offset + at - usize::from(skip), w)
                    };
                    sink.put(e, o, at, w)
                }
            }
            s += BLOCK;
        }
        Some(())
    }
}

/// An open MLR/LLR level of degree `m` (`n ≥ m + 4` pairs) as a
/// [`pulp::WithSimd`] operation: its first `m − 1` pairs from the
/// multi-pass level of the first `ends` control pairs, the windows that
/// the repeated ends do not reach by blocks, and its last `m − 1` pairs from
/// the multi-pass level of the last `ends` control pairs. (The multi-pass
/// level of `P₀ … P_{e−1}` has the whole polygon's `Qᵏⱼ` for `j ≤ 2e − 2`
/// at every step, and `e ≥ m/2` reaches `j = m − 2`; the last pairs
/// likewise.)
struct LrOpen<'a, A> {
    src: &'a [Pnp],
    m: u32,
    ends: usize,
    out: &'a mut Vec<Pnp>,
    scratch: &'a mut LrScratch,
    average: std::marker::PhantomData<A>,
}

impl<A: LaneAverage> pulp::WithSimd for LrOpen<'_, A> {
    type Output = Option<()>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) -> Self::Output {
        let Self {
            src,
            m,
            ends,
            out,
            scratch,
            ..
        } = self;
        let n = src.len();
        let reach = m as usize - 1;
        let mut end_pairs = std::mem::take(&mut scratch.ends);
        lane_riesenfeld_level::<A>(&src[..ends], false, m, &mut end_pairs).ok()?;
        out.extend_from_slice(&end_pairs[..reach]);
        // Windows 0 … 2n − m − 1 of Q⁰ (2n − 1 pairs), output j + m − 1.
        let windows = 2 * n - m as usize;
        let mut pairs = std::mem::take(&mut scratch.pairs);
        let mut sink = Sink::append_to(out, &mut pairs);
        let mut s = 0;
        while 2 * s < windows {
            let w = (2 * BLOCK).min(windows - 2 * s);
            scratch.src.clear();
            scratch
                .src
                .extend_from(&src[s..(s + block_sources(w, m)).min(n)]);
            lr_block_put::<S, A>(simd, scratch, m, w, &mut sink, 0)?;
            s += BLOCK;
        }
        sink.flush();
        scratch.pairs = pairs;
        lane_riesenfeld_level::<A>(&src[n - ends..], false, m, &mut end_pairs).ok()?;
        out.extend_from_slice(&end_pairs[end_pairs.len() - reach..]);
        scratch.ends = end_pairs;
        Some(())
    }
}

/// One level of MLR/LLR from `src` (at least 2 pairs) into `out`.
pub(super) fn lane_riesenfeld_level<A: Average>(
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
