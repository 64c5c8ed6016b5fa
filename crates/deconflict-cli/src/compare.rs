//! `deconflict compare`: run (or resume, or merge) a comparison campaign with a progress bar,
//! then write summary.md and the comparison figures. The logic is in `deconflict_eval`
//! (campaign, runner, summary); this is argument handling, progress and figure data.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use deconflict_eval::{
    merge_dirs, run_campaign, write_summary, Campaign, Progress, Summary, RESULTS_FILE,
    SUMMARY_FILE, TIMINGS_SUMMARY_FILE,
};
use deconflict_plot::{render_panels, Panel, PanelsFigure, Series, SeriesPoint, SeriesStyle};

use crate::cli::CompareArgs;
use crate::{one_line, print_out, thread_pool};

fn sim_err(e: deconflict_sim::SimError) -> anyhow::Error {
    anyhow::anyhow!("{}", one_line(&e.to_string()))
}

/// Runs `deconflict compare`.
pub fn compare(args: &CompareArgs) -> Result<()> {
    let started = Instant::now();
    let (campaign, rows, note) = if !args.merge.is_empty() {
        let (campaign, rows) = merge_dirs(&args.merge, &args.out).map_err(sim_err)?;
        let note = format!("merged {} directories", args.merge.len());
        (campaign, rows, note)
    } else {
        let campaign = match (&args.config, &args.preset) {
            (Some(path), _) => Campaign::load(path).map_err(sim_err)?,
            (None, Some(preset)) => Campaign::preset(preset).map_err(sim_err)?,
            (None, None) => anyhow::bail!("give CONFIG.toml, --preset or --merge"),
        };
        if let Some(run) = args.print_scenario {
            return print_scenario(&campaign, run);
        }
        let pool = thread_pool(args.threads.threads)?;
        let bar = indicatif::ProgressBar::new(0);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40}] {pos}/{len} runs (eta {eta}) {msg}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        let progress = |p: Progress<'_>| match p {
            Progress::Planned { total, done } => {
                bar.set_length(total as u64);
                bar.set_position(done as u64);
            }
            Progress::Finished {
                run,
                method,
                family,
                seconds,
            } => {
                bar.inc(1);
                bar.set_message(format!(
                    "{method} {family} n={} seed={} {seconds:.1}s",
                    run.n, run.seed
                ));
            }
        };
        let outcome = pool
            .install(|| run_campaign(&campaign, &args.out, args.shard, &progress))
            .map_err(sim_err)?;
        bar.finish_and_clear();
        let note = format!(
            "{} runs{}: {} skipped (already done), {} run now",
            outcome.planned,
            args.shard
                .map_or_else(String::new, |s| format!(" in shard {s}")),
            outcome.skipped,
            outcome.ran
        );
        (campaign, outcome.rows, note)
    };
    let summary = write_summary(&campaign, &rows, &args.out).map_err(sim_err)?;
    let mut written = vec![
        args.out.join(RESULTS_FILE),
        args.out.join(SUMMARY_FILE),
        args.out.join(TIMINGS_SUMMARY_FILE),
    ];
    if !args.no_plots {
        written.extend(figures(&summary, &args.out)?);
    }
    let mut text = format!(
        "campaign {:?}: {note}; {} of {} runs in {} ({:.1} s)\n",
        campaign.name,
        summary.present_runs,
        summary.expected_runs,
        args.out.display(),
        started.elapsed().as_secs_f64()
    );
    for p in written {
        text.push_str(&format!("wrote {}\n", p.display()));
    }
    print_out(&text);
    Ok(())
}

fn print_scenario(campaign: &Campaign, run: usize) -> Result<()> {
    let runs = campaign.runs();
    let spec = runs
        .get(run)
        .with_context(|| format!("run {run}: the campaign has {} runs", runs.len()))?;
    let method = &campaign.methods[spec.method];
    let mut live_table = String::new();
    let policy = if let deconflict_eval::MethodKind::DeconflictLive(live) = method.kind {
        live_table = live_toml(&live);
        "policy = \"deconflict-live\"\n".to_string()
    } else if deconflict_eval::BUILT_IN_METHODS.contains(&method.name.as_str()) {
        format!("policy = \"{}\"\n", method.name)
    } else {
        format!("# method {:?} is a parameterised variant: `deconflict run` flies its default\npolicy = \"{}\"\n",
            method.name,
            match method.kind {
                deconflict_eval::MethodKind::Orca(_) => "orca",
                deconflict_eval::MethodKind::Cbf { .. } => "cbf",
                _ => "deconflict", // eq. (42): add `saturation = "asymmetric"` under [params]
            })
    };
    let text = campaign
        .scenario_text(spec.family, spec.n, spec.seed)
        .map_err(sim_err)?;
    print_out(&format!("{policy}{text}{live_table}"));
    Ok(())
}

/// The `[live]` table of a scenario file that flies exactly these options.
fn live_toml(live: &deconflict::Live) -> String {
    let horizon = live
        .horizon
        .map_or_else(|| "\"infinite\"".to_string(), |t| format!("{t:?}"));
    let mut exit = format!("exit = \"{}\"", live.exit.name());
    if let Some(bias) = live.exit.bias() {
        exit.push_str(&format!("\nbias = {bias:?}"));
    }
    format!(
        "[live]\nhorizon = {horizon}\nnear_field = {}\n{exit}\nwidening = {:?}\n",
        live.near_field, live.widening
    )
}

/// A y value (and optional error bar) of one (method, family, n).
type SizeValue = dyn Fn(&deconflict_eval::SizeSummary) -> Option<(f64, Option<(f64, f64)>)>;

/// Draws the comparison figures into `dir`; returns the files written.
fn figures(summary: &Summary, dir: &Path) -> Result<Vec<PathBuf>> {
    let labels = &summary.methods;
    let mut written = Vec::new();
    let mut draw = |stem: &str, title: &str, panels: Vec<Panel>, bar: &str, reference: &str| {
        if panels.is_empty() {
            return Ok::<(), anyhow::Error>(());
        }
        let path = dir.join(stem);
        let figure = render_panels(&PanelsFigure {
            title,
            series_labels: labels,
            panels: &panels,
            error_bar_label: bar,
            reference_label: reference,
        })
        .with_context(|| format!("{}: cannot draw", path.display()))?;
        for (ext, bytes) in [("svg", figure.svg.as_bytes()), ("png", &figure.png[..])] {
            deconflict_sim::write_whole(&dir.join(format!("{stem}.{ext}")), bytes)?;
        }
        written.push(dir.join(format!("{stem}.png")));
        written.push(dir.join(format!("{stem}.svg")));
        Ok(())
    };

    // Minimum separation: one ECDF per method, one panel per family.
    let d_sep = summary.d_sep;
    let hi = 2.5 * d_sep;
    let ecdf_panels: Vec<Panel> = summary
        .families
        .iter()
        .zip(&summary.min_separations)
        .map(|((name, _, _), per_method)| Panel {
            title: name.clone(),
            x_label: "min separation".into(),
            y_label: "fraction of runs ≤ x".into(),
            x_range: Some((0.0, hi)),
            y_range: Some((0.0, 1.02)),
            reference_x: Some(d_sep),
            series: per_method
                .iter()
                .enumerate()
                .filter(|(_, v)| !v.is_empty())
                .map(|(i, v)| {
                    let mut v = v.clone();
                    v.sort_by(f64::total_cmp);
                    let n = v.len() as f64;
                    let mut points = vec![SeriesPoint {
                        x: 0.0,
                        y: 0.0,
                        y_err: None,
                    }];
                    points.extend(v.iter().enumerate().map(|(k, &x)| SeriesPoint {
                        x: x.min(hi),
                        y: (k + 1) as f64 / n,
                        y_err: None,
                    }));
                    points.push(SeriesPoint {
                        x: hi,
                        y: 1.0,
                        y_err: None,
                    });
                    Series {
                        index: i,
                        style: SeriesStyle::Steps,
                        points,
                    }
                })
                .collect(),
            ..Panel::default()
        })
        .collect();
    draw(
        "min_separation",
        &format!(
            "Minimum separation per run ({}): distribution",
            summary.campaign
        ),
        ecdf_panels,
        "",
        "d_sep",
    )?;

    // Against the number of vehicles: families with more than one size.
    let by_n = |value: &SizeValue, y_label: &str, y_range: Option<(f64, f64)>| {
        summary
            .families
            .iter()
            .filter(|(_, _, sizes)| sizes.len() > 1)
            .map(|(name, _, sizes)| Panel {
                title: name.clone(),
                x_label: "vehicles n".into(),
                y_label: y_label.into(),
                // A log axis only where the sizes span a wide range (its ticks are decades).
                x_log: sizes.iter().max().copied().unwrap_or(1)
                    >= 20 * sizes.iter().min().copied().unwrap_or(1),
                y_range,
                series: labels
                    .iter()
                    .enumerate()
                    .map(|(i, m)| Series {
                        index: i,
                        style: SeriesStyle::Lines,
                        points: summary
                            .sizes
                            .iter()
                            .filter(|z| z.family == *name && z.method == *m && z.runs > 0)
                            .filter_map(|z| {
                                value(z).map(|(y, y_err)| SeriesPoint {
                                    x: z.n as f64,
                                    y,
                                    y_err,
                                })
                            })
                            .collect(),
                    })
                    .collect(),
                ..Panel::default()
            })
            .collect::<Vec<Panel>>()
    };
    draw(
        "collisions_vs_n",
        &format!("Runs with a collision ({})", summary.campaign),
        by_n(
            &|z| {
                Some((
                    z.failures as f64 / z.runs as f64,
                    Some((z.failure_ci.0, z.failure_ci.1)),
                ))
            },
            "fraction of runs",
            Some((0.0, 1.02)),
        ),
        "Wilson 95 % CI",
        "",
    )?;
    draw(
        "extra_path_vs_n",
        &format!(
            "Extra path per vehicle, median over runs ({})",
            summary.campaign
        ),
        by_n(
            &|z| z.extra_path.median.map(|m| (m, None)),
            "extra path (units)",
            None,
        ),
        "",
        "",
    )?;
    draw(
        "chattering_vs_n",
        &format!(
            "Sign changes of u per second, median over runs ({})",
            summary.campaign
        ),
        by_n(
            &|z| z.chattering.median.map(|m| (m, None)),
            "sign changes / s",
            None,
        ),
        "",
        "",
    )?;
    Ok(written)
}
