//! `goma sweep GRID --out DIR [--ray ADDRESS]`: a thin face of the Python package's sweeps
//! (`goma.sweep`; Ray lives on the Python side), run as `python -m goma sweep` with the same
//! arguments. The Python is `$GOMA_PYTHON`, else `python3`.

use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::sync::atomic::Ordering;
use std::time::Duration;

use anyhow::{bail, Context, Result};

use crate::stop::Signals;

/// Arguments of `goma sweep`.
#[derive(clap::Args)]
pub struct SweepArgs {
    /// The grid: a .toml, .yaml/.yml or .json file of axes (conditions, methods, runs, seeds, the
    /// settings and scenarios tables; see the guide, docs/guide/src/sweeps.md).
    grid: PathBuf,
    /// The results folder: one folder per cell as `goma eval --out` writes it, grid.json and
    /// grid.md (`goma plot DIR` draws it). Run the same sweep into it again to resume.
    #[arg(long)]
    out: PathBuf,
    /// Run the shards as Ray tasks: `local` starts a Ray here, else the address of a cluster
    /// (`auto`, `ray://HOST:10001`). Needs `pip install "goma[ray]"`.
    #[arg(long, value_name = "ADDRESS")]
    ray: Option<String>,
    /// Threads, or a local Ray's CPUs (default: all cores).
    #[arg(long)]
    workers: Option<u32>,
    /// Episodes per shard (default: the Python package's, 16).
    #[arg(long)]
    shard_size: Option<u32>,
    /// Ray retries of a shard whose worker died (default 3).
    #[arg(long)]
    retries: Option<u32>,
    /// Start afresh in a folder that holds something else.
    #[arg(long)]
    force: bool,
    /// No progress line.
    #[arg(long)]
    quiet: bool,
}

/// Exit with the code the Python sweep ended with (it has said why on stderr).
#[derive(Debug)]
pub struct Exited(pub u8);

impl std::fmt::Display for Exited {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the sweep ended with exit code {}", self.0)
    }
}

impl std::error::Error for Exited {}

/// The Python to run the sweep with.
fn python() -> String {
    std::env::var("GOMA_PYTHON").ok().filter(|p| !p.is_empty()).unwrap_or_else(|| "python3".to_string())
}

/// The arguments of `python -m goma sweep`.
fn arguments(args: &SweepArgs) -> Vec<std::ffi::OsString> {
    let mut out: Vec<std::ffi::OsString> =
        vec!["-m".into(), "goma".into(), "sweep".into(), "--prog".into(), "goma sweep".into()];
    out.extend([args.grid.as_os_str().into(), "--out".into(), args.out.as_os_str().into()]);
    let flags = [("--ray", args.ray.clone()), ("--workers", args.workers.map(|n| n.to_string()))];
    let more =
        [("--shard-size", args.shard_size.map(|n| n.to_string())), ("--retries", args.retries.map(|n| n.to_string()))];
    for (flag, value) in flags.into_iter().chain(more) {
        if let Some(v) = value {
            out.extend([flag.into(), v.into()]);
        }
    }
    for (flag, on) in [("--force", args.force), ("--quiet", args.quiet)] {
        if on {
            out.push(flag.into());
        }
    }
    out
}

/// Check that the Python has the package, of this version; say how to get it otherwise.
fn check_python(python: &str) -> Result<()> {
    let probe = Command::new(python)
        .args(["-c", "import goma, goma.sweeps; print(goma.__version__)"])
        .stdin(Stdio::null())
        .output()
        .with_context(|| format!("goma sweep runs the Python package goma: cannot run `{python}` (set GOMA_PYTHON to a Python that has it)"))?;
    if !probe.status.success() {
        let said = String::from_utf8_lossy(&probe.stderr);
        let last = said.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("no message");
        bail!("goma sweep runs the Python package goma, which `{python}` cannot import ({last}): pip install \"goma[ray]\", or set GOMA_PYTHON to a Python that has it");
    }
    let version = String::from_utf8_lossy(&probe.stdout).trim().to_string();
    if version != env!("CARGO_PKG_VERSION") {
        eprintln!(
            "warning: `{python}` has goma {version}, this binary is goma {}: the sweep's records are the Python package's",
            env!("CARGO_PKG_VERSION")
        );
    }
    Ok(())
}

/// Run the sweep in Python and end as it ends. Ctrl-C reaches both processes (the sweep stops
/// keeping what finished); a SIGTERM sent to this one alone ends the sweep too.
pub fn run(args: &SweepArgs) -> Result<()> {
    let python = python();
    check_python(&python)?;
    let signals = Signals::install()?;
    let mut child =
        Command::new(&python).args(arguments(args)).spawn().with_context(|| format!("cannot run `{python}`"))?;
    let status = loop {
        if let Some(status) = child.try_wait().context("waiting for the sweep")? {
            break status;
        }
        if signals.flag().load(Ordering::Relaxed) && signals.exit_code() == 143 {
            let _ = child.kill();
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    match status.code() {
        Some(0) => Ok(()),
        Some(code) => Err(Exited(u8::try_from(code).unwrap_or(1)).into()),
        None => Err(Exited(signals.exit_code()).into()),
    }
}
