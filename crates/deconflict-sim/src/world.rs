//! The n-vehicle world: decentralized sensing, one control call per vehicle, exact
//! integration of eq. (1) under zero-order hold.
//!
//! Each step, every vehicle's policy sees only the states of the others at the start of the
//! step (what it senses) — never another vehicle's decision. Commands are computed in
//! parallel (rayon); each vehicle's result depends only on the snapshot, so the output is
//! bit-identical whatever the number of threads.

use deconflict::{Heading, Params, Sensed, Sensing, Vec2, VehicleState};
use rayon::prelude::*;

use std::sync::Mutex;

use crate::desired::{Desired, DesiredController};
use crate::error::SimError;
use crate::grid::Grid;
use crate::integrate::{advance, closest_approach_within_step};
use crate::metrics::{observe_item, Accumulator, Metrics, PairObservation, Scan};
use crate::policy::{command, Avoidance, Command, Deconflict, Scratch};
use crate::sensor::{perceive, SensorModel, SensorState};
use crate::vehicle::{for_each_chunk, CHUNK};
pub use crate::vehicle::{Vehicle, VehicleStep};

/// Simulation settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Controller parameters (d_sep is the default pair separation).
    pub params: Params,
    /// Time step Δt, s (> 0). Paper figures: 0.01.
    pub dt: f64,
    /// Duration, s: 0 (the initial state alone) or at least Δt. The run flies
    /// round(duration / Δt) whole steps; the `deconflict run` summary says so when that is
    /// not the duration.
    pub duration: f64,
    /// Sensing range R: `None` = everyone senses everyone (the paper).
    pub sensing_range: Option<f64>,
}

impl Settings {
    /// Checks every setting, naming the field of the first bad one; the number of steps
    /// the duration takes (Δt rounds it, at most 10⁹).
    pub fn validate(&self) -> Result<usize, SimError> {
        self.params
            .validate()
            .map_err(|e| SimError::law("params", e))?;
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(SimError::invalid(
                "dt",
                format!("{} must be finite and > 0", self.dt),
            ));
        }
        if !(self.duration.is_finite() && self.duration >= 0.0) {
            return Err(SimError::invalid(
                "duration",
                format!("{} must be finite and >= 0", self.duration),
            ));
        }
        if let Some(r) = self.sensing_range {
            if !(r.is_finite() && r > 0.0) {
                return Err(SimError::invalid(
                    "sensing_range",
                    format!("{r} must be finite and > 0"),
                ));
            }
        }
        // The run flies round(duration / dt) steps of dt: a duration shorter than one step
        // would be reported as flown but round to a step of another length (or to none).
        if self.duration > 0.0 && self.duration < self.dt {
            return Err(SimError::invalid(
                "duration",
                format!(
                    "{} is shorter than one time step (dt = {}): give a duration of at least dt, or 0 for the initial state alone",
                    self.duration, self.dt
                ),
            ));
        }
        let steps_f = (self.duration / self.dt).round();
        if steps_f > 1e9 {
            return Err(SimError::invalid(
                "duration",
                "more than 1e9 steps".to_string(),
            ));
        }
        Ok(steps_f as usize)
    }
}

/// Checks the vehicles of a world with sensing range `range`: valid starts and radii,
/// distinct ids, and a range no shorter than the widest pair separation (collisions are
/// observed among sensed pairs).
fn check_vehicles(vehicles: &[Vehicle], range: Option<f64>) -> Result<(), SimError> {
    let mut ids = std::collections::HashSet::new();
    for v in vehicles {
        v.start
            .validate()
            .map_err(|e| SimError::law(format!("vehicle {}", v.id), e))?;
        if !(v.radius.is_finite() && v.radius > 0.0) {
            return Err(SimError::invalid(
                format!("vehicle {}", v.id),
                format!("radius = {} must be finite and > 0", v.radius),
            ));
        }
        if !ids.insert(v.id) {
            return Err(SimError::invalid(
                "id",
                format!("duplicate vehicle id {}", v.id),
            ));
        }
    }
    if let Some(r) = range {
        // Collisions (Definition 1) are observed among sensed pairs, so a range below a
        // pair's separation would leave collisions between vehicles out of range uncounted.
        let (mut first, mut second) = (0.0f64, 0.0f64);
        for v in vehicles {
            if v.radius > first {
                (first, second) = (v.radius, first);
            } else if v.radius > second {
                second = v.radius;
            }
        }
        let widest = first + second;
        if vehicles.len() >= 2 && r < widest {
            return Err(SimError::invalid(
                "sensing_range",
                format!(
                    "{r} is below the largest pair separation {widest} (sum of the two \
                         largest radii): collisions between vehicles out of range would go \
                         uncounted; use a range of at least {widest}"
                ),
            ));
        }
    }
    Ok(())
}

/// The state of [`World::keep_spatial_order`].
#[derive(Debug)]
struct SpatialOrder {
    /// Restore the spatial order during the run.
    keep: bool,
    /// Step of the last sort into spatial order (construction: 0).
    sorted_at: usize,
    /// The largest speed (speeds are constant).
    fastest: f64,
    /// How many times the storage order changed during the run.
    reorders: u64,
}

/// A running simulation.
///
/// Vehicles are identified by id; positions in [`World::vehicles`], [`World::states`] and
/// [`World::steps`] are storage order, which for large worlds with a sensing range is
/// spatial: sorted by grid cell at construction, and again as they fly with
/// [`World::keep_spatial_order`].
#[derive(Debug)]
pub struct World {
    settings: Settings,
    vehicles: Vec<Vehicle>,
    states: Vec<VehicleState>,
    steps: Vec<VehicleStep>,
    policy: Box<dyn Avoidance>,
    grid: Grid,
    step_index: usize,
    total_steps: usize,
    metrics: Metrics,
    warnings: Vec<String>,
    /// Buffers for the work items running at once (one per thread, not per item), taken
    /// and returned by each item.
    workers: Mutex<Vec<Worker>>,
    /// Each vehicle's heading and e(ψ) at the current step, computed before the neighbour
    /// pass: one `sin_cos` per vehicle, not one per pair, and none in the control call. A
    /// pair's [`Sensed`] entry is built from the state and this (24 bytes per vehicle
    /// instead of a 56-byte entry).
    headings: Vec<Heading>,
    /// With all-to-all sensing and equal radii, the one list everyone senses, each vehicle
    /// skipping its own entry (empty otherwise).
    sensed: Vec<Sensed>,
    /// The separation of every pair, when all radii are equal.
    pair_d_sep: Option<f64>,
    /// Twice the largest radius: no pair's separation is larger.
    widest_pair: f64,
    /// Some vehicle's desired controller keeps mission progress ([`keeps_progress`]).
    advances: bool,
    /// Colliding-pair runs of this step: (first vehicle, worker, start, end).
    segments: Vec<(usize, usize, usize, usize)>,
    /// The swept closest approach of each of the workers' close pairs, in worker order
    /// (NaN: none inside the step; see [`World::sweep_close_pairs`]).
    approaches: Vec<f64>,
    /// Pairs found inside their separation only between two instants, this step.
    dips: Vec<(u32, u32)>,
    /// Keeping the storage order spatial as vehicles fly ([`World::keep_spatial_order`]).
    order: SpatialOrder,
    /// Imperfect sensing ([`World::with_sensor`]); `None`: perfect (the default).
    sensor: Option<Box<SensorState>>,
}

/// With a sensing range and more than one work item, vehicles are stored in grid-cell order
/// of their start positions (row by row, cells of side R), so that a vehicle's neighbours sit
/// near it in memory: at 10⁶ vehicles in scenario order nearly every neighbour is a cache
/// miss. Ids, not positions in [`World::vehicles`], identify vehicles in every output.
/// Smaller worlds and all-to-all sensing keep the scenario's order.
fn spatial_order(mut vehicles: Vec<Vehicle>, range: Option<f64>) -> Vec<Vehicle> {
    let Some(range) = range else {
        return vehicles;
    };
    if vehicles.len() <= CHUNK {
        return vehicles;
    }
    let mut grid = Grid::new();
    grid.rebuild(vehicles.iter().map(|v| v.start.position), range);
    let mut order = grid.order().to_vec();
    drop(grid);
    permute(&mut order, |a, b| vehicles.swap(a, b));
    vehicles
}

/// Applies a permutation in place, cycle by cycle (no second copy of a million vehicles):
/// afterwards position k holds what was at `order[k]`. `swap(a, b)` must swap positions a
/// and b of every permuted array. `order` is used up.
fn permute(order: &mut [u32], mut swap: impl FnMut(usize, usize)) {
    const PLACED: u32 = u32::MAX;
    for start in 0..order.len() {
        let mut k = start;
        while order[k] != PLACED {
            let source = order[k] as usize;
            order[k] = PLACED;
            if source == start {
                break;
            }
            swap(k, source);
            k = source;
        }
    }
}

/// Relative speeds below this fraction of the two speeds count as zero in the metrics'
/// conflict check. Two vehicles flying parallel at equal speed differ in velocity only by the
/// rounding of sin/cos (e.g. headings ψ and ψ + 2π), ~1e-16: Definition 2 taken literally
/// would call that a conflict with the closest approach some 10¹⁶ s ahead.
pub const RELATIVE_SPEED_FLOOR: f64 = 1e-12;

/// Reusable buffers of one running work item. Results never depend on which worker an item
/// gets: every buffer is cleared before use.
#[derive(Debug)]
struct Worker {
    scratch: Scratch,
    ids: Vec<u32>,
    sensed: Vec<Sensed>,
    /// Colliding pairs (i, j > i) found by this worker's items this step, each item's run
    /// sorted (vehicles in order, neighbours by index).
    pairs: Vec<(u32, u32)>,
    /// Which runs of `pairs` came from which item: (first vehicle, start, end).
    segments: Vec<(usize, usize, usize)>,
    /// Pairs (i, j > i) close enough to matter inside the coming step.
    close: Vec<ClosePair>,
}

/// The separation of vehicles i and j: `pair_d_sep`, the one every pair has when all radii
/// are equal (r + r, the same bits as r_i + r_j), else r_i + r_j.
#[inline]
fn pair_separation(pair_d_sep: Option<f64>, vehicles: &[Vehicle], i: usize, j: usize) -> f64 {
    pair_d_sep.unwrap_or_else(|| vehicles[i].radius + vehicles[j].radius)
}

/// A sensed pair (i, j > i), inside its separation or not, that the coming step may bring
/// inside its separation or below the closest approach so far: within `max(d_sep, closest
/// so far) + (v_i + v_j) Δt` at the start of the step (no pair moves more than that apart or
/// together in Δt). Its separation and whether it is inside it are recomputed from the
/// states when it is swept (the same operations on the same bits), so a pair is 8 bytes.
#[derive(Clone, Copy, Debug)]
struct ClosePair {
    i: u32,
    j: u32,
}

impl Worker {
    fn new(params: Params) -> Result<Self, SimError> {
        Ok(Worker {
            scratch: Scratch::new(params).map_err(|e| SimError::law("params", e))?,
            ids: Vec::new(),
            sensed: Vec::new(),
            pairs: Vec::new(),
            segments: Vec::new(),
            close: Vec::new(),
        })
    }
}

/// The read-only snapshot every vehicle decides from.
struct StepContext<'a> {
    states: &'a [VehicleState],
    /// Every vehicle's heading and e(ψ) (`World::headings`).
    headings: &'a [Heading],
    /// The list everyone senses, when `shared` (`World::sensed`).
    sensed: &'a [Sensed],
    /// `sensed` is the list everyone senses (all-to-all, equal radii).
    shared: bool,
    vehicles: &'a [Vehicle],
    grid: &'a Grid,
    policy: &'a dyn Avoidance,
    range: Option<f64>,
    /// Every pair's separation when all radii are equal (r + r, the same bits as r_i + r_j).
    pair_d_sep: Option<f64>,
    /// The d_sep of a vehicle's own entry: `pair_d_sep`, else the parameters' d_sep.
    own_d_sep: f64,
    params: Params,
    at: PairObservation,
    /// The closest approach of the run before this instant (∞ at first).
    prior_min: f64,
    /// The largest speed and the largest pair separation of the world.
    fastest: f64,
    widest: f64,
    /// Imperfect sensing: the model's state, the measured snapshot and the grid over it.
    sensor: Option<(&'a SensorState, &'a [VehicleState], &'a Grid)>,
    /// The step index.
    step: usize,
}

impl StepContext<'_> {
    /// Decides vehicles `first..first + steps.len()` and records their metrics.
    fn decide_chunk(
        &self,
        first: usize,
        steps: &mut [VehicleStep],
        accumulators: &mut [Accumulator],
        scan: &mut Scan,
        worker: &mut Worker,
    ) -> Result<(), SimError> {
        let start = worker.pairs.len();
        for (k, slot) in steps.iter_mut().enumerate() {
            self.decide_one(first + k, worker, slot)?;
        }
        if worker.pairs.len() > start {
            worker.segments.push((first, start, worker.pairs.len()));
        }
        *scan = observe_item(self.at, first, steps, accumulators);
        Ok(())
    }

    /// What vehicle `i` senses, wants and flies, written to `step`.
    fn decide_one(&self, i: usize, w: &mut Worker, step: &mut VehicleStep) -> Result<(), SimError> {
        let states = self.states;
        let own = &states[i];
        let vehicle = &self.vehicles[i];
        let heading = self.headings[i];
        let sweep_dt = if self.at.last { 0.0 } else { self.at.dt };
        let velocity = heading.direction() * own.speed;
        let mut pairs = PairScan::new(i, own, velocity, sweep_dt, self.prior_min);
        if self.prior_min < f64::INFINITY && sweep_dt > 0.0 {
            // No sensed pair is close (below) unless it is within this bound, so most
            // pairs need one comparison for it.
            let within = self.widest.max(self.prior_min) + (own.speed + self.fastest) * sweep_dt;
            pairs.close_bound_sq = within * within;
        }
        // The pair observations (true states); then what the vehicle senses.
        if self.shared {
            // One list for everyone: the entries below and above the own one.
            let (below, rest) = self.sensed.split_at(i.min(self.sensed.len()));
            let above = rest.get(1..).unwrap_or_default();
            pairs.observe_all(0, below, 1 + i as u32, above, &mut w.pairs, &mut w.close);
        } else {
            let ids = &mut w.ids;
            let own_at = match self.range {
                None => {
                    ids.clear();
                    ids.extend(0..states.len() as u32);
                    Some(i)
                }
                Some(r) => self.grid.neighbours_of(i, states, r * r, ids),
            };
            // The neighbours below and above the own index.
            let (below, above) = match own_at {
                Some(k) => (&ids[..k], &ids[k + 1..]),
                None => ids.split_at(ids.partition_point(|&j| (j as usize) < i)),
            };
            // The neighbour list with each pair's d_sep, then this instant's pair
            // observations on it.
            // Each entry is built from the state and its heading vector (`sense_all`), the
            // same bits as `Sensed::new(state, d_sep)`.
            w.sensed.clear();
            let (headings, vehicles) = (self.headings, self.vehicles);
            for part in [below, above] {
                // The separation decided once per list, not per pair: a loop for each case,
                // written out (one generic helper for both measured 13 more instructions per
                // vehicle and step, `scripts/step-ir.sh 100000 no-control`).
                match self.pair_d_sep {
                    Some(d_sep) => w.sensed.extend(part.iter().map(|&j| {
                        let j = j as usize;
                        Sensed::with_heading(&states[j], headings[j], d_sep)
                    })),
                    None => w.sensed.extend(part.iter().map(|&j| {
                        let j = j as usize;
                        let d_sep = vehicle.radius + vehicles[j].radius;
                        Sensed::with_heading(&states[j], headings[j], d_sep)
                    })),
                }
            }
            pairs.observe_list(below, above, &w.sensed, &mut w.pairs, &mut w.close);
        }
        let estimate;
        let own_entry;
        let (own, sensing) = match self.sensor {
            // Imperfect sensing: the sensor's picture and the navigation estimate.
            Some((sensor, snapshot, grid)) => {
                w.sensed.clear();
                let d_sep = |j: usize| pair_separation(self.pair_d_sep, self.vehicles, i, j);
                perceive(
                    sensor,
                    self.step,
                    i,
                    snapshot,
                    grid,
                    self.vehicles,
                    self.range,
                    d_sep,
                    &mut w.ids,
                    &mut w.sensed,
                );
                estimate = sensor.navigation.get(i).map_or(*own, |n| n.estimate);
                (&estimate, Sensing::list(&w.sensed))
            }
            None if self.shared => (own, Sensing::shared(self.sensed, i)),
            None => {
                // The own entry as `Sensed::new(own, d_sep)` would build it (d_sep unused).
                own_entry = Sensed::with_heading(own, heading, self.own_d_sep);
                (own, Sensing::list(&w.sensed).with_own(&own_entry))
            }
        };
        *step = pairs.finish();
        let t = self.at.t;
        let u_desired = vehicle.desired.desired(own, t);
        if !u_desired.is_finite() {
            return Err(SimError::invalid(
                format!("vehicle {}", vehicle.id),
                format!("desired controller returned u_desired = {u_desired} at t = {t}"),
            ));
        }
        step.command = command(
            self.policy,
            &mut w.scratch,
            own,
            u_desired,
            sensing,
            self.at.dt,
        )
        .map_err(|e| SimError::law(format!("vehicle {}", vehicle.id), e))?;
        if !vehicle.cooperative {
            step.command.fly_desired(self.params.u_max, u_desired);
        }
        Ok(())
    }
}

/// One vehicle's pair observations of this instant (nearest, Definition 2 conflict,
/// collisions with higher indices), neighbour by neighbour.
struct PairScan {
    i: usize,
    position: Vec2,
    velocity: Vec2,
    speed_sq: f64,
    nearest_sq: f64,
    /// Own speed, and the coming step (0 at the last instant: nothing is flown).
    speed: f64,
    sweep_dt: f64,
    prior_min: f64,
    /// A bound on the squared distance of the close pairs: `max(widest, prior_min) +
    /// (speed + fastest) Δt`, squared, which is at least every pair's `within` squared
    /// (IEEE arithmetic is monotonic, and each pair's d_sep and speed are at most the
    /// widest and the fastest); ∞ at the first instant, where `within` grows with the
    /// nearest distance so far.
    close_bound_sq: f64,
    step: VehicleStep,
}

impl PairScan {
    fn new(i: usize, own: &VehicleState, velocity: Vec2, sweep_dt: f64, prior_min: f64) -> Self {
        PairScan {
            i,
            position: own.position,
            velocity,
            speed_sq: velocity.length_squared(),
            nearest_sq: f64::INFINITY,
            speed: own.speed,
            sweep_dt,
            prior_min,
            close_bound_sq: f64::INFINITY,
            step: VehicleStep {
                command: Command::default(),
                nearest: f64::INFINITY,
                nearest_index: u32::MAX,
                conflicted: false,
                collisions_above: 0,
                sensed: 0,
            },
        }
    }

    fn finish(mut self) -> VehicleStep {
        self.step.nearest = self.nearest_sq.sqrt();
        self.step
    }

    /// Observes the neighbours `below` (indices `first_below..`, all below the own index)
    /// and then `above` (indices `first_above..`, all above it), in index order.
    #[inline]
    fn observe_all(
        &mut self,
        first_below: u32,
        below: &[Sensed],
        first_above: u32,
        above: &[Sensed],
        pairs: &mut Vec<(u32, u32)>,
        close: &mut Vec<ClosePair>,
    ) {
        self.step.sensed += (below.len() + above.len()) as u32;
        self.observe_side::<false>(first_below.., below, pairs, close);
        self.observe_side::<true>(first_above.., above, pairs, close);
    }

    /// Observes the neighbours `ids_below` and `ids_above` (increasing, below and above the
    /// own index) with their entries `list` (in the same order).
    #[inline]
    fn observe_list(
        &mut self,
        ids_below: &[u32],
        ids_above: &[u32],
        list: &[Sensed],
        pairs: &mut Vec<(u32, u32)>,
        close: &mut Vec<ClosePair>,
    ) {
        let (below, above) = list.split_at(ids_below.len().min(list.len()));
        self.step.sensed += (below.len() + above.len()) as u32;
        self.observe_side::<false>(ids_below.iter().copied(), below, pairs, close);
        self.observe_side::<true>(ids_above.iter().copied(), above, pairs, close);
    }

    /// The neighbours on one side of the own index (indices `ids`, entries `list`): the
    /// nearest and the conflict; above it (`ABOVE`, j > i) also the collision and the close
    /// pair, which for j < i are vehicle j's to record. One copy per side, out of line, so
    /// that neither tests the side per pair and the running values stay in registers.
    #[inline(never)]
    fn observe_side<const ABOVE: bool>(
        &mut self,
        ids: impl Iterator<Item = u32>,
        list: &[Sensed],
        pairs: &mut Vec<(u32, u32)>,
        close: &mut Vec<ClosePair>,
    ) {
        let (position, mut nearest_sq) = (self.position, self.nearest_sq);
        let mut nearest_index = self.step.nearest_index;
        let (i, speed, sweep_dt, prior_min) =
            (self.i as u32, self.speed, self.sweep_dt, self.prior_min);
        let close_bound_sq = self.close_bound_sq;
        for (j, n) in ids.zip(list) {
            let r = n.position() - position;
            let d_sep = n.d_sep();
            let d_sq = r.length_squared();
            if d_sq < nearest_sq {
                nearest_sq = d_sq;
                nearest_index = j;
            }
            let inside = d_sq < d_sep * d_sep;
            if ABOVE && inside {
                self.step.collisions_above += 1;
                pairs.push((i, j));
            }
            if ABOVE && sweep_dt > 0.0 && d_sq < close_bound_sq {
                // Inside the step the pair can matter only if it can get below d_sep or
                // below the closest approach (which is at most this vehicle's nearest
                // distance now). A pair already inside can only matter for the minimum,
                // which is at most the closest approach before this instant (or, at the
                // first instant, this vehicle's nearest distance so far).
                let reach = (speed + n.speed()) * sweep_dt;
                let closest = if prior_min < f64::INFINITY {
                    prior_min
                } else {
                    nearest_sq.sqrt()
                };
                let within = if inside { closest } else { d_sep.max(closest) } + reach;
                if d_sq < within * within {
                    close.push(ClosePair { i, j });
                }
            }
            if !inside && !self.step.conflicted {
                self.step.conflicted = self.conflict(r, n, d_sep);
            }
        }
        self.nearest_sq = nearest_sq;
        self.step.nearest_index = nearest_index;
    }

    /// Definition 2 for a pair outside its separation, at relative position `r`.
    #[inline(always)]
    fn conflict(&self, r: Vec2, n: &Sensed, d_sep: f64) -> bool {
        let velocity = n.velocity();
        let floor = RELATIVE_SPEED_FLOOR
            * RELATIVE_SPEED_FLOOR
            * (self.speed_sq + velocity.length_squared());
        conflict_outside(r, self.velocity - velocity, d_sep, floor)
    }
}

/// `|v|² > floor && Relative { position: r, velocity: v }.is_conflict(d_sep)` for a pair
/// outside its separation (‖r‖² ≥ d_sep², which the caller has tested): the same tests,
/// cheapest first (about half the pairs are not closing), without the collision test
/// again. Pure comparisons, so the order does not change the answer
/// (`conflict_outside_is_relative_is_conflict` holds the two to each other).
#[inline(always)]
fn conflict_outside(r: Vec2, v: Vec2, d_sep: f64, floor: f64) -> bool {
    if r.dot(v) <= 0.0 {
        return false;
    }
    let speed_sq = v.length_squared();
    let miss = r.cross(v);
    speed_sq > floor && miss * miss < d_sep * d_sep * speed_sq
}

impl World {
    /// A world flying the paper's law. Validates settings and every vehicle.
    pub fn new(settings: Settings, vehicles: Vec<Vehicle>) -> Result<Self, SimError> {
        Self::with_policy(settings, vehicles, Box::new(Deconflict))
    }

    /// A world flying `policy`.
    pub fn with_policy(
        settings: Settings,
        vehicles: Vec<Vehicle>,
        policy: Box<dyn Avoidance>,
    ) -> Result<Self, SimError> {
        let total_steps = settings.validate()?;
        check_vehicles(&vehicles, settings.sensing_range)?;
        let vehicles = spatial_order(vehicles, settings.sensing_range);
        let states: Vec<VehicleState> = vehicles.iter().map(|v| v.start).collect();
        let pair_d_sep = vehicles.first().map(|v| v.radius).and_then(|r| {
            let uniform = vehicles.iter().all(|v| v.radius.to_bits() == r.to_bits());
            uniform.then_some(r + r)
        });
        let n = vehicles.len();
        let mut world = World {
            settings,
            states,
            steps: vec![VehicleStep::default(); n],
            policy,
            grid: Grid::new(),
            step_index: 0,
            total_steps,
            metrics: Metrics::new(&vehicles),
            warnings: Vec::new(),
            workers: Mutex::new(Vec::new()),
            headings: Vec::new(),
            sensed: Vec::new(),
            pair_d_sep,
            widest_pair: 2.0 * vehicles.iter().map(|v| v.radius).fold(0.0, f64::max),
            advances: vehicles.iter().any(|v| keeps_progress(&v.desired)),
            segments: Vec::new(),
            approaches: Vec::new(),
            dips: Vec::new(),
            order: SpatialOrder {
                keep: false,
                sorted_at: 0,
                fastest: vehicles.iter().map(|v| v.start.speed).fold(0.0, f64::max),
                reorders: 0,
            },
            vehicles,
            sensor: None,
        };
        world.check_initial_separation();
        Ok(world)
    }

    fn check_initial_separation(&mut self) {
        let (close, first) = self.count_close_pairs();
        if close > 0 {
            let (i, j, d) = first;
            self.warnings.push(format!(
                "{close} pair(s) start closer than their separation (e.g. vehicles {} and {} at {d:.3}); \
                 inside d_sep every closing heading counts as conflicting, so they turn to open the distance",
                self.vehicles[i].id, self.vehicles[j].id
            ));
        }
    }

    fn count_close_pairs(&self) -> (usize, (usize, usize, f64)) {
        let max_sep = self.vehicles.iter().map(|v| v.radius).fold(0.0, f64::max) * 2.0;
        let mut count = 0;
        let mut first = (0, 0, 0.0);
        let n = self.states.len();
        // A grid of its own, freed before the first step, whose cells differ in size from
        // the sensing grid's.
        let mut grid = Grid::new();
        grid.rebuild(self.states.iter().map(|s| s.position), max_sep.max(1e-9));
        for i in 0..n {
            let pi = self.states[i].position;
            let ri = self.vehicles[i].radius;
            let (states, vehicles) = (&self.states, &self.vehicles);
            grid.for_each_candidate(pi, |j| {
                if j > i {
                    let d = (states[j].position - pi).length();
                    if d < ri + vehicles[j].radius {
                        if count == 0 {
                            first = (i, j, d);
                        }
                        count += 1;
                    }
                }
            });
        }
        (count, first)
    }

    /// The world with imperfect sensing `model` (`docs/formats/scenario.md`, `[sensing]`),
    /// its draws keyed by `seed` (the scenario's). [`SensorModel::PERFECT`] changes nothing:
    /// the same bits as a world without a model. Set before the first step; the model is
    /// validated (errors name `sensing.<field>`) and the history latency and a period need,
    /// (k + P) × n states, is allocated here, once.
    pub fn with_sensor(mut self, model: SensorModel, seed: u64) -> Result<Self, SimError> {
        if self.step_index > 0 {
            return Err(SimError::invalid(
                "sensing",
                "the sensor model must be set before the first step",
            ));
        }
        let dt = self.settings.dt;
        self.sensor = SensorState::new(model, seed, self.states.len(), dt)?.map(Box::new);
        Ok(self)
    }

    /// The imperfect-sensing model ([`SensorModel::PERFECT`] unless set by
    /// [`World::with_sensor`]).
    pub fn sensor_model(&self) -> SensorModel {
        self.sensor
            .as_ref()
            .map_or(SensorModel::PERFECT, |s| s.model)
    }

    /// Warnings about the initial configuration (e.g. vehicles starting inside d_sep).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The settings.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The vehicles.
    pub fn vehicles(&self) -> &[Vehicle] {
        &self.vehicles
    }

    /// Current states, in vehicle order.
    pub fn states(&self) -> &[VehicleState] {
        &self.states
    }

    /// What each vehicle decided at the current time (valid after [`World::decide`]).
    pub fn steps(&self) -> &[VehicleStep] {
        &self.steps
    }

    /// Current time, s: step index × Δt (not accumulated, so it does not drift).
    pub fn time(&self) -> f64 {
        self.step_index as f64 * self.settings.dt
    }

    /// Index of the current step.
    pub fn step_index(&self) -> usize {
        self.step_index
    }

    /// Number of integration steps in the run: round(duration / Δt).
    pub fn total_steps(&self) -> usize {
        self.total_steps
    }

    /// The policy's name.
    pub fn policy_name(&self) -> &'static str {
        self.policy.name()
    }

    /// The options of the policy if it is `deconflict-live`.
    pub fn policy_live(&self) -> Option<deconflict::Live> {
        self.policy.live()
    }

    /// Metrics so far.
    pub fn metrics(&self) -> &Metrics {
        &self.metrics
    }

    /// Computes every vehicle's command from the current snapshot and records the metrics
    /// of this instant.
    pub fn decide(&mut self) -> Result<(), SimError> {
        if self.sort_due() {
            self.restore_spatial_order();
        }
        self.sense_all();
        if let Some(sensor) = &mut self.sensor {
            let range = self.settings.sensing_range;
            sensor.prepare(self.step_index, &self.states, &self.vehicles, range);
        }
        let at = PairObservation {
            t: self.time(),
            dt: self.settings.dt,
            last: self.step_index == self.total_steps,
        };
        self.decide_items(at)?;
        self.combine_metrics(at);
        Ok(())
    }

    /// Every vehicle's heading vector (and the shared list), and the grid when a range is
    /// set.
    fn sense_all(&mut self) {
        let n = self.states.len();
        // Every vehicle's e(ψ), in vehicle order (sequential memory, parallel): one sin_cos
        // per vehicle rather than one per pair; meanwhile, the grid rebuild on another
        // thread.
        self.headings.resize(n, Heading::new(0.0));
        let (states, headings, grid) = (&self.states, &mut self.headings, &mut self.grid);
        let range = self.settings.sensing_range;
        let direction = |first: usize, out: &mut [Heading]| {
            for (h, s) in out.iter_mut().zip(&states[first..]) {
                *h = Heading::new(s.heading);
            }
        };
        let rebuild_grid = |grid: &mut Grid| {
            if let Some(range) = range {
                grid.rebuild_states(states, range);
            }
        };
        if n <= CHUNK {
            rebuild_grid(grid);
            direction(0, headings);
        } else {
            rayon::join(
                || rebuild_grid(grid),
                || for_each_chunk(headings, direction),
            );
        }
        // All-to-all with equal radii: the one list everyone senses, every pair's d_sep set
        // here (the same bits as `Sensed::new(state, d_sep)`).
        self.sensed.clear();
        if let Some(d_sep) = self.shared_d_sep() {
            self.sensed.extend(
                self.states
                    .iter()
                    .zip(&self.headings)
                    .map(|(s, &h)| Sensed::with_heading(s, h, d_sep)),
            );
        }
    }

    /// The separation of every pair when every vehicle senses the same list (all-to-all,
    /// equal radii); `None` otherwise.
    fn shared_d_sep(&self) -> Option<f64> {
        self.pair_d_sep
            .filter(|_| self.settings.sensing_range.is_none())
    }

    /// Each vehicle's command and pair observations, in parallel work items.
    fn decide_items(&mut self, at: PairObservation) -> Result<(), SimError> {
        let n = self.states.len();
        let params = self.settings.params;
        let ctx = StepContext {
            states: &self.states,
            headings: &self.headings,
            sensed: &self.sensed,
            shared: self.shared_d_sep().is_some(),
            vehicles: &self.vehicles,
            grid: &self.grid,
            policy: &*self.policy,
            range: self.settings.sensing_range,
            pair_d_sep: self.pair_d_sep,
            own_d_sep: self.pair_d_sep.unwrap_or(params.d_sep),
            params,
            at,
            prior_min: self
                .metrics
                .min_separation()
                .map_or(f64::INFINITY, |m| m.distance),
            fastest: self.order.fastest,
            widest: self.widest_pair,
            sensor: self.sensor.as_deref().map(|s| {
                let snapshot = s.snapshot(self.step_index, &self.states);
                let current = std::ptr::eq(snapshot, self.states.as_slice());
                (s, snapshot, if current { &self.grid } else { &s.grid })
            }),
            step: self.step_index,
        };
        let pool = &self.workers;
        for w in lock(pool).iter_mut() {
            w.pairs.clear();
            w.segments.clear();
            w.close.clear();
        }
        let run_item = |first: usize,
                        steps: &mut [VehicleStep],
                        accumulators: &mut [Accumulator],
                        scan: &mut Scan|
         -> Result<(), SimError> {
            let taken = lock(pool).pop();
            let mut worker = match taken {
                Some(w) => w,
                None => Worker::new(params)?,
            };
            let result = ctx.decide_chunk(first, steps, accumulators, scan, &mut worker);
            lock(pool).push(worker);
            result
        };
        let items = n.div_ceil(CHUNK).max(1);
        let (accumulators, scans) = self.metrics.item_buffers(items);
        if n <= CHUNK {
            run_item(0, &mut self.steps, accumulators, &mut scans[0])?;
        } else {
            self.steps
                .par_chunks_mut(CHUNK)
                .zip(accumulators.par_chunks_mut(CHUNK))
                .zip(scans.par_iter_mut())
                .enumerate()
                .try_for_each(|(c, ((steps, accumulators), scan))| {
                    run_item(c * CHUNK, steps, accumulators, scan)
                })?;
        }
        Ok(())
    }

    /// The step's metrics from the items' sums and colliding pairs.
    fn combine_metrics(&mut self, at: PairObservation) {
        // Colliding pairs in (i, j) order: each item's run is sorted, and items cover
        // increasing vehicle ranges, so ordering the runs by their first vehicle suffices.
        let workers = lock(&self.workers);
        self.segments.clear();
        for (k, w) in workers.iter().enumerate() {
            self.segments
                .extend(w.segments.iter().map(|&(first, a, b)| (first, k, a, b)));
        }
        self.segments.sort_unstable_by_key(|s| s.0);
        let pairs = self
            .segments
            .iter()
            .flat_map(|&(_, k, a, b)| workers[k].pairs[a..b].iter().copied());
        self.metrics.combine(at, pairs);
        drop(workers);
        if !at.last {
            self.sweep_close_pairs(at);
        }
        self.metrics
            .observe_cross_track(&self.vehicles, &self.states);
    }

    /// Continuous-time pair metrics: each close pair's closest approach inside the coming
    /// step, on the arcs both vehicles will fly ([`closest_approach_within_step`]). The
    /// closest of them (below the sampled minimum) becomes the run's minimum separation, and
    /// pairs that pass inside their separation between two instants count as collisions.
    ///
    /// Cheap bounds skip most pairs first: |r(τ) − (r₀ + ṙ₀ τ)| ≤ M τ²/2 with M the
    /// relative acceleration bound, so a pair whose straight-line closest approach stays
    /// above both d_sep and the minimum so far by M Δt²/2 cannot matter, and one whose
    /// straight-line approach is closest at an end of the step is within M Δt² of a sampled
    /// distance (2·10⁻⁴ units at the paper's values, v = u_max = 1, Δt = 0.01): the stated
    /// accuracy of the continuous minimum. Pairs are swept in
    /// parallel when there are many; the results are reduced in pair order, so the outcome
    /// does not depend on the thread count.
    fn sweep_close_pairs(&mut self, at: PairObservation) {
        let dt = at.dt;
        let so_far = self
            .metrics
            .min_separation()
            .map_or(f64::INFINITY, |m| m.distance);
        let (states, steps, headings) = (&self.states, &self.steps, &self.headings);
        let (vehicles, pair_d_sep) = (&self.vehicles, self.pair_d_sep);
        // The pair's separation and whether it is inside it at the start of the step, as the
        // neighbour pass computed them (the same operations on the same bits).
        let separation = |c: &ClosePair| -> (f64, bool) {
            let (i, j) = (c.i as usize, c.j as usize);
            let d_sep = pair_separation(pair_d_sep, vehicles, i, j);
            let r = states[j].position - states[i].position;
            (d_sep, r.length_squared() < d_sep * d_sep)
        };
        let approach = |c: &ClosePair| {
            let (i, j) = (c.i as usize, c.j as usize);
            let (u_a, u_b) = (steps[i].command.u, steps[j].command.u);
            closest_approach_within_step(&states[i], u_a, &states[j], u_b, dt)
        };
        // The closest approach inside the step, NaN where there is none to sweep.
        let sweep = |c: &ClosePair| -> f64 {
            let (i, j) = (c.i as usize, c.j as usize);
            let (a, b) = (&states[i], &states[j]);
            let (u_a, u_b) = (steps[i].command.u, steps[j].command.u);
            let r = b.position - a.position;
            let w = headings[j].direction() * b.speed - headings[i].direction() * a.speed;
            let ww = w.length_squared();
            let tau = if ww > 0.0 {
                (-r.dot(w) / ww).clamp(0.0, dt)
            } else {
                0.0
            };
            if tau <= 0.0 || tau >= dt {
                // Flying straight, the pair would be closest at an end of the step; on the
                // arcs it is then within M Δt² of that end's distance, which the instants
                // sample (|r(τ) − (r₀ + ṙ₀ τ)| ≤ M τ²/2 at both τ and Δt).
                return f64::NAN;
            }
            let curvature = a.speed * u_a.abs() + b.speed * u_b.abs();
            let straight = (r + w * tau).length() - 0.5 * curvature * dt * dt;
            // Outside d_sep a pair matters if it can dip inside or below the minimum so far;
            // inside (a collision already counted) only if it can go below the minimum.
            let (d_sep, inside) = separation(c);
            let limit = if inside { so_far } else { d_sep.max(so_far) };
            if straight >= limit {
                return f64::NAN;
            }
            approach(c).map_or(f64::NAN, |h| h.distance)
        };
        // Swept where the workers gathered them (no copy of the list): each worker's pairs
        // in parallel when there are many, into one slot per pair.
        let workers = lock(&self.workers);
        let total = workers.iter().map(|w| w.close.len()).sum();
        self.approaches.clear();
        self.approaches.resize(total, f64::NAN);
        let mut from = 0;
        for w in workers.iter() {
            let slots = &mut self.approaches[from..from + w.close.len()];
            from += w.close.len();
            if w.close.len() <= CHUNK {
                for (slot, c) in slots.iter_mut().zip(&w.close) {
                    *slot = sweep(c);
                }
            } else {
                slots
                    .par_iter_mut()
                    .zip(w.close.par_iter())
                    .for_each(|(slot, c)| *slot = sweep(c));
            }
        }
        // Each pair is listed once, so the closest (ties by lower then higher index) and the
        // sorted dips do not depend on the order of the workers.
        let mut best: Option<(f64, u32, u32, ClosePair)> = None;
        self.dips.clear();
        let close = workers.iter().flat_map(|w| w.close.iter());
        for (c, &distance) in close.zip(&self.approaches) {
            if distance.is_nan() {
                continue;
            }
            let key = (distance, c.i.min(c.j), c.i.max(c.j));
            if best.is_none_or(|b| key < (b.0, b.1, b.2)) {
                best = Some((key.0, key.1, key.2, *c));
            }
            let (d_sep, inside) = separation(c);
            if distance < d_sep && !inside {
                self.dips.push((c.i, c.j));
            }
        }
        drop(workers);
        // The closest pair's offset: the same sweep again, so the same bits.
        let best =
            best.and_then(|(_, lo, hi, c)| approach(&c).map(|h| (h.distance, h.offset, lo, hi)));
        self.dips.sort_unstable();
        self.metrics.combine_interior(at, best, &self.dips);
    }

    /// Keeps the vehicles in spatial order during the run (off by default).
    ///
    /// A world with a sensing range and more than 512 vehicles is stored in grid-cell order
    /// of its start positions, so that a vehicle's neighbours sit near it in memory. As
    /// vehicles fly, that order decays and steps grow slower (measured by `examples/profiling/locality.rs`;
    /// docs/performance.md, "Long runs"). With this on, [`World::decide`] re-sorts the vehicles
    /// (with their metrics) by the cells of their current positions whenever the fastest of
    /// them can have crossed a cell (R / (v_max Δt) steps) since the last sort.
    ///
    /// A re-sort changes which position in [`World::vehicles`], [`World::states`] and
    /// [`World::steps`] holds which vehicle (ids do not change, and
    /// [`World::reorders`] counts the re-sorts), so turn it on only where nothing keeps
    /// per-position state across steps: [`Recording`](crate::Recording) and
    /// [`TrajectoryCsv`](crate::TrajectoryCsv) follow ids and may. Each vehicle's result
    /// does not depend on where it is stored, except through ties broken by position (the
    /// closest pair among equally close ones, cone edges at exactly equal directions).
    /// Smaller worlds and all-to-all sensing are never re-sorted.
    pub fn keep_spatial_order(&mut self, on: bool) {
        self.order.keep = on;
    }

    /// How many times the storage order changed during the run (see
    /// [`World::keep_spatial_order`]).
    pub fn reorders(&self) -> u64 {
        self.order.reorders
    }

    /// Steps between re-sorts: the time the fastest vehicle needs to cross one cell of side
    /// R. `None` where the world is never re-sorted.
    fn sort_interval(&self) -> Option<usize> {
        let range = self.settings.sensing_range?;
        if !self.order.keep || self.states.len() <= CHUNK {
            return None;
        }
        let steps = range / (self.order.fastest * self.settings.dt);
        // No motion (steps = ∞) never needs a re-sort; `as` saturates huge values.
        steps.is_finite().then(|| (steps as usize).max(1))
    }

    fn sort_due(&self) -> bool {
        self.sort_interval()
            .is_some_and(|every| self.step_index >= self.order.sorted_at.saturating_add(every))
    }

    /// Re-sorts the vehicles by the grid cells of their current positions, with everything
    /// that is kept per vehicle or per pair of positions across steps (states, metrics).
    /// The step buffers, heading vectors and the grid are rebuilt by the step anyway.
    fn restore_spatial_order(&mut self) {
        let Some(range) = self.settings.sensing_range else {
            return;
        };
        self.grid.rebuild_states(&self.states, range);
        let mut order = self.grid.order().to_vec();
        let mut new_position = vec![0u32; order.len()];
        for (k, &old) in order.iter().enumerate() {
            new_position[old as usize] = k as u32;
        }
        let (vehicles, states) = (&mut self.vehicles, &mut self.states);
        let metrics = &mut self.metrics;
        let mut sensor = self.sensor.as_deref_mut();
        permute(&mut order, |a, b| {
            vehicles.swap(a, b);
            states.swap(a, b);
            metrics.swap_vehicles(a, b);
            if let Some(s) = sensor.as_mut() {
                s.swap(a, b);
            }
        });
        metrics.renumber_pairs(&new_position);
        self.order.sorted_at = self.step_index;
        self.order.reorders += 1;
    }

    /// Flies every vehicle's command for Δt (exact arcs) and advances the clock.
    pub fn integrate(&mut self) {
        let dt = self.settings.dt;
        let steps = &self.steps;
        for_each_chunk(&mut self.states, |first, states| {
            for (s, step) in states.iter_mut().zip(&steps[first..]) {
                *s = advance(s, step.command.u, dt);
            }
        });
        self.step_index += 1;
        let t = self.time();
        if !self.advances {
            // No controller keeps progress: no pass over the vehicles.
            return;
        }
        // Each vehicle's mission progress is its own: order does not matter.
        let states = &self.states;
        for_each_chunk(&mut self.vehicles, |first, vehicles| {
            for (v, s) in vehicles.iter_mut().zip(&states[first..]) {
                v.desired.advance(s, t);
            }
        });
    }

    /// Runs to the end: decide, report the frame, integrate; `on_frame` sees every instant
    /// t = 0, Δt, …, T (the last frame's command is computed but not flown).
    pub fn run(
        &mut self,
        mut on_frame: impl FnMut(&World) -> Result<(), SimError>,
    ) -> Result<(), SimError> {
        loop {
            self.decide()?;
            on_frame(self)?;
            if self.step_index >= self.total_steps {
                break;
            }
            self.integrate();
        }
        self.metrics.finish(&self.vehicles, &self.states);
        Ok(())
    }
}

/// Whether `desired` updates mission progress in [`DesiredController::advance`]: path
/// following and a constant turn rate keep none (the trait's default `advance`); waypoints
/// and custom controllers may.
fn keeps_progress(desired: &Desired) -> bool {
    match desired {
        Desired::Path(_) | Desired::Constant(_) => false,
        Desired::Waypoints(_) | Desired::Custom(_) => true,
    }
}

/// The pool's lock; a panic elsewhere while it was held leaves only whole workers behind.
fn lock(pool: &Mutex<Vec<Worker>>) -> std::sync::MutexGuard<'_, Vec<Worker>> {
    pool.lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;
    use deconflict::pair::Relative;

    /// The pair observation's conflict test is Definition 2 as the core writes it
    /// (`Relative::is_conflict` behind the relative-speed floor), on pairs outside their
    /// separation: random pairs, and pairs on the edges of every test (not closing, a zero
    /// relative velocity, a miss distance of exactly d_sep, below and at the floor).
    #[test]
    fn conflict_outside_is_relative_is_conflict() {
        let mut rng = SplitMix64::new(16);
        let (mut conflicts, mut cases) = (0, 0);
        for k in 0..200_000 {
            let d_sep = rng.range(0.1, 3.0);
            let mut r = Vec2::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0));
            let mut v = Vec2::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0));
            match k % 6 {
                // Perpendicular: r·v = 0.
                1 => v = Vec2::new(-r.y, r.x) * 0.3,
                // Straight apart, or a miss of exactly d_sep along an axis.
                2 => v = r * -0.5,
                3 => {
                    r = Vec2::new(-5.0, d_sep);
                    v = Vec2::new(1.0, 0.0);
                }
                4 => v = Vec2::ZERO,
                // Relative speed around the floor.
                5 => v = v * 1e-13,
                // Closing at a random angle off r: miss distances around d_sep.
                _ => {
                    let off = rng.range(-0.6, 0.6);
                    v = (r + Vec2::new(-r.y, r.x) * off) * rng.range(0.01, 0.3);
                }
            }
            if r.length_squared() < d_sep * d_sep {
                continue;
            }
            let floor = RELATIVE_SPEED_FLOOR * RELATIVE_SPEED_FLOOR * rng.range(0.0, 8.0);
            let pair = Relative {
                position: r,
                velocity: v,
            };
            let core = v.length_squared() > floor && pair.is_conflict(d_sep);
            assert_eq!(
                conflict_outside(r, v, d_sep, floor),
                core,
                "{r:?} {v:?} {d_sep}"
            );
            conflicts += usize::from(core);
            cases += 1;
        }
        // Both answers occur often.
        assert!(
            conflicts > cases / 20 && conflicts < cases / 2,
            "{conflicts} of {cases}"
        );
    }
}
