//! The drawing the editor opens with when no file is given.

use std::f64::consts::PI;

use crate::drawing::{Curve, Drawing};
use crate::geom::{DVec2, Pnp, Scheme, naive_normals};

/// Pairs on the circle of `center` and `radius` from angle `a0` to `a1`
/// (radians, counter-clockwise), `count` of them, both ends excluded.
fn arc(center: DVec2, radius: f64, a0: f64, a1: f64, count: usize) -> Vec<Pnp> {
    (1..=count)
        .map(|k| {
            let a = a0 + (a1 - a0) * k as f64 / (count + 1) as f64;
            let n = DVec2::from_angle(a);
            Pnp {
                p: center + radius * n,
                n,
            }
        })
        .collect()
}

/// A corner where two circles meet, with the normal halfway between theirs.
fn corner(p: DVec2, c0: DVec2, c1: DVec2) -> Pnp {
    let n = ((p - c0).normalize_or_zero() + (p - c1).normalize_or_zero()).normalize_or(DVec2::Y);
    Pnp { p, n }
}

/// A Mickey-Mouse-like head: a head circle and two ears, outward normals,
/// drawn with MLR m = 1 as in the paper's video.
#[must_use]
pub fn mickey() -> Curve {
    let head = DVec2::ZERO;
    let (r_head, r_ear) = (1.0, 0.5);
    let ear_r = DVec2::new(0.9, 0.9);
    let ear_l = DVec2::new(-0.9, 0.9);
    // Where the right ear meets the head.
    let d = ear_r.length();
    let a = (d * d + r_head * r_head - r_ear * r_ear) / (2.0 * d);
    let h = (r_head * r_head - a * a).max(0.0).sqrt();
    let u = ear_r / d;
    let v = u.perp();
    let r_low = a * u - h * v; // lower right corner
    let r_high = a * u + h * v; // upper right corner
    let mirror = |p: DVec2| DVec2::new(-p.x, p.y);
    let (l_high, l_low) = (mirror(r_high), mirror(r_low));
    let ang = |p: DVec2, c: DVec2| (p - c).y.atan2((p - c).x);

    let mut pnps = Vec::new();
    // Bottom of the head, from the left ear round to the right ear.
    pnps.push(corner(l_low, head, ear_l));
    pnps.extend(arc(
        head,
        r_head,
        ang(l_low, head),
        ang(r_low, head) + 2.0 * PI,
        9,
    ));
    pnps.push(corner(r_low, head, ear_r));
    // The right ear, outside.
    let (e0, e1) = (ang(r_low, ear_r), ang(r_high, ear_r));
    pnps.extend(arc(
        ear_r,
        r_ear,
        e0,
        if e1 > e0 { e1 } else { e1 + 2.0 * PI },
        6,
    ));
    pnps.push(corner(r_high, head, ear_r));
    // The top of the head, between the ears.
    pnps.extend(arc(head, r_head, ang(r_high, head), ang(l_high, head), 1));
    pnps.push(corner(l_high, head, ear_l));
    // The left ear.
    let (e0, e1) = (ang(l_high, ear_l), ang(l_low, ear_l));
    pnps.extend(arc(
        ear_l,
        r_ear,
        e0,
        if e1 > e0 { e1 } else { e1 + 2.0 * PI },
        6,
    ));
    let mut curve = Curve::new(true, pnps);
    curve.name = "Mickey head".into();
    curve.scheme = Scheme::mlr(1);
    curve
}

/// A closed polygon with very uneven edges and naive normals (after the
/// paper's Figure 10), drawn with M4Pt.
#[must_use]
pub fn uneven() -> Curve {
    let points: Vec<DVec2> = [
        (0.0, 0.0),
        (2.2, 0.0),
        (2.4, 0.25),
        (2.4, 1.9),
        (2.15, 2.1),
        (1.2, 1.2),
        (0.25, 2.1),
        (0.0, 1.85),
    ]
    .iter()
    .map(|&(x, y)| DVec2::new(x + 1.9, y - 1.05))
    .collect();
    let normals = naive_normals(&points, true, &[])
        .map(|r| r.0)
        .unwrap_or_else(|_| vec![DVec2::Y; points.len()]);
    let pnps = points
        .iter()
        .zip(normals)
        .map(|(&p, n)| Pnp { p, n })
        .collect();
    let mut curve = Curve::new(true, pnps);
    curve.name = "Uneven edges".into();
    curve.scheme = Scheme::m4pt();
    curve
}

/// The start drawing the project ships (`assets/example.json`).
const EXAMPLE_JSON: &str = include_str!("../../assets/example.json");

/// The drawing the editor opens without a file: `assets/example.json`
/// (a Mickey Mouse head with MLR m=1 and the paper's uneven-edges polygon
/// with M4Pt), embedded in the binary. Should it ever fail to load, the
/// drawing built by [`built_in`] stands in.
#[must_use]
pub fn example_drawing() -> Drawing {
    crate::format::from_json_str(EXAMPLE_JSON, "assets/example.json")
        .ok()
        .filter(|d| !d.curves.is_empty() && d.is_finite())
        .unwrap_or_else(built_in)
}

/// The stress drawing of the performance tests and benches: `polygons`
/// closed wobbly loops of `vertices` pairs each, on a grid 30 units apart,
/// MLR m=3 and M4Pt in turn, Auto levels.
#[must_use]
pub fn stress_drawing(polygons: usize, vertices: usize) -> Drawing {
    let cols = (polygons as f64).sqrt().ceil().max(1.0) as usize;
    let curves = (0..polygons)
        .map(|k| {
            let centre = DVec2::new((k % cols) as f64 * 30.0, (k / cols) as f64 * 30.0);
            let pnps = (0..vertices)
                .map(|i| {
                    let t = i as f64 / vertices as f64 * std::f64::consts::TAU;
                    let r = 12.0 + 1.5 * (7.0 * t + k as f64).sin();
                    Pnp {
                        p: centre + r * DVec2::from_angle(t),
                        n: DVec2::from_angle(t),
                    }
                })
                .collect();
            let mut c = Curve::new(true, pnps);
            c.scheme = if k % 2 == 0 {
                Scheme::mlr(3)
            } else {
                Scheme::m4pt()
            };
            c
        })
        .collect();
    Drawing {
        curves,
        ..Drawing::default()
    }
}

/// The built-in example: the Mickey head and the uneven polygon.
#[must_use]
pub fn built_in() -> Drawing {
    let mut head = mickey();
    for q in &mut head.pnps {
        q.p.x -= 1.3;
    }
    Drawing {
        curves: vec![head, uneven()],
        ..Drawing::default()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_example_loads() {
        let d = example_drawing();
        let direct = crate::format::from_json_str(EXAMPLE_JSON, "example").unwrap();
        assert_eq!(d, direct);
        for c in &d.curves {
            assert!(c.refine(false, 3).is_ok(), "{}", c.name);
        }
    }

    #[test]
    fn the_example_is_finite_and_refines() {
        let d = built_in();
        assert!(d.is_finite());
        for c in &d.curves {
            assert!(c.pnps.iter().all(|q| (q.n.length() - 1.0).abs() < 1e-12));
            let r = c.refine(false, 4).unwrap();
            assert!(r.iter().all(Pnp::is_finite));
        }
        // The head's pairs on the head circle keep to it under MLR m=1 away
        // from the corners: its bottom point is at distance 1 from the centre.
        let head = &d.curves[0];
        let centre = DVec2::new(-1.3, 0.0);
        let on_circle = head.pnps[1..10]
            .iter()
            .all(|q| ((q.p - centre).length() - 1.0).abs() < 1e-12);
        assert!(on_circle);
    }
}
