//! Times the libm calls one control call cannot avoid: `trig [ROUNDS]` prints ns per
//! `sin_cos` (the own heading vector, when the caller does not supply it) and per pair of
//! `atan2` (the two edges that set γ±, reported in radians), on 65 536 seeded inputs.
use std::time::Instant;

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let mut rng = deconflict_sim::SplitMix64::new(7);
    let inputs: Vec<[f64; 5]> = (0..1 << 16)
        .map(|_| [0.0; 5].map(|_| rng.range(-1.0, 1.0)))
        .collect();
    let mut sink = 0.0;
    let per_call =
        |start: Instant| start.elapsed().as_secs_f64() * 1e9 / (rounds * inputs.len()) as f64;
    let start = Instant::now();
    for r in 0..rounds {
        for v in &inputs {
            let (s, c) = (7.0 * v[0] + r as f64).sin_cos();
            sink += s + c;
        }
    }
    let sin_cos = per_call(start);
    let start = Instant::now();
    for _ in 0..rounds {
        for v in &inputs {
            sink += v[1].atan2(v[2]) + v[3].atan2(v[4]);
        }
    }
    let atan2 = per_call(start);
    std::hint::black_box(sink);
    println!("sin_cos: {sin_cos:.1} ns; two atan2: {atan2:.1} ns");
}
