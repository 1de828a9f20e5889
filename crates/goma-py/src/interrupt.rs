//! Ctrl-C during long native work: the work runs off the GIL on a thread of its own while the
//! calling (main) thread checks Python's signals; a `KeyboardInterrupt` raises the work's stop
//! flag, and once the work has stopped (after the episodes in flight) it propagates unchanged.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use pyo3::prelude::*;

/// How often signals are checked.
const TICK: Duration = Duration::from_millis(50);

/// Run `work` (which watches `stop`) and return its result, or the exception a signal handler
/// raised meanwhile (`KeyboardInterrupt` for Ctrl-C) once `work` has returned.
pub fn interruptible<T: Send>(py: Python<'_>, stop: &AtomicBool, work: impl FnOnce() -> T + Send) -> PyResult<T> {
    std::thread::scope(|scope| {
        let handle = scope.spawn(work);
        let mut raised: Option<PyErr> = None;
        while !handle.is_finished() {
            py.detach(|| {
                let start = Instant::now();
                while !handle.is_finished() && start.elapsed() < TICK {
                    std::thread::sleep(Duration::from_millis(2));
                }
            });
            if raised.is_none() {
                if let Err(e) = py.check_signals() {
                    stop.store(true, Ordering::Relaxed);
                    raised = Some(e);
                }
            }
        }
        let out = handle.join().map_err(|_| pyo3::exceptions::PyRuntimeError::new_err("the worker thread panicked"))?;
        raised.map_or(Ok(out), Err)
    })
}
