//! An avoidance policy of your own, plugged into the simulator through the `Avoidance`
//! trait: "turn left at full rate while another vehicle is ahead, closing and within 8
//! units", flown beside the paper's law on the same head-on encounter.
//!
//! cargo run -p deconflict-sim --example custom_policy

use std::f64::consts::PI;

use deconflict::{Error, Params, Sensing, VehicleState};
use deconflict_sim::{
    Avoidance, Deconflict, Desired, PathFollowing, Scratch, Settings, Steer, Vehicle, World,
};

/// The policy: it sees only its own state and what it senses (decentralized).
#[derive(Debug)]
struct TurnLeftWhenAhead {
    range: f64,
}

impl Avoidance for TurnLeftWhenAhead {
    fn name(&self) -> &'static str {
        "turn-left"
    }

    fn steer(
        &self,
        scratch: &mut Scratch,
        own: &VehicleState,
        u_desired: f64,
        sensing: Sensing<'_>,
        _dt: f64,
    ) -> Result<Steer, Error> {
        let u_max = scratch.params().u_max;
        let threatened = sensing.others().any(|(_, other)| {
            let offset = other.position() - own.position;
            let closing = (other.velocity() - own.velocity()).dot(offset) < 0.0;
            let ahead = own.velocity().dot(offset) > 0.0;
            offset.length() < self.range && closing && ahead
        });
        Ok(if threatened {
            Steer {
                u: u_max,
                u_desired,
                follows_desired: false,
                gammas: None, // the engine adds the paper's law's γ± as a diagnostic
            }
        } else {
            Steer::desired(u_max, u_desired)
        })
    }
}

/// Two path followers head-on, 20 units apart, slightly offset.
fn head_on(params: Params) -> Vec<Vehicle> {
    [(-10.0, 0.0, 0.0), (10.0, 0.3, PI)]
        .iter()
        .enumerate()
        .map(|(k, &(x, y, heading))| {
            let start = VehicleState::at(x, y).with_heading(heading);
            Vehicle {
                id: k as u32,
                start,
                desired: Desired::from(PathFollowing::paper(&start)),
                cooperative: true,
                radius: params.d_sep / 2.0,
            }
        })
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let params = Params::default();
    let settings = Settings {
        params,
        dt: 0.01,
        duration: 30.0,
        sensing_range: None,
    };
    let policies: [Box<dyn Avoidance>; 2] = [
        Box::new(TurnLeftWhenAhead { range: 8.0 }),
        Box::new(Deconflict),
    ];
    for policy in policies {
        let name = policy.name();
        let mut world = World::with_policy(settings, head_on(params), policy)?;
        world.run(|_| Ok(()))?;
        let m = world.metrics();
        let closest = m.min_separation().map_or(f64::INFINITY, |s| s.distance);
        println!(
            "{name:>10}: closest approach {closest:.3}, {} collisions",
            m.collisions().events
        );
        assert_eq!(m.collisions().events, 0, "{name}");
    }
    Ok(())
}

#[test]
fn custom_policy_flies() {
    main().unwrap();
}
