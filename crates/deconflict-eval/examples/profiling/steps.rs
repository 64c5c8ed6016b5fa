//! Times full steps at one size: `steps N THREADS STEPS` (profiling aid).
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().unwrap_or("100000".into()).parse()?;
    let threads: usize = args.next().unwrap_or("1".into()).parse()?;
    let steps: usize = args.next().unwrap_or("5".into()).parse()?;
    let c = deconflict_eval::bench::step_cost(n, threads, steps, false)?;
    println!("{c:?}");
    Ok(())
}
