//! Small multiples for comparisons: a grid of line charts (one panel per scenario family, say)
//! sharing one legend, one colour per series across all panels, with optional error bars,
//! step lines (empirical distribution functions) and a vertical reference line.

use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use crate::error::{InputError, PlotError};
use crate::legend::{self, Entry, Key};
use crate::render::{to_memory, Rendered};
use crate::scene::{AreaResult, Scene};
use crate::style::{
    colour, page, AXIS_DESC_SIZE, FONT, GRID_BOLD, GRID_LIGHT, INK, REFERENCE, TICK_SIZE,
};

/// Panel title size (smaller than a figure title).
const PANEL_TITLE_SIZE: f64 = 17.0;

/// One point of a [`Series`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesPoint {
    /// x, finite (and > 0 on a log axis).
    pub x: f64,
    /// y, finite.
    pub y: f64,
    /// Optional error bar `(lo, hi)`, finite, `lo <= hi`.
    pub y_err: Option<(f64, f64)>,
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SeriesStyle {
    /// Straight segments through the points, with a dot at each.
    #[default]
    Lines,
    /// A staircase: y holds from each point to the next x (an empirical distribution
    /// function, with points sorted by x).
    Steps,
}

/// One line of a panel, coloured [`palette`](crate::palette)`(index)` and named
/// `series_labels[index]` in the legend.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Series {
    /// Index into [`PanelsFigure::series_labels`].
    pub index: usize,
    /// Drawing style.
    pub style: SeriesStyle,
    /// Points in drawing order.
    pub points: Vec<SeriesPoint>,
}

/// One chart of a [`PanelsFigure`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// x-axis description.
    pub x_label: String,
    /// y-axis description.
    pub y_label: String,
    /// Logarithmic x axis (every x must then be > 0).
    pub x_log: bool,
    /// x range; `None` fits the data.
    pub x_range: Option<(f64, f64)>,
    /// y range; `None` fits the data (from 0 when every y ≥ 0).
    pub y_range: Option<(f64, f64)>,
    /// A dashed vertical line at this x (e.g. d_sep), if any.
    pub reference_x: Option<f64>,
    /// The lines.
    pub series: Vec<Series>,
}

/// A grid of panels with one legend. See [`render_panels`].
#[derive(Debug, Clone, Copy)]
pub struct PanelsFigure<'a> {
    /// Title above the grid.
    pub title: &'a str,
    /// Legend text of each series index; at least one.
    pub series_labels: &'a [String],
    /// The panels, drawn left to right, top to bottom; at least one.
    pub panels: &'a [Panel],
    /// Legend text for the error bars and the reference line, if drawn.
    pub error_bar_label: &'a str,
    /// See `error_bar_label`.
    pub reference_label: &'a str,
}

/// Renders `fig` as SVG and PNG: the panels in a grid of ⌈√k⌉ columns, each with its own axes,
/// one legend naming every series.
///
/// Every number must be finite, error bars ordered, ranges increasing, x > 0 on log axes and
/// every series index below `series_labels.len()`; otherwise the error names the field (e.g.
/// `panels[2].series[0].points[5].x`). A panel without points is drawn empty.
pub fn render_panels(fig: &PanelsFigure) -> Result<Rendered, PlotError> {
    to_memory(fig)
}

fn validate_fig(fig: &PanelsFigure) -> Result<(), InputError> {
    if fig.panels.is_empty() {
        return Err(InputError::new("panels", "is empty (nothing to draw)"));
    }
    if fig.series_labels.is_empty() {
        return Err(InputError::new("series_labels", "is empty"));
    }
    let range = |field: String, r: Option<(f64, f64)>| match r {
        Some((a, b)) if !(a.is_finite() && b.is_finite() && a < b) => Err(InputError::new(
            field,
            format!("is ({a}, {b}) (must be finite and increasing)"),
        )),
        _ => Ok(()),
    };
    for (p, panel) in fig.panels.iter().enumerate() {
        range(format!("panels[{p}].x_range"), panel.x_range)?;
        range(format!("panels[{p}].y_range"), panel.y_range)?;
        if let Some((a, _)) = panel.x_range {
            if panel.x_log && a <= 0.0 {
                return Err(InputError::new(
                    format!("panels[{p}].x_range"),
                    format!("starts at {a} on a log axis (must be > 0)"),
                ));
            }
        }
        if let Some(x) = panel.reference_x {
            if !x.is_finite() || (panel.x_log && x <= 0.0) {
                return Err(InputError::new(
                    format!("panels[{p}].reference_x"),
                    format!("is {x} (must be finite, and > 0 on a log axis)"),
                ));
            }
        }
        for (s, series) in panel.series.iter().enumerate() {
            let at = format!("panels[{p}].series[{s}]");
            if series.index >= fig.series_labels.len() {
                return Err(InputError::new(
                    format!("{at}.index"),
                    format!(
                        "is {} but there are {} series labels",
                        series.index,
                        fig.series_labels.len()
                    ),
                ));
            }
            for (k, pt) in series.points.iter().enumerate() {
                let f = format!("{at}.points[{k}]");
                if !pt.x.is_finite() || (panel.x_log && pt.x <= 0.0) {
                    return Err(InputError::new(
                        format!("{f}.x"),
                        format!("is {} (must be finite, and > 0 on a log axis)", pt.x),
                    ));
                }
                if !pt.y.is_finite() {
                    return Err(InputError::new(
                        format!("{f}.y"),
                        format!("is {} (must be finite)", pt.y),
                    ));
                }
                if let Some((lo, hi)) = pt.y_err {
                    if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                        return Err(InputError::new(
                            format!("{f}.y_err"),
                            format!("is ({lo}, {hi}) (must be finite with lo <= hi)"),
                        ));
                    }
                }
            }
        }
    }
    Ok(())
}

/// Data ranges of a panel: the explicit ones, else the points' extent padded by 5 %.
fn ranges(panel: &Panel) -> ((f64, f64), (f64, f64)) {
    let pts = panel.series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in pts {
        x0 = x0.min(p.x);
        x1 = x1.max(p.x);
        let (lo, hi) = p.y_err.unwrap_or((p.y, p.y));
        y0 = y0.min(p.y.min(lo));
        y1 = y1.max(p.y.max(hi));
    }
    if let Some(x) = panel.reference_x {
        x0 = x0.min(x);
        x1 = x1.max(x);
    }
    let xr = panel.x_range.unwrap_or_else(|| {
        if !x0.is_finite() {
            if panel.x_log {
                (1.0, 10.0)
            } else {
                (0.0, 1.0)
            }
        } else if panel.x_log {
            let (a, b) = if x1 > x0 {
                (x0, x1)
            } else {
                (x0 / 2.0, x0 * 2.0)
            };
            let pad = (b / a).powf(0.05);
            (a / pad, b * pad)
        } else {
            let (a, b) = if x1 > x0 {
                (x0, x1)
            } else {
                (x0 - 0.5, x0 + 0.5)
            };
            let pad = 0.05 * (b - a);
            (a - pad, b + pad)
        }
    });
    let yr = panel.y_range.unwrap_or_else(|| {
        if !y0.is_finite() {
            return (0.0, 1.0);
        }
        let a = if y0 >= 0.0 { 0.0 } else { y0 };
        let b = if y1 > a { y1 } else { a + 1.0 };
        let pad = 0.06 * (b - a);
        (if a == 0.0 { 0.0 } else { a - pad }, b + pad)
    });
    (xr, yr)
}

fn draw_series<DB, X>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, RangedCoordf64>>,
    panel: &Panel,
    y: (f64, f64),
) -> AreaResult<DB>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let plot = chart.plotting_area();
    if let Some(x) = panel.reference_x {
        plot.draw(&DashedPathElement::new(
            vec![(x, y.0), (x, y.1)],
            6,
            5,
            REFERENCE.stroke_width(2),
        ))?;
    }
    let count = panel.series.iter().map(|s| s.index + 1).max().unwrap_or(1);
    for s in &panel.series {
        let c = colour(s.index);
        // Earlier series drawn wider, so that coinciding lines stay visible.
        let width = 2 + (3 * (count - 1 - s.index.min(count - 1))).div_ceil(count.max(2) - 1);
        let line: Vec<(f64, f64)> = match s.style {
            SeriesStyle::Lines => s.points.iter().map(|p| (p.x, p.y)).collect(),
            SeriesStyle::Steps => {
                let mut v = Vec::with_capacity(2 * s.points.len());
                for (k, p) in s.points.iter().enumerate() {
                    if k > 0 {
                        v.push((p.x, s.points[k - 1].y));
                    }
                    v.push((p.x, p.y));
                }
                v
            }
        };
        if line.len() > 1 {
            plot.draw(&PathElement::new(line, c.stroke_width(width as u32)))?;
        }
        if s.style == SeriesStyle::Lines {
            for p in &s.points {
                plot.draw(&Circle::new((p.x, p.y), 4, c.filled()))?;
                if let Some((lo, hi)) = p.y_err {
                    plot.draw(&PathElement::new(
                        vec![(p.x, lo), (p.x, hi)],
                        c.stroke_width(1),
                    ))?;
                }
            }
        }
    }
    Ok(())
}

/// A tick label without trailing zeros: 10, 0.25, 1.5e3 → "10", "0.25", "1500".
fn tick(v: &f64) -> String {
    let s = format!("{:.3}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// The mesh of a (small) panel: fewer ticks than a full figure, compact labels.
fn panel_mesh<DB, X>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, RangedCoordf64>>,
    panel: &Panel,
) -> AreaResult<DB>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .x_labels(6)
        .y_labels(6)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style((FONT, TICK_SIZE))
        .axis_desc_style((FONT, AXIS_DESC_SIZE))
        .bold_line_style(GRID_BOLD)
        .light_line_style(GRID_LIGHT)
        .max_light_lines(2)
        .axis_style(INK)
        .draw()
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel) -> AreaResult<DB> {
    let body = area.titled(&panel.title, (FONT, PANEL_TITLE_SIZE))?;
    let ((x0, x1), (y0, y1)) = ranges(panel);
    let mut b = ChartBuilder::on(&body);
    b.margin(6)
        .margin_right(14)
        .x_label_area_size(46)
        .y_label_area_size(62);
    if panel.x_log {
        let mut chart = b.build_cartesian_2d((x0..x1).log_scale(), y0..y1)?;
        panel_mesh(&mut chart, panel)?;
        draw_series(&mut chart, panel, (y0, y1))
    } else {
        let mut chart = b.build_cartesian_2d(x0..x1, y0..y1)?;
        panel_mesh(&mut chart, panel)?;
        draw_series(&mut chart, panel, (y0, y1))
    }
}

impl Scene for PanelsFigure<'_> {
    fn validate(&self) -> Result<(), InputError> {
        validate_fig(self)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> AreaResult<DB> {
        let (area, legend_area) = page(root, self.title)?;
        let k = self.panels.len();
        let cols = (k as f64).sqrt().ceil() as usize;
        let rows = k.div_ceil(cols);
        let cells = area.split_evenly((rows, cols));
        for (panel, cell) in self.panels.iter().zip(&cells) {
            draw_panel(cell, panel)?;
        }
        let series: Vec<Entry> = self
            .series_labels
            .iter()
            .enumerate()
            .map(|(i, l)| Entry::new(Key::Line(colour(i)), l.clone()))
            .collect();
        let mut keys = Vec::new();
        let any = |f: &dyn Fn(&Panel) -> bool| self.panels.iter().any(f);
        if any(&|p| {
            p.series
                .iter()
                .any(|s| s.points.iter().any(|q| q.y_err.is_some()))
        }) && !self.error_bar_label.is_empty()
        {
            keys.push(Entry::new(Key::Line(INK), self.error_bar_label));
        }
        if any(&|p| p.reference_x.is_some()) && !self.reference_label.is_empty() {
            keys.push(Entry::new(Key::Dashed(REFERENCE), self.reference_label));
        }
        let top = 40;
        if keys.is_empty() {
            legend::draw(&legend_area, top, &[series])
        } else {
            legend::draw(&legend_area, top, &[series, keys])
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_ranges_pad_multiplicatively() {
        let panel = Panel {
            x_log: true,
            series: vec![Series {
                index: 0,
                style: SeriesStyle::Lines,
                points: vec![
                    SeriesPoint {
                        x: 2.0,
                        y: 0.5,
                        y_err: Some((0.1, 0.9)),
                    },
                    SeriesPoint {
                        x: 200.0,
                        y: 0.2,
                        y_err: None,
                    },
                ],
            }],
            ..Panel::default()
        };
        let ((x0, x1), (y0, y1)) = ranges(&panel);
        assert!(x0 < 2.0 && x0 > 1.0 && x1 > 200.0 && x1 < 400.0);
        assert_eq!(y0, 0.0);
        assert!(y1 > 0.9);
    }
}
