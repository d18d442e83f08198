//! The 4-point pipeline's own floor (issue 29's benchmarks): the tiles,
//! blocks, lanes and copies that M4Pt and L4Pt refine through, with the
//! linear 4-point rule on all four numbers of a pair instead of their
//! averages, and no chains.
//!
//! A new pair is `½ ((9/8) P_t − (1/8) P_{t−1} + (9/8) P_{t+1} − (1/8)
//! P_{t+2})` in each of `x, y, nx, ny` alike (the normals are not made
//! unit: they are only numbers here), which is the points' 4-point rule
//! `(9/16)(P_t + P_{t+1}) − (1/16)(P_{t−1} + P_{t+2})` to rounding. So
//! the time of [`four_point_floor`] is what the pipeline costs with the
//! normals' arithmetic taken out, and a scheme's time over it is what its
//! averages add (docs/benchmarks.md, thirteenth pass).

use super::kernels::{Average, ChainLane, EighthChain, EighthLanes, Lane4, LaneAverage, no_lanes};
use super::{MAX_REFINED_PAIRS, Pnp};

/// The linear rule on a pair's four numbers, as an [`Average`] for the
/// 4-point pipeline (see the module's docs). Its flags are never raised.
pub(super) struct FourNumbers;

/// `wa·a + wb·b` in each of two pairs' four numbers.
#[inline(always)]
fn affine(a: &Pnp, b: &Pnp, wa: f64, wb: f64) -> Pnp {
    Pnp {
        p: wa * a.p + wb * b.p,
        n: wa * a.n + wb * b.n,
    }
}

impl Average for FourNumbers {
    #[inline]
    fn half(a: &Pnp, b: &Pnp) -> Option<Pnp> {
        Some(Pnp {
            p: (a.p + b.p) * 0.5,
            n: (a.n + b.n) * 0.5,
        })
    }
    #[inline]
    fn minus_one(a: &Pnp, b: &Pnp) -> Option<Pnp> {
        Some(affine(a, b, 2.0, -1.0))
    }
    #[inline]
    fn eighth_chain(_: &Pnp, _: &Pnp) -> Option<EighthChain> {
        Some(EighthChain::NONE)
    }
    #[inline]
    fn minus_eighth_forward(a: &Pnp, b: &Pnp, _: &EighthChain) -> Pnp {
        affine(a, b, 1.125, -0.125)
    }
    #[inline]
    fn minus_eighth_backward(a: &Pnp, b: &Pnp, _: &EighthChain) -> Pnp {
        affine(b, a, 1.125, -0.125)
    }
    /// Evenly along the straight line from `a` to `b`, all four numbers.
    fn edge_samples(a: &Pnp, b: &Pnp, _: u32, out: &mut [Pnp]) -> Option<()> {
        let count = out.len() as f64;
        for (k, slot) in out.iter_mut().enumerate() {
            let w = k as f64 / count;
            *slot = affine(a, b, 1.0 - w, w);
        }
        Some(())
    }
}

impl LaneAverage for FourNumbers {
    const VECTOR_FORMS: bool = true;
    const CHAIN_POINTS: bool = false;
    const CHAINS: bool = false;
    #[inline(always)]
    fn eighths_simd<S: pulp::Simd>(
        simd: S,
        (a, b, _): EighthLanes<S>,
        (fa, fb, _): EighthLanes<S>,
    ) -> ([S::f64s; 4], [S::f64s; 4]) {
        let (nine, one) = (simd.splat_f64s(1.125), simd.splat_f64s(0.125));
        let line = |p, q| simd.sub_f64s(simd.mul_f64s(nine, p), simd.mul_f64s(one, q));
        let left = std::array::from_fn(|k| line(b[k], a[k]));
        let right = std::array::from_fn(|k| line(fa[k], fb[k]));
        (left, right)
    }
    #[inline(always)]
    fn half_simd<S: pulp::Simd, const WIDE: bool>(
        simd: S,
        a: [S::f64s; 4],
        b: [S::f64s; 4],
    ) -> ([S::f64s; 4], S::m64s, S::m64s) {
        let half = simd.splat_f64s(0.5);
        let q = std::array::from_fn(|k| simd.mul_f64s(simd.add_f64s(a[k], b[k]), half));
        (q, no_lanes(simd), no_lanes(simd))
    }
    #[inline(always)]
    fn half_lane<const WIDE: bool>(a: Lane4, b: Lane4) -> (Lane4, u64) {
        (std::array::from_fn(|k| (a[k] + b[k]) * 0.5), 0)
    }
    #[inline(always)]
    fn chain_lane<const WIDE: bool>(_: f64, _: f64, _: f64, _: f64) -> (ChainLane, u64) {
        (ChainLane::default(), 0)
    }
    #[inline(always)]
    fn forward_lane(a: Lane4, b: Lane4, _: &ChainLane) -> Lane4 {
        std::array::from_fn(|k| 1.125 * a[k] - 0.125 * b[k])
    }
    #[inline(always)]
    fn backward_lane(a: Lane4, b: Lane4, _: &ChainLane) -> Lane4 {
        std::array::from_fn(|k| 1.125 * b[k] - 0.125 * a[k])
    }
}

/// `levels` levels of the 4-point rule on the four numbers of each pair
/// of `pairs` into `out`, through the tiles that M4Pt and L4Pt refine
/// through ([`refine`](crate::geom::refine)'s path for them, on as many
/// threads): the pipeline's floor, for the benchmarks (see the module's
/// docs). An open polygon takes the schemes' ends (each level's ghosts
/// `2P₀ − P₁` and `2P_{n−1} − P_{n−2}`, its last pair kept).
///
/// `None`, and `out` left as it was, where the tiles have nothing to do
/// or cannot: fewer than three pairs, no level, or more than
/// [`MAX_REFINED_PAIRS`] pairs made.
pub fn four_point_floor(
    pairs: &[Pnp],
    closed: bool,
    levels: u32,
    out: &mut Vec<Pnp>,
) -> Option<()> {
    let n = pairs.len();
    if n < 3 || levels == 0 {
        return None;
    }
    // The 4-point schemes' own count, as `refine` limits it.
    if super::smooth_len(n, closed, super::Scheme::L4pt, levels) > MAX_REFINED_PAIRS {
        return None;
    }
    super::four_point::four_point_tiles::<FourNumbers>(pairs, closed, levels, out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec2, DVec4};

    /// The points' 4-point rule on four numbers, level by level, as the
    /// module's docs state it (ghosts at an open polygon's ends).
    fn reference(pairs: &[DVec4], closed: bool, levels: u32) -> Vec<DVec4> {
        let mut cur = pairs.to_vec();
        for _ in 0..levels {
            let n = cur.len();
            let at = |i: isize| -> DVec4 {
                if closed {
                    cur[i.rem_euclid(n as isize) as usize]
                } else if i < 0 {
                    2.0 * cur[0] - cur[1]
                } else if i as usize >= n {
                    2.0 * cur[n - 1] - cur[n - 2]
                } else {
                    cur[i as usize]
                }
            };
            let edges = if closed { n } else { n - 1 };
            let mut next = Vec::with_capacity(2 * n);
            for t in 0..edges as isize {
                next.push(at(t));
                next.push(9.0 / 16.0 * (at(t) + at(t + 1)) - 1.0 / 16.0 * (at(t - 1) + at(t + 2)));
            }
            if !closed {
                next.push(cur[n - 1]);
            }
            cur = next;
        }
        cur
    }

    fn numbers(q: &Pnp) -> DVec4 {
        DVec4::new(q.p.x, q.p.y, q.n.x, q.n.y)
    }

    /// A wobbly closed star of `n` pairs, normals turning.
    fn star(n: usize) -> Vec<Pnp> {
        (0..n)
            .map(|i| {
                let t = i as f64 / n as f64 * std::f64::consts::TAU;
                let r = 3.0 + (5.0 * t).sin();
                Pnp {
                    p: DVec2::new(r * t.cos(), r * t.sin()),
                    n: DVec2::new(t.cos(), t.sin()),
                }
            })
            .collect()
    }

    #[test]
    fn the_floor_is_the_four_point_rule_on_four_numbers() {
        // 300 pairs make three tiles; 2,000 × 6 levels are made on threads.
        for (n, levels) in [(3, 1), (5, 3), (7, 6), (40, 4), (300, 5), (2000, 6)] {
            for closed in [true, false] {
                let pairs = star(n);
                let mut out = vec![Pnp {
                    p: DVec2::splat(9.0),
                    n: DVec2::X,
                }];
                assert_eq!(four_point_floor(&pairs, closed, levels, &mut out), Some(()));
                let expected: Vec<DVec4> = pairs.iter().map(numbers).collect();
                let expected = reference(&expected, closed, levels);
                assert_eq!(out.len(), expected.len(), "{n} pairs, closed {closed}");
                for (k, (q, e)) in out.iter().zip(&expected).enumerate() {
                    let scale = e.abs().max_element().max(1.0);
                    let off = (numbers(q) - *e).abs().max_element() / scale;
                    assert!(off < 1e-12, "{n} pairs, closed {closed}, pair {k}: {off:e}");
                }
            }
        }
    }

    /// The pair-by-pair forms of the rule (what a level takes where its
    /// tiles cannot, in the schemes) give the tiles' level, and the edge's
    /// samples lie evenly along the straight line.
    #[test]
    fn the_pair_forms_are_the_same_rule() {
        for closed in [true, false] {
            let pairs = star(9);
            let (mut by_pairs, mut by_tiles) = (Vec::new(), Vec::new());
            assert!(
                super::super::four_point::four_point_pairs::<FourNumbers>(
                    &pairs,
                    closed,
                    &mut by_pairs
                )
                .is_ok()
            );
            assert_eq!(four_point_floor(&pairs, closed, 1, &mut by_tiles), Some(()));
            assert_eq!(by_pairs.len(), by_tiles.len(), "closed {closed}");
            for (k, (q, r)) in by_pairs.iter().zip(&by_tiles).enumerate() {
                let off = (numbers(q) - numbers(r)).abs().max_element();
                assert!(off < 1e-13, "closed {closed}, pair {k}: {off:e}");
            }
        }
        let (a, b) = (star(4)[0], star(4)[1]);
        let mut samples = [a; 4];
        assert_eq!(FourNumbers::edge_samples(&a, &b, 2, &mut samples), Some(()));
        for (k, q) in samples.iter().enumerate() {
            let w = k as f64 / 4.0;
            let e = (1.0 - w) * numbers(&a) + w * numbers(&b);
            assert!((numbers(q) - e).abs().max_element() < 1e-15, "sample {k}");
        }
    }

    #[test]
    fn the_floor_declines_what_its_tiles_cannot_make() {
        let pairs = star(10);
        let mut out = star(2);
        assert_eq!(four_point_floor(&pairs[..2], true, 3, &mut out), None);
        assert_eq!(four_point_floor(&pairs, true, 0, &mut out), None);
        assert_eq!(four_point_floor(&pairs, false, 40, &mut out), None);
        assert_eq!(four_point_floor(&pairs, true, 64, &mut out), None);
        assert_eq!(out, star(2), "`out` is left as it was");
    }
}
