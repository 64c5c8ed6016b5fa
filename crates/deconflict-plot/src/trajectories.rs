//! Fig. 5 / Fig. 7 of the paper: vehicle paths in the plane, equal aspect ratio, vehicles drawn
//! as circles of radius `d_sep / 2` at regular times, desired straight paths dotted.

use plotters::coord::Shift;
use plotters::element::DottedPathElement;
use plotters::prelude::*;

use crate::error::{InputError, PlotError};
use crate::geom::{circle, equal_aspect, interp, marker_times, Bbox};
use crate::legend::{self, Entry, Key};
use crate::render::{to_memory, Rendered};
use crate::scene::{AreaResult, Scene};
use crate::style::{chart_builder, colour, diamond, lighten, mesh, page, triangle, INK};
use crate::track::Track;
use crate::validate;

/// The paper's Fig. 5 / Fig. 7: paths in the plane. See [`render_trajectories`].
#[derive(Debug, Clone, Copy)]
pub struct TrajectoryFigure<'a> {
    /// Title above the chart.
    pub title: &'a str,
    /// One track per vehicle; track `i` is drawn in [`palette`](crate::palette)`(i)`. At least one.
    pub tracks: &'a [Track],
    /// Vehicles are drawn as circles of this radius (units), normally `d_sep / 2`; `>= 0`, where
    /// 0 draws no circles.
    pub circle_radius: f64,
    /// Circles are drawn every this many seconds along each track (s), plus at its start and
    /// end; `> 0`, `f64::INFINITY` for start and end only.
    pub circle_every: f64,
}

/// Most vehicle circles drawn along one track; a smaller `circle_every` is an input error.
const MAX_CIRCLES_PER_TRACK: f64 = 10_000.0;
/// Half-diagonal of a goal or waypoint marker, pixels.
const WAYPOINT_SIZE: i32 = 9;
/// Segments of the polygon that draws one circle.
const CIRCLE_SEGMENTS: usize = 72;

/// Renders the vehicles' paths in the plane (the paper's Fig. 5 and Fig. 7) as SVG and PNG.
///
/// Reads each track's `t`, `x`, `y`, `heading` (which must have equal lengths, at least one
/// sample, all finite, `t` non-decreasing), `desired_path`, `waypoints` and `colour`; `u` and
/// `u_desired` are ignored.
/// Each track is a solid line in [`palette`](crate::palette)`(i)`, its desired path dotted in the
/// same colour, a triangle at the start points along the initial heading, and circles of radius
/// `circle_radius` show the vehicle at `t[0]`, every `circle_every` seconds after, and at the
/// last sample. Goals and waypoints (`waypoints`) are diamond outlines in the track's colour,
/// on top of everything, the last one (the goal) with a dot at its centre; they lie inside
/// the axes. Both axes have the same units per pixel, so
/// circles stay round.
///
/// `circle_radius` must be finite and `>= 0` (0 draws no circles); `circle_every` must be `> 0`
/// and may be `f64::INFINITY` (circles at start and end only), and may not ask for more than
/// 10 000 circles per track.
pub fn render_trajectories(fig: &TrajectoryFigure) -> Result<Rendered, PlotError> {
    to_memory(fig)
}

fn validate_fig(fig: &TrajectoryFigure) -> Result<(), InputError> {
    validate::tracks_non_empty(fig.tracks)?;
    for (i, track) in fig.tracks.iter().enumerate() {
        validate::trajectory_track(i, track)?;
    }
    let r = fig.circle_radius;
    if !(r.is_finite() && r >= 0.0) {
        return Err(InputError::new(
            "circle_radius",
            format!("is {r} (must be finite and >= 0)"),
        ));
    }
    // Every coordinate finite is not enough: the extent (with the circles around it) must be
    // too, or no axis can hold it (points at ±1.5e308 span ∞, and plotters' ticks never end).
    let (mut lo, mut hi) = ((f64::MAX, f64::MAX), (f64::MIN, f64::MIN));
    for track in fig.tracks {
        let points = track.x.iter().zip(&track.y).map(|(&x, &y)| (x, y));
        let marks = track.desired_path.iter().flatten().chain(&track.waypoints);
        for (x, y) in points.chain(marks.copied()) {
            (lo, hi) = ((lo.0.min(x), lo.1.min(y)), (hi.0.max(x), hi.1.max(y)));
        }
    }
    for (axis, a, b) in [("x", lo.0, hi.0), ("y", lo.1, hi.1)] {
        if !((b - a) + 4.0 * r).is_finite() {
            return Err(InputError::new(
                "tracks",
                format!("span {axis} from {a:e} to {b:e}: wider than an f64 axis can hold"),
            ));
        }
    }
    let every = fig.circle_every;
    if every.is_nan() || every <= 0.0 {
        return Err(InputError::new(
            "circle_every",
            format!("is {every} (must be > 0 seconds, or infinity for start and end only)"),
        ));
    }
    for (i, track) in fig.tracks.iter().enumerate() {
        let span = track.t[track.t.len() - 1] - track.t[0];
        if span / every > MAX_CIRCLES_PER_TRACK {
            return Err(InputError::new(
                "circle_every",
                format!(
                    "is {every} s, which would draw {:.0} circles along tracks[{i}] (at most {MAX_CIRCLES_PER_TRACK})",
                    span / every
                ),
            ));
        }
    }
    Ok(())
}

impl Scene for TrajectoryFigure<'_> {
    fn validate(&self) -> Result<(), InputError> {
        validate_fig(self)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> AreaResult<DB> {
        let (area, legend_area) = page(root, self.title)?;

        // The plotting area's pixel size does not depend on the ranges: measure it first, then
        // choose ranges with equal units per pixel.
        let (pw, ph) = chart_builder(&area)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)?
            .plotting_area()
            .dim_in_pixel();
        let mut bbox = Bbox::empty();
        for track in self.tracks {
            for (&x, &y) in track.x.iter().zip(&track.y) {
                bbox.add(x, y);
            }
            for p in track.desired_path.iter().flatten().chain(&track.waypoints) {
                bbox.add(p.0, p.1);
            }
        }
        let (xr, yr) = equal_aspect(bbox, self.circle_radius, pw, ph);
        let mut chart = chart_builder(&area).build_cartesian_2d(xr, yr)?;
        mesh(&mut chart, "x (units)", "y (units)", None)?;
        let plot = chart.plotting_area();

        // Bottom to top: desired paths, vehicle circles, paths, start markers.
        for (i, track) in self.tracks.iter().enumerate() {
            if let Some([a, b]) = track.desired_path {
                let c = colour(track.colour_index(i));
                plot.draw(&DottedPathElement::new(vec![a, b], 0, 8, move |p| {
                    Circle::new(p, 2, c.mix(0.85).filled())
                }))?;
            }
        }
        if self.circle_radius > 0.0 {
            for (i, track) in self.tracks.iter().enumerate() {
                let (t0, t1) = (track.t[0], track.t[track.t.len() - 1]);
                for tm in marker_times(t0, t1, self.circle_every) {
                    let (cx, cy) = (
                        interp(&track.t, &track.x, tm),
                        interp(&track.t, &track.y, tm),
                    );
                    plot.draw(&PathElement::new(
                        circle(cx, cy, self.circle_radius, CIRCLE_SEGMENTS),
                        lighten(colour(track.colour_index(i)), 0.45).stroke_width(2),
                    ))?;
                }
            }
        }
        for (i, track) in self.tracks.iter().enumerate() {
            let pts: Vec<(f64, f64)> = track
                .x
                .iter()
                .copied()
                .zip(track.y.iter().copied())
                .collect();
            if pts.len() > 1 {
                plot.draw(&PathElement::new(
                    pts,
                    colour(track.colour_index(i)).stroke_width(3),
                ))?;
            }
        }
        for (i, track) in self.tracks.iter().enumerate() {
            let tri = triangle(track.heading[0], 12.0);
            let mut outline = tri.clone();
            outline.push(tri[0]);
            plot.draw(
                &(EmptyElement::at((track.x[0], track.y[0]))
                    + Polygon::new(tri, colour(track.colour_index(i)).filled())
                    + PathElement::new(outline, BLACK.stroke_width(1))),
            )?;
        }

        // Goals and waypoints last: a goal is often another vehicle's start (circle swaps),
        // and an outline over the start marker leaves both visible.
        for (i, track) in self.tracks.iter().enumerate() {
            let c = colour(track.colour_index(i));
            let last = track.waypoints.len().saturating_sub(1);
            for (k, &p) in track.waypoints.iter().enumerate() {
                let mut outline = diamond(WAYPOINT_SIZE);
                outline.push(outline[0]);
                let marker = EmptyElement::at(p) + PathElement::new(outline, c.stroke_width(2));
                if k == last {
                    plot.draw(&(marker + Circle::new((0, 0), 3, c.filled())))?;
                } else {
                    plot.draw(&marker)?;
                }
            }
        }

        let vehicles: Vec<Entry> = self
            .tracks
            .iter()
            .enumerate()
            .map(|(i, t)| Entry::new(Key::Line(colour(t.colour_index(i))), t.label.clone()))
            .collect();
        let mut keys = Vec::new();
        if self.tracks.iter().any(|t| t.desired_path.is_some()) {
            keys.push(Entry::new(Key::Dotted(INK), "desired path"));
        }
        keys.push(Entry::new(Key::Triangle(INK), "start, heading"));
        if self.tracks.iter().any(|t| !t.waypoints.is_empty()) {
            keys.push(Entry::new(Key::Diamond(INK, true), "goal"));
            if self.tracks.iter().any(|t| t.waypoints.len() > 1) {
                keys.push(Entry::new(Key::Diamond(INK, false), "waypoint"));
            }
        }
        if self.circle_radius > 0.0 {
            keys.push(Entry::new(
                Key::Ring(lighten(INK, 0.45)),
                format!("vehicle, r = {}", self.circle_radius),
            ));
            keys.push(Entry::new(
                Key::Blank,
                if self.circle_every.is_finite() {
                    format!("every {} s", self.circle_every)
                } else {
                    "at start and end".to_owned()
                },
            ));
        }
        let top = plot.get_base_pixel().1 - legend_area.get_base_pixel().1;
        legend::draw(&legend_area, top, &[vehicles, keys])
    }
}
