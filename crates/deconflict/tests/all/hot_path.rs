//! The controller's trigonometry-free hot path against the radian reference implementation
//! (`reference::heading_cone` + `reference::gammas_of_arcs`, via `reference::gammas`), on seeded snapshots weighted toward
//! the hard cases: neighbours just outside d_sep (near-full cones), unequal speeds, and the
//! equal-speed edge at ψ_j.

use deconflict::reference::gammas;
use deconflict::{Controller, Heading, Params, Sensed, Sensing, VehicleState};
use proptest::prelude::*;

use crate::support::config;

const SEED_HOT_PATH: u64 = 0x4007_9a7e;

fn neighbour() -> impl Strategy<Value = (f64, f64, f64, f64)> {
    // (distance, bearing, heading, speed)
    (
        prop_oneof![2.0..2.000_001f64, 2.0..3.0f64, 3.0..15.0f64],
        0.0..std::f64::consts::TAU,
        -10.0..10.0f64,
        prop_oneof![4 => Just(1.0f64), 1 => 0.0..2.0f64],
    )
}

proptest! {
    #![proptest_config(config(2048, SEED_HOT_PATH))]

    /// Same case of the rule and γ± within 1e-9 rad (both are exact formulas, rounded
    /// differently; 1e-9 leaves room for the square-root amplification at tangent cones).
    #[test]
    fn hot_path_agrees_with_the_radian_reference(
        heading in -10.0..10.0f64,
        others in prop::collection::vec(neighbour(), 1..14),
    ) {
        let own = VehicleState::at(0.0, 0.0).with_heading(heading);
        let sensed: Vec<Sensed> = others
            .iter()
            .map(|&(r, b, h, v)| Sensed::new(&VehicleState::at(r * b.cos(), r * b.sin()).with_heading(h).with_speed(v), 2.0))
            .collect();
        let mut controller = Controller::new(Params::default()).unwrap();
        let decision = controller.decide(&own, 0.2, &sensed).unwrap();
        let fast = decision.gammas;
        let reference = gammas(&own, &sensed);
        // The scalar cone pass gives the same decision, bit for bit (Debug tells -0.0 from
        // 0.0), whichever kernel `Controller::new` chose on this CPU.
        let mut scalar = Controller::new(Params::default()).unwrap().with_scalar_cone_pass();
        prop_assert_eq!(scalar.cone_pass(), "scalar");
        let scalar_decision = scalar.decide(&own, 0.2, &sensed).unwrap();
        prop_assert_eq!(format!("{scalar_decision:?}"), format!("{decision:?}"));
        prop_assert_eq!(format!("{:?}", scalar.united()), format!("{:?}", controller.united()));
        prop_assert_eq!(fast.situation, reference.situation, "{:?} vs {:?}", fast, reference);
        prop_assert!((fast.gamma_plus - reference.gamma_plus).abs() <= 1e-9, "{:?} vs {:?}", fast, reference);
        prop_assert!((fast.gamma_minus - reference.gamma_minus).abs() <= 1e-9, "{:?} vs {:?}", fast, reference);
        // A `Sensed` rebuilt from its state is the same vehicle (derived fields included).
        let rebuilt: Vec<Sensed> = sensed.iter().map(|s| Sensed::new(&s.state(), s.d_sep())).collect();
        prop_assert_eq!(&rebuilt, &sensed);
        // Built from a precomputed heading vector: the same bits (Debug tells -0.0 from 0.0).
        let cached: Vec<Sensed> = sensed
            .iter()
            .map(|s| Sensed::with_heading(&s.state(), Heading::new(s.heading()), s.d_sep()))
            .collect();
        prop_assert_eq!(format!("{cached:?}"), format!("{sensed:?}"));
        // The united arcs (built on demand) cover exactly the headings some cone covers,
        // away from edges (1e-6 rad, as in cone_membership).
        let cones: Vec<_> = controller.cones().collect();
        let united = controller.united();
        for k in 0..720 {
            let offset = k as f64 * std::f64::consts::TAU / 720.0 + 1e-4;
            let psi = heading + offset;
            let near_edge = cones.iter().any(|c| {
                let lo = deconflict::angle::wrap_to_tau(psi - c.arc.lo);
                lo < 1e-6 || (lo - c.arc.width).abs() < 1e-6
            });
            if near_edge {
                continue;
            }
            let in_cone = cones.iter().any(|c| c.arc.contains(psi));
            let in_united = united.iter().any(|u| {
                let x = offset;
                (x > u.start && x < u.end) || (x + std::f64::consts::TAU > u.start && x + std::f64::consts::TAU < u.end)
            });
            prop_assert_eq!(in_cone, in_united, "offset {} cones {:?} united {:?}", offset, cones, united);
        }
    }
}

proptest! {
    #![proptest_config(config(512, SEED_HOT_PATH ^ 1))]

    /// A shared list with the own vehicle at `own_index` gives the decision of the list
    /// without it; diagnostics name positions in the shared list.
    #[test]
    fn shared_list_skips_the_own_entry(
        heading in -10.0..10.0f64,
        others in prop::collection::vec(neighbour(), 0..14),
        slot in 0usize..20,
    ) {
        let own = VehicleState::at(0.0, 0.0).with_heading(heading);
        let neighbours: Vec<Sensed> = others
            .iter()
            .map(|&(r, b, h, v)| {
                Sensed::new(&VehicleState::at(r * b.cos(), r * b.sin()).with_heading(h).with_speed(v), 2.0)
            })
            .collect();
        let own_index = slot.min(neighbours.len());
        let mut all = neighbours.clone();
        all.insert(own_index, Sensed::new(&own, 2.0));
        let mut controller = Controller::new(Params::default()).unwrap();
        let alone = controller.decide(&own, 0.2, &neighbours).unwrap();
        let shared = controller.decide(&own, 0.2, Sensing::shared(&all, own_index)).unwrap();
        let shift = |s: Option<usize>| s.map(|i| if i >= own_index { i + 1 } else { i });
        prop_assert_eq!(shared.u.to_bits(), alone.u.to_bits());
        prop_assert_eq!(shared.gammas.situation, alone.gammas.situation);
        prop_assert_eq!(shared.gammas.gamma_plus.to_bits(), alone.gammas.gamma_plus.to_bits());
        prop_assert_eq!(shared.gammas.gamma_minus.to_bits(), alone.gammas.gamma_minus.to_bits());
        prop_assert_eq!(shared.gammas.plus_source, shift(alone.gammas.plus_source));
        prop_assert_eq!(shared.gammas.minus_source, shift(alone.gammas.minus_source));
        prop_assert_eq!(shared.separation_violations, alone.separation_violations);
        // The own entry as a direction cache gives the same bits; a stale one (another
        // heading) is ignored, not trusted.
        let cached = Sensed::new(&own, 2.0);
        let stale = Sensed::new(&own.with_heading(heading + 1.0), 2.0);
        for hint in [&cached, &stale] {
            let hinted = controller.decide(&own, 0.2, Sensing::list(&neighbours).with_own(hint)).unwrap();
            prop_assert_eq!(hinted, alone);
        }
        // Past the end: nothing skipped.
        let past = controller.decide(&own, 0.2, Sensing::shared(&neighbours, usize::MAX)).unwrap();
        prop_assert_eq!(past, alone);
    }
}

/// The controller can move to and be shared between threads (embedding contract).
#[test]
fn controller_is_send_and_sync() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<Controller>();
    assert_send_sync::<deconflict::Decision>();
}

/// After a first call with k neighbours, further calls with up to k neighbours allocate
/// nothing (counted by this test binary's allocator, on this thread only).
#[test]
fn steady_state_calls_do_not_allocate() {
    let own = VehicleState::at(0.0, 0.0).with_heading(0.3);
    let others: Vec<Sensed> = (0..12)
        .map(|i| {
            let a = i as f64 * 0.5;
            let s = VehicleState::at(6.0 * a.cos(), 6.0 * a.sin()).with_heading(a + 3.0);
            Sensed::new(&s, 2.0)
        })
        .collect();
    let mut controller = Controller::new(Params::default()).unwrap();
    controller.decide(&own, 0.0, &others).unwrap();
    let before = crate::support::allocations_on_this_thread();
    let mut conflicts = 0;
    for k in 0..=others.len() {
        for heading in [0.3, 2.0, 4.0] {
            let own = own.with_heading(heading);
            let d = controller.decide(&own, 0.1, &others[..k]).unwrap();
            conflicts += usize::from(d.in_conflict());
        }
    }
    let after = crate::support::allocations_on_this_thread();
    assert!(
        conflicts > 0,
        "the calls should exercise the conflict path too"
    );
    assert_eq!(
        after - before,
        0,
        "allocations in steady-state control calls"
    );
}
