//! Resident bytes per vehicle of a world of N vehicles after two steps: `memory N`.
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: usize = std::env::args()
        .nth(1)
        .unwrap_or("1000000".into())
        .parse()?;
    let per = deconflict_eval::bench::bytes_per_vehicle(n)?;
    println!("n = {n}: {per:?} bytes per vehicle");
    println!(
        "sizes: Vehicle {} VehicleStep {} VehicleState {}",
        std::mem::size_of::<deconflict_sim::Vehicle>(),
        std::mem::size_of::<deconflict_sim::VehicleStep>(),
        std::mem::size_of::<deconflict::VehicleState>()
    );
    Ok(())
}
