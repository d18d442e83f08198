//! The side panel's active polygon section: name, closed, scheme (with its
//! degree m where it has one, and its average for MLR and M4Pt), the
//! comparison scheme (any scheme, or the
//! twin), levels, reflections and initial normals (naive, average or
//! circle).

use egui::RichText;

use super::labelled;
use crate::app::cache::MAX_FIXED_LEVELS;
use crate::app::commands::Action;
use crate::app::keymap::keyed;
use crate::app::tools::Tool;
use crate::app::{Edit, EditorApp};
use crate::drawing::Levels;
use crate::geom::{Average, DEFAULT_M, NormalsMethod, Scheme, SchemeKind};

/// A curve's settings, as the section shows them.
#[derive(Debug, Clone, Copy)]
struct CurveSettings {
    closed: bool,
    scheme: Scheme,
    comparison: Option<Scheme>,
    levels: Levels,
}

/// The active polygon's settings and actions.
pub fn show(app: &mut EditorApp, ui: &mut egui::Ui) {
    let Some(curve_ix) = app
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
        let c = &app.doc.drawing().curves[curve_ix];
        CurveSettings {
            closed: c.closed,
            scheme: c.scheme,
            comparison: c.comparison,
            levels: c.levels,
        }
    };
    ui.heading("Active polygon");
    name_field(app, ui, curve_ix);
    let mut closed = c.closed;
    if ui
        .checkbox(&mut closed, keyed("Closed", Action::ToggleClosed))
        .changed()
    {
        app.try_apply(Edit::SetClosed { curve_ix, closed });
    }
    scheme_row(app, ui, curve_ix, c.scheme);
    comparison_row(app, ui, curve_ix, c.scheme, c.comparison);
    let shown = app.caches.get(curve_ix).map_or(0, |k| k.modified.levels);
    levels_row(app, ui, curve_ix, c.levels, shown);
    let compared = c.comparison.unwrap_or_else(|| c.scheme.twin());
    ui.label(
        RichText::new(format!(
            "shown at {shown} levels, compared with {compared}{}",
            if c.comparison.is_none() {
                " (the twin)"
            } else {
                ""
            }
        ))
        .small()
        .weak(),
    );
    reflect_row(app, ui);
    normals_row(app, ui);
}

/// The label of the comparison picker's entry that follows the twin.
pub const TWIN_LABEL: &str = "Twin";

/// The label of the comparison row: its picker and its m slider.
pub const COMPARE_LABEL: &str = "Compare";

/// The label of the row that picks the binary average of the curve's
/// scheme (MLR, M4Pt), shown for those only.
pub const AVERAGE_LABEL: &str = "Average";

/// The label of the row that picks the comparison scheme's average.
pub const COMPARE_AVERAGE_LABEL: &str = "Compare average";

/// `scheme` with degree `m`, keeping its average.
fn with_degree(scheme: Scheme, m: u32) -> Scheme {
    let average = scheme.average().unwrap_or_default();
    scheme.kind().scheme(m).with_average(average)
}

/// A row picking the binary average of `scheme` (each of [`Average::ALL`],
/// its summary on hover), for a scheme built from one; the scheme with the
/// average picked when it changes.
fn average_row(ui: &mut egui::Ui, label_text: &str, scheme: Scheme) -> Option<Scheme> {
    let now = scheme.average()?;
    let mut average = now;
    ui.horizontal(|ui| {
        let label = ui.label(label_text);
        egui::ComboBox::from_id_salt(label_text)
            .selected_text(now.info().label)
            .show_ui(ui, |ui| {
                for a in Average::ALL {
                    let info = a.info();
                    ui.selectable_value(&mut average, a, info.label)
                        .on_hover_text(info.summary);
                }
            })
            .response
            .labelled_by(label.id);
    });
    (average != now).then(|| scheme.with_average(average))
}

/// The comparison scheme: the twin of the curve's scheme (the default, which
/// follows the scheme), or any scheme of [`SchemeKind::ALL`] with its degree
/// m where it has one. A change is one edit.
fn comparison_row(
    app: &mut EditorApp,
    ui: &mut egui::Ui,
    curve_ix: usize,
    scheme: Scheme,
    now: Option<Scheme>,
) {
    let mut comparison = now;
    let shown = now.unwrap_or_else(|| scheme.twin());
    ui.horizontal(|ui| {
        let label = ui.label(COMPARE_LABEL);
        let selected = match now {
            None => format!("{} ({})", shown.info().label, TWIN_LABEL.to_lowercase()),
            Some(s) => s.info().label.to_owned(),
        };
        egui::ComboBox::from_id_salt("comparison")
            .selected_text(selected)
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut comparison, None, TWIN_LABEL)
                    .on_hover_text(format!(
                        "The twin of the curve's scheme, now {}; it follows the scheme",
                        scheme.twin()
                    ));
                let m = shown.degree().unwrap_or(DEFAULT_M);
                let average = shown.average().unwrap_or_default();
                for kind in SchemeKind::ALL {
                    let info = kind.info();
                    let pick = Some(kind.scheme(m).with_average(average));
                    ui.selectable_value(&mut comparison, pick, info.label)
                        .on_hover_text(info.summary);
                }
            })
            .response
            .labelled_by(label.id);
        if let (Some(mut m), Some(range)) = (shown.degree(), shown.info().m_range) {
            // The slider is told apart from the scheme's m slider by its
            // row's label (the row stays as narrow as the scheme's).
            let slider = ui
                .add(egui::Slider::new(&mut m, range))
                .labelled_by(label.id);
            ui.label("m");
            if slider.changed() {
                comparison = Some(with_degree(shown, m));
            }
        }
    });
    if let Some(picked) = average_row(ui, COMPARE_AVERAGE_LABEL, shown) {
        comparison = Some(picked);
    }
    if comparison != now {
        app.try_apply(Edit::SetComparison {
            curve_ix,
            comparison,
        });
    }
}

/// The name: typed into a buffer, written as one edit when the field loses
/// focus (or on Enter).
fn name_field(app: &mut EditorApp, ui: &mut egui::Ui, curve_ix: usize) {
    let name_now = app.doc.drawing().curves[curve_ix].name.clone();
    let mut name = match &app.ui.name_edit {
        Some((c, typed)) if *c == curve_ix => typed.clone(),
        _ => name_now.clone(),
    };
    let field = labelled(
        ui,
        "Name",
        egui::TextEdit::singleline(&mut name).hint_text("unnamed"),
    );
    if field.changed() {
        app.ui.name_edit = Some((curve_ix, name));
    }
    if field.lost_focus()
        && let Some((c, typed)) = app.ui.name_edit.take()
        && c == curve_ix
        && typed != name_now
    {
        app.try_apply(Edit::Rename {
            curve_ix,
            name: typed,
        });
    }
}

/// The scheme, from every scheme a curve may use, and its degree m where it has one.
fn scheme_row(app: &mut EditorApp, ui: &mut egui::Ui, curve_ix: usize, now: Scheme) {
    let mut scheme = now;
    ui.horizontal(|ui| {
        let label = ui.label("Scheme");
        egui::ComboBox::from_id_salt("scheme")
            .selected_text(scheme.info().label)
            .show_ui(ui, |ui| {
                let m = scheme.degree().unwrap_or(DEFAULT_M);
                // A scheme picked keeps the average chosen, where it takes one.
                let average = scheme.average().unwrap_or_default();
                for kind in SchemeKind::own() {
                    let info = kind.info();
                    let pick = kind.scheme(m).with_average(average);
                    ui.selectable_value(&mut scheme, pick, info.label)
                        .on_hover_text(info.summary);
                }
            })
            .response
            .labelled_by(label.id);
        if let (Some(mut m), Some(range)) = (scheme.degree(), scheme.info().m_range)
            && ui.add(egui::Slider::new(&mut m, range).text("m")).changed()
        {
            scheme = with_degree(scheme, m);
        }
    });
    if let Some(picked) = average_row(ui, AVERAGE_LABEL, scheme) {
        scheme = picked;
    }
    if scheme != now {
        app.try_apply(Edit::SetScheme { curve_ix, scheme });
    }
}

/// Auto levels, or a fixed number (starting from the levels shown now).
fn levels_row(app: &mut EditorApp, ui: &mut egui::Ui, curve_ix: usize, now: Levels, shown: u32) {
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
            app.try_apply(Edit::SetLevels { curve_ix, levels });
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

/// Initial normals for the whole polygon or the selected points, by the
/// method picked here (N applies it too).
fn normals_row(app: &mut EditorApp, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        let label = ui.label("Normals");
        // `None`: fair, for the curve's scheme (every own scheme reads
        // normals: MLR, M4Pt and Conic).
        let mut method = (!app.ui.normals_fair).then_some(app.ui.normals_method);
        egui::ComboBox::from_id_salt("normals_method")
            .selected_text(method.map_or("fair", NormalsMethod::name))
            .show_ui(ui, |ui| {
                for m in NormalsMethod::ALL {
                    ui.selectable_value(&mut method, Some(m), m.name())
                        .on_hover_text(m.summary());
                }
                ui.selectable_value(&mut method, None, "fair")
                    .on_hover_text(keyed(
                        "The normals that make the curve fairest for its scheme: no new crossing, at most 1.25x the naive curve's distance",
                        Action::FairNormals,
                    ));
            })
            .response
            .labelled_by(label.id)
            .on_hover_text(keyed(
                "How N and the buttons below estimate normals",
                Action::NaiveNormals,
            ));
        app.ui.normals_fair = method.is_none();
        if let Some(method) = method {
            app.ui.normals_method = method;
        }
    });
    if let Some(curve_ix) = app.active_curve() {
        let mut keep = crate::app::commands::keeps_fair(&app.doc.drawing().curves[curve_ix]);
        if ui
            .checkbox(&mut keep, "Keep normals fair")
            .on_hover_text(
                "While a point is dragged, its neighbourhood's normals are re-solved fair; a normal turned by hand stays pinned until reset (double-click its tip); saved with the polygon",
            )
            .changed()
        {
            app.toggle_keep_fair();
        }
    }
    ui.horizontal_wrapped(|ui| {
        if ui.button("whole polygon").clicked() {
            app.initial_normals(false);
        }
        if ui
            .add_enabled(
                !app.view.selected.is_empty(),
                egui::Button::new("selected points"),
            )
            .clicked()
        {
            app.initial_normals(true);
        }
    });
    if ui
        .button("Simplify polygon")
        .on_hover_text(keyed(
            "Refit with the fewest pairs whose curve stays within the Stroke tolerance of this curve",
            Action::Simplify,
        ))
        .clicked()
    {
        app.simplify_active();
    }
}
