//! Fitting a target with corners: the pieces between the corner samples
//! fitted open, and assembled into one polygon with [`Corner`]s.
//!
//! The cut, the straight pieces, the assembly and the decided cases are in
//! the docs of [`fit()`](super::fit()), "Corners", which render (this module
//! is private).

use super::search::Work;
use super::target::estimate_noise;
use super::{Fit, FitError, FitOptions, MIN_WORKING_DEPTH, fit_smooth};
use crate::geom::analysis::point_segment_distance;
use crate::geom::{Corner, DVec2, Pnp};

/// [`fit`](super::fit()) of a target with corner samples (at least one):
/// each piece between corners fitted open, and the pieces assembled.
pub(super) fn fit_pieces(
    samples: &[DVec2],
    options: FitOptions<'_>,
    work: &Work<'_>,
) -> Result<Fit, FitError> {
    let corner_samples = options.corners;
    let tolerance = options.tolerance;
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(FitError::BadTolerance { tolerance });
    }
    if let Some(index) = samples.iter().position(|p| !p.is_finite()) {
        return Err(FitError::NonFinite { index });
    }
    let n = samples.len();
    let closed = options.closed;
    let mut sorted = corner_samples.to_vec();
    sorted.sort_unstable();
    for &index in &sorted {
        if index >= n {
            return Err(FitError::CornerOutOfRange { index, len: n });
        }
        if !closed && (index == 0 || index + 1 == n) {
            return Err(FitError::CornerAtEnd { index });
        }
    }
    if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
        return Err(FitError::CornerTwice { index: w[0] });
    }
    // The pieces as (first sample, last sample), the last possibly below
    // the first where a closed piece wraps.
    let bounds: Vec<(usize, usize)> = if closed {
        (0..sorted.len())
            .map(|j| (sorted[j], sorted[(j + 1) % sorted.len()]))
            .collect()
    } else {
        let mut ends = Vec::with_capacity(sorted.len() + 2);
        ends.push(0);
        ends.extend_from_slice(&sorted);
        ends.push(n - 1);
        ends.windows(2).map(|w| (w[0], w[1])).collect()
    };
    let piece_options = FitOptions {
        closed: false,
        corners: &[],
        ..options
    };
    // One noise for the whole target (its pieces may be too short to
    // measure it), from the samples as given, repeats dropped.
    let noise = options.noise.unwrap_or_else(|| {
        let mut distinct: Vec<DVec2> = Vec::with_capacity(n);
        for &p in samples {
            if distinct.last() != Some(&p) {
                distinct.push(p);
            }
        }
        estimate_noise(&distinct, closed)
    });
    let mut fits = Vec::with_capacity(bounds.len());
    for &(start, end) in &bounds {
        let piece: Vec<DVec2> = if end > start {
            samples[start..=end].to_vec()
        } else {
            samples[start..]
                .iter()
                .chain(&samples[..=end])
                .copied()
                .collect()
        };
        let mut done =
            fit_piece(&piece, piece_options, noise, work).map_err(|source| FitError::Piece {
                start,
                end,
                source: Box::new(source),
            })?;
        // The ends exactly on their samples (the fit keeps them up to
        // rounding through its scaling).
        if let (Some(first), Some(last)) = (piece.first(), piece.last()) {
            if let Some(q) = done.pnps.first_mut() {
                q.p = *first;
            }
            if let Some(q) = done.pnps.last_mut() {
                q.p = *last;
            }
        }
        fits.push(done);
    }
    Ok(assemble(&fits, options, noise))
}

/// One open piece: the chord when every sample is within the tolerance of
/// it, else [`fit`](super::fit()) with the target's noise.
fn fit_piece(
    piece: &[DVec2],
    options: FitOptions<'_>,
    noise: f64,
    work: &Work<'_>,
) -> Result<Fit, FitError> {
    if let (Some(&a), Some(&b)) = (piece.first(), piece.last())
        && a != b
    {
        let off = piece
            .iter()
            .map(|&p| point_segment_distance(p, a, b))
            .fold(0.0, f64::max);
        if off <= options.tolerance {
            let normal = (b - a).perp().normalize();
            return Ok(Fit {
                pnps: vec![Pnp { p: a, n: normal }, Pnp { p: b, n: normal }],
                closed: false,
                corners: Vec::new(),
                scheme: options.scheme,
                levels: MIN_WORKING_DEPTH,
                distance: off,
                noise,
                tolerance: options.tolerance,
                budget_reached: false,
            });
        }
    }
    fit_smooth(piece, options, Some(noise), work)
}

/// The fitted pieces `fits` (at least one, each of at least two pairs, in
/// order) joined at their shared corner points (see
/// [`fit()`](super::fit()), "Corners").
fn assemble(fits: &[Fit], options: FitOptions<'_>, noise: f64) -> Fit {
    let mut pnps: Vec<Pnp> = Vec::new();
    let mut corners = Vec::with_capacity(fits.len());
    let closed = options.closed;
    for (j, piece) in fits.iter().enumerate() {
        let Some(first) = piece.pnps.first() else {
            continue;
        };
        if closed {
            // Piece j starts at corner j; its pair there takes the incoming
            // normal, the previous piece's last (round the loop).
            let incoming = fits[(j + fits.len() - 1) % fits.len()]
                .pnps
                .last()
                .map_or(first.n, |q| q.n);
            corners.push(Corner {
                index: pnps.len(),
                out: first.n,
            });
            pnps.push(Pnp {
                p: first.p,
                n: incoming,
            });
            pnps.extend_from_slice(&piece.pnps[1..piece.pnps.len() - 1]);
        } else {
            if j == 0 {
                pnps.push(*first);
            } else {
                // The corner already holds the incoming piece's last pair.
                corners.push(Corner {
                    index: pnps.len() - 1,
                    out: first.n,
                });
            }
            pnps.extend_from_slice(&piece.pnps[1..]);
        }
    }
    let distance = fits.iter().map(|f| f.distance).fold(0.0, f64::max);
    let levels = fits
        .iter()
        .map(|f| f.levels)
        .max()
        .unwrap_or(MIN_WORKING_DEPTH);
    Fit {
        pnps,
        closed,
        corners,
        scheme: options.scheme,
        levels,
        distance,
        noise,
        tolerance: options.tolerance,
        budget_reached: false,
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;
    use crate::geom::{Polygon, Scheme, fit, refine};

    /// `per_side` samples per side of the polygon through `vertices`, each
    /// side from its vertex (included) to the next (excluded), and the
    /// vertices' sample indices.
    fn polygon_samples(vertices: &[DVec2], per_side: usize) -> (Vec<DVec2>, Vec<usize>) {
        let mut samples = Vec::new();
        let mut corners = Vec::new();
        for (i, &a) in vertices.iter().enumerate() {
            let b = vertices[(i + 1) % vertices.len()];
            corners.push(samples.len());
            for k in 0..per_side {
                samples.push(a.lerp(b, k as f64 / per_side as f64));
            }
        }
        (samples, corners)
    }

    /// A closed polygon sampled densely fits to exactly its vertices, all
    /// corners, and refines to points on its sides.
    fn polygon_fits_to_its_vertices(vertices: &[DVec2]) {
        let (samples, corner_samples) = polygon_samples(vertices, 40);
        for scheme in [Scheme::mlr(3), Scheme::m4pt(), Scheme::Ds4pt] {
            let done = fit(
                &samples,
                FitOptions::new(scheme, true, 1e-3).with_corners(&corner_samples),
            )
            .unwrap();
            let points: Vec<DVec2> = done.pnps.iter().map(|q| q.p).collect();
            assert_eq!(points, vertices, "{scheme:?}");
            let indices: Vec<usize> = done.corners.iter().map(|c| c.index).collect();
            assert_eq!(indices, (0..vertices.len()).collect::<Vec<_>>());
            assert!(done.meets_tolerance());
            let refined = refine(
                Polygon::new(&done.pnps, true).with_corners(&done.corners),
                scheme,
                5,
            )
            .unwrap();
            assert!(refined.pnps.len() > 8 * vertices.len());
            for q in &refined.pnps {
                let off = (0..vertices.len())
                    .map(|i| {
                        point_segment_distance(q.p, vertices[i], vertices[(i + 1) % vertices.len()])
                    })
                    .fold(f64::INFINITY, f64::min);
                assert!(off <= 1e-9, "{scheme:?}: {q:?} is {off} off the sides");
            }
        }
    }

    #[test]
    fn a_square_fits_to_its_four_corners_with_straight_sides() {
        polygon_fits_to_its_vertices(&[
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(0.0, 2.0),
        ]);
    }

    #[test]
    fn a_triangle_fits_to_its_three_corners_with_straight_sides() {
        polygon_fits_to_its_vertices(&[
            DVec2::new(-1.0, 0.0),
            DVec2::new(3.0, 0.5),
            DVec2::new(0.5, 2.5),
        ]);
    }

    /// A "D": the side from (0,−1) up to (0,1), then the unit half circle on
    /// the right back down, corners at both ends.
    #[test]
    fn a_d_fits_to_a_straight_side_and_a_circular_arc() {
        let mut samples: Vec<DVec2> = (0..40)
            .map(|k| DVec2::new(0.0, -1.0 + 2.0 * f64::from(k) / 40.0))
            .collect();
        let top = samples.len();
        samples.extend((0..200).map(|k| {
            let a = std::f64::consts::FRAC_PI_2 - std::f64::consts::PI * f64::from(k) / 200.0;
            // The top exactly at (0, 1), where cos(π/2) would be 6e-17.
            if k == 0 {
                DVec2::Y
            } else {
                DVec2::from_angle(a)
            }
        }));
        let scheme = Scheme::mlr(3);
        let done = fit(
            &samples,
            FitOptions::new(scheme, true, 1e-3).with_corners(&[0, top]),
        )
        .unwrap();
        assert!(done.meets_tolerance());
        assert_eq!(done.corners.len(), 2);
        let corner_points: Vec<DVec2> = done.corners.iter().map(|c| done.pnps[c.index].p).collect();
        assert_eq!(corner_points, [DVec2::new(0.0, -1.0), DVec2::new(0.0, 1.0)]);
        // The straight side is two pairs, the arc a few.
        assert!(done.pnps.len() <= 6, "{:?}", done.pnps);
        let refined = refine(
            Polygon::new(&done.pnps, true).with_corners(&done.corners),
            scheme,
            6,
        )
        .unwrap();
        for q in &refined.pnps {
            let on_side = q.p.x.abs() <= 1e-12 && q.p.y.abs() <= 1.0;
            let on_arc = (q.p.length() - 1.0).abs() <= 1.1e-3 && q.p.x >= -1e-12;
            assert!(on_side || on_arc, "{q:?}");
        }
    }

    /// A side drawn with a little wobble (within the tolerance) comes out as
    /// its chord: two pairs, and refined points on the chord.
    #[test]
    fn a_wobbly_side_within_the_tolerance_becomes_its_chord() {
        let vertices = [
            DVec2::new(0.0, 0.0),
            DVec2::new(4.0, 0.0),
            DVec2::new(2.0, 3.0),
        ];
        let (mut samples, corner_samples) = polygon_samples(&vertices, 60);
        // Up to 0.004 across the first side (samples 1..60), tolerance 0.005.
        for (k, p) in samples.iter_mut().enumerate().take(60).skip(1) {
            p.y += 0.004 * (k as f64 * 0.7).sin();
        }
        let scheme = Scheme::mlr(3);
        let done = fit(
            &samples,
            FitOptions::new(scheme, true, 5e-3).with_corners(&corner_samples),
        )
        .unwrap();
        assert_eq!(done.pnps.len(), 3);
        assert!(done.meets_tolerance());
        let refined = refine(
            Polygon::new(&done.pnps, true).with_corners(&done.corners),
            scheme,
            5,
        )
        .unwrap();
        assert!(refined.pnps.len() > 24);
        for q in &refined.pnps {
            let off = (0..3)
                .map(|i| point_segment_distance(q.p, vertices[i], vertices[(i + 1) % 3]))
                .fold(f64::INFINITY, f64::min);
            assert!(off <= 1e-9, "{q:?} is {off} off the sides");
        }
    }

    #[test]
    fn an_open_target_keeps_its_ends_and_corners() {
        // A "V": down from (−1, 1) to the origin and up to (1, 1).
        let samples: Vec<DVec2> = (0..=20)
            .map(|k| {
                let x = f64::from(k - 10) / 10.0;
                DVec2::new(x, x.abs())
            })
            .collect();
        let done = fit(
            &samples,
            FitOptions::new(Scheme::mlr(3), false, 1e-3).with_corners(&[10]),
        )
        .unwrap();
        let points: Vec<DVec2> = done.pnps.iter().map(|q| q.p).collect();
        assert_eq!(
            points,
            [DVec2::new(-1.0, 1.0), DVec2::ZERO, DVec2::new(1.0, 1.0)]
        );
        assert_eq!(done.corners.len(), 1);
        assert_eq!(done.corners[0].index, 1);
        // Incoming: left of (1, −1); outgoing: left of (1, 1).
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!((done.pnps[1].n - DVec2::new(s, s)).length() < 1e-12);
        assert!((done.corners[0].out - DVec2::new(-s, s)).length() < 1e-12);
    }

    #[test]
    fn bad_corners_are_refused() {
        let samples: Vec<DVec2> = (0..10).map(|k| DVec2::new(f64::from(k), 0.0)).collect();
        let opts = FitOptions::new(Scheme::mlr(3), false, 1e-3);
        assert_eq!(
            fit(&samples, opts.with_corners(&[10])),
            Err(FitError::CornerOutOfRange { index: 10, len: 10 })
        );
        assert_eq!(
            fit(&samples, opts.with_corners(&[4, 4])),
            Err(FitError::CornerTwice { index: 4 })
        );
        assert_eq!(
            fit(&samples, opts.with_corners(&[9])),
            Err(FitError::CornerAtEnd { index: 9 })
        );
        let mut stuck = samples.clone();
        stuck[5..].fill(DVec2::new(5.0, 0.0));
        assert!(matches!(
            fit(&stuck, opts.with_corners(&[5])),
            Err(FitError::Piece {
                start: 5,
                end: 9,
                source,
            }) if matches!(*source, FitError::OnePoint { .. })
        ));
    }
}
