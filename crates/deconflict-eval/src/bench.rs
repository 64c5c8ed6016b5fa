//! Measurements behind `deconflict bench` and `cargo bench`: per-vehicle control cost
//! beside ORCA on identical neighbour lists, full step cost at scale, memory per vehicle.
//!
//! Numbers come from wall-clock timing on whatever machine runs them; nothing here asserts
//! a speed. Inputs are seeded, so every run measures the same work.

use std::time::Instant;

use core::f64::consts::TAU;
use deconflict::{Controller, Params, Sensed, Sensing, Vec2, VehicleState};
use serde::Serialize;

use deconflict_baselines::Orca;
use deconflict_sim::{Avoidance, Scenario, SimError, SplitMix64, World};

use crate::summary::median;

/// Per-vehicle control cost for k sensed neighbours.
#[derive(Clone, Debug, Serialize)]
pub struct ControlCost {
    /// Neighbours per vehicle.
    pub k: usize,
    /// The paper's law (cones, union, γ±, F), ns per vehicle.
    pub deconflict_ns_per_vehicle: f64,
    /// `dodgy_2d` ORCA, one avoiding velocity on the same lists, ns per vehicle.
    pub orca_ns_per_vehicle: f64,
    /// ORCA time / deconflict time.
    pub orca_over_deconflict: f64,
    /// The law as the simulator calls it, with the own heading vector already computed
    /// (`Sensing::with_own`: no `sin_cos` in the call), ns per vehicle.
    pub deconflict_prepared_ns_per_vehicle: f64,
    /// The law on the scalar cone pass (`Controller::with_scalar_cone_pass`), called as in
    /// `deconflict_ns_per_vehicle`, ns per vehicle: what the vector pass gains here.
    pub deconflict_scalar_ns_per_vehicle: f64,
    /// The cone pass `deconflict_ns_per_vehicle` ran (`Controller::cone_pass`: `"avx2"`
    /// or `"scalar"`).
    pub cone_pass: &'static str,
    /// Share of the lists whose own heading is inside a united cone (the law's costlier
    /// case: the union is grown and two `atan2` are evaluated).
    pub in_conflict_fraction: f64,
}

/// Cost of one full step (neighbour search + control + integration + metrics).
#[derive(Clone, Debug, Serialize)]
pub struct StepCost {
    /// Vehicles.
    pub n: usize,
    /// Worker threads.
    pub threads: usize,
    /// Median seconds per step.
    pub seconds_per_step: f64,
    /// Mean sensed neighbours per vehicle.
    pub mean_neighbours: f64,
}

/// The whole benchmark report.
#[derive(Clone, Debug, Serialize)]
pub struct BenchReport {
    /// (a) control cost.
    pub control: Vec<ControlCost>,
    /// (b) step cost.
    pub step: Vec<StepCost>,
    /// (c) resident bytes per vehicle at the largest n (None where /proc is unavailable).
    pub bytes_per_vehicle: Option<f64>,
    /// n used for `bytes_per_vehicle`.
    pub memory_n: usize,
    /// All-to-all (the paper's sensing) step at n = 2000, seconds, on all threads.
    pub all_to_all_2000_seconds_per_step: f64,
}

/// Seeded snapshots: `cases` own vehicles, each with k neighbours within 10 units.
pub fn neighbour_lists(k: usize, cases: usize, seed: u64) -> Vec<(VehicleState, Vec<Sensed>)> {
    let mut rng = SplitMix64::new(seed ^ k as u64);
    (0..cases)
        .map(|_| {
            let own = VehicleState {
                position: Vec2::ZERO,
                heading: rng.range(0.0, TAU),
                speed: 1.0,
            };
            let sensed = (0..k)
                .map(|_| {
                    let p = Vec2::from_angle(rng.range(0.0, TAU)) * rng.range(2.5, 10.0);
                    let state = VehicleState {
                        position: p,
                        heading: rng.range(0.0, TAU),
                        speed: 1.0,
                    };
                    Sensed::new(&state, 2.0)
                })
                .collect();
            (own, sensed)
        })
        .collect()
}

/// Times both methods on the same lists: `rounds` passes over `cases` distinct lists (use
/// thousands: see `run_report`), each pass timing the law (called with a state, and as the
/// simulator calls it) and ORCA back to back, in alternating order, so that a change in the
/// machine's speed during the run (a shared VM) moves all alike. Reports the median pass of
/// each.
pub fn control_cost(k: usize, cases: usize, rounds: usize) -> ControlCost {
    let lists = neighbour_lists(k, cases, 0xC0FFEE);
    let mut controller = Controller::new(Params::default()).expect("default params are valid");
    let orca = Orca::default();
    let mut agents = Vec::new();
    let in_conflict = lists
        .iter()
        .filter(|(own, s)| {
            controller
                .decide(own, 0.1, s)
                .is_ok_and(|d| d.in_conflict())
        })
        .count();
    // The own vehicles as the simulator holds them: e(ψ) computed once per step.
    let own_entries: Vec<Sensed> = lists.iter().map(|(own, _)| Sensed::new(own, 2.0)).collect();
    let mut prepared = controller.clone();
    let mut scalar = controller.clone().with_scalar_cone_pass();
    let cone_pass = controller.cone_pass();
    let mut sink = 0.0;
    let mut law = |i: usize| {
        let (own, s) = &lists[i];
        controller.decide(own, 0.1, s).map_or(0.0, |d| d.u)
    };
    let mut law_scalar = |i: usize| {
        let (own, s) = &lists[i];
        scalar.decide(own, 0.1, s).map_or(0.0, |d| d.u)
    };
    let mut law_prepared = |i: usize| {
        let (own, s) = &lists[i];
        let sensing = Sensing::list(s).with_own(&own_entries[i]);
        prepared.decide(own, 0.1, sensing).map_or(0.0, |d| d.u)
    };
    let mut orca = |i: usize| {
        let (own, s) = &lists[i];
        let pref = own.velocity();
        orca.avoiding_velocity(&mut agents, own, pref, s, 0.01).x
    };
    let mut pass = |f: &mut dyn FnMut(usize) -> f64| {
        let start = Instant::now();
        for i in 0..lists.len() {
            sink += f(i);
        }
        start.elapsed().as_secs_f64() * 1e9 / cases as f64
    };
    // One warm-up pass each, then the timed ones.
    pass(&mut law);
    pass(&mut law_prepared);
    pass(&mut law_scalar);
    pass(&mut orca);
    let (mut law_ns, mut prepared_ns, mut orca_ns) = (Vec::new(), Vec::new(), Vec::new());
    let mut scalar_ns = Vec::new();
    for round in 0..rounds.max(1) {
        if round % 2 == 0 {
            law_ns.push(pass(&mut law));
            prepared_ns.push(pass(&mut law_prepared));
            scalar_ns.push(pass(&mut law_scalar));
            orca_ns.push(pass(&mut orca));
        } else {
            orca_ns.push(pass(&mut orca));
            scalar_ns.push(pass(&mut law_scalar));
            prepared_ns.push(pass(&mut law_prepared));
            law_ns.push(pass(&mut law));
        }
    }
    std::hint::black_box(sink);
    let (deconflict, orca) = (median(&mut law_ns), median(&mut orca_ns));
    ControlCost {
        k,
        deconflict_ns_per_vehicle: deconflict,
        orca_ns_per_vehicle: orca,
        orca_over_deconflict: orca / deconflict,
        deconflict_prepared_ns_per_vehicle: median(&mut prepared_ns),
        deconflict_scalar_ns_per_vehicle: median(&mut scalar_ns),
        cone_pass,
        in_conflict_fraction: in_conflict as f64 / cases.max(1) as f64,
    }
}

/// The scale scenario: `n` vehicles at ~10 within the 10-unit sensing range, straight flight
/// with a slight turn, so that the step exercises every stage. Starts are independent
/// uniform draws (`min_spacing = 0`, as before the `density` generator had a spacing), so
/// that the measured step is the same work as in earlier reports.
pub fn scale_scenario(n: usize, all_to_all: bool) -> Result<Scenario, SimError> {
    let range = if all_to_all {
        String::new()
    } else {
        "sensing_range = 10.0\n".to_string()
    };
    Scenario::parse(
        &format!(
            "duration = 1000.0\n{range}seed = 1\n[desired]\nkind = \"constant\"\nrate = 0.05\n\
             [[generate]]\nkind = \"density\"\ncount = {n}\nneighbours = 10\nrange = 10.0\n\
             min_spacing = 0.0\n"
        ),
        "scale",
        &deconflict_sim::Registry::laws(),
    )
}

/// Median seconds per full step over `steps` steps after one warm-up step.
pub fn step_cost(
    n: usize,
    threads: usize,
    steps: usize,
    all_to_all: bool,
) -> Result<StepCost, SimError> {
    let policy = scale_scenario(n, all_to_all)?.policy();
    step_cost_with(n, threads, steps, all_to_all, policy)
}

/// [`step_cost`] with the scale scenario flown by `policy` (a profiling aid: a policy that
/// does no work leaves the cost of the step around the control call).
pub fn step_cost_with(
    n: usize,
    threads: usize,
    steps: usize,
    all_to_all: bool,
    policy: Box<dyn Avoidance>,
) -> Result<StepCost, SimError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SimError::invalid("threads", e.to_string()))?;
    let scenario = scale_scenario(n, all_to_all)?;
    let mut world = World::with_policy(scenario.settings, scenario.vehicles()?, policy)?;
    pool.install(|| -> Result<StepCost, SimError> {
        world.decide()?;
        world.integrate();
        let mut times = Vec::with_capacity(steps);
        for _ in 0..steps {
            let start = Instant::now();
            world.decide()?;
            world.integrate();
            times.push(start.elapsed().as_secs_f64());
        }
        times.sort_by(f64::total_cmp);
        let sensed: usize = world.steps().iter().map(|s| s.sensed as usize).sum();
        Ok(StepCost {
            n,
            threads,
            seconds_per_step: times[times.len() / 2],
            mean_neighbours: sensed as f64 / n as f64,
        })
    })
}

/// Resident set size of this process, bytes (Linux /proc; None elsewhere).
pub fn resident_bytes() -> Option<usize> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: usize = statm.split_whitespace().nth(1)?.parse().ok()?;
    Some(pages * 4096)
}

/// The world [`bytes_per_vehicle`] measures: the scale scenario of `n` vehicles after two
/// steps.
pub fn measured_world(n: usize) -> Result<World, SimError> {
    let scenario = scale_scenario(n, false)?;
    let mut world = scenario.world()?;
    for _ in 0..2 {
        world.decide()?;
        world.integrate();
    }
    Ok(world)
}

/// Resident bytes per vehicle of a world of `n` after a few steps ([`measured_world`]).
pub fn bytes_per_vehicle(n: usize) -> Result<Option<f64>, SimError> {
    let before = resident_bytes();
    let world = measured_world(n)?;
    let after = resident_bytes();
    let per = match (before, after) {
        (Some(b), Some(a)) => Some(a.saturating_sub(b) as f64 / n as f64),
        _ => None,
    };
    drop(world);
    Ok(per)
}

/// The default report: k = 5, 10, 30; n = 10³ … 10⁶ on 1 and 2 threads; memory at 10⁶.
/// `quick` shrinks everything for a smoke test.
pub fn run_report(quick: bool) -> Result<BenchReport, SimError> {
    run_report_with(quick, &mut |_| {})
}

/// How many measurements [`run_report_with`] reports as done.
pub fn report_stages(quick: bool) -> usize {
    // memory, three control costs, two thread counts per size, all-to-all.
    1 + 3 + 2 * if quick { 2 } else { 4 } + 1
}

/// [`run_report`], calling `done` with a short description after each of its
/// [`report_stages`] measurements (for a progress display).
pub fn run_report_with(quick: bool, done: &mut dyn FnMut(&str)) -> Result<BenchReport, SimError> {
    // Memory first, while the heap is fresh: freed blocks of earlier measurements would be
    // reused and hide part of the world's footprint.
    let memory_n = if quick { 10_000 } else { 1_000_000 };
    let bytes_per_vehicle = bytes_per_vehicle(memory_n)?;
    done(&format!("memory at n = {memory_n}"));
    // 4096 distinct lists per k: every call meets fresh geometry, as in a simulation. With
    // a few hundred lists replayed many times, the CPU's branch predictor learns the
    // sequence of outcomes and flatters branchy code (the paper's law by about 1.7×, ORCA
    // by about 1.3×, on the 2-core machine).
    let (cases, rounds) = if quick { (256, 2) } else { (4096, 12) };
    let control = [5, 10, 30]
        .iter()
        .map(|&k| {
            let cost = control_cost(k, cases, rounds);
            done(&format!("control cost at k = {k}"));
            cost
        })
        .collect();
    let sizes: &[usize] = if quick {
        &[1_000, 10_000]
    } else {
        &[1_000, 10_000, 100_000, 1_000_000]
    };
    let mut step = Vec::new();
    for &n in sizes {
        let steps = if n >= 1_000_000 {
            3
        } else if n >= 100_000 {
            5
        } else {
            10
        };
        for threads in [1, 2] {
            step.push(step_cost(n, threads, steps, false)?);
            done(&format!("step at n = {n}, {threads} threads"));
        }
    }
    let threads = rayon::current_num_threads().max(1);
    let a2a = step_cost(if quick { 500 } else { 2000 }, threads, 3, true)?;
    done("all-to-all step");
    Ok(BenchReport {
        control,
        step,
        bytes_per_vehicle,
        memory_n,
        all_to_all_2000_seconds_per_step: a2a.seconds_per_step,
    })
}
