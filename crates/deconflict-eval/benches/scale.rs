//! `cargo bench -p deconflict-sim`: per-vehicle control cost beside ORCA on identical
//! neighbour lists, a full step at 10⁴ vehicles, and the uniform grid against an R-tree
//! (rstar) for the fixed-radius neighbour search. Inputs are seeded; CI compiles this,
//! never times it.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use deconflict::{Controller, Params, Vec2};
use deconflict_baselines::Orca;
use deconflict_eval::bench::{neighbour_lists, scale_scenario};
use deconflict_sim::{Grid, SplitMix64};

fn control(c: &mut Criterion) {
    let mut group = c.benchmark_group("control_per_vehicle");
    for k in [5usize, 10, 30] {
        // Thousands of distinct lists: fresh geometry per call (see `bench::run_report`).
        let lists = neighbour_lists(k, 4096, 0xC0FFEE);
        let mut controller = Controller::new(Params::default()).unwrap();
        group.bench_with_input(BenchmarkId::new("deconflict", k), &lists, |b, lists| {
            let mut i = 0;
            b.iter(|| {
                let (own, s) = &lists[i % lists.len()];
                i += 1;
                controller.decide(own, 0.1, s).unwrap().u
            })
        });
        let orca = Orca::default();
        let mut agents = Vec::new();
        group.bench_with_input(BenchmarkId::new("orca_dodgy_2d", k), &lists, |b, lists| {
            let mut i = 0;
            b.iter(|| {
                let (own, s) = &lists[i % lists.len()];
                i += 1;
                orca.avoiding_velocity(&mut agents, own, own.velocity(), s, 0.01)
                    .x
            })
        });
    }
    group.finish();
}

fn step(c: &mut Criterion) {
    let mut group = c.benchmark_group("full_step");
    group.sample_size(10);
    let mut world = scale_scenario(10_000, false).unwrap().world().unwrap();
    group.bench_function("n10000_range10", |b| {
        b.iter(|| {
            world.decide().unwrap();
            world.integrate();
        })
    });
    group.finish();
}

fn neighbours(c: &mut Criterion) {
    let n = 100_000;
    let range = 10.0;
    let side = (n as f64 * core::f64::consts::PI * range * range / 10.0).sqrt();
    let mut rng = SplitMix64::new(5);
    let pts: Vec<Vec2> = (0..n)
        .map(|_| Vec2::new(rng.range(0.0, side), rng.range(0.0, side)))
        .collect();
    let mut group = c.benchmark_group("fixed_radius_pairs_100k");
    group.sample_size(10);
    let mut grid = Grid::new();
    group.bench_function("uniform_grid", |b| {
        b.iter(|| {
            grid.rebuild(pts.iter().copied(), range);
            let mut pairs = 0usize;
            for i in 0..n {
                let p = pts[i];
                grid.for_each_candidate(p, |j| {
                    pairs += usize::from(j != i && (pts[j] - p).length_squared() < range * range)
                });
            }
            pairs
        })
    });
    group.bench_function("rstar_rtree", |b| {
        b.iter(|| {
            let tree = rstar::RTree::bulk_load(pts.iter().map(|p| [p.x, p.y]).collect());
            let mut pairs = 0usize;
            for p in &pts {
                pairs += tree
                    .locate_within_distance([p.x, p.y], range * range)
                    .count()
                    - 1;
            }
            pairs
        })
    });
    group.finish();
}

criterion_group!(benches, control, step, neighbours);
criterion_main!(benches);
