//! The exception hierarchy of `goma` and the one conversion of goma-envs' errors into it.

use goma_envs::experiment::eval::BatchError;
use goma_envs::{Error, KitchenError, PictureError as PictureKind};
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

pyo3::create_exception!(goma, GomaError, PyException, "Base of every error goma raises.");
pyo3::create_exception!(goma, LevelError, GomaError, "An Overcooked level that is missing or malformed.");
pyo3::create_exception!(
    goma,
    EpisodeError,
    GomaError,
    "A household episode or scene graph that is missing or malformed."
);
pyo3::create_exception!(goma, SettingsError, GomaError, "A bad argument: unknown method, domain, scenario or setting.");
pyo3::create_exception!(goma, ActionError, GomaError, "An action that is not one of the environment's.");
pyo3::create_exception!(goma, MessageError, GomaError, "A message that is not one of the domain's (symbolic form).");
pyo3::create_exception!(
    goma,
    PictureError,
    GomaError,
    "A picture that cannot be drawn: no summary or a malformed one, an unknown picture format, no font, a file that cannot be written."
);

pyo3::create_exception!(
    goma,
    SweepError,
    GomaError,
    "A sweep that cannot start or finish: its folder holds another grid or other files, or is claimed by another run; a journal that is not the cell's; scenarios that differ where a shard runs; shards that failed."
);

pyo3::create_exception!(
    goma,
    BusyError,
    GomaError,
    "An object called while another call of it runs: from another thread, or from a callback within its own call. Give each thread its own object, or guard a shared one with a lock."
);

/// An error of goma-envs on its way to Python: `?` turns any of the domains' errors into this
/// ([`PyGomaError::sweep`] a sweep's), and this into the exception of its kind.
#[derive(Debug)]
pub enum PyGomaError {
    /// The domains' work.
    Work(Error),
    /// A sweep's own.
    Sweep(goma_envs::experiment::sweep::SweepError),
}

impl<E: Into<Error>> From<E> for PyGomaError {
    fn from(e: E) -> Self {
        Self::Work(e.into())
    }
}

impl PyGomaError {
    /// A sweep's error on its way to Python.
    pub fn sweep(e: goma_envs::experiment::sweep::SweepError) -> Self {
        Self::Sweep(e)
    }
}

impl From<PyGomaError> for PyErr {
    fn from(e: PyGomaError) -> PyErr {
        match e {
            PyGomaError::Work(e) => exception(&e, e.to_string()),
            PyGomaError::Sweep(e) => sweep_exception(&e, e.to_string()),
        }
    }
}

/// The exception of a sweep's error `e`, carrying `message`: the domains' work inside it as
/// [`exception`] maps it.
fn sweep_exception(e: &goma_envs::experiment::sweep::SweepError, message: String) -> PyErr {
    use goma_envs::experiment::sweep::SweepError as Sweep;
    match e {
        Sweep::Run(work) => exception(work, message),
        Sweep::Grid(_) => SettingsError::new_err(message),
        _ => SweepError::new_err(message),
    }
}

/// The exception of `e`'s kind, for an error kept to be raised again (the one mapping, by
/// reference).
pub fn exception_of(e: &Error) -> PyErr {
    exception(e, e.to_string())
}

/// The exception of `e`'s kind carrying `message`.
fn exception(e: &Error, message: String) -> PyErr {
    match e {
        Error::Household(_) | Error::Picture(PictureKind::Household(_)) => EpisodeError::new_err(message),
        Error::Settings(_)
        | Error::UnknownName(_)
        | Error::NotAnAssistant(_)
        | Error::Kitchen(KitchenError::NotAnAssistant(_))
        | Error::Batch(BatchError::UnknownMethod(_)) => SettingsError::new_err(message),
        Error::Level(_) | Error::Kitchen(_) | Error::Picture(PictureKind::Kitchen(_)) => LevelError::new_err(message),
        Error::Action(_) => ActionError::new_err(message),
        Error::Message(_) => MessageError::new_err(message),
        Error::Picture(_) => PictureError::new_err(message),
        Error::Batch(BatchError::Episode { source, .. }) => exception(source, message),
        Error::Batch(BatchError::NoMethods) => SettingsError::new_err("methods: give at least one method"),
        Error::Batch(BatchError::Interrupted) => pyo3::exceptions::PyKeyboardInterrupt::new_err(message),
    }
}

/// Run `f`, turning a Rust panic (a bug) into a `GomaError` instead of letting it reach Python.
pub fn guarded<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or_else(|panic| Err(internal_error(&*panic)))
}

/// The `GomaError` of a Rust panic (a bug) with its message.
pub fn internal_error(panic: &(dyn std::any::Any + Send)) -> PyErr {
    let what = panic
        .downcast_ref::<&str>()
        .map(ToString::to_string)
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string());
    bug(&what)
}

/// The `GomaError` of a bug in goma, saying `what` went wrong.
pub fn bug(what: &str) -> PyErr {
    GomaError::new_err(format!("internal error in goma (please report it): {what}"))
}

/// Add the exception classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("GomaError", py.get_type::<GomaError>())?;
    m.add("LevelError", py.get_type::<LevelError>())?;
    m.add("EpisodeError", py.get_type::<EpisodeError>())?;
    m.add("SettingsError", py.get_type::<SettingsError>())?;
    m.add("ActionError", py.get_type::<ActionError>())?;
    m.add("MessageError", py.get_type::<MessageError>())?;
    m.add("PictureError", py.get_type::<PictureError>())?;
    m.add("BusyError", py.get_type::<BusyError>())?;
    m.add("SweepError", py.get_type::<SweepError>())?;
    Ok(())
}
