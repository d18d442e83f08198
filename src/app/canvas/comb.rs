//! The curvature comb on the canvas: for each polygon, teeth
//! `q_i − scale·κ_i·N_i` on its refined modified curve, and on its linear
//! twin (in its own colour) wherever that is shown, with the tips joined by
//! an outline and the inflections (sign changes of `κ`) marked by dots.
//!
//! The math is [`Samples`]'s ([`Samples::comb`]). The samples of a curve are
//! kept in a [`CurveComb`] keyed on the cached refined curve's
//! [`Refined::revision`]: a frame in which nothing changed costs nothing, and
//! after an incremental refine (a drag) only the rewritten pairs' samples are
//! recomputed ([`Samples::update`]).
//!
//! # Scale and density
//!
//! One scale serves every comb drawn, so that they compare: automatically the
//! largest tooth is [`style::COMB_SHARE`] of the drawing's larger side
//! ([`comb_auto_scale`], the exports' rule), times the user's
//! [`Settings::comb_scale`](crate::app::Settings::comb_scale). Teeth are
//! thinned to about [`Settings::comb_density`](crate::app::Settings::comb_density)
//! per 100 screen points of curve. Every screen position goes through
//! [`finite_screen`]: a tooth with a non-finite end is not drawn.

use egui::{Color32, Pos2, Rect, Shape, Stroke};

use super::line_mesh::{self, LineMesh};
use super::palette::Palette;
use super::polyline::{CULL_MARGIN_POINTS, finite_screen};
use crate::app::EditorApp;
use crate::app::analysis::FollowedSamples;
use crate::app::cache::Refined;
use crate::geom::DVec2;
use crate::geom::analysis::{CombTooth, Samples};
use crate::render::{comb_auto_scale, style};

/// The comb of one refined curve: its samples, teeth and inflections, as of
/// one revision of the curve.
#[derive(Debug, Clone, Default)]
pub struct CurveComb {
    /// The samples, following the curve's revisions.
    followed: FollowedSamples,
    /// The teeth of every sample that has a curvature.
    teeth: Vec<CombTooth>,
    /// Where `κ` changes sign: the middle between two teeth's bases, canvas.
    inflections_canvas: Vec<DVec2>,
    /// The largest `|κ|` of the teeth (0 without teeth).
    max_abs_curvature: f64,
    /// The curve is closed and every sample has a tooth: the outline closes.
    closed_all: bool,
}

/// How often a [`CurveComb`] recomputed its samples, by kind.
pub use crate::app::analysis::SampleCounts as CombCounts;

impl CurveComb {
    /// Brings the comb to `refined`'s revision: nothing when it is there,
    /// [`Samples::update`] over the rewritten pairs when the curve's last
    /// change was an incremental one from the revision the comb had, and
    /// [`Samples::compute`] otherwise ([`FollowedSamples::follow`]).
    fn follow(&mut self, refined: &Refined) {
        if !self.followed.follow(refined) {
            return;
        }
        let q = &refined.pnps;
        self.teeth = self.followed.samples().comb(q);
        let n = self.teeth.len();
        self.inflections_canvas = (0..n)
            .filter(|&i| self.teeth[i].inflection)
            .map(|i| (self.teeth[i].q + self.teeth[(i + 1) % n].q) / 2.0)
            .collect();
        self.max_abs_curvature = self
            .teeth
            .iter()
            .map(|t| t.curvature.abs())
            .fold(0.0, f64::max);
        self.closed_all = refined.closed && n == q.len();
    }

    /// How often the samples were recomputed.
    #[must_use]
    pub fn counts(&self) -> CombCounts {
        self.followed.counts()
    }

    /// The samples the comb stands on.
    #[must_use]
    pub fn samples(&self) -> &Samples {
        self.followed.samples()
    }
}

/// The combs of every polygon, and the one scale they are drawn at.
#[derive(Debug, Clone, Default)]
pub struct Combs {
    /// Per polygon: the comb of its modified curve and of its linear twin.
    curves: Vec<[CurveComb; 2]>,
    /// Canvas units of tooth per unit of curvature (`None`: nothing to draw).
    scale: Option<f64>,
}

impl Combs {
    /// The comb of polygon `curve`'s modified (`linear` false) or linear
    /// curve, as last brought up to date.
    #[must_use]
    pub fn get(&self, curve: usize, linear: bool) -> Option<&CurveComb> {
        self.curves.get(curve).map(|c| &c[usize::from(linear)])
    }
}

/// Whether the linear twin's comb is drawn: where the linear curve is (the
/// dashed overlay, or the right half of side-by-side).
fn linear_shown(app: &EditorApp) -> bool {
    app.settings.show_linear || app.settings.side_by_side
}

/// Brings the combs up to date with the refine caches and fixes the frame's
/// scale; does nothing while the comb is off. Run after
/// [`EditorApp::update_caches`].
pub fn update(app: &mut EditorApp) {
    if !app.settings.show_comb {
        return;
    }
    let linear = linear_shown(app);
    let combs = &mut app.combs;
    combs.curves.resize_with(app.caches.len(), Default::default);
    let mut max_k = 0.0_f64;
    for (comb, cache) in combs.curves.iter_mut().zip(&app.caches) {
        comb[0].follow(&cache.modified);
        max_k = max_k.max(comb[0].max_abs_curvature);
        if linear {
            comb[1].follow(&cache.linear);
            max_k = max_k.max(comb[1].max_abs_curvature);
        }
    }
    let size_canvas = app
        .doc
        .drawing()
        .bounds()
        .map_or(0.0, |(lo, hi)| (hi - lo).max_element());
    let user = f64::from(app.settings.comb_scale);
    combs.scale = comb_auto_scale(max_k, size_canvas)
        .map(|s| s * user)
        .filter(|s| s.is_finite() && *s > 0.0);
}

/// The stroke of the teeth of polygon `curve`'s comb: its own colour for the
/// modified curve, [`Palette::comb_comparison`] for the linear twin.
#[must_use]
pub fn tooth_stroke(palette: Palette, curve: usize, linear: bool) -> Stroke {
    Stroke::new(
        style::COMB_WIDTH as f32,
        comb_colour(palette, curve, linear),
    )
}

/// The stroke of the outline joining the tips of polygon `curve`'s comb.
#[must_use]
pub fn outline_stroke(palette: Palette, curve: usize, linear: bool) -> Stroke {
    Stroke::new(
        style::COMB_OUTLINE_WIDTH as f32,
        comb_colour(palette, curve, linear),
    )
}

fn comb_colour(palette: Palette, curve: usize, linear: bool) -> Color32 {
    let base = if linear {
        palette.comb_comparison
    } else {
        palette.curve(curve)
    };
    base.gamma_multiply(style::COMB_ALPHA as f32)
}

/// Paints polygon `c`'s combs in viewport `vp`: the modified curve's in the
/// modified view, the linear twin's where it is shown (the overlay, or the
/// linear view `linear_view`).
pub fn paint(
    app: &EditorApp,
    painter: &egui::Painter,
    vp: Rect,
    c: usize,
    linear_view: bool,
    palette: Palette,
) {
    if !app.settings.show_comb {
        return;
    }
    let Some(scale) = app.combs.scale else {
        return;
    };
    if !linear_view {
        paint_one(app, painter, vp, c, false, scale, palette);
    }
    if linear_view || app.settings.show_linear {
        paint_one(app, painter, vp, c, true, scale, palette);
    }
}

/// Paints one comb: the teeth at the density's stride, their tips' outline
/// (one line per run of visible teeth), and the inflection marks.
fn paint_one(
    app: &EditorApp,
    painter: &egui::Painter,
    vp: Rect,
    c: usize,
    linear: bool,
    scale: f64,
    palette: Palette,
) {
    let Some(comb) = app.combs.get(c, linear) else {
        return;
    };
    if comb.teeth.is_empty() {
        return;
    }
    let cam = &app.view.camera;
    let teeth_stroke = tooth_stroke(palette, c, linear);
    let outline = outline_stroke(palette, c, linear);
    // About `comb_density` teeth per 100 points of curve on the screen.
    let density = f64::from(app.settings.comb_density);
    let wanted = (comb.samples().length * cam.points_per_unit * density / 100.0).max(1.0);
    let stride = (comb.teeth.len() as f64 / wanted).ceil();
    let stride = if stride.is_finite() && stride >= 1.0 {
        stride as usize
    } else {
        1
    };
    let near = vp.expand(CULL_MARGIN_POINTS);
    // All teeth in one mesh, all outline runs in another (see
    // `line_mesh`): a feathered shape per tooth cost egui's tessellator
    // 6 vertices, 12 indices and a shape each, and the frame's output size
    // is what the combs cost.
    let texture = line_mesh::profile_texture(painter.ctx());
    let ppp = painter.pixels_per_point();
    let mut teeth = LineMesh::new(texture, teeth_stroke, ppp);
    let mut outlines = LineMesh::new(texture, outline, ppp);
    teeth.reserve_segments(comb.teeth.len() / stride + 1);
    let mut run: Vec<Pos2> = Vec::with_capacity(comb.teeth.len() / stride + 1);
    let mut broken = false;
    let flush = |run: &mut Vec<Pos2>, outlines: &mut LineMesh| {
        outlines.polyline(run, false);
        run.clear();
    };
    for tooth in comb.teeth.iter().step_by(stride) {
        let ends = (
            finite_screen(cam, vp, tooth.q),
            finite_screen(cam, vp, tooth.tip(scale)),
        );
        match ends {
            (Some(base), Some(tip)) if Rect::from_two_pos(base, tip).intersects(near) => {
                teeth.segment(base, tip);
                run.push(tip);
            }
            _ => {
                broken = true;
                flush(&mut run, &mut outlines);
            }
        }
    }
    if comb.closed_all && !broken && run.len() > 2 {
        outlines.polyline(&run, true);
    } else {
        flush(&mut run, &mut outlines);
    }
    let mut shapes: Vec<Shape> = Vec::new();
    for lines in [teeth, outlines] {
        if !lines.is_empty() {
            shapes.push(lines.into_shape());
        }
    }
    // Filled dots, not rings: egui draws a small filled circle as one
    // textured quad, a ring as a stroked path (on the stress drawing's 1,400
    // inflections that was a third of the combs' tessellation).
    let mark = comb_colour(palette, c, linear);
    for &m in &comb.inflections_canvas {
        if let Some(p) = finite_screen(cam, vp, m).filter(|p| near.contains(*p)) {
            shapes.push(Shape::circle_filled(
                p,
                style::INFLECTION_RADIUS as f32,
                mark,
            ));
        }
    }
    painter.extend(shapes);
}
