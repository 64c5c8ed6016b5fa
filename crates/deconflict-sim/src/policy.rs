//! Avoidance policies: the plug-in point where the paper's law and the baselines meet the
//! same vehicles. A policy maps (own state, u_d, sensed vehicles) to a turn rate.

use deconflict::{Controller, Error, Neighbour, Params, VehicleState};

/// What one vehicle flies for one step, and the avoidance diagnostics of the paper's law.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Command {
    /// Turn rate flown over the step, rad/s, within ±u_max.
    pub u: f64,
    /// Desired turn rate after saturation (eq. (28)/(42)), rad/s.
    pub u_desired: f64,
    /// γ⁺ of the paper's law for this vehicle (diagnostic for every policy), rad.
    pub gamma_plus: f64,
    /// γ⁻, rad.
    pub gamma_minus: f64,
    /// The own heading is inside a united cone (the law's view, incl. inside-d_sep cones).
    pub in_conflict: bool,
    /// The command equals the desired control (within 1e-12 rad/s).
    pub follows_desired: bool,
}

/// Per-thread scratch space handed to policies, reused across vehicles and steps.
#[derive(Clone, Debug)]
pub struct Scratch {
    /// The paper's controller with its buffers (always present: it supplies diagnostics).
    pub controller: Controller,
    /// Buffer for ORCA's neighbour list.
    pub agents: Vec<std::borrow::Cow<'static, dodgy_2d::Agent>>,
}

impl Scratch {
    /// Scratch for `params`.
    pub fn new(params: Params) -> Result<Self, Error> {
        Ok(Scratch {
            controller: Controller::new(params)?,
            agents: Vec::new(),
        })
    }
}

/// An avoidance method driving constant-speed, turn-rate-limited unicycles.
pub trait Avoidance: Send + Sync + core::fmt::Debug {
    /// Short name for reports, e.g. "deconflict".
    fn name(&self) -> &'static str;

    /// The command for `own` given its unsaturated desired turn rate and what it senses.
    /// Must depend only on its arguments (decentralized, deterministic).
    fn command(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensed: &[Neighbour],
        dt: f64,
    ) -> Result<Command, Error>;
}

/// The paper's law, eqs. (21)–(29), through [`deconflict::Controller`].
#[derive(Clone, Copy, Debug, Default)]
pub struct Deconflict;

impl Avoidance for Deconflict {
    fn name(&self) -> &'static str {
        "deconflict"
    }

    fn command(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensed: &[Neighbour],
        _dt: f64,
    ) -> Result<Command, Error> {
        let d = scratch
            .controller
            .decide_neighbours(own, u_desired, sensed)?;
        Ok(Command {
            u: d.u,
            u_desired: d.u_desired,
            gamma_plus: d.gamma_plus(),
            gamma_minus: d.gamma_minus(),
            in_conflict: d.in_conflict(),
            follows_desired: d.follows_desired() || (d.u - d.u_desired).abs() <= 1e-12,
        })
    }
}

/// No avoidance: fly u_d limited to ±u_max (eq. (2)); γ± still reported for diagnostics.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoAvoidance;

impl Avoidance for NoAvoidance {
    fn name(&self) -> &'static str {
        "none"
    }

    fn command(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensed: &[Neighbour],
        dt: f64,
    ) -> Result<Command, Error> {
        let mut c = Deconflict.command(scratch, own, u_desired, sensed, dt)?;
        fly_desired(&mut c, scratch.controller.params().u_max, u_desired);
        Ok(c)
    }
}

/// Overrides a command with the desired control limited to ±u_max (a non-cooperative
/// vehicle, or the `none` baseline).
pub fn fly_desired(c: &mut Command, u_max: f64, u_desired: f64) {
    c.u = u_desired.clamp(-u_max, u_max);
    c.u_desired = c.u;
    c.follows_desired = true;
}
