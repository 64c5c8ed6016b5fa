//! `deconflict reproduce`: the paper's two simulations, Figs. 5–9 and REPORT.md.

use std::fmt::Write as _;
use std::time::Instant;

use anyhow::Result;
use deconflict_eval::{
    paper_claims, report_markdown, seed_sweep_with, sweep_collision_note, Claim, PaperRuns,
    RunEvidence, SeedRun,
};
use deconflict_sim::{world_bands, Recording, Registry, Scenario, SimError, World};

use crate::cli::ReproduceArgs;
use crate::output::OutDir;
use crate::progress::Progress;
use crate::{figures, one_line, print_out, thread_pool};

/// Embedded so that `reproduce` works from any directory.
const SYMMETRIC: &str = include_str!("../../../scenarios/paper_symmetric.toml");
const RANDOM: &str = include_str!("../../../scenarios/paper_random.toml");
const HEAD_ON: &str = include_str!("../../../scenarios/head_on.toml");

/// Fig. 9 shows the "cyan vehicle": palette index 2.
const CYAN: usize = 2;
/// Further seeds of the random generator for claim (f).
const OTHER_SEEDS: usize = 100;

/// Runs `deconflict reproduce`.
pub fn reproduce(args: &ReproduceArgs) -> Result<()> {
    let command = command_line();
    let mut paper = load_embedded()?;
    let seeds: Vec<u64> = (0..)
        .filter(|&s| s != paper.random.seed)
        .take(OTHER_SEEDS)
        .collect();
    let pool = thread_pool(args.threads.threads)?;
    let out = OutDir::create(&args.out)?;

    let started = Instant::now();
    let sim = simulate(&pool, &mut paper, &seeds)?;
    write_figures(&out, &paper, &sim)?;
    let claims = write_report(&out, &command, &paper, &sim, &seeds)?;
    let total = started.elapsed().as_secs_f64();
    print_out(&outcome_text(
        &out,
        &claims,
        &sim,
        total,
        pool.current_num_threads(),
    ));
    Ok(())
}

/// The embedded scenarios and their worlds (flown by [`simulate`]).
struct Paper {
    symmetric: Scenario,
    random: Scenario,
    w_sym: World,
    w_rand: World,
    w_head: World,
}

/// What [`simulate`] recorded.
struct Simulated {
    rec_sym: Recording,
    rec_rand: Recording,
    /// The cyan vehicle's conflict bands at every instant of the random run.
    bands: Vec<Vec<(f64, f64)>>,
    sweep: Vec<SeedRun>,
    /// Wall-clock seconds of the simulations.
    seconds: f64,
    /// Integration steps of all runs.
    steps: usize,
}

/// Parses the embedded scenarios and builds their worlds.
fn load_embedded() -> Result<Paper> {
    let symmetric = parse(SYMMETRIC, "paper_symmetric")?;
    let random = parse(RANDOM, "paper_random")?;
    let head_on = parse(HEAD_ON, "head_on")?;
    Ok(Paper {
        w_sym: world(&symmetric)?,
        w_rand: world(&random)?,
        w_head: world(&head_on)?,
        symmetric,
        random,
    })
}

/// Flies the three runs (recording two, and the cyan vehicle's bands) and the seed sweep.
fn simulate(pool: &rayon::ThreadPool, paper: &mut Paper, seeds: &[u64]) -> Result<Simulated> {
    let started = Instant::now();
    let Paper {
        random,
        w_sym,
        w_rand,
        w_head,
        ..
    } = paper;
    // Progress in runs: the three paper runs and the seeds.
    let progress = Progress::new("runs", 3 + seeds.len() as u64);
    let (rec_sym, rec_rand, bands, sweep) = pool
        .install(|| -> Result<_, SimError> {
            let mut rec_sym = Recording::new(w_sym, 1);
            w_sym.run(|w| {
                rec_sym.observe(w);
                Ok(())
            })?;
            progress.inc(1);
            let mut rec_rand = Recording::new(w_rand, 1);
            let mut bands = Vec::new();
            w_rand.run(|w| {
                rec_rand.observe(w);
                bands.push(world_bands(w, CYAN)?.bands);
                Ok(())
            })?;
            progress.inc(1);
            w_head.run(|_| Ok(()))?;
            progress.inc(1);
            let sweep = seed_sweep_with(random, seeds, &|| progress.inc(1))?;
            Ok((rec_sym, rec_rand, bands, sweep))
        })
        .map_err(|e| anyhow::anyhow!("simulation failed: {}", one_line(&e.to_string())))?;
    progress.finish();
    let seconds = started.elapsed().as_secs_f64();
    let steps = w_sym.total_steps()
        + w_rand.total_steps()
        + w_head.total_steps()
        + sweep.len() * w_rand.total_steps();
    Ok(Simulated {
        rec_sym,
        rec_rand,
        bands,
        sweep,
        seconds,
        steps,
    })
}

/// Writes Figs. 5–9.
fn write_figures(out: &OutDir, paper: &Paper, sim: &Simulated) -> Result<()> {
    let params = paper.symmetric.settings.params;
    let radius = params.d_sep / 2.0;
    let tracks_sym = figures::tracks(&paper.w_sym, &sim.rec_sym);
    let tracks_rand = figures::tracks(&paper.w_rand, &sim.rec_rand);
    figures::trajectories(
        out,
        "fig5",
        "Fig. 5: symmetric 6-vehicle collision avoidance",
        &tracks_sym,
        radius,
    )?;
    figures::controls(
        out,
        "fig6",
        "Fig. 6: control input u and desired control u_d (symmetric)",
        &tracks_sym,
        params.u_max,
    )?;
    figures::trajectories(
        out,
        "fig7",
        "Fig. 7: random 6-vehicle collision avoidance",
        &tracks_rand,
        radius,
    )?;
    figures::controls(
        out,
        "fig8",
        "Fig. 8: control input u and desired control u_d (random)",
        &tracks_rand,
        params.u_max,
    )?;
    figures::bands(
        out,
        "fig9",
        &format!(
            "Fig. 9: collision cones seen by the cyan vehicle ({})",
            tracks_rand[CYAN].label
        ),
        &sim.rec_rand.t,
        &sim.rec_rand.vehicles[CYAN].heading,
        &sim.bands,
    )?;
    Ok(())
}

/// Checks the paper's claims against the runs and writes REPORT.md; returns the claims.
fn write_report(
    out: &OutDir,
    command: &str,
    paper: &Paper,
    sim: &Simulated,
    seeds: &[u64],
) -> Result<Vec<Claim>> {
    let params = paper.symmetric.settings.params;
    let head_start: Vec<_> = paper
        .w_head
        .vehicles()
        .iter()
        .map(|v| v.start.position)
        .collect();
    let runs = PaperRuns {
        params,
        speed: paper.w_sym.vehicles()[0].start.speed,
        symmetric: RunEvidence {
            recording: &sim.rec_sym,
            metrics: paper.w_sym.metrics(),
        },
        random: RunEvidence {
            recording: &sim.rec_rand,
            metrics: paper.w_rand.metrics(),
        },
        random_seed: paper.random.seed,
        cyan: CYAN,
        seeds: &sim.sweep,
        head_on: RunEvidence {
            recording: &Recording::default(),
            metrics: paper.w_head.metrics(),
        },
        head_on_separation: (head_start[1] - head_start[0]).length(),
    };
    let claims = paper_claims(&runs);
    let mut notes = notes(&paper.symmetric, &paper.random, seeds, &paper.w_sym);
    let d_min =
        deconflict::bounds::theorem2_min_separation(runs.speed, params.u_max, params.d_sep)?;
    notes.extend(sweep_collision_note(&sim.sweep, d_min));
    let report = report_markdown(command, &claims, &notes);
    out.write("REPORT.md", report.as_bytes())?;
    Ok(claims)
}

/// What `reproduce` prints: the claims' verdicts, the files written and the timings.
fn outcome_text(
    out: &OutDir,
    claims: &[Claim],
    sim: &Simulated,
    total: f64,
    threads: usize,
) -> String {
    let passed = claims.iter().filter(|c| c.pass).count();
    let mut text = String::new();
    let _ = writeln!(
        text,
        "reproduce: {passed} of {} paper claims pass (details in {})",
        claims.len(),
        out.join("REPORT.md").display()
    );
    for c in claims {
        let _ = writeln!(
            text,
            "  ({}) {:4}  {}  [tolerance: {}]",
            c.id,
            if c.pass { "pass" } else { "FAIL" },
            c.measured,
            c.tolerance
        );
    }
    let _ = writeln!(
        text,
        "  wrote {}: fig5 ... fig9 (.svg, .png), REPORT.md",
        out.path().display()
    );
    let _ = writeln!(
        text,
        "  simulated {} runs ({} steps) in {:.2} s ({:.0} steps/s, {threads} threads); {total:.2} s in all",
        3 + sim.sweep.len(),
        sim.steps,
        sim.seconds,
        sim.steps as f64 / sim.seconds.max(1e-9),
    );
    text
}

fn parse(text: &str, name: &str) -> Result<Scenario> {
    Scenario::parse(text, name, &Registry::laws())
        .map_err(|e| anyhow::anyhow!("embedded scenario {name}: {}", one_line(&e.to_string())))
}

fn world(s: &Scenario) -> Result<World> {
    s.world()
        .map_err(|e| anyhow::anyhow!("embedded scenario {}: {}", s.name, one_line(&e.to_string())))
}

/// The command as typed (program name normalised to `deconflict`, without `--quiet`, which
/// changes no output), and the same through cargo from a source checkout.
fn command_line() -> String {
    let mut words = vec!["deconflict".to_string()];
    words.extend(
        std::env::args()
            .skip(1)
            .filter(|a| a != "--quiet")
            .map(|a| {
                if !a.is_empty()
                    && a.chars()
                        .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+".contains(c))
                {
                    a
                } else {
                    format!("'{}'", a.replace('\'', r"'\''"))
                }
            }),
    );
    let args = words[1..].join(" ");
    format!(
        "{}\n# or, from a source checkout:\ncargo run --release -p deconflict-cli -- {args}",
        words.join(" ")
    )
}

fn notes(symmetric: &Scenario, random: &Scenario, seeds: &[u64], w_sym: &World) -> Vec<String> {
    let p = symmetric.settings.params;
    let s = &symmetric.settings;
    let range = match (seeds.first(), seeds.last()) {
        (Some(a), Some(b)) => format!("{a}–{b} except {}", random.seed),
        _ => "none".into(),
    };
    vec![
        format!(
            "Runs: embedded copies of `scenarios/paper_symmetric.toml` and \
             `scenarios/paper_random.toml` (seed {}), {} s at dt = {} s; the paper's parameters \
             v = {}, d_sep = {}, u_max = {} rad/s, ε = {} rad, path following eq. (43) with \
             k1 = 1, k2 = 5. Figures: `fig5` … `fig9` (`.svg`, `.png`) beside this file.",
            random.seed,
            s.duration,
            s.dt,
            w_sym.vehicles()[0].start.speed,
            p.d_sep,
            p.u_max,
            p.epsilon
        ),
        "Conflict (Definition 2) and collision (Definition 1) are evaluated over all pairs at \
         every instant t = 0, dt, …, T; \"conflict-free\" means no pair in conflict or \
         collision, and a relapse is an instant after the first conflict-free one with a \
         conflict or collision."
            .into(),
        "(d): in our runs the vehicles leave the symmetric conflict turning left (u = +u_max; \
         ties go left, see the core crate's union docs), hold u ≈ 0 while γ⁺ ≈ ε/2, and the \
         receding cones then release them toward u_d = −u_max; the paper's \"rise\" is read \
         as |u| growing. The threshold 0.1 rad/s lies well above |u| in the quasi-steady phase \
         and well below the released value (see `fig6`)."
            .into(),
        format!(
            "(f): the other seeds are {range}, drawn by the same `random_conflicted` generator \
             (every pair initially in conflict); a run that is never conflict-free counts as \
             infinitely slow for the median."
        ),
        "(g): \"constrained\" means min(γ⁺, γ⁻) < ε, i.e. the control function is blending or \
         saturated because a cone edge is near; instants where the vehicle is far from every \
         cone (it flies u_d) say nothing about the quasi-steady state."
            .into(),
        "(h): the head-on check is an embedded copy of `scenarios/head_on.toml`.".into(),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_scenarios_parse() {
        for (text, name) in [
            (SYMMETRIC, "paper_symmetric"),
            (RANDOM, "paper_random"),
            (HEAD_ON, "head_on"),
        ] {
            world(&parse(text, name).unwrap()).unwrap();
        }
    }
}
