//! Sec. V's symmetric scenario (Figs. 5–6), checked at every step.

use crate::common::scenario;

#[test]
fn symmetric_scenario_resolves_by_0_3_s_stays_apart_and_all_controls_agree() {
    let s = scenario("paper_symmetric");
    let d_sep = s.settings.params.d_sep;
    let mut world = s.world().unwrap();
    let mut worst_spread: f64 = 0.0;
    let mut closest = f64::INFINITY;
    world
        .run(|w| {
            let u: Vec<f64> = w.steps().iter().map(|s| s.command.u).collect();
            let (lo, hi) = u
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
            worst_spread = worst_spread.max(hi - lo);
            for st in w.steps() {
                closest = closest.min(st.nearest);
            }
            Ok(())
        })
        .unwrap();
    let m = world.metrics();
    let free = m.first_conflict_free_time().expect("resolves");
    assert!(free <= 0.3, "first conflict-free instant {free} s > 0.3 s");
    assert_eq!(m.relapses(), 0, "conflict returned after {free} s");
    assert!(closest >= d_sep, "closest approach {closest} < d_sep");
    assert!(m.collisions().pairs.is_empty());
    assert!(worst_spread <= 1e-9, "controls differ by {worst_spread:e}");
}

#[test]
fn symmetric_controls_rise_late_once_cones_recede() {
    // Fig. 6: after the initial full-rate turn the control stays near zero (pinned by the
    // cones, gamma ~ eps/2) and only later moves toward u_d; the paper puts it at ~8 s.
    let s = scenario("paper_symmetric");
    let mut world = s.world().unwrap();
    let mut rise = None;
    world
        .run(|w| {
            let u = w.steps()[0].command.u;
            if w.time() > 1.0 && rise.is_none() && u.abs() > 0.1 {
                rise = Some(w.time());
            }
            Ok(())
        })
        .unwrap();
    let rise = rise.expect("control rises");
    assert!((6.5..=9.5).contains(&rise), "control rose at {rise} s");
}
