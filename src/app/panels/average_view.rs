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

use egui::{Color32, Pos2, Rect, Sense, Shape, Stroke, Vec2};

use crate::app::EditorApp;
use crate::geom::{AverageCase, DVec2, Pnp, average_construction, circle_average};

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
    draw(ui, a, b, at, &c);
}

/// The picture: canvas space fitted into a square, y up, by
/// [`PictureTransform::fit`] on [`arc_extent`].
fn draw(ui: &mut egui::Ui, a: Pnp, b: Pnp, at: Option<Pnp>, c: &crate::geom::AverageConstruction) {
    let side = ui.available_width().clamp(120.0, 320.0);
    let (response, painter) = ui.allocate_painter(Vec2::splat(side), Sense::hover());
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, PICTURE_LABEL));
    let transform = PictureTransform::fit(&arc_extent(a, b), response.rect);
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
    if let Some(q) = at {
        pair(q, OMEGA_COLOUR);
    }
}
