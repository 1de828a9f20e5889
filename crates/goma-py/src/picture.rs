//! Pictures: the functions behind `goma.plot` and `goma.render_episode`, each one call of
//! goma-envs' picture code (the same as `goma plot` and `goma render`).

use std::path::PathBuf;

use goma_envs::domain;
use goma_envs::picture::fig3;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{from_json, run_and_seed, settings, to_json};
use crate::errors::{guarded, PyGomaError};
use crate::record_json;

/// Draw the figure of a results folder (`summary.json` or `grid.json` inside) into `path`
/// (`.svg` or `.png`); returns the file written.
#[pyfunction]
fn plot_dir(py: Python<'_>, dir: PathBuf, path: PathBuf) -> PyResult<PathBuf> {
    guarded(|| Ok(py.detach(|| fig3::plot_dir(&dir, Some(&path))).map_err(PyGomaError::from)?))
}

/// Draw the figure of a `summary.json` or `grid.json` document (a dict) into `path`.
#[pyfunction]
fn plot_summary(py: Python<'_>, summary: &Bound<'_, PyAny>, path: PathBuf) -> PyResult<()> {
    guarded(|| {
        let doc = to_json(summary)?;
        Ok(py.detach(|| fig3::plot_summary(&doc, &path)).map_err(PyGomaError::from)?)
    })
}

/// Play one episode as `run_episode` does, with each of `methods`, and draw them side by side
/// into `out` (the format from its extension); returns `{"path": ..., "frames": ...,
/// "records": [{...}, ...]}`.
#[pyfunction]
#[pyo3(signature = (domain, methods, *, out, scenario = None, path = None, run = 0, seed = 0, settings = None))]
#[allow(clippy::too_many_arguments)]
fn render_episode(
    py: Python<'_>,
    domain: &str,
    methods: Vec<String>,
    out: PathBuf,
    scenario: Option<String>,
    path: Option<PathBuf>,
    run: i128,
    seed: i128,
    settings: Option<&Bound<'_, PyDict>>,
) -> PyResult<Py<PyAny>> {
    guarded(|| {
        let (run, seed) = run_and_seed(run, seed)?;
        let d = domain::find(domain).map_err(PyGomaError::from)?;
        let s = self::settings(settings)?;
        let scenarios = d.scenarios(path.as_deref(), scenario.as_deref()).map_err(PyGomaError::from)?;
        let drawn =
            py.detach(|| scenarios.render_episode(0, &methods, run, seed, &s, &out)).map_err(PyGomaError::from)?;
        let records: Vec<serde_json::Value> = drawn.records.iter().map(record_json).collect();
        let doc = serde_json::json!({ "frames": drawn.frames, "records": records });
        let result = from_json(py, &doc)?;
        result.bind(py).set_item("path", drawn.path)?;
        Ok(result)
    })
}

/// Add the picture functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(plot_dir, m)?)?;
    m.add_function(wrap_pyfunction!(plot_summary, m)?)?;
    m.add_function(wrap_pyfunction!(render_episode, m)?)?;
    Ok(())
}
