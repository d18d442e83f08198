//! # pnp-sketch
//!
//! Curves from point-normal pairs, after Lipovetsky & Dyn, *A weighted binary
//! average of point-normal pairs with application to subdivision schemes*.
//!
//! * [`geom`]: the circle average, initial normals, the control polygon as
//!   one value ([`geom::Polygon`], with corners), the subdivision schemes
//!   (MLR, M4Pt, their linear twins LLR and L4Pt, Dodgson–Sabin's DS4Pt and
//!   the conic-preserving Conic) and `refine`; curve analysis (curvature,
//!   the paper's per-level bounds, the smoothness verdict); fitting the fewest
//!   pairs to samples and strokes; outlines as arcs, Béziers or polylines.
//!   Pure math on `f64`, no I/O.
//! * [`drawing`]: the drawing (curves with their settings) that files, the CLI and
//!   the editor share.
//! * [`format`](mod@format): reading and writing drawings (file format v1,
//!   OBJ-style text, CSV), any SVG in (through usvg), outlines out as SVG
//!   paths and DXF.
//! * [`render`]: CPU rendering of drawings to PNG (tiny-skia), SVG and a
//!   vector PDF (svg2pdf).
//! * `app` (feature `gui`, on by default): the egui editor.
//!
//! ```
//! use pnp_sketch::geom::{refine, DVec2, Pnp, Polygon, Scheme};
//! let square: Vec<Pnp> = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
//!     .iter()
//!     .map(|&(x, y)| Pnp::new(DVec2::new(x, y), DVec2::new(x - 0.5, y - 0.5)))
//!     .collect::<Result<_, _>>()?;
//! let curve = refine(Polygon::new(&square, true), Scheme::mlr(3), 5)?.pnps;
//! assert_eq!(curve.len(), 4 * 32);
//! # Ok::<(), pnp_sketch::geom::GeomError>(())
//! ```

/// The README's Rust blocks, compiled and run as doctests (`cargo test --doc`),
/// so that its library snippet cannot rot.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

#[cfg(feature = "gui")]
pub mod app;
pub mod drawing;
pub mod format;
pub mod geom;
pub mod render;
