//! The paper's symmetric scenario (Fig. 5), printed as a few lines of numbers.
use deconflict::{Params, VehicleState};
use deconflict_sim::{PathFollowing, Settings, Vehicle, World};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let vehicles = (0..6)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 6.0;
            let start =
                VehicleState::new(8.0 * a.cos(), 8.0 * a.sin(), a + std::f64::consts::PI, 1.0)?;
            Ok(Vehicle {
                id: k,
                start,
                desired: Box::new(PathFollowing::paper(&start)),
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
    let mut max_spread: f64 = 0.0;
    world.run(|w| {
        let u: Vec<f64> = w.steps().iter().map(|s| s.command.u).collect();
        let spread =
            u.iter().cloned().fold(f64::MIN, f64::max) - u.iter().cloned().fold(f64::MAX, f64::min);
        max_spread = max_spread.max(spread);
        if w.step_index() % 100 == 0 {
            let s = w.steps()[0];
            println!(
                "t={:5.2} u={:+.4} ud={:+.4} g+={:+.4} g-={:+.4} conf={}",
                w.time(),
                s.command.u,
                s.command.u_desired,
                s.command.gamma_plus,
                s.command.gamma_minus,
                s.conflicted
            );
        }
        Ok(())
    })?;
    let m = world.metrics();
    println!(
        "min sep {:?}\nfirst free {:?}\ncollisions {:?}\nmax spread of u {max_spread:e}",
        m.min_separation(),
        m.first_conflict_free_time(),
        m.collisions()
    );
    Ok(())
}
