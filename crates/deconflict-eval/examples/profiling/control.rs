//! Times the per-vehicle control call only: `control K CASES ROUNDS` (profiling aid).
fn main() {
    let mut a = std::env::args()
        .skip(1)
        .map(|s| s.parse::<usize>().unwrap());
    let (k, cases, rounds) = (
        a.next().unwrap_or(10),
        a.next().unwrap_or(2000),
        a.next().unwrap_or(50),
    );
    println!(
        "{:?}",
        deconflict_eval::bench::control_cost(k, cases, rounds)
    );
}
