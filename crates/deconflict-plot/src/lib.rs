//! Figures from `deconflict` simulation records, as SVG and PNG.
//!
//! This crate knows nothing of the controller: it takes plain time series ([`Track`]) and draws
//! the paper's figures (Lalish, Morgansen & Tsukamaki, ACC 2008, Section V):
//!
//! ```text
//! Fig. 5 / 7  paths in the plane, vehicles as circles of radius d_sep/2   draw_trajectories
//! Fig. 6 / 8  flown u (solid) and desired u_d (dashed) against t          draw_controls
//! Fig. 9      one vehicle's conflicting headings as bands, its heading    draw_bands
//! ```
//!
//! Each `draw_*` takes a figure description and an output *stem*, and writes `stem.svg` and
//! `stem.png` (1000 x 800 pixels; the SVG has the same layout). Input is validated first, so bad
//! data gives a [`PlotError::InvalidInput`] naming the field and never a panic or a half-drawn
//! file; each file is written whole (a temporary file in the same directory, then a rename). The
//! parent directory must exist.
//!
//! Text is drawn with DejaVu Sans, embedded in the crate (no system fonts are needed); the SVG
//! names the generic `sans-serif` family, so a viewer uses its own sans-serif font.
//!
//! ```no_run
//! use deconflict_plot::{draw_controls, ControlsFigure, Track};
//!
//! let t: Vec<f64> = (0..100).map(|k| k as f64 * 0.1).collect();
//! let track = Track {
//!     label: "vehicle 1".into(),
//!     u: t.iter().map(|&s| (-s).exp()).collect(),
//!     u_desired: vec![0.0; t.len()],
//!     t,
//!     ..Track::default()
//! };
//! let fig = ControlsFigure { title: "Control inputs", tracks: &[track], u_max: 1.0 };
//! draw_controls(&fig, std::path::Path::new("out/controls")).unwrap(); // out/controls.{svg,png}
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]

mod bands;
mod controls;
mod error;
mod geom;
mod legend;
mod panels;
mod render;
mod style;
mod trajectories;
mod validate;

pub use bands::draw_bands;
pub use controls::draw_controls;
pub use error::PlotError;
pub use panels::{draw_panels, Panel, PanelsFigure, Series, SeriesPoint, SeriesStyle};
pub use style::palette;
pub use trajectories::draw_trajectories;

/// One vehicle's time series.
///
/// All series are indexed like `t`. Each figure reads only the fields it draws and checks those
/// (see [`draw_trajectories`] and [`draw_controls`]); the others may be left empty.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Track {
    /// Legend text, e.g. `"vehicle 3"`.
    pub label: String,
    /// Sample times (s), non-decreasing.
    pub t: Vec<f64>,
    /// x position (units).
    pub x: Vec<f64>,
    /// y position (units).
    pub y: Vec<f64>,
    /// Heading (rad, counter-clockwise from +x). Orients the start marker.
    pub heading: Vec<f64>,
    /// Flown turn rate `u` (rad/s).
    pub u: Vec<f64>,
    /// Desired turn rate `u_d` (rad/s).
    pub u_desired: Vec<f64>,
    /// The desired straight path as a segment `[from, to]` (units), drawn dotted; `None` draws
    /// nothing.
    pub desired_path: Option<[(f64, f64); 2]>,
}

/// The paper's Fig. 5 / Fig. 7: paths in the plane. See [`draw_trajectories`].
#[derive(Debug, Clone, Copy)]
pub struct TrajectoryFigure<'a> {
    /// Title above the chart.
    pub title: &'a str,
    /// One track per vehicle; track `i` is drawn in [`palette`]`(i)`. At least one.
    pub tracks: &'a [Track],
    /// Vehicles are drawn as circles of this radius (units), normally `d_sep / 2`; `>= 0`, where
    /// 0 draws no circles.
    pub circle_radius: f64,
    /// Circles are drawn every this many seconds along each track (s), plus at its start and
    /// end; `> 0`, `f64::INFINITY` for start and end only.
    pub circle_every: f64,
}

/// The paper's Fig. 6 / Fig. 8: turn rates against time. See [`draw_controls`].
#[derive(Debug, Clone, Copy)]
pub struct ControlsFigure<'a> {
    /// Title above the chart.
    pub title: &'a str,
    /// Plots `u` (solid) and `u_desired` (dashed) against `t`, one colour per vehicle
    /// ([`palette`]`(i)` for track `i`). At least one.
    pub tracks: &'a [Track],
    /// Turn-rate limit (rad/s), `> 0`: the y range is `[-1.1 u_max, 1.1 u_max]`.
    pub u_max: f64,
}

/// Fig. 9 of the paper: one vehicle's conflicting headings over time as shaded bands, with its
/// heading as a line. See [`draw_bands`].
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
