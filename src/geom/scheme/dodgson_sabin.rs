//! The Dodgson–Sabin circle-preserving 4-point rule (DS4Pt): the new point
//! on the circle through the edge's two points whose curvature is the
//! average of the end points' Menger curvatures, computed over lanes; the
//! rule itself is on [`Scheme`](super::Scheme).

use glam::DVec2;

use super::{PARALLEL_MIN_PAIRS, Pnp};

/// Two points that the Dodgson–Sabin rule needs apart coincide: the indices
/// of both in that level's points.
pub(super) type Coincident = (usize, usize);

/// `levels ≥ 1` levels of the Dodgson–Sabin circle-preserving 4-point rule
/// on the points of `src` (at least 2 pairs), then the output normals, into
/// `out` (its room kept); see [`Scheme`](super::Scheme) for the rule.
///
/// The levels of points go back and forth between the thread's two kept
/// buffers ([`DS_POINTS`]), so that a call allocates nothing but what `out`
/// still lacks: with a fresh pair of point buffers each call, a refinement
/// of 10,000 points × 6 levels met 5,000 page faults (its buffers' 20 MB,
/// handed back to the system at each return) and took twice its time
/// (21 against 10 ms on one thread, measured).
///
/// `Err((level, (i, j)))` names the first coincident points `i` and `j`, in
/// the points of `level` (0: the control points).
pub(super) fn dodgson_sabin(
    src: &[Pnp],
    closed: bool,
    levels: u32,
    total: usize,
    out: &mut Vec<Pnp>,
) -> Result<(), (u32, Coincident)> {
    let [mut cur, mut next] = DS_POINTS.with(std::cell::Cell::take);
    cur.clear();
    cur.reserve(total);
    cur.extend(src.iter().map(|q| q.p));
    next.reserve(total);
    let mut run = || {
        for level in 0..levels {
            dodgson_sabin_level(&cur, closed, &mut next).map_err(|e| (level, e))?;
            std::mem::swap(&mut cur, &mut next);
        }
        circle_normals(&cur, closed, src, levels, out).map_err(|e| (levels, e))
    };
    let result = run();
    if cur.capacity().max(next.capacity()) <= DS_POINTS_MAX {
        DS_POINTS.with(|cell| cell.set([cur, next]));
    }
    result
}

/// The most points a buffer of [`DS_POINTS`] keeps between calls (32 MiB;
/// longer refinements allocate their own).
const DS_POINTS_MAX: usize = 1 << 21;

thread_local! {
    /// Each thread's two buffers of point levels for [`dodgson_sabin`], kept
    /// from call to call (taken out for a call).
    static DS_POINTS: std::cell::Cell<[Vec<DVec2>; 2]> = std::cell::Cell::default();
}

/// What the end edges and the error walk need at a vertex `q` between `p`
/// and `r`: the signed curvature `κ(p, q, r)` of the circle through the
/// three points and the length `|r − q|` of the edge after it (the inner
/// edges take these, and the chord `|r − p|`, from an [`InnerBlock`]).
#[derive(Debug, Clone, Copy)]
struct Vertex {
    kappa: f64,
    next_edge: f64,
}

/// The [`Vertex`] at `q`, given `la = |q − p|` (the edge before, which the
/// vertex before measured), or the first two points that coincide (as
/// indices `ip, iq, ir`).
#[inline(always)]
fn menger(
    p: DVec2,
    q: DVec2,
    r: DVec2,
    la: f64,
    [ip, iq, ir]: [usize; 3],
) -> Result<Vertex, Coincident> {
    let (a, b, c) = (q - p, r - q, r - p);
    let (lb, lc) = (b.length(), c.length());
    if la == 0.0 {
        return Err((ip, iq));
    }
    if lb == 0.0 {
        return Err((iq, ir));
    }
    if lc == 0.0 {
        return Err((ip, ir));
    }
    Ok(Vertex {
        kappa: 2.0 * a.perp_dot(b) / (la * lb * lc),
        next_edge: lb,
    })
}

/// The point on the circle of curvature `kappa` through `b` and `c` whose
/// projection on the chord lies `lambda·|bc|/2` from its midpoint (step 3 of
/// the rule), with `len = |bc|`, `s = κ²|bc|²/4` and
/// `f_a = 1/(1 + √(1 − s))` already known.
#[inline(always)]
fn on_arc(b: DVec2, c: DVec2, kappa: f64, lambda: f64, len: f64, s: f64, f_a: f64) -> DVec2 {
    let d = c - b;
    let l2 = lambda * lambda;
    let f_b = l2 / (1.0 + (1.0 - l2 * s).max(0.0).sqrt());
    (b + c) * 0.5 + (0.5 * lambda) * d - (kappa * len * 0.25 * (f_a - f_b)) * d.perp()
}

/// A run of inner edges `i → i + 1`, `i` in a range `r` of `len` edges, as
/// flat arrays of numbers (so that the compiler works on several edges at
/// once): `x[t], y[t]` is point `r.start − 1 + t` (wrapped when closed) for
/// `t = 0 …= len + 2`, `edge[t] = |point t + 1 − point t|`, and `kappa[t]`,
/// `chord[t]` the [`Vertex`] at point `t` for `t = 1 …= len + 1` (index 0
/// unused), with exactly [`menger`]'s arithmetic; then the inserted points
/// `mx[t], my[t]` of edge `r.start + t` (step 2 and 3 of the rule, the
/// arithmetic of [`on_arc`]).
#[derive(Default)]
struct InnerBlock {
    x: Vec<f64>,
    y: Vec<f64>,
    edge: Vec<f64>,
    kappa: Vec<f64>,
    chord: Vec<f64>,
    mx: Vec<f64>,
    my: Vec<f64>,
    /// Whether two of the points of a vertex coincide.
    coincident: bool,
}

impl InnerBlock {
    /// Measures the run of edges `range` of `src` (each of whose vertices
    /// has both neighbours).
    fn measure(&mut self, src: &[DVec2], range: std::ops::Range<usize>) {
        let n = src.len();
        let len = range.len();
        self.x.clear();
        self.y.clear();
        self.x.reserve(len + 3);
        self.y.reserve(len + 3);
        // Points `range.start − 1 …= range.end + 1`, wrapped (`range.start ≥
        // 1` when open), in at most three contiguous stretches.
        let mut from = (range.start + n - 1) % n;
        let mut left = len + 3;
        while left > 0 {
            let take = left.min(n - from);
            self.x.extend(src[from..from + take].iter().map(|q| q.x));
            self.y.extend(src[from..from + take].iter().map(|q| q.y));
            left -= take;
            from = 0;
        }
        self.coincident = pulp::Arch::new().dispatch(MeasureVertices { block: self, len });
    }

    /// Whether two of the points of a vertex coincide.
    fn has_coincident(&self) -> bool {
        self.coincident
    }
}

/// The edge lengths and vertices of an [`InnerBlock`] of `len` edges whose
/// points are in place, as a [`pulp::WithSimd`] operation (see
/// [`InsertPoints`]).
struct MeasureVertices<'a> {
    block: &'a mut InnerBlock,
    len: usize,
}

impl pulp::WithSimd for MeasureVertices<'_> {
    /// Whether two of the points of a vertex coincide.
    type Output = bool;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Self::Output {
        let (block, len) = (self.block, self.len);
        let (x, y) = (&block.x[..len + 3], &block.y[..len + 3]);
        block.edge.resize(len + 2, 0.0);
        let edge = &mut block.edge[..len + 2];
        for t in 0..len + 2 {
            edge[t] = DVec2::new(x[t + 1] - x[t], y[t + 1] - y[t]).length();
        }
        block.kappa.resize(len + 2, 0.0);
        block.chord.resize(len + 2, 0.0);
        let (kappa, chord) = (&mut block.kappa[1..len + 2], &mut block.chord[1..len + 2]);
        // Vertex `t + 1`, between points `t`, `t + 1`, `t + 2`.
        let (xa, xb, xc) = (&x[..len + 1], &x[1..len + 2], &x[2..len + 3]);
        let (ya, yb, yc) = (&y[..len + 1], &y[1..len + 2], &y[2..len + 3]);
        let (ea, eb) = (&edge[..len + 1], &edge[1..len + 2]);
        let mut coincident = false;
        for t in 0..len + 1 {
            let a = DVec2::new(xb[t] - xa[t], yb[t] - ya[t]);
            let b = DVec2::new(xc[t] - xb[t], yc[t] - yb[t]);
            let lc = DVec2::new(xc[t] - xa[t], yc[t] - ya[t]).length();
            kappa[t] = 2.0 * a.perp_dot(b) / (ea[t] * eb[t] * lc);
            chord[t] = lc;
            coincident |= (ea[t] == 0.0) | (eb[t] == 0.0) | (lc == 0.0);
        }
        coincident
    }
}

/// The inserted points of an [`InnerBlock`]'s edges, then each edge's start
/// point and inserted point into `out`, as a [`pulp::WithSimd`] operation so
/// that the loop is compiled for the widest vectors the processor has.
struct InsertPoints<'a> {
    block: &'a mut InnerBlock,
    /// Two points per edge.
    out: &'a mut [DVec2],
}

impl pulp::WithSimd for InsertPoints<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Self::Output {
        let block = self.block;
        let len = block.chord.len().saturating_sub(2);
        block.mx.resize(len, 0.0);
        block.my.resize(len, 0.0);
        // The edge b → c at points `t + 1`, `t + 2`, slices of `len` each.
        let (bx, cx) = (&block.x[1..=len], &block.x[2..=len + 1]);
        let (by, cy) = (&block.y[1..=len], &block.y[2..=len + 1]);
        let (kb, kc) = (&block.kappa[1..=len], &block.kappa[2..=len + 1]);
        let (ab, bd) = (&block.chord[1..=len], &block.chord[2..=len + 1]);
        let edge = &block.edge[1..=len];
        let (mx, my) = (&mut block.mx[..len], &mut block.my[..len]);
        for t in 0..len {
            // `inner`.
            let (ac, bd, len) = (ab[t], bd[t], edge[t]);
            let inv_sum = 1.0 / (ac + bd);
            let kappa = (kb[t] * bd + kc[t] * ac) * inv_sum;
            let s = kappa * kappa * len * len * 0.25;
            let f_a = 1.0 / (1.0 + (1.0 - s).max(0.0).sqrt());
            let h = s * f_a;
            let lambda = (ac - bd) * inv_sum / (1.0 - 2.0 * h * ac * bd * inv_sum * inv_sum);
            // `on_arc`.
            let (dx, dy) = (cx[t] - bx[t], cy[t] - by[t]);
            let l2 = lambda * lambda;
            let f_b = l2 / (1.0 + (1.0 - l2 * s).max(0.0).sqrt());
            let k = kappa * len * 0.25 * (f_a - f_b);
            mx[t] = ((bx[t] + cx[t]) * 0.5 + (0.5 * lambda) * dx) - k * -dy;
            my[t] = ((by[t] + cy[t]) * 0.5 + (0.5 * lambda) * dy) - k * dx;
        }
        for (t, pair) in self.out.chunks_exact_mut(2).take(len).enumerate() {
            pair[0] = DVec2::new(block.x[t + 1], block.y[t + 1]);
            pair[1] = DVec2::new(block.mx[t], block.my[t]);
        }
    }
}

/// One level of the Dodgson–Sabin rule from the points `src` into `out`.
fn dodgson_sabin_level(
    src: &[DVec2],
    closed: bool,
    out: &mut Vec<DVec2>,
) -> Result<(), Coincident> {
    let n = src.len();
    out.clear();
    let edges = if closed { n } else { n - 1 };
    if n < 3 {
        // No circle through three points: midpoints.
        for i in 0..edges {
            out.push(src[i]);
            out.push((src[i] + src[(i + 1) % n]) * 0.5);
        }
        if !closed {
            out.push(src[n - 1]);
        }
        return Ok(());
    }
    let wrap = |k: usize| if k >= n { k - n } else { k };
    // The vertex i, which has both neighbours, given the length of the edge
    // before it (`None`: measure it).
    let vertex = |i: usize, before: Option<f64>| -> Result<Vertex, Coincident> {
        let (h, j) = (if i == 0 { n - 1 } else { i - 1 }, wrap(i + 1));
        let la = before.unwrap_or_else(|| (src[i] - src[h]).length());
        menger(src[h], src[i], src[j], la, [h, i, j])
    };
    // An end edge of an open polygon: the arc midpoint of the end circle.
    let end_edge = |b: DVec2, c: DVec2, kappa: f64| {
        let len = (c - b).length();
        let s = kappa * kappa * len * len * 0.25;
        let f_a = 1.0 / (1.0 + (1.0 - s).max(0.0).sqrt());
        on_arc(b, c, kappa, 0.0, len, s, f_a)
    };
    // An inner edge b → c between the vertices `vb` (at b) and `vc` (at c).
    // The pairs of edges `range` (each edge i → i + 1 with both ends'
    // vertices known): `src[i]`, then the inserted point. A failure names the
    // first vertex (by index) whose circle is undefined.
    let run = |block: &mut InnerBlock,
               range: std::ops::Range<usize>,
               out: &mut [DVec2]|
     -> Result<(), (usize, Coincident)> {
        if range.is_empty() {
            return Ok(());
        }
        block.measure(src, range.clone());
        if block.has_coincident() {
            // The serial walk, which meets the first and names the pair.
            let at = |i: usize, before: Option<f64>| vertex(wrap(i), before).map_err(|e| (i, e));
            let mut this = at(range.start, None)?;
            for i in range.clone() {
                this = at(i + 1, Some(this.next_edge))?;
            }
        }
        pulp::Arch::new().dispatch(InsertPoints { block, out });
        Ok(())
    };
    // Closed: edges 0 … n − 1; open: the inner edges 1 … n − 3.
    let inner_edges = if closed { 0..n } else { 1..n - 2 };
    let fill = |out: &mut Vec<DVec2>| -> Result<(), Coincident> {
        let range = inner_edges.clone();
        if 2 * range.len() >= PARALLEL_MIN_PAIRS && rayon::current_num_threads() > 1 {
            use rayon::prelude::*;
            // Blocks of edges, each worked out whole by one thread with
            // exactly the serial arithmetic, so the result does not depend on
            // the threads; the first failing vertex is the serial one.
            const BLOCK: usize = 4096;
            let base = out.len();
            out.resize(base + 2 * range.len(), src[0]);
            let first_error = out[base..]
                .par_chunks_mut(2 * BLOCK)
                .enumerate()
                // Each thread keeps its block's arrays from run to run.
                .map_init(InnerBlock::default, |block, (b, chunk)| {
                    let start = range.start + b * BLOCK;
                    run(block, start..(start + BLOCK).min(range.end), chunk).err()
                })
                .flatten()
                .min_by_key(|&(vertex, _)| vertex);
            first_error.map_or(Ok(()), |(_, e)| Err(e))
        } else {
            let base = out.len();
            out.resize(base + 2 * range.len(), src[0]);
            run(&mut InnerBlock::default(), range, &mut out[base..]).map_err(|(_, e)| e)
        }
    };
    if closed {
        fill(out)?;
    } else {
        // Vertices 1 … n − 2 have both neighbours; the end edges take the
        // circle of the nearest one.
        let first = vertex(1, None)?;
        out.push(src[0]);
        out.push(end_edge(src[0], src[1], first.kappa));
        fill(out)?;
        let last = vertex(n - 2, None)?;
        out.push(src[n - 2]);
        out.push(end_edge(src[n - 2], src[n - 1], last.kappa));
        out.push(src[n - 1]);
    }
    Ok(())
}

/// [`circle_normals`] of the pairs `range`, each of which has both
/// neighbours (`1 ≤ j ≤ n − 2`), with its arithmetic, as a
/// [`pulp::WithSimd`] operation: the pairs nearest to one control pair are
/// one loop, so that the compiler works on several at once. Returns whether
/// a tangent had no length (or overflowed).
struct InnerNormals<'a> {
    pts: &'a [DVec2],
    control: &'a [Pnp],
    levels: u32,
    range: std::ops::Range<usize>,
    out: &'a mut [Pnp],
}

impl pulp::WithSimd for InnerNormals<'_> {
    type Output = bool;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Self::Output {
        let (pts, control, levels) = (self.pts, self.control, self.levels);
        let nc = control.len();
        let before = ((1usize << levels) >> 1).saturating_sub(1);
        let (start, end) = (self.range.start, self.range.end);
        let mut failed = false;
        let mut j = start;
        while j < end {
            // Pairs `j … run_end` lie nearest to control pair `i`.
            let raw = (j + before) >> levels;
            let i = if raw >= nc { raw - nc } else { raw };
            let run_end = (((raw + 1) << levels) - before).min(end);
            let side = control[i].n;
            let (y, x, z) = (
                &pts[j - 1..run_end - 1],
                &pts[j..run_end],
                &pts[j + 1..=run_end],
            );
            let out = &mut self.out[j - start..run_end - start];
            for k in 0..out.len() {
                let (a, b) = (x[k] - y[k], z[k] - x[k]);
                let t = a * b.length_squared() + b * a.length_squared();
                let len = t.length();
                failed |= !(len != 0.0 && len.is_finite());
                let rho = DVec2::new(t.y, -t.x) / len;
                let n = if rho.dot(side) < 0.0 { -rho } else { rho };
                out[k] = Pnp { p: x[k], n };
            }
            j = run_end;
        }
        failed
    }
}

/// The output pairs of [`dodgson_sabin`]: each refined point `x` with the
/// normal of the circle through it and its two neighbours `y` (before) and
/// `z` (after), at an open end the circle through the three end points. Its
/// tangent in the direction `y → x → z` is
///
/// ```text
/// t ∝ (x − y)·|z − x|² + (z − x)·|x − y|²
/// ```
///
/// (the chord directions weighted crosswise; on a line, the line), and the
/// normal is `t` turned clockwise, flipped where needed to the side of the
/// input normal of the nearest control pair (refined pair `j` of `levels`
/// levels lies nearest to control pair `round(j / 2^levels)`, halves down).
/// With fewer than three control pairs every normal is the edge normal of the
/// first edge, to that side.
fn circle_normals(
    pts: &[DVec2],
    closed: bool,
    control: &[Pnp],
    levels: u32,
    out: &mut Vec<Pnp>,
) -> Result<(), Coincident> {
    let n = pts.len();
    let nc = control.len();
    let half = (1usize << levels) >> 1;
    let side = |j: usize, rho: DVec2| -> Pnp {
        let i = (j + half.saturating_sub(1)) >> levels;
        let i = if i >= nc { i - nc } else { i };
        let n = if rho.dot(control[i].n) < 0.0 {
            -rho
        } else {
            rho
        };
        Pnp { p: pts[j], n }
    };
    if nc < 3 {
        let d = control[1].p - control[0].p;
        let len = d.length();
        if len == 0.0 {
            return Err((0, 1));
        }
        let rho = DVec2::new(d.y, -d.x) / len;
        out.clear();
        out.extend((0..n).map(|j| side(j, rho)));
        return Ok(());
    }
    let wrap = |k: usize| if k >= n { k - n } else { k };
    let normal_at = |j: usize| {
        let (iy, iz) = if closed {
            (if j == 0 { n - 1 } else { j - 1 }, wrap(j + 1))
        } else if j == 0 {
            (2, 1)
        } else if j == n - 1 {
            (n - 2, n - 3)
        } else {
            (j - 1, j + 1)
        };
        let (y, x, z) = (pts[iy], pts[j], pts[iz]);
        let (a, b) = (x - y, z - x);
        let t = a * b.length_squared() + b * a.length_squared();
        let len = t.length();
        if len == 0.0 || !len.is_finite() {
            return Err(if a == DVec2::ZERO {
                (iy.min(j), iy.max(j))
            } else if b == DVec2::ZERO {
                (j.min(iz), j.max(iz))
            } else {
                (iy.min(iz), iy.max(iz))
            });
        }
        Ok(side(j, DVec2::new(t.y, -t.x) / len))
    };
    // Blocks written in place (a collect into a `Result` would gather the
    // blocks in a list and copy them once more), the inner pairs by
    // [`InnerNormals`] (one thread: 1.7× faster than pair by pair,
    // measured); on a failure the serial pass below names it.
    const BLOCK: usize = 1 << 12;
    let block = |b: usize, chunk: &mut [Pnp]| {
        let start = b * BLOCK;
        let end = start + chunk.len();
        // The ends (`j = 0`, `n − 1`) wrap or take the end circle.
        let (lo, hi) = (start.max(1), end.min(n - 1));
        let mut failed = false;
        for j in (start..lo).chain(hi.max(lo)..end) {
            match normal_at(j) {
                Ok(q) => chunk[j - start] = q,
                Err(_) => failed = true,
            }
        }
        if lo < hi {
            failed |= pulp::Arch::new().dispatch(InnerNormals {
                pts,
                control,
                levels,
                range: lo..hi,
                out: &mut chunk[lo - start..hi - start],
            });
        }
        failed
    };
    // Every pair is written over, so a kept result is not filled first.
    let parallel = n >= PARALLEL_MIN_PAIRS && rayon::current_num_threads() > 1;
    super::kernels::room_to_write_over(out, n, 0, control[0], parallel);
    let failed = if parallel {
        use rayon::prelude::*;
        out.par_chunks_mut(BLOCK)
            .enumerate()
            .map(|(b, chunk)| block(b, chunk))
            .reduce(|| false, |a, b| a || b)
    } else {
        out.chunks_mut(BLOCK)
            .enumerate()
            .fold(false, |failed, (b, chunk)| block(b, chunk) || failed)
    };
    if !failed {
        return Ok(());
    }
    out.clear();
    out.reserve(n);
    for j in 0..n {
        out.push(normal_at(j)?);
    }
    Ok(())
}
