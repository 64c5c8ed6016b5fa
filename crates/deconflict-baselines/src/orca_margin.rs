//! ORCA with a separation margin, the fairest form of ORCA for unicycles that lag behind its
//! velocity (campaigns' `orca-margin` variant).

use deconflict::{Error, Sensed, Sensing, VehicleState};
use deconflict_sim::{Avoidance, Scratch, Steer};

use crate::orca::{Orca, OrcaAgents};

/// One thread's buffers: the inflated neighbour list and ORCA's agents.
#[derive(Debug, Default)]
struct MarginBuffers {
    inflated: Vec<Sensed>,
    agents: OrcaAgents,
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
/// diagnostics are the paper's law's at the true separation.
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

    fn steer(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensing: Sensing<'_>,
        dt: f64,
    ) -> Result<Steer, Error> {
        let u_max = scratch.params().u_max;
        let MarginBuffers { inflated, agents } = scratch.buffers::<MarginBuffers>();
        inflated.clear();
        inflated.extend(
            sensing
                .others()
                .map(|(_, n)| n.with_d_sep(n.d_sep() * (1.0 + self.margin))),
        );
        Ok(self
            .orca
            .steer(agents, own, u_desired, u_max, inflated.iter(), dt))
    }
}
