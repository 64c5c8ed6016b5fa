//! Same input, same bits: across runs, thread counts and neighbour search modes.

use deconflict_sim::Scenario;

use crate::common::{scenario, trace};

/// Enough vehicles (1600) for several parallel work items, with limited sensing.
fn crowd() -> Scenario {
    Scenario::parse(
        "duration = 0.5\nsensing_range = 10.0\nseed = 9\n\
         [desired]\nkind = \"constant\"\nrate = 0.1\n\
         [[generate]]\nkind = \"density\"\ncount = 1600\nneighbours = 10\nrange = 10.0\n",
        "crowd",
    )
    .unwrap()
}

#[test]
fn identical_bits_for_1_2_and_4_threads() {
    let s = crowd();
    let reference = trace(&mut s.world().unwrap());
    for threads in [1, 2, 4] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let got = pool.install(|| trace(&mut s.world().unwrap()));
        assert!(got == reference, "{threads} threads differ");
    }
}

#[test]
fn sensing_range_covering_everyone_is_bit_identical_to_all_to_all() {
    for mut s in [scenario("random_disc"), crowd()] {
        s.settings.sensing_range = None;
        s.settings.duration = 0.1;
        let all = trace(&mut s.world().unwrap());
        s.settings.sensing_range = Some(1e6);
        let grid = trace(&mut s.world().unwrap());
        assert!(all == grid, "{}", s.name);
    }
}

#[test]
fn limited_sensing_changes_the_run_but_stays_defined() {
    let mut s = scenario("random_disc");
    let all = trace(&mut s.world().unwrap());
    s.settings.sensing_range = Some(6.0);
    let mut world = s.world().unwrap();
    let short = trace(&mut world);
    assert!(
        all != short,
        "a 6-unit range should change who reacts to whom"
    );
    assert!(short.iter().all(|r| f64::from_bits(r[1]).is_finite()));
}
