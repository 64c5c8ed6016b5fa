//! Times full steps at one size: `steps N THREADS STEPS [all-to-all]` (profiling aid; a
//! fourth argument `all-to-all` drops the sensing range, as the bench's (d) does).
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().unwrap_or("100000".into()).parse()?;
    let threads: usize = args.next().unwrap_or("1".into()).parse()?;
    let steps: usize = args.next().unwrap_or("5".into()).parse()?;
    let all_to_all = args.next().is_some_and(|a| a == "all-to-all");
    let c = deconflict_eval::bench::step_cost(n, threads, steps, all_to_all)?;
    println!("{c:?}");
    Ok(())
}
