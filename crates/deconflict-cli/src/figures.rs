//! From simulation records to the plot crate's figures (field copies only).

use std::path::PathBuf;

use anyhow::Result;
use deconflict_plot::{
    render_bands, render_controls, render_trajectories, BandsFigure, ControlsFigure, Track,
    TrajectoryFigure,
};
use deconflict_sim::{Desired, DesiredController, Recording, Vehicle, World};

use crate::output::OutDir;

/// Vehicles are drawn as circles every this many seconds (Figs. 5 and 7).
const CIRCLE_EVERY: f64 = 2.0;

/// At most this many samples per vehicle go into a figure.
pub const MAX_PLOT_SAMPLES: usize = 10_000;

/// Recording stride that keeps a figure within [`MAX_PLOT_SAMPLES`] samples per vehicle.
pub fn plot_stride(world: &World) -> usize {
    world.total_steps().div_ceil(MAX_PLOT_SAMPLES).max(1)
}

/// The goal and waypoints a vehicle steers for, as far as it could reach them in `duration`
/// (a goal seeker without a goal aims 10⁶ units ahead: that point is not marked).
fn waypoints(v: &Vehicle, duration: f64) -> Vec<(f64, f64)> {
    let Desired::Waypoints(w) = &v.desired else {
        return Vec::new();
    };
    let reach = v.start.speed * duration + w.radius;
    w.points
        .iter()
        .filter(|p| (**p - v.start.position).length() <= reach)
        .map(|p| (p.x, p.y))
        .collect()
}

/// One [`Track`] per vehicle; the desired path is drawn as long as the vehicle could fly in
/// the run, and goals and waypoints within its reach are marked.
pub fn tracks(world: &World, rec: &Recording) -> Vec<Track> {
    let duration = world.settings().duration;
    world
        .vehicles()
        .iter()
        .zip(&rec.vehicles)
        .map(|(v, s)| {
            let length = v.start.speed * duration;
            Track {
                label: format!("vehicle {}", v.id),
                t: rec.t.clone(),
                x: s.x.clone(),
                y: s.y.clone(),
                heading: s.heading.clone(),
                u: s.u.clone(),
                u_desired: s.u_desired.clone(),
                desired_path: if length > 0.0 {
                    v.desired.path_segment(length)
                } else {
                    None
                },
                waypoints: waypoints(v, duration),
                colour: None,
            }
        })
        .collect()
}

/// Draws the trajectories (Fig. 5/7 style) to `DIR/stem.svg` and `DIR/stem.png`.
pub fn trajectories(
    out: &OutDir,
    stem: &str,
    title: &str,
    tracks: &[Track],
    circle_radius: f64,
) -> Result<Vec<PathBuf>> {
    let fig = TrajectoryFigure {
        title,
        tracks,
        circle_radius,
        circle_every: CIRCLE_EVERY,
    };
    out.figure(stem, &render_trajectories(&fig)?)?;
    Ok(written(out, stem))
}

/// Draws u and u_d against time (Fig. 6/8 style).
pub fn controls(
    out: &OutDir,
    stem: &str,
    title: &str,
    tracks: &[Track],
    u_max: f64,
) -> Result<Vec<PathBuf>> {
    // The plot needs a positive scale; u_max = 0 (no turning at all) is drawn on ±1 rad/s.
    let u_max = if u_max > 0.0 { u_max } else { 1.0 };
    let fig = ControlsFigure {
        title,
        tracks,
        u_max,
    };
    out.figure(stem, &render_controls(&fig)?)?;
    Ok(written(out, stem))
}

/// Draws one vehicle's conflict bands and heading against time (Fig. 9 style).
pub fn bands(
    out: &OutDir,
    stem: &str,
    title: &str,
    t: &[f64],
    heading: &[f64],
    bands: &[Vec<(f64, f64)>],
) -> Result<Vec<PathBuf>> {
    let fig = BandsFigure {
        title,
        t,
        heading,
        bands,
    };
    out.figure(stem, &render_bands(&fig)?)?;
    Ok(written(out, stem))
}

fn written(out: &OutDir, stem: &str) -> Vec<PathBuf> {
    vec![
        out.join(&format!("{stem}.svg")),
        out.join(&format!("{stem}.png")),
    ]
}
