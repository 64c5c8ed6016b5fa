//! Prints the benchmark report as JSON (`--quick` for a smoke run).
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let quick = std::env::args().any(|a| a == "--quick");
    let report = deconflict_sim::bench::run_report(quick)?;
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}
