//! OBJ-style point-normal text, the plain exchange format of point-normal
//! subdivision tools.
//!
//! The format, line by line, is in the docs of [`from_obj_str`], which
//! render (this module is private; `format::from_obj_str` is the public
//! path).

use super::corners::checked_corners;
use super::error::{LoadError, LoadProblem, Location};
use super::json::MAX_M;
use super::json::write_f64;
use super::pairs::pairs;
use super::{FileKind, MissingNormals};
use crate::drawing::{Curve, Drawing, Levels};
use crate::geom::{Average, DEFAULT_M, DVec2, NormalsMethod, Scheme, SchemeKind, SchemeParamError};

#[derive(Default)]
struct Group {
    name: String,
    /// (point, 1-based line)
    points: Vec<(DVec2, usize)>,
    normals: Vec<(DVec2, usize)>,
    line: usize,
    /// The curve's settings from a `# pnp-sketch:` line.
    settings: Settings,
}

/// What a `# pnp-sketch: scheme=mlr m=3 levels=auto closed=true` comment
/// says about its curve; `None` where it says nothing.
#[derive(Default, Clone)]
struct Settings {
    /// The corners as written: `(index, out)`.
    corners: Vec<(usize, Option<DVec2>)>,
    scheme: Option<Scheme>,
    comparison: Option<Scheme>,
    levels: Option<Levels>,
    closed: Option<bool>,
}

/// The first line of [`to_obj_string`]'s text, which marks pnp-sketch's own
/// files (see [`from_obj_str`]).
pub const OBJ_HEADER: &str =
    "# pnp-sketch point-normal text: per curve, v x y lines then vn nx ny lines";

/// The comment prefix of the settings line.
const SETTINGS_PREFIX: &str = "pnp-sketch:";

/// The name of `scheme`'s average when it is not the default (which the
/// settings line leaves out, as older versions wrote it).
fn chosen_average(scheme: Scheme) -> Option<&'static str> {
    scheme
        .average()
        .filter(|a| *a != Average::default())
        .map(|a| a.info().name)
}

/// Parses the words after [`SETTINGS_PREFIX`]: `key=value` pairs, in any
/// order (unknown keys are errors, so that a typo does not pass silently).
fn parse_settings(words: &str) -> Result<Settings, LoadProblem> {
    let bad = |what: &str| LoadProblem::Invalid(format!("pnp-sketch settings: {what}"));
    let mut out = Settings::default();
    let mut scheme: Option<&str> = None;
    let mut m: Option<u32> = None;
    let mut comparison: Option<&str> = None;
    let mut comparison_m: Option<u32> = None;
    let mut average: Option<&str> = None;
    let mut comparison_average: Option<&str> = None;
    let degree = |key: &str, value: &str| {
        value
            .parse()
            .ok()
            .filter(|m| (1..=MAX_M).contains(m))
            .ok_or_else(|| bad(&format!("{key} must be an integer from 1 to {MAX_M}")))
    };
    for word in words.split_whitespace() {
        let (key, value) = word
            .split_once('=')
            .ok_or_else(|| bad(&format!("expected key=value, found {word:?}")))?;
        match key {
            "scheme" => scheme = Some(value),
            "m" => m = Some(degree(key, value)?),
            "comparison" => comparison = Some(value),
            "comparison_m" => comparison_m = Some(degree(key, value)?),
            "average" => average = Some(value),
            "comparison_average" => comparison_average = Some(value),
            "levels" => {
                out.levels = Some(if value == "auto" {
                    Levels::Auto
                } else {
                    Levels::Fixed(
                        value
                            .parse()
                            .map_err(|_| bad("levels must be auto or a non-negative integer"))?,
                    )
                });
            }
            "corners" => {
                out.corners = value
                    .split(';')
                    .filter(|c| !c.is_empty())
                    .map(|c| {
                        let shape = || {
                            bad(&format!(
                                "corners must be INDEX:NX,NY or INDEX, joined by ';', not {c:?}"
                            ))
                        };
                        let (index, normal) = match c.split_once(':') {
                            Some((i, n)) => (i, Some(n)),
                            None => (c, None),
                        };
                        let index: usize = index.parse().map_err(|_| shape())?;
                        let out = match normal {
                            None => None,
                            Some(n) => {
                                let (x, y) = n.split_once(',').ok_or_else(shape)?;
                                let x: f64 = x.parse().map_err(|_| shape())?;
                                let y: f64 = y.parse().map_err(|_| shape())?;
                                Some(DVec2::new(x, y))
                            }
                        };
                        Ok((index, out))
                    })
                    .collect::<Result<_, LoadProblem>>()?;
            }
            "closed" => {
                out.closed = Some(match value {
                    "true" => true,
                    "false" => false,
                    _ => return Err(bad("closed must be true or false")),
                });
            }
            _ => return Err(bad(&format!("unknown key {key:?}"))),
        }
    }
    let own = || SchemeKind::list(SchemeKind::own(), false);
    out.scheme = match (scheme, m) {
        (None, None) => None,
        (scheme, m) => {
            let kind = match scheme.map(|name| (name, SchemeKind::from_name(name))) {
                None => SchemeKind::Mlr,
                Some((_, Some(kind))) if kind.info().own => kind,
                Some((other, _)) => {
                    return Err(bad(&format!("scheme must be {}, not {other:?}", own())));
                }
            };
            Some(kind.with_m(m).map_err(|e| match e {
                SchemeParamError::TakesNoM { .. } => bad(&format!(
                    "m applies only to {}",
                    SchemeKind::list(
                        SchemeKind::own().filter(|k| k.info().m_range.is_some()),
                        false
                    )
                )),
                SchemeParamError::MOutOfRange { low, high, .. } => {
                    bad(&format!("m must be an integer from {low} to {high}"))
                }
            })?)
        }
    };
    if let Some(name) = average {
        let scheme = out
            .scheme
            .unwrap_or_else(|| SchemeKind::Mlr.scheme(DEFAULT_M));
        out.scheme = Some(
            scheme
                .with_average_named(name)
                .map_err(|e| bad(&e.to_string()))?,
        );
    }
    out.comparison = match (comparison, comparison_m) {
        (None, None) if comparison_average.is_some() => {
            return Err(bad("comparison_average needs comparison=NAME"));
        }
        (None, None) => None,
        (None, Some(_)) => return Err(bad("comparison_m needs comparison=NAME")),
        (Some(name), m) => {
            let all = || SchemeKind::list(SchemeKind::ALL, false);
            let kind = SchemeKind::from_name(name)
                .ok_or_else(|| bad(&format!("comparison must be {}, not {name:?}", all())))?;
            Some(kind.with_m(m).map_err(|e| match e {
                SchemeParamError::TakesNoM { scheme } => bad(&format!(
                    "comparison_m applies only to {}, not {scheme}",
                    SchemeKind::with_degree_list()
                )),
                SchemeParamError::MOutOfRange { low, high, .. } => bad(&format!(
                    "comparison_m must be an integer from {low} to {high}"
                )),
            })?)
        }
    };
    if let (Some(name), Some(scheme)) = (comparison_average, out.comparison) {
        out.comparison = Some(
            scheme
                .with_average_named(name)
                .map_err(|e| bad(&format!("comparison_average: {e}")))?,
        );
    }
    Ok(out)
}

/// Parses OBJ-style point-normal text, the plain exchange format of
/// point-normal subdivision tools. `source` names the file in error
/// messages. The format:
///
/// ```text
/// # comment
/// o head
/// v 0 0
/// v 1 0
/// v 1 1
/// v 0 0
/// vn -1 -1
/// vn 1 -1
/// vn 1 1
/// vn -1 -1
/// ```
///
/// * A curve is its `v x y` lines followed by its `vn nx ny` lines, one per
///   point (a third coordinate, as 3D tools write it, is ignored).
/// * Curves are separated by `o NAME` or `g NAME` lines (the name is the rest
///   of the line), or by a `v` line that follows `vn` lines. An `o`/`g` line
///   before the first `v` of a curve only names it.
/// * No `vn` lines: the naive normals. Normals need not be unit length.
/// * A curve whose last point repeats its first exactly is closed (the repeat
///   is dropped, and so is the repeated normal).
/// * A comment `# pnp-sketch: scheme=mlr m=3 levels=auto closed=false`
///   gives the curve's settings (any of the keys, in any order; the writer
///   puts one after each `o` line). `comparison=llr comparison_m=2` gives
///   its comparison scheme ([`Curve::comparison`]; any scheme, absent: the
///   twin). `average=normal-consistent` and `comparison_average=…` give
///   the average of MLR and M4Pt ([`Average`]; absent: the circle
///   average). `corners=2:-1.0,0.0;5` gives its corners ([`Curve::corners`]):
///   `INDEX:NX,NY` with the outgoing normal, or `INDEX` alone for the naive
///   end normal of the outgoing piece, `;` between them, checked as the JSON
///   reader checks them. Other tools skip it as a comment. Without
///   it, a curve gets the defaults of [`Curve::new`] and is closed when its
///   last point repeats its first; with `closed=false` a repeated point stays.
/// * Blank lines, other `#` comments, `%` comments (which Conis uses) and
///   every other keyword (`l`, `f`, `s`, …) are ignored.
/// * A line that starts with a number (a digit, `+`, `-` or `.`) is a point
///   without its `v`: Conis saves a curve without normals as bare `x y`
///   lines. Such a line is read as a `v` line, so the rules above hold for
///   it: naive normals, closed when the last point repeats the first (which is
///   how Conis writes a closed curve), open otherwise.
/// * The numbers of a line may be separated by commas as well as by white
///   space, so CSV rows `x,y` are bare points too; a header line such as
///   `x,y` starts with a letter and is skipped as an unknown keyword. A
///   `.csv` file (an extension [`FileKind`] does not name) is read by its
///   content, which makes it this kind.
/// * Text that holds no point at all is an error ([`LoadProblem::NoPoints`]),
///   except pnp-sketch's own text: a file that starts with [`OBJ_HEADER`],
///   the line [`to_obj_string`] writes first, is an empty drawing (which is
///   what it writes for one).
///
/// ```
/// let d = pnp_sketch::format::from_obj_str("v 0 0\nv 1 0\nv 1 1\nv 0 0\n", "sq.obj")?;
/// assert!(d.curves[0].closed);
/// assert_eq!(d.curves[0].pnps.len(), 3);
/// # Ok::<(), pnp_sketch::format::LoadError>(())
/// ```
///
/// # Errors
/// A [`LoadError`] naming `source`, the line, and the curve and point where
/// they apply: a malformed `v`/`vn` line, a non-finite number, a zero normal,
/// a `vn` count that is neither 0 nor the `v` count, naive-normal failures,
/// and [`LoadProblem::NoPoints`] for text without a point (other than
/// pnp-sketch's own empty text).
pub fn from_obj_str(text: &str, source: &str) -> Result<Drawing, LoadError> {
    from_obj_str_using(text, source, NormalsMethod::Naive)
}

/// [`from_obj_str`], giving the curves without `vn` lines the initial
/// normals of `missing` instead of the naive ones.
///
/// # Errors
/// As [`from_obj_str`].
pub fn from_obj_str_using(
    text: &str,
    source: &str,
    missing: impl Into<MissingNormals>,
) -> Result<Drawing, LoadError> {
    let missing = missing.into();
    let err = |location, problem| LoadError::new(source, location, problem);
    let mut groups: Vec<Group> = vec![Group {
        line: 1,
        ..Group::default()
    }];
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let content = raw.trim();
        if let Some(comment) = content.strip_prefix('#') {
            if let Some(words) = comment.trim_start().strip_prefix(SETTINGS_PREFIX) {
                let settings =
                    parse_settings(words).map_err(|problem| err(Location::line(line), problem))?;
                if let Some(g) = groups.last_mut() {
                    g.settings = settings;
                }
            }
            continue;
        }
        if content.is_empty() || content.starts_with('%') {
            continue;
        }
        let (keyword, rest) = if starts_with_number(content) {
            ("v", content)
        } else {
            content
                .split_once(char::is_whitespace)
                .unwrap_or((content, ""))
        };
        let rest = rest.trim();
        let Some(current) = groups.last_mut() else {
            continue;
        };
        match keyword {
            "o" | "g" => {
                if current.points.is_empty() && current.normals.is_empty() {
                    current.name = rest.to_owned();
                    current.line = line;
                } else {
                    groups.push(Group {
                        name: rest.to_owned(),
                        line,
                        ..Group::default()
                    });
                }
            }
            "v" | "vn" => {
                let v = parse_vec(rest).map_err(|problem| err(Location::line(line), problem))?;
                if keyword == "v" {
                    if !current.normals.is_empty() {
                        groups.push(Group {
                            line,
                            ..Group::default()
                        });
                    }
                    if let Some(g) = groups.last_mut() {
                        g.points.push((v, line));
                    }
                } else {
                    current.normals.push((v, line));
                }
            }
            _ => {}
        }
    }
    let mut curves = Vec::new();
    for group in groups {
        if group.points.is_empty() && group.normals.is_empty() {
            continue;
        }
        let ci = curves.len();
        let mut points: Vec<DVec2> = group.points.iter().map(|&(p, _)| p).collect();
        let mut normals: Vec<DVec2> = group.normals.iter().map(|&(n, _)| n).collect();
        if !normals.is_empty() && normals.len() != points.len() {
            return Err(err(
                Location::curve(ci).at_line(group.line),
                LoadProblem::LengthMismatch {
                    points: points.len(),
                    normals: normals.len(),
                },
            ));
        }
        // Closed: as the settings say, else when the last point repeats the
        // first. A repeat that closes the curve is dropped.
        let repeats = points.len() >= 2 && points.first() == points.last();
        let closed = group.settings.closed.unwrap_or(repeats);
        if closed && repeats {
            points.pop();
            normals.pop();
        }
        let given = (!normals.is_empty()).then_some(normals.as_slice());
        let pnps = pairs(&points, given, closed, ci, missing).map_err(|(loc, problem)| {
            // Point the reader at the line: the `vn` of a bad normal, the `v`
            // of anything else.
            let line = loc.index.and_then(|i| {
                let list = if matches!(problem, LoadProblem::ZeroNormal) && given.is_some() {
                    &group.normals
                } else {
                    &group.points
                };
                list.get(i).map(|&(_, l)| l)
            });
            err(loc.at_line(line.unwrap_or(group.line)), problem)
        })?;
        let mut curve = Curve::new(closed, pnps);
        curve.corners = checked_corners(&group.settings.corners, &points, closed, ci)
            .map_err(|(loc, problem)| err(loc.at_line(group.line), problem))?;
        curve.name = group.name;
        if let Some(scheme) = group.settings.scheme {
            curve.scheme = scheme;
        }
        curve.comparison = group.settings.comparison;
        if let Some(levels) = group.settings.levels {
            curve.levels = levels;
        }
        curves.push(curve);
    }
    let own = text.lines().next().map(str::trim_end) == Some(OBJ_HEADER);
    if curves.is_empty() && !own {
        return Err(err(Location::FILE, LoadProblem::NoPoints(FileKind::Obj)));
    }
    Ok(Drawing {
        curves,
        ..Drawing::default()
    })
}

/// Whether `line` starts as a number does (a bare `x y` point line).
fn starts_with_number(line: &str) -> bool {
    line.starts_with(|c: char| c.is_ascii_digit() || matches!(c, '+' | '-' | '.'))
}

/// Two (or three, the third ignored) finite numbers, separated by white
/// space or commas (CSV rows `x,y`).
fn parse_vec(rest: &str) -> Result<DVec2, LoadProblem> {
    let numbers: Vec<&str> = rest
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .collect();
    if !(2..=3).contains(&numbers.len()) {
        return Err(LoadProblem::Syntax(format!(
            "expected two numbers, found {:?}",
            rest
        )));
    }
    let mut xy = [0.0; 2];
    for (slot, s) in xy.iter_mut().zip(&numbers) {
        let x: f64 = s
            .parse()
            .map_err(|_| LoadProblem::Syntax(format!("not a number: {s:?}")))?;
        if !x.is_finite() {
            return Err(LoadProblem::NonFinite);
        }
        *slot = x;
    }
    Ok(DVec2::new(xy[0], xy[1]))
}

/// Writes `drawing` as OBJ-style point-normal text (see [`from_obj_str`] for the format):
/// per curve an `o NAME` line (control characters in the name become spaces, and it is trimmed), its
/// `v` lines and its `vn` lines, a closed curve repeating its first pair at
/// the end, after the line [`OBJ_HEADER`]. Empty curves are left out. Numbers
/// round-trip bit for bit through [`from_obj_str`], except that `-0.0` is
/// written as `0.0`.
#[must_use]
pub fn to_obj_string(drawing: &Drawing) -> String {
    let mut out = String::from(OBJ_HEADER);
    out.push('\n');
    for curve in drawing.curves.iter().filter(|c| !c.pnps.is_empty()) {
        let name: String = curve
            .name
            .chars()
            .map(|c| if c.is_control() { ' ' } else { c })
            .collect();
        let name = name.trim();
        out.push('o');
        if !name.is_empty() {
            out.push(' ');
            out.push_str(name);
        }
        out.push('\n');
        // The settings, as a comment other readers skip.
        out.push_str("# ");
        out.push_str(SETTINGS_PREFIX);
        out.push_str(" scheme=");
        out.push_str(curve.scheme.name());
        if let Some(m) = curve.scheme.degree() {
            out.push_str(&format!(" m={m}"));
        }
        if let Some(average) = chosen_average(curve.scheme) {
            out.push_str(&format!(" average={average}"));
        }
        if let Some(comparison) = curve.comparison {
            out.push_str(" comparison=");
            out.push_str(comparison.name());
            if let Some(m) = comparison.degree() {
                out.push_str(&format!(" comparison_m={m}"));
            }
            if let Some(average) = chosen_average(comparison) {
                out.push_str(&format!(" comparison_average={average}"));
            }
        }
        match curve.levels {
            Levels::Auto => out.push_str(" levels=auto"),
            Levels::Fixed(l) => out.push_str(&format!(" levels={l}")),
        }
        if !curve.corners.is_empty() {
            out.push_str(" corners=");
            for (k, c) in curve.corners.iter().enumerate() {
                if k > 0 {
                    out.push(';');
                }
                out.push_str(&c.index.to_string());
                out.push(':');
                write_f64(&mut out, c.out.x);
                out.push(',');
                write_f64(&mut out, c.out.y);
            }
        }
        out.push_str(if curve.closed {
            " closed=true\n"
        } else {
            " closed=false\n"
        });
        let repeat = curve.pnps.first().copied().filter(|_| curve.closed);
        for q in curve.pnps.iter().chain(repeat.iter()) {
            out.push_str("v ");
            write_f64(&mut out, q.p.x);
            out.push(' ');
            write_f64(&mut out, q.p.y);
            out.push('\n');
        }
        for q in curve.pnps.iter().chain(repeat.iter()) {
            out.push_str("vn ");
            write_f64(&mut out, q.n.x);
            out.push(' ');
            write_f64(&mut out, q.n.y);
            out.push('\n');
        }
    }
    out
}
