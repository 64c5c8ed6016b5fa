//! How the step cost drifts over a long run, with and without re-sorting:
//! `locality N DT STEPS [THREADS]` flies the bench's scale scenario (N vehicles, about 10
//! within R = 10, speed 1) for 100 simulated seconds at time step DT, twice: as stored at
//! the start, then with `World::keep_spatial_order`. Every 10 simulated seconds it prints
//! the median of STEPS timed steps.
use std::time::Instant;

use deconflict_sim::Scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().unwrap_or("100000".into()).parse()?;
    let dt: f64 = args.next().unwrap_or("0.5".into()).parse()?;
    let timed: usize = args.next().unwrap_or("10".into()).parse()?;
    let threads: usize = args.next().unwrap_or("2".into()).parse()?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    let text = format!(
        "duration = 1000.0\ndt = {dt}\nsensing_range = 10.0\nseed = 1\n[desired]\n\
         kind = \"constant\"\nrate = 0.05\n[[generate]]\nkind = \"density\"\ncount = {n}\n\
         neighbours = 10\nrange = 10.0\n"
    );
    let per_block = ((10.0 / dt).round() as usize).max(timed);
    println!("n = {n}, dt = {dt} s, {threads} threads: median of {timed} steps, s");
    println!("{:>6}  {:>10}  {:>10}", "t, s", "as stored", "re-sorted");
    let mut columns = Vec::new();
    for keep in [false, true] {
        let mut world = Scenario::parse(&text, "locality")?.world()?;
        world.keep_spatial_order(keep);
        let mut medians = Vec::new();
        pool.install(|| -> Result<(), deconflict_sim::SimError> {
            for _ in 0..=10 {
                let mut times = Vec::with_capacity(per_block);
                for _ in 0..per_block {
                    let start = Instant::now();
                    world.decide()?;
                    world.integrate();
                    times.push(start.elapsed().as_secs_f64());
                }
                // The timed steps are the last of the block; the others fly it on.
                let mut last = times.split_off(per_block - timed);
                last.sort_by(f64::total_cmp);
                medians.push(last[timed / 2]);
            }
            Ok(())
        })?;
        columns.push(medians);
    }
    for (k, (a, b)) in columns[0].iter().zip(&columns[1]).enumerate() {
        println!("{:>6}  {a:>10.4}  {b:>10.4}", 10 * (k + 1));
    }
    Ok(())
}
