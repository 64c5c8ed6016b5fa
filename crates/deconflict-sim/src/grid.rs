//! Who senses whom: everyone (the paper's assumption) or everyone within a range R, found
//! with a uniform grid so that a step costs O(N·k) rather than O(N²).
//!
//! The grid is rebuilt every step by a counting sort of the vehicles into cells of side
//! ≥ R over their bounding box: O(N), no hashing, and each query scans the 3×3 cells around
//! the vehicle. The world sorts each neighbour list by vehicle index, so sensing through the
//! grid with a range covering everyone is bit-identical to all-to-all.

use deconflict::{Vec2, VehicleState};
use rayon::prelude::*;

/// The bounding box of `points`: (lower-left, upper-right); inverted for no points.
fn bounds(points: impl Iterator<Item = Vec2>) -> (Vec2, Vec2) {
    let (mut lo, mut hi) = (Vec2::new(f64::MAX, f64::MAX), Vec2::new(f64::MIN, f64::MIN));
    for p in points {
        lo = Vec2::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Vec2::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    (lo, hi)
}

/// A uniform grid over a set of points, rebuilt in place (no allocation once warmed up).
#[derive(Clone, Debug, Default)]
pub struct Grid {
    cell: f64,
    origin: Vec2,
    nx: usize,
    ny: usize,
    /// Start of each cell's run in `order` (len nx·ny + 1).
    starts: Vec<u32>,
    /// Point indices sorted by cell, increasing index within a cell.
    order: Vec<u32>,
}

impl Grid {
    /// Empty grid.
    pub fn new() -> Self {
        Grid::default()
    }

    /// Rebuilds over `points` with cells of side at least `range` (> 0). The side grows
    /// when the bounding box would need more than ~4 cells per point (sparse outliers),
    /// which keeps memory O(N) and stays correct: a query only needs side ≥ range.
    pub fn rebuild(&mut self, points: impl ExactSizeIterator<Item = Vec2> + Clone, range: f64) {
        let (lo, hi) = bounds(points.clone());
        self.rebuild_within(points, lo, hi, range);
    }

    /// [`Grid::rebuild`] over the positions of `states`, with the bounding box found in
    /// parallel (minima and maxima: the same box for any split).
    pub(crate) fn rebuild_states(&mut self, states: &[VehicleState], range: f64) {
        const SPLIT: usize = 4096;
        if states.len() <= SPLIT {
            // Small worlds stay on the calling thread.
            return self.rebuild(states.iter().map(|s| s.position), range);
        }
        let (lo, hi) = states
            .par_chunks(SPLIT)
            .map(|c| bounds(c.iter().map(|s| s.position)))
            .reduce(
                || bounds(core::iter::empty()),
                |(lo_a, hi_a), (lo_b, hi_b)| {
                    (
                        Vec2::new(lo_a.x.min(lo_b.x), lo_a.y.min(lo_b.y)),
                        Vec2::new(hi_a.x.max(hi_b.x), hi_a.y.max(hi_b.y)),
                    )
                },
            );
        self.rebuild_within(states.iter().map(|s| s.position), lo, hi, range);
    }

    fn rebuild_within(
        &mut self,
        points: impl ExactSizeIterator<Item = Vec2> + Clone,
        mut lo: Vec2,
        mut hi: Vec2,
        range: f64,
    ) {
        let n = points.len();
        if n == 0 {
            lo = Vec2::ZERO;
            hi = Vec2::ZERO;
        }
        let max_cells = 4 * n + 64;
        // Cells along a side of length `d`, if fewer than `max_cells` (None for a span that
        // overflows f64, e.g. points at ±1.5e308, or a NaN from an infinite cell).
        let cells_along = |d: f64, cell: f64| {
            let c = d / cell;
            (c < max_cells as f64).then(|| c as usize + 1)
        };
        let mut cell = range;
        let (nx, ny) = loop {
            match (
                cells_along(hi.x - lo.x, cell),
                cells_along(hi.y - lo.y, cell),
            ) {
                (Some(nx), Some(ny)) if nx.saturating_mul(ny) <= max_cells => break (nx, ny),
                // Points so far apart that no finite cell covers their span: one cell of
                // infinite side holds them all (queries then scan everyone, still correct).
                _ if !cell.is_finite() => break (1, 1),
                _ => cell *= 2.0,
            }
        };
        self.cell = cell;
        self.origin = lo;
        self.nx = nx;
        self.ny = ny;
        self.starts.clear();
        self.starts.resize(nx * ny + 1, 0);
        for p in points.clone() {
            let c = self.cell_index(p);
            self.starts[c + 1] += 1;
        }
        for c in 0..nx * ny {
            self.starts[c + 1] += self.starts[c];
        }
        self.order.clear();
        self.order.resize(n, 0);
        // Counting sort; filling in increasing index keeps each cell's run sorted. Cells are
        // computed again rather than stored (4 bytes per point less).
        let mut fill = core::mem::take(&mut self.starts);
        for (i, p) in points.enumerate() {
            let slot = &mut fill[self.cell_index(p)];
            self.order[*slot as usize] = i as u32;
            *slot += 1;
        }
        // `fill[c]` now holds the end of cell c = start of c+1; shift back.
        for c in (1..=nx * ny).rev() {
            fill[c] = fill[c - 1];
        }
        fill[0] = 0;
        self.starts = fill;
    }

    fn cell_coords(&self, p: Vec2) -> (usize, usize) {
        let cx = (((p.x - self.origin.x) / self.cell) as usize).min(self.nx - 1);
        let cy = (((p.y - self.origin.y) / self.cell) as usize).min(self.ny - 1);
        (cx, cy)
    }

    fn cell_index(&self, p: Vec2) -> usize {
        let (cx, cy) = self.cell_coords(p);
        cy * self.nx + cx
    }

    /// Calls `visit(j)` for every point j in the 3×3 cells around the cell of `p` (for a
    /// point of the set, including itself), cell by cell. Every point within `range` of `p`
    /// is visited when `p` lies in the grid's bounding box (a point of the set always
    /// does). Callers filter by distance.
    #[inline]
    pub fn for_each_candidate(&self, p: Vec2, mut visit: impl FnMut(usize)) {
        for run in self.candidate_runs(p) {
            for &j in run {
                visit(j as usize);
            }
        }
    }

    /// The points of [`Grid::for_each_candidate`] as up to three runs of indices, one per
    /// row of up to three cells.
    #[inline]
    pub fn candidate_runs(&self, p: Vec2) -> impl Iterator<Item = &[u32]> + '_ {
        let (cx, cy) = self.cell_coords(p);
        let x0 = cx.saturating_sub(1);
        let x1 = (cx + 1).min(self.nx - 1);
        (cy.saturating_sub(1)..=(cy + 1).min(self.ny - 1)).map(move |y| {
            // Cells x0..=x1 of one row are contiguous in `order`.
            let row = y * self.nx;
            let (a, b) = (
                self.starts[row + x0] as usize,
                self.starts[row + x1 + 1] as usize,
            );
            &self.order[a..b]
        })
    }

    /// Writes to `out`, in increasing order, the indices j of the states whose position is
    /// closer to that of `states[i]` than √`r2` (squared distance below `r2`), `i` itself
    /// included if it is (it is, at distance 0, unless `r2` is 0 or the position is NaN),
    /// and returns where `i` is in `out`. The grid must have been built over the positions
    /// of `states` with cells of side ≥ √`r2`.
    ///
    /// # Runtime
    /// O(c) for c candidates in the 3×3 cells around `states[i]`, plus a sort of the k kept
    /// when the storage order is not the cell order (O(k log k)).
    #[inline(never)]
    pub(crate) fn neighbours_of(
        &self,
        i: usize,
        states: &[VehicleState],
        r2: f64,
        out: &mut Vec<u32>,
    ) -> Option<usize> {
        out.clear();
        let p = states.get(i)?.position;
        let mut runs: [&[u32]; 3] = [&[]; 3];
        for (slot, run) in runs.iter_mut().zip(self.candidate_runs(p)) {
            *slot = run;
        }
        out.resize(runs.iter().map(|r| r.len()).sum(), 0);
        // Branch-free filter: whether a candidate is in range is a coin flip to the branch
        // predictor, so every candidate is written and the end advances by the test.
        let mut kept = 0;
        for run in runs {
            for &j in run {
                let d = states[j as usize].position - p;
                out[kept] = j;
                kept += usize::from(d.length_squared() < r2);
            }
        }
        out.truncate(kept);
        // Index order: identical inputs give identical bits, and a range covering everyone
        // gives the all-to-all list. Stored in cell order (as a re-sorted world is), the
        // candidates come sorted already.
        if !out.is_sorted() {
            out.sort_unstable();
        }
        out.binary_search(&(i as u32)).ok()
    }

    /// Point indices in cell order (row by row), increasing within a cell: a visiting order
    /// in which consecutive points are spatial neighbours.
    pub fn order(&self) -> &[u32] {
        &self.order
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    /// Regression (issue 11): points 1e20 or ±1.5e308 apart overflowed the cell count and
    /// indexed out of bounds. Every point must still be a candidate of every other within
    /// range, and the grid must hold all of them.
    #[test]
    fn far_apart_points_do_not_overflow_the_grid() {
        for far in [1e20, 1e300, f64::MAX] {
            let points = [
                Vec2::new(0.0, 0.0),
                Vec2::new(far, 0.0),
                Vec2::new(-far, -far),
            ];
            let mut grid = Grid::new();
            grid.rebuild(points.iter().copied(), 10.0);
            assert_eq!(grid.order().len(), 3, "far = {far}");
            for p in points {
                let mut seen = Vec::new();
                grid.for_each_candidate(p, |j| seen.push(j));
                assert!(!seen.is_empty(), "far = {far}: {p:?} is in no cell");
            }
        }
    }

    #[test]
    fn grid_finds_exactly_the_points_within_range() {
        let mut rng = SplitMix64::new(7);
        let pts: Vec<Vec2> = (0..500)
            .map(|_| Vec2::new(rng.range(-50.0, 50.0), rng.range(-20.0, 30.0)))
            .collect();
        let mut grid = Grid::new();
        for range in [0.5, 3.0, 11.0, 200.0] {
            grid.rebuild(pts.iter().copied(), range);
            for i in 0..pts.len() {
                let mut found = Vec::new();
                grid.for_each_candidate(pts[i], |j| {
                    if j != i && (pts[j] - pts[i]).length() < range {
                        found.push(j)
                    }
                });
                found.sort_unstable();
                let truth: Vec<usize> = (0..pts.len())
                    .filter(|&j| j != i && (pts[j] - pts[i]).length() < range)
                    .collect();
                assert_eq!(found, truth, "point {i}, range {range}");
            }
        }
    }

    #[test]
    fn collinear_and_coincident_points_are_fine() {
        let pts: Vec<Vec2> = (0..100).map(|i| Vec2::new(i as f64 * 0.1, 0.0)).collect();
        let mut grid = Grid::new();
        grid.rebuild(pts.iter().copied(), 1.0);
        let mut count = 0;
        grid.for_each_candidate(pts[50], |_| count += 1);
        assert!(count >= 20);
        let same = vec![Vec2::new(1.0, 1.0); 40];
        grid.rebuild(same.iter().copied(), 1.0);
        let mut count = 0;
        grid.for_each_candidate(same[0], |_| count += 1);
        assert_eq!(count, 40);
    }
}
