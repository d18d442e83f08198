//! The 4-point levels: M4Pt and its linear twin L4Pt.

use super::kernels::Average;
use super::{PARALLEL_MIN_PAIRS, Pnp, Put, StepError};

/// One level of M4Pt/L4Pt from `src` (at least 2 pairs) into `out`.
///
/// Each edge's `⊙_{−⅛}` chain is worked out once and used by both new pairs
/// that need it (in opposite directions).
pub(super) fn four_point_level<A: Average>(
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
