//! The menu bar (File, Edit, View, Help) with the tool buttons. The key
//! hints come from the keymap.

use crate::app::EditorApp;
use crate::app::files::{DialogKind, Pending};
use crate::app::keymap::Action;
use crate::app::tools::Tool;

/// The menu bar with the tool buttons.
pub fn show(app: &mut EditorApp, ui: &mut egui::Ui) {
    egui::Panel::top("menu_bar").show(ui, |ui| {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| file_menu(app, ui));
            ui.menu_button("Edit", |ui| {
                if ui
                    .add_enabled(
                        app.history.can_undo(),
                        egui::Button::new("Undo").shortcut_text(Action::Undo.keys_text()),
                    )
                    .clicked()
                {
                    app.undo();
                }
                if ui
                    .add_enabled(
                        app.history.can_redo(),
                        egui::Button::new("Redo").shortcut_text(Action::Redo.keys_text()),
                    )
                    .clicked()
                {
                    app.redo();
                }
                ui.separator();
                if ui
                    .add(
                        egui::Button::new("Delete selected points")
                            .shortcut_text(Action::DeleteSelected.keys_text()),
                    )
                    .clicked()
                {
                    app.delete_selected();
                }
            });
            ui.menu_button("View", |ui| {
                let s = &mut app.settings;
                super::view_settings::toggles(s, ui);
                ui.checkbox(&mut s.show_side_panel, "Side panel");
                super::plots::toggle(&mut app.view, ui);
                ui.separator();
                if ui
                    .add(egui::Button::new("Fit to view").shortcut_text(Action::Fit.keys_text()))
                    .clicked()
                {
                    app.view.fitted = false;
                }
                if ui
                    .add(
                        egui::Button::new("Zoom to selection")
                            .shortcut_text(Action::ZoomToSelection.keys_text()),
                    )
                    .clicked()
                {
                    app.zoom_to_selection();
                }
            });
            ui.menu_button("Help", |ui| {
                if ui
                    .add(
                        egui::Button::new("Keyboard shortcuts")
                            .shortcut_text(Action::Help.keys_text()),
                    )
                    .clicked()
                {
                    app.ui.show_help = true;
                }
            });
            ui.separator();
            for tool in Tool::ALL {
                let on = app.view.tool.same_tool(tool);
                let b = tool.behaviour();
                if ui
                    .selectable_label(on, b.label())
                    .on_hover_text(format!(
                        "Tool: {} ({})",
                        b.label(),
                        Action::Tool(tool).keys_text()
                    ))
                    .clicked()
                {
                    app.view.tool = tool;
                }
            }
            app.view.tool.behaviour().options(app, ui);
        });
    });
}

fn file_menu(app: &mut EditorApp, ui: &mut egui::Ui) {
    if ui
        .add(egui::Button::new("New").shortcut_text(Action::New.keys_text()))
        .clicked()
    {
        app.request(Pending::New);
    }
    if ui
        .add(egui::Button::new("Open…").shortcut_text(Action::Open.keys_text()))
        .clicked()
    {
        app.open_dialog(DialogKind::Open);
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
        .add(egui::Button::new("Save").shortcut_text(Action::Save.keys_text()))
        .clicked()
    {
        app.save();
    }
    if ui
        .add(egui::Button::new("Save as…").shortcut_text(Action::SaveAs.keys_text()))
        .clicked()
    {
        app.open_dialog(DialogKind::SaveAs);
    }
    ui.separator();
    if ui
        .add(egui::Button::new("Export…").shortcut_text(Action::Export.keys_text()))
        .clicked()
    {
        app.open_dialog(DialogKind::Export);
    }
    if ui.button("Background image…").clicked() {
        app.open_dialog(DialogKind::Background);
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
