//! Run metrics, accumulated step by step in O(N) per step (pair quantities come from each
//! vehicle's own scan of its sensed neighbours, so they cost nothing extra).
//!
//! Time integrals use the rectangle rule over the flown steps [t_k, t_k + Δt), k < K.
//! Pair quantities (separation, collisions, conflicts) cover the pairs that sense each other:
//! all pairs in all-to-all mode; pairs within the sensing range otherwise.
//!
//! The minimum separation and the collision entries are continuous in time: besides the
//! instants, each flown step sweeps the pairs close enough to matter along the arcs both
//! vehicles fly ([`crate::closest_approach_within_step`], accurate to
//! [`crate::SWEEP_TOLERANCE`] relative), so a pair that passes through d_sep — or through
//! each other — between two samples is a collision, and the closest approach between the
//! samples is the minimum. Pair-seconds inside d_sep and the conflict bookkeeping stay
//! sampled at the instants (a pass inside d_sep shorter than a step adds no pair-seconds).

use deconflict::VehicleState;
use rayon::prelude::*;
use serde::Serialize;

use crate::desired::DesiredController;
use crate::vehicle::{for_each_chunk, Vehicle, VehicleStep};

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
    /// The two vehicle ids, lower first.
    pub pair: [u32; 2],
    /// When, s.
    pub time: f64,
}

/// Collision accounting (Definition 1 with the pair's separation).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Collisions {
    /// Distinct pairs that were ever closer than their separation: vehicle ids, lower first,
    /// in increasing order (whatever order the world stores its vehicles in).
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

/// One work item's share of the pair scan.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Scan {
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

/// One vehicle's running sums. Times in conflict and on the desired control are sums of
/// Δt over some of the flown steps, so they are kept as step counts and summed at the end
/// ([`DtSums`]): the same additions in the same order, so the same bits, in 4 bytes. The
/// distance flown adds v Δt at every flown step (speeds are constant), so it needs no
/// per-vehicle state at all ([`repeated_sum`] at the end).
#[derive(Clone, Debug, Default)]
pub(crate) struct Accumulator {
    effort: f64,
    deviation: f64,
    conflict_steps: u32,
    desired_steps: u32,
    sign_changes: u32,
    last_sign: i8,
}

/// Cross-track sums of one vehicle, kept only in runs where some controller has a path.
#[derive(Clone, Debug, Default)]
struct CrossTrack {
    sum: f64,
    max: f64,
    samples: u32,
}

impl CrossTrack {
    fn add(&mut self, d: Option<f64>) {
        if let Some(d) = d {
            self.sum += d.abs();
            self.max = self.max.max(d.abs());
            self.samples += 1;
        }
    }
}

impl Accumulator {
    /// One flown instant of one vehicle.
    fn add(&mut self, at: PairObservation, s: &VehicleStep) {
        let c = &s.command;
        // Counts saturate after 4.29e9 flown steps (over a year at Δt = 0.01 s).
        self.conflict_steps = self.conflict_steps.saturating_add(u32::from(s.conflicted));
        self.desired_steps = self
            .desired_steps
            .saturating_add(u32::from(c.follows_desired));
        self.effort += c.u * c.u * at.dt;
        self.deviation += (c.u - c.u_desired).abs() * at.dt;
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

/// One work item's share of an instant: its scan, and (for flown instants) its vehicles'
/// accumulators. Vehicles `first..` are `steps` and `accumulators`.
pub(crate) fn observe_item(
    at: PairObservation,
    first: usize,
    steps: &[VehicleStep],
    accumulators: &mut [Accumulator],
) -> Scan {
    if !at.last {
        for (acc, s) in accumulators.iter_mut().zip(steps) {
            acc.add(at, s);
        }
    }
    Scan::of(first, steps)
}

/// Sums of k copies of Δt, added one at a time from 0 (as a running sum over k flown
/// steps adds them), for the step counts a run needs: sorted, found by binary search.
///
/// # Runtime
/// O(m log m + K) for m counts up to K.
struct DtSums {
    sums: Vec<(u32, f64)>,
}

impl DtSums {
    fn new(dt: f64, counts: impl Iterator<Item = u32>) -> Self {
        let mut counts: Vec<u32> = counts.collect();
        counts.sort_unstable();
        counts.dedup();
        let (mut k, mut sum) = (0u32, 0.0);
        let sums = counts
            .into_iter()
            .map(|c| {
                while k < c {
                    sum += dt;
                    k += 1;
                }
                (c, sum)
            })
            .collect();
        DtSums { sums }
    }

    fn of(&self, count: u32) -> f64 {
        self.sums
            .binary_search_by_key(&count, |&(c, _)| c)
            .map_or(0.0, |k| self.sums[k].1)
    }
}

/// `k` copies of `a` added one at a time from 0, as a running sum over k steps adds them
/// (no closed form gives the same bits).
fn repeated_sum(a: f64, k: u64) -> f64 {
    let mut sum = 0.0;
    for _ in 0..k {
        sum += a;
    }
    sum
}

/// All metrics of a run.
#[derive(Clone, Debug, Default)]
pub struct Metrics {
    min_separation: Option<MinSeparation>,
    collisions: Collisions,
    /// Every pair at its entries into collision (a pair entering twice is listed twice
    /// until the list is compacted), sorted and deduplicated at the end.
    entered: Vec<(u32, u32)>,
    /// Length of `entered` after its last compaction.
    compacted: usize,
    /// Pairs inside their separation at the last instant, sorted (a sorted Vec rather than
    /// a set: dense starts can have 10⁵ colliding pairs, rebuilt every step).
    colliding_now: Vec<(u32, u32)>,
    colliding_next: Vec<(u32, u32)>,
    /// Pairs that passed inside their separation during the last flown step although they
    /// were outside at its start, sorted (continuous-time detection).
    dipped: Vec<(u32, u32)>,
    first_conflict_free_time: Option<f64>,
    relapses: usize,
    flown_time: f64,
    /// Δt of the flown instants (the same at every one).
    dt: f64,
    /// Number of flown instants.
    flown_steps: u64,
    per_vehicle: Vec<Accumulator>,
    /// Empty unless some vehicle's controller may report a cross-track error.
    cross_track: Vec<CrossTrack>,
    scans: Vec<Scan>,
    results: Vec<VehicleMetrics>,
}

impl Metrics {
    pub(crate) fn new(vehicles: &[Vehicle]) -> Self {
        let n = vehicles.len();
        let paths = vehicles.iter().any(|v| v.desired.may_have_path());
        Metrics {
            per_vehicle: vec![Accumulator::default(); n],
            cross_track: if paths {
                vec![CrossTrack::default(); n]
            } else {
                Vec::new()
            },
            ..Metrics::default()
        }
    }

    /// The per-vehicle accumulators and the scan slots of `items` work items, for the
    /// world's parallel pass ([`observe_item`] on each item).
    pub(crate) fn item_buffers(&mut self, items: usize) -> (&mut [Accumulator], &mut [Scan]) {
        self.scans.clear();
        self.scans.resize(items, Scan::default());
        (&mut self.per_vehicle, &mut self.scans)
    }

    /// Combines the items' scans of this instant (in item order, so the answer does not
    /// depend on the number of threads) with the pairs inside their separation, given in
    /// increasing (i, j) order.
    pub(crate) fn combine(
        &mut self,
        at: PairObservation,
        colliding: impl Iterator<Item = (u32, u32)>,
    ) {
        // Closest pair: the first vehicle (lowest index) with the smallest distance.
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
        self.colliding_next.extend(colliding);
        // Entries: pairs colliding now that were not at the last instant (both sorted).
        let mut k = 0;
        for &p in &self.colliding_next {
            while k < self.colliding_now.len() && self.colliding_now[k] < p {
                k += 1;
            }
            if self.colliding_now.get(k) != Some(&p) {
                self.collisions.events += 1;
                self.entered.push(p);
            }
        }
        // Entries between the instants: pairs that dipped inside during the last step and
        // are outside again now (inside now, the entry was just counted above).
        for &p in &self.dipped {
            if self.colliding_next.binary_search(&p).is_err() {
                self.collisions.events += 1;
                self.entered.push(p);
            }
        }
        self.dipped.clear();
        if self.entered.len() >= 2 * self.compacted + 1024 {
            self.entered.sort_unstable();
            self.entered.dedup();
            self.compacted = self.entered.len();
        }
        core::mem::swap(&mut self.colliding_now, &mut self.colliding_next);
        if !at.last {
            self.collisions.time_inside += self.colliding_now.len() as f64 * at.dt;
            self.flown_time += at.dt;
            self.dt = at.dt;
            self.flown_steps += 1;
        }
    }

    /// The continuous-time part of the coming step (after [`Metrics::combine`] of its start
    /// instant): `closest` = (distance, offset into the step, i, j) of the closest approach
    /// strictly inside the step, if any; `dips`, sorted, the pairs that pass inside their
    /// separation inside the step having been outside at its start. Their entries are
    /// counted at the next instant unless the pair is still inside then (and so counted as an
    /// entry there).
    pub(crate) fn combine_interior(
        &mut self,
        at: PairObservation,
        closest: Option<(f64, f64, u32, u32)>,
        dips: &[(u32, u32)],
    ) {
        if let Some((distance, offset, i, j)) = closest {
            if self.min_separation.is_none_or(|m| distance < m.distance) {
                self.min_separation = Some(MinSeparation {
                    distance,
                    pair: [i, j],
                    time: at.t + offset,
                });
            }
        }
        self.dipped.clear();
        self.dipped.extend_from_slice(dips);
    }

    /// Swaps what is kept for the vehicles at positions a and b (the world re-sorting).
    pub(crate) fn swap_vehicles(&mut self, a: usize, b: usize) {
        self.per_vehicle.swap(a, b);
        if !self.cross_track.is_empty() {
            self.cross_track.swap(a, b);
        }
    }

    /// Renumbers the pairs kept across steps after the world moved the vehicle at position
    /// i to `new_position[i]`, keeping each list's (low, high) order and sortedness.
    pub(crate) fn renumber_pairs(&mut self, new_position: &[u32]) {
        let renumber = |(i, j): (u32, u32)| {
            let (a, b) = (new_position[i as usize], new_position[j as usize]);
            (a.min(b), a.max(b))
        };
        for list in [&mut self.colliding_now, &mut self.entered, &mut self.dipped] {
            for p in list.iter_mut() {
                *p = renumber(*p);
            }
            list.sort_unstable();
        }
        self.entered.dedup();
        self.compacted = self.entered.len();
        if let Some(m) = &mut self.min_separation {
            let (a, b) = renumber((m.pair[0], m.pair[1]));
            m.pair = [a, b];
        }
    }

    /// Samples every vehicle's cross-track error (runs where some controller has a path).
    pub(crate) fn observe_cross_track(&mut self, vehicles: &[Vehicle], states: &[VehicleState]) {
        if self.cross_track.is_empty() {
            return;
        }
        for_each_chunk(&mut self.cross_track, |first, acc| {
            for ((a, v), s) in acc.iter_mut().zip(&vehicles[first..]).zip(&states[first..]) {
                a.add(v.desired.cross_track(s));
            }
        });
    }

    pub(crate) fn finish(&mut self, vehicles: &[Vehicle], states: &[VehicleState]) {
        let t = self.flown_time;
        // Pairs by id, lower first, so that outputs do not depend on the storage order (which
        // spatial sorting changes).
        let ids = |(i, j): (u32, u32)| {
            let (a, b) = (vehicles[i as usize].id, vehicles[j as usize].id);
            [a.min(b), a.max(b)]
        };
        if let Some(m) = &mut self.min_separation {
            m.pair = ids((m.pair[0], m.pair[1]));
        }
        self.entered.sort_unstable();
        self.entered.dedup();
        self.compacted = self.entered.len();
        self.collisions.pairs = self.entered.iter().map(|&p| ids(p)).collect();
        self.collisions.pairs.sort_unstable();
        let sums = DtSums::new(
            self.dt,
            self.per_vehicle
                .iter()
                .flat_map(|a| [a.conflict_steps, a.desired_steps]),
        );
        // Distance flown: v Δt added at each flown step, for each distinct v Δt.
        let mut addends: Vec<u64> = states
            .iter()
            .map(|s| (s.speed * self.dt).to_bits())
            .collect();
        addends.sort_unstable();
        addends.dedup();
        let k = self.flown_steps;
        let flown_sums: Vec<f64> = addends
            .par_iter()
            .map(|&a| repeated_sum(f64::from_bits(a), k))
            .collect();
        let flown_of = |s: &VehicleState| {
            let a = (s.speed * self.dt).to_bits();
            addends.binary_search(&a).map_or(0.0, |k| flown_sums[k])
        };
        let no_path = CrossTrack::default();
        self.results = vehicles
            .iter()
            .zip(&self.per_vehicle)
            .zip(states)
            .enumerate()
            .map(|(i, ((v, a), now))| {
                let x = self.cross_track.get(i).unwrap_or(&no_path);
                let distance_flown = flown_of(now);
                // Efficiency up to the goal where there is one: flight after it is not detour.
                // Speeds are constant, so the distance flown by time t_c is v·t_c.
                let (end, flown) = match (v.desired.completion_state(), v.desired.completed_at()) {
                    (Some(s), Some(t_c)) => (s, v.start.speed * t_c),
                    _ => (*now, distance_flown),
                };
                let progress = v.desired.progress(&v.start, &end);
                VehicleMetrics {
                    id: v.id,
                    time_in_conflict: sums.of(a.conflict_steps),
                    fraction_desired: if t > 0.0 {
                        sums.of(a.desired_steps) / t
                    } else {
                        1.0
                    },
                    control_effort: a.effort,
                    deviation: a.deviation,
                    sign_changes_per_second: if t > 0.0 {
                        a.sign_changes as f64 / t
                    } else {
                        0.0
                    },
                    distance_flown,
                    mean_cross_track: (x.samples > 0).then(|| x.sum / x.samples as f64),
                    max_cross_track: (x.samples > 0).then_some(x.max),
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
