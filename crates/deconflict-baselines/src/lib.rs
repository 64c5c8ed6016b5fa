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

use deconflict_sim::{Method, MethodOption, MethodOptions, OptionRange, Registry};

/// ORCA's τ, s (default 5).
pub const TIME_HORIZON: MethodOption = MethodOption {
    key: "time_horizon",
    summary: "ORCA's time horizon tau, s",
    default: 5.0,
    range: OptionRange::Positive,
};

/// ORCA's heading gain k_ψ, 1/s (default 2).
pub const HEADING_GAIN: MethodOption = MethodOption {
    key: "heading_gain",
    summary: "gain k_psi steering the heading to ORCA's velocity, 1/s",
    default: 2.0,
    range: OptionRange::Positive,
};

/// `orca-margin`'s margin, fraction of d_sep (default 0.1, the campaigns' value).
pub const MARGIN: MethodOption = MethodOption {
    key: "margin",
    summary: "ORCA's radii inflated by this fraction of d_sep",
    default: 0.1,
    range: OptionRange::NonNegative,
};

/// The CBF filter's look-ahead l, units (default 0.5).
pub const LOOKAHEAD: MethodOption = MethodOption {
    key: "lookahead",
    summary: "look-ahead point l ahead of the vehicle, units",
    default: 0.5,
    range: OptionRange::Positive,
};

/// The CBF filter's class-K gain γ, 1/s (default 1).
pub const GAMMA: MethodOption = MethodOption {
    key: "gamma",
    summary: "class-K gain gamma of dh/dt >= -gamma h, 1/s",
    default: 1.0,
    range: OptionRange::Positive,
};

/// The CBF filter's own share σ of a pair's correction (default ½).
pub const SHARE: MethodOption = MethodOption {
    key: "share",
    summary: "own share sigma of the pair's correction",
    default: 0.5,
    range: OptionRange::Share,
};

fn orca(o: &MethodOptions) -> Orca {
    Orca {
        time_horizon: o.value(&TIME_HORIZON),
        heading_gain: o.value(&HEADING_GAIN),
    }
}

/// ORCA, options `time_horizon` (τ, default 5 s) and `heading_gain` (k_ψ, default 2 /s).
pub const ORCA: Method = Method::new(
    "orca",
    "ORCA (RVO2) through dodgy_2d, steered by heading",
    |o| Box::new(orca(o)),
)
.with_options(&[TIME_HORIZON, HEADING_GAIN]);

/// ORCA with its radii inflated: ORCA's options and `margin` (default 0.1 of d_sep).
pub const ORCA_MARGIN: Method = Method::new(
    "orca-margin",
    "ORCA with every separation inflated by a margin (a fraction of d_sep)",
    |o| {
        Box::new(OrcaWithMargin {
            orca: orca(o),
            margin: o.value(&MARGIN),
        })
    },
)
.with_options(&[TIME_HORIZON, HEADING_GAIN, MARGIN]);

/// The CBF safety filter, options `lookahead` (l, default 0.5), `gamma` (γ, default 1 /s)
/// and `share` (σ, default ½).
pub const CBF: Method = Method::new(
    "cbf",
    "a decentralized control-barrier-function filter on the turn rate",
    |o| {
        Box::new(
            Cbf::default()
                .with_lookahead(o.value(&LOOKAHEAD))
                .with_gamma(o.value(&GAMMA))
                .with_share(o.value(&SHARE)),
        )
    },
)
.with_options(&[LOOKAHEAD, GAMMA, SHARE]);

/// Heading bands, turning at u_max to the nearest free heading.
pub const HEADING_BANDS: Method = Method::new(
    "bands",
    "DAIDALUS-style heading bands: the nearest conflict-free heading at full rate",
    |_| Box::new(HeadingBands),
);

/// Every method by name: the engine's laws ("deconflict", "deconflict-live", "none",
/// "deconflict-asym") and the baselines ("orca", "orca-margin", "cbf", "bands"), in that
/// order: every method a campaign flies.
pub fn registry() -> Registry {
    Registry::laws()
        .with(ORCA)
        .with(ORCA_MARGIN)
        .with(CBF)
        .with(HEADING_BANDS)
}
