//! The circle average of two point-normal pairs, the geodesic average of two
//! unit normals, and the linear average that the linear twins use.
//!
//! Their formulas, the special cases and the trig-free weights are in the
//! docs of [`circle_average`], which render (this module is private;
//! `geom::circle_average` is the public path).

use glam::DVec2;

use super::{GeomError, Pnp};

/// Normals with `n₀ · n₁ < 0` and `|n₀ × n₁|` at most this are opposite.
///
/// `|n₀ × n₁| = sin θ ≈ π − θ` near `θ = π`, so this is the distance from `π`,
/// in radians, below which `θ` counts as `π`.
pub const OPPOSITE_TOLERANCE: f64 = 1e-12;

/// `e(σ) = (cos σ, sin σ)` for the signed angle `σ` from `n0` to `n1`, or
/// `None` for opposite normals.
#[inline]
pub(crate) fn rotation_between(n0: DVec2, n1: DVec2) -> Option<DVec2> {
    let d = n0.dot(n1);
    let c = n0.perp_dot(n1);
    if d < 0.0 && c.abs() <= OPPOSITE_TOLERANCE {
        None
    } else {
        Some(DVec2::new(d, c))
    }
}

/// `e(α/2)` from `e(α)`, for `α ∈ (−π, π)`; the result has `cos ≥ 0`.
#[inline]
pub(crate) fn half_angle(e: DVec2) -> DVec2 {
    let c = ((1.0 + e.x) * 0.5).max(0.0).sqrt();
    let s = if e.x >= 0.0 {
        e.y / (2.0 * c)
    } else {
        ((1.0 - e.x) * 0.5).max(0.0).sqrt().copysign(e.y)
    };
    DVec2::new(c, s)
}

/// The complex conjugate `e(−α)` of `e(α)`.
#[inline]
pub(crate) fn conj(e: DVec2) -> DVec2 {
    DVec2::new(e.x, -e.y)
}

/// `sin x / x`, exact at 0 and without cancellation near it.
#[inline]
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

/// `P₀ ⊙_½ P₁` given `e = e(σ)`.
#[inline]
pub(crate) fn circle_half_with(a: &Pnp, b: &Pnp, e: DVec2) -> Pnp {
    circle_half_from_half(a, b, half_angle(e))
}

/// `P₀ ⊙_½ P₁` given `e1 = e(σ/2)` (for callers that already have it).
#[inline]
pub(crate) fn circle_half_from_half(a: &Pnp, b: &Pnp, e1: DVec2) -> Pnp {
    let tan_quarter = e1.y / (1.0 + e1.x);
    let v = b.p - a.p;
    Pnp {
        p: (a.p + b.p) * 0.5 - (0.5 * tan_quarter) * v.perp(),
        n: e1.rotate(a.n),
    }
}

/// `P₀ ⊙_{−⅛} P₁` given `e = e(σ)`.
#[inline]
pub(crate) fn circle_minus_eighth_with(a: &Pnp, b: &Pnp, e: DVec2) -> Pnp {
    let e1 = half_angle(e);
    let e2 = half_angle(e1);
    let e3 = half_angle(e2);
    let e4 = half_angle(e3);
    let bracket = -1.0 / (8.0 * e4.x * e3.x * e2.x);
    let rot = conj(e1.rotate(e4));
    Pnp {
        p: a.p + bracket * rot.rotate(b.p - a.p),
        n: conj(e3).rotate(a.n),
    }
}

/// `P₀ ⊙_{−1} P₁` given `e = e(σ)`: `P₁` reflected through `P₀` along their circle.
#[inline]
pub(crate) fn circle_minus_one_with(a: &Pnp, b: &Pnp, e: DVec2) -> Pnp {
    let rot = conj(e);
    Pnp {
        p: a.p - rot.rotate(b.p - a.p),
        n: rot.rotate(a.n),
    }
}

/// The general formula, given `e = e(σ)`.
#[inline]
fn circle_general_with(a: &Pnp, b: &Pnp, w: f64, e: DVec2) -> Pnp {
    let sigma = e.y.atan2(e.x);
    let half = 0.5 * sigma;
    let bracket = w * sinc(w * half) / sinc(half);
    let rot = DVec2::from_angle(-(1.0 - w) * half);
    Pnp {
        p: a.p + bracket * rot.rotate(b.p - a.p),
        n: DVec2::from_angle(w * sigma).rotate(a.n),
    }
}

/// The circle average `P₀ ⊙_ω P₁` of the paper, for any finite weight `ω`.
///
/// Normals must be unit length (as [`Pnp::new`] makes them). The formula
/// and every special case, decided, follow.
///
/// # The circle average in closed form
///
/// The paper defines `P₀ ⊙_ω P₁` by a ruler-and-compass construction (its
/// section 2.1). That construction collapses to one formula with no circle
/// centre and no branch:
///
/// ```text
/// σ   = atan2(n₀ × n₁, n₀ · n₁) ∈ (−π, π]        signed angle from n₀ to n₁
/// p_ω = p₀ + [sin(ωσ/2) / sin(σ/2)] · R(−(1−ω)σ/2) · (p₁ − p₀)
/// n_ω = R(ωσ) · n₀                               (the geodesic average)
/// ```
///
/// The arc from `p₀` to `p₁` bulges to the side `−sign(n₀ × n₁)` of the
/// directed chord `p₀ → p₁`: the curve turns the way the normals turn.
/// Flipping both normals leaves the point unchanged.
///
/// # Special cases, all decided
///
/// * `θ = |σ| = 0` (parallel normals, the paper's case (i)): the bracket tends
///   to `ω`, so `p_ω = (1−ω)p₀ + ωp₁`. The bracket is evaluated as
///   `ω · sinc(ωσ/2) / sinc(σ/2)`, which has no `0/0` anywhere and is exact at
///   `σ = 0`.
/// * `p₀ = p₁` (case (iv)): the formula gives `p₀`; the normal is still the
///   geodesic average.
/// * `θ = π` (opposite normals): `σ` jumps from `π` to `−π`, so no continuous
///   choice exists. This is [`GeomError::OppositeNormals`], never a guess.
///   Normals count as opposite when `n₀ · n₁ < 0` and
///   `|n₀ × n₁| ≤` [`OPPOSITE_TOLERANCE`], that is, when `θ` is within about
///   `10⁻¹²` of `π`.
/// * `ω` outside `[0, 1]` (the 4-point scheme uses `−1/8`, its boundary rule
///   uses `−1`): the same formula runs along the same circle beyond `p₀` or
///   `p₁`, which is the paper's extension.
/// * `ω = 0` returns `P₀` and `ω = 1` returns `P₁`, bit for bit.
///
/// # Trig-free weights
///
/// With `e(α) = (cos α, sin α)`, the half angle follows from
/// `cos(α/2) = √((1 + cos α)/2)` and `sin(α/2) = sin α / (2 cos(α/2))` (for
/// `cos α ≥ 0`; otherwise `sin(α/2) = ±√((1 − cos α)/2)`). Starting from
/// `e(σ) = (n₀·n₁, n₀×n₁)`, the dyadic weights need only square roots:
///
/// * `ω = ½`: `p_½ = (p₀+p₁)/2 − ½·tan(σ/4)·(p₁−p₀)^⊥` with
///   `tan(σ/4) = sin(σ/2)/(1 + cos(σ/2))`, and `n_½ = R(σ/2)·n₀`;
/// * `ω = −⅛`: the bracket is `−1 / (8 cos(σ/16) cos(σ/8) cos(σ/4))`, by
///   `sin 8x = 8 sin x cos x cos 2x cos 4x`;
/// * `ω = −1`: `p = p₀ − R(−σ)(p₁ − p₀)` and `n = R(−σ)·n₀`.
///
/// [`circle_average`] takes these paths for these exact weights; they agree
/// with the general formula to rounding (a property test checks it).
///
/// ```
/// use pnp_sketch::geom::{circle_average, DVec2, Pnp};
/// // Two pairs on the unit circle, with radial normals ...
/// let a = Pnp::new(DVec2::X, DVec2::X)?;
/// let b = Pnp::new(DVec2::Y, DVec2::Y)?;
/// // ... average to the point halfway along the arc, with its radial normal.
/// let m = circle_average(a, b, 0.5)?;
/// let s = std::f64::consts::FRAC_1_SQRT_2;
/// assert!((m.p - DVec2::new(s, s)).length() < 1e-15);
/// assert!((m.n - DVec2::new(s, s)).length() < 1e-15);
/// // Parallel normals give the linear average.
/// let c = Pnp::new(DVec2::new(2.0, 0.0), DVec2::X)?;
/// assert_eq!(circle_average(a, c, 0.25)?.p, DVec2::new(1.25, 0.0));
/// # Ok::<(), pnp_sketch::geom::GeomError>(())
/// ```
///
/// # Errors
/// [`GeomError::OppositeNormals`] when `θ = π`, and
/// [`GeomError::NonFinite`] (index 0) when `w` is NaN or infinite.
pub fn circle_average(a: Pnp, b: Pnp, w: f64) -> Result<Pnp, GeomError> {
    if !w.is_finite() {
        return Err(GeomError::NonFinite { index: 0 });
    }
    let e = rotation_between(a.n, b.n).ok_or(GeomError::OppositeNormals)?;
    Ok(if w == 0.0 {
        a
    } else if w == 1.0 {
        b
    } else if w == 0.5 {
        circle_half_with(&a, &b, e)
    } else if w == -0.125 {
        circle_minus_eighth_with(&a, &b, e)
    } else if w == -1.0 {
        circle_minus_one_with(&a, &b, e)
    } else {
        circle_general_with(&a, &b, w, e)
    })
}

/// The general formula only, for tests of the trig-free paths.
#[cfg(test)]
pub(crate) fn circle_average_general(a: Pnp, b: Pnp, w: f64) -> Result<Pnp, GeomError> {
    let e = rotation_between(a.n, b.n).ok_or(GeomError::OppositeNormals)?;
    Ok(circle_general_with(&a, &b, w, e))
}

/// `GA(n₀, n₁; ω) = R(ωσ)·n₀`, the weighted geodesic average of two unit
/// vectors (the paper's eq. (1)): the point at fraction `ω` along the shorter
/// arc of the unit circle from `n₀` to `n₁`, extended beyond it for `ω ∉ [0, 1]`.
///
/// ```
/// use pnp_sketch::geom::{geodesic_average, DVec2};
/// let n = geodesic_average(DVec2::X, DVec2::Y, 1.0 / 3.0)?;
/// let expected = DVec2::from_angle(std::f64::consts::PI / 6.0);
/// assert!((n - expected).length() < 1e-15);
/// # Ok::<(), pnp_sketch::geom::GeomError>(())
/// ```
///
/// # Errors
/// [`GeomError::OppositeNormals`] when `n₀ = −n₁`, and
/// [`GeomError::NonFinite`] when `w` is not finite.
pub fn geodesic_average(n0: DVec2, n1: DVec2, w: f64) -> Result<DVec2, GeomError> {
    if !w.is_finite() {
        return Err(GeomError::NonFinite { index: 0 });
    }
    let e = rotation_between(n0, n1).ok_or(GeomError::OppositeNormals)?;
    Ok(geodesic_with(n0, n1, w, e))
}

#[inline]
pub(crate) fn geodesic_with(n0: DVec2, n1: DVec2, w: f64, e: DVec2) -> DVec2 {
    if w == 0.0 {
        n0
    } else if w == 1.0 {
        n1
    } else if w == 0.5 {
        half_angle(e).rotate(n0)
    } else if w == -0.125 {
        conj(half_angle(half_angle(half_angle(e)))).rotate(n0)
    } else if w == -1.0 {
        conj(e).rotate(n0)
    } else {
        DVec2::from_angle(w * e.y.atan2(e.x)).rotate(n0)
    }
}

/// The linear average used by the linear twins LLR and L4Pt.
///
/// The point is the arithmetic mean `(1−ω)p₀ + ωp₁`, which never depends on the
/// normals. The normal is `GA(n₀, n₁; ω)`, or `n₀` where that is undefined
/// (opposite normals), so that a linear curve still has normals to show.
///
/// ```
/// use pnp_sketch::geom::{linear_average, DVec2, Pnp};
/// let a = Pnp::new(DVec2::ZERO, DVec2::X)?;
/// let b = Pnp::new(DVec2::new(4.0, 0.0), -DVec2::X)?;
/// let m = linear_average(a, b, 0.25);
/// assert_eq!(m.p, DVec2::new(1.0, 0.0));
/// assert_eq!(m.n, DVec2::X); // opposite normals: the first pair's normal
/// # Ok::<(), pnp_sketch::geom::GeomError>(())
/// ```
#[must_use]
pub fn linear_average(a: Pnp, b: Pnp, w: f64) -> Pnp {
    let n = match rotation_between(a.n, b.n) {
        Some(e) if w.is_finite() => geodesic_with(a.n, b.n, w, e),
        _ => a.n,
    };
    Pnp {
        p: (1.0 - w) * a.p + w * b.p,
        n,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn pnp(px: f64, py: f64, angle: f64) -> Pnp {
        Pnp {
            p: DVec2::new(px, py),
            n: DVec2::from_angle(angle),
        }
    }

    fn close(a: DVec2, b: DVec2, tol: f64) -> bool {
        (a - b).length() <= tol
    }

    #[test]
    fn unit_circle_quarter_at_many_weights() {
        // Pairs on the unit circle with radial normals: the average at ω is the
        // point at angle ω·π/2, for weights inside and outside [0, 1].
        let a = pnp(1.0, 0.0, 0.0);
        let b = pnp(0.0, 1.0, FRAC_PI_2);
        for &w in &[-1.0, -0.125, 0.0, 0.1, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0] {
            let m = circle_average(a, b, w).unwrap();
            let expected = DVec2::from_angle(w * FRAC_PI_2);
            assert!(close(m.p, expected, 1e-15), "w={w}: {:?}", m.p);
            assert!(close(m.n, expected, 1e-15), "w={w}: {:?}", m.n);
        }
    }

    #[test]
    fn endpoints_are_exact() {
        let a = pnp(0.3, -2.0, 0.4);
        let b = pnp(5.0, 1.0, 2.2);
        assert_eq!(circle_average(a, b, 0.0).unwrap(), a);
        assert_eq!(circle_average(a, b, 1.0).unwrap(), b);
    }

    #[test]
    fn parallel_normals_give_the_linear_average() {
        let a = pnp(0.0, 0.0, 1.0);
        let b = pnp(4.0, 2.0, 1.0);
        for &w in &[-0.125, 0.25, 0.5, 0.7, 3.0] {
            let m = circle_average(a, b, w).unwrap();
            assert!(close(m.p, (1.0 - w) * a.p + w * b.p, 1e-14));
            assert!(close(m.n, a.n, 1e-15));
        }
    }

    #[test]
    fn tiny_angles_tend_to_the_linear_average() {
        let a = pnp(0.0, 0.0, 0.0);
        for &theta in &[1e-4, 1e-8, 1e-12, 1e-15, 0.0] {
            let b = Pnp {
                p: DVec2::new(1.0, 2.0),
                n: DVec2::from_angle(theta),
            };
            for &w in &[-0.125, 0.5, 0.3] {
                let m = circle_average(a, b, w).unwrap();
                let linear = (1.0 - w) * a.p + w * b.p;
                // The deviation is O(θ·|p₁ − p₀|).
                assert!(
                    (m.p - linear).length() <= 2.0 * theta * 2.3 + 1e-15,
                    "θ={theta} w={w}"
                );
                assert!(m.p.is_finite() && m.n.is_finite());
            }
        }
    }

    #[test]
    fn coincident_points_stay_put() {
        let a = pnp(1.0, 1.0, 0.2);
        let b = pnp(1.0, 1.0, 1.7);
        let m = circle_average(a, b, 0.5).unwrap();
        assert_eq!(m.p, a.p);
        assert!(close(m.n, DVec2::from_angle(0.95), 1e-15));
    }

    #[test]
    fn opposite_normals_are_an_error() {
        let a = pnp(0.0, 0.0, 0.3);
        let b = pnp(1.0, 0.0, 0.3 + PI);
        for &w in &[0.5, -0.125, 0.3] {
            assert_eq!(circle_average(a, b, w), Err(GeomError::OppositeNormals));
        }
        assert_eq!(
            geodesic_average(a.n, b.n, 0.5),
            Err(GeomError::OppositeNormals)
        );
        // Just short of π is fine, and bulges consistently.
        let c = Pnp {
            p: DVec2::new(1.0, 0.0),
            n: DVec2::from_angle(0.3 + PI - 1e-6),
        };
        assert!(circle_average(a, c, 0.5).unwrap().is_finite());
    }

    #[test]
    fn trig_free_paths_match_the_general_formula() {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..10_000 {
            let a = pnp(next() * 10.0 - 5.0, next() * 10.0 - 5.0, next() * 2.0 * PI);
            let b = pnp(next() * 10.0 - 5.0, next() * 10.0 - 5.0, next() * 2.0 * PI);
            for &w in &[0.5, -0.125, -1.0] {
                let (Ok(fast), Ok(slow)) =
                    (circle_average(a, b, w), circle_average_general(a, b, w))
                else {
                    continue;
                };
                let scale = 1.0 + (b.p - a.p).length();
                // Near θ = π the problem is ill-conditioned for both forms.
                let theta = a.n.angle_to(b.n).abs();
                let tol = 1e-13 * scale / (PI - theta).max(1e-3);
                assert!(close(fast.p, slow.p, tol), "w={w} {a:?} {b:?}");
                assert!(close(fast.n, slow.n, 1e-13 / (PI - theta).max(1e-3)));
            }
        }
    }

    #[test]
    fn non_finite_weight_is_rejected() {
        let a = pnp(0.0, 0.0, 0.0);
        assert_eq!(
            circle_average(a, a, f64::NAN),
            Err(GeomError::NonFinite { index: 0 })
        );
    }

    #[test]
    fn linear_average_is_exact_at_the_ends() {
        let a = pnp(0.1, 0.2, 0.3);
        let b = pnp(7.0, -3.0, 1.0);
        assert_eq!(linear_average(a, b, 0.0), a);
        assert_eq!(linear_average(a, b, 1.0), b);
        let m = linear_average(a, b, 0.5);
        assert_eq!(m.p, (a.p + b.p) * 0.5);
        assert!(close(m.n, DVec2::from_angle(0.65), 1e-15));
    }
}
