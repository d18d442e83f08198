//! `pnp-sketch analyze`: the quality of each refined curve, as CSV (one row
//! per refined sample) or JSON (summary and per-level table per curve; the
//! summary ends with the smoothness verdict, `"smoothness": "G2"` and
//! `"smoothness_mean_rate"`, and each level row has `max_curvature_jump` and
//! `curvature_jump_rate`, see `geom::analysis::smoothness`).
//!
//! A curve with corners is refined as the chain of open pieces between
//! them (the JSON lists each curve's `"corners"`, their indices among the
//! refined samples; the CSV then has a `corner` column, `1` on their rows),
//! and its level table is measured piece by piece
//! (`analysis::analyze`): `max_normal_angle`, the paper's
//! bounds and `max_curvature_jump` take nothing across a corner, so `θ^j`
//! halves there as on a smooth curve.
//!
//! The measures are those of [`pnp_sketch::geom::analysis`].

use std::fmt::Write as _;
use std::path::PathBuf;

use serde_json::{Map, Value, json};

use pnp_sketch::format::write_f64;
use pnp_sketch::geom::analysis::{self, Analysis, Sampled};
use pnp_sketch::geom::{GeomError, Pnp, Scheme};

use super::{
    AverageArg, NormalsArg, OutputFormat, SchemeArg, cli_levels, forced_average, format_of,
    load_for, write_output,
};

/// The CSV header of `analyze`.
pub const ANALYZE_CSV_HEADER: &str = "curve,index,s,x,y,curvature,normal_deviation";

/// The column `analyze`'s CSV appends to [`ANALYZE_CSV_HEADER`] when a
/// curve has corners: `1` on a corner's row (where the curvature is empty,
/// as at an open end, since none is taken across a corner), empty elsewhere.
pub const ANALYZE_CSV_CORNER_COLUMN: &str = ",corner";

/// Arguments of `analyze`.
#[derive(Debug, clap::Args)]
pub struct AnalyzeArgs {
    /// The drawing to analyse (v1 JSON, `.obj`/`.txt`, or any `.svg`).
    pub file: PathBuf,
    /// The scheme, applied to every curve (default: each curve's own).
    #[arg(long, value_enum)]
    pub scheme: Option<SchemeArg>,
    /// The degree of MLR/LLR/Yang-LR (1 to 8), with --scheme mlr, llr or yang-lr.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=8))]
    pub m: Option<u32>,
    /// The binary average of MLR and M4Pt: of --scheme mlr or m4pt, else of
    /// every curve drawn with MLR or M4Pt (default: each curve's own from
    /// the file, where absent the circle average).
    #[arg(long, value_enum)]
    pub average: Option<AverageArg>,
    /// How many levels to refine by (default: each curve's levels from the
    /// file, as `refine` takes them; "auto" there means 6).
    #[arg(long)]
    pub levels: Option<u32>,
    /// The initial normals of the curves whose file gives none (default:
    /// naive; fair: made fair for the scheme analysed); normals the file
    /// gives are kept.
    #[arg(long, value_enum)]
    pub normals: Option<NormalsArg>,
    /// The output format (default: json if OUT ends in .json, csv otherwise).
    ///
    /// CSV columns: curve,index,s,x,y,curvature,normal_deviation; when a
    /// curve has corners, also corner (1 on a corner's row). The JSON lists
    /// each curve's "corners", their indices among the samples.
    #[arg(long, value_enum)]
    pub format: Option<OutputFormat>,
    /// Write here instead of to standard output (replaced atomically).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// The scheme `--scheme` and `--m` ask for, `None` for each curve's own.
fn scheme_of(args: &AnalyzeArgs) -> Result<Option<Scheme>, String> {
    match (args.scheme, args.m) {
        (None, None) => Ok(None),
        (None, Some(_)) => Err(format!(
            "--m needs --scheme ({})",
            pnp_sketch::geom::SchemeKind::with_degree_list()
        )),
        (Some(kind), m) => kind.0.with_m(m).map(Some).map_err(|e| format!("--{e}")),
    }
}

/// Runs `analyze`.
pub fn analyze(args: &AnalyzeArgs) -> Result<(), String> {
    let forced = forced_average(scheme_of(args)?, args.average)?;
    let source = args.file.display().to_string();
    let drawing = load_for(&args.file, args.normals, forced, args.levels, args.average)?;
    let kind = args
        .format
        .or_else(|| args.output.as_deref().map(format_of))
        .unwrap_or(OutputFormat::Csv);
    let source = source.as_str();
    let overflowed = |ci: usize, refined: &[Pnp]| {
        refined.iter().position(|q| !q.is_finite()).map(|i| {
            format!(
                "{source}: curve {ci}: refinement overflowed to a non-finite number at refined pair {i} (the coordinates are too large)"
            )
        })
    };
    let failed = |ci: usize| move |e: GeomError| format!("{source}: curve {ci}: {e}");
    let mut sampled = Vec::new();
    let mut analysed = Vec::new();
    for (ci, curve) in drawing.curves.iter().enumerate() {
        let scheme = forced.unwrap_or(curve.scheme);
        let levels = cli_levels(args.levels, curve.levels);
        // The CSV lists the samples only: it needs neither the level table
        // nor the summary.
        if kind == OutputFormat::Csv {
            let s = analysis::sample(curve.polygon(), scheme, levels).map_err(failed(ci))?;
            if let Some(e) = overflowed(ci, &s.refined) {
                return Err(e);
            }
            sampled.push(s);
        } else {
            let a = analysis::analyze(curve.polygon(), scheme, levels).map_err(failed(ci))?;
            if let Some(e) = overflowed(ci, &a.refined) {
                return Err(e);
            }
            analysed.push((scheme, levels, curve.closed, a));
        }
    }
    let text = match kind {
        OutputFormat::Csv => to_csv(&sampled),
        OutputFormat::Json => to_json(&analysed),
    };
    write_output(args.output.as_deref(), text.as_bytes())
}

/// The shortest decimal that reads back to `x`, written exactly as
/// `refine`'s CSV writes it; empty for a missing or non-finite value.
fn push_number(out: &mut String, x: Option<f64>) {
    if let Some(x) = x.filter(|x| x.is_finite()) {
        write_f64(out, x);
    }
}

fn to_csv(curves: &[Sampled]) -> String {
    let with_corners = curves.iter().any(|a| !a.corners.is_empty());
    let mut out = String::from(ANALYZE_CSV_HEADER);
    if with_corners {
        out.push_str(ANALYZE_CSV_CORNER_COLUMN);
    }
    out.push('\n');
    for (c, a) in curves.iter().enumerate() {
        let s = &a.samples;
        for (i, q) in a.refined.iter().enumerate() {
            // Writing to a `String` cannot fail.
            let _ = write!(out, "{c},{i},");
            push_number(&mut out, Some(s.s[i]));
            out.push(',');
            push_number(&mut out, Some(q.p.x));
            out.push(',');
            push_number(&mut out, Some(q.p.y));
            out.push(',');
            push_number(&mut out, s.curvature[i]);
            out.push(',');
            push_number(&mut out, s.normal_deviation[i]);
            if with_corners {
                out.push_str(if a.corners.binary_search(&i).is_ok() {
                    ",1"
                } else {
                    ","
                });
            }
            out.push('\n');
        }
    }
    out
}

/// The JSON of `analyze`: per curve its scheme, the levels it was refined
/// by, its closedness and its analysis.
fn to_json(curves: &[(Scheme, u32, bool, Analysis)]) -> String {
    let list: Vec<Value> = curves
        .iter()
        .enumerate()
        .map(|(c, (scheme, levels, closed, a))| {
            let mut o = Map::new();
            o.insert("curve".into(), c.into());
            o.insert("scheme".into(), scheme.name().into());
            o.insert(
                "m".into(),
                scheme.degree().map_or(Value::Null, |m| m.into()),
            );
            o.insert(
                "average".into(),
                scheme
                    .average()
                    .map_or(Value::Null, |a| a.info().name.into()),
            );
            o.insert("levels".into(), (*levels).into());
            o.insert("closed".into(), (*closed).into());
            // Where the corners are among the refined samples (none for a
            // smooth curve).
            o.insert("corners".into(), a.corners.clone().into());
            let mut summary = serde_json::to_value(a.summary).unwrap_or(Value::Null);
            if let Value::Object(fields) = &mut summary {
                // The verdict of the level table (`analysis::smoothness`).
                fields.insert(
                    "smoothness".into(),
                    a.smoothness
                        .map_or(Value::Null, |s| s.verdict.name().into()),
                );
                fields.insert(
                    "smoothness_mean_rate".into(),
                    a.smoothness
                        .and_then(|s| s.mean_rate)
                        .map_or(Value::Null, Value::from),
                );
            }
            o.insert("summary".into(), summary);
            o.insert(
                "levels_table".into(),
                serde_json::to_value(&a.levels).unwrap_or(Value::Null),
            );
            Value::Object(o)
        })
        .collect();
    let mut text =
        serde_json::to_string_pretty(&json!({ "curves": list })).unwrap_or_else(|_| "{}".into());
    text.push('\n');
    text
}
