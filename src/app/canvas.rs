//! The canvas widget: input (drag, rotate, insert, extend, pan, zoom) and
//! drawing (curves, control polygons, normals, grid, background).
//!
//! Nothing non-finite reaches the painter: every screen position goes through
//! [`finite_screen`], which drops non-finite points and clamps huge ones.

use egui::{Color32, CursorIcon, PointerButton, Pos2, Rect, Sense, Shape, Stroke, Vec2};

use super::cache::{CHUNK, Problem, Refined};
use super::files::{Background, background_rect_canvas};
use super::{Camera, Drag, Edit, EditorApp, FrameStats, Tool};
use crate::doc::Curve;
use crate::geom::{DVec2, Pnp, circle_average};

/// Something under the pointer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Hit {
    /// A control point.
    Point {
        /// The curve.
        curve: usize,
        /// The point.
        index: usize,
    },
    /// The rotation handle at the tip of a control normal.
    Handle {
        /// The curve.
        curve: usize,
        /// The point.
        index: usize,
    },
    /// A control edge, at parameter `t` from point `edge` to the next.
    Edge {
        /// The curve.
        curve: usize,
        /// The edge's first point.
        edge: usize,
        /// Where on the edge, 0 to 1.
        t: f64,
        /// The hit position, in canvas units.
        pos_canvas: DVec2,
    },
    /// The refined curve, on the stretch of control edge `edge`.
    Curve {
        /// The curve.
        curve: usize,
        /// The control edge whose stretch was hit.
        edge: usize,
        /// Where along that control edge the hit projects, 0 to 1.
        t: f64,
        /// The curve point hit, in canvas units.
        pos_canvas: DVec2,
    },
}

impl Hit {
    /// The curve hit.
    #[must_use]
    pub fn curve(self) -> usize {
        match self {
            Self::Point { curve, .. }
            | Self::Handle { curve, .. }
            | Self::Edge { curve, .. }
            | Self::Curve { curve, .. } => curve,
        }
    }
}

/// The largest screen coordinate handed to the painter.
const SCREEN_LIMIT: f32 = 1.0e6;

/// A canvas point on the screen, or `None` when it is not finite.
#[must_use]
pub fn finite_screen(camera: &Camera, viewport: Rect, pos_canvas: DVec2) -> Option<Pos2> {
    let s = camera.screen_from_canvas(viewport, pos_canvas);
    (s.x.is_finite() && s.y.is_finite()).then(|| {
        Pos2::new(
            s.x.clamp(-SCREEN_LIMIT, SCREEN_LIMIT),
            s.y.clamp(-SCREEN_LIMIT, SCREEN_LIMIT),
        )
    })
}

/// The colours of the canvas, for a dark or a light theme.
#[derive(Debug, Clone, Copy)]
struct Palette {
    background: Color32,
    grid_minor: Color32,
    grid_major: Color32,
    axis: Color32,
    control: Color32,
    normal: Color32,
    point_fill: Color32,
    selected: Color32,
    problem: Color32,
    text: Color32,
    curves: [Color32; 6],
}

impl Palette {
    fn new(dark: bool) -> Self {
        if dark {
            Self {
                background: Color32::from_rgb(0x17, 0x1a, 0x21),
                grid_minor: Color32::from_rgb(0x1f, 0x23, 0x2c),
                grid_major: Color32::from_rgb(0x29, 0x2e, 0x39),
                axis: Color32::from_rgb(0x3a, 0x41, 0x50),
                control: Color32::from_rgb(0x7d, 0x86, 0x96),
                normal: Color32::from_rgb(0xb9, 0xc1, 0xcc),
                point_fill: Color32::from_rgb(0x17, 0x1a, 0x21),
                selected: Color32::from_rgb(0xff, 0xd1, 0x4a),
                problem: Color32::from_rgb(0xff, 0x4d, 0x5e),
                text: Color32::from_rgb(0xa8, 0xb0, 0xbc),
                curves: [
                    Color32::from_rgb(0x5b, 0xa8, 0xff),
                    Color32::from_rgb(0xff, 0x92, 0x4c),
                    Color32::from_rgb(0x45, 0xd4, 0x8f),
                    Color32::from_rgb(0xe0, 0x6c, 0xe0),
                    Color32::from_rgb(0x4f, 0xd6, 0xe3),
                    Color32::from_rgb(0xf0, 0xc6, 0x4a),
                ],
            }
        } else {
            Self {
                background: Color32::from_rgb(0xfb, 0xfb, 0xf8),
                grid_minor: Color32::from_rgb(0xee, 0xee, 0xea),
                grid_major: Color32::from_rgb(0xdf, 0xdf, 0xda),
                axis: Color32::from_rgb(0xc4, 0xc4, 0xbe),
                control: Color32::from_rgb(0x86, 0x8b, 0x94),
                normal: Color32::from_rgb(0x55, 0x5c, 0x66),
                point_fill: Color32::WHITE,
                selected: Color32::from_rgb(0xe0, 0x8a, 0x00),
                problem: Color32::from_rgb(0xe0, 0x1e, 0x37),
                text: Color32::from_rgb(0x55, 0x5c, 0x66),
                curves: [
                    Color32::from_rgb(0x1f, 0x6f, 0xd6),
                    Color32::from_rgb(0xd9, 0x5f, 0x0e),
                    Color32::from_rgb(0x13, 0x9a, 0x5a),
                    Color32::from_rgb(0xb0, 0x2f, 0xb0),
                    Color32::from_rgb(0x0e, 0x93, 0xa3),
                    Color32::from_rgb(0xb8, 0x8a, 0x00),
                ],
            }
        }
    }

    fn curve(&self, i: usize) -> Color32 {
        self.curves[i % self.curves.len()]
    }
}

/// The canvas: fills `ui`'s remaining space.
pub fn show(app: &mut EditorApp, ui: &mut egui::Ui) {
    let rect = ui.available_rect_before_wrap();
    let response = ui.allocate_rect(rect, Sense::click_and_drag());
    let viewports = if app.settings.side_by_side {
        let mid = rect.center().x;
        vec![
            Rect::from_min_max(rect.min, Pos2::new(mid - 1.0, rect.max.y)),
            Rect::from_min_max(Pos2::new(mid + 1.0, rect.min.y), rect.max),
        ]
    } else {
        vec![rect]
    };
    app.view.viewports_screen.clone_from(&viewports);
    if !app.view.fitted && rect.width() > 1.0 {
        fit(app);
    }
    let ctx = ui.ctx().clone();
    app.sync_background(&ctx);
    interact(app, ui, &response);
    app.update_caches(ctx.pixels_per_point());

    let palette = Palette::new(ui.visuals().dark_mode);
    let mut stats = FrameStats::default();
    for (k, vp) in viewports.iter().enumerate() {
        let painter = ui.painter_at(*vp);
        let linear_view = k == 1;
        paint_view(app, &painter, *vp, linear_view, palette, &mut stats);
    }
    if let Drag::Select {
        from_screen,
        to_screen,
    } = app.view.drag
    {
        let r = Rect::from_two_pos(from_screen, to_screen);
        let painter = ui.painter_at(rect);
        painter.rect_filled(r, 0.0, palette.selected.gamma_multiply(0.08));
        painter.rect_stroke(
            r,
            0.0,
            Stroke::new(1.0, palette.selected),
            egui::StrokeKind::Inside,
        );
    }
    if viewports.len() == 2 {
        ui.painter().vline(
            rect.center().x,
            rect.y_range(),
            Stroke::new(2.0, palette.grid_major),
        );
    }
    app.stats = stats;
    app.ui.issue = issue_message(app);
}

/// Frames the whole drawing (and its background image) in the main viewport.
pub fn fit(app: &mut EditorApp) {
    let vp = app.viewport();
    let mut bounds = app.doc.drawing().bounds();
    if let (Some(bg), Some(tex)) = (Background::of(app.doc.drawing()), &app.files.background)
        && tex.texture.is_ok()
    {
        let (lo, hi) = background_rect_canvas(&bg, tex.size);
        bounds = Some(match bounds {
            Some((a, b)) => (a.min(lo), b.max(hi)),
            None => (lo, hi),
        });
    }
    match bounds {
        Some(b) => app.view.camera.fit(vp, b),
        None => app.view.camera = Camera::default(),
    }
    app.view.fitted = true;
}

fn viewport_at(app: &EditorApp, pos_screen: Pos2) -> Rect {
    app.view
        .viewports_screen
        .iter()
        .copied()
        .find(|r| r.contains(pos_screen))
        .unwrap_or_else(|| app.viewport())
}

fn dist_to_segment(p: Pos2, a: Pos2, b: Pos2) -> (f32, f32) {
    let ab = b - a;
    let len2 = ab.length_sq();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((a + ab * t).distance(p), t)
}

fn edge_count(curve: &Curve) -> usize {
    let n = curve.pnps.len();
    if curve.closed && n > 2 {
        n
    } else {
        n.saturating_sub(1)
    }
}

/// What is under `pos_screen` in viewport `vp`: the nearest point or handle
/// within the pick radius, else the nearest edge or curve stretch.
#[must_use]
pub fn hit_test(app: &EditorApp, vp: Rect, pos_screen: Pos2) -> Option<Hit> {
    let cam = &app.view.camera;
    let radius = app.settings.pick_radius;
    let linear_view = app.view.viewports_screen.get(1) == Some(&vp);
    let mut best: Option<(f32, Hit)> = None;
    let consider = |d: f32, hit: Hit, best: &mut Option<(f32, Hit)>| {
        if d <= radius && best.is_none_or(|(bd, _)| d < bd) {
            *best = Some((d, hit));
        }
    };
    // Points and handles; the active curve wins ties by going first.
    let order = curve_order(app);
    for &c in &order {
        let curve = &app.doc.drawing().curves[c];
        for (i, q) in curve.pnps.iter().enumerate() {
            let Some(p) = finite_screen(cam, vp, q.p) else {
                continue;
            };
            consider(
                p.distance(pos_screen),
                Hit::Point { curve: c, index: i },
                &mut best,
            );
            if app.settings.show_control_normals {
                let tip = p + Camera::screen_dir_from_canvas(q.n) * app.settings.normal_length;
                consider(
                    tip.distance(pos_screen),
                    Hit::Handle { curve: c, index: i },
                    &mut best,
                );
            }
        }
    }
    if let Some((_, hit)) = best {
        return Some(hit);
    }
    // Control edges.
    for &c in &order {
        let curve = &app.doc.drawing().curves[c];
        if !app.settings.show_control_polygon {
            break;
        }
        let n = curve.pnps.len();
        for e in 0..edge_count(curve) {
            let (a, b) = (curve.pnps[e].p, curve.pnps[(e + 1) % n].p);
            let (Some(sa), Some(sb)) = (finite_screen(cam, vp, a), finite_screen(cam, vp, b))
            else {
                continue;
            };
            let (d, t) = dist_to_segment(pos_screen, sa, sb);
            let t = f64::from(t);
            let pos_canvas = a.lerp(b, t);
            consider(
                d,
                Hit::Edge {
                    curve: c,
                    edge: e,
                    t,
                    pos_canvas,
                },
                &mut best,
            );
        }
    }
    if let Some((_, hit)) = best {
        return Some(hit);
    }
    // The refined curve.
    for &c in &order {
        let Some(cache) = app.caches.get(c) else {
            continue;
        };
        let refined = if linear_view {
            &cache.linear.pnps
        } else {
            &cache.modified.pnps
        };
        let mut nearest: Option<(f32, DVec2)> = None;
        for q in refined {
            if let Some(s) = finite_screen(cam, vp, q.p) {
                let d = s.distance(pos_screen);
                if d <= radius && nearest.is_none_or(|(bd, _)| d < bd) {
                    nearest = Some((d, q.p));
                }
            }
        }
        if let Some((d, pos_canvas)) = nearest
            && let Some((edge, t)) = nearest_edge(&app.doc.drawing().curves[c], pos_canvas)
        {
            consider(
                d,
                Hit::Curve {
                    curve: c,
                    edge,
                    t,
                    pos_canvas,
                },
                &mut best,
            );
        }
    }
    best.map(|(_, h)| h)
}

/// The control edge nearest to `pos_canvas` and the parameter of the
/// projection on it.
fn nearest_edge(curve: &Curve, pos_canvas: DVec2) -> Option<(usize, f64)> {
    let n = curve.pnps.len();
    let mut best: Option<(f64, usize, f64)> = None;
    for e in 0..edge_count(curve) {
        let (a, b) = (curve.pnps[e].p, curve.pnps[(e + 1) % n].p);
        let ab = b - a;
        let len2 = ab.length_squared();
        let t = if len2 > 0.0 {
            ((pos_canvas - a).dot(ab) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let d = a.lerp(b, t).distance(pos_canvas);
        if best.is_none_or(|(bd, _, _)| d < bd) {
            best = Some((d, e, t));
        }
    }
    best.map(|(_, e, t)| (e, t))
}

fn curve_order(app: &EditorApp) -> Vec<usize> {
    let n = app.doc.drawing().curves.len();
    let mut order: Vec<usize> = Vec::with_capacity(n);
    if let Some(a) = app.view.active.filter(|&a| a < n) {
        order.push(a);
    }
    order.extend((0..n).rev().filter(|&c| Some(c) != app.view.active));
    order
}

/// The pair inserted at parameter `t` of edge `edge`: at `pos_canvas`, with
/// the normal of the circle average of the edge's pairs.
fn inserted_pnp(curve: &Curve, edge: usize, t: f64, pos_canvas: DVec2) -> Option<Pnp> {
    let n = curve.pnps.len();
    let (a, b) = (*curve.pnps.get(edge)?, *curve.pnps.get((edge + 1) % n)?);
    let normal = match circle_average(a, b, t) {
        Ok(avg) => avg.n,
        // Opposite normals: fall back to the edge's perpendicular, on the
        // side of the first normal.
        Err(_) => {
            let perp = (b.p - a.p).perp().normalize_or(a.n);
            if perp.dot(a.n) < 0.0 { -perp } else { perp }
        }
    };
    Pnp::new(pos_canvas, normal).ok()
}

/// Inserts a point where `hit` (an edge or curve hit) is.
pub fn insert_at(app: &mut EditorApp, hit: Hit) -> bool {
    let (curve, edge, t, pos_canvas) = match hit {
        Hit::Edge {
            curve,
            edge,
            t,
            pos_canvas,
        }
        | Hit::Curve {
            curve,
            edge,
            t,
            pos_canvas,
        } => (curve, edge, t, pos_canvas),
        _ => return false,
    };
    let Some(pnp) = app
        .doc
        .drawing()
        .curves
        .get(curve)
        .and_then(|c| inserted_pnp(c, edge, t, pos_canvas))
    else {
        return false;
    };
    let index = edge + 1;
    if app.apply(Edit::InsertPnp { curve, index, pnp }).is_ok() {
        app.view.active = Some(curve);
        app.view.selected.clear();
        app.view.selected.insert(index);
        true
    } else {
        false
    }
}

/// Adds a point at `pos_canvas` to the nearer end of the active open polygon
/// (or starts a new polygon when there is none).
pub fn extend_at(app: &mut EditorApp, pos_canvas: DVec2) {
    let Some(curve) = app
        .view
        .active
        .filter(|&a| a < app.doc.drawing().curves.len())
    else {
        new_polygon_at(app, pos_canvas);
        return;
    };
    let c = &app.doc.drawing().curves[curve];
    if c.closed {
        app.ui.status = Some("The polygon is closed: open it (C) to extend it".into());
        return;
    }
    let (index, neighbour) = match (c.pnps.first(), c.pnps.last()) {
        (Some(first), Some(last)) => {
            if c.pnps.len() > 1 && first.p.distance(pos_canvas) < last.p.distance(pos_canvas) {
                (0, *first)
            } else {
                (c.pnps.len(), *last)
            }
        }
        _ => (
            0,
            Pnp {
                p: pos_canvas,
                n: DVec2::Y,
            },
        ),
    };
    let edge = pos_canvas - neighbour.p;
    let perp = edge.perp().normalize_or(neighbour.n);
    let normal = if perp.dot(neighbour.n) < 0.0 {
        -perp
    } else {
        perp
    };
    if let Ok(pnp) = Pnp::new(pos_canvas, normal)
        && app.apply(Edit::InsertPnp { curve, index, pnp }).is_ok()
    {
        app.view.selected.clear();
        app.view.selected.insert(index);
    }
}

/// Starts a new open polygon with one point at `pos_canvas`, and switches to
/// the Extend tool.
pub fn new_polygon_at(app: &mut EditorApp, pos_canvas: DVec2) {
    let Ok(pnp) = Pnp::new(pos_canvas, DVec2::Y) else {
        return;
    };
    let mut curve = Curve::new(false, vec![pnp]);
    curve.name = format!("Polygon {}", app.doc.drawing().curves.len() + 1);
    let index = app.doc.drawing().curves.len();
    if app.apply(Edit::AddCurve { index, curve }).is_ok() {
        app.view.active = Some(index);
        app.view.selected = [0].into();
        app.view.tool = Tool::Extend;
    }
}

fn interact(app: &mut EditorApp, ui: &egui::Ui, response: &egui::Response) {
    let (pointer, press_origin, shift, space, scroll, zoom) = ui.input(|i| {
        (
            i.pointer.hover_pos(),
            i.pointer.press_origin(),
            i.modifiers.shift,
            i.key_down(egui::Key::Space),
            i.smooth_scroll_delta.y,
            i.zoom_delta(),
        )
    });
    app.view.cursor_canvas = pointer
        .filter(|p| response.rect.contains(*p))
        .map(|p| app.view.camera.canvas_from_screen(viewport_at(app, p), p));

    // Zoom at the cursor.
    if response.contains_pointer()
        && let Some(p) = pointer
    {
        let factor = f64::from(zoom) * (f64::from(scroll) / 240.0).exp();
        if (factor - 1.0).abs() > 1e-9 {
            let vp = viewport_at(app, p);
            app.view.camera.zoom_at(vp, p, factor);
        }
    }

    // Pan: middle drag, or Space + drag.
    if response.dragged_by(PointerButton::Middle)
        || (response.dragged_by(PointerButton::Primary) && app.view.drag == Drag::Pan)
    {
        app.view.camera.pan_by(response.drag_delta());
    }

    if response.drag_started_by(PointerButton::Primary) {
        let origin = press_origin.or(pointer).unwrap_or(response.rect.center());
        start_drag(app, origin, space, shift);
    } else if response.dragged_by(PointerButton::Primary)
        && let Some(p) = response.interact_pointer_pos()
    {
        continue_drag(app, p, shift);
    }
    if response.drag_stopped() {
        app.history.end_gesture(app.doc.drawing());
        if let Drag::Select {
            from_screen,
            to_screen,
        } = app.view.drag
        {
            select_in(app, Rect::from_two_pos(from_screen, to_screen));
        }
        app.view.drag = Drag::None;
    }

    if response.double_clicked() {
        if let Some(p) = pointer
            && app.view.tool == Tool::Edit
            && let Some(hit @ (Hit::Edge { .. } | Hit::Curve { .. })) =
                hit_test(app, viewport_at(app, p), p)
        {
            insert_at(app, hit);
        }
    } else if response.clicked_by(PointerButton::Primary)
        && let Some(p) = response.interact_pointer_pos().or(pointer)
    {
        click(app, p, shift);
    }

    // Hover feedback.
    if let Some(p) = pointer.filter(|p| response.rect.contains(*p)) {
        let hit = hit_test(app, viewport_at(app, p), p);
        app.ui.hover = hit;
        let icon = match (&app.view.drag, hit, app.view.tool) {
            (Drag::Pan, _, _) => CursorIcon::Grabbing,
            (Drag::Point { .. } | Drag::Points { .. } | Drag::Curve { .. }, _, _) => {
                CursorIcon::Grabbing
            }
            (Drag::Select { .. }, _, _) => CursorIcon::Crosshair,
            (Drag::Normal { .. }, _, _) => CursorIcon::Crosshair,
            _ if space => CursorIcon::Grab,
            (_, Some(Hit::Point { .. }), Tool::Edit) => CursorIcon::Grab,
            (_, Some(Hit::Handle { .. }), Tool::Edit) => CursorIcon::Crosshair,
            (_, Some(_), Tool::Move) => CursorIcon::Move,
            (_, Some(Hit::Edge { .. } | Hit::Curve { .. }), Tool::Insert) => CursorIcon::Copy,
            (_, _, Tool::Extend | Tool::NewPolygon | Tool::Reflect { .. }) => CursorIcon::Crosshair,
            _ => CursorIcon::Default,
        };
        ui.ctx().set_cursor_icon(icon);
    } else {
        app.ui.hover = None;
    }
}

/// Adds the active polygon's points inside `rect_screen` (in the viewport
/// where the selection was drawn) to the selection.
fn select_in(app: &mut EditorApp, rect_screen: Rect) {
    let Some(c) = app.view.active else {
        return;
    };
    let vp = viewport_at(app, rect_screen.center());
    let Some(curve) = app.doc.drawing().curves.get(c) else {
        return;
    };
    let inside: Vec<usize> = curve
        .pnps
        .iter()
        .enumerate()
        .filter(|(_, q)| {
            finite_screen(&app.view.camera, vp, q.p).is_some_and(|p| rect_screen.contains(p))
        })
        .map(|(i, _)| i)
        .collect();
    let count = inside.len();
    app.view.selected.extend(inside);
    app.ui.status = Some(format!(
        "{count} point{} added to the selection ({} selected)",
        if count == 1 { "" } else { "s" },
        app.view.selected.len()
    ));
}

fn start_drag(app: &mut EditorApp, origin: Pos2, space: bool, shift: bool) {
    app.history.end_gesture(app.doc.drawing());
    if space {
        app.view.drag = Drag::Pan;
        return;
    }
    let vp = viewport_at(app, origin);
    app.ui.drag_viewport = Some(vp);
    let press_canvas = app.view.camera.canvas_from_screen(vp, origin);
    let hit = hit_test(app, vp, origin);
    app.view.drag = match (app.view.tool, hit) {
        (Tool::Move, Some(h)) => {
            let curve = h.curve();
            app.set_active(curve);
            app.history.begin_gesture(app.doc.drawing());
            Drag::Curve {
                curve,
                start: app.doc.drawing().curves[curve].pnps.clone(),
                press_canvas,
            }
        }
        (_, Some(Hit::Point { curve, index })) => {
            app.set_active(curve);
            if !app.view.selected.contains(&index) {
                app.view.selected = [index].into();
            }
            app.history.begin_gesture(app.doc.drawing());
            if app.view.selected.len() > 1 {
                Drag::Points {
                    curve,
                    start: app.doc.drawing().curves[curve].pnps.clone(),
                    indices: app.view.selected.iter().copied().collect(),
                    press_canvas,
                }
            } else {
                Drag::Point {
                    curve,
                    index,
                    grab_canvas: app.doc.drawing().curves[curve].pnps[index].p - press_canvas,
                }
            }
        }
        (_, Some(Hit::Handle { curve, index })) => {
            app.set_active(curve);
            app.view.selected = [index].into();
            app.history.begin_gesture(app.doc.drawing());
            Drag::Normal { curve, index }
        }
        (Tool::Edit, None) if shift => Drag::Select {
            from_screen: origin,
            to_screen: origin,
        },
        _ => Drag::Pan,
    };
}

fn continue_drag(app: &mut EditorApp, pos_screen: Pos2, shift: bool) {
    let vp = app.ui.drag_viewport.unwrap_or_else(|| app.viewport());
    let pos_canvas = app.view.camera.canvas_from_screen(vp, pos_screen);
    let edit = match &mut app.view.drag {
        Drag::Point {
            curve,
            index,
            grab_canvas,
        } => {
            let Some(old) = app
                .doc
                .drawing()
                .curves
                .get(*curve)
                .and_then(|c| c.pnps.get(*index))
            else {
                return;
            };
            Edit::SetPnp {
                curve: *curve,
                index: *index,
                pnp: Pnp {
                    p: pos_canvas + *grab_canvas,
                    n: old.n,
                },
            }
        }
        Drag::Normal { curve, index } => {
            let Some(old) = app
                .doc
                .drawing()
                .curves
                .get(*curve)
                .and_then(|c| c.pnps.get(*index))
            else {
                return;
            };
            let dir = pos_canvas - old.p;
            if dir.length().partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                return;
            }
            let mut angle = dir.y.atan2(dir.x);
            if shift {
                let step = 15f64.to_radians();
                angle = (angle / step).round() * step;
            }
            Edit::SetPnp {
                curve: *curve,
                index: *index,
                pnp: Pnp {
                    p: old.p,
                    n: DVec2::from_angle(angle),
                },
            }
        }
        Drag::Curve {
            curve,
            start,
            press_canvas,
        } => {
            let delta = pos_canvas - *press_canvas;
            Edit::SetPnps {
                curve: *curve,
                pnps: start
                    .iter()
                    .map(|q| Pnp {
                        p: q.p + delta,
                        n: q.n,
                    })
                    .collect(),
            }
        }
        Drag::Points {
            curve,
            start,
            indices,
            press_canvas,
        } => {
            let delta = pos_canvas - *press_canvas;
            let mut pnps = start.clone();
            for &i in indices.iter() {
                if let Some(q) = pnps.get_mut(i) {
                    q.p += delta;
                }
            }
            Edit::SetPnps {
                curve: *curve,
                pnps,
            }
        }
        Drag::Select { to_screen, .. } => {
            *to_screen = pos_screen;
            return;
        }
        Drag::Pan | Drag::None => return,
    };
    if let Err(e) = app.gesture_edit(edit) {
        app.ui.status = Some(e.to_string());
    }
}

fn click(app: &mut EditorApp, pos_screen: Pos2, shift: bool) {
    let vp = viewport_at(app, pos_screen);
    let pos_canvas = app.view.camera.canvas_from_screen(vp, pos_screen);
    let hit = hit_test(app, vp, pos_screen);
    match app.view.tool {
        Tool::Edit | Tool::Move => match hit {
            Some(Hit::Point { curve, index } | Hit::Handle { curve, index }) => {
                let same = app.view.active == Some(curve);
                app.set_active(curve);
                if shift && same {
                    if !app.view.selected.remove(&index) {
                        app.view.selected.insert(index);
                    }
                } else {
                    app.view.selected = [index].into();
                }
            }
            Some(h) => {
                app.set_active(h.curve());
                if !shift {
                    app.view.selected.clear();
                }
            }
            None => {
                if !shift {
                    app.view.selected.clear();
                }
            }
        },
        Tool::Insert => match hit {
            Some(h @ (Hit::Edge { .. } | Hit::Curve { .. })) => {
                insert_at(app, h);
            }
            _ => app.ui.status = Some("Click on an edge or on the curve to insert a point".into()),
        },
        Tool::Extend => extend_at(app, pos_canvas),
        Tool::NewPolygon => new_polygon_at(app, pos_canvas),
        Tool::Reflect { first_canvas } => match first_canvas {
            None => {
                app.view.tool = Tool::Reflect {
                    first_canvas: Some(pos_canvas),
                }
            }
            Some(first) => {
                let dir = pos_canvas - first;
                if let Some(curve) = app.view.active
                    && dir.length() * app.view.camera.points_per_unit > 2.0
                {
                    let line = super::Line {
                        point_canvas: first,
                        dir_canvas: dir,
                    };
                    let _ = app.apply(Edit::Reflect { curve, line });
                    app.view.tool = Tool::Edit;
                } else {
                    app.ui.status = Some("Pick two distinct points for the mirror line".into());
                }
            }
        },
    }
}

fn polyline(cam: &Camera, vp: Rect, pnps: &[Pnp]) -> Vec<Pos2> {
    pnps.iter()
        .filter_map(|q| finite_screen(cam, vp, q.p))
        .collect()
}

/// The dashes of the linear curve, in screen points.
const DASH: f32 = 7.0;
/// The gaps between dashes, in screen points.
const DASH_GAP: f32 = 5.0;
/// One dash and one gap.
const DASH_PERIOD: f32 = DASH + DASH_GAP;
/// How far outside the view a curve chunk still counts as visible, in screen
/// points: more than half the widest stroke, so no cut end shows.
pub const CULL_MARGIN_POINTS: f32 = 8.0;
/// Below this mean control-edge length on screen (points), an inactive
/// polygon's point and normal markers are not drawn: they would overlap.
pub const DENSE_CONTROLS_POINTS: f32 = 6.0;
/// Below this mean control-edge length on screen (points), an inactive
/// polygon's control polygon is not drawn either: it runs within a fraction
/// of a point of the curve.
pub const DENSE_POLYGON_POINTS: f32 = 3.0;
/// On a dense active polygon (mean control edge under
/// [`DENSE_CONTROLS_POINTS`] on screen), a point's markers are drawn only
/// when it is at least this far (points) from the last point marked before
/// it; the selected, hovered and dragged points and an open polygon's ends
/// are always marked. Hit-testing still sees every point, and zooming in
/// spreads the points until all are marked.
pub const MARKER_SPACING_POINTS: f32 = 4.0;
/// The linear (dashed) curve is drawn through points at least this far apart
/// on screen (points): a dash then takes a few segments, not dozens, and the
/// chords stay within a hundredth of a point of the curve.
pub const DASH_DECIMATE_POINTS: f32 = 1.5;

/// The modified (solid) curve is drawn through points at least this far apart
/// on screen (points). Auto levels refine to half a pixel or less, for the
/// geometry; a chord of one point on a curve of radius `R` points strays
/// `1/(8R)` from it, far below the line's antialiasing.
pub const CURVE_DECIMATE_POINTS: f32 = 1.0;

/// The dashes along `pts`, the first starting `offset` points in (the
/// pattern of `egui`'s `Shape::dashed_line_with_offset`, [`DASH`] on,
/// [`DASH_GAP`] off), each dash one polyline shape through the points it
/// spans rather than one shape per segment.
#[must_use]
pub fn dashes(pts: &[Pos2], stroke: Stroke, offset: f32) -> Vec<Shape> {
    let mut out = Vec::new();
    // Distance from the current point to the next dash start or end.
    let mut to_next = offset;
    let mut dash: Vec<Pos2> = Vec::new();
    let mut drawing = false;
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = a.distance(b);
        let mut at = 0.0;
        while at + to_next < len {
            at += to_next;
            let p = a + (b - a) * (at / len);
            if drawing {
                dash.push(p);
                out.push(Shape::line(std::mem::take(&mut dash), stroke));
                to_next = DASH_GAP;
            } else {
                dash.push(p);
                to_next = DASH;
            }
            drawing = !drawing;
        }
        to_next -= len - at;
        if drawing {
            dash.push(b);
        }
    }
    if drawing && dash.len() > 1 {
        out.push(Shape::line(dash, stroke));
    }
    out
}

/// `pts` without the points closer than `min_points` to the last one kept
/// (the first and the last point always stay).
#[must_use]
pub fn decimate(pts: &[Pos2], min_points: f32) -> Vec<Pos2> {
    let mut out: Vec<Pos2> = Vec::with_capacity(pts.len());
    for (i, &p) in pts.iter().enumerate() {
        let keep = match out.last() {
            None => true,
            Some(&q) => i + 1 == pts.len() || q.distance(p) >= min_points,
        };
        if keep {
            out.push(p);
        }
    }
    out
}

/// The canvas rectangle (lower-left, upper-right) that viewport `vp` shows,
/// grown by `margin_points` screen points on every side.
#[must_use]
pub fn visible_canvas(cam: &Camera, vp: Rect, margin_points: f32) -> (DVec2, DVec2) {
    let grown = vp.expand(margin_points);
    let a = cam.canvas_from_screen(vp, grown.left_bottom());
    let b = cam.canvas_from_screen(vp, grown.right_top());
    (a.min(b), a.max(b))
}

/// A run of consecutive chunks of a refined polyline to draw as one line.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The first chunk.
    pub first: usize,
    /// How many chunks, wrapping past the last to chunk 0 on a closed curve.
    pub count: usize,
    /// The whole closed curve is visible: draw it as one closed line.
    pub whole_closed: bool,
    /// The polyline length before the run's first chunk, in canvas units
    /// (the dash phase).
    pub before_canvas: f64,
}

/// The runs of chunks of `refined` whose boxes meet the canvas rectangle
/// `lo_canvas..hi_canvas`. On a closed curve a run may wrap from the last
/// chunk to the first.
#[must_use]
pub fn visible_runs(refined: &Refined, lo_canvas: DVec2, hi_canvas: DVec2) -> Vec<Run> {
    let n = refined.chunks.len();
    let mut runs: Vec<Run> = Vec::new();
    let mut before_canvas = 0.0;
    for (k, chunk) in refined.chunks.iter().enumerate() {
        if chunk.meets(lo_canvas, hi_canvas) {
            match runs.last_mut() {
                Some(r) if r.first + r.count == k => r.count += 1,
                _ => runs.push(Run {
                    first: k,
                    count: 1,
                    whole_closed: false,
                    before_canvas,
                }),
            }
        }
        before_canvas += chunk.len_canvas;
    }
    if refined.closed {
        if runs.len() == 1 && runs[0].count == n {
            runs[0].whole_closed = true;
        } else if runs.len() > 1
            && runs[0].first == 0
            && runs.last().is_some_and(|r| r.first + r.count == n)
        {
            // The run through the closing segment continues at chunk 0.
            let head = runs.remove(0);
            if let Some(last) = runs.last_mut() {
                last.count += head.count;
            }
        }
    }
    runs
}

/// The screen polyline of `run`: its chunks' points, each shared end once.
fn run_polyline(cam: &Camera, vp: Rect, refined: &Refined, run: &Run) -> Vec<Pos2> {
    let n = refined.chunks.len();
    let mut pts: Vec<Pos2> = Vec::with_capacity(run.count * CHUNK + 1);
    for j in 0..run.count {
        let k = (run.first + j) % n.max(1);
        let skip = usize::from(j > 0);
        pts.extend(
            refined
                .chunk_points(k)
                .skip(skip)
                .filter_map(|p| finite_screen(cam, vp, p)),
        );
    }
    pts
}

fn paint_grid(painter: &egui::Painter, cam: &Camera, vp: Rect, palette: Palette) {
    // The smallest 1-2-5 step that is at least 24 points on screen.
    let min_step = 24.0 / cam.points_per_unit;
    let base = 10f64.powf(min_step.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|k| k * base)
        .find(|&s| s >= min_step)
        .unwrap_or(10.0 * base);
    if !step.is_finite() || step <= 0.0 {
        return;
    }
    let lo = cam.canvas_from_screen(vp, vp.left_bottom());
    let hi = cam.canvas_from_screen(vp, vp.right_top());
    let major = step * 5.0;
    let lines = ((hi.x - lo.x) / step) + ((hi.y - lo.y) / step);
    if !(lines.is_finite() && lines < 2000.0) {
        return;
    }
    let is_major = |v: f64| ((v / major).round() * major - v).abs() < step * 1e-3;
    let mut x = (lo.x / step).floor() * step;
    while x <= hi.x {
        let sx = cam.screen_from_canvas(vp, DVec2::new(x, 0.0)).x;
        let color = if x.abs() < step * 1e-3 {
            palette.axis
        } else if is_major(x) {
            palette.grid_major
        } else {
            palette.grid_minor
        };
        painter.vline(sx, vp.y_range(), Stroke::new(1.0, color));
        x += step;
    }
    let mut y = (lo.y / step).floor() * step;
    while y <= hi.y {
        let sy = cam.screen_from_canvas(vp, DVec2::new(0.0, y)).y;
        let color = if y.abs() < step * 1e-3 {
            palette.axis
        } else if is_major(y) {
            palette.grid_major
        } else {
            palette.grid_minor
        };
        painter.hline(vp.x_range(), sy, Stroke::new(1.0, color));
        y += step;
    }
}

fn paint_view(
    app: &EditorApp,
    painter: &egui::Painter,
    vp: Rect,
    linear_view: bool,
    palette: Palette,
    stats: &mut FrameStats,
) {
    let cam = &app.view.camera;
    let s = &app.settings;
    painter.rect_filled(vp, 0.0, palette.background);
    if s.show_grid {
        paint_grid(painter, cam, vp, palette);
    }
    // The background image.
    if let (Some(bg), Some(tex)) = (Background::of(app.doc.drawing()), &app.files.background)
        && let Ok(texture) = &tex.texture
    {
        let (lo, hi) = background_rect_canvas(&bg, tex.size);
        if let (Some(a), Some(b)) = (
            finite_screen(cam, vp, DVec2::new(lo.x, hi.y)),
            finite_screen(cam, vp, DVec2::new(hi.x, lo.y)),
        ) {
            let tint = Color32::WHITE.gamma_multiply(bg.opacity as f32);
            painter.image(
                texture.id(),
                Rect::from_min_max(a, b),
                Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0)),
                tint,
            );
        }
    }

    let n_curves = app.doc.drawing().curves.len();
    let active = app.view.active;
    // Curves, inactive first so the active one is on top.
    let mut order: Vec<usize> = (0..n_curves).filter(|&c| Some(c) != active).collect();
    order.extend(active.filter(|&a| a < n_curves));
    for &c in &order {
        let Some(cache) = app.caches.get(c) else {
            continue;
        };
        let color = palette.curve(c);
        // Only the chunks that meet the view are drawn (culling).
        let (lo_canvas, hi_canvas) = visible_canvas(cam, vp, CULL_MARGIN_POINTS);
        // The linear twin: dashed and lighter.
        if linear_view || s.show_linear {
            let light = color.gamma_multiply(if linear_view { 0.95 } else { 0.7 });
            let stroke = Stroke::new(if linear_view { 2.0 } else { 1.5 }, light);
            for run in visible_runs(&cache.linear, lo_canvas, hi_canvas) {
                let pts = decimate(
                    &run_polyline(cam, vp, &cache.linear, &run),
                    DASH_DECIMATE_POINTS,
                );
                if pts.len() > 1 {
                    stats.linear_segments += pts.len() - 1;
                    // Keep the dash phase of the whole curve.
                    let before_screen = (run.before_canvas * cam.points_per_unit) as f32;
                    let offset =
                        (DASH_PERIOD - before_screen.rem_euclid(DASH_PERIOD)) % DASH_PERIOD;
                    painter.extend(dashes(&pts, stroke, offset));
                }
            }
        }
        // The modified curve: bold.
        if !linear_view {
            let stroke = Stroke::new(if Some(c) == active { 3.0 } else { 2.4 }, color);
            for run in visible_runs(&cache.modified, lo_canvas, hi_canvas) {
                if run.whole_closed {
                    let pts = decimate(
                        &polyline(cam, vp, &cache.modified.pnps),
                        CURVE_DECIMATE_POINTS,
                    );
                    if pts.len() > 1 {
                        stats.modified_segments += pts.len();
                        painter.add(Shape::closed_line(pts, stroke));
                    }
                } else {
                    let pts = decimate(
                        &run_polyline(cam, vp, &cache.modified, &run),
                        CURVE_DECIMATE_POINTS,
                    );
                    if pts.len() > 1 {
                        stats.modified_segments += pts.len() - 1;
                        painter.add(Shape::line(pts, stroke));
                    }
                }
            }
        }
        // Refined normals.
        if s.show_refined_normals {
            let refined = if linear_view {
                &cache.linear.pnps
            } else {
                &cache.modified.pnps
            };
            let every = (refined.len() / 400).max(1);
            let stroke = Stroke::new(1.0, color.gamma_multiply(0.45));
            for q in refined.iter().step_by(every) {
                if let Some(p) = finite_screen(cam, vp, q.p) {
                    let tip = p + Camera::screen_dir_from_canvas(q.n) * (s.normal_length * 0.45);
                    painter.line_segment([p, tip], stroke);
                }
            }
        }
        paint_controls(app, painter, vp, c, palette, stats);
    }

    // The reflect tool's line in the making.
    if let Tool::Reflect {
        first_canvas: Some(first),
    } = app.view.tool
        && let Some(a) = finite_screen(cam, vp, first)
    {
        painter.circle_filled(a, 4.0, palette.selected);
        if let Some(b) = app
            .view
            .cursor_canvas
            .and_then(|c| finite_screen(cam, vp, c))
        {
            let d = b - a;
            let far = if d.length() > 0.0 {
                d.normalized() * 4000.0
            } else {
                Vec2::ZERO
            };
            painter.extend(Shape::dashed_line(
                &[a - far, a + far],
                Stroke::new(1.2, palette.selected),
                6.0,
                4.0,
            ));
        }
    }

    if app.view.viewports_screen.len() == 2 {
        let label = if linear_view {
            "Linear (LLR / L4Pt)"
        } else {
            "Modified (MLR / M4Pt)"
        };
        painter.text(
            vp.left_top() + Vec2::new(10.0, 8.0),
            egui::Align2::LEFT_TOP,
            label,
            egui::FontId::proportional(14.0),
            palette.text,
        );
    }
}

fn paint_controls(
    app: &EditorApp,
    painter: &egui::Painter,
    vp: Rect,
    c: usize,
    palette: Palette,
    stats: &mut FrameStats,
) {
    let cam = &app.view.camera;
    let s = &app.settings;
    let curve = &app.doc.drawing().curves[c];
    let is_active = app.view.active == Some(c);
    let color = palette.curve(c);
    let n = curve.pnps.len();
    let screen: Vec<Option<Pos2>> = curve
        .pnps
        .iter()
        .map(|q| finite_screen(cam, vp, q.p))
        .collect();
    let hover = app.ui.hover;
    // Controls wholly outside the view are not drawn (culling): a point's
    // marks reach at most its normal's handle away.
    let near = vp.expand(s.normal_length + 2.0 * CULL_MARGIN_POINTS);
    let visible = |p: Pos2| near.contains(p);

    // Dense controls of inactive polygons are a blur (level of detail): their
    // point and normal markers go when they would overlap, and their polygon
    // too when it lies on the curve to within a fraction of a point.
    let edges = edge_count(curve);
    let mean_edge_points = if edges == 0 {
        f32::INFINITY
    } else {
        let len: f64 = (0..edges)
            .map(|e| curve.pnps[e].p.distance(curve.pnps[(e + 1) % n].p))
            .sum();
        (len / edges as f64 * cam.points_per_unit) as f32
    };
    let dense = mean_edge_points < DENSE_CONTROLS_POINTS;
    let show_marks = is_active || !dense;
    let show_polygon = is_active || mean_edge_points >= DENSE_POLYGON_POINTS;
    // The points whose markers are drawn: the visible ones, thinned on a
    // dense active polygon (see MARKER_SPACING_POINTS).
    let mut marked: Vec<usize> = Vec::new();
    if show_marks {
        let must_mark = |i: usize| {
            app.view.selected.contains(&i)
                || matches!(hover, Some(Hit::Point { curve, index } | Hit::Handle { curve, index })
                    if curve == c && index == i)
                || matches!(app.view.drag, Drag::Point { curve, index, .. } | Drag::Normal { curve, index }
                    if curve == c && index == i)
                || (!curve.closed && (i == 0 || i + 1 == n))
        };
        let mut last: Option<Pos2> = None;
        for (i, p) in screen.iter().enumerate() {
            let Some(p) = p.filter(|&p| visible(p)) else {
                continue;
            };
            if !dense || last.is_none_or(|q| q.distance(p) >= MARKER_SPACING_POINTS) || must_mark(i)
            {
                marked.push(i);
                last = Some(p);
            }
        }
    }
    if s.show_control_polygon && show_polygon {
        let stroke = if is_active {
            Stroke::new(1.4, color.gamma_multiply(0.8))
        } else {
            Stroke::new(1.0, palette.control.gamma_multiply(0.4))
        };
        // Runs of visible edges as polylines: one shape each, not one per
        // edge.
        let mut run: Vec<Pos2> = Vec::with_capacity(n + 1);
        // A dense polygon's runs are thinned like the curves (points at
        // least CURVE_DECIMATE_POINTS apart).
        let flush = |run: &mut Vec<Pos2>| {
            if run.len() > 1 {
                let pts = if dense {
                    decimate(run, CURVE_DECIMATE_POINTS)
                } else {
                    std::mem::take(run)
                };
                painter.add(Shape::line(pts, stroke));
            }
            run.clear();
        };
        for e in 0..edge_count(curve) {
            if let (Some(a), Some(b)) = (screen[e], screen[(e + 1) % n])
                && Rect::from_two_pos(a, b).intersects(near)
            {
                if run.last() != Some(&a) {
                    flush(&mut run);
                    run.push(a);
                }
                run.push(b);
                if matches!(hover, Some(Hit::Edge { curve, edge, .. }) if curve == c && edge == e) {
                    painter.line_segment([a, b], Stroke::new(stroke.width + 1.2, stroke.color));
                }
            } else {
                flush(&mut run);
            }
        }
        flush(&mut run);
    }
    // Degenerate edges, always shown.
    if let Some(cache) = app.caches.get(c) {
        for issue in &cache.issues {
            if let (Some(a), Some(b)) = (screen[issue.edge], screen[(issue.edge + 1) % n]) {
                stats.highlighted_edges += 1;
                painter.line_segment(
                    [a, b],
                    Stroke::new(5.0, palette.problem.gamma_multiply(0.55)),
                );
                if issue.problem == Problem::CoincidentPoints {
                    painter.circle_stroke(a, 9.0, Stroke::new(2.0, palette.problem));
                }
            }
        }
    }
    if s.show_control_normals && show_marks {
        let stroke = Stroke::new(
            1.3,
            palette
                .normal
                .gamma_multiply(if is_active { 1.0 } else { 0.32 }),
        );
        for &i in &marked {
            let (Some(p), q) = (screen[i], curve.pnps[i]) else {
                continue;
            };
            let dir = Camera::screen_dir_from_canvas(q.n);
            let tip = p + dir * s.normal_length;
            let hovered = hover == Some(Hit::Handle { curve: c, index: i })
                || app.view.drag == (Drag::Normal { curve: c, index: i });
            painter.line_segment([p, tip], stroke);
            if is_active || hovered {
                // A small arrow head just before the handle.
                let back = tip - dir * 9.0;
                let side = dir.rot90() * 3.5;
                painter.add(Shape::convex_polygon(
                    vec![tip - dir * 4.5, back + side, back - side],
                    stroke.color,
                    Stroke::NONE,
                ));
            }
            let r = if hovered {
                6.0
            } else if is_active {
                4.0
            } else {
                2.5
            };
            painter.circle(
                tip,
                r,
                palette.point_fill,
                Stroke::new(
                    1.5,
                    if hovered {
                        palette.selected
                    } else {
                        stroke.color
                    },
                ),
            );
        }
    }
    for &i in &marked {
        let Some(p) = screen[i] else {
            continue;
        };
        stats.control_points += 1;
        let selected = is_active && app.view.selected.contains(&i);
        let hovered = hover == Some(Hit::Point { curve: c, index: i });
        let r = if hovered {
            6.5
        } else if is_active {
            5.0
        } else {
            3.5
        };
        let (fill, ring) = if selected {
            (palette.selected, palette.selected)
        } else if is_active {
            (palette.point_fill, color)
        } else {
            (palette.point_fill, palette.control.gamma_multiply(0.8))
        };
        painter.circle(
            p,
            r,
            fill,
            Stroke::new(if is_active { 2.0 } else { 1.4 }, ring),
        );
    }
}

/// The status-bar message about degenerate data, if any.
fn issue_message(app: &EditorApp) -> Option<String> {
    for (c, cache) in app.caches.iter().enumerate() {
        if let Some(issue) = cache.issues.first() {
            let n = app
                .doc
                .drawing()
                .curves
                .get(c)
                .map_or(0, |k| k.pnps.len())
                .max(1);
            let what = match issue.problem {
                Problem::OppositeNormals => "opposite normals (θ = π)",
                Problem::CoincidentPoints => "coincident points",
            };
            return Some(format!(
                "Polygon {}, edge {}–{}: {what}{}",
                c + 1,
                issue.edge,
                (issue.edge + 1) % n,
                if cache.modified.error.is_some() {
                    format!(
                        "; the modified curve is shown at level {}",
                        cache.modified.levels
                    )
                } else {
                    String::new()
                }
            ));
        }
        if let Some(e) = &cache.modified.error {
            return Some(format!(
                "Polygon {}: {e}; shown at level {}",
                c + 1,
                cache.modified.levels
            ));
        }
    }
    None
}
