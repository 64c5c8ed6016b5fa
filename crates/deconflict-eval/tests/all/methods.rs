//! Every registered method, and the campaign variants, through the engine's one call.

use deconflict::{Params, Sensed, Sensing, Vec2, VehicleState};
use deconflict_baselines::{Orca, OrcaWithMargin};
use deconflict_sim::{
    command, AsymmetricDeconflict, Avoidance, MethodOptions, Scratch, SplitMix64,
};

/// Every policy gives the same command and γ± on a shared list with the own entry skipped as
/// on the list without it (the world hands all-to-all sensing over as a shared list).
#[test]
fn shared_lists_give_the_same_command() {
    let mut rng = SplitMix64::new(7);
    let params = Params::default();
    let mut scratch = Scratch::new(params).unwrap();
    let options = MethodOptions::new(params);
    let mut policies: Vec<(&str, Box<dyn Avoidance>)> = deconflict_eval::registry()
        .methods()
        .iter()
        .map(|m| (m.name, m.policy(&options)))
        .collect();
    policies.push((
        "deconflict-asym",
        Box::new(AsymmetricDeconflict {
            right_fraction: 0.5,
        }),
    ));
    policies.push((
        "orca-margin",
        Box::new(OrcaWithMargin {
            orca: Orca::default(),
            margin: 0.2,
        }),
    ));
    assert_eq!(
        policies.len(),
        10,
        "eight registered methods and two variants"
    );
    for (name, policy) in &policies {
        for case in 0..200 {
            let own = VehicleState::at(0.0, 0.0).with_heading(rng.range(-3.0, 3.0));
            let list: Vec<Sensed> = (0..case % 9)
                .map(|_| {
                    let p = Vec2::from_angle(rng.range(0.0, 6.3)) * rng.range(1.0, 12.0);
                    let s = VehicleState::at(p.x, p.y).with_heading(rng.range(-3.0, 3.0));
                    Sensed::new(&s, 2.0)
                })
                .collect();
            let skip = case % (list.len() + 1);
            let mut shared = list.clone();
            shared.insert(skip, Sensed::new(&own, 2.0));
            let mut call =
                |sensing| command(&**policy, &mut scratch, &own, 0.1, sensing, 0.01).unwrap();
            let alone = call(Sensing::list(&list));
            let via_shared = call(Sensing::shared(&shared, skip));
            assert_eq!(via_shared, alone, "{name}, case {case}");
        }
    }
}

/// A name no crate registered is refused, listing the ones that exist.
#[test]
fn unknown_methods_are_named_errors() {
    let err = deconflict_eval::registry()
        .get("rvo", "policy")
        .unwrap_err()
        .to_string();
    for name in [
        "deconflict",
        "deconflict-live",
        "none",
        "deconflict-asym",
        "orca",
        "orca-margin",
        "cbf",
        "bands",
    ] {
        assert!(err.contains(&format!("{name:?}")), "{err}");
    }
    assert!(err.contains("\"rvo\""), "{err}");
}
