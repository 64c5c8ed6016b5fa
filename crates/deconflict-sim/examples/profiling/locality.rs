//! How the step cost drifts over a long run, with and without re-sorting:
//! `locality N DT STEPS [THREADS]` flies the bench's scale scenario (N vehicles, about 10
//! within R = 10, speed 1) for 110 simulated seconds at time step DT, twice, in turns of
//! 10 simulated seconds: as stored at the start, and with `World::keep_spatial_order`.
//! For every 10 s it prints the median of the last STEPS steps, and the re-sorting world's
//! first step of those 10 s (where it re-sorts, when 10 s is its interval).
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
    println!(
        "{:>6}  {:>10}  {:>10}  {:>22}",
        "t, s", "as stored", "re-sorted", "re-sorted, first step"
    );
    // Both worlds fly block by block in turn, so that a change in the machine's speed (a
    // shared VM) shows in both columns alike.
    let mut worlds = Vec::new();
    for keep in [false, true] {
        let mut world =
            Scenario::parse(&text, "locality", &deconflict_sim::Registry::laws())?.world()?;
        world.keep_spatial_order(keep);
        worlds.push(world);
    }
    let mut columns = [Vec::new(), Vec::new()];
    pool.install(|| -> Result<(), deconflict_sim::SimError> {
        for _ in 0..=10 {
            for (world, column) in worlds.iter_mut().zip(columns.iter_mut()) {
                let mut times = Vec::with_capacity(per_block);
                for _ in 0..per_block {
                    let start = Instant::now();
                    world.decide()?;
                    world.integrate();
                    times.push(start.elapsed().as_secs_f64());
                }
                // The timed steps are the last of the block; the others fly it on. The first
                // is where a re-sorting world re-sorts.
                let first = times[0];
                let mut last = times.split_off(per_block - timed);
                last.sort_by(f64::total_cmp);
                column.push((last[timed / 2], first));
            }
        }
        Ok(())
    })?;
    for (k, (&(a, _), &(b, first))) in columns[0].iter().zip(&columns[1]).enumerate() {
        println!("{:>6}  {a:>10.4}  {b:>10.4}  {first:>22.4}", 10 * (k + 1));
    }
    Ok(())
}
