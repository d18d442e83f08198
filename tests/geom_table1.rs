//! The paper's Table 1 (section 2.3): the arc `P₀ ⊙ P₁₀₀` against the
//! least-squares circle, for three analytic curves on two intervals each.
//!
//! For each row the curve `Γ` is sampled at 101 equally spaced parameters
//! `t₀ … t₁₀₀`, with unit normals at `t₀` and `t₁₀₀`. Then
//!
//! * `ρᵢ = dist(Γ(tᵢ), c_opt)`, the distance to the least-squares circle
//!   (minimising the sum of squared geometric distances `(|xᵢ − c| − r)²`,
//!   fitted here by Gauss–Newton from an algebraic start);
//! * `ϱᵢ = dist(Γ(tᵢ), a_Γ)`, the distance to the nearest point of the arc
//!   `a_Γ = {P₀ ⊙_ω P₁₀₀ : ω ∈ [0, 1]}` (the arc itself, not its full circle:
//!   beyond its ends the nearest point is an end point).
//!
//! All 12 ϱ numbers (the arc, which is what this crate computes) and 9 of the
//! 12 ρ numbers agree with the print after rounding to 5 decimals. The other
//! three are ρ of the two cubic rows (max ρ of both, mean ρ of the first):
//! there our least-squares circle is the converged minimum (checked in
//! `table_1_fits_are_converged_minima`: the objective's gradient is below
//! 10⁻¹⁰, 16 far starts converge to the same circle, and every circle on a
//! grid around it is worse), and it differs from the printed values by 1–2 units in the fifth
//! decimal, the size a least-squares solver stopped at a loose tolerance
//! leaves on these two badly fitting rows (objective 34.4 and 1.17, against
//! ≤ 0.61 on the other rows). Those three are checked to 2.5·10⁻⁵ and listed
//! by name in [`LOOSE`]; every other number must round to the print exactly.

#![allow(clippy::unwrap_used)]

use std::f64::consts::PI;

use pnp_sketch::geom::{DVec2, Pnp, circle_average};

/// A curve `t ↦ (Γ(t), Γ'(t))`.
type Curve = fn(f64) -> (DVec2, DVec2);

fn ellipse(t: f64) -> (DVec2, DVec2) {
    (
        DVec2::new(2.0 * t.cos(), t.sin()),
        DVec2::new(-2.0 * t.sin(), t.cos()),
    )
}

fn spiral(t: f64) -> (DVec2, DVec2) {
    let (s, c) = t.sin_cos();
    (DVec2::new(t * c, t * s), DVec2::new(c - t * s, s + t * c))
}

fn cubic(t: f64) -> (DVec2, DVec2) {
    (
        DVec2::new(t * t * t - 3.0 * t, t * t - 1.0),
        DVec2::new(3.0 * t * t - 3.0, 2.0 * t),
    )
}

/// Solves the 3×3 system `a·x = b` by Gaussian elimination with partial pivoting.
fn solve3(mut a: [[f64; 3]; 3], mut b: [f64; 3]) -> [f64; 3] {
    for col in 0..3 {
        let pivot = (col..3)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap();
        a.swap(col, pivot);
        b.swap(col, pivot);
        assert!(a[col][col].abs() > 1e-300, "singular system");
        for row in col + 1..3 {
            let f = a[row][col] / a[col][col];
            let pivot_row = a[col];
            for (x, p) in a[row][col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= f * p;
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; 3];
    for row in (0..3).rev() {
        let s: f64 = (row + 1..3).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - s) / a[row][row];
    }
    x
}

/// The geometric least-squares circle `(centre, radius)` of `points`.
fn fit_circle(points: &[DVec2]) -> (DVec2, f64) {
    // Algebraic start (Kåsa): x² + y² + D·x + E·y + F = 0 in least squares.
    let mut ata = [[0.0; 3]; 3];
    let mut atb = [0.0; 3];
    for p in points {
        let row = [p.x, p.y, 1.0];
        let rhs = -(p.x * p.x + p.y * p.y);
        for i in 0..3 {
            for j in 0..3 {
                ata[i][j] += row[i] * row[j];
            }
            atb[i] += row[i] * rhs;
        }
    }
    let [d, e, f] = solve3(ata, atb);
    let c = DVec2::new(-d / 2.0, -e / 2.0);
    let r = (c.length_squared() - f).sqrt();
    gauss_newton(points, c, r)
}

/// Gauss–Newton on the residuals `|xᵢ − c| − r`, from the circle `(c, r)`.
fn gauss_newton(points: &[DVec2], mut c: DVec2, mut r: f64) -> (DVec2, f64) {
    for _ in 0..200 {
        let mut jtj = [[0.0; 3]; 3];
        let mut jtr = [0.0; 3];
        for p in points {
            let v = *p - c;
            let dist = v.length();
            let res = dist - r;
            let row = [-v.x / dist, -v.y / dist, -1.0];
            for i in 0..3 {
                for j in 0..3 {
                    jtj[i][j] += row[i] * row[j];
                }
                jtr[i] += row[i] * res;
            }
        }
        let [dx, dy, dr] = solve3(jtj, jtr.map(|v| -v));
        c += DVec2::new(dx, dy);
        r += dr;
        if dx.abs().max(dy.abs()).max(dr.abs()) < 1e-15 * (1.0 + r) {
            break;
        }
    }
    (c, r)
}

/// The gradient `(∂F/∂cₓ, ∂F/∂c_y, ∂F/∂r)` of `F(c, r) = Σ (|xᵢ − c| − r)²`.
fn gradient(points: &[DVec2], c: DVec2, r: f64) -> [f64; 3] {
    let mut g = [0.0; 3];
    for p in points {
        let v = *p - c;
        let dist = v.length();
        let res = dist - r;
        g[0] -= 2.0 * res * v.x / dist;
        g[1] -= 2.0 * res * v.y / dist;
        g[2] -= 2.0 * res;
    }
    g
}

/// The centre of the circle through three points.
fn circumcentre(a: DVec2, b: DVec2, c: DVec2) -> DVec2 {
    let (b, c) = (b - a, c - a);
    let d = 2.0 * b.perp_dot(c);
    let (bb, cc) = (b.length_squared(), c.length_squared());
    a + DVec2::new(c.y * bb - b.y * cc, b.x * cc - c.x * bb) / d
}

/// The arc `a_Γ` from `P₀ ⊙_0 P₁` to `P₀ ⊙_1 P₁`, as centre, radius, start
/// angle and signed sweep.
struct Arc {
    centre: DVec2,
    radius: f64,
    start: f64,
    sweep: f64,
    ends: [DVec2; 2],
}

impl Arc {
    fn of(a: Pnp, b: Pnp) -> Self {
        let at = |w: f64| circle_average(a, b, w).unwrap().p;
        let (p0, mid, p1) = (at(0.0), at(0.5), at(1.0));
        let centre = circumcentre(p0, mid, p1);
        let radius = (p0 - centre).length();
        // The circle average really runs along this circle, through `mid`.
        for w in [0.1, 0.25, 0.75, 0.9] {
            let q = at(w);
            assert!(((q - centre).length() - radius).abs() < 1e-12 * radius);
        }
        let angle = |p: DVec2| (p - centre).to_angle();
        let start = angle(p0);
        // Signed sweeps from p0 to mid and on to p1, each below π in size.
        let wrap = |x: f64| (x + PI).rem_euclid(2.0 * PI) - PI;
        let sweep = wrap(angle(mid) - start) + wrap(angle(p1) - angle(mid));
        Self {
            centre,
            radius,
            start,
            sweep,
            ends: [p0, p1],
        }
    }

    /// The distance from `x` to the nearest point of the arc.
    fn dist(&self, x: DVec2) -> f64 {
        let v = x - self.centre;
        // Angle of x from the start, measured in the sweep's direction.
        let phi = (v.to_angle() - self.start) * self.sweep.signum();
        let phi = phi.rem_euclid(2.0 * PI);
        if phi <= self.sweep.abs() {
            (v.length() - self.radius).abs()
        } else {
            (x - self.ends[0]).length().min((x - self.ends[1]).length())
        }
    }
}

struct Row {
    curve: Curve,
    t0: f64,
    t100: f64,
    /// max ρ, max ϱ, mean ρ, mean ϱ as printed.
    printed: [f64; 4],
}

fn measure(row: &Row) -> [f64; 4] {
    let h = (row.t100 - row.t0) / 100.0;
    let samples: Vec<DVec2> = (0..=100)
        .map(|i| (row.curve)(row.t0 + i as f64 * h).0)
        .collect();
    let pair = |t: f64| {
        let (p, d) = (row.curve)(t);
        Pnp::new(p, DVec2::new(d.y, -d.x)).unwrap()
    };
    let arc = Arc::of(pair(row.t0), pair(row.t100));
    let (c, r) = fit_circle(&samples);
    let rho: Vec<f64> = samples
        .iter()
        .map(|x| ((*x - c).length() - r).abs())
        .collect();
    let varrho: Vec<f64> = samples.iter().map(|x| arc.dist(*x)).collect();
    let max = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    [max(&rho), max(&varrho), mean(&rho), mean(&varrho)]
}

/// (row, column) of the three ρ entries the paper's own fit left slightly
/// short of the least-squares minimum; columns are max ρ, max ϱ, mean ρ, mean ϱ.
const LOOSE: [(usize, usize); 3] = [(4, 0), (4, 2), (5, 0)];

#[test]
fn table_1_all_24_numbers() {
    let rows = [
        Row {
            curve: ellipse,
            t0: 5.0 / 8.0 * PI,
            t100: PI,
            printed: [0.04145, 0.05984, 0.01315, 0.02909],
        },
        Row {
            curve: ellipse,
            t0: 12.0 / 16.0 * PI,
            t100: 15.0 / 16.0 * PI,
            printed: [0.00580, 0.00710, 0.00193, 0.00377],
        },
        Row {
            curve: spiral,
            t0: 10.0 / 8.0 * PI,
            t100: 17.0 / 8.0 * PI,
            printed: [0.20098, 0.28437, 0.06613, 0.14787],
        },
        Row {
            curve: spiral,
            t0: 24.0 / 16.0 * PI,
            t100: 31.0 / 16.0 * PI,
            printed: [0.02337, 0.02643, 0.00794, 0.01530],
        },
        Row {
            curve: cubic,
            t0: 0.0,
            t100: 6.0 / 8.0 * PI,
            printed: [1.46814, 1.97726, 0.49597, 1.02364],
        },
        Row {
            curve: cubic,
            t0: 3.0 / 16.0 * PI,
            t100: 9.0 / 16.0 * PI,
            printed: [0.25617, 0.32838, 0.09297, 0.17556],
        },
    ];
    let mut failures = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        let got = measure(row);
        eprintln!("row {i}: {got:.7?}");
        for (k, (&g, &p)) in got.iter().zip(&row.printed).enumerate() {
            let ok = if LOOSE.contains(&(i, k)) {
                (g - p).abs() <= 2.5e-5
            } else {
                // Agree after rounding to 5 decimals.
                (g * 1e5).round() == (p * 1e5).round()
            };
            if !ok {
                failures.push(format!(
                    "row {i} column {k}: computed {g:.7}, printed {p:.5}"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn circle_fit_recovers_a_circle() {
    let pts: Vec<DVec2> = (0..30)
        .map(|i| DVec2::new(3.0, -1.0) + 2.5 * DVec2::from_angle(0.1 * i as f64))
        .collect();
    let (c, r) = fit_circle(&pts);
    assert!((c - DVec2::new(3.0, -1.0)).length() < 1e-10);
    assert!((r - 2.5).abs() < 1e-10);
}

#[test]
fn arc_distance_clamps_to_the_ends() {
    // The upper unit half circle, from (1,0) to (−1,0).
    let a = Pnp::new(DVec2::X, DVec2::X).unwrap();
    let b = Pnp::new(-DVec2::X, -DVec2::X).unwrap();
    // Normals are opposite (θ = π): use a quarter instead, (1,0) → (0,1).
    assert!(circle_average(a, b, 0.5).is_err());
    let b = Pnp::new(DVec2::Y, DVec2::Y).unwrap();
    let arc = Arc::of(a, b);
    assert!((arc.dist(DVec2::new(2.0, 2.0)) - (8f64.sqrt() - 1.0)).abs() < 1e-12);
    // Below the start: nearest is the end point (1, 0).
    assert!((arc.dist(DVec2::new(0.0, -1.0)) - 2f64.sqrt()).abs() < 1e-12);
    assert!((arc.dist(DVec2::ZERO) - 1.0).abs() < 1e-12);
}

#[test]
fn table_1_fits_are_converged_minima() {
    // For every row: the gradient of the objective vanishes at the fitted
    // circle, Gauss–Newton from 16 far starts finds the same circle, and the
    // fit beats every circle on a grid around it (centre within ±radius,
    // radius re-optimised), so it is no saddle or early stop.
    let rows: [(Curve, f64, f64); 6] = [
        (ellipse, 5.0 / 8.0 * PI, PI),
        (ellipse, 12.0 / 16.0 * PI, 15.0 / 16.0 * PI),
        (spiral, 10.0 / 8.0 * PI, 17.0 / 8.0 * PI),
        (spiral, 24.0 / 16.0 * PI, 31.0 / 16.0 * PI),
        (cubic, 0.0, 6.0 / 8.0 * PI),
        (cubic, 3.0 / 16.0 * PI, 9.0 / 16.0 * PI),
    ];
    for (k, (curve, t0, t1)) in rows.into_iter().enumerate() {
        let h = (t1 - t0) / 100.0;
        let pts: Vec<DVec2> = (0..=100).map(|i| curve(t0 + i as f64 * h).0).collect();
        let objective =
            |c: DVec2, r: f64| -> f64 { pts.iter().map(|x| ((*x - c).length() - r).powi(2)).sum() };
        let best_radius = |c: DVec2| pts.iter().map(|x| (*x - c).length()).sum::<f64>() / 101.0;
        let (c, r) = fit_circle(&pts);
        let at_fit = objective(c, r);
        // First-order condition: the gradient vanishes (to rounding: each of
        // its 101 terms is of size |residual| ≤ 2·max ρ).
        let g = gradient(&pts, c, r);
        let g_len = g.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!(g_len < 1e-10, "row {k}: gradient {g:?} at the fit");
        // Many starts, far from the fit (centre moved by a third of the
        // radius in 8 directions, radius scaled by 0.8 and 1.25): Gauss–Newton
        // lands on the same circle every time.
        for dir in 0..8 {
            for scale in [0.8, 1.25] {
                let start = c + DVec2::from_angle(dir as f64 * PI / 4.0) * r / 3.0;
                let (c2, r2) = gauss_newton(&pts, start, r * scale);
                assert!(
                    (c2 - c).length() < 1e-9 * r && (r2 - r).abs() < 1e-9 * r,
                    "row {k}: start {dir}/{scale} ends at {c2:?}, {r2} instead of {c:?}, {r}"
                );
            }
        }
        for dx in -12..=12 {
            for dy in -12..=12 {
                for scale in [1e-4, 1e-2, 0.08] {
                    if dx == 0 && dy == 0 {
                        continue;
                    }
                    let other = c + DVec2::new(dx as f64, dy as f64) * scale * r;
                    let value = objective(other, best_radius(other));
                    assert!(value >= at_fit, "row {k}: {other:?} beats the fit");
                }
            }
        }
    }
}
