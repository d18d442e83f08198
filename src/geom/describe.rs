//! Schemes as data: one [`SchemeInfo`] per [`SchemeKind`], from which every
//! list of schemes is derived (the file formats, the command line and its
//! help, the editor's picker and checks, [`refined_len`](super::refined_len)
//! and the incremental planner).
//!
//! How a new scheme is added is in the docs of [`SchemeKind`], the numbers
//! of the incremental planner in those of [`LevelSupport`], which render
//! (this module is private; `geom::SchemeKind` and `geom::LevelSupport` are
//! the public paths).

use std::ops::RangeInclusive;

use super::Scheme;

/// The largest degree `m` of MLR and LLR that files, the command line and the
/// editor accept (the schemes themselves take any `m ≥ 1`).
pub const MAX_M: u32 = 8;

/// The degree `m` a file or command line gets when it names MLR or LLR
/// without one.
pub const DEFAULT_M: u32 = 3;

/// A scheme without its parameter.
///
/// A new scheme is a new [`SchemeKind`] variant: every `match` over the kinds
/// (here, in [`Scheme`]'s methods and in the kernels) then fails to compile
/// until it is decided, and the lists pick it up from [`SchemeKind::ALL`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SchemeKind {
    /// [`Scheme::Mlr`].
    Mlr,
    /// [`Scheme::m4pt()`].
    M4pt,
    /// [`Scheme::Llr`].
    Llr,
    /// [`Scheme::L4pt`].
    L4pt,
    /// [`Scheme::Ds4pt`].
    Ds4pt,
    /// [`Scheme::Conic`].
    Conic,
    /// [`Scheme::YangLr`].
    YangLr,
    /// [`Scheme::Yang4pt`].
    Yang4pt,
}

/// What the rest of the program needs to know about one scheme.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SchemeInfo {
    /// The scheme described (its entry in [`SchemeKind::ALL`]).
    pub kind: SchemeKind,
    /// Its lowercase name in files and on the command line (`mlr`).
    pub name: &'static str,
    /// Its label in the editor and in pictures (`MLR`).
    pub label: &'static str,
    /// One line saying what it is (the command line's help).
    pub summary: &'static str,
    /// The range of its parameter `m`, `None` for a scheme without one.
    pub m_range: Option<RangeInclusive<u32>>,
    /// The scheme it is compared with by default: the same structure with the
    /// other average.
    pub twin: SchemeKind,
    /// Whether its points depend on the input normals (the linear twins' and
    /// DS4Pt's do not; their output normals still do).
    pub reads_normals: bool,
    /// Whether it uses the linear average (a linear twin).
    pub linear: bool,
    /// Whether a curve may be drawn with it as its own scheme (the modified
    /// schemes and DS4Pt); the linear twins serve only as comparisons.
    pub own: bool,
    /// Whether it is built from a binary average that may be chosen
    /// ([`Average`]): MLR and M4Pt.
    pub averages: bool,
}

/// The binary average `⊙` that MLR and M4Pt are built from, as data: one
/// [`AverageInfo`] per entry, from which the file format, the command line,
/// its help and the editor's picker take their lists. A third average is one
/// more variant here, its entry in [`Average::ALL`] and [`Average::info`],
/// and its kernel in the schemes' dispatch (every `match` over it fails to
/// compile until it is decided).
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
pub enum Average {
    /// The paper's circle average ([`circle_average`](super::circle_average)).
    #[default]
    Circle,
    /// Lipovetsky's normal-consistent average
    /// ([`normal_consistent_average`](super::normal_consistent_average)):
    /// a point on a cubic Bézier with the curve's own normal.
    NormalConsistent,
}

/// What the rest of the program needs to know about one [`Average`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AverageInfo {
    /// The average described.
    pub average: Average,
    /// Its name in files and on the command line (`normal-consistent`).
    pub name: &'static str,
    /// Its label in the editor (`normal-consistent`).
    pub label: &'static str,
    /// One line saying what it is (the command line's help).
    pub summary: &'static str,
}

impl Average {
    /// Every average, in the order the editor and the help list them; the
    /// first is the default.
    pub const ALL: [Self; 2] = [Self::Circle, Self::NormalConsistent];

    /// The description of this average.
    #[must_use]
    pub fn info(self) -> AverageInfo {
        match self {
            Self::Circle => AverageInfo {
                average: self,
                name: "circle",
                label: "circle",
                summary: "the paper's circle average (default)",
            },
            Self::NormalConsistent => AverageInfo {
                average: self,
                name: "normal-consistent",
                label: "normal-consistent",
                summary: "Lipovetsky 2022: a cubic Bézier's point with its own normal",
            },
        }
    }

    /// The average named `name` in files and on the command line.
    ///
    /// ```
    /// use pnp_sketch::geom::Average;
    /// assert_eq!(Average::from_name("normal-consistent"), Some(Average::NormalConsistent));
    /// assert_eq!(Average::from_name("Circle"), None);
    /// ```
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|a| a.info().name == name)
    }

    /// The names of all averages as an English list for messages:
    /// `"circle" or "normal-consistent"`.
    #[must_use]
    pub fn list(quote: bool) -> String {
        english_list(Self::ALL.into_iter().map(|a| a.info().name), quote)
    }

    /// The names of the schemes that take an average, as a list.
    #[must_use]
    pub fn schemes_list() -> String {
        SchemeKind::list(
            SchemeKind::ALL.into_iter().filter(|k| k.info().averages),
            false,
        )
    }
}

impl SchemeKind {
    /// Every scheme, in the order the editor and the help list them.
    pub const ALL: [Self; 8] = [
        Self::Mlr,
        Self::M4pt,
        Self::Ds4pt,
        Self::Conic,
        Self::YangLr,
        Self::Yang4pt,
        Self::Llr,
        Self::L4pt,
    ];

    /// The description of this scheme.
    #[must_use]
    pub fn info(self) -> SchemeInfo {
        let lr = Some(1..=MAX_M);
        match self {
            Self::Mlr => SchemeInfo {
                kind: self,
                name: "mlr",
                label: "MLR",
                summary: "modified Lane–Riesenfeld of degree m (circle average)",
                m_range: lr,
                twin: Self::Llr,
                reads_normals: true,
                linear: false,
                own: true,
                averages: true,
            },
            Self::M4pt => SchemeInfo {
                kind: self,
                name: "m4pt",
                label: "M4Pt",
                summary: "modified 4-point, interpolating (circle average)",
                m_range: None,
                twin: Self::L4pt,
                reads_normals: true,
                linear: false,
                own: true,
                averages: true,
            },
            Self::Llr => SchemeInfo {
                kind: self,
                name: "llr",
                label: "LLR",
                summary: "linear Lane–Riesenfeld: the uniform B-spline of degree m",
                m_range: lr,
                twin: Self::Mlr,
                reads_normals: false,
                linear: true,
                own: false,
                averages: false,
            },
            Self::L4pt => SchemeInfo {
                kind: self,
                name: "l4pt",
                label: "L4Pt",
                summary: "linear 4-point of Dyn, Levin and Gregory",
                m_range: None,
                twin: Self::M4pt,
                reads_normals: false,
                linear: true,
                own: false,
                averages: false,
            },
            Self::Ds4pt => SchemeInfo {
                kind: self,
                name: "ds4pt",
                label: "DS4Pt",
                summary: "Dodgson–Sabin circle-preserving 4-point, on the points alone",
                m_range: None,
                // Its linear counterpart: evenly spaced collinear points get
                // the same midpoints.
                twin: Self::L4pt,
                reads_normals: false,
                linear: false,
                own: true,
                averages: false,
            },
            Self::Conic => SchemeInfo {
                kind: self,
                name: "conic",
                label: "Conic",
                summary: "conic-preserving interpolating, Bugel–Romani–Kosinka (a conic fitted per edge)",
                m_range: None,
                // Its linear counterpart among the interpolating 4-point
                // schemes.
                twin: Self::L4pt,
                reads_normals: true,
                linear: false,
                own: true,
                averages: false,
            },
            Self::YangLr => SchemeInfo {
                kind: self,
                name: "yang-lr",
                label: "Yang-LR",
                summary: "Yang's point-normal Lane–Riesenfeld of degree m (arcs to the new normal)",
                m_range: lr,
                twin: Self::Llr,
                reads_normals: true,
                linear: false,
                own: true,
                averages: false,
            },
            Self::Yang4pt => SchemeInfo {
                kind: self,
                name: "yang-4pt",
                label: "Yang-4Pt",
                summary: "Yang's point-normal 4-point, interpolating (arcs to the new normal)",
                m_range: None,
                twin: Self::L4pt,
                reads_normals: true,
                linear: false,
                own: true,
                averages: false,
            },
        }
    }

    /// The scheme named `name` in files and on the command line.
    ///
    /// ```
    /// use pnp_sketch::geom::SchemeKind;
    /// assert_eq!(SchemeKind::from_name("m4pt"), Some(SchemeKind::M4pt));
    /// assert_eq!(SchemeKind::from_name("M4PT"), None);
    /// ```
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.info().name == name)
    }

    /// The scheme of this kind with degree `m` (`None`: [`DEFAULT_M`] for MLR
    /// and LLR, nothing for the others).
    ///
    /// ```
    /// use pnp_sketch::geom::{Scheme, SchemeKind};
    /// assert_eq!(SchemeKind::Llr.with_m(None), Ok(Scheme::Llr { m: 3 }));
    /// assert!(SchemeKind::M4pt.with_m(Some(2)).is_err());
    /// assert!(SchemeKind::Mlr.with_m(Some(9)).is_err());
    /// ```
    ///
    /// # Errors
    /// [`SchemeParamError`] when `m` is given to a scheme without a degree or
    /// lies outside the scheme's range.
    pub fn with_m(self, m: Option<u32>) -> Result<Scheme, SchemeParamError> {
        let info = self.info();
        let m = match (&info.m_range, m) {
            (None, Some(_)) => return Err(SchemeParamError::TakesNoM { scheme: info.name }),
            (None, None) => 0,
            (Some(range), Some(m)) if !range.contains(&m) => {
                return Err(SchemeParamError::MOutOfRange {
                    scheme: info.name,
                    low: *range.start(),
                    high: *range.end(),
                });
            }
            (Some(_), m) => m.unwrap_or(DEFAULT_M),
        };
        Ok(self.scheme(m))
    }

    /// The scheme of this kind with degree `m`, unchecked (schemes without a
    /// degree ignore it).
    #[must_use]
    pub fn scheme(self, m: u32) -> Scheme {
        match self {
            Self::Mlr => Scheme::mlr(m),
            Self::M4pt => Scheme::m4pt(),
            Self::Llr => Scheme::Llr { m },
            Self::L4pt => Scheme::L4pt,
            Self::Ds4pt => Scheme::Ds4pt,
            Self::Conic => Scheme::Conic,
            Self::YangLr => Scheme::YangLr { m },
            Self::Yang4pt => Scheme::Yang4pt,
        }
    }

    /// The names of the schemes in `kinds` as an English list for messages:
    /// `"mlr or m4pt"`, `"mlr, m4pt or llr"`.
    #[must_use]
    pub fn list(kinds: impl IntoIterator<Item = Self>, quote: bool) -> String {
        english_list(kinds.into_iter().map(|k| k.info().name), quote)
    }

    /// The schemes a curve may have as its own ([`SchemeInfo::own`]).
    pub fn own() -> impl Iterator<Item = Self> {
        Self::ALL.into_iter().filter(|k| k.info().own)
    }

    /// The names of the schemes that take a degree `m`, as a list.
    #[must_use]
    pub fn with_degree_list() -> String {
        Self::list(
            Self::ALL.into_iter().filter(|k| k.info().m_range.is_some()),
            false,
        )
    }
}

impl Scheme {
    /// The same scheme with the average named `name` in files and on the
    /// command line ([`AverageInfo::name`]).
    ///
    /// ```
    /// use pnp_sketch::geom::{Average, Scheme};
    /// let nc = Scheme::m4pt().with_average_named("normal-consistent")?;
    /// assert_eq!(nc.average(), Some(Average::NormalConsistent));
    /// assert!(Scheme::L4pt.with_average_named("circle").is_err());
    /// assert!(Scheme::m4pt().with_average_named("bezier").is_err());
    /// # Ok::<(), pnp_sketch::geom::AverageParamError>(())
    /// ```
    ///
    /// # Errors
    /// [`AverageParamError`] for an unknown name or a scheme that takes no
    /// average ([`SchemeInfo::averages`]).
    pub fn with_average_named(self, name: &str) -> Result<Self, AverageParamError> {
        let average = Average::from_name(name).ok_or_else(|| AverageParamError::Unknown {
            name: name.to_owned(),
        })?;
        if !self.info().averages {
            return Err(AverageParamError::TakesNoAverage {
                scheme: self.name(),
            });
        }
        Ok(self.with_average(average))
    }
}

/// An average that does not fit ([`Scheme::with_average_named`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum AverageParamError {
    /// No average has this name.
    #[error("the average must be {}, not \"{name}\"", Average::list(true))]
    Unknown {
        /// The name given.
        name: String,
    },
    /// The scheme is built from no average that may be chosen.
    #[error("an average applies only to {}, not {scheme}", Average::schemes_list())]
    TakesNoAverage {
        /// The scheme's name.
        scheme: &'static str,
    },
}

/// `names` as an English list for messages, each in quotes when `quote`:
/// `a`, `a or b`, `a, b or c`.
fn english_list<'a>(names: impl IntoIterator<Item = &'a str>, quote: bool) -> String {
    let names: Vec<String> = names
        .into_iter()
        .map(|name| {
            if quote {
                format!("\"{name}\"")
            } else {
                name.to_owned()
            }
        })
        .collect();
    match names.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}

/// A degree `m` that does not fit the scheme ([`SchemeKind::with_m`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SchemeParamError {
    /// `m` was given to a scheme without a degree.
    #[error("m applies only to {}, not {scheme}", SchemeKind::with_degree_list())]
    TakesNoM {
        /// The scheme's name.
        scheme: &'static str,
    },
    /// `m` is outside the scheme's range.
    #[error("m must be an integer from {low} to {high}")]
    MOutOfRange {
        /// The scheme's name.
        scheme: &'static str,
        /// The smallest `m`.
        low: u32,
        /// The largest `m`.
        high: u32,
    },
}

/// How far one level reaches, for the incremental planner.
///
/// # Support, for the incremental planner
///
/// One level maps a window of `ℓ` pairs (treated as an open polygon) to the
/// next level's window. With the numbers of [`LevelSupport`]:
///
/// ```text
/// open length   2ℓ − 1 + open_extra          (closed: 2ℓ)
/// valid         [2v₀ + valid_lo, 2v₁ − valid_hi]
/// affected      [2a₀ − affected_lo, 2a₁ + affected_hi]
/// offset        2·off − closed_shift  (closed),  2·off  (open)
/// ```
///
/// and after the last level both intervals move by `final_reach`.
///
/// where *valid* are the window's pairs computed with the global arithmetic
/// (not touched by the window's artificial ends) and *affected* those that
/// depend on one changed control pair (see [`refine_update`](super::refine_update)).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LevelSupport {
    /// An open level maps `ℓ` pairs to `2ℓ − 1 + open_extra`.
    pub open_extra: usize,
    /// The valid interval loses this much at its start (`2v₀ + valid_lo`).
    pub valid_lo: usize,
    /// … and this much at its end (`2v₁ − valid_hi`).
    pub valid_hi: usize,
    /// The affected interval grows this much at its start (`2a₀ − affected_lo`).
    pub affected_lo: usize,
    /// … and this much at its end (`2a₁ + affected_hi`).
    pub affected_hi: usize,
    /// A closed level shifts the indices back by this much (`2·off − shift`).
    pub closed_shift: usize,
    /// After the last level, each output pair also reads this many
    /// neighbours on either side (valid shrinks and affected grows by it).
    pub final_reach: usize,
}

impl Scheme {
    /// Every scheme of [`SchemeKind::ALL`], those with a degree at each `m`
    /// from 1 to `max_m` (within their range), those that take an average
    /// with each of [`Average::ALL`]: what tests walk.
    ///
    /// ```
    /// use pnp_sketch::geom::Scheme;
    /// assert!(Scheme::every(2).contains(&Scheme::Llr { m: 2 }));
    /// ```
    #[must_use]
    pub fn every(max_m: u32) -> Vec<Self> {
        SchemeKind::ALL
            .into_iter()
            .flat_map(|k| match k.info().m_range {
                Some(range) => range
                    .filter(|&m| m <= max_m)
                    .map(|m| k.scheme(m))
                    .collect::<Vec<_>>(),
                None => vec![k.scheme(0)],
            })
            .flat_map(|s| match s.average() {
                Some(_) => Average::ALL.map(|a| s.with_average(a)).to_vec(),
                None => vec![s],
            })
            .collect()
    }

    /// The scheme's kind, without its parameter.
    #[must_use]
    pub fn kind(self) -> SchemeKind {
        match self {
            Self::Mlr { .. } => SchemeKind::Mlr,
            Self::M4pt { .. } => SchemeKind::M4pt,
            Self::Llr { .. } => SchemeKind::Llr,
            Self::L4pt => SchemeKind::L4pt,
            Self::Ds4pt => SchemeKind::Ds4pt,
            Self::Conic => SchemeKind::Conic,
            Self::YangLr { .. } => SchemeKind::YangLr,
            Self::Yang4pt => SchemeKind::Yang4pt,
        }
    }

    /// The description of the scheme's kind.
    #[must_use]
    pub fn info(self) -> SchemeInfo {
        self.kind().info()
    }

    /// How far one level of this scheme reaches (see
    /// [`LevelSupport`]).
    #[must_use]
    pub fn support(self) -> LevelSupport {
        match self {
            Self::Mlr { m, .. } | Self::Llr { m } | Self::YangLr { m } => {
                let s = m.saturating_sub(1) as usize;
                LevelSupport {
                    open_extra: s,
                    valid_lo: s,
                    valid_hi: 0,
                    affected_lo: 1,
                    affected_hi: m as usize,
                    closed_shift: s,
                    final_reach: 0,
                }
            }
            Self::M4pt { .. } | Self::L4pt | Self::Ds4pt | Self::Yang4pt => LevelSupport {
                open_extra: 0,
                valid_lo: 2,
                valid_hi: 2,
                affected_lo: 3,
                affected_hi: 3,
                closed_shift: 0,
                // DS4Pt's normals are the circles through each output pair
                // and its two neighbours.
                final_reach: usize::from(self == Self::Ds4pt),
            },
            // A new pair reads 3 neighbours beyond its edge's ends (the
            // largest patch): a 4-point level of reach 3.
            Self::Conic => LevelSupport {
                open_extra: 0,
                valid_lo: 6,
                valid_hi: 6,
                affected_lo: 7,
                affected_hi: 7,
                closed_shift: 0,
                final_reach: 0,
            },
        }
    }

    /// The number of pairs one level makes of `n ≥ 2` pairs: `2n` closed,
    /// `2n − 1 + open_extra` open (saturating).
    #[must_use]
    pub fn level_len(self, n: usize, closed: bool) -> usize {
        if closed {
            n.saturating_mul(2)
        } else {
            n.saturating_mul(2)
                .saturating_sub(1)
                .saturating_add(self.support().open_extra)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_found() {
        for k in SchemeKind::ALL {
            assert_eq!(SchemeKind::from_name(k.info().name), Some(k));
            assert_eq!(k.info().kind, k);
            assert_eq!(
                SchemeKind::ALL
                    .iter()
                    .filter(|o| o.info().label == k.info().label)
                    .count(),
                1
            );
        }
    }

    #[test]
    fn with_m_round_trips_kind_and_degree() {
        for k in SchemeKind::ALL {
            let s = k.with_m(None).unwrap();
            assert_eq!(s.kind(), k);
            assert_eq!(s.degree().is_some(), k.info().m_range.is_some());
        }
    }

    #[test]
    fn lists_read_as_english() {
        assert_eq!(
            SchemeKind::list([SchemeKind::Mlr, SchemeKind::M4pt], true),
            "\"mlr\" or \"m4pt\""
        );
        assert_eq!(SchemeKind::with_degree_list(), "mlr, yang-lr or llr");
    }
}
