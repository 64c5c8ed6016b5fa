//! # deconflict
//!
//! Decentralized reactive collision avoidance for constant-speed unicycle vehicles: the
//! collision-cone law of E. Lalish, K. A. Morgansen and T. Tsukamaki, *Decentralized Reactive
//! Collision Avoidance for Multiple Unicycle-Type Vehicles*, ACC 2008. Equation numbers in
//! these docs are the paper's.
//!
//! Each vehicle calls [`Controller::decide`] once per control step with its own state, its
//! desired turn rate u_d and the states it senses; it gets back the turn rate u to fly and
//! the diagnostics that explain it. Nothing is shared between vehicles.
//!
//! ```text
//! cones (21)–(23) → union, γ± (24), (25), (29) → u = F(γ⁺, γ⁻) (26), (27), u_d by (28)/(42)
//! ```
//!
//! ```
//! use deconflict::{Controller, Params, Sensed, Situation, VehicleState};
//! use std::f64::consts::PI;
//!
//! // Two vehicles head-on, 10 units apart, with the paper's parameters.
//! let params = Params::default();
//! let mut controller = Controller::new(params)?;
//! let own = VehicleState::at(0.0, 0.0);
//! let other = Sensed::new(&VehicleState::at(10.0, 0.0).with_heading(PI), params.d_sep);
//! let decision = controller.decide(&own, 0.0, &[other])?;
//! assert!(decision.in_conflict());
//! // A symmetric conflict is left by turning left at full rate.
//! assert!(matches!(decision.gammas.situation, Situation::Conflict { .. }));
//! assert_eq!(decision.u, 1.0);
//! # Ok::<(), deconflict::Error>(())
//! ```
//!
//! What a vehicle senses is a slice of [`Sensed`] vehicles (each with its own d_sep), or a
//! [`Sensing`] view of one list shared by all vehicles with the own entry skipped.
//!
//! **`deconflict-live`**, an extension that gets dense traffic home (finite look-ahead,
//! a rotation sense shared by all vehicles, a margin; `docs/beyond-the-paper.md`), is one
//! call away and off by default — [`Params::default`] is the paper's law, bit for bit:
//!
//! ```
//! use deconflict::{Controller, Params, Sensed, Situation, Turn, VehicleState};
//! use std::f64::consts::PI;
//!
//! let params = Params::default().deconflict_live();
//! let mut controller = Controller::new(params)?;
//! let own = VehicleState::at(0.0, 0.0);
//! let other = Sensed::new(&VehicleState::at(5.0, 0.0).with_heading(PI), params.d_sep);
//! let decision = controller.decide(&own, 0.0, &[other])?;
//! // Head-on within the horizon τ = 2π/u_max: everyone leaves by the right.
//! assert_eq!(decision.gammas.situation, Situation::Conflict { exit: Turn::Right });
//! assert_eq!(decision.u, -1.0);
//! # Ok::<(), deconflict::Error>(())
//! ```
//!
//! The modules hold what a newcomer does not need first: [`reference`](mod@reference) (the radian
//! implementation the controller is tested against), [`pair`] (Definitions 1–2 and closest
//! approach), [`live`] (the extension's cone), [`bounds`] (Theorem 2's separation) and
//! [`angle`].
//!
//! Beyond the paper: any speeds v_i, v_j ≥ 0 (v_j = 0 is a static obstacle), a separation per
//! pair ([`Sensed::new`]), and defined behaviour inside d_sep (see
//! [`reference::heading_cone`]).
//! Where the printed paper is loose or wrong the code says so next to the equation number;
//! `docs/paper-map.md` maps every equation to its item.
// One `unsafe` block in the crate: the call of the AVX2 cone pass after the CPU check
// (`pseudo_angle/avx2.rs`, which documents it).
#![deny(unsafe_code)]
#![warn(missing_docs)]

mod bound;
mod cone;
mod controller;
mod error;
mod geometry;
mod law;
pub mod live;
mod monitor;
pub mod pair;
mod params;
mod pseudo_angle;
mod sensing;
mod state;
mod union;

pub use controller::{Controller, Decision};
pub use error::{Error, ErrorKind};
pub use geometry::{HeadingArc, Vec2};
pub use law::{control_function, Piece};
pub use live::{Exit, Live};
pub use monitor::{discrete_step_bound, dt_margin_params, premises, Premises, MONITOR_SPEED_FLOOR};
pub use params::{Params, Saturation};
pub use sensing::{Heading, Sensed, Sensing};
pub use state::{VehicleState, MAX_MAGNITUDE};
pub use union::{Gammas, Situation, TaggedArc, Turn, UnitedArc};

/// Angles: wrapping to (−π, π] and [0, 2π), arcs of headings.
pub mod angle {
    pub use crate::geometry::{wrap_to_pi, wrap_to_tau, HeadingArc};
}

/// The radian reference implementation of the cones, their union and γ± (eqs. (21)–(25),
/// (29)): one `atan2`/`asin` per edge, written as the paper reads. The [`Controller`] runs
/// a trigonometry-free implementation of the same law; the property tests hold both to
/// Definition 2 and to each other. For tests, teaching, and callers who want the cones
/// themselves.
pub mod reference {
    pub use crate::cone::{heading_cone, Cone};
    pub use crate::union::{gammas, gammas_of_arcs, MERGE_TOLERANCE, TIE_TOLERANCE};
}

/// Guaranteed separations: Theorem 2's bound and the live law's two-vehicle bound.
pub mod bounds {
    pub use crate::bound::{live_min_separation, theorem2_min_separation};
}
