//! The drawing: curves of point-normal pairs with their settings.
//!
//! This is the document that files store, the CLI refines and renders, and the
//! editor edits. It holds no view state (camera, selection, hover): that lives
//! in the editor. Keys of a file that this crate does not know are kept in
//! `extra` and written back.

use serde_json::{Map, Value, json};

use crate::geom::{self, Corner, DVec2, GeomError, Pnp, Polygon, Refined, Scheme};

/// How many levels a curve is refined by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Levels {
    /// Chosen from the zoom: refine until segments are about half a pixel long
    /// (see [`Levels::resolve`]). The default.
    #[default]
    Auto,
    /// Exactly this many levels.
    Fixed(u32),
}

impl Levels {
    /// The deepest level [`Levels::Auto`] ever picks.
    pub const AUTO_MAX: u32 = 12;

    /// The number of levels to use for a polygon of `pnps`, drawn at
    /// `pixels_per_unit` screen pixels per canvas unit.
    ///
    /// `Auto` halves the longest control edge until it is below half a pixel:
    /// refinement shrinks edges by about ½ per level (paper, Lemma 3.1). It
    /// never exceeds [`Levels::AUTO_MAX`], and never lets the refined polygon
    /// exceed `budget` pairs (at least one level is kept where possible).
    #[must_use]
    pub fn resolve(
        self,
        pnps: &[Pnp],
        closed: bool,
        scheme: Scheme,
        pixels_per_unit: f64,
        budget: usize,
    ) -> u32 {
        match self {
            Self::Fixed(levels) => levels,
            Self::Auto => {
                let longest = longest_edge(pnps, closed).map_or(0.0, |(len, _)| len);
                Self::auto_levels(longest, pnps.len(), closed, scheme, pixels_per_unit, budget)
            }
        }
    }

    /// [`Levels::Auto`]'s choice for a polygon of `n` pairs whose longest
    /// control edge is `longest` canvas units (see [`Levels::resolve`]): a
    /// caller that keeps the longest edge up to date need not look at every
    /// edge again.
    #[must_use]
    pub fn auto_levels(
        longest: f64,
        n: usize,
        closed: bool,
        scheme: Scheme,
        pixels_per_unit: f64,
        budget: usize,
    ) -> u32 {
        let mut levels = 0;
        let mut len = longest * pixels_per_unit;
        while len.is_finite() && len > 0.5 && levels < Self::AUTO_MAX {
            if levels >= 1 && geom::smooth_len(n, closed, scheme, levels + 1) > budget {
                break;
            }
            len *= 0.5;
            levels += 1;
        }
        levels
    }
}

/// The one of `own` and `comparison` whose levels make more pairs, the
/// larger [`LevelSupport::open_extra`](geom::LevelSupport::open_extra), `own`
/// on a tie: the rule of [`Curve::budget_scheme`], for a caller whose
/// comparison scheme is not the curve's own (the render's options).
#[must_use]
pub fn budget_scheme(own: Scheme, comparison: Scheme) -> Scheme {
    if comparison.support().open_extra > own.support().open_extra {
        comparison
    } else {
        own
    }
}

/// The number of control edges of a polygon of `n` pairs: edge `j` runs from
/// pair `j` to pair `j + 1`, and a closed polygon's last edge back to pair 0.
///
/// A closed polygon of fewer than three pairs has no closing edge (its
/// closing edge would retrace edge 0, or be a single pair's zero-length
/// loop): it is drawn, hit-tested and checked as an open one. This is the one
/// rule the refine cache, the degenerate-edge check and the canvas share.
#[must_use]
pub fn edge_count(n: usize, closed: bool) -> usize {
    if closed && n > 2 {
        n
    } else {
        n.saturating_sub(1)
    }
}

/// The length of control edge `edge` (see [`edge_count`]), in canvas units.
///
/// # Panics
/// When `edge` is not an edge of `pnps`.
#[must_use]
pub fn edge_length(pnps: &[Pnp], edge: usize) -> f64 {
    let next = if edge + 1 == pnps.len() { 0 } else { edge + 1 };
    pnps[edge].p.distance(pnps[next].p)
}

/// The longest control edge: its length and its index (the first of equal
/// ones), or `None` for a polygon without edges. Edges of NaN length (from
/// NaN coordinates) are passed over.
#[must_use]
pub fn longest_edge(pnps: &[Pnp], closed: bool) -> Option<(f64, usize)> {
    let mut best: Option<(f64, usize)> = None;
    for edge in 0..edge_count(pnps.len(), closed) {
        let len = edge_length(pnps, edge);
        if len.is_nan() {
            continue;
        }
        if best.is_none_or(|(b, _)| len > b) {
            best = Some((len, edge));
        }
    }
    best
}

/// One control polygon with its settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// A display name; may be empty.
    pub name: String,
    /// Whether the polygon is closed (its last pair joins its first).
    pub closed: bool,
    /// The control pairs, in canvas coordinates, with unit normals. At a
    /// corner, the pair's normal is the *incoming* one.
    pub pnps: Vec<Pnp>,
    /// The corners: sharp points where the curve leaves with another normal
    /// ([`Corner::out`], the outgoing one), sorted by index, each index once,
    /// never the first or last point of an open polygon (the file readers
    /// refuse what breaks that). Empty: the curve is smooth all round. See
    /// [`geom::refine`] for how a polygon with corners refines.
    pub corners: Vec<Corner>,
    /// The curve's own scheme, one of [`SchemeKind::own`](geom::SchemeKind::own)
    /// (MLR, M4Pt or DS4Pt).
    pub scheme: Scheme,
    /// The scheme the curve is compared with (the dashed overlay, the right
    /// half of the side-by-side view, `render --comparison`'s partner): any
    /// scheme of [`SchemeKind::ALL`](geom::SchemeKind::ALL), with any `m` in
    /// its range. `None` is the default, the twin of [`Curve::scheme`]
    /// ([`Scheme::twin`]), which follows the own scheme when that changes;
    /// `Some` is kept as given, even when it names the twin (a file that
    /// names it explicitly keeps it). See [`Curve::comparison_scheme`].
    pub comparison: Option<Scheme>,
    /// The refinement depth.
    pub levels: Levels,
    /// Keys of this curve's file object that this crate does not interpret.
    pub extra: Map<String, Value>,
}

impl Curve {
    /// A curve with default settings: MLR with `m = 3`, automatic levels.
    #[must_use]
    pub fn new(closed: bool, pnps: Vec<Pnp>) -> Self {
        Self {
            name: String::new(),
            closed,
            pnps,
            corners: Vec::new(),
            scheme: Scheme::mlr(3),
            comparison: None,
            levels: Levels::Auto,
            extra: Map::new(),
        }
    }

    /// The scheme the curve is compared with: [`Curve::comparison`] when
    /// set, else the twin of its own scheme.
    ///
    /// ```
    /// use pnp_sketch::drawing::Curve;
    /// use pnp_sketch::geom::Scheme;
    /// let mut c = Curve::new(false, Vec::new());
    /// assert_eq!(c.comparison_scheme(), Scheme::Llr { m: 3 });
    /// c.comparison = Some(Scheme::mlr(5));
    /// assert_eq!(c.comparison_scheme(), Scheme::mlr(5));
    /// ```
    #[must_use]
    pub fn comparison_scheme(&self) -> Scheme {
        self.comparison.unwrap_or_else(|| self.scheme.twin())
    }

    /// The one of the curve's two schemes, its own and its comparison scheme,
    /// whose levels make more pairs: what [`Levels::Auto`] budgets for, so
    /// that neither refined curve exceeds the budget. A closed polygon makes
    /// `2n` pairs a level with every scheme, an open one
    /// `2n − 1 + open_extra` ([`LevelSupport::open_extra`](geom::LevelSupport::open_extra)):
    /// the larger `open_extra` wins, the own scheme on a tie.
    #[must_use]
    pub fn budget_scheme(&self) -> Scheme {
        budget_scheme(self.scheme, self.comparison_scheme())
    }

    /// The curve refined by its own scheme (or, when `comparison`, by its
    /// comparison scheme, [`Curve::comparison_scheme`]) for `levels` levels.
    ///
    /// A curve with corners refines as the chain of open pieces between them
    /// ([`geom::refine`] of [`Curve::polygon`]), one polyline with each
    /// corner point once; a closed curve with corners then starts at its
    /// first corner. [`Curve::refine_chain`] says where the corners are in it.
    ///
    /// # Errors
    /// Whatever [`geom::refine`] returns.
    pub fn refine(&self, comparison: bool, levels: u32) -> Result<Vec<Pnp>, GeomError> {
        Ok(self.refine_chain(comparison, levels)?.pnps)
    }

    /// [`Curve::refine`] with the corners' places in the refined polyline
    /// and their refined outgoing normals.
    ///
    /// # Errors
    /// Whatever [`geom::refine`] returns.
    pub fn refine_chain(&self, comparison: bool, levels: u32) -> Result<Refined, GeomError> {
        let scheme = if comparison {
            self.comparison_scheme()
        } else {
            self.scheme
        };
        geom::refine(self.polygon(), scheme, levels)
    }

    /// The curve's control polygon for the geometry: its pairs, `closed`
    /// and its corners. The one way from a drawing's curve to [`geom`]
    /// ([`geom::refine`], [`geom::analysis`], [`geom::outline()`]).
    #[must_use]
    pub fn polygon(&self) -> Polygon<'_> {
        Polygon::new(&self.pnps, self.closed).with_corners(&self.corners)
    }

    /// The number of pairs [`Curve::refine`] makes with `scheme` and
    /// `levels` ([`geom::refined_len`] of [`Curve::polygon`]).
    #[must_use]
    pub fn refined_len(&self, scheme: Scheme, levels: u32) -> usize {
        geom::refined_len(self.polygon(), scheme, levels)
    }

    /// Whether `index` is a corner.
    #[must_use]
    pub fn is_corner(&self, index: usize) -> bool {
        self.corners.iter().any(|c| c.index == index)
    }

    /// Keeps the corners true to the pairs after a pair was inserted before
    /// `index`: the corners at or after it move up by one.
    pub fn corners_after_insert(&mut self, index: usize) {
        for c in &mut self.corners {
            if c.index >= index {
                c.index += 1;
            }
        }
    }

    /// Keeps the corners true to the pairs after the pairs with
    /// `keep[i] == false` were deleted: a deleted point's corner goes, the
    /// others move down; then [`Curve::drop_stray_corners`].
    pub fn corners_after_delete(&mut self, keep: &[bool]) {
        self.corners
            .retain(|c| keep.get(c.index).copied().unwrap_or(false));
        for c in &mut self.corners {
            c.index -= keep[..c.index].iter().filter(|&&k| !k).count();
        }
        self.drop_stray_corners();
    }

    /// Drops the corners that are no corners of the polygon as it is now: out
    /// of range, or at an end of an open polygon (after opening it, or
    /// deleting points).
    pub fn drop_stray_corners(&mut self) {
        let n = self.pnps.len();
        let closed = self.closed;
        self.corners
            .retain(|c| c.index < n && (closed || (c.index != 0 && c.index + 1 != n)));
    }
}

/// A whole drawing: several curves.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Drawing {
    /// The curves, in drawing order.
    pub curves: Vec<Curve>,
    /// Top-level keys of the file that this crate does not interpret.
    pub extra: Map<String, Value>,
}

impl Drawing {
    /// Whether every coordinate of every curve is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.curves
            .iter()
            .all(|c| c.pnps.iter().all(Pnp::is_finite))
    }

    /// The bounding box `(min, max)` of all control points, or `None` for a
    /// drawing without points.
    #[must_use]
    pub fn bounds(&self) -> Option<(geom::DVec2, geom::DVec2)> {
        let mut points = self.curves.iter().flat_map(|c| c.pnps.iter().map(|q| q.p));
        let first = points.next()?;
        Some(points.fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p))))
    }
}

/// The key of [`Drawing::extra`] that holds the background image settings
/// ([`Background`]).
pub const BACKGROUND_KEY: &str = "background";

/// The background image settings kept in the document under
/// [`BACKGROUND_KEY`]: an image file placed on the canvas (the editor shows
/// it behind the curves, and exports paint it).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Background {
    /// The image file, relative to the document's folder when it has one.
    pub path: String,
    /// Canvas position of the image's top-left corner.
    pub x: f64,
    /// Canvas position of the image's top-left corner.
    pub y: f64,
    /// Canvas units per image pixel.
    pub scale: f64,
    /// Opacity, 0 to 1.
    pub opacity: f64,
}

impl Background {
    /// The background of `drawing`, if it has a valid one.
    #[must_use]
    pub fn of(drawing: &Drawing) -> Option<Self> {
        let b: Self = serde_json::from_value(drawing.extra.get(BACKGROUND_KEY)?.clone()).ok()?;
        (b.x.is_finite() && b.y.is_finite() && b.scale.is_finite() && b.scale > 0.0).then_some(
            Self {
                opacity: if b.opacity.is_finite() {
                    b.opacity.clamp(0.0, 1.0)
                } else {
                    1.0
                },
                ..b
            },
        )
    }

    /// The value stored in the document.
    #[must_use]
    pub fn to_value(&self) -> Value {
        json!({
            "path": self.path,
            "x": self.x,
            "y": self.y,
            "scale": self.scale,
            "opacity": self.opacity,
        })
    }
}

/// The canvas rectangle of a background image of `size` pixels.
#[must_use]
pub fn background_rect_canvas(bg: &Background, size: [usize; 2]) -> (DVec2, DVec2) {
    let w = size[0] as f64 * bg.scale;
    let h = size[1] as f64 * bg.scale;
    (DVec2::new(bg.x, bg.y - h), DVec2::new(bg.x + w, bg.y))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::DVec2;

    /// A closed square with corners at 1 and 3.
    fn cornered_square() -> Curve {
        let p = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
        let mut c = Curve::new(true, p.iter().map(|&p| Pnp { p, n: DVec2::Y }).collect());
        c.corners = vec![
            Corner {
                index: 1,
                out: DVec2::X,
            },
            Corner {
                index: 3,
                out: DVec2::NEG_X,
            },
        ];
        c
    }

    #[test]
    fn corners_follow_inserts_deletes_and_opening() {
        let mut c = cornered_square();
        // Insert before 1: both corners move up.
        c.pnps.insert(1, c.pnps[0]);
        c.corners_after_insert(1);
        assert_eq!(
            c.corners.iter().map(|k| k.index).collect::<Vec<_>>(),
            [2, 4]
        );
        assert_eq!(c.corners[0].out, DVec2::X);
        // Delete points 0 and 4 (a corner): the other moves down by one.
        let keep = [false, true, true, true, false];
        let mut k = keep.iter();
        c.pnps.retain(|_| *k.next().unwrap());
        c.corners_after_delete(&keep);
        assert_eq!(
            c.corners,
            [Corner {
                index: 1,
                out: DVec2::X
            }]
        );
        // Opening keeps an inner corner, drops one at an end.
        let mut c = cornered_square();
        c.closed = false;
        c.drop_stray_corners();
        assert_eq!(c.corners.iter().map(|k| k.index).collect::<Vec<_>>(), [1]);
        c.pnps.truncate(2);
        c.drop_stray_corners();
        assert!(c.corners.is_empty());
    }

    #[test]
    fn refine_goes_through_the_corners() {
        let c = cornered_square();
        let chain = c.refine_chain(false, 2).unwrap();
        assert_eq!(c.refine(false, 2).unwrap(), chain.pnps);
        assert_eq!(chain.pnps.len(), c.refined_len(c.scheme, 2));
        // The closed chain starts at its first corner, (1, 0).
        assert_eq!(chain.pnps[0].p, DVec2::X);
        assert_eq!(chain.pnps[chain.corners[1].index].p, DVec2::Y);
        assert!(c.is_corner(3) && !c.is_corner(0));
    }

    #[test]
    fn auto_levels_follow_the_zoom_and_the_budget() {
        let pnps: Vec<Pnp> = (0..4)
            .map(|i| Pnp {
                p: DVec2::new(i as f64 * 10.0, 0.0),
                n: DVec2::Y,
            })
            .collect();
        let scheme = Scheme::mlr(3);
        // 10 units at 1 px/unit: 10 → 5 → 2.5 → 1.25 → 0.625 → 0.3125: 5 levels.
        assert_eq!(Levels::Auto.resolve(&pnps, false, scheme, 1.0, 1 << 20), 5);
        // Zooming in by 4 needs two more.
        assert_eq!(Levels::Auto.resolve(&pnps, false, scheme, 4.0, 1 << 20), 7);
        // The budget caps it.
        let capped = Levels::Auto.resolve(&pnps, false, scheme, 4.0, 100);
        assert!(geom::smooth_len(4, false, scheme, capped) <= 100);
        assert!(capped >= 1);
        assert_eq!(Levels::Fixed(2).resolve(&pnps, false, scheme, 4.0, 10), 2);
        assert_eq!(Levels::Auto.resolve(&pnps, false, scheme, f64::NAN, 10), 0);
    }

    #[test]
    fn the_budget_rule_takes_the_larger_open_extra_and_the_own_scheme_on_a_tie() {
        // MLR/LLR add m − 1 pairs a level at open ends, the 4-point schemes
        // none: MLR(8) adds 7, LLR(3) 2.
        let (mlr8, llr3) = (Scheme::mlr(8), Scheme::Llr { m: 3 });
        assert_eq!(budget_scheme(llr3, mlr8), mlr8);
        assert_eq!(budget_scheme(mlr8, llr3), mlr8);
        // A tie (both add nothing) keeps the own scheme.
        assert_eq!(budget_scheme(Scheme::m4pt(), Scheme::L4pt), Scheme::m4pt());
        assert_eq!(budget_scheme(Scheme::L4pt, Scheme::m4pt()), Scheme::L4pt);
    }

    #[test]
    fn auto_levels_budget_for_the_larger_of_the_two_schemes() {
        let pnps: Vec<Pnp> = (0..4)
            .map(|i| Pnp {
                p: DVec2::new(i as f64 * 10.0, 0.0),
                n: DVec2::Y,
            })
            .collect();
        let mut c = Curve::new(false, pnps);
        c.scheme = Scheme::mlr(1);
        assert_eq!(c.budget_scheme(), Scheme::mlr(1));
        c.comparison = Some(Scheme::mlr(8));
        assert_eq!(c.budget_scheme(), Scheme::mlr(8));
        let budget = 300;
        let resolve = |scheme| Levels::Auto.resolve(&c.pnps, false, scheme, 4.0, budget);
        // Budgeting for the own scheme alone lets the comparison overflow …
        let own = resolve(c.scheme);
        assert!(geom::smooth_len(4, false, Scheme::mlr(8), own) > budget);
        // … budgeting for the larger keeps both within it.
        let both = resolve(c.budget_scheme());
        assert_eq!(both, 4);
        assert!(geom::smooth_len(4, false, Scheme::mlr(8), both) <= budget);
        // A 4-point comparison makes fewer pairs: the own scheme counts.
        c.scheme = Scheme::mlr(3);
        c.comparison = Some(Scheme::L4pt);
        assert_eq!(c.budget_scheme(), Scheme::mlr(3));
        // Closed: all the same (2n a level); the own scheme.
        c.closed = true;
        c.comparison = Some(Scheme::Llr { m: 8 });
        assert_eq!(
            geom::smooth_len(4, true, c.budget_scheme(), 5),
            geom::smooth_len(4, true, Scheme::Llr { m: 8 }, 5)
        );
    }

    #[test]
    fn a_closed_polygon_needs_three_pairs_for_a_closing_edge() {
        assert_eq!(edge_count(0, false), 0);
        assert_eq!(edge_count(1, true), 0);
        assert_eq!(edge_count(2, true), 1);
        assert_eq!(edge_count(2, false), 1);
        assert_eq!(edge_count(3, true), 3);
        assert_eq!(edge_count(3, false), 2);
        let two = [
            Pnp {
                p: DVec2::ZERO,
                n: DVec2::Y,
            },
            Pnp {
                p: DVec2::X,
                n: DVec2::Y,
            },
        ];
        assert_eq!(longest_edge(&two, true), Some((1.0, 0)));
        assert_eq!(longest_edge(&two[..1], true), None);
    }
}
