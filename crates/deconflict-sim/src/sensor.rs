//! Imperfect sensing: what a vehicle's sensor and navigation filter deliver instead of the
//! true states (issue 12; off by default, [`SensorModel::PERFECT`]).
//!
//! ```text
//! neighbour j as sensed by i at step s, refresh r = s − (s mod P), measurement m = max(0, r − k):
//!   x̂_j = x_j(m) + σ_p n₁      ŷ_j = y_j(m) + σ_p n₂
//!   ψ̂_j = ψ_j(m) + σ_ψ n₃      v̂_j = max(0, v_j(m) + σ_v n₄)
//!   j left out of i's picture when u < p                    (dropout)
//!   n₁…n₄ ~ N(0, 1), u ~ U[0, 1) from the stream (seed, r, id_i, id_j)
//! own state of i as its controller uses it (navigation filter, first-order Gauss–Markov):
//!   e(s) = a e(s − 1) + √(1 − a²) σ n(s),   e(0) = σ n(0),   a = exp(−Δt/τ) (τ = 0: a = 0)
//!   (x̂, ŷ, ψ̂)_i = (x, y, ψ)_i(s) + (e_x, e_y, e_ψ)(s),   speed exact
//!   n(s) ~ N(0, 1) from the stream (seed, s, id_i)
//! ```
//! Held picture: between refreshes (P > 1) a vehicle uses the last picture exactly as the
//! sensor delivered it, with no dead reckoning: the same neighbours, positions, headings and
//! speeds (and the same noise and dropouts) for P steps. A vehicle that enters the sensing
//! range between refreshes is seen from the next refresh on. Before the run (m < 0) the
//! sensor reports the starts, as if every vehicle had been waiting there.
//!
//! Every draw comes from a counter-based stream keyed by the scenario seed, the step and the
//! vehicle ids, never from a generator consumed in thread order: the run is bit-identical
//! for any thread count and storage order. The draws of a pair do not depend on which σ are
//! set (four normals and one uniform every time), so a sweep over σ scales the same
//! numbers: common random numbers across the levels of a robustness curve.
//!
//! Collisions, separation and every other metric are measured on the true states; only what
//! the desired controller and the avoidance policy see is degraded.

use core::f64::consts::TAU;

use deconflict::{Sensed, VehicleState};
use serde::Deserialize;

use crate::error::SimError;
use crate::grid::Grid;
use crate::rng::SplitMix64;
use crate::vehicle::{for_each_chunk, Vehicle};

/// Largest `latency_steps` and `period_steps`.
pub const MAX_SENSING_STEPS: u64 = 100_000;

/// Largest number of states the latency and period history may hold (`(latency_steps +
/// period_steps) × vehicles`; 2²⁷ states = 4 GiB).
pub const MAX_HISTORY_STATES: usize = 1 << 27;

/// How imperfect a vehicle's sensing and navigation are. Every field defaults to the
/// perfect value; [`SensorModel::PERFECT`] flies exactly the world without a model.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SensorModel {
    /// σ of the Gaussian noise on each coordinate of a sensed neighbour's position, units
    /// (default 0; ≥ 0).
    pub position_noise: f64,
    /// σ of the noise on a sensed neighbour's heading, rad (default 0; ≥ 0).
    pub heading_noise: f64,
    /// σ of the noise on a sensed neighbour's speed, units/s (default 0; ≥ 0). A sensed speed
    /// is never negative: max(0, v + σ n).
    pub speed_noise: f64,
    /// k: the neighbours' states a vehicle senses are k steps old (default 0).
    pub latency_steps: u32,
    /// p: each neighbour is missing from an observer's picture with probability p,
    /// independently per observer, neighbour and refresh (default 0; in [0, 1]).
    pub dropout: f64,
    /// P: the picture refreshes every P control steps and is held in between (default 1:
    /// every step; ≥ 1).
    pub period_steps: u32,
    /// σ of the navigation error on each coordinate of a vehicle's own position as its
    /// controllers use it, units (default 0; ≥ 0).
    pub own_position_noise: f64,
    /// σ of the navigation error on a vehicle's own heading, rad (default 0; ≥ 0).
    pub own_heading_noise: f64,
    /// τ, the correlation time of the navigation error, s (default 0: independent every
    /// step; ≥ 0). A real filter's error wanders slowly: τ of seconds.
    pub own_noise_correlation_time: f64,
}

impl Default for SensorModel {
    fn default() -> Self {
        Self::PERFECT
    }
}

impl SensorModel {
    /// Exact, immediate, complete sensing every step and exact navigation: the paper's
    /// assumption and the default.
    pub const PERFECT: SensorModel = SensorModel {
        position_noise: 0.0,
        heading_noise: 0.0,
        speed_noise: 0.0,
        latency_steps: 0,
        dropout: 0.0,
        period_steps: 1,
        own_position_noise: 0.0,
        own_heading_noise: 0.0,
        own_noise_correlation_time: 0.0,
    };

    /// `true` when the model changes nothing (every field at its default).
    pub fn is_perfect(&self) -> bool {
        *self == Self::PERFECT
    }

    /// Checks every field, naming the first bad one as `sensing.<field>` with its value.
    pub fn validate(&self) -> Result<(), SimError> {
        let sigma = |name: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(SimError::invalid(
                    format!("sensing.{name}"),
                    format!("{v} must be a finite standard deviation >= 0"),
                ))
            }
        };
        sigma("position_noise", self.position_noise)?;
        sigma("heading_noise", self.heading_noise)?;
        sigma("speed_noise", self.speed_noise)?;
        sigma("own_position_noise", self.own_position_noise)?;
        sigma("own_heading_noise", self.own_heading_noise)?;
        if !(self.own_noise_correlation_time.is_finite() && self.own_noise_correlation_time >= 0.0)
        {
            return Err(SimError::invalid(
                "sensing.own_noise_correlation_time",
                format!(
                    "{} must be a finite time >= 0 s",
                    self.own_noise_correlation_time
                ),
            ));
        }
        if !(0.0..=1.0).contains(&self.dropout) {
            return Err(SimError::invalid(
                "sensing.dropout",
                format!("{} must be a probability in [0, 1]", self.dropout),
            ));
        }
        if u64::from(self.latency_steps) > MAX_SENSING_STEPS {
            return Err(SimError::invalid(
                "sensing.latency_steps",
                format!("{} must be at most {MAX_SENSING_STEPS}", self.latency_steps),
            ));
        }
        if self.period_steps == 0 || u64::from(self.period_steps) > MAX_SENSING_STEPS {
            return Err(SimError::invalid(
                "sensing.period_steps",
                format!(
                    "{} must be between 1 and {MAX_SENSING_STEPS}",
                    self.period_steps
                ),
            ));
        }
        Ok(())
    }

    /// The model draws random numbers (noise or dropout), so that a run depends on the seed.
    pub fn draws_random_numbers(&self) -> bool {
        self.position_noise > 0.0
            || self.heading_noise > 0.0
            || self.speed_noise > 0.0
            || self.dropout > 0.0
            || self.degrades_own()
    }

    /// The neighbour pictures differ from the truth (noise, latency, dropout or a period).
    fn degrades_neighbours(&self) -> bool {
        self.position_noise > 0.0
            || self.heading_noise > 0.0
            || self.speed_noise > 0.0
            || self.latency_steps > 0
            || self.dropout > 0.0
            || self.period_steps > 1
    }

    /// The navigation estimate differs from the truth.
    fn degrades_own(&self) -> bool {
        self.own_position_noise > 0.0 || self.own_heading_noise > 0.0
    }

    /// The step whose picture a vehicle uses at step `step`: the last refresh r =
    /// step − (step mod P).
    pub fn refresh_step(&self, step: usize) -> usize {
        step - step % self.period_steps.max(1) as usize
    }

    /// The step whose true states the picture at `step` shows: max(0, r − k).
    pub fn measured_step(&self, step: usize) -> usize {
        self.refresh_step(step)
            .saturating_sub(self.latency_steps as usize)
    }

    /// What vehicle `observer` senses of vehicle `observed`, whose true state at the
    /// measured step was `truth`, in the picture refreshed at step `refresh` of a world
    /// with `seed`: `None` if it dropped out, else the state with noise (module docs). The
    /// world calls exactly this for every sensed pair.
    pub fn measure(
        &self,
        seed: u64,
        refresh: usize,
        observer: u32,
        observed: u32,
        truth: &VehicleState,
    ) -> Option<VehicleState> {
        let mut rng = stream(seed ^ NEIGHBOUR_SALT, refresh as u64, observer, observed);
        // Always the same five draws, whichever σ are set (common random numbers).
        if rng.unit() < self.dropout {
            return None;
        }
        let (n1, n2) = normal_pair(&mut rng);
        let (n3, n4) = normal_pair(&mut rng);
        let mut s = *truth;
        if self.position_noise > 0.0 {
            s.position.x += self.position_noise * n1;
            s.position.y += self.position_noise * n2;
        }
        if self.heading_noise > 0.0 {
            s.heading += self.heading_noise * n3;
        }
        if self.speed_noise > 0.0 {
            s.speed = (s.speed + self.speed_noise * n4).max(0.0);
        }
        Some(s)
    }
}

/// Salts separating the neighbour and navigation streams from each other and from the
/// scenario's generators (which use the seed itself).
const NEIGHBOUR_SALT: u64 = 0x7365_6e73_6f72_0001;
const OWN_SALT: u64 = 0x7365_6e73_6f72_0002;

/// SplitMix64's output function: a bijective 64-bit mixer.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The random stream of one (key, step, a, b).
fn stream(key: u64, step: u64, a: u32, b: u32) -> SplitMix64 {
    let k = mix(key.wrapping_add(step.wrapping_mul(0x9E37_79B9_7F4A_7C15)));
    SplitMix64::new(mix(k ^ ((u64::from(a) << 32) | u64::from(b))))
}

/// Two independent standard normals (Box–Muller; u₁ in (0, 1], so the logarithm is finite).
fn normal_pair(rng: &mut SplitMix64) -> (f64, f64) {
    let u1 = 1.0 - rng.unit();
    let u2 = rng.unit();
    let r = (-2.0 * u1.ln()).sqrt();
    let (s, c) = (TAU * u2).sin_cos();
    (r * c, r * s)
}

/// The `[sensing]` table of a scenario or campaign file, as written. Every key is optional
/// (default: perfect); `range` is the top-level `sensing_range`, spelt inside the table.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SensingSpec {
    /// Sensing range R, units (the same setting as the top-level `sensing_range`).
    pub range: Option<f64>,
    /// σ on each position coordinate, units.
    pub position_noise: Option<f64>,
    /// σ on the heading, rad.
    pub heading_noise: Option<f64>,
    /// σ on the speed, units/s.
    pub speed_noise: Option<f64>,
    /// Latency k, steps.
    pub latency_steps: Option<i64>,
    /// Dropout probability p.
    pub dropout: Option<f64>,
    /// Refresh period P, steps.
    pub period_steps: Option<i64>,
    /// σ of the own position error, units.
    pub own_position_noise: Option<f64>,
    /// σ of the own heading error, rad.
    pub own_heading_noise: Option<f64>,
    /// τ of the own error, s.
    pub own_noise_correlation_time: Option<f64>,
}

impl SensingSpec {
    /// The model the table describes on top of `base` (keys not given keep `base`'s),
    /// validated; errors name `sensing.<key>` and the value.
    pub fn resolve(&self, base: SensorModel) -> Result<SensorModel, SimError> {
        let steps = |name: &str, v: Option<i64>, default: u32| -> Result<u32, SimError> {
            match v {
                None => Ok(default),
                Some(v) if (0..=MAX_SENSING_STEPS as i64).contains(&v) => Ok(v as u32),
                Some(v) => Err(SimError::invalid(
                    format!("sensing.{name}"),
                    format!("{v} must be a step count between 0 and {MAX_SENSING_STEPS}"),
                )),
            }
        };
        let model = SensorModel {
            position_noise: self.position_noise.unwrap_or(base.position_noise),
            heading_noise: self.heading_noise.unwrap_or(base.heading_noise),
            speed_noise: self.speed_noise.unwrap_or(base.speed_noise),
            latency_steps: steps("latency_steps", self.latency_steps, base.latency_steps)?,
            dropout: self.dropout.unwrap_or(base.dropout),
            period_steps: steps("period_steps", self.period_steps, base.period_steps)?,
            own_position_noise: self.own_position_noise.unwrap_or(base.own_position_noise),
            own_heading_noise: self.own_heading_noise.unwrap_or(base.own_heading_noise),
            own_noise_correlation_time: self
                .own_noise_correlation_time
                .unwrap_or(base.own_noise_correlation_time),
        };
        model.validate()?;
        Ok(model)
    }

    /// The range given in the table, checked (finite, > 0).
    pub fn checked_range(&self) -> Result<Option<f64>, SimError> {
        match self.range {
            Some(r) if !(r.is_finite() && r > 0.0) => Err(SimError::invalid(
                "sensing.range",
                format!("{r} must be a finite number > 0"),
            )),
            r => Ok(r),
        }
    }

    /// The sensing range of a file that may give it as the top-level `sensing_range` or as
    /// this table's `range`, but not both: the one given (checked), or the error naming
    /// `sensing.range`.
    pub fn range_beside(&self, sensing_range: Option<f64>) -> Result<Option<f64>, SimError> {
        match (sensing_range, self.checked_range()?) {
            (Some(a), Some(b)) => Err(SimError::invalid(
                "sensing.range",
                format!("{b} given besides sensing_range = {a}: give the range once"),
            )),
            (a, b) => Ok(a.or(b)),
        }
    }
}

/// The `[sensing]` table that resolves to `model` (empty when perfect), as a scenario or
/// campaign file writes it.
pub fn sensing_toml(model: &SensorModel) -> String {
    if model.is_perfect() {
        return String::new();
    }
    let p = SensorModel::PERFECT;
    let mut t = String::from("[sensing]\n");
    let mut f = |name: &str, v: f64, default: f64| {
        if v != default {
            t.push_str(&format!("{name} = {v:?}\n"));
        }
    };
    f("position_noise", model.position_noise, p.position_noise);
    f("heading_noise", model.heading_noise, p.heading_noise);
    f("speed_noise", model.speed_noise, p.speed_noise);
    f("dropout", model.dropout, p.dropout);
    f(
        "own_position_noise",
        model.own_position_noise,
        p.own_position_noise,
    );
    f(
        "own_heading_noise",
        model.own_heading_noise,
        p.own_heading_noise,
    );
    f(
        "own_noise_correlation_time",
        model.own_noise_correlation_time,
        p.own_noise_correlation_time,
    );
    if model.latency_steps != p.latency_steps {
        t.push_str(&format!("latency_steps = {}\n", model.latency_steps));
    }
    if model.period_steps != p.period_steps {
        t.push_str(&format!("period_steps = {}\n", model.period_steps));
    }
    t
}

/// One vehicle's navigation filter: its error and the estimate of this step.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Navigation {
    /// (e_x, e_y, e_ψ).
    error: [f64; 3],
    /// The own state as the vehicle's controllers use it at this step.
    pub(crate) estimate: VehicleState,
}

impl Default for Navigation {
    fn default() -> Self {
        Navigation {
            error: [0.0; 3],
            estimate: VehicleState::at(0.0, 0.0),
        }
    }
}

/// The imperfect-sensing state of a world: the history of true states the latency and the
/// held picture need (allocated once: (k + P) × n states), the grid over the measured
/// snapshot, and each vehicle's navigation filter.
#[derive(Debug)]
pub(crate) struct SensorState {
    pub(crate) model: SensorModel,
    pub(crate) seed: u64,
    n: usize,
    depth: usize,
    /// Layer `step % depth` holds the true states of `step`, in storage order.
    history: Vec<VehicleState>,
    /// A grid over the measured snapshot, when it is not the current step's.
    pub(crate) grid: Grid,
    /// The step the grid was built for.
    grid_step: Option<usize>,
    /// Per vehicle, storage order (empty without own-state noise).
    pub(crate) navigation: Vec<Navigation>,
    /// a = exp(−Δt/τ) and √(1 − a²).
    carry: (f64, f64),
}

impl SensorState {
    /// The state of `model` for `n` vehicles at time step `dt`; `None` if the model is
    /// perfect. Checks the model and the size of the history.
    pub(crate) fn new(
        model: SensorModel,
        seed: u64,
        n: usize,
        dt: f64,
    ) -> Result<Option<Self>, SimError> {
        model.validate()?;
        if model.is_perfect() {
            return Ok(None);
        }
        let depth = if model.degrades_neighbours() {
            model.latency_steps as usize + model.period_steps as usize
        } else {
            0
        };
        if depth.saturating_mul(n) > MAX_HISTORY_STATES {
            return Err(SimError::invalid(
                "sensing.latency_steps",
                format!(
                    "latency_steps + period_steps = {depth} steps of history for {n} vehicles \
                     is more than {MAX_HISTORY_STATES} states; shorten the latency or the period"
                ),
            ));
        }
        let tau = model.own_noise_correlation_time;
        let a = if tau > 0.0 { (-dt / tau).exp() } else { 0.0 };
        Ok(Some(SensorState {
            model,
            seed,
            n,
            depth,
            history: vec![VehicleState::at(0.0, 0.0); depth * n],
            grid: Grid::new(),
            grid_step: None,
            navigation: if model.degrades_own() {
                vec![Navigation::default(); n]
            } else {
                Vec::new()
            },
            carry: (a, (1.0 - a * a).max(0.0).sqrt()),
        }))
    }

    /// Records the true states of `step`, rebuilds the grid over the measured snapshot if
    /// it changed (`range` set and not the current step), and advances every navigation
    /// filter to `step`.
    pub(crate) fn prepare(
        &mut self,
        step: usize,
        states: &[VehicleState],
        vehicles: &[Vehicle],
        range: Option<f64>,
    ) {
        let n = self.n;
        if self.depth > 0 {
            let layer = (step % self.depth) * n;
            self.history[layer..layer + n].copy_from_slice(states);
            let m = self.model.measured_step(step);
            if let Some(r) = range {
                if m != step && self.grid_step != Some(m) {
                    let at = (m % self.depth) * n;
                    self.grid.rebuild_states(&self.history[at..at + n], r);
                    self.grid_step = Some(m);
                }
            }
        }
        if !self.navigation.is_empty() {
            let (a, b) = self.carry;
            let (sp, sh) = (self.model.own_position_noise, self.model.own_heading_noise);
            let key = self.seed ^ OWN_SALT;
            for_each_chunk(&mut self.navigation, |first, nav| {
                for (k, v) in nav.iter_mut().enumerate() {
                    let i = first + k;
                    let mut rng = stream(key, step as u64, vehicles[i].id, u32::MAX);
                    let (n1, n2) = normal_pair(&mut rng);
                    let (n3, _) = normal_pair(&mut rng);
                    let fresh = [sp * n1, sp * n2, sh * n3];
                    for (e, f) in v.error.iter_mut().zip(fresh) {
                        *e = if step == 0 { f } else { a * *e + b * f };
                    }
                    let mut s = states[i];
                    s.position.x += v.error[0];
                    s.position.y += v.error[1];
                    s.heading += v.error[2];
                    v.estimate = s;
                }
            });
        }
    }

    /// The true states of the snapshot the picture at `step` shows (the current states
    /// when the neighbours are sensed exactly).
    pub(crate) fn snapshot<'a>(
        &'a self,
        step: usize,
        current: &'a [VehicleState],
    ) -> &'a [VehicleState] {
        if self.depth == 0 {
            return current;
        }
        let m = self.model.measured_step(step);
        if m == step {
            return current;
        }
        let at = (m % self.depth) * self.n;
        &self.history[at..at + self.n]
    }

    /// Swaps storage positions a and b in everything kept per vehicle (the world's re-sort).
    pub(crate) fn swap(&mut self, a: usize, b: usize) {
        let n = self.n;
        for layer in 0..self.depth {
            self.history.swap(layer * n + a, layer * n + b);
        }
        if !self.navigation.is_empty() {
            self.navigation.swap(a, b);
        }
        // The grid's indices are storage positions: rebuild it at the next step.
        self.grid_step = None;
    }
}

/// What one vehicle perceives: its neighbours as its sensor delivers them, appended to
/// `out` in index order. `ids` is scratch. `range` is the sensing range (None: everyone),
/// `grid` the grid over `snapshot` when a range is set, `d_sep(j)` the pair's separation.
#[allow(clippy::too_many_arguments)]
pub(crate) fn perceive(
    sensor: &SensorState,
    step: usize,
    i: usize,
    snapshot: &[VehicleState],
    grid: &Grid,
    vehicles: &[Vehicle],
    range: Option<f64>,
    d_sep: impl Fn(usize) -> f64,
    ids: &mut Vec<u32>,
    out: &mut Vec<Sensed>,
) {
    ids.clear();
    let n = snapshot.len();
    match range {
        None => ids.extend((0..n as u32).filter(|&j| j as usize != i)),
        Some(r) => {
            let (p, r2) = (snapshot[i].position, r * r);
            for run in grid.candidate_runs(p) {
                for &j in run {
                    if j as usize != i && (snapshot[j as usize].position - p).length_squared() < r2
                    {
                        ids.push(j);
                    }
                }
            }
            ids.sort_unstable();
        }
    }
    let refresh = sensor.model.refresh_step(step);
    let observer = vehicles[i].id;
    for &j in ids.iter() {
        let j = j as usize;
        if let Some(s) =
            sensor
                .model
                .measure(sensor.seed, refresh, observer, vehicles[j].id, &snapshot[j])
        {
            out.push(Sensed::new(&s, d_sep(j)));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The range of a scenario or campaign file: either spelling alone, neither, or an error
    /// naming `sensing.range` for both or for a bad table value.
    #[test]
    fn the_sensing_range_is_given_once() {
        let table = |range| SensingSpec {
            range,
            ..SensingSpec::default()
        };
        assert_eq!(table(None).range_beside(None).ok(), Some(None));
        assert_eq!(table(None).range_beside(Some(8.0)).ok(), Some(Some(8.0)));
        assert_eq!(table(Some(6.0)).range_beside(None).ok(), Some(Some(6.0)));
        let field = |e: SimError| match e {
            SimError::Invalid { field, message } => format!("{field}: {message}"),
            other => format!("{other}"),
        };
        assert_eq!(
            table(Some(6.0)).range_beside(Some(8.0)).map_err(field),
            Err("sensing.range: 6 given besides sensing_range = 8: give the range once".into())
        );
        assert_eq!(
            table(Some(-1.0)).range_beside(Some(8.0)).map_err(field),
            Err("sensing.range: -1 must be a finite number > 0".into())
        );
    }
}
