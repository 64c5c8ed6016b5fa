//! Worlds at the edges of f64: no panic, no hang, defined results.

use deconflict::VehicleState;
use deconflict_sim::{ConstantTurn, World};

use crate::common::{paper_settings, vehicle};

/// Regression (issue 11): vehicles 1e20 or ±1.5e308 apart overflowed the sensing grid's
/// cell count and panicked (index out of bounds), with or without a sensing range. Within the
/// working range (|x| ≤ `MAX_MAGNITUDE` = 1e30) they fly, never sense each other within a
/// range, and keep their distance (no collision); beyond it the world is refused with an
/// error naming the vehicle and the coordinate (defect 3).
#[test]
fn vehicles_far_apart_fly_without_panic() {
    for far in [1e20, deconflict::MAX_MAGNITUDE, 1.5e30, 1.5e308] {
        for range in [None, Some(10.0)] {
            let a = VehicleState::at(-far, 0.0);
            let b = VehicleState::at(far, 0.0).with_heading(std::f64::consts::PI);
            let mut settings = paper_settings(0.05);
            settings.sensing_range = range;
            let world = World::new(
                settings,
                vec![
                    vehicle(0, a, ConstantTurn { rate: 0.0 }),
                    vehicle(1, b, ConstantTurn { rate: 0.0 }),
                ],
            );
            if far > deconflict::MAX_MAGNITUDE {
                let Err(e) = world else {
                    panic!("far = {far}: a world beyond MAX_MAGNITUDE was accepted")
                };
                let e = e.to_string();
                assert!(e.contains("vehicle 0") && e.contains('x'), "{e}");
                continue;
            }
            let mut world = world.unwrap();
            world.run(|_| Ok(())).unwrap();
            let m = world.metrics();
            assert!(
                m.collisions().pairs.is_empty(),
                "far = {far}, range {range:?}"
            );
            let sensed: u32 = world.steps().iter().map(|s| s.sensed).sum();
            let expected = if range.is_some() { 0 } else { 2 };
            assert_eq!(sensed, expected, "far = {far}, range {range:?}");
        }
    }
}
