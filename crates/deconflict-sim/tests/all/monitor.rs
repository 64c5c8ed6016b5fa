//! The guarantee monitor over a world (`GuaranteeMonitor`): each vehicle's premises against
//! a brute-force pair scan of the true states, with and without a sensing range, and the
//! time fractions against a count of the instants by hand.

use deconflict::pair::Relative;
use deconflict::VehicleState;
use deconflict_sim::{ConstantTurn, GuaranteeMonitor, NoAvoidance, Settings, SplitMix64, World};

use crate::common::{paper_settings, vehicle};

fn random_world(seed: u64, n: usize, range: Option<f64>) -> World {
    let mut rng = SplitMix64::new(seed);
    let vehicles = (0..n)
        .map(|i| {
            let start = VehicleState::at(rng.range(-15.0, 15.0), rng.range(-15.0, 15.0))
                .with_heading(rng.range(0.0, std::f64::consts::TAU));
            vehicle(
                i as u32,
                start,
                ConstantTurn {
                    rate: rng.range(-0.5, 0.5),
                },
            )
        })
        .collect();
    let settings = Settings {
        sensing_range: range,
        ..paper_settings(3.0)
    };
    World::new(settings, vehicles).unwrap()
}

/// Every instant of random runs: the monitor's conflict and collision counts are those of a
/// brute-force scan over the vehicles each one senses (everyone, or strictly within R), and
/// the fractions are the share of flown vehicle-instants whose premises held.
#[test]
fn premises_match_a_brute_force_scan_and_fractions_count_instants() {
    for (seed, range) in [(1, None), (2, Some(6.0)), (3, Some(3.0))] {
        let mut world = random_world(seed, 30, range);
        let mut monitor = GuaranteeMonitor::new();
        let (mut held1, mut held2, mut total) = (0u64, 0u64, 0u64);
        world
            .run(|w| {
                monitor.observe(w)?;
                let states = w.states();
                for (i, p) in monitor.premises().iter().enumerate() {
                    let (mut conflicts, mut collisions) = (0, 0);
                    for (j, other) in states.iter().enumerate() {
                        let d = (other.position - states[i].position).length();
                        if j == i || range.is_some_and(|r| d >= r) {
                            continue;
                        }
                        let rel = Relative::between(&states[i], other);
                        if rel.is_collision(2.0) {
                            collisions += 1;
                        } else if rel.velocity.length() > 2e-12 && rel.is_conflict(2.0) {
                            conflicts += 1;
                        }
                    }
                    assert_eq!((p.conflicts, p.collisions), (conflicts, collisions));
                    assert!(p.dt_within_bound && p.equal_speeds);
                    assert_eq!(p.theorem1(), conflicts == 0 && collisions == 0);
                }
                if w.step_index() < w.total_steps() {
                    total += states.len() as u64;
                    held1 += monitor.premises().iter().filter(|p| p.theorem1()).count() as u64;
                    held2 += monitor.premises().iter().filter(|p| p.theorem2()).count() as u64;
                }
                Ok(())
            })
            .unwrap();
        let f = monitor.fractions();
        assert_eq!(f.theorem1, held1 as f64 / total as f64);
        assert_eq!(f.theorem2, held2 as f64 / total as f64);
        assert!((0.0..=1.0).contains(&f.theorem1) && f.theorem2 >= f.theorem1);
        assert!(f.theorem1 > 0.0 && f.theorem1 < 1.0, "seed {seed}: {f:?}");
    }
}

/// Without the paper's law (no avoidance) no premise holds for anyone.
#[test]
fn no_premise_holds_under_another_policy() {
    let settings = paper_settings(3.0);
    let mut rng = SplitMix64::new(4);
    let vehicles = (0..10)
        .map(|i| {
            let start = VehicleState::at(rng.range(-15.0, 15.0), rng.range(-15.0, 15.0));
            vehicle(i, start, ConstantTurn { rate: 0.0 })
        })
        .collect();
    let mut world = World::with_policy(settings, vehicles, Box::new(NoAvoidance)).unwrap();
    let mut monitor = GuaranteeMonitor::new();
    world.run(|w| monitor.observe(w)).unwrap();
    let f = monitor.fractions();
    assert_eq!((f.theorem1, f.theorem2), (0.0, 0.0));
}
