//! Fig. 9 of the paper: one vehicle's conflicting headings over time as shaded bands, with its
//! own heading drawn as a line, both on `[0, 2π)`.

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, TAU};
use std::ops::Range;

use crate::error::{InputError, PlotError};
use crate::geom::{arc_pieces, heading_runs, union};
use crate::legend::{self, Entry, Key};
use crate::render::{to_memory, Rendered};
use crate::scene::{AreaResult, Scene};
use crate::style::{chart_builder, mesh, page};
use crate::validate;

/// Fig. 9 of the paper: one vehicle's conflicting headings over time as shaded bands, with its
/// heading as a line. See [`render_bands`].
#[derive(Debug, Clone, Copy)]
pub struct BandsFigure<'a> {
    /// Title above the chart.
    pub title: &'a str,
    /// Sample times (s), non-decreasing, at least one.
    pub t: &'a [f64],
    /// Heading (rad) at each sample; wrapped to `[0, 2π)` for drawing, the line broken at wraps.
    pub heading: &'a [f64],
    /// Per time sample, the conflicting arcs as `(lo, hi)` (rad): `lo` in `[0, 2π)`, `hi = lo +
    /// width` may exceed 2π (the part above 2π is drawn wrapped to the bottom).
    pub bands: &'a [Vec<(f64, f64)>],
}

/// Fill of the conflicting-heading bands (opaque, so adjacent columns leave no seams).
const BAND: RGBColor = RGBColor(246, 180, 170);
/// The vehicle's own heading.
const HEADING: RGBColor = RGBColor(0, 0, 0);

/// Renders one vehicle's conflicting headings over time as shaded bands with its heading as a
/// line (the paper's Fig. 9) as SVG and PNG.
///
/// `t`, `heading` and `bands` must have the same non-zero length, `t` finite and non-decreasing,
/// `heading` finite. `bands[k]` lists the arcs `(lo, hi)` (rad) of headings in conflict at
/// `t[k]`; every `lo` and `hi` must be finite with `hi >= lo`. `lo` is normally in `[0, 2π)`
/// (other values are wrapped), the part of an arc above 2π is drawn wrapped to the bottom, and
/// an arc wider than 2π shades the whole column. Sample `k` shades the time between the
/// midpoints to its neighbours; when there are more samples than pixel columns, the arcs of the
/// samples sharing a column are merged, so no conflict, however brief, disappears.
///
/// The heading is wrapped to `[0, 2π)`; where it wraps the line leaves through one edge and
/// comes back through the other, with no vertical jump drawn.
pub fn render_bands(fig: &BandsFigure) -> Result<Rendered, PlotError> {
    to_memory(fig)
}

fn validate_fig(fig: &BandsFigure) -> Result<(), InputError> {
    validate::time_axis("t", fig.t, "")?;
    let n = fig.t.len();
    validate::series("heading", fig.heading, n, "")?;
    if fig.bands.len() != n {
        return Err(InputError::new(
            "bands",
            format!("has {} samples but t has {n}", fig.bands.len()),
        ));
    }
    for (k, arcs) in fig.bands.iter().enumerate() {
        for (j, &(lo, hi)) in arcs.iter().enumerate() {
            if !(lo.is_finite() && hi.is_finite()) {
                return Err(InputError::new(
                    format!("bands[{k}][{j}]"),
                    format!("is ({lo}, {hi}) (must be finite)"),
                ));
            }
            if hi < lo {
                return Err(InputError::new(
                    format!("bands[{k}][{j}]"),
                    format!("is ({lo}, {hi}) (hi must be >= lo)"),
                ));
            }
        }
    }
    Ok(())
}

/// A time span `[a, b]` with the merged conflicting intervals within `[0, 2π]`.
#[derive(Debug, PartialEq)]
struct Column {
    a: f64,
    b: f64,
    arcs: Vec<(f64, f64)>,
}

/// Groups the samples into at most `ncols` time columns, merging the arcs within each column and
/// then neighbouring columns whose arcs are identical.
fn columns(t: &[f64], bands: &[Vec<(f64, f64)>], ncols: usize) -> Vec<Column> {
    let n = t.len();
    let (t0, t1) = (t[0], t[n - 1]);
    let ncols = ncols.max(1);
    let bucket = |tk: f64| {
        if t1 > t0 {
            (((tk - t0) / (t1 - t0) * ncols as f64) as usize).min(ncols - 1)
        } else {
            0
        }
    };
    let mut cols: Vec<(usize, Column)> = Vec::new();
    for k in 0..n {
        let a = if k == 0 { t0 } else { 0.5 * (t[k - 1] + t[k]) };
        let b = if k + 1 == n {
            t1
        } else {
            0.5 * (t[k] + t[k + 1])
        };
        let arcs = bands[k].iter().flat_map(|&(lo, hi)| arc_pieces(lo, hi));
        let bk = bucket(t[k]);
        match cols.last_mut() {
            Some((last, col)) if *last == bk => {
                col.b = b;
                col.arcs.extend(arcs);
            }
            _ => cols.push((
                bk,
                Column {
                    a,
                    b,
                    arcs: arcs.collect(),
                },
            )),
        }
    }
    let mut out: Vec<Column> = Vec::with_capacity(cols.len());
    for (_, mut col) in cols {
        union(&mut col.arcs);
        match out.last_mut() {
            Some(prev) if prev.arcs == col.arcs => prev.b = col.b,
            _ => out.push(col),
        }
    }
    out
}

/// The heading axis `[0, 2π]`, ticked at multiples of π/2 (grid at π/4), labelled in π.
#[derive(Clone)]
struct HeadingAxis(RangedCoordf64);

impl HeadingAxis {
    fn new() -> Self {
        Self((0.0..TAU).into())
    }
}

impl Ranged for HeadingAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.0.map(value, limit)
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        let step = if hint.weight().allow_light_points() {
            FRAC_PI_4
        } else {
            FRAC_PI_2
        };
        let count = (TAU / step).round() as usize;
        (0..=count).map(|k| k as f64 * step).collect()
    }

    fn range(&self) -> Range<f64> {
        0.0..TAU
    }
}

/// `v` (a multiple of π/4) written in terms of π: `0`, `π/4`, `π/2`, `3π/4`, `π`, … `2π`.
fn pi_label(v: &f64) -> String {
    let quarters = (v / FRAC_PI_4).round() as i64;
    let (num, den) = match quarters {
        q if q % 4 == 0 => (q / 4, 1),
        q if q % 2 == 0 => (q / 2, 2),
        q => (q, 4),
    };
    match (num, den) {
        (0, _) => "0".to_owned(),
        (1, 1) => "π".to_owned(),
        (n, 1) => format!("{n}π"),
        (1, d) => format!("π/{d}"),
        (n, d) => format!("{n}π/{d}"),
    }
}

impl Scene for BandsFigure<'_> {
    fn validate(&self) -> Result<(), InputError> {
        validate_fig(self)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> AreaResult<DB> {
        let (area, legend_area) = page(root, self.title)?;
        let n = self.t.len();
        let (t0, t1) = (self.t[0], self.t[n - 1]);
        let (x0, x1) = if t1 > t0 {
            (t0, t1)
        } else {
            (t0 - 0.5, t0 + 0.5)
        };
        let mut chart = chart_builder(&area).build_cartesian_2d(x0..x1, HeadingAxis::new())?;
        mesh(&mut chart, "t (s)", "heading (rad)", Some(&pi_label))?;
        let plot = chart.plotting_area();
        let ncols = plot.dim_in_pixel().0 as usize;

        for col in columns(self.t, self.bands, ncols) {
            for &(lo, hi) in &col.arcs {
                plot.draw(&Rectangle::new([(col.a, lo), (col.b, hi)], BAND.filled()))?;
            }
        }
        for run in heading_runs(self.t, self.heading) {
            if run.len() == 1 {
                plot.draw(&Circle::new(run[0], 2, HEADING.filled()))?;
            } else {
                plot.draw(&PathElement::new(run, HEADING.stroke_width(2)))?;
            }
        }

        let keys = vec![
            Entry::new(Key::Line(HEADING), "heading"),
            Entry::new(Key::Swatch(BAND), "conflicting"),
            Entry::new(Key::Blank, "headings"),
        ];
        let top = plot.get_base_pixel().1 - legend_area.get_base_pixel().1;
        legend::draw(&legend_area, top, &[keys])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pi_labels() {
        let l: Vec<String> = (0..=8).map(|k| pi_label(&(k as f64 * FRAC_PI_4))).collect();
        assert_eq!(
            l,
            ["0", "π/4", "π/2", "3π/4", "π", "5π/4", "3π/2", "7π/4", "2π"]
        );
    }

    #[test]
    fn columns_merge_samples_and_equal_neighbours() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let bands = vec![vec![(1.0, 2.0)], vec![(1.0, 2.0)], vec![], vec![(6.0, 7.0)]];
        let cols = columns(&t, &bands, 100);
        assert_eq!(cols.len(), 3);
        assert_eq!((cols[0].a, cols[0].b), (0.0, 1.5));
        assert_eq!(cols[0].arcs, vec![(1.0, 2.0)]);
        assert!(cols[1].arcs.is_empty());
        assert_eq!(cols[2].arcs.len(), 2);
        // Two columns for four samples: arcs of a column are merged, none dropped.
        let cols = columns(&t, &bands, 2);
        assert_eq!(cols.len(), 2);
        assert_eq!(cols[1].arcs.len(), 2);
    }
}
