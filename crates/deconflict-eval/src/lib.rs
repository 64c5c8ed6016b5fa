//! # deconflict-eval
//!
//! How well the law works, measured: Monte Carlo comparison campaigns of every registered
//! method on seeded scenario families (`campaign` defines them, `runner` runs them sharded
//! and resumable, `summary` aggregates them, `figure_data` turns a summary into the
//! comparison figures' data), the paper's claims checked against fresh runs (`paper`), and
//! the benchmarks behind `deconflict bench`.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod bench;
mod campaign;
mod encounters;
mod figure_data;
mod paper;
mod results;
mod robustness;
mod runner;
mod summary;

pub use campaign::{
    circle_radius, Campaign, CampaignFile, CampaignParams, Family, FamilyKind, FamilySpec, Method,
    MethodKind, RunSpec, VariantSpec, BUILT_IN_METHODS,
};
pub use deconflict_baselines::registry;
pub use encounters::{
    clopper_pearson_upper, merge_encounters, run_encounters, BlockRow, EncounterOutcome,
    EncounterSpec, EncounterSummary, LossRow, Speeds, Theorem, BLOCK, BLOCKS_FILE, ENCOUNTERS_FILE,
    ENCOUNTER_CONFIG_FILE, LOSSES_FILE,
};
pub use figure_data::{
    comparison_figures, ecdf_points, FigureData, PanelData, PointData, SeriesData, SeriesKind,
};
pub use paper::{
    control_release_time, follows_after_sign_change, max_u_spread, paper_claims,
    quasi_steady_gamma, report_markdown, seed_sweep, seed_sweep_with, sweep_collision_note, Claim,
    PaperRuns, RunEvidence, SeedRun,
};
pub use results::ResultRow;
pub use robustness::{Degradation, DegradationPoint, ROBUSTNESS_FILE};
pub use runner::{
    merge_dirs, read_results, read_timings, results_header, row_line, run_campaign, run_one,
    timings_markdown, write_summary, CampaignOutcome, Progress, RunOutput, Shard, TimingRow,
    CAMPAIGN_FILE, RESULTS_FILE, SHARD_FILE, STALL_PROGRESS, STALL_WINDOW, SUMMARY_FILE,
    TIMINGS_FILE, TIMINGS_SUMMARY_FILE,
};
pub use summary::{
    quantile, wilson_interval, GroupSummary, SizeSummary, Spread, Summary, DEEP, Z95,
};
