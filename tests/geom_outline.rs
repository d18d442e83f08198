//! Outlines in native primitives (issue 20): arcs and Béziers within a
//! tolerance of the limit curve, against exact geometry (circles) and
//! against an independent count (the fewest chords of the limit curve).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::TAU;
use std::path::Path;

use pnp_sketch::format;

#[path = "common/shapes.rs"]
mod shapes;
use pnp_sketch::geom::analysis::{hausdorff_distance, point_segment_distance};
use pnp_sketch::geom::{
    ArcSeg, DVec2, PathSeg, Pnp, Polygon, Primitives, Scheme, arc_outline_with,
    bezier_outline_with, limit_reference, outline,
};

/// Four pairs of the circle of `centre` and `radius` with radial normals.
fn four_on_circle(centre: DVec2, radius: f64) -> Vec<Pnp> {
    (0..4)
        .map(|i| {
            let d = DVec2::from_angle(0.3 + i as f64 * TAU / 4.0);
            Pnp {
                p: centre + radius * d,
                n: d,
            }
        })
        .collect()
}

#[test]
fn four_circle_pairs_export_as_at_most_four_arcs_on_the_circle() {
    let (centre, radius) = (DVec2::new(3.0, -2.0), 5.0);
    let pnps = four_on_circle(centre, radius);
    let tol = 1e-3 * (2.0 * 2f64.sqrt() * radius);
    let out = outline(
        Polygon::new(&pnps, true),
        Scheme::mlr(3),
        Primitives::Arcs,
        tol,
        0,
    )
    .unwrap();
    assert!(out.segments.len() <= 4, "{} segments", out.segments.len());
    assert!(out.distance <= tol);
    // Every arc lies on the circle itself, to 1e-9: its centre and radius,
    // and its end points.
    let mut from = out.start;
    assert!((from.distance(centre) - radius).abs() < 1e-9);
    for s in &out.segments {
        let PathSeg::Arc { to, bulge } = *s else {
            panic!("a circle has no straight pieces: {s:?}");
        };
        let arc = ArcSeg {
            a: from,
            b: to,
            bulge,
        };
        assert!(arc.centre().unwrap().distance(centre) < 1e-9, "{arc:?}");
        assert!((arc.radius() - radius).abs() < 1e-9, "{arc:?}");
        assert!((to.distance(centre) - radius).abs() < 1e-9);
        from = to;
    }
    assert_eq!(from, out.start, "closed");
    // The arcs' sweeps add up to one turn.
    let turn: f64 = {
        let mut from = out.start;
        out.segments
            .iter()
            .map(|s| {
                let PathSeg::Arc { to, bulge } = *s else {
                    unreachable!()
                };
                let a = ArcSeg {
                    a: from,
                    b: to,
                    bulge,
                };
                from = to;
                a.sweep()
            })
            .sum()
    };
    assert!((turn.abs() - TAU).abs() < 1e-9, "{turn}");
}

/// The fewest chords of the polyline `points` (closed) within `tol` of it,
/// each chord joining two of its points and every point between them within
/// `tol` of the chord: greedy farthest reach from several starting points
/// (binary search for the reach), the fewest kept.
fn fewest_chords(points: &[DVec2], tol: f64) -> usize {
    let n = points.len();
    let fits = |i: usize, j: usize| {
        let (a, b) = (points[i % n], points[j % n]);
        (i + 1..j).all(|k| point_segment_distance(points[k % n], a, b) <= tol)
    };
    let mut best = usize::MAX;
    for s in 0..16 {
        let start = s * n / 16;
        let mut at = start;
        let mut chords = 0;
        while at < start + n {
            let (mut lo, mut hi) = (at + 1, (start + n).min(at + n / 2));
            while lo < hi {
                let mid = (lo + hi).div_ceil(2);
                if fits(at, mid) {
                    lo = mid
                } else {
                    hi = mid - 1
                }
            }
            at = lo;
            chords += 1;
        }
        best = best.min(chords);
    }
    best
}

#[test]
fn figure10_needs_at_most_half_the_segments_of_the_fewest_chords() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/figure10-uneven-edges.json");
    let drawing = format::load_path(&path).unwrap();
    let curve = &drawing.curves[0];
    let (lo, hi) = curve
        .pnps
        .iter()
        .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), q| {
            (lo.min(q.p), hi.max(q.p))
        });
    let tol = 1e-4 * (hi - lo).length();
    let reference = limit_reference(&curve.pnps, curve.closed, curve.scheme, tol).unwrap();
    let (arcs, _) = arc_outline_with(&reference, tol).unwrap();
    assert!(arcs.distance <= tol);
    // The chords are measured on the reference itself, so they meet the
    // tolerance on the same curve the arcs were measured on.
    let chords = fewest_chords(&reference.points(), tol);
    eprintln!(
        "figure 10 at T = {tol:.3e}: {} arc segments (level {}), {chords} chords",
        arcs.segments.len(),
        arcs.level
    );
    assert!(
        2 * arcs.segments.len() <= chords,
        "{} arcs, {chords} chords",
        arcs.segments.len()
    );
}

#[test]
fn beziers_stay_within_the_tolerance() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/figure10-uneven-edges.json");
    let drawing = format::load_path(&path).unwrap();
    for curve in &drawing.curves {
        let tol = 1e-3 * 25.0;
        let reference = limit_reference(&curve.pnps, curve.closed, curve.scheme, tol).unwrap();
        let out = bezier_outline_with(&reference, tol).unwrap();
        assert!(
            out.segments
                .iter()
                .any(|s| matches!(s, PathSeg::Cubic { .. }))
        );
        // Independently of `measure`: dense points of each cubic by its
        // Bernstein form, against the reference polyline.
        let mut pts = vec![out.start];
        let mut from = out.start;
        for s in &out.segments {
            match *s {
                PathSeg::Cubic { c1, c2, to } => {
                    for k in 1..=200 {
                        let t = k as f64 / 200.0;
                        let u = 1.0 - t;
                        pts.push(
                            from * u * u * u
                                + c1 * 3.0 * u * u * t
                                + c2 * 3.0 * u * t * t
                                + to * t * t * t,
                        );
                    }
                }
                PathSeg::Line { to } => pts.push(to),
                PathSeg::Arc { .. } => panic!("no arcs among Béziers"),
            }
            from = s.end();
        }
        let d = hausdorff_distance(&pts, &reference.points(), true, tol / 100.0);
        eprintln!(
            "{}: {} cubics, distance {d:.3e} (T = {tol})",
            curve.name,
            out.segments.len()
        );
        assert!(d <= tol, "{d} > {tol}");
    }
}

/// A curve with corners is outlined piece by piece and joined sharply: the
/// "D" (the straight side x = 0 from (0, 1) down to (0, −1), the unit half
/// circle on the right, corners at both ends) exports as arcs that lie on
/// the segment or on the circle, with the corner points as exact vertices of
/// the path; smoothed over (the corners ignored), the path would round them
/// off, away from both.
#[test]
fn a_curve_with_corners_exports_with_sharp_joins() {
    use pnp_sketch::drawing::Curve;
    let (pnps, corners) = shapes::d_shape();
    let mut curve = Curve::new(true, pnps);
    curve.corners = corners;
    let tol = 1e-4;
    for primitives in [
        pnp_sketch::geom::Primitives::Arcs,
        pnp_sketch::geom::Primitives::Beziers,
    ] {
        let o = format::outline_curve(&curve, primitives, tol, 6).unwrap();
        assert!(
            o.closed && o.distance <= tol,
            "{primitives:?}: {}",
            o.distance
        );
        let mut vertices = vec![o.start];
        vertices.extend(o.segments.iter().map(PathSeg::end));
        for corner in [DVec2::new(0.0, -1.0), DVec2::new(0.0, 1.0)] {
            assert!(
                vertices.iter().any(|v| v.distance(corner) < 1e-12),
                "{primitives:?}: the corner {corner} is a vertex of the path: {vertices:?}"
            );
        }
        for p in o.sample(tol / 4.0) {
            let off = p.x.abs().min((p.length() - 1.0).abs());
            assert!(off <= tol, "{primitives:?}: {p} is {off} off the D");
        }
    }
}
