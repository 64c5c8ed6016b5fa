//! What the world holds per vehicle: the vehicle itself and what it did in the current step,
//! and the split of vehicles into parallel work items. Shared by the world that fills them
//! and the metrics that read them.

use deconflict::VehicleState;
use rayon::prelude::*;

use crate::desired::Desired;
use crate::policy::Command;

/// One simulated vehicle.
#[derive(Debug)]
pub struct Vehicle {
    /// Identifier written to output files.
    pub id: u32,
    /// Initial state.
    pub start: VehicleState,
    /// Its outer-loop controller: a built-in one inline, or yours boxed
    /// ([`Desired::custom`]).
    pub desired: Desired,
    /// `false`: ignores the others and flies its desired control (the paper's "at worst
    /// zero control input" vehicles, generalised to any u_d).
    pub cooperative: bool,
    /// Radius, units: a pair must stay `radius_i + radius_j` apart (d_sep/2 by default).
    pub radius: f64,
}

/// What each vehicle observed and did in the current step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VehicleStep {
    /// The command it flies over the step, with the cone law's γ± diagnostics.
    pub command: Command,
    /// Distance to the nearest sensed vehicle (∞ if none).
    pub nearest: f64,
    /// Index of that vehicle (`u32::MAX` if none).
    pub nearest_index: u32,
    /// In conflict (Definition 2) with at least one sensed vehicle.
    pub conflicted: bool,
    /// Number of sensed vehicles with a higher index closer than the pair's separation.
    pub collisions_above: u32,
    /// Number of vehicles sensed.
    pub sensed: u32,
}

/// Vehicles per parallel work item. Each running item borrows a `Worker` from the world's
/// pool and returns it, so buffers stop growing after the first steps (no allocation per
/// step in steady state), and there are only as many as items ran at once.
pub(crate) const CHUNK: usize = 512;

/// Calls `f(first, chunk)` on consecutive [`CHUNK`]-sized pieces of `items` (`first`: the
/// index of the piece's first item), in parallel when there is more than one piece. Each
/// item's result depends only on the item, so the split never changes the bits.
pub(crate) fn for_each_chunk<T: Send>(items: &mut [T], f: impl Fn(usize, &mut [T]) + Sync) {
    if items.len() <= CHUNK {
        f(0, items);
    } else {
        items
            .par_chunks_mut(CHUNK)
            .enumerate()
            .for_each(|(c, chunk)| f(c * CHUNK, chunk));
    }
}
