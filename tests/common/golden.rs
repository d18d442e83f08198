//! The golden-image harness shared by the image tests (`mod golden;` with
//! `#[path = "common/golden.rs"]`).
//!
//! [`check`] compares a rendered PNG with `tests/golden/NAME.png`:
//!
//! * a pixel is *bad* when any RGBA channel differs by more than
//!   [`CHANNEL_TOLERANCE`] (of 255);
//! * an image passes when at most [`MAX_BAD_PIXELS`] pixels are bad. The
//!   budget is a count, not a fraction: a pixel budget that grows with the
//!   image would let a wrong stretch of curve through on a large image. It is
//!   room for last-bit differences in antialiasing between machines (the SIMD
//!   kernels pick their instructions at run time), and far below what moving
//!   one control point by one pixel changes (`render_golden.rs` checks that
//!   such a move fails).
//!
//! Every run writes what it drew to `target/tmp/golden/NAME.actual.png`; a
//! failure also writes `NAME.diff.png` there (bad pixels red, the rest the
//! golden image faded) and names both in its message. Nothing is written into
//! the source tree: blessing is the separate, explicit command
//! `bash scripts/bless-golden.sh`, which copies the actual images over the
//! goldens and prints which changed and by how many pixels. The old
//! `UPDATE_GOLDEN=1` switch is refused rather than silently passing.
#![allow(dead_code)]

use std::path::PathBuf;

use image::{Rgba, RgbaImage};

/// Largest per-channel difference (of 255) that still counts as the same.
pub const CHANNEL_TOLERANCE: u8 = 8;
/// Most pixels an image may have beyond [`CHANNEL_TOLERANCE`] and still pass.
pub const MAX_BAD_PIXELS: usize = 12;

/// Where the committed golden images live.
pub fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// Where actual and diff images are written (under `target/`).
pub fn out_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("golden")
}

/// How an image compares with its golden.
pub struct Comparison {
    /// Pixels beyond [`CHANNEL_TOLERANCE`].
    pub bad: usize,
    /// Pixels in all.
    pub total: usize,
    /// The largest channel difference seen.
    pub worst: u8,
    /// Bad pixels red, good ones the golden image faded to a quarter.
    pub diff: RgbaImage,
}

impl Comparison {
    /// Whether the image passes.
    pub fn passes(&self) -> bool {
        self.bad <= MAX_BAD_PIXELS
    }
}

/// Compares two images of the same size pixel by pixel.
pub fn compare(got: &RgbaImage, want: &RgbaImage) -> Comparison {
    assert_eq!(got.dimensions(), want.dimensions(), "image sizes differ");
    let mut diff = RgbaImage::new(want.width(), want.height());
    let mut bad = 0;
    let mut worst = 0;
    for ((a, b), d) in got.pixels().zip(want.pixels()).zip(diff.pixels_mut()) {
        let delta =
            a.0.iter()
                .zip(b.0.iter())
                .map(|(x, y)| x.abs_diff(*y))
                .max()
                .unwrap_or(0);
        worst = worst.max(delta);
        *d = if delta > CHANNEL_TOLERANCE {
            bad += 1;
            Rgba([255, 0, 0, 255])
        } else {
            // The golden pixel over white, faded to a quarter of its ink.
            let fade = |c: u8| 255 - (255 - u16::from(c)) as u8 / 4;
            let alpha = u16::from(b.0[3]);
            let over_white = |c: u8| ((u16::from(c) * alpha + 255 * (255 - alpha)) / 255) as u8;
            Rgba([
                fade(over_white(b.0[0])),
                fade(over_white(b.0[1])),
                fade(over_white(b.0[2])),
                255,
            ])
        };
    }
    Comparison {
        bad,
        total: (want.width() * want.height()) as usize,
        worst,
        diff,
    }
}

/// Decodes a PNG.
pub fn decode(png: &[u8]) -> RgbaImage {
    image::load_from_memory(png).unwrap().to_rgba8()
}

/// The golden image `NAME.png`, decoded.
pub fn load_golden(name: &str) -> RgbaImage {
    let path = golden_dir().join(format!("{name}.png"));
    let bytes = std::fs::read(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e}: no golden image yet. Its rendering is in {}; bless it with \
             `bash scripts/bless-golden.sh` after looking at it",
            path.display(),
            out_dir().join(format!("{name}.actual.png")).display()
        )
    });
    decode(&bytes)
}

/// Compares `png` with the golden image `NAME.png` and panics, with the
/// actual and diff images written under `target/tmp/golden/`, when it does
/// not pass.
pub fn check(name: &str, png: &[u8]) {
    assert!(
        std::env::var_os("UPDATE_GOLDEN").is_none(),
        "UPDATE_GOLDEN is no longer read: the tests only compare. To accept new \
         images, run `bash scripts/bless-golden.sh`, which shows what changed"
    );
    let out = out_dir();
    std::fs::create_dir_all(&out).unwrap();
    let actual = out.join(format!("{name}.actual.png"));
    std::fs::write(&actual, png).unwrap();
    let diff_path = out.join(format!("{name}.diff.png"));
    // A diff from an earlier failing run would mislead.
    if diff_path.exists() {
        std::fs::remove_file(&diff_path).unwrap();
    }
    let want = load_golden(name);
    let got = decode(png);
    assert_eq!(
        got.dimensions(),
        want.dimensions(),
        "{name}: size (actual in {})",
        actual.display()
    );
    let c = compare(&got, &want);
    // Read by scripts/bless-golden.sh.
    eprintln!(
        "golden {name}: {} of {} pixels differ (budget {MAX_BAD_PIXELS}, worst channel {})",
        c.bad, c.total, c.worst
    );
    if !c.passes() {
        c.diff.save(&diff_path).unwrap();
        panic!(
            "{name}: {} of {} pixels differ by more than {CHANNEL_TOLERANCE}/255 (budget \
             {MAX_BAD_PIXELS}); actual: {}, diff (bad pixels red): {}. If the change is \
             intended, bless it with `bash scripts/bless-golden.sh`",
            c.bad,
            c.total,
            actual.display(),
            diff_path.display()
        );
    }
}
