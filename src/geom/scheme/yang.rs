//! Yang's point-normal schemes (`yang-lr`, `yang-4pt`): the averaging rule
//! [`yang_average`] and the levels that apply it with the masks of the
//! linear twins (LLR and L4Pt). The rule and its decided cases are in the
//! docs of [`yang_average`], the masks in those of
//! [`Scheme::YangLr`](super::Scheme::YangLr) and
//! [`Scheme::Yang4pt`](super::Scheme::Yang4pt).

use glam::DVec2;

use super::super::OPPOSITE_TOLERANCE;
use super::{GeomError, PARALLEL_MIN_PAIRS, Pnp};

/// Why [`yang_average`] is undefined.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum YangFailure {
    /// `|Σ wᵢ nᵢ| ≤` [`OPPOSITE_TOLERANCE`]: the weighted normals cancel,
    /// so there is no new normal.
    CancelledNormals,
    /// The normal of the pair at this position of the input is opposite to
    /// the new normal (`nᵢ · n* < 0` and `|nᵢ × n*| ≤`
    /// [`OPPOSITE_TOLERANCE`]): no arc turns from one to the other.
    Opposite(usize),
}

/// One arc of [`yang_average`]: from an old pair to the line of the new one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct YangArc {
    /// The old pair `(Pᵢ, nᵢ)` the arc starts at.
    pub from: Pnp,
    /// Its weight `wᵢ`.
    pub weight: f64,
    /// The signed radius `rᵢ = dᵢ / sᵢ` (`None`: `nᵢ = n*`, the arc is the
    /// straight segment from `Pᵢ` perpendicular to the line). Its centre is
    /// `Pᵢ − rᵢ nᵢ`.
    pub radius: Option<f64>,
    /// Where it ends, on the line `Q + s n*`: `Q + tᵢ n*`.
    pub end: DVec2,
    /// `tᵢ`, the end's offset along `n*` from `Q`.
    pub offset: f64,
}

/// Yang's point-normal rule with all its parts, for the average view:
/// what [`yang_average`] builds.
#[derive(Debug, Clone, PartialEq)]
pub struct YangConstruction {
    /// The linear point `Q = Σ wᵢ Pᵢ`.
    pub linear: DVec2,
    /// The new pair `(Q + (Σ wᵢ tᵢ) n*, n*)`.
    pub result: Pnp,
    /// One arc per old pair, in input order.
    pub arcs: Vec<YangArc>,
}

/// Yang's point-normal average of the pairs `Pᵢ = (pᵢ, nᵢ)` with affine
/// weights `wᵢ` (`Σ wᵢ = 1`, negative ones allowed), after Xunnian Yang,
/// "Point-Normal Subdivision Curves and Surfaces" (arXiv 2210.07974).
///
/// ```text
/// Q  = Σ wᵢ pᵢ                      the linear point
/// n* = N / |N|,  N = Σ wᵢ nᵢ         the linear normal, back on the unit circle
/// ```
///
/// From each old pair a circular arc starts at `pᵢ` with normal `nᵢ` and
/// turns until its normal is `n*`; it is the one whose end `Eᵢ` lies on the
/// line `Q + s n*` (the normal line of the new pair). With
/// `dᵢ = (pᵢ − Q) × n*`, `sᵢ = nᵢ × n*`, `cᵢ = nᵢ · n*`, its signed radius is
/// `rᵢ = dᵢ / sᵢ` (centre `pᵢ − rᵢ nᵢ`, end `Eᵢ = pᵢ − rᵢ nᵢ + rᵢ n*`), and
/// the end lies at
///
/// ```text
/// tᵢ = (Eᵢ − Q) · n* = (pᵢ − Q) · n* + rᵢ (1 − cᵢ)
///    = (pᵢ − Q) · n* + dᵢ sᵢ / (1 + cᵢ)        ((1 − cᵢ)(1 + cᵢ) = sᵢ²)
/// ```
///
/// and the new pair is `(Q + (Σ wᵢ tᵢ) n*, n*)`: the linear point moved
/// along the new normal by the weighted average of the arcs' ends. Since
/// `Σ wᵢ (pᵢ − Q) = 0`, the first term of `tᵢ` drops out of the sum; the
/// levels ([`refine`](crate::geom::refine)) add only `Σ wᵢ dᵢ sᵢ/(1 + cᵢ)`.
///
/// *Circles.* Pairs sampled from a circle of centre `C` and radius `R` with
/// its outward normals (`pᵢ = C + R nᵢ`) give `Q = C + R N`, so the line
/// passes through `C`, every arc is the circle itself (`rᵢ = R`) and every
/// end is `C + R n*`: the new pair is on the circle with its normal.
///
/// Decided cases:
/// * `nᵢ = n*` (parallel, the same way): the arc is the straight segment
///   from `pᵢ` across to the line, `tᵢ = (pᵢ − Q) · n*` (the limit of the
///   arcs as the normals close up; the second form of `tᵢ` gives it with
///   no division by zero, and stays accurate for nearly parallel normals).
/// * `nᵢ` opposite to `n*` (`cᵢ < 0`, `|sᵢ| ≤` [`OPPOSITE_TOLERANCE`]): no
///   arc turns from one to the other with its end on the line (or all do):
///   [`YangFailure::Opposite`], an error as for the circle average.
/// * `|N| ≤` [`OPPOSITE_TOLERANCE`] (the weighted normals cancel, e.g. two
///   opposite normals with weights ½): no new normal,
///   [`YangFailure::CancelledNormals`].
/// * Coincident points need nothing: no distance is divided by (`dᵢ = 0`
///   for a point on the line, and two pairs at one point are two arcs from
///   it).
/// * A single pair of weight 1 gives itself (`Q = p`, `n* = n`, `tᵢ = 0`).
///
/// ```
/// use pnp_sketch::geom::{DVec2, Pnp, yang_average};
/// // Two pairs on the unit circle, a quarter turn apart: the midpoint is on it.
/// let a = Pnp::new(DVec2::X, DVec2::X)?;
/// let b = Pnp::new(DVec2::Y, DVec2::Y)?;
/// let mid = yang_average(&[(0.5, a), (0.5, b)]).unwrap().result;
/// let diag = DVec2::new(1.0, 1.0).normalize();
/// assert!((mid.p - diag).length() < 1e-15 && (mid.n - diag).length() < 1e-15);
/// # Ok::<(), pnp_sketch::geom::GeomError>(())
/// ```
///
/// # Errors
/// [`YangFailure`] as decided above.
pub fn yang_average(pairs: &[(f64, Pnp)]) -> Result<YangConstruction, YangFailure> {
    let (q, n_new) = linear_part(pairs.iter().copied())?;
    let mut arcs = Vec::with_capacity(pairs.len());
    let mut t_sum = 0.0;
    for (i, &(weight, from)) in pairs.iter().enumerate() {
        let (d, s, c) = arc_terms(from, q, n_new);
        if c < 0.0 && s.abs() <= OPPOSITE_TOLERANCE {
            return Err(YangFailure::Opposite(i));
        }
        let offset = (from.p - q).dot(n_new) + d * s / (1.0 + c);
        t_sum += weight * offset;
        arcs.push(YangArc {
            from,
            weight,
            radius: (s != 0.0).then(|| d / s),
            end: q + offset * n_new,
            offset,
        });
    }
    Ok(YangConstruction {
        linear: q,
        result: Pnp {
            p: q + t_sum * n_new,
            n: n_new,
        },
        arcs,
    })
}

/// `(Q, n*)` of [`yang_average`].
#[inline]
fn linear_part(pairs: impl Iterator<Item = (f64, Pnp)>) -> Result<(DVec2, DVec2), YangFailure> {
    let (mut q, mut sum_n) = (DVec2::ZERO, DVec2::ZERO);
    for (w, a) in pairs {
        q += w * a.p;
        sum_n += w * a.n;
    }
    let len = sum_n.length();
    if len <= OPPOSITE_TOLERANCE {
        return Err(YangFailure::CancelledNormals);
    }
    Ok((q, sum_n / len))
}

/// `(dᵢ, sᵢ, cᵢ)` of [`yang_average`].
#[inline]
fn arc_terms(a: Pnp, q: DVec2, n_new: DVec2) -> (f64, f64, f64) {
    (
        (a.p - q).perp_dot(n_new),
        a.n.perp_dot(n_new),
        a.n.dot(n_new),
    )
}

/// Yang's rule for the new pair of one level of `scheme` (Yang-LR or
/// Yang-4Pt; `None` for the others, for fewer than 2 pairs or an edge
/// beyond the polygon) on the edge from pair `edge` to the next of the
/// pairs `pnps`: the new pair whose weights centre on that edge, built by
/// [`yang_average`] with its arcs (the average view draws them). Returns
/// its index in the level's output and the construction, whose `result` is
/// that output pair (to rounding).
///
/// The row chosen: Yang-4Pt's new pair `2·edge + 1`; Yang-LR of degree `m`
/// the row whose B-spline weights are centred on the edge's midpoint (for
/// odd `m` exactly, for even `m` the one nearer the edge's start), that is
/// the open level's output `2·edge + 1 + ⌊(m − 1)/2⌋`, a closed level's
/// `m − 1` before (cyclically).
#[must_use]
pub fn yang_edge_construction(
    pnps: &[Pnp],
    closed: bool,
    scheme: super::Scheme,
    edge: usize,
) -> Option<(usize, Result<YangConstruction, YangFailure>)> {
    let n = pnps.len();
    let edges = if closed { n } else { n.saturating_sub(1) };
    if n < 2 || edge >= edges {
        return None;
    }
    let (rows, j) = match scheme {
        super::Scheme::YangLr { m } => {
            if m == 0 {
                return None;
            }
            let rows = lr_rows(n, closed, m);
            let open_j = 2 * edge + 1 + (m as usize - 1) / 2;
            let j = if closed {
                (open_j + 2 * n - (m as usize - 1) % (2 * n)) % (2 * n)
            } else {
                open_j
            };
            (rows, j)
        }
        super::Scheme::Yang4pt => (four_point_rows(n, closed), 2 * edge + 1),
        super::Scheme::Mlr { .. }
        | super::Scheme::M4pt { .. }
        | super::Scheme::Llr { .. }
        | super::Scheme::L4pt
        | super::Scheme::Ds4pt
        | super::Scheme::Conic => return None,
    };
    let (start, w) = rows.get(j);
    let pairs: Vec<(f64, Pnp)> = w
        .iter()
        .enumerate()
        .map(|(k, &wk)| {
            let i = start + k as isize;
            let i = if closed { i.rem_euclid(n as isize) } else { i } as usize;
            (wk, pnps[i])
        })
        .collect();
    Some((j, yang_average(&pairs)))
}

/// The weights of one new pair over consecutive old pairs from `start`
/// (cyclic for a closed polygon): a row of the linear twin's level.
#[derive(Debug, Clone, PartialEq)]
struct Row {
    start: isize,
    w: Vec<f64>,
}

impl Row {
    fn unit(i: isize) -> Self {
        Self {
            start: i,
            w: vec![1.0],
        }
    }

    /// `α a + β b`.
    fn lin(a: &Self, alpha: f64, b: &Self, beta: f64) -> Self {
        let start = a.start.min(b.start);
        let end = (a.start + a.w.len() as isize).max(b.start + b.w.len() as isize);
        let mut w = vec![0.0; (end - start) as usize];
        for (k, x) in a.w.iter().enumerate() {
            w[(a.start - start) as usize + k] += alpha * x;
        }
        for (k, x) in b.w.iter().enumerate() {
            w[(b.start - start) as usize + k] += beta * x;
        }
        Self { start, w }
    }

    fn half(a: &Self, b: &Self) -> Self {
        Self::lin(a, 0.5, b, 0.5)
    }

    fn shifted(&self, by: isize) -> Self {
        Self {
            start: self.start + by,
            w: self.w.clone(),
        }
    }
}

/// The rows of one level: `head` and `tail` rows at an open polygon's ends,
/// and between them (and everywhere on a closed one) the two interior rows
/// by parity, `inner[e]` for the output index `e` (output `j = 2k + e` of
/// the interior starts `k` later).
struct Rows {
    n: usize,
    closed: bool,
    len: usize,
    head: Vec<Row>,
    tail: Vec<Row>,
    inner: [Row; 2],
    /// A closed output `j` is the open interior's `j + shift`.
    shift: usize,
}

impl Rows {
    /// From `open(ℓ)`, every row of the linear twin's level on an open
    /// polygon of `ℓ` pairs: `ends` rows at each end differ from the
    /// interior's, and a polygon of `template ≥ 2·ends` pairs shows them.
    fn new(
        n: usize,
        closed: bool,
        open: impl Fn(usize) -> Vec<Row>,
        ends: usize,
        template: usize,
        shift: usize,
    ) -> Self {
        let tmpl = open(template);
        let pick = |e: usize| {
            let j = ends + ((ends + e) % 2);
            let row = &tmpl[j];
            row.shifted(-((j / 2) as isize))
        };
        let inner = [pick(0), pick(1)];
        if closed {
            return Self {
                n,
                closed,
                len: 2 * n,
                head: Vec::new(),
                tail: Vec::new(),
                inner,
                shift,
            };
        }
        if n <= template {
            let head = open(n);
            return Self {
                n,
                closed,
                len: head.len(),
                head,
                tail: Vec::new(),
                inner,
                shift,
            };
        }
        let grow = (n - template) as isize;
        let len = tmpl.len() + 2 * (n - template);
        Self {
            n,
            closed,
            len,
            head: tmpl[..ends].to_vec(),
            tail: tmpl[tmpl.len() - ends..]
                .iter()
                .map(|r| r.shifted(grow))
                .collect(),
            inner,
            shift,
        }
    }

    /// The row of output `j`: its first old index and its weights.
    #[inline]
    fn get(&self, j: usize) -> (isize, &[f64]) {
        if j < self.head.len() {
            let r = &self.head[j];
            return (r.start, &r.w);
        }
        let from_end = self.len - j;
        if from_end <= self.tail.len() {
            let r = &self.tail[self.tail.len() - from_end];
            return (r.start, &r.w);
        }
        let j = if self.closed { j + self.shift } else { j };
        let r = &self.inner[j % 2];
        (r.start + (j / 2) as isize, &r.w)
    }

    /// The new pair of output `j` from the old pairs `src`; `Err` names the
    /// failure with the old pair's index.
    #[inline]
    fn pair(&self, src: &[Pnp], j: usize) -> Result<Pnp, YangFailure> {
        let (start, w) = self.get(j);
        let n = self.n as isize;
        // Inside the polygon (every open row, most closed ones) the indices
        // need no wrapping.
        let inside = !self.closed || (start >= 0 && start + w.len() as isize <= n);
        let at = |k: usize| -> usize {
            let i = start + k as isize;
            if inside {
                i as usize
            } else {
                i.rem_euclid(n) as usize
            }
        };
        if let [one] = w
            && *one == 1.0
        {
            return Ok(src[at(0)]);
        }
        let (q, n_new) = linear_part(w.iter().enumerate().map(|(k, &wk)| (wk, src[at(k)])))?;
        let mut t = 0.0;
        for (k, &wk) in w.iter().enumerate() {
            let a = src[at(k)];
            let (d, s, c) = arc_terms(a, q, n_new);
            if c < 0.0 && s.abs() <= OPPOSITE_TOLERANCE {
                return Err(YangFailure::Opposite(at(k)));
            }
            t += wk * (d * s / (1.0 + c));
        }
        Ok(Pnp {
            p: q + t * n_new,
            n: n_new,
        })
    }
}

/// Every row of one open LLR level of degree `m` on `n ≥ 2` pairs: the
/// level of `lane_riesenfeld_level` run on rows instead of pairs (midpoint
/// insertion, then `m − 1` steps that keep both ends and average the
/// couples between).
fn lr_open_rows(n: usize, m: u32) -> Vec<Row> {
    let mut q = Vec::with_capacity(2 * n + m as usize);
    for i in 0..n as isize - 1 {
        q.push(Row::unit(i));
        q.push(Row::half(&Row::unit(i), &Row::unit(i + 1)));
    }
    q.push(Row::unit(n as isize - 1));
    for _ in 1..m {
        let last = q[q.len() - 1].clone();
        for i in (1..q.len()).rev() {
            q[i] = Row::half(&q[i - 1], &q[i]);
        }
        q.push(last);
    }
    q
}

/// Every row of one open L4Pt level on `n ≥ 2` pairs: the old pairs kept,
/// `(−1, 9, 9, −1)/16` between, with the ghosts `2P₀ − P₁` and
/// `2Pₙ₋₁ − Pₙ₋₂` beyond the ends.
fn four_point_open_rows(n: usize) -> Vec<Row> {
    let n = n as isize;
    let at = |k: isize| {
        if k < 0 {
            Row::lin(&Row::unit(0), 2.0, &Row::unit(1), -1.0)
        } else if k >= n {
            Row::lin(&Row::unit(n - 1), 2.0, &Row::unit(n - 2), -1.0)
        } else {
            Row::unit(k)
        }
    };
    let mut rows = Vec::with_capacity(2 * n as usize);
    for i in 0..n - 1 {
        rows.push(Row::unit(i));
        let outer = Row::lin(&at(i - 1), -1.0 / 16.0, &at(i + 2), -1.0 / 16.0);
        let inner = Row::lin(&at(i), 9.0 / 16.0, &at(i + 1), 9.0 / 16.0);
        rows.push(Row::lin(&outer, 1.0, &inner, 1.0));
    }
    rows.push(Row::unit(n - 1));
    rows
}

/// The rows of one Yang-LR level of degree `m ≥ 1` on `n ≥ 2` pairs.
fn lr_rows(n: usize, closed: bool, m: u32) -> Rows {
    let ends = m as usize + 3;
    Rows::new(
        n,
        closed,
        |l| lr_open_rows(l, m),
        ends,
        ends + 6,
        m as usize - 1,
    )
}

/// The rows of one Yang-4Pt level on `n ≥ 2` pairs.
fn four_point_rows(n: usize, closed: bool) -> Rows {
    Rows::new(n, closed, four_point_open_rows, 4, 8, 0)
}

/// One level of Yang-LR of degree `m` from `src` (at least 2 pairs).
pub(super) fn yang_lr_level(
    src: &[Pnp],
    closed: bool,
    m: u32,
    out: &mut Vec<Pnp>,
) -> Result<(), (usize, YangFailure)> {
    run_rows(src, &lr_rows(src.len(), closed, m), out)
}

/// One level of Yang-4Pt from `src` (at least 2 pairs).
pub(super) fn yang_four_point_level(
    src: &[Pnp],
    closed: bool,
    out: &mut Vec<Pnp>,
) -> Result<(), (usize, YangFailure)> {
    run_rows(src, &four_point_rows(src.len(), closed), out)
}

/// Every output of `rows` into `out`; `Err((j, failure))` names the first
/// failing new pair `j`.
fn run_rows(src: &[Pnp], rows: &Rows, out: &mut Vec<Pnp>) -> Result<(), (usize, YangFailure)> {
    out.clear();
    if rows.len >= PARALLEL_MIN_PAIRS && rayon::current_num_threads() > 1 {
        use rayon::prelude::*;
        const BLOCK: usize = 8192;
        out.resize(rows.len, src[0]);
        let first = out
            .par_chunks_mut(BLOCK)
            .enumerate()
            .filter_map(|(b, chunk)| {
                for (k, slot) in chunk.iter_mut().enumerate() {
                    let j = b * BLOCK + k;
                    match rows.pair(src, j) {
                        Ok(q) => *slot = q,
                        Err(e) => return Some((j, e)),
                    }
                }
                None
            })
            .min_by_key(|(j, _)| *j);
        return first.map_or(Ok(()), Err);
    }
    for j in 0..rows.len {
        out.push(rows.pair(src, j).map_err(|e| (j, e))?);
    }
    Ok(())
}

/// `levels` levels of `level` from the validated pairs in `cur` (at least
/// 2), alternating between `cur` and `next` as the other schemes' levels do
/// (the last ends in `cur` for an even count, in `next` for an odd one);
/// each level goes to `visit` as it is made.
pub(super) fn by_levels<'a>(
    mut cur: &'a mut Vec<Pnp>,
    mut next: &'a mut Vec<Pnp>,
    closed: bool,
    levels: u32,
    mut visit: Option<super::Visit<'_>>,
    level: impl Fn(&[Pnp], bool, &mut Vec<Pnp>) -> Result<(), (usize, YangFailure)>,
) -> Result<(), GeomError> {
    for level_index in 1..=levels {
        level(cur, closed, next).map_err(|e| level_error(level_index, e))?;
        if let Some(visit) = &mut visit {
            visit(level_index, cur, next);
        }
        std::mem::swap(&mut cur, &mut next);
    }
    Ok(())
}

/// The refine error of a failed Yang level.
fn level_error(level: u32, (index, failure): (usize, YangFailure)) -> GeomError {
    match failure {
        YangFailure::CancelledNormals => GeomError::YangCancelledNormals { level, index },
        YangFailure::Opposite(pair) => GeomError::YangOppositeNormal { level, index, pair },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rows from the templates agree with the rows worked out on the
    /// whole polygon, at every length around the template's.
    #[test]
    fn template_rows_match_the_whole_level() {
        for m in 1..=8 {
            for n in 2..40 {
                let rows = lr_rows(n, false, m);
                let whole = lr_open_rows(n, m);
                assert_eq!(rows.len, whole.len());
                for (j, r) in whole.iter().enumerate() {
                    let (start, w) = rows.get(j);
                    assert_eq!((start, w), (r.start, &r.w[..]), "m={m} n={n} j={j}");
                }
            }
        }
        for n in 2..40 {
            let rows = four_point_rows(n, false);
            let whole = four_point_open_rows(n);
            assert_eq!(rows.len, whole.len());
            for (j, r) in whole.iter().enumerate() {
                assert_eq!(rows.get(j), (r.start, &r.w[..]), "n={n} j={j}");
            }
        }
    }
}
