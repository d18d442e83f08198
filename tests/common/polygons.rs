//! Test polygons the geometry tests share: random convex 9-gons with their
//! naive normals, as the smoothness verdict and the rival schemes are
//! measured on; pairs sampled unevenly from a circle; a wobbly 9-gon with
//! leaning normals.

#![allow(dead_code, clippy::unwrap_used)]

use std::f64::consts::TAU;

use pnp_sketch::geom::{DVec2, Pnp, naive_normals};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The convex hull of `points`, counter-clockwise (Andrew's monotone chain),
/// collinear points dropped.
pub fn hull(mut points: Vec<DVec2>) -> Vec<DVec2> {
    points.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let mut h: Vec<DVec2> = Vec::new();
    for pass in 0..2 {
        let start = h.len();
        for &p in &points {
            while h.len() >= start + 2 {
                let (a, b) = (h[h.len() - 2], h[h.len() - 1]);
                if (b - a).perp_dot(p - b) > 0.0 {
                    break;
                }
                h.pop();
            }
            h.push(p);
        }
        h.pop();
        if pass == 0 {
            points.reverse();
        }
    }
    h
}

/// A random convex 9-gon in the unit square, counter-clockwise: the convex
/// hull of 40 uniform random points, drawn again until it has 9 vertices;
/// with its naive normals.
pub fn convex_9gon(seed: u64) -> Vec<Pnp> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    loop {
        let cloud: Vec<DVec2> = (0..40)
            .map(|_| DVec2::new(rng.gen_range(0.0..1.0), rng.gen_range(0.0..1.0)))
            .collect();
        let points = hull(cloud);
        if points.len() == 9 {
            let normals = naive_normals(&points, true, &[]).unwrap().0;
            return points
                .iter()
                .zip(normals)
                .map(|(&p, n)| Pnp::new(p, n).unwrap())
                .collect();
        }
    }
}

/// The centre of [`circle_pairs`]' circle.
pub const CENTRE: DVec2 = DVec2::new(10.0, -4.0);
/// The radius of [`circle_pairs`]' circle.
pub const RADIUS: f64 = 3.0;

/// Seven pairs on the circle of centre [`CENTRE`] and radius [`RADIUS`] at
/// uneven angles, with their outward normals.
pub fn circle_pairs() -> Vec<Pnp> {
    [0.0, 0.7, 1.1, 2.3, 3.0, 4.1, 5.2]
        .iter()
        .map(|&t| {
            let n = DVec2::from_angle(t);
            Pnp::new(CENTRE + RADIUS * n, n).unwrap()
        })
        .collect()
}

/// A closed 9-gon of radius 4 ± 0.7 with normals leaning up to 0.2 rad off
/// the radial direction.
pub fn wobbly() -> Vec<Pnp> {
    (0..9)
        .map(|i| {
            let t = f64::from(i) / 9.0 * TAU;
            Pnp::new(
                (4.0 + 0.7 * (3.0 * t).sin()) * DVec2::from_angle(t),
                DVec2::from_angle(t + 0.2 * (2.0 * t).cos()),
            )
            .unwrap()
        })
        .collect()
}
