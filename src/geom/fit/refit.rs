//! Refitting a polygon to its own curve with fewer pairs (the editor's
//! Simplify polygon): the target is the current curve, sampled by refining
//! it, and the refit is [`fit()`](crate::geom::fit()) of those samples with
//! its corners.

use thiserror::Error;

use std::sync::atomic::{AtomicBool, AtomicU64};

use crate::geom::{DVec2, Fit, FitError, FitOptions, GeomError, Polygon, Scheme, fit, refine};

/// The deepest level [`refit`] samples the current curve at.
pub const REFIT_MAX_LEVELS: u32 = 6;

/// Why [`refit`] found no refit.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RefitError {
    /// The current curve could not be refined to make the target (its
    /// message is [`refine`]'s own).
    #[error(transparent)]
    Target(#[from] GeomError),
    /// The target could not be fitted (its message is
    /// [`fit()`](crate::geom::fit())'s own).
    #[error(transparent)]
    Fit(#[from] FitError),
}

/// The levels at which a polygon of `pairs` pairs refines to about
/// `samples` samples: the largest `L` in `1..=`[`REFIT_MAX_LEVELS`] with
/// `pairs · 2^L ≤ samples` (each level about doubles the pairs), and 1 when
/// even one level gives more.
///
/// ```
/// use pnp_sketch::geom::refit_levels;
/// assert_eq!(refit_levels(10, 1500), 6); // 10·2⁶ = 640 ≤ 1500, the cap
/// assert_eq!(refit_levels(100, 1500), 3); // 800 ≤ 1500 < 1600
/// assert_eq!(refit_levels(1000, 1500), 1); // 2000 > 1500: one level still
/// ```
#[must_use]
pub fn refit_levels(pairs: usize, samples: usize) -> u32 {
    let mut levels = 1;
    while levels < REFIT_MAX_LEVELS && (pairs << (levels + 1)) <= samples {
        levels += 1;
    }
    levels
}

/// The fewest pairs (with `scheme`, open or `closed` as the polygon) whose
/// curve stays within `tolerance` of the current curve of the polygon
/// `pnps` with `corners`, the corners kept, each at its point exactly.
///
/// The target is the current curve refined [`refit_levels`]`(polygon.pnps.len(),
/// samples)` times as the chain of pieces between its corners
/// ([`refine`]): its points are the samples, and the refined
/// corners' indices the corner samples of [`fit()`](crate::geom::fit()), which fits
/// piece by piece. The result's [`Fit::meets_tolerance`] says whether
/// the refit is within `tolerance`; whether it has fewer pairs than `pnps`
/// is the caller's to judge. `cancel` and `progress` go to the fit (see
/// [`FitOptions`]): a worker's cancel flag and its progress counter.
///
/// # Errors
/// * [`RefitError::Target`]: what [`refine`] returns for the
///   polygon (bad pairs or corners, too many refined pairs);
/// * [`RefitError::Fit`]: what [`fit()`](crate::geom::fit()) returns for the target
///   (too few distinct samples, a tolerance that is not positive and
///   finite, …).
pub fn refit(
    polygon: Polygon<'_>,
    scheme: Scheme,
    tolerance: f64,
    samples: usize,
    cancel: Option<&AtomicBool>,
    progress: Option<&AtomicU64>,
) -> Result<Fit, RefitError> {
    let closed = polygon.closed;
    let levels = refit_levels(polygon.pnps.len(), samples);
    let target = refine(polygon, scheme, levels)?;
    let samples: Vec<DVec2> = target.pnps.iter().map(|q| q.p).collect();
    let corner_samples: Vec<usize> = target.corners.iter().map(|k| k.index).collect();
    let options = FitOptions {
        cancel,
        progress,
        ..FitOptions::new(scheme, closed, tolerance).with_corners(&corner_samples)
    };
    Ok(fit(&samples, options)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{Corner, Pnp};

    /// The unit square's corners with outward diagonal normals.
    fn square() -> Vec<Pnp> {
        [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
            .iter()
            .map(|&(x, y)| {
                let p = DVec2::new(x, y);
                Pnp::new(p, p - DVec2::splat(0.5)).unwrap()
            })
            .collect()
    }

    #[test]
    fn levels_stop_at_the_sample_budget() {
        // 4·2^L ≤ 100 holds up to L = 4 (64), not at 5 (128).
        assert_eq!(refit_levels(4, 100), 4);
        assert_eq!(refit_levels(4, 127), 4);
        assert_eq!(refit_levels(4, 128), 5);
        assert_eq!(refit_levels(4, 10_000), REFIT_MAX_LEVELS);
        assert_eq!(refit_levels(4, 0), 1);
    }

    #[test]
    fn a_dense_circle_refits_to_fewer_pairs_on_the_circle() {
        // M4Pt reproduces circles (the circle average of two pairs on a
        // circle with its normals stays on it), so 24 pairs on the unit
        // circle are a curve that a few pairs on the circle follow: the
        // refit has fewer pairs, each point within the tolerance of radius 1.
        let pnps: Vec<Pnp> = (0..24)
            .map(|i| {
                let a = std::f64::consts::TAU * f64::from(i) / 24.0;
                let d = DVec2::from_angle(a);
                Pnp::new(d, d).unwrap()
            })
            .collect();
        let tolerance = 1e-3;
        let done = refit(
            Polygon::new(&pnps, true),
            Scheme::m4pt(),
            tolerance,
            1500,
            None,
            None,
        )
        .unwrap();
        assert!(done.meets_tolerance(), "{}", done.distance);
        assert!(done.pnps.len() < 24, "{}", done.pnps.len());
        assert!(done.corners.is_empty());
        for q in &done.pnps {
            assert!((q.p.length() - 1.0).abs() <= tolerance, "{}", q.p);
        }
    }

    #[test]
    fn errors_name_their_stage() {
        // A zero tolerance is the fit's error, with the fit's own message.
        let e = refit(
            Polygon::new(&square(), true),
            Scheme::m4pt(),
            0.0,
            200,
            None,
            None,
        )
        .unwrap_err();
        assert!(matches!(e, RefitError::Fit(_)), "{e:?}");
        // A corner out of range is the refinement's, with its message.
        let bad = [Corner {
            index: 9,
            out: DVec2::X,
        }];
        let e = refit(
            Polygon::new(&square(), true).with_corners(&bad),
            Scheme::m4pt(),
            0.01,
            200,
            None,
            None,
        )
        .unwrap_err();
        let inner = refine(
            Polygon::new(&square(), true).with_corners(&bad),
            Scheme::m4pt(),
            1,
        )
        .unwrap_err();
        assert_eq!(e.to_string(), inner.to_string());
        assert!(matches!(e, RefitError::Target(_)), "{e:?}");
    }
}
