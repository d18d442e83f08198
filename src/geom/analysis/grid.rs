//! A uniform grid of polyline segments: crossings of a polyline with itself,
//! and the distance from points to a polyline, without testing all pairs.
//!
//! The grid covers the segments' bounding box with square cells, about one
//! cell per segment (at most `4·segments` cells in all); each segment is
//! listed in every cell its bounding box meets. For well-spread polylines
//! (refined curves are) both queries cost about `O(N)`; many segments piled
//! into one cell degrade towards testing their pairs.

use glam::DVec2;

/// The segments of a polyline in a uniform grid.
#[derive(Debug, Clone)]
pub struct SegmentGrid {
    /// The segments `(a, b)`; segment `k` runs from vertex `k` to `k + 1`.
    segments: Vec<(DVec2, DVec2)>,
    origin: DVec2,
    cell: f64,
    cols: usize,
    rows: usize,
    /// The segment indices of each cell, CSR style: cell `c` holds
    /// `items[starts[c]..starts[c + 1]]`.
    starts: Vec<usize>,
    items: Vec<u32>,
}

impl SegmentGrid {
    /// The grid of the polyline through `points` (closed: with the segment
    /// from the last point back to the first).
    #[must_use]
    pub fn new(points: &[DVec2], closed: bool) -> Self {
        let n = points.len();
        let count = match n {
            0 | 1 => 0,
            _ if closed => n,
            _ => n - 1,
        };
        let segments: Vec<(DVec2, DVec2)> = (0..count)
            .map(|k| (points[k], points[(k + 1) % n]))
            .collect();
        let (lo, hi) = points.iter().fold(
            (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        let extent = if n == 0 { DVec2::ZERO } else { hi - lo };
        let side = extent.max_element();
        let target = segments.len().max(1) as f64;
        let mut cell = if side > 0.0 && side.is_finite() {
            (extent.x.max(side * 1e-9) * extent.y.max(side * 1e-9) / target).sqrt()
        } else {
            1.0
        };
        if !side.is_finite() {
            // Coordinates so far apart that the extent overflows: one cell.
            cell = f64::INFINITY;
        } else if !(cell > 0.0 && cell.is_finite()) {
            cell = 1.0;
        }
        let dims = |cell: f64| {
            (
                ((extent.x / cell).floor() as usize + 1),
                ((extent.y / cell).floor() as usize + 1),
            )
        };
        let (mut cols, mut rows) = dims(cell);
        while cols.saturating_mul(rows) > 4 * segments.len().max(1) && cell.is_finite() {
            cell *= 2.0;
            (cols, rows) = dims(cell);
        }
        let mut grid = Self {
            segments,
            origin: if n == 0 { DVec2::ZERO } else { lo },
            cell,
            cols,
            rows,
            starts: vec![0; cols * rows + 1],
            items: Vec::new(),
        };
        // Two passes: count, then place.
        for k in 0..grid.segments.len() {
            let (c0, r0, c1, r1) = grid.span(k);
            for r in r0..=r1 {
                for c in c0..=c1 {
                    grid.starts[r * cols + c + 1] += 1;
                }
            }
        }
        for c in 0..cols * rows {
            grid.starts[c + 1] += grid.starts[c];
        }
        let mut fill = grid.starts.clone();
        grid.items = vec![0; grid.starts[cols * rows]];
        for k in 0..grid.segments.len() {
            let (c0, r0, c1, r1) = grid.span(k);
            for r in r0..=r1 {
                for c in c0..=c1 {
                    let slot = &mut fill[r * cols + c];
                    grid.items[*slot] = k as u32;
                    *slot += 1;
                }
            }
        }
        grid
    }

    /// The cell (column, row) of a point, clamped into the grid.
    fn cell_of(&self, p: DVec2) -> (usize, usize) {
        let d = (p - self.origin) / self.cell;
        let clamp = |x: f64, max: usize| (x.max(0.0) as usize).min(max - 1);
        (clamp(d.x, self.cols), clamp(d.y, self.rows))
    }

    /// The cells `(c0, r0, c1, r1)` segment `k`'s bounding box meets.
    fn span(&self, k: usize) -> (usize, usize, usize, usize) {
        let (a, b) = self.segments[k];
        let (c0, r0) = self.cell_of(a.min(b));
        let (c1, r1) = self.cell_of(a.max(b));
        (c0, r0, c1, r1)
    }

    fn cell_items(&self, c: usize, r: usize) -> &[u32] {
        let i = r * self.cols + c;
        &self.items[self.starts[i]..self.starts[i + 1]]
    }

    /// The number of crossing pairs of non-adjacent segments of the polyline
    /// this grid holds (`closed` as given to [`SegmentGrid::new`]).
    ///
    /// Two segments `ab` and `cd` cross when `c, d` lie on different sides of
    /// the line `ab` and `a, b` on different sides of the line `cd`, where a
    /// point exactly on a line counts as on its left (as a tiny perturbation
    /// would put it). So a crossing through a shared vertex of one polyline
    /// branch counts once, not twice; collinear overlaps and zero-length
    /// segments count none. Adjacent segments (sharing a vertex by index,
    /// the first and last of a closed polyline included) are never compared.
    #[must_use]
    pub fn self_intersections(&self, closed: bool) -> usize {
        let count = self.segments.len();
        let adjacent = |i: usize, j: usize| {
            let (i, j) = (i.min(j), i.max(j));
            j == i + 1 || (closed && i == 0 && j + 1 == count) || i == j
        };
        let mut crossings = 0;
        for r in 0..self.rows {
            for c in 0..self.cols {
                let cell = self.cell_items(c, r);
                for (x, &i) in cell.iter().enumerate() {
                    let (ci, ri, _, _) = self.span(i as usize);
                    for &j in &cell[x + 1..] {
                        let (i, j) = (i as usize, j as usize);
                        if adjacent(i, j) {
                            continue;
                        }
                        // Count each pair once: in the first cell both
                        // bounding boxes share.
                        let (cj, rj, _, _) = self.span(j);
                        if (ci.max(cj), ri.max(rj)) != (c, r) {
                            continue;
                        }
                        let (a, b) = self.segments[i];
                        let (p, q) = self.segments[j];
                        if segments_cross(a, b, p, q) {
                            crossings += 1;
                        }
                    }
                }
            }
        }
        crossings
    }

    /// The distance from `p` to the nearest segment (`+∞` when there is
    /// none): rings of cells are searched outwards until no farther cell can
    /// hold anything nearer.
    #[must_use]
    pub fn distance(&self, p: DVec2) -> f64 {
        if self.segments.is_empty() {
            return f64::INFINITY;
        }
        let (pc, pr) = self.cell_of(p);
        let mut best = f64::INFINITY;
        let max_ring = self.cols.max(self.rows);
        for ring in 0..=max_ring {
            let (c0, c1) = (pc.saturating_sub(ring), (pc + ring).min(self.cols - 1));
            let (r0, r1) = (pr.saturating_sub(ring), (pr + ring).min(self.rows - 1));
            for r in r0..=r1 {
                for c in c0..=c1 {
                    let on_ring =
                        r + ring == pr || r == pr + ring || c + ring == pc || c == pc + ring;
                    if !on_ring {
                        continue;
                    }
                    for &k in self.cell_items(c, r) {
                        let (a, b) = self.segments[k as usize];
                        best = best.min(point_segment_distance(p, a, b));
                    }
                }
            }
            // Every cell outside this ring is at least `ring · cell` away.
            if best <= ring as f64 * self.cell {
                break;
            }
        }
        best
    }
}

/// The sign of the turn `a → b → c`, with 0 counted as positive.
fn left_of(a: DVec2, b: DVec2, c: DVec2) -> bool {
    (b - a).perp_dot(c - a) >= 0.0
}

/// Whether the segments `ab` and `cd` cross (see
/// [`SegmentGrid::self_intersections`] for points on a line).
#[must_use]
pub fn segments_cross(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    if a == b || c == d {
        return false;
    }
    left_of(a, b, c) != left_of(a, b, d) && left_of(c, d, a) != left_of(c, d, b)
}

/// The distance from `p` to the segment `ab`.
#[must_use]
pub fn point_segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + t * ab - p).length()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn a_crossing_through_a_vertex_counts_once() {
        // A bow tie whose crossing is a vertex of both branches.
        let pts = [
            v(-1.0, -1.0),
            v(0.0, 0.0),
            v(1.0, 1.0),
            v(1.0, -1.0),
            v(0.0, 0.0),
            v(-1.0, 1.0),
        ];
        assert_eq!(SegmentGrid::new(&pts, true).self_intersections(true), 1);
        let square = [v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0), v(0.0, 1.0)];
        assert_eq!(SegmentGrid::new(&square, true).self_intersections(true), 0);
        // Segments 0 ((0,0)–(1,1)) and 2 ((1,0)–(0,1)) cross at (½,½), open
        // or closed: opening the bow removes only the closing edge
        // (0,1)–(0,0), which crosses nothing. (This once expected 0 when
        // open, which miscounted the picture.)
        let bow = [v(0.0, 0.0), v(1.0, 1.0), v(1.0, 0.0), v(0.0, 1.0)];
        assert_eq!(SegmentGrid::new(&bow, true).self_intersections(true), 1);
        assert_eq!(SegmentGrid::new(&bow, false).self_intersections(false), 1);
        // Here the one crossing is made by the closing edge (1,1)–(0,0)
        // with segment 1 ((0,1)–(1,0)): 1 closed, 0 open.
        let z = [v(0.0, 0.0), v(0.0, 1.0), v(1.0, 0.0), v(1.0, 1.0)];
        assert_eq!(SegmentGrid::new(&z, true).self_intersections(true), 1);
        assert_eq!(SegmentGrid::new(&z, false).self_intersections(false), 0);
    }

    #[test]
    fn grid_matches_all_pairs_on_a_scribble() {
        // A deterministic scribble with many crossings.
        let pts: Vec<DVec2> = (0..300)
            .map(|i| {
                let t = i as f64 * 0.37;
                v(
                    (t * 1.3).sin() * (1.0 + 0.3 * t.cos()),
                    (t * 0.7).cos() * 2.0,
                )
            })
            .collect();
        for closed in [false, true] {
            let n = pts.len();
            let count = if closed { n } else { n - 1 };
            let seg = |k: usize| (pts[k], pts[(k + 1) % n]);
            let mut brute = 0;
            for i in 0..count {
                for j in i + 2..count {
                    if closed && i == 0 && j == count - 1 {
                        continue;
                    }
                    let (a, b) = seg(i);
                    let (c, d) = seg(j);
                    brute += usize::from(segments_cross(a, b, c, d));
                }
            }
            assert!(brute > 50);
            let grid = SegmentGrid::new(&pts, closed);
            assert_eq!(grid.self_intersections(closed), brute);
            for k in 0..50 {
                let p = v(k as f64 * 0.1 - 2.5, (k as f64).sin() * 3.0);
                let want = (0..count)
                    .map(|i| point_segment_distance(p, seg(i).0, seg(i).1))
                    .fold(f64::INFINITY, f64::min);
                assert_eq!(grid.distance(p), want);
            }
        }
    }
}
