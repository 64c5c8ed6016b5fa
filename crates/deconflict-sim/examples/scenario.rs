//! Runs a scenario file and prints its headline metrics.
use deconflict_sim::Scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).ok_or("usage: scenario FILE.toml")?;
    let scenario = Scenario::load(path.as_ref())?;
    let mut world = scenario.world()?;
    for w in world.warnings() {
        eprintln!("warning: {w}");
    }
    world.run(|_| Ok(()))?;
    let m = world.metrics();
    println!(
        "{}: n={} min_sep={:?} first_free={:?} collisions={}",
        scenario.name,
        world.vehicles().len(),
        m.min_separation().map(|s| s.distance),
        m.first_conflict_free_time(),
        m.collisions().pairs.len()
    );
    Ok(())
}
