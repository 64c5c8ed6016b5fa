//! # deconflict-sim
//!
//! The n-vehicle world around the [`deconflict`] controller: exact unicycle integration
//! (eq. (1) under zero-order hold), decentralized sensing (everyone, or within a range),
//! desired controllers (path following of eq. (43), waypoints, constant turn rate),
//! scenarios from TOML files and generators, and run metrics.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod bench;
mod desired;
mod error;
mod integrate;
mod metrics;
mod neighbours;
mod orca;
mod policy;
mod rng;
mod scenario;
mod snapshot;
mod world;

pub use desired::{bearing, ConstantTurn, DesiredController, PathFollowing, Waypoints};
pub use error::SimError;
pub use integrate::advance;
pub use metrics::{Collisions, Metrics, MinSeparation, PairObservation, VehicleMetrics};
pub use neighbours::Grid;
pub use orca::Orca;
pub use policy::{fly_desired, Avoidance, Command, Deconflict, NoAvoidance, Scratch};
pub use rng::SplitMix64;
pub use scenario::{policy_by_name, DesiredSpec, GeneratorSpec, Scenario, ScenarioFile};
pub use snapshot::{parse_snapshot, read_snapshot, snapshot_vehicles, SnapshotRow};
pub use world::{Settings, Vehicle, VehicleStep, World};
