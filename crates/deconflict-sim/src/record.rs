//! Records of a run: per-vehicle time series in memory ([`Recording`]), the trajectory CSV
//! ([`TrajectoryCsv`]) and the metrics document ([`RunSummary`], written as JSON).
//!
//! Everything here is deterministic: floats are written with Rust's shortest round-trip
//! `Display` (−0 written as 0), and nothing depends on the clock or the thread count, so two
//! runs of the same input give byte-identical files.

use std::fmt::Write as _;
use std::io::{self, Write};

use deconflict::Saturation;
use serde::Serialize;

use crate::metrics::VehicleMetrics;
use crate::sensor::SensorModel;
use crate::world::World;

/// One vehicle's sampled series; every vector is indexed like [`Recording::t`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VehicleSeries {
    /// Vehicle id.
    pub id: u32,
    /// x, units.
    pub x: Vec<f64>,
    /// y, units.
    pub y: Vec<f64>,
    /// Heading ψ, rad (unwrapped, as integrated).
    pub heading: Vec<f64>,
    /// Flown turn rate u, rad/s.
    pub u: Vec<f64>,
    /// Saturated desired turn rate u_d, rad/s.
    pub u_desired: Vec<f64>,
    /// γ⁺, rad.
    pub gamma_plus: Vec<f64>,
    /// γ⁻, rad.
    pub gamma_minus: Vec<f64>,
    /// The heading is inside a united cone.
    pub in_conflict: Vec<bool>,
    /// u equals the saturated u_d.
    pub follows_desired: Vec<bool>,
}

/// Time series of a run, sampled every `stride`-th instant (t = 0, stride·Δt, …).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Recording {
    /// Sample every this many instants (≥ 1).
    pub stride: usize,
    /// Sample times, s.
    pub t: Vec<f64>,
    /// One series per vehicle, in world order (the current one: a world that re-sorts,
    /// see [`World::keep_spatial_order`], reorders the series with it).
    pub vehicles: Vec<VehicleSeries>,
}

impl Recording {
    /// An empty recording for `world`'s vehicles, keeping every `stride`-th instant
    /// (0 is taken as 1).
    pub fn new(world: &World, stride: usize) -> Self {
        Recording {
            stride: stride.max(1),
            t: Vec::new(),
            vehicles: world
                .vehicles()
                .iter()
                .map(|v| VehicleSeries {
                    id: v.id,
                    ..VehicleSeries::default()
                })
                .collect(),
        }
    }

    /// Samples the world's current instant if its index is a multiple of the stride. Call
    /// from [`World::run`]'s `on_frame` (after the decision of the instant).
    pub fn observe(&mut self, world: &World) {
        if !world.step_index().is_multiple_of(self.stride) {
            return;
        }
        self.t.push(world.time());
        let order = world.vehicles();
        if self.vehicles.iter().zip(order).any(|(s, v)| s.id != v.id) {
            // The world re-sorted its vehicles: follow the ids.
            let mut by_id: std::collections::HashMap<u32, VehicleSeries> =
                self.vehicles.drain(..).map(|s| (s.id, s)).collect();
            self.vehicles = order
                .iter()
                .map(|v| {
                    by_id.remove(&v.id).unwrap_or_else(|| VehicleSeries {
                        id: v.id,
                        ..VehicleSeries::default()
                    })
                })
                .collect();
        }
        for ((series, state), step) in self
            .vehicles
            .iter_mut()
            .zip(world.states())
            .zip(world.steps())
        {
            let c = &step.command;
            series.x.push(state.position.x);
            series.y.push(state.position.y);
            series.heading.push(state.heading);
            series.u.push(c.u);
            series.u_desired.push(c.u_desired);
            series.gamma_plus.push(c.gamma_plus);
            series.gamma_minus.push(c.gamma_minus);
            series.in_conflict.push(c.in_conflict);
            series.follows_desired.push(c.follows_desired);
        }
    }
}

/// Writes `v` with the shortest round-trip `Display`, −0 as 0.
pub fn push_f64(out: &mut String, v: f64) {
    let v = if v == 0.0 { 0.0 } else { v };
    let _ = write!(out, "{v}");
}

/// The trajectory CSV: one row per vehicle per written instant, in vehicle order.
///
/// ```text
/// t,id,x,y,heading,u,u_desired,gamma_plus,gamma_minus,in_conflict
/// ```
/// Units: s, -, units, units, rad (unwrapped), rad/s, rad/s, rad, rad, true/false.
#[derive(Debug)]
pub struct TrajectoryCsv<W: Write> {
    out: W,
    line: String,
    every: usize,
    rows: u64,
}

impl<W: Write> TrajectoryCsv<W> {
    /// The header line (without the newline).
    pub const HEADER: &'static str =
        "t,id,x,y,heading,u,u_desired,gamma_plus,gamma_minus,in_conflict";

    /// The guarantee monitor's columns, appended by [`TrajectoryCsv::with_monitor`]:
    /// Theorem 1's and Theorem 2's premises held (true/false) and the number of sensed
    /// vehicles in conflict ([`deconflict::Premises`]).
    pub const MONITOR_COLUMNS: &'static str = "theorem1,theorem2,conflicts";

    /// Writes the header to `out`; [`TrajectoryCsv::observe`] then writes every `every`-th
    /// instant (0 is taken as 1).
    pub fn new(mut out: W, every: usize) -> io::Result<Self> {
        writeln!(out, "{}", Self::HEADER)?;
        Ok(TrajectoryCsv {
            out,
            line: String::new(),
            every: every.max(1),
            rows: 0,
        })
    }

    /// As [`TrajectoryCsv::new`] with the monitor's columns
    /// ([`TrajectoryCsv::MONITOR_COLUMNS`]) after the others; write instants with
    /// [`TrajectoryCsv::observe_monitored`].
    pub fn with_monitor(mut out: W, every: usize) -> io::Result<Self> {
        writeln!(out, "{},{}", Self::HEADER, Self::MONITOR_COLUMNS)?;
        Ok(TrajectoryCsv {
            out,
            line: String::new(),
            every: every.max(1),
            rows: 0,
        })
    }

    /// Writes the world's current instant if its index is a multiple of `every`.
    pub fn observe(&mut self, world: &World) -> io::Result<()> {
        self.write_instant(world, None)
    }

    /// [`TrajectoryCsv::observe`] with the monitor's columns from `premises` (one per
    /// vehicle, in world order: [`GuaranteeMonitor::premises`](crate::GuaranteeMonitor::premises)).
    pub fn observe_monitored(
        &mut self,
        world: &World,
        premises: &[deconflict::Premises],
    ) -> io::Result<()> {
        if premises.len() != world.vehicles().len() {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "{} premises for {} vehicles",
                    premises.len(),
                    world.vehicles().len()
                ),
            ));
        }
        self.write_instant(world, Some(premises))
    }

    fn write_instant(
        &mut self,
        world: &World,
        premises: Option<&[deconflict::Premises]>,
    ) -> io::Result<()> {
        if !world.step_index().is_multiple_of(self.every) {
            return Ok(());
        }
        let t = world.time();
        for (k, ((v, s), step)) in world
            .vehicles()
            .iter()
            .zip(world.states())
            .zip(world.steps())
            .enumerate()
        {
            let c = &step.command;
            let line = &mut self.line;
            line.clear();
            push_f64(line, t);
            let _ = write!(line, ",{}", v.id);
            for x in [
                s.position.x,
                s.position.y,
                s.heading,
                c.u,
                c.u_desired,
                c.gamma_plus,
                c.gamma_minus,
            ] {
                line.push(',');
                push_f64(line, x);
            }
            line.push_str(if c.in_conflict { ",true" } else { ",false" });
            if let Some(p) = premises.map(|p| &p[k]) {
                let _ = write!(line, ",{},{},{}", p.theorem1(), p.theorem2(), p.conflicts);
            }
            line.push('\n');
            self.out.write_all(line.as_bytes())?;
            self.rows += 1;
        }
        Ok(())
    }

    /// Rows written so far (excluding the header).
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Flushes and returns the writer.
    pub fn finish(mut self) -> io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

/// Controller parameters as recorded.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParamsRecord {
    /// d_sep, units.
    pub d_sep: f64,
    /// u_max, rad/s.
    pub u_max: f64,
    /// ε, rad.
    pub epsilon: f64,
    /// "symmetric" (eq. (28)) or "asymmetric" (eq. (42)).
    pub saturation: &'static str,
    /// Ratio of eq. (42) (asymmetric only).
    pub right_fraction: Option<f64>,
}

/// The options of `deconflict-live` as recorded (`docs/beyond-the-paper.md`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LiveRecord {
    /// τ, s; `None`: infinite (the paper's Definition 2).
    pub horizon: Option<f64>,
    /// Full cones kept within turning reach.
    pub near_field: bool,
    /// "nearest", "shared-sense" or "pair-sense".
    pub exit: &'static str,
    /// Bias of the shared sense, rad.
    pub bias: Option<f64>,
    /// Margin δ, rad.
    pub widening: f64,
}

impl From<deconflict::Live> for LiveRecord {
    fn from(live: deconflict::Live) -> Self {
        LiveRecord {
            horizon: live.horizon,
            near_field: live.near_field,
            exit: live.exit.name(),
            bias: live.exit.bias(),
            widening: live.widening,
        }
    }
}

/// Everything a finished run measured, as written to `metrics.json`. Contains no wall-clock
/// time, so it is byte-identical across runs and thread counts.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunSummary {
    /// Scenario name.
    pub scenario: String,
    /// Avoidance policy ("deconflict" or "none").
    pub policy: &'static str,
    /// Number of vehicles.
    pub n: usize,
    /// Time step Δt, s.
    pub dt: f64,
    /// Requested duration, s.
    pub duration: f64,
    /// Integration steps flown: round(duration / Δt).
    pub steps: usize,
    /// Sensing range, units (`null`: everyone senses everyone).
    pub sensing_range: Option<f64>,
    /// The imperfect-sensing model (absent when sensing is perfect, the default).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensing: Option<SensorModel>,
    /// Controller parameters.
    pub params: ParamsRecord,
    /// The options of `deconflict-live` (absent for every other policy).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub live: Option<LiveRecord>,
    /// Closest distance between any two vehicle centres, units (`null` if no pair ever
    /// sensed each other).
    pub min_separation: Option<f64>,
    /// Ids of that pair.
    pub min_separation_pair: Option<[u32; 2]>,
    /// When, s.
    pub min_separation_time: Option<f64>,
    /// Entries into collision (Definition 1), counted per pair and entry.
    pub collisions: usize,
    /// Distinct pairs (ids) that were ever in collision, the first
    /// [`RunSummary::MAX_LISTED`] in order (all of them unless `collision_pair_count` is larger).
    pub collision_pairs: Vec<[u32; 2]>,
    /// Number of distinct pairs ever in collision.
    pub collision_pair_count: usize,
    /// Pair-seconds spent in collision.
    pub time_in_collision: f64,
    /// First instant with no conflict and no collision, s (`null` if never).
    pub first_conflict_free_time: Option<f64>,
    /// Instants after that one at which some pair was in conflict or collision again.
    pub relapses: usize,
    /// Flown time, s.
    pub flown_time: f64,
    /// Per-vehicle metrics, for runs of at most [`RunSummary::MAX_LISTED`] vehicles (larger
    /// runs would make a file of hundreds of MB; see `vehicle_means`).
    pub vehicles: Vec<VehicleMetrics>,
    /// Means over all vehicles of the per-vehicle metrics (every run).
    pub vehicle_means: VehicleMeans,
    /// Warnings about the initial configuration.
    pub warnings: Vec<String>,
    /// Fractions of vehicle-time under each theorem's premises (the guarantee monitor,
    /// `docs/guarantees.md`); present only when the monitor ran (`run --monitor`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub guarantee_time_fraction: Option<crate::monitor::GuaranteeFractions>,
}

impl RunSummary {
    /// The summary of a finished run of `world` (call after [`World::run`]).
    pub fn of(world: &World, scenario: &str) -> Self {
        let settings = world.settings();
        let p = settings.params;
        let (saturation, right_fraction) = match p.saturation {
            Saturation::Asymmetric { right_fraction } => ("asymmetric", Some(right_fraction)),
            _ => ("symmetric", None),
        };
        let m = world.metrics();
        let min = m.min_separation();
        let collisions = m.collisions();
        RunSummary {
            scenario: scenario.to_string(),
            policy: world.policy_name(),
            n: world.vehicles().len(),
            dt: settings.dt,
            duration: settings.duration,
            steps: world.total_steps(),
            sensing_range: settings.sensing_range,
            sensing: Some(world.sensor_model()).filter(|m| !m.is_perfect()),
            params: ParamsRecord {
                d_sep: p.d_sep,
                u_max: p.u_max,
                epsilon: p.epsilon,
                saturation,
                right_fraction,
            },
            live: world.policy_live().map(LiveRecord::from),
            min_separation: min.map(|s| s.distance),
            min_separation_pair: min.map(|s| s.pair),
            min_separation_time: min.map(|s| s.time),
            collisions: collisions.events,
            collision_pairs: collisions
                .pairs
                .iter()
                .take(Self::MAX_LISTED)
                .copied()
                .collect(),
            collision_pair_count: collisions.pairs.len(),
            time_in_collision: collisions.time_inside,
            first_conflict_free_time: m.first_conflict_free_time(),
            relapses: m.relapses(),
            flown_time: m.flown_time(),
            vehicles: if m.vehicles().len() <= Self::MAX_LISTED {
                m.vehicles().to_vec()
            } else {
                Vec::new()
            },
            vehicle_means: VehicleMeans::of(m.vehicles()),
            warnings: world.warnings().to_vec(),
            guarantee_time_fraction: None,
        }
    }

    /// Longest list written out in full (vehicles, collision pairs).
    pub const MAX_LISTED: usize = 10_000;

    /// Pretty-printed JSON with a trailing newline.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("a RunSummary always serializes");
        s.push('\n');
        s
    }
}

/// Means over vehicles of the per-vehicle metrics (`None` where no vehicle has the metric).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct VehicleMeans {
    /// Time in conflict, s.
    pub time_in_conflict: f64,
    /// Fraction of time flying u_d.
    pub fraction_desired: f64,
    /// ∫u² dt, rad²/s.
    pub control_effort: f64,
    /// Sign changes of u per second.
    pub sign_changes_per_second: f64,
    /// Mean |cross-track error|, units.
    pub mean_cross_track: Option<f64>,
    /// Extra path length, units.
    pub extra_path_length: Option<f64>,
}

impl VehicleMeans {
    fn of(v: &[VehicleMetrics]) -> Self {
        let mean = |f: &dyn Fn(&VehicleMetrics) -> f64| {
            if v.is_empty() {
                0.0
            } else {
                v.iter().map(f).sum::<f64>() / v.len() as f64
            }
        };
        let mean_opt = |f: &dyn Fn(&VehicleMetrics) -> Option<f64>| {
            let vals: Vec<f64> = v.iter().filter_map(f).collect();
            (!vals.is_empty()).then(|| vals.iter().sum::<f64>() / vals.len() as f64)
        };
        VehicleMeans {
            time_in_conflict: mean(&|m| m.time_in_conflict),
            fraction_desired: mean(&|m| m.fraction_desired),
            control_effort: mean(&|m| m.control_effort),
            sign_changes_per_second: mean(&|m| m.sign_changes_per_second),
            mean_cross_track: mean_opt(&|m| m.mean_cross_track),
            extra_path_length: mean_opt(&|m| m.extra_path_length),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_are_shortest_round_trip_and_negative_zero_is_zero() {
        let mut s = String::new();
        for v in [0.1, -0.0, 1e-20, 2.0, -1.5] {
            push_f64(&mut s, v);
            s.push(' ');
        }
        assert_eq!(s, "0.1 0 0.00000000000000000001 2 -1.5 ");
    }
}
