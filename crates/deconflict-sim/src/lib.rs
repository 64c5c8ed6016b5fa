//! # deconflict-sim
//!
//! The n-vehicle world around the [`deconflict`] controller: exact unicycle integration
//! (eq. (1) under zero-order hold), decentralized sensing (everyone, or within a range),
//! desired controllers (path following of eq. (43), waypoints, constant turn rate),
//! scenarios from TOML files and generators, and run metrics.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod bands;
pub mod bench;
mod campaign;
mod cbf;
mod compare;
mod desired;
mod error;
mod heading_bands;
mod integrate;
mod live_spec;
mod metrics;
mod neighbours;
mod orca;
mod paper;
mod policy;
mod record;
mod rng;
mod scenario;
mod snapshot;
mod summary;
mod variants;
mod world;

pub use bands::{bands_of, snapshot_bands, world_bands, VehicleBands};
pub use campaign::{
    circle_radius, Campaign, CampaignFile, CampaignParams, Family, FamilyKind, FamilySpec, Method,
    MethodKind, RunSpec, VariantSpec, BUILT_IN_METHODS,
};
pub use cbf::{barrier_constraint, solve_turn_qp, Cbf, TurnConstraint, TurnQp};
pub use compare::{
    merge_dirs, read_results, read_timings, results_header, row_line, run_campaign, run_one,
    timings_markdown, write_summary, write_whole, CampaignOutcome, Progress, ResultRow, RunOutput,
    Shard, TimingRow, CAMPAIGN_FILE, RESULTS_FILE, SHARD_FILE, STALL_PROGRESS, STALL_WINDOW,
    SUMMARY_FILE, TIMINGS_FILE, TIMINGS_SUMMARY_FILE,
};
pub use desired::{bearing, ConstantTurn, Desired, DesiredController, PathFollowing, Waypoints};
pub use error::SimError;
pub use heading_bands::HeadingBands;
pub use integrate::advance;
pub use live_spec::{ExitSpec, HorizonSpec, LiveSpec};
pub use metrics::{Collisions, Metrics, MinSeparation, PairObservation, VehicleMetrics};
pub use neighbours::Grid;
pub use orca::Orca;
pub use paper::{
    control_release_time, follows_after_sign_change, max_u_spread, paper_claims,
    quasi_steady_gamma, report_markdown, seed_sweep, sweep_collision_note, Claim, PaperRuns,
    RunEvidence, SeedRun,
};
pub use policy::{fly_desired, Avoidance, Command, Deconflict, NoAvoidance, Scratch, Sensing};
pub use record::{
    push_f64, LiveRecord, ParamsRecord, Recording, RunSummary, TrajectoryCsv, VehicleSeries,
};
pub use rng::SplitMix64;
pub use scenario::{policy_by_name, DesiredSpec, GeneratorSpec, Scenario, ScenarioFile};
pub use snapshot::{parse_snapshot, read_snapshot, snapshot_vehicles, SnapshotRow};
pub use summary::{
    quantile, wilson_interval, GroupSummary, SizeSummary, Spread, Summary, DEEP, Z95,
};
pub use variants::{AsymmetricDeconflict, DeconflictLive, OrcaWithMargin};
pub use world::{Settings, Vehicle, VehicleStep, World, RELATIVE_SPEED_FLOOR};
