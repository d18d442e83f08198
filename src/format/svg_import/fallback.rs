//! What the import falls back to where the polygon of a subpath cannot be
//! made whole: the subpath cut at its corners, each run its own curve, and
//! pairs sampled on the exact geometry where a run's fit misses the
//! tolerance (see [`super::import_svg`]).

use super::piece::Piece;
use super::{CORNER_ANGLE, Subpath};
use crate::drawing::Curve;
use crate::geom::{DVec2, Pnp, Scheme};

/// Whether the tangent jumps at the join of `a` into `b`.
fn is_corner(a: &Piece, b: &Piece) -> bool {
    match (a.end_tangent(), b.start_tangent()) {
        (Some(u), Some(v)) => u.perp_dot(v).atan2(u.dot(v)).abs() > CORNER_ANGLE,
        _ => false,
    }
}

/// For each piece of `sp`, whether a corner is at its start.
fn corners_before(sp: &Subpath) -> Vec<bool> {
    let n = sp.pieces.len();
    (0..n)
        .map(|i| {
            if i == 0 {
                sp.closed && is_corner(&sp.pieces[n - 1], &sp.pieces[0])
            } else {
                is_corner(&sp.pieces[i - 1], &sp.pieces[i])
            }
        })
        .collect()
}

/// The runs between corners: `(pieces, closed)`; with `corners` false,
/// the whole subpath as one run.
pub(super) fn cut_runs(sp: &Subpath, corners: bool) -> Vec<(Vec<Piece>, bool)> {
    let n = sp.pieces.len();
    let corner_before = if corners {
        corners_before(sp)
    } else {
        vec![false; n]
    };
    if !corner_before.iter().any(|&c| c) {
        return vec![(sp.pieces.clone(), sp.closed)];
    }
    // Start at a corner (a closed subpath) or at the beginning (open).
    let first = if sp.closed {
        corner_before.iter().position(|&c| c).unwrap_or(0)
    } else {
        0
    };
    let mut out: Vec<(Vec<Piece>, bool)> = Vec::new();
    let mut run = Vec::new();
    for k in 0..n {
        let i = (first + k) % n;
        if corner_before[i] && !run.is_empty() {
            out.push((std::mem::take(&mut run), false));
        }
        run.push(sp.pieces[i]);
    }
    if !run.is_empty() {
        out.push((run, false));
    }
    out
}

/// The fallback for a run the fit cannot bring within `tol` in its pair
/// budget: pairs sampled on the exact geometry (a cubic evenly in `t`
/// with chords within `tol/4`, a line in steps of about `10·tol`), each
/// normal the exact tangent turned a quarter counter-clockwise, under
/// M4Pt, which interpolates the samples and keeps collinear pairs with
/// equal normals on their line.
pub(super) fn sampled_curve(pieces: &[Piece], closed: bool, tol: f64) -> Curve {
    let mut pnps: Vec<Pnp> = Vec::new();
    let mut push = |p: DVec2, t: Option<DVec2>| {
        if let Some(t) = t
            && pnps.last().is_none_or(|q| q.p != p)
        {
            pnps.push(Pnp { p, n: t.perp() });
        }
    };
    for (k, piece) in pieces.iter().enumerate() {
        if k == 0 {
            push(piece.start(), piece.start_tangent());
        }
        match *piece {
            Piece::Line(a, b) => {
                // Steps of about 10ε, near the arcs' own, so that the
                // 4-point rule sees even spacing where a side meets a bend.
                let n = (a.distance(b) / (10.0 * tol)).ceil().clamp(1.0, 1e4) as usize;
                for i in 1..=n {
                    push(a.lerp(b, i as f64 / n as f64), piece.end_tangent());
                }
            }
            Piece::Cubic(..) => {
                let m = piece.second_derivative_bound();
                let n = (m / (2.0 * tol)).sqrt().ceil().clamp(1.0, 1e5) as usize;
                for i in 1..=n {
                    let t = i as f64 / n as f64;
                    push(
                        piece.at(t),
                        piece.tangent_at(t).or_else(|| piece.end_tangent()),
                    );
                }
            }
        }
    }
    if closed && pnps.len() > 1 && pnps.first().map(|q| q.p) == pnps.last().map(|q| q.p) {
        pnps.pop();
    }
    let mut curve = Curve::new(closed, pnps);
    curve.scheme = Scheme::m4pt();
    curve
}
