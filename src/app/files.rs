//! The document's file side: open, save, the discard prompt, the in-app path
//! entry with recent files, dropped files, autosave and recovery, and choosing
//! the background image. Export is in [`super::export`]. Opening an `.svg`
//! imports it as a background job ([`super::jobs`]): its shapes are fitted.

use std::path::{Path, PathBuf};

use super::document::Document;
use super::platform;
use super::{Edit, EditorApp};
use crate::drawing::Drawing;
use crate::drawing::{BACKGROUND_KEY, Background};
use crate::format;

/// How often a dirty drawing is copied to the recovery file, in seconds.
pub const AUTOSAVE_SECONDS: f64 = 30.0;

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

/// The in-app path dialogs (defined with the platform seam, which opens
/// them, so that the seam imports nothing of this file).
pub use super::platform::DialogKind;

/// An open path dialog.
#[derive(Debug, Clone, PartialEq)]
pub struct PathDialog {
    /// Which dialog.
    pub kind: DialogKind,
    /// The path typed so far.
    pub text: String,
}

/// Runtime state of the file side (never persisted).
#[derive(Default)]
pub struct FileState {
    /// The action waiting on the discard prompt.
    pub pending: Option<Pending>,
    /// The open path dialog.
    pub dialog: Option<PathDialog>,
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

/// Removes the recovery copy `recovery` and its sidecar; files already gone
/// are fine.
///
/// # Errors
/// A one-line message naming the file that cannot be removed.
fn remove_recovery_copy(recovery: &Path) -> Result<(), String> {
    for path in [recovery.to_path_buf(), sidecar(recovery)] {
        match platform::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(format!(
                    "{}: cannot remove the recovery copy: {e}",
                    path.display()
                ));
            }
            _ => {}
        }
    }
    Ok(())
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
    ///
    /// # Errors
    /// A one-line message when this run's copy cannot be removed.
    pub fn clean_exit(&mut self) -> Result<(), String> {
        // Only remove what this run wrote; an offered copy the user did not
        // answer stays for the next start.
        if self.recovery_written {
            self.remove_recovery_files()
        } else {
            Ok(())
        }
    }

    fn remove_recovery_files(&mut self) -> Result<(), String> {
        self.recovery_written = false;
        match self.recovery_path.clone() {
            Some(path) => remove_recovery_copy(&path),
            None => Ok(()),
        }
    }
}

/// The drawing the editor starts on for the command-line `path`: the file,
/// an empty drawing bound to a path that does not exist yet, or the example
/// with an error message when the file fails to load; and the SVG
/// import's notes (what it left out), for the status bar.
fn initial_document(
    path: Option<PathBuf>,
) -> (Drawing, Option<PathBuf>, Option<String>, Vec<String>) {
    match path {
        None => (super::example::example_drawing(), None, None, Vec::new()),
        // A share link (`#d=…`, or a URL holding one): its drawing, unbound.
        Some(p) if p.to_str().is_some_and(format::is_link) => {
            match format::drawing_from_link(p.to_str().unwrap_or_default()) {
                Ok(d) => (d, None, None, Vec::new()),
                Err(e) => (
                    super::example::example_drawing(),
                    None,
                    Some(e.to_string()),
                    Vec::new(),
                ),
            }
        }
        Some(p) if !platform::exists(&p) => (Drawing::default(), Some(p), None, Vec::new()),
        Some(p) => match platform::load_drawing(&p) {
            Ok((d, notes)) => (d, Some(p), None, notes),
            Err(e) => (
                super::example::example_drawing(),
                None,
                Some(e.to_string()),
                Vec::new(),
            ),
        },
    }
}

/// The curves of `drawing` by name for a message: up to three names, then
/// how many more; `N polygons` when none has a name.
fn curve_names(drawing: &Drawing) -> String {
    let names: Vec<&str> = drawing
        .curves
        .iter()
        .map(|c| c.name.as_str())
        .filter(|n| !n.is_empty())
        .collect();
    let n = drawing.curves.len();
    match names.len() {
        0 => format!("{n} polygon{}", if n == 1 { "" } else { "s" }),
        k if k <= 3 => names.join(", "),
        k => format!("{} and {} more", names[..3].join(", "), k - 3),
    }
}

impl EditorApp {
    /// The editor the command line starts on `path`: on the file; on an
    /// empty drawing bound to `path` when no file is there yet (Ctrl+S
    /// creates it), and the status bar says "New file: …" so that a mistyped
    /// name is seen; on the example drawing without a path, or with the
    /// error dialog naming the problem when the file fails to load. A
    /// share link instead of a path ([`format::is_link`]) opens its drawing
    /// unbound to any file, or the example with the link's error.
    #[must_use]
    pub fn for_path(path: Option<PathBuf>, options: super::AppOptions) -> Self {
        let link = path
            .as_ref()
            .is_some_and(|p| p.to_str().is_some_and(format::is_link));
        let status = path
            .as_ref()
            .filter(|p| !link && !platform::exists(p))
            .map(|p| format!("New file: {} (not saved yet)", p.display()));
        let (drawing, bound, error, notes) = initial_document(path);
        let mut app = Self::new(drawing, bound, options);
        if link && error.is_none() {
            app.ui.status = Some(format!(
                "Opened the link's drawing: {} (not saved in a file yet)",
                curve_names(app.doc.drawing())
            ));
        }
        app.ui.error = error;
        if status.is_some() {
            app.ui.status = status;
        } else if !notes.is_empty() {
            app.ui.status = Some(notes.join("; "));
        }
        app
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
        self.drop_job_for_new_document();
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
        if format::FileKind::from_extension(path) == Some(format::FileKind::Svg) {
            self.import_svg(path);
            return;
        }
        self.opened(path, platform::load_drawing(path));
    }

    /// Opens the `.svg` file `path` as a background job: any SVG's shapes
    /// are fitted ([`format::import_svg_str`]), which may take long. The
    /// drawing is replaced when the job ends, unless it changed meanwhile:
    /// then the import is dropped and the status bar says so. Esc cancels.
    fn import_svg(&mut self, path: &Path) {
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        let (path, before) = (path.to_path_buf(), self.doc.drawing().clone());
        self.start_job(format!("Importing {name}"), super::jobs::Mark::Nowhere, move |_| {
            let loaded = platform::load_drawing(&path);
            Box::new(move |app: &mut EditorApp| {
                if app.doc.drawing() == &before {
                    app.opened(&path, loaded);
                } else {
                    app.ui.status = Some(format!(
                        "Open {}: dropped, the drawing changed while it was imported (open it again)",
                        path.display()
                    ));
                }
            })
        });
    }

    /// The file `path` was read as `loaded` (with an SVG import's notes): the
    /// drawing is replaced, or the error dialog names the problem.
    fn opened(&mut self, path: &Path, loaded: Result<(Drawing, Vec<String>), format::LoadError>) {
        match loaded {
            Ok((drawing, notes)) => {
                self.replace_document(drawing, Some(path.to_path_buf()));
                self.settings.remember(path);
                // What an SVG import left out follows, as "; 3 text
                // elements not imported".
                let mut status = format!("Opened {}", path.display());
                for note in notes {
                    status.push_str("; ");
                    status.push_str(&note);
                }
                self.ui.status = Some(status);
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
            format::FileKind::Json => platform::save_drawing(path, &drawing),
            format::FileKind::Obj => {
                platform::write(path, format::to_obj_string(&drawing).as_bytes())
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
                self.ui.status = Some(match self.files.after_save() {
                    Ok(()) => format!("Saved {}", path.display()),
                    Err(e) => format!("Saved {}; {e}", path.display()),
                });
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
        self.try_apply(Edit::SetExtra {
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
        match platform::image_dimensions(file) {
            Ok((w, _)) => {
                let width = self
                    .doc
                    .drawing()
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

    /// Opens the first dropped file: a drawing, or a PNG/JPEG as background;
    /// or the file a dialog of the web build delivered
    /// ([`platform::arrived_files`]).
    pub(crate) fn handle_dropped_files(&mut self, ctx: &egui::Context) {
        let arrived = platform::arrived_files(ctx);
        if let Some(platform::Arrived { kind, path }) = arrived.into_iter().next() {
            match kind {
                Some(DialogKind::Background) => return self.choose_background(&path),
                Some(DialogKind::Open) => return self.request(Pending::Open(path)),
                _ => {}
            }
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
        if let Some(dir) = recovery.parent()
            && let Err(e) = platform::create_dir_all(dir)
        {
            self.ui.status = Some(format!("Autosave failed: {}: {e}", dir.display()));
            return;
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
                self.files.recovery_written = true;
                if let Err(e) = format::write_atomic(&sidecar(&recovery), origin.as_bytes()) {
                    // The copy is there; only its original path is lost.
                    self.ui.status = Some(format!("Autosave: {e}"));
                }
            }
            Err(e) => self.ui.status = Some(format!("Autosave failed: {e}")),
        }
    }

    fn recover_now(&mut self) {
        let Some(path) = self.files.recovery_offer.take() else {
            return;
        };
        match platform::load_drawing(&path) {
            Ok((drawing, _)) => {
                let origin = platform::read_to_string(&sidecar(&path))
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
        if let Err(e) = remove_recovery_copy(&path) {
            self.ui.status = Some(e);
        }
    }

    /// Throws the offered recovery copy away.
    pub fn discard_recovery(&mut self) {
        if let Some(path) = self.files.recovery_offer.take()
            && let Err(e) = remove_recovery_copy(&path)
        {
            self.ui.error = Some(e);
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
}

impl FileState {
    /// After a save: the recovery copy of this run is stale.
    ///
    /// # Errors
    /// A one-line message when the stale copy cannot be removed.
    fn after_save(&mut self) -> Result<(), String> {
        self.last_autosave = None;
        if self.recovery_written {
            self.remove_recovery_files()
        } else {
            Ok(())
        }
    }
}

/// `file` relative to `dir` where it lies below it, else absolute.
#[must_use]
pub fn relative_to(file: &Path, dir: &Path) -> String {
    let abs = |p: &Path| platform::canonical(p);
    let (file_abs, dir_abs) = (abs(file), abs(dir));
    match file_abs.strip_prefix(&dir_abs) {
        Ok(rel) => rel.display().to_string(),
        Err(_) => file_abs.display().to_string(),
    }
}
