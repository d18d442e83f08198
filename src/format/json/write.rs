//! The v1 JSON writer: a [`Drawing`](crate::drawing::Drawing) as pretty
//! text that reads back bit for bit.

use std::fmt::Write as _;

use serde_json::{Number, Value};

use super::{COMPARISON_KEY, CORNERS_KEY, CURVE_KEYS, TOP_KEYS};
use crate::drawing::{Curve, Drawing, Levels};
use crate::geom::{Average, Corner, DVec2, Scheme};

/// Writes `drawing` as a pretty v1 JSON document ending in a newline.
///
/// Numbers are written so that they read back to the same `f64`, bit for bit
/// (shortest round-trip form), except that `-0.0` is written as `0.0`. Each `[x, y]` sits on one line. Keys of
/// `extra` that collide with interpreted keys are skipped. A non-finite
/// coordinate (which JSON cannot hold) is written as `null`, which
/// [`from_json_str`](super::from_json_str) rejects; [`save_path_atomic`](crate::format::save_path_atomic)
/// refuses such drawings up front.
#[must_use]
pub fn to_json_string(drawing: &Drawing) -> String {
    let mut out = String::new();
    out.push_str("{\n  \"version\": 1,\n  \"curves\": [");
    for (i, curve) in drawing.curves.iter().enumerate() {
        out.push_str(if i == 0 { "\n" } else { ",\n" });
        write_curve(&mut out, curve);
    }
    out.push_str(if drawing.curves.is_empty() {
        "]"
    } else {
        "\n  ]"
    });
    for (key, value) in &drawing.extra {
        if TOP_KEYS.contains(&key.as_str()) {
            continue;
        }
        out.push_str(",\n  ");
        write_string(&mut out, key);
        out.push_str(": ");
        write_value(&mut out, value, 1);
    }
    out.push_str("\n}\n");
    out
}

fn write_curve(out: &mut String, curve: &Curve) {
    out.push_str("    {\n");
    let mut fields: Vec<(String, String)> = Vec::new();
    let scalar = |fields: &mut Vec<(String, String)>, key: &str, value: Value| {
        let mut s = String::new();
        write_value(&mut s, &value, 3);
        fields.push((key.to_owned(), s));
    };
    if !curve.name.is_empty() {
        scalar(&mut fields, "name", Value::String(curve.name.clone()));
    }
    scalar(&mut fields, "closed", Value::Bool(curve.closed));
    scalar(
        &mut fields,
        "scheme",
        Value::String(curve.scheme.name().to_owned()),
    );
    if let Some(m) = curve.scheme.degree() {
        scalar(&mut fields, "m", Value::from(m));
    }
    // Only a chosen average is written, so a circle-average file stays as
    // older versions wrote it.
    if let Some(average) = curve.scheme.average().filter(|a| *a != Average::default()) {
        scalar(
            &mut fields,
            "average",
            Value::String(average.info().name.to_owned()),
        );
    }
    if let Some(comparison) = curve.comparison {
        fields.push((COMPARISON_KEY.into(), comparison_text(comparison)));
    }
    scalar(
        &mut fields,
        "levels",
        match curve.levels {
            Levels::Auto => Value::String("auto".into()),
            Levels::Fixed(l) => Value::from(l),
        },
    );
    fields.push(("points".into(), vec_list(curve.pnps.iter().map(|q| q.p))));
    fields.push(("normals".into(), vec_list(curve.pnps.iter().map(|q| q.n))));
    if !curve.corners.is_empty() {
        fields.push((CORNERS_KEY.into(), corners_text(&curve.corners)));
    }
    for (key, value) in &curve.extra {
        if CURVE_KEYS.contains(&key.as_str()) {
            continue;
        }
        let mut s = String::new();
        write_value(&mut s, value, 3);
        fields.push((key.clone(), s));
    }
    for (i, (key, value)) in fields.iter().enumerate() {
        if i > 0 {
            out.push_str(",\n");
        }
        out.push_str("      ");
        write_string(out, key);
        out.push_str(": ");
        out.push_str(value);
    }
    out.push_str("\n    }");
}

/// `[[x, y], …]` with one pair per line, at the indentation of a curve key.
fn vec_list(vs: impl ExactSizeIterator<Item = DVec2>) -> String {
    if vs.len() == 0 {
        return "[]".into();
    }
    let mut s = String::from("[\n");
    for (i, v) in vs.enumerate() {
        if i > 0 {
            s.push_str(",\n");
        }
        s.push_str("        [");
        write_f64(&mut s, v.x);
        s.push_str(", ");
        write_f64(&mut s, v.y);
        s.push(']');
    }
    s.push_str("\n      ]");
    s
}

/// The shortest decimal that reads back to `x` exactly (`1.0`, `0.1`,
/// `1e300`), or `null` for NaN and infinities. `-0.0` is written as `0.0`:
/// the sign of a zero means nothing in a drawing, and a `-0.0` in a file
/// only puzzles its reader (and its diffs). Every writer of this crate (JSON,
/// OBJ, CSV, and the SVG's embedded document) writes numbers through here.
pub fn write_f64(out: &mut String, x: f64) {
    // `-0.0 == 0.0`, so this maps both zeros to `+0.0` and nothing else.
    let x = if x == 0.0 { 0.0 } else { x };
    match Number::from_f64(x) {
        // Writing to a `String` cannot fail.
        Some(n) => {
            let _ = write!(out, "{n}");
        }
        None => out.push_str("null"),
    }
}

fn write_string(out: &mut String, s: &str) {
    // Serialising a string cannot fail.
    out.push_str(&serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into()));
}

/// Pretty-prints any JSON value at `depth` (2 spaces per level); arrays of
/// scalars stay on one line.
fn write_value(out: &mut String, value: &Value, depth: usize) {
    let pad = |out: &mut String, d: usize| {
        for _ in 0..d {
            out.push_str("  ");
        }
    };
    match value {
        Value::Null => out.push_str("null"),
        Value::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
        // A float zero of either sign, as `write_f64` writes it.
        Value::Number(n) if n.is_f64() && n.as_f64() == Some(0.0) => out.push_str("0.0"),
        Value::Number(n) => out.push_str(&n.to_string()),
        Value::String(s) => write_string(out, s),
        Value::Array(items) if items.is_empty() => out.push_str("[]"),
        Value::Array(items) if items.iter().all(|v| !v.is_array() && !v.is_object()) => {
            out.push('[');
            for (i, v) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                write_value(out, v, depth + 1);
            }
            out.push(']');
        }
        Value::Array(items) => {
            out.push('[');
            for (i, v) in items.iter().enumerate() {
                out.push_str(if i == 0 { "\n" } else { ",\n" });
                pad(out, depth + 1);
                write_value(out, v, depth + 1);
            }
            out.push('\n');
            pad(out, depth);
            out.push(']');
        }
        Value::Object(map) if map.is_empty() => out.push_str("{}"),
        Value::Object(map) => {
            out.push('{');
            for (i, (k, v)) in map.iter().enumerate() {
                out.push_str(if i == 0 { "\n" } else { ",\n" });
                pad(out, depth + 1);
                write_string(out, k);
                out.push_str(": ");
                write_value(out, v, depth + 1);
            }
            out.push('\n');
            pad(out, depth);
            out.push('}');
        }
    }
}

/// The corners as the file writes them, on one line:
/// `[{"index": 2, "out": [1.0, 0.0]}]`, each with its `out`.
fn corners_text(corners: &[Corner]) -> String {
    let mut s = String::from("[");
    for (k, c) in corners.iter().enumerate() {
        if k > 0 {
            s.push_str(", ");
        }
        let _ = write!(s, "{{\"index\": {}, \"out\": [", c.index);
        write_f64(&mut s, c.out.x);
        s.push_str(", ");
        write_f64(&mut s, c.out.y);
        s.push_str("]}");
    }
    s.push(']');
    s
}

/// The comparison scheme as the file writes it, on one line:
/// `{"scheme": "llr", "m": 2}` or `{"scheme": "l4pt"}`.
fn comparison_text(scheme: Scheme) -> String {
    let m = scheme
        .degree()
        .map(|m| format!(", \"m\": {m}"))
        .unwrap_or_default();
    let average = scheme
        .average()
        .filter(|a| *a != Average::default())
        .map(|a| format!(", \"average\": \"{}\"", a.info().name))
        .unwrap_or_default();
    format!("{{\"scheme\": \"{}\"{m}{average}}}", scheme.name())
}
