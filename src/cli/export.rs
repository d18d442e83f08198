//! `pnp-sketch export`: each curve's outline in native primitives (arcs,
//! Béziers or the dense polyline), as geometry-only SVG or DXF for other
//! tools, within a tolerance of the limit curve, measured.

use std::io::Write;
use std::path::PathBuf;

use clap::ValueEnum;

use pnp_sketch::format;
use pnp_sketch::geom::Primitives;

use super::{AverageArg, NormalsArg, cli_levels, load_for, write_output};

/// The file formats of `export`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ExportTo {
    /// SVG paths (`A`, `C` or `L`), `(x, −y)`, one per curve with its name as id.
    Svg,
    /// DXF: `LWPOLYLINE` with bulges (arcs, polyline) or `SPLINE` of degree 3 (Béziers), y up.
    Dxf,
}

/// The primitives named on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PrimitivesArg {
    /// Biarcs on the edges of the coarsest refinement level within the tolerance, merged.
    Arcs,
    /// Cubic Béziers fitted within the tolerance (kurbo).
    Beziers,
    /// Every refined point, at each curve's levels (the dense output, for comparison).
    Polyline,
}

impl PrimitivesArg {
    fn primitives(self) -> Primitives {
        match self {
            Self::Arcs => Primitives::Arcs,
            Self::Beziers => Primitives::Beziers,
            Self::Polyline => Primitives::Polyline,
        }
    }
}

/// Arguments of `export`.
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// The drawing to export.
    pub file: PathBuf,
    /// The format to write.
    #[arg(long, value_enum)]
    pub to: ExportTo,
    /// What the paths are made of.
    #[arg(long, value_enum, default_value = "arcs")]
    pub primitives: PrimitivesArg,
    /// The largest distance allowed between a written path and its limit
    /// curve, in document units (default: 0.1% of the drawing's
    /// bounding-box diagonal). The distance is measured; the command fails
    /// when a path exceeds it.
    #[arg(long)]
    pub tolerance: Option<f64>,
    /// The refinement levels of `--primitives polyline` (default: each
    /// curve's levels from the file; "auto" there means 6).
    #[arg(long)]
    pub levels: Option<u32>,
    /// The initial normals of the curves whose file gives none (default:
    /// naive; fair: made fair for each curve's scheme, at --levels or the
    /// curve's levels); normals the file gives are kept.
    #[arg(long, value_enum, alias = "initial-normals")]
    pub normals: Option<NormalsArg>,
    /// The binary average of every curve drawn with MLR or M4Pt (default:
    /// each curve's own from the file, where absent the circle average).
    #[arg(long, value_enum)]
    pub average: Option<AverageArg>,
    /// Write here instead of to standard output (replaced atomically).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Runs `export`.
pub fn export(args: &ExportArgs) -> Result<(), String> {
    let source = args.file.display().to_string();
    let drawing = load_for(&args.file, args.normals, None, args.levels, args.average)?;
    let tol = match args.tolerance {
        Some(t) if t.is_finite() && t > 0.0 => t,
        Some(t) => return Err(format!("--tolerance must be a positive number, not {t}")),
        None => format::default_tolerance(&drawing).ok_or_else(|| {
            format!("{source}: the drawing has no extent to take a default tolerance from; give --tolerance")
        })?,
    };
    let primitives = args.primitives.primitives();
    let outlines = format::outline_drawing(&drawing, primitives, tol, |curve| {
        cli_levels(args.levels, curve.levels)
    })
    .map_err(|e| format!("{source}: {e}"))?;
    outlines.check().map_err(|e| format!("{source}: {e}"))?;
    let mut stderr = std::io::stderr().lock();
    for &ci in &outlines.left_out {
        let name = drawing.curves.get(ci).map_or("", |c| c.name.as_str());
        let _ = writeln!(
            stderr,
            "pnp-sketch: warning: {source}: {}: fewer than two pairs, left out",
            format::curve_label(ci, name)
        );
    }
    for c in &outlines.curves {
        let _ = writeln!(
            stderr,
            "pnp-sketch: {}: {} segments ({}), distance {:.3e} (tolerance {tol:.3e})",
            format::curve_label(c.index, &c.name),
            c.outline.segments.len(),
            primitives.name(),
            c.outline.distance
        );
    }
    let text = match args.to {
        ExportTo::Svg => format::outlines_to_svg(&outlines.curves, &drawing),
        ExportTo::Dxf => format::outlines_to_dxf(&outlines.curves),
    };
    write_output(args.output.as_deref(), text.as_bytes())
}
