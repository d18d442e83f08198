//! The smoothness verdict of `analyze` (`geom::analysis::smoothness`) on
//! random convex 9-gons with naive normals, levels 4–9: the schemes whose
//! continuity is known get it.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use pnp_sketch::geom::analysis::{Analysis, Continuity, analyze};
use pnp_sketch::geom::{DVec2, Pnp, Polygon, Scheme};
#[path = "common/polygons.rs"]
mod polygons;
use polygons::convex_9gon;

/// The table of levels 0–9 of the closed polygon `control`.
fn table(control: &[Pnp], scheme: Scheme) -> Analysis {
    analyze(Polygon::new(control, true), scheme, 9).unwrap()
}

/// `D_4 … D_9` and `r_5 … r_9`.
fn jumps_and_rates(a: &Analysis) -> (Vec<f64>, Vec<f64>) {
    let d = a.levels[4..]
        .iter()
        .map(|r| r.max_curvature_jump.unwrap())
        .collect();
    let r = a.levels[5..]
        .iter()
        .map(|r| r.curvature_jump_rate.unwrap())
        .collect();
    (d, r)
}

/// The mean rate of the verdict is that of the table's last two rows, and
/// each row's rate is `log2` of its jump's ratio to the row before.
fn check_rates(a: &Analysis) {
    for w in a.levels.windows(2) {
        let (b, d) = (
            w[0].max_curvature_jump.unwrap(),
            w[1].max_curvature_jump.unwrap(),
        );
        let r = w[1].curvature_jump_rate.unwrap();
        assert!((r - (b / d).log2()).abs() < 1e-12);
    }
    let s = a.smoothness.unwrap();
    let mean =
        0.5 * (a.levels[8].curvature_jump_rate.unwrap() + a.levels[9].curvature_jump_rate.unwrap());
    assert_eq!(s.mean_rate, Some(mean));
}

/// Eight random convex 9-gons: the cubic B-spline (LLR m=3) and MLR m=3
/// are G2 with rates near 1 at the last levels; MLR m=2 and Dodgson–Sabin
/// are G1 with rates near 0; MLR and LLR of degree 1 (arcs and the polygon
/// itself) are G0, their jumps doubling.
#[test]
fn the_known_schemes_get_their_continuity() {
    for seed in 0..8 {
        let control = convex_9gon(seed);
        for (scheme, want, lo, hi) in [
            (Scheme::Llr { m: 3 }, Continuity::G2, 0.9, 1.1),
            (Scheme::mlr(3), Continuity::G2, 0.9, 1.1),
            (Scheme::mlr(2), Continuity::G1, -0.1, 0.1),
            (Scheme::Ds4pt, Continuity::G1, -0.1, 0.1),
            (Scheme::mlr(1), Continuity::G0, -1.02, -0.98),
            (Scheme::Llr { m: 1 }, Continuity::G0, -1.02, -0.98),
        ] {
            let a = table(&control, scheme);
            check_rates(&a);
            let s = a.smoothness.unwrap();
            let mean = s.mean_rate.unwrap();
            assert_eq!(s.verdict, want, "seed {seed}, {scheme}: rate {mean}");
            assert!(lo < mean && mean < hi, "seed {seed}, {scheme}: rate {mean}");
        }
    }
}

/// MLR m=2's rates climb towards 0 from below, level by level (its jumps
/// grow ever more slowly): the finite levels' estimate, not yet its limit.
#[test]
fn mlr2_rates_settle_from_below() {
    for seed in 0..8 {
        let (_, r) = jumps_and_rates(&table(&convex_9gon(seed), Scheme::mlr(2)));
        assert!(
            r.windows(2).all(|w| w[0] < w[1] && w[1] <= 0.0),
            "seed {seed}: {r:?}"
        );
    }
}

/// On seed 4's polygon (short edges beside long ones), M4Pt with naive
/// normals makes near-cusps: its jumps grow by more than 1000× over levels
/// 4–9, every rate is negative and the verdict is G0, while its linear twin
/// L4Pt on the same polygon has jumps that shrink and is G1.
#[test]
fn m4pt_growing_jumps_are_visible() {
    let control = convex_9gon(4);
    let m4pt = table(&control, Scheme::m4pt());
    check_rates(&m4pt);
    let (d, r) = jumps_and_rates(&m4pt);
    assert!(d[5] > 1000.0 * d[0], "{d:?}");
    assert!(r.iter().all(|&r| r < -0.5), "{r:?}");
    assert_eq!(m4pt.smoothness.unwrap().verdict, Continuity::G0);
    let l4pt = table(&control, Scheme::L4pt);
    let (d, _) = jumps_and_rates(&l4pt);
    assert!(d[5] < d[0], "{d:?}");
    assert_eq!(l4pt.smoothness.unwrap().verdict, Continuity::G1);
}

/// A circle sampled with its own normals: MLR keeps every level on it, so
/// the jumps are rounding, `D_j = 0`, and the verdict is G2 without a rate.
/// Below two levels there is no verdict.
#[test]
fn constant_curvature_is_g2_without_rate_and_short_tables_have_none() {
    let circle: Vec<Pnp> = (0..7)
        .map(|i| {
            let n = DVec2::from_angle(f64::from(i) * std::f64::consts::TAU / 7.0);
            Pnp::new(3.0 * n + DVec2::new(10.0, -4.0), n).unwrap()
        })
        .collect();
    let a = analyze(Polygon::new(&circle, true), Scheme::mlr(3), 6).unwrap();
    assert!(a.levels.iter().all(|r| r.max_curvature_jump == Some(0.0)));
    assert!(a.levels.iter().all(|r| r.curvature_jump_rate.is_none()));
    let s = a.smoothness.unwrap();
    assert_eq!((s.verdict, s.mean_rate), (Continuity::G2, None));
    let a = analyze(Polygon::new(&convex_9gon(0), true), Scheme::mlr(3), 1).unwrap();
    assert_eq!(a.smoothness, None);
    assert!(a.levels[1].curvature_jump_rate.is_some());
}

/// `analyze` takes the last level's jump from its samples' curvatures: the
/// same value as measuring the refined pairs afresh, open and closed.
#[test]
fn the_last_level_from_the_samples_is_the_fresh_measure() {
    use pnp_sketch::geom::analysis::{curvature_jump_rate, max_curvature_jump};
    let control = convex_9gon(4);
    for closed in [true, false] {
        for scheme in [
            Scheme::mlr(3),
            Scheme::m4pt(),
            Scheme::Ds4pt,
            Scheme::mlr(1),
        ] {
            for levels in [1, 2, 5] {
                let a = analyze(Polygon::new(&control, closed), scheme, levels).unwrap();
                let last = a.levels.last().unwrap();
                let fresh = max_curvature_jump(&a.refined, closed, levels);
                assert_eq!(last.max_curvature_jump, fresh, "{scheme} {closed} {levels}");
                assert!(fresh.is_some());
                let before = a.levels[a.levels.len() - 2].max_curvature_jump;
                assert_eq!(last.curvature_jump_rate, curvature_jump_rate(before, fresh));
            }
        }
    }
}
