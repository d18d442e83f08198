//! The refined curves, cached per polygon, and the degenerate data found in
//! the control polygons.
//!
//! A curve is refined again only when its pairs, its settings or its resolved
//! number of levels (which follows the zoom for [`Levels::Auto`]) change.

use crate::doc::{Curve, Levels};
use crate::geom::{self, GeomError, Pnp, Scheme};

/// How many refined pairs one curve may have at [`Levels::Auto`].
pub const AUTO_BUDGET: usize = 1 << 17;

/// The deepest fixed level the editor offers.
pub const MAX_FIXED_LEVELS: u32 = 12;

/// What is wrong with one control edge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Problem {
    /// The normals at the edge's two ends are opposite (θ = π): the circle
    /// average is undefined.
    OppositeNormals,
    /// The edge's two points coincide.
    CoincidentPoints,
}

/// A problem at the control edge from point `edge` to the next one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EdgeIssue {
    /// The index of the edge's first point.
    pub edge: usize,
    /// What is wrong.
    pub problem: Problem,
}

/// One refined curve.
#[derive(Debug, Clone, Default)]
pub struct Refined {
    /// The refined pairs (all finite). Empty when nothing could be refined.
    pub pnps: Vec<Pnp>,
    /// The number of levels actually shown: fewer than asked when a deeper
    /// level failed.
    pub levels: u32,
    /// Why the asked-for level could not be reached, if it could not.
    pub error: Option<GeomError>,
}

impl Refined {
    fn compute(curve: &Curve, scheme: Scheme, levels: u32) -> Self {
        match geom::refine(&curve.pnps, curve.closed, scheme, levels) {
            Ok(pnps) => Self::finite(pnps, levels, None),
            Err(error) => {
                // Show the deepest level that still works.
                let ok_levels = match error {
                    GeomError::RefineOppositeNormals { level, .. } => level.saturating_sub(1),
                    _ => 0,
                };
                let pnps =
                    geom::refine(&curve.pnps, curve.closed, scheme, ok_levels).unwrap_or_default();
                Self::finite(pnps, ok_levels, Some(error))
            }
        }
    }

    fn finite(pnps: Vec<Pnp>, levels: u32, error: Option<GeomError>) -> Self {
        if pnps.iter().all(Pnp::is_finite) {
            Self {
                pnps,
                levels,
                error,
            }
        } else {
            Self {
                pnps: Vec::new(),
                levels: 0,
                error: error.or(Some(GeomError::NonFinite { index: 0 })),
            }
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
struct Key {
    pnps: Vec<Pnp>,
    closed: bool,
    scheme: Scheme,
    levels: u32,
}

/// The cached refinements and issues of one curve.
#[derive(Debug, Clone, Default)]
pub struct CurveCache {
    key: Option<Key>,
    /// The curve by its own (modified) scheme.
    pub modified: Refined,
    /// The curve by the linear twin of its scheme.
    pub linear: Refined,
    /// Degenerate control edges.
    pub issues: Vec<EdgeIssue>,
}

impl CurveCache {
    /// Brings the cache up to date for `curve` at `levels` levels; returns
    /// whether it recomputed.
    pub fn update(&mut self, curve: &Curve, levels: u32) -> bool {
        let fresh = self.key.as_ref().is_some_and(|k| {
            k.levels == levels
                && k.closed == curve.closed
                && k.scheme == curve.scheme
                && k.pnps == curve.pnps
        });
        if fresh {
            return false;
        }
        self.modified = Refined::compute(curve, curve.scheme, levels);
        self.linear = Refined::compute(curve, curve.scheme.twin(), levels);
        self.issues = edge_issues(&curve.pnps, curve.closed);
        self.key = Some(Key {
            pnps: curve.pnps.clone(),
            closed: curve.closed,
            scheme: curve.scheme,
            levels,
        });
        true
    }
}

/// The levels to refine `curve` by at `pixels_per_unit` physical pixels per
/// canvas unit.
#[must_use]
pub fn resolve_levels(curve: &Curve, pixels_per_unit: f64) -> u32 {
    match curve.levels {
        Levels::Fixed(l) => l.min(MAX_FIXED_LEVELS),
        Levels::Auto => curve.levels.resolve(
            &curve.pnps,
            curve.closed,
            curve.scheme,
            pixels_per_unit,
            AUTO_BUDGET,
        ),
    }
}

/// The control edges with opposite normals or coincident points.
#[must_use]
pub fn edge_issues(pnps: &[Pnp], closed: bool) -> Vec<EdgeIssue> {
    let n = pnps.len();
    let edges = if closed && n > 2 {
        n
    } else {
        n.saturating_sub(1)
    };
    let scale = pnps
        .iter()
        .map(|q| q.p.abs().max_element())
        .fold(1.0_f64, f64::max);
    let mut out = Vec::new();
    for edge in 0..edges {
        let a = pnps[edge];
        let b = pnps[(edge + 1) % n];
        if a.p.distance(b.p) <= 1e-12 * scale {
            out.push(EdgeIssue {
                edge,
                problem: Problem::CoincidentPoints,
            });
        }
        if a.n.dot(b.n) <= -1.0 + 1e-12 {
            out.push(EdgeIssue {
                edge,
                problem: Problem::OppositeNormals,
            });
        }
    }
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::geom::DVec2;

    fn pnp(x: f64, y: f64, nx: f64, ny: f64) -> Pnp {
        Pnp::new(DVec2::new(x, y), DVec2::new(nx, ny)).unwrap()
    }

    #[test]
    fn opposite_normals_are_reported_and_the_rest_still_refines() {
        let curve = Curve::new(
            false,
            vec![
                pnp(0.0, 0.0, 0.0, 1.0),
                pnp(1.0, 0.0, 0.0, 1.0),
                pnp(2.0, 0.0, 0.0, -1.0),
                pnp(2.0, 0.0, 1.0, 0.0),
            ],
        );
        let issues = edge_issues(&curve.pnps, curve.closed);
        assert_eq!(
            issues,
            vec![
                EdgeIssue {
                    edge: 1,
                    problem: Problem::OppositeNormals
                },
                EdgeIssue {
                    edge: 2,
                    problem: Problem::CoincidentPoints
                }
            ]
        );
        let mut cache = CurveCache::default();
        assert!(cache.update(&curve, 4));
        assert!(cache.modified.error.is_some());
        assert!(cache.modified.levels < 4);
        assert!(cache.modified.pnps.len() >= 4);
        // The linear twin never fails.
        assert!(cache.linear.error.is_none());
        assert_eq!(
            cache.linear.pnps.len(),
            geom::refined_len(4, false, Scheme::Llr { m: 3 }, 4)
        );
        // Nothing changed: no recompute.
        assert!(!cache.update(&curve, 4));
        assert!(cache.update(&curve, 3));
    }
}
