//! Fitting (`geom::fit`): the targets, each checked against the true
//! curve it was sampled from (not against the fit's own measure).

#![allow(clippy::unwrap_used)]

use std::f64::consts::TAU;

use pnp_sketch::geom::analysis::{Samples, point_segment_distance};
use pnp_sketch::geom::{DVec2, Fit, FitError, FitOptions, Polygon, Scheme, fit, refine};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const MLR3: Scheme = Scheme::mlr(3);

/// `count` samples of the closed curve `at(θ)`, θ = 0 … 2π, each moved away
/// from the origin by uniform noise in `±noise` (seeded).
fn closed_samples(count: usize, noise: f64, seed: u64, at: impl Fn(f64) -> DVec2) -> Vec<DVec2> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|k| {
            let p = at(TAU * k as f64 / count as f64);
            let e = if noise > 0.0 {
                rng.gen_range(-noise..=noise)
            } else {
                0.0
            };
            p + e * p.normalize()
        })
        .collect()
}

/// The curve of `done` refined `levels` times, as points.
fn curve(done: &Fit, levels: u32) -> Vec<DVec2> {
    refine(Polygon::new(&done.pnps, done.closed), done.scheme, levels)
        .map(|r| r.pnps)
        .unwrap()
        .iter()
        .map(|q| q.p)
        .collect()
}

/// `sup_{a} d(a, polyline b)`, by brute force over every segment of `b`.
fn brute_directed(a: &[DVec2], b: &[DVec2], closed: bool) -> f64 {
    let segments = if closed { b.len() } else { b.len() - 1 };
    a.iter()
        .map(|&p| {
            (0..segments)
                .map(|k| point_segment_distance(p, b[k], b[(k + 1) % b.len()]))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

/// The two-sided distance between the fitted curve (refined deeper than the
/// fit's working depth) and a dense polyline of the true curve.
fn distance_to_truth(done: &Fit, levels: u32, truth: &[DVec2]) -> f64 {
    let c = curve(done, levels);
    brute_directed(&c, truth, done.closed).max(brute_directed(truth, &c, done.closed))
}

#[test]
fn a_noisy_circle_takes_few_pairs_and_comes_out_round() {
    let r = 1.5;
    let target = closed_samples(300, 0.005, 18, |t| r * DVec2::from_angle(t));
    let done = fit(&target, FitOptions::new(MLR3, true, 0.01)).unwrap();
    assert!(done.pnps.len() <= 5, "{} pairs", done.pnps.len());
    assert!(done.meets_tolerance(), "{}", done.distance);
    // The limit (eight levels) against the true circle: every point within
    // 0.01 of radius 1.5, and the curve goes once round (no gap in angle
    // wider than a degree), so the circle is within 0.01 of it too.
    let limit = curve(&done, 8);
    for p in &limit {
        assert!((p.length() - r).abs() <= 0.01, "{p} at {}", p.length());
    }
    let mut angles: Vec<f64> = limit.iter().map(|p| p.y.atan2(p.x)).collect();
    angles.sort_by(f64::total_cmp);
    let widest = angles
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(TAU - (angles[angles.len() - 1] - angles[0]), f64::max);
    assert!(widest < 1f64.to_radians(), "{widest}");
    // Curvature within 5 % of 1/r at every sample.
    let refined = refine(Polygon::new(&done.pnps, true), MLR3, 8)
        .unwrap()
        .pnps;
    let samples = Samples::compute(&refined, true);
    let want = 1.0 / r;
    for (i, k) in samples.curvature.iter().enumerate() {
        let k = k.unwrap().abs();
        assert!((k - want).abs() <= 0.05 * want, "κ = {k} at {i}");
    }
}

#[test]
fn an_ellipse_takes_at_most_ten_pairs() {
    let at = |t: f64| DVec2::new(3.0 * t.cos(), 1.5 * t.sin());
    let target = closed_samples(400, 0.0, 0, at);
    let done = fit(&target, FitOptions::new(MLR3, true, 0.005)).unwrap();
    assert!(done.pnps.len() <= 10, "{} pairs", done.pnps.len());
    assert!(done.meets_tolerance(), "{}", done.distance);
    // Against the true ellipse at the working depth: the target polyline
    // lies within 0.0002 of it (its chords' sagitta), hence the margin.
    let truth = closed_samples(4000, 0.0, 0, at);
    let d = distance_to_truth(&done, done.levels, &truth);
    assert!(d <= 0.005 + 2e-4, "{d}");
}

#[test]
fn one_period_of_a_sine_takes_at_most_twelve_pairs() {
    let sine = |count: usize| -> Vec<DVec2> {
        (0..count)
            .map(|k| {
                let x = TAU * k as f64 / (count - 1) as f64;
                DVec2::new(x, x.sin())
            })
            .collect()
    };
    let done = fit(&sine(300), FitOptions::new(MLR3, false, 0.005)).unwrap();
    assert!(done.pnps.len() <= 12, "{} pairs", done.pnps.len());
    assert!(done.meets_tolerance(), "{}", done.distance);
    assert!(!done.closed);
    let d = distance_to_truth(&done, done.levels, &sine(4000));
    assert!(d <= 0.005 + 1e-4, "{d}");
    // The curve's normals are its own: the refined normals deviate from
    // the polyline's by a few degrees at most (measured 4.1° with six
    // pairs; without the deviation residuals the normals come out nearly
    // parallel, some 48° off, and the points alone carry the fit).
    let refined = refine(Polygon::new(&done.pnps, false), MLR3, done.levels)
        .unwrap()
        .pnps;
    let samples = Samples::compute(&refined, false);
    let worst = samples
        .normal_deviation
        .iter()
        .flatten()
        .fold(0.0_f64, |w, d| w.max(d.abs()));
    eprintln!(
        "sine: {} pairs, normal deviation {:.3}°",
        done.pnps.len(),
        worst.to_degrees()
    );
    assert!(worst.to_degrees() < 6.0, "{}°", worst.to_degrees());
    // The ends are the target's.
    assert_eq!(done.pnps[0].p, DVec2::ZERO);
    assert_eq!(done.pnps[done.pnps.len() - 1].p, DVec2::new(TAU, TAU.sin()));
}

#[test]
fn a_straight_stroke_gives_two_pairs_and_a_straight_curve() {
    let (a, b) = (DVec2::new(-2.0, 1.0), DVec2::new(5.0, 4.5));
    let target: Vec<DVec2> = (0..=40).map(|k| a.lerp(b, f64::from(k) / 40.0)).collect();
    for scheme in [MLR3, Scheme::m4pt(), Scheme::mlr(2)] {
        let done = fit(&target, FitOptions::new(scheme, false, 1e-3)).unwrap();
        assert_eq!(done.pnps.len(), 2, "{scheme}");
        let (n0, n1) = (done.pnps[0].n, done.pnps[1].n);
        assert!(n0.perp_dot(n1).abs() < 1e-12, "{n0} {n1}");
        assert!(n0.dot(n1) > 0.0);
        let dir = (b - a).normalize();
        for p in curve(&done, 6) {
            assert!((p - a).perp_dot(dir).abs() < 1e-12, "{scheme}: {p}");
        }
        assert!(done.distance < 1e-12, "{}", done.distance);
    }
}

#[test]
fn degenerate_targets_each_get_their_error() {
    let options = FitOptions::new(MLR3, false, 0.01);
    let p = DVec2::new(1.0, 2.0);
    assert_eq!(fit(&[], options), Err(FitError::TooFewSamples { count: 0 }));
    assert_eq!(
        fit(&[p], options),
        Err(FitError::TooFewSamples { count: 1 })
    );
    assert_eq!(fit(&[p; 5], options), Err(FitError::OnePoint { count: 5 }));
    assert_eq!(
        fit(&[p, DVec2::new(f64::NAN, 0.0), p], options),
        Err(FitError::NonFinite { index: 1 })
    );
    assert_eq!(
        fit(&[p, DVec2::new(3.0, f64::INFINITY)], options),
        Err(FitError::NonFinite { index: 1 })
    );
    let line = [p, DVec2::new(2.0, 2.0), DVec2::new(3.0, 2.0)];
    for tolerance in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let bad = FitOptions {
            tolerance,
            ..options
        };
        assert!(
            matches!(fit(&line, bad), Err(FitError::BadTolerance { .. })),
            "{tolerance}"
        );
    }
    let m0 = FitOptions {
        scheme: Scheme::mlr(0),
        ..options
    };
    assert!(matches!(fit(&line, m0), Err(FitError::Scheme(_))));
}

// ---------------------------------------------------------------------------
// Strokes from a real hand (issue 27): the noise models of
// `tests/common/noise.rs`, pair counts against the clean version.

#[path = "common/noise.rs"]
mod strokes;

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// The fit of `samples` with MLR m=3 at `tolerance`, which must succeed
/// and meet it.
fn fitted(samples: &[DVec2], closed: bool, tolerance: f64) -> Fit {
    let done = fit(samples, FitOptions::new(MLR3, closed, tolerance)).unwrap();
    assert!(
        done.meets_tolerance(),
        "{} pairs, distance {} > {tolerance}, noise {}",
        done.pnps.len(),
        done.distance,
        done.noise
    );
    done
}

/// White jitter of σ ≤ T/2 costs at most one pair over the clean target,
/// and σ up to 2T at most twice the clean count, on a circle of radius
/// 150 px (1,000 samples), a rotated 3 × 1 ellipse (400 samples) and an
/// open sine (600 samples), at T = 2 px; the noise found is within 20 %
/// of the σ put in.
#[test]
fn white_jitter_costs_no_pairs_up_to_half_the_tolerance() {
    let t = 2.0;
    let shapes: [(&str, Vec<DVec2>, bool); 3] = [
        (
            "circle",
            strokes::closed_curve(1000, strokes::circle(DVec2::ZERO, 150.0)),
            true,
        ),
        (
            "ellipse",
            strokes::closed_curve(400, strokes::ellipse(DVec2::ZERO, 240.0, 80.0, 0.5)),
            true,
        ),
        (
            "sine",
            strokes::open_curve(600, strokes::sine(DVec2::ZERO, 500.0, 50.0, 1.5)),
            false,
        ),
    ];
    for (name, clean, closed) in &shapes {
        let base = fitted(clean, *closed, t).pnps.len();
        assert!(base <= 10, "{name}: clean {base}");
        for (seed, sigma) in [0.5, 1.0, 2.0, 4.0].into_iter().enumerate() {
            let noisy = strokes::jitter(clean, sigma, 100 + seed as u64);
            let done = fitted(&noisy, *closed, t);
            let count = done.pnps.len();
            eprintln!(
                "{name} σ={sigma}: {count} pairs (clean {base}), noise {:.3}",
                done.noise
            );
            if sigma <= t / 2.0 {
                assert!(
                    count <= base + 1,
                    "{name} σ={sigma}: {count} vs clean {base}"
                );
            } else {
                assert!(
                    count <= 2 * base,
                    "{name} σ={sigma}: {count} vs clean {base}"
                );
            }
            assert!(
                (done.noise - sigma).abs() <= 0.2 * sigma,
                "{name} σ={sigma}: noise {}",
                done.noise
            );
        }
    }
}

/// Positions rounded to whole pixels (which repeat where the hand is slow)
/// cost at most one pair over the clean target, at T = 0.6 px (below the
/// 0.71 px a rounded position can be off; without the smoothing the fit
/// chases the steps to the pair cap): a circle of
/// radius 60 px drawn slowly (1,500 samples, most of them repeats of a
/// neighbour) and one and a half waves of a sine.
#[test]
fn whole_pixel_positions_cost_no_pairs() {
    let t = 0.6;
    for (name, clean, closed) in [
        (
            "circle",
            strokes::closed_curve(1500, strokes::circle(DVec2::new(0.3, 0.2), 60.0)),
            true,
        ),
        (
            "sine",
            strokes::open_curve(800, strokes::sine(DVec2::ZERO, 400.0, 40.0, 1.5)),
            false,
        ),
    ] {
        let base = fitted(&clean, closed, t).pnps.len();
        let pixels = strokes::whole_pixels(&clean);
        let repeats = pixels.windows(2).filter(|w| w[0] == w[1]).count();
        assert!(repeats > 0, "{name}");
        let done = fitted(&pixels, closed, t);
        eprintln!(
            "{name} px: {} pairs (clean {base}), noise {:.3}",
            done.pnps.len(),
            done.noise
        );
        assert!(
            done.pnps.len() <= base + 1,
            "{name}: {} vs {base}",
            done.pnps.len()
        );
    }
}

/// A slow wobble (a drift of 1.5 px turning three times round a circle of
/// radius 150 px) is shape, not noise, but costs at most twice the clean
/// count; samples piled up where the hand slowed (speed swinging to a
/// tenth, three times round) and jittered by 0.7 px cost at most one pair.
#[test]
fn slow_wobble_and_uneven_speed() {
    let t = 2.0;
    let circle = strokes::circle(DVec2::ZERO, 150.0);
    let clean = strokes::closed_curve(1000, &circle);
    let base = fitted(&clean, true, t).pnps.len();
    let wobbly = strokes::wobble(&clean, 1.5, 3.0, 7);
    let done = fitted(&wobbly, true, t);
    eprintln!("wobble: {} pairs (clean {base})", done.pnps.len());
    assert!(done.pnps.len() <= 2 * base, "{} vs {base}", done.pnps.len());
    let uneven = strokes::uneven_speed(1000, true, 3.0, 0.1, &circle);
    let gaps: Vec<f64> = uneven.windows(2).map(|w| w[0].distance(w[1])).collect();
    let (lo, hi) = gaps.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &g| {
        (lo.min(g), hi.max(g))
    });
    assert!(hi > 5.0 * lo, "{lo} {hi}");
    let done = fitted(&strokes::jitter(&uneven, 0.7, 8), true, t);
    eprintln!("uneven: {} pairs (clean {base})", done.pnps.len());
    assert!(done.pnps.len() <= base + 1, "{} vs {base}", done.pnps.len());
}

/// Corners drawn past (each side running on 1.5 px beyond its corner and
/// back) and a jitter of 1 px on a triangle with its corners given at
/// the overshoot's tips, so that each side's piece starts with a spike
/// back along itself: at most three times the clean count (3 pairs, its
/// corners; 7 measured); a square with its
/// corners rounded (radius 20 px) and jittered by 1 px fitted smooth: at most one
/// pair over the clean rounded square.
#[test]
fn overshoot_and_rounding_at_corners() {
    let t = 2.0;
    let vertices = [
        DVec2::new(0.0, 0.0),
        DVec2::new(200.0, 0.0),
        DVec2::new(90.0, 160.0),
    ];
    let (clean, corners) = strokes::polygon(&vertices, 100, true);
    let options = FitOptions::new(MLR3, true, t);
    let base = fit(&clean, options.with_corners(&corners)).unwrap();
    assert_eq!(base.pnps.len(), 3);
    let drawn = strokes::overshoot(&clean, &corners, 1.5, 3);
    // The corners are where the overshoot turns back: 5 samples on per
    // corner before it (the first corner, sample 0, has none).
    let shifted: Vec<usize> = corners
        .iter()
        .enumerate()
        .map(|(i, &k)| k + i * 5 + if i > 0 { 2 } else { 0 })
        .collect();
    let noisy = strokes::jitter(&drawn, 1.0, 11);
    let done = fit(&noisy, options.with_corners(&shifted)).unwrap();
    eprintln!(
        "overshoot: {} pairs, distance {}",
        done.pnps.len(),
        done.distance
    );
    assert!(done.meets_tolerance(), "{}", done.distance);
    assert!(done.pnps.len() <= 9, "{}", done.pnps.len());
    let square = [
        DVec2::new(0.0, 0.0),
        DVec2::new(160.0, 0.0),
        DVec2::new(160.0, 160.0),
        DVec2::new(0.0, 160.0),
    ];
    let rounded = strokes::rounded_polygon(&square, 20.0, 120, 30);
    let base = fitted(&rounded, true, t).pnps.len();
    let done = fitted(&strokes::jitter(&rounded, 1.0, 12), true, t);
    eprintln!("rounded: {} pairs (clean {base})", done.pnps.len());
    assert!(done.pnps.len() <= base + 1, "{} vs {base}", done.pnps.len());
}

/// Hooks where the pen lands and lifts (4 px curling off a quarter turn at
/// each end of an open arc of radius 200 px, jittered by 1 px) stand out
/// of a 2 px tolerance, so the fit follows them (trimming them is the
/// stroke pipeline's): at most two pairs a hook over the clean arc.
#[test]
fn hooks_at_both_ends() {
    let t = 2.0;
    let arc = |u: f64| 200.0 * DVec2::from_angle(u * std::f64::consts::FRAC_PI_2);
    let clean = strokes::open_curve(400, arc);
    let base = fitted(&clean, false, t).pnps.len();
    let hooked = strokes::jitter(&strokes::hooks(&clean, 4.0, 5), 1.0, 13);
    let done = fitted(&hooked, false, t);
    eprintln!("hooks: {} pairs (clean {base})", done.pnps.len());
    assert!(done.pnps.len() <= base + 4, "{} vs {base}", done.pnps.len());
}

/// The targets the issue found refused: a pen reversing over its own path
/// (`0,0 4,0 8,0 12,0 8,0 4,2 0,3`), a target with repeated samples
/// anywhere (not only neighbours), and a closed target on one line, each
/// fitted within the tolerance; the reversal's curve reaches the tip.
#[test]
fn reversals_repeats_and_lines_are_fitted() {
    let rev: Vec<DVec2> = [
        (0., 0.),
        (4., 0.),
        (8., 0.),
        (12., 0.),
        (8., 0.),
        (4., 2.),
        (0., 3.),
    ]
    .iter()
    .map(|&(x, y)| DVec2::new(x, y))
    .collect();
    let done = fitted(&rev, false, 2.0);
    let tip = curve(&done, 6)
        .iter()
        .map(|p| p.x)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(tip >= 10.0, "{tip}");
    // Repeats: a figure eight whose two passes through its crossing are
    // the same sample exactly, and every sample given twice: the count of
    // the plain figure.
    let eight = |u: f64| {
        let t = std::f64::consts::TAU * u;
        DVec2::new(100.0 * t.sin(), 60.0 * t.sin() * t.cos())
    };
    let plain = strokes::closed_curve(400, eight);
    let base = fitted(&plain, true, 0.5).pnps.len();
    let mut crossing = plain.clone();
    crossing[200] = crossing[0];
    let twice: Vec<DVec2> = crossing.iter().flat_map(|&p| [p, p]).collect();
    let done = fitted(&twice, true, 0.5);
    assert!(done.pnps.len() <= base + 1, "{} vs {base}", done.pnps.len());
    // A closed back-and-forth on one line: its segment, open.
    let line = [
        DVec2::new(0.0, 0.0),
        DVec2::new(5.0, 0.0),
        DVec2::new(10.0, 0.0),
        DVec2::new(5.0, 0.0),
    ];
    let done = fit(&line, FitOptions::new(MLR3, true, 0.1)).unwrap();
    assert!(!done.closed);
    assert_eq!(
        done.pnps.iter().map(|q| q.p).collect::<Vec<_>>(),
        [DVec2::ZERO, DVec2::new(10.0, 0.0)]
    );
    assert!(done.distance < 1e-12);
}

/// Six samples of a circle of radius 10 (a fast stroke) at a tolerance of
/// 1: the circle through them is 1.34 off the hexagon's sides, so the fit
/// must round the corners between the samples, which it does with three
/// pairs.
#[test]
fn a_sparse_target_is_fitted_between_its_samples() {
    let hexagon = strokes::closed_curve(6, strokes::circle(DVec2::ZERO, 10.0));
    let done = fitted(&hexagon, true, 1.0);
    assert!(done.pnps.len() <= 4, "{}", done.pnps.len());
}

/// The work budget is a count, not a clock: a fit of a target no count
/// meets (a zigzag at 1e-6) with a budget of 200,000 units stops with
/// `budget_reached`, its best fit so far finite, having spent the budget
/// and at most one solver round more (read from the progress counter), and
/// gives the same answer twice.
#[test]
fn the_work_budget_stops_the_fit_with_its_best_so_far() {
    let zigzag: Vec<DVec2> = (0..40)
        .map(|k| DVec2::new(f64::from(k), f64::from(k % 2)))
        .collect();
    let progress = AtomicU64::new(0);
    let mut options = FitOptions::new(MLR3, false, 1e-6);
    options.work_budget = 200_000;
    options.progress = Some(&progress);
    let done = fit(&zigzag, options).unwrap();
    assert!(done.budget_reached);
    assert!(!done.meets_tolerance());
    assert!(done.distance.is_finite());
    let used = progress.load(Ordering::Relaxed);
    assert!((200_000..=400_000).contains(&used), "{used}");
    let again = fit(&zigzag, options).unwrap();
    assert_eq!(done, again);
    // The default budget on the same target ends too, with more pairs.
    let full = fit(&zigzag, FitOptions::new(MLR3, false, 1e-6)).unwrap();
    assert!(
        full.distance <= done.distance,
        "{} {}",
        full.distance,
        done.distance
    );
}

/// A cancel flag set from another thread while the fit runs (once the
/// progress counter moves) ends it with `Cancelled`; one set before it
/// starts, at once.
#[test]
fn a_cancel_from_another_thread_ends_the_fit() {
    let zigzag: Vec<DVec2> = (0..400)
        .map(|k| DVec2::new(f64::from(k), f64::from(k % 2)))
        .collect();
    let cancel = AtomicBool::new(false);
    let progress = AtomicU64::new(0);
    let mut options = FitOptions::new(MLR3, false, 1e-6);
    options.work_budget = u64::MAX;
    options.cancel = Some(&cancel);
    options.progress = Some(&progress);
    let result = std::thread::scope(|s| {
        s.spawn(|| {
            while progress.load(Ordering::Relaxed) == 0 {
                std::thread::yield_now();
            }
            cancel.store(true, Ordering::Relaxed);
        });
        fit(&zigzag, options)
    });
    assert_eq!(result, Err(FitError::Cancelled));
    assert_eq!(fit(&zigzag, options), Err(FitError::Cancelled));
}
