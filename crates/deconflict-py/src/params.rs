//! `deconflict.Params` and `deconflict.Live`: the law's parameters, validated on construction.

use deconflict::{Exit, Live, Params, Saturation};
use pyo3::prelude::*;

use crate::py_err;

/// Parameters of the avoidance law (the paper's Sec. V values are the defaults).
///
/// Args:
///     d_sep: minimum allowed distance between centres (Definition 1), length units; > 0.
///     u_max: turn-rate limit of eq. (2), rad/s; >= 0.
///     epsilon: width of the transition band of the control function F, eq. (27), rad; > 0.
///     saturation: "symmetric" (eq. (28): -u_max <= u_d <= u_max) or "asymmetric"
///         (eq. (42): -right_fraction * u_max <= u_d <= u_max).
///     right_fraction: the ratio of eq. (42), in [0, 1]; only with saturation="asymmetric"
///         (default there: the paper's 1/2).
///     live: the dense-traffic extension's options (`Live`), or None for the paper's law.
///
/// Raises:
///     DeconflictError: a value out of range, naming the field and the value.
#[pyclass(module = "deconflict", name = "Params", frozen, eq, from_py_object)]
#[derive(Clone, Copy, PartialEq)]
pub struct PyParams {
    pub inner: Params,
}

#[pymethods]
impl PyParams {
    #[new]
    #[pyo3(signature = (d_sep = 2.0, u_max = 1.0, epsilon = 0.1, saturation = "symmetric", right_fraction = None, live = None))]
    fn new(
        d_sep: f64,
        u_max: f64,
        epsilon: f64,
        saturation: &str,
        right_fraction: Option<f64>,
        live: Option<PyLive>,
    ) -> PyResult<Self> {
        let saturation = match (saturation, right_fraction) {
            ("symmetric", None) => Saturation::Symmetric,
            ("symmetric", Some(r)) => {
                return Err(py_err(format!(
                    "right_fraction = {r} applies to saturation = \"asymmetric\" only"
                )))
            }
            ("asymmetric", r) => Saturation::Asymmetric {
                right_fraction: r.unwrap_or(0.5),
            },
            (other, _) => {
                return Err(py_err(format!(
                    "saturation = {other:?}: expected \"symmetric\" (eq. (28)) or \"asymmetric\" (eq. (42))"
                )))
            }
        };
        let inner = Params {
            d_sep,
            u_max,
            epsilon,
            saturation,
            live: live.map_or(Live::PAPER, |l| l.inner),
        }
        .validated()
        .map_err(py_err)?;
        Ok(PyParams { inner })
    }

    /// The same parameters with the `deconflict-live` extension's recommended options for
    /// their u_max and epsilon (`Live.recommended`).
    fn deconflict_live(&self) -> Self {
        PyParams {
            inner: self.inner.deconflict_live(),
        }
    }

    /// d_sep, length units.
    #[getter]
    fn d_sep(&self) -> f64 {
        self.inner.d_sep
    }

    /// u_max, rad/s.
    #[getter]
    fn u_max(&self) -> f64 {
        self.inner.u_max
    }

    /// epsilon, rad.
    #[getter]
    fn epsilon(&self) -> f64 {
        self.inner.epsilon
    }

    /// "symmetric" (eq. (28)) or "asymmetric" (eq. (42)).
    #[getter]
    fn saturation(&self) -> &'static str {
        match self.inner.saturation {
            Saturation::Asymmetric { .. } => "asymmetric",
            _ => "symmetric",
        }
    }

    /// The ratio of eq. (42), or None for the symmetric saturation.
    #[getter]
    fn right_fraction(&self) -> Option<f64> {
        match self.inner.saturation {
            Saturation::Asymmetric { right_fraction } => Some(right_fraction),
            _ => None,
        }
    }

    /// The extension's options, or None for the paper's law.
    #[getter]
    fn live(&self) -> Option<PyLive> {
        (!self.inner.live.is_paper()).then_some(PyLive {
            inner: self.inner.live,
        })
    }

    pub fn __repr__(&self) -> String {
        let mut text = format!(
            "Params(d_sep={:?}, u_max={:?}, epsilon={:?}, saturation={:?}",
            self.inner.d_sep,
            self.inner.u_max,
            self.inner.epsilon,
            self.saturation()
        );
        if let Some(r) = self.right_fraction() {
            text.push_str(&format!(", right_fraction={r:?}"));
        }
        if let Some(live) = self.live() {
            text.push_str(&format!(", live={}", live.__repr__()));
        }
        text.push(')');
        text
    }
}

/// Options of the dense-traffic extension `deconflict-live` (docs/beyond-the-paper.md).
/// `Live()` with no arguments is the paper's law.
///
/// Args:
///     horizon: look-ahead tau of Definition 2, s (> 0), or None for the paper's infinite
///         horizon.
///     near_field: keep the full cone of neighbours within turning reach when a horizon is set.
///     exit: how a vehicle in conflict leaves its cone: "nearest" (the paper's),
///         "shared-sense" or "pair-sense".
///     bias: the tie bias of "shared-sense" and "pair-sense", rad, in [0, pi) (default 0.5);
///         not allowed with "nearest".
///     widening: the margin delta added to every cone on both sides, rad, in [0, pi).
#[pyclass(module = "deconflict", name = "Live", frozen, eq, from_py_object)]
#[derive(Clone, Copy, PartialEq)]
pub struct PyLive {
    pub inner: Live,
}

#[pymethods]
impl PyLive {
    #[new]
    #[pyo3(signature = (horizon = None, near_field = false, exit = "nearest", bias = None, widening = 0.0))]
    fn new(
        horizon: Option<f64>,
        near_field: bool,
        exit: &str,
        bias: Option<f64>,
        widening: f64,
    ) -> PyResult<Self> {
        let exit = match (exit, bias) {
            ("nearest", None) => Exit::Nearest,
            ("nearest", Some(b)) => {
                return Err(py_err(format!(
                    "bias = {b} applies to exit = \"shared-sense\" or \"pair-sense\" only"
                )))
            }
            ("shared-sense", b) => Exit::SharedSense {
                bias: b.unwrap_or(0.5),
            },
            ("pair-sense", b) => Exit::PairSense {
                bias: b.unwrap_or(0.5),
            },
            (other, _) => {
                return Err(py_err(format!(
                    "exit = {other:?}: expected \"nearest\", \"shared-sense\" or \"pair-sense\""
                )))
            }
        };
        let inner = Live {
            horizon,
            near_field,
            exit,
            widening,
        };
        inner.validate().map_err(py_err)?;
        Ok(PyLive { inner })
    }

    /// The `deconflict-live` method's options for a turn-rate limit `u_max` (rad/s) and band
    /// width `epsilon` (rad): horizon 2 pi / u_max, shared sense with bias 1/2 rad, widening
    /// epsilon.
    #[staticmethod]
    fn recommended(u_max: f64, epsilon: f64) -> PyResult<Self> {
        let inner = Live::recommended(u_max, epsilon);
        inner.validate().map_err(py_err)?;
        Ok(PyLive { inner })
    }

    /// Look-ahead, s, or None (infinite).
    #[getter]
    fn horizon(&self) -> Option<f64> {
        self.inner.horizon
    }

    /// Whether the near field keeps full cones.
    #[getter]
    fn near_field(&self) -> bool {
        self.inner.near_field
    }

    /// "nearest", "shared-sense" or "pair-sense".
    #[getter]
    fn exit(&self) -> &'static str {
        self.inner.exit.name()
    }

    /// The exit's tie bias, rad, or None for "nearest".
    #[getter]
    fn bias(&self) -> Option<f64> {
        self.inner.exit.bias()
    }

    /// The margin delta, rad.
    #[getter]
    fn widening(&self) -> f64 {
        self.inner.widening
    }

    pub fn __repr__(&self) -> String {
        let mut text = format!(
            "Live(horizon={}, near_field={}, exit={:?}",
            self.inner
                .horizon
                .map_or_else(|| "None".to_string(), |h| format!("{h:?}")),
            if self.inner.near_field {
                "True"
            } else {
                "False"
            },
            self.exit()
        );
        if let Some(b) = self.bias() {
            text.push_str(&format!(", bias={b:?}"));
        }
        text.push_str(&format!(", widening={:?})", self.inner.widening));
        text
    }
}
