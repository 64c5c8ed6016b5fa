//! Encounter campaigns: the paper's theorems checked on random encounters at scale
//! (`deconflict encounters`, `docs/guarantees.md`).
//!
//! ```text
//! Theorem 1  n ∈ {2,…,5} vehicles, conflict-free start, each following a straight path
//!            (Sec. V, eq. (43)) through the middle of the group  ⇒  no loss of separation
//! Theorem 2  two vehicles, ‖r‖ ≥ d_min (eq. (40)), every bearing and heading, drawn in
//!            conflict, each following its initial heading's path     ⇒  no loss of separation
//! loss       ‖r(t)‖ < d_sep at any t, between samples included (closest_approach_within_step)
//! upper 95 % one-sided Clopper–Pearson bound on the loss rate; 0 losses: 1 − 0.05^(1/N) ≈ 3/N
//! ```
//! Each encounter is drawn from its own SplitMix64 stream (seed, theorem, speeds, index) and
//! simulated alone, one vehicle's control call seeing only the others' states at the step's
//! start (as in the world), until it is **resolved**: every pair conflict-free and
//! separating (from then on Theorem 1 governs, and the Theorem 1 campaign tests that), for
//! Theorem 1 also every vehicle past the middle of its path; or until the time bound
//! (counted as `truncated`). The guarantee monitor ([`deconflict::premises`]) is asked at the
//! start and at the step where a loss begins: a loss while it said the premises held would
//! refute the claim "no loss of separation starts while the monitor says a theorem's
//! premises hold".
//!
//! Encounters are grouped in blocks of [`BLOCK`]; a block is the unit of sharding (`i/n`
//! keeps blocks ≡ i − 1 mod n), of resume (blocks already in `blocks.csv` are skipped) and of
//! parallel work (rayon, reduced in block order: the same bytes for any thread count).
//!
//! ```text
//! DIR/config.json      what is run (a resumed or merged directory must match it)
//! DIR/shard.txt        "all" or "i/n"
//! DIR/blocks.csv       one row per block, in block order
//! DIR/losses.csv       one row per loss of separation, in encounter order
//! DIR/encounters.json  the totals (count, losses, loss_rate_upper_95, …)
//! ```

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use deconflict::pair::Relative;
use deconflict::{premises, Controller, Params, Sensed, Sensing, Vec2, VehicleState};
use deconflict_sim::{
    advance, closest_approach_within_step, write_whole, DesiredController, DirLock, PathFollowing,
    SimError, SplitMix64,
};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::runner::Shard;

/// Encounters per block (the unit of sharding, resume and parallel work).
pub const BLOCK: u64 = 1000;

/// File names inside an encounter directory.
pub const ENCOUNTERS_FILE: &str = "encounters.json";
/// See [`ENCOUNTERS_FILE`].
pub const ENCOUNTER_CONFIG_FILE: &str = "config.json";
/// See [`ENCOUNTERS_FILE`].
pub const BLOCKS_FILE: &str = "blocks.csv";
/// See [`ENCOUNTERS_FILE`].
pub const LOSSES_FILE: &str = "losses.csv";
const SHARD_FILE: &str = "shard.txt";

/// Which theorem's premise the encounters satisfy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Theorem {
    /// Theorem 1: conflict-free multi-vehicle starts.
    #[serde(rename = "1")]
    One,
    /// Theorem 2: two vehicles at least d_min apart, in conflict.
    #[serde(rename = "2")]
    Two,
}

impl core::str::FromStr for Theorem {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "1" => Ok(Theorem::One),
            "2" => Ok(Theorem::Two),
            other => Err(format!("theorem {other:?}: expected 1 or 2")),
        }
    }
}

/// The speeds of an encounter's vehicles.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Speeds {
    /// Every vehicle at v = 1 (the paper's homogeneous group, Sec. II).
    Equal,
    /// Each vehicle at a speed drawn uniformly in [0.5, 2]: outside the theorems (Sec. II
    /// assumes one v), reported as a class of its own.
    Unequal,
}

impl core::str::FromStr for Speeds {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "equal" => Ok(Speeds::Equal),
            "unequal" => Ok(Speeds::Unequal),
            other => Err(format!("speeds {other:?}: expected equal or unequal")),
        }
    }
}

/// What an encounter campaign runs (`DIR/config.json`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EncounterSpec {
    /// Which theorem's premise the starts satisfy.
    pub theorem: Theorem,
    /// Equal speeds (inside the theorems) or unequal (a separate class).
    pub speeds: Speeds,
    /// Number of encounters N (≥ 1).
    pub count: u64,
    /// Control and integration step Δt, s (> 0). Default 0.01 (the paper's figures).
    pub dt: f64,
    /// ε of eq. (27), rad (> 0). Default 0.1.
    pub epsilon: f64,
    /// Seed of the draws.
    pub seed: u64,
    /// Widen ε to at least 4 u_max Δt, so that Δt is within the discrete-time bound
    /// ([`deconflict::discrete_step_bound`], `docs/guarantees.md`).
    pub dt_margin: bool,
}

impl Default for EncounterSpec {
    fn default() -> Self {
        EncounterSpec {
            theorem: Theorem::Two,
            speeds: Speeds::Equal,
            count: 1000,
            dt: 0.01,
            epsilon: 0.1,
            seed: 1,
            dt_margin: false,
        }
    }
}

impl EncounterSpec {
    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<(), SimError> {
        if self.count == 0 {
            return Err(SimError::invalid("count", "0 must be >= 1"));
        }
        if !(self.dt.is_finite() && self.dt > 0.0 && self.dt <= 1.0) {
            return Err(SimError::invalid(
                "dt",
                format!("{} must be finite, > 0 and <= 1", self.dt),
            ));
        }
        self.params().map(drop)
    }

    /// The controller's parameters: the paper's (Sec. V) with this ε, widened by
    /// `dt_margin`.
    pub fn params(&self) -> Result<Params, SimError> {
        let params = Params {
            epsilon: self.epsilon,
            ..Params::default()
        }
        .validated()
        .map_err(|e| SimError::law("epsilon", e))?;
        if !self.dt_margin {
            return Ok(params);
        }
        deconflict::dt_margin_params(&params, self.dt).map_err(|e| SimError::law("dt_margin", e))
    }

    /// Number of blocks.
    pub fn blocks(&self) -> u64 {
        self.count.div_ceil(BLOCK)
    }

    /// The time bound of an encounter, s.
    fn horizon(&self, radius: f64) -> f64 {
        match self.theorem {
            Theorem::One => 2.0 * radius + 10.0,
            Theorem::Two => 60.0,
        }
    }
}

/// One vehicle of an encounter: start and desired path (eq. (43)).
#[derive(Clone, Copy, Debug)]
struct Member {
    state: VehicleState,
    path: PathFollowing,
    /// For Theorem 1, the middle of the path the vehicle must pass before it is resolved.
    aim: Option<Vec2>,
}

/// A drawn encounter.
#[derive(Clone, Debug)]
struct Drawn {
    members: Vec<Member>,
    /// Radius of the region it was drawn in (for the time bound).
    radius: f64,
}

/// The stream of encounter `index`.
fn stream(spec: &EncounterSpec, index: u64) -> SplitMix64 {
    let mut mix = SplitMix64::new(spec.seed ^ 0x5EED_0000_0000_0000);
    let theorem = match spec.theorem {
        Theorem::One => 1,
        Theorem::Two => 2,
    };
    let speeds = match spec.speeds {
        Speeds::Equal => 0,
        Speeds::Unequal => 1,
    };
    let base = mix.next_u64() ^ (theorem << 62) ^ (speeds << 61);
    SplitMix64::new(base ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15))
}

fn speed(rng: &mut SplitMix64, speeds: Speeds) -> f64 {
    match speeds {
        Speeds::Equal => 1.0,
        Speeds::Unequal => rng.range(0.5, 2.0),
    }
}

/// The pair of `a` and `b` is in conflict (Definition 2) or colliding, with the monitor's
/// relative-speed floor.
fn conflicted(a: &VehicleState, b: &VehicleState, d_sep: f64) -> bool {
    let rel = Relative::between(a, b);
    if rel.is_collision(d_sep) {
        return true;
    }
    let floor = deconflict::MONITOR_SPEED_FLOOR * (a.speed + b.speed);
    rel.velocity.length() > floor && rel.is_conflict(d_sep)
}

fn draw(spec: &EncounterSpec, params: &Params, index: u64) -> Drawn {
    let mut rng = stream(spec, index);
    let d_sep = params.d_sep;
    let tau = core::f64::consts::TAU;
    match spec.theorem {
        Theorem::Two => {
            let (v_i, v_j) = (speed(&mut rng, spec.speeds), speed(&mut rng, spec.speeds));
            let v = 0.5 * (v_i + v_j);
            let d_min = d_sep * (4.0 * v / (params.u_max * d_sep) + 1.0).sqrt();
            let distance = rng.range(d_min, d_min + 2.0 * d_sep);
            let bearing = rng.range(0.0, tau);
            let mut own = VehicleState {
                position: Vec2::new(0.0, 0.0),
                heading: rng.range(0.0, tau),
                speed: v_i,
            };
            let mut other = VehicleState {
                position: Vec2::from_angle(bearing) * distance,
                heading: rng.range(0.0, tau),
                speed: v_j,
            };
            // In conflict: both headings redrawn until the pair is (at most 256 tries; about
            // one draw in ten is a conflict, the rare rest stay as drawn).
            for _ in 0..256 {
                if conflicted(&own, &other, d_sep) {
                    break;
                }
                own.heading = rng.range(0.0, tau);
                other.heading = rng.range(0.0, tau);
            }
            let members = [own, other]
                .into_iter()
                .map(|state| Member {
                    state,
                    path: PathFollowing::paper(&state),
                    aim: None,
                })
                .collect();
            Drawn {
                members,
                radius: distance,
            }
        }
        Theorem::One => {
            let n = 2 + (rng.next_u64() % 4) as usize;
            let radius = d_sep * (1.0 + 1.2 * (n as f64).sqrt());
            let mut members: Vec<Member> = Vec::with_capacity(n);
            let point = |rng: &mut SplitMix64, r: f64| {
                let rho = r * rng.unit().sqrt();
                Vec2::from_angle(rng.range(0.0, tau)) * rho
            };
            let mut tries = 0;
            while members.len() < n && tries < 1000 {
                tries += 1;
                let state = VehicleState {
                    position: point(&mut rng, radius),
                    heading: rng.range(0.0, tau),
                    speed: speed(&mut rng, spec.speeds),
                };
                if members.iter().any(|m| conflicted(&m.state, &state, d_sep)) {
                    continue;
                }
                let aim = point(&mut rng, radius / 3.0);
                let path_heading = (aim - state.position).angle();
                members.push(Member {
                    state,
                    path: PathFollowing {
                        origin: state.position,
                        heading: path_heading,
                        ..PathFollowing::paper(&state)
                    },
                    aim: Some(aim),
                });
            }
            Drawn { members, radius }
        }
    }
}

/// A loss of separation in one encounter (the first one).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LossRow {
    /// Encounter index.
    pub encounter: u64,
    /// Vehicles in the encounter.
    pub vehicles: usize,
    /// When the pair first came closer than d_sep, s.
    pub time: f64,
    /// The closest approach of the encounter, units (< d_sep).
    pub min_separation: f64,
    /// The monitor said the theorem's premises held for every vehicle at the start.
    pub premise_at_start: bool,
    /// The monitor said the premises held for every vehicle at the sample where the loss
    /// began.
    pub premise_at_loss: bool,
    /// Δt was within the discrete-time bound.
    pub dt_within_bound: bool,
}

/// What one encounter did.
#[derive(Clone, Debug)]
struct Outcome {
    steps: u64,
    truncated: bool,
    started_in_conflict: bool,
    premise_at_start: bool,
    min_separation: f64,
    loss: Option<LossRow>,
}

/// Reusable buffers of one worker.
struct Scratch {
    controller: Controller,
    states: Vec<VehicleState>,
    sensed: Vec<Sensed>,
    u: Vec<f64>,
}

/// Whether the monitor says `theorem`'s premises hold for every vehicle of `states`.
fn monitor_holds(
    theorem: Theorem,
    states: &[VehicleState],
    sensed: &[Sensed],
    params: &Params,
    dt: f64,
) -> Result<bool, SimError> {
    for (i, own) in states.iter().enumerate() {
        let p = premises(own, Sensing::shared(sensed, i), params, Some(dt))
            .map_err(|e| SimError::law("monitor", e))?;
        let holds = match theorem {
            Theorem::One => p.theorem1(),
            Theorem::Two => p.theorem2(),
        };
        if !holds {
            return Ok(false);
        }
    }
    Ok(true)
}

fn simulate(
    spec: &EncounterSpec,
    params: &Params,
    index: u64,
    s: &mut Scratch,
) -> Result<Outcome, SimError> {
    let drawn = draw(spec, params, index);
    let (dt, d_sep) = (spec.dt, params.d_sep);
    let n = drawn.members.len();
    s.states.clear();
    s.states.extend(drawn.members.iter().map(|m| m.state));
    s.u.clear();
    s.u.resize(n, 0.0);
    let sense = |states: &[VehicleState], sensed: &mut Vec<Sensed>| {
        sensed.clear();
        sensed.extend(states.iter().map(|st| Sensed::new(st, d_sep)));
    };
    sense(&s.states, &mut s.sensed);
    let premise_at_start = monitor_holds(spec.theorem, &s.states, &s.sensed, params, dt)?;
    let started_in_conflict =
        (0..n).any(|i| (i + 1..n).any(|j| conflicted(&s.states[i], &s.states[j], d_sep)));
    let total = (spec.horizon(drawn.radius) / dt).ceil() as u64;
    let dt_within_bound = dt <= deconflict::discrete_step_bound(params).unwrap_or(0.0);
    let mut min_separation = f64::INFINITY;
    let mut loss: Option<LossRow> = None;
    let mut step = 0u64;
    let mut truncated = true;
    while step < total {
        // Resolved: every pair conflict-free and separating, every vehicle past its aim.
        let mut resolved = drawn.members.iter().zip(&s.states).all(|(m, st)| {
            m.aim
                .is_none_or(|a| Vec2::from_angle(m.path.heading).dot(st.position - a) > 0.0)
        });
        for i in 0..n {
            for j in i + 1..n {
                let (a, b) = (&s.states[i], &s.states[j]);
                let r = b.position - a.position;
                min_separation = min_separation.min(r.length());
                if resolved {
                    let separating = r.dot(s.sensed[j].velocity() - s.sensed[i].velocity()) > 0.0;
                    resolved = separating && !conflicted(a, b, d_sep);
                }
            }
        }
        if resolved {
            truncated = false;
            break;
        }
        let t = step as f64 * dt;
        for i in 0..n {
            let own = &s.states[i];
            let u_d = drawn.members[i].path.desired(own, t);
            let decision = s
                .controller
                .decide(own, u_d, Sensing::shared(&s.sensed, i))
                .map_err(|e| SimError::law(format!("encounter {index}, vehicle {i}"), e))?;
            s.u[i] = decision.u;
        }
        // Losses inside the coming step (exact arcs) or at its end.
        let mut began = false;
        for i in 0..n {
            for j in i + 1..n {
                let (a, b) = (&s.states[i], &s.states[j]);
                let d = (b.position - a.position).length();
                if d - (a.speed + b.speed) * dt >= min_separation.min(d_sep) {
                    continue;
                }
                let end =
                    (advance(b, s.u[j], dt).position - advance(a, s.u[i], dt).position).length();
                let inside = closest_approach_within_step(a, s.u[i], b, s.u[j], dt)
                    .map_or(end, |h| h.distance.min(end));
                min_separation = min_separation.min(inside);
                if d >= d_sep && inside < d_sep {
                    began = true;
                }
            }
        }
        if began && loss.is_none() {
            let premise_at_loss = monitor_holds(spec.theorem, &s.states, &s.sensed, params, dt)?;
            loss = Some(LossRow {
                encounter: index,
                vehicles: n,
                time: t,
                min_separation: f64::NAN,
                premise_at_start,
                premise_at_loss,
                dt_within_bound,
            });
        }
        for i in 0..n {
            s.states[i] = advance(&s.states[i], s.u[i], dt);
        }
        sense(&s.states, &mut s.sensed);
        step += 1;
    }
    if let Some(l) = loss.as_mut() {
        l.min_separation = min_separation;
    }
    Ok(Outcome {
        steps: step,
        truncated,
        started_in_conflict,
        premise_at_start,
        min_separation,
        loss,
    })
}

/// One row of blocks.csv: the totals of one block of encounters.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BlockRow {
    /// Block index b (encounters b·BLOCK … ).
    pub block: u64,
    /// Encounters in the block.
    pub count: u64,
    /// Encounters with a loss of separation.
    pub losses: u64,
    /// Losses where the monitor said the premises held at the start.
    pub losses_premise_at_start: u64,
    /// Losses where the monitor said the premises held where the loss began.
    pub losses_premise_at_loss: u64,
    /// Encounters whose start the monitor did not accept (should be 0 at Δt within bound).
    pub premise_rejected: u64,
    /// Encounters that started in conflict.
    pub started_in_conflict: u64,
    /// Encounters stopped by the time bound before they were resolved.
    pub truncated: u64,
    /// Control steps simulated (one per encounter instant).
    pub steps: u64,
    /// The closest approach in the block, units.
    pub min_separation: f64,
    /// The encounter of that closest approach.
    pub min_separation_encounter: u64,
}

fn run_block(spec: &EncounterSpec, block: u64) -> Result<(BlockRow, Vec<LossRow>), SimError> {
    let params = spec.params()?;
    let mut scratch = Scratch {
        controller: Controller::new(params).map_err(|e| SimError::law("params", e))?,
        states: Vec::new(),
        sensed: Vec::new(),
        u: Vec::new(),
    };
    let first = block * BLOCK;
    let last = ((block + 1) * BLOCK).min(spec.count);
    let mut row = BlockRow {
        block,
        min_separation: f64::INFINITY,
        ..BlockRow::default()
    };
    let mut losses = Vec::new();
    for index in first..last {
        let o = simulate(spec, &params, index, &mut scratch)?;
        row.count += 1;
        row.steps += o.steps;
        row.truncated += u64::from(o.truncated);
        row.started_in_conflict += u64::from(o.started_in_conflict);
        row.premise_rejected += u64::from(!o.premise_at_start);
        if o.min_separation < row.min_separation {
            row.min_separation = o.min_separation;
            row.min_separation_encounter = index;
        }
        if let Some(l) = o.loss {
            row.losses += 1;
            row.losses_premise_at_start += u64::from(l.premise_at_start);
            row.losses_premise_at_loss += u64::from(l.premise_at_loss);
            losses.push(l);
        }
    }
    Ok((row, losses))
}

/// The exact one-sided upper 1 − `alpha` Clopper–Pearson bound on a binomial rate after
/// `losses` events in `count` trials: the p with P(X ≤ losses; count, p) = alpha. With no
/// event it is 1 − alpha^(1/count) (≈ 3/count for alpha = 0.05). 1 when losses ≥ count,
/// NaN for count = 0.
pub fn clopper_pearson_upper(losses: u64, count: u64, alpha: f64) -> f64 {
    if count == 0 {
        return f64::NAN;
    }
    if losses >= count {
        return 1.0;
    }
    if losses == 0 {
        return 1.0 - alpha.powf(1.0 / count as f64);
    }
    let (k, n) = (losses, count as f64);
    // ln P(X ≤ k; n, p), summed in log space from the pmf's recurrence.
    let log_cdf = |p: f64| {
        let (lp, lq) = (p.ln(), (-p).ln_1p());
        let mut term = n * lq;
        let (mut max, mut terms) = (term, Vec::with_capacity(k as usize + 1));
        terms.push(term);
        for i in 0..k {
            let i = i as f64;
            term += ((n - i) / (i + 1.0)).ln() + lp - lq;
            terms.push(term);
            max = max.max(term);
        }
        max + terms.iter().map(|t| (t - max).exp()).sum::<f64>().ln()
    };
    let target = alpha.ln();
    let (mut lo, mut hi) = (k as f64 / n, 1.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if log_cdf(mid) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

/// The totals of an encounter campaign (`DIR/encounters.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EncounterSummary {
    /// What was run.
    pub spec: EncounterSpec,
    /// "all" or the shard i/n this directory holds.
    pub shard: String,
    /// Encounters simulated (of `spec.count`; fewer in a shard or an interrupted run).
    pub count: u64,
    /// Encounters with a loss of separation (‖r‖ < d_sep at any t, between samples too).
    pub losses: u64,
    /// The exact one-sided 95 % Clopper–Pearson upper bound on the loss rate.
    pub loss_rate_upper_95: f64,
    /// Losses that began while the monitor said the premises held at the start.
    pub losses_premise_at_start: u64,
    /// Losses that began at a sample where the monitor said the premises held.
    pub losses_premise_at_loss: u64,
    /// Encounters whose start the monitor did not accept.
    pub premise_rejected: u64,
    /// Encounters that started in conflict.
    pub started_in_conflict: u64,
    /// Encounters stopped by the time bound before they were resolved.
    pub truncated: u64,
    /// Control steps simulated.
    pub steps: u64,
    /// The closest approach over all encounters, units.
    pub min_separation: f64,
    /// The encounter of that closest approach.
    pub min_separation_encounter: u64,
    /// d_sep − min_separation when positive (the worst separation loss), else 0.
    pub worst_loss: f64,
    /// d_sep, units.
    pub d_sep: f64,
    /// ε the controller used (after `dt_margin`), rad.
    pub epsilon: f64,
    /// The discrete-time bound ε / (4 u_max), s.
    pub dt_bound: f64,
}

impl EncounterSummary {
    fn new(spec: &EncounterSpec, shard: String, rows: &[BlockRow]) -> Result<Self, SimError> {
        let params = spec.params()?;
        let sum = |f: fn(&BlockRow) -> u64| rows.iter().map(f).sum::<u64>();
        let count = sum(|r| r.count);
        let losses = sum(|r| r.losses);
        let (mut min_separation, mut min_separation_encounter) = (f64::INFINITY, 0);
        for r in rows {
            if r.min_separation < min_separation {
                (min_separation, min_separation_encounter) =
                    (r.min_separation, r.min_separation_encounter);
            }
        }
        Ok(EncounterSummary {
            spec: *spec,
            shard,
            count,
            losses,
            loss_rate_upper_95: clopper_pearson_upper(losses, count, 0.05),
            losses_premise_at_start: sum(|r| r.losses_premise_at_start),
            losses_premise_at_loss: sum(|r| r.losses_premise_at_loss),
            premise_rejected: sum(|r| r.premise_rejected),
            started_in_conflict: sum(|r| r.started_in_conflict),
            truncated: sum(|r| r.truncated),
            steps: sum(|r| r.steps),
            min_separation,
            min_separation_encounter,
            worst_loss: (params.d_sep - min_separation).max(0.0),
            d_sep: params.d_sep,
            epsilon: params.epsilon,
            dt_bound: deconflict::discrete_step_bound(&params)
                .map_err(|e| SimError::law("params", e))?,
        })
    }

    /// The one-screen summary `deconflict encounters` prints.
    pub fn text(&self) -> String {
        let s = &self.spec;
        let theorem = match s.theorem {
            Theorem::One => "1 (conflict-free starts, 2-5 vehicles)",
            Theorem::Two => "2 (two vehicles >= d_min apart, in conflict)",
        };
        let speeds = match s.speeds {
            Speeds::Equal => "equal (inside the theorem)",
            Speeds::Unequal => "unequal, 0.5-2 (outside the theorem: a separate class)",
        };
        let within = if s.dt <= self.dt_bound {
            "within"
        } else {
            "ABOVE"
        };
        format!(
            "encounters: theorem {theorem}\n\
             speeds: {speeds}; dt = {} s ({within} the bound eps/(4 u_max) = {} s); eps = {}{}; seed {}; shard {}\n\
             encounters: {} of {} ({} started in conflict, {} hit the time bound)\n\
             losses of separation: {} (upper 95 % bound on the rate: {:.3e})\n\
             losses while the monitor said the premises held: {} at the start, {} where the loss began\n\
             starts the monitor rejected: {}\n\
             closest approach: {:.6} (d_sep {}; encounter {}); worst loss {:.6}\n\
             control steps: {}\n",
            s.dt,
            self.dt_bound,
            self.epsilon,
            if s.dt_margin { " (dt margin)" } else { "" },
            s.seed,
            self.shard,
            self.count,
            s.count,
            self.started_in_conflict,
            self.truncated,
            self.losses,
            self.loss_rate_upper_95,
            self.losses_premise_at_start,
            self.losses_premise_at_loss,
            self.premise_rejected,
            self.min_separation,
            self.d_sep,
            self.min_separation_encounter,
            self.worst_loss,
            self.steps,
        )
    }
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> SimError + '_ {
    move |source| SimError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn csv_line<T: Serialize>(row: &T) -> String {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    w.serialize(row).expect("a row serializes");
    String::from_utf8(w.into_inner().expect("in memory")).expect("csv is UTF-8")
}

fn csv_header<T: Serialize + Default>() -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(T::default()).expect("a default row serializes");
    let text = String::from_utf8(w.into_inner().expect("in memory")).expect("csv is UTF-8");
    text.lines().next().unwrap_or_default().to_string()
}

/// Reads a CSV file of `T` rows written by this module; a missing file is no rows, a
/// half-written last line (an interrupted run) is dropped.
fn read_rows<T: Serialize + Default + for<'de> Deserialize<'de>>(
    path: &Path,
) -> Result<Vec<T>, SimError> {
    let mut text = String::new();
    match File::open(path) {
        Ok(mut f) => f.read_to_string(&mut text).map_err(io_err(path))?,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(io_err(path)(e)),
    };
    if !text.ends_with('\n') {
        text.truncate(text.rfind('\n').map_or(0, |k| k + 1));
    }
    let header = csv_header::<T>();
    match text.lines().next() {
        None => return Ok(Vec::new()),
        Some(h) if h == header => {}
        Some(h) => {
            return Err(SimError::file(
                path,
                format!("unexpected header {h:?} (expected {header:?}); use a new directory"),
            ))
        }
    }
    csv::Reader::from_reader(text.as_bytes())
        .deserialize()
        .enumerate()
        .map(|(k, r)| r.map_err(|e| SimError::file(path, format!("row {}: {e}", k + 2))))
        .collect()
}

fn rows_text<T: Serialize + Default>(rows: &[T]) -> String {
    let mut text = csv_header::<T>();
    text.push('\n');
    for r in rows {
        text.push_str(&csv_line(r));
    }
    text
}

fn spec_text(spec: &EncounterSpec) -> String {
    let mut text = serde_json::to_string_pretty(spec).expect("a spec serializes");
    text.push('\n');
    text
}

/// Prepares DIR: creates it or checks that it holds `spec` and `shard_text`; returns the
/// blocks and losses already there (a block without its losses is dropped and redone).
fn prepare(
    spec: &EncounterSpec,
    dir: &Path,
    shard_text: &str,
) -> Result<(Vec<BlockRow>, Vec<LossRow>), SimError> {
    let config = dir.join(ENCOUNTER_CONFIG_FILE);
    let shard = dir.join(SHARD_FILE);
    match std::fs::read_to_string(&config) {
        Ok(existing) => {
            if existing != spec_text(spec) {
                return Err(SimError::file(
                    &config,
                    "holds a different encounter campaign; use a new --out directory",
                ));
            }
            let held = std::fs::read_to_string(&shard).unwrap_or_default();
            if held.trim() != shard_text {
                return Err(SimError::file(
                    &shard,
                    format!(
                        "this directory holds shard {:?}, not {shard_text:?}",
                        held.trim()
                    ),
                ));
            }
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            write_whole(&config, spec_text(spec).as_bytes())?;
            write_whole(&shard, format!("{shard_text}\n").as_bytes())?;
        }
        Err(e) => return Err(io_err(&config)(e)),
    }
    let blocks: Vec<BlockRow> = read_rows(&dir.join(BLOCKS_FILE))?;
    let losses: Vec<LossRow> = read_rows(&dir.join(LOSSES_FILE))?;
    // Losses are written before their block's row: keep the blocks whose losses are all
    // there, and the losses of kept blocks.
    let mut kept = Vec::new();
    for b in blocks {
        let have = losses
            .iter()
            .filter(|l| l.encounter / BLOCK == b.block)
            .count() as u64;
        if have == b.losses {
            kept.push(b);
        }
    }
    let done: std::collections::BTreeSet<u64> = kept.iter().map(|b| b.block).collect();
    let losses: Vec<LossRow> = losses
        .into_iter()
        .filter(|l| done.contains(&(l.encounter / BLOCK)))
        .collect();
    write_whole(&dir.join(BLOCKS_FILE), rows_text(&kept).as_bytes())?;
    write_whole(&dir.join(LOSSES_FILE), rows_text(&losses).as_bytes())?;
    Ok((kept, losses))
}

/// What [`run_encounters`] did.
#[derive(Clone, Debug)]
pub struct EncounterOutcome {
    /// Blocks in the shard.
    pub planned: u64,
    /// Blocks already done (resumed).
    pub skipped: u64,
    /// The totals written to encounters.json.
    pub summary: EncounterSummary,
}

/// Runs an encounter campaign (or a shard of it) into `dir` on the current rayon pool,
/// skipping blocks already there; `progress(done, planned)` after each batch of blocks.
/// Writes encounters.json at the end.
pub fn run_encounters(
    spec: &EncounterSpec,
    dir: &Path,
    shard: Option<Shard>,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<EncounterOutcome, SimError> {
    spec.validate()?;
    let shard_text = shard.map_or_else(|| "all".to_string(), |s| s.to_string());
    let _lock = DirLock::acquire(dir)?;
    let (mut blocks, _) = prepare(spec, dir, &shard_text)?;
    let done: std::collections::BTreeSet<u64> = blocks.iter().map(|b| b.block).collect();
    let planned: Vec<u64> = (0..spec.blocks())
        .filter(|&b| shard.is_none_or(|s| s.owns(b as usize)))
        .collect();
    let todo: Vec<u64> = planned
        .iter()
        .copied()
        .filter(|b| !done.contains(b))
        .collect();
    let skipped = (planned.len() - todo.len()) as u64;
    let open = |name: &str| {
        let path = dir.join(name);
        OpenOptions::new()
            .append(true)
            .open(&path)
            .map_err(io_err(&path))
            .map(|f| (f, path))
    };
    let (mut block_file, block_path) = open(BLOCKS_FILE)?;
    let (mut loss_file, loss_path) = open(LOSSES_FILE)?;
    let batch = 4 * rayon::current_num_threads().max(1);
    let mut finished = skipped;
    progress(finished, planned.len() as u64);
    for chunk in todo.chunks(batch) {
        let results: Vec<Result<(BlockRow, Vec<LossRow>), SimError>> =
            chunk.par_iter().map(|&b| run_block(spec, b)).collect();
        for result in results {
            let (row, losses) = result?;
            let mut text = String::new();
            for l in &losses {
                text.push_str(&csv_line(l));
            }
            loss_file
                .write_all(text.as_bytes())
                .and_then(|()| loss_file.flush())
                .map_err(io_err(&loss_path))?;
            block_file
                .write_all(csv_line(&row).as_bytes())
                .and_then(|()| block_file.flush())
                .map_err(io_err(&block_path))?;
            blocks.push(row);
        }
        finished += chunk.len() as u64;
        progress(finished, planned.len() as u64);
    }
    blocks.sort_by_key(|b| b.block);
    let summary = EncounterSummary::new(spec, shard_text, &blocks)?;
    write_summary(&summary, dir)?;
    Ok(EncounterOutcome {
        planned: planned.len() as u64,
        skipped,
        summary,
    })
}

fn write_summary(summary: &EncounterSummary, dir: &Path) -> Result<(), SimError> {
    let mut json = serde_json::to_string_pretty(summary).expect("a summary serializes");
    json.push('\n');
    write_whole(&dir.join(ENCOUNTERS_FILE), json.as_bytes())
}

/// Unites encounter directories (shards, or interrupted copies) into `out`: the campaigns
/// must be identical, a block present in several inputs must have identical rows. Writes
/// `out/blocks.csv`, `out/losses.csv`, `out/config.json` and `out/encounters.json`; the
/// result is the same bytes as one unsharded run's.
pub fn merge_encounters(inputs: &[PathBuf], out: &Path) -> Result<EncounterSummary, SimError> {
    let first = inputs
        .first()
        .ok_or_else(|| SimError::invalid("merge", "no input directory"))?;
    let read_spec = |dir: &Path| {
        let p = dir.join(ENCOUNTER_CONFIG_FILE);
        let text = std::fs::read_to_string(&p).map_err(io_err(&p))?;
        serde_json::from_str::<EncounterSpec>(&text)
            .map_err(|e| SimError::file(&p, e.to_string()))
            .map(|s| (s, text))
    };
    let (spec, text) = read_spec(first)?;
    let mut blocks: BTreeMap<u64, BlockRow> = BTreeMap::new();
    let mut losses: BTreeMap<u64, LossRow> = BTreeMap::new();
    for dir in inputs {
        let (_, other) = read_spec(dir)?;
        if other != text {
            return Err(SimError::file(
                dir.join(ENCOUNTER_CONFIG_FILE),
                format!(
                    "differs from {}",
                    first.join(ENCOUNTER_CONFIG_FILE).display()
                ),
            ));
        }
        let path = dir.join(BLOCKS_FILE);
        for b in read_rows::<BlockRow>(&path)? {
            if blocks.get(&b.block).is_some_and(|x| *x != b) {
                return Err(SimError::file(
                    &path,
                    format!(
                        "block {} differs from the same block in another input",
                        b.block
                    ),
                ));
            }
            blocks.insert(b.block, b);
        }
        for l in read_rows::<LossRow>(&dir.join(LOSSES_FILE))? {
            losses.insert(l.encounter, l);
        }
    }
    if let Ok(target) = out.canonicalize() {
        if inputs
            .iter()
            .any(|d| d.canonicalize().is_ok_and(|d| d == target))
        {
            return Err(SimError::invalid(
                "out",
                "is also an input of the merge; merge into a new directory",
            ));
        }
    }
    let _lock = DirLock::acquire(out)?;
    let blocks: Vec<BlockRow> = blocks.into_values().collect();
    let losses: Vec<LossRow> = losses
        .into_values()
        .filter(|l| blocks.iter().any(|b| b.block == l.encounter / BLOCK))
        .collect();
    write_whole(&out.join(ENCOUNTER_CONFIG_FILE), text.as_bytes())?;
    write_whole(&out.join(SHARD_FILE), b"all\n")?;
    write_whole(&out.join(BLOCKS_FILE), rows_text(&blocks).as_bytes())?;
    write_whole(&out.join(LOSSES_FILE), rows_text(&losses).as_bytes())?;
    let summary = EncounterSummary::new(&spec, "all".to_string(), &blocks)?;
    write_summary(&summary, out)?;
    Ok(summary)
}
