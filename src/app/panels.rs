//! The panels around the canvas: menu bar and tools, the side panel (polygons,
//! settings, inspector, view, background), the status bar, and the dialogs
//! (help, errors, the discard prompt, paths, export, recovery).

use std::path::Path;

use egui::{Color32, RichText};

use super::canvas::{self, Hit};
use super::files::{Background, DialogKind, ExportFormat, Pending};
use super::{Edit, EditorApp, SHORTCUTS, Tool};
use crate::doc::Levels;
use crate::geom::{DEFAULT_M, DVec2, Pnp, Scheme, SchemeKind};

/// Runtime state of the panels (never persisted).
#[derive(Debug, Clone, Default)]
pub struct UiState {
    /// The last status message.
    pub status: Option<String>,
    /// The open error dialog's message.
    pub error: Option<String>,
    /// Whether the help overlay is open.
    pub show_help: bool,
    /// The degenerate-data message of the last frame.
    pub issue: Option<String>,
    /// What is under the pointer.
    pub hover: Option<Hit>,
    /// The viewport a drag started in.
    pub drag_viewport: Option<egui::Rect>,
    pub(crate) title_sent: Option<String>,
    pub(crate) trace_sent: Option<String>,
    /// The name being typed for a polygon: written as one edit when the
    /// field loses focus (or on Enter).
    pub(crate) name_edit: Option<(usize, String)>,
}

/// A label and a widget tied to it, so that screen readers (and tests) find
/// the widget by the label.
fn labelled(
    ui: &mut egui::Ui,
    label: impl Into<egui::WidgetText>,
    widget: impl egui::Widget,
) -> egui::Response {
    let l = ui.label(label);
    ui.add(widget).labelled_by(l.id)
}

/// The menu bar with the tool buttons.
pub fn menu_bar(app: &mut EditorApp, ui: &mut egui::Ui) {
    egui::Panel::top("menu_bar").show(ui, |ui| {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| file_menu(app, ui));
            ui.menu_button("Edit", |ui| {
                if ui
                    .add_enabled(
                        app.history.can_undo(),
                        egui::Button::new("Undo").shortcut_text("Ctrl+Z"),
                    )
                    .clicked()
                {
                    app.undo();
                }
                if ui
                    .add_enabled(
                        app.history.can_redo(),
                        egui::Button::new("Redo").shortcut_text("Ctrl+Shift+Z"),
                    )
                    .clicked()
                {
                    app.redo();
                }
                ui.separator();
                if ui
                    .add(egui::Button::new("Delete selected points").shortcut_text("Del"))
                    .clicked()
                {
                    app.delete_selected();
                }
            });
            ui.menu_button("View", |ui| {
                let s = &mut app.settings;
                ui.checkbox(&mut s.show_linear, "Linear overlay (L)");
                ui.checkbox(&mut s.side_by_side, "Side by side (B)");
                ui.checkbox(&mut s.show_control_polygon, "Control polygon");
                ui.checkbox(&mut s.show_control_normals, "Control normals");
                ui.checkbox(&mut s.show_refined_normals, "Refined normals");
                ui.checkbox(&mut s.show_grid, "Grid (G)");
                ui.checkbox(&mut s.show_side_panel, "Side panel");
                ui.separator();
                if ui
                    .add(egui::Button::new("Fit to view").shortcut_text("F"))
                    .clicked()
                {
                    app.view.fitted = false;
                }
            });
            ui.menu_button("Help", |ui| {
                if ui
                    .add(egui::Button::new("Keyboard shortcuts").shortcut_text("F1"))
                    .clicked()
                {
                    app.ui.show_help = true;
                }
            });
            ui.separator();
            let tools = [
                (Tool::Edit, "V"),
                (Tool::Extend, "E"),
                (Tool::Insert, "I"),
                (Tool::Move, "M"),
                (Tool::Reflect { first_canvas: None }, "R"),
                (Tool::NewPolygon, "P"),
            ];
            for (tool, key) in tools {
                let on = std::mem::discriminant(&app.view.tool) == std::mem::discriminant(&tool);
                if ui
                    .selectable_label(on, tool.label())
                    .on_hover_text(format!("Tool: {} ({key})", tool.label()))
                    .clicked()
                {
                    app.view.tool = tool;
                }
            }
        });
    });
}

fn file_menu(app: &mut EditorApp, ui: &mut egui::Ui) {
    if ui
        .add(egui::Button::new("New").shortcut_text("Ctrl+N"))
        .clicked()
    {
        app.request(Pending::New);
    }
    if ui
        .add(egui::Button::new("Open…").shortcut_text("Ctrl+O"))
        .clicked()
    {
        app.files.open_dialog(DialogKind::Open, &app.doc);
    }
    ui.menu_button("Open recent", |ui| {
        if app.settings.recent_files.is_empty() {
            ui.label("(none)");
        }
        for path in app.settings.recent_files.clone() {
            if ui.button(path.display().to_string()).clicked() {
                app.request(Pending::Open(path));
            }
        }
    });
    if ui
        .add(egui::Button::new("Save").shortcut_text("Ctrl+S"))
        .clicked()
    {
        app.save();
    }
    if ui
        .add(egui::Button::new("Save as…").shortcut_text("Ctrl+Shift+S"))
        .clicked()
    {
        app.files.open_dialog(DialogKind::SaveAs, &app.doc);
    }
    ui.separator();
    if ui
        .add(egui::Button::new("Export…").shortcut_text("Ctrl+E"))
        .clicked()
    {
        app.files.open_dialog(DialogKind::Export, &app.doc);
    }
    if ui.button("Background image…").clicked() {
        app.files.open_dialog(DialogKind::Background, &app.doc);
    }
    ui.separator();
    if ui.button("Quit").clicked() {
        if app.doc.is_dirty() {
            app.files.pending = Some(Pending::Quit);
        } else {
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }
}

/// The status bar: cursor position, counts, zoom, and messages.
pub fn status_bar(app: &mut EditorApp, ui: &mut egui::Ui) {
    egui::Panel::bottom("status_bar").show(ui, |ui| {
        ui.horizontal(|ui| {
            match app.view.cursor_canvas {
                Some(c) => ui.monospace(format!("x {:>9.4}  y {:>9.4}", c.x, c.y)),
                None => ui.monospace(format!("{:24}", "")),
            };
            ui.separator();
            let d = app.doc.drawing();
            let points: usize = d.curves.iter().map(|c| c.pnps.len()).sum();
            let refined: usize = app.caches.iter().map(|c| c.modified.pnps.len()).sum();
            ui.label(format!(
                "{} polygon{} · {points} points · {refined} refined pairs",
                d.curves.len(),
                if d.curves.len() == 1 { "" } else { "s" }
            ));
            ui.separator();
            ui.label(format!(
                "zoom {:.3} pt/unit",
                app.view.camera.points_per_unit
            ));
            ui.separator();
            ui.label(format!("tool: {}", app.view.tool.label()));
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                if let Some(issue) = &app.ui.issue {
                    ui.label(
                        RichText::new(format!("Warning: {issue}"))
                            .color(Color32::from_rgb(0xff, 0x6b, 0x6b)),
                    );
                } else if let Some(status) = &app.ui.status {
                    ui.label(status);
                }
            });
        });
    });
}

/// The side panel: polygons, the active polygon's settings, the inspector,
/// view settings and the background image.
pub fn side_panel(app: &mut EditorApp, ui: &mut egui::Ui) {
    egui::Panel::left("side_panel")
        .resizable(true)
        .default_size(270.0)
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                polygons_section(app, ui);
                ui.separator();
                active_section(app, ui);
                ui.separator();
                inspector_section(app, ui);
                ui.separator();
                view_section(app, ui);
                ui.separator();
                background_section(app, ui);
            });
        });
}

fn polygons_section(app: &mut EditorApp, ui: &mut egui::Ui) {
    ui.heading("Polygons");
    let mut activate = None;
    for (i, c) in app.doc.drawing().curves.iter().enumerate() {
        let name = if c.name.is_empty() {
            format!("Polygon {}", i + 1)
        } else {
            c.name.clone()
        };
        let text = format!(
            "{name}  ·  {}  ·  {} pts{}",
            c.scheme,
            c.pnps.len(),
            if c.closed { "" } else { " · open" }
        );
        if ui
            .selectable_label(app.view.active == Some(i), text)
            .clicked()
        {
            activate = Some(i);
        }
    }
    if let Some(i) = activate {
        app.set_active(i);
    }
    ui.horizontal_wrapped(|ui| {
        if ui
            .button("New polygon")
            .on_hover_text("Click on the canvas to place its first point (P)")
            .clicked()
        {
            app.view.tool = Tool::NewPolygon;
        }
        if ui.button("Duplicate").on_hover_text("Ctrl+D").clicked() {
            app.duplicate_active();
        }
        if ui
            .button("Delete polygon")
            .on_hover_text("Ctrl+Delete")
            .clicked()
        {
            app.delete_active();
        }
    });
}

/// A curve's settings, as the active-polygon panel shows them.
struct CurveSettings {
    closed: bool,
    scheme: Scheme,
    levels: Levels,
}

fn active_section(app: &mut EditorApp, ui: &mut egui::Ui) {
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
        let _ = app.apply(Edit::Rename { curve, name: typed });
    }
    let mut closed = c.closed;
    if ui.checkbox(&mut closed, "Closed (C)").changed() {
        let _ = app.apply(Edit::SetClosed { curve, closed });
    }
    let mut scheme = c.scheme;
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
    if scheme != c.scheme {
        let _ = app.apply(Edit::SetScheme { curve, scheme });
    }
    let shown = app.caches.get(curve).map_or(0, |k| k.modified.levels);
    ui.horizontal(|ui| {
        let levels_label = ui.label("Levels");
        let mut auto = c.levels == Levels::Auto;
        let mut levels = c.levels;
        if ui.radio_value(&mut auto, true, "Auto").clicked() {
            levels = Levels::Auto;
        }
        if ui.radio_value(&mut auto, false, "Fixed").clicked() && c.levels == Levels::Auto {
            levels = Levels::Fixed(shown.max(1));
        }
        if let Levels::Fixed(mut l) = levels
            && ui
                .add(egui::DragValue::new(&mut l).range(0..=super::cache::MAX_FIXED_LEVELS))
                .labelled_by(levels_label.id)
                .changed()
        {
            levels = Levels::Fixed(l);
        }
        if levels != c.levels {
            let _ = app.apply(Edit::SetLevels { curve, levels });
        }
    });
    ui.label(
        RichText::new(format!(
            "shown at {shown} levels, linear twin {}",
            c.scheme.twin()
        ))
        .small()
        .weak(),
    );
    ui.horizontal_wrapped(|ui| {
        ui.label("Reflect");
        if ui
            .button("top–bottom")
            .on_hover_text("Across the horizontal line through the centroid (H)")
            .clicked()
        {
            app.reflect_active(true);
        }
        if ui
            .button("left–right")
            .on_hover_text("Across the vertical line through the centroid (J)")
            .clicked()
        {
            app.reflect_active(false);
        }
        if ui
            .button("across a line…")
            .on_hover_text("Click two points of the mirror line (R)")
            .clicked()
        {
            app.view.tool = Tool::Reflect { first_canvas: None };
        }
    });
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

fn inspector_section(app: &mut EditorApp, ui: &mut egui::Ui) {
    ui.heading("Point");
    let Some(curve) = app
        .view
        .active
        .filter(|&a| a < app.doc.drawing().curves.len())
    else {
        return;
    };
    let selected: Vec<usize> = app.view.selected.iter().copied().collect();
    let [index] = selected[..] else {
        ui.label(if selected.is_empty() {
            "Click a point to inspect it".to_owned()
        } else {
            format!("{} points selected", selected.len())
        });
        if !selected.is_empty() && ui.button("Delete points").clicked() {
            app.delete_selected();
        }
        return;
    };
    let Some(q) = app.doc.drawing().curves[curve].pnps.get(index).copied() else {
        return;
    };
    let (mut x, mut y) = (q.p.x, q.p.y);
    let mut angle = q.n.y.atan2(q.n.x).to_degrees();
    let speed = 2.0 / app.view.camera.points_per_unit;
    let exact = |v: f64, _: std::ops::RangeInclusive<usize>| format!("{v}");
    let mut changed = false;
    let mut dragging = false;
    let mut done = false;
    egui::Grid::new("inspector").num_columns(2).show(ui, |ui| {
        let rows = [
            (format!("#{index}  x"), &mut x, speed),
            ("y".to_owned(), &mut y, speed),
            ("normal °".to_owned(), &mut angle, 0.5),
        ];
        for (label, value, row_speed) in rows {
            let r = labelled(
                ui,
                label,
                egui::DragValue::new(value)
                    .speed(row_speed)
                    .custom_formatter(exact),
            );
            changed |= r.changed();
            dragging |= r.dragged();
            done |= r.drag_stopped() || r.lost_focus();
            ui.end_row();
        }
    });
    if changed {
        let n = if angle == q.n.y.atan2(q.n.x).to_degrees() {
            q.n
        } else {
            DVec2::from_angle(angle.to_radians())
        };
        let edit = Edit::SetPnp {
            curve,
            index,
            pnp: Pnp {
                p: DVec2::new(x, y),
                n,
            },
        };
        if dragging {
            let _ = app.gesture_edit(edit);
        } else {
            let _ = app.apply(edit);
        }
    }
    if done {
        app.history.end_gesture(app.doc.drawing());
    }
    if ui.button("Delete point").on_hover_text("Del").clicked() {
        app.delete_selected();
    }
}

fn view_section(app: &mut EditorApp, ui: &mut egui::Ui) {
    ui.heading("View");
    let s = &mut app.settings;
    ui.checkbox(&mut s.show_linear, "Linear overlay, dashed (L)");
    ui.checkbox(&mut s.side_by_side, "Side by side (B)");
    ui.checkbox(&mut s.show_control_polygon, "Control polygon");
    ui.checkbox(&mut s.show_control_normals, "Control normals");
    ui.checkbox(&mut s.show_refined_normals, "Refined normals");
    ui.checkbox(&mut s.show_grid, "Grid (G)");
    ui.add(egui::Slider::new(&mut s.normal_length, 8.0..=120.0).text("normal length"));
    if ui.button("Fit to view (F)").clicked() {
        app.view.fitted = false;
    }
}

fn background_section(app: &mut EditorApp, ui: &mut egui::Ui) {
    ui.heading("Background image");
    let Some(bg) = Background::of(app.doc.drawing()) else {
        if ui.button("Choose image…").clicked() {
            app.files.open_dialog(DialogKind::Background, &app.doc);
        }
        return;
    };
    ui.label(RichText::new(&bg.path).small());
    if let Some(Err(e)) = app.files.background.as_ref().map(|t| &t.texture) {
        ui.label(
            RichText::new(e)
                .color(Color32::from_rgb(0xff, 0x6b, 0x6b))
                .small(),
        );
    }
    let mut b = bg.clone();
    let speed = 2.0 / app.view.camera.points_per_unit;
    let mut dragging = false;
    egui::Grid::new("background").num_columns(2).show(ui, |ui| {
        dragging |= labelled(ui, "x", egui::DragValue::new(&mut b.x).speed(speed)).dragged();
        ui.end_row();
        dragging |= labelled(ui, "y", egui::DragValue::new(&mut b.y).speed(speed)).dragged();
        ui.end_row();
        let scale_speed = b.scale * 0.005;
        dragging |= labelled(
            ui,
            "scale",
            egui::DragValue::new(&mut b.scale)
                .speed(scale_speed)
                .range(1e-9..=1e9),
        )
        .dragged();
        ui.end_row();
        dragging |= labelled(ui, "opacity", egui::Slider::new(&mut b.opacity, 0.0..=1.0)).dragged();
        ui.end_row();
    });
    if b != bg {
        let edit = Edit::SetExtra {
            key: super::edit::BACKGROUND_KEY.into(),
            value: Some(b.to_value()),
        };
        if dragging {
            let _ = app.gesture_edit(edit);
        } else {
            let _ = app.apply(edit);
        }
    } else if !dragging && app.history.in_gesture() && !ui.ctx().egui_is_using_pointer() {
        app.history.end_gesture(app.doc.drawing());
    }
    ui.horizontal(|ui| {
        if ui.button("Change…").clicked() {
            app.files.open_dialog(DialogKind::Background, &app.doc);
        }
        if ui.button("Remove").clicked() {
            app.set_background(None);
        }
    });
}

/// All dialogs and overlays.
pub fn dialogs(app: &mut EditorApp, ctx: &egui::Context) {
    if app.ui.show_help {
        let mut open = true;
        egui::Window::new("Keyboard shortcuts")
            .open(&mut open)
            .collapsible(false)
            .resizable(false)
            .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
            .show(ctx, |ui| {
                egui::Grid::new("shortcuts")
                    .striped(true)
                    .num_columns(2)
                    .show(ui, |ui| {
                        for (keys, what) in SHORTCUTS {
                            ui.label(RichText::new(*keys).monospace().strong());
                            ui.label(*what);
                            ui.end_row();
                        }
                    });
            });
        app.ui.show_help &= open;
    }

    if let Some(offer) = app.files.recovery_offer.clone() {
        egui::Window::new("Recover unsaved work?")
            .collapsible(false)
            .resizable(false)
            .anchor(egui::Align2::RIGHT_TOP, [-12.0, 40.0])
            .show(ctx, |ui| {
                ui.label("The editor did not exit cleanly last time.");
                ui.label(RichText::new(offer.display().to_string()).small().weak());
                ui.horizontal(|ui| {
                    if ui.button("Recover").clicked() {
                        app.request(Pending::Recover);
                    }
                    if ui.button("Discard").clicked() {
                        app.discard_recovery();
                    }
                });
            });
    }

    if let Some(pending) = app.files.pending.clone() {
        let what = match &pending {
            Pending::New => "start a new drawing".to_owned(),
            Pending::Open(p) => format!("open {}", p.display()),
            Pending::Quit => "quit".to_owned(),
            Pending::Recover => "open the recovered drawing".to_owned(),
        };
        let modal = egui::Modal::new(egui::Id::unique("discard_prompt")).show(ctx, |ui| {
            ui.heading("Unsaved changes");
            ui.label(format!(
                "The drawing has unsaved changes. Discard them and {what}?"
            ));
            ui.horizontal(|ui| {
                if ui.button("Save").clicked() {
                    app.save_then_continue();
                }
                if ui.button("Discard").clicked() {
                    app.answer_discard(true);
                }
                if ui.button("Cancel").clicked() {
                    app.answer_discard(false);
                }
            });
        });
        if modal.should_close() {
            app.files.pending = None;
        }
    }

    if let Some(message) = app.ui.error.clone() {
        let modal = egui::Modal::new(egui::Id::unique("error_dialog")).show(ctx, |ui| {
            ui.heading("Something went wrong");
            ui.label(&message);
            if ui.button("OK").clicked() {
                app.ui.error = None;
            }
        });
        if modal.should_close() {
            app.ui.error = None;
        }
    }

    path_dialog(app, ctx);
}

fn path_dialog(app: &mut EditorApp, ctx: &egui::Context) {
    let Some(mut dialog) = app.files.dialog.clone() else {
        return;
    };
    let title = match dialog.kind {
        DialogKind::Open => "Open a drawing",
        DialogKind::SaveAs => "Save the drawing as",
        DialogKind::Export => "Export the drawing",
        DialogKind::Background => "Choose a background image",
    };
    let mut open = true;
    let mut cancel = false;
    let mut accept = false;
    egui::Window::new(title)
        .open(&mut open)
        .collapsible(false)
        .anchor(egui::Align2::CENTER_TOP, [0.0, 60.0])
        .default_width(460.0)
        .show(ctx, |ui| {
            if dialog.kind == DialogKind::Export {
                export_options(app, ui, &mut dialog.text);
            }
            ui.horizontal(|ui| {
                let l = ui.label("Path");
                let r = ui
                    .add(egui::TextEdit::singleline(&mut dialog.text).desired_width(300.0))
                    .labelled_by(l.id);
                if r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                    accept = true;
                }
                if ui.button("Browse…").clicked()
                    && let Some(p) = native_dialog(dialog.kind, &dialog.text)
                {
                    dialog.text = p.display().to_string();
                    accept = true;
                }
            });
            if dialog.kind == DialogKind::Open && !app.settings.recent_files.is_empty() {
                ui.label("Recent files");
                for p in app.settings.recent_files.clone() {
                    if ui.link(p.display().to_string()).clicked() {
                        dialog.text = p.display().to_string();
                        accept = true;
                    }
                }
            }
            ui.horizontal(|ui| {
                let ok = match dialog.kind {
                    DialogKind::Open => "Open",
                    DialogKind::SaveAs => "Save",
                    DialogKind::Export => "Export",
                    DialogKind::Background => "Use image",
                };
                if ui.button(ok).clicked() {
                    accept = true;
                }
                if ui.button("Cancel").clicked() {
                    cancel = true;
                }
            });
        });
    if cancel {
        open = false;
    }
    if accept {
        let kind = dialog.kind;
        let text = dialog.text.clone();
        app.files.dialog = Some(dialog);
        app.dialog_accept(kind, &text);
    } else if open {
        app.files.dialog = Some(dialog);
    } else {
        app.files.dialog = None;
    }
}

/// The native file dialog (rfd). Without a desktop portal it returns `None`
/// at once, as a cancel does; the path entry stays usable.
fn native_dialog(kind: DialogKind, current: &str) -> Option<std::path::PathBuf> {
    let mut d = rfd::FileDialog::new();
    if let Some(dir) = Path::new(current).parent().filter(|p| p.is_dir()) {
        d = d.set_directory(dir);
    }
    match kind {
        DialogKind::Open => d
            .add_filter("Drawings", &["json", "obj", "txt", "svg"])
            .pick_file(),
        DialogKind::SaveAs => d.add_filter("Drawing", &["json"]).save_file(),
        DialogKind::Export => d.add_filter("Export", &["png", "svg", "csv"]).save_file(),
        DialogKind::Background => d.add_filter("Images", &["png", "jpg", "jpeg"]).pick_file(),
    }
}

fn export_options(app: &mut EditorApp, ui: &mut egui::Ui, path: &mut String) {
    let o = &mut app.files.export;
    let before = o.format;
    ui.horizontal(|ui| {
        ui.label("Format");
        ui.selectable_value(&mut o.format, ExportFormat::Png, "PNG");
        ui.selectable_value(&mut o.format, ExportFormat::Svg, "SVG");
        ui.selectable_value(&mut o.format, ExportFormat::Csv, "CSV");
    });
    if o.format != before {
        let ext = match o.format {
            ExportFormat::Png => "png",
            ExportFormat::Svg => "svg",
            ExportFormat::Csv => "csv",
        };
        if !path.is_empty() {
            *path = Path::new(path.as_str())
                .with_extension(ext)
                .display()
                .to_string();
        }
    }
    if o.format != ExportFormat::Csv {
        ui.horizontal(|ui| {
            labelled(
                ui,
                "Width",
                egui::DragValue::new(&mut o.width)
                    .range(16..=16384)
                    .suffix(" px"),
            );
            labelled(
                ui,
                "Height",
                egui::DragValue::new(&mut o.height)
                    .range(16..=16384)
                    .suffix(" px"),
            );
        });
        ui.horizontal(|ui| {
            ui.checkbox(&mut o.transparent, "Transparent background");
            ui.checkbox(&mut o.antialias, "Antialiasing");
        });
        ui.horizontal_wrapped(|ui| {
            ui.label("Include");
            ui.checkbox(&mut o.layers.modified, "modified curves");
            ui.checkbox(&mut o.layers.linear, "linear curves");
            ui.checkbox(&mut o.layers.control_polygon, "control polygons");
            ui.checkbox(&mut o.layers.control_normals, "control normals");
            ui.checkbox(&mut o.layers.refined_normals, "refined normals");
            ui.checkbox(&mut o.layers.background, "background image");
        });
    } else {
        ui.label("The refined pairs of every curve, as shown now.");
    }
}

/// Writes the export of the current drawing to `path`: a PNG or SVG drawn by
/// [`crate::render`] with the export options, or the CSV of the refined pairs
/// as the editor shows them ([`crate::format::to_csv_string`]).
///
/// # Errors
/// A one-line message naming the file.
///
/// Returns what was left out of the picture, if anything (a background image
/// that cannot be read: the rest is exported without it).
pub fn export(app: &EditorApp, path: &Path) -> Result<Option<String>, String> {
    use crate::render::{BackgroundImage, RenderOptions, Size, render_png, render_svg};
    let o = &app.files.export;
    let drawing = app.doc.drawing();
    let wants_background = o.layers.background && o.format != ExportFormat::Csv;
    let (background, left_out) = if wants_background {
        let dir = app.doc.path.as_deref().and_then(Path::parent);
        match BackgroundImage::load(drawing, dir) {
            Ok(bg) => (bg, None),
            Err(e) => (None, Some(e)),
        }
    } else {
        (None, None)
    };
    let options = RenderOptions {
        size: Size::Pixels {
            width: o.width,
            height: o.height,
        },
        transparent: o.transparent,
        antialias: o.antialias,
        layers: o.layers,
        background,
        ..RenderOptions::default()
    };
    let named = |e: &dyn std::fmt::Display| format!("{}: cannot export: {e}", path.display());
    let bytes = match o.format {
        ExportFormat::Csv => {
            let mut refined = drawing.clone();
            for (curve, cache) in refined.curves.iter_mut().zip(&app.caches) {
                curve.pnps.clone_from(&cache.modified.pnps);
            }
            crate::format::to_csv_string(&refined).into_bytes()
        }
        ExportFormat::Png => render_png(drawing, &options).map_err(|e| named(&e))?,
        ExportFormat::Svg => render_svg(drawing, &options)
            .map_err(|e| named(&e))?
            .into_bytes(),
    };
    crate::format::write_atomic(path, &bytes).map_err(|e| e.to_string())?;
    Ok(left_out)
}

/// Whether `hit` lies on an edge or curve (insertable).
#[must_use]
pub fn insertable(hit: Option<Hit>) -> bool {
    matches!(hit, Some(Hit::Edge { .. } | Hit::Curve { .. }))
}

/// Used by tests and the monkey: insert at the screen position like a
/// double-click would.
pub fn insert_at_screen(app: &mut EditorApp, pos_screen: egui::Pos2) -> bool {
    let vp = app.viewport();
    match canvas::hit_test(app, vp, pos_screen) {
        Some(hit) if insertable(Some(hit)) => canvas::insert_at(app, hit),
        _ => false,
    }
}
