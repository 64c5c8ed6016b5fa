//! Parameterised variants of the compared methods, used by campaigns' `[[variant]]` tables:
//! the paper's own fix for parallel flight (eq. (42)) and ORCA with a separation margin.

use std::cell::RefCell;

use deconflict::{Controller, Error, Live, Neighbour, VehicleState};

use crate::orca::Orca;
use crate::policy::{command_of, Avoidance, Command, Deconflict, Scratch, Sensing};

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
        "deconflict-asymmetric"
    }

    fn command_sensing(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensing: Sensing<'_>,
        dt: f64,
    ) -> Result<Command, Error> {
        let u_max = scratch.controller.params().u_max;
        let limited = u_desired.clamp(-self.right_fraction * u_max, u_max);
        Deconflict.command_sensing(scratch, own, limited, sensing, dt)
    }
}

thread_local! {
    /// Inflated neighbour list per thread: no allocation per call once grown.
    static INFLATED: RefCell<Vec<Neighbour>> = const { RefCell::new(Vec::new()) };
}

/// [`Orca`] with every pair separation inflated by `margin` · d_sep:
///
/// ```text
/// d_sep' = (1 + margin) d_sep    (ORCA's combined radius)
/// ```
/// ORCA assumes the agent takes the new velocity at once; a unicycle turns at most u_max, so
/// it lags behind and grazes the boundary. Non-holonomic ORCA variants (Alonso-Mora et al.,
/// *Optimal reciprocal collision avoidance for multiple non-holonomic robots*, 2010) add the
/// tracking error to the radius; a fixed margin is the simplest form of that. The γ
/// diagnostics then refer to the inflated separation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrcaWithMargin {
    /// τ and k_ψ.
    pub orca: Orca,
    /// Margin as a fraction of d_sep, ≥ 0.
    pub margin: f64,
}

impl Avoidance for OrcaWithMargin {
    fn name(&self) -> &'static str {
        "orca-margin"
    }

    fn command_sensing(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensing: Sensing<'_>,
        dt: f64,
    ) -> Result<Command, Error> {
        INFLATED.with(|buf| {
            let mut buf = buf.borrow_mut();
            buf.clear();
            buf.extend(sensing.others().map(|n| Neighbour {
                d_sep: n.d_sep * (1.0 + self.margin),
                ..*n
            }));
            let inflated = Sensing {
                neighbours: &buf,
                skip: None,
                own_direction: sensing.own_direction,
            };
            self.orca
                .command_sensing(scratch, own, u_desired, inflated, dt)
        })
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
    pub fn recommended(params: &deconflict::Params) -> Self {
        DeconflictLive {
            live: Live::recommended(params.u_max, params.epsilon),
        }
    }
}

impl Avoidance for DeconflictLive {
    fn name(&self) -> &'static str {
        "deconflict-live"
    }

    fn live(&self) -> Option<Live> {
        Some(self.live)
    }

    fn command_sensing(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensing: Sensing<'_>,
        _dt: f64,
    ) -> Result<Command, Error> {
        // The world's parameters with these options; validated only when the controller is
        // (re)built, not on every call.
        let params = deconflict::Params {
            live: self.live,
            ..*scratch.controller.params()
        };
        let controller = match &mut scratch.live {
            Some(c) if *c.params() == params => c,
            slot => slot.insert(Controller::new(params)?),
        };
        let decision = controller.decide_prepared(
            own,
            sensing.own_direction,
            u_desired,
            sensing.neighbours,
            sensing.skip,
        )?;
        Ok(command_of(&decision))
    }
}
