//! File format v1: JSON. See `docs/file-format.md` for the specification.
//!
//! * `read.rs`: the reader, from text or a parsed value to a [`Drawing`]
//!   (its corners checked by the one corner validator of all readers,
//!   `format/corners.rs`);
//! * `write.rs`: the writer, a [`Drawing`] to pretty v1 text, and
//!   [`write_f64`], through which every writer of the crate puts out numbers.
//!
//! The keys both halves share are here.

mod read;
mod write;

pub use read::{from_json_str, from_json_str_using, from_json_value, from_json_value_using};
pub use write::{to_json_string, write_f64};

#[cfg(doc)]
use crate::drawing::{Curve, Drawing};

/// The format version this module reads and writes.
pub const VERSION: u64 = 1;

pub use crate::geom::MAX_M;

/// Curve keys this module interprets; all others go to [`Curve::extra`].
pub(crate) const CURVE_KEYS: [&str; 10] = [
    "name",
    "closed",
    "scheme",
    "m",
    "average",
    "comparison",
    "levels",
    "points",
    "normals",
    CORNERS_KEY,
];

/// The curve key of the corners ([`Curve::corners`]):
/// `"corners": [{"index": 0, "out": [-1.0, 0.0]}, {"index": 1}]`.
pub const CORNERS_KEY: &str = "corners";

/// The curve key of the comparison scheme ([`Curve::comparison`]):
/// `"comparison": {"scheme": "llr", "m": 2}`.
pub const COMPARISON_KEY: &str = "comparison";

/// Top-level keys this module interprets; all others go to [`Drawing::extra`].
pub(crate) const TOP_KEYS: [&str; 2] = ["version", "curves"];
