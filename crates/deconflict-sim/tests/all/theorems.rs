//! Theorems 1 and 2 as properties of whole runs (separation checked at every step).

use core::f64::consts::{PI, TAU};

use deconflict::bounds::theorem2_min_separation;
use deconflict::pair::Relative;
use deconflict::{Vec2, VehicleState};
use deconflict_sim::{Avoidance, Deconflict, SplitMix64, Waypoints, World};

use crate::common::{closest_approach, paper_settings, vehicle};

fn head_on_min_distance(separation: f64) -> f64 {
    let a = VehicleState::at(0.0, 0.0);
    let b = VehicleState::at(separation, 0.0).with_heading(PI);
    let vehicles = vec![
        vehicle(0, a, deconflict_sim::PathFollowing::paper(&a)),
        vehicle(1, b, deconflict_sim::PathFollowing::paper(&b)),
    ];
    let mut world = World::new(paper_settings(15.0), vehicles).unwrap();
    closest_approach(&mut world)
}

#[test]
fn theorem2_bound_is_sufficient_and_tight() {
    let d_min = theorem2_min_separation(1.0, 1.0, 2.0).unwrap();
    let outside = head_on_min_distance(1.01 * d_min);
    assert!(outside >= 2.0, "started at 1.01 d_min, came to {outside}");
    let inside = head_on_min_distance(0.99 * d_min);
    assert!(
        inside < 2.0,
        "started at 0.99 d_min, stayed {inside} apart: bound not tight"
    );
}

/// A conflict-free start of `n` vehicles in a disc, drawn by rejection: positions at least
/// 1.2 d_sep apart, then headings one vehicle at a time until no pair is in conflict.
pub fn conflict_free_start(
    rng: &mut SplitMix64,
    n: usize,
    radius: f64,
) -> Option<Vec<VehicleState>> {
    let mut states: Vec<VehicleState> = Vec::new();
    'vehicle: for _ in 0..n {
        for _ in 0..2000 {
            let p = Vec2::from_angle(rng.range(0.0, TAU)) * (radius * rng.unit().sqrt());
            if states.iter().any(|s| (s.position - p).length() < 2.4) {
                continue;
            }
            let cand = VehicleState::at(p.x, p.y).with_heading(rng.range(0.0, TAU));
            if states
                .iter()
                .all(|s| !Relative::between(&cand, s).is_conflict(2.0))
            {
                states.push(cand);
                continue 'vehicle;
            }
        }
        return None;
    }
    Some(states)
}

/// `runs` conflict-free starts of 2–12 vehicles whose desires pull everyone through the
/// centre (each seeks the point opposite its start), flown by `policy` for `duration` s: no
/// pair ever comes within d_sep (checked at every step).
pub fn conflict_free_campaign(
    runs: usize,
    seed: u64,
    duration: f64,
    policy: impl Fn() -> Box<dyn Avoidance>,
) {
    let mut rng = SplitMix64::new(seed);
    let mut done = 0;
    while done < runs {
        let n = 2 + (rng.next_u64() % 11) as usize;
        let Some(states) = conflict_free_start(&mut rng, n, 4.0 + 1.5 * n as f64) else {
            continue;
        };
        let vehicles = states
            .iter()
            .enumerate()
            .map(|(i, s)| vehicle(i as u32, *s, Waypoints::new(vec![-s.position], 0.5, 1.0)))
            .collect();
        let mut world = World::with_policy(paper_settings(duration), vehicles, policy()).unwrap();
        let closest = closest_approach(&mut world);
        assert!(
            closest >= 2.0,
            "run {done} (seed {seed}, n = {n}): closest approach {closest} < d_sep from a conflict-free start"
        );
        assert!(world.metrics().collisions().pairs.is_empty());
        done += 1;
    }
}

fn theorem1_campaign(runs: usize, seed: u64, duration: f64) {
    conflict_free_campaign(runs, seed, duration, || Box::new(Deconflict));
}

#[test]
fn theorem1_no_collision_from_200_conflict_free_starts() {
    theorem1_campaign(200, 0x7431, 30.0);
}

#[test]
#[ignore = "large campaign: cargo test -p deconflict-sim --release -- --ignored"]
fn theorem1_no_collision_from_5000_conflict_free_starts() {
    theorem1_campaign(5000, 0x7432, 30.0);
}
