//! The editor: drag-and-rotate sketching of point-normal curves, with the live
//! limit curve beside its linear twin.
//!
//! The parts, each apart from the others:
//!
//! * the **document**: a [`Drawing`] with its file path and the state last
//!   saved ([`files`]), changed only by [`Edit`]s through the [`History`];
//! * the **view**: the [`Camera`], the selection, the hover and the drag in
//!   progress ([`View`]), plus the persisted [`Settings`];
//! * the **widgets**: the canvas ([`canvas`]) and the panels ([`panels`]),
//!   which read the document and the view and turn input into edits.
//!
//! Coordinate spaces are named in identifiers: `_canvas` for the document's
//! space (y up), `_screen` for egui points (y down); see [`camera`].
//!
//! Start it with [`run`]. Tests drive [`EditorApp::show`] through
//! `egui_kittest` and look at the result through the accessors below.

pub mod cache;
pub mod camera;
pub mod canvas;
pub mod edit;
pub mod example;
pub mod files;
pub mod panels;
pub mod settings;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use egui::{Pos2, Rect};

pub use cache::{CurveCache, EdgeIssue, Problem, Refined};
pub use camera::Camera;
pub use edit::{Edit, EditError, History, Line};
pub use files::{Document, Pending};
pub use settings::Settings;

use crate::doc::Drawing;
use crate::geom::{DVec2, Pnp};

/// The refined pairs (per scheme) that several polygons' full recomputes in
/// one frame must add up to before they run in parallel.
pub const PARALLEL_MIN_PAIRS: usize = 100_000;

/// The application name, which starts every window title.
pub const APP_NAME: &str = "pnp-sketch";

/// Every keyboard shortcut, as the help overlay lists them: (keys, action).
pub const SHORTCUTS: &[(&str, &str)] = &[
    ("Ctrl+N", "New drawing"),
    ("Ctrl+O", "Open a file (path entry, recent files, Browse…)"),
    ("Ctrl+S", "Save (to the open file)"),
    ("Ctrl+Shift+S", "Save as…"),
    ("Ctrl+E", "Export PNG / SVG / CSV"),
    ("Ctrl+Z", "Undo"),
    ("Ctrl+Shift+Z, Ctrl+Y", "Redo"),
    (
        "Esc",
        "Back to the Edit tool, clear the selection, close dialogs",
    ),
    ("V", "Edit tool: drag points, rotate normals at their tips"),
    ("E", "Extend tool: click to add points at the nearer end"),
    (
        "I",
        "Insert tool: click an edge or the curve to insert a point",
    ),
    ("M", "Move tool: drag a whole polygon"),
    ("R", "Reflect tool: click two points of the mirror line"),
    ("P", "New polygon: click to place its first point"),
    (
        "Double-click",
        "Insert a point on an edge or the curve (Edit tool)",
    ),
    ("Shift+click", "Add a point to the selection"),
    (
        "Shift+drag",
        "On empty canvas: add the points in a rectangle to the selection",
    ),
    ("Ctrl+A", "Select every point of the active polygon"),
    (
        "Drag a selected point",
        "Move all the selected points together",
    ),
    ("Shift (rotating)", "Snap the normal to 15° steps"),
    ("Delete, Backspace", "Delete the selected points"),
    ("C", "Close or open the active polygon"),
    ("Ctrl+D", "Duplicate the active polygon"),
    ("Ctrl+Delete", "Delete the active polygon"),
    (
        "H",
        "Reflect the active polygon top-bottom (horizontal line)",
    ),
    ("J", "Reflect the active polygon left-right (vertical line)"),
    ("N", "Naive normals (selected points, or the whole polygon)"),
    ("Tab", "Make the next polygon active"),
    ("L", "Toggle the linear overlay (dashed)"),
    ("B", "Toggle side-by-side: modified left, linear right"),
    ("G", "Toggle the grid"),
    ("F", "Fit the drawing to the view"),
    ("Wheel", "Zoom at the cursor"),
    ("Middle-drag, Space+drag", "Pan"),
    ("F1, ?", "This help"),
];

/// The editing tool the canvas is in.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Tool {
    /// Select, drag points, rotate normals; double-click inserts.
    #[default]
    Edit,
    /// Click to add points at the nearer end of the active open polygon.
    Extend,
    /// Click on an edge (or its stretch of curve) to insert a point.
    Insert,
    /// Drag a whole polygon.
    Move,
    /// Click two points of a mirror line; the active polygon is reflected.
    Reflect {
        /// The first point, once clicked.
        first_canvas: Option<DVec2>,
    },
    /// The next click starts a new polygon there.
    NewPolygon,
}

impl Tool {
    /// The tool's name as the toolbar shows it.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::Edit => "Edit",
            Self::Extend => "Extend",
            Self::Insert => "Insert",
            Self::Move => "Move",
            Self::Reflect { .. } => "Reflect",
            Self::NewPolygon => "New polygon",
        }
    }
}

/// What a drag in progress is doing.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Drag {
    /// Nothing.
    #[default]
    None,
    /// Moving one point; `grab_canvas` is the point minus the press position.
    Point {
        /// The curve.
        curve: usize,
        /// The point.
        index: usize,
        /// Point position minus the press position, in canvas units.
        grab_canvas: DVec2,
    },
    /// Rotating one normal by its tip handle.
    Normal {
        /// The curve.
        curve: usize,
        /// The point.
        index: usize,
    },
    /// Moving a whole polygon.
    Curve {
        /// The curve.
        curve: usize,
        /// Its pairs when the drag started.
        start: Vec<Pnp>,
        /// Where the drag started, in canvas units.
        press_canvas: DVec2,
    },
    /// Moving the selected points of one polygon together (a drag on one of
    /// several selected points).
    Points {
        /// The curve.
        curve: usize,
        /// Its pairs when the drag started.
        start: Vec<Pnp>,
        /// The points that move.
        indices: Vec<usize>,
        /// Where the drag started, in canvas units.
        press_canvas: DVec2,
    },
    /// Selecting the active polygon's points inside a rectangle (Shift+drag
    /// on empty canvas).
    Select {
        /// Where the drag started, on the screen.
        from_screen: Pos2,
        /// Where the pointer is now, on the screen.
        to_screen: Pos2,
    },
    /// Panning the view.
    Pan,
}

/// The view state: everything about how the document is looked at, nothing
/// that is saved in it.
#[derive(Debug, Clone, Default)]
pub struct View {
    /// The camera both halves of the side-by-side view share.
    pub camera: Camera,
    /// The active polygon.
    pub active: Option<usize>,
    /// The selected points of the active polygon.
    pub selected: BTreeSet<usize>,
    /// The current tool.
    pub tool: Tool,
    /// The drag in progress.
    pub drag: Drag,
    /// The cursor, in canvas units, when it is over the canvas.
    pub cursor_canvas: Option<DVec2>,
    /// The screen rectangles of the views drawn last frame: one, or two in the
    /// side-by-side view (modified first).
    pub viewports_screen: Vec<Rect>,
    /// Whether the camera has been framed on the document yet.
    pub fitted: bool,
}

/// What was drawn in the last frame (for the status bar and tests).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FrameStats {
    /// Line segments of modified curves drawn.
    pub modified_segments: usize,
    /// Line segments of linear curves drawn (overlay or right half).
    pub linear_segments: usize,
    /// Control points drawn.
    pub control_points: usize,
    /// Degenerate control edges highlighted.
    pub highlighted_edges: usize,
}

/// Where the editor keeps its files outside the document.
#[derive(Debug, Clone, Default)]
pub struct AppOptions {
    /// The folder of the recovery slots ([`crate::format::RecoverySlot`]):
    /// each running editor autosaves into its own slot, and a copy left by
    /// one that did not exit cleanly is offered at the next start. `None`
    /// turns autosave and recovery off (tests).
    pub recovery_dir: Option<PathBuf>,
    /// Print `trace screen_from_canvas ax bx ay by` on stdout whenever the
    /// mapping from canvas units to window pixels changes (physical pixels:
    /// `x_px = ax·x + bx`, `y_px = ay·y + by`). Set by `PNP_SKETCH_TRACE=1`.
    pub trace: bool,
}

/// The editor application.
pub struct EditorApp {
    doc: Document,
    history: History,
    view: View,
    settings: Settings,
    caches: Vec<CurveCache>,
    stats: FrameStats,
    ui: panels::UiState,
    files: files::FileState,
    options: AppOptions,
}

impl EditorApp {
    /// An editor on `drawing`, bound to `path` if it came from a file.
    #[must_use]
    pub fn new(drawing: Drawing, path: Option<PathBuf>, options: AppOptions) -> Self {
        let mut app = Self {
            doc: Document::new(drawing, path),
            history: History::default(),
            view: View::default(),
            settings: Settings::default(),
            caches: Vec::new(),
            stats: FrameStats::default(),
            ui: panels::UiState::default(),
            files: files::FileState::default(),
            options,
        };
        app.view.active = (!app.doc.drawing().curves.is_empty()).then_some(0);
        if let Some(dir) = app.options.recovery_dir.clone()
            && let Err(e) = app.files.claim_recovery_slot(&dir)
        {
            app.ui.status = Some(format!("Autosave is off: {e}"));
        }
        app
    }

    /// What the window does on a clean exit: the recovery copy of this run is
    /// removed (eframe calls this from `on_exit`).
    pub fn shutdown(&mut self) {
        self.files.clean_exit();
    }

    /// Whether a recovery copy from an unclean exit is being offered.
    #[must_use]
    pub fn recovery_offered(&self) -> bool {
        self.files.recovery_offer.is_some()
    }

    /// The export options, to change (the export dialog edits them).
    pub fn export_options_mut(&mut self) -> &mut files::ExportOptions {
        &mut self.files.export
    }

    /// The size in pixels of the loaded background image, if one is loaded.
    #[must_use]
    pub fn background_size(&self) -> Option<[usize; 2]> {
        self.files
            .background
            .as_ref()
            .filter(|b| b.texture.is_ok())
            .map(|b| b.size)
    }

    /// An editor on the built-in example drawing, with no file and no
    /// autosave.
    #[must_use]
    pub fn with_example() -> Self {
        Self::new(example::example_drawing(), None, AppOptions::default())
    }

    /// Replaces the persisted settings (as loaded from eframe's storage).
    pub fn set_settings(&mut self, settings: Settings) {
        self.settings = settings.sanitized();
    }

    /// The persisted settings.
    #[must_use]
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The persisted settings, to change.
    pub fn settings_mut(&mut self) -> &mut Settings {
        &mut self.settings
    }

    /// The drawing being edited.
    #[must_use]
    pub fn document(&self) -> &Drawing {
        self.doc.drawing()
    }

    /// The file the drawing is bound to, if any.
    #[must_use]
    pub fn path(&self) -> Option<&Path> {
        self.doc.path.as_deref()
    }

    /// Whether the drawing differs from the state last saved or opened.
    #[must_use]
    pub fn is_dirty(&self) -> bool {
        self.doc.is_dirty()
    }

    /// The window title: `pnp-sketch — <file name>`, with ` *` when dirty.
    #[must_use]
    pub fn window_title(&self) -> String {
        let name = self
            .doc
            .path
            .as_deref()
            .and_then(Path::file_name)
            .map_or_else(
                || "untitled".to_owned(),
                |n| n.to_string_lossy().into_owned(),
            );
        format!(
            "{APP_NAME} — {name}{}",
            if self.is_dirty() { " *" } else { "" }
        )
    }

    /// The refined pairs of curve `curve` by its modified scheme, as last
    /// drawn (up to date after each frame).
    #[must_use]
    pub fn refined(&self, curve: usize) -> Option<&[Pnp]> {
        self.caches.get(curve).map(|c| c.modified.pnps.as_slice())
    }

    /// The refined pairs of curve `curve` by the linear twin, as last drawn.
    #[must_use]
    pub fn refined_linear(&self, curve: usize) -> Option<&[Pnp]> {
        self.caches.get(curve).map(|c| c.linear.pnps.as_slice())
    }

    /// The cache of curve `curve` (refinements and degenerate edges).
    #[must_use]
    pub fn cache(&self, curve: usize) -> Option<&CurveCache> {
        self.caches.get(curve)
    }

    /// The camera.
    #[must_use]
    pub fn camera(&self) -> &Camera {
        &self.view.camera
    }

    /// The view state (camera, selection, tool).
    #[must_use]
    pub fn view(&self) -> &View {
        &self.view
    }

    /// The main (left, or only) viewport of the last frame, in screen points.
    #[must_use]
    pub fn viewport(&self) -> Rect {
        self.view
            .viewports_screen
            .first()
            .copied()
            .unwrap_or(Rect::NOTHING)
    }

    /// Where the canvas point `pos_canvas` was on the screen in the last frame
    /// (main viewport).
    #[must_use]
    pub fn screen_from_canvas(&self, pos_canvas: DVec2) -> Pos2 {
        self.view
            .camera
            .screen_from_canvas(self.viewport(), pos_canvas)
    }

    /// Where the tip handle of the normal of point `index` of curve `curve`
    /// was on the screen in the last frame (main viewport).
    #[must_use]
    pub fn normal_tip_screen(&self, curve: usize, index: usize) -> Option<Pos2> {
        let q = self.doc.drawing().curves.get(curve)?.pnps.get(index)?;
        Some(
            self.screen_from_canvas(q.p)
                + Camera::screen_dir_from_canvas(q.n) * self.settings.normal_length,
        )
    }

    /// What the last frame drew.
    #[must_use]
    pub fn stats(&self) -> FrameStats {
        self.stats
    }

    /// Applies an edit through the undo history, exactly as the widgets do.
    ///
    /// # Errors
    /// Whatever [`Edit::apply`] returns; the drawing is unchanged then.
    pub fn apply(&mut self, edit: Edit) -> Result<(), EditError> {
        let result = self.history.apply(self.doc.edit_mut(&edit), edit);
        self.fix_selection();
        if let Err(e) = &result {
            self.ui.status = Some(e.to_string());
        }
        result
    }

    /// Applies an absolute edit within the current gesture (a drag), which
    /// becomes one undo step when the gesture ends.
    ///
    /// # Errors
    /// Whatever [`Edit::apply`] returns; the drawing is unchanged then.
    pub fn gesture_edit(&mut self, edit: Edit) -> Result<(), EditError> {
        self.history.gesture_edit(self.doc.edit_mut(&edit), edit)
    }

    /// Undoes the last edit (Ctrl+Z).
    pub fn undo(&mut self) -> bool {
        let done = self.history.undo(self.doc.drawing_mut());
        self.fix_selection();
        done
    }

    /// Redoes the last undone edit (Ctrl+Shift+Z, Ctrl+Y).
    pub fn redo(&mut self) -> bool {
        let done = self.history.redo(self.doc.drawing_mut());
        self.fix_selection();
        done
    }

    /// Whether there is an edit to undo: `false` right after the document
    /// was opened or replaced (the history starts there).
    #[must_use]
    pub fn can_undo(&self) -> bool {
        self.history.can_undo()
    }

    /// The message of the error dialog, when one is open (for example after a
    /// failed load).
    #[must_use]
    pub fn error_message(&self) -> Option<&str> {
        self.ui.error.as_deref()
    }

    /// Whether the help overlay (F1, ?) is open.
    #[must_use]
    pub fn help_open(&self) -> bool {
        self.ui.show_help
    }

    /// The last status-bar message.
    #[must_use]
    pub fn status_message(&self) -> Option<&str> {
        self.ui.status.as_deref()
    }

    /// The action waiting on the discard prompt, when it is open.
    #[must_use]
    pub fn pending(&self) -> Option<&Pending> {
        self.files.pending.as_ref()
    }

    /// Opens `path` (asking first when there are unsaved changes). A file
    /// that fails to load shows an error dialog and leaves the document as it
    /// was.
    pub fn request_open(&mut self, path: PathBuf) {
        self.request(Pending::Open(path));
    }

    /// Keeps the selection and the active polygon valid after the document
    /// changed.
    fn fix_selection(&mut self) {
        let n = self.doc.drawing().curves.len();
        if let Some(a) = self.view.active
            && a >= n
        {
            self.view.active = n.checked_sub(1);
        }
        if self.view.active.is_none() && n > 0 {
            self.view.active = Some(0);
        }
        let len = self
            .view
            .active
            .and_then(|a| self.doc.drawing().curves.get(a))
            .map_or(0, |c| c.pnps.len());
        self.view.selected.retain(|&i| i < len);
        if !self.history.in_gesture() {
            self.view.drag = match std::mem::take(&mut self.view.drag) {
                Drag::Pan => Drag::Pan,
                _ => Drag::None,
            };
        }
    }

    /// Brings the refined-curve caches up to date for the current zoom;
    /// `pixels_per_point` converts screen points to physical pixels.
    ///
    /// Each cache recomputes only what changed (see [`CurveCache::plan`]).
    /// When several polygons need a full recompute in the same frame (open,
    /// zoom across an Auto level, a whole-drawing edit), they are refined in
    /// parallel with rayon (from [`PARALLEL_MIN_PAIRS`] refined pairs on).
    pub fn update_caches(&mut self, pixels_per_point: f32) {
        use rayon::prelude::*;
        // What the edits since the last frame may have changed: the caches
        // compare only that.
        let touched = self.doc.take_touched();
        let curves = &self.doc.drawing().curves;
        self.caches.resize_with(curves.len(), CurveCache::default);
        let ppu = self.view.camera.points_per_unit * f64::from(pixels_per_point);
        let hold = !matches!(self.view.drag, Drag::None | Drag::Pan | Drag::Select { .. });
        let mut work: Vec<(&mut CurveCache, &crate::doc::Curve, u32, cache::Update)> = self
            .caches
            .iter_mut()
            .zip(curves)
            .enumerate()
            .map(|(i, (cache, curve))| {
                let change = touched.change_of(i);
                let levels = cache.levels_for(curve, ppu, hold, change);
                let plan = cache.plan_with(curve, levels, change);
                (cache, curve, levels, plan)
            })
            .filter(|w| w.3 != cache::Update::Fresh)
            .collect();
        // Measured on 2 cores (docs/benchmarks-frame.md): threads pay off
        // from about 100,000 refined pairs in full recomputes, and cost below.
        let full_pairs: usize = work
            .iter()
            .filter(|w| w.3 == cache::Update::Full)
            .map(|w| crate::geom::refined_len(w.1.pnps.len(), w.1.closed, w.1.scheme, w.2))
            .sum();
        let full = work.iter().filter(|w| w.3 == cache::Update::Full).count();
        if full >= 2 && full_pairs >= PARALLEL_MIN_PAIRS {
            work.par_iter_mut()
                .for_each(|(cache, curve, levels, plan)| {
                    cache.apply(curve, *levels, *plan);
                });
        } else {
            for (cache, curve, levels, plan) in work {
                cache.apply(curve, levels, plan);
            }
        }
    }

    /// The whole editor, in `ui`: what the eframe app and the tests run each
    /// frame.
    pub fn show(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.files.handle_close_request(&ctx, &self.doc);
        self.handle_dropped_files(&ctx);
        self.handle_shortcuts(&ctx);
        self.autosave(&ctx);

        panels::menu_bar(self, ui);
        panels::status_bar(self, ui);
        if self.settings.show_side_panel {
            panels::side_panel(self, ui);
        }
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| canvas::show(self, ui));

        panels::dialogs(self, &ctx);
        self.files.finish_frame(&ctx, &mut self.doc);
        self.sync_title(&ctx);
    }

    fn sync_title(&mut self, ctx: &egui::Context) {
        let title = self.window_title();
        if self.ui.title_sent.as_deref() != Some(title.as_str()) {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.ui.title_sent = Some(title);
        }
    }

    /// Reports the canvas-to-window-pixel mapping on stdout when tracing.
    fn trace_mapping(&mut self, pixels_per_point: f32) {
        if !self.options.trace {
            return;
        }
        let vp = self.viewport();
        let cam = self.view.camera;
        let ppp = f64::from(pixels_per_point);
        let ax = cam.points_per_unit * ppp;
        let ay = -ax;
        let bx = (f64::from(vp.center().x) - cam.center_canvas.x * cam.points_per_unit) * ppp;
        let by = (f64::from(vp.center().y) + cam.center_canvas.y * cam.points_per_unit) * ppp;
        let line = format!("trace screen_from_canvas {ax} {bx} {ay} {by}");
        if self.ui.trace_sent.as_deref() != Some(line.as_str()) {
            println!("{line}");
            self.ui.trace_sent = Some(line);
        }
    }

    fn handle_shortcuts(&mut self, ctx: &egui::Context) {
        use egui::{Key, KeyboardShortcut as S, Modifiers as M};
        let cmd = M::COMMAND;
        let cmd_shift = M::COMMAND | M::SHIFT;
        let pressed = |s: S| ctx.input_mut(|i| i.consume_shortcut(&s));
        // The most specific first: Ctrl+Shift+S before Ctrl+S.
        if pressed(S::new(cmd_shift, Key::S)) {
            self.files.open_dialog(files::DialogKind::SaveAs, &self.doc);
        } else if pressed(S::new(cmd, Key::S)) {
            self.save();
        }
        if pressed(S::new(cmd_shift, Key::Z)) || pressed(S::new(cmd, Key::Y)) {
            self.redo();
        } else if pressed(S::new(cmd, Key::Z)) {
            self.undo();
        }
        if pressed(S::new(cmd, Key::N)) {
            self.request(Pending::New);
        }
        if pressed(S::new(cmd, Key::O)) {
            self.files.open_dialog(files::DialogKind::Open, &self.doc);
        }
        if pressed(S::new(cmd, Key::E)) {
            self.files.open_dialog(files::DialogKind::Export, &self.doc);
        }
        if pressed(S::new(cmd, Key::D)) {
            self.duplicate_active();
        }
        if pressed(S::new(cmd, Key::A)) {
            self.select_all();
        }
        if pressed(S::new(cmd, Key::Delete)) {
            self.delete_active();
        }
        if pressed(S::new(M::NONE, Key::F1)) || pressed(S::new(M::NONE, Key::Questionmark)) {
            self.ui.show_help = !self.ui.show_help;
        }
        if pressed(S::new(M::NONE, Key::Escape)) {
            if self.ui.show_help || self.ui.error.is_some() || self.files.dialog.is_some() {
                self.ui.show_help = false;
                self.ui.error = None;
                self.files.dialog = None;
            } else {
                self.view.tool = Tool::Edit;
                self.view.selected.clear();
            }
        }
        // Plain keys only while no text field has the keyboard.
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let key = |k: Key| ctx.input_mut(|i| i.consume_key(M::NONE, k));
        let tools = [
            (Key::V, Tool::Edit),
            (Key::E, Tool::Extend),
            (Key::I, Tool::Insert),
            (Key::M, Tool::Move),
            (Key::R, Tool::Reflect { first_canvas: None }),
            (Key::P, Tool::NewPolygon),
        ];
        for (k, tool) in tools {
            if key(k) {
                self.view.tool = tool;
            }
        }
        if key(Key::Delete) || key(Key::Backspace) {
            self.delete_selected();
        }
        if key(Key::C) {
            self.toggle_closed();
        }
        if key(Key::H) {
            self.reflect_active(true);
        }
        if key(Key::J) {
            self.reflect_active(false);
        }
        if key(Key::N) {
            self.naive_normals(!self.view.selected.is_empty());
        }
        if key(Key::Tab) {
            let n = self.doc.drawing().curves.len();
            if n > 0 {
                self.view.active = Some(self.view.active.map_or(0, |a| (a + 1) % n));
                self.view.selected.clear();
            }
        }
        if key(Key::L) {
            self.settings.show_linear = !self.settings.show_linear;
        }
        if key(Key::B) {
            self.settings.side_by_side = !self.settings.side_by_side;
        }
        if key(Key::G) {
            self.settings.show_grid = !self.settings.show_grid;
        }
        if key(Key::F) {
            self.view.fitted = false;
        }
    }

    // ----- polygon actions (menus, buttons and keys share these) -----

    fn active_curve(&self) -> Option<usize> {
        self.view
            .active
            .filter(|&a| a < self.doc.drawing().curves.len())
    }

    /// Selects every point of the active polygon (Ctrl+A).
    pub fn select_all(&mut self) {
        if let Some(c) = self
            .view
            .active
            .and_then(|a| self.doc.drawing().curves.get(a))
        {
            self.view.selected = (0..c.pnps.len()).collect();
        }
    }

    /// Deletes the selected points of the active polygon.
    pub fn delete_selected(&mut self) {
        if let Some(curve) = self.active_curve()
            && !self.view.selected.is_empty()
        {
            let indices = self.view.selected.iter().copied().collect();
            if self.apply(Edit::DeletePnps { curve, indices }).is_ok() {
                self.view.selected.clear();
            }
        }
    }

    /// Closes an open active polygon, or opens a closed one.
    pub fn toggle_closed(&mut self) {
        if let Some(curve) = self.active_curve() {
            let closed = !self.doc.drawing().curves[curve].closed;
            let _ = self.apply(Edit::SetClosed { curve, closed });
        }
    }

    /// Reflects the active polygon through its centroid, across a horizontal
    /// line (`horizontal`, top-bottom) or a vertical one (left-right).
    pub fn reflect_active(&mut self, horizontal: bool) {
        let Some(curve) = self.active_curve() else {
            return;
        };
        let pnps = &self.doc.drawing().curves[curve].pnps;
        if pnps.is_empty() {
            return;
        }
        let centroid = pnps.iter().map(|q| q.p).sum::<DVec2>() / pnps.len() as f64;
        let line = if horizontal {
            Line::horizontal(centroid)
        } else {
            Line::vertical(centroid)
        };
        let _ = self.apply(Edit::Reflect { curve, line });
    }

    /// Sets the naive normals of the selected points (`selected_only`) or of
    /// the whole active polygon.
    pub fn naive_normals(&mut self, selected_only: bool) {
        if let Some(curve) = self.active_curve() {
            let indices = selected_only.then(|| self.view.selected.iter().copied().collect());
            let _ = self.apply(Edit::NaiveNormals { curve, indices });
        }
    }

    /// Duplicates the active polygon, a little offset, and makes the copy
    /// active.
    pub fn duplicate_active(&mut self) {
        let Some(curve) = self.active_curve() else {
            return;
        };
        let mut copy = self.doc.drawing().curves[curve].clone();
        let offset = DVec2::splat(24.0 / self.view.camera.points_per_unit);
        for q in &mut copy.pnps {
            q.p += offset;
        }
        if !copy.name.is_empty() {
            copy.name.push_str(" (copy)");
        }
        let index = curve + 1;
        if self.apply(Edit::AddCurve { index, curve: copy }).is_ok() {
            self.view.active = Some(index);
            self.view.selected.clear();
        }
    }

    /// Deletes the active polygon.
    pub fn delete_active(&mut self) {
        if let Some(curve) = self.active_curve()
            && self.apply(Edit::DeleteCurve { curve }).is_ok()
        {
            self.view.selected.clear();
        }
    }

    /// Makes polygon `curve` active.
    pub fn set_active(&mut self, curve: usize) {
        if curve < self.doc.drawing().curves.len() && self.view.active != Some(curve) {
            self.view.active = Some(curve);
            self.view.selected.clear();
        }
    }
}

/// The eframe application around an [`EditorApp`]: storage and the window.
struct EframeApp {
    editor: EditorApp,
}

impl eframe::App for EframeApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.editor.show(ui);
        let ppp = ui.ctx().pixels_per_point();
        self.editor.trace_mapping(ppp);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, settings::STORAGE_KEY, &self.editor.settings);
    }

    fn on_exit(&mut self, _gl: Option<&eframe::glow::Context>) {
        self.editor.shutdown();
    }
}

/// Opens the editor window on `path`, or on the built-in example drawing
/// when `path` is `None`, and returns when the window closes.
///
/// A `path` that does not exist yet starts an empty drawing that Ctrl+S saves
/// there. A file that fails to load opens the example instead, with an error
/// dialog naming the problem. With `PNP_SKETCH_TRACE=1` the editor prints its
/// canvas-to-window mapping (see [`AppOptions::trace`]).
///
/// # Errors
/// A message when the window cannot be created.
pub fn run(path: Option<PathBuf>) -> Result<(), String> {
    let (drawing, bound, error) = files::initial_document(path);
    let options = AppOptions {
        recovery_dir: crate::format::recovery_dir(),
        trace: std::env::var("PNP_SKETCH_TRACE").is_ok_and(|v| v == "1"),
    };
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title(APP_NAME)
            .with_app_id(APP_NAME)
            .with_inner_size([1280.0, 820.0])
            .with_min_inner_size([480.0, 320.0])
            .with_drag_and_drop(true),
        ..Default::default()
    };
    eframe::run_native(
        APP_NAME,
        native,
        Box::new(move |cc| {
            let mut editor = EditorApp::new(drawing, bound, options);
            if let Some(storage) = cc.storage
                && let Some(s) = eframe::get_value::<Settings>(storage, settings::STORAGE_KEY)
            {
                editor.set_settings(s);
            }
            if let Some(path) = editor.doc.path.clone() {
                editor.settings.remember(&path);
            }
            editor.ui.error = error;
            Ok(Box::new(EframeApp { editor }))
        }),
    )
    .map_err(|e| format!("cannot open the editor window: {e}"))
}
