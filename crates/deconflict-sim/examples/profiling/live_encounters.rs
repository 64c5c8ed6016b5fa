//! Two-vehicle encounters from every bearing and pair of headings, at a list of starting
//! distances: the collisions and closest approach over the grid for the paper's law,
//! `deconflict-live` and `deconflict-live` with `exit = "pair-sense"` (the evidence behind the
//! two-vehicle results of docs/beyond-the-paper.md).
//!
//! ```text
//! cargo run --release -p deconflict-sim --example live_encounters [STEP_DEG] [SPEED_J]
//! ```
//! STEP_DEG (default 10) is the grid step of the bearing and both headings; SPEED_J (default 1)
//! the second vehicle's speed (the first flies at 1). With a third argument DISTANCE only that
//! starting distance is flown, and every encounter in which `deconflict-live` collides is
//! printed (bearing, headings in degrees, closest approach). Both follow the paper's path-following
//! desired controller (eq. (43)) along their initial heading line.

use core::f64::consts::TAU;

use deconflict::{Params, Vec2, VehicleState};
use deconflict_sim::{
    Avoidance, Deconflict, DeconflictLive, PathFollowing, Settings, Vehicle, World,
};

fn closest(policy: Box<dyn Avoidance>, a: VehicleState, b: VehicleState) -> f64 {
    let vehicles = [a, b]
        .iter()
        .enumerate()
        .map(|(i, s)| Vehicle {
            id: i as u32,
            start: *s,
            desired: PathFollowing::paper(s).into(),
            cooperative: true,
            radius: 1.0,
        })
        .collect();
    let settings = Settings {
        params: Params::default(),
        dt: 0.01,
        duration: 25.0,
        sensing_range: None,
    };
    let mut world = World::with_policy(settings, vehicles, policy).expect("valid world");
    let mut closest = f64::INFINITY;
    world
        .run(|w| {
            closest = closest.min(w.steps()[0].nearest);
            Ok(())
        })
        .expect("run");
    closest
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let step: f64 = args.get(1).map_or(10.0, |s| s.parse().expect("STEP_DEG"));
    let speed_j: f64 = args.get(2).map_or(1.0, |s| s.parse().expect("SPEED_J"));
    let n = (360.0 / step).round() as usize;
    let live = DeconflictLive::recommended(&Params::default());
    let pair = DeconflictLive {
        live: deconflict::Live {
            exit: deconflict::Exit::PairSense { bias: 0.5 },
            ..live.live
        },
    };
    println!("live options: {:?}", live.live);
    println!(
        "distance | paper: collisions / encounters, closest | live: collisions, closest | pair-sense: collisions, closest"
    );
    let only: Option<f64> = args.get(3).map(|s| s.parse().expect("DISTANCE"));
    let distances = match only {
        Some(d) => vec![d],
        None => vec![3.0, 3.25, 3.5, 3.75, 4.0, 4.5, 5.0, 6.0, 8.0],
    };
    for distance in distances {
        let (mut paper, mut ours) = ((0, f64::INFINITY), (0, f64::INFINITY));
        let mut paired = (0, f64::INFINITY);
        let mut total = 0;
        for kb in 0..n {
            let bearing = kb as f64 * TAU / n as f64;
            let p = Vec2::from_angle(bearing) * distance;
            for ki in 0..n {
                for kj in 0..n {
                    let a = VehicleState::at(0.0, 0.0).with_heading(ki as f64 * TAU / n as f64);
                    let b = VehicleState::at(p.x, p.y)
                        .with_heading(kj as f64 * TAU / n as f64)
                        .with_speed(speed_j);
                    total += 1;
                    let c = closest(Box::new(Deconflict), a, b);
                    paper.0 += usize::from(c < 2.0);
                    paper.1 = paper.1.min(c);
                    let c = closest(Box::new(live), a, b);
                    if only.is_some() && c < 2.0 {
                        println!(
                            "  collides: bearing {:.0}°, headings {:.0}° and {:.0}°, closest {c:.4}",
                            bearing.to_degrees(),
                            a.heading.to_degrees(),
                            b.heading.to_degrees()
                        );
                    }
                    ours.0 += usize::from(c < 2.0);
                    ours.1 = ours.1.min(c);
                    let c = closest(Box::new(pair), a, b);
                    paired.0 += usize::from(c < 2.0);
                    paired.1 = paired.1.min(c);
                }
            }
        }
        println!(
            "{distance:8.2} | {:5} / {total}, {:.4} | {:5}, {:.4} | {:5}, {:.4}",
            paper.0, paper.1, ours.0, ours.1, paired.0, paired.1
        );
    }
}
