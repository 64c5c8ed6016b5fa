//! Fig. 6 / Fig. 8 of the paper: flown turn rate `u` (solid) and desired turn rate `u_d`
//! (dashed) against time, one colour per vehicle.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use crate::error::{InputError, PlotError};
use crate::geom::clip_y;
use crate::legend::{self, Entry, Key};
use crate::render::{to_memory, Rendered};
use crate::scene::{AreaResult, Scene};
use crate::style::{chart_builder, colour, mesh, page, INK, REFERENCE};
use crate::track::Track;
use crate::validate;

/// The paper's Fig. 6 / Fig. 8: turn rates against time. See [`render_controls`].
#[derive(Debug, Clone, Copy)]
pub struct ControlsFigure<'a> {
    /// Title above the chart.
    pub title: &'a str,
    /// Plots `u` (solid) and `u_desired` (dashed) against `t`, one colour per vehicle
    /// ([`Track::colour`], else [`palette`](crate::palette)`(i)` for track `i`). At least one.
    pub tracks: &'a [Track],
    /// Turn-rate limit (rad/s), `> 0`: the y range is `[-1.1 u_max, 1.1 u_max]`.
    pub u_max: f64,
}

/// Renders each vehicle's flown turn rate `u` (solid) and desired turn rate `u_desired` (dashed)
/// against time (the paper's Fig. 6 and Fig. 8) as SVG and PNG.
///
/// Reads each track's `t`, `u`, `u_desired` (equal lengths, at least one sample, all finite, `t`
/// non-decreasing); `x`, `y`, `heading` and `desired_path` are ignored. The y range is
/// `[-1.1 u_max, 1.1 u_max]` with thin reference lines at `±u_max`; parts of a curve outside it
/// (an unsaturated desired control can be large) are cut at the frame, not flattened onto it.
/// `u_max` must be finite and `> 0`. The x range spans all tracks' times.
///
/// Tracks whose controls coincide (the same times, `u` and `u_desired` within
/// [`COINCIDE_TOLERANCE`] at every sample, as the paper's identical vehicles in Fig. 6) are
/// drawn over each other; the legend then lists them, e.g. "vehicles 0–5", under
/// "coinciding lines:" (in the colour of the one that shows). Each track is drawn in its [`Track::colour`], else in
/// [`palette`](crate::palette)`(i)`.
pub fn render_controls(fig: &ControlsFigure) -> Result<Rendered, PlotError> {
    to_memory(fig)
}

/// Two tracks' controls coincide when they have the same sample times and their `u` and
/// `u_desired` differ by at most this much (rad/s) at every sample: the figure then says so
/// (their lines are drawn over each other, so only one shows).
pub const COINCIDE_TOLERANCE: f64 = 1e-6;

/// Groups of at least two tracks (indices, ascending) whose controls coincide within
/// [`COINCIDE_TOLERANCE`] with the group's first track, in order of their first track.
///
/// # Runtime
/// O(n² s) in the worst case for n tracks of s samples; a pair that differs stops at its
/// first differing sample.
pub(crate) fn coinciding(tracks: &[Track]) -> Vec<Vec<usize>> {
    let same = |a: &Track, b: &Track| {
        let close = |p: &[f64], q: &[f64]| {
            p.len() == q.len()
                && p.iter()
                    .zip(q)
                    .all(|(x, y)| (x - y).abs() <= COINCIDE_TOLERANCE)
        };
        a.t == b.t && close(&a.u, &b.u) && close(&a.u_desired, &b.u_desired)
    };
    let mut grouped = vec![false; tracks.len()];
    let mut groups = Vec::new();
    for i in 0..tracks.len() {
        if grouped[i] {
            continue;
        }
        let mut group = vec![i];
        for j in i + 1..tracks.len() {
            if !grouped[j] && same(&tracks[i], &tracks[j]) {
                grouped[j] = true;
                group.push(j);
            }
        }
        if group.len() > 1 {
            groups.push(group);
        }
    }
    groups
}

/// A group's legend text: `vehicles 0–5` (ids joined into ranges: `vehicles 0–2, 7`) when
/// every label reads `vehicle N`, else the labels joined by commas.
pub(crate) fn group_label<'a>(labels: impl Iterator<Item = &'a str> + Clone) -> String {
    let ids: Option<Vec<u64>> = labels
        .clone()
        .map(|l| l.strip_prefix("vehicle ").and_then(|n| n.parse().ok()))
        .collect();
    let Some(mut ids) = ids else {
        return labels.collect::<Vec<_>>().join(", ");
    };
    ids.sort_unstable();
    let mut parts: Vec<String> = Vec::new();
    let mut k = 0;
    while k < ids.len() {
        let start = ids[k];
        while k + 1 < ids.len() && ids[k + 1] == ids[k] + 1 {
            k += 1;
        }
        parts.push(if ids[k] == start {
            start.to_string()
        } else {
            format!("{start}–{}", ids[k])
        });
        k += 1;
    }
    format!("vehicles {}", parts.join(", "))
}

fn validate_fig(fig: &ControlsFigure) -> Result<(), InputError> {
    validate::tracks_non_empty(fig.tracks)?;
    for (i, track) in fig.tracks.iter().enumerate() {
        validate::controls_track(i, track)?;
    }
    validate::positive("u_max", fig.u_max)
}

impl Scene for ControlsFigure<'_> {
    fn validate(&self) -> Result<(), InputError> {
        validate_fig(self)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> AreaResult<DB> {
        let (area, legend_area) = page(root, self.title)?;
        let t0 = self
            .tracks
            .iter()
            .map(|k| k.t[0])
            .fold(f64::INFINITY, f64::min);
        let t1 = self
            .tracks
            .iter()
            .map(|k| k.t[k.t.len() - 1])
            .fold(f64::NEG_INFINITY, f64::max);
        let (t0, t1) = if t1 > t0 {
            (t0, t1)
        } else {
            (t0 - 0.5, t0 + 0.5)
        };
        let (y0, y1) = (-1.1 * self.u_max, 1.1 * self.u_max);
        let mut chart = chart_builder(&area).build_cartesian_2d(t0..t1, y0..y1)?;
        mesh(&mut chart, "t (s)", "u (rad/s)", None)?;
        let plot = chart.plotting_area();

        for level in [-self.u_max, self.u_max] {
            plot.draw(&DashedPathElement::new(
                vec![(t0, level), (t1, level)],
                4,
                4,
                REFERENCE.stroke_width(1),
            ))?;
        }
        // Desired first, so the flown control is on top where they coincide.
        for (i, track) in self.tracks.iter().enumerate() {
            let pts: Vec<(f64, f64)> = track
                .t
                .iter()
                .copied()
                .zip(track.u_desired.iter().copied())
                .collect();
            for run in clip_y(&pts, y0, y1) {
                plot.draw(&DashedPathElement::new(
                    run,
                    10,
                    6,
                    colour(track.colour_index(i)).mix(0.9).stroke_width(2),
                ))?;
            }
        }
        for (i, track) in self.tracks.iter().enumerate() {
            let pts: Vec<(f64, f64)> = track
                .t
                .iter()
                .copied()
                .zip(track.u.iter().copied())
                .collect();
            for run in clip_y(&pts, y0, y1) {
                if run.len() == 1 {
                    plot.draw(&Circle::new(
                        run[0],
                        2,
                        colour(track.colour_index(i)).filled(),
                    ))?;
                } else {
                    plot.draw(&PathElement::new(
                        run,
                        colour(track.colour_index(i)).stroke_width(2),
                    ))?;
                }
            }
        }

        let vehicles: Vec<Entry> = self
            .tracks
            .iter()
            .enumerate()
            .map(|(i, t)| Entry::new(Key::Line(colour(t.colour_index(i))), t.label.clone()))
            .collect();
        let keys = vec![
            Entry::new(Key::Line(INK), "u (flown)"),
            Entry::new(Key::Dashed(INK), "u_d (desired)"),
            Entry::new(Key::Dashed(REFERENCE), "±u_max"),
        ];
        let mut groups = vec![vehicles, keys];
        let coinciding = coinciding(self.tracks);
        if !coinciding.is_empty() {
            // The line drawn last (the group's last track) is the one that shows.
            let mut note = vec![Entry::new(Key::Blank, "coinciding lines:")];
            for g in &coinciding {
                let last = g[g.len() - 1];
                let mut key = Key::Line(colour(self.tracks[last].colour_index(last)));
                let label = group_label(g.iter().map(|&k| self.tracks[k].label.as_str()));
                // A long list goes on over the next lines (at most 3), not cut.
                for (k, line) in legend::wrap(&label, 3).into_iter().enumerate() {
                    note.push(Entry::new(if k == 0 { key } else { Key::Blank }, line));
                    key = Key::Blank;
                }
            }
            note.push(Entry::new(
                Key::Blank,
                format!("within {COINCIDE_TOLERANCE:e} rad/s"),
            ));
            groups.push(note);
        }
        let top = plot.get_base_pixel().1 - legend_area.get_base_pixel().1;
        legend::draw(&legend_area, top, &groups)
    }
}
