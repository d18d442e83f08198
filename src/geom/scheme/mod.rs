//! The subdivision schemes: the modified Lane–Riesenfeld algorithm (MLR), the
//! modified 4-point scheme (M4Pt), their linear twins LLR and L4Pt, the
//! Dodgson–Sabin 4-point scheme and the conic scheme of Bugel, Romani and
//! Kosinka.
//!
//! The code is split along the schemes' parts: `kernels` holds the two
//! averages (circle and linear) with their lanes, `consistent` the
//! normal-consistent average's kernel, `lane_riesenfeld` the
//! MLR/LLR levels, `four_point` the 4-point levels, `conic` the conic
//! scheme's level, `floor` the 4-point pipeline without the averages (a
//! benchmark's floor).
//!
//! Each scheme's level is in the docs of [`Scheme`], the rule at the ends of
//! an open polygon and the limits in those of [`refine`], which render (this
//! module is private; `geom::Scheme` and `geom::refine` are the public
//! paths).

use std::fmt;

pub mod conic;
mod consistent;
mod dodgson_sabin;
mod floor;
mod four_point;
mod kernels;
mod lane_riesenfeld;
mod numbers;
#[cfg(test)]
mod tests;
mod yang;

use super::pnp::validated;
use super::{Average, GeomError, Pnp};
use conic::conic_level;
use consistent::NormalConsistent;
use dodgson_sabin::dodgson_sabin;
pub use floor::four_point_floor;
use four_point::{four_point_level, four_point_tiles};
use kernels::{Circle, Linear};
use lane_riesenfeld::{
    lane_riesenfeld_fused, lane_riesenfeld_open_tiles, lane_riesenfeld_tiles, sample_edges,
};
pub use yang::{YangArc, YangConstruction, YangFailure, yang_average, yang_edge_construction};

/// The largest refined polygon [`refine`](crate::geom::refine) will build: 2²⁶ pairs (2 GiB).
pub const MAX_REFINED_PAIRS: usize = 1 << 26;

/// A subdivision scheme for point-normal pairs.
///
/// # One level of each scheme
///
/// Write `⊙` for the circle average (modified schemes) or the linear average
/// (linear twins, see [`linear_average`](super::linear_average)); the two
/// families run the very same code with the average swapped. MLR and M4Pt
/// with [`Average::NormalConsistent`](super::Average::NormalConsistent) run
/// it too, with `⊙_½` the
/// [`normal_consistent_average`](super::normal_consistent_average) and the
/// weights outside `[0, 1]` (M4Pt's `−⅛`, its ghosts' `−1`) the circle
/// average's, as that average's docs decide.
///
/// **MLR / LLR of degree `m ≥ 1`** (the paper's Algorithm 1). From the pairs
/// `Pᵢ` of one level:
///
/// ```text
/// Q⁰₂ᵢ = Pᵢ,   Q⁰₂ᵢ₊₁ = Pᵢ ⊙_½ Pᵢ₊₁                (midpoint insertion)
/// Qᵏᵢ  = Qᵏ⁻¹ᵢ ⊙_½ Qᵏ⁻¹ᵢ₊₁,   k = 1, …, m − 1      (smoothing steps)
/// ```
///
/// and the next level is `Qᵐ⁻¹`. LLR of degree `m` is the uniform B-spline of
/// degree `m`; `m = 1` keeps the polygon, `m = 3` is the cubic B-spline.
///
/// **M4Pt / L4Pt** (Algorithm 2):
///
/// ```text
/// P'₂ᵢ = Pᵢ,   P'₂ᵢ₊₁ = (Pᵢ ⊙_{−⅛} Pᵢ₋₁) ⊙_½ (Pᵢ₊₁ ⊙_{−⅛} Pᵢ₊₂)
/// ```
///
/// With the linear average this is the classic 4-point scheme with weights
/// `(−1/16, 9/16, 9/16, −1/16)`.
///
/// **DS4Pt**, the circle-preserving 4-point scheme of Sabin and Dodgson
/// (2005), refines the *points* alone and reproduces every circle from
/// unevenly spaced samples. With `κ(p, q, r) = 2 (q − p) × (r − q) /
/// (|q − p| |r − p| |r − q|)` the signed curvature of the circle through three
/// points and `J` the turn by +90°, the new point between `b = Pᵢ` and
/// `c = Pᵢ₊₁` (neighbours `a = Pᵢ₋₁`, `d = Pᵢ₊₂`) is
///
/// ```text
/// κ̄ = (κ(a,b,c)·|bd| + κ(b,c,d)·|ac|) / (|ac| + |bd|)
/// μ = |ac|/|bd|,  s = κ̄²|bc|²/4,  H = s / (1 + √(1 − s))
/// λ = ((μ − 1)/(μ + 1)) / (1 − 2Hμ/(μ + 1)²)
/// D = c − b,  δ = |D|²
/// f_a = 1 / (1 + √(1 − κ̄²δ/4)),  f_b = λ² / (1 + √(1 − λ²κ̄²δ/4))
/// new = (b + c)/2 + (λ/2)·D − κ̄·(|D|/4)·(f_a − f_b)·J(D)
/// ```
///
/// the point on the circle of curvature `κ̄` through `b` and `c` whose
/// projection on the chord lies `λ|bc|/2` from its midpoint. Both roots have
/// non-negative arguments in exact arithmetic (rounding is clamped to 0), and
/// `|λ| < 1`. Collinear points give `κ̄ = 0` and stay on their line; evenly
/// spaced ones give `λ = 0`, the midpoint. The input normals are not read for
/// the points: the output normals are those of the circle through each refined
/// point and its two neighbours, turned to the side of the input normal of the
/// nearest control pair (so exactly radial on circle data). Two points that a
/// circle needs apart (neighbours, or two apart) that coincide are
/// [`GeomError::CoincidentPoints`]. A polygon of two pairs has no circle: it
/// gets the midpoints and the edge normal.
///
/// **Conic**, the conic-preserving interpolatory scheme of Bugel, Romani and
/// Kosinka (2024, Conis): each new pair lies on a conic fitted by weighted
/// least squares to the edge's pairs and their neighbours (points and
/// normals), where it meets the perpendicular ray from the edge's midpoint;
/// its normal is the conic's. An edge whose normals lean the same way gets an
/// inflection point instead when its neighbours bend opposite ways (the
/// circle average's midpoint otherwise), and a fit without a valid
/// intersection grows its patch, then falls back to the circle average's
/// midpoint. Every conic
/// sampled with its normals is reproduced. See
/// [`edge_conic`](crate::geom::edge_conic) for the rule and its decided cases.
///
/// **Yang-LR / Yang-4Pt**, Yang's point-normal versions of LLR and L4Pt
/// (Xunnian Yang, "Point-Normal Subdivision Curves and Surfaces", arXiv
/// 2210.07974): each new pair is [`yang_average`](crate::geom::yang_average)
/// of the old pairs with the weights `wᵢ` that the linear twin gives that new
/// point (the linear point `Q = Σ wᵢ Pᵢ`, the new normal `Σ wᵢ nᵢ`
/// normalised, `Q` moved along it by the weighted average of the ends of the
/// arcs from the old pairs). The weights are the linear twin's level as one
/// mask, not its binary steps: Yang-LR of degree `m` uses the uniform
/// B-spline's mask (weights `C(m+1, k)/2ᵐ` over every other old pair, e.g.
/// `(1, 6, 1)/8` and `(4, 4)/8` for `m = 3`), Yang-4Pt keeps the old pairs
/// and puts `(−1, 9, 9, −1)/16` between. An open polygon gets exactly its
/// linear twin's weights at the ends too: Yang-LR's repeated ends, Yang-4Pt's
/// ghosts `2P₀ − P₁` and `2Pₙ₋₁ − Pₙ₋₂` substituted into the mask (so the
/// first new pair has weights `(7, 10, −1)/16` over `P₀, P₁, P₂`). A weight-1
/// row (the kept pairs) copies its pair. Circles sampled with their normals
/// are reproduced at every level (see `yang_average`); the undefined cases
/// are [`GeomError::YangCancelledNormals`] and
/// [`GeomError::YangOppositeNormal`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Scheme {
    /// The modified Lane–Riesenfeld algorithm of degree `m ≥ 1`, with the
    /// circle average or another [`Average`](super::Average).
    Mlr {
        /// Degree: 1 inserts arc midpoints, each further step smooths once.
        m: u32,
        /// The binary average `⊙` its steps use (the circle average by
        /// default; files without the key get it).
        #[serde(default)]
        average: Average,
    },
    /// The modified 4-point scheme, interpolating, with the circle average
    /// or another [`Average`](super::Average).
    M4pt {
        /// The binary average `⊙` its steps use.
        #[serde(default)]
        average: Average,
    },
    /// The linear Lane–Riesenfeld algorithm of degree `m ≥ 1`: the uniform
    /// B-spline of degree `m`.
    Llr {
        /// Degree of the B-spline.
        m: u32,
    },
    /// The linear 4-point scheme of Dyn, Levin and Gregory, weights
    /// `(−1/16, 9/16, 9/16, −1/16)`.
    L4pt,
    /// The circle-preserving 4-point scheme of Sabin and Dodgson, on the
    /// points alone (interpolating); its normals are the three-point
    /// circles' (see DS4Pt in [`Scheme`]'s levels).
    Ds4pt,
    /// The conic-preserving interpolatory scheme of Bugel, Romani and
    /// Kosinka: each new pair on a conic fitted to the pairs around its edge
    /// (see [`edge_conic`](crate::geom::edge_conic)).
    Conic,
    /// Yang's point-normal Lane–Riesenfeld of degree `m ≥ 1`: LLR's masks
    /// through [`yang_average`](crate::geom::yang_average) (see Yang-LR in
    /// [`Scheme`]'s levels).
    YangLr {
        /// Degree of the B-spline whose mask it uses.
        m: u32,
    },
    /// Yang's point-normal 4-point scheme: L4Pt's masks through
    /// [`yang_average`](crate::geom::yang_average), interpolating.
    Yang4pt,
}

impl Scheme {
    /// MLR of degree `m` with the circle average (the paper's scheme).
    #[must_use]
    pub const fn mlr(m: u32) -> Self {
        Self::Mlr {
            m,
            average: Average::Circle,
        }
    }

    /// M4Pt with the circle average (the paper's scheme).
    #[must_use]
    pub const fn m4pt() -> Self {
        Self::M4pt {
            average: Average::Circle,
        }
    }

    /// The binary average of a scheme that takes one (MLR and M4Pt,
    /// [`SchemeInfo::averages`](super::SchemeInfo::averages)), `None` for
    /// the others.
    ///
    /// ```
    /// use pnp_sketch::geom::{Average, Scheme};
    /// assert_eq!(Scheme::m4pt().average(), Some(Average::Circle));
    /// assert_eq!(Scheme::L4pt.average(), None);
    /// ```
    #[must_use]
    pub fn average(self) -> Option<Average> {
        match self {
            Self::Mlr { average, .. } | Self::M4pt { average } => Some(average),
            _ => None,
        }
    }

    /// The same scheme with `average`; a scheme without an average choice
    /// comes back unchanged.
    ///
    /// ```
    /// use pnp_sketch::geom::{Average, Scheme};
    /// let nc = Scheme::mlr(3).with_average(Average::NormalConsistent);
    /// assert_eq!(nc.average(), Some(Average::NormalConsistent));
    /// assert_eq!(Scheme::Ds4pt.with_average(Average::NormalConsistent), Scheme::Ds4pt);
    /// ```
    #[must_use]
    pub fn with_average(self, average: Average) -> Self {
        match self {
            Self::Mlr { m, .. } => Self::Mlr { m, average },
            Self::M4pt { .. } => Self::M4pt { average },
            other => other,
        }
    }

    /// The scheme it is compared with by default ([`SchemeInfo::twin`](super::SchemeInfo::twin)):
    /// MLR ↔ LLR (same `m`) and M4Pt ↔ L4Pt.
    ///
    /// ```
    /// use pnp_sketch::geom::Scheme;
    /// assert_eq!(Scheme::mlr(3).twin(), Scheme::Llr { m: 3 });
    /// assert_eq!(Scheme::L4pt.twin(), Scheme::m4pt());
    /// ```
    #[must_use]
    pub fn twin(self) -> Self {
        // The twin keeps the degree where it has one.
        self.info()
            .twin
            .scheme(self.degree().unwrap_or(super::DEFAULT_M))
    }

    /// Whether this is a linear twin (LLR or L4Pt).
    #[must_use]
    pub fn is_linear(self) -> bool {
        self.info().linear
    }

    /// The lowercase name used by the file format and the CLI
    /// ([`SchemeInfo::name`](super::SchemeInfo::name)).
    #[must_use]
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// The degree `m` of a Lane–Riesenfeld scheme, `None` for the 4-point ones.
    #[must_use]
    pub fn degree(self) -> Option<u32> {
        match self {
            Self::Mlr { m, .. } | Self::Llr { m } | Self::YangLr { m } => Some(m),
            Self::M4pt { .. } | Self::L4pt | Self::Ds4pt | Self::Conic | Self::Yang4pt => None,
        }
    }
}

impl fmt::Display for Scheme {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.info().label)?;
        if let Some(m) = self.degree() {
            write!(f, " m={m}")?;
        }
        match self.average() {
            Some(average) if average != Average::default() => {
                write!(f, " ({})", average.info().label)
            }
            _ => Ok(()),
        }
    }
}

/// [`refined_len`] of a polygon of `n` pairs without corners.
#[must_use]
pub(crate) fn smooth_len(n: usize, closed: bool, scheme: Scheme, levels: u32) -> usize {
    if n < 2 {
        return n;
    }
    let mut len = n;
    for _ in 0..levels {
        len = scheme.level_len(len, closed);
        if len == usize::MAX {
            break;
        }
    }
    len
}

/// [`refine`] of the pairs `pnps` without corners.
pub(crate) fn refine_smooth(
    pnps: &[Pnp],
    closed: bool,
    scheme: Scheme,
    levels: u32,
) -> Result<Vec<Pnp>, GeomError> {
    // Not `refine_visiting` with a visitor that does nothing: for the
    // schemes that compute the result otherwise than level by level, that
    // refines every level but the last once more to hand it over.
    refine_core(pnps, closed, scheme, levels, None)
}

/// [`refine_visiting`] of the pairs `pnps` without corners.
pub(crate) fn visiting_smooth(
    pnps: &[Pnp],
    closed: bool,
    scheme: Scheme,
    levels: u32,
    mut visit: impl FnMut(u32, &[Pnp], &[Pnp]),
) -> Result<Vec<Pnp>, GeomError> {
    let by_levels_scheme = by_levels_scheme(scheme);
    if by_levels_scheme {
        return refine_core(pnps, closed, scheme, levels, Some(&mut visit));
    }
    let result = refine_core(pnps, closed, scheme, levels, None)?;
    if levels > 0 && result.len() >= 2 {
        let mut cur = validated(pnps)?;
        for level in 1..levels {
            let next = refine_core(&cur, closed, scheme, 1, None)?;
            visit(level, &cur, &next);
            cur = next;
        }
        visit(levels, &cur, &result);
    }
    Ok(result)
}

/// Whether `scheme` is made level by level (through `by_levels`, or tile
/// by tile), rather than in closed form (MLR/LLR m = 1 with the
/// circle or linear average, Dodgson–Sabin).
fn by_levels_scheme(scheme: Scheme) -> bool {
    match scheme {
        // m = 1 samples the circle average's arcs in closed form; the
        // normal-consistent average has none (each new pair brings its own
        // curve), so it goes level by level through the block kernels.
        Scheme::Mlr {
            average: Average::NormalConsistent,
            ..
        } => true,
        Scheme::Mlr { m, .. } | Scheme::Llr { m } => m >= 2,
        Scheme::M4pt { .. } | Scheme::L4pt | Scheme::Conic => true,
        Scheme::YangLr { .. } | Scheme::Yang4pt => true,
        Scheme::Ds4pt => false,
    }
}

/// Working memory that [`refine_into`](crate::geom::refine_into) keeps
/// from call to call: the refinement's levels alternate between the
/// caller's output and this buffer (the level before the last, at most half
/// the output, is made here), so that a caller that refines again and again
/// (a fit, an editor's cache) allocates nothing once both have grown to the
/// size of its refinements. (The 4-point and the closed Lane–Riesenfeld
/// schemes go tile by tile instead, their levels between in a few lanes of
/// the cache, and write only the last into the output.)
///
/// ```
/// use pnp_sketch::geom::{refine, refine_into, DVec2, Pnp, Polygon, RefineBuffers, Refined, Scheme};
/// let square: Vec<Pnp> = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)]
///     .into_iter()
///     .map(|(x, y)| Pnp::new(DVec2::new(x, y), DVec2::new(x, y)))
///     .collect::<Result<_, _>>()?;
/// let polygon = Polygon::new(&square, true);
/// let (mut buffers, mut fine) = (RefineBuffers::default(), Refined::default());
/// for levels in 1..=4 {
///     refine_into(polygon, Scheme::m4pt(), levels, &mut buffers, &mut fine)?;
///     assert_eq!(fine, refine(polygon, Scheme::m4pt(), levels)?);
/// }
/// # Ok::<(), pnp_sketch::geom::GeomError>(())
/// ```
#[derive(Debug, Clone, Default)]
pub struct RefineBuffers {
    /// The levels that do not end in the output.
    spare: Vec<Pnp>,
}

/// [`refine_smooth`] into `out` (whatever it held is replaced), with the
/// working memory of `buffers`: the same pairs, bit for bit, and the same
/// errors (`out` is then empty).
pub(crate) fn refine_smooth_into(
    pnps: &[Pnp],
    closed: bool,
    scheme: Scheme,
    levels: u32,
    buffers: &mut RefineBuffers,
    out: &mut Vec<Pnp>,
) -> Result<(), GeomError> {
    let result = refine_into_core(pnps, closed, scheme, levels, None, out, &mut buffers.spare);
    if result.is_err() {
        out.clear();
    }
    result
}

/// [`refine_smooth`] whose by-level schemes hand each level to `visit`, with the
/// level before the last (of the by-level schemes) in this thread's spare
/// buffer ([`SPARE`]), so that a refinement allocates only its result.
fn refine_core(
    pnps: &[Pnp],
    closed: bool,
    scheme: Scheme,
    levels: u32,
    visit: Option<Visit<'_>>,
) -> Result<Vec<Pnp>, GeomError> {
    // Taken out for the call, so that a refinement inside `visit` finds the
    // cell empty and works with a fresh buffer.
    let mut spare = SPARE.with(std::cell::Cell::take);
    let mut out = Vec::new();
    let result = refine_into_core(pnps, closed, scheme, levels, visit, &mut out, &mut spare);
    if spare.capacity() <= SPARE_MAX_PAIRS {
        spare.clear();
        SPARE.with(|cell| cell.set(spare));
    }
    result.map(|()| out)
}

/// The largest spare buffer a thread keeps between refinements (32 MiB).
const SPARE_MAX_PAIRS: usize = 1 << 20;

thread_local! {
    /// Each thread's spare level buffer for [`refine_core`]: what a
    /// refinement of up to 2²¹ pairs needs besides its result, kept from
    /// call to call so that it is neither allocated nor faulted in again.
    static SPARE: std::cell::Cell<Vec<Pnp>> = const { std::cell::Cell::new(Vec::new()) };
}

/// [`refine_core`] into `out`, with `spare` for the levels that do not end
/// in `out`; both keep their memory. On an error, `out` holds nothing
/// useful.
fn refine_into_core(
    pnps: &[Pnp],
    closed: bool,
    scheme: Scheme,
    levels: u32,
    visit: Option<Visit<'_>>,
    out: &mut Vec<Pnp>,
    spare: &mut Vec<Pnp>,
) -> Result<(), GeomError> {
    #[cfg(test)]
    tests::REFINEMENTS.with(|n| n.set(n.get() + 1));
    if scheme.degree() == Some(0) {
        return Err(GeomError::InvalidDegree);
    }
    let by_levels_scheme = by_levels_scheme(scheme);
    // The control polygon goes where its first use needs it: the levels of
    // a by-level scheme alternate between the two buffers so that the last
    // ends in `out`, so it starts there for an even count; the others read
    // it from `spare`; unrefined, it is the result.
    let n = pnps.len();
    // The 4-point levels and the Lane–Riesenfeld ones go tile by tile
    // (`four_point_tiles`, `lane_riesenfeld_tiles`,
    // `lane_riesenfeld_open_tiles`) where no one looks at the levels: the
    // control polygon stays apart from `out`.
    let tiles = by_levels_scheme
        && visit.is_none()
        && n >= 3
        && matches!(
            scheme,
            Scheme::M4pt { .. } | Scheme::L4pt | Scheme::Mlr { .. } | Scheme::Llr { .. }
        );
    let in_out = n < 2 || levels == 0 || (by_levels_scheme && levels.is_multiple_of(2) && !tiles);
    let (cur, next) = if in_out { (out, spare) } else { (spare, out) };
    validate_into(pnps, cur)?;
    let total = smooth_len(n, closed, scheme, levels);
    if total > MAX_REFINED_PAIRS {
        return Err(GeomError::TooManyPairs {
            requested: total,
            limit: MAX_REFINED_PAIRS,
        });
    }
    if n < 2 || levels == 0 {
        return Ok(());
    }
    if !by_levels_scheme {
        let out = next;
        if matches!(
            scheme,
            Scheme::Mlr {
                m: 1,
                average: Average::Circle
            } | Scheme::Llr { m: 1 }
        ) {
            // m = 1 needs no level-by-level recursion: see `arc_samples`.
            // (It makes its own room in `out`, or writes over a kept one.)
            let result = if scheme.is_linear() {
                sample_edges::<Linear>(cur, closed, levels, out)
            } else {
                sample_edges::<Circle>(cur, closed, levels, out)
            };
            return result.map_err(|index| failed_average(scheme, 1, 0, index));
        }
        return dodgson_sabin(cur, closed, levels, total, out).map_err(
            |(level, (index, other))| GeomError::CoincidentPoints {
                level,
                index,
                other,
            },
        );
    }
    // Room for the last level in `out`, and the one before in `spare`
    // where the levels are made as pairs. Tiles need no level before, and
    // make their own room in `out` or write over a kept one in place (see
    // `by_tiles`).
    let before_last = smooth_len(n, closed, scheme, levels - 1);
    if in_out {
        next.clear();
        cur.reserve(total.saturating_sub(cur.len()));
        next.reserve(before_last);
    } else if !tiles {
        next.clear();
        cur.reserve(before_last.saturating_sub(cur.len()));
        next.reserve(total);
    }
    // The by-level schemes' levels, each through `by_levels` (tile by tile
    // where `tiles`, level by level where a tile meets opposite normals).
    macro_rules! run {
        ($level:expr) => {
            by_levels(cur, next, closed, levels, visit, scheme, $level)
        };
        ($tiles:expr, $level:expr) => {
            if tiles {
                tiled(cur, next, closed, levels, scheme, $tiles, $level)
            } else {
                run!($level)
            }
        };
    }
    macro_rules! four_point {
        ($average:ty) => {
            run!(
                |src, out| four_point_tiles::<$average>(src, closed, levels, out),
                four_point_level::<$average>
            )
        };
    }
    macro_rules! lane_riesenfeld {
        ($average:ty, $m:expr) => {
            run!(
                |src, out| if closed {
                    lane_riesenfeld_tiles::<$average>(src, $m, levels, out)
                } else {
                    lane_riesenfeld_open_tiles::<$average>(src, $m, levels, out)
                },
                |src, closed, out| lane_riesenfeld_fused::<$average>(src, closed, $m, out)
            )
        };
    }
    match scheme {
        Scheme::Mlr {
            m,
            average: Average::Circle,
        } => lane_riesenfeld!(Circle, m),
        Scheme::Mlr {
            m,
            average: Average::NormalConsistent,
        } => lane_riesenfeld!(NormalConsistent, m),
        Scheme::Llr { m } => lane_riesenfeld!(Linear, m),
        Scheme::M4pt {
            average: Average::Circle,
        } => four_point!(Circle),
        Scheme::M4pt {
            average: Average::NormalConsistent,
        } => four_point!(NormalConsistent),
        Scheme::L4pt => four_point!(Linear),
        Scheme::Conic => run!(conic_level),
        Scheme::YangLr { m } => yang::by_levels(cur, next, closed, levels, visit, |s, c, o| {
            yang::yang_lr_level(s, c, m, o)
        }),
        Scheme::Yang4pt => yang::by_levels(
            cur,
            next,
            closed,
            levels,
            visit,
            yang::yang_four_point_level,
        ),
        Scheme::Ds4pt => Ok(()),
    }
}

/// `levels` levels of a by-level scheme from the validated pairs in `src`
/// into `out` by `tiles` (`four_point_tiles`, `lane_riesenfeld_tiles`), or
/// where a tile met opposite normals level by level through `level`, which
/// names the first (as [`by_levels`], whose buffers alternate so that the
/// last level ends in the first for an even count).
fn tiled(
    src: &mut Vec<Pnp>,
    out: &mut Vec<Pnp>,
    closed: bool,
    levels: u32,
    scheme: Scheme,
    tiles: impl FnOnce(&[Pnp], &mut Vec<Pnp>) -> Option<()>,
    level: impl Fn(&[Pnp], bool, &mut Vec<Pnp>) -> Result<(), StepError>,
) -> Result<(), GeomError> {
    if tiles(src, out).is_some() {
        return Ok(());
    }
    #[cfg(test)]
    tests::TILE_FALLBACKS.with(|n| n.set(n.get() + 1));
    if levels.is_multiple_of(2) {
        out.clone_from(src);
        by_levels(out, src, closed, levels, None, scheme, level)
    } else {
        by_levels(src, out, closed, levels, None, scheme, level)
    }
}

/// The pairs of `pnps` into `out`, normalised and validated as
/// [`Pnp::new`] does (the error names the index).
fn validate_into(pnps: &[Pnp], out: &mut Vec<Pnp>) -> Result<(), GeomError> {
    out.clear();
    for (index, q) in pnps.iter().enumerate() {
        out.push(Pnp::new(q.p, q.n).map_err(|e| match e {
            GeomError::NonFinite { .. } => GeomError::NonFinite { index },
            _ => GeomError::ZeroNormal { index },
        })?);
    }
    Ok(())
}

/// `levels` levels of `level` from the validated pairs in `cur` (at least
/// 2), alternating between `cur` and `next`: the last level ends in `cur`
/// for an even count, in `next` for an odd one. Each level goes to `visit`
/// as it is made.
#[allow(clippy::too_many_arguments)]
fn by_levels<'a>(
    mut cur: &'a mut Vec<Pnp>,
    mut next: &'a mut Vec<Pnp>,
    closed: bool,
    levels: u32,
    mut visit: Option<Visit<'_>>,
    scheme: Scheme,
    level: impl Fn(&[Pnp], bool, &mut Vec<Pnp>) -> Result<(), StepError>,
) -> Result<(), GeomError> {
    for level_index in 1..=levels {
        level(cur, closed, next)
            .map_err(|(step, index)| failed_average(scheme, level_index, step, index))?;
        if let Some(visit) = &mut visit {
            visit(level_index, cur, next);
        }
        std::mem::swap(&mut cur, &mut next);
    }
    Ok(())
}

/// The error of a failed average in `scheme`'s level `level`, step `step`,
/// at `index`: opposite normals for the circle and linear averages,
/// [`GeomError::RefineNormalConsistent`] for the normal-consistent one.
fn failed_average(scheme: Scheme, level: u32, step: u32, index: usize) -> GeomError {
    match scheme.average() {
        Some(Average::NormalConsistent) => GeomError::RefineNormalConsistent { level, step, index },
        _ => GeomError::RefineOppositeNormals { level, step, index },
    }
}

/// Levels at least this long are built by several threads when rayon has
/// more than one: MLR/LLR levels with m ≥ 2 and all 4-point levels
/// (measured faster on 2 cores for both averages). The m = 1 sampling goes
/// on threads only into a kept result that it writes over in place: into a
/// fresh one it would need its output filled up front to split it, which
/// costs more than the threads save.
const PARALLEL_MIN_PAIRS: usize = 1 << 16;

/// Where a level goes as it is made: `(level, level before, level)`.
type Visit<'a> = &'a mut dyn FnMut(u32, &[Pnp], &[Pnp]);

/// A failed average: (step, index in that step's input).
type StepError = (u32, usize);

/// Where a kernel writes its pairs, in order.
type Put<'a> = &'a mut dyn FnMut(Pnp);
