//! The state of a Python object behind a lock that never waits: a call that finds the object
//! in use (by a call on another thread, or by a callback within its own call) raises
//! `goma.BusyError` at once.
//!
//! Waiting instead would deadlock: the call in progress may have released the GIL (to plan)
//! and need it back while the waiting call holds it; waiting without the GIL would still hang
//! a callback that re-enters its own object, and could not be stopped with Ctrl-C.

use std::sync::{RwLock, RwLockReadGuard, RwLockWriteGuard, TryLockError};

use pyo3::prelude::*;

use crate::errors::BusyError;

/// A Python object's state: many readers or one writer at a time, else a `BusyError`.
#[derive(Debug)]
pub struct Shared<T> {
    /// The Python class, for the message.
    class: &'static str,
    state: RwLock<T>,
}

impl<T> Shared<T> {
    /// The state of an object of Python class `class`.
    pub fn new(class: &'static str, state: T) -> Self {
        Self { class, state: RwLock::new(state) }
    }

    /// The state to read, unless a call is changing it.
    pub fn read(&self) -> PyResult<RwLockReadGuard<'_, T>> {
        self.state.try_read().or_else(|e| self.unless_busy(e))
    }

    /// The state to change, unless another call is reading or changing it.
    pub fn write(&self) -> PyResult<RwLockWriteGuard<'_, T>> {
        self.state.try_write().or_else(|e| self.unless_busy(e))
    }

    /// A poisoned lock (a panic while it was held, already reported as an internal error) is
    /// taken as it is: the steps that can panic work on a copy and commit only on success.
    fn unless_busy<G>(&self, e: TryLockError<G>) -> PyResult<G> {
        match e {
            TryLockError::Poisoned(p) => Ok(p.into_inner()),
            TryLockError::WouldBlock => Err(BusyError::new_err(format!(
                "this {} is in use by another call (another thread, or a callback within its own call); \
                 give each thread its own {0}, or guard it with a lock",
                self.class
            ))),
        }
    }
}
