use deconflict::{Params, VehicleState};
use deconflict_sim::{Desired, Scenario, Settings, Vehicle, World};

pub fn scenario(name: &str) -> Scenario {
    let path = format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Scenario::load(path.as_ref(), &deconflict_sim::Registry::laws()).expect("scenario loads")
}

pub fn vehicle(id: u32, start: VehicleState, desired: impl Into<Desired>) -> Vehicle {
    Vehicle {
        id,
        start,
        desired: desired.into(),
        cooperative: true,
        radius: 1.0,
    }
}

pub fn paper_settings(duration: f64) -> Settings {
    Settings {
        params: Params::default(),
        dt: 0.01,
        duration,
        sensing_range: None,
    }
}

/// Every state of every instant, as raw bits, in id order (worlds with a sensing range may
/// store vehicles in spatial order), for exact comparisons.
pub fn trace(world: &mut World) -> Vec<[u64; 5]> {
    let mut out = Vec::new();
    world
        .run(|w| {
            out.extend(frame(w));
            Ok(())
        })
        .expect("run");
    out
}

/// The current instant of `w` as [`trace`] records it: (id, x, y, heading, u) bits, by id.
pub fn frame(w: &World) -> Vec<[u64; 5]> {
    let mut frame: Vec<[u64; 5]> = w
        .vehicles()
        .iter()
        .zip(w.states().iter().zip(w.steps()))
        .map(|(v, (s, step))| {
            [
                u64::from(v.id),
                s.position.x.to_bits(),
                s.position.y.to_bits(),
                s.heading.to_bits(),
                step.command.u.to_bits(),
            ]
        })
        .collect();
    frame.sort_unstable_by_key(|r| r[0]);
    frame
}

/// Runs `world` to the end; the closest approach of any pair over every step.
pub fn closest_approach(world: &mut World) -> f64 {
    let mut closest = f64::INFINITY;
    world
        .run(|w| {
            for step in w.steps() {
                closest = closest.min(step.nearest);
            }
            Ok(())
        })
        .expect("run");
    closest
}
