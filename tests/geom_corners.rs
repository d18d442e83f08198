//! Corners: a polygon refined as the chain of open pieces between its
//! corners (`geom::refine`), against exact outcomes: the "D"
//! (a straight side and a half circle), the triangle that stays a triangle
//! in every scheme, the shared corner points, and the typed errors.

#![allow(clippy::unwrap_used)]

use std::f64::consts::PI;

use pnp_sketch::geom::{
    Corner, DVec2, GeomError, Pnp, Polygon, Scheme, SchemeKind, naive_normals, refine,
    refine_visiting, refined_len,
};

#[path = "common/shapes.rs"]
mod shapes;
use shapes::d_shape;

#[test]
fn the_d_keeps_its_straight_side_its_arc_and_its_corners() {
    let (pnps, corners) = d_shape();
    let schemes = [
        Scheme::mlr(1),
        Scheme::mlr(2),
        Scheme::mlr(3),
        Scheme::mlr(4),
        Scheme::m4pt(),
        Scheme::Ds4pt,
    ];
    for scheme in schemes {
        let fine = refine(Polygon::new(&pnps, true).with_corners(&corners), scheme, 5).unwrap();
        // The closed chain starts at its first corner, control 0.
        assert_eq!(fine.corners.len(), 2, "{scheme}");
        let (c0, c1) = (fine.corners[0], fine.corners[1]);
        assert_eq!((c0.index, c0.control), (0, 0), "{scheme}");
        assert_eq!(c1.control, 6, "{scheme}");
        assert_eq!(fine.pnps[0].p, DVec2::new(0.0, -1.0), "{scheme}");
        assert_eq!(fine.pnps[c1.index].p, DVec2::new(0.0, 1.0), "{scheme}");
        // Each corner point once: no other refined point is a corner point.
        let at = |q: DVec2| fine.pnps.iter().filter(|r| r.p == q).count();
        assert_eq!(at(DVec2::new(0.0, -1.0)), 1, "{scheme}");
        assert_eq!(at(DVec2::new(0.0, 1.0)), 1, "{scheme}");
        // The arc: output 0..=c1, on the unit circle, on the right.
        for (i, q) in fine.pnps[..=c1.index].iter().enumerate() {
            assert!(
                (q.p.length() - 1.0).abs() < 1e-9 && q.p.x > -1e-12,
                "{scheme}: arc pair {i} at {}",
                q.p
            );
        }
        // The straight side: c1..end, on x = 0.
        for (i, q) in fine.pnps[c1.index..].iter().enumerate() {
            assert!(q.p.x.abs() < 1e-12, "{scheme}: side pair {i} at {}", q.p);
        }
        // Both sides of each corner keep their own normal: at (0, 1) the arc
        // comes in radial (+y), the side leaves along −x; at (0, −1) the side
        // comes in along −x and the arc leaves radial (−y).
        assert!(
            (fine.pnps[c1.index].n - DVec2::Y).length() < 1e-9,
            "{scheme}"
        );
        assert!((c1.out - DVec2::NEG_X).length() < 1e-9, "{scheme}");
        assert!((fine.pnps[0].n - DVec2::NEG_X).length() < 1e-9, "{scheme}");
        assert!((c0.out - DVec2::NEG_Y).length() < 1e-9, "{scheme}");
        // Without the corners the same polygon rounds the corners off.
        let smooth = refine(Polygon::new(&pnps, true), scheme, 5).map(|r| r.pnps);
        if let Ok(smooth) = smooth {
            assert!(smooth.iter().any(|q| q.p.x < -1e-3), "{scheme}");
        }
    }
}

/// The triangle (0,0), (4,0), (0,3), counter-clockwise, with a corner at
/// each vertex and the edge normals on each side.
fn triangle() -> (Vec<Pnp>, Vec<Corner>, [DVec2; 3]) {
    let v = [DVec2::ZERO, DVec2::new(4.0, 0.0), DVec2::new(0.0, 3.0)];
    let edge_normal = |a: DVec2, b: DVec2| {
        let d = (b - a).normalize();
        DVec2::new(d.y, -d.x)
    };
    let pnps = (0..3)
        .map(|i| Pnp {
            p: v[i],
            n: edge_normal(v[(i + 2) % 3], v[i]),
        })
        .collect();
    let corners = (0..3)
        .map(|i| Corner {
            index: i,
            out: edge_normal(v[i], v[(i + 1) % 3]),
        })
        .collect();
    (pnps, corners, v)
}

#[test]
fn a_triangle_with_three_corners_stays_the_triangle_in_every_scheme() {
    let (pnps, corners, v) = triangle();
    for kind in SchemeKind::ALL {
        let ms: Vec<u32> = kind
            .info()
            .m_range
            .clone()
            .map_or(vec![0], |_| (1..=4).collect());
        for m in ms {
            let scheme = kind.scheme(m);
            let fine = refine(Polygon::new(&pnps, true).with_corners(&corners), scheme, 4).unwrap();
            let at: Vec<usize> = fine.corners.iter().map(|c| c.index).collect();
            assert_eq!(at.len(), 3, "{scheme}");
            for (side, &start) in at.iter().enumerate() {
                let (a, b) = (v[side], v[(side + 1) % 3]);
                assert_eq!(fine.pnps[start].p, a, "{scheme}: corner {side}");
                let end = at.get(side + 1).copied().unwrap_or(fine.pnps.len());
                // Along the side a → b, in order, on the segment.
                let mut t_before = -1.0;
                for k in start..end {
                    let p = fine.pnps[k].p;
                    let d = b - a;
                    let t = (p - a).dot(d) / d.length_squared();
                    let off = (p - a).perp_dot(d).abs() / d.length();
                    assert!(off < 1e-12, "{scheme}: side {side}, pair {k} at {p}");
                    assert!(t > t_before && t < 1.0, "{scheme}: side {side}, pair {k}");
                    t_before = t;
                }
            }
        }
    }
}

#[test]
fn an_open_polygon_with_a_corner_is_two_pieces_sharing_it() {
    // An L: (0,0) → (2,0) → (2,2), corner at 1; plus a midpoint on each leg.
    let points = [
        DVec2::ZERO,
        DVec2::X,
        DVec2::new(2.0, 0.0),
        DVec2::new(2.0, 1.0),
        DVec2::new(2.0, 2.0),
    ];
    let (normals, outs) = naive_normals(&points, false, &[2]).unwrap();
    assert_eq!(
        normals,
        [DVec2::NEG_Y; 3]
            .into_iter()
            .chain([DVec2::X; 2])
            .collect::<Vec<_>>()
    );
    assert_eq!(outs, [DVec2::X]);
    let pnps: Vec<Pnp> = points
        .iter()
        .zip(&normals)
        .map(|(&p, &n)| Pnp { p, n })
        .collect();
    let corners = [Corner {
        index: 2,
        out: outs[0],
    }];
    let fine = refine(
        Polygon::new(&pnps, false).with_corners(&corners),
        Scheme::mlr(3),
        3,
    )
    .unwrap();
    // Each piece of 3 pairs makes 2·(2·(2·3−1+2)−1+2)−1+2 = 31 pairs; the
    // corner is shared.
    assert_eq!(fine.pnps.len(), 61);
    assert_eq!(fine.corners[0].index, 30);
    assert_eq!(fine.pnps[30].p, DVec2::new(2.0, 0.0));
    assert_eq!(fine.pnps[30].n, DVec2::NEG_Y);
    assert_eq!(fine.corners[0].out, DVec2::X);
    assert_eq!(fine.pnps[0].p, DVec2::ZERO);
    assert_eq!(fine.pnps[60].p, DVec2::new(2.0, 2.0));
    assert!(fine.pnps[..=30].iter().all(|q| q.p.y == 0.0));
    assert!(fine.pnps[30..].iter().all(|q| q.p.x == 2.0));
}

#[test]
fn a_closed_polygon_with_one_corner_is_one_piece_round_to_it() {
    // A teardrop: the unit circle's points every 60° with radial normals,
    // and a corner at (1, 0) whose sides leave and arrive radially; the
    // piece starts and ends there, so the chain is the circle with its one
    // point kept exactly.
    let pnps: Vec<Pnp> = (0..6)
        .map(|i| {
            let n = DVec2::from_angle(i as f64 * PI / 3.0);
            Pnp { p: n, n }
        })
        .collect();
    let corners = [Corner {
        index: 0,
        out: DVec2::X,
    }];
    let fine = refine(
        Polygon::new(&pnps, true).with_corners(&corners),
        Scheme::m4pt(),
        3,
    )
    .unwrap();
    // One open piece of 7 pairs: 7 → 13 → 25 → 49, less the shared end.
    assert_eq!(fine.pnps.len(), 48);
    assert_eq!(fine.corners.len(), 1);
    assert_eq!(fine.corners[0].index, 0);
    assert_eq!(fine.pnps[0].p, DVec2::X);
    assert!(fine.pnps.iter().all(|q| (q.p.length() - 1.0).abs() < 1e-12));
}

#[test]
fn no_corners_is_refine_bit_for_bit() {
    // Normals that a second normalisation changes in the last bits (found
    // by trying, and checked to be so), so that only one normalisation,
    // refine's own, gives refine's result.
    let once = |n: DVec2| Pnp::new(DVec2::ZERO, n).unwrap().n;
    let normals: Vec<DVec2> = (0..20_000)
        .map(|i| DVec2::from_angle(f64::from(i) * 0.001) * 0.37)
        .filter(|&n| once(once(n)) != once(n))
        .take(24)
        .collect();
    assert_eq!(normals.len(), 24);
    let pnps: Vec<Pnp> = normals
        .iter()
        .enumerate()
        .map(|(i, &n)| Pnp {
            p: DVec2::from_angle(i as f64 * 0.26) * (1.0 + 0.05 * i as f64),
            n,
        })
        .collect();
    for scheme in [Scheme::mlr(3), Scheme::m4pt(), Scheme::mlr(1)] {
        let fine = refine(Polygon::new(&pnps, true).with_corners(&[]), scheme, 2).unwrap();
        assert_eq!(
            fine.pnps,
            refine(Polygon::new(&pnps, true), scheme, 2).unwrap().pnps,
            "{scheme}"
        );
        assert!(fine.corners.is_empty());
    }
}

#[test]
fn bad_corners_are_typed_errors() {
    let (pnps, _) = d_shape();
    let c = |index: usize, out: DVec2| Corner { index, out };
    let run = |closed: bool, corners: &[Corner]| {
        refine(
            Polygon::new(&pnps, closed).with_corners(corners),
            Scheme::m4pt(),
            2,
        )
        .unwrap_err()
    };
    assert_eq!(
        run(true, &[c(8, DVec2::X)]),
        GeomError::CornerOutOfRange { index: 8, len: 8 }
    );
    assert_eq!(
        run(true, &[c(3, DVec2::X), c(1, DVec2::X), c(3, DVec2::Y)]),
        GeomError::CornerTwice { index: 3 }
    );
    assert_eq!(
        run(false, &[c(0, DVec2::X)]),
        GeomError::CornerAtEnd { index: 0 }
    );
    assert_eq!(
        run(false, &[c(7, DVec2::X)]),
        GeomError::CornerAtEnd { index: 7 }
    );
    // A closed polygon has no ends: its point 0 may be a corner.
    assert!(
        refine(
            Polygon::new(&pnps, true).with_corners(&[c(0, DVec2::X)]),
            Scheme::m4pt(),
            2
        )
        .is_ok()
    );
    assert_eq!(
        run(true, &[c(2, DVec2::ZERO)]),
        GeomError::CornerNormal { index: 2 }
    );
    assert_eq!(
        run(true, &[c(2, DVec2::new(f64::NAN, 1.0))]),
        GeomError::CornerNormal { index: 2 }
    );
    // A piece that fails is named by where it starts: opposite normals on
    // the piece from corner 3 (its pairs 1 and 2 are control 4 and 5).
    let mut folded = pnps.clone();
    folded[5].n = -folded[4].n;
    let err = refine(
        Polygon::new(&folded, true).with_corners(&[c(0, DVec2::NEG_Y), c(3, folded[3].n)]),
        Scheme::mlr(1),
        1,
    )
    .unwrap_err();
    assert!(
        matches!(&err, GeomError::InPiece { start: 3, source } if matches!(**source, GeomError::RefineOppositeNormals { index: 1, .. })),
        "{err:?}"
    );
}

#[test]
fn a_fold_back_at_a_corner_is_a_cusp_not_an_error() {
    // Out along x and straight back: the naive normals fold back at 1, but a
    // corner there gives each side its own edge normal.
    let points = [DVec2::ZERO, DVec2::X, DVec2::new(0.5, 0.0)];
    assert_eq!(
        pnp_sketch::geom::naive_normals(&points, false, &[]).map(|r| r.0),
        Err(GeomError::FoldBack { index: 1 })
    );
    let (normals, outs) = naive_normals(&points, false, &[1]).unwrap();
    assert_eq!(normals, [DVec2::NEG_Y, DVec2::NEG_Y, DVec2::Y]);
    assert_eq!(outs, [DVec2::Y]);
}

#[test]
fn the_analysis_takes_no_curvature_across_a_corner() {
    use pnp_sketch::geom::analysis::{analyze, sample};
    let (pnps, corners) = d_shape();
    let a = analyze(
        Polygon::new(&pnps, true).with_corners(&corners),
        Scheme::m4pt(),
        6,
    )
    .unwrap();
    let s = sample(
        Polygon::new(&pnps, true).with_corners(&corners),
        Scheme::m4pt(),
        6,
    )
    .unwrap();
    assert_eq!(s.refined, a.refined);
    assert_eq!(s.samples, a.samples);
    let fine = refine(
        Polygon::new(&pnps, true).with_corners(&corners),
        Scheme::m4pt(),
        6,
    )
    .unwrap();
    for c in &fine.corners {
        assert_eq!(a.samples.curvature[c.index], None, "corner at {}", c.index);
    }
    // The arc has κ = 1, the side κ = 0: no spike at the corners.
    assert!(
        (a.summary.max_abs_curvature - 1.0).abs() < 1e-6,
        "{}",
        a.summary.max_abs_curvature
    );
    // ∫κ² ds over the half circle is π (the side adds nothing).
    assert!(
        (a.summary.bending_energy - PI).abs() < 1e-2,
        "{}",
        a.summary.bending_energy
    );
    assert_eq!(a.levels.len(), 7);
    assert_eq!(a.summary.self_intersections, 0);
}

#[test]
fn a_cusp_at_a_corner_counts_no_crossing() {
    use pnp_sketch::geom::analysis::analyze;
    // Out to (2, 0) and straight back along the same line: the two pieces
    // overlap, which is no crossing; and no curvature at the cusp.
    let points = [DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(0.5, 0.0)];
    let (normals, outs) = naive_normals(&points, false, &[1]).unwrap();
    let pnps: Vec<Pnp> = points
        .iter()
        .zip(&normals)
        .map(|(&p, &n)| Pnp { p, n })
        .collect();
    let corners = [Corner {
        index: 1,
        out: outs[0],
    }];
    for scheme in [Scheme::mlr(3), Scheme::m4pt(), Scheme::Ds4pt] {
        let a = analyze(Polygon::new(&pnps, false).with_corners(&corners), scheme, 4).unwrap();
        assert_eq!(a.summary.self_intersections, 0, "{scheme}");
        assert_eq!(a.summary.max_abs_curvature, 0.0, "{scheme}");
        assert!(a.refined.iter().all(|q| q.p.y == 0.0), "{scheme}");
    }
}

/// The smoothness columns take no curvature jump across a corner: the D's
/// pieces are a segment (κ = 0) and a half circle (κ = 1), which MLR m=3 and
/// M4Pt reproduce, so every piece's jump is rounding and the verdict is G2,
/// while measured across the corners the jump would be 1.
#[test]
fn the_smoothness_verdict_takes_no_jump_across_a_corner() {
    use pnp_sketch::geom::analysis::analyze;
    let (pnps, corners) = d_shape();
    for scheme in [Scheme::mlr(3), Scheme::m4pt()] {
        let a = analyze(Polygon::new(&pnps, true).with_corners(&corners), scheme, 6).unwrap();
        for row in &a.levels[1..] {
            let d = row.max_curvature_jump.expect("each piece is measured");
            assert!(d < 1e-6, "{scheme:?} level {}: D = {d}", row.level);
        }
        let verdict = a.smoothness.expect("six levels give a verdict");
        assert_eq!(verdict.verdict.name(), "G2", "{scheme:?}");
    }
}

/// The per-level table of the D under MLR m=3 measures the chain as its two
/// open pieces: the half circle's normals are radial and its 6 arcs of 30°
/// halve at every level, so `θ_j = π / (6·2^j)` (the straight side adds
/// none), where taken across a corner the normal would turn by 90° at every
/// level; eq. 12 and eq. 13 hold on every row.
#[test]
fn the_level_table_of_the_d_halves_its_normal_angle() {
    use pnp_sketch::geom::analysis::analyze;
    let (pnps, corners) = d_shape();
    let a = analyze(
        Polygon::new(&pnps, true).with_corners(&corners),
        Scheme::mlr(3),
        6,
    )
    .unwrap();
    assert_eq!(a.levels.len(), 7);
    // A bound holds to the last bits: on the arc eq. 12 is an equality.
    let within = |value: f64, bound: f64| value <= bound * (1.0 + 1e-12);
    for (j, row) in a.levels.iter().enumerate() {
        assert_eq!(row.level as usize, j);
        let want = PI / (6.0 * f64::from(1u32 << j));
        assert!(
            (row.max_normal_angle - want).abs() < 1e-12,
            "level {j}: θ = {} against π/(6·2^j) = {want}",
            row.max_normal_angle
        );
        if j == 0 {
            assert_eq!(row.angle_ratio, None);
            continue;
        }
        let ratio = row.angle_ratio.unwrap();
        assert!((ratio - 0.5).abs() < 1e-9, "level {j}: θ ratio {ratio}");
        let before = &a.levels[j - 1];
        let eq12 = row.bounds.eq12_max_normal_angle.unwrap();
        assert!(
            (eq12 - before.max_normal_angle / 2.0).abs() < 1e-15,
            "level {j}"
        );
        assert!(within(row.max_normal_angle, eq12), "level {j}: eq. 12");
        // eq. 13 from the arc's own θ (the straight side's bound is ½).
        let eq13 = row.bounds.eq13_edge_ratio.unwrap();
        let want13 = 0.5 / (before.max_normal_angle / 4.0).cos().powi(3);
        assert!(
            (eq13 - want13).abs() < 1e-15,
            "level {j}: {eq13} vs {want13}"
        );
        assert!(
            within(row.edge_ratio.unwrap(), eq13),
            "level {j}: eq. 13, e ratio {:?} > {eq13}",
            row.edge_ratio
        );
    }
    // The longest edge is the whole chain's: at level 0 the side's 1.2.
    assert_eq!(a.levels[0].max_edge, 1.2);
}

/// M4Pt on the D: the same halving, and eq. 23 holds on every row.
#[test]
fn the_level_table_of_the_d_under_m4pt_keeps_eq23() {
    use pnp_sketch::geom::analysis::analyze;
    let (pnps, corners) = d_shape();
    let a = analyze(
        Polygon::new(&pnps, true).with_corners(&corners),
        Scheme::m4pt(),
        5,
    )
    .unwrap();
    for (j, row) in a.levels.iter().enumerate().skip(1) {
        let want = PI / (6.0 * f64::from(1u32 << j));
        assert!((row.max_normal_angle - want).abs() < 1e-12, "level {j}");
        let eq23 = row.bounds.eq23_edge_ratio.unwrap();
        // At least the straight limit ¾ (eq. 24), and obeyed.
        assert!(eq23 >= 0.75, "level {j}: {eq23}");
        assert!(row.edge_ratio.unwrap() <= eq23, "level {j}");
    }
}

/// A triangle with a corner at each vertex is three straight pieces: no
/// normal turns within a piece, at any level, in MLR and M4Pt; and eq. 12
/// bounds it by 0.
#[test]
fn the_level_table_of_a_triangle_with_corners_has_no_normal_angle() {
    use pnp_sketch::geom::analysis::analyze;
    let (pnps, corners, _) = triangle();
    for scheme in [Scheme::mlr(3), Scheme::m4pt(), Scheme::Ds4pt] {
        let a = analyze(Polygon::new(&pnps, true).with_corners(&corners), scheme, 4).unwrap();
        assert_eq!(a.levels.len(), 5);
        for row in &a.levels {
            assert_eq!(row.max_normal_angle, 0.0, "{scheme} level {}", row.level);
            assert_eq!(row.angle_ratio, None, "{scheme} level {}", row.level);
        }
        // The longest edge of the control triangle: the hypotenuse, 5.
        assert_eq!(a.levels[0].max_edge, 5.0, "{scheme}");
        if let Scheme::Mlr { .. } = scheme {
            for row in &a.levels[1..] {
                assert_eq!(row.bounds.eq12_max_normal_angle, Some(0.0));
                assert_eq!(row.bounds.eq13_edge_ratio, Some(0.5));
            }
        }
    }
}

/// Without corners the table measured in pieces is the one piece, the
/// whole polygon: exactly `analyze`'s rows, open and closed, for schemes
/// with and without bounds.
#[test]
fn a_curve_without_corners_keeps_its_level_table() {
    use pnp_sketch::geom::analysis::{analyze, level_table};
    let (pnps, _) = d_shape();
    for closed in [true, false] {
        for scheme in [Scheme::mlr(3), Scheme::m4pt(), Scheme::L4pt] {
            let want = analyze(Polygon::new(&pnps, closed), scheme, 4).unwrap();
            let mut rows = Vec::new();
            let chain = level_table(Polygon::new(&pnps, closed), scheme, 4, |row, _| {
                rows.push(*row);
            })
            .unwrap();
            assert_eq!(rows, want.levels, "{scheme} closed {closed}");
            assert_eq!(chain.pnps, want.refined, "{scheme} closed {closed}");
        }
    }
}

/// The circle normals of a polygon with corners are each piece's own, as an
/// open polygon: on the D's points the arc's normals come out radial at
/// every point, both corners' arc sides included, and the straight side's
/// −x; refined through the corners, the arc stays on the unit circle to the
/// last bits (the naive end normals, the chord's, bend it by about 2 %).
#[test]
fn circle_normals_with_corners_make_the_d_exact() {
    use pnp_sketch::geom::{NormalsMethod, initial_normals};
    let (shape, _) = d_shape();
    let points: Vec<DVec2> = shape.iter().map(|q| q.p).collect();
    let at = [6, 0];
    let (normals, outs) = initial_normals(&points, true, &at, NormalsMethod::Circle).unwrap();
    // Coming in to (0, 1) along the arc: radial, +y; leaving (0, −1) along
    // it: radial, −y (in the order of `at`).
    assert!((normals[6] - DVec2::Y).length() < 1e-12, "{}", normals[6]);
    assert!((outs[1] - DVec2::NEG_Y).length() < 1e-12, "{}", outs[1]);
    for i in 1..6 {
        assert!((normals[i] - points[i]).length() < 1e-12, "point {i}");
    }
    // The straight side, (0, 1) → (0, 0.2) → (0, −1): the normal of x = 0
    // on the polygon's outside.
    assert!((outs[0] - DVec2::NEG_X).length() < 1e-12, "{}", outs[0]);
    assert!((normals[7] - DVec2::NEG_X).length() < 1e-12);
    assert!((normals[0] - DVec2::NEG_X).length() < 1e-12);
    let pnps: Vec<Pnp> = points
        .iter()
        .zip(&normals)
        .map(|(&p, &n)| Pnp { p, n })
        .collect();
    let with: Vec<Corner> = at
        .iter()
        .zip(&outs)
        .map(|(&index, &out)| Corner { index, out })
        .collect();
    let fine = refine(
        Polygon::new(&pnps, true).with_corners(&with),
        Scheme::mlr(3),
        5,
    )
    .unwrap();
    let arc_end = fine.corners[1].index;
    for q in &fine.pnps[..=arc_end] {
        assert!((q.p.length() - 1.0).abs() < 1e-12, "{}", q.p);
    }
    // The naive ones are each piece's too: a corner side is its end edge's.
    let (naive, naive_outs) = initial_normals(&points, true, &at, NormalsMethod::Naive).unwrap();
    assert_eq!(
        (naive.clone(), naive_outs.clone()),
        naive_normals(&points, true, &at).unwrap()
    );
    // Leaving (0, −1): the outward normal of the edge to point 1.
    let d = points[1] - points[0];
    let edge_normal = DVec2::new(d.y, -d.x).normalize();
    assert!((naive_outs[1] - edge_normal).length() < 1e-12);
}

/// The closed right triangle with a corner at each vertex (the doctest of
/// `refine`'s corners), as pairs and corners.
fn cornered_triangle() -> (Vec<Pnp>, Vec<Corner>) {
    let p = [DVec2::ZERO, DVec2::X, DVec2::Y];
    let edge = |a: DVec2, b: DVec2| {
        let d = b - a;
        DVec2::new(d.y, -d.x)
    };
    let pnps = (0..3)
        .map(|i| Pnp::new(p[i], edge(p[(i + 2) % 3], p[i])).unwrap())
        .collect();
    let corners = (0..3)
        .map(|i| Corner {
            index: i,
            out: edge(p[i], p[(i + 1) % 3]),
        })
        .collect();
    (pnps, corners)
}

#[test]
fn refined_len_counts_the_chain_of_pieces() {
    let (pnps, corners) = cornered_triangle();
    let polygon = Polygon::new(&pnps, true).with_corners(&corners);
    // Three open pieces of two pairs; an open level maps n to 2n − 1, so
    // after 3 levels each has 2³ + 1 = 9 pairs, and the three shared
    // corners count once: 27 − 3 = 24.
    assert_eq!(refined_len(polygon, Scheme::m4pt(), 3), 24);
    assert_eq!(refine(polygon, Scheme::m4pt(), 3).unwrap().pnps.len(), 24);
    // Without the corners, the closed polygon doubles: 3 · 2³ = 24 as well,
    // so check an open one: 3 pairs, one corner at 1, two pieces of two.
    let open = Polygon::new(&pnps, false).with_corners(&corners[1..2]);
    assert_eq!(refined_len(open, Scheme::m4pt(), 2), 5 + 5 - 1);
    assert_eq!(
        refined_len(Polygon::new(&pnps, false), Scheme::m4pt(), 2),
        9
    );
}

#[test]
fn refine_visiting_refuses_corners_before_it_refines() {
    let (pnps, corners) = cornered_triangle();
    let mut visits = 0;
    let got = refine_visiting(
        Polygon::new(&pnps, true).with_corners(&corners),
        Scheme::m4pt(),
        3,
        |_, _, _| visits += 1,
    );
    assert_eq!(got, Err(GeomError::VisitingCorners { count: 3 }));
    assert_eq!(visits, 0);
    // Without corners it visits every level and returns `refine`'s pairs.
    let got = refine_visiting(Polygon::new(&pnps, true), Scheme::m4pt(), 3, |_, _, _| {
        visits += 1;
    })
    .unwrap();
    assert_eq!(visits, 3);
    assert!(got.corners.is_empty());
    assert_eq!(got.pnps.len(), 24);
}
