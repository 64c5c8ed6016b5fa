//! Sizes, fonts, colours and the page layout shared by all figures.

use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::scene::{Area, AreaError, AreaResult};

/// A tick-label formatter.
pub(crate) type TickFormat<'c, V> = &'c dyn Fn(&V) -> String;

/// Output size in pixels (PNG) and in SVG user units.
pub(crate) const WIDTH: u32 = 1000;
/// See [`WIDTH`].
pub(crate) const HEIGHT: u32 = 800;
/// Width of the legend column on the right of every figure.
pub(crate) const LEGEND_WIDTH: u32 = 215;
/// Family name the embedded font is registered under.
pub(crate) const FONT: &str = "sans-serif";
pub(crate) const TITLE_SIZE: f64 = 26.0;
pub(crate) const TICK_SIZE: f64 = 16.0;
pub(crate) const AXIS_DESC_SIZE: f64 = 19.0;
pub(crate) const LEGEND_SIZE: f64 = 16.0;

/// Ink for annotations that belong to no vehicle (legend style keys, reference lines).
pub(crate) const INK: RGBColor = RGBColor(40, 40, 40);
/// Reference lines such as `±u_max`.
pub(crate) const REFERENCE: RGBColor = RGBColor(120, 120, 120);
pub(crate) const GRID_BOLD: RGBColor = RGBColor(218, 218, 218);
pub(crate) const GRID_LIGHT: RGBColor = RGBColor(242, 242, 242);

/// Eight distinguishable colours, repeated for indices 8 and up.
const PALETTE: [(u8, u8, u8); 8] = [
    (0, 90, 200),    // blue
    (215, 40, 40),   // red
    (0, 185, 200),   // cyan: the paper's "cyan vehicle" is index 2
    (40, 150, 40),   // green
    (185, 0, 185),   // magenta
    (235, 140, 0),   // orange
    (125, 80, 35),   // brown
    (100, 100, 100), // grey
];

/// The colour of vehicle `i` as `(r, g, b)`: stable across figures and runs, repeating every
/// eight vehicles. Index 0 is blue, 1 red, 2 cyan (the paper's "cyan vehicle" in Fig. 9),
/// 3 green, 4 magenta, 5 orange, 6 brown, 7 grey.
pub fn palette(i: usize) -> (u8, u8, u8) {
    PALETTE[i % PALETTE.len()]
}

/// [`palette`] as a plotters colour.
pub(crate) fn colour(i: usize) -> RGBColor {
    let (r, g, b) = palette(i);
    RGBColor(r, g, b)
}

/// `c` moved the fraction `f` of the way to white, opaque (semi-transparent strokes show dark
/// dots where the segments of a polyline overlap).
pub(crate) fn lighten(c: RGBColor, f: f64) -> RGBColor {
    let m = |v: u8| (f64::from(v) + (255.0 - f64::from(v)) * f).round() as u8;
    RGBColor(m(c.0), m(c.1), m(c.2))
}

/// White page with the title on top; returns the chart area (left) and the legend column.
pub(crate) fn page<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<(Area<DB>, Area<DB>), AreaError<DB>> {
    root.fill(&WHITE)?;
    let body = root.margin(10, 0, 0, 0).titled(title, (FONT, TITLE_SIZE))?;
    let (chart, legend) = body.split_horizontally(WIDTH - LEGEND_WIDTH);
    Ok((chart, legend))
}

/// A chart builder with the margins and label areas every figure uses.
pub(crate) fn chart_builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
) -> ChartBuilder<'a, 'b, DB> {
    let mut b = ChartBuilder::on(area);
    b.margin_top(8)
        .margin_bottom(12)
        .margin_left(12)
        .margin_right(18)
        .x_label_area_size(58)
        .y_label_area_size(78);
    b
}

/// Draws the mesh (grid, ticks, axis descriptions) of a chart.
pub(crate) fn mesh<'c, DB, X, Y>(
    chart: &'c mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    x_desc: &str,
    y_desc: &str,
    y_format: Option<TickFormat<'c, Y::ValueType>>,
) -> AreaResult<DB>
where
    DB: DrawingBackend,
    X: Ranged + ValueFormatter<X::ValueType>,
    Y: Ranged + ValueFormatter<Y::ValueType>,
{
    let mut m = chart.configure_mesh();
    m.x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(10)
        .y_labels(10)
        .label_style((FONT, TICK_SIZE))
        .axis_desc_style((FONT, AXIS_DESC_SIZE))
        .bold_line_style(GRID_BOLD)
        .light_line_style(GRID_LIGHT)
        .max_light_lines(4)
        .axis_style(INK);
    if let Some(f) = y_format {
        m.y_label_formatter(f);
    }
    m.draw()
}

/// An arrowhead-like triangle, `1.6 size` pixels long and `size` wide, centred on the point and
/// pointing along `heading` (rad, counter-clockwise from
/// +x), as pixel offsets from its centre (pixel y grows downwards).
pub(crate) fn triangle(heading: f64, size: f64) -> Vec<(i32, i32)> {
    let (c, s) = (heading.cos(), -heading.sin());
    let pt = |fwd: f64, side: f64| {
        let x = fwd * c - side * s;
        let y = fwd * s + side * c;
        (x.round() as i32, y.round() as i32)
    };
    vec![
        pt(size, 0.0),
        pt(-0.6 * size, 0.5 * size),
        pt(-0.6 * size, -0.5 * size),
    ]
}

/// A diamond (a square on its corner) of half-diagonal `size` pixels, as pixel offsets from
/// its centre, clockwise from the top.
pub(crate) fn diamond(size: i32) -> Vec<(i32, i32)> {
    vec![(0, -size), (size, 0), (0, size), (-size, 0)]
}
