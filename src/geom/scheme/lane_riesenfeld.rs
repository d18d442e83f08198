//! The Lane–Riesenfeld levels (MLR and LLR): the direct edge sampling for
//! `m = 1`, the fused single-pass level and the multi-pass reference level.

use super::kernels::Average;
use super::{PARALLEL_MIN_PAIRS, Pnp, Put, StepError};

/// MLR/LLR with `m = 1` at `levels ≥ 1` in one pass: each edge sampled at
/// `2^levels` dyadic weights, then (open) the last pair. `Err(index)` names
/// the first edge with opposite normals.
pub(super) fn sample_edges<A: Average>(
    src: &[Pnp],
    closed: bool,
    levels: u32,
    out: &mut Vec<Pnp>,
) -> Result<(), usize> {
    sample_edges_on::<A>(pulp::Arch::new(), src, closed, levels, out)
}

/// [`sample_edges`] compiled for the instruction set of `arch`.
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
pub(super) fn lane_riesenfeld_fused<A: Average>(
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
