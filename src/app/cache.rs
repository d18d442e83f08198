//! The refined curves, cached per polygon, and the degenerate data found in
//! the control polygons.
//!
//! A curve is refined again only when its pairs, its settings or its resolved
//! number of levels (which follows the zoom for [`Levels::Auto`]) change.
//! When exactly one control pair changed (the drag case), only the refined
//! pairs it affects are recomputed, with [`geom::refine_update`], and only the
//! culling boxes ([`ChunkBox`]) of the chunks that hold them; see
//! [`CurveCache::plan`] for the precise rule.
//!
//! A curve with corners is refined as the chain of pieces between them
//! ([`Curve::refine`], [`geom::refine`]), and always **in full**:
//! [`geom::refine_update`] knows nothing of pieces, so every change of such a
//! curve is a full recompute (a piece is short, and corners are few).

use super::document::Touched;
use crate::drawing::{Curve, Levels, edge_count, edge_length, longest_edge};
use crate::geom::{self, Corner, DVec2, GeomError, Pnp, RefinedSpan, Scheme};

/// How many refined pairs one curve may have at [`Levels::Auto`].
pub const AUTO_BUDGET: usize = 1 << 17;

/// The deepest fixed level the editor offers.
pub const MAX_FIXED_LEVELS: u32 = 12;

/// What is wrong with one control edge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Problem {
    /// The normals at the edge's two ends are opposite (θ = π): the circle
    /// average is undefined.
    OppositeNormals,
    /// The edge's two points coincide.
    CoincidentPoints,
}

/// A problem at the control edge from point `edge` to the next one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EdgeIssue {
    /// The index of the edge's first point.
    pub edge: usize,
    /// What is wrong.
    pub problem: Problem,
}

/// How many refined segments one culling chunk holds (see [`ChunkBox`]).
pub const CHUNK: usize = 256;

/// The canvas-space extent of one chunk of a refined polyline: segments
/// `k·CHUNK .. (k+1)·CHUNK` (a closed curve's last segment runs back to pair
/// 0). The canvas draws only the chunks whose box meets the view.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ChunkBox {
    /// The lower-left corner of the chunk's points, in canvas units.
    pub min_canvas: DVec2,
    /// The upper-right corner, in canvas units.
    pub max_canvas: DVec2,
    /// The chunk's polyline length, in canvas units (the dash phase of the
    /// chunks after it).
    pub len_canvas: f64,
}

impl ChunkBox {
    /// The box and length of the polyline through `points`.
    fn of(points: impl Iterator<Item = DVec2>) -> Self {
        let mut min_canvas = DVec2::splat(f64::INFINITY);
        let mut max_canvas = DVec2::splat(f64::NEG_INFINITY);
        let mut len_canvas = 0.0;
        let mut prev: Option<DVec2> = None;
        for p in points {
            min_canvas = min_canvas.min(p);
            max_canvas = max_canvas.max(p);
            if let Some(q) = prev {
                len_canvas += q.distance(p);
            }
            prev = Some(p);
        }
        Self {
            min_canvas,
            max_canvas,
            len_canvas,
        }
    }

    /// Whether the box meets the canvas rectangle `lo_canvas..hi_canvas`.
    #[must_use]
    pub fn meets(&self, lo_canvas: DVec2, hi_canvas: DVec2) -> bool {
        self.min_canvas.cmple(hi_canvas).all() && self.max_canvas.cmpge(lo_canvas).all()
    }
}

/// The number of segments of a refined polyline of `len` pairs, drawn
/// closed (`closed`) or open.
#[must_use]
pub fn segment_count(len: usize, closed: bool) -> usize {
    if len < 2 {
        0
    } else if closed {
        len
    } else {
        len - 1
    }
}

/// One refined curve.
#[derive(Debug, Clone, Default)]
pub struct Refined {
    /// The refined pairs (all finite). Empty when nothing could be refined.
    pub pnps: Vec<Pnp>,
    /// The number of levels actually shown: fewer than asked when a deeper
    /// level failed.
    pub levels: u32,
    /// Why the asked-for level could not be reached, if it could not.
    pub error: Option<GeomError>,
    /// Whether the polyline is drawn closed (last pair back to the first).
    pub closed: bool,
    /// The indices in [`Refined::pnps`] of the curve's corners
    /// ([`geom::RefinedCorner::index`]), sorted: where the analysis takes no
    /// curvature. Empty for a smooth curve.
    pub corners: Vec<usize>,
    /// The culling boxes of the polyline's chunks of [`CHUNK`] segments.
    pub chunks: Vec<ChunkBox>,
    /// Which version of the pairs this is: unique among all refined curves
    /// of the run (0 only for an empty default), new at every change, so
    /// that what is derived from the pairs (the curvature comb) knows when
    /// to follow.
    pub revision: u64,
    /// The revision before the last change and the pairs that change
    /// rewrote, when it was an incremental update (`None` after a full
    /// recompute).
    pub last_change: Option<(u64, RefinedSpan)>,
}

/// A revision number not given out before (see [`Refined::revision`]).
fn next_revision() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

impl Refined {
    /// The curve refined afresh, into the memory of `reuse` (the pairs it
    /// replaces) with the working memory of `buffers`, so that a full
    /// recompute of a curve of the same size allocates nothing: a fresh
    /// result of 1.6 million pairs (51 MB) came from new pages at every
    /// recompute, which took twice the time (48 against 24 ms, measured).
    fn compute(
        curve: &Curve,
        scheme: Scheme,
        levels: u32,
        buffers: &mut geom::RefineBuffers,
        reuse: Vec<Pnp>,
    ) -> Self {
        // Through the corners: the chain of pieces between them (with no
        // corners, exactly `geom::refine`).
        let mut chain = geom::Refined {
            pnps: reuse,
            corners: Vec::new(),
        };
        let mut refine = |levels: u32, chain: &mut geom::Refined| {
            geom::refine_into(curve.polygon(), scheme, levels, buffers, chain)
        };
        let corners: Vec<usize>;
        let mut out = match refine(levels, &mut chain) {
            Ok(()) => {
                corners = chain.corners.iter().map(|c| c.index).collect();
                Self::finite(chain.pnps, levels, None)
            }
            Err(error) => {
                // Show the deepest level that still works.
                let ok_levels = match &error {
                    GeomError::RefineOppositeNormals { level, .. } => level.saturating_sub(1),
                    GeomError::InPiece { source, .. } => match **source {
                        GeomError::RefineOppositeNormals { level, .. } => level.saturating_sub(1),
                        _ => 0,
                    },
                    _ => 0,
                };
                // (On an error `refine_into` leaves the chain empty.)
                let _ = refine(ok_levels, &mut chain);
                corners = chain.corners.iter().map(|c| c.index).collect();
                let pnps = chain.pnps;
                Self::finite(pnps, ok_levels, Some(error))
            }
        };
        out.closed = drawn_closed(curve);
        if !out.pnps.is_empty() {
            out.corners = corners;
        }
        out.revision = next_revision();
        out.chunks = (0..segment_count(out.pnps.len(), out.closed).div_ceil(CHUNK))
            .map(|k| out.chunk_box(k))
            .collect();
        out
    }

    fn finite(pnps: Vec<Pnp>, levels: u32, error: Option<GeomError>) -> Self {
        if pnps.iter().all(Pnp::is_finite) {
            Self {
                pnps,
                levels,
                error,
                ..Self::default()
            }
        } else {
            Self {
                error: error.or(Some(GeomError::NonFinite { index: 0 })),
                ..Self::default()
            }
        }
    }

    /// The points of chunk `k`: pairs `k·CHUNK ..= (k+1)·CHUNK`, cut at the
    /// last segment, wrapping to pair 0 when closed.
    pub fn chunk_points(&self, k: usize) -> impl Iterator<Item = DVec2> + '_ {
        let len = self.pnps.len();
        let segments = segment_count(len, self.closed);
        let lo = (k * CHUNK).min(segments);
        let hi = ((k + 1) * CHUNK).min(segments);
        let count = if hi > lo { hi - lo + 1 } else { 0 };
        (lo..lo + count).map(move |i| self.pnps[if i >= len { i - len } else { i }].p)
    }

    fn chunk_box(&self, k: usize) -> ChunkBox {
        ChunkBox::of(self.chunk_points(k))
    }

    /// Rewrites the pairs of `span` (from [`geom::refine_update`]) into the
    /// chunk boxes that hold segments touching them. `false` when a rewritten
    /// pair is not finite (then a full recompute is due).
    fn after_update(&mut self, span: RefinedSpan) -> bool {
        let segments = segment_count(self.pnps.len(), self.closed);
        if segments == 0 || span.is_everything() {
            self.chunks = (0..segments.div_ceil(CHUNK))
                .map(|k| self.chunk_box(k))
                .collect();
            return self.pnps.iter().all(Pnp::is_finite);
        }
        let last_chunk = (segments - 1) / CHUNK;
        for r in span.ranges() {
            if r.is_empty() {
                continue;
            }
            if !self.pnps[r.clone()].iter().all(Pnp::is_finite) {
                return false;
            }
            // Pair i is an end of segments i − 1 and i.
            let seg_lo = r.start.checked_sub(1);
            if seg_lo.is_none() && self.closed {
                self.chunks[last_chunk] = self.chunk_box(last_chunk);
            }
            let seg_lo = seg_lo.unwrap_or(0).min(segments - 1);
            let seg_hi = (r.end - 1).min(segments - 1);
            for k in seg_lo / CHUNK..=seg_hi / CHUNK {
                self.chunks[k] = self.chunk_box(k);
            }
        }
        true
    }

    /// Brings `self` (the refinement of `old`) to the refinement of `curve`,
    /// which differs from `old` only at pair `changed`; `false` when that
    /// cannot be done incrementally (the caller recomputes in full).
    fn update_one(&mut self, curve: &Curve, scheme: Scheme, levels: u32, changed: usize) -> bool {
        if self.error.is_some() || self.levels != levels {
            return false;
        }
        match geom::refine_update(
            &curve.pnps,
            curve.closed,
            scheme,
            levels,
            changed,
            &mut self.pnps,
        ) {
            Ok(span) => {
                let done = self.after_update(span);
                if done {
                    self.last_change = Some((self.revision, span));
                    self.revision = next_revision();
                }
                done
            }
            Err(_) => false,
        }
    }
}

/// Whether the canvas draws `curve`'s refined polyline closed.
fn drawn_closed(curve: &Curve) -> bool {
    curve.closed && curve.pnps.len() > 2
}

#[derive(Debug, Clone, PartialEq)]
struct Key {
    pnps: Vec<Pnp>,
    closed: bool,
    scheme: Scheme,
    /// The comparison scheme ([`Curve::comparison_scheme`]) `comparison` was
    /// refined by.
    comparison: Scheme,
    levels: u32,
    /// The corners the curves were refined with.
    corners: Vec<Corner>,
}

/// What the caller knows of how a curve changed since its cache's last
/// update (see [`CurveCache::plan_with`]). The cache learns it from the
/// document's record of what its edits may have touched ([`Change::of`] a
/// [`Touched`]), so that a frame in which one pair of one polygon moved does
/// not compare every pair of every polygon.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Change {
    /// Nothing changed.
    Nothing,
    /// At most this pair changed: the length and the settings are the same.
    Pair(usize),
    /// Not known: every pair is compared.
    Unknown,
}

impl Change {
    /// What `touched`, the document's record since the last frame, says of
    /// how curve `curve_ix` changed.
    #[must_use]
    pub fn of(touched: Touched, curve_ix: usize) -> Self {
        match touched {
            Touched::Nothing => Self::Nothing,
            Touched::Pair { curve_ix: c, index } if c == curve_ix => Self::Pair(index),
            Touched::Pair { curve_ix: c, .. } | Touched::Curve(c) if c != curve_ix => Self::Nothing,
            Touched::Pair { .. } | Touched::Curve(_) | Touched::Anything => Self::Unknown,
        }
    }
}

/// What [`CurveCache::update`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Update {
    /// Nothing changed: nothing was recomputed.
    Fresh,
    /// One control pair changed: only the refined pairs it affects were
    /// recomputed ([`geom::refine_update`]), and only their chunk boxes.
    Incremental {
        /// The control pair that changed.
        changed: usize,
    },
    /// Everything was recomputed.
    Full,
}

impl Update {
    /// Whether anything was recomputed.
    #[must_use]
    pub fn recomputed(self) -> bool {
        self != Self::Fresh
    }
}

/// The cached refinements and issues of one curve.
#[derive(Debug, Clone, Default)]
pub struct CurveCache {
    key: Option<Key>,
    /// The curve by its own (modified) scheme.
    pub modified: Refined,
    /// The curve by its comparison scheme ([`Curve::comparison_scheme`]: the
    /// linear twin of its scheme unless the curve chooses another).
    pub comparison: Refined,
    /// Degenerate control edges.
    pub issues: Vec<EdgeIssue>,
    /// The coordinate scale of the issues' coincidence test.
    scale: f64,
    /// How many updates were incremental, and how many full (for tests and
    /// the status of the cache).
    pub counts: UpdateCounts,
    /// The working memory of the full recomputes (see
    /// [`geom::RefineBuffers`]).
    buffers: geom::RefineBuffers,
    /// The zoom (physical pixels per canvas unit) and the levels the curve was
    /// last resolved to, for [`CurveCache::levels_for`] (`None` after a fixed
    /// level).
    resolved: Option<Resolved>,
    /// The longest control edge when the levels were last resolved (`None`
    /// when not known).
    longest: Option<Longest>,
}

/// The levels [`CurveCache::levels_for`] last gave for an automatic level.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Resolved {
    /// At this zoom (physical pixels per canvas unit).
    pixels_per_unit: f64,
    /// The levels resolved for that zoom.
    levels: u32,
}

/// The longest control edge of the curve as [`CurveCache::levels_for`] last
/// saw it: its length in canvas units, and which edge it is (`None` for a
/// polygon without edges).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Longest {
    len: f64,
    edge: Option<usize>,
}

impl Longest {
    fn of(curve: &Curve) -> Self {
        match longest_edge(&curve.pnps, curve.closed) {
            Some((len, edge)) => Self {
                len,
                edge: Some(edge),
            },
            None => Self {
                len: 0.0,
                edge: None,
            },
        }
    }

    /// The longest edge of `curve`, which was `self` before pair `changed`
    /// moved: only the (at most two) edges at `changed` are measured, unless
    /// the longest one was among them and got shorter.
    fn after(self, curve: &Curve, changed: usize) -> Self {
        let n = curve.pnps.len();
        let edges = edge_count(n, curve.closed);
        if changed >= n {
            return Self::of(curve);
        }
        let before = changed.checked_sub(1).or((edges == n).then(|| n - 1));
        let after = (changed < edges).then_some(changed);
        let mut best: Option<(f64, usize)> = None;
        for edge in [before, after].into_iter().flatten() {
            let len = edge_length(&curve.pnps, edge);
            if !len.is_nan() && best.is_none_or(|(b, _)| len > b) {
                best = Some((len, edge));
            }
        }
        let touched_longest = self.edge.is_some() && (self.edge == before || self.edge == after);
        match best {
            Some((len, edge)) if len >= self.len => Self {
                len,
                edge: Some(edge),
            },
            _ if touched_longest => Self::of(curve),
            _ => self,
        }
    }
}

/// How many times a [`CurveCache`] recomputed, by kind.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct UpdateCounts {
    /// Updates by [`geom::refine_update`] of one changed pair.
    pub incremental: u64,
    /// Full recomputes.
    pub full: u64,
}

impl CurveCache {
    /// The levels to refine `curve` by at `pixels_per_unit`.
    ///
    /// While `hold` (a drag is in progress) and the zoom is the one of the last
    /// call, an automatic level stays where it was: a dragged point that
    /// lengthens the longest edge would otherwise flip the level back and forth
    /// across a boundary, and every flip is a full recompute. The level
    /// follows again at the next frame without `hold`.
    ///
    /// The automatic level depends on the polygon through its longest edge
    /// only, which is kept from call to call: `change` (what changed since
    /// the last call) says which edges to measure again, so that one moved
    /// pair costs two edge lengths, not a pass over the polygon (unless the
    /// longest edge was one of them and got shorter). While a drag holds the
    /// level, nothing is measured.
    pub fn levels_for(
        &mut self,
        curve: &Curve,
        pixels_per_unit: f64,
        hold: bool,
        change: Change,
    ) -> u32 {
        if let Levels::Fixed(levels) = curve.levels {
            self.resolved = None;
            self.longest = None;
            return levels.min(MAX_FIXED_LEVELS);
        }
        if hold
            && let Some(r) = self.resolved
            && r.pixels_per_unit == pixels_per_unit
        {
            // Held: the longest edge is not needed until the drag ends, and
            // is measured again then.
            if change != Change::Nothing {
                self.longest = None;
            }
            return r.levels;
        }
        let longest = match (self.longest, change) {
            (Some(l), Change::Nothing) => l,
            (Some(l), Change::Pair(changed)) => l.after(curve, changed),
            _ => Longest::of(curve),
        };
        debug_assert_eq!(
            longest.len.to_bits(),
            Longest::of(curve).len.to_bits(),
            "the longest edge kept through {change:?} is not the curve's"
        );
        self.longest = Some(longest);
        let levels = Levels::auto_levels(
            longest.len,
            curve.pnps.len(),
            curve.closed,
            curve.budget_scheme(),
            pixels_per_unit,
            AUTO_BUDGET,
        );
        self.resolved = Some(Resolved {
            pixels_per_unit,
            levels,
        });
        levels
    }

    /// What [`CurveCache::update`] would do for `curve` at `levels` levels:
    /// precise invalidation. One changed pair (a moved point or a turned
    /// normal) with the same scheme, levels, closedness and length is
    /// incremental; anything else (insert, delete, scheme, level or
    /// closedness change, several pairs) is a full recompute.
    ///
    /// This compares every pair with the cached ones; [`CurveCache::plan_with`]
    /// skips that when the caller knows what changed.
    #[must_use]
    pub fn plan(&self, curve: &Curve, levels: u32) -> Update {
        self.plan_with(curve, levels, Change::Unknown)
    }

    /// [`CurveCache::plan`], told what changed since the last update: with
    /// [`Change::Nothing`] no pair is compared, with [`Change::Pair`] only
    /// that one. The answer is the same as [`CurveCache::plan`]'s whenever
    /// `change` is true, which debug builds check (so every editor test
    /// checks the edits' [`Touched`] records).
    #[must_use]
    pub fn plan_with(&self, curve: &Curve, levels: u32, change: Change) -> Update {
        let Some(k) = &self.key else {
            return Update::Full;
        };
        if k.levels != levels
            || k.closed != curve.closed
            || k.scheme != curve.scheme
            || k.comparison != curve.comparison_scheme()
            || k.pnps.len() != curve.pnps.len()
            || k.corners != curve.corners
        {
            return Update::Full;
        }
        let plan = match change {
            Change::Nothing => Update::Fresh,
            Change::Pair(changed) => match (k.pnps.get(changed), curve.pnps.get(changed)) {
                (Some(a), Some(b)) if same_bits(a, b) => Update::Fresh,
                (Some(_), Some(_)) => Update::Incremental { changed },
                _ => Update::Full,
            },
            Change::Unknown => {
                let mut diff = changed_pairs(&k.pnps, &curve.pnps);
                match (diff.next(), diff.next()) {
                    (None, _) => Update::Fresh,
                    (Some(changed), None) => Update::Incremental { changed },
                    (Some(_), Some(_)) => Update::Full,
                }
            }
        };
        // A curve with corners refines in full (see the module docs).
        let plan = match plan {
            Update::Incremental { .. } if !curve.corners.is_empty() => Update::Full,
            plan => plan,
        };
        debug_assert!(
            change == Change::Unknown || plan == self.plan_with(curve, levels, Change::Unknown),
            "{change:?} does not describe the change of the curve"
        );
        plan
    }

    /// Brings the cache up to date for `curve` at `levels` levels, and says
    /// how (see [`CurveCache::plan`]).
    pub fn update(&mut self, curve: &Curve, levels: u32) -> Update {
        let plan = self.plan(curve, levels);
        self.apply(curve, levels, plan)
    }

    /// [`CurveCache::update`], told what changed since the last update (see
    /// [`CurveCache::plan_with`]).
    pub fn update_with(&mut self, curve: &Curve, levels: u32, change: Change) -> Update {
        let plan = self.plan_with(curve, levels, change);
        self.apply(curve, levels, plan)
    }

    /// Carries out `plan`, which must be [`CurveCache::plan`] for the same
    /// arguments; returns what was done (an incremental plan that cannot be
    /// carried out, say because the new pair makes opposite normals, falls
    /// back to a full recompute).
    pub fn apply(&mut self, curve: &Curve, levels: u32, plan: Update) -> Update {
        match plan {
            Update::Fresh => return Update::Fresh,
            Update::Incremental { changed } => {
                let done = self
                    .modified
                    .update_one(curve, curve.scheme, levels, changed)
                    && self.comparison.update_one(
                        curve,
                        curve.comparison_scheme(),
                        levels,
                        changed,
                    );
                if done && let Some(k) = &mut self.key {
                    let old = std::mem::replace(&mut k.pnps[changed], curve.pnps[changed]);
                    update_edge_issues(
                        &mut self.issues,
                        &mut self.scale,
                        &curve.pnps,
                        curve.closed,
                        changed,
                        old,
                    );
                    self.counts.incremental += 1;
                    return plan;
                }
            }
            Update::Full => {}
        }
        let buffers = &mut self.buffers;
        let reuse = std::mem::take(&mut self.modified.pnps);
        self.modified = Refined::compute(curve, curve.scheme, levels, buffers, reuse);
        let comparison = curve.comparison_scheme();
        let reuse = std::mem::take(&mut self.comparison.pnps);
        self.comparison = Refined::compute(curve, comparison, levels, buffers, reuse);
        self.issues = edge_issues(&curve.pnps, curve.closed);
        self.scale = coord_scale(&curve.pnps);
        self.counts.full += 1;
        match &mut self.key {
            // Reuse the key's allocation: no per-frame growth while dragging.
            Some(k) => {
                k.pnps.clone_from(&curve.pnps);
                k.closed = curve.closed;
                k.scheme = curve.scheme;
                k.comparison = comparison;
                k.levels = levels;
                k.corners.clone_from(&curve.corners);
            }
            None => {
                self.key = Some(Key {
                    pnps: curve.pnps.clone(),
                    closed: curve.closed,
                    scheme: curve.scheme,
                    comparison,
                    levels,
                    corners: curve.corners.clone(),
                });
            }
        }
        Update::Full
    }

    /// The heap bytes the cache holds (refined pairs, chunk boxes, key),
    /// for memory checks.
    #[must_use]
    pub fn heap_bytes(&self) -> usize {
        let refined = |r: &Refined| {
            r.pnps.capacity() * std::mem::size_of::<Pnp>()
                + r.chunks.capacity() * std::mem::size_of::<ChunkBox>()
        };
        refined(&self.modified)
            + refined(&self.comparison)
            + self.issues.capacity() * std::mem::size_of::<EdgeIssue>()
            + self
                .key
                .as_ref()
                .map_or(0, |k| k.pnps.capacity() * std::mem::size_of::<Pnp>())
    }
}

/// The levels to refine `curve` by at `pixels_per_unit` physical pixels per
/// canvas unit.
#[must_use]
pub fn resolve_levels(curve: &Curve, pixels_per_unit: f64) -> u32 {
    match curve.levels {
        Levels::Fixed(l) => l.min(MAX_FIXED_LEVELS),
        Levels::Auto => curve.levels.resolve(
            &curve.pnps,
            curve.closed,
            curve.budget_scheme(),
            pixels_per_unit,
            AUTO_BUDGET,
        ),
    }
}

/// The bits in which two pairs differ (0 when they are the same bits).
#[inline]
fn bits(a: &Pnp, b: &Pnp) -> u64 {
    (a.p.x.to_bits() ^ b.p.x.to_bits())
        | (a.p.y.to_bits() ^ b.p.y.to_bits())
        | (a.n.x.to_bits() ^ b.n.x.to_bits())
        | (a.n.y.to_bits() ^ b.n.y.to_bits())
}

/// Whether two pairs are the same bits.
fn same_bits(a: &Pnp, b: &Pnp) -> bool {
    bits(a, b) == 0
}

/// The indices where `old` and `new` (of the same length) differ in any bit.
/// Blocks of pairs are compared branch-free first, so an unchanged polygon
/// costs one streaming pass (and a `-0.0` that became `0.0` counts as a
/// change, which only costs an update that changes nothing).
fn changed_pairs<'a>(old: &'a [Pnp], new: &'a [Pnp]) -> impl Iterator<Item = usize> + 'a {
    const BLOCK: usize = 64;
    old.chunks(BLOCK)
        .zip(new.chunks(BLOCK))
        .enumerate()
        .filter(move |(_, (a, b))| a.iter().zip(*b).fold(0, |acc, (p, q)| acc | bits(p, q)) != 0)
        .flat_map(move |(k, (a, b))| {
            a.iter()
                .zip(b)
                .enumerate()
                .filter(move |(_, (p, q))| bits(p, q) != 0)
                .map(move |(i, _)| k * BLOCK + i)
        })
}

/// The control edges with opposite normals or coincident points.
#[must_use]
pub fn edge_issues(pnps: &[Pnp], closed: bool) -> Vec<EdgeIssue> {
    let scale = coord_scale(pnps);
    let mut out = Vec::new();
    for edge in 0..edge_count(pnps.len(), closed) {
        push_edge_issues(pnps, edge, scale, &mut out);
    }
    out
}

/// The size of the coordinates (at least 1), which scales the coincidence
/// tolerance.
fn coord_scale(pnps: &[Pnp]) -> f64 {
    pnps.iter()
        .map(|q| q.p.abs().max_element())
        .fold(1.0_f64, f64::max)
}

/// The issues of control edge `edge`, in [`edge_issues`]' order.
fn push_edge_issues(pnps: &[Pnp], edge: usize, scale: f64, out: &mut Vec<EdgeIssue>) {
    let n = pnps.len();
    let a = pnps[edge];
    let b = pnps[(edge + 1) % n];
    if a.p.distance(b.p) <= 1e-12 * scale {
        out.push(EdgeIssue {
            edge,
            problem: Problem::CoincidentPoints,
        });
    }
    if a.n.dot(b.n) <= -1.0 + 1e-12 {
        out.push(EdgeIssue {
            edge,
            problem: Problem::OppositeNormals,
        });
    }
}

/// `issues` (= [`edge_issues`] of the polygon before pair `changed` became
/// `pnps[changed]`, whose old value was `old`) brought up to date by looking
/// only at the two edges that meet at `changed`, unless the coordinate scale
/// moved (then everything is looked at again).
/// `scale` is [`coord_scale`] of the old polygon, and is brought up to date.
fn update_edge_issues(
    issues: &mut Vec<EdgeIssue>,
    scale_now: &mut f64,
    pnps: &[Pnp],
    closed: bool,
    changed: usize,
    old: Pnp,
) {
    let scale = |q: Pnp| q.p.abs().max_element();
    let before = *scale_now;
    let after = if scale(pnps[changed]) >= before {
        scale(pnps[changed])
    } else if scale(old) < before {
        before
    } else {
        coord_scale(pnps)
    };
    *scale_now = after;
    if after != before {
        *issues = edge_issues(pnps, closed);
        return;
    }
    let n = pnps.len();
    let edges = edge_count(n, closed);
    let touched = [
        changed.checked_sub(1).or((edges == n).then(|| n - 1)),
        (changed < edges).then_some(changed),
    ];
    issues.retain(|i| !touched.contains(&Some(i.edge)));
    for edge in touched.into_iter().flatten() {
        push_edge_issues(pnps, edge, after, issues);
    }
    let kind = |p: Problem| match p {
        Problem::CoincidentPoints => 0,
        Problem::OppositeNormals => 1,
    };
    issues.sort_by_key(|i| (i.edge, kind(i.problem)));
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A curve with corners refines through them, in full at every change
    /// (no incremental update), and equals `Curve::refine` after each edit;
    /// a change of its corners alone is a change too.
    #[test]
    fn a_curve_with_corners_refines_in_full_through_them() {
        // An open L, corner at its bend (2, 0).
        let mut curve = Curve::new(
            false,
            vec![
                pnp(0.0, 0.0, 0.0, -1.0),
                pnp(1.0, 0.0, 0.0, -1.0),
                pnp(2.0, 0.0, 0.0, -1.0),
                pnp(2.0, 1.0, 1.0, 0.0),
                pnp(2.0, 2.0, 1.0, 0.0),
            ],
        );
        curve.corners = vec![Corner {
            index: 2,
            out: DVec2::X,
        }];
        let mut cache = CurveCache::default();
        assert_eq!(cache.update(&curve, 3), Update::Full);
        assert_eq!(cache.modified.pnps, curve.refine(false, 3).unwrap());
        assert_eq!(cache.comparison.pnps, curve.refine(true, 3).unwrap());
        // The bend stays sharp: both legs straight.
        assert!(
            cache
                .modified
                .pnps
                .iter()
                .any(|q| q.p == DVec2::new(2.0, 0.0))
        );
        assert!(
            cache
                .modified
                .pnps
                .iter()
                .all(|q| q.p.y == 0.0 || q.p.x == 2.0)
        );
        assert_eq!(cache.update(&curve, 3), Update::Fresh);
        // One moved pair: still a full recompute, equal to a fresh refine.
        curve.pnps[3].p.x = 2.5;
        assert_eq!(cache.update(&curve, 3), Update::Full);
        assert_eq!(cache.modified.pnps, curve.refine(false, 3).unwrap());
        assert_eq!(cache.counts.incremental, 0);
        // Smooth again: the corner's going is seen.
        curve.corners.clear();
        assert_eq!(cache.update(&curve, 3), Update::Full);
        assert_eq!(cache.modified.pnps, curve.refine(false, 3).unwrap());
        // A closed M4Pt square with a corner at each vertex refines to as
        // many pairs as the smooth one (2³·4), so only the rule, not the
        // length, keeps the incremental update away from it.
        let mut square = Curve::new(
            true,
            vec![
                pnp(0.0, 0.0, 0.0, -1.0),
                pnp(1.0, 0.0, 1.0, 0.0),
                pnp(1.0, 1.0, 0.0, 1.0),
                pnp(0.0, 1.0, -1.0, 0.0),
            ],
        );
        square.scheme = Scheme::m4pt();
        square.corners = [DVec2::X, DVec2::Y, DVec2::NEG_X, DVec2::NEG_Y]
            .iter()
            .enumerate()
            .map(|(i, &out)| Corner {
                index: (i + 3) % 4,
                out,
            })
            .collect();
        square.corners.sort_by_key(|c| c.index);
        let mut cache = CurveCache::default();
        assert_eq!(cache.update(&square, 3), Update::Full);
        assert_eq!(cache.modified.pnps.len(), 32);
        square.pnps[2].p = DVec2::new(1.5, 1.5);
        assert_eq!(cache.update(&square, 3), Update::Full);
        assert_eq!(cache.modified.pnps, square.refine(false, 3).unwrap());
        assert_eq!(cache.comparison.pnps, square.refine(true, 3).unwrap());
    }

    fn pnp(x: f64, y: f64, nx: f64, ny: f64) -> Pnp {
        Pnp::new(DVec2::new(x, y), DVec2::new(nx, ny)).unwrap()
    }

    /// Three points 10 units apart on a line, normals up.
    fn three_in_a_row() -> Curve {
        Curve::new(
            false,
            vec![
                pnp(0.0, 0.0, 0.0, 1.0),
                pnp(10.0, 0.0, 0.0, 1.0),
                pnp(20.0, 0.0, 0.0, 1.0),
            ],
        )
    }

    #[test]
    fn auto_levels_hold_still_during_a_drag_at_the_same_zoom() {
        let mut curve = three_in_a_row();
        let mut cache = CurveCache::default();
        let before = cache.levels_for(&curve, 1.0, false, Change::Unknown);
        assert_eq!(before, resolve_levels(&curve, 1.0));
        // The drag doubles the longest edge, which needs one more level ...
        curve.pnps[2].p.x = 30.0;
        assert_eq!(resolve_levels(&curve, 1.0), before + 1);
        // ... but not while the drag holds the level at this zoom,
        assert_eq!(cache.levels_for(&curve, 1.0, true, Change::Unknown), before);
        // unless the zoom changes,
        assert_eq!(
            cache.levels_for(&curve, 2.0, true, Change::Unknown),
            resolve_levels(&curve, 2.0)
        );
        // and once the drag ends the level follows.
        assert_eq!(
            cache.levels_for(&curve, 1.0, false, Change::Unknown),
            before + 1
        );
        // Fixed levels are never held.
        curve.levels = Levels::Fixed(3);
        assert_eq!(cache.levels_for(&curve, 1.0, true, Change::Unknown), 3);
    }

    #[test]
    fn a_held_level_follows_after_the_drag_even_in_a_frame_without_edits() {
        let mut curve = three_in_a_row();
        let mut cache = CurveCache::default();
        let before = cache.levels_for(&curve, 1.0, false, Change::Unknown);
        // An idle frame gives the same answer without looking.
        assert_eq!(
            cache.levels_for(&curve, 1.0, false, Change::Nothing),
            before
        );
        // The drag moves pair 2 and holds the level ...
        curve.pnps[2].p.x = 30.0;
        assert_eq!(cache.levels_for(&curve, 1.0, true, Change::Pair(2)), before);
        // ... a frame of the drag without movement still holds it ...
        assert_eq!(cache.levels_for(&curve, 1.0, true, Change::Nothing), before);
        // ... and the first frame after it, with no edit, follows the curve.
        assert_eq!(
            cache.levels_for(&curve, 1.0, false, Change::Nothing),
            before + 1
        );
    }

    #[test]
    fn the_longest_edge_kept_through_single_pair_moves_is_the_curve_s() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for n in [1, 2, 3, 5, 12] {
            for closed in [false, true] {
                let mut curve = wobbly(n, closed, &mut rng);
                let mut kept = Longest::of(&curve);
                for _ in 0..300 {
                    let i = rng.gen_range(0..n);
                    // Big moves make and unmake the longest edge; some
                    // moves go back onto a neighbour (equal lengths, zero).
                    curve.pnps[i].p = if rng.gen_bool(0.1) {
                        curve.pnps[(i + 1) % n].p
                    } else {
                        DVec2::new(rng.gen_range(-20.0..20.0), rng.gen_range(-20.0..20.0))
                    };
                    kept = kept.after(&curve, i);
                    let full = Longest::of(&curve);
                    assert_eq!(
                        kept.len.to_bits(),
                        full.len.to_bits(),
                        "n {n} closed {closed}"
                    );
                    if let Some(e) = kept.edge {
                        assert_eq!(edge_length(&curve.pnps, e).to_bits(), kept.len.to_bits());
                    }
                }
            }
        }
    }

    #[test]
    fn told_changes_plan_like_a_full_comparison() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut curve = wobbly(40, true, &mut rng);
        let mut cache = CurveCache::default();
        assert_eq!(cache.update(&curve, 3), Update::Full);
        for _ in 0..200 {
            let i = rng.gen_range(0..curve.pnps.len());
            // Sometimes the "edit" leaves the pair as it was.
            if rng.gen_bool(0.8) {
                curve.pnps[i].p.x += rng.gen_range(-0.1..0.1);
            }
            let told = cache.plan_with(&curve, 3, Change::Pair(i));
            assert_eq!(told, cache.plan(&curve, 3));
            assert_eq!(cache.apply(&curve, 3, told), told);
            assert_eq!(cache.plan_with(&curve, 3, Change::Nothing), Update::Fresh);
        }
        assert_same(&cache, &curve, 3, "after told edits");
        // A changed length or setting is a full recompute whatever is told.
        curve.closed = false;
        assert_eq!(cache.plan_with(&curve, 3, Change::Nothing), Update::Full);
    }

    #[test]
    #[cfg(debug_assertions)]
    #[should_panic(expected = "does not describe the change")]
    fn debug_builds_catch_a_wrong_change_record() {
        let mut curve = wobbly(12, true, &mut ChaCha8Rng::seed_from_u64(6));
        let mut cache = CurveCache::default();
        cache.update(&curve, 2);
        curve.pnps[3].p.x += 0.5;
        // Told that pair 4 changed, but pair 3 did.
        let _ = cache.plan_with(&curve, 2, Change::Pair(4));
    }

    #[test]
    fn opposite_normals_are_reported_and_the_rest_still_refines() {
        let curve = Curve::new(
            false,
            vec![
                pnp(0.0, 0.0, 0.0, 1.0),
                pnp(1.0, 0.0, 0.0, 1.0),
                pnp(2.0, 0.0, 0.0, -1.0),
                pnp(2.0, 0.0, 1.0, 0.0),
            ],
        );
        let issues = edge_issues(&curve.pnps, curve.closed);
        assert_eq!(
            issues,
            vec![
                EdgeIssue {
                    edge: 1,
                    problem: Problem::OppositeNormals
                },
                EdgeIssue {
                    edge: 2,
                    problem: Problem::CoincidentPoints
                }
            ]
        );
        let mut cache = CurveCache::default();
        assert_eq!(cache.update(&curve, 4), Update::Full);
        assert!(cache.modified.error.is_some());
        assert!(cache.modified.levels < 4);
        assert!(cache.modified.pnps.len() >= 4);
        // The comparison curve (here the linear twin) never fails.
        assert!(cache.comparison.error.is_none());
        assert_eq!(
            cache.comparison.pnps.len(),
            geom::smooth_len(4, false, Scheme::Llr { m: 3 }, 4)
        );
        // Nothing changed: no recompute.
        assert_eq!(cache.update(&curve, 4), Update::Fresh);
        assert_eq!(cache.update(&curve, 3), Update::Full);
    }

    /// A wobbly loop (or arc, when open) of `n` pairs.
    fn wobbly(n: usize, closed: bool, rng: &mut ChaCha8Rng) -> Curve {
        let pnps = (0..n)
            .map(|i| {
                let t = i as f64 / n as f64 * std::f64::consts::TAU;
                let r = 10.0 + rng.gen_range(-0.5..0.5);
                Pnp::new(
                    r * DVec2::from_angle(t),
                    DVec2::from_angle(t + rng.gen_range(-0.4..0.4)),
                )
                .unwrap()
            })
            .collect();
        Curve::new(closed, pnps)
    }

    /// Everything a fresh cache computes, compared bit for bit.
    fn assert_same(cache: &CurveCache, curve: &Curve, levels: u32, what: &str) {
        let mut fresh = CurveCache::default();
        assert_eq!(fresh.update(curve, levels), Update::Full);
        for (got, want, which) in [
            (&cache.modified, &fresh.modified, "modified"),
            (&cache.comparison, &fresh.comparison, "comparison"),
        ] {
            assert_eq!(got.levels, want.levels, "{what} {which}");
            assert_eq!(got.error, want.error, "{what} {which}");
            assert_eq!(got.closed, want.closed, "{what} {which}");
            assert_eq!(got.pnps.len(), want.pnps.len(), "{what} {which}");
            for (j, (a, b)) in got.pnps.iter().zip(&want.pnps).enumerate() {
                assert!(
                    a.p.x.to_bits() == b.p.x.to_bits()
                        && a.p.y.to_bits() == b.p.y.to_bits()
                        && a.n.x.to_bits() == b.n.x.to_bits()
                        && a.n.y.to_bits() == b.n.y.to_bits(),
                    "{what} {which} pair {j}: {a:?} vs {b:?}"
                );
            }
            assert_eq!(got.chunks.len(), want.chunks.len(), "{what} {which}");
            for (k, (a, b)) in got.chunks.iter().zip(&want.chunks).enumerate() {
                assert_eq!(a.min_canvas, b.min_canvas, "{what} {which} chunk {k}");
                assert_eq!(a.max_canvas, b.max_canvas, "{what} {which} chunk {k}");
                assert!(
                    (a.len_canvas - b.len_canvas).abs() <= 1e-12 * b.len_canvas.max(1.0),
                    "{what} {which} chunk {k}"
                );
            }
        }
        assert_eq!(cache.issues, fresh.issues, "{what}");
    }

    #[test]
    fn random_single_pair_edits_equal_a_full_recompute() {
        let schemes = [
            Scheme::mlr(1),
            Scheme::mlr(2),
            Scheme::mlr(3),
            Scheme::mlr(5),
            Scheme::mlr(8),
            Scheme::m4pt(),
        ];
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for scheme in schemes {
            for closed in [false, true] {
                // 5 levels of 60 pairs: several chunks, so chunk boxes are
                // rewritten one by one.
                let levels = 5;
                let mut curve = wobbly(60, closed, &mut rng);
                curve.scheme = scheme;
                let mut cache = CurveCache::default();
                assert_eq!(cache.update(&curve, levels), Update::Full);
                let mut incremental = 0;
                for step in 0..150 {
                    let i = if step % 10 == 0 {
                        // The ends (and, closed, the wrap) every so often.
                        [0, 1, curve.pnps.len() - 1][step / 10 % 3]
                    } else {
                        rng.gen_range(0..curve.pnps.len())
                    };
                    if step % 25 == 7 {
                        // Coincident with a neighbour: an edge issue that
                        // comes and goes with one pair.
                        let j = (i + 1) % curve.pnps.len();
                        curve.pnps[i].p = curve.pnps[j].p;
                    }
                    let q = &mut curve.pnps[i];
                    match if step % 25 == 7 {
                        1
                    } else {
                        rng.gen_range(0..3)
                    } {
                        0 => q.p += DVec2::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)),
                        1 => q.n = DVec2::from_angle(rng.gen_range(-0.5..0.5)).rotate(q.n),
                        _ => {
                            q.p *= rng.gen_range(0.9..1.1);
                            q.n = DVec2::from_angle(rng.gen_range(-0.3..0.3)).rotate(q.n);
                        }
                    }
                    let what = format!("{scheme} closed={closed} step={step} pair={i}");
                    match cache.update(&curve, levels) {
                        Update::Incremental { changed } => {
                            assert_eq!(changed, i, "{what}");
                            incremental += 1;
                        }
                        Update::Full => {}
                        Update::Fresh => panic!("{what}: a change went unseen"),
                    }
                    assert_same(&cache, &curve, levels, &what);
                }
                // The drag case really is incremental.
                assert!(
                    incremental >= 140,
                    "{scheme} closed={closed}: {incremental}"
                );
            }
        }
    }

    #[test]
    fn anything_but_one_changed_pair_recomputes_in_full() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut curve = wobbly(40, true, &mut rng);
        let mut cache = CurveCache::default();
        assert_eq!(cache.update(&curve, 4), Update::Full);
        assert_eq!(cache.update(&curve, 4), Update::Fresh);
        // Two pairs.
        curve.pnps[3].p.x += 0.1;
        curve.pnps[9].p.x += 0.1;
        assert_eq!(cache.update(&curve, 4), Update::Full);
        // Levels (a zoom that changes the resolved Auto level).
        assert_eq!(cache.update(&curve, 5), Update::Full);
        // Scheme.
        curve.scheme = Scheme::m4pt();
        assert_eq!(cache.update(&curve, 5), Update::Full);
        // Closedness.
        curve.closed = false;
        assert_eq!(cache.update(&curve, 5), Update::Full);
        // Insert and delete.
        let q = curve.pnps[5];
        curve.pnps.insert(
            5,
            Pnp {
                p: q.p * 1.01,
                n: q.n,
            },
        );
        assert_eq!(cache.update(&curve, 5), Update::Full);
        curve.pnps.remove(5);
        assert_eq!(cache.update(&curve, 5), Update::Full);
        assert_same(&cache, &curve, 5, "after the edits");
        // One pair: incremental; a pair that makes opposite normals: full,
        // with the deepest level that works.
        curve.pnps[20].p.y += 0.2;
        assert_eq!(cache.update(&curve, 5), Update::Incremental { changed: 20 });
        curve.pnps[21].n = -curve.pnps[20].n;
        assert_eq!(cache.update(&curve, 5), Update::Full);
        assert!(cache.modified.error.is_some());
        assert_same(&cache, &curve, 5, "opposite normals");
        // And back: from an errored state, a full recompute again.
        curve.pnps[21].n = curve.pnps[20].n;
        assert_eq!(cache.update(&curve, 5), Update::Full);
        assert!(cache.modified.error.is_none());
        assert_same(&cache, &curve, 5, "repaired");
    }

    /// A full recompute of a curve of the same size refines into the
    /// memory the cache holds (both curves), and gives what a fresh cache
    /// gives.
    #[test]
    fn a_full_recompute_reuses_the_cache_s_memory() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut curve = wobbly(40, true, &mut rng);
        let mut cache = CurveCache::default();
        assert_eq!(cache.update(&curve, 5), Update::Full);
        let held = (cache.modified.pnps.as_ptr(), cache.comparison.pnps.as_ptr());
        curve.pnps[3].p.x += 0.1;
        curve.pnps[9].p.x += 0.1;
        assert_eq!(cache.update(&curve, 5), Update::Full);
        assert_eq!(
            (cache.modified.pnps.as_ptr(), cache.comparison.pnps.as_ptr()),
            held
        );
        assert_same(&cache, &curve, 5, "after the recompute");
    }

    #[test]
    fn the_comparison_curve_follows_the_comparison_scheme() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut curve = wobbly(30, false, &mut rng);
        let mut cache = CurveCache::default();
        assert_eq!(cache.update(&curve, 3), Update::Full);
        let twin = geom::refine(
            geom::Polygon::new(&curve.pnps, false),
            Scheme::Llr { m: 3 },
            3,
        )
        .unwrap()
        .pnps;
        assert_eq!(cache.comparison.pnps, twin);
        for comparison in [Scheme::mlr(5), Scheme::Ds4pt, Scheme::Llr { m: 1 }] {
            // A new comparison scheme is a full recompute of both curves …
            curve.comparison = Some(comparison);
            assert_eq!(cache.update(&curve, 3), Update::Full);
            let want = geom::refine(geom::Polygon::new(&curve.pnps, false), comparison, 3)
                .unwrap()
                .pnps;
            assert_eq!(cache.comparison.pnps, want, "{comparison}");
            // … and a moved pair an incremental one, equal to a fresh one.
            curve.pnps[12].p.y += 0.3;
            assert_eq!(cache.update(&curve, 3), Update::Incremental { changed: 12 });
            assert_same(&cache, &curve, 3, &comparison.to_string());
        }
        // Back to the twin, which follows the own scheme.
        curve.comparison = None;
        curve.scheme = Scheme::m4pt();
        assert_eq!(cache.update(&curve, 3), Update::Full);
        let want = geom::refine(geom::Polygon::new(&curve.pnps, false), Scheme::L4pt, 3)
            .unwrap()
            .pnps;
        assert_eq!(cache.comparison.pnps, want);
    }

    #[test]
    fn chunks_cover_every_segment_once() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for closed in [false, true] {
            let curve = wobbly(50, closed, &mut rng);
            let mut cache = CurveCache::default();
            cache.update(&curve, 5);
            let r = &cache.modified;
            let segments = segment_count(r.pnps.len(), closed);
            assert_eq!(r.chunks.len(), segments.div_ceil(CHUNK));
            // The chunks' points, joined at their shared ends, are the
            // polyline, and the closed one ends back at pair 0.
            let mut joined: Vec<DVec2> = Vec::new();
            for k in 0..r.chunks.len() {
                let pts: Vec<DVec2> = r.chunk_points(k).collect();
                if let Some(&last) = joined.last() {
                    assert_eq!(last, pts[0]);
                    joined.extend(&pts[1..]);
                } else {
                    joined.extend(&pts);
                }
            }
            let mut want: Vec<DVec2> = r.pnps.iter().map(|q| q.p).collect();
            if closed {
                want.push(want[0]);
            }
            assert_eq!(joined, want);
            let total: f64 = r.chunks.iter().map(|c| c.len_canvas).sum();
            let direct: f64 = want.windows(2).map(|w| w[0].distance(w[1])).sum();
            assert!((total - direct).abs() < 1e-9 * direct);
        }
    }
}
