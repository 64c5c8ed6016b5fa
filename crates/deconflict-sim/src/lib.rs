//! # deconflict-sim
//!
//! The n-vehicle world around the [`deconflict`] controller: exact unicycle integration
//! (eq. (1) under zero-order hold), decentralized sensing (everyone, or within a range),
//! desired controllers (path following of eq. (43), waypoints, constant turn rate),
//! avoidance policies (the plug-in point) with a registry of methods by name, scenarios from
//! TOML files and generators, and run metrics. Baselines (ORCA, CBF, heading bands) live in
//! `deconflict-baselines`, campaigns and the paper's checks in `deconflict-eval`.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod conflict_bands;
mod desired;
mod error;
mod files;
mod generators;
mod grid;
mod integrate;
mod live_spec;
mod methods;
mod metrics;
mod monitor;
mod numbers;
mod policy;
mod record;
mod replay;
mod rng;
mod scenario;
mod sensor;
mod snapshot;
mod vehicle;
mod world;

pub use conflict_bands::{
    absolute_bands, bands_of, decide_snapshot, snapshot_bands, snapshot_premises, world_bands,
    VehicleBands,
};
pub use desired::{bearing, ConstantTurn, Desired, DesiredController, PathFollowing, Waypoints};
pub use error::{echo, one_line, SimError, MAX_ECHO_CHARS, MAX_ERROR_CHARS};
pub use files::{
    read_input, remove_temp_files, write_whole, DirLock, StaleTemps, WholeFile, LOCK_FILE,
    MAX_INPUT_BYTES, MAX_LINE_BYTES,
};
pub use generators::{DesiredPlan, Generator, GoalPoint, HeadingRule, VehiclePlan};
pub use grid::Grid;
pub use integrate::{advance, closest_approach_within_step, StepApproach, SWEEP_TOLERANCE};
pub use live_spec::{ExitSpec, HorizonSpec, LiveSpec};
pub use methods::{
    Method, MethodOption, MethodOptions, OptionRange, OptionValues, Registry, ASYMMETRIC_LAW,
    LIVE_LAW, NO_AVOIDANCE, PAPER_LAW, RIGHT_FRACTION,
};
pub use metrics::{Collisions, Metrics, MinSeparation, PairObservation, VehicleMetrics};
pub use monitor::{GuaranteeFractions, GuaranteeMonitor};
pub use numbers::{Count, Finite, NonNegative, Positive};
pub use policy::{
    command, AsymmetricDeconflict, Avoidance, Command, Deconflict, DeconflictLive, NoAvoidance,
    Scratch, Steer,
};
pub use record::{
    push_f64, LiveRecord, ParamsRecord, Recording, RunSummary, TrajectoryCsv, VehicleSeries,
};
pub use replay::{Mode, ReplayRecorder, ReplaySample};
pub use rng::SplitMix64;
pub use scenario::{load_file, DesiredSpec, GeneratorSpec, Scenario, ScenarioFile};
pub use sensor::{sensing_toml, SensingSpec, SensorModel, MAX_HISTORY_STATES, MAX_SENSING_STEPS};
pub use snapshot::{parse_snapshot, read_snapshot, snapshot_vehicles, SnapshotRow};
pub use world::{Settings, Vehicle, VehicleStep, World, RELATIVE_SPEED_FLOOR};
