//! Run metrics on runs whose answer is known.

use deconflict::{Vec2, VehicleState};
use deconflict_sim::{Waypoints, World};

use crate::common::{paper_settings, vehicle};

/// A lone vehicle flying straight at a goal 10 units ahead: no detour, and the flight after
/// the goal (it flies on for the rest of the run) is not counted as one.
#[test]
fn extra_path_is_measured_up_to_the_goal() {
    let start = VehicleState::at(0.0, 0.0);
    let goal = Waypoints::new(vec![Vec2::new(10.0, 0.0)], 0.5, 1.0);
    let mut world = World::new(paper_settings(30.0), vec![vehicle(0, start, goal)]).unwrap();
    world.run(|_| Ok(())).unwrap();
    let m = &world.metrics().vehicles()[0];
    let t_goal = m.time_to_goal.expect("reaches the goal");
    // Capture at 0.5 units before the goal, at speed 1, within one step of 0.01 s.
    assert!((t_goal - 9.5).abs() <= 0.011, "time to goal {t_goal}");
    let extra = m.extra_path_length.unwrap();
    assert!(extra.abs() < 0.02, "extra path {extra}");
    assert!((m.distance_flown - 30.0).abs() < 1e-9);
}

/// Collisions are counted among sensed pairs, so a sensing range below a pair's separation is
/// refused with an error naming the field, rather than silently missing collisions.
#[test]
fn a_sensing_range_below_the_pair_separation_is_refused() {
    let a = VehicleState::at(0.0, 0.0);
    let b = VehicleState::at(1.5, 0.0);
    let fleet = || {
        vec![
            vehicle(0, a, deconflict_sim::ConstantTurn { rate: 0.0 }),
            vehicle(1, b, deconflict_sim::ConstantTurn { rate: 0.0 }),
        ]
    };
    let mut settings = paper_settings(1.0);
    settings.sensing_range = Some(1.9);
    let err = World::new(settings, fleet()).unwrap_err().to_string();
    assert!(
        err.contains("sensing_range") && err.contains("1.9"),
        "{err}"
    );
    // At the separation itself the overlapping pair is sensed and its collision counted.
    settings.sensing_range = Some(2.0);
    let mut world = World::new(settings, fleet()).unwrap();
    world.run(|_| Ok(())).unwrap();
    assert!(!world.metrics().collisions().pairs.is_empty());
}
