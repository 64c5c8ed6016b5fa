//! Avoidance policies: the plug-in point where the paper's law and the baselines meet the
//! same vehicles. A policy maps (own state, u_d, what the vehicle senses) to a turn rate.
//!
//! The engine knows only this trait and the laws of the core crate (the paper's law, its
//! `deconflict-live` extension, no avoidance); baselines live in their own crate and reach
//! the engine through a registry of methods. The γ± diagnostics of every run come from the
//! engine: a policy that steers by its own cones reports theirs, and for every other policy
//! the engine evaluates the paper's law beside it, once.

use std::any::Any;

use deconflict::{Controller, Error, Gammas, Live, Params, Sensing, VehicleState};

/// What a policy decides for one vehicle and step: the turn rate, and the γ± of its own
/// cones if it steers by cones.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Steer {
    /// Turn rate to fly over the step, rad/s, within ±u_max.
    pub u: f64,
    /// Desired turn rate after saturation (eq. (28)/(42)), rad/s.
    pub u_desired: f64,
    /// The turn rate equals the desired control (within the policy's tolerance, ≤ 1e-9
    /// rad/s).
    pub follows_desired: bool,
    /// γ± of the cone law the policy steers by, if it steers by one (the paper's law and
    /// its variants); `None` lets the engine supply the paper's law's as a diagnostic.
    pub gammas: Option<Gammas>,
}

impl Steer {
    /// The desired control limited to ±u_max (eq. (2)), no cones: what a vehicle that does
    /// not avoid flies.
    pub fn desired(u_max: f64, u_desired: f64) -> Self {
        let u = u_desired.clamp(-u_max, u_max);
        Steer {
            u,
            u_desired: u,
            follows_desired: true,
            gammas: None,
        }
    }

    /// What a decision of the paper's law (or of its extension) steers, with its γ±.
    pub fn of_decision(d: &deconflict::Decision) -> Self {
        Steer {
            u: d.u,
            u_desired: d.u_desired,
            follows_desired: d.follows_desired() || (d.u - d.u_desired).abs() <= 1e-12,
            gammas: Some(d.gammas),
        }
    }
}

/// What one vehicle flies for one step, with the cone law's diagnostics: the policy's own
/// γ±, or the paper's law's evaluated beside a policy without cones.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Command {
    /// Turn rate flown over the step, rad/s, within ±u_max.
    pub u: f64,
    /// Desired turn rate after saturation (eq. (28)/(42)), rad/s.
    pub u_desired: f64,
    /// γ⁺ of the cone law for this vehicle (diagnostic for every policy), rad.
    pub gamma_plus: f64,
    /// γ⁻, rad.
    pub gamma_minus: f64,
    /// The own heading is inside a united cone (the law's view, incl. inside-d_sep cones).
    pub in_conflict: bool,
    /// The command equals the desired control (within the policy's tolerance).
    pub follows_desired: bool,
}

impl Command {
    /// The command `steer` flies, with diagnostics `gammas`.
    pub fn new(steer: &Steer, gammas: &Gammas) -> Self {
        Command {
            u: steer.u,
            u_desired: steer.u_desired,
            gamma_plus: gammas.gamma_plus,
            gamma_minus: gammas.gamma_minus,
            in_conflict: gammas.in_conflict(),
            follows_desired: steer.follows_desired,
        }
    }

    /// Overrides the command with the desired control limited to ±u_max (a non-cooperative
    /// vehicle); γ± are kept.
    pub fn fly_desired(&mut self, u_max: f64, u_desired: f64) {
        let desired = Steer::desired(u_max, u_desired);
        (self.u, self.u_desired, self.follows_desired) =
            (desired.u, desired.u_desired, desired.follows_desired);
    }
}

/// Per-thread scratch space handed to policies, reused across vehicles and steps: the
/// paper's controller with its buffers, and one slot for a policy's own buffers.
#[derive(Debug)]
pub struct Scratch {
    controller: Controller,
    slot: Option<Box<dyn Any + Send>>,
}

impl Scratch {
    /// Scratch for a world with `params`.
    pub fn new(params: Params) -> Result<Self, Error> {
        Ok(Scratch {
            controller: Controller::new(params)?,
            slot: None,
        })
    }

    /// The world's parameters.
    pub fn params(&self) -> &Params {
        self.controller.params()
    }

    /// The paper's law with the world's parameters.
    pub fn controller(&mut self) -> &mut Controller {
        &mut self.controller
    }

    /// The policy's own buffers of type `T`, made with `T::default()` on first use (or
    /// when the slot held another type: a scratch handed from one policy to another).
    pub fn buffers<T: Default + Send + 'static>(&mut self) -> &mut T {
        let fresh = !self.slot.as_ref().is_some_and(|b| b.is::<T>());
        if fresh {
            self.slot = Some(Box::new(T::default()));
        }
        match self.slot.as_mut().and_then(|b| b.downcast_mut::<T>()) {
            Some(t) => t,
            // Unreachable: the slot was just filled with a T.
            None => unreachable!("scratch slot holds a {}", std::any::type_name::<T>()),
        }
    }

    /// The paper's law's γ± for `own` (the engine's diagnostic for policies without cones;
    /// also the check of every input: the first bad value is a named error).
    pub fn paper_gammas(
        &mut self,
        own: &VehicleState,
        u_desired: f64,
        sensing: Sensing<'_>,
    ) -> Result<Gammas, Error> {
        Ok(self.controller.decide(own, u_desired, sensing)?.gammas)
    }
}

/// An avoidance method driving constant-speed, turn-rate-limited unicycles.
pub trait Avoidance: Send + Sync + core::fmt::Debug {
    /// Short name for reports, e.g. "deconflict".
    fn name(&self) -> &'static str;

    /// The command for `own` given its unsaturated desired turn rate and what it senses:
    /// its own list, or a list shared by all vehicles with the own entry in it (all-to-all
    /// sensing; [`Sensing::others`] leaves that entry out). Must depend only on its
    /// arguments (decentralized, deterministic), and give the same command for a shared
    /// list as for the same list without the own entry.
    ///
    /// Unless [`Avoidance::steers_by_cones`], the engine has checked the inputs with the
    /// paper's law before the call.
    fn steer(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensing: Sensing<'_>,
        dt: f64,
    ) -> Result<Steer, Error>;

    /// `true` for a policy that steers by collision cones and reports their γ± in
    /// [`Steer::gammas`] (it then also checks its inputs). Otherwise the engine evaluates
    /// the paper's law beside the policy for the γ± diagnostics.
    fn steers_by_cones(&self) -> bool {
        false
    }

    /// The extension's options, for a policy that flies `deconflict-live` (recorded in
    /// `metrics.json`); `None` for every other policy.
    fn live(&self) -> Option<Live> {
        None
    }
}

/// The command of `policy` for `own`, with γ±: the policy's own, or the paper's law's
/// evaluated beside a policy without cones (once, before it: the check of every input).
/// What the engine runs for each vehicle and step; tests and tools call it to get the same.
pub fn command(
    policy: &dyn Avoidance,
    scratch: &mut Scratch,
    own: &VehicleState,
    u_desired: f64,
    sensing: Sensing<'_>,
    dt: f64,
) -> Result<Command, Error> {
    let diagnostic = if policy.steers_by_cones() {
        None
    } else {
        Some(scratch.paper_gammas(own, u_desired, sensing)?)
    };
    let steer = policy.steer(scratch, own, u_desired, sensing, dt)?;
    let gammas = match (steer.gammas, diagnostic) {
        (Some(g), _) | (None, Some(g)) => g,
        (None, None) => scratch.paper_gammas(own, u_desired, sensing)?,
    };
    Ok(Command::new(&steer, &gammas))
}

/// The paper's law, eqs. (21)–(29), through [`deconflict::Controller`].
#[derive(Clone, Copy, Debug, Default)]
pub struct Deconflict;

impl Avoidance for Deconflict {
    fn name(&self) -> &'static str {
        "deconflict"
    }

    fn steer(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensing: Sensing<'_>,
        _dt: f64,
    ) -> Result<Steer, Error> {
        Ok(Steer::of_decision(
            &scratch.controller.decide(own, u_desired, sensing)?,
        ))
    }

    fn steers_by_cones(&self) -> bool {
        true
    }
}

/// No avoidance: fly u_d limited to ±u_max (eq. (2)); γ± still reported for diagnostics.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoAvoidance;

impl Avoidance for NoAvoidance {
    fn name(&self) -> &'static str {
        "none"
    }

    fn steer(
        &self,
        scratch: &mut Scratch,
        _own: &VehicleState,
        u_desired: f64,
        _sensing: Sensing<'_>,
        _dt: f64,
    ) -> Result<Steer, Error> {
        Ok(Steer::desired(scratch.params().u_max, u_desired))
    }
}

/// The paper's law with u_d saturated by eq. (42) before the law:
///
/// ```text
/// −right_fraction · u_max ≤ u_d ≤ u_max                                     (42)
/// ```
/// Sec. IV-C: two vehicles flying side by side, each kept by the other's cone from turning
/// toward it with equal and opposite saturated u_d, fly parallel forever; favouring left turns
/// breaks that symmetry. Since the world's controller saturates symmetrically, limiting u_d
/// first is exactly eq. (42). The γ diagnostics are the law's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AsymmetricDeconflict {
    /// Fraction of u_max allowed for desired right turns, in [0, 1] (paper: ½).
    pub right_fraction: f64,
}

impl Avoidance for AsymmetricDeconflict {
    fn name(&self) -> &'static str {
        "deconflict-asym"
    }

    fn steer(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensing: Sensing<'_>,
        dt: f64,
    ) -> Result<Steer, Error> {
        let u_max = scratch.params().u_max;
        let limited = u_desired.clamp(-self.right_fraction * u_max, u_max);
        Deconflict.steer(scratch, own, limited, sensing, dt)
    }

    fn steers_by_cones(&self) -> bool {
        true
    }
}

/// `deconflict-live`: the paper's law with the options of [`deconflict::Live`] (finite
/// horizon, near field, shared rotation sense, widening; `docs/beyond-the-paper.md`). The γ
/// diagnostics are those of the extended law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeconflictLive {
    /// The extension's options; [`Live::PAPER`] flies the paper's law.
    pub live: Live,
}

impl DeconflictLive {
    /// The recommended options for the world's u_max and ε ([`Live::recommended`]).
    pub fn recommended(params: &Params) -> Self {
        DeconflictLive {
            live: Live::recommended(params.u_max, params.epsilon),
        }
    }
}

/// The live controller of one thread, rebuilt when the options change.
#[derive(Debug, Default)]
struct LiveController(Option<Controller>);

impl Avoidance for DeconflictLive {
    fn name(&self) -> &'static str {
        "deconflict-live"
    }

    fn live(&self) -> Option<Live> {
        Some(self.live)
    }

    fn steers_by_cones(&self) -> bool {
        true
    }

    fn steer(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensing: Sensing<'_>,
        _dt: f64,
    ) -> Result<Steer, Error> {
        // The world's parameters with these options; validated only when the controller is
        // (re)built, not on every call.
        let params = Params {
            live: self.live,
            ..*scratch.params()
        };
        let controller = match &mut scratch.buffers::<LiveController>().0 {
            Some(c) if *c.params() == params => c,
            slot => slot.insert(Controller::new(params)?),
        };
        Ok(Steer::of_decision(
            &controller.decide(own, u_desired, sensing)?,
        ))
    }
}
