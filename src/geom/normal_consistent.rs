//! The normal-consistent average of two point-normal pairs (Lipovetsky
//! 2022): a point on a cubic Bézier curve between the two pairs, with the
//! curve's own normal there.
//!
//! The formula and its decided cases are in the docs of
//! [`normal_consistent_average`], which render (this module is private;
//! `geom::normal_consistent_average` is the public path).

use glam::DVec2;

use super::average::{OPPOSITE_TOLERANCE, circle_average};
use super::{GeomError, Pnp};

/// Why [`normal_consistent_average`] has no value for two pairs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum NormalConsistentFailure {
    /// `|(n₀ + n₁) × ĉ| ≤` [`OPPOSITE_TOLERANCE`] for the unit chord `ĉ`:
    /// the normals are opposite, or their bisector lies along the chord, so
    /// the two ways round (curve bulging to either side) are equally good.
    #[error("the normals are opposite or their bisector lies along the chord")]
    Ambiguous,
    /// The two points coincide but the normals differ: the curve is a point
    /// and has no normal.
    #[error("the points coincide and the normals differ")]
    CoincidentPoints,
    /// The curve's derivative vanishes at the weight (a cusp): no normal.
    #[error("the curve has a cusp at the weight")]
    Cusp,
    /// Opposite normals at a weight outside `[0, 1]`, where the circle
    /// average is taken (see [`normal_consistent_average`]).
    #[error("opposite normals")]
    OppositeNormals,
}

/// The cubic Bézier curve that [`normal_consistent_average`] evaluates, with
/// the side its normals lie on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConsistentCurve {
    /// The control points `B₀ = p₀, B₁, B₂, B₃ = p₁`.
    pub control: [DVec2; 4],
    /// `s = ±1`: the normal at `t` is `s · J(B'(t)) / |B'(t)|`, with `J`
    /// the turn by +90°.
    pub side: f64,
}

impl ConsistentCurve {
    /// The curve for the pairs `a`, `b` (see [`normal_consistent_average`]).
    ///
    /// # Errors
    /// [`NormalConsistentFailure::Ambiguous`] as described there, and for
    /// equal points (whose chord has no direction).
    pub fn of(a: &Pnp, b: &Pnp) -> Result<Self, NormalConsistentFailure> {
        curve(a, b).ok_or(NormalConsistentFailure::Ambiguous)
    }

    /// `B(t)`.
    #[must_use]
    pub fn point(&self, t: f64) -> DVec2 {
        let [b0, b1, b2, b3] = self.control;
        let u = 1.0 - t;
        u * u * u * b0 + 3.0 * u * u * t * b1 + 3.0 * u * t * t * b2 + t * t * t * b3
    }

    /// `B'(t)`.
    #[must_use]
    pub fn derivative(&self, t: f64) -> DVec2 {
        let [b0, b1, b2, b3] = self.control;
        let u = 1.0 - t;
        3.0 * (u * u * (b1 - b0) + 2.0 * u * t * (b2 - b1) + t * t * (b3 - b2))
    }

    /// The unit normal at `t`, or `None` where `B'(t) = 0`.
    #[must_use]
    pub fn normal(&self, t: f64) -> Option<DVec2> {
        unit_normal(self.derivative(t), self.side)
    }
}

/// `s · J(d) / |d|`, `None` for `d = 0` (or not finite).
#[inline]
fn unit_normal(d: DVec2, side: f64) -> Option<DVec2> {
    let len = d.length();
    (len > 0.0 && len.is_finite()).then(|| (side / len) * d.perp())
}

/// The curve of two pairs with distinct or equal points: control points and
/// side, or `None` when ambiguous (also for equal points, whose chord has no
/// direction).
#[inline]
fn curve(a: &Pnp, b: &Pnp) -> Option<ConsistentCurve> {
    let chord = b.p - a.p;
    let length = chord.length();
    let side = side_of(a, b, chord, length)?;
    let (t0, t1) = (-side * a.n.perp(), -side * b.n.perp());
    let handle = handle_length(a.n.dot(b.n), length);
    Some(ConsistentCurve {
        control: [a.p, a.p + handle * t0, b.p - handle * t1, b.p],
        side,
    })
}

/// The side `s` of the normals for the chord `c = b.p − a.p` of length
/// `length`: `−sign((n₀ + n₁) × c)`, or `None` when
/// `|(n₀ + n₁) × ĉ| ≤` [`OPPOSITE_TOLERANCE`] (tested as
/// `|(n₀ + n₁) × c| ≤ tol·|c|`, without a division) or the chord is zero.
#[inline]
fn side_of(a: &Pnp, b: &Pnp, chord: DVec2, length: f64) -> Option<f64> {
    let cross = (a.n + b.n).perp_dot(chord);
    if cross.is_nan() || cross.abs() <= OPPOSITE_TOLERANCE * length {
        return None;
    }
    Some(-cross.signum())
}

/// `|c| / (3 cos²(θ/4))` from `cos θ = n₀ · n₁`, without trigonometry:
/// `cos(θ/2) = √((1 + cos θ)/2)` and `cos²(θ/4) = (1 + cos(θ/2))/2`.
#[inline]
fn handle_length(cos_theta: f64, chord_length: f64) -> f64 {
    let cos_half = ((1.0 + cos_theta.clamp(-1.0, 1.0)) * 0.5).sqrt();
    2.0 * chord_length / (3.0 * (1.0 + cos_half))
}

/// `a ⊙_½ b` for the normal-consistent average: `None` where it is undefined
/// (any of [`NormalConsistentFailure`]'s cases). What the schemes use; the
/// same arithmetic as [`normal_consistent_average`] at `ω = ½`.
#[inline]
pub(crate) fn consistent_half(a: &Pnp, b: &Pnp) -> Option<Pnp> {
    if a.p == b.p {
        return (a.n == b.n).then_some(*a);
    }
    let ([px, py, nx, ny], defined) =
        consistent_half_lane([a.p.x, a.p.y, a.n.x, a.n.y], [b.p.x, b.p.y, b.n.x, b.n.y]);
    defined.then(|| Pnp {
        p: DVec2::new(px, py),
        n: DVec2::new(nx, ny),
    })
}

/// [`consistent_half`] on plain numbers `[x, y, nx, ny]`, without a branch
/// (so that the schemes' block loops vectorise it), and whether it is
/// defined there; coincident points count as undefined (the caller decides
/// them).
///
/// With `B₁ = p₀ + h t₀`, `B₂ = p₁ − h t₁`, `tᵢ = −s J(nᵢ)` and
/// `c_h = cos(θ/2)`, so that `h = 2|c| / (3(1 + c_h))`:
///
/// ```text
/// B(½)  = (B₀ + 3B₁ + 3B₂ + B₃)/8 = (p₀ + p₁)/2 − s·(|c|/(4(1 + c_h)))·J(n₀ − n₁)
/// B'(½) ∝ 2c − h (t₀ + t₁)  ∝  3(1 + c_h)·c + s·|c|·J(n₀ + n₁)     (a positive factor)
/// ```
///
/// so one reciprocal, of `(1 + c_h)·|u|` for that last vector `u`, gives
/// both the point's factor and the normal's length: three square roots and
/// one division, and no absolute coordinates in the normal.
#[inline(always)]
pub(crate) fn consistent_half_lane(a: [f64; 4], b: [f64; 4]) -> ([f64; 4], bool) {
    let [ax, ay, anx, any] = a;
    let [bx, by, bnx, bny] = b;
    let (cx, cy) = (bx - ax, by - ay);
    let length = (cx * cx + cy * cy).sqrt();
    let (sx, sy) = (anx + bnx, any + bny);
    // (n₀ + n₁) × c and the side s = −sign of it.
    let cross = sx * cy - sy * cx;
    let side = 1f64.copysign(-cross);
    let cos_theta = (anx * bnx + any * bny).clamp(-1.0, 1.0);
    let one_plus = 1.0 + ((1.0 + cos_theta) * 0.5).sqrt();
    // u = 3(1 + c_h)·c + s·|c|·J(n₀ + n₁), with J(x, y) = (−y, x).
    let (w, sl) = (3.0 * one_plus, side * length);
    let (ux, uy) = (w * cx - sl * sy, w * cy + sl * sx);
    let u_length = (ux * ux + uy * uy).sqrt();
    let r = 1.0 / (one_plus * u_length);
    // The point: (p₀ + p₁)/2 − s·(|c|/(4(1 + c_h)))·J(n₀ − n₁).
    let f = 0.25 * sl * (r * u_length);
    let (dx, dy) = (anx - bnx, any - bny);
    let px = 0.5 * (ax + bx) + f * dy;
    let py = 0.5 * (ay + by) - f * dx;
    // The normal s·J(u)/|u|.
    let g = side * (r * one_plus);
    // `&`, not `&&`: no branch in a vector loop.
    let defined = (cross.abs() > OPPOSITE_TOLERANCE * length) & (u_length > 0.0) & r.is_finite();
    ([px, py, -g * uy, g * ux], defined)
}

/// The normal-consistent average `P₀ ⊙_ω P₁` of Lipovetsky ("Subdivision of
/// point-normal pairs with application to smoothing feasible robot path",
/// The Visual Computer, 2022), the second [`Average`](super::Average) of MLR
/// and M4Pt.
///
/// With the circle average the limit normals of MLR and M4Pt are not the
/// normals of the limit curve (the 2016 paper's own finding). This average
/// returns a point on a curve between the pairs **together with that curve's
/// own normal**, so that the refined normals follow the refined curve.
///
/// # The formula
///
/// For `P₀ = (p₀, n₀)`, `P₁ = (p₁, n₁)`, the chord `c = p₁ − p₀` and `J` the
/// turn by +90°:
///
/// ```text
/// s   = −sign((n₀ + n₁) × c)                      the side of the normals
/// tᵢ  = −s · J(nᵢ)                                 unit tangents, tᵢ · c > 0 on an arc
/// cos θ = n₀ · n₁,  h = |c| / (3 cos²(θ/4))        handle length
/// B(t) = Bézier(p₀, p₀ + h t₀, p₁ − h t₁, p₁)      cubic, B(0) = p₀, B(1) = p₁
/// p_ω = B(ω),   n_ω = s · J(B'(ω)) / |B'(ω)|        for ω ∈ [0, 1]
/// ```
///
/// so `nᵢ = s·J(tᵢ)` at both ends: the curve leaves `p₀` across `n₀` and
/// arrives at `p₁` across `n₁`, with the normals on one side of it. The
/// handle length is the author's (repository `subdivision/BSubd`); on an arc
/// of a circle of radius `R` with radial normals it is
/// `(4/3)·R·tan(θ/4)`, the usual cubic approximation of the arc, which meets
/// the arc with its tangent **exactly at `ω = ½`** (and at the ends). Between,
/// it is off the arc by at most `≈ 2.7·10⁻⁴ R` for a quarter circle, falling
/// as `θ⁶`. MLR uses `ω = ½` only, so MLR with this average reproduces every
/// circle sampled with its normals, to rounding.
///
/// # Weights outside `[0, 1]`
///
/// The cubic's polynomial continuation beyond its ends leaves the arc at
/// once (`9.1·10⁻⁴ R` at `ω = −⅛` on a quarter circle) and is no average of
/// the pairs. Outside `[0, 1]` (M4Pt's `−⅛`, its ghosts' `−1`) the average
/// is therefore the [`circle_average`], which extends along the pairs'
/// circle, so M4Pt with this average reproduces circles too: its new pairs
/// are `⊙_½` of two circle-average extrapolations, and their normals are
/// the normals of the Bézier through those two.
///
/// # Special cases, all decided
///
/// * `ω = 0` returns `P₀`, `ω = 1` returns `P₁`, bit for bit.
/// * `p₀ = p₁` (coincident points): equal normals give `P₀`; different ones
///   are [`NormalConsistentFailure::CoincidentPoints`] (the curve is a point
///   and has no normal), never a guess.
/// * Parallel normals `n₀ = n₁` (`θ = 0`): `h = |c|/3`; a chord across the
///   normals gives the straight segment, linearly parametrised, with normal
///   `n₀`; a slanted chord gives an S-shaped cubic, with the normal turning
///   and back.
/// * Opposite normals (`n₀ = −n₁`), and any normals whose bisector lies
///   along the chord (`|(n₀ + n₁) × ĉ| ≤` [`OPPOSITE_TOLERANCE`]): either
///   side is as good as the other, so this is
///   [`NormalConsistentFailure::Ambiguous`].
/// * `B'(ω) = 0` (a cusp, possible for normals far from the chord's):
///   [`NormalConsistentFailure::Cusp`].
/// * Flipping both normals leaves the point unchanged and flips the normal.
///
/// ```
/// use pnp_sketch::geom::{normal_consistent_average, DVec2, Pnp};
/// // Pairs on the unit circle with radial normals: the midpoint of the arc,
/// // with its radial normal.
/// let a = Pnp::new(DVec2::X, DVec2::X)?;
/// let b = Pnp::new(DVec2::Y, DVec2::Y)?;
/// let m = normal_consistent_average(a, b, 0.5)?;
/// let s = std::f64::consts::FRAC_1_SQRT_2;
/// assert!((m.p - DVec2::new(s, s)).length() < 1e-15);
/// assert!((m.n - DVec2::new(s, s)).length() < 1e-15);
/// # Ok::<(), pnp_sketch::geom::GeomError>(())
/// ```
///
/// # Errors
/// [`GeomError::NormalConsistent`] with the case, and
/// [`GeomError::NonFinite`] (index 0) when `w` is NaN or infinite.
pub fn normal_consistent_average(a: Pnp, b: Pnp, w: f64) -> Result<Pnp, GeomError> {
    if !w.is_finite() {
        return Err(GeomError::NonFinite { index: 0 });
    }
    if !(0.0..=1.0).contains(&w) {
        return circle_average(a, b, w).map_err(|e| match e {
            GeomError::OppositeNormals => {
                GeomError::NormalConsistent(NormalConsistentFailure::OppositeNormals)
            }
            other => other,
        });
    }
    if w == 0.0 {
        return Ok(a);
    }
    if w == 1.0 {
        return Ok(b);
    }
    let fail = GeomError::NormalConsistent;
    if a.p == b.p {
        return if a.n == b.n {
            Ok(a)
        } else {
            Err(fail(NormalConsistentFailure::CoincidentPoints))
        };
    }
    if w == 0.5 {
        return consistent_half(&a, &b).ok_or_else(|| {
            fail(match curve(&a, &b) {
                None => NormalConsistentFailure::Ambiguous,
                Some(_) => NormalConsistentFailure::Cusp,
            })
        });
    }
    let c = ConsistentCurve::of(&a, &b).map_err(fail)?;
    let n = c.normal(w).ok_or(fail(NormalConsistentFailure::Cusp))?;
    Ok(Pnp { p: c.point(w), n })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn on_circle(center: DVec2, r: f64, angle: f64) -> Pnp {
        let n = DVec2::from_angle(angle);
        Pnp {
            p: center + r * n,
            n,
        }
    }

    #[test]
    fn quarter_circle_midpoint_is_exact() {
        let (a, b) = (
            on_circle(DVec2::ZERO, 1.0, 0.0),
            on_circle(DVec2::ZERO, 1.0, FRAC_PI_2),
        );
        let m = normal_consistent_average(a, b, 0.5).unwrap();
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!((m.p - DVec2::new(s, s)).length() < 1e-15);
        assert!((m.n - DVec2::new(s, s)).length() < 1e-15);
        // Inward normals: the same point, the normal flipped.
        let flip = |q: Pnp| Pnp { p: q.p, n: -q.n };
        let f = normal_consistent_average(flip(a), flip(b), 0.5).unwrap();
        assert!((f.p - m.p).length() < 1e-15);
        assert!((f.n + m.n).length() < 1e-15);
    }

    /// The pairs of the hand-worked values: ((0,0), (0,1)) and ((1,0), (1,0)).
    fn hand_pairs() -> (Pnp, Pnp) {
        (
            Pnp {
                p: DVec2::ZERO,
                n: DVec2::Y,
            },
            Pnp {
                p: DVec2::X,
                n: DVec2::X,
            },
        )
    }

    /// A hand-worked value (independent of the code): p₀ = (0,0), n₀ = (0,1),
    /// p₁ = (1,0), n₁ = (1,0). Then s = +1, t₀ = (1,0), t₁ = (0,−1),
    /// θ = 90°, h = 2/(3(1 + √2/2)) = 2(2 − √2)/3, control points (0,0),
    /// (h,0), (1,h), (1,0); B(½) = (½ + 3h/8, 3h/8) = ((4 − √2)/4, (2 − √2)/4)
    /// and B'(½) ∝ (2 − h, h), so n = (−h, 2 − h)/|·|.
    #[test]
    fn hand_worked_midpoint() {
        let (a, b) = hand_pairs();
        let m = normal_consistent_average(a, b, 0.5).unwrap();
        let r2 = 2f64.sqrt();
        let p = DVec2::new((4.0 - r2) / 4.0, (2.0 - r2) / 4.0);
        let h = 2.0 * (2.0 - r2) / 3.0;
        let n = DVec2::new(-h, 2.0 - h).normalize();
        assert!((m.p - p).length() < 1e-15, "{:?}", m.p);
        assert!((m.n - n).length() < 1e-15, "{:?}", m.n);
        // The general path at ω = ½ agrees with the midpoint path.
        let c = ConsistentCurve::of(&a, &b).unwrap();
        assert!((c.point(0.5) - p).length() < 1e-15);
        assert!((c.normal(0.5).unwrap() - n).length() < 1e-15);
    }

    /// At ω = ¼ on the same pairs: B(¼) = (27/64)B₁ + (9/64)B₂ + (1/64)B₃
    /// = ((27h + 9 + 1)/64, 9h/64).
    #[test]
    fn hand_worked_quarter() {
        let (a, b) = hand_pairs();
        let q = normal_consistent_average(a, b, 0.25).unwrap();
        let h = 2.0 * (2.0 - 2f64.sqrt()) / 3.0;
        let p = DVec2::new((27.0 * h + 10.0) / 64.0, 9.0 * h / 64.0);
        assert!((q.p - p).length() < 1e-15, "{:?} {p:?}", q.p);
    }

    #[test]
    fn ends_and_extrapolation() {
        let (a, b) = (
            on_circle(DVec2::ZERO, 2.0, 0.3),
            on_circle(DVec2::ZERO, 2.0, 1.4),
        );
        assert_eq!(normal_consistent_average(a, b, 0.0).unwrap(), a);
        assert_eq!(normal_consistent_average(a, b, 1.0).unwrap(), b);
        for w in [-1.0, -0.125, 1.125, 2.0] {
            let q = normal_consistent_average(a, b, w).unwrap();
            assert_eq!(q, circle_average(a, b, w).unwrap());
            assert!((q.p.length() - 2.0).abs() < 1e-14);
        }
    }

    #[test]
    fn parallel_normals_across_the_chord_give_the_segment() {
        let a = Pnp {
            p: DVec2::ZERO,
            n: DVec2::Y,
        };
        let b = Pnp {
            p: DVec2::new(3.0, 0.0),
            n: DVec2::Y,
        };
        for w in [0.25, 0.5, 0.75] {
            let q = normal_consistent_average(a, b, w).unwrap();
            assert!((q.p - DVec2::new(3.0 * w, 0.0)).length() < 1e-15);
            assert!((q.n - DVec2::Y).length() < 1e-15);
        }
    }

    #[test]
    fn undefined_cases_are_errors() {
        let fail = |f| Err(GeomError::NormalConsistent(f));
        let a = Pnp {
            p: DVec2::ZERO,
            n: DVec2::Y,
        };
        // Opposite normals.
        let b = Pnp {
            p: DVec2::X,
            n: -DVec2::Y,
        };
        assert_eq!(
            normal_consistent_average(a, b, 0.5),
            fail(NormalConsistentFailure::Ambiguous)
        );
        assert_eq!(
            normal_consistent_average(a, b, 0.3),
            fail(NormalConsistentFailure::Ambiguous)
        );
        assert_eq!(
            normal_consistent_average(a, b, -0.125),
            fail(NormalConsistentFailure::OppositeNormals)
        );
        // Both normals along the chord.
        let (c, d) = (
            Pnp {
                p: DVec2::ZERO,
                n: DVec2::X,
            },
            Pnp {
                p: DVec2::X,
                n: DVec2::X,
            },
        );
        assert_eq!(
            normal_consistent_average(c, d, 0.5),
            fail(NormalConsistentFailure::Ambiguous)
        );
        // Coincident points.
        let e = Pnp {
            p: DVec2::ZERO,
            n: DVec2::X,
        };
        assert_eq!(
            normal_consistent_average(a, e, 0.5),
            fail(NormalConsistentFailure::CoincidentPoints)
        );
        assert_eq!(normal_consistent_average(a, a, 0.5), Ok(a));
        assert_eq!(
            normal_consistent_average(a, b, f64::NAN),
            Err(GeomError::NonFinite { index: 0 })
        );
    }

    #[test]
    fn off_the_arc_between_as_documented() {
        // Quarter circle: the cubic lies outside the arc between its ends
        // and the midpoint; the largest excess is the known ≈ 2.7e-4.
        let (a, b) = (
            on_circle(DVec2::ZERO, 1.0, 0.0),
            on_circle(DVec2::ZERO, 1.0, FRAC_PI_2),
        );
        let c = ConsistentCurve::of(&a, &b).unwrap();
        let worst = (1..100)
            .map(|k| c.point(f64::from(k) / 100.0).length() - 1.0)
            .fold(0.0, f64::max);
        assert!((2.6e-4..2.8e-4).contains(&worst), "{worst}");
        // A half circle has opposite normals: refused, like the circle average.
        let d = on_circle(DVec2::ZERO, 1.0, PI);
        assert!(normal_consistent_average(a, d, 0.5).is_err());
    }
}
