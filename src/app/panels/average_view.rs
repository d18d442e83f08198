//! The average view, a side-panel section (issue 21 §2): the circle average
//! of the selected edge drawn as the paper draws it (Figures 1 and 5), from
//! [`crate::geom::average_construction`]: both candidate circles (the other
//! one faint), the selected arc between the pairs (thick) and its extension
//! beyond them for ω in `[−1, 0)` and `(1, 2]`, both pairs with their
//! normals, and `p_ω` with `n_ω` for the ω of the slider; θ, the selection
//! and the special case by name.
//!
//! The pairs: the two selected points of the active polygon when two are
//! selected, else the edge from the one selected point to the next (to the
//! one before at an open polygon's end). Dragging either pair updates the
//! view, since it reads the document each frame.
//!
//! Below, **the scheme's primitive** for the edge ([`primitive_of`]), by the
//! active curve's own scheme: for MLR and M4Pt the arc above, named as
//! theirs; for `conic` what [`crate::geom::edge_conic`] reports, the very
//! rule the level runs (through the curve's corners: the edge's piece):
//! the rule by name, the patch's pairs (ringed), the branch of the fitted
//! conic through the edge ([`crate::geom::conic_branch`], traced within the
//! picture and so clipped to it; Conis draws the whole implicit conic, we
//! the branch that carries the new point), the new pair with its normal; for
//! LLR, L4Pt and DS4Pt their rule in words, saying that the arc is the
//! circle average's and not theirs, and, for L4Pt and DS4Pt at an edge with
//! a neighbour each side, the four pairs read (ringed), the pair the scheme
//! inserts (the scheme run on them) and what is exact and cheap: L4Pt's
//! cubic through the four points ([`l4pt_cubic`]), DS4Pt's circle through
//! the edge's points and the new one ([`circle_through`]). Two pairs that
//! are no edge have no primitive, and the view says so. For MLR and M4Pt
//! with the normal-consistent average ([`Primitive::Bezier`]) the Bézier
//! whose midpoint and own normal make the new pair, with its control
//! polygon. For Yang-LR and Yang-4Pt ([`Primitive::Yang`]) the rule in words and its construction
//! for the edge's new pair: the pairs read (ringed) with their weights, the
//! arc from each to the new normal's line ([`yang_arc_points`]), the line
//! through the linear point `Q` and the new pair moved along it. The labels keep to
//! glyphs the editor's font has (no subscripts).
//!
//! The picture's map is [`PictureTransform`], fitted to [`picture_extent`];
//! the view keeps the one it drew with under [`transform_id`], so a test
//! maps painted shapes back to canvas space with the same map.

use egui::{Color32, Pos2, Rect, Sense, Shape, Stroke, Vec2};

use crate::app::EditorApp;
use crate::drawing::Curve;
use crate::geom::{
    Average, AverageCase, ConsistentCurve, DVec2, EdgeConic, EdgeRule, Pnp, Scheme,
    YangConstruction, YangFailure, average_construction, circle_average, conic_branch, edge_conic,
    normal_consistent_average, yang_edge_construction,
};

/// The pairs the view shows, by index in the active polygon.
#[must_use]
pub fn pairs_of(selected: &[usize], len: usize, closed: bool) -> Option<(usize, usize)> {
    match *selected {
        [a, b] => Some((a, b)),
        [a] if a + 1 < len => Some((a, a + 1)),
        [a] if closed && len >= 2 => Some((a, 0)),
        [a] if a >= 1 => Some((a - 1, a)),
        _ => None,
    }
}

/// The points the view draws along the selected circle's arc for ω from
/// `from` to `to` (the circle average's `p_ω`, so exactly what the scheme
/// uses), `None` where the average is undefined.
#[must_use]
pub fn arc_points(a: Pnp, b: Pnp, from: f64, to: f64, count: usize) -> Option<Vec<DVec2>> {
    (0..=count)
        .map(|k| {
            let w = from + (to - from) * k as f64 / count.max(1) as f64;
            circle_average(a, b, w).ok().map(|q| q.p)
        })
        .collect()
}

/// The colour of `p_ω`'s marker and of `n_ω` (a test finds the marker by it).
pub const OMEGA_COLOUR: Color32 = Color32::from_rgb(210, 60, 40);

/// The radius of the pairs' markers in the picture, in points.
pub const MARKER_RADIUS: f32 = 4.0;

/// The accessible label of the picture (a test finds its rect by it).
pub const PICTURE_LABEL: &str = "Average view picture";

/// Where the slider's ω lives in egui's temporary data (an `f64`).
#[must_use]
pub fn omega_id() -> egui::Id {
    egui::Id::unique("average_view_omega")
}

/// Where the view keeps the [`PictureTransform`] of its last picture, in
/// egui's temporary data.
#[must_use]
pub fn transform_id() -> egui::Id {
    egui::Id::unique("average_view_transform")
}

/// The picture's map from canvas space (y up) to the screen (y down): a
/// uniform scale about a centre, `s = c_screen + k·(x − c_canvas)·(1, −1)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PictureTransform {
    /// The canvas point drawn at the rect's centre.
    pub centre_canvas: DVec2,
    /// The rect's centre, in screen points.
    pub centre_screen: Pos2,
    /// Screen points per canvas unit (positive).
    pub points_per_unit: f64,
}

impl PictureTransform {
    /// The map that fits the bounding box of `points_canvas`, enlarged by
    /// 30 %, into the square `rect_screen` (a box of zero size counts as
    /// `10⁻⁹`; no points: the origin).
    #[must_use]
    pub fn fit(points_canvas: &[DVec2], rect_screen: Rect) -> Self {
        let first = points_canvas.first().copied().unwrap_or(DVec2::ZERO);
        let (lo, hi) = points_canvas
            .iter()
            .filter(|p| p.is_finite())
            .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        let size = (hi - lo).max_element().max(1e-9) * 1.3;
        let side = f64::from(rect_screen.width().min(rect_screen.height()));
        Self {
            centre_canvas: 0.5 * (lo + hi),
            centre_screen: rect_screen.center(),
            points_per_unit: side / size,
        }
    }

    /// `pos_canvas` on the screen, `None` where that is not finite.
    #[must_use]
    pub fn screen_from_canvas(&self, pos_canvas: DVec2) -> Option<Pos2> {
        let s = (pos_canvas - self.centre_canvas) * self.points_per_unit;
        let q = self.centre_screen + Vec2::new(s.x as f32, -s.y as f32);
        (q.x.is_finite() && q.y.is_finite()).then_some(q)
    }

    /// The inverse map: the canvas point drawn at `pos_screen`.
    #[must_use]
    pub fn canvas_from_screen(&self, pos_screen: Pos2) -> DVec2 {
        let d = pos_screen - self.centre_screen;
        self.centre_canvas + DVec2::new(f64::from(d.x), -f64::from(d.y)) / self.points_per_unit
    }
}

/// The canvas points the picture of the circle average of `a` and `b`
/// fits: both points and the arc for ω from −1 to 2 (the chord alone where
/// the average is undefined).
#[must_use]
pub fn arc_extent(a: Pnp, b: Pnp) -> Vec<DVec2> {
    let mut points = arc_points(a, b, -1.0, 2.0, 96).unwrap_or_default();
    points.extend([a.p, b.p]);
    points
}

/// The colour of the conic scheme's edge conic, its patch pairs and its
/// new pair (a test finds the conic's polyline by it).
pub const CONIC_COLOUR: Color32 = Color32::from_rgb(200, 40, 160);

/// What the active curve's scheme builds at the shown edge (issue 21 §2:
/// "the local primitive that the scheme builds there").
#[derive(Debug, Clone, PartialEq)]
pub enum Primitive {
    /// MLR and M4Pt: every new pair is made of circle averages, so the
    /// circle average's arc of the edge is the scheme's primitive.
    Arc,
    /// The conic scheme: its report for the edge, with the pairs it read
    /// (the piece's, where the curve has corners: a piece's first pair holds
    /// its corner's outgoing normal) and the patch's indices in the curve.
    Conic {
        /// The scheme's report, its indices those of `pairs`.
        report: EdgeConic,
        /// The pairs the report's indices refer to.
        pairs: Vec<Pnp>,
        /// The patch's pairs by index in the curve.
        patch_in_curve: Vec<usize>,
    },
    /// L4Pt and DS4Pt at an edge with a neighbour on each side: the four
    /// pairs the rule reads and the pair it inserts (drawn: for L4Pt the
    /// cubic through the four points, at parameters −1, 0, 1, 2, whose value
    /// at ½ the new point is; for DS4Pt the circle through the edge's points
    /// and the new one).
    FourPoint {
        /// L4Pt or DS4Pt.
        scheme: Scheme,
        /// `P₋₁, P₀, P₁, P₂`.
        window: [Pnp; 4],
        /// The inserted pair.
        new: Pnp,
    },
    /// Yang-LR and Yang-4Pt: the construction of the new pair whose weights
    /// centre on the edge ([`crate::geom::yang_edge_construction`]): the
    /// pairs it reads (ringed), the arc from each to the new normal's line,
    /// the linear point `Q` and the new pair moved from it along the new
    /// normal.
    Yang {
        /// The construction, its arcs in the order of the weights.
        construction: YangConstruction,
    },
    /// MLR and M4Pt with the normal-consistent average: the cubic Bézier
    /// whose midpoint, with the curve's own normal there, is the new pair
    /// ([`crate::geom::ConsistentCurve`]). For MLR it joins the edge's two
    /// pairs (the midpoint insertion; the smoothing steps average again);
    /// for M4Pt it joins the edge's two circle-average extrapolations
    /// `P₀ ⊙_{−⅛} P₋₁` and `P₁ ⊙_{−⅛} P₂` (drawn ringed).
    Bezier {
        /// The Bézier.
        curve: ConsistentCurve,
        /// The pairs it joins.
        ends: [Pnp; 2],
        /// Its midpoint with its normal.
        new: Pnp,
    },
    /// A scheme whose rule is no circle average (LLR; L4Pt and DS4Pt at an
    /// open end): only said in words.
    Described,
    /// The shown pairs are no edge of the polygon (two points picked apart),
    /// or the scheme's report failed: the message says why.
    NotAnEdge(String),
}

/// The edge from pair `i` to pair `j`: `Some(i)` when `j` follows `i` in a
/// polygon of `len` pairs, `Some(j)` when `i` follows `j`, else `None`.
#[must_use]
pub fn edge_of(i: usize, j: usize, len: usize, closed: bool) -> Option<usize> {
    let follows = |from: usize, to: usize| {
        (from + 1 < len && to == from + 1) || (closed && len >= 2 && from == len - 1 && to == 0)
    };
    if follows(i, j) {
        Some(i)
    } else if follows(j, i) {
        Some(j)
    } else {
        None
    }
}

/// The pairs a scheme refines `edge` of `curve` within: the whole polygon,
/// or where the curve has corners the open piece between them that holds
/// the edge (see [`crate::geom::corner_pieces`]; a piece's first pair holds
/// its corner's outgoing normal). Returns the pairs, whether they are
/// closed, the curve index of their first and the edge's index in them.
fn edge_piece(curve: &Curve, edge: usize) -> Result<(Vec<Pnp>, bool, usize, usize), String> {
    let n = curve.pnps.len();
    let pieces = crate::geom::corner_pieces(curve.polygon()).map_err(|e| e.to_string())?;
    let Some(pieces) = pieces else {
        return Ok((curve.pnps.clone(), curve.closed, 0, edge));
    };
    let mut corners: Vec<usize> = curve.corners.iter().map(|c| c.index).collect();
    corners.sort_unstable();
    let mut starts = if curve.closed { Vec::new() } else { vec![0] };
    starts.extend(corners);
    starts
        .iter()
        .zip(pieces)
        .find_map(|(&s, piece)| {
            let local = (edge + n - s) % n;
            (local + 1 < piece.len()).then_some((piece, false, s, local))
        })
        .ok_or_else(|| format!("edge {edge} lies in no piece"))
}

/// The conic scheme's report for `edge` of `curve`, through its corners:
/// a curve with corners is refined as open pieces between them, so the
/// edge's conic is its piece's.
fn conic_primitive(curve: &Curve, edge: usize) -> Primitive {
    let n = curve.pnps.len();
    let failed = |e: String| Primitive::NotAnEdge(format!("the conic scheme's report failed: {e}"));
    let (pairs, closed, start, local) = match edge_piece(curve, edge) {
        Ok(piece) => piece,
        Err(e) => return failed(e),
    };
    match edge_conic(&pairs, closed, local) {
        Ok(report) => Primitive::Conic {
            patch_in_curve: report.patch.iter().map(|k| (start + k) % n).collect(),
            report,
            pairs,
        },
        Err(e) => failed(e.to_string()),
    }
}

/// The four pairs `P₋₁, P₀, P₁, P₂` around `edge` (of `curve`'s piece),
/// and the pair that one level of the 4-point `scheme` inserts there (the
/// scheme itself run on those four, whose middle edge reads nothing else);
/// `None` at an open end (where the scheme's end rule applies) or where the
/// level fails.
fn four_point_window(curve: &Curve, edge: usize, scheme: Scheme) -> Option<([Pnp; 4], Pnp)> {
    let (pairs, closed, _, local) = edge_piece(curve, edge).ok()?;
    let len = pairs.len();
    let at = |k: isize| -> Option<Pnp> {
        let j = local as isize + k;
        if closed {
            pairs.get(j.rem_euclid(len as isize) as usize).copied()
        } else {
            usize::try_from(j).ok().and_then(|j| pairs.get(j)).copied()
        }
    };
    if closed && len < 4 {
        return None;
    }
    let window = [at(-1)?, at(0)?, at(1)?, at(2)?];
    let level = crate::geom::refine(crate::geom::Polygon::new(&window, false), scheme, 1)
        .ok()?
        .pnps;
    Some((window, *level.get(3)?))
}

/// Yang's construction for `edge` of `curve`, through its corners (the
/// edge's piece, as for the conic scheme).
fn yang_primitive(curve: &Curve, edge: usize) -> Primitive {
    let (pairs, closed, _, local) = match edge_piece(curve, edge) {
        Ok(piece) => piece,
        Err(e) => return Primitive::NotAnEdge(format!("Yang's construction failed: {e}")),
    };
    match yang_edge_construction(&pairs, closed, curve.scheme, local) {
        Some((_, Ok(construction))) => Primitive::Yang { construction },
        Some((_, Err(YangFailure::CancelledNormals))) => Primitive::NotAnEdge(
            "no new pair: the weighted normals cancel, so Yang's new normal is undefined"
                .to_owned(),
        ),
        Some((_, Err(YangFailure::Opposite(_)))) => Primitive::NotAnEdge(
            "no new pair: an old normal is opposite to the new one, so no arc joins them"
                .to_owned(),
        ),
        None => Primitive::Described,
    }
}

/// The primitive of `curve`'s own scheme for the pairs `i`, `j`.
#[must_use]
pub fn primitive_of(curve: &Curve, i: usize, j: usize) -> Primitive {
    let Some(edge) = edge_of(i, j, curve.pnps.len(), curve.closed) else {
        return Primitive::NotAnEdge(format!(
            "pairs {i} and {j} are no edge: the scheme's primitive needs two consecutive pairs"
        ));
    };
    match curve.scheme {
        Scheme::Mlr {
            average: Average::Circle,
            ..
        }
        | Scheme::M4pt {
            average: Average::Circle,
        } => Primitive::Arc,
        Scheme::Mlr {
            average: Average::NormalConsistent,
            ..
        } => {
            let (a, b) = (curve.pnps[i], curve.pnps[j]);
            consistent_primitive(a, b)
        }
        Scheme::M4pt {
            average: Average::NormalConsistent,
        } => match four_point_window(curve, edge, curve.scheme) {
            Some((w, _)) => match (
                circle_average(w[1], w[0], -0.125),
                circle_average(w[2], w[3], -0.125),
            ) {
                (Ok(l), Ok(r)) => consistent_primitive(l, r),
                _ => Primitive::NotAnEdge(
                    "no new pair: the circle average's extrapolation meets opposite normals"
                        .to_owned(),
                ),
            },
            None => Primitive::Described,
        },
        Scheme::Conic => conic_primitive(curve, edge),
        Scheme::L4pt | Scheme::Ds4pt => match four_point_window(curve, edge, curve.scheme) {
            Some((window, new)) => Primitive::FourPoint {
                scheme: curve.scheme,
                window,
                new,
            },
            None => Primitive::Described,
        },
        Scheme::YangLr { .. } | Scheme::Yang4pt => yang_primitive(curve, edge),
        Scheme::Llr { .. } => Primitive::Described,
    }
}

/// The normal-consistent average's Bézier from `a` to `b` and its midpoint,
/// or why there is none.
fn consistent_primitive(a: Pnp, b: Pnp) -> Primitive {
    match (
        ConsistentCurve::of(&a, &b),
        normal_consistent_average(a, b, 0.5),
    ) {
        (Ok(curve), Ok(new)) => Primitive::Bezier {
            curve,
            ends: [a, b],
            new,
        },
        (_, Err(e)) => Primitive::NotAnEdge(format!("no new pair: {e}")),
        (Err(e), Ok(_)) => Primitive::NotAnEdge(format!("no curve: {e}")),
    }
}

/// The sentence that names `scheme`'s local rule at the edge, for
/// [`Primitive::Arc`] and [`Primitive::Described`].
#[must_use]
pub fn rule_text(scheme: Scheme) -> String {
    match scheme {
        Scheme::Mlr {
            m,
            average: Average::NormalConsistent,
        } => format!(
            "MLR (m = {m}), normal-consistent average: every new pair is the midpoint of the cubic Bezier between two pairs, with the curve's own normal there; its primitive here is that Bezier (magenta, with its control polygon); the blue arc is the circle average's, not this rule"
        ),
        Scheme::M4pt {
            average: Average::NormalConsistent,
        } => "M4Pt, normal-consistent average: the new pair is the midpoint, with its own normal, of the cubic Bezier between the circle averages at w = -1/8 of each end of the edge with the neighbour beyond it (ringed); drawn: that Bezier (magenta, with its control polygon); the blue arc is the circle average's".to_owned(),
        Scheme::Mlr { m, .. } => format!(
            "MLR (m = {m}): every new pair is made of circle averages; its primitive here is this arc"
        ),
        Scheme::M4pt { .. } => "M4Pt: the new pair is the circle average at ω = 1/2 of two circle averages at ω = -1/8 (each end of the edge with the neighbour beyond it); its primitive here is this arc (and its extension)".to_owned(),
        Scheme::Llr { m } => format!(
            "LLR (m = {m}): linear averages of the pairs, the uniform B-spline of degree {m}; no circle: the arc drawn is the circle average only, not LLR's rule"
        ),
        Scheme::L4pt => "L4Pt: the new point is (-p[-1] + 9 p[0] + 9 p[1] - p[2])/16, the value at 1/2 of the cubic drawn through the four ringed points; linear, no circle: the arc drawn is the circle average only, not L4Pt's rule".to_owned(),
        Scheme::Ds4pt => "DS4Pt (Dodgson-Sabin): the new point on the circle drawn through the edge's points, whose curvature averages the three-point circles of the ringed points, from the points alone; the arc drawn is the circle average only, not DS4Pt's rule".to_owned(),
        Scheme::Conic => "conic: a conic fitted to the pairs around the edge".to_owned(),
        Scheme::YangLr { m } => format!(
            "Yang-LR (m = {m}): the new point is LLR's point Q (the B-spline mask of degree {m}) moved along the new normal (the mask applied to the normals, normalised) by the weighted average of where the arcs from each old pair, turning to the new normal, meet the new normal's line. Drawn: the ringed pairs read, their arcs (magenta) to the new normal's line (grey) through Q (grey ring), and the new pair; the blue arc is the circle average's, not Yang's rule"
        ),
        Scheme::Yang4pt => "Yang-4Pt: the new point is L4Pt's point Q = (-p[-1] + 9 p[0] + 9 p[1] - p[2])/16 moved along the new normal (the same weights on the normals, normalised) by the weighted average of where the arcs from each old pair, turning to the new normal, meet the new normal's line. Drawn: the ringed pairs read, their arcs (magenta) to the new normal's line (grey) through Q (grey ring), and the new pair; the blue arc is the circle average's, not Yang's rule".to_owned(),
    }
}

/// The section.
pub fn show(app: &mut EditorApp, ui: &mut egui::Ui) {
    ui.heading("Average view");
    let Some(curve) = app
        .view
        .active
        .and_then(|a| app.doc.drawing().curves.get(a))
    else {
        return;
    };
    let selected: Vec<usize> = app.view.selected.iter().copied().collect();
    let Some((i, j)) = pairs_of(&selected, curve.pnps.len(), curve.closed) else {
        ui.label("Select an edge's point, or two points, to see their circle average");
        return;
    };
    let (Some(&a), Some(&b)) = (curve.pnps.get(i), curve.pnps.get(j)) else {
        return;
    };
    let id = omega_id();
    let mut omega: f64 = ui.data(|d| d.get_temp(id)).unwrap_or(0.5);
    ui.add(egui::Slider::new(&mut omega, -1.0..=2.0).text("ω"));
    ui.data_mut(|d| d.insert_temp(id, omega));
    let c = average_construction(a, b);
    ui.label(format!(
        "pairs {i} and {j}: θ = {:.2}°",
        c.theta.to_degrees()
    ));
    ui.label(c.case.name());
    if c.case == AverageCase::Arc {
        ui.label(if c.sigma > 0.0 {
            "selected: the circle whose arc bulges right of the chord from the first pair (the normals turn left)"
        } else {
            "selected: the circle whose arc bulges left of the chord from the first pair (the normals turn right)"
        });
    }
    let at = circle_average(a, b, omega).ok();
    if let Some(q) = at {
        ui.monospace(format!(
            "p_ω = ({:.4}, {:.4})  n_ω = ({:.4}, {:.4})",
            q.p.x, q.p.y, q.n.x, q.n.y
        ));
    }
    if curve.scheme.average() == Some(Average::NormalConsistent) {
        // The curve's own average at the same weight, in numbers.
        ui.monospace(match normal_consistent_average(a, b, omega) {
            Ok(q) => format!(
                "normal-consistent: p_ω = ({:.4}, {:.4})  n_ω = ({:.4}, {:.4})",
                q.p.x, q.p.y, q.n.x, q.n.y
            ),
            Err(e) => format!("normal-consistent: {e}"),
        });
    }
    let primitive = primitive_of(curve, i, j);
    ui.separator();
    ui.strong(format!(
        "The scheme's primitive ({})",
        curve.scheme.info().label
    ));
    match &primitive {
        Primitive::Arc | Primitive::Described | Primitive::FourPoint { .. } => {
            ui.label(rule_text(curve.scheme));
        }
        Primitive::Bezier { new, .. } => {
            ui.label(rule_text(curve.scheme));
            ui.monospace(format!(
                "new p = ({:.4}, {:.4})  n = ({:.4}, {:.4})",
                new.p.x, new.p.y, new.n.x, new.n.y
            ));
        }
        Primitive::Yang { construction } => {
            ui.label(rule_text(curve.scheme));
            let weights: Vec<String> = construction
                .arcs
                .iter()
                .map(|a| format!("{:.4}", a.weight))
                .collect();
            ui.label(format!("weights: {}", weights.join(", ")));
            let (q, new) = (construction.linear, construction.result);
            ui.monospace(format!(
                "Q = ({:.4}, {:.4})  new p = ({:.4}, {:.4})  n = ({:.4}, {:.4})",
                q.x, q.y, new.p.x, new.p.y, new.n.x, new.n.y
            ));
        }
        Primitive::Conic {
            report,
            patch_in_curve,
            ..
        } => {
            ui.label(format!("conic: {}", report.rule.name()));
            if !patch_in_curve.is_empty() {
                let list: Vec<String> = patch_in_curve.iter().map(ToString::to_string).collect();
                ui.label(format!("patch: pairs {}", list.join(", ")));
            }
            match report.new_pair {
                Some(q) => ui.monospace(format!(
                    "new pair p = ({:.4}, {:.4})  n = ({:.4}, {:.4})",
                    q.p.x, q.p.y, q.n.x, q.n.y
                )),
                None => ui.label("no new pair: the circle average is undefined (opposite normals)"),
            };
        }
        Primitive::NotAnEdge(why) => {
            ui.label(why.as_str());
        }
    }
    draw(ui, a, b, at, &c, &primitive);
}

/// The canvas points the picture fits: [`arc_extent`], and for the conic
/// scheme the patch's pairs and the new point.
#[must_use]
pub fn picture_extent(a: Pnp, b: Pnp, primitive: &Primitive) -> Vec<DVec2> {
    let mut points = arc_extent(a, b);
    if let Primitive::Conic { report, pairs, .. } = primitive {
        points.extend(
            report
                .patch
                .iter()
                .filter_map(|&k| pairs.get(k))
                .map(|q| q.p),
        );
        points.extend(report.new_pair.map(|q| q.p));
    }
    if let Primitive::FourPoint { window, new, .. } = primitive {
        points.extend(window.iter().map(|q| q.p));
        points.push(new.p);
    }
    if let Primitive::Bezier { curve, .. } = primitive {
        points.extend(curve.control);
    }
    if let Primitive::Yang { construction } = primitive {
        points.extend(construction.arcs.iter().flat_map(|a| [a.from.p, a.end]));
        points.push(construction.linear);
        points.push(construction.result.p);
    }
    points
}

/// The arc of one [`crate::geom::YangArc`] as 49 points from its old pair
/// to its end: round its centre `p − r n` from the old normal to the new
/// one `n*` (the shorter turn, as the rule takes it), or the straight
/// segment when it has no radius.
#[must_use]
pub fn yang_arc_points(arc: &crate::geom::YangArc, n_new: DVec2) -> Vec<DVec2> {
    let Some(r) = arc.radius else {
        return vec![arc.from.p, arc.end];
    };
    let centre = arc.from.p - r * arc.from.n;
    let turn = arc.from.n.perp_dot(n_new).atan2(arc.from.n.dot(n_new));
    (0..=48)
        .map(|k| centre + r * DVec2::from_angle(turn * f64::from(k) / 48.0).rotate(arc.from.n))
        .collect()
}

/// The L4Pt cubic through `window`'s points at the parameters −1, 0, 1, 2,
/// sampled at `t = −1 + 3k/96` (so the four points are samples 0, 32, 64,
/// 96): `Σ L_j(t)·p_j` with the Lagrange basis of those nodes, whose value at
/// `t = ½` is `(−p₋₁ + 9p₀ + 9p₁ − p₂)/16`.
#[must_use]
pub fn l4pt_cubic(window: &[Pnp; 4]) -> Vec<DVec2> {
    let [a, b, c, d] = window.map(|q| q.p);
    (0..=96)
        .map(|k| {
            let t = -1.0 + 3.0 * f64::from(k) / 96.0;
            let la = -t * (t - 1.0) * (t - 2.0) / 6.0;
            let lb = (t + 1.0) * (t - 1.0) * (t - 2.0) / 2.0;
            let lc = -(t + 1.0) * t * (t - 2.0) / 2.0;
            let ld = (t + 1.0) * t * (t - 1.0) / 6.0;
            la * a + lb * b + lc * c + ld * d
        })
        .collect()
}

/// The circle through `p`, `q` and `r`, as 129 points round it, or the
/// segment from `p` to `r` when they are collinear (to rounding: a
/// circumradius beyond `10⁶` times `|r − p|`).
#[must_use]
pub fn circle_through(p: DVec2, q: DVec2, r: DVec2) -> Vec<DVec2> {
    let (u, v) = (q - p, r - p);
    let den = 2.0 * u.perp_dot(v);
    let centre = p + (v.length_squared() * u.perp() - u.length_squared() * v.perp()) / den;
    let radius = (centre - p).length();
    if !(radius.is_finite() && radius <= 1e6 * v.length()) {
        return vec![p, r];
    }
    (0..=128)
        .map(|k| centre + radius * DVec2::from_angle(f64::from(k) / 128.0 * std::f64::consts::TAU))
        .collect()
}

/// The picture: canvas space fitted into a square, y up, by
/// [`PictureTransform::fit`] on [`picture_extent`].
fn draw(
    ui: &mut egui::Ui,
    a: Pnp,
    b: Pnp,
    at: Option<Pnp>,
    c: &crate::geom::AverageConstruction,
    primitive: &Primitive,
) {
    let side = ui.available_width().clamp(120.0, 320.0);
    let (response, painter) = ui.allocate_painter(Vec2::splat(side), Sense::hover());
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, PICTURE_LABEL));
    let rect = response.rect;
    let transform = PictureTransform::fit(&picture_extent(a, b, primitive), rect);
    ui.data_mut(|d| d.insert_temp(transform_id(), transform));
    let size = f64::from(side) / transform.points_per_unit;
    let to_screen = |p: DVec2| transform.screen_from_canvas(p);
    let line = |points: &[DVec2], stroke: Stroke| {
        let pts: Vec<Pos2> = points.iter().filter_map(|&p| to_screen(p)).collect();
        Shape::line(pts, stroke)
    };
    let faint = Stroke::new(1.0, Color32::from_gray(170));
    if let Some(circles) = c.candidates {
        for (k, circle) in circles.iter().enumerate() {
            let selected = Some(k) == c.selected;
            let ring: Vec<DVec2> = (0..=128)
                .map(|t| {
                    circle.centre
                        + circle.radius
                            * DVec2::from_angle(f64::from(t) / 128.0 * std::f64::consts::TAU)
                })
                .collect();
            let stroke = if selected {
                Stroke::new(1.0, Color32::from_gray(110))
            } else {
                faint
            };
            painter.add(line(&ring, stroke));
        }
    }
    let arc_colour = Color32::from_rgb(30, 110, 200);
    for (from, to, width) in [(-1.0, 0.0, 1.5), (1.0, 2.0, 1.5), (0.0, 1.0, 3.0)] {
        if let Some(points) = arc_points(a, b, from, to, 48) {
            painter.add(line(&points, Stroke::new(width, arc_colour)));
        }
    }
    let normal_len = size * 0.12;
    let pair = |q: Pnp, colour: Color32| {
        if let (Some(p), Some(tip)) = (to_screen(q.p), to_screen(q.p + normal_len * q.n)) {
            painter.circle_filled(p, MARKER_RADIUS, colour);
            painter.arrow(p, tip - p, Stroke::new(1.5, colour));
        }
    };
    pair(a, Color32::from_rgb(60, 60, 60));
    pair(b, Color32::from_rgb(60, 60, 60));
    if let Primitive::Conic { report, pairs, .. } = primitive {
        let (lo, hi) = {
            let (p, q) = (
                transform.canvas_from_screen(rect.left_bottom()),
                transform.canvas_from_screen(rect.right_top()),
            );
            (p.min(q), p.max(q))
        };
        if let (Some(conic), Some(new)) = (report.conic, report.new_pair)
            && matches!(report.rule, EdgeRule::Fitted | EdgeRule::Grown)
        {
            let along = pairs
                .get((report.edge + 1) % pairs.len().max(1))
                .zip(pairs.get(report.edge))
                .map_or(DVec2::X, |(c, b)| c.p - b.p);
            let branch = conic_branch(&conic, new.p, along, lo, hi);
            let mut points = branch.points;
            if branch.closed
                && let Some(&first) = points.first()
            {
                points.push(first);
            }
            painter.add(line(&points, Stroke::new(2.0, CONIC_COLOUR)));
        }
        for q in report.patch.iter().filter_map(|&k| pairs.get(k)) {
            if let Some(p) = to_screen(q.p) {
                painter.circle_stroke(p, MARKER_RADIUS + 3.0, Stroke::new(1.5, CONIC_COLOUR));
            }
        }
        if let Some(q) = report.new_pair {
            pair(q, CONIC_COLOUR);
        }
    }
    if let Primitive::FourPoint {
        scheme,
        window,
        new,
    } = primitive
    {
        let curve = if *scheme == Scheme::L4pt {
            l4pt_cubic(window)
        } else {
            circle_through(window[1].p, new.p, window[2].p)
        };
        painter.add(line(&curve, Stroke::new(2.0, CONIC_COLOUR)));
        for q in window {
            if let Some(p) = to_screen(q.p) {
                painter.circle_stroke(p, MARKER_RADIUS + 3.0, Stroke::new(1.5, CONIC_COLOUR));
            }
        }
        pair(*new, CONIC_COLOUR);
    }
    if let Primitive::Bezier { curve, ends, new } = primitive {
        painter.add(line(&curve.control, faint));
        let points: Vec<DVec2> = (0..=48).map(|k| curve.point(f64::from(k) / 48.0)).collect();
        painter.add(line(&points, Stroke::new(2.0, CONIC_COLOUR)));
        for q in ends {
            if let Some(p) = to_screen(q.p) {
                painter.circle_stroke(p, MARKER_RADIUS + 3.0, Stroke::new(1.5, CONIC_COLOUR));
            }
        }
        pair(*new, CONIC_COLOUR);
    }
    if let Primitive::Yang { construction } = primitive {
        let n_new = construction.result.n;
        for arc in &construction.arcs {
            painter.add(line(
                &yang_arc_points(arc, n_new),
                Stroke::new(1.5, CONIC_COLOUR),
            ));
            if let Some(p) = to_screen(arc.from.p) {
                painter.circle_stroke(p, MARKER_RADIUS + 3.0, Stroke::new(1.5, CONIC_COLOUR));
            }
            if let Some(p) = to_screen(arc.end) {
                painter.circle_filled(p, 2.0, CONIC_COLOUR);
            }
        }
        // The new normal's line through Q, across the arcs' ends.
        let q = construction.linear;
        let reach = construction
            .arcs
            .iter()
            .map(|a| a.offset.abs())
            .fold(normal_len, f64::max);
        painter.add(line(&[q - reach * n_new, q + reach * n_new], faint));
        if let Some(p) = to_screen(q) {
            painter.circle_stroke(p, MARKER_RADIUS, Stroke::new(1.5, Color32::from_gray(60)));
        }
        pair(construction.result, CONIC_COLOUR);
    }
    if let Some(q) = at {
        pair(q, OMEGA_COLOUR);
    }
}
