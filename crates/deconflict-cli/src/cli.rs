//! Command-line arguments (clap derive). Every number is checked here: NaN, ±∞ and values out
//! of range are rejected before any file is read or written.

use std::path::PathBuf;

use clap::builder::RangedU64ValueParser;
use clap::{ArgGroup, Args, Parser, Subcommand};
use deconflict_eval::Shard;

const ABOUT: &str = "Decentralized reactive collision avoidance for unicycle vehicles \
(Lalish, Morgansen & Tsukamaki, ACC 2008): simulate scenarios, inspect collision cones, \
reproduce the paper's figures.";

const AFTER_HELP: &str = "\
Examples:
  deconflict reproduce --out out/reproduce
      Re-run the paper's two simulations; writes fig5..fig9 (.svg, .png) and REPORT.md.
  deconflict run scenarios/paper_random.toml --out out/random
      Simulate a scenario file; writes trajectory.csv, metrics.json and figures.
      (policy = \"deconflict-live\" in the file flies the extension, docs/beyond-the-paper.md)
  deconflict run --initial states.csv --duration 30 --out out/mine
      Simulate from a snapshot (CSV: id,x,y,heading,speed[,u_desired]).
  deconflict bands states.csv
      Print each vehicle's conflicting headings for a snapshot, as CSV.
  deconflict bench --json out/bench.json
      Measure control cost beside ORCA, step cost up to 10^6 vehicles, memory per vehicle.

Units: lengths in the paper's units, time in s, angles in rad counter-clockwise from +x.
Run `deconflict help <COMMAND>` for a command's options, and `deconflict help scenario`,
`help campaign` or `help snapshot` for a file format.";

/// The `deconflict` command line.
#[derive(Debug, Parser)]
#[command(name = "deconflict", version, about = ABOUT, after_help = AFTER_HELP,
          disable_help_subcommand = true)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,

    /// No progress on stderr (otherwise: a bar on a terminal, else a line every 10 s)
    #[arg(long, global = true)]
    pub quiet: bool,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate a scenario file or a snapshot; write trajectory.csv, metrics.json and figures
    #[command(after_help = RUN_AFTER_HELP)]
    Run(RunArgs),
    /// Print every vehicle's conflicting headings (collision cones after union) for a snapshot
    #[command(after_help = BANDS_AFTER_HELP)]
    Bands(BandsArgs),
    /// Re-run the paper's simulations: Figs. 5-9 and REPORT.md (paper claim vs measured)
    #[command(after_help = REPRODUCE_AFTER_HELP)]
    Reproduce(ReproduceArgs),
    /// Measure: control cost beside ORCA, full step cost up to 10^6 vehicles, memory per vehicle
    #[command(after_help = BENCH_AFTER_HELP)]
    Bench(BenchArgs),
    /// Monte Carlo comparison: the paper's law, deconflict-live, ORCA, a CBF filter, heading bands, none
    #[command(after_help = COMPARE_AFTER_HELP)]
    Compare(CompareArgs),
    /// Random encounters at scale against Theorem 1 or 2: losses and the 95 % upper bound
    #[command(after_help = ENCOUNTERS_AFTER_HELP)]
    Encounters(EncountersArgs),
    /// Print a command's help, or a file format: scenario, campaign, snapshot
    Help(HelpArgs),
}

/// Arguments of `deconflict help`.
#[derive(Debug, Args)]
pub struct HelpArgs {
    /// A command (run, bands, reproduce, bench, compare, encounters) or a file format (scenario,
    /// campaign, snapshot)
    #[arg(value_name = "TOPIC")]
    pub topic: Option<String>,
}

const BENCH_AFTER_HELP: &str = "\
Prints one table: (a) per-vehicle control cost of the paper's law and of ORCA (dodgy_2d) on the
same seeded neighbour lists, k = 5, 10, 30; (b) one full step (neighbour search + control +
integration + metrics) at N = 10^3 ... 10^6 vehicles at ~10 within the 10-unit sensing range,
on 1 and 2 threads; (c) resident memory per vehicle at the largest N; (d) an all-to-all step at
N = 2000. Wall-clock numbers from this machine: build with --release. About a minute on 2 cores
(--quick: a few seconds, smaller sizes).";

/// `deconflict bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Also write the table as JSON to this file
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,

    /// Small sizes only (a smoke test of the benchmark itself)
    #[arg(long)]
    pub quick: bool,
}

const RUN_AFTER_HELP: &str = "\
Input is either a scenario file (TOML, `deconflict help scenario`) or --initial STATES.csv, a
snapshot with header id,x,y,heading,speed and an optional u_desired column (a constant desired
turn rate; without it a vehicle follows the straight line along its initial heading, eq. (43);
`deconflict help snapshot`).

Writes into DIR:
  trajectory.csv   t,id,x,y,heading,u,u_desired,gamma_plus,gamma_minus,in_conflict
                   (one row per vehicle per written instant; worlds of more than 512
                   vehicles with a sensing range list them in spatial order, not by id,
                   re-sorted as they fly, each time the fastest can have crossed R)
  metrics.json     min_separation, collisions, first_conflict_free_time, relapses,
                   per-vehicle metrics, steps, dt, duration, policy, n, ...
  trajectories.svg/.png, controls.svg/.png   (skipped for more than 200 vehicles; goals and
                   waypoints marked; --vehicles selects the control plot's vehicles)
  replay.html      the run animated in the browser, one self-contained file (no network);
                   at most 2001 frames and 10^6 vehicle-frames, each a multiple of
                   --record-every; skipped with --no-replay or above 10^5 vehicles
With --mcap FILE, also FILE: the run as MCAP, JSON messages with Foxglove's schemas, log time
= simulation time (crates/deconflict-cli/src/mcap_export.rs lists the topics; needs a build
with `--features mcap`).

All input is checked before DIR is created: a bad file gives a one-line `error: ...` naming the
file, line and field, and exit status 1 (a bad flag: 2). Vehicles starting closer than d_sep
get a warning and the run goes on.";

const BANDS_AFTER_HELP: &str = "\
Prints CSV on stdout, one row per vehicle:
  id,in_conflict,gamma_plus,gamma_minus,u,bands
`bands` lists the headings that would put the vehicle in conflict, as lo:hi pairs separated by
`;` (radians counter-clockwise from +x, lo in [0, 2pi), hi = lo + width, so hi may exceed 2pi);
empty when no heading conflicts. u is the turn rate the law commands (u_d = the u_desired
column, else 0: a path follower on its own line).";

const REPRODUCE_AFTER_HELP: &str = "\
Runs the paper's symmetric (Figs. 5-6) and random (Figs. 7-9) scenarios (embedded copies of
scenarios/paper_symmetric.toml and scenarios/paper_random.toml), 100 further seeds of the random
generator, and a Theorem 2 head-on check. Writes into DIR: fig5 ... fig9 (.svg and .png) and
REPORT.md, a table of every claim the paper makes about its simulations beside what this run
measured, with the tolerance used and pass/fail.";

/// Arguments of `deconflict run`.
#[derive(Debug, Args)]
#[command(group(ArgGroup::new("input").required(true).args(["scenario", "initial"])))]
pub struct RunArgs {
    /// Scenario file (TOML; `deconflict help scenario`)
    #[arg(value_name = "SCENARIO.toml")]
    pub scenario: Option<PathBuf>,

    /// Start from a snapshot instead of a scenario (CSV: id,x,y,heading,speed[,u_desired])
    #[arg(long, value_name = "STATES.csv", conflicts_with = "scenario")]
    pub initial: Option<PathBuf>,

    /// Output directory (created if missing; files of the same names are replaced)
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,

    /// Simulated time, s [default: the scenario's; 20 with --initial]
    #[arg(long, value_name = "SECONDS", value_parser = non_negative, allow_negative_numbers = true)]
    pub duration: Option<f64>,

    /// Time step, s [default: the scenario's; 0.01 with --initial]
    #[arg(long, value_name = "SECONDS", value_parser = positive, allow_negative_numbers = true)]
    pub dt: Option<f64>,

    #[command(flatten)]
    pub law: LawArgs,

    /// Avoidance method, every one `compare` flies: deconflict, deconflict-live,
    /// deconflict-asym (eq. (42)), orca, orca-margin, cbf, bands or none [default: the
    /// scenario's; deconflict with a snapshot]. A scenario's [options] table sets the
    /// method's options, its [live] table deconflict-live's (`deconflict help scenario`)
    #[arg(long, value_name = "NAME")]
    pub policy: Option<String>,

    /// Sensing range, units: vehicles react only to others closer than this [default: the
    /// scenario's, else everyone senses everyone]
    #[arg(long, value_name = "UNITS", value_parser = positive, allow_negative_numbers = true)]
    pub sensing_range: Option<f64>,

    #[command(flatten)]
    pub sensing: Box<SensingArgs>,

    #[command(flatten)]
    pub threads: ThreadArgs,

    /// Write every K-th instant to trajectory.csv (metrics use every instant)
    #[arg(long, value_name = "K", default_value_t = 1,
          value_parser = RangedU64ValueParser::<usize>::new().range(1..))]
    pub record_every: usize,

    /// Do not draw trajectories.svg/.png and controls.svg/.png
    #[arg(long)]
    pub no_plots: bool,

    /// Do not write replay.html (the animated replay; it changes no other file)
    #[arg(long)]
    pub no_replay: bool,

    /// Widen ε to at least 4 u_max Δt, so that Δt is within the discrete-time bound of
    /// Theorems 1-2 (docs/guarantees.md)
    #[arg(long)]
    pub dt_margin: bool,

    /// Run the guarantee monitor (docs/guarantees.md): metrics.json gains
    /// guarantee_time_fraction, trajectory.csv the columns theorem1,theorem2,conflicts
    #[arg(long)]
    pub monitor: bool,

    /// Draw only these vehicles in controls.svg/.png: ids and ranges, e.g. 0,3,5 or 0-9
    #[arg(long, value_name = "IDS")]
    pub vehicles: Option<crate::vehicle_select::VehicleSelection>,

    /// Run even when the output is estimated above the limit (10 GB: trajectory.csv at
    /// about 130 bytes per vehicle per written instant, MCAP at about 2600); otherwise such
    /// a run is refused before it starts, suggesting a --record-every
    #[arg(long)]
    pub allow_large_output: bool,

    /// Also write the run as MCAP for Foxglove / ROS 2 tools: poses (/tf, /poses), discs and
    /// headings (/scene), conflicting-heading bands (/bands, /bands/data); every
    /// --record-every-th instant (needs a build with `--features mcap`)
    #[arg(long, value_name = "FILE")]
    pub mcap: Option<PathBuf>,
}

/// Imperfect sensing as flags of `run`: the keys of a scenario's `[sensing]` table, each
/// overriding the scenario's (all off by default; `deconflict help scenario`). Values are
/// checked by the simulator, whose errors name the flag and the value.
#[derive(Debug, Args)]
pub struct SensingArgs {
    /// σ of the noise on each coordinate of a sensed neighbour's position, units
    #[arg(long, value_name = "UNITS", allow_negative_numbers = true)]
    pub position_noise: Option<f64>,

    /// σ of the noise on a sensed neighbour's heading, rad
    #[arg(long, value_name = "RAD", allow_negative_numbers = true)]
    pub heading_noise: Option<f64>,

    /// σ of the noise on a sensed neighbour's speed, units/s
    #[arg(long, value_name = "UNITS_PER_S", allow_negative_numbers = true)]
    pub speed_noise: Option<f64>,

    /// Latency: vehicles sense the others' states K steps old
    #[arg(long, value_name = "K", allow_negative_numbers = true)]
    pub latency_steps: Option<i64>,

    /// Probability that a neighbour is missing from a picture (per observer, neighbour and
    /// refresh)
    #[arg(long, value_name = "P", allow_negative_numbers = true)]
    pub dropout: Option<f64>,

    /// The sensed picture refreshes every P steps and is held in between
    #[arg(long, value_name = "P", allow_negative_numbers = true)]
    pub period_steps: Option<i64>,

    /// σ of the navigation error on each coordinate of a vehicle's own position, units
    #[arg(long, value_name = "UNITS", allow_negative_numbers = true)]
    pub own_position_noise: Option<f64>,

    /// σ of the navigation error on a vehicle's own heading, rad
    #[arg(long, value_name = "RAD", allow_negative_numbers = true)]
    pub own_heading_noise: Option<f64>,

    /// Correlation time of the navigation error, s (0: independent every step)
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub own_noise_correlation_time: Option<f64>,
}

impl SensingArgs {
    /// The flags as a `[sensing]` table (keys not given stay the scenario's).
    pub fn spec(&self) -> deconflict_sim::SensingSpec {
        deconflict_sim::SensingSpec {
            range: None,
            position_noise: self.position_noise,
            heading_noise: self.heading_noise,
            speed_noise: self.speed_noise,
            latency_steps: self.latency_steps,
            dropout: self.dropout,
            period_steps: self.period_steps,
            own_position_noise: self.own_position_noise,
            own_heading_noise: self.own_heading_noise,
            own_noise_correlation_time: self.own_noise_correlation_time,
        }
    }
}

/// The law's parameters as flags (run and bands).
#[derive(Debug, Args)]
pub struct LawArgs {
    /// d_sep: minimum allowed distance between vehicle centres, units [default: the
    /// scenario's [params]; 2 with a snapshot]
    #[arg(long, value_name = "UNITS", value_parser = positive, allow_negative_numbers = true)]
    pub dsep: Option<f64>,

    /// u_max: turn-rate limit, rad/s [default: the scenario's; 1 with a snapshot]
    #[arg(long, value_name = "RAD_PER_S", value_parser = non_negative, allow_negative_numbers = true)]
    pub umax: Option<f64>,

    /// epsilon: width of the control function's transition band, rad [default: the
    /// scenario's; 0.1 with a snapshot]
    #[arg(long, value_name = "RAD", value_parser = positive, allow_negative_numbers = true)]
    pub eps: Option<f64>,
}

/// `--threads`.
#[derive(Debug, Args)]
pub struct ThreadArgs {
    /// Worker threads for the parallel stepping [default: all cores]. Results do not depend
    /// on it
    #[arg(long, value_name = "N",
          value_parser = RangedU64ValueParser::<usize>::new().range(1..=1024))]
    pub threads: Option<usize>,
}

/// Arguments of `deconflict bands`.
#[derive(Debug, Args)]
pub struct BandsArgs {
    /// Snapshot (CSV: id,x,y,heading,speed[,u_desired])
    #[arg(value_name = "STATES.csv")]
    pub snapshot: PathBuf,

    /// d_sep: minimum allowed distance between vehicle centres, units
    #[arg(long, value_name = "UNITS", default_value_t = 2.0,
          value_parser = positive, allow_negative_numbers = true)]
    pub dsep: f64,

    /// u_max: turn-rate limit, rad/s
    #[arg(long, value_name = "RAD_PER_S", default_value_t = 1.0,
          value_parser = non_negative, allow_negative_numbers = true)]
    pub umax: f64,

    /// epsilon: width of the control function's transition band, rad
    #[arg(long, value_name = "RAD", default_value_t = 0.1,
          value_parser = positive, allow_negative_numbers = true)]
    pub eps: f64,

    /// Sensing range, units [default: everyone senses everyone]
    #[arg(long, value_name = "UNITS", value_parser = positive, allow_negative_numbers = true)]
    pub sensing_range: Option<f64>,

    /// Append the guarantee monitor's columns theorem1,theorem2,conflicts (docs/guarantees.md)
    #[arg(long)]
    pub monitor: bool,

    /// Control step for the monitor's discrete-time premise, s (without it: continuous time)
    #[arg(long, value_name = "SECONDS", value_parser = positive, allow_negative_numbers = true,
          requires = "monitor")]
    pub dt: Option<f64>,
}

/// Arguments of `deconflict reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Output directory (created if missing)
    #[arg(long, value_name = "DIR", default_value = "out/reproduce")]
    pub out: PathBuf,

    #[command(flatten)]
    pub threads: ThreadArgs,
}

fn number(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{s} is not a finite number"))
    }
}

/// A finite number > 0.
fn positive(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("{v} must be > 0"))
    }
}

/// A finite number ≥ 0.
fn non_negative(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("{v} must be >= 0"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn the_command_line_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn numbers_must_be_finite_and_in_range() {
        assert_eq!(positive("0.5"), Ok(0.5));
        assert!(positive("0").is_err());
        assert!(positive("nan").is_err());
        assert!(positive("inf").is_err());
        assert!(non_negative("-1").is_err());
        assert_eq!(non_negative("0"), Ok(0.0));
        assert!(number("x").is_err());
    }
}

/// Details for `deconflict compare --help`.
pub const COMPARE_AFTER_HELP: &str = "\
Runs every (method, family, n, seed) of a campaign (TOML; `deconflict help campaign`) on all
cores and writes into DIR:
  results.csv    one row per finished run, in run order, byte-deterministic
  timings.csv    wall-clock seconds per run and ns per control call (machine-dependent)
  timings.md     median ns per control call by n and method (machine-dependent)
  summary.md     per method x family: failures, Wilson 95% interval of the collision rate,
                 medians and tails of min separation, time to conflict-free, extra path,
                 effort, chattering; stalled (deadlock/livelock) runs; CBF solver failures
  min_separation, collisions_vs_n, extra_path_vs_n, chattering_vs_n (.svg, .png)
  campaign.toml, shard.txt   what DIR holds (checked when resuming)

Interrupted? Run the same command again: finished runs are skipped.
Several machines: `--shard 1/2` on one, `--shard 2/2` on the other (each into its own DIR),
then `deconflict compare --merge DIR1 DIR2 --out DIR` (rows sorted by run: the same bytes as
an unsharded campaign).";

/// Arguments of `deconflict compare`.
#[derive(Debug, Args)]
#[command(group(ArgGroup::new("campaign").required(true).args(["config", "preset", "merge"])))]
pub struct CompareArgs {
    /// Campaign file (TOML)
    #[arg(value_name = "CONFIG.toml")]
    pub config: Option<PathBuf>,

    /// A built-in campaign: `smoke` (about 3 s in release on 2 cores) or `full` (the
    /// published comparison, ~5 min)
    #[arg(long, value_name = "NAME", value_parser = ["smoke", "full"], conflicts_with = "config")]
    pub preset: Option<String>,

    /// Merge the results of these campaign directories (e.g. shards) into --out
    #[arg(long, value_name = "DIR", num_args = 1.., conflicts_with_all = ["config", "preset", "shard"])]
    pub merge: Vec<PathBuf>,

    /// Output directory (created if missing; an existing one is resumed)
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,

    /// Run only shard i of n: the runs whose index is i-1 modulo n
    #[arg(long, value_name = "i/n")]
    pub shard: Option<Shard>,

    /// Print the scenario file of run RUN (as `deconflict run` reads it) and exit
    #[arg(long, value_name = "RUN")]
    pub print_scenario: Option<usize>,

    /// Fly run RUN alone and write its animated replay to DIR/replay-RUN.html, then exit
    #[arg(long, value_name = "RUN", conflicts_with_all = ["print_scenario", "merge"])]
    pub replay: Option<usize>,

    /// Do not draw the figures
    #[arg(long)]
    pub no_plots: bool,

    #[command(flatten)]
    pub threads: ThreadArgs,
}

/// Details for `deconflict encounters --help`.
pub const ENCOUNTERS_AFTER_HELP: &str = "\
Draws N random encounters that satisfy a theorem's premise and flies each with the paper's law
(the paper's parameters, each vehicle following a straight path, eq. (43)) until it is
resolved (every pair conflict-free and separating) or a time bound, checking separation
between samples too. Theorem 2: two vehicles at least d_min (eq. (40)) apart, every bearing
and heading, drawn in conflict. Theorem 1: 2-5 vehicles from a conflict-free start whose paths
cross. Writes into DIR (docs/guarantees.md):
  encounters.json   count, losses, loss_rate_upper_95 (exact one-sided 95% Clopper-Pearson),
                    losses while the guarantee monitor said the premises held, closest approach
  blocks.csv        one row per block of 1000 encounters, in block order
  losses.csv        one row per loss of separation
  config.json, shard.txt   what DIR holds (checked when resuming)

Deterministic: the same options give the same bytes for any --threads. Interrupted? Run the
same command again: finished blocks are skipped. Several machines (or a Slurm array,
scripts/slurm/): `--shard i/n` into one DIR each, then `deconflict encounters --merge DIR...
--out DIR` (the same bytes as an unsharded run).";

/// Arguments of `deconflict encounters`.
#[derive(Debug, Args)]
pub struct EncountersArgs {
    /// Which theorem's premise the encounters satisfy: 1 or 2
    #[arg(long, value_name = "1|2", required_unless_present = "merge")]
    pub theorem: Option<deconflict_eval::Theorem>,

    /// Number of encounters
    #[arg(long, value_name = "N", default_value_t = 1000,
          value_parser = RangedU64ValueParser::<u64>::new().range(1..=1_000_000_000_000))]
    pub count: u64,

    /// Output directory (created if missing; an existing one is resumed)
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,

    /// Control and integration step, s (the paper's figures: 0.01)
    #[arg(long, value_name = "SECONDS", default_value_t = 0.01, value_parser = positive,
          allow_negative_numbers = true)]
    pub dt: f64,

    /// ε of eq. (27), rad
    #[arg(long, value_name = "RAD", default_value_t = 0.1, value_parser = positive,
          allow_negative_numbers = true)]
    pub eps: f64,

    /// Speeds: equal (v = 1, the theorems' assumption) or unequal (0.5-2, a separate class)
    #[arg(long, value_name = "equal|unequal", default_value = "equal")]
    pub speeds: deconflict_eval::Speeds,

    /// Widen ε to at least 4 u_max Δt (the discrete-time bound, docs/guarantees.md)
    #[arg(long)]
    pub dt_margin: bool,

    /// Seed of the draws
    #[arg(long, value_name = "SEED", default_value_t = 1)]
    pub seed: u64,

    /// Run only shard i of n: the blocks of 1000 encounters whose index is i-1 modulo n
    #[arg(long, value_name = "i/n", conflicts_with = "merge")]
    pub shard: Option<Shard>,

    /// Merge these encounter directories (e.g. shards) into --out
    #[arg(long, value_name = "DIR", num_args = 1..)]
    pub merge: Vec<PathBuf>,

    #[command(flatten)]
    pub threads: ThreadArgs,
}
