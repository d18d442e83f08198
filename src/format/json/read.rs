//! The v1 JSON reader: a document's text or parsed value to a [`Drawing`],
//! every key checked with an error naming the file, the curve and the point.

use serde_json::Value;

use super::{COMPARISON_KEY, CORNERS_KEY, MAX_M, VERSION};
use crate::drawing::{Curve, Drawing, Levels};
use crate::format::MissingNormals;
use crate::format::corners::{CornerCheck, corner_outs};
use crate::format::error::{LoadError, LoadProblem, Location};
use crate::format::pairs::{Failure, invalid, naive_failure, pairs, placeholder_normals};
use crate::geom::{
    Average, DVec2, NormalsMethod, Scheme, SchemeKind, SchemeParamError, initial_normals,
};

/// Parses a v1 JSON document. `source` names the file in error messages.
///
/// Normals are normalised; missing normals are filled in with the naive
/// normals of [`naive_normals`](crate::geom::naive_normals). Keys this crate does not interpret are kept in
/// [`Drawing::extra`] and [`Curve::extra`].
///
/// ```
/// let d = pnp_sketch::format::from_json_str(
///     r#"{"version": 1, "curves": [{"closed": false, "points": [[0, 0], [1, 0]]}]}"#,
///     "example.json",
/// )?;
/// assert_eq!(d.curves[0].pnps[1].n, pnp_sketch::geom::DVec2::new(0.0, -1.0));
/// # Ok::<(), pnp_sketch::format::LoadError>(())
/// ```
///
/// # Errors
/// A [`LoadError`] naming `source` and, where they apply, the line and column
/// (malformed JSON, numbers out of range) or the curve and point.
pub fn from_json_str(text: &str, source: &str) -> Result<Drawing, LoadError> {
    from_json_str_using(text, source, NormalsMethod::Naive)
}

/// [`from_json_str`], giving the curves whose file has no normals the
/// initial normals of `missing` instead of the naive ones.
///
/// # Errors
/// As [`from_json_str`].
pub fn from_json_str_using(
    text: &str,
    source: &str,
    missing: impl Into<MissingNormals>,
) -> Result<Drawing, LoadError> {
    let value: Value = serde_json::from_str(text).map_err(|e| syntax_error(&e, source))?;
    from_json_value_using(value, source, missing)
}

/// Converts a serde_json error to a [`LoadError`] with its line and column.
fn syntax_error(e: &serde_json::Error, source: &str) -> LoadError {
    let full = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    let message = full.strip_suffix(&suffix).unwrap_or(&full);
    let problem = if message == "number out of range" {
        LoadProblem::NumberOutOfRange
    } else {
        LoadProblem::Syntax(message.to_owned())
    };
    let location = if e.line() == 0 {
        Location::FILE
    } else {
        Location::text(e.line(), e.column())
    };
    LoadError::new(source, location, problem)
}

/// Interprets an already parsed v1 document (the second half of
/// [`from_json_str`]).
///
/// # Errors
/// As [`from_json_str`], except that there is no line and column.
pub fn from_json_value(value: Value, source: &str) -> Result<Drawing, LoadError> {
    from_json_value_using(value, source, NormalsMethod::Naive)
}

/// [`from_json_value`] with `missing` for the curves without normals (see
/// [`from_json_str_using`]).
///
/// # Errors
/// As [`from_json_str`].
pub fn from_json_value_using(
    value: Value,
    source: &str,
    missing: impl Into<MissingNormals>,
) -> Result<Drawing, LoadError> {
    let missing = missing.into();
    let err = |location, problem| LoadError::new(source, location, problem);
    let Value::Object(mut top) = value else {
        return Err(err(
            Location::FILE,
            LoadProblem::Invalid(
                "the document must be a JSON object with \"version\" and \"curves\"".into(),
            ),
        ));
    };
    match top.shift_remove("version") {
        None => return Err(err(Location::FILE, LoadProblem::MissingVersion)),
        Some(Value::Number(n)) if n.as_f64() == Some(VERSION as f64) => {}
        Some(other) => {
            return Err(err(
                Location::FILE,
                LoadProblem::UnknownVersion(other.to_string()),
            ));
        }
    }
    let curves = match top.shift_remove("curves") {
        Some(Value::Array(curves)) => curves,
        None => {
            return Err(err(
                Location::FILE,
                LoadProblem::Invalid("missing \"curves\" (an array of curves)".into()),
            ));
        }
        Some(_) => {
            return Err(err(
                Location::FILE,
                LoadProblem::Invalid("\"curves\" must be an array of curves".into()),
            ));
        }
    };
    let curves = curves
        .into_iter()
        .enumerate()
        .map(|(i, c)| curve_from_value(c, i, missing).map_err(|(loc, problem)| err(loc, problem)))
        .collect::<Result<_, _>>()?;
    Ok(Drawing { curves, extra: top })
}

fn curve_from_value(value: Value, ci: usize, missing: MissingNormals) -> Result<Curve, Failure> {
    let here = Location::curve(ci);
    let Value::Object(mut obj) = value else {
        return Err(invalid(here, "a curve must be a JSON object"));
    };
    let name = match obj.shift_remove("name") {
        None | Some(Value::Null) => String::new(),
        Some(Value::String(s)) => s,
        Some(_) => return Err(invalid(here, "\"name\" must be a string")),
    };
    let closed = match obj.shift_remove("closed") {
        None | Some(Value::Null) => false,
        Some(Value::Bool(b)) => b,
        Some(_) => return Err(invalid(here, "\"closed\" must be true or false")),
    };
    let m = match obj.shift_remove("m") {
        None | Some(Value::Null) => None,
        Some(v) => match v.as_u64() {
            Some(m) if (1..=u64::from(MAX_M)).contains(&m) => Some(m as u32),
            _ => {
                return Err(invalid(
                    here,
                    format!("\"m\" must be an integer from 1 to {MAX_M}"),
                ));
            }
        },
    };
    let own = || SchemeKind::list(SchemeKind::own(), true);
    let kind = match obj.shift_remove("scheme") {
        None | Some(Value::Null) => SchemeKind::Mlr,
        Some(Value::String(s)) => match SchemeKind::from_name(&s) {
            Some(kind) if kind.info().own => kind,
            Some(_) => {
                return Err(invalid(
                    here,
                    format!(
                        "\"scheme\" \"{s}\" is a linear twin; give {} (the twin is drawn for comparison)",
                        own()
                    ),
                ));
            }
            None => return Err(invalid(here, format!("\"scheme\" must be {}", own()))),
        },
        Some(_) => return Err(invalid(here, format!("\"scheme\" must be {}", own()))),
    };
    let scheme = kind.with_m(m).map_err(|e| match e {
        SchemeParamError::TakesNoM { scheme } => invalid(
            here,
            format!(
                "\"m\" applies only to the scheme {}, not \"{scheme}\"",
                SchemeKind::list(
                    SchemeKind::own().filter(|k| k.info().m_range.is_some()),
                    true
                )
            ),
        ),
        SchemeParamError::MOutOfRange { low, high, .. } => invalid(
            here,
            format!("\"m\" must be an integer from {low} to {high}"),
        ),
    })?;
    let scheme = match obj.shift_remove("average") {
        None | Some(Value::Null) => scheme,
        Some(Value::String(name)) => scheme
            .with_average_named(&name)
            .map_err(|e| invalid(here, format!("\"average\": {e}")))?,
        Some(_) => {
            return Err(invalid(
                here,
                format!("\"average\" must be {}", Average::list(true)),
            ));
        }
    };
    let comparison = match obj.shift_remove(COMPARISON_KEY) {
        None | Some(Value::Null) => None,
        Some(v) => Some(
            comparison_from_value(&v)
                .map_err(|what| invalid(here, format!("\"{COMPARISON_KEY}\": {what}")))?,
        ),
    };
    let levels = match obj.shift_remove("levels") {
        None | Some(Value::Null) => Levels::Auto,
        Some(Value::String(s)) if s == "auto" => Levels::Auto,
        Some(v) => match v.as_u64().and_then(|l| u32::try_from(l).ok()) {
            Some(l) => Levels::Fixed(l),
            None => {
                return Err(invalid(
                    here,
                    "\"levels\" must be \"auto\" or a non-negative integer",
                ));
            }
        },
    };
    let points = match obj.shift_remove("points") {
        Some(Value::Array(points)) => points
            .iter()
            .enumerate()
            .map(|(i, p)| vec2(p, Location::point(ci, i), "points"))
            .collect::<Result<Vec<_>, _>>()?,
        None => return Err(invalid(here, "missing \"points\" (an array of [x, y])")),
        Some(_) => return Err(invalid(here, "\"points\" must be an array of [x, y]")),
    };
    let normals = match obj.shift_remove("normals") {
        None | Some(Value::Null) => None,
        Some(Value::Array(normals)) => Some(
            normals
                .iter()
                .enumerate()
                .map(|(i, n)| vec2(n, Location::point(ci, i), "normals"))
                .collect::<Result<Vec<_>, _>>()?,
        ),
        Some(_) => return Err(invalid(here, "\"normals\" must be an array of [nx, ny]")),
    };
    let given_corners = match obj.shift_remove(CORNERS_KEY) {
        None | Some(Value::Null) => Vec::new(),
        Some(v) => corners_from_value(&v, ci, points.len(), closed)?,
    };
    let at: Vec<usize> = given_corners.iter().map(|&(i, _)| i).collect();
    // Missing normals with corners: the initial ones of each piece (by
    // `missing`), each side of a corner its own piece's end normal.
    let (normals, naive_outs) = match normals {
        None if !at.is_empty() => match missing {
            MissingNormals::Initial(method) => {
                let (normals, outs) = initial_normals(&points, closed, &at, method)
                    .map_err(|e| naive_failure(e, ci, points.len()))?;
                (Some(normals), Some(outs))
            }
            MissingNormals::PointsOnly => {
                let normals = placeholder_normals(&points, closed);
                let outs = at.iter().map(|&i| normals[i]).collect();
                (Some(normals), Some(outs))
            }
        },
        normals => (normals, None),
    };
    let pnps = pairs(&points, normals.as_deref(), closed, ci, missing)?;
    let corners = corner_outs(&given_corners, naive_outs, &points, closed, ci)?;
    Ok(Curve {
        name,
        closed,
        pnps,
        corners,
        scheme,
        comparison,
        levels,
        extra: obj,
    })
}

/// The corners of curve `ci` as given, `(index, out)`, in file order,
/// checked against its `n` points: an array of `{"index": I, "out": [nx,
/// ny]}` with `out` optional, read here, and each index and `out` checked as
/// every reader checks them ([`CornerCheck`]). Errors name the curve and
/// the corner's index.
fn corners_from_value(
    value: &Value,
    ci: usize,
    n: usize,
    closed: bool,
) -> Result<Vec<(usize, Option<DVec2>)>, Failure> {
    let here = Location::curve(ci);
    let shape =
        "\"corners\" must be an array of {\"index\": I, \"out\": [nx, ny]} (\"out\" optional)";
    let Value::Array(items) = value else {
        return Err(invalid(here, shape));
    };
    let mut check = CornerCheck::new(n, closed, ci);
    let mut corners = Vec::with_capacity(items.len());
    for item in items {
        let Value::Object(obj) = item else {
            return Err(invalid(here, shape));
        };
        if let Some(key) = obj.keys().find(|k| !matches!(k.as_str(), "index" | "out")) {
            return Err(invalid(
                here,
                format!(
                    "unknown key \"{key}\" in \"corners\" (a corner takes \"index\" and \"out\")"
                ),
            ));
        }
        let Some(index) = obj
            .get("index")
            .and_then(Value::as_u64)
            .and_then(|i| usize::try_from(i).ok())
        else {
            return Err(invalid(
                here,
                "a corner's \"index\" must be a non-negative integer",
            ));
        };
        check.index(index)?;
        let out = match obj.get("out") {
            None | Some(Value::Null) => None,
            Some(v) => Some(vec2(v, Location::point(ci, index), "out")?),
        };
        corners.push((index, check.out(index, out)?));
    }
    Ok(corners)
}

/// The comparison scheme of a curve object: `{"scheme": NAME, "m": M}`,
/// any scheme of [`SchemeKind::ALL`], `m` only for those with a degree
/// (absent: [`DEFAULT_M`](crate::geom::DEFAULT_M)). Anything else is an
/// error saying what was expected.
fn comparison_from_value(value: &Value) -> Result<Scheme, String> {
    let all = || SchemeKind::list(SchemeKind::ALL, true);
    let shape = || {
        format!(
            "must be an object {{\"scheme\": NAME, \"m\": M}} with NAME {}",
            all()
        )
    };
    let Value::Object(obj) = value else {
        return Err(shape());
    };
    if let Some(key) = obj
        .keys()
        .find(|k| !matches!(k.as_str(), "scheme" | "m" | "average"))
    {
        return Err(format!(
            "unknown key \"{key}\" (it takes \"scheme\", \"m\" and \"average\")"
        ));
    }
    let kind = match obj.get("scheme") {
        Some(Value::String(s)) => SchemeKind::from_name(s)
            .ok_or_else(|| format!("\"scheme\" must be {}, not \"{s}\"", all()))?,
        None => return Err(format!("missing \"scheme\" ({})", all())),
        Some(_) => return Err(format!("\"scheme\" must be {}", all())),
    };
    let m = match obj.get("m") {
        None | Some(Value::Null) => None,
        Some(v) => Some(
            v.as_u64()
                .and_then(|m| u32::try_from(m).ok())
                .ok_or_else(|| format!("\"m\" must be an integer from 1 to {MAX_M}"))?,
        ),
    };
    let scheme = kind.with_m(m).map_err(|e| match e {
        SchemeParamError::TakesNoM { scheme } => format!(
            "\"m\" applies only to {}, not \"{scheme}\"",
            SchemeKind::list(
                SchemeKind::ALL
                    .into_iter()
                    .filter(|k| k.info().m_range.is_some()),
                true
            )
        ),
        SchemeParamError::MOutOfRange { low, high, .. } => {
            format!("\"m\" must be an integer from {low} to {high}")
        }
    })?;
    match obj.get("average") {
        None | Some(Value::Null) => Ok(scheme),
        Some(Value::String(name)) => scheme
            .with_average_named(name)
            .map_err(|e| format!("\"average\": {e}")),
        Some(_) => Err(format!("\"average\" must be {}", Average::list(true))),
    }
}

fn vec2(value: &Value, at: Location, key: &str) -> Result<DVec2, Failure> {
    let what = if key == "points" {
        "[x, y]"
    } else {
        "[nx, ny]"
    };
    match value {
        Value::Array(xy) if xy.len() == 2 => match (xy[0].as_f64(), xy[1].as_f64()) {
            (Some(x), Some(y)) => Ok(DVec2::new(x, y)),
            _ => Err(invalid(
                at,
                format!("an entry of \"{key}\" must be {what}, two numbers"),
            )),
        },
        _ => Err(invalid(
            at,
            format!("an entry of \"{key}\" must be {what}, two numbers"),
        )),
    }
}
