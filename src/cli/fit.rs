//! `pnp-sketch fit`: the fewest pairs whose curve follows each curve of a
//! file, through [`pnp_sketch::geom::fit()`].
//!
//! Each curve's points are the target's samples (its normals are ignored).
//! The output is a v1 document with the fitted pairs, each curve keeping its
//! name, with `levels` the working depth the fit measured (and, with
//! `--corners auto`, the corners found in the v1 `corners` key). One line a
//! curve goes to standard error: the pair count, the distance, the noise
//! the fit found, and whether its work budget ran out; a curve that misses
//! the tolerance fails the command (exit 1) and nothing is written.

use std::io::Write as _;
use std::path::PathBuf;

use pnp_sketch::drawing::Levels;
use pnp_sketch::format;
use pnp_sketch::geom::{
    CorneredStroke, DVec2, FitOptions, MAX_M, StrokeOptions, fit, stroke_target,
};

use super::{
    AverageArg, SchemeArg, curves_with_average, forced_average, forced_scheme, load_importing,
    write_output,
};

/// The default tolerance, as a fraction of the target's bounding-box
/// diagonal: 0.1 %.
pub const DEFAULT_TOLERANCE_FRACTION: f64 = 1e-3;

/// The smoothing passes of `--corners auto`'s stroke pipeline: the Stroke
/// tool's.
const STROKE_PASSES: usize = 4;

/// Where `fit` puts corners.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum CornersArg {
    /// None: each curve is one smooth curve.
    #[default]
    None,
    /// Where the curve turns sharply, found as the Stroke tool finds them.
    Auto,
}

/// Arguments of `fit` (the contract of the tolerance and the noise is in
/// the command's long help).
#[derive(Debug, clap::Args)]
pub struct FitArgs {
    /// The target: any file the loaders read (v1 JSON, `.obj`/`.txt` with
    /// `v x y` or bare `x y` lines, CSV `x,y` rows with or without a
    /// header, `.svg` from pnp-sketch); each curve's points are the samples.
    pub target: PathBuf,
    /// The largest two-sided distance between each fitted curve and its
    /// target, in the target's units (default: 0.1 % of the diagonal of the
    /// bounding box of all the target's points). The fit estimates each
    /// target's noise (the spread of its samples across a local quadratic
    /// through their neighbours) and smooths it out at this scale first:
    /// the tolerance is then the distance to the target so smoothed (the
    /// target itself when it has no noise), and no pair is spent on the
    /// noise. The line each curve gets on standard error says the pairs,
    /// that distance, the noise found (a standard deviation in the target's
    /// units), the corners with --corners auto, and "work budget reached"
    /// when the fit stopped at its work budget with its best fit so far.
    #[arg(long)]
    pub tolerance: Option<f64>,
    /// The scheme to fit for (default: each curve's own from the file; MLR
    /// m=3 for bare text).
    #[arg(long, value_enum)]
    pub scheme: Option<SchemeArg>,
    /// The degree of MLR/LLR/Yang-LR (1 to 8), with --scheme mlr, llr or yang-lr.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_M)))]
    pub m: Option<u32>,
    /// The binary average of MLR and M4Pt to fit for: of --scheme mlr or
    /// m4pt, else of each curve's own MLR or M4Pt (default: the file's,
    /// where absent the circle average).
    #[arg(long, value_enum)]
    pub average: Option<AverageArg>,
    /// Fit every curve as closed (default: as the file says; bare text is
    /// open unless its last point repeats its first).
    #[arg(long, conflicts_with = "open")]
    pub closed: bool,
    /// Fit every curve as open.
    #[arg(long)]
    pub open: bool,
    /// Corners: none (one smooth curve a target) or auto (the sharp turns,
    /// found as the Stroke tool finds them on the target resampled at the
    /// tolerance, with the pieces between them smoothed and fitted on
    /// their own; written in the v1 `corners` key). Default: none. An SVG
    /// target is imported with corners at its tangent and curvature jumps
    /// unless `--corners none` is given.
    #[arg(long, value_enum)]
    pub corners: Option<CornersArg>,
    /// Write the v1 JSON here instead of to standard output (replaced
    /// atomically).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// `x` with `digits` significant digits, trailing zeros trimmed, rounded
/// up when `up` (so that a printed distance is never below the true one).
fn significant(x: f64, digits: i32, up: bool) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let exponent = x.abs().log10().floor() as i32;
    let decimals = (digits - 1 - exponent).max(0);
    let scale = 10f64.powi(decimals);
    let rounded = if up {
        (x * scale).ceil() / scale
    } else {
        (x * scale).round() / scale
    };
    let text = format!("{rounded:.prec$}", prec = decimals as usize);
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    }
}

/// Runs `fit`.
pub fn fit_cmd(args: &FitArgs) -> Result<(), String> {
    let forced = forced_average(
        forced_scheme(args.scheme, args.m, "--scheme", "--m")?,
        args.average,
    )?;
    let source = args.target.display().to_string();
    if let Some(t) = args.tolerance
        && !(t.is_finite() && t > 0.0)
    {
        return Err(format!(
            "--tolerance must be a positive finite number, not {t}"
        ));
    }
    // An SVG target is imported first: the `--corners` choice reaches the
    // import here (`none` → `ImportCorners::None`; `auto` and no choice
    // keep the import's default, corners at tangent and curvature jumps).
    // Points only: a target needs no normals, so repeated points and a pen
    // going back over its path are not refused.
    let import = format::SvgImportOptions {
        corners: match args.corners {
            Some(CornersArg::None) => format::ImportCorners::None,
            Some(CornersArg::Auto) | None => format::ImportCorners::Auto,
        },
        ..format::SvgImportOptions::default()
    };
    let mut drawing = load_importing(&args.target, format::MissingNormals::PointsOnly, &import)?;
    if let (None, Some(AverageArg(average))) = (forced, args.average) {
        curves_with_average(&mut drawing, average, &source)?;
    }
    let tolerance = match args.tolerance {
        Some(t) => t,
        None => {
            let diagonal = drawing
                .bounds()
                .map_or(0.0, |(lo, hi): (DVec2, DVec2)| (hi - lo).length());
            if !(diagonal.is_finite() && diagonal > 0.0) {
                return Err(format!(
                    "{source}: all the points lie on one point, so there is no size to take a default tolerance from (give --tolerance)"
                ));
            }
            DEFAULT_TOLERANCE_FRACTION * diagonal
        }
    };
    let mut lines = Vec::with_capacity(drawing.curves.len());
    for (ci, curve) in drawing.curves.iter_mut().enumerate() {
        let scheme = forced.unwrap_or(curve.scheme);
        let closed = if args.closed {
            true
        } else if args.open {
            false
        } else {
            curve.closed
        };
        let samples: Vec<DVec2> = curve.pnps.iter().map(|q| q.p).collect();
        let corners_arg = args.corners.unwrap_or(CornersArg::None);
        let (target, closed, corner_samples, noise) = match corners_arg {
            CornersArg::None => (samples.clone(), closed, Vec::new(), None),
            CornersArg::Auto => {
                let done = corner_target(&samples, closed, tolerance)
                    .map_err(|e| format!("{source}: curve {ci}: {e}"))?;
                // The noise is the stroke's as drawn: the pipeline's
                // smoothing took most of it out of the samples, so an
                // estimate from them would read the wobble left over as
                // shape and spend pairs on it.
                let noise = Some(done.noise);
                (
                    done.samples.points,
                    done.samples.closed,
                    done.corners,
                    noise,
                )
            }
        };
        let done = fit(
            &target,
            FitOptions {
                noise,
                ..FitOptions::new(scheme, closed, tolerance).with_corners(&corner_samples)
            },
        )
        .map_err(|e| format!("{source}: curve {ci}: {e}"))?;
        let corners = match corners_arg {
            CornersArg::None => String::new(),
            CornersArg::Auto => format!(", {} corners", done.corners.len()),
        };
        let budget = if done.budget_reached {
            ", work budget reached (best fit so far)"
        } else {
            ""
        };
        let line = format!(
            "curve {ci}: {} samples -> {} pairs, distance {} (tolerance {}), noise {}{corners}{budget}",
            samples.len(),
            done.pnps.len(),
            significant(done.distance, 2, true),
            significant(tolerance, 4, false),
            significant(done.noise, 2, false),
        );
        if !done.meets_tolerance() {
            return Err(format!(
                "{source}: {line}: the tolerance is not met (try a larger --tolerance)"
            ));
        }
        lines.push(line);
        curve.pnps = done.pnps;
        curve.closed = done.closed;
        curve.corners = done.corners;
        curve.scheme = scheme;
        curve.levels = Levels::Fixed(done.levels);
    }
    let text = format::to_json_string(&drawing);
    write_output(args.output.as_deref(), text.as_bytes())?;
    let mut err = std::io::stderr().lock();
    for line in lines {
        // If even stderr is gone there is no one left to tell.
        let _ = writeln!(err, "{line}");
    }
    Ok(())
}

/// The target of `--corners auto`: `samples` through the Stroke tool's
/// pipeline ([`stroke_target`]: resampled at `tolerance`,
/// its turns sharper than
/// [`SHARP_TURN_DEGREES`](pnp_sketch::geom::SHARP_TURN_DEGREES) found, each piece
/// between them smoothed): its samples, whether it is closed, its corner
/// samples and the stroke's noise as drawn.
fn corner_target(
    samples: &[DVec2],
    closed: bool,
    tolerance: f64,
) -> Result<CorneredStroke, String> {
    let mut stroke = samples.to_vec();
    if closed && let Some(&first) = samples.first() {
        // The stroke ends where it started, so the pipeline closes it.
        stroke.push(first);
    }
    let options = StrokeOptions {
        step: tolerance,
        passes: STROKE_PASSES,
        tolerance,
        // Open: only ends that meet exactly close it; closed: it ends at
        // its start.
        close_distance: if closed { tolerance } else { f64::MIN_POSITIVE },
    };
    stroke_target(&stroke, options).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::significant;

    #[test]
    fn significant_digits_round_up_for_distances() {
        assert_eq!(significant(0.003_123, 2, true), "0.0032");
        assert_eq!(significant(0.003_1, 2, true), "0.0031");
        assert_eq!(significant(0.005, 4, false), "0.005");
        assert_eq!(significant(12.345_6, 4, false), "12.35");
        assert_eq!(significant(1234.5, 2, true), "1235");
        assert_eq!(significant(0.0, 2, true), "0");
    }
}
