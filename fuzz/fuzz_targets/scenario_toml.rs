//! The scenario TOML parser (`Scenario::parse` with every registered policy): no panic;
//! errors are one bounded line; an accepted scenario with few vehicles builds its world
//! (or refuses with an error) and flies two steps without a panic.
#![no_main]

mod common;

use std::sync::OnceLock;

use deconflict_sim::{Generator, Registry, Scenario};
use libfuzzer_sys::fuzz_target;

fn registry() -> &'static Registry {
    static REGISTRY: OnceLock<Registry> = OnceLock::new();
    REGISTRY.get_or_init(deconflict_eval::registry)
}

fn generated(g: &Generator) -> usize {
    match g {
        Generator::Circle { n, .. }
        | Generator::RandomDisc { n, .. }
        | Generator::RandomBox { n, .. }
        | Generator::RandomConflicted { n, .. } => *n,
        Generator::Density { count, .. } => *count,
        Generator::CrossingFlows {
            flows, per_flow, ..
        } => flows * per_flow,
        _ => 2,
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if common::names_a_large_count(text) {
        return;
    }
    let mut scenario = match Scenario::parse(text, "fuzz", registry()) {
        Ok(s) => s,
        Err(e) => return common::check_error(&e.to_string()),
    };
    let n = scenario.listed.len() + scenario.generators.iter().map(generated).sum::<usize>();
    if n > 64 {
        return;
    }
    let s = &mut scenario.settings;
    s.duration = s.dt * 2.0;
    let mut world = match scenario.world() {
        Ok(w) => w,
        Err(e) => return common::check_error(&e.to_string()),
    };
    if let Err(e) = world.run(|_| Ok(())) {
        common::check_error(&e.to_string());
    }
});
