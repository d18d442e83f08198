//! The command line: `pnp-sketch [FILE]` opens the editor, `pnp-sketch refine`,
//! `pnp-sketch analyze` and `pnp-sketch render` work headless.
//!
//! Every failure is one line on standard error naming the file (and the curve
//! and index where they apply), with exit status 1; usage errors exit with 2.
//! A command whose standard output is closed before it has written everything
//! (`pnp-sketch refine … | head`) stops quietly, as Unix tools do, with the
//! status a shell shows for a tool that `SIGPIPE` ended
//! ([`STDOUT_CLOSED_STATUS`]).

mod analyze;
mod export;
mod fit;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::{Parser, Subcommand, ValueEnum};

use pnp_sketch::drawing::{Drawing, Levels};
use pnp_sketch::format;
use pnp_sketch::geom::{self, Average, MAX_M, NormalsMethod, Scheme, SchemeKind, SchemeParamError};
use pnp_sketch::render::{self, Comparison, Layers, RenderOptions, Size};

/// The depth `refine` and `analyze` use for a curve whose file says
/// `"levels": "auto"` when no `--levels` is given (the editor's Auto follows the zoom, which a
/// headless command has not got).
pub const AUTO_LEVELS: u32 = 6;

/// The exit status of a command whose standard output was closed early:
/// 128 + 13 (`SIGPIPE`), what a shell reports for `cat` or `seq` in
/// `… | head`. (Rust ignores `SIGPIPE`, so the write fails with
/// `BrokenPipe` instead of ending the process; safe code cannot restore the
/// signal's default.)
pub const STDOUT_CLOSED_STATUS: u8 = 141;

/// Set when a write to standard output found it closed by the reader
/// ([`write_output`]): the process then stops quietly with
/// [`STDOUT_CLOSED_STATUS`]. Standard output is one per process, and so is
/// this flag.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Sketch 2D curves from point-normal pairs (Lipovetsky & Dyn's circle-average
/// subdivision schemes).
#[derive(Debug, Parser)]
#[command(name = "pnp-sketch", version, args_conflicts_with_subcommands = true)]
pub struct Cli {
    /// A drawing to open in the editor (file format v1 JSON, OBJ-style
    /// `.obj`/`.txt`, or an SVG: one exported by pnp-sketch, or any other,
    /// whose shapes are imported as fitted curves).
    pub file: Option<PathBuf>,
    /// A headless command; without one the editor starts.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The headless commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Refine every curve of FILE and write the refined pairs as CSV or JSON.
    Refine(RefineArgs),
    /// Analyse every refined curve of FILE: curvature and normal deviation per
    /// sample (CSV), or a summary and a per-level table with the paper's
    /// bounds per curve (JSON).
    Analyze(analyze::AnalyzeArgs),
    /// Render FILE to a PNG, SVG or PDF picture, as the editor's export does.
    Render(RenderArgs),
    /// Export each curve of FILE for other tools: SVG or DXF paths of arcs,
    /// cubic Béziers or the dense polyline, within a tolerance of the limit
    /// curve (measured; segment count and distance on standard error).
    Export(export::ExportArgs),
    /// Print FILE's share link: `#d=` and the drawing's v1 JSON, zlib
    /// compressed, in base64url. Appended to the web editor's address it
    /// opens the drawing there; every FILE argument, the editor's included,
    /// accepts such a link (or a whole URL ending in one) instead of a path.
    Link(LinkArgs),
    /// Fit the fewest point-normal pairs whose curve stays within a
    /// tolerance of each curve of TARGET (its points are the samples), and
    /// write them as v1 JSON.
    Fit(fit::FitArgs),
    /// Test helper: load the SOURCES and save them to FILE in turn,
    /// atomically, again and again, until killed (or COUNT saves).
    #[command(hide = true)]
    SaveLoop {
        /// The file to overwrite.
        file: PathBuf,
        /// The drawings to save in turn.
        #[arg(required = true)]
        sources: Vec<PathBuf>,
        /// Stop after this many saves (default: never).
        #[arg(long)]
        count: Option<u64>,
    },
}

/// A scheme named on the command line: every [`SchemeKind`], each listed in
/// `--help` with its one-line summary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SchemeArg(pub SchemeKind);

impl ValueEnum for SchemeArg {
    fn value_variants<'a>() -> &'a [Self] {
        static ALL: std::sync::LazyLock<Vec<SchemeArg>> =
            std::sync::LazyLock::new(|| SchemeKind::ALL.into_iter().map(SchemeArg).collect());
        &ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let info = self.0.info();
        Some(clap::builder::PossibleValue::new(info.name).help(info.summary))
    }
}

/// An average named on the command line (`--average`): every
/// [`Average`], each listed in `--help` with its summary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AverageArg(pub Average);

impl ValueEnum for AverageArg {
    fn value_variants<'a>() -> &'a [Self] {
        static ALL: std::sync::LazyLock<Vec<AverageArg>> =
            std::sync::LazyLock::new(|| Average::ALL.into_iter().map(AverageArg).collect());
        &ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let info = self.0.info();
        Some(clap::builder::PossibleValue::new(info.name).help(info.summary))
    }
}

/// `--average` on the scheme `--scheme` forces: that scheme with it, an
/// error for a scheme built from no average; `None` (no `--scheme`) stays.
fn forced_average(
    forced: Option<Scheme>,
    average: Option<AverageArg>,
) -> Result<Option<Scheme>, String> {
    match (forced, average) {
        (Some(scheme), Some(AverageArg(average))) => {
            if scheme.info().averages {
                Ok(Some(scheme.with_average(average)))
            } else {
                Err(format!(
                    "--average applies only to --scheme {}, not {}",
                    Average::schemes_list(),
                    scheme.name()
                ))
            }
        }
        _ => Ok(forced),
    }
}

/// `--average` without `--scheme`: each curve of `drawing` whose own scheme
/// is built from an average (MLR, M4Pt) gets `average`; the others keep
/// theirs. A drawing with no such curve is an error naming `source`.
fn curves_with_average(
    drawing: &mut Drawing,
    average: Average,
    source: &dyn std::fmt::Display,
) -> Result<(), String> {
    let mut any = false;
    for curve in &mut drawing.curves {
        if curve.scheme.info().averages {
            curve.scheme = curve.scheme.with_average(average);
            any = true;
        }
    }
    if any || drawing.curves.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{source}: --average applies only to {}, and no curve uses them (give --scheme)",
            Average::schemes_list()
        ))
    }
}

/// The normals named on the command line (`--normals`): every
/// [`NormalsMethod`], each listed in `--help` with its summary, and `fair`.
///
/// `fair` needs the scheme, which a [`NormalsMethod`] does not know, so it
/// is no method of its own: the curves are loaded with the naive normals,
/// then each curve whose normals are exactly its naive ones (so every curve
/// whose file gives none) gets [`geom::fair_normals`] for the scheme and
/// levels it is refined with (`--scheme`/`--m` and `--levels` where the
/// command takes them, else the curve's own; "auto" levels mean 6). A file
/// that gives the naive normals themselves is treated as giving none.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NormalsArg {
    /// Initial normals by a method that needs only the points.
    Initial(NormalsMethod),
    /// Fair normals for the curve's scheme.
    Fair,
}

/// The one line `--help` says of `fair`.
const FAIR_SUMMARY: &str = "the naive normals made fair for the curve's scheme: the least curvature spread, no new crossing, at most 1.25x as far from the polygon";

impl ValueEnum for NormalsArg {
    fn value_variants<'a>() -> &'a [Self] {
        static ALL: std::sync::LazyLock<Vec<NormalsArg>> = std::sync::LazyLock::new(|| {
            NormalsMethod::ALL
                .into_iter()
                .map(NormalsArg::Initial)
                .chain([NormalsArg::Fair])
                .collect()
        });
        &ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(match self {
            Self::Initial(m) => clap::builder::PossibleValue::new(m.name()).help(m.summary()),
            Self::Fair => clap::builder::PossibleValue::new("fair").help(FAIR_SUMMARY),
        })
    }
}

/// The scheme a scheme flag and its degree flag ask for (`flag` and
/// `m_flag` name them in messages: `--scheme` and `--m`, or `--compare` and
/// `--compare-m`), `None` when neither is given.
fn forced_scheme(
    kind: Option<SchemeArg>,
    m: Option<u32>,
    flag: &str,
    m_flag: &str,
) -> Result<Option<Scheme>, String> {
    match (kind, m) {
        (None, None) => Ok(None),
        (None, Some(_)) => Err(format!(
            "{m_flag} needs {flag} ({})",
            SchemeKind::with_degree_list()
        )),
        (Some(kind), m) => kind.0.with_m(m).map(Some).map_err(|e| match e {
            SchemeParamError::TakesNoM { scheme } => format!(
                "{m_flag} applies only to {}, not {scheme}",
                SchemeKind::with_degree_list()
            ),
            SchemeParamError::MOutOfRange { low, high, .. } => {
                format!("{m_flag} must be an integer from {low} to {high}")
            }
        }),
    }
}

/// The output formats of `refine` and `analyze`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OutputFormat {
    /// One row per refined pair (the columns are above).
    Csv,
    /// `refine`: a file format v1 document holding the refined polygons;
    /// `analyze`: each curve's summary and level table.
    Json,
}

/// Arguments of `refine`.
#[derive(Debug, clap::Args)]
pub struct RefineArgs {
    /// The drawing to refine (v1 JSON, `.obj`/`.txt`, or any `.svg`).
    pub file: PathBuf,
    /// The scheme, applied to every curve (default: each curve's own scheme
    /// and m from the file).
    #[arg(long, value_enum)]
    pub scheme: Option<SchemeArg>,
    /// The degree of MLR/LLR/Yang-LR (1 to 8), with --scheme mlr, llr or yang-lr.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_M)))]
    pub m: Option<u32>,
    /// The binary average of MLR and M4Pt: of --scheme mlr or m4pt, else of
    /// every curve drawn with MLR or M4Pt (default: each curve's own from
    /// the file, where absent the circle average).
    #[arg(long, value_enum)]
    pub average: Option<AverageArg>,
    /// How many levels to refine by (default: each curve's levels from the
    /// file; "auto" there means 6).
    #[arg(long)]
    pub levels: Option<u32>,
    /// The initial normals of the curves whose file gives none (default:
    /// naive; fair: made fair for the scheme refined with); normals the file
    /// gives are kept.
    #[arg(long, value_enum, alias = "initial-normals")]
    pub normals: Option<NormalsArg>,
    /// The output format (default: json if OUT ends in .json, csv otherwise).
    ///
    /// CSV columns: curve,index,x,y,nx,ny; when a curve has corners, also
    /// out_nx,out_ny, each corner's outgoing normal on its row (empty
    /// elsewhere).
    #[arg(long, value_enum)]
    pub format: Option<OutputFormat>,
    /// Write here instead of to standard output (replaced atomically).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Arguments of `link`.
#[derive(Debug, clap::Args)]
pub struct LinkArgs {
    /// The drawing to share (v1 JSON, `.obj`/`.txt`, any `.svg`, or a link).
    pub file: PathBuf,
    /// Print this address (the web editor's, say
    /// `http://127.0.0.1:8000/`) before the fragment.
    #[arg(long, value_name = "URL", default_value = "")]
    pub base: String,
}

/// Arguments of `render`.
#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    /// The drawing to render.
    pub file: PathBuf,
    /// The picture to write: `.png`, `.svg` or `.pdf` (vector, the curves
    /// as arcs).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Width in pixels (with only one of width and height, the other follows
    /// the drawing's aspect ratio; with neither, 800 wide).
    #[arg(long)]
    pub width: Option<u32>,
    /// Height in pixels.
    #[arg(long)]
    pub height: Option<u32>,
    /// Pixels per canvas unit (instead of --width/--height).
    #[arg(long, conflicts_with_all = ["width", "height"])]
    pub scale: Option<f64>,
    /// Also draw the comparison curve of each curve (dashed): its linear
    /// twin, whatever comparison scheme the file gives the curve.
    // `--linear`, the flag's name before the rename, stays a hidden alias so
    // that old scripts still run.
    #[arg(long, alias = "linear", conflicts_with = "compare")]
    pub comparison: bool,
    /// Also draw each curve refined by this scheme (dashed), at the curve's
    /// levels.
    #[arg(long, value_enum)]
    pub compare: Option<SchemeArg>,
    /// The degree of --compare mlr, llr or yang-lr (1 to 8).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_M)))]
    pub compare_m: Option<u32>,
    /// The binary average of every curve drawn with MLR or M4Pt (default:
    /// each curve's own from the file, where absent the circle average).
    /// The --compare scheme keeps the circle average unless
    /// --compare-average is given.
    #[arg(long, value_enum)]
    pub average: Option<AverageArg>,
    /// The binary average of --compare mlr or m4pt.
    #[arg(long, value_enum, requires = "compare")]
    pub compare_average: Option<AverageArg>,
    /// The initial normals of the curves whose file gives none (default:
    /// naive; fair: made fair for each curve's scheme and levels); normals
    /// the file gives are kept. (`--normals` here draws the control normals.)
    #[arg(long, value_enum, value_name = "METHOD")]
    pub initial_normals: Option<NormalsArg>,
    /// Also draw the control normals.
    #[arg(long)]
    pub normals: bool,
    /// Also draw the normals of the refined curve.
    #[arg(long)]
    pub refined_normals: bool,
    /// Leave out the modified curves.
    #[arg(long)]
    pub no_curve: bool,
    /// Leave out the control polygons and points.
    #[arg(long)]
    pub no_polygon: bool,
    /// Transparent background instead of white.
    #[arg(long)]
    pub transparent: bool,
    /// Turn antialiasing off.
    #[arg(long)]
    pub no_antialias: bool,
    /// Leave out the drawing's background image.
    #[arg(long)]
    pub no_background: bool,
    /// Also draw curvature combs (of the dashed curve too, with --comparison
    /// or --compare).
    #[arg(long)]
    pub comb: bool,
}

impl RenderArgs {
    /// The render options these arguments ask for.
    ///
    /// # Errors
    /// A `--compare-m` that does not fit `--compare`, or is given without it.
    pub fn options(&self) -> Result<RenderOptions, String> {
        let compare = forced_average(
            forced_scheme(self.compare, self.compare_m, "--compare", "--compare-m")?,
            self.compare_average,
        )
        .map_err(|e| {
            e.replace("--average", "--compare-average")
                .replace("--scheme", "--compare")
        })?;
        Ok(RenderOptions {
            size: match self.scale {
                Some(s) => Size::Scale(s),
                None => Size::from_dimensions(self.width, self.height),
            },
            transparent: self.transparent,
            antialias: !self.no_antialias,
            comparison: compare.map_or(Comparison::Twin, Comparison::Scheme),
            layers: Layers {
                modified: !self.no_curve,
                comparison: self.comparison || compare.is_some(),
                control_polygon: !self.no_polygon,
                control_normals: self.normals,
                refined_normals: self.refined_normals,
                background: !self.no_background,
                comb: self.comb,
            },
            ..RenderOptions::default()
        })
    }
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> ExitCode {
    let result = match cli.command {
        Some(Command::Refine(args)) => refine(&args),
        Some(Command::Analyze(args)) => analyze::analyze(&args),
        Some(Command::Render(args)) => render_cmd(&args),
        Some(Command::Export(args)) => export::export(&args),
        Some(Command::Fit(args)) => fit::fit_cmd(&args),
        Some(Command::Link(args)) => link_cmd(&args),
        Some(Command::SaveLoop {
            file,
            sources,
            count,
        }) => save_loop(&file, &sources, count),
        None => return crate::start_editor(cli.file),
    };
    match result {
        Ok(()) if STDOUT_CLOSED.load(Ordering::Relaxed) => ExitCode::from(STDOUT_CLOSED_STATUS),
        Ok(()) => ExitCode::SUCCESS,
        Err(line) => {
            // If even stderr is gone there is no one left to tell.
            let _ = writeln!(std::io::stderr(), "pnp-sketch: {line}");
            ExitCode::FAILURE
        }
    }
}

/// The drawing at `path`; one without any point is an error, so that
/// `refine` and `render` never succeed with an empty result.
/// A `path` that is a share link (`#d=…`, or a URL holding one, see
/// [`format::is_link`]) is decoded instead of read.
fn load(path: &Path, normals: Option<NormalsArg>) -> Result<Drawing, String> {
    load_for(path, normals, None, None, None)
}

/// [`load`], with `--average` given to each curve's own scheme when no
/// scheme is `forced` (see [`curves_with_average`]; a forced scheme has it
/// already, from [`forced_average`]), and `--normals fair` made for the
/// scheme `forced` (else each curve's own) at the levels `levels` (else
/// each curve's own): see [`NormalsArg`].
fn load_for(
    path: &Path,
    normals: Option<NormalsArg>,
    forced: Option<Scheme>,
    levels: Option<u32>,
    average: Option<AverageArg>,
) -> Result<Drawing, String> {
    let missing = match normals {
        Some(NormalsArg::Initial(m)) => m,
        Some(NormalsArg::Fair) | None => NormalsMethod::Naive,
    };
    let mut drawing = load_importing(path, missing.into(), &format::SvgImportOptions::default())?;
    if let (None, Some(AverageArg(average))) = (forced, average) {
        curves_with_average(&mut drawing, average, &path.display())?;
    }
    if normals == Some(NormalsArg::Fair) {
        let source = path.display();
        for (ci, curve) in drawing.curves.iter_mut().enumerate() {
            let points: Vec<geom::DVec2> = curve.pnps.iter().map(|q| q.p).collect();
            let at: Vec<usize> = curve.corners.iter().map(|c| c.index).collect();
            let naive = geom::naive_normals(&points, curve.closed, &at)
                .map_err(|e| format!("{source}: curve {ci}: {e}"))?
                .0;
            if !curve.pnps.iter().zip(&naive).all(|(q, n)| q.n == *n) {
                continue;
            }
            let scheme = forced.unwrap_or(curve.scheme);
            let options = geom::FairOptions::new(scheme, cli_levels(levels, curve.levels));
            let fair = geom::fair_normals(curve.polygon(), &options)
                .map_err(|e| format!("{source}: curve {ci}: fair normals: {e}"))?;
            for (q, n) in curve.pnps.iter_mut().zip(fair.normals) {
                q.n = n;
            }
        }
    }
    Ok(drawing)
}

/// [`load`], importing an SVG that is not ours with `import`; what the
/// import left out (say, "3 text elements not imported") goes to standard
/// error as a warning naming the file.
fn load_importing(
    path: &Path,
    missing: format::MissingNormals,
    import: &format::SvgImportOptions,
) -> Result<Drawing, String> {
    if let Some(text) = path.to_str().filter(|t| format::is_link(t)) {
        let drawing = format::drawing_from_link_using(text, missing).map_err(|e| e.to_string())?;
        if drawing.curves.iter().all(|c| c.pnps.is_empty()) {
            return Err("link: the drawing has no points".to_owned());
        }
        return Ok(drawing);
    }
    let (drawing, notes) =
        format::load_path_with_points_noted(path, missing, import).map_err(|e| e.to_string())?;
    for note in notes {
        // If even stderr is gone there is no one left to tell.
        let _ = writeln!(
            std::io::stderr(),
            "pnp-sketch: warning: {}: {note}",
            path.display()
        );
    }
    Ok(drawing)
}

/// `link`: prints FILE's share link, after `--base`.
fn link_cmd(args: &LinkArgs) -> Result<(), String> {
    let drawing = load(&args.file, None)?;
    let link =
        format::drawing_to_link(&drawing).map_err(|e| format!("{}: {e}", args.file.display()))?;
    write_output(None, format!("{}{link}\n", args.base).as_bytes())
}

/// The levels `refine` and `analyze` use for a curve whose file says
/// `levels`: `--levels` when given, else the file's fixed number, else
/// [`AUTO_LEVELS`].
fn cli_levels(given: Option<u32>, file: Levels) -> u32 {
    match (given, file) {
        (Some(levels), _) | (None, Levels::Fixed(levels)) => levels,
        (None, Levels::Auto) => AUTO_LEVELS,
    }
}

fn refine(args: &RefineArgs) -> Result<(), String> {
    let forced = forced_average(
        forced_scheme(args.scheme, args.m, "--scheme", "--m")?,
        args.average,
    )?;
    let source = args.file.display().to_string();
    let mut drawing = load_for(&args.file, args.normals, forced, args.levels, args.average)?;
    for (ci, curve) in drawing.curves.iter_mut().enumerate() {
        let scheme = forced.unwrap_or(curve.scheme);
        let levels = cli_levels(args.levels, curve.levels);
        // Through the curve's corners: the chain of pieces between them.
        let chain = geom::refine(curve.polygon(), scheme, levels)
            .map_err(|e| format!("{source}: curve {ci}: {e}"))?;
        let refined = chain.pnps;
        if let Some(i) = refined.iter().position(|q| !q.is_finite()) {
            return Err(format!(
                "{source}: curve {ci}: refinement overflowed to a non-finite number at refined pair {i} (the coordinates are too large)"
            ));
        }
        curve.pnps = refined;
        // The refined corners, at their places in the refined polygon.
        curve.corners = chain
            .corners
            .iter()
            .map(|c| geom::Corner {
                index: c.index,
                out: c.out,
            })
            .collect();
        // The output is the refined polygon itself: an editor should show it
        // as it is, and the file records how it was made.
        curve.levels = Levels::Fixed(0);
        let mut how = serde_json::Map::new();
        how.insert("scheme".into(), scheme.name().into());
        if let Some(m) = scheme.degree() {
            how.insert("m".into(), m.into());
        }
        if let Some(average) = scheme.average() {
            how.insert("average".into(), average.info().name.into());
        }
        how.insert("levels".into(), levels.into());
        curve.extra.insert("refined_by".into(), how.into());
    }
    let kind = args
        .format
        .or_else(|| args.output.as_deref().map(format_of))
        .unwrap_or(OutputFormat::Csv);
    let text = match kind {
        OutputFormat::Csv => format::to_csv_string(&drawing),
        OutputFormat::Json => format::to_json_string(&drawing),
    };
    write_output(args.output.as_deref(), text.as_bytes())
}

/// `json` for a `.json` path, `csv` otherwise.
fn format_of(path: &Path) -> OutputFormat {
    let json = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    if json {
        OutputFormat::Json
    } else {
        OutputFormat::Csv
    }
}

/// Writes `bytes` to `path` atomically, or to standard output. A reader
/// that closes standard output early (`| head`) has taken all it wants: that
/// is no error to report, only [`STDOUT_CLOSED`] to set.
fn write_output(path: Option<&Path>, bytes: &[u8]) -> Result<(), String> {
    match path {
        Some(path) => format::write_atomic(path, bytes).map_err(|e| e.to_string()),
        None => {
            let mut out = std::io::stdout().lock();
            match out.write_all(bytes).and_then(|()| out.flush()) {
                Ok(()) => Ok(()),
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
                    STDOUT_CLOSED.store(true, Ordering::Relaxed);
                    Ok(())
                }
                Err(e) => Err(format!("standard output: {e}")),
            }
        }
    }
}

fn render_cmd(args: &RenderArgs) -> Result<(), String> {
    let mut options = args.options()?;
    let drawing = load_for(&args.file, args.initial_normals, None, None, args.average)?;
    let out = args.output.display().to_string();
    let ext = args
        .output
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if options.layers.background {
        // Relative image paths are taken from the drawing's folder; an image
        // that cannot be read is left out with a warning.
        match render::BackgroundImage::load(&drawing, args.file.parent()) {
            Ok(bg) => options.background = bg,
            Err(e) => {
                let _ = writeln!(
                    std::io::stderr(),
                    "pnp-sketch: warning: {}: {e}; rendering without it",
                    args.file.display()
                );
            }
        }
    }
    let scene = render::prepare(&drawing, &options).map_err(|e| format!("{out}: {e}"))?;
    for s in &scene.skipped {
        let _ = writeln!(
            std::io::stderr(),
            "pnp-sketch: warning: {}: {s}",
            args.file.display()
        );
    }
    let bytes = match ext.as_deref() {
        Some("png") => scene.to_png().map_err(|e| format!("{out}: {e}"))?,
        Some("svg") => scene.to_svg(&drawing).into_bytes(),
        Some("pdf") => scene.to_pdf(&drawing).map_err(|e| format!("{out}: {e}"))?,
        _ => return Err(format!("{out}: the output must end in .png, .svg or .pdf")),
    };
    write_output(Some(&args.output), &bytes)
}

/// Saves the drawings of `sources` to `file` in turn, atomically, forever
/// (or `count` times). The atomic-save test kills this process mid-save.
fn save_loop(file: &Path, sources: &[PathBuf], count: Option<u64>) -> Result<(), String> {
    let drawings = sources
        .iter()
        .map(|p| load(p, None))
        .collect::<Result<Vec<_>, _>>()?;
    let mut i: u64 = 0;
    while count.is_none_or(|c| i < c) {
        for d in &drawings {
            format::save_path_atomic(file, d).map_err(|e| e.to_string())?;
        }
        i += 1;
    }
    Ok(())
}
