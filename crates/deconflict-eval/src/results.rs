//! One row of `results.csv`: what a finished run measured. Shared by the runner that writes
//! the rows and the summary that aggregates them.

use serde::{Deserialize, Serialize};

/// One finished run: a row of results.csv. Optional values are empty cells.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ResultRow {
    /// Run index in the campaign's order.
    pub run: usize,
    /// Method name.
    pub method: String,
    /// Family name.
    pub family: String,
    /// Vehicle count.
    pub n: usize,
    /// Seed.
    pub seed: u64,
    /// Cooperative vehicles (the ones flying the method).
    pub cooperative: usize,
    /// Simulated time, s.
    pub duration: f64,
    /// Integration steps.
    pub steps: usize,
    /// Distinct pairs ever closer than their separation (Definition 1).
    pub collision_pairs: usize,
    /// Entries into collision.
    pub collision_events: usize,
    /// Pair-seconds inside the separation.
    pub time_in_collision: f64,
    /// Smallest centre distance of any pair over the run, units.
    pub min_separation: Option<f64>,
    /// When it happened (first time), s.
    pub min_separation_time: Option<f64>,
    /// First instant with no conflict (Definition 2) and no collision, s (empty: never).
    pub time_conflict_free: Option<f64>,
    /// Instants in conflict or collision after that first conflict-free one.
    pub relapses: usize,
    /// Instants after the first conflict-free one at which the number of pairs inside d_sep
    /// grew (new collisions where Theorem 1 promises none, in continuous time).
    pub entries_after_free: usize,
    /// Cooperative vehicles with a goal.
    pub goal_vehicles: usize,
    /// Of those, how many reached it.
    pub goals_reached: usize,
    /// Mean time to goal over those that reached it, s.
    pub time_to_goal_mean: Option<f64>,
    /// Mean extra distance: flown minus progress, up to the goal for those that reached it,
    /// over the run otherwise; units.
    pub extra_path_mean: Option<f64>,
    /// Mean over vehicles of the mean |cross-track error| (path following), units.
    pub cross_track_mean: Option<f64>,
    /// Mean ∫u² dt, rad²/s.
    pub effort_mean: f64,
    /// Mean sign changes of u per second.
    pub chattering_mean: f64,
    /// Mean ∫|u − u_d| dt, rad.
    pub deviation_mean: f64,
    /// Cooperative vehicles stalled at the end (deadlock or livelock, module docs).
    pub stalled: usize,
    /// CBF only: control calls with an infeasible QP.
    pub solver_failures: Option<u64>,
}
