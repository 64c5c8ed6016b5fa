//! # deconflict-baselines
//!
//! The methods the paper's law is compared with, as [`deconflict_sim::Avoidance`] policies on
//! the same vehicles: ORCA (RVO2, through `dodgy_2d`) adapted to unicycles, ORCA with a
//! separation margin, a decentralized control-barrier-function filter, and DAIDALUS-style
//! heading bands. [`registry`] adds them to the engine's laws by name.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod cbf;
mod heading_bands;
mod orca;
mod orca_margin;

pub use cbf::{barrier_constraint, solve_turn_qp, Cbf, CbfConstraints, TurnConstraint, TurnQp};
pub use heading_bands::HeadingBands;
pub use orca::{Orca, OrcaAgents};
pub use orca_margin::OrcaWithMargin;

use deconflict_sim::{Method, Registry};

/// ORCA with τ = 5 s, k_ψ = 2 /s.
pub const ORCA: Method = Method::new(
    "orca",
    "ORCA (RVO2) through dodgy_2d, steered by heading",
    |_| Box::new(Orca::default()),
);

/// The CBF safety filter with l = 0.5, γ = 1 /s, σ = ½.
pub const CBF: Method = Method::new(
    "cbf",
    "a decentralized control-barrier-function filter on the turn rate",
    |_| Box::new(Cbf::default()),
);

/// Heading bands, turning at u_max to the nearest free heading.
pub const HEADING_BANDS: Method = Method::new(
    "bands",
    "DAIDALUS-style heading bands: the nearest conflict-free heading at full rate",
    |_| Box::new(HeadingBands),
);

/// Every method by name: the engine's laws ("deconflict", "deconflict-live", "none") and
/// the baselines ("orca", "cbf", "bands"), in that order.
pub fn registry() -> Registry {
    Registry::laws().with(ORCA).with(CBF).with(HEADING_BANDS)
}
