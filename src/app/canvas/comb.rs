//! The curvature comb on the canvas: for each polygon, teeth
//! `q_i − scale·κ_i·N_i` on its refined modified curve, and on its comparison
//! twin (in its own colour) wherever that is shown, with the tips joined by
//! an outline and the inflections (sign changes of `κ`) marked by dots.
//!
//! The math is [`Samples`]'s ([`Samples::comb`]). The samples of a curve are
//! kept in a [`CurveComb`] keyed on the cached refined curve's
//! [`Refined::revision`]: a frame in which nothing changed costs nothing, and
//! after an incremental refine (a drag) only the rewritten pairs' samples are
//! recomputed ([`Samples::update`]).
//!
//! # Laid out once
//!
//! The shapes of a comb on a pane (its teeth mesh, its outline mesh, its
//! inflection dots) are laid out in [`update`], which may write, and kept
//! with what they were laid out for (`LayoutKey`: the samples' revision,
//! the scale, the camera, the viewport, the density, the colour, the pixel
//! density). [`paint`] clones them (a mesh is behind an `Arc`) while that key
//! holds, and lays them out itself only when it does not. So an idle frame
//! does not walk the teeth at all, and a drag lays out only the dragged
//! polygon's combs (the shared scale holds while it lasts).
//!
//! # Scale and density
//!
//! One scale serves every comb drawn, so that they compare: automatically the
//! largest tooth that is not a spike, of curvature [`comb_curvature_limit`]
//! over every comb drawn, is [`style::COMB_SHARE`] of the drawing's larger
//! side ([`comb_auto_scale`], the exports' rule), times the user's
//! [`Settings::comb_scale`](crate::app::Settings::comb_scale); a tooth beyond
//! the limit is cut to it ([`CombTooth::tip_within`]), so the sharp turn of
//! a short edge no longer flattens every other tooth. The automatic part
//! holds while a drag lasts, and is taken anew when it ends; the limit is
//! computed again only when a comb's samples changed. Teeth are
//! thinned to about [`Settings::comb_density`](crate::app::Settings::comb_density)
//! per 100 screen points of curve, each the tooth of largest `|κ|` of its run
//! ([`thin_teeth`]: a sharp turn's spike survives). Every screen position goes through
//! [`finite_screen`]: a tooth with a non-finite end is not drawn.

use egui::{Color32, Context, Pos2, Rect, Shape, Stroke, TextureId};

use crate::app::EditorApp;
use crate::app::analysis::FollowedSamples;
use crate::app::cache::Refined;
use crate::app::camera::Camera;
use crate::app::draw::line_mesh::{self, LineMesh};
use crate::app::draw::palette::Palette;
use crate::app::draw::polyline::{CULL_MARGIN_POINTS, finite_screen};
use crate::app::tools::Drag;
use crate::geom::DVec2;
use crate::geom::analysis::{CombTooth, Samples, comb_curvature_limit, thin_teeth};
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
    /// The curve is closed and every sample has a tooth: the outline closes.
    closed_all: bool,
    /// Per pane (0 the main or left one, 1 the right one of side-by-side):
    /// the shapes last laid out there.
    laid: [Option<Laid>; 2],
    /// How often [`update`] laid the comb out on a pane.
    layouts: u64,
}

/// Everything a comb's shapes on a pane depend on besides its teeth; equal
/// keys give equal shapes.
#[derive(Debug, Clone, PartialEq)]
struct LayoutKey {
    /// The samples' revision ([`FollowedSamples::revision`]).
    revision: Option<u64>,
    /// The comb's colour ([`comb_colour`]).
    colour: Color32,
    pane: PaneFrame,
}

/// What every comb on a pane is laid out for.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PaneFrame {
    /// Canvas units of tooth per unit of curvature.
    scale: f64,
    /// The `|κ|` where teeth are cut ([`Combs::limit`]).
    limit: f64,
    camera: Camera,
    vp: Rect,
    /// Teeth per 100 screen points of curve.
    density: f32,
    pixels_per_point: f32,
    /// The coverage texture of the meshes ([`line_mesh::profile_texture`]).
    texture: TextureId,
}

/// A comb's shapes on a pane, with what they were laid out for.
#[derive(Debug, Clone)]
struct Laid {
    key: LayoutKey,
    shapes: Vec<Shape>,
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
        self.closed_all = refined.closed && n == q.len();
    }

    /// How often the samples were recomputed.
    #[must_use]
    pub fn counts(&self) -> CombCounts {
        self.followed.counts()
    }

    /// How often [`update`] laid the comb's shapes out on a pane: once per
    /// change of the curve, the view, the scale or the colours, not once a
    /// frame.
    #[must_use]
    pub fn layouts(&self) -> u64 {
        self.layouts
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
    /// Per polygon: the comb of its modified curve and of its comparison curve.
    curves: Vec<[CurveComb; 2]>,
    /// Canvas units of tooth per unit of curvature (`None`: nothing to draw).
    scale: Option<f64>,
    /// The automatic part of `scale` ([`comb_auto_scale`]), held while a
    /// drag lasts.
    auto_scale: Option<f64>,
    /// The curvature at which teeth are cut and the automatic scale is
    /// taken ([`comb_curvature_limit`] of every comb drawn).
    limit: f64,
    /// The samples' revisions `limit` was computed from, per polygon (the
    /// comparison curve's `None` where its comb is not drawn).
    limit_of: Vec<[Option<u64>; 2]>,
}

impl Combs {
    /// The scale every comb is drawn at, canvas units of tooth per unit of
    /// curvature (`None`: no comb to draw), as last brought up to date.
    #[must_use]
    pub fn scale(&self) -> Option<f64> {
        self.scale
    }

    /// The `|κ|` at which every comb's teeth are cut, and to which the
    /// automatic scale gives the comb's full length: the
    /// [`comb_curvature_limit`] of the combs drawn, as last brought up to
    /// date.
    #[must_use]
    pub fn limit(&self) -> f64 {
        self.limit
    }

    /// The comb of polygon `curve_ix`'s modified (`comparison` false) or comparison
    /// curve, as last brought up to date.
    #[must_use]
    pub fn get(&self, curve_ix: usize, comparison: bool) -> Option<&CurveComb> {
        self.curves
            .get(curve_ix)
            .map(|c| &c[usize::from(comparison)])
    }
}

/// Whether the comparison curve's comb is drawn: where the comparison curve is (the
/// dashed overlay, or the right half of side-by-side).
fn comparison_shown(app: &EditorApp) -> bool {
    app.settings.show_comparison || app.settings.side_by_side
}

/// Brings the combs up to date with the refine caches, fixes the frame's
/// scale, and lays out on each of [`View::viewports_screen`](crate::app::view::View::viewports_screen)
/// the combs that [`paint`] will draw there, in `palette`'s colours at
/// `ctx`'s pixel density; does nothing while the comb is off. Run after
/// [`EditorApp::update_caches`].
pub fn update(app: &mut EditorApp, ctx: &Context, palette: Palette) {
    if !app.settings.show_comb {
        return;
    }
    let comparison = comparison_shown(app);
    let combs = &mut app.combs;
    combs.curves.resize_with(app.caches.len(), Default::default);
    for (comb, cache) in combs.curves.iter_mut().zip(&app.caches) {
        comb[0].follow(&cache.modified);
        if comparison {
            comb[1].follow(&cache.comparison);
        }
    }
    // While a drag lasts the automatic scale holds: the other polygons'
    // combs stand still while one is dragged (and are not laid out again),
    // and the scale follows the drawing when the drag ends.
    let dragging = !matches!(app.view.drag, Drag::None);
    if !(dragging && combs.auto_scale.is_some()) {
        // The limit walks every tooth: only when some comb drawn changed.
        let drawn = |comb: &[CurveComb; 2]| {
            [
                comb[0].followed.revision(),
                comb[1].followed.revision().filter(|_| comparison),
            ]
        };
        let of: Vec<[Option<u64>; 2]> = combs.curves.iter().map(drawn).collect();
        if of != combs.limit_of {
            combs.limit = comb_curvature_limit(combs.curves.iter().flat_map(|comb| {
                let shown = if comparison { 2 } else { 1 };
                comb[..shown].iter().flat_map(|c| &c.teeth)
            }));
            combs.limit_of = of;
        }
        let size_canvas = app
            .doc
            .drawing()
            .bounds()
            .map_or(0.0, |(lo, hi)| (hi - lo).max_element());
        combs.auto_scale = comb_auto_scale(combs.limit, size_canvas);
    }
    let limit = combs.limit;
    let user = f64::from(app.settings.comb_scale);
    combs.scale = combs
        .auto_scale
        .map(|s| s * user)
        .filter(|s| s.is_finite() && *s > 0.0);
    let Some(scale) = combs.scale else {
        return;
    };
    // Lay out, on every pane, the combs `paint` will draw there.
    let texture = line_mesh::profile_texture(ctx);
    let ppp = ctx.pixels_per_point();
    for (pane, &vp) in app.view.viewports_screen.iter().enumerate().take(2) {
        let comparison_view = pane == 1;
        let frame = PaneFrame {
            scale,
            limit,
            camera: app.view.camera,
            vp,
            density: app.settings.comb_density,
            pixels_per_point: ppp,
            texture,
        };
        for (c, comb) in combs.curves.iter_mut().enumerate() {
            for comparison in drawn_on(comparison_view, app.settings.show_comparison) {
                let one = &mut comb[usize::from(comparison)];
                let key = LayoutKey {
                    revision: one.followed.revision(),
                    colour: comb_colour(palette, c, comparison),
                    pane: frame,
                };
                if one.laid[pane].as_ref().is_some_and(|l| l.key == key) {
                    continue;
                }
                let shapes = one.layout(&key);
                one.laid[pane] = Some(Laid { key, shapes });
                one.layouts += 1;
            }
        }
    }
}

/// Which combs a pane draws: the modified curve's in the modified view
/// (`comparison_view` false), the comparison curve's where it is shown (the overlay
/// `show_comparison`, or the comparison view). Listed as `comparison` flags.
fn drawn_on(comparison_view: bool, show_comparison: bool) -> impl Iterator<Item = bool> {
    [
        (!comparison_view).then_some(false),
        (comparison_view || show_comparison).then_some(true),
    ]
    .into_iter()
    .flatten()
}

/// The stroke of the teeth of polygon `curve_ix`'s comb: its own colour for the
/// modified curve, [`Palette::comb_comparison`] for the comparison curve.
#[must_use]
pub fn tooth_stroke(palette: Palette, curve_ix: usize, comparison: bool) -> Stroke {
    Stroke::new(
        style::COMB_WIDTH as f32,
        comb_colour(palette, curve_ix, comparison),
    )
}

/// The stroke of the outline joining the tips of polygon `curve_ix`'s comb.
#[must_use]
pub fn outline_stroke(palette: Palette, curve_ix: usize, comparison: bool) -> Stroke {
    Stroke::new(
        style::COMB_OUTLINE_WIDTH as f32,
        comb_colour(palette, curve_ix, comparison),
    )
}

fn comb_colour(palette: Palette, curve_ix: usize, comparison: bool) -> Color32 {
    let base = if comparison {
        palette.comb_comparison
    } else {
        palette.curve(curve_ix)
    };
    base.gamma_multiply(style::COMB_ALPHA as f32)
}

/// Paints polygon `c`'s combs in viewport `vp`: the modified curve's in the
/// modified view, the comparison curve's where it is shown (the overlay, or the
/// comparison view `comparison_view`). Draws the shapes [`update`] laid out for this
/// pane when they are still right, and lays them out anew otherwise.
pub fn paint(
    app: &EditorApp,
    painter: &egui::Painter,
    vp: Rect,
    c: usize,
    comparison_view: bool,
    palette: Palette,
) {
    if !app.settings.show_comb {
        return;
    }
    let Some(scale) = app.combs.scale else {
        return;
    };
    let pane = usize::from(comparison_view);
    let frame = PaneFrame {
        scale,
        limit: app.combs.limit,
        camera: app.view.camera,
        vp,
        density: app.settings.comb_density,
        pixels_per_point: painter.pixels_per_point(),
        texture: line_mesh::profile_texture(painter.ctx()),
    };
    for comparison in drawn_on(comparison_view, app.settings.show_comparison) {
        let Some(comb) = app.combs.get(c, comparison) else {
            continue;
        };
        let key = LayoutKey {
            revision: comb.followed.revision(),
            colour: comb_colour(palette, c, comparison),
            pane: frame,
        };
        match &comb.laid[pane] {
            Some(laid) if laid.key == key => painter.extend(laid.shapes.iter().cloned()),
            _ => painter.extend(comb.layout(&key)),
        }
    }
}

impl CurveComb {
    /// The comb's shapes for `key`: the teeth thinned to the density
    /// ([`thin_teeth`]), their tips' outline (one line per run of visible teeth), and the inflection
    /// marks.
    fn layout(&self, key: &LayoutKey) -> Vec<Shape> {
        let mut shapes: Vec<Shape> = Vec::new();
        if self.teeth.is_empty() {
            return shapes;
        }
        let PaneFrame {
            scale,
            limit,
            camera,
            vp,
            density,
            pixels_per_point: ppp,
            texture,
        } = key.pane;
        let cam = &camera;
        let teeth_stroke = Stroke::new(style::COMB_WIDTH as f32, key.colour);
        let outline = Stroke::new(style::COMB_OUTLINE_WIDTH as f32, key.colour);
        // About `comb_density` teeth per 100 points of curve on the screen.
        let density = f64::from(density);
        let wanted = (self.samples().length * cam.points_per_unit * density / 100.0).max(1.0);
        let stride = (self.teeth.len() as f64 / wanted).ceil();
        let stride = if stride.is_finite() && stride >= 1.0 {
            stride as usize
        } else {
            1
        };
        let near = vp.expand(CULL_MARGIN_POINTS);
        // All teeth in one mesh, all outline runs in another (see
        // `line_mesh`): a feathered shape per tooth cost egui's tessellator
        // 6 vertices, 12 indices and a shape each, and the frame's output
        // size is what the combs cost.
        let mut teeth = LineMesh::new(texture, teeth_stroke, ppp);
        let mut outlines = LineMesh::new(texture, outline, ppp);
        teeth.reserve_segments(self.teeth.len() / stride + 1);
        let mut run: Vec<Pos2> = Vec::with_capacity(self.teeth.len() / stride + 1);
        let mut broken = false;
        let flush = |run: &mut Vec<Pos2>, outlines: &mut LineMesh| {
            outlines.polyline(run, false);
            run.clear();
        };
        for tooth in thin_teeth(&self.teeth, stride) {
            let ends = (
                finite_screen(cam, vp, tooth.q),
                finite_screen(cam, vp, tooth.tip_within(scale, limit).0),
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
        if self.closed_all && !broken && run.len() > 2 {
            outlines.polyline(&run, true);
        } else {
            flush(&mut run, &mut outlines);
        }
        for lines in [teeth, outlines] {
            if !lines.is_empty() {
                shapes.push(lines.into_shape());
            }
        }
        // Filled dots, not rings: egui draws a small filled circle as one
        // textured quad, a ring as a stroked path (on the stress drawing's
        // 1,400 inflections that was a third of the combs' tessellation).
        for &m in &self.inflections_canvas {
            if let Some(p) = finite_screen(cam, vp, m).filter(|p| near.contains(*p)) {
                shapes.push(Shape::circle_filled(
                    p,
                    style::INFLECTION_RADIUS as f32,
                    key.colour,
                ));
            }
        }
        shapes
    }
}
