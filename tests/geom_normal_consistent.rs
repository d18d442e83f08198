//! The normal-consistent average of Lipovetsky (2022) as MLR's and M4Pt's
//! second average (issue 31): circle reproduction, invariance under turns,
//! moves and scaling, Lipovetsky's claim (the refined normals approach the
//! limit curve's), and one step of each scheme against values worked out by
//! hand from the formula in `geom::normal_consistent_average`'s docs.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use pnp_sketch::geom::analysis::analyze;
use pnp_sketch::geom::{Average, DVec2, GeomError, MAX_M, Pnp, Polygon, Scheme, refine};

#[path = "common/polygons.rs"]
mod polygons;
use polygons::{CENTRE, RADIUS, circle_pairs, convex_9gon, wobbly};

/// MLR at each `m` of its range and M4Pt, with the normal-consistent average.
fn consistent_schemes() -> Vec<Scheme> {
    (1..=MAX_M)
        .map(Scheme::mlr)
        .chain([Scheme::m4pt()])
        .map(|s| s.with_average(Average::NormalConsistent))
        .collect()
}

/// How far a refined normal may be from the exact one at pair `i` of
/// `fine`: 1e-12, plus the conditioning of a normal taken from a chord. The
/// normal-consistent normal is the direction of `B'(½)`, which is made of
/// the chord `p₁ − p₀`; the points carry rounding of `ε|p|`, so a chord of
/// length `e` has its direction only to about `ε|p|/e` (the circle average
/// turns its normals and has no such term). Near an open polygon's ends
/// MLR's edges shrink by `2⁻ᵐ` a level (the repeated end pair), so at
/// level 5 of m = 3 an end edge is `10⁻⁵` of the circle and the term
/// reaches `10⁻¹¹`.
fn normal_tolerance(fine: &[Pnp], i: usize, closed: bool) -> f64 {
    let n = fine.len();
    let edge = |a: usize, b: usize| (fine[a].p - fine[b].p).length();
    let mut shortest = f64::INFINITY;
    if i + 1 < n || closed {
        shortest = shortest.min(edge(i, (i + 1) % n));
    }
    if i > 0 || closed {
        shortest = shortest.min(edge(i, (i + n - 1) % n));
    }
    1e-12 + 16.0 * f64::EPSILON * fine[i].p.length() / shortest
}

/// Pairs sampled from a circle with its normals stay on it with its normals
/// at every level, open and closed: the points to 1e-12, the normals to
/// 1e-12 plus the chord's conditioning ([`normal_tolerance`]; under 1e-12
/// for every closed polygon here). MLR uses `⊙_½` only, where the Bézier
/// meets the arc with its tangent; M4Pt's extrapolations are the circle
/// average's.
#[test]
fn consistent_schemes_reproduce_circles_at_every_level() {
    let data = circle_pairs();
    for scheme in consistent_schemes() {
        for closed in [false, true] {
            for levels in 1..=5 {
                let fine = refine(Polygon::new(&data, closed), scheme, levels)
                    .unwrap()
                    .pnps;
                for (i, q) in fine.iter().enumerate() {
                    let radial = (q.p - CENTRE) / RADIUS;
                    assert!(
                        (radial.length() - 1.0).abs() < 1e-12,
                        "{scheme} closed={closed} level {levels} pair {i}: off by {}",
                        (q.p - CENTRE).length() - RADIUS
                    );
                    let tolerance = normal_tolerance(&fine, i, closed);
                    assert!(
                        (q.n - radial).length() < tolerance,
                        "{scheme} closed={closed} level {levels} pair {i}: normal off by {}",
                        (q.n - radial).length()
                    );
                    if closed {
                        assert!((q.n - radial).length() < 1e-12);
                    }
                }
            }
        }
    }
}

/// Turning the input by 0.83 rad, scaling it by 2.5 and moving it by
/// (3, −2) does the same to the output, the points to 1e-12 of its size,
/// the normals to 1e-12 plus the chord's conditioning
/// ([`normal_tolerance`]), open and closed, at 4 levels; so does flipping
/// every normal (points unchanged, normals flipped).
#[test]
fn consistent_schemes_follow_similarities_of_their_input() {
    let data = wobbly();
    let turn = DVec2::from_angle(0.83);
    let (scale, shift) = (2.5, DVec2::new(3.0, -2.0));
    let moved: Vec<Pnp> = data
        .iter()
        .map(|q| Pnp {
            p: scale * turn.rotate(q.p) + shift,
            n: turn.rotate(q.n),
        })
        .collect();
    let flipped: Vec<Pnp> = data.iter().map(|q| Pnp { p: q.p, n: -q.n }).collect();
    for scheme in consistent_schemes() {
        for closed in [false, true] {
            let a = refine(Polygon::new(&data, closed), scheme, 4).unwrap().pnps;
            let b = refine(Polygon::new(&moved, closed), scheme, 4)
                .unwrap()
                .pnps;
            let f = refine(Polygon::new(&flipped, closed), scheme, 4)
                .unwrap()
                .pnps;
            assert_eq!(a.len(), b.len());
            for (i, ((x, y), z)) in a.iter().zip(&b).zip(&f).enumerate() {
                let want = scale * turn.rotate(x.p) + shift;
                let at = format!("{scheme} closed={closed} pair {i}");
                assert!((y.p - want).length() < 1e-12 * scale * 5.0, "{at}");
                let tolerance = normal_tolerance(&b, i, closed);
                assert!((y.n - turn.rotate(x.n)).length() < tolerance, "{at}");
                assert!((z.p - x.p).length() < 1e-12 * 5.0, "{at}");
                assert!((z.n + x.n).length() < tolerance, "{at}");
            }
        }
    }
}

/// `max |δ|` of `control` (closed) refined by `scheme`, at levels 1 to 8.
fn deviations(control: &[Pnp], scheme: Scheme) -> Vec<f64> {
    (1..=8)
        .map(|levels| {
            analyze(Polygon::new(control, true), scheme, levels)
                .unwrap()
                .summary
                .max_abs_normal_deviation
        })
        .collect()
}

/// The test polygons: Figure 10's and eight random convex 9-gons, all with
/// naive normals.
fn test_polygons() -> Vec<(String, Vec<Pnp>)> {
    let figure10 =
        pnp_sketch::format::load_path(std::path::Path::new("assets/figure10-m4pt.json")).unwrap();
    let mut all = vec![("figure 10".to_owned(), figure10.curves[0].pnps.clone())];
    all.extend((0..8).map(|seed| (format!("9-gon {seed}"), convex_9gon(seed))));
    all
}

/// Lipovetsky's claim, for MLR: with the normal-consistent average the
/// refined normals approach the normals of the refined curve, `max |δ|`
/// shrinking at every level, by a factor of about ½ per level for m = 1 and
/// about 0.27 (2^−1.9) for m = 3 (measured over levels 4–8 on every test
/// polygon); with the circle average it settles at a constant (0.24 to 0.76
/// rad here), the 2016 paper's finding.
#[test]
fn with_the_consistent_average_mlr_normals_approach_the_curves() {
    for (name, control) in test_polygons() {
        for (m, first, late) in [(1, 0.6, 0.45..0.55), (3, 0.4, 0.22..0.33)] {
            let nc = deviations(
                &control,
                Scheme::mlr(m).with_average(Average::NormalConsistent),
            );
            for (l, w) in nc.windows(2).enumerate() {
                assert!(
                    w[1] < first * w[0],
                    "{name} m={m} level {}: {} -> {}",
                    l + 1,
                    w[0],
                    w[1]
                );
            }
            let rate = (nc[7] / nc[3]).powf(0.25);
            assert!(late.contains(&rate), "{name} m={m}: rate {rate} {nc:?}");
            let circle = deviations(&control, Scheme::mlr(m));
            assert!(circle[7] > 0.2, "{name} m={m}: {circle:?}");
            assert!(circle[7] > 0.95 * circle[1], "{name} m={m}: {circle:?}");
            assert!(nc[7] < 1e-2 * circle[7], "{name} m={m}");
        }
    }
}

/// For M4Pt the claim holds where M4Pt itself behaves: on six of the nine
/// test polygons `max |δ|` at level 8 is under a quarter of level 1's
/// (irregularly, about ×0.6 a level), while with the circle average it
/// grows. On Figure 10's polygon and 9-gons 4 and 5 (short edges beside
/// long ones, where M4Pt with naive normals makes loops: its circle-average
/// `max |δ|` ends near π/2 there) it stays large with either average.
#[test]
fn with_the_consistent_average_m4pt_normals_approach_the_curves_where_m4pt_behaves() {
    let m4pt_nc = Scheme::m4pt().with_average(Average::NormalConsistent);
    for (name, control) in test_polygons() {
        let nc = deviations(&control, m4pt_nc);
        let circle = deviations(&control, Scheme::m4pt());
        if ["figure 10", "9-gon 4", "9-gon 5"].contains(&name.as_str()) {
            assert!(circle[7] > 1.4, "{name}: {circle:?}");
            assert!(nc[7] > 0.3, "{name}: {nc:?}");
        } else {
            assert!(nc[7] < 0.25 * nc[0], "{name}: {nc:?}");
            assert!(circle[7] > circle[0], "{name}: {circle:?}");
            assert!(nc[7] < 0.25 * circle[7], "{name}: {nc:?} {circle:?}");
        }
    }
}

/// One MLR m=1 step by hand: the new pair between `a = ((0,0), (0,1))` and
/// `b = ((1,0), (1,0))`. From the formula: `s = +1`, tangents `(1,0)` and
/// `(0,−1)`, `θ = 90°`, `h = 2/(3(1 + √2/2)) = 2(2 − √2)/3`, control points
/// `(0,0), (h,0), (1,h), (1,0)`, so `B(½) = ((4 − √2)/4, (2 − √2)/4)` and
/// `B'(½) ∝ (2 − h, h)`, normal `(−h, 2 − h)/|·|`.
#[test]
fn one_mlr_step_by_hand() {
    let a = Pnp::new(DVec2::ZERO, DVec2::Y).unwrap();
    let b = Pnp::new(DVec2::X, DVec2::X).unwrap();
    let scheme = Scheme::mlr(1).with_average(Average::NormalConsistent);
    let fine = refine(Polygon::new(&[a, b], false), scheme, 1)
        .unwrap()
        .pnps;
    assert_eq!(fine.len(), 3);
    let r2 = 2f64.sqrt();
    let h = 2.0 * (2.0 - r2) / 3.0;
    let p = DVec2::new((4.0 - r2) / 4.0, (2.0 - r2) / 4.0);
    let n = DVec2::new(-h, 2.0 - h) / (h * h + (2.0 - h) * (2.0 - h)).sqrt();
    assert!((fine[1].p - p).length() < 1e-15, "{:?}", fine[1].p);
    assert!((fine[1].n - n).length() < 1e-15, "{:?}", fine[1].n);
    // The circle average puts it elsewhere: on the arc through a and b
    // tangent to their normals' bisector, not on this cubic.
    let circle = refine(Polygon::new(&[a, b], false), Scheme::mlr(1), 1)
        .unwrap()
        .pnps;
    assert!((circle[1].p - p).length() > 1e-3);
}

/// One M4Pt step by hand, built so that its two extrapolated pairs are the
/// pairs of [`one_mlr_step_by_hand`]: `P₁ ⊙_{−⅛} P₀` runs on along the
/// unit circle about `(0, −1)` through `P₀` (at 225°) and `P₁` (at 105°),
/// radial normals, by an eighth of their 120° arc, to `L = ((0,0), (0,1))`;
/// `P₂ ⊙_{−⅛} P₃` runs on along the unit circle about the origin through
/// `P₂` (at 15°) and `P₃` (at 135°) to `R = ((1,0), (1,0))`. The new pair
/// between `P₁` and `P₂` is then `L ⊙_½ R`, worked out there:
/// `((4 − √2)/4, (2 − √2)/4)` with normal `(−h, 2 − h)/|·|`,
/// `h = 2(2 − √2)/3`.
#[test]
fn one_m4pt_step_by_hand() {
    let on = |centre: DVec2, degrees: f64| {
        let n = DVec2::from_angle(degrees.to_radians());
        Pnp::new(centre + n, n).unwrap()
    };
    let below = DVec2::new(0.0, -1.0);
    let data = [
        on(below, 225.0),
        on(below, 105.0),
        on(DVec2::ZERO, 15.0),
        on(DVec2::ZERO, 135.0),
    ];
    let scheme = Scheme::m4pt().with_average(Average::NormalConsistent);
    let fine = refine(Polygon::new(&data, false), scheme, 1).unwrap().pnps;
    assert_eq!(fine.len(), 7);
    let r2 = 2f64.sqrt();
    let h = 2.0 * (2.0 - r2) / 3.0;
    let want = DVec2::new((4.0 - r2) / 4.0, (2.0 - r2) / 4.0);
    let n = DVec2::new(-h, 2.0 - h) / (h * h + (2.0 - h) * (2.0 - h)).sqrt();
    assert!(
        (fine[3].p - want).length() < 1e-14,
        "{:?} {want:?}",
        fine[3].p
    );
    assert!((fine[3].n - n).length() < 1e-14, "{:?}", fine[3].n);
    // The circle average's new pair is another.
    let circle = refine(Polygon::new(&data, false), Scheme::m4pt(), 1)
        .unwrap()
        .pnps;
    assert!((circle[3].p - want).length() > 1e-3);
}

/// An undefined average during refinement is an error naming the level, the
/// step and the edge, never a guess: for MLR an edge whose normals both
/// point along it, for M4Pt (whose `⊙_½` reads extrapolated pairs) an edge
/// with opposite normals, which its circle-average extrapolation refuses.
#[test]
fn an_undefined_average_names_its_edge() {
    let along = [
        Pnp::new(DVec2::ZERO, DVec2::Y).unwrap(),
        Pnp::new(DVec2::X, DVec2::X).unwrap(),
        Pnp::new(DVec2::new(2.0, 0.0), DVec2::X).unwrap(),
        Pnp::new(DVec2::new(3.0, 1.0), DVec2::Y).unwrap(),
    ];
    let mut opposite = wobbly();
    opposite[5].n = -opposite[4].n;
    for scheme in consistent_schemes() {
        let (data, want) = if scheme.degree().is_some() {
            (&along[..], 1)
        } else {
            (&opposite[..], 3)
        };
        let got = refine(Polygon::new(data, false), scheme, 1).map(|r| r.pnps);
        assert!(
            matches!(
                got,
                Err(GeomError::RefineNormalConsistent { level: 1, step: 0, index }) if index == want
            ),
            "{scheme}: {got:?}"
        );
    }
}
