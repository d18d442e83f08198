//! The document's file side: open, save, the discard prompt, the in-app path
//! entry with recent files, dropped files, autosave and recovery, export and
//! the background image.

use std::path::{Path, PathBuf};

use super::edit::Touched;
use super::{Edit, EditorApp};
use crate::doc::Drawing;
pub use crate::doc::{BACKGROUND_KEY, Background, background_rect_canvas};
use crate::format;

/// How often a dirty drawing is copied to the recovery file, in seconds.
pub const AUTOSAVE_SECONDS: f64 = 30.0;

/// The drawing with its file and the state last saved.
#[derive(Debug, Clone)]
///
/// The drawing is changed only through [`Document::drawing_mut`] and
/// [`Document::edit_mut`], which record what may have changed (a
/// [`Touched`]) for the curve caches.
pub struct Document {
    drawing: Drawing,
    /// The file it is bound to (Ctrl+S writes there).
    pub path: Option<PathBuf>,
    saved: Drawing,
    touched: Touched,
}

impl Document {
    /// A clean document.
    #[must_use]
    pub fn new(drawing: Drawing, path: Option<PathBuf>) -> Self {
        Self {
            saved: drawing.clone(),
            drawing,
            path,
            touched: Touched::Anything,
        }
    }

    /// The drawing being edited.
    #[must_use]
    pub fn drawing(&self) -> &Drawing {
        &self.drawing
    }

    /// The drawing, for a change that may touch anything (undo, redo, a
    /// recovered file).
    pub fn drawing_mut(&mut self) -> &mut Drawing {
        self.touched = Touched::Anything;
        &mut self.drawing
    }

    /// The drawing, for applying `edit` (which is recorded as touching what
    /// [`Edit::touches`] says).
    pub fn edit_mut(&mut self, edit: &Edit) -> &mut Drawing {
        self.touched = self.touched.and(edit.touches());
        &mut self.drawing
    }

    /// What may have changed since the last call (then: nothing).
    pub fn take_touched(&mut self) -> Touched {
        std::mem::take(&mut self.touched)
    }

    /// Whether the drawing differs from the state last saved or opened.
    #[must_use]
    pub fn is_dirty(&self) -> bool {
        self.drawing != self.saved
    }

    fn mark_saved(&mut self) {
        self.saved = self.drawing.clone();
    }
}

/// An action that would discard unsaved changes, waiting on the prompt.
#[derive(Debug, Clone, PartialEq)]
pub enum Pending {
    /// Start a new, empty drawing.
    New,
    /// Open this file.
    Open(PathBuf),
    /// Close the window.
    Quit,
    /// Open the autosaved recovery copy.
    Recover,
}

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

/// What an export writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExportFormat {
    /// A PNG picture (CPU rendering).
    Png,
    /// An SVG with the document embedded.
    Svg,
    /// The refined pairs as CSV.
    Csv,
}

/// The export options.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportOptions {
    /// The format.
    pub format: ExportFormat,
    /// Picture width in pixels.
    pub width: u32,
    /// Picture height in pixels.
    pub height: u32,
    /// Transparent instead of white background.
    pub transparent: bool,
    /// Antialiased drawing.
    pub antialias: bool,
    /// What the PNG and SVG include (the render layers).
    pub layers: crate::render::Layers,
}

impl Default for ExportOptions {
    fn default() -> Self {
        Self {
            format: ExportFormat::Png,
            width: 1600,
            height: 1200,
            transparent: false,
            antialias: true,
            layers: crate::render::Layers {
                control_normals: true,
                ..crate::render::Layers::default()
            },
        }
    }
}

/// An open path dialog.
#[derive(Debug, Clone, PartialEq)]
pub struct PathDialog {
    /// Which dialog.
    pub kind: DialogKind,
    /// The path typed so far.
    pub text: String,
}

/// A loaded background texture.
pub struct BackgroundTexture {
    /// The absolute path it was loaded from.
    pub path: PathBuf,
    /// The texture, or the load error.
    pub texture: Result<egui::TextureHandle, String>,
    /// Image size in pixels.
    pub size: [usize; 2],
}

/// Runtime state of the file side (never persisted).
#[derive(Default)]
pub struct FileState {
    /// The action waiting on the discard prompt.
    pub pending: Option<Pending>,
    /// The open path dialog.
    pub dialog: Option<PathDialog>,
    /// The export options of this session.
    pub export: ExportOptions,
    /// A recovery copy left by an unclean exit, offered to the user.
    pub recovery_offer: Option<PathBuf>,
    allow_close: bool,
    close_now: bool,
    last_autosave: Option<f64>,
    recovery_written: bool,
    /// Where this run writes its recovery copy (its slot's drawing).
    pub(crate) recovery_path: Option<PathBuf>,
    /// This run's recovery slot, locked while it lives.
    recovery_slot: Option<format::RecoverySlot>,
    /// The loaded background image.
    pub background: Option<BackgroundTexture>,
}

impl std::fmt::Debug for FileState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FileState")
            .field("pending", &self.pending)
            .field("dialog", &self.dialog)
            .finish_non_exhaustive()
    }
}

fn sidecar(recovery: &Path) -> PathBuf {
    recovery.with_extension("path")
}

impl FileState {
    /// Opens one of the path dialogs, prefilled from the document's path.
    pub fn open_dialog(&mut self, kind: DialogKind, doc: &Document) {
        let text = match (kind, doc.path.as_deref()) {
            (DialogKind::Export, Some(p)) => p.with_extension("png").display().to_string(),
            (DialogKind::Background, _) => String::new(),
            (_, Some(p)) => p.display().to_string(),
            (_, None) => String::new(),
        };
        self.dialog = Some(PathDialog { kind, text });
    }

    /// Cancels a window close while there are unsaved changes, and asks.
    pub fn handle_close_request(&mut self, ctx: &egui::Context, doc: &Document) {
        if ctx.input(|i| i.viewport().close_requested()) && doc.is_dirty() && !self.allow_close {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.pending = Some(Pending::Quit);
        }
    }

    /// Sends the close command once a quit was confirmed.
    pub fn finish_frame(&mut self, ctx: &egui::Context, _doc: &mut Document) {
        if self.close_now {
            self.close_now = false;
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }

    /// Claims this run's recovery slot in `dir`; a slot that holds a copy
    /// left by an unclean exit is offered.
    ///
    /// # Errors
    /// A one-line message when no slot can be claimed (autosave is off then).
    pub fn claim_recovery_slot(&mut self, dir: &Path) -> Result<(), String> {
        let (slot, orphan) = format::RecoverySlot::claim(dir)
            .map_err(|e| format!("recovery folder {}: {e}", dir.display()))?;
        let path = slot.drawing_path();
        if orphan {
            self.recovery_offer = Some(path.clone());
        }
        self.recovery_path = Some(path);
        self.recovery_slot = Some(slot);
        Ok(())
    }

    /// A clean exit: the recovery copy is not needed any more.
    pub fn clean_exit(&mut self) {
        // Only remove what this run wrote; an offered copy the user did not
        // answer stays for the next start.
        if self.recovery_written {
            self.remove_recovery_files();
        }
    }

    fn remove_recovery_files(&mut self) {
        if let Some(path) = self.recovery_path.clone() {
            let _ = std::fs::remove_file(&path);
            let _ = std::fs::remove_file(sidecar(&path));
        }
        self.recovery_written = false;
    }
}

/// The drawing the editor starts on for the command-line `path`: the file,
/// an empty drawing bound to a path that does not exist yet, or the example
/// with an error message when the file fails to load.
#[must_use]
pub fn initial_document(path: Option<PathBuf>) -> (Drawing, Option<PathBuf>, Option<String>) {
    match path {
        None => (super::example::example_drawing(), None, None),
        Some(p) if !p.exists() => (Drawing::default(), Some(p), None),
        Some(p) => match format::load_path(&p) {
            Ok(d) => (d, Some(p), None),
            Err(e) => (super::example::example_drawing(), None, Some(e.to_string())),
        },
    }
}

impl EditorApp {
    /// Runs `action` now, or asks first when it would discard unsaved changes.
    pub fn request(&mut self, action: Pending) {
        if self.doc.is_dirty() {
            self.files.pending = Some(action);
        } else {
            self.perform(action);
        }
    }

    /// Answers the discard prompt: `true` discards the changes and goes on,
    /// `false` cancels.
    pub fn answer_discard(&mut self, discard: bool) {
        if let Some(action) = self.files.pending.take()
            && discard
        {
            self.perform(action);
        }
    }

    /// Saves, then goes on with the pending action if the save worked.
    pub fn save_then_continue(&mut self) {
        if self.save() {
            self.answer_discard(true);
        } else {
            self.files.pending = None;
        }
    }

    fn perform(&mut self, action: Pending) {
        match action {
            Pending::New => self.replace_document(Drawing::default(), None),
            Pending::Open(path) => self.open_now(&path),
            Pending::Quit => {
                self.files.allow_close = true;
                self.files.close_now = true;
            }
            Pending::Recover => self.recover_now(),
        }
    }

    fn replace_document(&mut self, drawing: Drawing, path: Option<PathBuf>) {
        self.doc = Document::new(drawing, path);
        self.history.clear();
        self.view.selected.clear();
        self.view.active = (!self.doc.drawing().curves.is_empty()).then_some(0);
        self.view.tool = super::Tool::Edit;
        self.view.drag = super::Drag::None;
        self.view.fitted = false;
        self.caches.clear();
    }

    fn open_now(&mut self, path: &Path) {
        match format::load_path(path) {
            Ok(drawing) => {
                self.replace_document(drawing, Some(path.to_path_buf()));
                self.settings.remember(path);
                self.ui.status = Some(format!("Opened {}", path.display()));
            }
            Err(e) => {
                // The open document stays as it was.
                self.ui.error = Some(e.to_string());
            }
        }
    }

    /// Saves to the bound file (Ctrl+S), or opens Save As when there is none.
    /// Returns whether the drawing was saved.
    pub fn save(&mut self) -> bool {
        match self.doc.path.clone() {
            Some(path) => self.save_to(&path),
            None => {
                self.files.open_dialog(DialogKind::SaveAs, &self.doc);
                false
            }
        }
    }

    /// Saves to `path` in file format v1 and binds the document to it.
    pub fn save_to(&mut self, path: &Path) -> bool {
        self.history.end_gesture(self.doc.drawing());
        let drawing = self.drawing_for(path);
        // The file's kind follows its extension, as when opening: OBJ-style
        // text keeps only the pairs; an SVG is made by Export.
        let result = match format::FileKind::of(path) {
            format::FileKind::Json => format::save_path_atomic(path, &drawing),
            format::FileKind::Obj => {
                format::write_atomic(path, format::to_obj_string(&drawing).as_bytes())
            }
            format::FileKind::Svg => {
                self.ui.error = Some(format!(
                    "{}: SVG files are written by Export (Ctrl+E); save the drawing as .json",
                    path.display()
                ));
                return false;
            }
        };
        match result {
            Ok(()) => {
                let moved = self.doc.path.as_deref() != Some(path);
                *self.doc.drawing_mut() = drawing;
                self.doc.path = Some(path.to_path_buf());
                self.doc.mark_saved();
                if moved {
                    // Nothing to undo into: the relative background path changed.
                    self.history.clear();
                }
                self.settings.remember(path);
                self.ui.status = Some(format!("Saved {}", path.display()));
                self.files.after_save();
                true
            }
            Err(e) => {
                self.ui.error = Some(e.to_string());
                false
            }
        }
    }

    /// The drawing as it should be written to `path`: the background image
    /// path made relative to the new folder.
    fn drawing_for(&self, path: &Path) -> Drawing {
        let mut drawing = self.doc.drawing().clone();
        if let Some(mut bg) = Background::of(&drawing) {
            let abs = self.resolve_relative(&bg.path);
            bg.path = relative_to(&abs, path.parent().unwrap_or(Path::new("")));
            drawing.extra.insert(BACKGROUND_KEY.into(), bg.to_value());
        }
        drawing
    }

    /// A path stored in the document, resolved against its folder.
    #[must_use]
    pub fn resolve_relative(&self, stored: &str) -> PathBuf {
        let p = Path::new(stored);
        if p.is_absolute() {
            return p.to_path_buf();
        }
        match self.doc.path.as_deref().and_then(Path::parent) {
            Some(dir) => dir.join(p),
            None => p.to_path_buf(),
        }
    }

    /// Sets the background image to `file`, or changes its placement.
    pub fn set_background(&mut self, bg: Option<Background>) {
        let value = bg.map(|b| b.to_value());
        let _ = self.apply(Edit::SetExtra {
            key: BACKGROUND_KEY.into(),
            value,
        });
    }

    /// Chooses `file` as the background image, placed over the drawing.
    pub fn choose_background(&mut self, file: &Path) {
        let stored = match self.doc.path.as_deref().and_then(Path::parent) {
            Some(dir) => relative_to(file, dir),
            None => file.display().to_string(),
        };
        let (x, y, scale) = match self.doc.drawing().bounds() {
            Some((lo, hi)) => (lo.x, hi.y, 0.0),
            None => (0.0, 0.0, 0.0),
        };
        let mut bg = Background {
            path: stored,
            x,
            y,
            scale,
            opacity: 0.5,
        };
        // Scale the image to the drawing's width once its size is known.
        match image::image_dimensions(file) {
            Ok((w, _)) => {
                let width = self
                    .doc
                    .drawing
                    .bounds()
                    .map_or(4.0, |(lo, hi)| (hi.x - lo.x).max(1e-6));
                bg.scale = width / f64::from(w.max(1));
            }
            Err(e) => {
                self.ui.error = Some(format!("{}: cannot read the image: {e}", file.display()));
                return;
            }
        }
        self.set_background(Some(bg));
    }

    /// Loads the background texture when the document names a new image.
    pub(crate) fn sync_background(&mut self, ctx: &egui::Context) {
        let Some(bg) = Background::of(self.doc.drawing()) else {
            self.files.background = None;
            return;
        };
        let abs = self.resolve_relative(&bg.path);
        if self
            .files
            .background
            .as_ref()
            .is_some_and(|t| t.path == abs)
        {
            return;
        }
        let loaded = image::open(&abs).map_err(|e| format!("{}: {e}", abs.display()));
        let (texture, size) = match loaded {
            Ok(img) => {
                let rgba = img.to_rgba8();
                let size = [rgba.width() as usize, rgba.height() as usize];
                let color = egui::ColorImage::from_rgba_unmultiplied(size, rgba.as_raw());
                (
                    Ok(ctx.load_texture("background", color, egui::TextureOptions::LINEAR)),
                    size,
                )
            }
            Err(e) => {
                self.ui.status = Some(format!("Background image: {e}"));
                (Err(e), [0, 0])
            }
        };
        self.files.background = Some(BackgroundTexture {
            path: abs,
            texture,
            size,
        });
    }

    /// Opens the first dropped file: a drawing, or a PNG/JPEG as background.
    pub(crate) fn handle_dropped_files(&mut self, ctx: &egui::Context) {
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .filter(|p| !p.as_os_str().is_empty())
                .collect()
        });
        if let Some(path) = dropped.into_iter().next() {
            let ext = path
                .extension()
                .and_then(|e| e.to_str())
                .map(str::to_ascii_lowercase);
            if matches!(ext.as_deref(), Some("png" | "jpg" | "jpeg")) {
                self.choose_background(&path);
            } else {
                self.request(Pending::Open(path));
            }
        }
    }

    /// Writes the recovery copy every [`AUTOSAVE_SECONDS`] while dirty.
    pub(crate) fn autosave(&mut self, ctx: &egui::Context) {
        let Some(recovery) = self.files.recovery_path.clone() else {
            return;
        };
        if self.files.recovery_offer.is_some() || !self.doc.is_dirty() {
            return;
        }
        let now = ctx.input(|i| i.time);
        let last = *self.files.last_autosave.get_or_insert(now);
        if now - last < AUTOSAVE_SECONDS {
            ctx.request_repaint_after(std::time::Duration::from_secs_f64(
                (AUTOSAVE_SECONDS - (now - last)).max(0.5),
            ));
            return;
        }
        self.files.last_autosave = Some(now);
        if let Some(dir) = recovery.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        let text = format::to_json_string(self.doc.drawing());
        match format::write_atomic(&recovery, text.as_bytes()) {
            Ok(()) => {
                let origin = self
                    .doc
                    .path
                    .as_ref()
                    .map(|p| p.display().to_string())
                    .unwrap_or_default();
                let _ = format::write_atomic(&sidecar(&recovery), origin.as_bytes());
                self.files.recovery_written = true;
            }
            Err(e) => self.ui.status = Some(format!("Autosave failed: {e}")),
        }
    }

    fn recover_now(&mut self) {
        let Some(path) = self.files.recovery_offer.take() else {
            return;
        };
        match format::load_path(&path) {
            Ok(drawing) => {
                let origin = std::fs::read_to_string(sidecar(&path))
                    .ok()
                    .filter(|s| !s.trim().is_empty())
                    .map(|s| PathBuf::from(s.trim()));
                // Dirty on purpose: the recovered work is not saved anywhere.
                self.replace_document(Drawing::default(), origin);
                *self.doc.drawing_mut() = drawing;
                self.ui.status = Some("Recovered the unsaved drawing".into());
            }
            Err(e) => self.ui.error = Some(e.to_string()),
        }
        let _ = std::fs::remove_file(&path);
        let _ = std::fs::remove_file(sidecar(&path));
    }

    /// Throws the offered recovery copy away.
    pub fn discard_recovery(&mut self) {
        if let Some(path) = self.files.recovery_offer.take() {
            let _ = std::fs::remove_file(&path);
            let _ = std::fs::remove_file(sidecar(&path));
        }
    }

    /// Runs the path dialog's action for `text`.
    pub fn dialog_accept(&mut self, kind: DialogKind, text: &str) {
        let path = PathBuf::from(text.trim());
        if path.as_os_str().is_empty() {
            self.ui.status = Some("Type a path first".into());
            return;
        }
        self.files.dialog = None;
        match kind {
            DialogKind::Open => self.request(Pending::Open(path)),
            DialogKind::SaveAs => {
                let path = if path.extension().is_none() {
                    path.with_extension("json")
                } else {
                    path
                };
                self.save_to(&path);
            }
            DialogKind::Export => self.export_to(&path),
            DialogKind::Background => self.choose_background(&path),
        }
    }

    /// Exports to `path` with the current export options.
    pub fn export_to(&mut self, path: &Path) {
        let result = super::panels::export(self, path);
        match result {
            Ok(None) => self.ui.status = Some(format!("Exported {}", path.display())),
            Ok(Some(left_out)) => {
                self.ui.status = Some(format!(
                    "Exported {} without the background: {left_out}",
                    path.display()
                ));
            }
            Err(e) => self.ui.error = Some(e),
        }
    }
}

impl FileState {
    /// After a save: the recovery copy of this run is stale.
    fn after_save(&mut self) {
        if self.recovery_written {
            self.remove_recovery_files();
        }
        self.last_autosave = None;
    }
}

/// `file` relative to `dir` where it lies below it, else absolute.
#[must_use]
pub fn relative_to(file: &Path, dir: &Path) -> String {
    let abs = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    let (file_abs, dir_abs) = (abs(file), abs(dir));
    match file_abs.strip_prefix(&dir_abs) {
        Ok(rel) => rel.display().to_string(),
        Err(_) => file_abs.display().to_string(),
    }
}
