//! Fair normals (issue 28): the exact cases, the energy below the naive
//! normals', the guarantees, and which normals may move.

#![allow(clippy::unwrap_used)]

use std::path::Path;

use pnp_sketch::format;
use pnp_sketch::geom::{
    Corner, DVec2, FairEnergy, FairError, FairOptions, Pnp, Polygon, Scheme, analysis,
    fair_normals, naive_normals,
};

fn with_naive(points: &[DVec2], closed: bool) -> Vec<Pnp> {
    let (n, _) = naive_normals(points, closed, &[]).unwrap();
    points.iter().zip(&n).map(|(&p, &n)| Pnp { p, n }).collect()
}

fn figure10(name: &str) -> (Vec<DVec2>, bool) {
    let drawing = format::load_path(&Path::new("assets").join(name)).unwrap();
    let c = &drawing.curves[0];
    (c.pnps.iter().map(|q| q.p).collect(), c.closed)
}

/// A deterministic generator (an LCG) for the random 9-gons.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Nine points at uniformly random angles (sorted, so short and long edges
/// mix) around a wobbly ellipse (semi-axes 10 and 6, radius wobbling by
/// ±30 %), counter-clockwise; angles at least 0.05 rad apart.
fn nine_gon(seed: u64) -> Vec<DVec2> {
    let mut rng = Lcg(seed);
    let mut angles: Vec<f64> = (0..9).map(|_| rng.next() * std::f64::consts::TAU).collect();
    angles.sort_by(f64::total_cmp);
    for k in 1..9 {
        angles[k] = angles[k].max(angles[k - 1] + 0.05);
    }
    angles
        .iter()
        .map(|&a| {
            let wobble = 1.0 + 0.3 * (2.0 * rng.next() - 1.0);
            DVec2::new(10.0 * a.cos(), 6.0 * a.sin()) * wobble
        })
        .collect()
}

fn summary(pnps: &[Pnp], closed: bool, scheme: Scheme, levels: u32) -> analysis::Summary {
    analysis::analyze(Polygon::new(pnps, closed), scheme, levels)
        .unwrap()
        .summary
}

fn with_normals(pnps: &[Pnp], normals: &[DVec2]) -> Vec<Pnp> {
    pnps.iter()
        .zip(normals)
        .map(|(q, &n)| Pnp { p: q.p, n })
        .collect()
}

#[test]
fn points_on_a_circle_get_the_circles_normals() {
    let centre = DVec2::new(-4.0, 7.0);
    let angles = [0.0f64, 0.2, 1.1, 1.5, 2.6, 3.0, 4.1, 5.6];
    let pts: Vec<DVec2> = angles
        .iter()
        .map(|&a| centre + 5.0 * DVec2::from_angle(a))
        .collect();
    // Closed only: open, the circle is farther from the polygon than the
    // distance guarantee allows (see `fair_normals`).
    for closed in [true] {
        let pnps = with_naive(&pts, closed);
        for scheme in [Scheme::m4pt(), Scheme::mlr(3), Scheme::Conic] {
            let fair =
                fair_normals(Polygon::new(&pnps, closed), &FairOptions::new(scheme, 5)).unwrap();
            for (p, n) in pts.iter().zip(&fair.normals) {
                let radial = (*p - centre) / 5.0;
                assert!(
                    (*n - radial).length() < 1e-9,
                    "{scheme:?} closed={closed}: {n:?} against {radial:?}"
                );
            }
        }
    }
}

#[test]
fn points_on_a_line_keep_the_lines_normal() {
    let pts: Vec<DVec2> = [0.0, 0.5, 2.0, 2.2, 5.0]
        .iter()
        .map(|&t| DVec2::new(1.0, 2.0) + t * DVec2::new(3.0, 4.0))
        .collect();
    let pnps = with_naive(&pts, false);
    let fair = fair_normals(
        Polygon::new(&pnps, false),
        &FairOptions::new(Scheme::m4pt(), 5),
    )
    .unwrap();
    // (3, 4) turned clockwise and normalised.
    for n in &fair.normals {
        assert!((*n - DVec2::new(0.8, -0.6)).length() < 1e-15, "{n:?}");
    }
}

/// The polygons of the energy and guarantee tests: Figure 10's two and
/// five random 9-gons.
fn cases() -> Vec<(String, Vec<DVec2>, bool)> {
    let mut out = Vec::new();
    for name in ["figure10-m4pt.json", "figure10-uneven-edges.json"] {
        let (pts, closed) = figure10(name);
        out.push((name.to_string(), pts, closed));
    }
    for seed in 1..=5 {
        out.push((format!("9-gon {seed}"), nine_gon(seed), true));
    }
    out
}

#[test]
fn bending_energy_is_below_the_naive_ones_and_the_guarantees_hold() {
    for (name, pts, closed) in cases() {
        let pnps = with_naive(&pts, closed);
        for scheme in [Scheme::m4pt(), Scheme::mlr(3)] {
            let levels = 6;
            let fair = fair_normals(
                Polygon::new(&pnps, closed),
                &FairOptions::new(scheme, levels),
            )
            .unwrap();
            let naive = summary(&pnps, closed, scheme, levels);
            let ours = summary(&with_normals(&pnps, &fair.normals), closed, scheme, levels);
            assert!(
                ours.bending_energy < naive.bending_energy,
                "{name} {scheme:?}: {} against naive {}",
                ours.bending_energy,
                naive.bending_energy
            );
            assert!(
                ours.self_intersections <= naive.self_intersections,
                "{name} {scheme:?}: {} crossings against {}",
                ours.self_intersections,
                naive.self_intersections
            );
            assert!(
                ours.distance_to_polygon <= 1.25 * naive.distance_to_polygon,
                "{name} {scheme:?}: distance {} against naive {}",
                ours.distance_to_polygon,
                naive.distance_to_polygon
            );
        }
    }
}

#[test]
fn a_polygon_whose_free_optimum_loops_gets_no_new_crossing() {
    // 9-gons whose energy alone loops (chosen so: with the crossing
    // constraint switched off, 44 and 49 go from no crossing to 2 and 1, and
    // 47 from 1 to 5; short edges at sharp turns, the Figure 10 pattern).
    for seed in [44, 47, 49] {
        let pts = nine_gon(seed);
        let pnps = with_naive(&pts, true);
        let naive = summary(&pnps, true, Scheme::m4pt(), 6);
        for energy in [FairEnergy::Spread, FairEnergy::Bending] {
            let options = FairOptions {
                energy,
                ..FairOptions::new(Scheme::m4pt(), 6)
            };
            let fair = fair_normals(Polygon::new(&pnps, true), &options).unwrap();
            let ours = summary(&with_normals(&pnps, &fair.normals), true, Scheme::m4pt(), 6);
            assert!(
                ours.self_intersections <= naive.self_intersections,
                "9-gon {seed} {energy:?}: {} crossings against naive {}",
                ours.self_intersections,
                naive.self_intersections
            );
            assert!(ours.distance_to_polygon <= 1.25 * naive.distance_to_polygon);
        }
    }
}

#[test]
fn only_the_free_normals_move_and_corners_stay() {
    let pts = nine_gon(3);
    let mut pnps = with_naive(&pts, true);
    // Given normals turned off the naive ones, so that a kept one is seen.
    for (k, q) in pnps.iter_mut().enumerate() {
        q.n = DVec2::from_angle(q.n.to_angle() + 0.01 * k as f64);
    }
    let corners = [Corner {
        index: 5,
        out: DVec2::from_angle(pnps[5].n.to_angle() + 0.7),
    }];
    let polygon = Polygon::new(&pnps, true).with_corners(&corners);
    let options = FairOptions {
        free: Some(vec![1, 2, 5]),
        ..FairOptions::new(Scheme::m4pt(), 5)
    };
    let fair = fair_normals(polygon, &options).unwrap();
    for (i, (q, n)) in pnps.iter().zip(&fair.normals).enumerate() {
        if i == 1 || i == 2 {
            assert_ne!(q.n, *n, "free normal {i} did not move");
        } else {
            // Bit for bit, the corner's incoming normal (5) included.
            assert_eq!(q.n, *n, "normal {i} moved");
        }
    }
    assert_eq!(
        fair_normals(
            polygon,
            &FairOptions {
                free: Some(vec![9]),
                ..options
            }
        ),
        Err(FairError::FreeOutOfRange { index: 9, len: 9 })
    );
}

/// The report's table: `cargo test --test geom_fair table -- --ignored
/// --nocapture`.
#[test]
#[ignore = "prints the measurement table"]
fn table() {
    let mut ratios = Vec::new();
    let mut below_twin = 0;
    let mut all: Vec<(String, Vec<DVec2>, bool)> = cases();
    for seed in 6..=20 {
        all.push((format!("9-gon {seed}"), nine_gon(seed), true));
    }
    println!(
        "| polygon | energy | naive | fair | L4Pt | crossings n/f/L | distance ratio | MLR3 naive → fair | evals |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for (name, pts, closed) in &all {
        let pnps = with_naive(pts, *closed);
        for energy in [
            FairEnergy::Spread,
            FairEnergy::Bending,
            FairEnergy::Variation,
        ] {
            let options = FairOptions {
                energy,
                ..FairOptions::new(Scheme::m4pt(), 6)
            };
            let fair = fair_normals(Polygon::new(&pnps, *closed), &options).unwrap();
            let naive = summary(&pnps, *closed, Scheme::m4pt(), 6);
            let ours = summary(
                &with_normals(&pnps, &fair.normals),
                *closed,
                Scheme::m4pt(),
                6,
            );
            let twin = summary(&pnps, *closed, Scheme::L4pt, 6);
            let mlr_options = FairOptions {
                energy,
                ..FairOptions::new(Scheme::mlr(3), 6)
            };
            let mlr = fair_normals(Polygon::new(&pnps, *closed), &mlr_options).unwrap();
            println!(
                "| {name} | {energy:?} | {:.1} | {:.1} | {:.1} | {}/{}/{} | {:.2} | {:.2} → {:.2} | {} |",
                naive.bending_energy,
                ours.bending_energy,
                twin.bending_energy,
                naive.self_intersections,
                ours.self_intersections,
                twin.self_intersections,
                ours.distance_to_polygon / naive.distance_to_polygon,
                mlr.bending_reference,
                mlr.bending,
                fair.evaluations,
            );
            if energy == FairEnergy::Spread {
                ratios.push(ours.bending_energy / naive.bending_energy);
                if ours.bending_energy < twin.bending_energy {
                    below_twin += 1;
                }
            }
        }
    }
    ratios.sort_by(f64::total_cmp);
    println!(
        "Spread: median fair/naive {:.3}, below L4Pt on {below_twin} of {}",
        ratios[ratios.len() / 2],
        ratios.len()
    );
}

/// Prints Figure 10's fair normals (M4Pt, level 6) for
/// `assets/figure10-fair.json`: `cargo test --test geom_fair
/// figure10_fair_normals -- --ignored --nocapture`.
#[test]
#[ignore = "prints the gallery asset's normals"]
fn figure10_fair_normals() {
    let (pts, closed) = figure10("figure10-m4pt.json");
    let pnps = with_naive(&pts, closed);
    let fair = fair_normals(
        Polygon::new(&pnps, closed),
        &FairOptions::new(Scheme::m4pt(), 6),
    )
    .unwrap();
    let list: Vec<[f64; 2]> = fair.normals.iter().map(|n| [n.x, n.y]).collect();
    println!("NORMALS {}", serde_json::to_string(&list).unwrap());
}
