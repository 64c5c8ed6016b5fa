//! The bench's per-call loop without the timing, for instruction counts (profiling aid):
//! `decide_loop METHOD K PASSES`, METHOD one of `law` (`Controller::decide` on `&[Sensed]`),
//! `scalar` (the same on the scalar cone pass, `Controller::with_scalar_cone_pass`),
//! `prepared` (e(ψ) given, as the simulator calls it) or `orca` (dodgy_2d), over the bench's
//! 4096 seeded lists of K neighbours (`bench::neighbour_lists`, the same seed as
//! `control_cost`). Per call = (Ir at 4 passes − Ir at 2 passes) / 8192, e.g.
//! `valgrind --tool=callgrind --branch-sim=yes target/release/examples/decide_loop law 10 4`.
use deconflict::{Controller, Params, Sensed, Sensing};
use deconflict_baselines::Orca;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let method = args.first().map_or("law", String::as_str);
    let number = |i: usize, default: usize| {
        args.get(i).map_or(default, |s| {
            s.parse()
                .unwrap_or_else(|_| panic!("argument {i}: {s:?} is not a count"))
        })
    };
    let (k, passes) = (number(1, 10), number(2, 4));
    let lists = deconflict_eval::bench::neighbour_lists(k, 4096, 0xC0FFEE);
    let own_entries: Vec<Sensed> = lists.iter().map(|(own, _)| Sensed::new(own, 2.0)).collect();
    let mut controller = Controller::new(Params::default()).expect("default params are valid");
    let mut scalar = controller.clone().with_scalar_cone_pass();
    let orca = Orca::default();
    let mut agents = Vec::new();
    let mut sink = 0.0;
    for _ in 0..passes {
        for (i, (own, sensed)) in lists.iter().enumerate() {
            sink += match method {
                "law" => controller.decide(own, 0.1, sensed).map_or(0.0, |d| d.u),
                "scalar" => scalar.decide(own, 0.1, sensed).map_or(0.0, |d| d.u),
                "prepared" => {
                    let sensing = Sensing::list(sensed).with_own(&own_entries[i]);
                    controller.decide(own, 0.1, sensing).map_or(0.0, |d| d.u)
                }
                "orca" => {
                    orca.avoiding_velocity(&mut agents, own, own.velocity(), sensed, 0.01)
                        .x
                }
                other => panic!("METHOD {other:?}: expected law, scalar, prepared or orca"),
            };
        }
    }
    println!("{}", std::hint::black_box(sink));
}
