//! `deconflict.Controller` and `deconflict.Decision`: one vehicle's control call.

use std::time::Instant;

use deconflict::angle::wrap_to_tau;
use deconflict::{Controller, Decision, Piece, Sensed, UnitedArc, VehicleState};
use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::params::PyParams;
use crate::py_err;

/// One vehicle's collision-avoidance controller (the paper's law, or the extension when
/// `params.live` is set). Reuses its buffers from call to call.
///
/// Args:
///     params: `Params` (default: the paper's values).
#[pyclass(module = "deconflict", name = "Controller")]
pub struct PyController {
    inner: Controller,
    sensed: Vec<Sensed>,
}

#[pymethods]
impl PyController {
    #[new]
    #[pyo3(signature = (params = None))]
    fn new(params: Option<PyParams>) -> PyResult<Self> {
        let params = params.map_or_else(deconflict::Params::default, |p| p.inner);
        Ok(PyController {
            inner: Controller::new(params).map_err(py_err)?,
            sensed: Vec::new(),
        })
    }

    /// The parameters.
    #[getter]
    fn params(&self) -> PyParams {
        PyParams {
            inner: *self.inner.params(),
        }
    }

    /// The turn rate to fly now, from the own state, the desired turn rate and the sensed
    /// vehicles (Sec. IV: collision cones, their union, the gammas of eqs. (25)-(26), F of
    /// eq. (27) with u_d saturated by eq. (28) or (42)).
    ///
    /// Args:
    ///     own: (x, y, heading, speed) of this vehicle: length units, rad (counter-clockwise
    ///         from +x), length units / s.
    ///     u_desired: the desired turn rate u_d, rad/s (saturated before use).
    ///     others: the sensed vehicles, a (k, 4) array or a list of (x, y, heading, speed);
    ///         a fifth column gives a pair's own separation (default params.d_sep).
    ///
    /// Returns:
    ///     Decision.
    ///
    /// Raises:
    ///     DeconflictError: a non-finite value or negative speed, naming the field (and
    ///         `others[i]` for a sensed vehicle).
    #[pyo3(signature = (own, u_desired, others = None))]
    fn decide(
        &mut self,
        own: &Bound<'_, PyAny>,
        u_desired: f64,
        others: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyDecision> {
        let own = own_state(own)?;
        let d_sep = self.inner.params().d_sep;
        self.sensed.clear();
        if let Some(others) = others {
            read_others(others, d_sep, &mut self.sensed)?;
        }
        let decision = self
            .inner
            .decide(&own, u_desired, self.sensed.as_slice())
            .map_err(decide_err)?;
        Ok(PyDecision {
            decision,
            heading: own.heading,
            united: self.inner.united(),
        })
    }

    fn __repr__(&self) -> String {
        format!("Controller({})", self.params().__repr__())
    }
}

/// A control decision.
#[pyclass(module = "deconflict", name = "Decision", frozen)]
pub struct PyDecision {
    decision: Decision,
    /// The own heading of the call, rad.
    heading: f64,
    /// The united cones, offsets from `heading`.
    united: Vec<UnitedArc>,
}

#[pymethods]
impl PyDecision {
    /// The turn rate to fly, rad/s.
    #[getter]
    fn u(&self) -> f64 {
        self.decision.u
    }

    /// The desired turn rate after saturation (eq. (28) or (42)), rad/s.
    #[getter]
    fn u_desired(&self) -> f64 {
        self.decision.u_desired
    }

    /// Whether the saturation changed u_d.
    #[getter]
    fn desired_limited(&self) -> bool {
        self.decision.desired_limited
    }

    /// gamma+, eq. (25), rad: how far the heading may turn right (clockwise) before it
    /// meets a cone; <= 0 in conflict.
    #[getter]
    fn gamma_plus(&self) -> f64 {
        self.decision.gammas.gamma_plus
    }

    /// gamma-, eq. (26), rad: the same to the left.
    #[getter]
    fn gamma_minus(&self) -> f64 {
        self.decision.gammas.gamma_minus
    }

    /// The heading is inside a united cone (a conflict, Definition 2).
    #[getter]
    fn in_conflict(&self) -> bool {
        self.decision.in_conflict()
    }

    /// u equals the saturated u_d.
    #[getter]
    fn follows_desired(&self) -> bool {
        self.decision.follows_desired()
    }

    /// The piece of F (eq. (27)) that fired: "desired", "right_band", "full_left",
    /// "left_band", "full_right" or "corner".
    #[getter]
    fn piece(&self) -> &'static str {
        piece_name(self.decision.piece)
    }

    /// Sensed vehicles already closer than their separation.
    #[getter]
    fn separation_violations(&self) -> usize {
        self.decision.separation_violations
    }

    /// The conflicting headings after union, as absolute (lo, hi) pairs, rad: lo in
    /// [0, 2 pi), hi = lo + width (may pass 2 pi), sorted by lo.
    #[getter]
    fn bands(&self) -> Vec<(f64, f64)> {
        deconflict_sim::absolute_bands(self.heading, &self.united)
    }

    /// For each band, the indices in `others` of the sensed vehicles whose cones give its
    /// clockwise (lo) and counter-clockwise (hi) edge.
    #[getter]
    fn band_sources(&self) -> Vec<(usize, usize)> {
        // In the order of `bands`: by absolute clockwise edge (the arcs are disjoint).
        let mut united = self.united.clone();
        united.sort_by(|a, b| {
            wrap_to_tau(self.heading + a.start).total_cmp(&wrap_to_tau(self.heading + b.start))
        });
        united
            .iter()
            .map(|a| (a.start_source, a.end_source))
            .collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "Decision(u={:?}, gamma_plus={:?}, gamma_minus={:?}, in_conflict={}, piece={:?})",
            self.decision.u,
            self.decision.gammas.gamma_plus,
            self.decision.gammas.gamma_minus,
            if self.in_conflict() { "True" } else { "False" },
            self.piece()
        )
    }
}

/// The Python name of a piece of F.
pub(crate) fn piece_name(piece: Piece) -> &'static str {
    match piece {
        Piece::Desired => "desired",
        Piece::RightBand => "right_band",
        Piece::FullLeft => "full_left",
        Piece::LeftBand => "left_band",
        Piece::FullRight => "full_right",
        Piece::Corner => "corner",
    }
}

/// A law error with a sensed vehicle named as the Python caller indexed it.
fn decide_err(e: deconflict::Error) -> PyErr {
    match e.neighbour {
        Some(i) => py_err(format!(
            "others[{i}]: {}",
            deconflict::Error {
                neighbour: None,
                ..e
            }
        )),
        None => py_err(e),
    }
}

fn own_state(own: &Bound<'_, PyAny>) -> PyResult<VehicleState> {
    let [x, y, heading, speed] = own
        .extract::<(f64, f64, f64, f64)>()
        .map(|(x, y, h, v)| [x, y, h, v])
        .or_else(|_| own.extract::<[f64; 4]>())
        .map_err(|_| {
            py_err(format!(
                "own: expected (x, y, heading, speed), got {}",
                describe(own)
            ))
        })?;
    Ok(VehicleState::at(x, y)
        .with_heading(heading)
        .with_speed(speed))
}

/// Appends the sensed vehicles of a (k, 4 or 5) array or a sequence of 4- or 5-sequences.
fn read_others(others: &Bound<'_, PyAny>, d_sep: f64, out: &mut Vec<Sensed>) -> PyResult<()> {
    let push = |out: &mut Vec<Sensed>, row: &[f64]| {
        let state = VehicleState::at(row[0], row[1])
            .with_heading(row[2])
            .with_speed(row[3]);
        out.push(Sensed::new(&state, row.get(4).copied().unwrap_or(d_sep)));
    };
    if let Ok(array) = others.extract::<PyReadonlyArray2<'_, f64>>() {
        let shape = array.shape();
        if shape[1] != 4 && shape[1] != 5 && shape[0] > 0 {
            return Err(py_err(format!(
                "others: expected a (k, 4) or (k, 5) array, got shape ({}, {})",
                shape[0], shape[1]
            )));
        }
        let view = array.as_array();
        let mut row = [0.0; 5];
        for r in view.rows() {
            for (slot, v) in row.iter_mut().zip(r.iter()) {
                *slot = *v;
            }
            push(out, &row[..r.len()]);
        }
        return Ok(());
    }
    let not_rows = || {
        py_err(format!(
            "others: expected a (k, 4) array or a list of (x, y, heading, speed), got {}",
            describe(others)
        ))
    };
    if others.is_instance_of::<pyo3::types::PyString>() {
        return Err(not_rows());
    }
    let items = others.try_iter().map_err(|_| not_rows())?;
    for (i, item) in items.enumerate() {
        let item = item?;
        // Tuples of floats are the common case: extracted without an intermediate vector.
        if let Ok((x, y, h, v)) = item.extract::<(f64, f64, f64, f64)>() {
            push(out, &[x, y, h, v]);
            continue;
        }
        let row: Vec<f64> = item.extract().map_err(|_| {
            py_err(format!(
                "others[{i}]: expected (x, y, heading, speed[, d_sep]), got {}",
                describe(&item)
            ))
        })?;
        if row.len() != 4 && row.len() != 5 {
            return Err(py_err(format!(
                "others[{i}]: expected (x, y, heading, speed[, d_sep]), got {} values",
                row.len()
            )));
        }
        push(out, &row);
    }
    Ok(())
}

/// The Python type (and shape, for arrays) of a value, for messages.
pub(crate) fn describe(value: &Bound<'_, PyAny>) -> String {
    let type_name = value
        .get_type()
        .name()
        .map_or_else(|_| "?".to_string(), |n| n.to_string());
    match value.getattr("shape") {
        Ok(shape) => format!("{type_name} of shape {shape}"),
        Err(_) => type_name,
    }
}

/// Seconds per `Controller::decide` call from Rust on the same inputs `Controller.decide`
/// gets from Python, over `repeats` calls: the yardstick of the per-call overhead (not part
/// of the public API).
#[pyfunction]
#[pyo3(signature = (own, u_desired, others, repeats, params = None))]
pub fn bench_decide(
    own: &Bound<'_, PyAny>,
    u_desired: f64,
    others: &Bound<'_, PyAny>,
    repeats: usize,
    params: Option<PyParams>,
) -> PyResult<f64> {
    let params = params.map_or_else(deconflict::Params::default, |p| p.inner);
    let mut controller = Controller::new(params).map_err(py_err)?;
    let own = own_state(own)?;
    let mut sensed = Vec::new();
    read_others(others, params.d_sep, &mut sensed)?;
    let started = Instant::now();
    for _ in 0..repeats {
        let d = controller
            .decide(
                std::hint::black_box(&own),
                u_desired,
                std::hint::black_box(sensed.as_slice()),
            )
            .map_err(decide_err)?;
        std::hint::black_box(d);
    }
    Ok(started.elapsed().as_secs_f64() / repeats.max(1) as f64)
}
