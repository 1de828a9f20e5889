//! Ctrl-C during long native work: the work runs off the GIL on a thread of its own while the
//! calling (main) thread checks Python's signals. Work that watches a stop flag (a batch:
//! [`interruptible`]) stops after the episodes in flight and the `KeyboardInterrupt` propagates
//! then; work that cannot be stopped part-way (one episode, one step: [`abandonable`]) owns what
//! it uses, the `KeyboardInterrupt` propagates at once, and the work's result is dropped.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::RecvTimeoutError;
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
            wait_a_tick(py, || handle.is_finished());
            if raised.is_none() {
                if let Err(e) = py.check_signals() {
                    stop.store(true, Ordering::Relaxed);
                    raised = Some(e);
                }
            }
        }
        let out = handle.join().map_err(|panic| crate::errors::internal_error(&*panic))?;
        raised.map_or(Ok(out), Err)
    })
}

/// Run `work` on a thread of its own and return its result, or the exception a signal handler
/// raised meanwhile (`KeyboardInterrupt` for Ctrl-C) within [`TICK`], without waiting for `work`:
/// it cannot be stopped part-way, so it runs on to its end and its result is dropped. `work`
/// owns what it uses (a copy of the object it steps), so an interrupted call changes nothing.
pub fn abandonable<T: Send + 'static>(py: Python<'_>, work: impl FnOnce() -> T + Send + 'static) -> PyResult<T> {
    let (send, receive) = std::sync::mpsc::sync_channel(1);
    std::thread::Builder::new()
        .name("goma-step".into())
        .spawn(move || {
            let out = std::panic::catch_unwind(std::panic::AssertUnwindSafe(work));
            // No one receives when the caller was interrupted: the result is dropped then.
            let _ = send.send(out);
        })
        .map_err(|e| crate::errors::GomaError::new_err(format!("cannot start a worker thread: {e}")))?;
    // `detach` borrows only what is `Sync`, which a `Receiver` is not (only this thread locks).
    let receive = std::sync::Mutex::new(receive);
    loop {
        let got = py.detach(|| receive.lock().unwrap_or_else(std::sync::PoisonError::into_inner).recv_timeout(TICK));
        match got {
            Ok(Ok(out)) => return Ok(out),
            Ok(Err(panic)) => return Err(crate::errors::internal_error(&*panic)),
            Err(RecvTimeoutError::Timeout) => py.check_signals()?,
            Err(RecvTimeoutError::Disconnected) => {
                return Err(crate::errors::bug("a worker thread ended with no result"));
            }
        }
    }
}

/// Wait off the GIL until `done` or [`TICK`] has passed.
fn wait_a_tick(py: Python<'_>, done: impl Fn() -> bool + Sync) {
    py.detach(|| {
        let start = Instant::now();
        while !done() && start.elapsed() < TICK {
            std::thread::sleep(Duration::from_millis(2));
        }
    });
}
