//! Continuous-time pair metrics (issue 11, defect 1): collisions and the closest approach
//! between the sampled instants, against closed-form straight flight.

use deconflict::{Params, VehicleState};
use deconflict_sim::{ConstantTurn, Settings, SplitMix64, World};

use crate::common::vehicle;

/// Two vehicles flying straight (u_max = 0, so no avoidance can turn them) at dt.
fn straight_pair(a: VehicleState, b: VehicleState, dt: f64, duration: f64) -> World {
    let settings = Settings {
        params: Params {
            u_max: 0.0,
            ..Params::default()
        },
        dt,
        duration,
        sensing_range: None,
    };
    let vehicles = vec![
        vehicle(0, a, ConstantTurn { rate: 0.0 }),
        vehicle(1, b, ConstantTurn { rate: 0.0 }),
    ];
    World::new(settings, vehicles).unwrap()
}

/// The exact closest approach of two straight flights over [0, T] (distance, time).
fn closed_form(a: &VehicleState, b: &VehicleState, duration: f64) -> (f64, f64) {
    let r = b.position - a.position;
    let w = b.velocity() - a.velocity();
    let ww = w.length_squared();
    let t = if ww > 0.0 {
        (-r.dot(w) / ww).clamp(0.0, duration)
    } else {
        0.0
    };
    ((r + w * t).length(), t)
}

/// Regression: the reviewer's cases. A head-on pair 10 apart with dt = 7 (samples 10, 4 and
/// 18 apart) and at speed 350 with dt = 0.01 (samples 10, 3, 4 apart) flew through each
/// other with "collisions 0".
#[test]
fn pairs_passing_through_each_other_between_samples_collide() {
    let west = VehicleState::at(0.0, 0.0);
    let east = VehicleState::at(10.0, 0.0).with_heading(core::f64::consts::PI);
    for (speed, dt, duration, meet) in [(1.0, 7.0, 14.0, 5.0), (350.0, 0.01, 0.1, 10.0 / 700.0)] {
        let mut world = straight_pair(west.with_speed(speed), east.with_speed(speed), dt, duration);
        world.run(|_| Ok(())).unwrap();
        let m = world.metrics();
        let min = m.min_separation().unwrap();
        assert!(min.distance < 1e-9, "speed {speed}: {min:?}");
        assert!((min.time - meet).abs() < 1e-9, "speed {speed}: {min:?}");
        assert_eq!(m.collisions().pairs, vec![[0, 1]], "speed {speed}");
        assert_eq!(m.collisions().events, 1, "speed {speed}");
    }
}

/// Random straight pairs at coarse steps: the world's minimum equals the closed form (to
/// the sweep's tolerance), and a collision is reported exactly when the closed form dips
/// below d_sep — including the many where no sampled instant is inside d_sep.
#[test]
fn random_straight_pairs_match_the_closed_form() {
    let mut rng = SplitMix64::new(5);
    let (mut missed_by_sampling, mut checked) = (0, 0);
    for _ in 0..400 {
        let a = VehicleState::at(rng.range(-20.0, 20.0), rng.range(-20.0, 20.0))
            .with_heading(rng.range(-3.2, 3.2))
            .with_speed(rng.range(0.5, 20.0));
        let b = VehicleState::at(rng.range(-20.0, 20.0), rng.range(-20.0, 20.0))
            .with_heading(rng.range(-3.2, 3.2))
            .with_speed(rng.range(0.5, 20.0));
        if (b.position - a.position).length() <= 2.0 {
            continue; // a start inside d_sep is refused or is a collision from t = 0
        }
        let dt = rng.range(0.05, 1.0);
        let duration = dt * 10.0;
        let (exact, _) = closed_form(&a, &b, duration);
        if (exact - 2.0).abs() < 1e-9 {
            continue; // on the boundary, within rounding
        }
        let mut world = straight_pair(a, b, dt, duration);
        let mut sampled = f64::INFINITY;
        world
            .run(|w| {
                let s = w.states();
                sampled = sampled.min((s[1].position - s[0].position).length());
                Ok(())
            })
            .unwrap();
        let m = world.metrics();
        let min = m.min_separation().unwrap().distance;
        assert!(
            (min - exact).abs() <= 1e-9 * exact.max(1.0),
            "{min} vs closed form {exact}"
        );
        assert_eq!(!m.collisions().pairs.is_empty(), exact < 2.0, "{exact}");
        if exact < 2.0 && sampled >= 2.0 {
            missed_by_sampling += 1;
        }
        checked += 1;
    }
    assert!(checked > 300, "{checked}");
    // 8 of them with this seed: crossings no sampled instant shows.
    assert!(missed_by_sampling > 3, "{missed_by_sampling}");
}
