//! A scenario built and flown from code: six vehicles swap places across a circle, each
//! seeking the antipodal point, with the paper's law; then the same scenario as scenario-file
//! text (the format of `deconflict help scenario`), parsed and flown again.
//!
//! cargo run -p deconflict-sim --example scenario_from_code

use std::f64::consts::{PI, TAU};

use deconflict::{Params, VehicleState};
use deconflict_sim::{Desired, Registry, Scenario, Settings, Vehicle, Waypoints, World};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let params = Params::default();
    let settings = Settings {
        params,
        dt: 0.01,
        duration: 40.0,
        sensing_range: None, // everyone senses everyone, as in the paper
    };
    let vehicles: Vec<Vehicle> = (0..6)
        .map(|k| {
            let a = k as f64 * TAU / 6.0;
            let start = VehicleState::at(12.0 * a.cos(), 12.0 * a.sin()).with_heading(a + PI);
            let goal = -start.position;
            Vehicle {
                id: k,
                start,
                desired: Desired::from(Waypoints::new(vec![goal], 1.0, 1.0)),
                cooperative: true,
                radius: params.d_sep / 2.0,
            }
        })
        .collect();
    let mut world = World::new(settings, vehicles)?;
    world.run(|_frame| Ok(()))?; // a frame callback sees every instant (e.g. to record)
    let m = world.metrics();
    let closest = m.min_separation().map_or(f64::INFINITY, |s| s.distance);
    let arrived = m
        .vehicles()
        .iter()
        .filter(|v| v.time_to_goal.is_some())
        .count();
    println!("from code: closest approach {closest:.3}, {arrived} of 6 reached their goal");
    assert_eq!(m.collisions().events, 0);
    assert!(closest >= params.d_sep);

    // The same kind of scenario as a file's text; `deconflict run FILE` flies it too.
    let text = r#"
        name = "swap"
        duration = 40.0
        [[generate]]
        kind = "circle"
        n = 6
        radius = 12.0
        desired = { kind = "goal", antipode = true }
    "#;
    let scenario = Scenario::parse(text, "swap", &Registry::laws())?;
    let mut world = scenario.world()?;
    world.run(|_| Ok(()))?;
    let from_text = world
        .metrics()
        .min_separation()
        .map_or(f64::INFINITY, |s| s.distance);
    println!("from text: closest approach {from_text:.3}");
    assert!(from_text >= params.d_sep);
    Ok(())
}

#[test]
fn scenario_from_code_flies() {
    main().unwrap();
}
