//! The Insert tool (I): click an edge or its stretch of curve to insert a
//! point there, with the normal of the circle average of the edge's pairs.
//! (The Edit tool's double-click inserts the same way.)

use egui::CursorIcon;

use super::{Cursors, Pointer, ToolBehaviour, ToolInfo};
use crate::app::draw::hit::{Hit, hit_test};
use crate::app::{Edit, EditorApp};
use crate::drawing::Curve;
use crate::geom::{DVec2, Pnp, circle_average};

/// The Insert tool as the keymap, the help, the toolbar and the canvas
/// see it.
pub const INFO: ToolInfo = ToolInfo {
    key: egui::Key::I,
    label: "Insert",
    help: "Insert tool: click an edge or the curve to insert a point",
    cursors: Cursors {
        point: CursorIcon::Default,
        handle: CursorIcon::Default,
        edge: CursorIcon::Copy,
        empty: CursorIcon::Default,
    },
};

/// The Insert tool.
#[derive(Debug, Clone, Copy)]
pub struct InsertTool;

impl ToolBehaviour for InsertTool {
    fn click(&self, app: &mut EditorApp, at: Pointer) {
        match at.hit {
            Some(h @ (Hit::Edge { .. } | Hit::Curve { .. })) => {
                insert_at(app, h);
            }
            _ => app.ui.status = Some("Click on an edge or on the curve to insert a point".into()),
        }
    }
}

/// The pair inserted at parameter `t` of edge `edge`: at `pos_canvas`, with
/// the normal of the circle average of the edge's pairs as its piece has
/// them: an edge that leaves a corner starts with the corner's outgoing
/// normal (the pair there holds the incoming one, of the piece before).
fn inserted_pnp(curve: &Curve, edge: usize, t: f64, pos_canvas: DVec2) -> Option<Pnp> {
    let n = curve.pnps.len();
    let (mut a, b) = (*curve.pnps.get(edge)?, *curve.pnps.get((edge + 1) % n)?);
    if let Some(out) = curve.corners.iter().find(|c| c.index == edge)
        && let Ok(leaving) = Pnp::new(a.p, out.out)
    {
        a = leaving;
    }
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
    let (curve_ix, edge, t, pos_canvas) = match hit {
        Hit::Edge {
            curve_ix,
            edge,
            t,
            pos_canvas,
        }
        | Hit::Curve {
            curve_ix,
            edge,
            t,
            pos_canvas,
        } => (curve_ix, edge, t, pos_canvas),
        _ => return false,
    };
    let Some(pnp) = app
        .doc
        .drawing()
        .curves
        .get(curve_ix)
        .and_then(|c| inserted_pnp(c, edge, t, pos_canvas))
    else {
        return false;
    };
    let index = edge + 1;
    if app
        .apply(Edit::InsertPnp {
            curve_ix,
            index,
            pnp,
        })
        .is_ok()
    {
        app.view.active = Some(curve_ix);
        app.view.selected.clear();
        app.view.selected.insert(index);
        true
    } else {
        false
    }
}

/// Whether `hit` lies on an edge or curve (insertable).
#[must_use]
pub fn insertable(hit: Option<Hit>) -> bool {
    matches!(hit, Some(Hit::Edge { .. } | Hit::Curve { .. }))
}

/// Inserts at the screen position like a double-click would (for tests and
/// scripted use); returns whether a point was inserted.
pub fn insert_at_screen(app: &mut EditorApp, pos_screen: egui::Pos2) -> bool {
    let vp = app.viewport();
    match hit_test(app, vp, pos_screen) {
        Some(hit) if insertable(Some(hit)) => insert_at(app, hit),
        _ => false,
    }
}
