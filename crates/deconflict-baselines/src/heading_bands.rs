//! Baseline: heading bands with the nearest free heading, in the style of DAIDALUS
//! (NASA's Detect and AvoID Alerting Logic for Unmanned Systems): conflicting headings are
//! shown as bands, and the resolution is the closest heading outside every band.
//!
//! ```text
//! bands      the united collision cones of the core (eqs. (21)–(25), Definition 2,
//!            infinite time horizon), as computed by deconflict::Controller
//! ψ in band  u = +u_max if the nearest free heading is to the left (Situation::Conflict
//!            with exit Left, or Surrounded: the core's tie-break), −u_max if to the right
//! otherwise  u = clip(u_d, ±u_max)
//! ```
//! The difference from the paper's law is the missing transition band ε of F (eq. (27)): the
//! desired control is flown right up to a band's edge, and nothing keeps the heading from
//! being turned back into a band by u_d (or by the band moving) one step later. The bang-bang
//! exit and re-entry show up as chattering and as short conflicts; that is the point of the
//! comparison. DAIDALUS proper adds alerting levels, a finite look-ahead time and recovery
//! bands, none of which are modelled here.
//!
//! # Runtime
//! That of [`deconflict::Controller::decide`]: O(k) for k neighbours in the common case,
//! O(k log k) at worst.

use deconflict::{Error, Sensing, Situation, Turn, VehicleState};
use deconflict_sim::{Avoidance, Scratch, Steer};

/// Heading bands, turn at u_max to the nearest conflict-free heading (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HeadingBands;

impl Avoidance for HeadingBands {
    fn name(&self) -> &'static str {
        "bands"
    }

    /// The bands are the paper's cones: their γ± are this policy's own.
    fn steers_by_cones(&self) -> bool {
        true
    }

    /// Reads a shared list in place (no copy per vehicle), as the paper's law does.
    fn steer(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensing: Sensing<'_>,
        _dt: f64,
    ) -> Result<Steer, Error> {
        let d = scratch.controller().decide(own, u_desired, sensing)?;
        let u_max = scratch.params().u_max;
        let u_d = u_desired.clamp(-u_max, u_max);
        let u = match d.gammas.situation {
            Situation::Conflict { exit: Turn::Left } | Situation::Surrounded => u_max,
            Situation::Conflict { exit: Turn::Right } => -u_max,
            Situation::Clear | Situation::Free => u_d,
        };
        Ok(Steer {
            u,
            u_desired: u_d,
            follows_desired: (u - u_d).abs() <= 1e-12,
            gammas: Some(d.gammas),
        })
    }
}
