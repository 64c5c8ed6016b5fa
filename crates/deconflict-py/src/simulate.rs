//! `simulate`: a scenario (file or dict) flown by the simulator, as arrays.

use std::path::PathBuf;

use deconflict_sim::{Recording, RunSummary, Scenario};
use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::py_err;

/// Flies a scenario and returns its time series and metrics (see the Python docstring).
#[pyfunction]
#[pyo3(signature = (scenario, record_every = 1, threads = None))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    record_every: usize,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    if record_every == 0 {
        return Err(py_err("record_every = 0: must be at least 1"));
    }
    let methods = deconflict_eval::registry();
    let (scenario, source) = if let Ok(dict) = scenario.cast::<PyDict>() {
        let text = scenario_text(dict)?;
        let s = Scenario::parse(&text, "scenario", &methods).map_err(py_err)?;
        (s, "scenario".to_string())
    } else if let Ok(path) = scenario.extract::<PathBuf>() {
        let s = Scenario::load(&path, &methods).map_err(py_err)?;
        (s, path.display().to_string())
    } else {
        return Err(PyTypeError::new_err(format!(
            "scenario: expected a path to a scenario file or a dict of its contents, got {}",
            crate::controller::describe(scenario)
        )));
    };
    let pool = thread_pool(threads)?;
    let mut world = scenario
        .world()
        .map_err(|e| py_err(format!("{source}: {e}")))?;
    // As `deconflict run`: large ranged worlds re-sort for locality; outputs follow ids.
    world.keep_spatial_order(true);
    let name = scenario.name.clone();
    let (recording, metrics) = py
        .detach(|| {
            let mut rec = Recording::new(&world, record_every);
            pool.install(|| {
                world.run(|w| {
                    rec.observe(w);
                    Ok(())
                })
            })?;
            Ok((rec, RunSummary::of(&world, &name).to_json()))
        })
        .map_err(|e: deconflict_sim::SimError| py_err(format!("{source}: {e}")))?;
    let mut series = recording.vehicles;
    series.sort_by_key(|s| s.id);
    let m = recording.t.len();
    let n = series.len();
    let out = PyDict::new(py);
    out.set_item("name", &name)?;
    out.set_item("t", recording.t.into_pyarray(py))?;
    out.set_item(
        "id",
        series
            .iter()
            .map(|s| s.id)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    // (m, n): one row per recorded instant, one column per vehicle in id order.
    let floats = [
        ("x", columns(&series, m, |s| &s.x)),
        ("y", columns(&series, m, |s| &s.y)),
        ("heading", columns(&series, m, |s| &s.heading)),
        ("u", columns(&series, m, |s| &s.u)),
        ("u_desired", columns(&series, m, |s| &s.u_desired)),
        ("gamma_plus", columns(&series, m, |s| &s.gamma_plus)),
        ("gamma_minus", columns(&series, m, |s| &s.gamma_minus)),
    ];
    for (key, flat) in floats {
        out.set_item(key, flat.into_pyarray(py).reshape([m, n]).map_err(py_err)?)?;
    }
    let flags = [
        ("in_conflict", columns(&series, m, |s| &s.in_conflict)),
        (
            "follows_desired",
            columns(&series, m, |s| &s.follows_desired),
        ),
    ];
    for (key, flat) in flags {
        out.set_item(key, flat.into_pyarray(py).reshape([m, n]).map_err(py_err)?)?;
    }
    out.set_item("metrics_json", metrics)?;
    Ok(out)
}

/// One series of every vehicle as an (m, n) row-major matrix: row i is instant i, column j
/// vehicle j.
fn columns<T: Copy + Default>(
    series: &[deconflict_sim::VehicleSeries],
    m: usize,
    column: fn(&deconflict_sim::VehicleSeries) -> &Vec<T>,
) -> Vec<T> {
    let n = series.len();
    let mut flat = vec![T::default(); m * n];
    for (j, s) in series.iter().enumerate() {
        for (i, v) in column(s).iter().enumerate() {
            flat[i * n + j] = *v;
        }
    }
    flat
}

/// A scenario (or campaign) file's content as a dict, to edit and pass to `simulate`.
#[pyfunction]
pub fn read_scenario<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyAny>> {
    // The same size and line limits as every file the CLI reads (docs/reliability.md).
    let text = deconflict_sim::read_input(&path).map_err(|e| py_err(e.to_string()))?;
    let table: toml::Table = text
        .parse()
        .map_err(|e| py_err(format!("{}: {e}", path.display())))?;
    python_of(py, &toml::Value::Table(table))
}

fn python_of<'py>(py: Python<'py>, value: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => f.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(python_of(py, item)?)?;
            }
            list.into_any()
        }
        toml::Value::Table(table) => {
            let dict = PyDict::new(py);
            for (k, v) in table {
                dict.set_item(k, python_of(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

/// A dict's TOML text, as a scenario file would hold it (for tests and for `simulate`).
#[pyfunction]
pub fn scenario_from_dict(scenario: &Bound<'_, PyDict>) -> PyResult<String> {
    scenario_text(scenario)
}

fn scenario_text(dict: &Bound<'_, PyDict>) -> PyResult<String> {
    let table = table_of(dict, "scenario")?;
    toml::to_string(&table).map_err(|e| py_err(format!("scenario: {e}")))
}

fn table_of(dict: &Bound<'_, PyDict>, at: &str) -> PyResult<toml::Table> {
    let mut table = toml::Table::new();
    for (key, value) in dict.iter() {
        let key: String = key.extract().map_err(|_| {
            py_err(format!(
                "{at}: keys must be strings, got {}",
                key.repr().map_or_else(|_| "?".into(), |r| r.to_string())
            ))
        })?;
        let path = format!("{at}.{key}");
        let value = toml_of(&value, &path)?;
        table.insert(key, value);
    }
    Ok(table)
}

fn toml_of(value: &Bound<'_, PyAny>, at: &str) -> PyResult<toml::Value> {
    if value.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(value.extract()?));
    }
    if value.is_instance_of::<PyInt>() {
        let i: i64 = value
            .extract()
            .map_err(|_| py_err(format!("{at} = {value}: integer out of range")))?;
        return Ok(toml::Value::Integer(i));
    }
    if value.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(value.extract()?));
    }
    if value.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(value.extract()?));
    }
    if let Ok(dict) = value.cast::<PyDict>() {
        return Ok(toml::Value::Table(table_of(dict, at)?));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let items = value
            .try_iter()?
            .enumerate()
            .map(|(i, item)| toml_of(&item?, &format!("{at}[{i}]")))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(toml::Value::Array(items));
    }
    // NumPy scalars and other numbers: by their float or index value.
    if let Ok(i) = value
        .call_method0("__index__")
        .and_then(|i| i.extract::<i64>())
    {
        return Ok(toml::Value::Integer(i));
    }
    if let Ok(f) = value
        .call_method0("__float__")
        .and_then(|f| f.extract::<f64>())
    {
        return Ok(toml::Value::Float(f));
    }
    Err(py_err(format!(
        "{at}: {} has no place in a scenario (numbers, strings, booleans, lists and dicts do; leave a key out for its default)",
        crate::controller::describe(value)
    )))
}

pub(crate) fn thread_pool(threads: Option<usize>) -> PyResult<rayon::ThreadPool> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    match threads {
        Some(0) => return Err(py_err("threads = 0: must be at least 1")),
        Some(n) => builder = builder.num_threads(n),
        None => {}
    }
    builder
        .build()
        .map_err(|e| py_err(format!("cannot start the thread pool: {e}")))
}
