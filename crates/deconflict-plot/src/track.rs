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
    /// Goal and waypoints the vehicle steers for, in order (units): marked on trajectory
    /// figures as diamonds, the last one (the goal) with a centre dot. Empty draws nothing.
    pub waypoints: Vec<(f64, f64)>,
    /// Palette index of the track's colour ([`palette`](crate::palette)); `None` uses the
    /// track's position in the figure's list. Set it when drawing a selection of vehicles, so
    /// that each keeps the colour it has in the figures of all of them.
    pub colour: Option<usize>,
}

impl Track {
    /// The palette index this track is drawn in when it is track `i` of a figure.
    pub(crate) fn colour_index(&self, i: usize) -> usize {
        self.colour.unwrap_or(i)
    }
}
