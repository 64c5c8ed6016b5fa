//! The `density` generator behind `scenarios/scale/*.toml` (issue 15): starts at least
//! `min_spacing` apart, default d_sep, so a scale scenario starts collision-free; checked
//! against a brute-force scan of every pair.

use deconflict_sim::{Registry, Scenario};

/// The smallest distance between two starts, by scanning every pair.
fn closest_start_pair(text: &str) -> f64 {
    let scenario = Scenario::parse(text, "density", &Registry::laws()).unwrap();
    let vehicles = scenario.vehicles().unwrap();
    let mut best = f64::INFINITY;
    for (i, a) in vehicles.iter().enumerate() {
        for b in &vehicles[i + 1..] {
            best = best.min((a.start.position - b.start.position).length());
        }
    }
    best
}

const DENSITY: &str = "seed = 2\n[[generate]]\nkind = \"density\"\ncount = 3000\nneighbours = 10\n";

#[test]
fn density_starts_are_d_sep_apart_by_default() {
    assert!(closest_start_pair(DENSITY) >= 2.0);
    let wider = format!("{DENSITY}min_spacing = 3.5\n");
    assert!(closest_start_pair(&wider) >= 3.5);
    let d_sep_3 = DENSITY.replace("seed = 2\n", "seed = 2\n[params]\nd_sep = 3.0\n");
    assert!(closest_start_pair(&d_sep_3) >= 3.0);
}

/// `min_spacing = 0` is the old generator: independent uniform draws, so at this density
/// some pairs start inside d_sep.
#[test]
fn density_without_spacing_overlaps() {
    let none = format!("{DENSITY}min_spacing = 0.0\n");
    assert!(closest_start_pair(&none) < 2.0);
}

/// A spacing the square cannot hold is an error naming the key, not an endless loop.
#[test]
fn an_impossible_spacing_is_a_named_error() {
    let packed = format!("{DENSITY}min_spacing = 30.0\n");
    let scenario = Scenario::parse(&packed, "density", &Registry::laws()).unwrap();
    let err = scenario.vehicles().unwrap_err().to_string();
    assert!(err.contains("generate[0].min_spacing"), "{err}");
    assert!(err.contains("cannot place 3000 vehicles 30 apart"), "{err}");
}
