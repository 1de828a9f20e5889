//! A results folder (`goma eval --out DIR`) written so that nothing finished is lost.
//!
//! - `episodes.jsonl` is a journal while the batch runs: one whole line appended (and written
//!   through) per finished episode, in the order episodes finish. When the batch completes it is
//!   replaced by the records in (domain, scenario, method, run) order — the same bytes however
//!   the run was stopped and resumed.
//! - `summary.json` is only ever replaced whole (written to a temporary file beside it, synced,
//!   renamed): first the plan and provenance with `"complete": false`, before any episode runs;
//!   then the summary with `"complete": true`.
//! - `.goma.lock` is held (an OS file lock, released when the process ends, however it ends)
//!   while a run writes into the folder: a second run refuses.
//! - A stopped or killed run continues with [`Mode::Resume`]: the journal's episodes are taken
//!   as they are (a line cut short by a kill is dropped), provided the plan and provenance are
//!   the ones the folder was started with.

use std::collections::HashMap;
use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::experiment::eval::{key_of, EpisodeKey, EpisodeRecord};

/// The journal, then the records in order.
pub const EPISODES: &str = "episodes.jsonl";
/// The plan and provenance, then the summary.
pub const SUMMARY: &str = "summary.json";
/// Held while a run writes into the folder.
pub const LOCK: &str = ".goma.lock";

/// How to treat a folder that already holds something.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Refuse a folder that is not empty.
    New,
    /// Start afresh in it (`--force`): the old journal is emptied.
    Force,
    /// Continue the run it holds (`--resume`).
    Resume,
}

/// Why a results folder cannot be used or written.
#[derive(Debug, thiserror::Error)]
pub enum ResultsError {
    /// `--out` names something that is not a folder.
    #[error("{}: not a folder", .0.display())]
    NotAFolder(PathBuf),
    /// A non-empty folder without `--force` or `--resume`.
    #[error("{}: exists and is not empty; give --resume to continue the run it holds, or --force to start afresh in it", .0.display())]
    NotEmpty(PathBuf),
    /// Another run holds the lock.
    #[error("{}: another goma run is writing into this folder", .0.display())]
    Locked(PathBuf),
    /// `--resume` of a folder whose journal has episodes but no `summary.json` to say what run
    /// they belong to.
    #[error("{}: has episodes but no {SUMMARY} saying what run they belong to; start afresh with --force", .0.display())]
    NoManifest(PathBuf),
    /// `--resume` with another plan or provenance than the folder's run.
    #[error("{}: was started with another {what} ({was}); resume it with the same flags, or start afresh with --force", dir.display())]
    Mismatch {
        /// The folder.
        dir: PathBuf,
        /// `plan`, `settings`, `seed`, `sources` or `version`.
        what: String,
        /// The folder's value.
        was: String,
    },
    /// A journal line that is not a record (not one a kill cut short: those are dropped).
    #[error("{}: line {line} is not an episode record: {reason}", path.display())]
    Corrupt {
        /// The journal.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What the JSON parser said.
        reason: String,
    },
    /// A file that cannot be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: io::Error,
    },
}

fn io_error(path: &Path) -> impl FnOnce(io::Error) -> ResultsError + '_ {
    move |source| ResultsError::Io { path: path.to_path_buf(), source }
}

/// A folder claimed for writing: checked, created, and locked until this is dropped (or the
/// process ends).
#[derive(Debug)]
pub struct Claimed {
    _lock: File,
}

/// Claim `dir` for a run in `mode`: it must be a folder or missing (then it is created), empty
/// unless `mode` says otherwise, and not claimed by another run.
pub fn claim(dir: &Path, mode: Mode) -> Result<Claimed, ResultsError> {
    if dir.exists() && !dir.is_dir() {
        return Err(ResultsError::NotAFolder(dir.to_path_buf()));
    }
    let empty = fs::read_dir(dir).map_or(true, |mut entries| entries.next().is_none());
    if mode == Mode::New && !empty {
        return Err(ResultsError::NotEmpty(dir.to_path_buf()));
    }
    fs::create_dir_all(dir).map_err(io_error(dir))?;
    let lock_path = dir.join(LOCK);
    let lock = OpenOptions::new().create(true).truncate(false).write(true).open(&lock_path);
    let lock = lock.map_err(io_error(&lock_path))?;
    match lock.try_lock() {
        Ok(()) => Ok(Claimed { _lock: lock }),
        Err(fs::TryLockError::WouldBlock) => Err(ResultsError::Locked(dir.to_path_buf())),
        Err(fs::TryLockError::Error(e)) => Err(io_error(&lock_path)(e)),
    }
}

/// An open results folder: claimed, its journal open for appending.
#[derive(Debug)]
pub struct ResultsDir {
    dir: PathBuf,
    mode: Mode,
    _claimed: Claimed,
    journal: Mutex<File>,
    /// Episodes of the journal, by domain.
    done: HashMap<String, HashMap<EpisodeKey, EpisodeRecord>>,
    /// The first error appending to the journal (the batch is told to stop).
    failure: Mutex<Option<io::Error>>,
    /// The plan [`ResultsDir::begin`] was given, kept in the final summary.
    plan: Mutex<Option<serde_json::Value>>,
}

impl ResultsDir {
    /// Open `dir` (created if missing) for a run in `mode`: checked, locked, and with
    /// [`Mode::Resume`] its journal read (a last line cut short is dropped from the file).
    pub fn open(dir: &Path, mode: Mode) -> Result<Self, ResultsError> {
        let claimed = claim(dir, mode)?;
        let path = dir.join(EPISODES);
        let records = if mode == Mode::Resume { read_journal(&path)? } else { Vec::new() };
        let mut journal = OpenOptions::new().create(true).append(true).open(&path).map_err(io_error(&path))?;
        if mode != Mode::Resume {
            journal.set_len(0).map_err(io_error(&path))?;
        }
        journal.flush().map_err(io_error(&path))?;
        let mut done: HashMap<String, HashMap<EpisodeKey, EpisodeRecord>> = HashMap::new();
        for r in records {
            done.entry(r.domain.clone()).or_default().insert(key_of(&r), r);
        }
        let journal = Mutex::new(journal);
        let (failure, plan) = (Mutex::new(None), Mutex::new(None));
        Ok(Self { dir: dir.to_path_buf(), mode, _claimed: claimed, journal, done, failure, plan })
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Before any episode runs: with [`Mode::Resume`], check that `manifest` (the plan and
    /// provenance, as `{"plan", "settings", "seed", "sources", "version"}`) is the folder's (a
    /// folder with neither episodes nor `summary.json` — new, or killed before its first write —
    /// just starts); then write it as `summary.json` with `"complete": false`.
    pub fn begin(&self, manifest: &serde_json::Value) -> Result<(), ResultsError> {
        begin(&self.dir, !self.done.is_empty(), self.mode == Mode::Resume, manifest)?;
        *self.plan.lock().unwrap_or_else(std::sync::PoisonError::into_inner) = manifest.get("plan").cloned();
        Ok(())
    }

    /// The journal's episodes of `domain` (a resumed run's), by key.
    pub fn done(&self, domain: &str) -> Option<&HashMap<EpisodeKey, EpisodeRecord>> {
        self.done.get(domain)
    }

    /// How many episodes the journal held when the folder was opened.
    pub fn resumed(&self) -> usize {
        self.done.values().map(HashMap::len).sum()
    }

    /// Append `record` to the journal as one whole line, written through. Returns false (and
    /// keeps the error for [`ResultsDir::finish`]) when it cannot be written.
    pub fn append(&self, record: &EpisodeRecord) -> bool {
        let line = crate::experiment::eval::episodes_jsonl(std::slice::from_ref(record));
        let mut journal = self.journal.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        let written = journal.write_all(line.as_bytes()).and_then(|()| journal.flush());
        match written {
            Ok(()) => true,
            Err(e) => {
                self.failure.lock().unwrap_or_else(std::sync::PoisonError::into_inner).get_or_insert(e);
                false
            }
        }
    }

    /// The first error appending to the journal, if any.
    pub fn check(&self) -> Result<(), ResultsError> {
        match self.failure.lock().unwrap_or_else(std::sync::PoisonError::into_inner).take() {
            Some(e) => Err(io_error(&self.dir.join(EPISODES))(e)),
            None => Ok(()),
        }
    }

    /// The batch is complete: `episodes.jsonl` becomes `records` in order and `summary.json`
    /// the `summary` with `"complete": true` and the plan, each replaced whole.
    pub fn finish(&self, records: &[EpisodeRecord], summary: &serde_json::Value) -> Result<(), ResultsError> {
        self.check()?;
        let plan = self.plan.lock().unwrap_or_else(std::sync::PoisonError::into_inner).clone();
        finish(&self.dir, records, summary, plan).map(|_| ())
    }
}

/// A complete run of results folder `dir`: `episodes.jsonl` becomes `records` in order and
/// `summary.json` the `summary` with `"complete": true` and the `plan` it began with, each
/// replaced whole. Returns the `summary.json` document written.
pub fn finish(
    dir: &Path,
    records: &[EpisodeRecord],
    summary: &serde_json::Value,
    plan: Option<serde_json::Value>,
) -> Result<serde_json::Value, ResultsError> {
    write_atomic(&dir.join(EPISODES), crate::experiment::eval::episodes_jsonl(records).as_bytes())?;
    let mut doc = summary.clone();
    doc["complete"] = serde_json::Value::Bool(true);
    if let Some(plan) = plan {
        doc["plan"] = plan;
    }
    write_json(&dir.join(SUMMARY), &doc)?;
    Ok(doc)
}

/// Before a run writes into results folder `dir`: when `resuming`, check that `manifest` (the
/// plan and provenance, as `{"plan", "settings", "seed", "sources", "version"}`) is the one its
/// `summary.json` was started with (missing is only fine when the folder holds no episodes:
/// `has_episodes` false — new, or killed before its first write); then write `manifest` as
/// `summary.json` with `"complete": false`.
pub fn begin(dir: &Path, has_episodes: bool, resuming: bool, manifest: &serde_json::Value) -> Result<(), ResultsError> {
    let path = dir.join(SUMMARY);
    if resuming {
        let text = match fs::read_to_string(&path) {
            Err(e) if e.kind() == io::ErrorKind::NotFound && !has_episodes => None,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Err(ResultsError::NoManifest(dir.to_path_buf())),
            other => Some(other.map_err(io_error(&path))?),
        };
        if let Some(text) = text {
            check_manifest(dir, &path, &text, manifest)?;
        }
    }
    let mut doc = manifest.clone();
    doc["complete"] = serde_json::Value::Bool(false);
    write_json(&path, &doc)
}

/// Refuse to resume a run whose `summary.json` (`text`, at `path`) has another plan or
/// provenance than `manifest`.
fn check_manifest(dir: &Path, path: &Path, text: &str, manifest: &serde_json::Value) -> Result<(), ResultsError> {
    let was: serde_json::Value = serde_json::from_str(text)
        .map_err(|e| ResultsError::Io { path: path.to_path_buf(), source: io::Error::other(e) })?;
    match differs(&was, manifest) {
        Some(what) => {
            let was = was.get(what).map_or_else(|| "nothing recorded".to_string(), ToString::to_string);
            Err(ResultsError::Mismatch { dir: dir.to_path_buf(), what: what.into(), was })
        }
        None => Ok(()),
    }
}

/// The first part of a run's manifest (`plan`, `settings`, `seed`, `sources`, `version`) in
/// which the `summary.json` document `was` differs from `manifest`; `None` when it is that run's.
pub fn differs(was: &serde_json::Value, manifest: &serde_json::Value) -> Option<&'static str> {
    ["plan", "settings", "seed", "sources", "version"].into_iter().find(|what| was.get(what) != manifest.get(what))
}

/// Append `records` to the journal at `path` (created when missing) in one write of whole lines.
pub fn append_journal(path: &Path, records: &[EpisodeRecord]) -> Result<(), ResultsError> {
    let mut journal = OpenOptions::new().create(true).append(true).open(path).map_err(io_error(path))?;
    journal
        .write_all(crate::experiment::eval::episodes_jsonl(records).as_bytes())
        .and_then(|()| journal.flush())
        .map_err(io_error(path))
}

/// The records of a journal; a last line without its newline (a kill cut it short) is dropped
/// from the file too, so that appending goes on after the last whole line.
pub fn read_journal(path: &Path) -> Result<Vec<EpisodeRecord>, ResultsError> {
    let text = match fs::read_to_string(path) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Vec::new()),
        other => other.map_err(io_error(path))?,
    };
    let whole = text.rfind('\n').map_or(0, |i| i + 1);
    if whole < text.len() {
        OpenOptions::new().write(true).open(path).and_then(|f| f.set_len(whole as u64)).map_err(io_error(path))?;
    }
    text[..whole]
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            serde_json::from_str(l).map_err(|e| ResultsError::Corrupt {
                path: path.to_path_buf(),
                line: i + 1,
                reason: e.to_string(),
            })
        })
        .collect()
}

/// `doc` as pretty JSON with a final newline, replacing `path` whole.
pub fn write_json(path: &Path, doc: &serde_json::Value) -> Result<(), ResultsError> {
    let text = serde_json::to_string_pretty(doc).unwrap_or_default() + "\n";
    write_atomic(path, text.as_bytes())
}

/// Replace `path` by `bytes` whole: written to a temporary file beside it, synced, renamed over
/// it (a symlink at `path` is replaced, its target left alone). A failure leaves `path` as it was.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ResultsError> {
    let name = path.file_name().map_or_else(|| "out".into(), |n| n.to_string_lossy().to_string());
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    let written = File::create(&tmp).and_then(|mut f| f.write_all(bytes).and_then(|()| f.sync_all()));
    if let Err(e) = written.and_then(|()| fs::rename(&tmp, path)) {
        let _ = fs::remove_file(&tmp);
        return Err(io_error(path)(e));
    }
    Ok(())
}
