//! Any SVG in: every subpath of every visible shape becomes one curve, its
//! lines and circular arcs as pairs directly, its free-form cubics fitted
//! with [`crate::geom::fit`].
//!
//! How a file is read, what each piece becomes, and the bad input, are in
//! the docs of [`import_svg`], which render (this module is private;
//! `format::import_svg` is the public path).

mod exact;
mod fallback;
mod piece;

use glam::DAffine2;

use self::piece::Piece;
use super::error::{LoadError, LoadProblem, Location};
use crate::drawing::{Curve, Drawing};
use crate::geom::{DVec2, Fit, FitError, FitOptions, Pnp, Scheme, fit};

/// A tangent jump above this (radians, 10°) between two free-form pieces
/// is a corner (see [`import_svg`]); any join of a line or an arc to a
/// piece of another line, circle or kind is one.
pub const CORNER_ANGLE: f64 = 10.0 * std::f64::consts::PI / 180.0;

/// The default import tolerance, as a fraction of the samples' bounding-box
/// diagonal.
pub const IMPORT_TOLERANCE_FRACTION: f64 = 1e-3;

/// Where an imported subpath gets corners ([`SvgImportOptions::corners`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ImportCorners {
    /// Corners where the tangent or the curvature jumps (the default):
    /// lines and arcs come in exact, free-form runs fitted between them.
    #[default]
    Auto,
    /// No corners: each subpath is one smooth curve, fitted whole.
    None,
}

/// How [`import_svg`] imports.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SvgImportOptions {
    /// The tolerance `ε` in canvas units (default: [`IMPORT_TOLERANCE_FRACTION`]
    /// of the diagonal of all the samples' bounding box).
    pub tolerance: Option<f64>,
    /// Where subpaths get corners.
    pub corners: ImportCorners,
}

/// What [`import_svg`] returns: the drawing, and one line for each thing
/// of the file it left out (say, "3 text elements not imported"), for
/// the command line's standard error and the editor's status bar.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SvgImport {
    /// The imported curves.
    pub drawing: Drawing,
    /// What was left out, one line each, no file name.
    pub notes: Vec<String>,
}

/// A subpath: its pieces and whether it closes.
struct Subpath {
    name: String,
    pieces: Vec<Piece>,
    closed: bool,
}

/// The root `viewBox` map (viewport = map · user) that usvg applies for
/// the root `<svg>` of `doc`, from its `viewBox` and `preserveAspectRatio`
/// and the viewport `size` of the parsed tree; identity without a valid
/// viewBox.
fn root_map(doc: &usvg::roxmltree::Document, size: usvg::Size) -> DAffine2 {
    use svgtypes::Align;
    let svg = doc.root_element();
    let Some(vb) = svg
        .attribute("viewBox")
        .and_then(|v| v.parse::<svgtypes::ViewBox>().ok())
        .filter(|vb| vb.w > 0.0 && vb.h > 0.0)
    else {
        return DAffine2::IDENTITY;
    };
    let aspect = svg
        .attribute("preserveAspectRatio")
        .and_then(|v| v.parse::<svgtypes::AspectRatio>().ok())
        .unwrap_or_default();
    let (w, h) = (f64::from(size.width()), f64::from(size.height()));
    let (sx, sy) = (w / vb.w, h / vb.h);
    let (sx, sy) = if aspect.align == Align::None {
        (sx, sy)
    } else {
        let s = if aspect.slice { sx.max(sy) } else { sx.min(sy) };
        (s, s)
    };
    // The share of the leftover width and height put before the viewBox.
    let (ax, ay) = match aspect.align {
        Align::None | Align::XMinYMin => (0.0, 0.0),
        Align::XMidYMin => (0.5, 0.0),
        Align::XMaxYMin => (1.0, 0.0),
        Align::XMinYMid => (0.0, 0.5),
        Align::XMidYMid => (0.5, 0.5),
        Align::XMaxYMid => (1.0, 0.5),
        Align::XMinYMax => (0.0, 1.0),
        Align::XMidYMax => (0.5, 1.0),
        Align::XMaxYMax => (1.0, 1.0),
    };
    let shift = DVec2::new(
        -vb.x * sx + (w - vb.w * sx) * ax,
        -vb.y * sy + (h - vb.h * sy) * ay,
    );
    DAffine2::from_scale_angle_translation(DVec2::new(sx, sy), 0.0, shift)
}

/// How many `<text>` elements of `doc` would be drawn: those outside
/// `defs`, `clipPath`, `mask`, `pattern`, `symbol` and `marker`, and not
/// under a `display="none"` attribute.
fn text_count(doc: &usvg::roxmltree::Document) -> usize {
    const NOT_DRAWN: [&str; 6] = ["defs", "clipPath", "mask", "pattern", "symbol", "marker"];
    doc.descendants()
        .filter(|n| n.is_element() && n.tag_name().name() == "text")
        .filter(|n| {
            n.ancestors().all(|a| {
                !(a.is_element()
                    && (NOT_DRAWN.contains(&a.tag_name().name())
                        || a.attribute("display") == Some("none")))
            })
        })
        .count()
}

/// The visible paths of `group`, each subpath mapped by `to_canvas` after
/// the path's absolute transform.
fn collect(group: &usvg::Group, to_canvas: DAffine2, out: &mut Vec<Subpath>) {
    for node in group.children() {
        match node {
            usvg::Node::Group(g) => collect(g, to_canvas, out),
            // usvg marks a path hidden for `visibility` hidden or collapse,
            // and for neither fill nor stroke; it drops `display: none`.
            usvg::Node::Path(p) if p.is_visible() => {
                let t = p.abs_transform();
                let map = to_canvas
                    * DAffine2::from_cols_array(
                        &[t.sx, t.ky, t.kx, t.sy, t.tx, t.ty].map(f64::from),
                    );
                let at = |q: usvg::tiny_skia_path::Point| {
                    map.transform_point2(DVec2::new(f64::from(q.x), f64::from(q.y)))
                };
                let mut current: Option<Subpath> = None;
                let mut start = DVec2::ZERO;
                let mut pen = DVec2::ZERO;
                let finish = |sp: Option<Subpath>, out: &mut Vec<Subpath>| {
                    if let Some(sp) = sp
                        && !sp.pieces.is_empty()
                    {
                        out.push(sp);
                    }
                };
                for seg in p.data().segments() {
                    use usvg::tiny_skia_path::PathSegment as S;
                    let piece = match seg {
                        S::MoveTo(q) => {
                            finish(current.take(), out);
                            start = at(q);
                            pen = start;
                            current = Some(Subpath {
                                name: p.id().to_owned(),
                                pieces: Vec::new(),
                                closed: false,
                            });
                            continue;
                        }
                        S::LineTo(q) => Piece::Line(pen, at(q)),
                        S::QuadTo(c, q) => {
                            let (c, q) = (at(c), at(q));
                            Piece::Cubic(
                                pen,
                                pen + (c - pen) * (2.0 / 3.0),
                                q + (c - q) * (2.0 / 3.0),
                                q,
                            )
                        }
                        S::CubicTo(c1, c2, q) => Piece::Cubic(pen, at(c1), at(c2), at(q)),
                        S::Close => {
                            if let Some(sp) = current.as_mut() {
                                if pen != start {
                                    sp.pieces.push(Piece::Line(pen, start));
                                }
                                sp.closed = true;
                            }
                            pen = start;
                            finish(current.take(), out);
                            continue;
                        }
                    };
                    pen = piece.end();
                    if piece.start() != piece.end()
                        && let Some(sp) = current.as_mut()
                    {
                        sp.pieces.push(piece);
                    }
                }
                finish(current.take(), out);
            }
            _ => {}
        }
    }
}

/// The one place the import calls the fit: MLR `m = 3` at `tol`.
fn fit_samples(samples: &[DVec2], closed: bool, tol: f64) -> Result<Fit, FitError> {
    fit(samples, FitOptions::new(Scheme::mlr(3), closed, tol))
}

/// Imports any SVG (see below), at `tolerance` (default:
/// [`IMPORT_TOLERANCE_FRACTION`] of the samples' diagonal), with corners
/// where the tangent or the curvature jumps. `source` names the file in
/// errors. This is [`import_svg`] with those options, without its notes.
///
/// # Errors
/// As [`import_svg`].
pub fn import_svg_str(
    text: &str,
    source: &str,
    tolerance: Option<f64>,
) -> Result<Drawing, LoadError> {
    let options = SvgImportOptions {
        tolerance,
        corners: ImportCorners::Auto,
    };
    import_svg(text, source, &options).map(|done| done.drawing)
}

/// Imports any SVG: each subpath of each visible shape becomes one curve
/// (MLR, `m = 3`) at the import tolerance `ε` ([`SvgImportOptions`]).
/// `source` names the file in errors.
///
/// # Reading
/// usvg parses the file and resolves what SVG can say about geometry:
/// transforms, `<use>`, styles, and the shapes (`circle`, `ellipse`, `rect`
/// with `rx`, `polygon`, `polyline`, `line`, and `path` with every command,
/// arcs as cubics of at most 90° each). Each path's pieces (lines,
/// quadratics, cubics, in f32 as usvg keeps them) are mapped by the path's
/// absolute transform, then back from the viewport to **user units**: the
/// inverse of the root map of the `viewBox` under `preserveAspectRatio`
/// (any alignment, `meet` or `slice`, or `none`, which scales x and y
/// apart; the viewBox may start anywhere), as usvg applies it to the
/// viewport size of its parsed tree. Then y is flipped: canvas `(x, −y)`,
/// one user unit one canvas unit.
///
/// Left out: shapes usvg hides (`visibility="hidden"` or `collapse`, and
/// shapes with neither fill nor stroke) or drops (`display="none"`), and
/// text, which this import does not turn into outlines; each `<text>` that
/// would be drawn (outside `defs`, clip paths, masks, patterns, symbols
/// and markers, not under `display="none"`) is counted, and the count is
/// one line of [`SvgImport::notes`]: "3 text elements not imported".
///
/// # What each piece becomes ([`ImportCorners::Auto`])
/// Each piece is recognised, within `ε/4`: a **line** (a cubic whose
/// control points are that close to its chord is one too); a **circular
/// arc** (a cubic whose ends lie on the circle through them with the end
/// tangents, its centre where the end normals meet, with 15 inner points
/// of the cubic at that radius and a turn below π: usvg's arcs and
/// circles); or **free-form**. Consecutive pieces on one line, or on one
/// circle (centres and radii within `ε/16`) turning one way, are merged;
/// consecutive free-form pieces are one run while the tangent turns at
/// most [`CORNER_ANGLE`] at their join. A closed subpath's last run is
/// merged into its first where they join so.
///
/// A circle-average scheme reproduces lines and circles: two pairs on a
/// line with its normal stay on the segment between them, and pairs on
/// one circle with radial normals stay on its shorter arc. So a line run
/// is **two pairs** with its normal (the tangent turned a quarter
/// counter-clockwise), an arc run its ends and points between them at
/// most 120° apart (one or two pairs past the start for a quarter or half
/// circle) with radial normals, the centre moved onto the perpendicular
/// bisector of the ends so that both are at one radius; each is exact. A
/// free-form run is fitted ([`crate::geom::fit`], open, its end points
/// kept exactly) from samples taken evenly in `t` so that the chords stay
/// within `ε/20` of the cubic (`M/(8n²) ≤ ε/20`, `M` the bound of
/// `|B''|`), at least 4 steps a piece.
///
/// Every join of two runs is a **corner** ([`crate::geom::Corner`]): the
/// pair there has the incoming run's normal, the corner the outgoing
/// one's. Where only the curvature jumps (a line into an arc) the two
/// normals are equal, and each piece is still exact. A closed subpath
/// starts at its first join; one run all round with no tangent jump (a
/// circle: three pairs, no corners; a smooth free-form loop, fitted
/// closed) has no corner.
///
/// # Fallback, and [`ImportCorners::None`]
/// Where a free-form run's fit misses `ε` (or refuses the run), that
/// subpath is instead cut at its tangent jumps above [`CORNER_ANGLE`]:
/// each run between them is an open curve fitted whole, named after the
/// shape with `-k` for the `k`-th run. With [`ImportCorners::None`] every
/// subpath is one smooth curve fitted whole (closed as the subpath). A
/// fitted run that misses `ε` becomes pairs sampled on its exact geometry
/// under M4Pt. Curves are named after the shape's `id`.
///
/// # Bad input
/// One error naming the file: text usvg cannot read as SVG (not XML, or
/// no `<svg>` root), and an SVG without any visible shape with two
/// distinct points (a path whose data turns to NaN is cut there by the
/// path parser, so `M 0 0 L NaN 1` has no shape).
///
/// # Errors
/// [`LoadProblem::Syntax`] for text usvg cannot read as SVG or a shape the
/// fit refuses, [`LoadProblem::NoShapes`] for an SVG without a shape.
pub fn import_svg(
    text: &str,
    source: &str,
    options: &SvgImportOptions,
) -> Result<SvgImport, LoadError> {
    let fail = |p: LoadProblem| LoadError::new(source, Location::FILE, p);
    let unreadable = |e: &dyn std::fmt::Display| {
        fail(LoadProblem::Syntax(format!(
            "not an SVG that can be read: {e}"
        )))
    };
    let doc = usvg::roxmltree::Document::parse_with_options(
        text,
        usvg::roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        },
    )
    .map_err(|e| unreadable(&e))?;
    let tree =
        usvg::Tree::from_xmltree(&doc, &usvg::Options::default()).map_err(|e| unreadable(&e))?;
    let root = root_map(&doc, tree.size());
    if !root.is_finite() || root.matrix2.determinant() == 0.0 {
        return Err(fail(LoadProblem::NoShapes));
    }
    let to_canvas = DAffine2::from_scale(DVec2::new(1.0, -1.0)) * root.inverse();
    let mut subpaths = Vec::new();
    collect(tree.root(), to_canvas, &mut subpaths);
    subpaths.retain(|sp| {
        sp.pieces
            .iter()
            .all(|p| p.start().is_finite() && p.end().is_finite())
    });
    if subpaths.is_empty() {
        return Err(fail(LoadProblem::NoShapes));
    }
    let (mut lo, mut hi) = (DVec2::INFINITY, DVec2::NEG_INFINITY);
    for p in subpaths.iter().flat_map(|sp| &sp.pieces) {
        let mut pts = vec![p.start()];
        p.sample_into(f64::INFINITY, &mut pts);
        for q in pts {
            lo = lo.min(q);
            hi = hi.max(q);
        }
    }
    let tol = options
        .tolerance
        .unwrap_or(IMPORT_TOLERANCE_FRACTION * (hi - lo).length());
    if !(tol.is_finite() && tol > 0.0) {
        return Err(fail(LoadProblem::NoShapes));
    }
    let gap = tol / 20.0;
    let mut drawing = Drawing::default();
    for sp in &subpaths {
        if options.corners == ImportCorners::Auto {
            let runs = exact::runs(sp, tol / 4.0, tol / 16.0);
            let mut fit_run = |samples: &[DVec2], closed: bool| -> Option<Vec<Pnp>> {
                fit_samples(samples, closed, tol)
                    .ok()
                    .filter(Fit::meets_tolerance)
                    .map(|f| f.pnps)
            };
            if let Some(curve) = exact::exact_curve(sp, &runs, gap, &mut fit_run) {
                drawing.curves.push(curve);
                continue;
            }
        }
        let pieces = fallback::cut_runs(sp, options.corners == ImportCorners::Auto);
        let count = pieces.len();
        for (k, (run, closed)) in pieces.into_iter().enumerate() {
            let samples = exact::samples_of(&run, closed, gap);
            let index = drawing.curves.len();
            let fitted = fit_samples(&samples, closed, tol).map_err(|e| {
                LoadError::new(
                    source,
                    Location::curve(index),
                    LoadProblem::Syntax(format!("shape {:?} cannot be fitted: {e}", sp.name)),
                )
            })?;
            let mut curve: Curve = if fitted.meets_tolerance() {
                Curve::new(closed, fitted.pnps)
            } else {
                fallback::sampled_curve(&run, closed, tol)
            };
            curve.name = if count > 1 {
                format!("{}-{}", sp.name, k + 1)
            } else {
                sp.name.clone()
            };
            drawing.curves.push(curve);
        }
    }
    let mut notes = Vec::new();
    match text_count(&doc) {
        0 => {}
        1 => notes.push("1 text element not imported".to_owned()),
        n => notes.push(format!("{n} text elements not imported")),
    }
    Ok(SvgImport { drawing, notes })
}
