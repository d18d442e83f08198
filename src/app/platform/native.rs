//! The native side of the platform seam: the file system, atomic writes,
//! rfd's blocking dialogs and the `directories` recovery folder.

use std::path::{Path, PathBuf};

use super::Arrived;
use super::DialogKind;
use crate::drawing::Drawing;
use crate::format::{self, LoadError, SaveError};

/// Whether writing a file downloads it (the web) instead of writing the
/// path: never here.
pub const WRITES_DOWNLOAD: bool = false;

/// The most bytes [`keep_freed_memory`] has glibc keep for reuse: 31 MiB,
/// under glibc's cap on its dynamic mmap threshold (32 MiB on 64-bit).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
const KEPT_BLOCK_BYTES: usize = 31 << 20;

/// Has the C allocator keep the memory a frame frees for the frames after
/// it, instead of giving it back to the system and faulting it in again.
///
/// Every frame allocates its meshes afresh (egui's tessellation: about
/// 5 MB for a 100,000-vertex polygon being dragged) and frees them.
/// glibc serves a block above its mmap threshold with fresh pages and
/// gives back the heap's top beyond twice that threshold, which starts at
/// 128 KiB; it raises both to the size of a mapped block when one is freed
/// (up to 32 MiB: mallopt(3), "dynamic mmap threshold"). A refinement's
/// fresh result used to be such a block, freed at the first edit; the
/// caches now refine into results they keep, so none was freed, and a drag
/// frame of that polygon faulted in 1,235 pages and took 1.5× its time
/// (`FRAME_DRAG=600 cargo bench --bench frame`: medians 8.4–8.7 ms against
/// 5.4–5.7 ms). So the editor frees one block of 31 MiB (`KEPT_BLOCK_BYTES`) at
/// its start, mapped and never touched: blocks up to that size then come
/// from the heap, and the heap keeps up to twice that free at its top.
/// With another C library it does nothing.
pub fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    drop(std::hint::black_box(vec![0_u8; KEPT_BLOCK_BYTES]));
}

/// The drawing at `path`, and what an SVG import left out
/// ([`format::load_path_noted`], with the default import options).
///
/// # Errors
/// Those of [`format::load_path_noted`].
pub fn load_drawing(path: &Path) -> Result<(Drawing, Vec<String>), LoadError> {
    format::load_path_noted(path, &format::SvgImportOptions::default())
}

/// Whether a file is at `path`.
#[must_use]
pub fn exists(path: &Path) -> bool {
    path.exists()
}

/// Saves `drawing` to `path` as v1 JSON ([`format::save_path_atomic`]).
///
/// # Errors
/// Those of [`format::save_path_atomic`].
pub fn save_drawing(path: &Path, drawing: &Drawing) -> Result<(), SaveError> {
    format::save_path_atomic(path, drawing)
}

/// Writes `bytes` to `path` ([`format::write_atomic`]).
///
/// # Errors
/// Those of [`format::write_atomic`].
pub fn write(path: &Path, bytes: &[u8]) -> Result<(), SaveError> {
    format::write_atomic(path, bytes)
}

/// The text of the file at `path`.
///
/// # Errors
/// The operating system's error.
pub fn read_to_string(path: &Path) -> std::io::Result<String> {
    std::fs::read_to_string(path)
}

/// Removes the file at `path`.
///
/// # Errors
/// The operating system's error.
pub fn remove_file(path: &Path) -> std::io::Result<()> {
    std::fs::remove_file(path)
}

/// Makes the folder `dir` and its parents.
///
/// # Errors
/// The operating system's error.
pub fn create_dir_all(dir: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)
}

/// `path` made absolute with links resolved, or as it is when it cannot be
/// (a file that does not exist).
#[must_use]
pub fn canonical(path: &Path) -> PathBuf {
    std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
}

/// The image at `path`, decoded.
///
/// # Errors
/// The decoder's or the file system's message, naming the file.
pub fn read_image(path: &Path) -> Result<image::DynamicImage, String> {
    image::open(path).map_err(|e| format!("{}: {e}", path.display()))
}

/// The width and height of the image at `path`.
///
/// # Errors
/// The decoder's or the file system's message.
pub fn image_dimensions(path: &Path) -> Result<(u32, u32), String> {
    image::image_dimensions(path).map_err(|e| e.to_string())
}

/// The folder of the recovery slots ([`format::recovery_dir`]).
#[must_use]
pub fn recovery_dir() -> Option<PathBuf> {
    format::recovery_dir()
}

/// The native file dialog (rfd) for `kind`, starting in the folder of
/// `current`. Without a desktop portal it returns `None` at once, as a
/// cancel does; the path entry stays usable.
pub fn pick(kind: DialogKind, current: &str, _ctx: &egui::Context) -> Option<PathBuf> {
    let mut d = rfd::FileDialog::new();
    if let Some(dir) = Path::new(current).parent().filter(|p| p.is_dir()) {
        d = d.set_directory(dir);
    }
    match kind {
        DialogKind::Open => d
            .add_filter("Drawings", &["json", "obj", "txt", "svg"])
            .pick_file(),
        DialogKind::SaveAs => d.add_filter("Drawing", &["json"]).save_file(),
        DialogKind::Export => d
            .add_filter("Export", &["png", "svg", "pdf", "csv", "dxf"])
            .save_file(),
        DialogKind::Background => d.add_filter("Images", &["png", "jpg", "jpeg"]).pick_file(),
    }
}

/// The files dropped on the window in this frame, and those the dialogs
/// delivered since the last call (none natively: rfd's dialogs block and
/// return the path at once).
#[must_use]
pub fn arrived_files(ctx: &egui::Context) -> Vec<Arrived> {
    ctx.input(|i| {
        i.raw
            .dropped_files
            .iter()
            .map(|f| f.path().to_path_buf())
            .filter(|p| !p.as_os_str().is_empty())
            .map(|path| Arrived { kind: None, path })
            .collect()
    })
}

/// What Copy link puts on the clipboard: the fragment itself.
#[must_use]
pub fn share_url(link: &str) -> String {
    link.to_owned()
}
