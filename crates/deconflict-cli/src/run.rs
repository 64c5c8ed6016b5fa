//! `deconflict run`: load and check everything, then simulate and write the outputs.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use deconflict::Params;
use deconflict_sim::{
    read_snapshot, snapshot_vehicles, GuaranteeMonitor, MethodOptions, Recording, RunSummary,
    Scenario, SensorModel, Settings, SimError, TrajectoryCsv, World, LIVE_LAW,
};

use crate::cli::{LawArgs, RunArgs, SensingArgs};
use crate::figures;
use crate::mcap_export::McapExport;
use crate::output::OutDir;
use crate::progress::Progress;
use crate::replay;
use crate::{one_line, print_out, thread_pool};

/// Figures are drawn for at most this many vehicles.
pub const MAX_PLOTTED_VEHICLES: usize = 200;

/// The largest output a run writes without `--allow-large-output`, bytes (10 GB), as
/// estimated before it starts ([`output_estimate`]); the environment variable
/// `DECONFLICT_OUTPUT_LIMIT` (bytes) sets another.
pub const MAX_OUTPUT_BYTES: u64 = 10_000_000_000;

/// [`MAX_OUTPUT_BYTES`], or `DECONFLICT_OUTPUT_LIMIT` when it is a whole number of bytes.
fn output_limit() -> Result<u64> {
    match std::env::var("DECONFLICT_OUTPUT_LIMIT") {
        Err(_) => Ok(MAX_OUTPUT_BYTES),
        Ok(v) => v.trim().parse().map_err(|_| {
            anyhow::anyhow!(
                "invalid DECONFLICT_OUTPUT_LIMIT: {} is not a whole number of bytes",
                deconflict_sim::echo(&v)
            )
        }),
    }
}

/// Bytes of one trajectory.csv row, for the estimate: a row of the shipped scenarios holds
/// 90 to 130 (full-precision numbers).
pub const CSV_ROW_BYTES: u64 = 130;

/// Bytes of MCAP messages per vehicle per written instant, for the estimate (207 MB for 20
/// vehicles x 4001 instants, docs/performance.md).
pub const MCAP_VEHICLE_INSTANT_BYTES: u64 = 2600;

/// The figures and the replay a run may write: removed when this run does not write them.
const FIGURE_FILES: [&str; 4] = [
    "trajectories.svg",
    "trajectories.png",
    "controls.svg",
    "controls.png",
];

/// A checked input: a world ready to run.
struct Loaded {
    name: String,
    source: PathBuf,
    world: World,
}

/// Runs `deconflict run`.
pub fn run(args: &RunArgs) -> Result<()> {
    // Everything is validated here, before the output directory exists.
    let Loaded {
        name,
        source,
        mut world,
    } = load(args)?;
    let pool = thread_pool(args.threads.threads)?;
    for w in world.warnings() {
        eprintln!("warning: {}: {w}", source.display());
    }
    let n = world.vehicles().len();
    let plots = !args.no_plots && n <= MAX_PLOTTED_VEHICLES;
    let ids: Vec<u32> = world.vehicles().iter().map(|v| v.id).collect();
    let selected = args
        .vehicles
        .as_ref()
        .map(|s| s.indices(&ids))
        .transpose()?;
    check_output_size(&world, args)?;
    let mut mcap = (args.mcap.as_deref())
        .map(|path| McapExport::create(path, args.record_every))
        .transpose()?;
    // Every output below follows ids, so large ranged worlds may re-sort as they fly.
    world.keep_spatial_order(true);

    let out = OutDir::create(&args.out)?;
    let csv_file = out.pending("trajectory.csv")?;
    let csv_path = csv_file.path().to_path_buf();
    let mut monitor = args.monitor.then(GuaranteeMonitor::new);
    let mut csv = if args.monitor {
        TrajectoryCsv::with_monitor(csv_file, args.record_every)
    } else {
        TrajectoryCsv::new(csv_file, args.record_every)
    }
    .with_context(|| format!("{}: cannot write", csv_path.display()))?;
    let mut rec = Recording::new(&world, figures::plot_stride(&world));
    let mut replay = replay::recorder(&world, args.no_replay, args.record_every);

    // Progress on stderr only (crate::progress: a bar, or plain lines when not a terminal).
    let progress = Progress::new("steps", world.total_steps() as u64 + 1);
    let started = Instant::now();
    pool.install(|| {
        world.run(|w| {
            progress.inc(1);
            let written = match monitor.as_mut() {
                Some(m) => {
                    m.observe(w)?;
                    csv.observe_monitored(w, m.premises())
                }
                None => csv.observe(w),
            };
            written.map_err(|source| SimError::Io {
                path: csv_path.clone(),
                source,
            })?;
            if plots {
                rec.observe(w);
            }
            if let Some(r) = replay.as_mut() {
                r.observe(w);
            }
            if let Some(m) = &mut mcap {
                m.observe(w)?;
            }
            Ok(())
        })
    })
    .map_err(|e| anyhow::anyhow!("{}: {}", source.display(), one_line(&e.to_string())))?;
    progress.finish();
    let elapsed = started.elapsed().as_secs_f64();

    let rows = csv.rows();
    csv.finish()
        .with_context(|| format!("{}: cannot write", csv_path.display()))?
        .commit()?;
    let mut summary = RunSummary::of(&world, &name);
    summary.guarantee_time_fraction = monitor.as_ref().map(GuaranteeMonitor::fractions);
    out.write("metrics.json", summary.to_json().as_bytes())?;

    let mut figures_note = String::new();
    if let Some(m) = mcap {
        let w = m.finish()?;
        figures_note.push_str(&format!(
            "; {} ({} MCAP messages)",
            w.path.display(),
            w.messages
        ));
    }
    if plots {
        let p = world.settings().params;
        let tracks = figures::tracks(&world, &rec);
        let radius = world
            .vehicles()
            .iter()
            .map(|v| v.radius)
            .fold(0.0, f64::max);
        figures::trajectories(
            &out,
            "trajectories",
            &format!("{name}: trajectories"),
            &tracks,
            radius,
        )
        .context(
            "the trajectories figure (the run's files are written; --no-plots skips figures)",
        )?;
        let chosen: Vec<_> = match &selected {
            // Each keeps its colour of the trajectories figure.
            Some(ix) => (ix.iter())
                .map(|&i| deconflict_plot::Track {
                    colour: Some(i),
                    ..tracks[i].clone()
                })
                .collect(),
            None => tracks,
        };
        figures::controls(
            &out,
            "controls",
            &format!("{name}: control inputs u and desired u_d"),
            &chosen,
            p.u_max,
        )?;
        figures_note.push_str(", trajectories.svg/.png, controls.svg/.png");
    } else if args.no_plots {
        figures_note.push_str(" (figures skipped: --no-plots)");
    } else {
        figures_note.push_str(&format!(
            " (figures skipped: {n} vehicles, drawn for at most {MAX_PLOTTED_VEHICLES})"
        ));
    }
    // Figures and a replay of an earlier run into DIR would not match this run's data.
    let mut stale: Vec<String> = Vec::new();
    if !plots {
        stale.extend(FIGURE_FILES.iter().map(|f| f.to_string()));
    }
    if replay.is_none() {
        stale.push(replay::FILE.to_string());
    }
    let removed = out.remove_stale(&stale)?;

    figures_note.push_str(&replay::write(
        &out,
        &world,
        replay.as_ref(),
        &name,
        args.no_replay,
    )?);
    figures_note.push_str(&crate::output::removed_note(&removed));
    print_out(&summary_text(
        &summary,
        elapsed,
        pool.current_num_threads(),
        out.path(),
        rows,
        &figures_note,
    ));
    Ok(())
}

/// The bytes a run of `world` writes, estimated before it starts: trajectory.csv at
/// [`CSV_ROW_BYTES`] per vehicle per written instant (every `record_every`-th, and the
/// first), and the MCAP file, if asked for, at [`MCAP_VEHICLE_INSTANT_BYTES`].
pub fn output_estimate(n: usize, steps: usize, record_every: usize, mcap: bool) -> u64 {
    let per_instant =
        n as u64 * (CSV_ROW_BYTES + if mcap { MCAP_VEHICLE_INSTANT_BYTES } else { 0 });
    per_instant.saturating_mul((steps / record_every) as u64 + 1)
}

/// Refuses (before anything is written) a run whose output is estimated above
/// [`MAX_OUTPUT_BYTES`], unless `--allow-large-output`; the error says how large, and which
/// `--record-every` brings it under the limit.
fn check_output_size(world: &World, args: &RunArgs) -> Result<()> {
    let n = world.vehicles().len();
    let steps = world.total_steps();
    let mcap = args.mcap.is_some();
    let bytes = output_estimate(n, steps, args.record_every, mcap);
    let limit = output_limit()?;
    if bytes <= limit || args.allow_large_output {
        return Ok(());
    }
    let instants = (steps / args.record_every) as u64 + 1;
    let files = if mcap {
        "trajectory.csv and the MCAP file"
    } else {
        "trajectory.csv"
    };
    let per_instant = output_estimate(n, 0, 1, mcap);
    let max_instants = limit / per_instant.max(1);
    let fix = if max_instants >= 2 {
        let k = (steps as u64).div_ceil(max_instants - 1).max(1);
        format!(
            "write every K-th instant with --record-every K (--record-every {k} writes about {}), shorten --duration",
            size_text(output_estimate(n, steps, k as usize, mcap))
        )
    } else {
        "fewer vehicles".to_string()
    };
    anyhow::bail!(
        "the run would write about {} to {files} ({n} vehicles x {instants} written instants), more than the limit of {}: {fix}, or pass --allow-large-output",
        size_text(bytes),
        size_text(limit)
    )
}

/// A byte count for people, in decimal units: "650 MB", "2.7 TB".
fn size_text(bytes: u64) -> String {
    let units = [(1e12, "TB"), (1e9, "GB"), (1e6, "MB"), (1e3, "kB")];
    let b = bytes as f64;
    for (scale, unit) in units {
        if b >= scale {
            let v = b / scale;
            return if v < 10.0 {
                format!("{v:.1} {unit}")
            } else {
                format!("{v:.0} {unit}")
            };
        }
    }
    format!("{bytes} bytes")
}

fn load(args: &RunArgs) -> Result<Loaded> {
    match (&args.scenario, &args.initial) {
        (Some(path), _) => load_scenario(path, args),
        (None, Some(path)) => load_snapshot(path, args),
        (None, None) => anyhow::bail!("give a SCENARIO.toml or --initial STATES.csv"),
    }
}

fn load_scenario(path: &Path, args: &RunArgs) -> Result<Loaded> {
    let methods = deconflict_eval::registry();
    let mut scenario =
        Scenario::load(path, &methods).map_err(|e| anyhow::anyhow!(one_line(&e.to_string())))?;
    let s = &mut scenario.settings;
    if let Some(d) = args.duration {
        s.duration = d;
    }
    if let Some(dt) = args.dt {
        s.dt = dt;
    }
    if let Some(r) = args.sensing_range {
        s.sensing_range = Some(r);
    }
    scenario.sensing = sensing_flags(&args.sensing, scenario.sensing)?;
    let s = &mut scenario.settings;
    let before = s.params;
    s.params = law_params(&args.law, s.params)?;
    if args.dt_margin {
        s.params = deconflict::dt_margin_params(&s.params, s.dt).context("--dt-margin")?;
    }
    let was_live = scenario.method == LIVE_LAW;
    if let Some(name) = &args.policy {
        let method = methods
            .get(name, "policy")
            .map_err(|e| anyhow::anyhow!("invalid --policy: {}", one_line(&e.to_string())))?;
        scenario.set_method(method).map_err(|e| {
            anyhow::anyhow!(
                "{}: --policy {name}: {}",
                path.display(),
                one_line(&e.to_string())
            )
        })?;
    }
    // deconflict-live's recommended options follow u_max and ε: resolve them for the flags'
    // values unless the scenario's [live] table chose others.
    if scenario.method == LIVE_LAW {
        let params = scenario.settings.params;
        let defaults = deconflict::Live::recommended(before.u_max, before.epsilon);
        if !was_live || scenario.live == defaults {
            scenario.live = deconflict::Live::recommended(params.u_max, params.epsilon);
        }
    }
    let world = scenario
        .world()
        .map_err(|e| anyhow::anyhow!("{}: {}", path.display(), one_line(&e.to_string())))?;
    Ok(Loaded {
        name: scenario.name.clone(),
        source: path.to_path_buf(),
        world,
    })
}

fn load_snapshot(path: &Path, args: &RunArgs) -> Result<Loaded> {
    let rows = read_snapshot(path).map_err(|e| anyhow::anyhow!(one_line(&e.to_string())))?;
    let mut params = law_params(&args.law, Params::default())?;
    let dt = args.dt.unwrap_or(0.01);
    if args.dt_margin {
        params = deconflict::dt_margin_params(&params, dt).context("--dt-margin")?;
    }
    let settings = Settings {
        params,
        dt,
        duration: args.duration.unwrap_or(20.0),
        sensing_range: args.sensing_range,
    };
    let method = deconflict_eval::registry()
        .get(args.policy.as_deref().unwrap_or("deconflict"), "policy")
        .map_err(|e| anyhow::anyhow!("invalid --policy: {}", one_line(&e.to_string())))?;
    let policy = method.policy(&MethodOptions::new(params));
    let sensing = sensing_flags(&args.sensing, SensorModel::PERFECT)?;
    // A snapshot has no seed: its sensor draws are keyed by seed 0.
    let world = World::with_policy(settings, snapshot_vehicles(&rows, params.d_sep), policy)
        .and_then(|w| w.with_sensor(sensing, 0))
        .map_err(|e| anyhow::anyhow!("{}: {}", path.display(), one_line(&e.to_string())))?;
    let name = path
        .file_stem()
        .map_or_else(|| "snapshot".into(), |s| s.to_string_lossy().into_owned());
    Ok(Loaded {
        name,
        source: path.to_path_buf(),
        world,
    })
}

/// The sensor model `base` with the sensing flags' overrides, validated; an error names the
/// flag (`--dropout`) and the value.
fn sensing_flags(args: &SensingArgs, base: SensorModel) -> Result<SensorModel> {
    args.spec().resolve(base).map_err(|e| match e {
        SimError::Invalid { field, message } => {
            let flag = field.trim_start_matches("sensing.").replace('_', "-");
            anyhow::anyhow!("invalid --{flag}: {message}")
        }
        other => anyhow::anyhow!(one_line(&other.to_string())),
    })
}

/// `base` with the flags' overrides, validated.
pub fn law_params(law: &LawArgs, base: Params) -> Result<Params> {
    let p = Params {
        d_sep: law.dsep.unwrap_or(base.d_sep),
        u_max: law.umax.unwrap_or(base.u_max),
        epsilon: law.eps.unwrap_or(base.epsilon),
        saturation: base.saturation,
        live: base.live,
    };
    p.validate().context("invalid --dsep, --umax or --eps")?;
    Ok(p)
}

/// The run's summary as printed on stdout.
fn summary_text(
    s: &RunSummary,
    elapsed: f64,
    threads: usize,
    out: &Path,
    rows: u64,
    figures_note: &str,
) -> String {
    let mut text = String::new();
    let steps_per_s = if elapsed > 0.0 {
        s.steps as f64 / elapsed
    } else {
        f64::INFINITY
    };
    let _ = writeln!(
        text,
        "{}: {} vehicles, policy {}, d_sep {}, u_max {} rad/s, eps {} rad{}",
        s.scenario,
        s.n,
        s.policy,
        s.params.d_sep,
        s.params.u_max,
        s.params.epsilon,
        if s.params.saturation == "symmetric" {
            ""
        } else {
            " (asymmetric saturation, eq. (42))"
        }
    );
    let _ = writeln!(
        text,
        "  simulated      {} s at dt = {} s: {} steps in {:.3} s wall clock ({:.3} steps/s, {} threads)",
        s.duration, s.dt, s.steps, elapsed, steps_per_s, threads
    );
    // The run flies whole steps: say so when they are not the duration asked for.
    let flown = s.steps as f64 * s.dt;
    if (flown - s.duration).abs() > 1e-9 * s.duration.max(s.dt) {
        let _ = writeln!(
            text,
            "  note           {} steps of dt = {} s are {flown} s: the duration {} s is rounded to whole steps",
            s.steps, s.dt, s.duration
        );
    }
    let _ = match (
        s.min_separation,
        s.min_separation_pair,
        s.min_separation_time,
    ) {
        (Some(d), Some([a, b]), Some(t)) => writeln!(
            text,
            "  min separation {d:.4} (vehicles {a} and {b} at t = {t:.2} s); d_sep = {}",
            s.params.d_sep
        ),
        _ => writeln!(
            text,
            "  min separation - (no two vehicles ever sensed each other)"
        ),
    };
    let _ = writeln!(
        text,
        "  collisions     {} ({}, {:.3} pair-seconds inside d_sep)",
        s.collisions,
        counted(s.collision_pair_count, "pair", "pairs"),
        s.time_in_collision
    );
    let _ = match s.first_conflict_free_time {
        Some(t) if s.relapses == 0 => writeln!(
            text,
            "  conflict-free  from t = {t:.2} s to the end (no relapse)"
        ),
        Some(t) => writeln!(
            text,
            "  conflict-free  not at the end: first at t = {t:.2} s, then back in conflict {}",
            counted(s.relapses, "time", "times")
        ),
        None => writeln!(text, "  conflict-free  never during the run"),
    };
    if s.n > 0 {
        let _ = writeln!(
            text,
            "  follows u_d    {:.1}% of the time (mean over vehicles)",
            100.0 * s.vehicle_means.fraction_desired
        );
    }
    let _ = writeln!(
        text,
        "  wrote          {}: trajectory.csv ({rows} rows), metrics.json{figures_note}",
        out.display()
    );
    if s.collisions > 0 {
        let _ = writeln!(text, "{}", collision_warning(s));
    }
    text
}

/// `n` with the singular or plural noun: "1 pair", "2 pairs".
fn counted(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// The summary's warning line when vehicles came closer than d_sep, with the likeliest
/// reason the paper's guarantee did not apply.
fn collision_warning(s: &RunSummary) -> String {
    let mut line = format!(
        "warning: {}: vehicles came closer than d_sep = {}",
        counted(s.collisions, "collision", "collisions"),
        s.params.d_sep
    );
    if let Some(d) = s.min_separation {
        line.push_str(&format!(" (min separation {d:.4})"));
    }
    let reason = if let Some(r) = s.sensing_range {
        format!(
            "; with a sensing range (R = {r}) the law's guarantee does not hold: a vehicle \
             ignores another until it is within R, which can be too late to turn away"
        )
    } else if !s.warnings.is_empty() {
        "; some vehicles started closer than d_sep (see the warning above)".to_string()
    } else if s.policy != "deconflict" && s.policy != "deconflict-asym" {
        format!(
            "; {} does not carry the paper's collision-free guarantee",
            s.policy
        )
    } else {
        String::new()
    };
    line.push_str(&reason);
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The summary of two vehicles that start 1 apart (inside d_sep = 2), flown 0.1 s.
    fn colliding_pair() -> RunSummary {
        let scenario = Scenario::parse(
            "duration = 0.1\n[[vehicles]]\nx = 0.0\ny = 0.0\nheading = 0.0\n\
             [[vehicles]]\nx = 1.0\ny = 0.0\nheading = 3.14159\n",
            "pair",
            &deconflict_sim::Registry::laws(),
        )
        .unwrap();
        let mut world = scenario.world().unwrap();
        world.run(|_| Ok(())).unwrap();
        RunSummary::of(&world, "pair")
    }

    /// The summary counts every colliding pair, not the ones metrics.json lists (at most
    /// `RunSummary::MAX_LISTED`).
    #[test]
    fn summary_counts_pairs_beyond_the_listed_ones() {
        let mut summary = colliding_pair();
        assert_eq!(summary.collision_pair_count, 1);
        summary.collision_pair_count = RunSummary::MAX_LISTED + 5;
        let text = summary_text(&summary, 1.0, 1, Path::new("out"), 0, "");
        assert!(
            text.contains(&format!("({} pairs,", RunSummary::MAX_LISTED + 5)),
            "{text}"
        );
    }

    /// Issue 15: "1 pairs", a relapsing run that read like a success, collisions without a
    /// warning.
    #[test]
    fn the_summary_says_plainly_what_went_wrong() {
        let mut summary = colliding_pair();
        let text = summary_text(&summary, 1.0, 1, Path::new("out"), 0, "");
        assert!(text.contains("(1 pair, "), "{text}");
        let warning = text
            .lines()
            .find(|l| l.starts_with("warning: "))
            .unwrap_or_else(|| panic!("no warning line:\n{text}"));
        assert!(warning.contains("closer than d_sep = 2"), "{warning}");
        assert!(warning.contains("started closer than d_sep"), "{warning}");
        summary.first_conflict_free_time = Some(0.79);
        summary.relapses = 1929;
        let text = summary_text(&summary, 1.0, 1, Path::new("out"), 0, "");
        assert!(
            text.contains("conflict-free  not at the end: first at t = 0.79 s, then back in conflict 1929 times"),
            "{text}"
        );
        summary.relapses = 0;
        summary.collisions = 0;
        let text = summary_text(&summary, 1.0, 1, Path::new("out"), 0, "");
        assert!(
            text.contains("from t = 0.79 s to the end (no relapse)"),
            "{text}"
        );
        assert!(!text.contains("warning"), "{text}");
    }
}
