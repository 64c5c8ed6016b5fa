//! The campaign TOML parser (`Campaign::parse`): no panic; errors are one bounded line; an
//! accepted campaign lists its runs, and the scenario it prints for its first run
//! (`compare --print-scenario 0`) parses back as a scenario file.
#![no_main]

mod common;

use deconflict_eval::Campaign;
use deconflict_sim::Scenario;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if common::names_a_large_count(text) {
        return;
    }
    let campaign = match Campaign::parse(text, "fuzz") {
        Ok(c) => c,
        Err(e) => return common::check_error(&e.to_string()),
    };
    let runs = campaign.runs();
    assert!(!runs.is_empty());
    let printed = campaign
        .run_scenario_text(0)
        .unwrap_or_else(|e| panic!("run 0 of an accepted campaign: {e}"));
    if let Err(e) = Scenario::parse(&printed, "printed", &deconflict_eval::registry()) {
        panic!("printed scenario does not parse: {e}\n{printed}");
    }
});
