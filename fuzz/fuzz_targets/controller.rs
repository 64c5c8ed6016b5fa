//! The core `Controller` on structure-aware random inputs (states, speeds, radii, neighbour
//! counts, parameters, the live options): no panic; on success u finite and within
//! ±u_max, γ± finite; valid input is never refused; a shared list gives the bits of the
//! plain list; and the trigonometry-free fast path agrees with the radian reference
//! (`reference::gammas`) wherever the case is well conditioned (see `well_conditioned`).
#![no_main]

use arbitrary::Arbitrary;
use deconflict::angle::wrap_to_pi;
use deconflict::reference::{gammas, heading_cone};
use deconflict::{
    Controller, Exit, Live, Params, Saturation, Sensed, Sensing, Situation, VehicleState,
    MAX_MAGNITUDE,
};
use libfuzzer_sys::fuzz_target;

/// A number as the fuzzer picks it: any bit pattern (NaN, ±∞, subnormals, 1e308), a small
/// fixed-point value, or a small value times a power of ten (the working range's edges).
#[derive(Arbitrary, Debug, Clone, Copy)]
enum Num {
    Bits(f64),
    Small(i16),
    Scaled(i16, i8),
}

impl Num {
    fn value(self) -> f64 {
        match self {
            Num::Bits(v) => v,
            Num::Small(v) => f64::from(v) / 64.0,
            Num::Scaled(v, e) => f64::from(v) / 64.0 * 10f64.powi(i32::from(e % 40)),
        }
    }
}

#[derive(Arbitrary, Debug, Clone, Copy)]
struct State {
    x: Num,
    y: Num,
    heading: Num,
    speed: Num,
}

impl State {
    fn state(self) -> VehicleState {
        VehicleState::at(self.x.value(), self.y.value())
            .with_heading(self.heading.value())
            .with_speed(self.speed.value())
    }
}

#[derive(Arbitrary, Debug, Clone, Copy)]
struct Neighbour {
    state: State,
    /// The pair's d_sep: the parameters' (None) or its own.
    d_sep: Option<Num>,
}

#[derive(Arbitrary, Debug)]
struct Input {
    own: State,
    u_desired: Num,
    d_sep: Num,
    u_max: Num,
    epsilon: Num,
    right_fraction: Option<Num>,
    live: Option<(Option<Num>, bool, u8, Num, Num)>,
    neighbours: Vec<Neighbour>,
    shared_slot: u8,
}

fn params(input: &Input) -> Params {
    let mut p = Params {
        d_sep: input.d_sep.value(),
        u_max: input.u_max.value(),
        epsilon: input.epsilon.value(),
        ..Params::default()
    };
    if let Some(f) = input.right_fraction {
        p.saturation = Saturation::Asymmetric {
            right_fraction: f.value(),
        };
    }
    if let Some((horizon, near_field, exit, bias, widening)) = input.live {
        let bias = bias.value();
        p.live = Live {
            horizon: horizon.map(Num::value),
            near_field,
            exit: match exit % 3 {
                0 => Exit::Nearest,
                1 => Exit::SharedSense { bias },
                _ => Exit::PairSense { bias },
            },
            widening: widening.value(),
        };
    }
    p
}

fn finite_within(v: f64) -> bool {
    v.is_finite() && v.abs() <= MAX_MAGNITUDE
}

/// Conditions under which the two implementations must agree to `TOLERANCE`: moderate
/// magnitudes, no pair within 1e-6 (relative) of its d_sep, the own heading at least 1e-6 rad
/// from every cone edge, no two edges of different cones within 1e-6 rad (the union's merge
/// decision), and no exit tie within 1e-6 rad. Near those boundaries both are right within
/// their rounding and may pick different sides.
fn well_conditioned(own: &VehicleState, sensed: &[Sensed], p: &Params) -> bool {
    let moderate = |v: f64| v.abs() <= 1e6;
    // Headings are not wrapped: the reference subtracts radians (an ulp of 1e15 is 0.1 rad),
    // the fast path takes sin_cos (exact argument reduction).
    if !(moderate(own.position.x) && moderate(own.position.y) && own.speed <= 1e3)
        || own.heading.abs() > 1e3
    {
        return false;
    }
    if own.speed < 1e-3 || !(1e-3..=1e3).contains(&p.d_sep) {
        return false;
    }
    let mut edges = Vec::new();
    for (k, s) in sensed.iter().enumerate() {
        let o = s.state();
        if !(moderate(o.position.x) && moderate(o.position.y) && o.speed <= 1e3)
            || o.heading.abs() > 1e3
        {
            return false;
        }
        if o.speed != 0.0 && !(1e-3..=1e3).contains(&(o.speed / own.speed)) {
            return false;
        }
        let d = (o.position - own.position).length();
        let ratio = d / s.d_sep();
        if !(1.0 + 1e-6..=1e6).contains(&ratio) || !(1e-3..=1e3).contains(&s.d_sep()) {
            return false;
        }
        for arc in heading_cone(own, &o, s.d_sep()).arcs() {
            edges.push((k, arc.lo));
            edges.push((k, arc.lo + arc.width));
        }
    }
    let near = |a: f64, b: f64| wrap_to_pi(a - b).abs() < 1e-6;
    if edges.iter().any(|&(_, e)| near(e, own.heading)) {
        return false;
    }
    for (i, &(ki, a)) in edges.iter().enumerate() {
        if edges[i + 1..].iter().any(|&(kj, b)| kj != ki && near(a, b)) {
            return false;
        }
    }
    true
}

const TOLERANCE: f64 = 1e-7;

fuzz_target!(|input: Input| {
    let p = params(&input);
    let Ok(mut controller) = Controller::new(p) else {
        assert!(p.validate().is_err(), "valid params refused: {p:?}");
        return;
    };
    let own = input.own.state();
    let u_desired = input.u_desired.value();
    let sensed: Vec<Sensed> = input
        .neighbours
        .iter()
        .take(48)
        .map(|n| {
            let s = Sensed::new(&n.state.state(), p.d_sep);
            match n.d_sep {
                Some(d) => s.with_d_sep(d.value()),
                None => s,
            }
        })
        .collect();
    let valid = own.validate().is_ok()
        && u_desired.is_finite()
        && sensed
            .iter()
            .all(|s| s.state().validate().is_ok() && s.d_sep() > 0.0 && finite_within(s.d_sep()));
    let decision = match controller.decide(&own, u_desired, &sensed) {
        Ok(d) => d,
        Err(e) => {
            assert!(!valid, "valid input refused: {e}");
            return;
        }
    };
    assert!(valid, "invalid input accepted: {decision:?}");
    let u_max = p.u_max;
    assert!(
        decision.u.is_finite() && decision.u.abs() <= u_max,
        "u = {} (u_max {u_max})",
        decision.u
    );
    assert!(decision.u_desired.is_finite(), "{decision:?}");
    let g = decision.gammas;
    assert!(
        g.gamma_plus.is_finite() && g.gamma_minus.is_finite(),
        "{g:?}"
    );

    // The own entry inside a shared list is skipped: the same bits.
    let slot = usize::from(input.shared_slot).min(sensed.len());
    let mut all = sensed.clone();
    all.insert(slot, Sensed::new(&own, p.d_sep));
    let shared = controller
        .decide(&own, u_desired, Sensing::shared(&all, slot))
        .expect("the same input, shared");
    assert_eq!(shared.u.to_bits(), decision.u.to_bits());
    assert_eq!(shared.gammas.gamma_plus.to_bits(), g.gamma_plus.to_bits());
    assert_eq!(shared.gammas.gamma_minus.to_bits(), g.gamma_minus.to_bits());
    assert_eq!(shared.gammas.situation, g.situation);

    // Fast path against the radian reference (the paper's law only: the live options have
    // no reference implementation).
    if p.live.is_paper() && well_conditioned(&own, &sensed, &p) {
        let r = gammas(&own, &sensed);
        let tie = matches!(r.situation, Situation::Conflict { .. })
            && (r.gamma_plus - r.gamma_minus).abs() < 1e-6;
        if !tie {
            assert_eq!(
                g.situation, r.situation,
                "fast {g:?} reference {r:?} input {input:?}"
            );
            if r.situation != Situation::Surrounded {
                assert!(
                    (g.gamma_plus - r.gamma_plus).abs() <= TOLERANCE
                        && (g.gamma_minus - r.gamma_minus).abs() <= TOLERANCE,
                    "fast {g:?} reference {r:?} input {input:?}"
                );
            }
        }
    }
});
