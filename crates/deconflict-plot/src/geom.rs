//! Small numeric helpers in data coordinates: interpolation, circles, clipping, angle wrapping,
//! interval unions, equal-aspect ranges. No drawing here.

use std::f64::consts::{PI, TAU};
use std::ops::Range;

/// Axis-aligned bounding box that grows as points are added.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bbox {
    pub(crate) x0: f64,
    pub(crate) x1: f64,
    pub(crate) y0: f64,
    pub(crate) y1: f64,
}

impl Bbox {
    pub(crate) fn empty() -> Self {
        Self {
            x0: f64::INFINITY,
            x1: f64::NEG_INFINITY,
            y0: f64::INFINITY,
            y1: f64::NEG_INFINITY,
        }
    }

    pub(crate) fn add(&mut self, x: f64, y: f64) {
        self.x0 = self.x0.min(x);
        self.x1 = self.x1.max(x);
        self.y0 = self.y0.min(y);
        self.y1 = self.y1.max(y);
    }
}

/// Ranges for a plotting area of `px_w` x `px_h` pixels that contain `b` grown by `pad` on every
/// side plus a 4 % margin, with the same data units per pixel on both axes, centred on `b`.
pub(crate) fn equal_aspect(b: Bbox, pad: f64, px_w: u32, px_h: u32) -> (Range<f64>, Range<f64>) {
    let (cx, cy) = ((b.x0 + b.x1) / 2.0, (b.y0 + b.y1) / 2.0);
    let span_x = (b.x1 - b.x0) + 2.0 * pad;
    let span_y = (b.y1 - b.y0) + 2.0 * pad;
    let (w, h) = (f64::from(px_w.max(1)), f64::from(px_h.max(1)));
    let mut per_px = (span_x / w).max(span_y / h) * 1.08;
    // Everything at one point (and no padding): show about one unit around it.
    let floor = 1e-9 * cx.abs().max(cy.abs()).max(1.0);
    if per_px.is_nan() || per_px <= floor / w.min(h) {
        per_px = 2.0 / w.min(h);
    }
    let (hw, hh) = (per_px * w / 2.0, per_px * h / 2.0);
    (cx - hw..cx + hw, cy - hh..cy + hh)
}

/// Linear interpolation of the series `v` sampled at the sorted times `t`, clamped at the ends.
pub(crate) fn interp(t: &[f64], v: &[f64], tq: f64) -> f64 {
    let n = t.len();
    let k = t.partition_point(|&a| a <= tq);
    if k == 0 {
        return v[0];
    }
    if k >= n {
        return v[n - 1];
    }
    let (ta, tb) = (t[k - 1], t[k]);
    if tb <= ta {
        return v[k];
    }
    let s = (tq - ta) / (tb - ta);
    v[k - 1] + s * (v[k] - v[k - 1])
}

/// `t0, t0 + every, t0 + 2 every, …` up to `t1`, plus `t1` itself (not duplicated when a step
/// lands on it to within a millionth of `every`). `every` may be `+inf` (start and end only).
pub(crate) fn marker_times(t0: f64, t1: f64, every: f64) -> Vec<f64> {
    let mut out = vec![t0];
    if every.is_finite() {
        let mut k = 1.0;
        loop {
            let tk = t0 + k * every;
            if tk >= t1 - 1e-6 * every {
                break;
            }
            out.push(tk);
            k += 1.0;
        }
    }
    if t1 > t0 {
        out.push(t1);
    }
    out
}

/// A closed polygon approximating the circle of radius `r` around `(cx, cy)`.
pub(crate) fn circle(cx: f64, cy: f64, r: f64, segments: usize) -> Vec<(f64, f64)> {
    (0..=segments)
        .map(|k| {
            let a = TAU * k as f64 / segments as f64;
            (cx + r * a.cos(), cy + r * a.sin())
        })
        .collect()
}

/// Splits a polyline into the pieces that lie within `y0 <= y <= y1`, adding the crossing points,
/// so that out-of-range parts are cut rather than flattened onto the border.
pub(crate) fn clip_y(pts: &[(f64, f64)], y0: f64, y1: f64) -> Vec<Vec<(f64, f64)>> {
    let inside = |p: (f64, f64)| p.1 >= y0 && p.1 <= y1;
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for (k, &p) in pts.iter().enumerate() {
        if k > 0 {
            let q = pts[k - 1];
            // Parametric clip of the segment q -> p against the slab y0..y1.
            let (dy, dx) = (p.1 - q.1, p.0 - q.0);
            let (mut s0, mut s1) = (0.0_f64, 1.0_f64);
            if dy == 0.0 {
                if !inside(q) {
                    s0 = 1.0;
                    s1 = 0.0;
                }
            } else {
                let a = (y0 - q.1) / dy;
                let b = (y1 - q.1) / dy;
                s0 = s0.max(a.min(b));
                s1 = s1.min(a.max(b));
            }
            if s0 <= s1 {
                let at = |s: f64| (q.0 + s * dx, q.1 + s * dy);
                if cur.is_empty() {
                    cur.push(at(s0));
                }
                cur.push(at(s1));
                if s1 < 1.0 {
                    runs.push(std::mem::take(&mut cur));
                }
            } else if !cur.is_empty() {
                runs.push(std::mem::take(&mut cur));
            }
        } else if pts.len() == 1 && inside(p) {
            cur.push(p);
        }
    }
    if !cur.is_empty() {
        runs.push(cur);
    }
    runs
}

/// `a` wrapped to `[0, 2π)`.
pub(crate) fn wrap_2pi(a: f64) -> f64 {
    let w = a.rem_euclid(TAU);
    if w >= TAU {
        0.0
    } else {
        w
    }
}

/// `a` wrapped to `[-π, π)`.
fn wrap_pi(a: f64) -> f64 {
    wrap_2pi(a + PI) - PI
}

/// The heading as polylines in `(t, heading in [0, 2π])`, broken where it wraps: the piece that
/// leaves through 2π (or 0) ends on that edge and the next piece starts on the opposite edge at
/// the interpolated crossing time. Between samples the heading is taken to turn the short way.
pub(crate) fn heading_runs(t: &[f64], heading: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut cur = Vec::new();
    for k in 0..t.len() {
        let w = wrap_2pi(heading[k]);
        if k == 0 {
            cur.push((t[0], w));
            continue;
        }
        let wp = wrap_2pi(heading[k - 1]);
        let d = wrap_pi(heading[k] - heading[k - 1]);
        let unwrapped = wp + d;
        if !(0.0..TAU).contains(&unwrapped) {
            let (edge, other) = if unwrapped >= TAU {
                (TAU, 0.0)
            } else {
                (0.0, TAU)
            };
            let s = if d != 0.0 { (edge - wp) / d } else { 0.0 };
            let tc = t[k - 1] + s.clamp(0.0, 1.0) * (t[k] - t[k - 1]);
            cur.push((tc, edge));
            runs.push(std::mem::take(&mut cur));
            cur.push((tc, other));
        }
        cur.push((t[k], w));
    }
    if !cur.is_empty() {
        runs.push(cur);
    }
    runs
}

/// The arc `(lo, hi)` (radians, `hi >= lo`) as at most two intervals within `[0, 2π]`: `lo` is
/// wrapped into `[0, 2π)` and the part above 2π is moved to the bottom. Widths above 2π are
/// clamped to the full circle.
pub(crate) fn arc_pieces(lo: f64, hi: f64) -> impl Iterator<Item = (f64, f64)> {
    let width = (hi - lo).clamp(0.0, TAU);
    let a = wrap_2pi(lo);
    let b = a + width;
    let (first, second) = if b <= TAU {
        ((a, b), None)
    } else {
        ((a, TAU), Some((0.0, b - TAU)))
    };
    std::iter::once(first).chain(second)
}

/// Sorts and merges overlapping or touching intervals in place.
pub(crate) fn union(iv: &mut Vec<(f64, f64)>) {
    iv.sort_by(|p, q| p.0.total_cmp(&q.0));
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(iv.len());
    for &(a, b) in iv.iter() {
        match out.last_mut() {
            Some(last) if a <= last.1 => last.1 = last.1.max(b),
            _ => out.push((a, b)),
        }
    }
    *iv = out;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interp_clamps_and_interpolates() {
        let t = [0.0, 1.0, 2.0];
        let v = [0.0, 10.0, 0.0];
        assert_eq!(interp(&t, &v, -1.0), 0.0);
        assert_eq!(interp(&t, &v, 0.5), 5.0);
        assert_eq!(interp(&t, &v, 1.5), 5.0);
        assert_eq!(interp(&t, &v, 3.0), 0.0);
    }

    #[test]
    fn marker_times_include_both_ends_once() {
        assert_eq!(marker_times(0.0, 2.0, 1.0), vec![0.0, 1.0, 2.0]);
        assert_eq!(marker_times(0.0, 2.5, 1.0), vec![0.0, 1.0, 2.0, 2.5]);
        assert_eq!(marker_times(0.0, 2.5, f64::INFINITY), vec![0.0, 2.5]);
        assert_eq!(marker_times(1.0, 1.0, 1.0), vec![1.0]);
    }

    #[test]
    fn clip_cuts_out_of_range_parts() {
        let pts = [(0.0, 0.0), (1.0, 2.0), (2.0, 0.0)];
        let runs = clip_y(&pts, -1.0, 1.0);
        assert_eq!(
            runs,
            vec![vec![(0.0, 0.0), (0.5, 1.0)], vec![(1.5, 1.0), (2.0, 0.0)]]
        );
        assert!(clip_y(&[(0.0, 5.0), (1.0, 6.0)], -1.0, 1.0).is_empty());
    }

    #[test]
    fn heading_breaks_at_wrap() {
        let t = [0.0, 1.0, 2.0];
        let h = [TAU - 0.1, TAU + 0.1, TAU + 0.3];
        let runs = heading_runs(&t, &h);
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[0].last().unwrap().1, TAU);
        assert!((runs[0].last().unwrap().0 - 0.5).abs() < 1e-9);
        assert_eq!(runs[1][0].1, 0.0);
        assert!((runs[1].last().unwrap().1 - 0.3).abs() < 1e-9);
    }

    #[test]
    fn arcs_wrap_and_union_merges() {
        let p: Vec<_> = arc_pieces(6.0, 7.0).collect();
        assert_eq!(p.len(), 2);
        assert_eq!(p[0], (6.0, TAU));
        assert!((p[1].1 - (7.0 - TAU)).abs() < 1e-12);
        let mut iv = vec![(3.0, 4.0), (0.0, 1.0), (0.5, 2.0)];
        union(&mut iv);
        assert_eq!(iv, vec![(0.0, 2.0), (3.0, 4.0)]);
    }

    #[test]
    fn equal_aspect_has_same_units_per_pixel() {
        let mut b = Bbox::empty();
        b.add(-8.0, -3.0);
        b.add(8.0, 3.0);
        let (x, y) = equal_aspect(b, 1.0, 700, 600);
        let ux = (x.end - x.start) / 700.0;
        let uy = (y.end - y.start) / 600.0;
        assert!((ux - uy).abs() < 1e-12);
        assert!(x.start < -9.0 && x.end > 9.0 && y.start < -4.0 && y.end > 4.0);
    }
}
