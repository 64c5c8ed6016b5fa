//! The guarantee monitor over a running world: each vehicle's [`Premises`] at each instant
//! and the fraction of vehicle-time each theorem's premises held (`metrics.json`'s
//! `guarantee_time_fraction`, `docs/guarantees.md`).
//!
//! ```text
//! theorem1 = Σ_k Σ_i [premises of i at instant k: Theorem 1] / (n · K)   over the K flown instants
//! theorem2 = the same with Theorem 2's premises
//! ```
//! Opt-in: a world runs the same without it (the control call never computes it), and
//! `deconflict run --monitor` (or `monitor = true` in a scenario) asks for it. A vehicle's
//! premises are computed from the true states of the vehicles it senses (everyone, or those
//! within the sensing range), with its d_sep to each and the world's Δt
//! ([`deconflict::premises`]). Both theorems assume every vehicle flies the paper's law (or,
//! at worst, holds a zero turn rate): under another policy, and for a non-cooperative
//! vehicle or one that senses a non-cooperative vehicle, every premise is reported as not
//! holding.

use deconflict::{premises, Premises, Sensed, Sensing};
use serde::Serialize;

use crate::error::SimError;
use crate::grid::Grid;
use crate::methods::{ASYMMETRIC_LAW, PAPER_LAW};
use crate::world::World;

/// Fractions of vehicle-time in [0, 1] under each theorem's premises.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct GuaranteeFractions {
    /// Theorem 1: conflict-free (and equal speeds, Δt within the bound).
    pub theorem1: f64,
    /// Theorem 2: at most one conflict, with a vehicle at least d_min away.
    pub theorem2: f64,
}

/// Premises that hold for no vehicle (another policy, a non-cooperative vehicle).
const NONE_HOLD: Premises = Premises {
    conflicts: 0,
    collisions: 0,
    conflicts_beyond_d_min: false,
    equal_speed_conflicts: false,
    equal_speeds: false,
    dt_within_bound: false,
};

/// The monitor: call [`GuaranteeMonitor::observe`] from [`World::run`]'s `on_frame`.
#[derive(Debug, Default)]
pub struct GuaranteeMonitor {
    current: Vec<Premises>,
    sensed: Vec<Sensed>,
    list: Vec<Sensed>,
    ids: Vec<usize>,
    grid: Grid,
    held: [u64; 2],
    vehicle_instants: u64,
}

impl GuaranteeMonitor {
    /// An empty monitor.
    pub fn new() -> Self {
        GuaranteeMonitor::default()
    }

    /// The premises of every vehicle at the world's current instant, in world order.
    /// Counts the instant into the fractions when it is flown (not the last instant of a
    /// run with steps).
    ///
    /// # Runtime
    /// O(n²) with all-to-all sensing, O(n k) with a sensing range (k in range), like the
    /// world's own step.
    pub fn observe(&mut self, world: &World) -> Result<(), SimError> {
        let settings = world.settings();
        let (states, vehicles) = (world.states(), world.vehicles());
        let n = states.len();
        let paper = [PAPER_LAW.name, ASYMMETRIC_LAW.name].contains(&world.policy_name());
        self.current.clear();
        self.sensed.clear();
        self.sensed.extend(
            states
                .iter()
                .zip(vehicles)
                .map(|(s, v)| Sensed::new(s, v.radius)),
        );
        if let Some(range) = settings.sensing_range {
            self.grid.rebuild(states.iter().map(|s| s.position), range);
        }
        for i in 0..n {
            if !paper || !vehicles[i].cooperative {
                self.current.push(NONE_HOLD);
                continue;
            }
            let own = &states[i];
            let (list, ids, sensed) = (&mut self.list, &mut self.ids, &self.sensed);
            list.clear();
            ids.clear();
            match settings.sensing_range {
                None => ids.extend((0..n).filter(|&j| j != i)),
                Some(range) => {
                    self.grid.for_each_candidate(own.position, |j| {
                        let d = states[j].position - own.position;
                        if j != i && d.length_squared() < range * range {
                            ids.push(j);
                        }
                    });
                    ids.sort_unstable();
                }
            }
            // A non-cooperative neighbour may turn at will: outside both theorems (they allow
            // only vehicles flying the law or a zero turn rate).
            if ids.iter().any(|&j| !vehicles[j].cooperative) {
                self.current.push(NONE_HOLD);
                continue;
            }
            let radius = vehicles[i].radius;
            list.extend(
                ids.iter()
                    .map(|&j| sensed[j].with_d_sep(radius + vehicles[j].radius)),
            );
            let p = premises(
                own,
                Sensing::list(&self.list),
                &settings.params,
                Some(settings.dt),
            )
            .map_err(|e| SimError::law(format!("vehicle {} (monitor)", vehicles[i].id), e))?;
            self.current.push(p);
        }
        let flown = world.step_index() < world.total_steps() || world.total_steps() == 0;
        if flown {
            self.vehicle_instants += n as u64;
            self.held[0] += self.current.iter().filter(|p| p.theorem1()).count() as u64;
            self.held[1] += self.current.iter().filter(|p| p.theorem2()).count() as u64;
        }
        Ok(())
    }

    /// Each vehicle's premises at the last observed instant, in world order.
    pub fn premises(&self) -> &[Premises] {
        &self.current
    }

    /// The fractions of vehicle-time so far (0 before any instant was counted).
    pub fn fractions(&self) -> GuaranteeFractions {
        let total = self.vehicle_instants.max(1) as f64;
        GuaranteeFractions {
            theorem1: self.held[0] as f64 / total,
            theorem2: self.held[1] as f64 / total,
        }
    }
}
