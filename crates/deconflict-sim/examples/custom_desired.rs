//! A desired controller of your own: every vehicle weaves (u_d = 0.1 sin(0.5 t)) instead of
//! following a path; the paper's law still keeps them apart where they meet.
//!
//! cargo run -p deconflict-sim --example custom_desired

use std::f64::consts::PI;

use deconflict::{Params, VehicleState};
use deconflict_sim::{Desired, DesiredController, Settings, Vehicle, World};

/// The outer loop: a desired turn rate from the own state and the time. `advance` (not
/// needed here) is called once per step for controllers with state, e.g. a waypoint index.
#[derive(Debug)]
struct Weave {
    amplitude: f64,
    rate: f64,
}

impl DesiredController for Weave {
    fn desired(&self, _own: &VehicleState, t: f64) -> f64 {
        self.amplitude * (self.rate * t).sin()
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let params = Params::default();
    let settings = Settings {
        params,
        dt: 0.01,
        duration: 30.0,
        sensing_range: None,
    };
    // Three vehicles converging on the origin from 120° apart.
    let vehicles: Vec<Vehicle> = (0..3)
        .map(|k| {
            let a = k as f64 * 2.0 * PI / 3.0;
            Vehicle {
                id: k,
                start: VehicleState::at(10.0 * a.cos(), 10.0 * a.sin()).with_heading(a + PI),
                desired: Desired::custom(Weave {
                    amplitude: 0.1,
                    rate: 0.5,
                }),
                cooperative: true,
                radius: params.d_sep / 2.0,
            }
        })
        .collect();
    let mut world = World::new(settings, vehicles)?;
    world.run(|_| Ok(()))?;
    let m = world.metrics();
    let closest = m.min_separation().map_or(f64::INFINITY, |s| s.distance);
    let follows = m.vehicles()[0].fraction_desired;
    println!(
        "closest approach {closest:.3}; vehicle 0 flew its weave {:.0} % of the time",
        100.0 * follows
    );
    assert!(closest >= params.d_sep);
    assert!(
        follows > 0.5,
        "outside conflicts a vehicle flies its desired control"
    );
    Ok(())
}

#[test]
fn custom_desired_flies() {
    main().unwrap();
}
