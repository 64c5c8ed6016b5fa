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
//! use deconflict::{Controller, Params, Situation, VehicleState};
//!
//! // Two vehicles head-on, 10 units apart, with the paper's parameters.
//! let mut controller = Controller::new(Params::default())?;
//! let own = VehicleState::new(0.0, 0.0, 0.0, 1.0)?;
//! let other = VehicleState::new(10.0, 0.0, std::f64::consts::PI, 1.0)?;
//! let decision = controller.decide(&own, 0.0, &[other])?;
//! assert!(decision.in_conflict());
//! // A symmetric conflict is left by turning left at full rate.
//! assert!(matches!(decision.gammas.situation, Situation::Conflict { .. }));
//! assert_eq!(decision.u, 1.0);
//! # Ok::<(), deconflict::Error>(())
//! ```
//!
//! **`deconflict-live`**, an extension that gets dense traffic home (finite look-ahead,
//! a rotation sense shared by all vehicles, a margin; `docs/beyond-the-paper.md`), is one
//! call away and off by default — [`Params::default`] is the paper's law, bit for bit:
//!
//! ```
//! use deconflict::{Controller, Params, Situation, Turn, VehicleState};
//!
//! let mut controller = Controller::new(Params::default().deconflict_live())?;
//! let own = VehicleState::new(0.0, 0.0, 0.0, 1.0)?;
//! let other = VehicleState::new(5.0, 0.0, std::f64::consts::PI, 1.0)?;
//! let decision = controller.decide(&own, 0.0, &[other])?;
//! // Head-on within the horizon τ = 2π/u_max: everyone leaves by the right.
//! assert_eq!(decision.gammas.situation, Situation::Conflict { exit: Turn::Right });
//! assert_eq!(decision.u, -1.0);
//! # Ok::<(), deconflict::Error>(())
//! ```
//!
//! Beyond the paper: any speeds v_i, v_j ≥ 0 (v_j = 0 is a static obstacle), a separation per
//! pair ([`Controller::decide_with`]), and defined behaviour inside d_sep (see [`heading_cone`]).
//! Where the printed paper is loose or wrong the code says so next to the equation number;
//! `docs/paper-map.md` maps every equation to its item.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod bound;
mod cone;
mod conflict;
mod controller;
mod error;
mod fast;
mod geometry;
mod law;
mod live;
mod params;
mod state;
mod union;

pub use bound::{live_min_separation, theorem2_min_separation};
pub use cone::{heading_cone, Cone};
pub use conflict::{
    closest_approach, closest_approach_relative, cone_angles, conflict_relative, is_collision,
    is_conflict, relative, ClosestApproach, ConeAngles,
};
pub use controller::{gammas_of, Controller, Decision, Sensed};
pub use error::{Error, ErrorKind};
pub use fast::Neighbour;
pub use geometry::{wrap_to_pi, wrap_to_tau, HeadingArc, Vec2};
pub use law::{control_function, control_function_piece, Piece};
pub use live::{conflict_within, live_cone, widened, Exit, Live};
pub use params::{Params, Saturation};
pub use state::VehicleState;
pub use union::{
    united_gammas, Gammas, Situation, TaggedArc, Turn, UnitedArc, MERGE_TOLERANCE, TIE_TOLERANCE,
};
