//! `replay.html`: one self-contained page that animates a run in the browser (no network, no
//! server; it opens from disk). The page is the template in `assets/replay/` with its
//! script and style inlined and the run embedded as JSON:
//!
//! ```text
//! {"format": "deconflict-replay 1", "name", "policy", "dt", "stride", "duration", "d_sep",
//!  "u_max", "epsilon", "sensing_range",
//!  "ids": [id…], "radius": [r…], "speed": [v…],          per vehicle, frame order
//!  "paths": [[x0,y0,x1,y1] | null …], "goals": [[x,y] | null …], "waypoints": [[[x,y]…]…],
//!  "t": [t…],                                              one per frame
//!  "state":   [[x,y,ψ, x,y,ψ, …] …],                      per frame, 3 numbers a vehicle
//!  "control": [[u,u_d,γ⁺,γ⁻, …] …],                       per frame, 4 numbers a vehicle
//!  "mode":    ["0123…" …]}                                 per frame, one digit a vehicle
//! ```
//! Positions are written to 1e-3 units, headings to 1e-4 rad, turn rates and γ± to 1e-3 (the
//! page computes the collision cones from exactly these numbers). Frames are every `stride`-th
//! instant: a multiple of `--record-every`, so every frame is a time of trajectory.csv, chosen
//! so that there are at most [`MAX_FRAMES`] frames and [`MAX_SAMPLES`] vehicle-frames.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Result;
use deconflict_sim::{Desired, DesiredController, ReplayRecorder, World};

use crate::output::OutDir;
use crate::{one_line, print_out, thread_pool};

/// The replay's file name in a run's output directory.
pub const FILE: &str = "replay.html";

/// Replays are written for at most this many vehicles (at least 10 frames each).
pub const MAX_VEHICLES: usize = 100_000;

/// Most frames a replay holds (a 20 s run at Δt = 0.01 s: every 0.01 s).
pub const MAX_FRAMES: usize = 2001;

/// Most vehicle-frames a replay holds (10⁴ vehicles: 100 frames). At about 60 bytes each,
/// the embedded data stays below about 60 MB.
pub const MAX_SAMPLES: usize = 1_000_000;

const TEMPLATE: &str = include_str!("../assets/replay/replay.html");
const SCRIPT: &str = include_str!("../assets/replay/replay.js");
const STYLE: &str = include_str!("../assets/replay/replay.css");

/// The sampling stride of a replay of `world` when trajectory.csv keeps every
/// `record_every`-th instant: the smallest multiple of `record_every` that keeps the replay
/// within [`MAX_FRAMES`] and [`MAX_SAMPLES`].
pub fn stride(world: &World, record_every: usize) -> usize {
    let every = record_every.max(1);
    let instants = world.total_steps() + 1;
    let per_frame = world.vehicles().len().max(1);
    let max_frames = (MAX_SAMPLES / per_frame).clamp(2, MAX_FRAMES);
    // Frames kept with stride k: ceil(instants / k). Need ≤ max_frames.
    let needed = instants.div_ceil(max_frames).max(1);
    needed.div_ceil(every) * every
}

/// A recorder for `world`'s replay, unless `skip` (`--no-replay`) or the world is larger
/// than [`MAX_VEHICLES`]. Create it before the run and observe every frame.
pub fn recorder(world: &World, skip: bool, record_every: usize) -> Option<ReplayRecorder> {
    (!skip && world.vehicles().len() <= MAX_VEHICLES)
        .then(|| ReplayRecorder::new(world, stride(world, record_every)))
}

/// Writes `DIR/replay.html` from `rec` (if there is one) and returns the note for the run
/// summary's "wrote" line: `, replay.html (1.2 MB, 2001 frames)` or why it was skipped.
pub fn write(
    out: &OutDir,
    world: &World,
    rec: Option<&ReplayRecorder>,
    name: &str,
    skipped: bool,
) -> Result<String> {
    let Some(rec) = rec else {
        return Ok(if skipped {
            String::new()
        } else {
            format!(
                " (replay skipped: {} vehicles, written for at most {MAX_VEHICLES})",
                world.vehicles().len()
            )
        });
    };
    let page = html(world, rec, name);
    out.write(FILE, page.as_bytes())?;
    Ok(format!(
        ", {FILE} ({}, {} frames)",
        size_text(page.len()),
        rec.times().len()
    ))
}

/// `deconflict compare … --replay RUN`: flies run `run` of `campaign` as the campaign runner
/// does and writes `DIR/replay-RUN.html`.
pub fn campaign_run(
    campaign: &deconflict_eval::Campaign,
    run: usize,
    dir: &Path,
    threads: Option<usize>,
) -> Result<()> {
    let err = |e: deconflict_sim::SimError| anyhow::anyhow!("{}", one_line(&e.to_string()));
    let runs = campaign.runs();
    let spec = runs.get(run).ok_or_else(|| {
        anyhow::anyhow!(
            "invalid --replay: run {run}: the campaign has {} runs (0 to {})",
            runs.len(),
            runs.len().saturating_sub(1)
        )
    })?;
    let method = &campaign.methods[spec.method];
    let family = &campaign.families[spec.family];
    let scenario = campaign
        .scenario(spec.family, spec.n, spec.seed)
        .map_err(err)?;
    let (policy, _) = method.build();
    let mut world =
        World::with_policy(scenario.settings, scenario.vehicles().map_err(err)?, policy)
            .and_then(|w| w.with_sensor(scenario.sensing, scenario.seed))
            .map_err(err)?;
    let mut rec = ReplayRecorder::new(&world, stride(&world, 1));
    let pool = thread_pool(threads)?;
    pool.install(|| {
        world.run(|w| {
            rec.observe(w);
            Ok(())
        })
    })
    .map_err(err)?;
    let name = format!(
        "{} run {run}: {} on {} n={} seed={}",
        campaign.name, method.name, family.name, spec.n, spec.seed
    );
    let out = OutDir::create(dir)?;
    let file = format!("replay-{run}.html");
    let page = html(&world, &rec, &name);
    let path = out.write(&file, page.as_bytes())?;
    print_out(&format!(
        "{name}\nwrote {} ({}, {} frames)\n",
        path.display(),
        size_text(page.len()),
        rec.times().len()
    ));
    Ok(())
}

/// The page for a finished run of `world` recorded by `rec`, titled `name`.
pub fn html(world: &World, rec: &ReplayRecorder, name: &str) -> String {
    let data = data_json(world, rec, name);
    let title = escape_html(&format!("{name}: deconflict replay"));
    // The template's placeholders are replaced once each, in this order; none of the inserted
    // texts contains a later placeholder (the data has `<` escaped, the assets are ours).
    TEMPLATE
        .replacen("{{TITLE}}", &title, 1)
        .replacen("/*{{STYLE}}*/", STYLE, 1)
        .replacen("/*{{SCRIPT}}*/", SCRIPT, 1)
        .replacen("{{DATA}}", &data, 1)
}

/// The embedded JSON (module docs), `<` escaped so it cannot close its `<script>`.
fn data_json(world: &World, rec: &ReplayRecorder, name: &str) -> String {
    let settings = world.settings();
    let p = settings.params;
    let frames = rec.times().len();
    let n = rec.ids().len();
    let mut s = String::with_capacity(64 + frames * n * 60);
    let _ = write!(
        s,
        "{{\"format\":\"deconflict-replay 1\",\"name\":{},\"policy\":{},\"dt\":{},\"stride\":{},\
         \"duration\":{},\"d_sep\":{},\"u_max\":{},\"epsilon\":{},\"sensing_range\":{}",
        json_string(name),
        json_string(world.policy_name()),
        settings.dt,
        rec.stride(),
        settings.duration,
        p.d_sep,
        p.u_max,
        p.epsilon,
        settings
            .sensing_range
            .map_or_else(|| "null".to_string(), |r| r.to_string()),
    );
    // Per-vehicle constants, in the recorder's order.
    let by_id: std::collections::HashMap<u32, &deconflict_sim::Vehicle> =
        world.vehicles().iter().map(|v| (v.id, v)).collect();
    let vehicles: Vec<Option<&deconflict_sim::Vehicle>> =
        rec.ids().iter().map(|id| by_id.get(id).copied()).collect();
    list(&mut s, "ids", rec.ids(), |s, id| {
        let _ = write!(s, "{id}");
    });
    list(&mut s, "radius", &vehicles, |s, v| {
        fixed(s, v.map_or(0.0, |v| v.radius), 4)
    });
    list(&mut s, "speed", &vehicles, |s, v| {
        fixed(s, v.map_or(0.0, |v| v.start.speed), 4)
    });
    let duration = settings.duration;
    list(&mut s, "paths", &vehicles, |s, v| {
        let seg = v.and_then(|v| {
            let length = v.start.speed * duration;
            (length > 0.0)
                .then(|| v.desired.path_segment(length))
                .flatten()
        });
        match seg {
            Some([(x0, y0), (x1, y1)]) => {
                s.push('[');
                for (k, c) in [x0, y0, x1, y1].into_iter().enumerate() {
                    if k > 0 {
                        s.push(',');
                    }
                    fixed(s, c, 3);
                }
                s.push(']');
            }
            None => s.push_str("null"),
        }
    });
    let points = |v: &Option<&deconflict_sim::Vehicle>| match v.map(|v| &v.desired) {
        Some(Desired::Waypoints(w)) => w.points.clone(),
        _ => Vec::new(),
    };
    list(&mut s, "goals", &vehicles, |s, v| match points(v).last() {
        Some(g) => point(s, g.x, g.y),
        None => s.push_str("null"),
    });
    list(&mut s, "waypoints", &vehicles, |s, v| {
        let pts = points(v);
        let via = &pts[..pts.len().saturating_sub(1)];
        s.push('[');
        for (k, g) in via.iter().enumerate() {
            if k > 0 {
                s.push(',');
            }
            point(s, g.x, g.y);
        }
        s.push(']');
    });
    list(&mut s, "t", rec.times(), |s, &t| fixed(s, t, 6));
    let frame_ids: Vec<usize> = (0..frames).collect();
    list(&mut s, "state", &frame_ids, |s, &f| {
        s.push('[');
        for (k, v) in rec.frame(f).iter().enumerate() {
            if k > 0 {
                s.push(',');
            }
            fixed(s, v.x, 3);
            s.push(',');
            fixed(s, v.y, 3);
            s.push(',');
            fixed(s, v.heading, 4);
        }
        s.push(']');
    });
    list(&mut s, "control", &frame_ids, |s, &f| {
        s.push('[');
        for (k, v) in rec.frame(f).iter().enumerate() {
            if k > 0 {
                s.push(',');
            }
            for (j, x) in [v.u, v.u_desired, v.gamma_plus, v.gamma_minus]
                .into_iter()
                .enumerate()
            {
                if j > 0 {
                    s.push(',');
                }
                fixed(s, x, 3);
            }
        }
        s.push(']');
    });
    list(&mut s, "mode", &frame_ids, |s, &f| {
        s.push('"');
        s.extend(rec.frame(f).iter().map(|v| v.mode.digit()));
        s.push('"');
    });
    s.push_str("}\n");
    s
}

/// `,"key":[item,item,…]`.
fn list<T>(s: &mut String, key: &str, items: &[T], mut item: impl FnMut(&mut String, &T)) {
    let _ = write!(s, ",\"{key}\":[");
    for (k, v) in items.iter().enumerate() {
        if k > 0 {
            s.push(',');
        }
        item(s, v);
    }
    s.push(']');
}

fn point(s: &mut String, x: f64, y: f64) {
    s.push('[');
    fixed(s, x, 3);
    s.push(',');
    fixed(s, y, 3);
    s.push(']');
}

/// `v` rounded to `digits` decimals, trailing zeros dropped, −0 as 0; a non-finite value as
/// `null` (JSON has no NaN).
fn fixed(s: &mut String, v: f64, digits: usize) {
    if !v.is_finite() {
        s.push_str("null");
        return;
    }
    let start = s.len();
    let _ = write!(s, "{v:.digits$}");
    if s[start..].contains('.') {
        let trimmed = s[start..].trim_end_matches('0').trim_end_matches('.').len();
        s.truncate(start + trimmed);
    }
    if &s[start..] == "-0" {
        s.truncate(start);
        s.push('0');
    }
}

/// A JSON string with `<` escaped (safe inside `<script>`).
fn json_string(text: &str) -> String {
    serde_json::to_string(text)
        .unwrap_or_else(|_| "\"\"".to_string())
        .replace('<', "\\u003c")
}

fn escape_html(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `1.2 MB` style size for the run summary.
pub fn size_text(bytes: usize) -> String {
    if bytes >= 1_000_000 {
        format!("{:.1} MB", bytes as f64 / 1e6)
    } else {
        format!("{:.0} kB", (bytes as f64 / 1e3).max(1.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_rounds_and_trims() {
        let mut s = String::new();
        for (v, d) in [
            (1.23456, 3),
            (2.0, 3),
            (-0.0001, 3),
            (0.1, 4),
            (-1.5, 1),
            (f64::NAN, 3),
        ] {
            fixed(&mut s, v, d);
            s.push(' ');
        }
        assert_eq!(s, "1.235 2 0 0.1 -1.5 null ");
    }

    #[test]
    fn strings_cannot_close_the_script() {
        assert_eq!(json_string("a</script>"), "\"a\\u003c/script>\"");
    }
}
