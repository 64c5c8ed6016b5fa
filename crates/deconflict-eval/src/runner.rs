//! The campaign runner: every (method, family, n, seed) of a [`Campaign`] (which `campaign`
//! defines) is one simulation, run on all cores (one run per worker, each run
//! single-threaded inside), with one row per finished run appended to `DIR/results.csv`.
//!
//! ```text
//! DIR/campaign.toml   the campaign text (a resumed or merged campaign must match it)
//! DIR/shard.txt       "all" or "i/n"
//! DIR/results.csv     one row per run, in run order, byte-deterministic (no timings)
//! DIR/timings.csv     wall-clock seconds per run and ns per control call (not deterministic)
//! DIR/summary.md      tables per method × family (see crate::summary)
//! DIR/timings.md      median ns per control call by n and method (not deterministic)
//! ```
//! * **Deterministic rows.** Runs are handed to the workers in run order and a finished run
//!   waits until every earlier run of the invocation is written, so results.csv is always a
//!   prefix of the run order (restricted to the shard) — the same bytes on any machine and
//!   thread count. Each row is written whole and flushed.
//! * **Resume.** Runs whose index is already in results.csv are skipped; an interrupted
//!   campaign continues where it stopped (a half-written last line is dropped first).
//! * **Shards.** `i/n` takes the runs with index ≡ i − 1 (mod n). [`merge_dirs`] unites shard
//!   directories into results sorted by run, identical to an unsharded campaign's file.
//!
//! Pair metrics count the pairs with at least one cooperative vehicle: two non-cooperative
//! vehicles that collide do so whatever the method, so their collisions are not charged to it.
//! Per-vehicle means are over cooperative vehicles.
//!
//! **Stalled** (deadlock or livelock), per cooperative vehicle at the end of a run:
//! ```text
//! stalled  ⇔  the task has a progress measure (goal seeking, path following)
//!             ∧ it is not completed (goal not reached)
//!             ∧ progress(T) − progress(T − W) < P,      W = 20 s, P = 1 unit
//! ```
//! with progress the desired controller's measure: distance closed toward the goal, or
//! distance made good along the path; T − W is the instant round(W/Δt) steps before the end
//! (the start, for runs shorter than W).

use std::collections::{BTreeMap, BTreeSet};
use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::campaign::{Campaign, RunSpec};
use deconflict_sim::{
    closest_approach_within_step, write_whole, DesiredController, DirLock, Metrics, SimError,
    VehicleMetrics, World,
};

use crate::results::ResultRow;

/// W of the stall test, s (module docs).
pub const STALL_WINDOW: f64 = 20.0;

/// P of the stall test, units (module docs).
pub const STALL_PROGRESS: f64 = 1.0;

/// File names inside a campaign directory.
pub const RESULTS_FILE: &str = "results.csv";
/// See [`RESULTS_FILE`].
pub const TIMINGS_FILE: &str = "timings.csv";
/// See [`RESULTS_FILE`].
pub const CAMPAIGN_FILE: &str = "campaign.toml";
/// See [`RESULTS_FILE`].
pub const SHARD_FILE: &str = "shard.txt";
/// See [`RESULTS_FILE`].
pub const SUMMARY_FILE: &str = "summary.md";
/// See [`RESULTS_FILE`].
pub const TIMINGS_SUMMARY_FILE: &str = "timings.md";

/// One row of timings.csv: the wall-clock cost of a run on the machine that ran it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TimingRow {
    /// Run index.
    pub run: usize,
    /// Method name.
    pub method: String,
    /// Family name.
    pub family: String,
    /// Vehicle count.
    pub n: usize,
    /// Seed.
    pub seed: u64,
    /// Control calls: vehicles × instants.
    pub control_calls: u64,
    /// Wall-clock seconds (world construction and run, incl. sensing, integration, metrics).
    pub seconds: f64,
    /// seconds / control_calls, ns.
    pub ns_per_control_call: f64,
}

/// `i/n`: this machine runs the runs with index ≡ i − 1 (mod n).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 1-based shard number, 1 ≤ index ≤ count.
    pub index: usize,
    /// Number of shards, ≥ 1.
    pub count: usize,
}

impl Shard {
    /// `true` when run `index` belongs to this shard.
    pub fn owns(&self, run: usize) -> bool {
        run % self.count == self.index - 1
    }
}

impl core::fmt::Display for Shard {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl core::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("{s:?} is not a shard i/n with 1 <= i <= n");
        let (i, n) = s.trim().split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

/// What the runner reports while it works.
#[derive(Clone, Copy, Debug)]
pub enum Progress<'a> {
    /// Before the first run: runs in the shard and how many of them are already done.
    Planned {
        /// Runs in this shard.
        total: usize,
        /// Already in results.csv.
        done: usize,
    },
    /// A run finished and its row was handed to the writer.
    Finished {
        /// Which run.
        run: &'a RunSpec,
        /// Method name.
        method: &'a str,
        /// Family name.
        family: &'a str,
        /// Wall-clock seconds.
        seconds: f64,
    },
}

/// One finished run with its wall-clock cost.
#[derive(Clone, Debug)]
pub struct RunOutput {
    /// The deterministic results.
    pub row: ResultRow,
    /// Wall-clock seconds of the simulation (world construction and run).
    pub seconds: f64,
    /// Control calls: vehicles × instants.
    pub control_calls: u64,
}

/// What [`run_campaign`] did.
#[derive(Clone, Debug)]
pub struct CampaignOutcome {
    /// Runs in the shard.
    pub planned: usize,
    /// Skipped because already in results.csv.
    pub skipped: usize,
    /// Run now.
    pub ran: usize,
    /// Every row now in results.csv, in run order.
    pub rows: Vec<ResultRow>,
}

/// Pair and conflict bookkeeping beside the world's metrics (see the module docs).
struct Tracker {
    cooperative: Vec<bool>,
    mixed: bool,
    goals: bool,
    min_separation: Option<f64>,
    min_separation_time: Option<f64>,
    colliding_pairs: usize,
    entries_after_free: usize,
    pairs: BTreeSet<(usize, usize)>,
    inside: BTreeSet<(usize, usize)>,
    inside_next: BTreeSet<(usize, usize)>,
    /// Pairs inside their separation only between the last two instants.
    dipped: BTreeSet<(usize, usize)>,
    events: usize,
    time_inside: f64,
    first_free: Option<f64>,
    relapses: usize,
    extra_at_goal: Vec<Option<f64>>,
    window_start: usize,
    progress_then: Vec<Option<f64>>,
}

impl Tracker {
    fn new(world: &World, goals: bool) -> Self {
        let cooperative: Vec<bool> = world.vehicles().iter().map(|v| v.cooperative).collect();
        let n = cooperative.len();
        Tracker {
            mixed: cooperative.iter().any(|c| !c),
            cooperative,
            goals,
            min_separation: None,
            min_separation_time: None,
            colliding_pairs: 0,
            entries_after_free: 0,
            pairs: BTreeSet::new(),
            inside: BTreeSet::new(),
            inside_next: BTreeSet::new(),
            dipped: BTreeSet::new(),
            events: 0,
            time_inside: 0.0,
            first_free: None,
            relapses: 0,
            extra_at_goal: vec![None; n],
            window_start: world
                .total_steps()
                .saturating_sub((STALL_WINDOW / world.settings().dt).round() as usize),
            progress_then: vec![None; n],
        }
    }

    fn observe(&mut self, w: &World) {
        let (states, steps, vehicles) = (w.states(), w.steps(), w.vehicles());
        let t = w.time();
        let flown = w.step_index() < w.total_steps();
        let colliding_pairs;
        if self.mixed {
            // Pairs with a cooperative member, O(n²): mixed families are small.
            self.inside_next.clear();
            for i in 0..states.len() {
                for j in i + 1..states.len() {
                    if !(self.cooperative[i] || self.cooperative[j]) {
                        continue;
                    }
                    let d = (states[j].position - states[i].position).length();
                    if self.min_separation.is_none_or(|m| d < m) {
                        self.min_separation = Some(d);
                        self.min_separation_time = Some(t);
                    }
                    if d < vehicles[i].radius + vehicles[j].radius {
                        self.inside_next.insert((i, j));
                    }
                }
            }
            for p in &self.inside_next {
                if !self.inside.contains(p) {
                    self.events += 1;
                }
                self.pairs.insert(*p);
            }
            // Entries between the last two instants (as the world's metrics count them).
            for p in &self.dipped {
                if !self.inside_next.contains(p) {
                    self.events += 1;
                    self.pairs.insert(*p);
                }
            }
            self.dipped.clear();
            if flown {
                self.sweep_step(w);
            }
            core::mem::swap(&mut self.inside, &mut self.inside_next);
            if flown {
                self.time_inside += self.inside.len() as f64 * w.settings().dt;
            }
            colliding_pairs = self.inside.len();
        } else {
            colliding_pairs = steps.iter().map(|s| s.collisions_above as usize).sum();
        }
        let colliding = colliding_pairs > 0;
        if self.first_free.is_some() && colliding_pairs > self.colliding_pairs {
            self.entries_after_free += 1;
        }
        self.colliding_pairs = colliding_pairs;
        let conflicted = steps
            .iter()
            .zip(&self.cooperative)
            .any(|(s, &c)| c && s.conflicted);
        if !conflicted && !colliding {
            self.first_free.get_or_insert(t);
        } else if self.first_free.is_some() {
            self.relapses += 1;
        }
        if w.step_index() == self.window_start {
            for (i, v) in vehicles.iter().enumerate() {
                self.progress_then[i] = v.desired.progress(&v.start, &states[i]);
            }
        }
        if self.goals {
            for (i, v) in vehicles.iter().enumerate() {
                if self.extra_at_goal[i].is_none() && v.desired.completed_at().is_some() {
                    let progress = v.desired.progress(&v.start, &states[i]).unwrap_or(0.0);
                    self.extra_at_goal[i] = Some(states[i].speed * t - progress);
                }
            }
        }
    }
}

impl Tracker {
    /// The continuous-time part of the coming step for the pairs with a cooperative member
    /// (mixed runs; the world's metrics do the same for the others): closest approaches
    /// inside the step and passes inside the separation between the instants
    /// ([`closest_approach_within_step`]), skipping pairs too far apart to matter.
    fn sweep_step(&mut self, w: &World) {
        let (states, steps, vehicles) = (w.states(), w.steps(), w.vehicles());
        let (t, dt) = (w.time(), w.settings().dt);
        let so_far = self.min_separation.unwrap_or(f64::INFINITY);
        let mut best: Option<(f64, f64)> = None;
        for i in 0..states.len() {
            for j in i + 1..states.len() {
                if !(self.cooperative[i] || self.cooperative[j]) {
                    continue;
                }
                let d_sep = vehicles[i].radius + vehicles[j].radius;
                let (a, b) = (&states[i], &states[j]);
                let d = (b.position - a.position).length();
                let limit = if d < d_sep { so_far } else { d_sep.max(so_far) };
                if d - (a.speed + b.speed) * dt >= limit {
                    continue;
                }
                let hit =
                    closest_approach_within_step(a, steps[i].command.u, b, steps[j].command.u, dt);
                if let Some(h) = hit {
                    if best.is_none_or(|b| h.distance < b.0) {
                        best = Some((h.distance, h.offset));
                    }
                    if h.distance < d_sep && d >= d_sep {
                        self.dipped.insert((i, j));
                    }
                }
            }
        }
        if let Some((distance, offset)) = best {
            if distance < so_far {
                self.min_separation = Some(distance);
                self.min_separation_time = Some(t + offset);
            }
        }
    }
}

fn mean(values: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, count) = values.fold((0.0, 0usize), |(s, c), v| (s + v, c + 1));
    (count > 0).then(|| sum / count as f64)
}

/// Runs one (method, family, n, seed) and measures it.
pub fn run_one(campaign: &Campaign, spec: &RunSpec) -> Result<RunOutput, SimError> {
    let family = &campaign.families[spec.family];
    let method = &campaign.methods[spec.method];
    let scenario = campaign.scenario(spec.family, spec.n, spec.seed)?;
    let start = Instant::now();
    let (policy, cbf) = method.build();
    let mut world = World::with_policy(scenario.settings, scenario.vehicles()?, policy)?
        .with_sensor(scenario.sensing, scenario.seed)?;
    let goals = family.kind.has_goals();
    let mut tracker = Tracker::new(&world, goals);
    world.run(|w| {
        tracker.observe(w);
        Ok(())
    })?;
    let seconds = start.elapsed().as_secs_f64();
    let m = world.metrics();
    let coop: Vec<_> = m
        .vehicles()
        .iter()
        .zip(&tracker.cooperative)
        .enumerate()
        .filter(|(_, (_, &c))| c)
        .map(|(i, (v, _))| (i, v))
        .collect();
    let (collision_pairs, collision_events, time_in_collision, min_sep) = pair_metrics(&tracker, m);
    let reached: Vec<f64> = coop.iter().filter_map(|(_, v)| v.time_to_goal).collect();
    let stalled = stalled_count(&world, &tracker, &coop);
    let n = world.vehicles().len();
    let row = ResultRow {
        run: spec.index,
        method: method.name.clone(),
        family: family.name.clone(),
        n: spec.n,
        seed: spec.seed,
        cooperative: coop.len(),
        duration: scenario.settings.duration,
        steps: world.total_steps(),
        collision_pairs,
        collision_events,
        time_in_collision,
        min_separation: min_sep.map(|m| m.0),
        min_separation_time: min_sep.map(|m| m.1),
        time_conflict_free: tracker.first_free,
        relapses: tracker.relapses,
        entries_after_free: tracker.entries_after_free,
        goal_vehicles: if goals { coop.len() } else { 0 },
        goals_reached: if goals { reached.len() } else { 0 },
        time_to_goal_mean: if goals {
            mean(reached.iter().copied())
        } else {
            None
        },
        extra_path_mean: mean(
            coop.iter()
                .filter_map(|&(i, v)| tracker.extra_at_goal[i].or(v.extra_path_length)),
        ),
        cross_track_mean: mean(coop.iter().filter_map(|(_, v)| v.mean_cross_track)),
        effort_mean: mean(coop.iter().map(|(_, v)| v.control_effort)).unwrap_or(0.0),
        chattering_mean: mean(coop.iter().map(|(_, v)| v.sign_changes_per_second)).unwrap_or(0.0),
        deviation_mean: mean(coop.iter().map(|(_, v)| v.deviation)).unwrap_or(0.0),
        stalled,
        solver_failures: cbf.map(|c| c.failures()),
    };
    Ok(RunOutput {
        row,
        seconds,
        control_calls: (n * (world.total_steps() + 1)) as u64,
    })
}

/// The pair metrics of a finished run, over the pairs with a cooperative member (module
/// docs): colliding pairs, collision events, pair-seconds in collision and the closest
/// approach (distance, time). From the tracker in mixed runs, else from the world's metrics.
fn pair_metrics(tracker: &Tracker, m: &Metrics) -> (usize, usize, f64, Option<(f64, f64)>) {
    if tracker.mixed {
        (
            tracker.pairs.len(),
            tracker.events,
            tracker.time_inside,
            tracker.min_separation.zip(tracker.min_separation_time),
        )
    } else {
        let c = m.collisions();
        (
            c.pairs.len(),
            c.events,
            c.time_inside,
            m.min_separation().map(|s| (s.distance, s.time)),
        )
    }
}

/// How many of the cooperative vehicles `coop` (index, metrics) are stalled at the end of
/// the run (module docs): goal not reached and progress over the last [`STALL_WINDOW`] below
/// [`STALL_PROGRESS`].
fn stalled_count(world: &World, tracker: &Tracker, coop: &[(usize, &VehicleMetrics)]) -> usize {
    coop.iter()
        .filter(|&&(i, v)| {
            let vehicle = &world.vehicles()[i];
            let now = vehicle.desired.progress(&vehicle.start, &world.states()[i]);
            v.time_to_goal.is_none()
                && matches!((now, tracker.progress_then[i]), (Some(a), Some(b)) if a - b < STALL_PROGRESS)
        })
        .count()
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> SimError + '_ {
    move |source| SimError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The header line of results.csv (without the newline).
pub fn results_header() -> String {
    header_of::<ResultRow>()
}

/// The header line of a CSV file of `T` rows (without the newline).
fn header_of<T: Serialize + Default>() -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(T::default()).expect("a default row serializes");
    let bytes = w.into_inner().expect("writing to memory cannot fail");
    let text = String::from_utf8(bytes).expect("csv output is UTF-8");
    text.lines().next().unwrap_or_default().to_string()
}

/// One row of any CSV file as a line with its newline.
fn line_of<T: Serialize>(row: &T) -> String {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    w.serialize(row).expect("a row serializes");
    let bytes = w.into_inner().expect("writing to memory cannot fail");
    String::from_utf8(bytes).expect("csv output is UTF-8")
}

/// Reads timings.csv; a missing file is no rows, unreadable rows are skipped (the file is
/// informative, not a result).
pub fn read_timings(path: &Path) -> Vec<TimingRow> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Vec::new();
    };
    csv::Reader::from_reader(text.as_bytes())
        .deserialize()
        .filter_map(Result::ok)
        .collect()
}

/// Median ns per control call by vehicle count (rows) and method (columns), as Markdown.
pub fn timings_markdown(campaign: &Campaign, timings: &[TimingRow]) -> String {
    let mut sizes: Vec<usize> = timings.iter().map(|t| t.n).collect();
    sizes.sort_unstable();
    sizes.dedup();
    let mut s = String::from(
        "Median wall-clock ns per control call (one vehicle, one step), by vehicle count, over \
         all families; in brackets the number of runs. Measured on the machine that ran the \
         campaign; each run single-threaded, several runs in parallel. Includes the simulator's \
         sensing, integration and metrics and, for every method, one call of the paper's law for \
         the γ diagnostics (so the differences between methods are what matters).\n\n| n |",
    );
    for m in &campaign.methods {
        s.push_str(&format!(" {} |", m.name));
    }
    s.push_str("\n|---:|");
    for _ in &campaign.methods {
        s.push_str("---:|");
    }
    s.push('\n');
    for n in sizes {
        s.push_str(&format!("| {n} |"));
        for m in &campaign.methods {
            let v: Vec<f64> = timings
                .iter()
                .filter(|t| t.n == n && t.method == m.name)
                .map(|t| t.ns_per_control_call)
                .collect();
            match crate::summary::quantile(&v, 0.5) {
                Some(q) => s.push_str(&format!(" {q:.0} ({}) |", v.len())),
                None => s.push_str(" – |"),
            }
        }
        s.push('\n');
    }
    s
}

/// One row as a CSV line with its newline.
pub fn row_line(row: &ResultRow) -> String {
    line_of(row)
}

/// Reads results.csv (header checked); rows in file order.
pub fn read_results(path: &Path) -> Result<Vec<ResultRow>, SimError> {
    let mut text = String::new();
    File::open(path)
        .and_then(|mut f| f.read_to_string(&mut text))
        .map_err(io_err(path))?;
    parse_results(&text).map_err(|m| SimError::file(path, m))
}

fn parse_results(text: &str) -> Result<Vec<ResultRow>, String> {
    let header = results_header();
    match text.lines().next() {
        None => return Ok(Vec::new()),
        Some(h) if h == header => {}
        Some(h) => {
            return Err(format!(
                "unexpected header {h:?} (expected {header:?}): written by another version? use a new directory"
            ))
        }
    }
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    reader
        .deserialize()
        .enumerate()
        .map(|(k, r)| r.map_err(|e| format!("row {}: {e}", k + 2)))
        .collect()
}

/// Checks that `row` is the run the campaign numbers `row.run`.
fn check_row(campaign: &Campaign, runs: &[RunSpec], row: &ResultRow) -> Result<(), String> {
    let spec = runs
        .get(row.run)
        .ok_or_else(|| format!("run {} is not in campaign {:?}", row.run, campaign.name))?;
    let expected = (
        campaign.methods[spec.method].name.as_str(),
        campaign.families[spec.family].name.as_str(),
        spec.n,
        spec.seed,
    );
    let got = (row.method.as_str(), row.family.as_str(), row.n, row.seed);
    if expected != got {
        return Err(format!(
            "run {} is {got:?} in the file but {expected:?} in the campaign",
            row.run
        ));
    }
    Ok(())
}

/// Prepares DIR: creates it, or checks that it holds this campaign and shard; drops a
/// half-written last line of results.csv. Returns the rows already there.
fn prepare_dir(
    campaign: &Campaign,
    dir: &Path,
    shard_text: &str,
) -> Result<Vec<ResultRow>, SimError> {
    std::fs::create_dir_all(dir).map_err(io_err(dir))?;
    let campaign_path = dir.join(CAMPAIGN_FILE);
    let shard_path = dir.join(SHARD_FILE);
    let results_path = dir.join(RESULTS_FILE);
    match std::fs::read_to_string(&campaign_path) {
        Ok(existing) => {
            if existing != campaign.text {
                return Err(SimError::file(
                    &campaign_path,
                    "holds a different campaign; use a new --out directory (or restore the file)",
                ));
            }
            let shard = std::fs::read_to_string(&shard_path).unwrap_or_default();
            if shard.trim() != shard_text {
                return Err(SimError::file(
                    &shard_path,
                    format!(
                        "this directory holds shard {:?}, not {shard_text:?}",
                        shard.trim()
                    ),
                ));
            }
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            if results_path.exists() {
                return Err(SimError::file(
                    &results_path,
                    format!("exists without {CAMPAIGN_FILE}: not a campaign directory"),
                ));
            }
            write_whole(&campaign_path, campaign.text.as_bytes())?;
            write_whole(&shard_path, format!("{shard_text}\n").as_bytes())?;
        }
        Err(e) => return Err(io_err(&campaign_path)(e)),
    }
    if !results_path.exists() {
        return Ok(Vec::new());
    }
    // Drop a half-written last line (the process was killed mid-write).
    let mut file = OpenOptions::new()
        .read(true)
        .write(true)
        .open(&results_path)
        .map_err(io_err(&results_path))?;
    let mut text = String::new();
    file.read_to_string(&mut text)
        .map_err(io_err(&results_path))?;
    if !text.is_empty() && !text.ends_with('\n') {
        let keep = text.rfind('\n').map_or(0, |k| k + 1);
        text.truncate(keep);
        file.set_len(keep as u64).map_err(io_err(&results_path))?;
        file.seek(SeekFrom::End(0)).map_err(io_err(&results_path))?;
    }
    let rows = parse_results(&text).map_err(|m| SimError::file(&results_path, m))?;
    let runs = campaign.runs();
    for row in &rows {
        check_row(campaign, &runs, row).map_err(|m| SimError::file(&results_path, m))?;
    }
    Ok(rows)
}

/// The two appended files of a running campaign, and the results lines that wait for an
/// earlier run.
struct Writer {
    results: File,
    timings: File,
    pending: BTreeMap<usize, String>,
    next: usize,
    error: Option<SimError>,
}

impl Writer {
    /// Appends `out`'s timings.csv line (in finishing order) and flushes.
    fn write_timing(&mut self, out: &RunOutput) -> std::io::Result<()> {
        let timing = line_of(&timing_row(out));
        self.timings
            .write_all(timing.as_bytes())
            .and_then(|()| self.timings.flush())
    }

    /// Queues `line`, the results.csv line of the `k`-th run to do, then writes and flushes
    /// every queued line whose turn has come, so the file stays a prefix of the run order.
    /// Stops at the first write error.
    fn write_results_in_order(&mut self, k: usize, line: String) -> std::io::Result<()> {
        self.pending.insert(k, line);
        while let Some(line) = self.pending.remove(&self.next) {
            self.results
                .write_all(line.as_bytes())
                .and_then(|()| self.results.flush())?;
            self.next += 1;
        }
        Ok(())
    }
}

/// The timings.csv row of a finished run.
fn timing_row(out: &RunOutput) -> TimingRow {
    let r = &out.row;
    TimingRow {
        run: r.run,
        method: r.method.clone(),
        family: r.family.clone(),
        n: r.n,
        seed: r.seed,
        control_calls: out.control_calls,
        seconds: out.seconds,
        ns_per_control_call: out.seconds * 1e9 / out.control_calls.max(1) as f64,
    }
}

/// Opens `path` for appending; writes `header` first when the file is missing or empty.
fn open_append(path: &Path, header: &str) -> Result<File, SimError> {
    let fresh = std::fs::metadata(path).map_or(true, |m| m.len() == 0);
    let mut f = OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .map_err(io_err(path))?;
    if fresh {
        writeln!(f, "{header}").map_err(io_err(path))?;
    }
    Ok(f)
}

/// The runs of the shard (all runs without one), and those of them not yet in `existing`:
/// `(planned, todo)`, both in run order.
fn plan_runs(
    campaign: &Campaign,
    shard: Option<Shard>,
    existing: &[ResultRow],
) -> (Vec<RunSpec>, Vec<RunSpec>) {
    let done: BTreeSet<usize> = existing.iter().map(|r| r.run).collect();
    let planned: Vec<RunSpec> = campaign
        .runs()
        .into_iter()
        .filter(|r| shard.is_none_or(|s| s.owns(r.index)))
        .collect();
    let todo: Vec<RunSpec> = planned
        .iter()
        .filter(|r| !done.contains(&r.index))
        .copied()
        .collect();
    (planned, todo)
}

/// The error of a run that failed, naming the run.
fn run_error(campaign: &Campaign, spec: &RunSpec, e: &SimError) -> SimError {
    let family = &campaign.families[spec.family].name;
    let method = &campaign.methods[spec.method].name;
    SimError::invalid(
        format!(
            "run {} ({method}, {family}, n = {}, seed {})",
            spec.index, spec.n, spec.seed
        ),
        e.to_string(),
    )
}

/// What the workers of [`run_campaign`] share: the runs to do, the next one to take, the
/// writer, and the abort flag raised by the first error.
struct Workers<'a> {
    campaign: &'a Campaign,
    todo: &'a [RunSpec],
    results_path: &'a Path,
    timings_path: &'a Path,
    progress: &'a (dyn Fn(Progress<'_>) + Sync),
    next: AtomicUsize,
    abort: AtomicBool,
    writer: Mutex<Writer>,
}

impl Workers<'_> {
    /// One worker: takes the next run to do and runs it, until none is left or another
    /// worker failed. A finished run's timing is written at once and its row in run order,
    /// then progress is reported; the first error (of a run or a write) is kept and stops
    /// every worker before its next run.
    fn work(&self) {
        loop {
            if self.abort.load(Ordering::Relaxed) {
                break;
            }
            let k = self.next.fetch_add(1, Ordering::Relaxed);
            let Some(spec) = self.todo.get(k) else { break };
            let result = run_one(self.campaign, spec);
            let mut w = self.writer.lock().unwrap_or_else(|p| p.into_inner());
            match result {
                Ok(out) => {
                    if let Err(e) = w.write_timing(&out) {
                        w.error.get_or_insert(io_err(self.timings_path)(e));
                        self.abort.store(true, Ordering::Relaxed);
                    }
                    if let Err(e) = w.write_results_in_order(k, row_line(&out.row)) {
                        w.error.get_or_insert(io_err(self.results_path)(e));
                        self.abort.store(true, Ordering::Relaxed);
                    }
                    drop(w);
                    (self.progress)(Progress::Finished {
                        run: spec,
                        method: &self.campaign.methods[spec.method].name,
                        family: &self.campaign.families[spec.family].name,
                        seconds: out.seconds,
                    });
                }
                Err(e) => {
                    w.error.get_or_insert(run_error(self.campaign, spec, &e));
                    self.abort.store(true, Ordering::Relaxed);
                }
            }
        }
    }
}

/// Runs the campaign (or one shard of it) into `dir`, skipping runs already there, on the
/// current rayon pool's threads. `progress` is called from the worker threads.
pub fn run_campaign(
    campaign: &Campaign,
    dir: &Path,
    shard: Option<Shard>,
    progress: &(dyn Fn(Progress<'_>) + Sync),
) -> Result<CampaignOutcome, SimError> {
    let shard_text = shard.map_or_else(|| "all".to_string(), |s| s.to_string());
    // One writer per directory: a second process would interleave results.csv rows.
    let _lock = DirLock::acquire(dir)?;
    let existing = prepare_dir(campaign, dir, &shard_text)?;
    let (planned, todo) = plan_runs(campaign, shard, &existing);
    progress(Progress::Planned {
        total: planned.len(),
        done: planned.len() - todo.len(),
    });

    let results_path = dir.join(RESULTS_FILE);
    let timings_path = dir.join(TIMINGS_FILE);
    let writer = Mutex::new(Writer {
        results: open_append(&results_path, &results_header())?,
        timings: open_append(&timings_path, &header_of::<TimingRow>())?,
        pending: BTreeMap::new(),
        next: 0,
        error: None,
    });
    let workers = Workers {
        campaign,
        todo: &todo,
        results_path: &results_path,
        timings_path: &timings_path,
        progress,
        next: AtomicUsize::new(0),
        abort: AtomicBool::new(false),
        writer,
    };
    let threads = rayon::current_num_threads().max(1).min(todo.len().max(1));
    rayon::scope(|s| {
        for _ in 0..threads {
            s.spawn(|_| workers.work());
        }
    });
    let w = workers
        .writer
        .into_inner()
        .unwrap_or_else(|p| p.into_inner());
    if let Some(e) = w.error {
        return Err(e);
    }
    let mut rows = read_results(&results_path)?;
    if !rows.is_sorted_by_key(|r| r.run) {
        // A resumed directory (e.g. a partial merge) got runs appended after later ones:
        // results.csv is documented in run order, so it is rewritten whole, sorted.
        rows.sort_by_key(|r| r.run);
        write_whole(&results_path, results_text(&rows).as_bytes())?;
    }
    Ok(CampaignOutcome {
        planned: planned.len(),
        skipped: planned.len() - todo.len(),
        ran: todo.len(),
        rows,
    })
}

/// `results.csv` with `rows`, in the given order.
fn results_text(rows: &[ResultRow]) -> String {
    let mut csv = results_header();
    csv.push('\n');
    for r in rows {
        csv.push_str(&row_line(r));
    }
    csv
}

/// Unites the results of campaign directories (shards, or interrupted copies) into `out`:
/// the campaigns must be identical; rows are sorted by run; a run present in several inputs
/// must have identical rows. Writes `out/results.csv` and `out/campaign.toml`; returns the
/// campaign and the rows.
pub fn merge_dirs(inputs: &[PathBuf], out: &Path) -> Result<(Campaign, Vec<ResultRow>), SimError> {
    let first = inputs
        .first()
        .ok_or_else(|| SimError::invalid("merge", "no input directory"))?;
    let text_of = |dir: &Path| {
        let p = dir.join(CAMPAIGN_FILE);
        std::fs::read_to_string(&p).map_err(|e| io_err(&p)(e))
    };
    let text = text_of(first)?;
    let campaign = Campaign::parse(&text, "merged")?;
    let runs = campaign.runs();
    let mut rows: BTreeMap<usize, ResultRow> = BTreeMap::new();
    for dir in inputs {
        if text_of(dir)? != text {
            return Err(SimError::file(
                dir.join(CAMPAIGN_FILE),
                format!("differs from {}", first.join(CAMPAIGN_FILE).display()),
            ));
        }
        let path = dir.join(RESULTS_FILE);
        for row in read_results(&path)? {
            check_row(&campaign, &runs, &row).map_err(|m| SimError::file(&path, m))?;
            match rows.get(&row.run) {
                Some(r) if *r != row => {
                    return Err(SimError::file(
                        &path,
                        format!("run {} differs from the same run in another input", row.run),
                    ))
                }
                _ => {
                    rows.insert(row.run, row);
                }
            }
        }
    }
    // Merging into one of the inputs would rewrite its shard.txt while its rows are read.
    if let Ok(target) = out.canonicalize() {
        if let Some(input) = inputs
            .iter()
            .find(|d| d.canonicalize().is_ok_and(|d| d == target))
        {
            return Err(SimError::invalid(
                "out",
                format!(
                    "{} is also an input of the merge; merge into a new directory",
                    input.display()
                ),
            ));
        }
    }
    let _lock = DirLock::acquire(out)?;
    let rows: Vec<ResultRow> = rows.into_values().collect();
    write_whole(&out.join(RESULTS_FILE), results_text(&rows).as_bytes())?;
    // Timings: the first measurement of each run found in the inputs.
    let mut timings: BTreeMap<usize, TimingRow> = BTreeMap::new();
    for dir in inputs {
        for t in read_timings(&dir.join(TIMINGS_FILE)) {
            timings.entry(t.run).or_insert(t);
        }
    }
    let mut tcsv = header_of::<TimingRow>();
    tcsv.push('\n');
    for t in timings.values() {
        tcsv.push_str(&line_of(t));
    }
    write_whole(&out.join(TIMINGS_FILE), tcsv.as_bytes())?;
    write_whole(&out.join(CAMPAIGN_FILE), text.as_bytes())?;
    write_whole(&out.join(SHARD_FILE), b"all\n")?;
    Ok((campaign, rows))
}

/// Writes `dir/summary.md` for `rows` and `dir/timings.md` from `dir/timings.csv`; returns
/// the summary.
pub fn write_summary(
    campaign: &Campaign,
    rows: &[ResultRow],
    dir: &Path,
) -> Result<crate::summary::Summary, SimError> {
    let summary = crate::summary::Summary::new(campaign, rows);
    write_whole(&dir.join(SUMMARY_FILE), summary.markdown().as_bytes())?;
    if let Some(curves) = crate::robustness::Degradation::new(campaign, rows) {
        write_whole(
            &dir.join(crate::robustness::ROBUSTNESS_FILE),
            curves.markdown().as_bytes(),
        )?;
    }
    let timings = read_timings(&dir.join(TIMINGS_FILE));
    write_whole(
        &dir.join(TIMINGS_SUMMARY_FILE),
        timings_markdown(campaign, &timings).as_bytes(),
    )?;
    Ok(summary)
}
