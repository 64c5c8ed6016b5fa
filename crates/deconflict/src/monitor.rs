//! The guarantee monitor: which of the paper's premises hold for one vehicle at one instant,
//! so that a user knows whether it flies inside a proven regime or on heuristics.
//!
//! ```text
//! Theorem 1  conflict-free now (no pair in conflict, Definition 2)  ⇒  conflict-free for all t
//! Theorem 2  two vehicles, equal speed v, ‖r‖ ≥ d_min                ⇒  never a collision
//!            d_min = d_sep √(4v / (u_max d_sep) + 1)                                   (40)
//! Discrete   Δt ≤ ε / (4 u_max)   (held control, docs/guarantees.md)
//! ```
//! Per vehicle i, from what it senses:
//! * **conflict-free** — no sensed j is in conflict with i (eq. (10)) or inside d_sep (eq. (9)).
//!   Conflicts are symmetric, so every vehicle's monitor saying so is Theorem 1's premise for
//!   the system.
//! * **every conflicted pair beyond d_min** — each j in conflict with i is at least d_min of
//!   eq. (40) away and flies i's speed (the paper's homogeneous v; for unequal speeds the
//!   premise is false, see [`Premises::equal_speed_conflicts`]).
//! * **equal speeds** — every sensed vehicle flies the own speed (Sec. II's homogeneous v).
//! * **single conflict** — at most one sensed vehicle is in conflict with i (Theorem 2 is a
//!   two-vehicle statement).
//! * **Δt within the bound** — the control step is short enough for the held-control version
//!   of Theorem 1 ([`discrete_step_bound`]).
//!
//! [`Premises::theorem1`] and [`Premises::theorem2`] combine them. The monitor is a separate
//! call (O(k) for k sensed vehicles, no allocation): [`Controller::decide`](crate::Controller::decide)
//! does not compute it, so the control call costs the same with or without it.

use crate::error::{check, Error};
use crate::pair::Relative;
use crate::params::Params;
use crate::sensing::Sensing;
use crate::state::VehicleState;

/// Relative speeds below this fraction of the two speeds count as zero when deciding
/// whether a pair is in conflict (two parallel vehicles of equal speed differ in velocity by
/// sin/cos rounding only, ~1e-16, which Definition 2 taken literally calls a conflict 10¹⁶ s
/// ahead). The simulator's metrics use the same floor.
pub const MONITOR_SPEED_FLOOR: f64 = 1e-12;

/// Which of the paper's premises hold for one vehicle at one instant ([`premises`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Premises {
    /// Sensed vehicles in conflict with this one (Definition 2, eq. (10)).
    pub conflicts: usize,
    /// Sensed vehicles closer than their d_sep (a collision, Definition 1, eq. (9)).
    pub collisions: usize,
    /// Every vehicle in conflict with this one is at least its pair's d_min (eq. (40)) away.
    /// `true` when there is none.
    pub conflicts_beyond_d_min: bool,
    /// Every vehicle in conflict with this one flies this vehicle's speed (Theorem 2 assumes
    /// one v for all). `true` when there is none.
    pub equal_speed_conflicts: bool,
    /// Every sensed vehicle flies this vehicle's speed (Sec. II: one v for the group; both
    /// theorems assume it).
    pub equal_speeds: bool,
    /// Δt ≤ [`discrete_step_bound`]; `true` when the caller gave no Δt (continuous time).
    pub dt_within_bound: bool,
}

impl Premises {
    /// No conflict and no collision with any sensed vehicle: Theorem 1's premise (for the
    /// system, when every vehicle's monitor says so).
    pub fn conflict_free(&self) -> bool {
        self.conflicts == 0 && self.collisions == 0
    }

    /// At most one sensed vehicle in conflict with this one.
    pub fn single_conflict(&self) -> bool {
        self.conflicts <= 1
    }

    /// Theorem 1 applies: conflict-free, among vehicles of one speed, at a Δt within the
    /// discrete-time bound.
    #[doc(alias = "theorem_1")]
    pub fn theorem1(&self) -> bool {
        self.conflict_free() && self.equal_speeds && self.dt_within_bound
    }

    /// Theorem 2 applies: no collision, at most one conflict, with a vehicle of the same
    /// speed at least d_min (eq. (40)) away, at a Δt within the discrete-time bound. A
    /// conflict-free vehicle satisfies it too (the premise is "separated by at least d_min
    /// whenever in conflict").
    #[doc(alias = "theorem_2")]
    pub fn theorem2(&self) -> bool {
        self.collisions == 0
            && self.single_conflict()
            && self.conflicts_beyond_d_min
            && self.equal_speed_conflicts
            && self.dt_within_bound
    }
}

/// The largest control step Δt (s) for which the held-control (zero-order-hold) version of
/// Theorem 1 holds under the paper's law: Δt ≤ ε / (4 u_max). ∞ when u_max = 0.
///
/// Derivation (`docs/guarantees.md`): for two vehicles of equal speed the pair's margin
/// g = 2(|β| − α) is the same from both vehicles (γ_ij^± = γ_ji^±), and while the pair is
/// conflict-free eqs. (32), (36), (37) give dg/dt ≥ ±u_i ± u_j ≥ −2 u_max. If g ≤ ε/2 at
/// a sample, both vehicles are in the inner half of F's transition band, where F has the
/// sign (38) demands (F ≥ (u_max + u_d)/2 ≥ 0 for γ⁺ ≤ ε/2, γ⁻ ≥ ε), so the held controls
/// keep g from falling during the step; if g > ε/2, it falls by at most 2 u_max Δt ≤ ε/2
/// in the step. Either way the pair stays conflict-free through the step.
///
/// Errors: a non-finite or non-positive ε, a negative or non-finite u_max.
pub fn discrete_step_bound(params: &Params) -> Result<f64, Error> {
    let eps = check("epsilon", params.epsilon, |e| e > 0.0, "epsilon > 0")?;
    let u_max = check("u_max", params.u_max, |u| u >= 0.0, "u_max >= 0")?;
    if u_max == 0.0 {
        return Ok(f64::INFINITY);
    }
    Ok(eps / (4.0 * u_max))
}

/// The discrete-time margin as an option: `params` with ε widened to at least 4 u_max Δt,
/// the smallest ε for which `dt` is within [`discrete_step_bound`] (unchanged when it already
/// is). The measurements behind it are in `docs/guarantees.md`: without it losses of
/// separation appear from Δt ≈ ε/u_max on; with it none in the same encounters.
///
/// A wider ε lowers the law's gain (Sec. IV-C: slower, smoother avoidance, more robust to
/// delay) and starts avoidance earlier; it never changes the cones or d_sep.
///
/// Errors: invalid `params`, a non-finite or non-positive `dt`.
pub fn dt_margin_params(params: &Params, dt: f64) -> Result<Params, Error> {
    params.validate()?;
    let dt = check("dt", dt, |d| d > 0.0, "dt > 0")?;
    let epsilon = params.epsilon.max(4.0 * params.u_max * dt);
    check("epsilon", epsilon, |e| e.is_finite(), "finite")?;
    Ok(Params { epsilon, ..*params })
}

/// Which premises hold for `own` given what it senses, with control step `dt` (s; `None`
/// for continuous time). Uses the sensed vehicles' d_sep and `params.u_max` for d_min.
///
/// Errors name the field (and sensed vehicle) of any non-finite value, as
/// [`Controller::decide`](crate::Controller::decide) does, and a non-positive or non-finite
/// `dt`.
///
/// # Runtime
/// O(k) for k sensed vehicles: one closest-approach test per pair and a square root for
/// each pair in conflict; no allocation.
pub fn premises<'a>(
    own: &VehicleState,
    sensing: impl Into<Sensing<'a>>,
    params: &Params,
    dt: Option<f64>,
) -> Result<Premises, Error> {
    own.validate()?;
    params.validate()?;
    let dt_within_bound = match dt {
        None => true,
        Some(dt) => {
            let dt = check("dt", dt, |d| d > 0.0, "dt > 0")?;
            dt <= discrete_step_bound(params)?
        }
    };
    let sensing = sensing.into();
    let mut p = Premises {
        conflicts: 0,
        collisions: 0,
        conflicts_beyond_d_min: true,
        equal_speed_conflicts: true,
        equal_speeds: true,
        dt_within_bound,
    };
    for (index, s) in sensing.others() {
        let state = s.state();
        state.validate().map_err(|e| e.for_neighbour(index))?;
        let d_sep = check("d_sep", s.d_sep(), |d| d > 0.0, "d_sep > 0")
            .map_err(|e| e.for_neighbour(index))?;
        if s.speed() != own.speed {
            p.equal_speeds = false;
        }
        let rel = Relative::between(own, &state);
        if rel.is_collision(d_sep) {
            p.collisions += 1;
            continue;
        }
        let floor = MONITOR_SPEED_FLOOR * (own.speed + s.speed());
        if rel.velocity.length() <= floor || !rel.is_conflict(d_sep) {
            continue;
        }
        p.conflicts += 1;
        if s.speed() != own.speed {
            p.equal_speed_conflicts = false;
        }
        if params.u_max == 0.0 {
            p.conflicts_beyond_d_min = false;
            continue;
        }
        // eq. (40) with the pair's own d_sep; the pair's mean speed stands for v (equal
        // speeds: exactly v).
        let v = 0.5 * (own.speed + s.speed());
        let d_min = d_sep * (4.0 * v / (params.u_max * d_sep) + 1.0).sqrt();
        if rel.position.length() < d_min {
            p.conflicts_beyond_d_min = false;
        }
    }
    Ok(p)
}
