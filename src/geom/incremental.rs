//! Incremental recompute: after one control pair changes, rewrite only the
//! part of the refined polygon that depends on it.
//!
//! Why it works and the index bookkeeping are in the docs of
//! [`refine_update`], which render (this module is private;
//! `geom::refine_update` is the public path).

use std::ops::Range;

use super::{GeomError, Pnp, Polygon, Scheme, refine, refined_len};

/// Which refined pairs [`refine_update`] rewrote: `len` pairs from `start`,
/// cyclically (wrapping past the end to 0) for a closed polygon.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RefinedSpan {
    /// Index of the first rewritten pair.
    pub start: usize,
    /// How many pairs were rewritten.
    pub len: usize,
    /// The length of the whole refined polygon.
    pub total: usize,
}

impl RefinedSpan {
    /// The span as at most two index ranges: the part up to the end of the
    /// refined polygon, and the part that wrapped to its start (empty unless
    /// it wrapped).
    ///
    /// ```
    /// use pnp_sketch::geom::RefinedSpan;
    /// let span = RefinedSpan { start: 6, len: 4, total: 8 };
    /// assert_eq!(span.ranges(), [6..8, 0..2]);
    /// ```
    #[must_use]
    pub fn ranges(&self) -> [Range<usize>; 2] {
        let end = self.start + self.len;
        if end <= self.total {
            [self.start..end, 0..0]
        } else {
            [self.start..self.total, 0..end - self.total]
        }
    }

    /// Whether every pair was rewritten (a full recompute).
    #[must_use]
    pub fn is_everything(&self) -> bool {
        self.len == self.total
    }
}

/// A window of control pairs, in global indices.
#[derive(Debug, Clone, Copy)]
struct Window {
    /// Global index of the window's first pair (mod `n` when closed).
    start: usize,
    /// Number of pairs in the window.
    len: usize,
    /// The window starts at the open polygon's first pair.
    at_start: bool,
    /// The window ends at the open polygon's last pair.
    at_end: bool,
}

/// The window of radius `radius` around `changed`, or `None` when it would
/// cover the whole polygon.
fn window(n: usize, closed: bool, changed: usize, radius: usize) -> Option<Window> {
    if closed {
        let len = radius.checked_mul(2)?.checked_add(1)?;
        if len >= n {
            return None;
        }
        Some(Window {
            start: (changed + n - radius % n) % n,
            len,
            at_start: false,
            at_end: false,
        })
    } else {
        let lo = changed.saturating_sub(radius);
        let hi = changed.saturating_add(radius).min(n - 1);
        if lo == 0 && hi == n - 1 {
            return None;
        }
        Some(Window {
            start: lo,
            len: hi - lo + 1,
            at_start: lo == 0,
            at_end: hi == n - 1,
        })
    }
}

/// Where the window's refinement lands: the window indices to copy and the
/// global index of window index 0 at the last level.
#[derive(Debug, Clone)]
struct Plan {
    copy: Range<usize>,
    offset: i128,
}

/// Follows the valid and affected intervals through `levels` levels (see the
/// module table); `None` if the affected pairs are not all valid.
fn plan(
    scheme: Scheme,
    closed: bool,
    w: Window,
    changed_local: usize,
    levels: u32,
) -> Option<Plan> {
    let (mut len, mut v0, mut v1) = (w.len as i128, 0i128, w.len as i128 - 1);
    let (mut a0, mut a1) = (changed_local as i128, changed_local as i128);
    let mut offset = w.start as i128;
    let sup = scheme.support();
    let [extra, valid_lo, valid_hi, affected_lo, affected_hi, shift] = [
        sup.open_extra,
        sup.valid_lo,
        sup.valid_hi,
        sup.affected_lo,
        sup.affected_hi,
        sup.closed_shift,
    ]
    .map(|x| x as i128);
    for _ in 0..levels {
        len = 2 * len - 1 + extra;
        v0 = if w.at_start { 0 } else { 2 * v0 + valid_lo };
        v1 = if w.at_end { len - 1 } else { 2 * v1 - valid_hi };
        a0 = (2 * a0 - affected_lo).max(0);
        a1 = (2 * a1 + affected_hi).min(len - 1);
        offset = 2 * offset - if closed { shift } else { 0 };
    }
    let reach = sup.final_reach as i128;
    if levels > 0 && reach > 0 {
        if !w.at_start {
            v0 += reach;
        }
        if !w.at_end {
            v1 -= reach;
        }
        a0 = (a0 - reach).max(0);
        a1 = (a1 + reach).min(len - 1);
    }
    (v0 <= a0 && a1 <= v1).then(|| Plan {
        copy: a0 as usize..a1 as usize + 1,
        offset,
    })
}

/// Rewrites the pairs of `refined` that depend on control pair `changed`.
///
/// `refined` must be `refine(Polygon::new(old, closed), scheme, levels).map(|r| r.pnps)` for a control
/// polygon `old` that differs from `pnps` at most at index `changed` (a
/// moved point or a turned normal). Afterwards it equals
/// `refine(Polygon::new(pnps, closed), scheme, levels).map(|r| r.pnps)`, bit for bit, and the returned span
/// says which pairs were rewritten. The work is proportional to the span,
/// a few control spans' worth of refined pairs, not to the polygon.
///
/// # Why it works
///
/// Every scheme is local. One level of MLR/LLR of degree `m` makes each new
/// pair from `m + 1` consecutive pairs of the midpoint-inserted sequence `Q⁰`;
/// one level of M4Pt/L4Pt makes each new pair from 4 consecutive pairs. So a
/// changed control pair `c` affects, at level `j`, a window of refined pairs
/// whose length roughly doubles per level but stays a few control spans wide
/// in the limit, whatever the size of the polygon.
///
/// [`refine_update`] takes a window of control pairs around `c`, refines it
/// as an *open* polygon with [`refine`], and copies back the pairs that
/// `c` affects. Two intervals are followed level by level, in the window's
/// own indices:
///
/// * **affected**: the refined pairs that depend on `c`;
/// * **valid**: the refined pairs that depend only on window pairs through the
///   same arithmetic as the global refinement, so not on the window's
///   artificial open ends (unless the window's end *is* the open polygon's
///   end, where the rule is the global one).
///
/// The window grows (doubling its radius) until *valid* contains *affected*
/// at the last level; if it would cover the whole polygon, the full
/// [`refine`] runs instead. The window runs the very same kernels in the same
/// order, so the rewritten pairs equal a full recompute **bit for bit** (a
/// test checks every scheme, open and closed).
///
/// Index bookkeeping, with `off` the global index of the window's index 0:
///
/// | level step | window length | valid | affected | `off` |
/// |---|---|---|---|---|
/// | MLR/LLR, degree `m` | `2ℓ − 1 + (m − 1)` | `[2v₀ + m − 1, 2v₁]` | `[2a₀ − 1, 2a₁ + m]` | `2·off − (m − 1)` closed, `2·off` open |
/// | M4Pt/L4Pt | `2ℓ − 1` | `[2v₀ + 2, 2v₁ − 2]` | `[2a₀ − 3, 2a₁ + 3]` | `2·off` |
/// | Conic (reads 3 pairs beyond its edge) | `2ℓ − 1` | `[2v₀ + 6, 2v₁ − 6]` | `[2a₀ − 7, 2a₁ + 7]` | `2·off` |
///
/// (The closed global polygon's smoothing steps each shift its indices by half
/// an edge, which is the `m − 1`; the open rule repeats the ends instead.)
/// Each scheme states its row as a [`LevelSupport`](super::LevelSupport)
/// ([`Scheme::support`]), so the planner has no case of its own.
///
/// ```
/// use pnp_sketch::geom::{refine, refine_update, DVec2, Pnp, Polygon, Scheme};
/// let mut pnps: Vec<Pnp> = (0..1000)
///     .map(|i| {
///         let n = DVec2::from_angle(i as f64 * std::f64::consts::TAU / 1000.0);
///         Pnp { p: 50.0 * n, n }
///     })
///     .collect();
/// let scheme = Scheme::mlr(3);
/// let mut fine = refine(Polygon::new(&pnps, true), scheme, 4)?.pnps;
/// pnps[10].p += DVec2::new(0.5, 0.0);
/// let span = refine_update(&pnps, true, scheme, 4, 10, &mut fine)?;
/// assert!(span.len < 100);
/// assert_eq!(fine, refine(Polygon::new(&pnps, true), scheme, 4)?.pnps);
/// # Ok::<(), pnp_sketch::geom::GeomError>(())
/// ```
///
/// # Errors
/// * [`GeomError::ChangedIndexOutOfRange`] if `changed ≥ pnps.len()`;
/// * [`GeomError::RefinedLenMismatch`] if `refined` has the wrong length;
/// * every error of [`refine`] for the new polygon (then `refined` is left
///   unchanged).
pub fn refine_update(
    pnps: &[Pnp],
    closed: bool,
    scheme: Scheme,
    levels: u32,
    changed: usize,
    refined: &mut [Pnp],
) -> Result<RefinedSpan, GeomError> {
    let n = pnps.len();
    if changed >= n {
        return Err(GeomError::ChangedIndexOutOfRange {
            index: changed,
            len: n,
        });
    }
    if scheme.degree() == Some(0) {
        return Err(GeomError::InvalidDegree);
    }
    let total = refined_len(Polygon::new(pnps, closed), scheme, levels);
    if refined.len() != total {
        return Err(GeomError::RefinedLenMismatch {
            expected: total,
            actual: refined.len(),
        });
    }
    let full = |refined: &mut [Pnp]| -> Result<RefinedSpan, GeomError> {
        refined.copy_from_slice(&refine(Polygon::new(pnps, closed), scheme, levels)?.pnps);
        Ok(RefinedSpan {
            start: 0,
            len: total,
            total,
        })
    };
    if levels == 0 {
        // Nothing is refined: the refined polygon is the control polygon, so
        // only the changed pair is rewritten (validated as `refine` does).
        let q = Pnp::new(pnps[changed].p, pnps[changed].n).map_err(|e| match e {
            GeomError::NonFinite { .. } => GeomError::NonFinite { index: changed },
            _ => GeomError::ZeroNormal { index: changed },
        })?;
        refined[changed] = q;
        return Ok(RefinedSpan {
            start: changed,
            len: 1,
            total,
        });
    }
    if n < 2 {
        return full(refined);
    }
    let mut radius = 4usize;
    let (w, plan) = loop {
        let Some(w) = window(n, closed, changed, radius) else {
            return full(refined);
        };
        let changed_local = (changed + n - w.start) % n;
        if let Some(plan) = plan(scheme, closed, w, changed_local, levels) {
            break (w, plan);
        }
        radius *= 2;
    };
    let sub: Vec<Pnp> = (0..w.len).map(|k| pnps[(w.start + k) % n]).collect();
    // A failure inside the window may be an artefact of its open ends (a
    // ghost pair): let the full refinement decide, and name the error.
    let Ok(local) = refine(Polygon::new(&sub, false), scheme, levels).map(|r| r.pnps) else {
        return full(refined);
    };
    let total_i = total as i128;
    let start = (plan.offset + plan.copy.start as i128).rem_euclid(total_i) as usize;
    for (k, q) in local[plan.copy.clone()].iter().enumerate() {
        let j = start + k;
        refined[if j >= total { j - total } else { j }] = *q;
    }
    Ok(RefinedSpan {
        start,
        len: plan.copy.len(),
        total,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    fn wobbly(k: usize, seed: u64) -> Vec<Pnp> {
        let mut state = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..k)
            .map(|i| {
                let t = i as f64 / k as f64 * std::f64::consts::TAU;
                let p = (10.0 + next()) * DVec2::from_angle(t);
                Pnp {
                    p,
                    n: DVec2::from_angle(t + (next() - 0.5)),
                }
            })
            .collect()
    }

    #[test]
    fn incremental_equals_full_recompute_bit_for_bit() {
        for (seed, n) in [3usize, 5, 8, 13, 30, 64].into_iter().enumerate() {
            let old = wobbly(n, seed as u64);
            for closed in [false, true] {
                for scheme in Scheme::every(4) {
                    // The conic scheme's least-squares fits are slow in a debug build.
                    let most = if scheme == Scheme::Conic { 3 } else { 5 };
                    for levels in 0..=most {
                        let refined = refine(Polygon::new(&old, closed), scheme, levels)
                            .unwrap()
                            .pnps;
                        let some: Vec<usize> = if n <= 13 {
                            (0..n).collect()
                        } else {
                            vec![0, 1, 2, 3, n / 2, n - 4, n - 3, n - 2, n - 1]
                        };
                        for changed in some {
                            let mut new = old.clone();
                            new[changed].p += DVec2::new(0.3, -0.2);
                            new[changed].n = DVec2::from_angle(0.2).rotate(new[changed].n);
                            let mut fine = refined.clone();
                            let span =
                                refine_update(&new, closed, scheme, levels, changed, &mut fine)
                                    .unwrap();
                            let expected = refine(Polygon::new(&new, closed), scheme, levels)
                                .unwrap()
                                .pnps;
                            assert_eq!(
                                fine, expected,
                                "{scheme} closed={closed} n={n} levels={levels} changed={changed}"
                            );
                            // Everything outside the span is untouched, and
                            // everything that changed is inside it.
                            let [r0, r1] = span.ranges();
                            for j in 0..fine.len() {
                                if !r0.contains(&j) && !r1.contains(&j) {
                                    assert_eq!(refined[j], expected[j], "{scheme} j={j}");
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn large_polygons_rewrite_only_a_small_window() {
        let old = wobbly(500, 9);
        for closed in [false, true] {
            // The conic scheme (a least-squares fit per new pair, slow in a debug build)
            // is checked on a smaller polygon in tests/geom_conic.rs.
            for scheme in Scheme::every(4).into_iter().filter(|s| *s != Scheme::Conic) {
                for levels in [0, 5] {
                    let mut fine = refine(Polygon::new(&old, closed), scheme, levels)
                        .unwrap()
                        .pnps;
                    for changed in [0, 1, 2, 250, 498, 499] {
                        let mut new = old.clone();
                        new[changed].p.x += 0.1;
                        let span = refine_update(&new, closed, scheme, levels, changed, &mut fine)
                            .unwrap();
                        // At most a dozen control spans' worth of refined
                        // pairs; at level 0 the one pair.
                        let most = if levels == 0 { 1 } else { 12 * 32 };
                        assert!(span.len <= most, "{scheme}: {span:?}");
                        assert_eq!(
                            fine,
                            refine(Polygon::new(&new, closed), scheme, levels)
                                .unwrap()
                                .pnps
                        );
                        fine = refine(Polygon::new(&old, closed), scheme, levels)
                            .unwrap()
                            .pnps;
                    }
                }
            }
        }
    }

    #[test]
    fn errors() {
        let data = wobbly(10, 1);
        let mut fine = refine(Polygon::new(&data, true), Scheme::m4pt(), 2)
            .unwrap()
            .pnps;
        assert_eq!(
            refine_update(&data, true, Scheme::m4pt(), 2, 10, &mut fine),
            Err(GeomError::ChangedIndexOutOfRange { index: 10, len: 10 })
        );
        assert_eq!(
            refine_update(&data, true, Scheme::m4pt(), 3, 0, &mut fine),
            Err(GeomError::RefinedLenMismatch {
                expected: 80,
                actual: 40
            })
        );
        // Opposite normals created by the change: the full refine's error.
        let mut bad = data.clone();
        bad[4].n = -bad[3].n;
        let before = fine.clone();
        assert_eq!(
            refine_update(&bad, true, Scheme::m4pt(), 2, 4, &mut fine),
            refine(Polygon::new(&bad, true), Scheme::m4pt(), 2)
                .map(|r| r.pnps)
                .map(|_| unreachable!())
        );
        assert_eq!(fine, before);
        // At level 0 a bad pair is named as `refine` names it, and nothing
        // is written.
        let mut level0 = refine(Polygon::new(&data, true), Scheme::m4pt(), 0)
            .unwrap()
            .pnps;
        let mut nan = data.clone();
        nan[7].p.x = f64::NAN;
        assert_eq!(
            refine_update(&nan, true, Scheme::m4pt(), 0, 7, &mut level0),
            Err(GeomError::NonFinite { index: 7 })
        );
        assert_eq!(
            refine(Polygon::new(&nan, true), Scheme::m4pt(), 0).map(|r| r.pnps),
            Err(GeomError::NonFinite { index: 7 })
        );
        assert_eq!(
            level0,
            refine(Polygon::new(&data, true), Scheme::m4pt(), 0)
                .unwrap()
                .pnps
        );
    }
}
