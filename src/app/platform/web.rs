//! The web side of the platform seam (`wasm32`): a "path" is a file's
//! name; files live as bytes in this page's memory, drawings also in the
//! browser's `localStorage` (the recent drawings); writing a file downloads
//! it. [`start`] runs the editor in the page's canvas with eframe's
//! `WebRunner` (glow, WebGL2).

use std::cell::{Cell, RefCell};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

use wasm_bindgen::JsCast as _;
use wasm_bindgen::prelude::Closure;

use super::Arrived;
use super::DialogKind;
use crate::app::{AppOptions, EditorApp, Settings, settings};
use crate::drawing::Drawing;
use crate::format::{self, LoadError, LoadProblem, Location, SaveError, SaveProblem};

/// Whether writing a file downloads it instead of writing the path: always
/// in the browser.
pub const WRITES_DOWNLOAD: bool = true;

/// The id of the canvas in `index.html` that the editor draws into.
pub const CANVAS_ID: &str = "pnp_sketch_canvas";

/// Where a recent drawing's text is kept in `localStorage`: this, then its
/// name.
const STORED_PREFIX: &str = "pnp-sketch/drawing/";

/// The eframe storage key of the unsaved drawing (crash and tab-close
/// recovery): its v1 JSON, empty when there is nothing to recover.
const RECOVERY_KEY: &str = "recovery";

/// The most text a drawing may have to be kept among the recent drawings
/// (`localStorage` holds about 5 MB per site).
const MAX_STORED: usize = 1024 * 1024;

thread_local! {
    /// The files of this page: name to bytes (opened, dropped, picked, saved).
    static FILES: RefCell<HashMap<String, Vec<u8>>> = RefCell::new(HashMap::new());
    /// Files whose bytes arrived since the last [`arrived_files`].
    static ARRIVED: RefCell<Vec<Arrived>> = const { RefCell::new(Vec::new()) };
    /// Whether the drawing has unsaved changes (read by `beforeunload`).
    static UNSAVED: Cell<bool> = const { Cell::new(false) };
}

fn name_of(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

fn is_drawing_name(name: &str) -> bool {
    !matches!(
        Path::new(name)
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref(),
        Some("png" | "jpg" | "jpeg" | "pdf" | "csv" | "dxf")
    )
}

fn local_storage() -> Option<web_sys::Storage> {
    web_sys::window()?.local_storage().ok()?
}

/// Keeps `bytes` as the file `name` of this page, and a drawing's text also
/// among the recent drawings of `localStorage`.
fn keep(name: &str, bytes: &[u8]) {
    FILES.with(|f| f.borrow_mut().insert(name.to_owned(), bytes.to_vec()));
    if is_drawing_name(name)
        && bytes.len() <= MAX_STORED
        && let Ok(text) = std::str::from_utf8(bytes)
        && let Some(storage) = local_storage()
    {
        // A full storage only loses the recent copy; the file is in memory.
        let _ = storage.set_item(&format!("{STORED_PREFIX}{name}"), text);
    }
}

fn bytes_of(name: &str) -> Option<Vec<u8>> {
    FILES.with(|f| f.borrow().get(name).cloned()).or_else(|| {
        local_storage()?
            .get_item(&format!("{STORED_PREFIX}{name}"))
            .ok()?
            .map(String::into_bytes)
    })
}

/// The drawing named `path`: a file opened, dropped or saved in this page,
/// or one of the recent drawings this browser keeps; and what an SVG import
/// left out.
///
/// # Errors
/// [`LoadProblem::Io`] when the browser has no such file; the reader's
/// errors otherwise.
pub fn load_drawing(path: &Path) -> Result<(Drawing, Vec<String>), LoadError> {
    let name = name_of(path);
    match bytes_of(&name) {
        Some(bytes) => format::load_bytes_noted(&name, &bytes, &format::SvgImportOptions::default()),
        None => Err(LoadError::new(
            &name,
            Location::FILE,
            LoadProblem::Io(
                "this browser keeps no drawing of that name; use Browse… or drop the file on the page"
                    .to_owned(),
            ),
        )),
    }
}

/// Whether this page or the browser's storage has a file named `path`.
#[must_use]
pub fn exists(path: &Path) -> bool {
    bytes_of(&name_of(path)).is_some()
}

/// Downloads `drawing` as v1 JSON named after `path`.
///
/// # Errors
/// [`SaveProblem::NonFinite`] for a NaN or infinite coordinate; those of
/// [`write`].
pub fn save_drawing(path: &Path, drawing: &Drawing) -> Result<(), SaveError> {
    for (curve, c) in drawing.curves.iter().enumerate() {
        if let Some(index) = c.pnps.iter().position(|q| !q.is_finite()) {
            return Err(SaveError {
                file: name_of(path),
                problem: SaveProblem::NonFinite { curve, index },
            });
        }
    }
    write(path, format::to_json_string(drawing).as_bytes())
}

/// Downloads `bytes` as a file named after `path` (the browser's
/// downloads folder), and keeps it in this page (a drawing also among the
/// recent drawings).
///
/// # Errors
/// [`SaveProblem::Io`] when the browser refuses the download.
pub fn write(path: &Path, bytes: &[u8]) -> Result<(), SaveError> {
    let name = name_of(path);
    download(&name, bytes).map_err(|message| SaveError {
        file: name.clone(),
        problem: SaveProblem::Io {
            step: "downloading",
            message,
        },
    })?;
    keep(&name, bytes);
    Ok(())
}

fn download(name: &str, bytes: &[u8]) -> Result<(), String> {
    let js = |e: wasm_bindgen::JsValue| format!("{e:?}");
    let window = web_sys::window().ok_or("no window")?;
    let document = window.document().ok_or("no document")?;
    let array = js_sys::Uint8Array::from(bytes);
    let parts = js_sys::Array::of1(&array);
    let options = web_sys::BlobPropertyBag::new();
    options.set_type("application/octet-stream");
    let blob =
        web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options).map_err(js)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(js)?;
    let a: web_sys::HtmlAnchorElement = document
        .create_element("a")
        .map_err(js)?
        .dyn_into()
        .map_err(|_| "not an anchor")?;
    a.set_href(&url);
    a.set_download(name);
    a.click();
    // The click has started the download; the URL may go.
    let _ = web_sys::Url::revoke_object_url(&url);
    Ok(())
}

/// The text of the file named `path` in this page.
///
/// # Errors
/// `NotFound` when there is none.
pub fn read_to_string(path: &Path) -> std::io::Result<String> {
    bytes_of(&name_of(path))
        .and_then(|b| String::from_utf8(b).ok())
        .ok_or_else(|| std::io::ErrorKind::NotFound.into())
}

/// Files cannot be removed in the browser (there is no recovery folder).
///
/// # Errors
/// Always `Unsupported`.
pub fn remove_file(_path: &Path) -> std::io::Result<()> {
    Err(std::io::ErrorKind::Unsupported.into())
}

/// Folders cannot be made in the browser (there is no recovery folder).
///
/// # Errors
/// Always `Unsupported`.
pub fn create_dir_all(_dir: &Path) -> std::io::Result<()> {
    Err(std::io::ErrorKind::Unsupported.into())
}

/// `path` as it is: names have nothing to resolve.
#[must_use]
pub fn canonical(path: &Path) -> PathBuf {
    path.to_path_buf()
}

fn image_bytes(path: &Path) -> Result<Vec<u8>, String> {
    let name = name_of(path);
    bytes_of(&name).ok_or_else(|| {
        format!("{name}: not in this page; choose the image again (File → Background image…, or drop it)")
    })
}

/// The image named `path`, decoded from its bytes in this page.
///
/// # Errors
/// The decoder's message, or that the page has no such image.
pub fn read_image(path: &Path) -> Result<image::DynamicImage, String> {
    let bytes = image_bytes(path)?;
    image::load_from_memory(&bytes).map_err(|e| format!("{}: {e}", name_of(path)))
}

/// The width and height of the image named `path`.
///
/// # Errors
/// As [`read_image`].
pub fn image_dimensions(path: &Path) -> Result<(u32, u32), String> {
    let bytes = image_bytes(path)?;
    image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| e.to_string())?
        .into_dimensions()
        .map_err(|e| e.to_string())
}

/// No recovery folder in the browser: the unsaved drawing is kept in
/// eframe's storage instead ([`start`]).
#[must_use]
pub fn recovery_dir() -> Option<PathBuf> {
    None
}

fn arrive(kind: Option<DialogKind>, name: String, bytes: &[u8], ctx: &egui::Context) {
    keep(&name, bytes);
    ARRIVED.with(|a| {
        a.borrow_mut().push(Arrived {
            kind,
            path: PathBuf::from(name),
        });
    });
    ctx.request_repaint();
}

/// The browser's file picker for Open and Background (rfd's asynchronous
/// dialog): the file arrives later through [`arrived_files`]. Save As and
/// Export download under the typed name instead, so they pick nothing.
/// Returns `None` always.
pub fn pick(kind: DialogKind, _current: &str, ctx: &egui::Context) -> Option<PathBuf> {
    let dialog = rfd::AsyncFileDialog::new();
    let dialog = match kind {
        DialogKind::Open => dialog.add_filter("Drawings", &["json", "obj", "txt", "svg"]),
        DialogKind::Background => dialog.add_filter("Images", &["png", "jpg", "jpeg"]),
        DialogKind::SaveAs | DialogKind::Export => return None,
    };
    let ctx = ctx.clone();
    wasm_bindgen_futures::spawn_local(async move {
        if let Some(file) = dialog.pick_file().await {
            let bytes = file.read().await;
            arrive(Some(kind), file.file_name(), &bytes, &ctx);
        }
    });
    None
}

/// The files whose bytes arrived since the last call: those picked in
/// [`pick`] and those dropped on the page (read asynchronously, from the
/// frame they were dropped in on).
#[must_use]
pub fn arrived_files(ctx: &egui::Context) -> Vec<Arrived> {
    let dropped: Vec<egui::DroppedFileHandle> = ctx.input(|i| i.raw.dropped_files.clone());
    for file in dropped {
        let ctx = ctx.clone();
        wasm_bindgen_futures::spawn_local(async move {
            let name = file.path().display().to_string();
            match file.bytes_async().await {
                Ok(bytes) => arrive(None, name, &bytes, &ctx),
                Err(e) => web_sys::console::warn_1(&format!("{name}: {e}").into()),
            }
        });
    }
    ARRIVED.with(|a| std::mem::take(&mut *a.borrow_mut()))
}

/// What Copy link puts on the clipboard: this page's address with the
/// fragment, which also becomes the address shown (no reload).
#[must_use]
pub fn share_url(link: &str) -> String {
    let Some(window) = web_sys::window() else {
        return link.to_owned();
    };
    let location = window.location();
    let base = format!(
        "{}{}{}",
        location.origin().unwrap_or_default(),
        location.pathname().unwrap_or_default(),
        location.search().unwrap_or_default()
    );
    let url = format!("{base}{link}");
    if let Ok(history) = window.history() {
        let _ = history.replace_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some(&url));
    }
    url
}

/// The eframe app of the web build: the editor, the page's title and
/// status attributes, and the unsaved drawing kept in eframe's storage.
struct WebApp {
    editor: EditorApp,
    /// What was last written to the page (title, status, error).
    published: (String, String, String),
    /// Frames drawn so far, and the CPU seconds eframe measured for them.
    frames: u64,
    cpu_seconds: f64,
    /// Whether the recovery copy in eframe's storage is this page's (written
    /// by it, or recovered into it): only then does a clean drawing clear
    /// it, so that a page opened on a link does not throw away another
    /// tab's unsaved work.
    owns_recovery: bool,
}

impl eframe::App for WebApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.editor.show(ui);
        self.editor.trace_mapping(ui.ctx().pixels_per_point());
        UNSAVED.with(|u| u.set(self.editor.is_dirty()));
        self.frames += 1;
        self.cpu_seconds += f64::from(frame.info().cpu_usage.unwrap_or(0.0));
        self.publish();
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, settings::STORAGE_KEY, &self.editor.settings);
        if self.editor.is_dirty() {
            storage.set_string(RECOVERY_KEY, format::to_json_string(self.editor.document()));
            self.owns_recovery = true;
        } else if self.owns_recovery {
            storage.set_string(RECOVERY_KEY, String::new());
            self.owns_recovery = false;
        }
    }

    fn auto_save_interval(&self) -> std::time::Duration {
        std::time::Duration::from_secs(5)
    }
}

impl WebApp {
    /// Shows the window title as the page's title, and the status and
    /// error messages as the canvas's `data-status` and `data-error`
    /// attributes (for people's tools and the browser test). For the
    /// browser test's measurements also: `data-first-frame-ms` (the page's
    /// clock at the first frame), `data-frames` and `data-cpu-ms` (frames
    /// drawn and eframe's CPU time for them) and `data-point0` (where the
    /// first point of the first curve is, in CSS pixels of the canvas).
    fn publish(&mut self) {
        let Some(window) = web_sys::window() else {
            return;
        };
        if let Some(canvas) = window
            .document()
            .and_then(|d| d.get_element_by_id(CANVAS_ID))
        {
            if self.frames == 1 {
                let ms = window.performance().map_or(0.0, |p| p.now());
                let _ = canvas.set_attribute("data-first-frame-ms", &format!("{ms:.1}"));
            }
            let _ = canvas.set_attribute("data-frames", &self.frames.to_string());
            let _ =
                canvas.set_attribute("data-cpu-ms", &format!("{:.3}", self.cpu_seconds * 1000.0));
            if let Some(q) = self
                .editor
                .document()
                .curves
                .first()
                .and_then(|c| c.pnps.first())
            {
                let p = self.editor.screen_from_canvas(q.p);
                let _ = canvas.set_attribute("data-point0", &format!("{} {}", p.x, p.y));
            }
        }
        let now = (
            self.editor.window_title(),
            self.editor.status_message().unwrap_or_default().to_owned(),
            self.editor.error_message().unwrap_or_default().to_owned(),
        );
        if now == self.published {
            return;
        }
        if let Some(document) = web_sys::window().and_then(|w| w.document()) {
            document.set_title(&now.0);
            if let Some(canvas) = document.get_element_by_id(CANVAS_ID) {
                let _ = canvas.set_attribute("data-status", &now.1);
                let _ = canvas.set_attribute("data-error", &now.2);
            }
        }
        self.published = now;
    }
}

/// The editor of the web page: on the drawing of the address's `#d=`
/// fragment (or the example, with the link's error when it does not
/// decode), else on the unsaved drawing of the last visit, else on the
/// example; the settings from eframe's storage.
///
/// Returns the editor and whether it holds the recovered drawing.
fn web_editor(cc: &eframe::CreationContext<'_>) -> (EditorApp, bool) {
    let hash = web_sys::window()
        .and_then(|w| w.location().hash().ok())
        .unwrap_or_default();
    let link = format::is_link(&hash).then(|| PathBuf::from(&hash));
    let from_link = link.is_some();
    let mut editor = EditorApp::for_path(link, AppOptions::default());
    let mut recovered = false;
    if let Some(storage) = cc.storage {
        if let Some(s) = eframe::get_value::<Settings>(storage, settings::STORAGE_KEY) {
            editor.set_settings(s);
        }
        let recovery = storage.get_string(RECOVERY_KEY).unwrap_or_default();
        if !from_link && !recovery.is_empty() {
            match format::from_json_str(&recovery, "the unsaved drawing") {
                Ok(drawing) => {
                    editor = EditorApp::new(Drawing::default(), None, AppOptions::default());
                    editor.set_settings(
                        eframe::get_value::<Settings>(storage, settings::STORAGE_KEY)
                            .unwrap_or_default(),
                    );
                    // Dirty on purpose: the recovered work is saved nowhere.
                    *editor.doc.drawing_mut() = drawing;
                    editor.fix_selection();
                    editor.ui.status =
                        Some("Recovered the unsaved drawing of the last visit".to_owned());
                    recovered = true;
                }
                Err(e) => editor.ui.error = Some(e.to_string()),
            }
        }
    }
    (editor, recovered)
}

/// Asks before the tab closes while the drawing has unsaved changes.
fn install_beforeunload(window: &web_sys::Window) {
    let handler =
        Closure::<dyn Fn(web_sys::BeforeUnloadEvent)>::new(|event: web_sys::BeforeUnloadEvent| {
            if UNSAVED.with(Cell::get) {
                event.prevent_default();
                event.set_return_value("The drawing has unsaved changes.");
            }
        });
    window.set_onbeforeunload(Some(handler.as_ref().unchecked_ref()));
    // The page keeps the handler for its whole life.
    handler.forget();
}

/// Shows `message` in the page's `#pnp_sketch_message` element, where the
/// editor could not start.
fn show_start_error(document: &web_sys::Document, message: &str) {
    if let Some(el) = document.get_element_by_id("pnp_sketch_message") {
        el.set_text_content(Some(message));
        let _ = el.set_attribute("data-failed", "true");
    }
    web_sys::console::error_1(&message.into());
}

/// Nothing to do in the page: a wasm module's memory never shrinks, so
/// what a frame frees stays for the next (see the native side's
/// `keep_freed_memory`).
pub fn keep_freed_memory() {}

/// Starts the editor in the page's canvas (`#pnp_sketch_canvas`) with
/// eframe's `WebRunner` and the glow (WebGL2) renderer. A failure to
/// start is shown in the page (`#pnp_sketch_message`) and on the console.
pub fn start() {
    let Some(window) = web_sys::window() else {
        return;
    };
    let Some(document) = window.document() else {
        return;
    };
    install_beforeunload(&window);
    let Some(canvas) = document
        .get_element_by_id(CANVAS_ID)
        .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
    else {
        show_start_error(&document, "pnp-sketch: the page has no canvas to draw in");
        return;
    };
    let runner = eframe::WebRunner::new();
    wasm_bindgen_futures::spawn_local(async move {
        let started = runner
            .start(
                canvas,
                eframe::WebOptions::default(),
                Box::new(|cc| {
                    let (editor, owns_recovery) = web_editor(cc);
                    Ok(Box::new(WebApp {
                        editor,
                        published: Default::default(),
                        frames: 0,
                        cpu_seconds: 0.0,
                        owns_recovery,
                    }))
                }),
            )
            .await;
        match started {
            Ok(()) => {
                if let Some(el) = document.get_element_by_id("pnp_sketch_message") {
                    el.remove();
                }
            }
            Err(e) => show_start_error(
                &document,
                &format!("pnp-sketch could not start (WebGL2 is needed): {e:?}"),
            ),
        }
    });
}
