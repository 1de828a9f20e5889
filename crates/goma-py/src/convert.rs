//! Conversions between Python values and goma's: settings from keyword dicts, JSON documents
//! into Python objects.

use goma_envs::experiment::settings::{SettingValue, Settings};
use goma_envs::SettingsError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};

use crate::errors::{GomaError, PyGomaError};

/// What a world's `__reduce__` returns: its class, the constructor's `(scenario, path)`, and
/// the actions of its steps (the state `__setstate__` replays).
pub type Reduced<'py> = (Bound<'py, pyo3::types::PyType>, Source, Vec<Vec<i64>>);

/// Where a world came from: the constructor's `(scenario, path)`.
pub type Source = (Option<String>, Option<std::path::PathBuf>);

/// A world as it pickles: its source and the actions of its steps since the start, as given;
/// unpickling re-creates it from the source and replays them (the dynamics are deterministic).
#[derive(Debug, Clone)]
pub struct Replayed {
    source: Source,
    history: Vec<Vec<i64>>,
}

impl Replayed {
    /// A world from `source`, at its start.
    pub fn new(source: Source) -> Self {
        Self { source, history: Vec::new() }
    }

    /// The actions of every step since the start.
    pub fn history(&self) -> &[Vec<i64>] {
        &self.history
    }

    /// One more step done.
    pub fn record(&mut self, actions: Vec<i64>) {
        self.history.push(actions);
    }

    /// Back to the start.
    pub fn clear(&mut self) {
        self.history.clear();
    }

    /// What `__reduce__` returns for a world of class `class`.
    pub fn reduce<'py>(&self, class: Bound<'py, pyo3::types::PyType>) -> Reduced<'py> {
        (class, self.source.clone(), self.history.clone())
    }
}

/// `__setstate__` of a world: `reset`, then `apply` each step of `history` (which records it).
pub fn replay<W>(
    world: &mut W,
    history: Vec<Vec<i64>>,
    reset: fn(&mut W),
    apply: fn(&mut W, Vec<i64>) -> PyResult<()>,
) -> PyResult<()> {
    reset(world);
    history.into_iter().try_for_each(|actions| apply(world, actions))
}

/// Settings from a Python dict of keyword values (`None`: the defaults).
pub fn settings(dict: Option<&Bound<'_, PyDict>>) -> PyResult<Settings> {
    let mut s = Settings::default();
    let Some(dict) = dict else { return Ok(s) };
    for (key, value) in dict.iter() {
        let name: String = key.extract().map_err(|_| bad_setting("?", "setting names must be strings"))?;
        let v = if value.is_instance_of::<PyBool>() {
            SettingValue::Bool(value.extract::<bool>()?)
        } else if let Ok(text) = value.extract::<String>() {
            SettingValue::Text(text)
        } else {
            let n: f64 = value.extract().map_err(|_| {
                bad_setting(&name, format!("setting `{name}`: expected a number or a name, got {}", type_name(&value)))
            })?;
            SettingValue::Number(n)
        };
        s.set(&name, &v).map_err(PyGomaError::from)?;
    }
    Ok(s)
}

/// An integer argument `name` checked by the library's `check` ([`goma_envs::experiment::settings::seed`],
/// `run_index`, ...): out of range, a `SettingsError` naming it (not an `OverflowError`).
pub fn checked<T>(name: &str, value: i128, check: fn(&str, i128) -> Result<T, SettingsError>) -> PyResult<T> {
    check(name, value).map_err(|e| PyGomaError::from(e).into())
}

/// The `run` and `seed` arguments of an episode, checked.
pub fn run_and_seed(run: i128, seed: i128) -> PyResult<(u32, u64)> {
    Ok((
        checked("run", run, goma_envs::experiment::settings::run_index)?,
        checked("seed", seed, goma_envs::experiment::settings::seed)?,
    ))
}

/// The world a policy was made for: it refuses to play another one (its plans, beliefs and
/// seeds are of that world).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MadeFor {
    name: String,
    fingerprint: u64,
}

impl MadeFor {
    /// A world called `name` with these identifying `parts` (sizes, goal, ...).
    pub fn new(name: &str, parts: &[String]) -> MadeFor {
        let fingerprint = parts.iter().fold(goma_envs::experiment::eval::stable_hash(name), |h, p| {
            goma_envs::experiment::eval::fnv1a(h, p.as_bytes())
        });
        MadeFor { name: name.to_string(), fingerprint }
    }

    /// An `ActionError` unless `world` is the world this `policy` was made for.
    pub fn check(&self, world: &MadeFor, policy: &str) -> PyResult<()> {
        if self == world {
            return Ok(());
        }
        Err(crate::errors::ActionError::new_err(format!(
            "this {policy} was made for `{}`; it cannot play `{}` (make one for that world)",
            self.name, world.name
        )))
    }
}

/// Action indices from Python: each an `int` (numpy integers too), never a `bool` or a float
/// (`True` or `1.7` are refused, not read as 1), else an `ActionError` naming the seat.
pub fn action_indices(actions: &Bound<'_, PyAny>) -> PyResult<Vec<i64>> {
    let items: Vec<Bound<'_, PyAny>> = actions.try_iter().and_then(Iterator::collect).map_err(|_| {
        crate::errors::ActionError::new_err(format!("actions: expected a list, got {}", type_name(actions)))
    })?;
    items
        .iter()
        .enumerate()
        .map(|(seat, a)| {
            let refused = || {
                crate::errors::ActionError::new_err(format!(
                    "seat {seat}: an action is an int (numpy integers too), got {} {}",
                    type_name(a),
                    a.repr().map_or_else(|_| "?".to_string(), |r| r.to_string())
                ))
            };
            if a.is_instance_of::<PyBool>() || a.is_instance_of::<pyo3::types::PyFloat>() {
                return Err(refused());
            }
            let index = a.call_method0("__index__").map_err(|_| refused())?;
            index.extract::<i64>().map_err(|_| {
                crate::errors::ActionError::new_err(format!("seat {seat}: action {index} is out of range"))
            })
        })
        .collect()
}

fn bad_setting(name: &str, message: impl Into<String>) -> PyErr {
    PyGomaError::from(SettingsError::value(name, message)).into()
}

/// The name of a Python value's type.
pub fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type().name().map_or_else(|_| "?".to_string(), |n| n.to_string())
}

/// Parse JSON into Python objects with the standard library (so records and summaries are
/// exactly what `goma eval` writes).
pub fn from_json(py: Python<'_>, doc: &serde_json::Value) -> PyResult<Py<PyAny>> {
    Ok(py.import("json")?.call_method1("loads", (doc.to_string(),))?.unbind())
}

/// A Python document (dicts, lists, strings, numbers, None) as JSON, through the standard
/// library (`json.dumps`, which raises `TypeError` for what JSON cannot hold and `ValueError`
/// for NaN).
pub fn to_json(value: &Bound<'_, PyAny>) -> PyResult<serde_json::Value> {
    let kwargs = PyDict::new(value.py());
    kwargs.set_item("allow_nan", false)?;
    let text: String = value.py().import("json")?.call_method("dumps", (value,), Some(&kwargs))?.extract()?;
    serde_json::from_str(&text).map_err(|e| GomaError::new_err(format!("cannot read the document as JSON: {e}")))
}
