//! The normal-consistent average as a kernel of MLR and M4Pt: its own
//! midpoint `⊙_½` (the Bézier's point and normal, see
//! [`normal_consistent_average`](crate::geom::normal_consistent_average)),
//! and the circle average's extrapolations `⊙_{−⅛}`, `⊙_{−1}` (the
//! weights outside `[0, 1]`, where this average is the circle average; every
//! one of those is handed to `Circle`'s, the small-angle series included, so
//! that the block and pair-by-pair kernels agree bit for bit).

use super::super::normal_consistent::{consistent_half, consistent_half_lane};
use super::Pnp;
use super::kernels::{Average, ChainLane, Circle, EighthChain, Lane4, LaneAverage, OPPOSITE};

/// The normal-consistent average.
pub(super) struct NormalConsistent;

impl Average for NormalConsistent {
    #[inline]
    fn half(a: &Pnp, b: &Pnp) -> Option<Pnp> {
        consistent_half(a, b)
    }
    #[inline]
    fn minus_one(a: &Pnp, b: &Pnp) -> Option<Pnp> {
        Circle::minus_one(a, b)
    }
    #[inline]
    fn eighth_chain(a: &Pnp, b: &Pnp) -> Option<EighthChain> {
        Circle::eighth_chain(a, b)
    }
    #[inline]
    fn minus_eighth_forward(a: &Pnp, b: &Pnp, chain: &EighthChain) -> Pnp {
        Circle::minus_eighth_forward(a, b, chain)
    }
    #[inline]
    fn minus_eighth_backward(a: &Pnp, b: &Pnp, chain: &EighthChain) -> Pnp {
        Circle::minus_eighth_backward(a, b, chain)
    }
    /// Midpoint insertion repeated `levels` times on the edge, level by
    /// level: unlike the circle average's, the Bézier's samples are not
    /// those of one curve (each new pair brings its own normal, and so its
    /// own curve), so there is no closed form.
    fn edge_samples(a: &Pnp, b: &Pnp, levels: u32, out: &mut [Pnp]) -> Option<()> {
        let count = out.len();
        debug_assert_eq!(count, 1 << levels);
        let first = out.first_mut()?;
        *first = *a;
        let mut step = count;
        while step > 1 {
            let half = step / 2;
            for k in (half..count).step_by(step) {
                let left = out[k - half];
                let right = if k + half == count { *b } else { out[k + half] };
                out[k] = consistent_half(&left, &right)?;
            }
            step = half;
        }
        Some(())
    }
}

impl LaneAverage for NormalConsistent {
    /// [`consistent_half_lane`] (the same bits as [`consistent_half`]); an
    /// undefined average, coincident points included, is flagged
    /// [`OPPOSITE`], so that the block is redone pair by pair, which decides
    /// coincident points and names the error. It needs no second branch, so
    /// it never flags `OBTUSE`.
    #[inline(always)]
    fn half_lane<const WIDE: bool>(a: Lane4, b: Lane4) -> (Lane4, u64) {
        let (q, defined) = consistent_half_lane(a, b);
        (q, u64::from(!defined) * OPPOSITE)
    }
    #[inline(always)]
    fn chain_lane<const WIDE: bool>(anx: f64, any: f64, bnx: f64, bny: f64) -> (ChainLane, u64) {
        Circle::chain_lane::<WIDE>(anx, any, bnx, bny)
    }
    #[inline(always)]
    fn chain_lane_series<const TERMS: usize>(
        anx: f64,
        any: f64,
        bnx: f64,
        bny: f64,
    ) -> (ChainLane, u64) {
        Circle::chain_lane_series::<TERMS>(anx, any, bnx, bny)
    }
    #[inline(always)]
    fn forward_lane(a: Lane4, b: Lane4, c: &ChainLane) -> Lane4 {
        Circle::forward_lane(a, b, c)
    }
    #[inline(always)]
    fn backward_lane(a: Lane4, b: Lane4, c: &ChainLane) -> Lane4 {
        Circle::backward_lane(a, b, c)
    }
}
