//! The schemes against independent references (issue #2): LLR m=3 is the
//! uniform cubic B-spline, L4Pt reproduces cubics, MLR/M4Pt converge as the
//! paper's section 3 proves, and the paper's Figure 10 phenomenon on
//! `assets/uneven-edges.json`.

#![allow(clippy::unwrap_used)]

use pnp_sketch::geom::{DVec2, Pnp, Polygon, Scheme, naive_normals, refine};

/// An irregular closed polygon (a hand-drawn blob, edges 0.5 to 4 long).
const BLOB: [[f64; 2]; 11] = [
    [0.0, 0.0],
    [3.0, -0.5],
    [4.2, 0.4],
    [6.5, 0.2],
    [7.0, 2.5],
    [5.5, 4.0],
    [5.9, 5.6],
    [3.1, 6.2],
    [1.5, 4.4],
    [-0.8, 4.1],
    [-1.2, 1.6],
];

fn points(raw: &[[f64; 2]]) -> Vec<DVec2> {
    raw.iter().map(|&[x, y]| DVec2::new(x, y)).collect()
}

/// Pairs with the paper's naive normals.
fn with_naive_normals(points: &[DVec2], closed: bool) -> Vec<Pnp> {
    let normals = naive_normals(points, closed, &[]).unwrap().0;
    points
        .iter()
        .zip(normals)
        .map(|(&p, n)| Pnp { p, n })
        .collect()
}

/// The centred uniform cubic B-spline basis function, support [−2, 2].
fn cubic_basis(x: f64) -> f64 {
    let x = x.abs();
    if x < 1.0 {
        (4.0 - 6.0 * x * x + 3.0 * x * x * x) / 6.0
    } else if x < 2.0 {
        (2.0 - x).powi(3) / 6.0
    } else {
        0.0
    }
}

/// The closed uniform cubic B-spline `C(t) = Σᵢ Pᵢ·B(t − i)`, indices mod n.
fn bspline(control: &[DVec2], t: f64) -> DVec2 {
    let n = control.len() as i64;
    let base = t.floor() as i64;
    (base - 2..=base + 2)
        .map(|i| control[i.rem_euclid(n) as usize] * cubic_basis(t - i as f64))
        .sum()
}

#[test]
fn llr_3_is_the_uniform_cubic_bspline() {
    let control = points(&BLOB);
    let n = control.len();
    // LLR's points ignore the normals; any unit normals do.
    let data: Vec<Pnp> = control.iter().map(|&p| Pnp { p, n: DVec2::Y }).collect();
    for level in 1..=6u32 {
        let fine = refine(Polygon::new(&data, true), Scheme::Llr { m: 3 }, level)
            .unwrap()
            .pnps;
        let scale = f64::from(1u32 << level);
        assert_eq!(fine.len(), n << level);
        let len = fine.len();
        let mut max_control_error: f64 = 0.0;
        for j in 0..len {
            // Each level's two smoothing steps shift the parametrisation by
            // one fine index: refined pair j sits at t = (j + 2^L − 1) / 2^L.
            let t = (j as f64 + scale - 1.0) / scale;
            let on_curve = bspline(&control, t);
            // The B-spline of the refined polygon is the same curve, and its
            // value at a knot is (Q_{j−1} + 4Q_j + Q_{j+1}) / 6.
            let q = |k: usize| fine[k % len].p;
            let limit = (q(j + len - 1) + 4.0 * q(j) + q(j + 1)) / 6.0;
            assert!(
                (limit - on_curve).length() < 1e-12,
                "level {level}, pair {j}: {limit:?} vs {on_curve:?}"
            );
            max_control_error = max_control_error.max((q(j) - on_curve).length());
        }
        // And the control points themselves approach the curve as h².
        assert!(max_control_error < 2.0 / (scale * scale), "level {level}");
    }
}

#[test]
fn l4pt_reproduces_cubic_polynomials() {
    let cubics = [
        [1.0, -2.0, 0.5, 0.25],
        [0.0, 3.0, -1.5, -0.4],
        [-2.0, 0.1, 0.0, 1.0],
    ];
    let h = 0.5;
    let count = 12;
    let x_last = h * (count - 1) as f64;
    for [a, b, c, d] in cubics {
        let cubic = |x: f64| a + x * (b + x * (c + x * d));
        let data: Vec<Pnp> = (0..count)
            .map(|i| {
                let x = h * i as f64;
                Pnp {
                    p: DVec2::new(x, cubic(x)),
                    n: DVec2::Y,
                }
            })
            .collect();
        let size = cubic(x_last).abs().max(cubic(0.0).abs()) + 1.0;
        for level in 1..=6u32 {
            let fine = refine(Polygon::new(&data, false), Scheme::L4pt, level)
                .unwrap()
                .pnps;
            let step = h / f64::from(1u32 << level);
            let mut checked = 0;
            for (j, q) in fine.iter().enumerate() {
                // Linear data is reproduced everywhere (the ghosts are linear).
                assert!((q.p.x - step * j as f64).abs() < 1e-12);
                // Cubic data away from the ghost's influence, which reaches
                // less than 2h into the polygon.
                if q.p.x >= 2.0 * h && q.p.x <= x_last - 2.0 * h {
                    let err = (q.p.y - cubic(q.p.x)).abs();
                    assert!(err < 1e-12 * size, "level {level}, x = {}: {err}", q.p.x);
                    checked += 1;
                }
            }
            assert!(checked > fine.len() / 2);
        }
    }
}

/// The largest edge length and the largest angle between neighbouring normals.
fn edge_and_angle(q: &[Pnp], closed: bool) -> (f64, f64) {
    let pairs = q.windows(2).map(|w| (w[0], w[1]));
    let wrap = closed.then(|| (q[q.len() - 1], q[0]));
    pairs.chain(wrap).fold((0.0, 0.0), |(e, t), (a, b)| {
        (
            f64::max(e, (b.p - a.p).length()),
            f64::max(t, a.n.angle_to(b.n).abs()),
        )
    })
}

#[test]
fn convergence_numerics_on_an_irregular_polygon() {
    let data = with_naive_normals(&points(&BLOB), true);
    let open = with_naive_normals(&points(&BLOB), false);
    for (closed, data) in [(true, &data), (false, &open)] {
        for scheme in [
            Scheme::mlr(1),
            Scheme::mlr(2),
            Scheme::mlr(3),
            Scheme::mlr(4),
            Scheme::m4pt(),
        ] {
            let stats: Vec<(f64, f64)> = (0..=9)
                .map(|level| {
                    edge_and_angle(
                        &refine(Polygon::new(data, closed), scheme, level)
                            .unwrap()
                            .pnps,
                        closed,
                    )
                })
                .collect();
            for (level, w) in stats.windows(2).enumerate() {
                let ((e0, t0), (e1, t1)) = (w[0], w[1]);
                if let Some(m) = scheme.degree() {
                    // Eq. (12): the normals' angle at least halves per level.
                    assert!(
                        t1 <= 0.5 * t0 + 1e-12,
                        "{scheme} level {level}: {t0} → {t1}"
                    );
                    // Eq. (9)/(13): e^{j+1} ≤ ½·sec(θ^j/4)^m·e^j.
                    let eta = 0.5 / (t0 / 4.0).cos().powi(m as i32);
                    assert!(e1 <= eta * e0 * (1.0 + 1e-12), "{scheme} level {level}");
                }
            }
            // The edge ratio tends to ½, the deviation shrinking as the
            // normals straighten: the last ratios are within 1% of ½ and
            // closer to it than the first.
            let ratios: Vec<f64> = stats.windows(2).map(|w| w[1].0 / w[0].0).collect();
            let last = ratios[ratios.len() - 1];
            assert!(
                (last - 0.5).abs() < 0.005,
                "{scheme} closed={closed}: {ratios:?}"
            );
            assert!(
                (last - 0.5).abs() <= (ratios[0] - 0.5).abs(),
                "{scheme}: {ratios:?}"
            );
            // The normals' angle halves in the limit too (also for M4Pt).
            let (t_prev, t_last) = (stats[8].1, stats[9].1);
            assert!(
                (t_last / t_prev - 0.5).abs() < 0.01,
                "{scheme}: {t_prev} → {t_last}"
            );
        }
    }
}

/// `(b − a) × (c − a)`.
fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

/// Whether segments `ab` and `cd` cross at a point inside both.
fn segments_cross(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    orient(a, b, c) * orient(a, b, d) < 0.0 && orient(c, d, a) * orient(c, d, b) < 0.0
}

/// Whether the polyline (closed: polygon) crosses itself, checking every pair
/// of non-adjacent segments.
fn self_intersects(pts: &[DVec2], closed: bool) -> bool {
    let n = pts.len();
    let segments = if closed { n } else { n - 1 };
    let seg = |i: usize| (pts[i], pts[(i + 1) % n]);
    (0..segments).any(|i| {
        (i + 2..segments).any(|j| {
            let adjacent = closed && i == 0 && j == segments - 1;
            let ((a, b), (c, d)) = (seg(i), seg(j));
            !adjacent && segments_cross(a, b, c, d)
        })
    })
}

#[test]
fn self_intersection_check_works() {
    let square = points(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
    assert!(!self_intersects(&square, true));
    let bow_tie = points(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]);
    assert!(self_intersects(&bow_tie, true));
    // Open, the closing edge is gone, but the first and third edges cross.
    assert!(self_intersects(&bow_tie, false));
    let zigzag = points(&[[0.0, 0.0], [1.0, 1.0], [2.0, 0.0], [3.0, 1.0]]);
    assert!(!self_intersects(&zigzag, false));
}

/// The asset, read with serde_json directly: (closed, points).
fn uneven_edges() -> (bool, Vec<DVec2>) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/uneven-edges.json");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    assert_eq!(doc["version"], 1);
    let curve = &doc["curves"][0];
    assert!(
        curve.get("normals").is_none(),
        "the figure uses naive normals"
    );
    let closed = curve["closed"].as_bool().unwrap();
    let pts = curve["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| DVec2::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect();
    (closed, pts)
}

#[test]
fn figure_10_l4pt_self_intersects_where_m4pt_does_not() {
    let (closed, pts) = uneven_edges();
    // The polygon is simple and its edges are very uneven.
    assert!(!self_intersects(&pts, closed));
    let lengths: Vec<f64> = (0..pts.len())
        .map(|i| (pts[(i + 1) % pts.len()] - pts[i]).length())
        .collect();
    let (short, long) = lengths
        .iter()
        .fold((f64::MAX, 0.0f64), |(s, l), &x| (s.min(x), l.max(x)));
    assert!(long > 20.0 * short, "{lengths:?}");
    let data = with_naive_normals(&pts, closed);
    for level in 3..=7 {
        let curve = |scheme| -> Vec<DVec2> {
            refine(Polygon::new(&data, closed), scheme, level)
                .map(|r| r.pnps)
                .unwrap()
                .iter()
                .map(|q| q.p)
                .collect()
        };
        assert!(
            self_intersects(&curve(Scheme::L4pt), closed),
            "L4Pt, level {level}"
        );
        assert!(
            !self_intersects(&curve(Scheme::m4pt()), closed),
            "M4Pt, level {level}"
        );
    }
}
