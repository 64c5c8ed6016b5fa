//! `deconflict encounters`: run (or resume, or merge) an encounter campaign with a progress
//! bar and print its one-screen summary. The logic is in `deconflict_eval::run_encounters`.

use std::time::Instant;

use anyhow::Result;
use deconflict_eval::{merge_encounters, run_encounters, EncounterSpec, ENCOUNTERS_FILE};

use crate::cli::EncountersArgs;
use crate::{one_line, print_out, thread_pool};

fn sim_err(e: deconflict_sim::SimError) -> anyhow::Error {
    anyhow::anyhow!("{}", one_line(&e.to_string()))
}

/// Runs `deconflict encounters`.
pub fn encounters(args: &EncountersArgs) -> Result<()> {
    let started = Instant::now();
    let (summary, note) = if !args.merge.is_empty() {
        let summary = merge_encounters(&args.merge, &args.out).map_err(sim_err)?;
        let note = format!("merged {} directories", args.merge.len());
        (summary, note)
    } else {
        let Some(theorem) = args.theorem else {
            anyhow::bail!("give --theorem 1|2 (or --merge DIR...)");
        };
        let spec = EncounterSpec {
            theorem,
            speeds: args.speeds,
            count: args.count,
            dt: args.dt,
            epsilon: args.eps,
            seed: args.seed,
            dt_margin: args.dt_margin,
        };
        spec.validate().map_err(sim_err)?;
        let pool = thread_pool(args.threads.threads)?;
        let bar = crate::progress::Progress::new("blocks", 0);
        let progress = |done: u64, total: u64| bar.set(done, total);
        let outcome = pool
            .install(|| run_encounters(&spec, &args.out, args.shard, &progress))
            .map_err(sim_err)?;
        bar.finish();
        let note = format!(
            "{} blocks{}: {} skipped (already done), {} run now",
            outcome.planned,
            args.shard
                .map_or_else(String::new, |s| format!(" in shard {s}")),
            outcome.skipped,
            outcome.planned - outcome.skipped
        );
        (outcome.summary, note)
    };
    let mut text = summary.text();
    text.push_str(&format!(
        "{note} ({:.1} s)\nwrote {}\n",
        started.elapsed().as_secs_f64(),
        args.out.join(ENCOUNTERS_FILE).display()
    ));
    print_out(&text);
    Ok(())
}
