//! Run metrics, accumulated step by step in O(N) per step (pair quantities come from each
//! vehicle's own scan of its sensed neighbours, so they cost nothing extra).
//!
//! Time integrals use the rectangle rule over the flown steps [t_k, t_k + Δt), k < K.
//! Pair quantities (separation, collisions, conflicts) cover the pairs that sense each other:
//! all pairs in all-to-all mode; pairs within the sensing range otherwise.

use std::collections::BTreeSet;

use deconflict::VehicleState;
use rayon::prelude::*;
use serde::Serialize;

use crate::world::{Vehicle, VehicleStep};

/// Which instant is being observed.
#[derive(Clone, Copy, Debug)]
pub struct PairObservation {
    /// Time, s.
    pub t: f64,
    /// Step, s.
    pub dt: f64,
    /// The final instant (not flown, so not integrated over).
    pub last: bool,
}

/// The closest any two vehicles came.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MinSeparation {
    /// Distance between centres, units.
    pub distance: f64,
    /// The two vehicle ids.
    pub pair: [u32; 2],
    /// When, s.
    pub time: f64,
}

/// Collision accounting (Definition 1 with the pair's separation).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Collisions {
    /// Distinct pairs that were ever closer than their separation (vehicle ids).
    pub pairs: Vec<[u32; 2]>,
    /// Number of entries into collision (a pair entering twice counts twice).
    pub events: usize,
    /// Pair-seconds spent inside the separation.
    pub time_inside: f64,
}

/// Per-vehicle results.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct VehicleMetrics {
    /// Vehicle id.
    pub id: u32,
    /// Time in conflict (Definition 2 with some sensed vehicle), s.
    pub time_in_conflict: f64,
    /// Fraction of flown time with u equal to the saturated u_d.
    pub fraction_desired: f64,
    /// Control effort ∫ u² dt, rad²/s.
    pub control_effort: f64,
    /// ∫ |u − u_d| dt: how much avoidance overrode the desire, rad.
    pub deviation: f64,
    /// Sign changes of u per second of flight (chattering), |u| < 1e-9 ignored.
    pub sign_changes_per_second: f64,
    /// Distance flown, units.
    pub distance_flown: f64,
    /// Mean |cross-track error| over the run, units (`None` without a path).
    pub mean_cross_track: Option<f64>,
    /// Max |cross-track error|, units.
    pub max_cross_track: Option<f64>,
    /// Distance flown minus progress on the task (along-path, or toward the goal up to the
    /// moment it is reached), units.
    pub extra_path_length: Option<f64>,
    /// Time the task was completed (goal reached), s.
    pub time_to_goal: Option<f64>,
}

/// Vehicles per parallel work item (as in the world).
const CHUNK: usize = 512;

/// One work item's share of the pair scan.
#[derive(Clone, Copy, Debug, Default)]
struct Scan {
    best: Option<(f64, usize, u32)>,
    conflict: bool,
    collision: bool,
}

impl Scan {
    fn of(first: usize, steps: &[VehicleStep]) -> Self {
        let mut scan = Scan::default();
        for (k, s) in steps.iter().enumerate() {
            if s.nearest_index != u32::MAX && scan.best.is_none_or(|b| s.nearest < b.0) {
                scan.best = Some((s.nearest, first + k, s.nearest_index));
            }
            scan.conflict |= s.conflicted;
            scan.collision |= s.collisions_above > 0;
        }
        scan
    }
}

#[derive(Clone, Debug, Default)]
struct Accumulator {
    conflict: f64,
    desired: f64,
    effort: f64,
    deviation: f64,
    sign_changes: u32,
    last_sign: i8,
    flown: f64,
    cross_sum: f64,
    cross_max: f64,
    cross_samples: u32,
}

impl Accumulator {
    /// One instant of one vehicle.
    fn add(&mut self, at: PairObservation, s: &VehicleStep, state: &VehicleState) {
        if let Some(d) = s.cross_track {
            self.cross_sum += d.abs();
            self.cross_max = self.cross_max.max(d.abs());
            self.cross_samples += 1;
        }
        if at.last {
            return;
        }
        let c = &s.command;
        self.conflict += if s.conflicted { at.dt } else { 0.0 };
        self.desired += if c.follows_desired { at.dt } else { 0.0 };
        self.effort += c.u * c.u * at.dt;
        self.deviation += (c.u - c.u_desired).abs() * at.dt;
        self.flown += state.speed * at.dt;
        let sign = if c.u > 1e-9 {
            1
        } else if c.u < -1e-9 {
            -1
        } else {
            0
        };
        if sign != 0 {
            if self.last_sign != 0 && sign != self.last_sign {
                self.sign_changes += 1;
            }
            self.last_sign = sign;
        }
    }
}

/// All metrics of a run.
#[derive(Clone, Debug, Default)]
pub struct Metrics {
    min_separation: Option<MinSeparation>,
    collisions: Collisions,
    pair_set: BTreeSet<(u32, u32)>,
    /// Pairs inside their separation at the last instant, sorted (a sorted Vec rather than
    /// a set: dense starts can have 10⁵ colliding pairs, rebuilt every step).
    colliding_now: Vec<(u32, u32)>,
    colliding_next: Vec<(u32, u32)>,
    first_conflict_free_time: Option<f64>,
    relapses: usize,
    flown_time: f64,
    per_vehicle: Vec<Accumulator>,
    scans: Vec<Scan>,
    results: Vec<VehicleMetrics>,
}

impl Metrics {
    pub(crate) fn new(n: usize) -> Self {
        Metrics {
            per_vehicle: vec![Accumulator::default(); n],
            ..Metrics::default()
        }
    }

    pub(crate) fn observe(
        &mut self,
        at: PairObservation,
        states: &[VehicleState],
        steps: &[VehicleStep],
        collision_partners: impl Fn(usize, &mut dyn FnMut(usize)),
    ) {
        // Closest pair: the first vehicle (lowest index) with the smallest distance. Each work
        // item scans its slice, and the items are combined in order, so the answer does not
        // depend on the number of threads.
        let items = steps.len().div_ceil(CHUNK).max(1);
        self.scans.clear();
        self.scans.resize(items, Scan::default());
        if items == 1 {
            self.scans[0] = Scan::of(0, steps);
        } else {
            steps
                .par_chunks(CHUNK)
                .zip(self.scans.par_iter_mut())
                .enumerate()
                .for_each(|(c, (chunk, scan))| *scan = Scan::of(c * CHUNK, chunk));
        }
        let mut best: Option<(f64, usize, u32)> = None;
        let mut any_conflict = false;
        let mut any_collision = false;
        for scan in &self.scans {
            if let Some(cand) = scan.best {
                if best.is_none_or(|b| cand.0 < b.0) {
                    best = Some(cand);
                }
            }
            any_conflict |= scan.conflict;
            any_collision |= scan.collision;
        }
        if let Some((d, i, j)) = best {
            if self.min_separation.is_none_or(|m| d < m.distance) {
                let (a, b) = (i.min(j as usize), i.max(j as usize));
                self.min_separation = Some(MinSeparation {
                    distance: d,
                    pair: [a as u32, b as u32],
                    time: at.t,
                });
            }
        }
        if !any_conflict && !any_collision {
            self.first_conflict_free_time.get_or_insert(at.t);
        } else if self.first_conflict_free_time.is_some() {
            self.relapses += 1;
        }
        self.colliding_next.clear();
        if any_collision {
            for (i, s) in steps.iter().enumerate() {
                if s.collisions_above > 0 {
                    let next = &mut self.colliding_next;
                    collision_partners(i, &mut |j| {
                        next.push((i as u32, j as u32));
                    });
                }
            }
            self.colliding_next.sort_unstable();
            for &p in &self.colliding_next {
                if self.colliding_now.binary_search(&p).is_err() {
                    self.collisions.events += 1;
                    self.pair_set.insert(p);
                }
            }
        }
        core::mem::swap(&mut self.colliding_now, &mut self.colliding_next);
        let update =
            |(accs, (steps, states)): (&mut [Accumulator], (&[VehicleStep], &[VehicleState]))| {
                for ((acc, s), state) in accs.iter_mut().zip(steps).zip(states) {
                    acc.add(at, s, state);
                }
            };
        if items == 1 {
            update((&mut self.per_vehicle, (steps, states)));
        } else {
            self.per_vehicle
                .par_chunks_mut(CHUNK)
                .zip(steps.par_chunks(CHUNK).zip(states.par_chunks(CHUNK)))
                .for_each(update);
        }
        if !at.last {
            self.collisions.time_inside += self.colliding_now.len() as f64 * at.dt;
            self.flown_time += at.dt;
        }
    }

    pub(crate) fn finish(&mut self, vehicles: &[Vehicle], states: &[VehicleState]) {
        let t = self.flown_time;
        let ids = |i: u32| vehicles[i as usize].id;
        if let Some(m) = &mut self.min_separation {
            m.pair = [ids(m.pair[0]), ids(m.pair[1])];
        }
        self.collisions.pairs = self
            .pair_set
            .iter()
            .map(|&(a, b)| [ids(a), ids(b)])
            .collect();
        self.results = vehicles
            .iter()
            .zip(&self.per_vehicle)
            .zip(states)
            .map(|((v, a), now)| {
                // Efficiency up to the goal where there is one: flight after it is not detour.
                // Speeds are constant, so the distance flown by time t_c is v·t_c.
                let (end, flown) = match (v.desired.completion_state(), v.desired.completed_at()) {
                    (Some(s), Some(t_c)) => (s, v.start.speed * t_c),
                    _ => (*now, a.flown),
                };
                let progress = v.desired.progress(&v.start, &end);
                VehicleMetrics {
                    id: v.id,
                    time_in_conflict: a.conflict,
                    fraction_desired: if t > 0.0 { a.desired / t } else { 1.0 },
                    control_effort: a.effort,
                    deviation: a.deviation,
                    sign_changes_per_second: if t > 0.0 {
                        a.sign_changes as f64 / t
                    } else {
                        0.0
                    },
                    distance_flown: a.flown,
                    mean_cross_track: (a.cross_samples > 0)
                        .then(|| a.cross_sum / a.cross_samples as f64),
                    max_cross_track: (a.cross_samples > 0).then_some(a.cross_max),
                    extra_path_length: progress.map(|p| flown - p),
                    time_to_goal: v.desired.completed_at(),
                }
            })
            .collect();
    }

    /// Closest approach of any two vehicles over the run (`None` if no pair ever sensed
    /// each other).
    pub fn min_separation(&self) -> Option<MinSeparation> {
        self.min_separation
    }

    /// Collision accounting. Pair ids are final after the run.
    pub fn collisions(&self) -> &Collisions {
        &self.collisions
    }

    /// First instant with no conflict and no collision among sensing pairs.
    pub fn first_conflict_free_time(&self) -> Option<f64> {
        self.first_conflict_free_time
    }

    /// Instants after the first conflict-free one at which some pair was in conflict or
    /// collision again. Theorem 1 says 0 in continuous time; a time-stepped run may show a
    /// few where a cone edge is crossed within one step.
    pub fn relapses(&self) -> usize {
        self.relapses
    }

    /// Flown time, s.
    pub fn flown_time(&self) -> f64 {
        self.flown_time
    }

    /// Per-vehicle metrics (filled when the run finishes).
    pub fn vehicles(&self) -> &[VehicleMetrics] {
        &self.results
    }
}
