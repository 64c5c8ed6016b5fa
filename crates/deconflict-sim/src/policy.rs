//! Avoidance policies: the plug-in point where the paper's law and the baselines meet the
//! same vehicles. A policy maps (own state, u_d, sensed vehicles) to a turn rate.

use deconflict::{Controller, Error, Neighbour, Params, Vec2, VehicleState};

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
    /// The `deconflict-live` controller, made on first use from `controller`'s parameters.
    pub live: Option<Controller>,
}

impl Scratch {
    /// Scratch for `params`.
    pub fn new(params: Params) -> Result<Self, Error> {
        Ok(Scratch {
            controller: Controller::new(params)?,
            agents: Vec::new(),
            live: None,
        })
    }
}

/// What a vehicle senses in one step, as the world hands it to a policy.
#[derive(Clone, Copy, Debug)]
pub struct Sensing<'a> {
    /// The sensed vehicles; with `skip`, a list shared by all vehicles that includes the
    /// own one (all-to-all sensing).
    pub neighbours: &'a [Neighbour],
    /// Index of the own entry in a shared `neighbours` list, to be skipped.
    pub skip: Option<usize>,
    /// e(ψ_i), the own unit heading vector (`Vec2::from_angle(own.heading)`).
    pub own_direction: Vec2,
}

impl<'a> Sensing<'a> {
    /// The sensed vehicles without the own entry, in list order.
    pub fn others(&self) -> impl Iterator<Item = &'a Neighbour> + Clone + 'a {
        let skip = self.skip;
        self.neighbours
            .iter()
            .enumerate()
            .filter(move |&(j, _)| Some(j) != skip)
            .map(|(_, n)| n)
    }

    /// A vehicle's own list of what it senses (nothing to skip).
    pub fn list(own: &VehicleState, neighbours: &'a [Neighbour]) -> Self {
        Sensing {
            neighbours,
            skip: None,
            own_direction: Vec2::from_angle(own.heading),
        }
    }
}

/// An avoidance method driving constant-speed, turn-rate-limited unicycles.
pub trait Avoidance: Send + Sync + core::fmt::Debug {
    /// Short name for reports, e.g. "deconflict".
    fn name(&self) -> &'static str;

    /// The command for `own` given its unsaturated desired turn rate and what the world
    /// senses for it: its own list, or a list shared by all vehicles with the own entry in it
    /// (all-to-all sensing; [`Sensing::others`] leaves that entry out). Must depend only on
    /// its arguments (decentralized, deterministic), and give the same command for a shared
    /// list as for the same list without the own entry.
    fn command_sensing(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensing: Sensing<'_>,
        dt: f64,
    ) -> Result<Command, Error>;

    /// The extension's options, for a policy that flies `deconflict-live` (recorded in
    /// `metrics.json`); `None` for every other policy.
    fn live(&self) -> Option<deconflict::Live> {
        None
    }

    /// [`Avoidance::command_sensing`] on a list of the sensed vehicles alone.
    fn command(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensed: &[Neighbour],
        dt: f64,
    ) -> Result<Command, Error> {
        self.command_sensing(scratch, own, u_desired, Sensing::list(own, sensed), dt)
    }
}

/// The paper's law, eqs. (21)–(29), through [`deconflict::Controller`].
#[derive(Clone, Copy, Debug, Default)]
pub struct Deconflict;

impl Avoidance for Deconflict {
    fn name(&self) -> &'static str {
        "deconflict"
    }

    fn command_sensing(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensing: Sensing<'_>,
        _dt: f64,
    ) -> Result<Command, Error> {
        Ok(command_of(&decide_sensing(
            scratch, own, u_desired, sensing,
        )?))
    }
}

/// The paper's law's decision on what the world senses for `own`.
pub(crate) fn decide_sensing(
    scratch: &mut Scratch,
    own: &VehicleState,
    u_desired: f64,
    sensing: Sensing<'_>,
) -> Result<deconflict::Decision, Error> {
    scratch.controller.decide_prepared(
        own,
        sensing.own_direction,
        u_desired,
        sensing.neighbours,
        sensing.skip,
    )
}

/// The command the paper's law's decision `d` flies.
pub(crate) fn command_of(d: &deconflict::Decision) -> Command {
    Command {
        u: d.u,
        u_desired: d.u_desired,
        gamma_plus: d.gamma_plus(),
        gamma_minus: d.gamma_minus(),
        in_conflict: d.in_conflict(),
        follows_desired: d.follows_desired() || (d.u - d.u_desired).abs() <= 1e-12,
    }
}

/// No avoidance: fly u_d limited to ±u_max (eq. (2)); γ± still reported for diagnostics.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoAvoidance;

impl Avoidance for NoAvoidance {
    fn name(&self) -> &'static str {
        "none"
    }

    fn command_sensing(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensing: Sensing<'_>,
        dt: f64,
    ) -> Result<Command, Error> {
        let mut c = Deconflict.command_sensing(scratch, own, u_desired, sensing, dt)?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    /// Every policy gives the same command on a shared list with the own entry skipped as
    /// on the list without it (the world hands all-to-all sensing over as a shared list).
    #[test]
    fn shared_lists_give_the_same_command() {
        let mut rng = SplitMix64::new(7);
        let mut scratch = Scratch::new(Params::default()).unwrap();
        let variants: [(&str, Box<dyn Avoidance>); 2] = [
            (
                "deconflict-asymmetric",
                Box::new(crate::variants::AsymmetricDeconflict {
                    right_fraction: 0.5,
                }),
            ),
            (
                "orca-margin",
                Box::new(crate::variants::OrcaWithMargin {
                    orca: crate::orca::Orca::default(),
                    margin: 0.2,
                }),
            ),
        ];
        let named = [
            "deconflict",
            "deconflict-live",
            "none",
            "orca",
            "cbf",
            "bands",
        ]
        .map(|name| {
            let policy = crate::scenario::policy_by_name(name, &Params::default()).unwrap();
            (name, policy)
        });
        for (name, policy) in named.into_iter().chain(variants) {
            for case in 0..200 {
                let own = VehicleState::new(0.0, 0.0, rng.range(-3.0, 3.0), 1.0).unwrap();
                let list: Vec<Neighbour> = (0..case % 9)
                    .map(|_| {
                        let p = Vec2::from_angle(rng.range(0.0, 6.3)) * rng.range(1.0, 12.0);
                        let s = VehicleState::new(p.x, p.y, rng.range(-3.0, 3.0), 1.0).unwrap();
                        Neighbour::from_state(&s, 2.0)
                    })
                    .collect();
                let skip = case % (list.len() + 1);
                let mut shared = list.clone();
                shared.insert(skip, Neighbour::from_state(&own, 2.0));
                let alone = policy
                    .command(&mut scratch, &own, 0.1, &list, 0.01)
                    .unwrap();
                let sensing = Sensing {
                    neighbours: &shared,
                    skip: Some(skip),
                    own_direction: Vec2::from_angle(own.heading),
                };
                let via_shared = policy
                    .command_sensing(&mut scratch, &own, 0.1, sensing, 0.01)
                    .unwrap();
                assert_eq!(via_shared, alone, "{name}, case {case}");
            }
        }
    }
}
