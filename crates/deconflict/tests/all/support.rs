//! Shared test helpers: the slow, obvious ground truth (Definition 2 evaluated directly, sharing
//! no code with the crate), proptest configuration with fixed named seeds, and strategies.

use std::f64::consts::TAU;

use deconflict::VehicleState;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// Headings closer than this (rad) to a true cone edge are "on the edge": there Definition 2's
/// strict inequality is decided by rounding, and the crate may legitimately disagree.
///
/// Why 1e-6: the crate finds edges with asin/atan2, accurate to ~1e-15 rad, except near a
/// tangency of the relative-velocity circle with a cone edge ray (unequal speeds), where
/// asin(q) with q ≈ ±1 turns a 1e-16 error in q into ~1e-8 rad. 1e-6 is 100× that and
/// still ~10⁴ times finer than the 2π/720 heading grid, so a misplaced or missing arc wider
/// than 1e-6 rad is caught.
pub const EDGE_TOL: f64 = 1e-6;

/// Offsets (rad) at which a claimed edge is probed on both sides; the edge is confirmed if the
/// truth flips across it at one of them. All are ≤ [`EDGE_TOL`], so a confirmed edge is within
/// `EDGE_TOL` of the true one; the smallest ones handle arcs or gaps narrower than the largest.
pub const EDGE_PROBES: [f64; 4] = [1e-9, 1e-8, 1e-7, EDGE_TOL];

/// Relative margins of Definition 2 below this are rounding noise (tangent headings).
pub const MARGIN_TOL: f64 = 1e-9;

/// A proptest configuration with a fixed, named seed (reproducible runs, no regression files).
pub fn config(cases: u32, seed: u64) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// Plain (x, y) pairs: the ground truth deliberately avoids the crate's `Vec2`.
type P = (f64, f64);

fn sub(a: P, b: P) -> P {
    (a.0 - b.0, a.1 - b.1)
}

fn dot(a: P, b: P) -> f64 {
    a.0 * b.0 + a.1 * b.1
}

fn norm(a: P) -> f64 {
    (a.0 * a.0 + a.1 * a.1).sqrt()
}

fn velocity(heading: f64, speed: f64) -> P {
    (speed * heading.cos(), speed * heading.sin())
}

/// Signed margin of the conflict test for `own` flying heading `heading` against `other`
/// (positive ⇔ in the cone), in relative units so that `MARGIN_TOL` applies at any scale.
///
/// * Outside d_sep: Definition 2 directly, r = r_j − r_i (eq. (5)), w = v_i − v_j (eq. (6)),
///   min_{t>0} ‖r − w t‖ by projection onto the ray t ≥ 0 (the infimum is ‖r‖ when not
///   closing). Margin = (d_sep − min distance) / d_sep.
/// * Inside d_sep: the crate's documented extension (cone.rs): closing headings
///   (r · w > 0) are in the cone. Margin = cos of the angle between r and w.
/// * Coincident vehicles or w = 0: margin 0 (not in the cone).
pub fn cone_margin(own: &VehicleState, heading: f64, other: &VehicleState, d_sep: f64) -> f64 {
    let r = sub(
        (other.position.x, other.position.y),
        (own.position.x, own.position.y),
    );
    let w = sub(
        velocity(heading, own.speed),
        velocity(other.heading, other.speed),
    );
    let dist = norm(r);
    let ww = dot(w, w);
    if dist == 0.0 || ww == 0.0 {
        return 0.0;
    }
    let rw = dot(r, w);
    if dist < d_sep {
        return rw / (dist * ww.sqrt());
    }
    let min_dist = if rw <= 0.0 {
        dist
    } else {
        let t = rw / ww;
        norm(sub(r, (w.0 * t, w.1 * t)))
    };
    (d_sep - min_dist) / d_sep
}

/// Ground truth of cone membership: `cone_margin > 0`.
pub fn in_cone(own: &VehicleState, heading: f64, other: &VehicleState, d_sep: f64) -> bool {
    cone_margin(own, heading, other, d_sep) > 0.0
}

/// Ground truth of Definition 2 alone (eq. (10)): `false` inside d_sep (a collision).
pub fn definition2(own: &VehicleState, heading: f64, other: &VehicleState, d_sep: f64) -> bool {
    let r = sub(
        (other.position.x, other.position.y),
        (own.position.x, own.position.y),
    );
    norm(r) >= d_sep && in_cone(own, heading, other, d_sep)
}

/// `Some(truth)` of a predicate over headings when it is unambiguous at `psi`: the same at
/// psi − EDGE_TOL, psi and psi + EDGE_TOL, and (via `margin`) not decided by rounding.
pub fn robust(margin: impl Fn(f64) -> f64, psi: f64) -> Option<bool> {
    let m = margin(psi);
    if m.abs() <= MARGIN_TOL {
        return None;
    }
    let here = m > 0.0;
    let near = [psi - EDGE_TOL, psi + EDGE_TOL]
        .iter()
        .all(|&p| (margin(p) > 0.0) == here);
    near.then_some(here)
}

/// Whether the predicate `f` changes from `before` to `after` across heading `edge` going in
/// direction `dir` (+1 counter-clockwise, −1 clockwise), at one of the probe offsets.
pub fn flips_at(f: impl Fn(f64) -> bool, edge: f64, dir: f64, before: bool, after: bool) -> bool {
    EDGE_PROBES
        .iter()
        .any(|&w| f(edge - dir * w) == before && f(edge + dir * w) == after)
}

/// Angular distance on the circle, in [0, π].
pub fn circle_distance(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

/// How the two speeds of a random pair relate.
#[derive(Clone, Copy, Debug)]
pub enum Speeds {
    /// v_j = v_i: the paper's case, closed form eqs. (21)–(23).
    Equal,
    /// v_j < v_i.
    OwnFaster,
    /// v_j > v_i.
    OtherFaster,
    /// v_j = 0: a static obstacle.
    OtherStopped,
}

pub fn speeds() -> impl Strategy<Value = Speeds> {
    prop_oneof![
        Just(Speeds::Equal),
        Just(Speeds::OwnFaster),
        Just(Speeds::OtherFaster),
        Just(Speeds::OtherStopped),
    ]
}

/// v_j from v_i, the relation and a factor in (0, 1).
pub fn other_speed(own_speed: f64, speeds: Speeds, factor: f64) -> f64 {
    match speeds {
        Speeds::Equal => own_speed,
        Speeds::OwnFaster => own_speed * factor,
        Speeds::OtherFaster => own_speed / factor,
        Speeds::OtherStopped => 0.0,
    }
}

/// A random pair (own, other, d_sep) with ‖r‖ / d_sep in `distance_factor` and the speed
/// relation drawn from [`speeds`]. Headings are unwrapped (any value in ±10 rad).
pub fn pair(
    distance_factor: std::ops::Range<f64>,
) -> impl Strategy<Value = (VehicleState, VehicleState, f64, Speeds)> {
    pair_with(distance_factor, speeds())
}

/// [`pair`] with the speed relation drawn from `speeds`.
pub fn pair_with(
    distance_factor: std::ops::Range<f64>,
    speeds: impl Strategy<Value = Speeds>,
) -> impl Strategy<Value = (VehicleState, VehicleState, f64, Speeds)> {
    (
        (-50.0..50.0f64, -50.0..50.0f64, -10.0..10.0f64, 0.05..5.0f64),
        (0.0..TAU, distance_factor, -10.0..10.0f64, 0.02..0.98f64),
        (0.1..10.0f64, speeds),
    )
        .prop_map(
            |((x, y, heading, speed), (bearing, k, other_heading, factor), (d_sep, rel))| {
                let own = VehicleState::at(x, y)
                    .with_heading(heading)
                    .with_speed(speed);
                let dist = d_sep * k;
                let other = VehicleState::at(x + dist * bearing.cos(), y + dist * bearing.sin())
                    .with_heading(other_heading)
                    .with_speed(other_speed(speed, rel, factor));
                (own, other, d_sep, rel)
            },
        )
}

/// `n` headings evenly spaced round the circle starting at `offset`.
pub fn heading_grid(n: usize, offset: f64) -> impl Iterator<Item = f64> {
    (0..n).map(move |k| offset + TAU * k as f64 / n as f64)
}

/// Counts heap allocations per thread, so a test can check that a hot path allocates
/// nothing while other tests run on other threads.
struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

// SAFETY: forwards to the system allocator unchanged; only counts calls.
unsafe impl std::alloc::GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { std::alloc::System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        // SAFETY: `ptr` came from `alloc` above, i.e. from `System`.
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: std::alloc::Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { std::alloc::System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// Allocations (and reallocations) made so far by the calling thread.
pub fn allocations_on_this_thread() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

/// `states` as sensed vehicles, all to be kept `d_sep` away.
pub fn as_sensed(states: &[VehicleState], d_sep: f64) -> Vec<deconflict::Sensed> {
    states
        .iter()
        .map(|s| deconflict::Sensed::new(s, d_sep))
        .collect()
}
