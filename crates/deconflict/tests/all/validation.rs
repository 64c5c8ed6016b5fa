//! Parameter and state validation: every bad value is an `Err` that names its field.

use deconflict::bounds::theorem2_min_separation;
use deconflict::{Controller, Error, ErrorKind, Params, Saturation, VehicleState};

const NON_FINITE: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

fn assert_field(result: Result<impl std::fmt::Debug, Error>, field: &str, what: &str) {
    let err = result.expect_err(what);
    assert_eq!(err.field, field, "{what}: {err}");
    assert_eq!(err.neighbour, None, "{what}");
    assert!(err.to_string().contains(field), "{what}: message {err}");
}

fn with_params(
    d_sep: f64,
    u_max: f64,
    epsilon: f64,
    saturation: Saturation,
) -> Result<Params, Error> {
    let direct = Params {
        d_sep,
        u_max,
        epsilon,
        saturation,
        ..Params::default()
    }
    .validated();
    // Params built field by field and validated, and Controller::new, say the same.
    let p = Params {
        d_sep,
        u_max,
        epsilon,
        saturation,
        live: deconflict::Live::PAPER,
    };
    // (Compared by field and kind: the rejected value may be NaN, which is not == itself.)
    let key = |e: Option<Error>| e.map(|e| (e.field, e.kind, e.neighbour));
    assert_eq!(key(direct.err()), key(p.validate().err()));
    assert_eq!(key(direct.err()), key(Controller::new(p).err()));
    direct
}

#[test]
fn default_params_are_the_papers_and_valid() {
    let p = Params::default();
    assert_eq!(
        (p.d_sep, p.u_max, p.epsilon, p.saturation),
        (2.0, 1.0, 0.1, Saturation::Symmetric)
    );
    assert!(p.validate().is_ok());
    assert_eq!(
        Saturation::PAPER_ASYMMETRIC,
        Saturation::Asymmetric {
            right_fraction: 0.5
        }
    );
}

#[test]
fn non_finite_params_are_rejected() {
    for bad in NON_FINITE {
        let s = Saturation::Symmetric;
        assert_field(with_params(bad, 1.0, 0.1, s), "d_sep", "d_sep non-finite");
        assert_field(with_params(2.0, bad, 0.1, s), "u_max", "u_max non-finite");
        assert_field(
            with_params(2.0, 1.0, bad, s),
            "epsilon",
            "epsilon non-finite",
        );
        let a = Saturation::Asymmetric {
            right_fraction: bad,
        };
        assert_field(
            with_params(2.0, 1.0, 0.1, a),
            "right_fraction",
            "fraction non-finite",
        );
        assert_eq!(
            with_params(bad, 1.0, 0.1, s).unwrap_err().kind,
            ErrorKind::NotFinite
        );
    }
}

#[test]
fn out_of_range_params_are_rejected() {
    let s = Saturation::Symmetric;
    for d in [0.0, -0.0, -1e-300, -2.0] {
        assert_field(with_params(d, 1.0, 0.1, s), "d_sep", "d_sep <= 0");
    }
    for u in [-1e-300, -1.0] {
        assert_field(with_params(2.0, u, 0.1, s), "u_max", "u_max < 0");
    }
    for e in [0.0, -0.0, -1e-300, -0.1] {
        assert_field(with_params(2.0, 1.0, e, s), "epsilon", "epsilon <= 0");
    }
    for f in [-1e-12, -0.5, 1.0 + 1e-12, 2.0] {
        let a = Saturation::Asymmetric { right_fraction: f };
        assert_field(
            with_params(2.0, 1.0, 0.1, a),
            "right_fraction",
            "fraction out of [0, 1]",
        );
        assert!(matches!(
            with_params(2.0, 1.0, 0.1, a).unwrap_err().kind,
            ErrorKind::OutOfRange(_)
        ));
    }
}

#[test]
fn boundary_params_are_accepted() {
    let s = Saturation::Symmetric;
    assert!(
        with_params(2.0, 0.0, 0.1, s).is_ok(),
        "u_max = 0 is allowed (Theorem 1)"
    );
    assert!(with_params(5e-324, 1.0, 5e-324, s).is_ok());
    for f in [0.0, 0.5, 1.0] {
        let a = Saturation::Asymmetric { right_fraction: f };
        assert!(with_params(2.0, 1.0, 0.1, a).is_ok(), "right_fraction {f}");
    }
}

#[test]
fn vehicle_state_is_validated() {
    for bad in NON_FINITE {
        assert_field(VehicleState::at(bad, 0.0).validate(), "x", "x");
        assert_field(VehicleState::at(0.0, bad).validate(), "y", "y");
        assert_field(
            VehicleState::at(0.0, 0.0).with_heading(bad).validate(),
            "heading",
            "heading",
        );
        assert_field(
            VehicleState::at(0.0, 0.0).with_speed(bad).validate(),
            "speed",
            "speed",
        );
    }
    assert_field(
        VehicleState::at(0.0, 0.0).with_speed(-1e-300).validate(),
        "speed",
        "speed < 0",
    );
    assert!(
        VehicleState::at(0.0, 0.0)
            .with_speed(0.0)
            .validate()
            .is_ok(),
        "v = 0: a static obstacle"
    );
    assert!(
        VehicleState::at(-1e30, 1e30)
            .with_heading(1e300)
            .with_speed(1e30)
            .validate()
            .is_ok(),
        "the working range, any finite heading"
    );
    // Beyond the working range (issue 11, defect 3): named errors, not wrong geometry.
    for (state, field) in [
        (VehicleState::at(1.5e30, 0.0), "x"),
        (VehicleState::at(0.0, -1e300), "y"),
        (VehicleState::at(0.0, 0.0).with_speed(1e305), "speed"),
        (VehicleState::at(0.0, 0.0).with_speed(7e214), "speed"),
    ] {
        assert_field(state.validate(), field, "beyond MAX_MAGNITUDE");
    }
    assert_field(
        with_params(1e31, 1.0, 0.1, Saturation::Symmetric),
        "d_sep",
        "d_sep beyond MAX_MAGNITUDE",
    );
    assert_field(
        with_params(2.0, f64::MAX, 0.1, Saturation::Symmetric),
        "u_max",
        "u_max beyond MAX_MAGNITUDE",
    );
}

/// eq. (28) and eq. (42): the saturation of u_d, and its flag.
#[test]
fn desired_control_saturation() {
    let sym = Params::default();
    assert_eq!(sym.desired_limits(), (-1.0, 1.0));
    assert_eq!(sym.saturate_desired(0.5).unwrap(), (0.5, false));
    assert_eq!(sym.saturate_desired(1.0).unwrap(), (1.0, false));
    assert_eq!(sym.saturate_desired(3.0).unwrap(), (1.0, true));
    assert_eq!(sym.saturate_desired(-3.0).unwrap(), (-1.0, true));
    let asym = Params {
        saturation: Saturation::PAPER_ASYMMETRIC,
        u_max: 2.0,
        ..sym
    };
    assert_eq!(
        asym.desired_limits(),
        (-1.0, 2.0),
        "eq. (42): −u_max/2 ≤ u_d ≤ u_max"
    );
    assert_eq!(asym.saturate_desired(-1.5).unwrap(), (-1.0, true));
    assert_eq!(asym.saturate_desired(1.5).unwrap(), (1.5, false));
    for bad in NON_FINITE {
        assert_field(sym.saturate_desired(bad), "u_desired", "u_desired");
    }
}

#[test]
fn theorem2_inputs_are_validated() {
    for bad in NON_FINITE {
        assert_field(theorem2_min_separation(bad, 1.0, 2.0), "speed", "speed");
        assert_field(theorem2_min_separation(1.0, bad, 2.0), "u_max", "u_max");
        assert_field(theorem2_min_separation(1.0, 1.0, bad), "d_sep", "d_sep");
    }
    assert_field(
        theorem2_min_separation(-1.0, 1.0, 2.0),
        "speed",
        "speed < 0",
    );
    assert_field(theorem2_min_separation(1.0, 0.0, 2.0), "u_max", "u_max = 0");
    assert_field(theorem2_min_separation(1.0, 1.0, 0.0), "d_sep", "d_sep = 0");
}
