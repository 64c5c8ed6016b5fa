//! Same input, same bits: across runs, thread counts and neighbour search modes.

use deconflict_sim::{Grid, Recording, Scenario, VehicleMetrics};

use crate::common::{frame, scenario, trace};

/// Enough vehicles (1600) for several parallel work items, with limited sensing.
fn crowd() -> Scenario {
    Scenario::parse(
        "duration = 0.5\nsensing_range = 10.0\nseed = 9\n\
         [desired]\nkind = \"constant\"\nrate = 0.1\n\
         [[generate]]\nkind = \"density\"\ncount = 1600\nneighbours = 10\nrange = 10.0\n",
        "crowd",
        &deconflict_sim::Registry::laws(),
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
    // Who senses whom, against a brute-force scan of every pair at every step: a vehicle
    // senses exactly the others strictly closer than the range.
    let mut world = s.world().unwrap();
    let mut checked = 0;
    world
        .run(|w| {
            let states = w.states();
            for (i, step) in w.steps().iter().enumerate() {
                let within = states
                    .iter()
                    .enumerate()
                    .filter(|&(j, other)| {
                        j != i && (other.position - states[i].position).length_squared() < 36.0
                    })
                    .count();
                assert_eq!(
                    step.sensed as usize,
                    within,
                    "vehicle {i} at t = {}",
                    w.time()
                );
                checked += 1;
            }
            Ok(())
        })
        .unwrap();
    assert!(checked > 1000, "{checked} vehicle steps checked");
}

/// 1600 vehicles at Δt = 1 s: the fastest crosses a 10-unit cell in 10 steps, so a
/// re-sorting world re-sorts every 10 steps.
fn drifting_crowd() -> Scenario {
    let mut s = crowd();
    s.settings.dt = 1.0;
    s.settings.duration = 35.0;
    s
}

/// A run flown with and without re-sorting, compared by id: trajectories, commands and
/// every metric must agree bit for bit (no tie is broken by position in this crowd).
#[test]
fn re_sorting_during_a_run_changes_no_vehicle_and_no_metric() {
    let s = drifting_crowd();
    let run = |keep: bool| {
        let mut world = s.world().unwrap();
        world.keep_spatial_order(keep);
        let mut recording = Recording::new(&world, 5);
        let mut frames = Vec::new();
        world
            .run(|w| {
                recording.observe(w);
                let mut frame: Vec<_> = w
                    .vehicles()
                    .iter()
                    .zip(w.states().iter().zip(w.steps()))
                    .map(|(v, (s, step))| (v.id, *s, step.command))
                    .collect();
                frame.sort_unstable_by_key(|r| r.0);
                frames.push(frame);
                Ok(())
            })
            .unwrap();
        recording.vehicles.sort_by_key(|v| v.id);
        (world, frames, recording)
    };
    let (stored, stored_frames, stored_recording) = run(false);
    let (sorted, sorted_frames, sorted_recording) = run(true);
    assert_eq!(stored.reorders(), 0);
    assert_eq!(sorted.reorders(), 3, "one re-sort every 10 steps of 35");
    assert!(
        stored_frames == sorted_frames,
        "trajectories or commands differ"
    );
    assert!(
        stored_recording == sorted_recording,
        "the recording lost track of ids"
    );
    let (a, b) = (stored.metrics(), sorted.metrics());
    assert!(
        a.collisions().events > 0,
        "the crowd should collide: {:?}",
        a.collisions()
    );
    assert_eq!(a.collisions(), b.collisions());
    assert_eq!(a.min_separation(), b.min_separation());
    assert_eq!(a.first_conflict_free_time(), b.first_conflict_free_time());
    assert_eq!(a.relapses(), b.relapses());
    let by_id = |m: &[VehicleMetrics]| {
        let mut v = m.to_vec();
        v.sort_by_key(|m| m.id);
        v
    };
    assert_eq!(by_id(a.vehicles()), by_id(b.vehicles()));
}

/// Right after each re-sort the vehicles are stored in the grid-cell order of their current
/// positions; the result does not depend on the thread count.
#[test]
fn re_sorting_restores_cell_order_for_any_thread_count() {
    let s = drifting_crowd();
    let range = s.settings.sensing_range.unwrap();
    let mut reference = None;
    for threads in [1, 2, 4] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut world = s.world().unwrap();
        world.keep_spatial_order(true);
        let (mut seen, mut checked) = (0, 0);
        let mut grid = Grid::new();
        let mut got = Vec::new();
        pool.install(|| {
            world.run(|w| {
                got.extend(frame(w));
                if w.reorders() != seen {
                    seen = w.reorders();
                    grid.rebuild(w.states().iter().map(|s| s.position), range);
                    let identity = grid
                        .order()
                        .iter()
                        .enumerate()
                        .all(|(k, &i)| k == i as usize);
                    assert!(identity, "not in cell order after re-sort {seen}");
                    checked += 1;
                }
                Ok(())
            })
        })
        .unwrap();
        assert_eq!(checked, 3);
        match &reference {
            None => reference = Some(got),
            Some(r) => assert!(*r == got, "{threads} threads differ"),
        }
    }
}
