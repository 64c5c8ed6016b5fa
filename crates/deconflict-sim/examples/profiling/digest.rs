//! A digest of everything a world computes, for checking that a change to the step leaves
//! every output bit-identical: `digest [THREADS]` flies a fixed set of cases (every file in
//! `scenarios/` as written and with a sensing range, with unequal radii, with imperfect
//! sensing, under the engine's other laws, and the bench's dense scale scenario with and
//! without re-sorting) and prints one hash per case of every instant's states and
//! `VehicleStep`s and of the final metrics. Two builds that print the same lines computed
//! the same bits. Run from the repository root.
use std::hash::{DefaultHasher, Hash, Hasher};
use std::io::Write;

use deconflict_sim::{Registry, Scenario, SensorModel, SimError, VehicleStep, World};

/// Hashes the bits of every field of a step.
fn hash_step(h: &mut DefaultHasher, s: &VehicleStep) {
    let c = &s.command;
    for x in [c.u, c.u_desired, c.gamma_plus, c.gamma_minus, s.nearest] {
        x.to_bits().hash(h);
    }
    (c.in_conflict, c.follows_desired, s.conflicted).hash(h);
    (s.nearest_index, s.collisions_above, s.sensed).hash(h);
}

/// Flies `world` for at most `steps` steps and hashes it.
fn digest(mut world: World, steps: usize) -> Result<u64, SimError> {
    let mut h = DefaultHasher::new();
    let mut flown = 0;
    world
        .run(|w| {
            for (v, s) in w.vehicles().iter().zip(w.states()) {
                v.id.hash(&mut h);
                for x in [s.position.x, s.position.y, s.heading, s.speed] {
                    x.to_bits().hash(&mut h);
                }
            }
            for s in w.steps() {
                hash_step(&mut h, s);
            }
            flown += 1;
            if flown > steps {
                // Stops the run early: the error is caught below.
                return Err(SimError::invalid("digest", "enough steps"));
            }
            Ok(())
        })
        .or_else(|e| {
            if e.to_string().contains("enough steps") {
                Ok(())
            } else {
                Err(e)
            }
        })?;
    let m = world.metrics();
    format!(
        "{:?} {:?} {:?} {} {} {:?}",
        m.min_separation(),
        m.collisions(),
        m.first_conflict_free_time(),
        m.relapses(),
        m.flown_time(),
        m.vehicles()
    )
    .hash(&mut h);
    world.reorders().hash(&mut h);
    Ok(h.finish())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let threads: usize = std::env::args().nth(1).unwrap_or("2".into()).parse()?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    let laws = Registry::laws();
    let mut files: Vec<_> = std::fs::read_dir("scenarios")?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    let mut cases: Vec<(String, World, usize)> = Vec::new();
    for path in &files {
        let name = path.file_stem().unwrap_or_default().to_string_lossy();
        let scenario = Scenario::load(path, &laws)?;
        cases.push((format!("{name}"), scenario.world()?, 600));
        for range in [6.0, 12.0] {
            let mut s = scenario.clone();
            s.settings.sensing_range = Some(range);
            cases.push((format!("{name} R={range}"), s.world()?, 600));
        }
        // Unequal radii: each pair's d_sep from its own radii, all-to-all and in range.
        for range in [None, Some(9.0)] {
            let mut vehicles = scenario.vehicles()?;
            for (k, v) in vehicles.iter_mut().enumerate() {
                v.radius *= 0.8 + 0.1 * (k % 4) as f64;
            }
            let mut settings = scenario.settings;
            settings.sensing_range = range;
            let world = World::with_policy(settings, vehicles, scenario.policy())?;
            cases.push((format!("{name} radii R={range:?}"), world, 600));
        }
        // Imperfect sensing (the sensor's picture; pair observations on true states).
        let noisy = SensorModel {
            position_noise: 0.05,
            latency_steps: 3,
            dropout: 0.1,
            ..SensorModel::PERFECT
        };
        let world = scenario.world()?.with_sensor(noisy, scenario.seed)?;
        cases.push((format!("{name} noisy"), world, 300));
        for policy in ["none", "deconflict-live", "deconflict-asym"] {
            let mut s = scenario.clone();
            // A scenario whose [options] the other law does not take is left out.
            if s.set_method(laws.get(policy, "policy")?).is_ok() {
                cases.push((format!("{name} {policy}"), s.world()?, 300));
            }
        }
    }
    for (n, range, keep) in [
        (3000, "sensing_range = 10.0\n", false),
        (3000, "sensing_range = 10.0\n", true),
        (1500, "", false),
    ] {
        let text = format!(
            "duration = 1000.0\n{range}seed = 1\n[desired]\nkind = \"constant\"\nrate = 0.05\n\
             [[generate]]\nkind = \"density\"\ncount = {n}\nneighbours = 10\nrange = 10.0\n\
             min_spacing = 0.0\n"
        );
        let scenario = Scenario::parse(&text, "scale", &laws)?;
        let mut world = scenario.world()?;
        world.keep_spatial_order(keep);
        let mut settings = scenario.settings;
        settings.dt = 0.5;
        let mut fast = World::with_policy(settings, scenario.vehicles()?, scenario.policy())?;
        fast.keep_spatial_order(keep);
        cases.push((format!("scale {n} {range:?} keep={keep}"), world, 12));
        cases.push((format!("scale {n} {range:?} keep={keep} dt=0.5"), fast, 60));
    }
    pool.install(|| -> Result<(), SimError> {
        let mut out = std::io::stdout().lock();
        for (name, world, steps) in cases {
            let hash = digest(world, steps)?;
            // A reader that has gone (`| head`) ends the listing, not a panic.
            if writeln!(out, "{hash:016x}  {name}").is_err() {
                break;
            }
        }
        Ok(())
    })?;
    Ok(())
}
