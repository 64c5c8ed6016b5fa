//! Resident bytes per vehicle of a world of N vehicles after two steps: `memory N`.
//!
//! `memory N live` then exits with that world still allocated, so that a heap profiler lists
//! its blocks as leaks, by allocation site (docs/performance.md, (c)):
//! `heaptrack target/release/examples/memory 1000000 live`, then
//! `heaptrack_print -f heaptrack.memory.*.zst --print-leaks 1`.
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().unwrap_or("1000000".into()).parse()?;
    let live = args.next().is_some_and(|a| a == "live");
    let per = deconflict_eval::bench::bytes_per_vehicle(n)?;
    println!("n = {n}: {per:?} bytes per vehicle");
    println!(
        "sizes: Vehicle {} VehicleStep {} VehicleState {} Heading {}",
        std::mem::size_of::<deconflict_sim::Vehicle>(),
        std::mem::size_of::<deconflict_sim::VehicleStep>(),
        std::mem::size_of::<deconflict::VehicleState>(),
        std::mem::size_of::<deconflict::Heading>()
    );
    if live {
        let world = deconflict_eval::bench::measured_world(n)?;
        println!("{} vehicles alive at exit", world.vehicles().len());
        // Exit without dropping the world: its blocks are what the profiler reports.
        std::process::exit(0);
    }
    Ok(())
}
