//! `deconflict-live` as properties of whole runs (separation checked at every step): the
//! two-vehicle bound from every bearing, conflict-free random starts, determinism, and the
//! paper's law untouched by the extension.

use core::f64::consts::{PI, TAU};

use deconflict::bounds::{live_min_separation, theorem2_min_separation};
use deconflict::{Params, Vec2, VehicleState};
use deconflict_sim::{Avoidance, DeconflictLive, PathFollowing, Registry, Scenario, World};

use crate::common::{closest_approach, paper_settings, trace, vehicle};

fn live() -> Box<dyn Avoidance> {
    Box::new(DeconflictLive::recommended(&Params::default()))
}

/// Closest approach of two path followers (eq. (43)) flying `deconflict-live`.
fn closest_pair(a: VehicleState, b: VehicleState, duration: f64) -> f64 {
    let vehicles = vec![
        vehicle(0, a, PathFollowing::paper(&a)),
        vehicle(1, b, PathFollowing::paper(&b)),
    ];
    let mut world = World::with_policy(paper_settings(duration), vehicles, live()).unwrap();
    closest_approach(&mut world)
}

/// The two-vehicle claim of docs/beyond-the-paper.md: from the extension's d_min
/// (`live_min_separation`, eq. (40) widened for the shared sense), every bearing and every
/// pair of headings on a 30° grid, equal speeds, no collision (the separation is checked at
/// every step of Δt = 0.01 s, as for the paper's law).
#[test]
fn two_vehicles_from_every_bearing_at_d_min_never_collide() {
    let params = Params::default();
    let d_min = live_min_separation(1.0, 1.0, 2.0, &params.deconflict_live().live).unwrap();
    let start = 1.01 * d_min;
    let n = 12;
    let mut worst = f64::INFINITY;
    for kb in 0..n {
        let p = Vec2::from_angle(kb as f64 * TAU / n as f64) * start;
        for ki in 0..n {
            for kj in 0..n {
                let a = VehicleState::at(0.0, 0.0).with_heading(ki as f64 * TAU / n as f64);
                let b = VehicleState::at(p.x, p.y).with_heading(kj as f64 * TAU / n as f64);
                let c = closest_pair(a, b, 15.0);
                assert!(c >= 2.0, "bearing {kb}, headings {ki}, {kj}: closest {c}");
                worst = worst.min(c);
            }
        }
    }
    // The grid contains the head-on case, which comes close to d_sep: the test would notice
    // a law that does not avoid at all, or one that keeps vehicles far apart.
    assert!(worst < 2.1, "closest approach over the grid {worst}");
}

/// Below d_min the head-on pair collides, as with the paper's law (the bound is tight).
#[test]
fn two_vehicles_head_on_below_d_min_collide() {
    let d_min = theorem2_min_separation(1.0, 1.0, 2.0).unwrap();
    let a = VehicleState::at(0.0, 0.0);
    let b = VehicleState::at(0.95 * d_min, 0.0).with_heading(PI);
    assert!(closest_pair(a, b, 10.0) < 2.0);
}

/// Conflict-free starts (Definition 2, infinite horizon) of 2–12 vehicles whose desires pull
/// everyone through the centre: no collision over 30 s (measured, not proven: the horizon
/// gives up Theorem 1, see docs/beyond-the-paper.md).
fn conflict_free_campaign(runs: usize, seed: u64) {
    crate::theorems::conflict_free_campaign(runs, seed, 30.0, live);
}

#[test]
fn no_collision_from_100_conflict_free_starts() {
    conflict_free_campaign(100, 0x11fe);
}

#[test]
#[ignore = "large campaign: cargo test -p deconflict-sim --release -- --ignored"]
fn no_collision_from_2000_conflict_free_starts() {
    conflict_free_campaign(2000, 0x11ff);
}

/// A scenario file with `policy = "deconflict-live"` and a `[live]` table flies those options,
/// bit for bit the same on 1 and 2 threads.
#[test]
fn live_scenarios_are_deterministic_across_thread_counts() {
    let text = r#"
        duration = 12.0
        policy = "deconflict-live"
        [live]
        horizon = 4.0
        bias = 0.4
        [[generate]]
        kind = "random_conflicted"
        n = 6
        radius = 8.0
    "#;
    let scenario = Scenario::parse(text, "live", &Registry::laws()).unwrap();
    assert_eq!(scenario.live.horizon, Some(4.0));
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| trace(&mut scenario.world().unwrap()))
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert!(
        one.iter().any(|row| f64::from_bits(row[4]) != 0.0),
        "nobody turned"
    );
}

#[test]
fn live_keys_are_validated() {
    // After the tested keys: a top-level key after a table header would belong to the table.
    let generate = "[[generate]]\nkind = \"random_conflicted\"\nn = 3\nradius = 8.0\n";
    for (text, field) in [
        (
            "policy = \"deconflict-live\"\n[live]\nhorizon = 0.0",
            "horizon",
        ),
        (
            "policy = \"deconflict-live\"\n[live]\nhorizon = nan",
            "horizon",
        ),
        (
            "policy = \"deconflict-live\"\n[live]\nhorizon = \"forever\"",
            "horizon",
        ),
        (
            "policy = \"deconflict-live\"\n[live]\nbias = 4.0",
            "live.bias",
        ),
        (
            "policy = \"deconflict-live\"\n[live]\nexit = \"nearest\"\nbias = 0.2",
            "live.bias",
        ),
        (
            "policy = \"deconflict-live\"\n[live]\nwidening = -1.0",
            "widening",
        ),
        (
            "policy = \"deconflict-live\"\n[live]\nhorizn = 3.0",
            "horizn",
        ),
        ("policy = \"orca\"\n[live]\nhorizon = 3.0", "live"),
    ] {
        let err = Scenario::parse(&format!("{text}\n{generate}"), "bad", &Registry::laws())
            .unwrap_err()
            .to_string();
        assert!(err.contains(field), "{text:?}: {err}");
    }
}
