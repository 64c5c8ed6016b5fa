//! The Python package `deconflict` (pyo3 + maturin, abi3): the law of Lalish, Morgansen and
//! Tsukamaki (ACC 2008), the simulator and the comparison campaigns, from NumPy and pandas.
//!
//! This crate is the native module `deconflict._native`; the package's Python layer
//! (`python/deconflict/__init__.py`) checks array shapes and dtypes, converts to pandas and
//! re-exports the classes defined here. Every error of the Rust crates becomes a
//! [`DeconflictError`] (a `ValueError`) carrying the message the `deconflict` command prints.

use pyo3::prelude::*;

mod batch;
mod campaign;
mod controller;
mod params;
mod simulate;

pyo3::create_exception!(
    deconflict,
    DeconflictError,
    pyo3::exceptions::PyValueError,
    "A rejected input or a failed run: the message names the field, value or file, as the \
     `deconflict` command prints it."
);

/// A Rust error as a Python exception with the command's one-line message.
pub(crate) fn py_err(message: impl std::fmt::Display) -> PyErr {
    DeconflictError::new_err(deconflict_sim::one_line(&message.to_string()))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("DeconflictError", m.py().get_type::<DeconflictError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<params::PyParams>()?;
    m.add_class::<params::PyLive>()?;
    m.add_class::<controller::PyController>()?;
    m.add_class::<controller::PyDecision>()?;
    m.add_function(wrap_pyfunction!(batch::decide_all, m)?)?;
    m.add_function(wrap_pyfunction!(batch::bands, m)?)?;
    m.add_function(wrap_pyfunction!(batch::bench_decide_all, m)?)?;
    m.add_function(wrap_pyfunction!(controller::bench_decide, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::scenario_from_dict, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::read_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(campaign::compare, m)?)?;
    m.add_function(wrap_pyfunction!(campaign::methods, m)?)?;
    Ok(())
}
