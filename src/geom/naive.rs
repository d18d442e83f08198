//! The paper's naive initial normals (section 3.3), for a polygon given
//! without normals.
//!
//! For the edge `pᵢ → pᵢ₊₁` with direction `dᵢ = pᵢ₊₁ − pᵢ` and length
//! `|dᵢ|`, the edge normal `vᵢ` is the unit vector with `vᵢ × dᵢ > 0`, that is
//! `dᵢ` turned clockwise by 90°: `vᵢ = (dᵢ.y, −dᵢ.x) / |dᵢ|`. For a polygon
//! running counter-clockwise the edge normals point outwards.
//!
//! The normal at an inner vertex is the geodesic average of its two edge
//! normals, weighted towards the *shorter* edge:
//!
//! ```text
//! nᵢ = GA(vᵢ₋₁, vᵢ; |dᵢ₋₁| / (|dᵢ₋₁| + |dᵢ|))
//! ```
//!
//! # Decided cases
//!
//! * The end vertices of an open polygon take the normal of their only edge.
//! * A closed polygon treats every vertex as inner, cyclically.
//! * An empty polygon has no normals. A single point has no edge; it gets the
//!   normal `+y`, `(0, 1)`, so that a polygon being started has a normal to show.
//! * A zero-length edge (two equal consecutive points) is
//!   [`GeomError::ZeroLengthEdge`].
//! * A vertex where the polygon folds back by exactly 180°, so that its two edge
//!   normals are opposite, is [`GeomError::FoldBack`]. A closed polygon of two
//!   points folds back at point 0.

use glam::DVec2;

use super::GeomError;
use super::average::{geodesic_with, rotation_between};

/// The naive normals of the polygon `points`, one unit normal per point.
///
/// ```
/// use pnp_sketch::geom::{naive_normals, DVec2};
/// // A counter-clockwise unit square gets outward diagonal normals.
/// let square = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
/// let normals = naive_normals(&square, true)?;
/// let s = std::f64::consts::FRAC_1_SQRT_2;
/// assert!((normals[0] - DVec2::new(-s, -s)).length() < 1e-15);
/// assert!((normals[2] - DVec2::new(s, s)).length() < 1e-15);
/// // Open: the ends take the normal of their edge.
/// let open = naive_normals(&square[..2], false)?;
/// assert_eq!(open, vec![DVec2::new(0.0, -1.0); 2]);
/// # Ok::<(), pnp_sketch::geom::GeomError>(())
/// ```
///
/// # Errors
/// [`GeomError::NonFinite`], [`GeomError::ZeroLengthEdge`] and
/// [`GeomError::FoldBack`], each naming the index (see the module docs).
pub fn naive_normals(points: &[DVec2], closed: bool) -> Result<Vec<DVec2>, GeomError> {
    if let Some(index) = points.iter().position(|p| !p.is_finite()) {
        return Err(GeomError::NonFinite { index });
    }
    let n = points.len();
    match n {
        0 => return Ok(Vec::new()),
        1 => return Ok(vec![DVec2::Y]),
        _ => {}
    }
    let edge_count = if closed { n } else { n - 1 };
    // (unit edge normal, edge length) for every edge i → i+1.
    let edges: Vec<(DVec2, f64)> = (0..edge_count)
        .map(|i| {
            let d = points[(i + 1) % n] - points[i];
            let len = d.length();
            if len == 0.0 {
                // |d| can underflow to 0 only for d = 0 or subnormal d; both
                // have no usable direction.
                Err(GeomError::ZeroLengthEdge { index: i })
            } else {
                Ok((DVec2::new(d.y, -d.x) / len, len))
            }
        })
        .collect::<Result<_, _>>()?;
    (0..n)
        .map(|i| {
            let before = if i > 0 {
                Some(edges[i - 1])
            } else if closed {
                Some(edges[n - 1])
            } else {
                None
            };
            let after = edges.get(i).copied();
            match (before, after) {
                (Some((v0, d0)), Some((v1, d1))) => {
                    let e = rotation_between(v0, v1).ok_or(GeomError::FoldBack { index: i })?;
                    Ok(geodesic_with(v0, v1, d0 / (d0 + d1), e))
                }
                (Some((v, _)), None) | (None, Some((v, _))) => Ok(v),
                (None, None) => Ok(DVec2::Y),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_favour_the_shorter_edge() {
        // Edge 0: (0,0)→(1,0), normal (0,−1), length 1.
        // Edge 1: (1,0)→(1,3), normal (1,0),  length 3.
        // Weight towards v₁ is 1/(1+3) = ¼ of the 90° turn: angle −90° + 22.5°.
        let pts = [DVec2::ZERO, DVec2::X, DVec2::new(1.0, 3.0)];
        let n = naive_normals(&pts, false).unwrap();
        assert_eq!(n[0], DVec2::new(0.0, -1.0));
        assert_eq!(n[2], DVec2::X);
        let expected = DVec2::from_angle((-90.0f64 + 22.5).to_radians());
        assert!((n[1] - expected).length() < 1e-15, "{:?}", n[1]);
    }

    #[test]
    fn regular_polygon_normals_are_radial() {
        let k = 7;
        let pts: Vec<DVec2> = (0..k)
            .map(|i| DVec2::from_angle(i as f64 * std::f64::consts::TAU / k as f64) * 3.0)
            .collect();
        let n = naive_normals(&pts, true).unwrap();
        for (p, n) in pts.iter().zip(&n) {
            assert!((*n - p.normalize()).length() < 1e-14);
        }
    }

    #[test]
    fn degenerate_polygons_name_the_index() {
        let dup = [DVec2::ZERO, DVec2::X, DVec2::X, DVec2::ONE];
        assert_eq!(
            naive_normals(&dup, false),
            Err(GeomError::ZeroLengthEdge { index: 1 })
        );
        let closed_dup = [DVec2::ZERO, DVec2::X, DVec2::ZERO];
        assert_eq!(
            naive_normals(&closed_dup, true),
            Err(GeomError::ZeroLengthEdge { index: 2 })
        );
        let fold = [DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::X];
        assert_eq!(
            naive_normals(&fold, false),
            Err(GeomError::FoldBack { index: 1 })
        );
        let nan = [DVec2::ZERO, DVec2::new(f64::NAN, 0.0)];
        assert_eq!(
            naive_normals(&nan, false),
            Err(GeomError::NonFinite { index: 1 })
        );
        assert_eq!(
            naive_normals(&[DVec2::ZERO, DVec2::X], true),
            Err(GeomError::FoldBack { index: 0 })
        );
    }

    #[test]
    fn tiny_polygons() {
        assert_eq!(naive_normals(&[], true), Ok(vec![]));
        assert_eq!(naive_normals(&[DVec2::ONE], false), Ok(vec![DVec2::Y]));
    }
}
