//! `compare`: a comparison campaign run (sharded, resumable) as `deconflict compare` runs it.

use std::path::PathBuf;

use deconflict_eval::{run_campaign, write_summary, Campaign, Shard, RESULTS_FILE, SUMMARY_FILE};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::py_err;
use crate::simulate::thread_pool;

/// Runs (or resumes) a campaign into `out`: results.csv, summary.md and the timing files,
/// byte-identical to `deconflict compare` (which also draws the figures). Returns a dict of
/// counts and paths (see the Python docstring).
#[pyfunction]
#[pyo3(signature = (campaign = None, *, out, preset = None, shard = None, threads = None))]
pub fn compare<'py>(
    py: Python<'py>,
    campaign: Option<PathBuf>,
    out: PathBuf,
    preset: Option<String>,
    shard: Option<String>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let campaign = match (&campaign, &preset) {
        (Some(path), None) => Campaign::load(path).map_err(py_err)?,
        (None, Some(name)) => Campaign::preset(name).map_err(py_err)?,
        (Some(_), Some(_)) => return Err(py_err("give a campaign file or a preset, not both")),
        (None, None) => {
            return Err(py_err(
                "give a campaign file or a preset (\"smoke\" or \"full\")",
            ))
        }
    };
    let shard = shard
        .map(|s| {
            s.parse::<Shard>()
                .map_err(|e| py_err(format!("shard = {s:?}: {e}")))
        })
        .transpose()?;
    let pool = thread_pool(threads)?;
    let (outcome, present, expected) = py
        .detach(|| {
            let outcome = pool.install(|| run_campaign(&campaign, &out, shard, &|_| {}))?;
            let summary = write_summary(&campaign, &outcome.rows, &out)?;
            Ok((outcome, summary.present_runs, summary.expected_runs))
        })
        .map_err(|e: deconflict_sim::SimError| py_err(e))?;
    let result = PyDict::new(py);
    result.set_item("campaign", &campaign.name)?;
    result.set_item("planned", outcome.planned)?;
    result.set_item("skipped", outcome.skipped)?;
    result.set_item("ran", outcome.ran)?;
    result.set_item("present_runs", present)?;
    result.set_item("expected_runs", expected)?;
    result.set_item("results", out.join(RESULTS_FILE))?;
    result.set_item("summary", out.join(SUMMARY_FILE))?;
    Ok(result)
}

/// The names of every avoidance method a scenario's `policy` key or a campaign can use.
#[pyfunction]
pub fn methods() -> Vec<&'static str> {
    deconflict_eval::registry().names().collect()
}
