//! The CSV of refined pairs that `pnp-sketch refine` and the editor's CSV
//! export write.

use std::fmt::Write as _;

use super::json::write_f64;
use crate::drawing::Drawing;

/// The header line of [`to_csv_string`].
pub const CSV_HEADER: &str = "curve,index,x,y,nx,ny";

/// The columns [`to_csv_string`] appends to [`CSV_HEADER`] when a curve of
/// the drawing has corners: a corner's outgoing normal (`nx,ny` is its
/// incoming one, as in the v1 file), empty on every other row.
pub const CSV_CORNER_COLUMNS: &str = ",out_nx,out_ny";

/// Writes every pair of every curve of `drawing` (usually already refined) as
/// CSV: the header [`CSV_HEADER`], then one row per pair, `curve` and `index`
/// counting from 0. A closed curve is written once around, without repeating
/// its first pair. Numbers are the shortest decimals that read back to the
/// same `f64`; a non-finite one (which a loaded drawing never holds) is
/// written as `NaN`, `inf` or `-inf`.
///
/// When any curve has corners ([`Curve::corners`](crate::drawing::Curve::corners),
/// indices into its pairs), the header gains [`CSV_CORNER_COLUMNS`] and
/// every row two more fields: a corner's outgoing normal, empty elsewhere.
/// A drawing without corners is written exactly as before.
#[must_use]
pub fn to_csv_string(drawing: &Drawing) -> String {
    let with_corners = drawing.curves.iter().any(|c| !c.corners.is_empty());
    let mut out = String::from(CSV_HEADER);
    if with_corners {
        out.push_str(CSV_CORNER_COLUMNS);
    }
    out.push('\n');
    for (c, curve) in drawing.curves.iter().enumerate() {
        let mut outgoing = vec![None; if with_corners { curve.pnps.len() } else { 0 }];
        for corner in &curve.corners {
            if let Some(slot) = outgoing.get_mut(corner.index) {
                *slot = Some(corner.out);
            }
        }
        for (i, q) in curve.pnps.iter().enumerate() {
            // Writing to a `String` cannot fail.
            let _ = write!(out, "{c},{i}");
            for x in [q.p.x, q.p.y, q.n.x, q.n.y] {
                push_number(&mut out, x);
            }
            if with_corners {
                match outgoing.get(i).copied().flatten() {
                    Some(n) => {
                        push_number(&mut out, n.x);
                        push_number(&mut out, n.y);
                    }
                    None => out.push_str(",,"),
                }
            }
            out.push('\n');
        }
    }
    out
}

/// `,x` as [`to_csv_string`] writes a number.
fn push_number(out: &mut String, x: f64) {
    out.push(',');
    if x.is_finite() {
        write_f64(out, x);
    } else {
        out.push_str(&x.to_string());
    }
}
