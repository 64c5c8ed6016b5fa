//! `deconflict bench`: runs `deconflict_eval::bench::run_report` and prints it as one table.

use anyhow::{Context, Result};
use deconflict_eval::bench::{report_stages, run_report_with, BenchReport};

use crate::cli::BenchArgs;
use crate::output::OutDir;
use crate::print_out;
use crate::progress::Progress;

pub fn bench(args: &BenchArgs) -> Result<()> {
    if !crate::progress::is_quiet() {
        eprintln!(
            "measuring{} (wall clock; build with --release) ...",
            if args.quick { " (quick)" } else { "" }
        );
    }
    let progress = Progress::new("measurements", report_stages(args.quick) as u64);
    let report = run_report_with(args.quick, &mut |what| {
        progress.message(what.to_string());
        progress.inc(1);
    })
    .map_err(|e| anyhow::anyhow!("{e}"))?;
    progress.finish();
    print_out(&table(&report));
    if let Some(path) = &args.json {
        let json = serde_json::to_string_pretty(&report).context("cannot encode the report")?;
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => std::path::Path::new("."),
        };
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .context("--json needs a file name")?;
        OutDir::create(dir)?.write(name, format!("{json}\n").as_bytes())?;
    }
    Ok(())
}

fn table(r: &BenchReport) -> String {
    let mut s = String::new();
    let pass = r.control.first().map_or("scalar", |c| c.cone_pass);
    s.push_str(&format!(
        "(a) control cost per vehicle, same neighbour lists (median pass; cone pass: {pass})\n"
    ));
    s.push_str(
        "    k    deconflict ns    ORCA (dodgy_2d) ns    ORCA / deconflict    in conflict    \
         e(psi) given ns    scalar pass ns\n",
    );
    for c in &r.control {
        s.push_str(&format!(
            "{:>5} {:>16.0} {:>21.0} {:>20.2} {:>13.0}% {:>18.0} {:>17.0}\n",
            c.k,
            c.deconflict_ns_per_vehicle,
            c.orca_ns_per_vehicle,
            c.orca_over_deconflict,
            100.0 * c.in_conflict_fraction,
            c.deconflict_prepared_ns_per_vehicle,
            c.deconflict_scalar_ns_per_vehicle
        ));
    }
    s.push_str("(b) full step, ~10 vehicles within the 10-unit sensing range\n");
    s.push_str("          n  threads   s/step    ns/vehicle   neighbours\n");
    for c in &r.step {
        s.push_str(&format!(
            "{:>11} {:>8} {:>8.4} {:>13.0} {:>12.2}\n",
            c.n,
            c.threads,
            c.seconds_per_step,
            c.seconds_per_step * 1e9 / c.n as f64,
            c.mean_neighbours
        ));
    }
    match r.bytes_per_vehicle {
        Some(b) => s.push_str(&format!(
            "(c) resident memory at n = {}: {b:.0} bytes per vehicle\n",
            r.memory_n
        )),
        None => s.push_str("(c) resident memory: not available on this system\n"),
    }
    s.push_str(&format!(
        "(d) all-to-all sensing (the paper's), one step: {:.4} s\n",
        r.all_to_all_2000_seconds_per_step
    ));
    s
}
