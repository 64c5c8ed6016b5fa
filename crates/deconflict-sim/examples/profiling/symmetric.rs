//! The paper's symmetric scenario (Fig. 5) built in code rather than from a file: six
//! vehicles on a circle of radius 8 heading for the centre, path following eq. (43).
//! Asserts the paper's claims, so it fails loudly if the law regresses.
use deconflict::{Params, VehicleState};
use deconflict_sim::{Desired, PathFollowing, Settings, Vehicle, World};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let vehicles = (0..6)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 6.0;
            let start = VehicleState::at(8.0 * a.cos(), 8.0 * a.sin())
                .with_heading(a + std::f64::consts::PI);
            Ok(Vehicle {
                id: k,
                start,
                desired: Desired::from(PathFollowing::paper(&start)),
                cooperative: true,
                radius: 1.0,
            })
        })
        .collect::<Result<Vec<_>, deconflict::Error>>()?;
    let settings = Settings {
        params: Params::default(),
        dt: 0.01,
        duration: 20.0,
        sensing_range: None,
    };
    let mut world = World::new(settings, vehicles)?;
    let mut spread: f64 = 0.0;
    world.run(|w| {
        let u = w.steps().iter().map(|s| s.command.u);
        let (lo, hi) = u.fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
        spread = spread.max(hi - lo);
        Ok(())
    })?;
    let m = world.metrics();
    let free = m.first_conflict_free_time().ok_or("never conflict-free")?;
    let closest = m.min_separation().ok_or("no pair sensed")?.distance;
    println!("conflict-free at {free} s, closest approach {closest:.4}, control spread {spread:e}");
    assert!(free <= 0.3);
    assert!(closest >= 2.0);
    assert!(spread <= 1e-9);
    Ok(())
}
