//! The editor: drag-and-rotate sketching of point-normal curves, with the live
//! limit curve beside its comparison curve (the linear twin by default).
//!
//! The parts, each apart from the others:
//!
//! * the **document**: a [`Drawing`] with its file path and the state last
//!   saved ([`document`]), changed only by [`Edit`]s through the [`History`];
//! * the **view**: the [`Camera`], the selection, the hover and the drag in
//!   progress ([`View`]), plus the persisted [`Settings`];
//! * the **commands** ([`commands`]): what keys, menus and buttons do, as
//!   [`commands::Action`] values and the editor's methods they run, each one
//!   edit through the history; the keys are bound in [`keymap`];
//! * the **widgets**: the canvas ([`canvas`]) and the panels ([`panels`]),
//!   which read the document and the view and turn input into edits;
//! * the **jobs** ([`jobs`]): work too slow for a frame (a stroke's fit,
//!   Simplify polygon, an SVG import) runs on a worker, one job at a time,
//!   polled without waiting once a frame ([`EditorApp::job`]); its result
//!   is applied as one edit when it comes, unless the document changed
//!   under it, and Esc cancels it ([`EditorApp::cancel_job`]).
//!
//! Coordinate spaces are named in identifiers: `_canvas` for the document's
//! space (y up), `_screen` for egui points (y down); see [`camera`].
//!
//! Start it with [`run`]. Tests drive [`EditorApp::show`] through
//! `egui_kittest` and look at the result through the accessors below.

pub mod analysis;
pub mod cache;
pub mod camera;
pub mod canvas;
pub mod clipboard;
pub mod commands;
pub mod document;
pub mod draw;
pub mod edit;
pub mod example;
pub mod export;
pub mod files;
pub mod jobs;
pub mod keymap;
pub mod panels;
pub mod platform;
pub mod settings;
pub mod tools;
pub mod view;

use std::path::{Path, PathBuf};

use egui::{Pos2, Rect};

pub use cache::{CurveCache, EdgeIssue, Problem, Refined};
pub use camera::Camera;
pub use document::{Document, History, Touched};
pub use edit::{Edit, EditError, Line};
pub use files::Pending;
pub use settings::Settings;
pub use tools::{Drag, Tool};
pub use view::View;

use crate::drawing::Drawing;
use crate::geom::{DVec2, Pnp};

/// The refined pairs (per scheme) that several polygons' full recomputes in
/// one frame must add up to before they run in parallel.
pub const PARALLEL_MIN_PAIRS: usize = 100_000;

/// The application name, which starts every window title.
pub const APP_NAME: &str = "pnp-sketch";

/// What was drawn in the last frame (for the status bar and tests).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FrameStats {
    /// Line segments of modified curves drawn.
    pub modified_segments: usize,
    /// Line segments of comparison curves drawn (overlay or right half).
    pub comparison_segments: usize,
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
    /// `x_px = ax·x + bx`, `y_px = ay·y + by`), and `trace widget NAME x0 y0
    /// x1 y1` (window pixels) when a traced widget moves: the inspector's x
    /// field. Set by `PNP_SKETCH_TRACE=1`.
    pub trace: bool,
}

/// The editor: the state every room of `src/app` works on (document,
/// history, view, settings, caches, file state, export options).
pub struct EditorApp {
    doc: Document,
    history: History,
    view: View,
    settings: Settings,
    caches: Vec<CurveCache>,
    combs: canvas::comb::Combs,
    analysis: analysis::ActiveAnalysis,
    stats: FrameStats,
    ui: panels::UiState,
    files: files::FileState,
    export: export::ExportOptions,
    options: AppOptions,
    /// The background job running (a fit), if any: one at a time.
    job: Option<jobs::Running>,
    /// Whether new jobs start held ([`EditorApp::hold_jobs`], tests).
    hold_jobs: bool,
}

impl EditorApp {
    /// An editor on `drawing`, bound to `path` if it came from a file.
    #[must_use]
    pub fn new(drawing: Drawing, path: Option<PathBuf>, options: AppOptions) -> Self {
        platform::keep_freed_memory();
        let mut app = Self {
            doc: Document::new(drawing, path),
            history: History::default(),
            view: View::default(),
            settings: Settings::default(),
            caches: Vec::new(),
            combs: canvas::comb::Combs::default(),
            analysis: analysis::ActiveAnalysis::default(),
            stats: FrameStats::default(),
            ui: panels::UiState::default(),
            files: files::FileState::default(),
            export: export::ExportOptions::default(),
            options,
            job: None,
            hold_jobs: false,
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
    ///
    /// A copy that cannot be removed is named on stderr: the window is gone,
    /// and the next start offers the copy again.
    pub fn shutdown(&mut self) {
        if let Err(e) = self.files.clean_exit() {
            eprintln!("{APP_NAME}: {e}");
        }
    }

    /// Whether a recovery copy from an unclean exit is being offered.
    #[must_use]
    pub fn recovery_offered(&self) -> bool {
        self.files.recovery_offer.is_some()
    }

    /// The export options, to change (the export dialog edits them).
    pub fn export_options_mut(&mut self) -> &mut export::ExportOptions {
        &mut self.export
    }

    /// The size in pixels of the loaded background image, if one is loaded.
    #[must_use]
    pub fn background_size(&self) -> Option<[usize; 2]> {
        self.view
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

    /// The refined pairs of curve `curve_ix` by its modified scheme, as last
    /// drawn (up to date after each frame).
    #[must_use]
    pub fn refined(&self, curve_ix: usize) -> Option<&[Pnp]> {
        self.caches
            .get(curve_ix)
            .map(|c| c.modified.pnps.as_slice())
    }

    /// The levels the refined pairs of curve `curve_ix` ([`Self::refined`])
    /// were made with: the screen depth of `"auto"`, or fewer when a deeper
    /// level failed.
    #[must_use]
    pub fn refined_levels(&self, curve_ix: usize) -> Option<u32> {
        self.caches.get(curve_ix).map(|c| c.modified.levels)
    }

    /// The refined pairs of curve `curve_ix` by its comparison scheme (the linear twin
    /// unless the curve picks another), as last drawn.
    #[must_use]
    pub fn refined_comparison(&self, curve_ix: usize) -> Option<&[Pnp]> {
        self.caches
            .get(curve_ix)
            .map(|c| c.comparison.pnps.as_slice())
    }

    /// The cache of curve `curve_ix` (refinements and degenerate edges).
    #[must_use]
    pub fn cache(&self, curve_ix: usize) -> Option<&CurveCache> {
        self.caches.get(curve_ix)
    }

    /// The curvature combs, as last brought up to date.
    #[must_use]
    pub fn combs(&self) -> &canvas::comb::Combs {
        &self.combs
    }

    /// The active polygon's analysis (plots, table, levels), as last
    /// brought up to date.
    #[must_use]
    pub fn analysis(&self) -> &analysis::ActiveAnalysis {
        &self.analysis
    }

    /// The camera: the map between canvas and screen (zoom and pan).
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

    /// Where the tip handle of the normal of point `index` of curve `curve_ix`
    /// was on the screen in the last frame (main viewport).
    #[must_use]
    pub fn normal_tip_screen(&self, curve_ix: usize, index: usize) -> Option<Pos2> {
        let q = self.doc.drawing().curves.get(curve_ix)?.pnps.get(index)?;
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
    /// Whatever [`Edit::apply`] returns; the drawing is unchanged then, and
    /// the status bar shows why.
    pub fn gesture_edit(&mut self, edit: Edit) -> Result<(), EditError> {
        let result = self.history.gesture_edit(self.doc.edit_mut(&edit), edit);
        if let Err(e) = &result {
            self.ui.status = Some(e.to_string());
        }
        result
    }

    /// Applies `edit` as [`EditorApp::apply`] does, for the widgets: a
    /// refused edit is shown in the status bar there, which is all a widget
    /// does with it. Returns whether the edit was applied.
    pub fn try_apply(&mut self, edit: Edit) -> bool {
        self.apply(edit).is_ok()
    }

    /// Applies `edit` within the current gesture as
    /// [`EditorApp::gesture_edit`] does (which shows a refusal in the status
    /// bar). Returns whether the edit was applied.
    pub fn try_gesture_edit(&mut self, edit: Edit) -> bool {
        self.gesture_edit(edit).is_ok()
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
        let hold = self.view.drag.edits();
        let mut work: Vec<(&mut CurveCache, &crate::drawing::Curve, u32, cache::Update)> = self
            .caches
            .iter_mut()
            .zip(curves)
            .enumerate()
            .map(|(i, (cache, curve))| {
                let change = cache::Change::of(touched, i);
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
            .map(|w| crate::geom::refined_len(w.1.polygon(), w.1.scheme, w.2))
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
        self.poll_job(&ctx);
        self.files.handle_close_request(&ctx, &self.doc);
        self.handle_dropped_files(&ctx);
        keymap::handle_shortcuts(self, &ctx);
        self.autosave(&ctx);

        panels::menu_bar::show(self, ui);
        panels::status_bar::show(self, ui);
        if self.settings.show_side_panel {
            panels::side_panel(self, ui);
        }
        if self.view.show_plots {
            panels::plots::show(self, ui);
        }
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| canvas::show(self, ui));

        panels::dialogs::show(self, &ctx);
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

    /// The active polygon's index, when it names a polygon of the drawing
    /// (the commands in [`commands`] work on it).
    fn active_curve(&self) -> Option<usize> {
        self.view
            .active
            .filter(|&a| a < self.doc.drawing().curves.len())
    }

    /// Opens one of the path dialogs, prefilled from the document's path.
    pub fn open_dialog(&mut self, kind: files::DialogKind) {
        self.files.open_dialog(kind, &self.doc);
    }
}

/// The eframe application around an [`EditorApp`]: storage and the window.
#[cfg(not(target_arch = "wasm32"))]
struct EframeApp {
    editor: EditorApp,
}

#[cfg(not(target_arch = "wasm32"))]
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
/// there, and the status bar says so ([`EditorApp::for_path`]). A file that
/// fails to load opens the example instead, with an error dialog naming the
/// problem. With `PNP_SKETCH_TRACE=1` the editor prints its
/// canvas-to-window mapping (see [`AppOptions::trace`]).
///
/// # Errors
/// A message when the window cannot be created. (Native only: the web
/// build starts with [`platform`]'s `start`.)
#[cfg(not(target_arch = "wasm32"))]
pub fn run(path: Option<PathBuf>) -> Result<(), String> {
    let options = AppOptions {
        recovery_dir: platform::recovery_dir(),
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
            let mut editor = EditorApp::for_path(path, options);
            if let Some(storage) = cc.storage
                && let Some(s) = eframe::get_value::<Settings>(storage, settings::STORAGE_KEY)
            {
                editor.set_settings(s);
            }
            if let Some(path) = editor.doc.path.clone() {
                editor.settings.remember(&path);
            }
            Ok(Box::new(EframeApp { editor }))
        }),
    )
    .map_err(|e| format!("cannot open the editor window: {e}"))
}
