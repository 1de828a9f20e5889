//! Stopping cleanly on SIGINT and SIGTERM: the first signal raises a flag that batches check
//! before each episode (those in flight finish and are written); a second SIGINT ends the
//! process at once. The exit code then says which signal it was (130, 143).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use anyhow::{Context, Result};
use signal_hook::consts::{SIGINT, SIGTERM};

/// The stop flag and which signal raised it.
pub struct Signals {
    stop: Arc<AtomicBool>,
    term: Arc<AtomicBool>,
}

impl Signals {
    /// Catch SIGINT and SIGTERM from now on.
    pub fn install() -> Result<Signals> {
        let (stop, term) = (Arc::new(AtomicBool::new(false)), Arc::new(AtomicBool::new(false)));
        let register = || -> std::io::Result<()> {
            signal_hook::flag::register_conditional_shutdown(SIGINT, 130, Arc::clone(&stop))?;
            signal_hook::flag::register(SIGINT, Arc::clone(&stop))?;
            signal_hook::flag::register(SIGTERM, Arc::clone(&term))?;
            signal_hook::flag::register(SIGTERM, Arc::clone(&stop))?;
            Ok(())
        };
        register().context("cannot catch SIGINT and SIGTERM")?;
        Ok(Signals { stop, term })
    }

    /// The flag a batch checks ([`goma_envs::experiment::eval::Control::stop`]).
    pub fn flag(&self) -> &AtomicBool {
        &self.stop
    }

    /// Stop as if a signal came (the journal could not be written).
    pub fn raise(&self) {
        self.stop.store(true, Ordering::Relaxed);
    }

    /// The exit code of a run the flag stopped: 143 after SIGTERM, else 130.
    pub fn exit_code(&self) -> u8 {
        if self.term.load(Ordering::Relaxed) {
            143
        } else {
            130
        }
    }
}

/// A run stopped by a signal, with the code to exit with and what was kept.
#[derive(Debug)]
pub struct Interrupted {
    /// 130 (SIGINT) or 143 (SIGTERM).
    pub code: u8,
    /// Where the finished episodes are, if anywhere.
    pub kept: Option<String>,
}

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.kept {
            Some(dir) => {
                write!(f, "interrupted: the finished episodes are in {dir}; continue with the same flags and --resume")
            }
            None => f.write_str("interrupted"),
        }
    }
}

impl std::error::Error for Interrupted {}
