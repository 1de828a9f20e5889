//! `goma._goma`: the Python extension module, a thin layer over `goma-envs`.
//!
//! It runs episodes and whole evaluations of every domain through goma-envs' [`Domain`] seam
//! (so the same seed gives the same records as the `goma` CLI), releasing the GIL while they
//! run, and turns every error into an exception of one hierarchy rooted at `goma.GomaError`
//! (`errors`). The step-by-step classes of each domain are in `household` and `overcooked`,
//! the pictures (`goma.plot`, `goma.render_episode`) in `picture` (private modules).
//!
//! [`Domain`]: goma_envs::domain::Domain

// pyo3 extracts the arguments of Python-facing functions as owned values.
#![allow(clippy::needless_pass_by_value)]

mod convert;
mod errors;
mod household;
mod interrupt;
mod overcooked;
mod picture;
mod shared;
mod sweep;

use std::path::PathBuf;

use goma_envs::domain::{self, Domain};
use goma_envs::experiment::eval::{summary_json, Batch, EpisodeRecord};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use convert::{checked, from_json, run_and_seed, settings};
use errors::{guarded, GomaError, PyGomaError};

/// The goma version string.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// The names of the built-in scenarios of `domain` (recipes, or household scenarios).
#[pyfunction]
fn builtin_scenarios(domain: &str) -> PyResult<Vec<String>> {
    let d = domain::find(domain).map_err(PyGomaError::from)?;
    Ok(d.scenarios(None, None).map_err(PyGomaError::from)?.names())
}

/// Run one episode and return its record (a dict, as one line of `episodes.jsonl`); with
/// `log=True` the dict also holds `"log"`, the step log `goma ... run` prints (one dict a
/// step, the same keys in both domains: see `goma_envs::experiment::step_log`). Ctrl-C raises
/// `KeyboardInterrupt` within a tenth of a second; the episode cannot be stopped part-way, it
/// runs on to its end in the background and its record is dropped.
#[pyfunction]
#[pyo3(signature = (domain, method = "goma", *, scenario = None, path = None, run = 0, seed = 0, settings = None, log = false))]
#[allow(clippy::too_many_arguments)]
fn run_episode(
    py: Python<'_>,
    domain: &str,
    method: &str,
    scenario: Option<String>,
    path: Option<PathBuf>,
    run: i128,
    seed: i128,
    settings: Option<&Bound<'_, PyDict>>,
    log: bool,
) -> PyResult<Py<PyAny>> {
    guarded(|| {
        let (run, seed) = run_and_seed(run, seed)?;
        let d = domain::find(domain).map_err(PyGomaError::from)?;
        let s = self::settings(settings)?;
        let scenarios = d.scenarios(path.as_deref(), scenario.as_deref()).map_err(PyGomaError::from)?;
        let method = method.to_string();
        let out = interrupt::abandonable(py, move || scenarios.run_episode(0, &method, run, seed, &s))?
            .map_err(PyGomaError::from)?;
        let record = from_json(py, &record_json(&out.record))?;
        if log {
            let json = py.import("json")?;
            let steps: Vec<Py<PyAny>> =
                out.log.iter().map(|s| Ok(json.call_method1("loads", (s,))?.unbind())).collect::<PyResult<_>>()?;
            record.bind(py).set_item("log", steps)?;
        }
        Ok(record)
    })
}

/// A record as the JSON of one line of `episodes.jsonl`.
pub(crate) fn record_json(record: &EpisodeRecord) -> serde_json::Value {
    serde_json::to_value(record).unwrap_or_default()
}

/// Evaluate methods on a domain's scenarios (every domain when `domain` is None), as `goma
/// eval` does: returns `{"records": [...], "summary": {...}}`, the records of `episodes.jsonl`
/// and the document of `summary.json`. Ctrl-C stops it after the episodes in flight and raises
/// `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(signature = (domain = None, methods = None, *, runs = None, seed = 0, path = None, jobs = None, settings = None))]
#[allow(clippy::too_many_arguments)]
fn evaluate(
    py: Python<'_>,
    domain: Option<&str>,
    methods: Option<Vec<String>>,
    runs: Option<i128>,
    seed: i128,
    path: Option<PathBuf>,
    jobs: Option<i128>,
    settings: Option<&Bound<'_, PyDict>>,
) -> PyResult<Py<PyAny>> {
    guarded(|| {
        let runs = runs.map(|n| checked("runs", n, goma_envs::experiment::settings::runs)).transpose()?;
        let jobs = jobs.map(|n| checked("jobs", n, goma_envs::experiment::settings::jobs)).transpose()?;
        let seed = checked("seed", seed, goma_envs::experiment::settings::seed)?;
        let domains: Vec<&dyn Domain> = match domain {
            Some(d) => vec![domain::find(d).map_err(PyGomaError::from)?],
            None if path.is_some() => {
                return Err(errors::SettingsError::new_err("path: name the domain it holds scenarios of"));
            }
            None => domain::registry().to_vec(),
        };
        let s = self::settings(settings)?;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(jobs.unwrap_or(0))
            .build()
            .map_err(|e| GomaError::new_err(format!("cannot start worker threads: {e}")))?;
        let mut batches: Vec<Batch> = Vec::new();
        for d in domains {
            let names = methods.clone().unwrap_or_else(|| d.default_methods());
            let scenarios = d.scenarios(path.as_deref(), None).map_err(PyGomaError::from)?;
            let runs = runs.unwrap_or_else(|| d.default_runs());
            let stop = std::sync::atomic::AtomicBool::new(false);
            let control = goma_envs::experiment::eval::Control {
                stop: Some(&stop),
                ..goma_envs::experiment::eval::Control::NONE
            };
            let batch = interrupt::interruptible(py, &stop, || {
                pool.install(|| scenarios.evaluate(&names, runs, seed, &s, &control))
            })?;
            batches.push(batch.map_err(PyGomaError::from)?);
        }
        let records: Vec<EpisodeRecord> = batches.iter().flat_map(|b| b.records.iter().cloned()).collect();
        from_json(py, &serde_json::json!({ "records": records, "summary": summary_json(&batches) }))
    })
}

/// The native module.
#[pymodule]
fn _goma(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add_function(wrap_pyfunction!(builtin_scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(run_episode, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    errors::register(m)?;
    household::register(m)?;
    overcooked::register(m)?;
    picture::register(m)?;
    sweep::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("UTTERANCE_COST", goma_envs::experiment::eval::UTTERANCE_COST)?;
    Ok(())
}
