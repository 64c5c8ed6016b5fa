//! `deconflict compare`: run (or resume, or merge) a comparison campaign with a progress bar,
//! then write summary.md and the comparison figures. The logic is in `deconflict_eval`
//! (campaign, runner, summary, figure data); this is argument handling, progress and drawing.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use deconflict_eval::{
    comparison_figures, merge_dirs, run_campaign, write_summary, Campaign, Degradation, FigureData,
    PanelData, Progress, SeriesKind, RESULTS_FILE, ROBUSTNESS_FILE, SUMMARY_FILE,
    TIMINGS_SUMMARY_FILE,
};
use deconflict_plot::{render_panels, Panel, PanelsFigure, Series, SeriesPoint, SeriesStyle};

use crate::cli::CompareArgs;
use crate::output::OutDir;
use crate::{one_line, print_out, thread_pool};

fn sim_err(e: deconflict_sim::SimError) -> anyhow::Error {
    anyhow::anyhow!("{}", one_line(&e.to_string()))
}

/// Runs `deconflict compare`.
pub fn compare(args: &CompareArgs) -> Result<()> {
    let started = Instant::now();
    let (campaign, rows, note) = if !args.merge.is_empty() {
        let (campaign, rows) = merge_dirs(&args.merge, &args.out).map_err(sim_err)?;
        let total = campaign.runs().len();
        let note = if rows.len() < total {
            format!(
                "merged {} directories: {} of {total} runs (partial: `deconflict compare CONFIG --out {}` runs the rest, in run order)",
                args.merge.len(),
                rows.len(),
                args.out.display()
            )
        } else {
            format!("merged {} directories", args.merge.len())
        };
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
        if let Some(run) = args.replay {
            return crate::replay::campaign_run(&campaign, run, &args.out, args.threads.threads);
        }
        let pool = thread_pool(args.threads.threads)?;
        let bar = crate::progress::Progress::new("runs", 0);
        let progress = |p: Progress<'_>| match p {
            Progress::Planned { total, done } => bar.set(done as u64, total as u64),
            Progress::Finished {
                run,
                method,
                family,
                seconds,
            } => {
                bar.message(format!(
                    "{method} {family} n={} seed={} {seconds:.1}s",
                    run.n, run.seed
                ));
                bar.inc(1);
            }
        };
        let outcome = pool
            .install(|| run_campaign(&campaign, &args.out, args.shard, &progress))
            .map_err(sim_err)?;
        bar.finish();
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
    // Degradation curves, for a campaign with imperfect sensing only.
    let curves = Degradation::new(&campaign, &rows);
    if curves.is_some() {
        written.push(args.out.join(ROBUSTNESS_FILE));
    }
    let mut removed = Vec::new();
    if !args.no_plots {
        written.extend(figures(comparison_figures(&summary), &args.out)?);
        if let Some(c) = &curves {
            written.extend(figures(c.figures(), &args.out)?);
        }
    } else {
        // Figures of earlier results in DIR would not match the rows just summarised.
        let mut drawn = comparison_figures(&summary);
        if let Some(c) = &curves {
            drawn.extend(c.figures());
        }
        let stale: Vec<String> = drawn
            .iter()
            .flat_map(|f| [format!("{}.svg", f.stem), format!("{}.png", f.stem)])
            .collect();
        removed = OutDir::create(&args.out)?.remove_stale(&stale)?;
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
    if !removed.is_empty() {
        text.push_str(&format!(
            "removed the earlier {} (--no-plots: not of these results)\n",
            removed.join(", ")
        ));
    }
    print_out(&text);
    Ok(())
}

fn print_scenario(campaign: &Campaign, run: usize) -> Result<()> {
    print_out(&campaign.run_scenario_text(run).map_err(sim_err)?);
    Ok(())
}

/// Draws `figures` (the comparison figures, [`comparison_figures`], or the degradation
/// curves) into `dir`; returns the files written.
fn figures(figures: Vec<FigureData>, dir: &Path) -> Result<Vec<PathBuf>> {
    let out = OutDir::create(dir)?;
    let mut written = Vec::new();
    for figure in figures {
        let panels: Vec<Panel> = figure.panels.iter().map(panel).collect();
        let rendered = render_panels(&PanelsFigure {
            title: &figure.title,
            series_labels: &figure.series_labels,
            panels: &panels,
            error_bar_label: &figure.error_bar_label,
            reference_label: &figure.reference_label,
        })
        .with_context(|| format!("{}: cannot draw", out.join(figure.stem).display()))?;
        out.figure(figure.stem, &rendered)?;
        written.push(out.join(&format!("{}.png", figure.stem)));
        written.push(out.join(&format!("{}.svg", figure.stem)));
    }
    Ok(written)
}

/// The plot crate's panel for `p`.
fn panel(p: &PanelData) -> Panel {
    Panel {
        title: p.title.clone(),
        x_label: p.x_label.clone(),
        y_label: p.y_label.clone(),
        x_log: p.x_log,
        x_range: p.x_range,
        y_range: p.y_range,
        reference_x: p.reference_x,
        series: p
            .series
            .iter()
            .map(|s| Series {
                index: s.method,
                style: match s.kind {
                    SeriesKind::Lines => SeriesStyle::Lines,
                    SeriesKind::Steps => SeriesStyle::Steps,
                },
                points: s
                    .points
                    .iter()
                    .map(|q| SeriesPoint {
                        x: q.x,
                        y: q.y,
                        y_err: q.y_err,
                    })
                    .collect(),
            })
            .collect(),
    }
}
