//! The side panel's active polygon section: name, closed, scheme (MLR with
//! its degree m, or M4Pt), levels, reflections and naive normals.

use egui::RichText;

use super::labelled;
use super::menu_bar::keyed;
use crate::app::cache::MAX_FIXED_LEVELS;
use crate::app::keymap::Action;
use crate::app::tools::Tool;
use crate::app::{Edit, EditorApp};
use crate::doc::Levels;
use crate::geom::{DEFAULT_M, Scheme, SchemeKind};

/// A curve's settings, as the section shows them.
#[derive(Debug, Clone, Copy)]
struct CurveSettings {
    closed: bool,
    scheme: Scheme,
    levels: Levels,
}

/// The active polygon's settings and actions.
pub fn show(app: &mut EditorApp, ui: &mut egui::Ui) {
    let Some(curve) = app
        .view
        .active
        .filter(|&a| a < app.doc.drawing().curves.len())
    else {
        ui.label("No active polygon");
        return;
    };
    // The settings only (not the pairs: a clone of a large polygon each
    // frame would cost more than the rest of the panel).
    let c = {
        let c = &app.doc.drawing().curves[curve];
        CurveSettings {
            closed: c.closed,
            scheme: c.scheme,
            levels: c.levels,
        }
    };
    ui.heading("Active polygon");
    name_field(app, ui, curve);
    let mut closed = c.closed;
    if ui
        .checkbox(&mut closed, keyed("Closed", Action::ToggleClosed))
        .changed()
    {
        app.try_apply(Edit::SetClosed { curve, closed });
    }
    scheme_row(app, ui, curve, c.scheme);
    let shown = app.caches.get(curve).map_or(0, |k| k.modified.levels);
    levels_row(app, ui, curve, c.levels, shown);
    ui.label(
        RichText::new(format!(
            "shown at {shown} levels, linear twin {}",
            c.scheme.twin()
        ))
        .small()
        .weak(),
    );
    reflect_row(app, ui);
    naive_normals_row(app, ui);
}

/// The name: typed into a buffer, written as one edit when the field loses
/// focus (or on Enter).
fn name_field(app: &mut EditorApp, ui: &mut egui::Ui, curve: usize) {
    let name_now = app.doc.drawing().curves[curve].name.clone();
    let mut name = match &app.ui.name_edit {
        Some((c, typed)) if *c == curve => typed.clone(),
        _ => name_now.clone(),
    };
    let field = labelled(
        ui,
        "Name",
        egui::TextEdit::singleline(&mut name).hint_text("unnamed"),
    );
    if field.changed() {
        app.ui.name_edit = Some((curve, name));
    }
    if field.lost_focus()
        && let Some((c, typed)) = app.ui.name_edit.take()
        && c == curve
        && typed != name_now
    {
        app.try_apply(Edit::Rename { curve, name: typed });
    }
}

/// The scheme, from every scheme a curve may use, and its degree m where it has one.
fn scheme_row(app: &mut EditorApp, ui: &mut egui::Ui, curve: usize, now: Scheme) {
    let mut scheme = now;
    ui.horizontal(|ui| {
        let label = ui.label("Scheme");
        egui::ComboBox::from_id_salt("scheme")
            .selected_text(scheme.info().label)
            .show_ui(ui, |ui| {
                let m = scheme.degree().unwrap_or(DEFAULT_M);
                for kind in SchemeKind::own() {
                    let info = kind.info();
                    ui.selectable_value(&mut scheme, kind.scheme(m), info.label)
                        .on_hover_text(info.summary);
                }
            })
            .response
            .labelled_by(label.id);
        if let (Some(mut m), Some(range)) = (scheme.degree(), scheme.info().m_range)
            && ui.add(egui::Slider::new(&mut m, range).text("m")).changed()
        {
            scheme = scheme.kind().scheme(m);
        }
    });
    if scheme != now {
        app.try_apply(Edit::SetScheme { curve, scheme });
    }
}

/// Auto levels, or a fixed number (starting from the levels shown now).
fn levels_row(app: &mut EditorApp, ui: &mut egui::Ui, curve: usize, now: Levels, shown: u32) {
    ui.horizontal(|ui| {
        let levels_label = ui.label("Levels");
        let mut auto = now == Levels::Auto;
        let mut levels = now;
        if ui.radio_value(&mut auto, true, "Auto").clicked() {
            levels = Levels::Auto;
        }
        if ui.radio_value(&mut auto, false, "Fixed").clicked() && now == Levels::Auto {
            levels = Levels::Fixed(shown.max(1));
        }
        if let Levels::Fixed(mut l) = levels
            && ui
                .add(egui::DragValue::new(&mut l).range(0..=MAX_FIXED_LEVELS))
                .labelled_by(levels_label.id)
                .changed()
        {
            levels = Levels::Fixed(l);
        }
        if levels != now {
            app.try_apply(Edit::SetLevels { curve, levels });
        }
    });
}

/// Reflect top-bottom, left-right, or across a line (the Reflect tool).
fn reflect_row(app: &mut EditorApp, ui: &mut egui::Ui) {
    ui.horizontal_wrapped(|ui| {
        ui.label("Reflect");
        if ui
            .button("top–bottom")
            .on_hover_text(keyed(
                "Across the horizontal line through the centroid",
                Action::ReflectTopBottom,
            ))
            .clicked()
        {
            app.reflect_active(true);
        }
        if ui
            .button("left–right")
            .on_hover_text(keyed(
                "Across the vertical line through the centroid",
                Action::ReflectLeftRight,
            ))
            .clicked()
        {
            app.reflect_active(false);
        }
        let reflect = Tool::Reflect { first_canvas: None };
        if ui
            .button("across a line…")
            .on_hover_text(keyed(
                "Click two points of the mirror line",
                Action::Tool(reflect),
            ))
            .clicked()
        {
            app.view.tool = reflect;
        }
    });
}

/// Naive normals for the whole polygon or the selected points.
fn naive_normals_row(app: &mut EditorApp, ui: &mut egui::Ui) {
    ui.horizontal_wrapped(|ui| {
        ui.label("Naive normals");
        if ui.button("whole polygon").clicked() {
            app.naive_normals(false);
        }
        if ui
            .add_enabled(
                !app.view.selected.is_empty(),
                egui::Button::new("selected points"),
            )
            .clicked()
        {
            app.naive_normals(true);
        }
    });
}
