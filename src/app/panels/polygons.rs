//! The side panel's list of polygons.

use crate::app::EditorApp;
use crate::app::keymap::Action;
use crate::app::tools::Tool;

/// The list of polygons, and new, duplicate, delete.
pub fn show(app: &mut EditorApp, ui: &mut egui::Ui) {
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
            .on_hover_text(format!(
                "Click on the canvas to place its first point ({})",
                Action::Tool(Tool::NewPolygon).keys_text()
            ))
            .clicked()
        {
            app.view.tool = Tool::NewPolygon;
        }
        if ui
            .button("Duplicate")
            .on_hover_text(Action::Duplicate.keys_text())
            .clicked()
        {
            app.duplicate_active();
        }
        if ui
            .button("Delete polygon")
            .on_hover_text(Action::DeleteActive.keys_text())
            .clicked()
        {
            app.delete_active();
        }
    });
}
