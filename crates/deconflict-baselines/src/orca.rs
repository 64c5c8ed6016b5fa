//! ORCA (van den Berg et al., RVO2) through the `dodgy_2d` crate, adapted to unicycles.
//!
//! ORCA chooses a new *velocity*; our vehicles hold their speed and steer by turn rate. The
//! adaptation is the one used to fly ORCA on fixed-wing aircraft and boats:
//! ```text
//! preferred velocity   v_pref = v e(ψ + u_d / k_ψ)       (the heading u_d would reach)
//! ORCA                 v_new  = ORCA(v_pref; neighbours, τ, Δt), |v_new| ≤ v
//! turn-rate command    u = clip(k_ψ · wrap(∠v_new − ψ), ±u_max),   speed unchanged
//! ```
//! With no neighbour in the way v_new = v_pref and u = u_d exactly (for |u_d| ≤ u_max), so
//! ORCA and the paper's law share the same desired behaviour. If ORCA asks for (near) zero
//! velocity its direction is meaningless and the vehicle keeps flying u_d.
//!
//! Guards, because `dodgy_2d` is f32 and panics or draws unseeded random numbers on
//! degenerate input: coordinates are made relative to the own vehicle before the f32
//! conversion (no loss of precision far from the origin); a neighbour at exactly the own
//! position is moved 1e-3 units along the own vehicle's left normal (deterministic instead of
//! the crate's random direction); Δt must be > 0 (the world guarantees it).

use std::borrow::Cow;

use deconflict::angle::wrap_to_pi;
use deconflict::{Error, Sensed, Sensing, Vec2, VehicleState};
use deconflict_sim::{Avoidance, Scratch, Steer};
use dodgy_2d::{Agent, AvoidanceOptions};

/// ORCA policy parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orca {
    /// τ: ORCA's time horizon for other agents, s (RVO2's examples use 5–10).
    pub time_horizon: f64,
    /// k_ψ: heading-tracking gain turning v_new into a turn rate, 1/s.
    pub heading_gain: f64,
}

impl Default for Orca {
    /// τ = 5 s, k_ψ = 2 /s.
    fn default() -> Self {
        Orca {
            time_horizon: 5.0,
            heading_gain: 2.0,
        }
    }
}

impl Orca {
    /// The new velocity ORCA picks for `own` (relative frame: own at the origin).
    /// `agents` is a reusable buffer (owned entries, so no allocation per call).
    pub fn avoiding_velocity<'a>(
        &self,
        agents: &mut Vec<Cow<'static, Agent>>,
        own: &VehicleState,
        preferred: Vec2,
        sensed: impl IntoIterator<Item = &'a Sensed>,
        dt: f64,
    ) -> Vec2 {
        agents.clear();
        let mut own_radius = f32::INFINITY;
        for s in sensed {
            let mut rel = s.position() - own.position;
            if rel.length_squared() == 0.0 {
                rel = Vec2::from_angle(own.heading + core::f64::consts::FRAC_PI_2) * 1e-3;
            }
            let v = s.velocity();
            // Pair separation d_sep = r_i + r_j; split evenly so r_i + r_j matches.
            let r = (s.d_sep() * 0.5) as f32;
            own_radius = own_radius.min(r);
            agents.push(Cow::Owned(Agent {
                position: dodgy_2d::Vec2::new(rel.x as f32, rel.y as f32),
                velocity: dodgy_2d::Vec2::new(v.x as f32, v.y as f32),
                radius: r,
                avoidance_responsibility: 1.0,
            }));
        }
        let v = own.velocity();
        let me = Agent {
            position: dodgy_2d::Vec2::ZERO,
            velocity: dodgy_2d::Vec2::new(v.x as f32, v.y as f32),
            radius: if own_radius.is_finite() {
                own_radius
            } else {
                1.0
            },
            avoidance_responsibility: 1.0,
        };
        let options = AvoidanceOptions {
            obstacle_margin: 0.0,
            time_horizon: self.time_horizon as f32,
            obstacle_time_horizon: self.time_horizon as f32,
        };
        let out = me.compute_avoiding_velocity(
            agents,
            &[],
            dodgy_2d::Vec2::new(preferred.x as f32, preferred.y as f32),
            own.speed as f32,
            dt.max(1e-6) as f32,
            &options,
        );
        Vec2::new(out.x as f64, out.y as f64)
    }
}

/// ORCA's reusable buffer of neighbour agents (owned entries: no allocation per call).
pub type OrcaAgents = Vec<Cow<'static, Agent>>;

impl Orca {
    /// The command ORCA flies for `own` against `others` (the module's adaptation), with
    /// `agents` as buffer.
    pub fn steer<'a>(
        &self,
        agents: &mut OrcaAgents,
        own: &VehicleState,
        u_desired: f64,
        u_max: f64,
        others: impl IntoIterator<Item = &'a Sensed>,
        dt: f64,
    ) -> Steer {
        let u_d = u_desired.clamp(-u_max, u_max);
        let preferred = Vec2::from_angle(own.heading + u_d / self.heading_gain) * own.speed;
        let v_new = self.avoiding_velocity(agents, own, preferred, others, dt);
        let u = if v_new.length() < 1e-6 * own.speed.max(1e-12) {
            u_d
        } else {
            (self.heading_gain * wrap_to_pi(v_new.angle() - own.heading)).clamp(-u_max, u_max)
        };
        Steer {
            u,
            u_desired: u_d,
            follows_desired: (u - u_d).abs() <= 1e-9,
            gammas: None,
        }
    }
}

impl Avoidance for Orca {
    fn name(&self) -> &'static str {
        "orca"
    }

    /// Reads a shared list in place (no copy per vehicle), as the paper's law does.
    fn steer(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensing: Sensing<'_>,
        dt: f64,
    ) -> Result<Steer, Error> {
        let u_max = scratch.params().u_max;
        let agents = scratch.buffers::<OrcaAgents>();
        Ok(self.steer(
            agents,
            own,
            u_desired,
            u_max,
            sensing.others().map(|(_, n)| n),
            dt,
        ))
    }
}
