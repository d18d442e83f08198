//! The editor's one seam to the platform: files, dialogs, the recovery
//! folder and what the page around the web build shows. Everything the
//! editor does with the file system, native dialogs or the browser goes
//! through here; the rest of `src/app` is the same on both.
//!
//! * Native (`native.rs`): `std::fs`, atomic writes
//!   ([`crate::format::write_atomic`]), rfd's blocking dialogs and the
//!   `directories` recovery folder, exactly as the editor always did.
//! * Web (`web.rs`, `wasm32`): a "path" is a file's name. Opened, dropped
//!   and picked files are kept as bytes in memory (drawings also in the
//!   browser's `localStorage`, as the recent drawings); writing a file
//!   downloads it; the file picker is rfd's asynchronous one; there is no
//!   recovery folder (the unsaved drawing is kept in eframe's storage
//!   instead); closing the tab with unsaved changes asks first
//!   (`beforeunload`).
//!
//! Both sides have the same functions with the same signatures.

#[cfg(not(target_arch = "wasm32"))]
mod native;
#[cfg(not(target_arch = "wasm32"))]
pub use native::*;

#[cfg(target_arch = "wasm32")]
mod web;
#[cfg(target_arch = "wasm32")]
pub use web::*;

use super::EditorApp;
use crate::format;

/// The in-app path dialogs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DialogKind {
    /// Open a drawing.
    Open,
    /// Save the drawing under a new name.
    SaveAs,
    /// Export a PNG, SVG or CSV.
    Export,
    /// Choose a background image.
    Background,
}

/// A file that arrived while the editor ran, its bytes already where
/// [`load_drawing`] and [`read_image`] find them by `path`.
#[derive(Debug, Clone, PartialEq)]
pub struct Arrived {
    /// Which dialog asked for it; `None` for a file dropped on the window
    /// (a drawing, or a PNG/JPEG as the background, by its extension).
    pub kind: Option<DialogKind>,
    /// The path (native) or the name (web) to open it by.
    pub path: std::path::PathBuf,
}

impl EditorApp {
    /// Copy link: the drawing's share link ([`format::drawing_to_link`]) on
    /// the clipboard. Natively that is the `#d=…` fragment, which
    /// `pnp-sketch FILE` and every command's FILE accept; in the browser it
    /// is the page's whole address with the fragment, which also becomes
    /// the address shown. A drawing too large for a link says so.
    pub fn copy_link(&mut self, ctx: &egui::Context) {
        match format::drawing_to_link(self.doc.drawing()) {
            Ok(link) => {
                let text = share_url(&link);
                let n = text.len();
                ctx.copy_text(text);
                self.ui.status = Some(format!("Copied the drawing's link ({n} characters)"));
            }
            Err(e) => self.ui.error = Some(format!("Copy link: {e}")),
        }
    }
}
