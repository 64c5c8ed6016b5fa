//! Input checks shared by the figures. Every check names the field as spelt in Rust.

use crate::error::InputError;
use crate::track::Track;

/// `v` is non-empty-or-matching and all finite: `v.len() == len` and no NaN or infinity.
pub(crate) fn series(field: &str, v: &[f64], len: usize, ctx: &str) -> Result<(), InputError> {
    if v.len() != len {
        return Err(InputError::new(
            field,
            format!("has {} samples but t has {len}{ctx}", v.len()),
        ));
    }
    finite(field, v, ctx)
}

/// Every value of `v` is finite.
pub(crate) fn finite(field: &str, v: &[f64], ctx: &str) -> Result<(), InputError> {
    match v.iter().position(|a| !a.is_finite()) {
        Some(k) => Err(InputError::new(
            format!("{field}[{k}]"),
            format!("is {} (must be finite){ctx}", v[k]),
        )),
        None => Ok(()),
    }
}

/// A time axis: non-empty, finite, non-decreasing.
pub(crate) fn time_axis(field: &str, t: &[f64], ctx: &str) -> Result<(), InputError> {
    if t.is_empty() {
        return Err(InputError::new(field, format!("is empty{ctx}")));
    }
    finite(field, t, ctx)?;
    match t.windows(2).position(|w| w[1] < w[0]) {
        Some(k) => Err(InputError::new(
            format!("{field}[{}]", k + 1),
            format!(
                "is {} but the sample before it is {} (time must not decrease){ctx}",
                t[k + 1],
                t[k]
            ),
        )),
        None => Ok(()),
    }
}

/// A scalar parameter that must be finite and strictly positive.
pub(crate) fn positive(field: &str, v: f64) -> Result<(), InputError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(InputError::new(
            field,
            format!("is {v} (must be finite and > 0)"),
        ))
    }
}

/// The track list is non-empty.
pub(crate) fn tracks_non_empty(tracks: &[Track]) -> Result<(), InputError> {
    if tracks.is_empty() {
        Err(InputError::new("tracks", "is empty (nothing to draw)"))
    } else {
        Ok(())
    }
}

/// Context suffix naming a track by its label, for messages.
pub(crate) fn track_ctx(track: &Track) -> String {
    format!(" (track {:?})", track.label)
}

/// The fields a trajectory figure reads: `t`, `x`, `y`, `heading`, `desired_path`,
/// `waypoints`.
pub(crate) fn trajectory_track(i: usize, track: &Track) -> Result<(), InputError> {
    let ctx = track_ctx(track);
    let n = track.t.len();
    time_axis(&format!("tracks[{i}].t"), &track.t, &ctx)?;
    series(&format!("tracks[{i}].x"), &track.x, n, &ctx)?;
    series(&format!("tracks[{i}].y"), &track.y, n, &ctx)?;
    series(&format!("tracks[{i}].heading"), &track.heading, n, &ctx)?;
    if let Some(seg) = &track.desired_path {
        for (k, p) in seg.iter().enumerate() {
            if !(p.0.is_finite() && p.1.is_finite()) {
                return Err(InputError::new(
                    format!("tracks[{i}].desired_path[{k}]"),
                    format!("is ({}, {}) (must be finite){ctx}", p.0, p.1),
                ));
            }
        }
    }
    for (k, p) in track.waypoints.iter().enumerate() {
        if !(p.0.is_finite() && p.1.is_finite()) {
            return Err(InputError::new(
                format!("tracks[{i}].waypoints[{k}]"),
                format!("is ({}, {}) (must be finite){ctx}", p.0, p.1),
            ));
        }
    }
    Ok(())
}

/// The fields a controls figure reads: `t`, `u`, `u_desired`.
pub(crate) fn controls_track(i: usize, track: &Track) -> Result<(), InputError> {
    let ctx = track_ctx(track);
    let n = track.t.len();
    time_axis(&format!("tracks[{i}].t"), &track.t, &ctx)?;
    series(&format!("tracks[{i}].u"), &track.u, n, &ctx)?;
    series(&format!("tracks[{i}].u_desired"), &track.u_desired, n, &ctx)?;
    Ok(())
}
