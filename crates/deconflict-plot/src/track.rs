//! The input shared by the vehicle figures: one vehicle's time series.

/// One vehicle's time series.
///
/// All series are indexed like `t`. Each figure reads only the fields it draws and checks those
/// (see [`render_trajectories`](crate::render_trajectories) and
/// [`render_controls`](crate::render_controls)); the others may be left empty.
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
