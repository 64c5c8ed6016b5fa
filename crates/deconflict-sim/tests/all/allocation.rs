//! The simulator's hot path does not allocate once warm (counted on this thread; worlds of
//! at most one work item step on the calling thread).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use crate::common::scenario;

struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator unchanged; only counts calls.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `alloc` above, i.e. from `System`.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

#[test]
fn steady_state_steps_do_not_allocate() {
    // Imperfect sensing too: its history is allocated once, with the world.
    let noisy = deconflict_sim::SensorModel {
        position_noise: 0.1,
        heading_noise: 0.02,
        latency_steps: 3,
        dropout: 0.1,
        period_steps: 2,
        own_position_noise: 0.05,
        own_noise_correlation_time: 0.5,
        ..deconflict_sim::SensorModel::PERFECT
    };
    for (name, range, sensing) in [
        ("paper_random", None, None),
        ("random_disc", Some(8.0), None),
        ("paper_random", None, Some(noisy)),
        ("random_disc", Some(8.0), Some(noisy)),
    ] {
        let mut s = scenario(name);
        s.settings.sensing_range = range;
        s.sensing = sensing.unwrap_or_default();
        let mut world = s.world().unwrap();
        // Warm-up: buffers grow to the largest neighbour count of the run's first steps.
        for _ in 0..50 {
            world.decide().unwrap();
            world.integrate();
        }
        let before = allocations();
        for _ in 0..200 {
            world.decide().unwrap();
            world.integrate();
        }
        let after = allocations();
        assert!(
            world.metrics().collisions().pairs.is_empty(),
            "{name}: a collision event may allocate"
        );
        assert_eq!(
            after - before,
            0,
            "{name}: allocations in 200 steady-state steps"
        );
    }
}
