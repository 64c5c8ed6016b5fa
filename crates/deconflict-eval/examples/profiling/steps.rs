//! Times full steps at one size: `steps N THREADS STEPS [all-to-all] [no-control]`
//! (profiling aid). `all-to-all` drops the sensing range, as the bench's (d) does;
//! `no-control` flies a policy that does no work (u = u_d, γ± = π, no call of the law), so
//! that what is left is the cost of the step around the control call: neighbour search,
//! the sensed lists, pair observations, metrics, integration.
use deconflict::{Error, Gammas, Sensing, VehicleState};
use deconflict_sim::{Avoidance, Scratch, Steer};

/// Flies u_d and reports γ± = π without looking at the neighbours.
#[derive(Debug)]
struct NoControl;

impl Avoidance for NoControl {
    fn name(&self) -> &'static str {
        "no-control"
    }

    fn steer(
        &self,
        _scratch: &mut Scratch,
        _own: &VehicleState,
        u_desired: f64,
        _sensing: Sensing<'_>,
        _dt: f64,
    ) -> Result<Steer, Error> {
        Ok(Steer {
            gammas: Some(Gammas::CLEAR),
            ..Steer::desired(1.0, u_desired)
        })
    }

    fn steers_by_cones(&self) -> bool {
        true
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().unwrap_or("100000".into()).parse()?;
    let threads: usize = args.next().unwrap_or("1".into()).parse()?;
    let steps: usize = args.next().unwrap_or("5".into()).parse()?;
    let rest: Vec<String> = args.collect();
    let all_to_all = rest.iter().any(|a| a == "all-to-all");
    let no_control = rest.iter().any(|a| a == "no-control");
    let c = if no_control {
        deconflict_eval::bench::step_cost_with(n, threads, steps, all_to_all, Box::new(NoControl))?
    } else {
        deconflict_eval::bench::step_cost(n, threads, steps, all_to_all)?
    };
    println!("{c:?}");
    Ok(())
}
