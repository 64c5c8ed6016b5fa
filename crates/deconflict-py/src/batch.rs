//! One call per traffic picture: `decide_all` and `bands` on an (n, 4) array.

use std::time::Instant;

use deconflict::{Params, VehicleState};
use deconflict_sim::{decide_snapshot, snapshot_bands, SnapshotRow};
use numpy::{
    IntoPyArray, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::params::PyParams;
use crate::py_err;

/// The rows of an (n, 4) float64 array as states (the Python layer checked dtype and shape;
/// finiteness is the law's to check, by vehicle index).
fn states_of(states: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<VehicleState>> {
    let shape = states.shape();
    if shape[1] != 4 {
        return Err(py_err(format!(
            "states: expected an (n, 4) array of x, y, heading, speed; got shape ({}, {})",
            shape[0], shape[1]
        )));
    }
    Ok(states
        .as_array()
        .rows()
        .into_iter()
        .map(|r| {
            VehicleState::at(r[0], r[1])
                .with_heading(r[2])
                .with_speed(r[3])
        })
        .collect())
}

fn params_of(params: Option<PyParams>) -> Params {
    params.map_or_else(Params::default, |p| p.inner)
}

/// Every vehicle's decision with all-to-all sensing (or within `sensing_range`), as
/// `deconflict bands` computes it; a dict of (n,) arrays. See the Python docstring.
#[pyfunction]
#[pyo3(signature = (states, u_desired, params = None, sensing_range = None))]
pub fn decide_all<'py>(
    py: Python<'py>,
    states: PyReadonlyArray2<'py, f64>,
    u_desired: PyReadonlyArray1<'py, f64>,
    params: Option<PyParams>,
    sensing_range: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let states = states_of(&states)?;
    let u_desired = u_desired.as_array().to_vec();
    let params = params_of(params);
    let decisions = py
        .detach(|| decide_snapshot(&states, &u_desired, params, sensing_range))
        .map_err(py_err)?;
    let out = PyDict::new(py);
    let column = |f: fn(&deconflict::Decision) -> f64| decisions.iter().map(f).collect::<Vec<_>>();
    let flag = |f: fn(&deconflict::Decision) -> bool| decisions.iter().map(f).collect::<Vec<_>>();
    out.set_item("u", column(|d| d.u).into_pyarray(py))?;
    out.set_item("u_desired", column(|d| d.u_desired).into_pyarray(py))?;
    out.set_item(
        "gamma_plus",
        column(|d| d.gammas.gamma_plus).into_pyarray(py),
    )?;
    out.set_item(
        "gamma_minus",
        column(|d| d.gammas.gamma_minus).into_pyarray(py),
    )?;
    out.set_item("in_conflict", flag(|d| d.in_conflict()).into_pyarray(py))?;
    out.set_item(
        "follows_desired",
        flag(|d| d.follows_desired()).into_pyarray(py),
    )?;
    Ok(out)
}

/// Each vehicle's conflicting headings after union, as `deconflict bands` prints them: a list
/// of (m_i, 2) arrays of absolute (lo, hi), rad.
#[pyfunction]
#[pyo3(signature = (states, params = None, sensing_range = None))]
pub fn bands<'py>(
    py: Python<'py>,
    states: PyReadonlyArray2<'py, f64>,
    params: Option<PyParams>,
    sensing_range: Option<f64>,
) -> PyResult<Vec<Bound<'py, PyArray2<f64>>>> {
    let rows: Vec<SnapshotRow> = states_of(&states)?
        .into_iter()
        .enumerate()
        .map(|(i, state)| SnapshotRow {
            id: i as u32,
            state,
            u_desired: None,
        })
        .collect();
    let params = params_of(params);
    let result = py
        .detach(|| snapshot_bands(&rows, params, sensing_range))
        .map_err(py_err)?;
    result
        .into_iter()
        .map(|v| {
            let flat: Vec<f64> = v.bands.iter().flat_map(|&(lo, hi)| [lo, hi]).collect();
            let n = v.bands.len();
            flat.into_pyarray(py)
                .reshape([n, 2])
                .map_err(|e| py_err(format!("bands of vehicle {}: {e}", v.id)))
        })
        .collect()
}

/// Seconds per `decide_snapshot` call from Rust on the same arrays `decide_all` gets, the
/// best of `repeats` (not part of the public API: the yardstick of the binding's overhead).
#[pyfunction]
#[pyo3(signature = (states, u_desired, repeats, params = None, sensing_range = None))]
pub fn bench_decide_all<'py>(
    py: Python<'py>,
    states: PyReadonlyArray2<'py, f64>,
    u_desired: PyReadonlyArray1<'py, f64>,
    repeats: usize,
    params: Option<PyParams>,
    sensing_range: Option<f64>,
) -> PyResult<f64> {
    let states = states_of(&states)?;
    let u_desired = u_desired.as_array().to_vec();
    let params = params_of(params);
    py.detach(|| {
        let mut best = f64::INFINITY;
        for _ in 0..repeats.max(1) {
            let started = Instant::now();
            let d = decide_snapshot(&states, &u_desired, params, sensing_range)?;
            std::hint::black_box(d);
            best = best.min(started.elapsed().as_secs_f64());
        }
        Ok(best)
    })
    .map_err(|e: deconflict_sim::SimError| py_err(e))
}
