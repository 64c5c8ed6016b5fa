//! Figures from `deconflict` simulation records, as SVG and PNG.
//!
//! This crate knows nothing of the controller: it takes plain time series ([`Track`]) and draws
//! the paper's figures (Lalish, Morgansen & Tsukamaki, ACC 2008, Section V):
//!
//! ```text
//! Fig. 5 / 7  paths in the plane, vehicles as circles of radius d_sep/2   render_trajectories
//! Fig. 6 / 8  flown u (solid) and desired u_d (dashed) against t          render_controls
//! Fig. 9      one vehicle's conflicting headings as bands, its heading    render_bands
//! ```
//!
//! and, for comparisons, [`render_panels`]: a grid of line charts sharing one legend.
//!
//! Each `render_*` takes a figure description and returns the figure in memory as a
//! [`Rendered`]: an SVG document and a PNG file (1000 x 800 pixels), the PNG being that SVG
//! rasterised with anti-aliasing (`resvg`), so the two show the same picture. The crate does no file I/O; the caller writes the two byte strings where it likes
//! (e.g. `stem.svg` and `stem.png`). Input is validated first, so bad data gives a
//! [`PlotError::InvalidInput`] naming the field and never a panic or a half-drawn figure.
//!
//! Text is drawn with DejaVu Sans, embedded in the crate (no system fonts are read, in the PNG
//! either); the SVG names the generic `sans-serif` family, so a viewer uses its own sans-serif
//! font.
//!
//! ```
//! use deconflict_plot::{render_controls, ControlsFigure, Track};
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
//! let out = render_controls(&fig).unwrap();
//! assert!(out.svg.contains("<svg"));
//! assert!(out.png.starts_with(b"\x89PNG\r\n\x1a\n"));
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

pub use bands::{render_bands, BandsFigure};
pub use controls::{render_controls, ControlsFigure, COINCIDE_TOLERANCE};
pub use error::PlotError;
pub use panels::{render_panels, Panel, PanelsFigure, Series, SeriesPoint, SeriesStyle};
pub use render::Rendered;
pub use style::palette;
pub use track::Track;
pub use trajectories::{render_trajectories, TrajectoryFigure};
