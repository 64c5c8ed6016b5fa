//! The paper's claims about its own simulations (Sec. V, Figs. 5–9, Theorem 2), each measured
//! on our runs and judged with a stated tolerance: the table of `REPORT.md`.
//!
//! ```text
//! (a) Fig. 5   all conflicts resolved after a quarter second      first_conflict_free_time ≤ 0.3 s
//! (b) Fig. 5/7 conflict- and collision-free from then on          relapses = 0 (Metrics, rounding floor 1e−12),
//!                                                                 min separation ≥ d_sep; also over 100 seeds
//! (c) Fig. 6   identical control inputs for all six vehicles      max_t (max_i u − min_i u) ≤ 1e−9 rad/s
//! (d) Fig. 6   receding cones let the control change at ≈ 8 s     first t > 1 s with |u_0| > 0.1 rad/s, 8 ± 1 s
//! (e) Fig. 6   once u_d changes sign, u follows u_d               share of instants with u = u_d ≥ 99 %
//! (f) Fig. 7   all conflicts resolved within one second           our seed; and 100 other seeds
//! (g) Fig. 9   quasi-steady γ± ≈ ε/2 once conflict-free           median min(γ⁺, γ⁻) within ε/2 ± 20 %
//! (h) Thm. 2   d_min = d_sep √(4v/(u_max d_sep) + 1) = 2√3        and a head-on pair at 1.01 d_min never collides
//! ```

use std::fmt::Write as _;

use deconflict::bounds::theorem2_min_separation;
use deconflict::Params;
use rayon::prelude::*;

use deconflict_sim::{Metrics, Recording, Scenario, SimError, RELATIVE_SPEED_FLOOR};

use crate::summary::median;

/// One row of the claims table.
#[derive(Clone, Debug, PartialEq)]
pub struct Claim {
    /// Short label, e.g. "a".
    pub id: &'static str,
    /// Where the paper says it, e.g. "Sec. V, Fig. 5".
    pub source: &'static str,
    /// What the paper says.
    pub claim: &'static str,
    /// What we measured, with its definition.
    pub measured: String,
    /// What counts as agreement.
    pub tolerance: String,
    /// Whether the measurement is within the tolerance.
    pub pass: bool,
}

/// A finished run: its recording (every instant) and metrics.
#[derive(Clone, Copy, Debug)]
pub struct RunEvidence<'a> {
    /// Time series at stride 1.
    pub recording: &'a Recording,
    /// The run's metrics.
    pub metrics: &'a Metrics,
}

/// Everything the claims are measured on.
#[derive(Clone, Copy, Debug)]
pub struct PaperRuns<'a> {
    /// Parameters of the paper's runs (Sec. V).
    pub params: Params,
    /// The vehicles' speed v (Sec. V: 1).
    pub speed: f64,
    /// Figs. 5–6.
    pub symmetric: RunEvidence<'a>,
    /// Figs. 7–9, our seed.
    pub random: RunEvidence<'a>,
    /// Seed of that run.
    pub random_seed: u64,
    /// Index of the "cyan vehicle" of Fig. 9 in the random run.
    pub cyan: usize,
    /// Runs of other seeds of the same generator.
    pub seeds: &'a [SeedRun],
    /// Theorem 2 check: a head-on pair and its initial separation.
    pub head_on: RunEvidence<'a>,
    /// Initial separation of the head-on pair, units.
    pub head_on_separation: f64,
}

/// Quarter-second claim, with our tolerance (s).
pub const QUARTER_SECOND_TOLERANCE: f64 = 0.3;
/// Spread of u across vehicles that still counts as identical (rad/s).
pub const IDENTICAL_U_TOLERANCE: f64 = 1e-9;
/// Claim (d): the control is "allowed to rise" when |u| first exceeds this (rad/s) after
/// [`RELEASE_AFTER`].
pub const RELEASE_THRESHOLD: f64 = 0.1;
/// Claim (d): the search starts after the initial resolution manoeuvre (s).
pub const RELEASE_AFTER: f64 = 1.0;
/// Claim (d): "about 8 seconds" is taken as 8 ± this (s).
pub const RELEASE_TOLERANCE: f64 = 1.0;
/// Claim (e): least share of instants with u = u_d after u_d's sign change.
pub const FOLLOW_SHARE: f64 = 0.99;
/// Claim (g): relative tolerance around ε/2.
pub const GAMMA_TOLERANCE: f64 = 0.2;

/// Largest spread max_i u_i − min_i u_i over all recorded instants (rad/s); 0 for one vehicle.
pub fn max_u_spread(rec: &Recording) -> f64 {
    (0..rec.t.len())
        .map(|k| {
            let (lo, hi) = rec
                .vehicles
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
                    (a.0.min(v.u[k]), a.1.max(v.u[k]))
                });
            if hi >= lo {
                hi - lo
            } else {
                0.0
            }
        })
        .fold(0.0, f64::max)
}

/// First recorded time t > `after` at which |u| of vehicle `index` exceeds `threshold`.
pub fn control_release_time(
    rec: &Recording,
    index: usize,
    after: f64,
    threshold: f64,
) -> Option<f64> {
    let v = rec.vehicles.get(index)?;
    rec.t
        .iter()
        .zip(&v.u)
        .find(|&(&t, &u)| t > after && u.abs() > threshold)
        .map(|(&t, _)| t)
}

/// After u_d's sign change: for each vehicle, the first instant at or after `from` where u_d
/// has the opposite strict sign to u_d at `from`; then the share of all vehicle-instants from
/// there to the end with u = u_d. Returns (earliest sign change, latest, share), or `None` if
/// no vehicle's u_d changes sign.
pub fn follows_after_sign_change(rec: &Recording, from: f64) -> Option<(f64, f64, f64)> {
    let start = rec.t.iter().position(|&t| t >= from)?;
    let (mut first, mut last) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut total, mut following) = (0usize, 0usize);
    for v in &rec.vehicles {
        let sign0 = v.u_desired[start].signum();
        let Some(k) = (start..rec.t.len())
            .find(|&k| v.u_desired[k] != 0.0 && v.u_desired[k].signum() != sign0)
        else {
            continue;
        };
        first = first.min(rec.t[k]);
        last = last.max(rec.t[k]);
        total += rec.t.len() - k;
        following += v.follows_desired[k..].iter().filter(|&&f| f).count();
    }
    (total > 0).then(|| (first, last, following as f64 / total as f64))
}

/// Median of min(γ⁺, γ⁻) of vehicle `index` over recorded instants t ≥ `from` at which it is
/// conflict-free but constrained (min(γ±) < ε), and the number of such instants.
pub fn quasi_steady_gamma(
    rec: &Recording,
    index: usize,
    from: f64,
    epsilon: f64,
) -> Option<(f64, usize)> {
    let v = rec.vehicles.get(index)?;
    let mut g: Vec<f64> = (0..rec.t.len())
        .filter(|&k| rec.t[k] >= from && !v.in_conflict[k])
        .map(|k| v.gamma_plus[k].min(v.gamma_minus[k]))
        .filter(|&m| m < epsilon)
        .collect();
    let n = g.len();
    (n > 0).then(|| (median(&mut g), n))
}

/// One run of a seed sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeedRun {
    /// The seed.
    pub seed: u64,
    /// First conflict-free instant, s (`None`: never during the run).
    pub first_conflict_free_time: Option<f64>,
    /// Closest approach of any pair over the run, units.
    pub min_separation: Option<f64>,
    /// Entries into collision.
    pub collisions: usize,
    /// Distance of the closest pair at t = 0, units.
    pub closest_start: Option<f64>,
    /// Some pair is still closer than its separation at the end of the run.
    pub in_collision_at_end: bool,
    /// Instants after the first conflict-free one with a conflict or collision
    /// ([`Metrics::relapses`]).
    pub relapses: usize,
}

/// Runs `scenario` with each of `seeds` (in parallel; results in seed order).
///
/// # Runtime
/// One full run per seed, plus O(n²) per seed for the closest starting pair.
pub fn seed_sweep(scenario: &Scenario, seeds: &[u64]) -> Result<Vec<SeedRun>, SimError> {
    seed_sweep_with(scenario, seeds, &|| {})
}

/// [`seed_sweep`], calling `done` after each seed's run (from the worker threads, in no fixed
/// order; for a progress display).
pub fn seed_sweep_with(
    scenario: &Scenario,
    seeds: &[u64],
    done: &(dyn Fn() + Sync),
) -> Result<Vec<SeedRun>, SimError> {
    seeds
        .par_iter()
        .map(|&seed| {
            let mut s = scenario.clone();
            s.seed = seed;
            let mut world = s.world()?;
            let starts: Vec<_> = world.vehicles().iter().map(|v| v.start.position).collect();
            let closest_start = starts
                .iter()
                .enumerate()
                .flat_map(|(i, a)| starts[i + 1..].iter().map(move |b| (*b - *a).length()))
                .reduce(f64::min);
            world.run(|_| Ok(()))?;
            let (states, vehicles) = (world.states(), world.vehicles());
            let in_collision_at_end = (0..states.len()).any(|i| {
                (i + 1..states.len()).any(|j| {
                    (states[j].position - states[i].position).length()
                        < vehicles[i].radius + vehicles[j].radius
                })
            });
            let m = world.metrics();
            done();
            Ok(SeedRun {
                seed,
                first_conflict_free_time: m.first_conflict_free_time(),
                min_separation: m.min_separation().map(|d| d.distance),
                collisions: m.collisions().events,
                closest_start,
                in_collision_at_end,
                relapses: m.relapses(),
            })
        })
        .collect()
}

/// A sentence on the sweep's collisions, if any: which seeds, how close, and whether they
/// started inside Theorem 2's d_min (where nothing is guaranteed).
pub fn sweep_collision_note(seeds: &[SeedRun], d_min: f64) -> Option<String> {
    let hit: Vec<&SeedRun> = seeds.iter().filter(|r| r.collisions > 0).collect();
    let deepest = hit.iter().min_by(|a, b| {
        let key = |r: &SeedRun| r.min_separation.unwrap_or(f64::INFINITY);
        key(a).total_cmp(&key(b))
    })?;
    let ids: Vec<String> = hit.iter().map(|r| r.seed.to_string()).collect();
    let outside: Vec<String> = hit
        .iter()
        .filter(|r| r.closest_start.is_none_or(|d| d >= d_min))
        .map(|r| {
            format!(
                "seed {}, closest pair {} apart at t = 0",
                r.seed,
                r.closest_start
                    .map_or_else(|| "-".into(), |d| format!("{d:.2}"))
            )
        })
        .collect();
    let stuck = hit.iter().filter(|r| r.in_collision_at_end).count();
    let mut note = format!(
        "{} of the {} other seeds have a collision{} (seeds {}); the deepest comes to {} \
         (seed {}). The generator puts every pair in conflict \
         and often a pair barely outside d_sep; {} of these start with a pair closer than \
         Theorem 2's two-vehicle bound d_min = {d_min:.3}, where the paper promises nothing \
         (Sec. IV-B: resolution from conflict is \"good, but not proven\")",
        hit.len(),
        seeds.len(),
        if hit.iter().all(|r| r.relapses == 0) {
            ", none after becoming conflict-free"
        } else {
            ""
        },
        ids.join(", "),
        deepest
            .min_separation
            .map_or_else(|| "-".into(), |d| format!("{d:.2}")),
        deepest.seed,
        hit.len() - outside.len(),
    );
    if !outside.is_empty() {
        note.push_str(&format!(
            "; the rest ({}) are six-vehicle encounters, which Theorem 2 does not cover",
            outside.join("; ")
        ));
    }
    note.push('.');
    if stuck > 0 {
        note.push_str(&format!(
            " In {stuck} of them the colliding pair is still inside d_sep when the run ends, \
             so that run is never conflict-free."
        ));
    }
    Some(note)
}

/// `t` as "1.23 s", or "never".
fn secs(t: Option<f64>) -> String {
    t.map_or_else(|| "never".to_string(), |t| format!("{t:.2} s"))
}

/// Claim (b) on one run, Theorem 1: conflict-free from some instant on with no relapse, no
/// collision, and a min separation of at least `d_sep`.
fn safety(id: &'static str, source: &'static str, run: RunEvidence, d_sep: f64) -> Claim {
    let m = run.metrics;
    let min = m.min_separation().map(|s| s.distance);
    let collisions = m.collisions().events;
    let free = m.first_conflict_free_time();
    let relapses = m.relapses();
    Claim {
        id,
        source,
        claim: "after that, the vehicles remain conflict- and collision-free for the rest of \
                the simulation (Theorem 1)",
        measured: format!(
            "conflict-free from {}; relapses after it: {}; {} collisions; min separation {}",
            secs(free),
            relapses,
            collisions,
            min.map_or_else(|| "-".into(), |d| format!("{d:.4}")),
        ),
        tolerance: format!(
            "0 relapses (relative speeds below {RELATIVE_SPEED_FLOOR:e} of the speeds count \
             as 0), 0 collisions, min separation ≥ d_sep = {d_sep}"
        ),
        pass: free.is_some() && relapses == 0 && collisions == 0 && min.is_some_and(|d| d >= d_sep),
    }
}

/// The claims table, in the order (a)–(h).
pub fn paper_claims(runs: &PaperRuns) -> Vec<Claim> {
    let p = runs.params;
    let sym = runs.symmetric;
    let d_min = theorem2_min_separation(runs.speed, p.u_max, p.d_sep).ok();
    vec![
        quarter_second(sym),
        safety("b", "Sec. V, Fig. 5 (symmetric)", sym, p.d_sep),
        safety("b", "Sec. V, Fig. 7 (random)", runs.random, p.d_sep),
        seeds_stay_conflict_free(runs.seeds),
        identical_controls(sym),
        control_release(sym),
        follows_desired(sym),
        random_resolved_within_a_second(runs),
        seeds_resolved_within_a_second(runs.seeds),
        quasi_steady_state(runs),
        theorem2_bound(runs, d_min),
        head_on_never_collides(runs, d_min),
    ]
}

/// Claim (a), Fig. 5: the symmetric run's first conflict-free instant, against
/// [`QUARTER_SECOND_TOLERANCE`].
fn quarter_second(sym: RunEvidence) -> Claim {
    let free = sym.metrics.first_conflict_free_time();
    Claim {
        id: "a",
        source: "Sec. V, Fig. 5",
        claim: "after only a quarter-second all of the vehicles have attained a conflict-free \
                state",
        measured: format!("first conflict-free instant {}", secs(free)),
        tolerance: format!("≤ {QUARTER_SECOND_TOLERANCE} s"),
        pass: free.is_some_and(|t| t <= QUARTER_SECOND_TOLERANCE),
    }
}

/// Claim (b) over the seed sweep, Theorem 1: how many seeds become conflict-free and which
/// of those relapse afterwards.
fn seeds_stay_conflict_free(seeds: &[SeedRun]) -> Claim {
    let resolved: Vec<&SeedRun> = seeds
        .iter()
        .filter(|r| r.first_conflict_free_time.is_some())
        .collect();
    let relapsing: Vec<String> = resolved
        .iter()
        .filter(|r| r.relapses > 0)
        .map(|r| r.seed.to_string())
        .collect();
    Claim {
        id: "b",
        source: "Sec. V, Theorem 1",
        claim: "(same claim, for the generator: once conflict-free, always conflict-free)",
        measured: format!(
            "{} of {} other seeds become conflict-free; {} of those relapse{}; {}",
            resolved.len(),
            seeds.len(),
            relapsing.len(),
            if relapsing.is_empty() {
                String::new()
            } else {
                format!(" (seeds {})", relapsing.join(", "))
            },
            collided_first(seeds),
        ),
        tolerance: format!(
            "0 relapses in every seed that becomes conflict-free (relative speeds below \
             {RELATIVE_SPEED_FLOOR:e} of the speeds count as 0)"
        ),
        pass: !resolved.is_empty() && relapsing.is_empty(),
    }
}

/// How many seeds collide before they are conflict-free (a pass of claim (b) says nothing
/// about them: Theorem 1 starts at the first conflict-free instant), as the table shows it.
fn collided_first(seeds: &[SeedRun]) -> String {
    let before = seeds
        .iter()
        .filter(|r| r.collisions > 0 && r.relapses == 0)
        .count();
    let never_free = seeds
        .iter()
        .filter(|r| r.collisions > 0 && r.first_conflict_free_time.is_none())
        .count();
    format!(
        "{before} of the {} collide before becoming conflict-free{}",
        seeds.len(),
        if never_free > 0 {
            format!(" ({never_free} of them never become conflict-free)")
        } else {
            String::new()
        }
    )
}

/// Claim (c), Fig. 6: the largest spread of u across the symmetric run's vehicles, against
/// [`IDENTICAL_U_TOLERANCE`].
fn identical_controls(sym: RunEvidence) -> Claim {
    let spread = max_u_spread(sym.recording);
    Claim {
        id: "c",
        source: "Fig. 6 caption",
        claim: "for this symmetric case all vehicles have identical control inputs",
        measured: format!(
            "largest spread max_i u − min_i u over all {} instants: {spread:.3e} rad/s",
            sym.recording.t.len()
        ),
        tolerance: format!("≤ {IDENTICAL_U_TOLERANCE:e} rad/s"),
        pass: spread <= IDENTICAL_U_TOLERANCE,
    }
}

/// Claim (d), Fig. 6: when vehicle 0's control first rises above [`RELEASE_THRESHOLD`]
/// after [`RELEASE_AFTER`], against 8 ± [`RELEASE_TOLERANCE`] s.
fn control_release(sym: RunEvidence) -> Claim {
    let release = control_release_time(sym.recording, 0, RELEASE_AFTER, RELEASE_THRESHOLD);
    Claim {
        id: "d",
        source: "Sec. V, Fig. 6",
        claim: "the effect of the receding collision cones at about 8 seconds, when the control \
                is allowed to rise",
        measured: format!(
            "first t > {RELEASE_AFTER} s at which |u| of vehicle 0 exceeds {RELEASE_THRESHOLD} \
             rad/s (it is ≈ 0 in the quasi-steady state before): {}",
            secs(release)
        ),
        tolerance: format!("8 ± {RELEASE_TOLERANCE} s"),
        pass: release.is_some_and(|t| (t - 8.0).abs() <= RELEASE_TOLERANCE),
    }
}

/// Claim (e), Fig. 6: the share of vehicle-instants with u = u_d once u_d changes sign
/// (searched from the symmetric run's first conflict-free instant), against
/// [`FOLLOW_SHARE`].
fn follows_desired(sym: RunEvidence) -> Claim {
    let free = sym.metrics.first_conflict_free_time();
    let follow = free.and_then(|t| follows_after_sign_change(sym.recording, t));
    Claim {
        id: "e",
        source: "Sec. V, Fig. 6",
        claim: "once the desired control changes sign ... they are allowed to follow it",
        measured: match follow {
            Some((first, last, share)) => format!(
                "u_d changes sign at t = {}; from then on u = u_d at {:.1} % of the \
                 vehicle-instants",
                if last > first {
                    format!("{first:.2}–{last:.2} s")
                } else {
                    format!("{first:.2} s")
                },
                100.0 * share
            ),
            None => "u_d never changes sign".into(),
        },
        tolerance: format!("≥ {:.0} %", 100.0 * FOLLOW_SHARE),
        pass: follow.is_some_and(|(_, _, s)| s >= FOLLOW_SHARE),
    }
}

/// Claim (f), Fig. 7, on our draw: the random run's first conflict-free instant, against 1 s.
fn random_resolved_within_a_second(runs: &PaperRuns) -> Claim {
    let rand_free = runs.random.metrics.first_conflict_free_time();
    Claim {
        id: "f",
        source: "Sec. V, Fig. 7",
        claim: "within one second all conflicts have been resolved",
        measured: format!(
            "our draw (seed {}): first conflict-free instant {}",
            runs.random_seed,
            secs(rand_free)
        ),
        tolerance: "≤ 1 s".into(),
        pass: rand_free.is_some_and(|t| t <= 1.0),
    }
}

/// Claim (f) over the seed sweep: how many seeds resolve within 1 s, the median and the
/// slowest first conflict-free instant (never-resolved seeds count as ∞); passes on a
/// median ≤ 1 s.
fn seeds_resolved_within_a_second(seeds: &[SeedRun]) -> Claim {
    let mut times: Vec<f64> = seeds
        .iter()
        .map(|r| r.first_conflict_free_time.unwrap_or(f64::INFINITY))
        .collect();
    let within = times.iter().filter(|&&t| t <= 1.0).count();
    let never = times.iter().filter(|t| t.is_infinite()).count();
    let med = (!times.is_empty()).then(|| median(&mut times));
    let slowest = times
        .iter()
        .copied()
        .filter(|t| t.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    Claim {
        id: "f",
        source: "Sec. V, Fig. 7",
        claim: "(same claim, for the generator rather than one draw)",
        measured: format!(
            "{} other seeds of the same generator: {within} ({:.0} %) resolved within 1 s; \
             median {}; slowest resolved {}{}",
            times.len(),
            if times.is_empty() {
                0.0
            } else {
                100.0 * within as f64 / times.len() as f64
            },
            med.map_or_else(|| "-".into(), |m| secs(m.is_finite().then_some(m))),
            secs(slowest.is_finite().then_some(slowest)),
            if never > 0 {
                format!("; {never} never conflict-free")
            } else {
                String::new()
            }
        ),
        tolerance: "median ≤ 1 s".into(),
        pass: med.is_some_and(|m| m <= 1.0),
    }
}

/// Claim (g), Fig. 9: the cyan vehicle's median min(γ⁺, γ⁻) once the random run is
/// conflict-free ([`quasi_steady_gamma`]), against ε/2 ± [`GAMMA_TOLERANCE`].
fn quasi_steady_state(runs: &PaperRuns) -> Claim {
    let p = runs.params;
    let rand_free = runs.random.metrics.first_conflict_free_time();
    let half = p.epsilon / 2.0;
    let rand_from = rand_free.unwrap_or(f64::INFINITY);
    let gamma = quasi_steady_gamma(runs.random.recording, runs.cyan, rand_from, p.epsilon);
    Claim {
        id: "g",
        source: "Sec. V, Fig. 9",
        claim: "once a conflict-free state is achieved the controller causes a quasi-steady-state \
                that keeps γ± ≈ ε/2 until the collision cones recede",
        measured: match gamma {
            Some((g, n)) => format!(
                "cyan vehicle (index {}), after t = {}: median min(γ⁺, γ⁻) over the {n} \
                 instants it is conflict-free but constrained (min(γ±) < ε) = {g:.4} rad",
                runs.cyan,
                secs(rand_free)
            ),
            None => "no constrained conflict-free instant".into(),
        },
        tolerance: format!(
            "ε/2 = {half} ± {:.0} %: [{:.3}, {:.3}] rad",
            100.0 * GAMMA_TOLERANCE,
            half * (1.0 - GAMMA_TOLERANCE),
            half * (1.0 + GAMMA_TOLERANCE)
        ),
        pass: gamma.is_some_and(|(g, _)| (g - half).abs() <= GAMMA_TOLERANCE * half),
    }
}

/// Claim (h), eq. (40): Theorem 2's bound `d_min` for the paper's v, u_max, d_sep, against
/// 2√3 within 1e-12.
fn theorem2_bound(runs: &PaperRuns, d_min: Option<f64>) -> Claim {
    let p = runs.params;
    let exact = 2.0 * 3f64.sqrt();
    Claim {
        id: "h",
        source: "Theorem 2, eq. (40)",
        claim: "d_min = d_sep √(4v / (u_max d_sep) + 1); for v = 1, u_max = 1, d_sep = 2 that \
                is 2√3",
        measured: format!(
            "theorem2_min_separation(v = {}, u_max = {}, d_sep = {}) = {}",
            runs.speed,
            p.u_max,
            p.d_sep,
            d_min.map_or_else(|| "error".into(), |d| format!("{d:.12}"))
        ),
        tolerance: format!("|d_min − 2√3| ≤ 1e-12 (2√3 = {exact:.12})"),
        pass: d_min.is_some_and(|d| (d - exact).abs() <= 1e-12),
    }
}

/// Claim (h), Theorem 2: the head-on pair started beyond `d_min` — its closest approach and
/// collisions, against min separation ≥ d_sep.
fn head_on_never_collides(runs: &PaperRuns, d_min: Option<f64>) -> Claim {
    let p = runs.params;
    let ho = runs.head_on.metrics;
    let ho_min = ho.min_separation().map(|s| s.distance);
    Claim {
        id: "h",
        source: "Theorem 2",
        claim: "two vehicles initially separated by at least d_min never collide",
        measured: format!(
            "head-on pair starting {:.4} apart ({:.3} d_min): min separation {}, {} collisions",
            runs.head_on_separation,
            d_min.map_or(f64::NAN, |d| runs.head_on_separation / d),
            ho_min.map_or_else(|| "-".into(), |d| format!("{d:.4}")),
            ho.collisions().events
        ),
        tolerance: format!("min separation ≥ d_sep = {}", p.d_sep),
        pass: ho.collisions().events == 0 && ho_min.is_some_and(|d| d >= p.d_sep),
    }
}

/// `REPORT.md`: the command that produced it, the table, and how each number was measured.
pub fn report_markdown(command: &str, claims: &[Claim], notes: &[String]) -> String {
    let passed = claims.iter().filter(|c| c.pass).count();
    let mut s = String::new();
    let _ = writeln!(s, "# Paper claims vs. this implementation\n");
    let _ = writeln!(s, "Regenerate with:\n\n```\n{command}\n```\n");
    let _ = writeln!(
        s,
        "Lalish, Morgansen & Tsukamaki, *Decentralized Reactive Collision Avoidance for \
         Multiple Unicycle-Type Vehicles*, ACC 2008. Every claim the paper makes about its \
         simulations (Sec. V, Figs. 5–9) and Theorem 2's bound, beside what our runs measured. \
         **{passed} of {} pass.**\n",
        claims.len()
    );
    let _ = writeln!(s, "| | paper | claim | measured | tolerance | result |");
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    for c in claims {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            c.id,
            c.source,
            escape(c.claim),
            escape(&c.measured),
            escape(&c.tolerance),
            if c.pass { "pass" } else { "**FAIL**" }
        );
    }
    if !notes.is_empty() {
        let _ = writeln!(s, "\n## Notes\n");
        for n in notes {
            let _ = writeln!(s, "- {n}");
        }
    }
    s
}

fn escape(text: &str) -> String {
    text.replace('|', "\\|")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 15: the seed row of claim (b) passed while 31 of its seeds collided before
    /// becoming conflict-free; the table's own cell now counts them.
    #[test]
    fn the_seed_row_counts_collisions_before_conflict_free() {
        let run = |seed, free, collisions| SeedRun {
            seed,
            first_conflict_free_time: free,
            min_separation: Some(1.0),
            collisions,
            closest_start: Some(2.5),
            in_collision_at_end: free.is_none() && collisions > 0,
            relapses: 0,
        };
        let seeds = [
            run(1, Some(1.0), 0),
            run(2, Some(1.5), 2),
            run(3, None, 1),
            run(4, Some(0.5), 0),
        ];
        let claim = seeds_stay_conflict_free(&seeds);
        assert!(claim.pass);
        assert!(
            claim.measured.ends_with(
                "; 2 of the 4 collide before becoming conflict-free (1 of them never become conflict-free)"
            ),
            "{}",
            claim.measured
        );
    }
    use deconflict_sim::VehicleSeries;

    fn rec(t: &[f64], u: &[&[f64]], ud: &[&[f64]]) -> Recording {
        Recording {
            stride: 1,
            t: t.to_vec(),
            vehicles: u
                .iter()
                .zip(ud)
                .enumerate()
                .map(|(i, (u, ud))| VehicleSeries {
                    id: i as u32,
                    u: u.to_vec(),
                    u_desired: ud.to_vec(),
                    follows_desired: u.iter().zip(ud.iter()).map(|(a, b)| a == b).collect(),
                    gamma_plus: vec![0.05; t.len()],
                    gamma_minus: vec![1.0; t.len()],
                    in_conflict: vec![false; t.len()],
                    ..VehicleSeries::default()
                })
                .collect(),
        }
    }

    #[test]
    fn spread_release_and_following() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let r = rec(
            &t,
            &[&[1.0, 0.0, 0.5, 0.3, 0.2], &[1.0, 0.0, 0.5, 0.3, 0.2]],
            &[&[-1.0, -1.0, -1.0, 0.3, 0.2], &[-1.0, -1.0, -1.0, 0.3, 0.1]],
        );
        assert_eq!(max_u_spread(&r), 0.0);
        assert_eq!(control_release_time(&r, 0, 1.0, 0.1), Some(2.0));
        let (first, last, share) = follows_after_sign_change(&r, 1.0).unwrap();
        assert_eq!((first, last), (3.0, 3.0));
        assert_eq!(share, 3.0 / 4.0);
        assert_eq!(quasi_steady_gamma(&r, 0, 0.0, 0.1), Some((0.05, 5)));
    }

    #[test]
    fn median_of_even_and_odd() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), 2.5);
    }
}
