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
//! Each `draw_*` has a `render_*` twin (e.g. [`render_trajectories`]) that returns the same two
//! files in memory as a [`Rendered`] and touches no file system; `draw_*` is `render_*` followed
//! by the two writes. Both check the input the same way.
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
mod scene;
mod style;
mod track;
mod trajectories;
mod validate;

pub use bands::{draw_bands, render_bands, BandsFigure};
pub use controls::{draw_controls, render_controls, ControlsFigure};
pub use error::PlotError;
pub use panels::{
    draw_panels, render_panels, Panel, PanelsFigure, Series, SeriesPoint, SeriesStyle,
};
pub use render::Rendered;
pub use style::palette;
pub use track::Track;
pub use trajectories::{draw_trajectories, render_trajectories, TrajectoryFigure};
