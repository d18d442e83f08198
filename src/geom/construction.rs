//! The circle average as the paper draws it (its section 2.1, Figures 1 and
//! 5): the two candidate circles through the two points, the one selected,
//! and the special cases by name, for an editor's view of one average. The
//! average itself is [`circle_average`](super::circle_average); this module
//! only explains it.
//!
//! The construction and its special cases are in the docs of
//! [`average_construction`], the conic branch in those of [`conic_branch`],
//! which render (this module is private; `geom::average_construction` and
//! `geom::conic_branch` are the public paths).

use glam::DVec2;

use super::average::rotation_between;
use super::{ImplicitConic, Pnp};

/// A circle in the pairs' coordinate space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// The centre.
    pub centre: DVec2,
    /// The radius (positive).
    pub radius: f64,
}

/// Which case of the construction two pairs are (see
/// [`average_construction`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AverageCase {
    /// Two candidate circles, one selected.
    Arc,
    /// Parallel normals: the average runs along the segment.
    Parallel,
    /// Opposite normals: the average is undefined.
    Opposite,
    /// Coincident points: the point stays, the normal is averaged.
    SamePoint,
}

impl AverageCase {
    /// The case's name, as a view shows it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Arc => "arc of the selected circle",
            Self::Parallel => "parallel normals: the segment",
            Self::Opposite => "opposite normals: undefined",
            Self::SamePoint => "same point: only the normal is averaged",
        }
    }
}

/// The construction of `P₀ ⊙_ω P₁` for one pair of pairs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AverageConstruction {
    /// The case.
    pub case: AverageCase,
    /// `θ ∈ [0, π]`, the angle between the normals (radians).
    pub theta: f64,
    /// `σ ∈ (−π, π]`, the signed angle from `n₀` to `n₁` (`π` when opposite).
    pub sigma: f64,
    /// The two candidate circles `[c₊, c₋]` (only for [`AverageCase::Arc`]).
    pub candidates: Option<[Circle; 2]>,
    /// The index in `candidates` of the selected circle.
    pub selected: Option<usize>,
}

impl AverageConstruction {
    /// The selected circle, where there is one.
    #[must_use]
    pub fn circle(&self) -> Option<Circle> {
        Some(self.candidates?[self.selected?])
    }
}

/// The construction of the circle average of `a` and `b` (unit normals, as
/// [`Pnp::new`] makes them).
///
/// # The construction
///
/// For pairs `P₀ = (p₀, n₀)`, `P₁ = (p₁, n₁)` with `σ` the signed angle from
/// `n₀` to `n₁` and `θ = |σ|`, the chord `p₀ → p₁` of half length
/// `h = |p₁ − p₀|/2`, its midpoint `m` and unit left normal `ℓ = R(π/2)·ê`:
///
/// ```text
/// radius   r = h / sin(θ/2)
/// centres  c± = m ± (h / tan(θ/2)) · ℓ        (the two candidates: central angle θ over the chord)
/// selected c₊ when σ > 0, c₋ when σ < 0
/// ```
///
/// The selected circle is the one whose arc of angle `θ` over the chord
/// bulges to the side `−sign(σ)` of the chord (the curve turns the way the
/// normals turn), so its centre lies on the side `sign(σ)`. Every `p_ω` of
/// the circle average lies on it, for `ω` in `[0, 1]` on the arc between the
/// pairs and outside it on the arc's extension beyond them (Figure 5).
///
/// # Special cases, by name
///
/// * [`AverageCase::Parallel`]: `θ = 0`, the average is the segment (the
///   linear average), no circle.
/// * [`AverageCase::Opposite`]: `θ = π`, undefined (the circle average
///   refuses it).
/// * [`AverageCase::SamePoint`]: `p₀ = p₁`, the point stays and only the
///   normal is averaged; no circle.
/// * [`AverageCase::Arc`]: every other pair of pairs.
#[must_use]
pub fn average_construction(a: Pnp, b: Pnp) -> AverageConstruction {
    let Some(e) = rotation_between(a.n, b.n) else {
        return AverageConstruction {
            case: AverageCase::Opposite,
            theta: std::f64::consts::PI,
            sigma: std::f64::consts::PI,
            candidates: None,
            selected: None,
        };
    };
    let sigma = e.y.atan2(e.x);
    let theta = sigma.abs();
    let chord = b.p - a.p;
    let none = |case| AverageConstruction {
        case,
        theta,
        sigma,
        candidates: None,
        selected: None,
    };
    if chord == DVec2::ZERO {
        return none(AverageCase::SamePoint);
    }
    let h = 0.5 * chord.length();
    let (s, t) = ((0.5 * theta).sin(), (0.5 * theta).tan());
    let radius = h / s;
    let offset = h / t;
    if theta == 0.0 || !radius.is_finite() || !offset.is_finite() {
        return none(AverageCase::Parallel);
    }
    let m = 0.5 * (a.p + b.p);
    let left = chord.perp() / chord.length();
    let candidates = [
        Circle {
            centre: m + offset * left,
            radius,
        },
        Circle {
            centre: m - offset * left,
            radius,
        },
    ];
    AverageConstruction {
        case: AverageCase::Arc,
        theta,
        sigma,
        candidates: Some(candidates),
        selected: Some(usize::from(sigma < 0.0)),
    }
}

/// A traced branch of a conic (see [`conic_branch`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ConicBranch {
    /// The points along the branch, in the conic's coordinates, in order.
    pub points: Vec<DVec2>,
    /// Whether the branch came back to its start (an ellipse inside the box):
    /// the last point joins the first.
    pub closed: bool,
}

/// The most steps of one way of [`conic_branch`].
const BRANCH_MAX_STEPS: usize = 4000;

/// The branch of `conic` through `start` inside the box `lo`…`hi`, its
/// ways ordered so that the polyline runs in the direction `along` at
/// `start`.
///
/// # The branch of a conic, for the conic scheme's edge
///
/// [`conic_branch`] traces the branch of an [`ImplicitConic`] through a
/// point of it (the conic scheme's new point of an edge, see
/// [`edge_conic`](super::edge_conic)) within a box, as a polyline: from the
/// point both ways along the tangent `R(π/2)·∇Q/|∇Q|`, in steps of `1/200`
/// of the box's half diagonal, each predicted step taken back onto `Q = 0`
/// by Newton's steps along the gradient, `u ← u − Q(u)·∇Q/|∇Q|²`, in a frame
/// centred at the point and scaled by that half diagonal (coefficients
/// scaled to a largest of 1). A step that lands more than twice its length
/// away, or backwards, or on no point of the conic, is halved, up to 6
/// times. A way ends at its first point outside the box (so the polyline,
/// clipped to the box, reaches its edge), when the conic is left, or when it
/// comes back to the start (an ellipse: the polyline is
/// [`closed`](ConicBranch::closed)).
///
/// Decided cases: a start off the conic (more than `10⁻⁹` of the half
/// diagonal, after Newton), or an empty conic, gives no points. Where
/// `∇Q = 0` (the crossing of a line pair, or anywhere on a double line), the
/// way keeps the direction it came with, so a line pair draws the line
/// through the point straight across the crossing; a double line `ℓ² = 0`
/// is followed along the `along` direction given. Every point is finite.
#[must_use]
pub fn conic_branch(
    conic: &ImplicitConic,
    start: DVec2,
    along: DVec2,
    lo: DVec2,
    hi: DVec2,
) -> ConicBranch {
    let scale = 0.5 * (hi - lo).length();
    if !(scale > 0.0 && scale.is_finite() && start.is_finite() && along.is_finite()) {
        return ConicBranch::default();
    }
    let local = conic.in_frame(start, scale);
    let big = local
        .coefficients
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    if !(big > 0.0 && big.is_finite()) {
        return ConicBranch::default();
    }
    let q = ImplicitConic {
        coefficients: local.coefficients.map(|v| v / big),
    };
    let (lo_u, hi_u) = ((lo - start) / scale, (hi - start) / scale);
    let inside = |u: DVec2| u.cmpge(lo_u).all() && u.cmple(hi_u).all();
    let Some(u0) = project(&q, DVec2::ZERO).filter(|u| u.length() <= 1e-9) else {
        return ConicBranch::default();
    };
    let along = along.normalize_or_zero();
    let t0 = tangent(&q, u0, along).unwrap_or(along);
    if t0 == DVec2::ZERO {
        return ConicBranch::default();
    }
    let step = 1.0 / 200.0;
    let (forward, closed) = march(&q, u0, t0, step, &inside);
    let mut points_u = if closed {
        vec![u0]
    } else {
        let (mut backward, _) = march(&q, u0, -t0, step, &inside);
        backward.reverse();
        backward.push(u0);
        backward
    };
    points_u.extend(forward);
    ConicBranch {
        points: points_u
            .into_iter()
            .map(|u| start + scale * u)
            .filter(|p| p.is_finite())
            .collect(),
        closed,
    }
}

/// The unit tangent of `q` at `u` turned to the side of `towards`, `None`
/// where `∇Q` vanishes (below `10⁻⁹`).
fn tangent(q: &ImplicitConic, u: DVec2, towards: DVec2) -> Option<DVec2> {
    let g = q.gradient(u);
    let len = g.length();
    if !(len > 1e-9 && len.is_finite()) {
        return None;
    }
    let t = g.perp() / len;
    Some(if t.dot(towards) < 0.0 { -t } else { t })
}

/// `u` taken onto `Q = 0` by Newton's steps along the gradient, `None` when
/// that does not reach `|Q| ≤ 10⁻¹²` in 16 steps (or meets `∇Q = 0` off
/// the conic).
fn project(q: &ImplicitConic, mut u: DVec2) -> Option<DVec2> {
    for _ in 0..16 {
        let v = q.value(u);
        if !v.is_finite() {
            return None;
        }
        if v.abs() <= 1e-12 {
            return Some(u);
        }
        let g = q.gradient(u);
        let gg = g.length_squared();
        if !(gg > 1e-30 && gg.is_finite()) {
            return None;
        }
        u -= (v / gg) * g;
    }
    (q.value(u).abs() <= 1e-12 && u.is_finite()).then_some(u)
}

/// One way of [`conic_branch`] from `u0` in direction `t0`: the points after
/// `u0`, and whether it came back to `u0`.
fn march(
    q: &ImplicitConic,
    u0: DVec2,
    t0: DVec2,
    step: f64,
    inside: &impl Fn(DVec2) -> bool,
) -> (Vec<DVec2>, bool) {
    let (mut u, mut dir) = (u0, t0);
    let mut out = Vec::new();
    for _ in 0..BRANCH_MAX_STEPS {
        let mut h = step;
        let mut next = None;
        for _ in 0..=6 {
            if let Some(p) = project(q, u + h * dir) {
                let d = p - u;
                if d.length() <= 2.0 * h && d.dot(dir) > 0.0 {
                    next = Some(p);
                    break;
                }
            }
            h *= 0.5;
        }
        let Some(p) = next else {
            break;
        };
        dir = tangent(q, p, dir).unwrap_or(dir);
        out.push(p);
        if !inside(p) {
            break;
        }
        if out.len() > 8 && (p - u0).length() < step {
            out.pop();
            return (out, true);
        }
        u = p;
    }
    (out, false)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::circle_average;

    fn pair(p: (f64, f64), angle: f64) -> Pnp {
        Pnp {
            p: DVec2::new(p.0, p.1),
            n: DVec2::from_angle(angle),
        }
    }

    /// On a grid of pairs, the selected circle passes through both points
    /// and through `circle_average`'s `p_ω` for ω from −1 to 2 (−1/8 and
    /// 9/8 included), and the other candidate misses `p_½`.
    #[test]
    fn the_selected_circle_carries_every_average() {
        let omegas = [-1.0, -0.125, 0.0, 0.25, 0.5, 0.9, 1.125, 2.0];
        let mut arcs = 0;
        for k in 0..40 {
            let k = f64::from(k);
            let a = pair((0.3 * k.sin(), -0.2 * k), 0.37 * k);
            let b = pair((2.0 + k.cos(), 1.0 + 0.1 * k), 0.37 * k + 0.05 + 0.07 * k);
            let c = average_construction(a, b);
            if c.case != AverageCase::Arc {
                continue;
            }
            arcs += 1;
            let circle = c.circle().unwrap();
            let on =
                |p: DVec2, circle: Circle| ((p - circle.centre).length() - circle.radius).abs();
            assert!(on(a.p, circle) < 1e-9 * circle.radius);
            assert!(on(b.p, circle) < 1e-9 * circle.radius);
            for w in omegas {
                let p = circle_average(a, b, w).unwrap().p;
                assert!(on(p, circle) < 1e-9 * circle.radius, "k {k}, ω {w}");
            }
            let other = c.candidates.unwrap()[1 - c.selected.unwrap()];
            let half = circle_average(a, b, 0.5).unwrap().p;
            assert!(on(half, other) > 1e-6 * other.radius);
        }
        assert!(arcs >= 35, "{arcs}");
    }

    #[test]
    fn special_cases_are_named() {
        let a = pair((0.0, 0.0), 0.5);
        assert_eq!(
            average_construction(a, pair((1.0, 0.0), 0.5)).case,
            AverageCase::Parallel
        );
        assert_eq!(
            average_construction(a, pair((1.0, 0.0), 0.5 + std::f64::consts::PI)).case,
            AverageCase::Opposite
        );
        assert_eq!(
            average_construction(a, pair((0.0, 0.0), 1.0)).case,
            AverageCase::SamePoint
        );
        let arc = average_construction(a, pair((1.0, 0.0), 1.0));
        assert_eq!(arc.case, AverageCase::Arc);
        assert!((arc.theta - 0.5).abs() < 1e-15);
        assert_eq!(
            AverageCase::Parallel.name(),
            "parallel normals: the segment"
        );
    }
}
