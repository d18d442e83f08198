//! The 4-point levels: M4Pt and its linear twin L4Pt, and the Dodgson–Sabin
//! circle-preserving rule (DS4Pt).

use super::kernels::{
    Average, BY_NARROW, BY_WIDE, ChainLane, LaneAverage, Lanes, MIXED, OBTUSE, OPPOSITE,
    SERIES_MISS, Sink, StretchOut, VectorFlags, View, block_terms, by_tiles, fill_in_parallel,
    series_max, two, vectors, vectors_mut, with_kept,
};

use super::numbers::Numbers;
use super::{PARALLEL_MIN_PAIRS, Pnp, Put, StepError};

/// One level of M4Pt/L4Pt from `src` (at least 2 pairs) into `out`, with
/// exactly the arithmetic of [`four_point_pairs`] (so bit for bit the same
/// pairs).
///
/// The level is one level of [`four_point_tiles`]: each tile loads the
/// pairs its edges depend on into [`Lanes`], and each block of edges works
/// out its `⊙_{−⅛}` chains once, then the two `⊙_{−⅛}` averages and the
/// `⊙_½` of every new pair in loops over the block's coordinates (compiled
/// for the widest vector instructions the processor has), and writes its
/// pairs once. A polygon of two pairs, and a level where a block meets
/// opposite normals, are made by [`four_point_pairs`] (which then names
/// the edge exactly).
pub(super) fn four_point_level<A: LaneAverage>(
    src: &[Pnp],
    closed: bool,
    out: &mut Vec<Pnp>,
) -> Result<(), StepError> {
    if src.len() < 3 {
        return four_point_pairs::<A>(src, closed, out);
    }
    if four_point_tiles::<A>(src, closed, 1, out).is_none() {
        #[cfg(test)]
        super::tests::FALLBACKS.with(|n| n.set(n.get() + 1));
        return four_point_pairs::<A>(src, closed, out);
    }
    Ok(())
}

/// Edges per block of the block kernel.
const BLOCK: usize = 128;

/// The chains of a block's edges, one number of all of them per vector (see
/// [`ChainLane`]).
#[derive(Default)]
struct ChainLanes {
    cx: Numbers,
    cy: Numbers,
    nrx: Numbers,
    nry: Numbers,
    /// The series tier the last block took (see [`block_chains`]), or `0`.
    terms: usize,
}

impl ChainLanes {
    /// Room for `len` chains (longer lanes keep their length: the users
    /// slice what they use, and a block shorter than the last would
    /// otherwise write zeros to grow them back).
    #[inline(always)]
    fn resize(&mut self, len: usize) {
        if self.cx.len() >= len {
            return;
        }
        self.cx.resize(len, 0.0);
        self.cy.resize(len, 0.0);
        self.nrx.resize(len, 0.0);
        self.nry.resize(len, 0.0);
    }
}

/// The lanes one block of the 4-point kernel works in, kept from block to
/// block and (per thread) from call to call.
#[derive(Default)]
struct FpScratch {
    /// The chain of edge `P_k → P_{k+1}` of a block.
    chain: ChainLanes,
    /// The new pairs of a block of the last level.
    new: Lanes,
    /// A tile's levels, one after the other (see [`four_point_tiles`]).
    tile: [Lanes; 2],
}

thread_local! {
    /// Each thread's block lanes, so that a refinement allocates none.
    static SCRATCH: std::cell::RefCell<FpScratch> = std::cell::RefCell::new(FpScratch::default());
}

/// Runs `f` with this thread's [`FpScratch`] (see [`with_kept`]).
fn with_scratch<R>(f: impl FnOnce(&mut FpScratch) -> R) -> R {
    with_kept(&SCRATCH, f)
}

/// The chains of the edges with normals `(nx[k], ny[k]) → (nx[k + 1],
/// ny[k + 1])`, `k < count`, and their flags, each edge by its own angle:
/// the block takes the series tier of its widest angle (see
/// [`block_terms`]), the exact chains where some angle is too wide, both
/// where the block has both kinds.
///
/// A block first tries the tier the last one took (`chain.terms`): where
/// every pair's `v` is within that tier's bound (no [`SERIES_MISS`]), its
/// pass gives each pair the bits of the pass [`block_terms`] would choose,
/// the series being nested; only a miss costs the pass again. This spares
/// most blocks [`block_terms`]' own pass over the normals.
#[inline(always)]
fn block_chains<S: pulp::Simd, A: LaneAverage>(
    simd: S,
    nx: &[f64],
    ny: &[f64],
    chain: &mut ChainLanes,
    count: usize,
) -> u64 {
    let (nx, ny) = (&nx[..count + 1], &ny[..count + 1]);
    let tried = match chain.terms {
        2 => chains::<A, 2>(nx, ny, chain, count),
        3 => chains::<A, 3>(nx, ny, chain, count),
        6 => chains::<A, 6>(nx, ny, chain, count),
        _ => SERIES_MISS,
    };
    if tried & SERIES_MISS == 0 {
        return tried;
    }
    let terms = block_terms(simd, &nx[..count], &ny[..count], &nx[1..], &ny[1..]);
    chain.terms = terms;
    let mut found = match terms {
        2 => chains::<A, 2>(nx, ny, chain, count),
        3 => chains::<A, 3>(nx, ny, chain, count),
        6 => chains::<A, 6>(nx, ny, chain, count),
        0 => {
            let found = chains::<A, BY_NARROW>(nx, ny, chain, count);
            if found & OBTUSE != 0 {
                chains::<A, BY_WIDE>(nx, ny, chain, count)
            } else {
                found
            }
        }
        _ => SERIES_MISS,
    };
    if found & SERIES_MISS != 0 {
        found = chains::<A, MIXED>(nx, ny, chain, count);
    }
    found
}

/// The chains of [`block_chains`] by the arithmetic `MODE` names (a number
/// of series terms, [`BY_NARROW`], [`BY_WIDE`] or [`MIXED`]).
#[inline(always)]
fn chains<A: LaneAverage, const MODE: usize>(
    nx: &[f64],
    ny: &[f64],
    chain: &mut ChainLanes,
    count: usize,
) -> u64 {
    chain.resize(count);
    let (nx, ny) = (&nx[..count + 1], &ny[..count + 1]);
    let ChainLanes {
        cx, cy, nrx, nry, ..
    } = chain;
    let (cx, cy) = (&mut cx[..count], &mut cy[..count]);
    let (nrx, nry) = (&mut nrx[..count], &mut nry[..count]);
    // Two flags apart: an `or` of the bits as one number kept the loop
    // from vectorising (measured).
    let (mut opposite, mut obtuse, mut miss) = (false, false, false);
    for k in 0..count {
        let (c, f) = match MODE {
            BY_NARROW => A::chain_lane::<false>(nx[k], ny[k], nx[k + 1], ny[k + 1]),
            BY_WIDE => A::chain_lane::<true>(nx[k], ny[k], nx[k + 1], ny[k + 1]),
            MIXED => {
                let v = (1.0 - (nx[k] * nx[k + 1] + ny[k] * ny[k + 1])) * 0.5;
                let series = A::chain_lane_series::<6>(nx[k], ny[k], nx[k + 1], ny[k + 1]);
                let exact = A::chain_lane::<true>(nx[k], ny[k], nx[k + 1], ny[k + 1]);
                if v <= series_max(6) { series } else { exact }
            }
            _ => A::chain_lane_series::<MODE>(nx[k], ny[k], nx[k + 1], ny[k + 1]),
        };
        if A::CHAIN_POINTS {
            cx[k] = c.cx;
            cy[k] = c.cy;
        }
        nrx[k] = c.nrx;
        nry[k] = c.nry;
        opposite |= f & OPPOSITE != 0;
        obtuse |= f & OBTUSE != 0;
        miss |= f & SERIES_MISS != 0;
    }
    u64::from(opposite) | (u64::from(obtuse) << 1) | (u64::from(miss) << 2)
}

/// One level of M4Pt/L4Pt from `src` (at least 2 pairs) into `out`, pair by
/// pair: the reference of [`four_point_level`], and its path where normals
/// are opposite (whose error names the first edge that meets them).
///
/// Each edge's `⊙_{−⅛}` chain is worked out once and used by both new pairs
/// that need it (in opposite directions).
pub(super) fn four_point_pairs<A: Average>(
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
        fill_in_parallel(out, 2 * edges, src[0]);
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

/// `levels ≥ 1` levels of M4Pt/L4Pt from the validated pairs `src` (at
/// least 3) into `out`, tile by tile: the same pairs, bit for bit, as
/// one level after another ([`four_point_level`]); `None` where some
/// normals were opposite (the caller then goes level by level, which names
/// the first).
///
/// A tile is a stretch of the polygon's edges `e₀ … e₁ − 1` taken through
/// every level while its levels are in the cache, so that no level but the
/// last ever reaches memory (M4Pt's level before the last, 10 MB at
/// 10,000 × 6, was written at one level and read back at the next; with
/// tiles M4Pt takes about 0.8× its time). At the last level the
/// tile's edges are `2^{L−1}·[e₀, e₁)`, whose pairs are the result's
/// `2^L·[e₀, e₁)`; going back a level, the edges `[E, F)` need the pairs
/// `E − 1 … F + 1`, made by the edges `⌊(E − 1)/2⌋ … ⌊(F + 1)/2⌋` of the
/// level before. So each level of a tile reaches a pair or two past its
/// stretch, which the next tile makes again (about 4 edges a level, under
/// 1 % at 10,000 × 6).
///
/// A closed polygon's levels are shift-equivariant (pair `i` of a level of
/// `n` is pair `i + n`), so only the control pairs wrap. An open one's
/// stretches stop at its ends, where each level takes its own ghosts (as
/// [`four_point_level`] does) and its last pair, the last control pair.
/// Each pair is the function of its four pairs that the level-by-level
/// kernels compute, whatever the block or tile it is made in (see
/// [`block_terms`]), so the bits are theirs.
pub(super) fn four_point_tiles<A: LaneAverage>(
    src: &[Pnp],
    closed: bool,
    levels: u32,
    out: &mut Vec<Pnp>,
) -> Option<()> {
    let n = src.len();
    let edges = if closed { n } else { n - 1 };
    // Control edges per tile: about `TILE_EDGES` edges at the last level.
    let per = (TILE_EDGES >> (levels - 1)).max(1);
    // Room for the last control pair too.
    let extra = usize::from(!closed);
    by_tiles(out, edges, per, levels, extra, |stretch, sink| {
        with_scratch(|scratch| {
            let mut lanes = std::mem::take(&mut scratch.tile);
            let done = tile::<A>(src, closed, levels, stretch, &mut lanes, scratch, sink);
            scratch.tile = lanes;
            done
        })
    })?;
    if !closed {
        // Every level ends in the last control pair.
        out.push(src[n - 1]);
    }
    Some(())
}

/// Edges per tile at the last level of [`four_point_tiles`]: its levels'
/// lanes, about `32·TILE_EDGES` bytes for the last but one, stay in the
/// second-level cache.
const TILE_EDGES: usize = 2048;

/// One tile of [`four_point_tiles`]: the control edges `stretch` through
/// `levels` levels, in `lanes` (two levels at a time), the last level's
/// pairs from the tile's edges into `out` (an open polygon's last pair
/// left to the caller). Each level's lanes start one pair before the pairs
/// its edges make, which is where the ghost before an open polygon goes.
/// (Each level is a dispatch of its own: with the levels' loop inside one
/// [`pulp::WithSimd`] operation, the compiler left the levels between
/// unvectorised, and M4Pt took 1.6× its time.)
fn tile<A: LaneAverage>(
    src: &[Pnp],
    closed: bool,
    levels: u32,
    stretch: std::ops::Range<usize>,
    [a, b]: &mut [Lanes; 2],
    scratch: &mut FpScratch,
    out: Sink<'_>,
) -> Option<()> {
    let (n, last) = (src.len() as i64, levels as usize - 1);
    // Level `j`'s pairs and edges.
    let pairs_at = |j: usize| if closed { n << j } else { ((n - 1) << j) + 1 };
    let edges_at = |j: usize| pairs_at(j) - i64::from(!closed);
    // The edges `[E, F)` each level makes (of that level; unwrapped where
    // closed, within the ends where open), from the last back.
    let mut ranges = [(0_i64, 0_i64); u64::BITS as usize];
    ranges[last] = ((stretch.start as i64) << last, (stretch.end as i64) << last);
    for j in (0..last).rev() {
        let (e, f) = ranges[j + 1];
        let (e, f) = ((e - 1).div_euclid(2), (f + 1).div_euclid(2) + 1);
        ranges[j] = if closed {
            (e, f)
        } else {
            (e.max(0), f.min(edges_at(j)))
        };
    }
    // `a`'s pair `p` is the level's pair `base + p`.
    let (e, f) = ranges[0];
    let mut base = e - 1;
    if closed {
        a.load_cyclic(src, (e - 1).rem_euclid(n) as usize, (f - e + 3) as usize);
    } else {
        let (lo, hi) = ((e - 1).max(0), (f + 1).min(n - 1));
        a.room((f - e + 3) as usize);
        a.load((lo - base) as usize, &src[lo as usize..=hi as usize]);
    }
    let mut out = Some(out);
    for (j, &(e, f)) in ranges[..=last].iter().enumerate() {
        let at = |pair: i64| (pair - base) as usize;
        let ends = !closed && f == edges_at(j);
        if !closed {
            if e == 0 {
                let ghost = A::minus_one(&a.pair(at(0)), &a.pair(at(1)))?;
                a.set(at(-1), &ghost);
            }
            if ends {
                let m = pairs_at(j);
                let ghost = A::minus_one(&a.pair(at(m - 1)), &a.pair(at(m - 2)))?;
                a.set(at(m), &ghost);
            }
        }
        let (first, w) = (at(e - 1), (f - e) as usize);
        let level_out = if j < last {
            b.room(2 * w + 3);
            if ends {
                let q = a.pair(at(pairs_at(j) - 1));
                b.set(2 * w + 1, &q);
            }
            let span = 1..1 + 2 * w;
            StretchOut::Lanes([
                &mut b.x[span.clone()],
                &mut b.y[span.clone()],
                &mut b.nx[span.clone()],
                &mut b.ny[span],
            ])
        } else {
            StretchOut::Pairs(out.take()?)
        };
        pulp::Arch::new().dispatch(LaneEdges::<A> {
            src: a,
            first,
            end: first + w,
            out: level_out,
            scratch,
            average: std::marker::PhantomData,
        })?;
        std::mem::swap(a, b);
        base = 2 * e - 1;
    }
    Some(())
}

/// The edges `first … end − 1` of a 4-point level whose pairs are in the
/// lanes `src` (as [`four_point_tiles`] keeps them) into `out`, block by
/// block, as a [`pulp::WithSimd`] operation, so that the block loops are
/// compiled for the widest vectors the processor has.
struct LaneEdges<'a, A> {
    src: &'a Lanes,
    first: usize,
    end: usize,
    out: StretchOut<'a>,
    scratch: &'a mut FpScratch,
    average: std::marker::PhantomData<A>,
}

impl<A: LaneAverage> pulp::WithSimd for LaneEdges<'_, A> {
    type Output = Option<()>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) -> Self::Output {
        let Self {
            src,
            first,
            end,
            mut out,
            scratch,
            ..
        } = self;
        // Each level's angles are half its parent's: its first block
        // chooses its tier afresh.
        scratch.chain.terms = 0;
        let mut s = first;
        while s < end {
            let w = BLOCK.min(end - s);
            // P_{s−1} … P_{s+w+1}, where they are.
            let pairs = src.view(s, w + 3);
            let found = if A::CHAINS {
                block_chains::<S, A>(simd, pairs.nx, pairs.ny, &mut scratch.chain, w + 2)
            } else {
                scratch.chain.resize(w + 2);
                0
            };
            if found & OPPOSITE != 0 {
                return None;
            }
            let at = 2 * (s - first);
            // A level between: the old and new pairs' coordinates at once,
            // in one loop the compiler vectorises. The last level: the new
            // pairs into `scratch.new` (in explicit vectors where the
            // average has them), then interleaved with the old ones as
            // pairs. (The explicit vectors with the interleaving as a pass
            // of its own took M4Pt 1.4× the time at the levels between;
            // at the last, where that pass is needed anyway, they save
            // about 3 %: measured.)
            let found = match &mut out {
                StretchOut::Lanes(lanes) => {
                    let [x, y, nx, ny] = lanes;
                    let span = at..at + 2 * w;
                    let mut to = [
                        &mut x[span.clone()],
                        &mut y[span.clone()],
                        &mut nx[span.clone()],
                        &mut ny[span],
                    ];
                    let found = edges_into_lanes::<A, false>(pairs, &scratch.chain, w, &mut to);
                    if found & OBTUSE != 0 {
                        edges_into_lanes::<A, true>(pairs, &scratch.chain, w, &mut to)
                    } else {
                        found
                    }
                }
                StretchOut::Pairs(sink) => {
                    let found = new_pairs::<S, A>(simd, pairs, scratch, w);
                    sink.put(pairs.skip(1), scratch.new.view(0, w), at, 2 * w);
                    found
                }
            };
            if found & OPPOSITE != 0 {
                return None;
            }
            s += w;
        }
        Some(())
    }
}

/// The new pairs of a block's `w` edges into `scratch.new` by
/// [`edges_into_new`], with the half angle's second branch only where
/// some normals are obtuse. (A function, not a closure: a closure would not
/// be compiled for `simd`'s instruction set.)
#[inline(always)]
fn new_pairs<S: pulp::Simd, A: LaneAverage>(
    simd: S,
    pairs: View<'_>,
    scratch: &mut FpScratch,
    w: usize,
) -> u64 {
    let (chain, new) = (&scratch.chain, &mut scratch.new);
    let found = edges_into_new::<S, A, false>(simd, pairs, chain, w, new);
    if found & OBTUSE != 0 {
        edges_into_new::<S, A, true>(simd, pairs, chain, w, new)
    } else {
        found
    }
}

/// Edge `t`'s new pair in a block: `(P_{t−1} ⊙_{−⅛} P_t) ⊙_½ (P_{t+2}
/// ⊙_{−⅛} P_{t+1})` from the block's pairs (`P_{t−1}` at `t`) and chains
/// (edge `P_{t−1} → P_t` at `t`), and its flags.
#[inline(always)]
fn new_pair<A: LaneAverage, const WIDE: bool>(
    g: impl Fn(usize) -> [f64; 4],
    c: impl Fn(usize) -> ChainLane,
    t: usize,
) -> ([f64; 4], u64) {
    let l = A::backward_lane(g(t), g(t + 1), &c(t));
    let r = A::forward_lane(g(t + 2), g(t + 3), &c(t + 2));
    A::half_lane::<WIDE>(l, r)
}

/// The `w` edges of a block whose `w + 3` pairs are `src` and whose chains
/// are `chain`: `P_t` and edge `t`'s new pair to `to` (`x, y, nx, ny`, at
/// `2t` and `2t + 1`), in one loop; returns their flags.
#[inline(always)]
fn edges_into_lanes<A: LaneAverage, const WIDE: bool>(
    src: View<'_>,
    chain: &ChainLanes,
    w: usize,
    to: &mut [&mut [f64]; 4],
) -> u64 {
    let (x, y, nx, ny) = (
        &src.x[..w + 3],
        &src.y[..w + 3],
        &src.nx[..w + 3],
        &src.ny[..w + 3],
    );
    let (cx, cy) = (&chain.cx[..w + 2], &chain.cy[..w + 2]);
    let (nrx, nry) = (&chain.nrx[..w + 2], &chain.nry[..w + 2]);
    let [ox, oy, onx, ony] = to;
    let (ox, oy) = (&mut two(ox)[..w], &mut two(oy)[..w]);
    let (onx, ony) = (&mut two(onx)[..w], &mut two(ony)[..w]);
    // Two flags apart: an `or` of the bits as one number kept such loops
    // from vectorising (measured).
    let (mut opposite, mut obtuse) = (false, false);
    for t in 0..w {
        let g = |k: usize| [x[k], y[k], nx[k], ny[k]];
        let c = |k: usize| ChainLane {
            cx: cx[k],
            cy: cy[k],
            nrx: nrx[k],
            nry: nry[k],
        };
        let (q, f) = new_pair::<A, WIDE>(g, c, t);
        ox[t] = [x[t + 1], q[0]];
        oy[t] = [y[t + 1], q[1]];
        onx[t] = [nx[t + 1], q[2]];
        ony[t] = [ny[t + 1], q[3]];
        opposite |= f & OPPOSITE != 0;
        obtuse |= f & OBTUSE != 0;
    }
    u64::from(opposite) | (u64::from(obtuse) << 1)
}

/// [`edges_into_lanes`] with the new pairs alone, into the lanes `new`
/// (`P_t` is then read from `src`).
#[inline(always)]
fn edges_into_new<S: pulp::Simd, A: LaneAverage, const WIDE: bool>(
    simd: S,
    src: View<'_>,
    chain: &ChainLanes,
    w: usize,
    new: &mut Lanes,
) -> u64 {
    new.room(w);
    let (x, y, nx, ny) = (
        &src.x[..w + 3],
        &src.y[..w + 3],
        &src.nx[..w + 3],
        &src.ny[..w + 3],
    );
    let (cx, cy) = (&chain.cx[..w + 2], &chain.cy[..w + 2]);
    let (nrx, nry) = (&chain.nrx[..w + 2], &chain.nry[..w + 2]);
    let (ox, oy) = (&mut new.x[..w], &mut new.y[..w]);
    let (onx, ony) = (&mut new.nx[..w], &mut new.ny[..w]);
    let (mut opposite, mut obtuse) = (false, false);
    let mut first = 0;
    if A::VECTOR_FORMS {
        // Whole vectors of edges in explicit vectors, the rest below.
        let whole = w - w % S::F64_LANES;
        // The pairs `P_{t+k}` and chains `t + k` of the vectors' edges `t`.
        let pairs = |k: usize| {
            [
                vectors::<S>(&x[k..k + whole]),
                vectors::<S>(&y[k..k + whole]),
                vectors::<S>(&nx[k..k + whole]),
                vectors::<S>(&ny[k..k + whole]),
            ]
        };
        let chains = |k: usize| {
            [
                vectors::<S>(&cx[k..k + whole]),
                vectors::<S>(&cy[k..k + whole]),
                vectors::<S>(&nrx[k..k + whole]),
                vectors::<S>(&nry[k..k + whole]),
            ]
        };
        let (p0, p1, p2, p3) = (pairs(0), pairs(1), pairs(2), pairs(3));
        let (c0, c2) = (chains(0), chains(2));
        let vecs = whole / S::F64_LANES;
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
            let g = |p: &[&[S::f64s]; 4]| [p[0][t], p[1][t], p[2][t], p[3][t]];
            let c = |c: &[&[S::f64s]; 4]| [c[0][t], c[1][t], c[2][t], c[3][t]];
            let (left, right) =
                A::eighths_simd(simd, (g(&p0), g(&p1), c(&c0)), (g(&p2), g(&p3), c(&c2)));
            let (q, o, b) = A::half_simd::<S, WIDE>(simd, left, right);
            (vox[t], voy[t], vonx[t], vony[t]) = (q[0], q[1], q[2], q[3]);
            flags.add(simd, o, b);
        }
        (opposite, obtuse) = flags.any(simd);
        first = whole;
    }
    for t in first..w {
        let g = |k: usize| [x[k], y[k], nx[k], ny[k]];
        let c = |k: usize| ChainLane {
            cx: cx[k],
            cy: cy[k],
            nrx: nrx[k],
            nry: nry[k],
        };
        let (q, f) = new_pair::<A, WIDE>(g, c, t);
        (ox[t], oy[t], onx[t], ony[t]) = (q[0], q[1], q[2], q[3]);
        opposite |= f & OPPOSITE != 0;
        obtuse |= f & OBTUSE != 0;
    }
    u64::from(opposite) | (u64::from(obtuse) << 1)
}
