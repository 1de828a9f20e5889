//! The trials being played, kept in memory: each one's [`Live`] behind its own lock, rebuilt
//! from the database when it is not there (after a restart, after a write failed or a step
//! panicked, after [`IDLE`] unused) by replaying its stored steps and the messages heard at each
//! — the episodes are deterministic, and a replay that would differ from what was stored is an
//! error, never a silent change.

use std::collections::HashMap;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};
use std::time::{Duration, Instant};

use anyhow::{anyhow, bail, Context, Result};
use goma_envs::study::live::{Live, LiveError};
use serde_json::json;

use super::db::{self, Db, Message, NewStep, Sender, Trial};
use super::design::Design;

/// How long a trial nobody asks for stays in memory (then it is replayed when asked again).
pub const IDLE: Duration = Duration::from_secs(30 * 60);

/// A trial in progress with its current view (a household view lists every action the executor
/// would take now: computed once a step, not once a request).
pub struct Playing {
    live: Box<dyn Live>,
    view: serde_json::Value,
}

impl Playing {
    fn new(live: Box<dyn Live>) -> Playing {
        let view = live.view();
        Playing { live, view }
    }

    /// The trial.
    pub fn live(&self) -> &dyn Live {
        self.live.as_ref()
    }

    /// Whether the current view offers `action` (as its `actions` name them).
    pub fn offers(&self, action: &str) -> bool {
        let actions = self.view.get("actions").and_then(serde_json::Value::as_array);
        actions.is_some_and(|all| {
            all.iter()
                .any(|a| a.as_str().or_else(|| a.get("action").and_then(serde_json::Value::as_str)) == Some(action))
        })
    }
}

/// One trial's place in memory: its state once replayed (`None` before, or after a panic), and
/// when it was last asked for.
struct Entry {
    playing: Mutex<Option<Playing>>,
    used: Mutex<Instant>,
}

/// The trials in memory.
#[derive(Default)]
pub struct Sessions {
    live: Mutex<HashMap<i64, Arc<Entry>>>,
    replays: AtomicU64,
}

/// `done`'s value, or its panic's message as an error.
fn panicked<R>(trial: &Trial, done: std::thread::Result<R>) -> Result<R> {
    done.map_err(|panic| {
        let text =
            panic.downcast_ref::<&str>().map(|s| (*s).to_string()).or_else(|| panic.downcast_ref::<String>().cloned());
        anyhow!("trial {} panicked: {}", trial.public_id, text.unwrap_or_default())
    })
}

impl Sessions {
    /// `f` on trial `trial`'s live state, replayed from `db` first when not in memory; one
    /// replay at a time per trial (other requests for it wait for that one). A panic in the
    /// replay or in `f` is an error and the trial is forgotten: the next request replays it
    /// afresh from the file.
    pub fn with<R>(
        &self,
        design: &Design,
        db: &Mutex<Db>,
        trial: &Trial,
        f: impl FnOnce(&mut Playing) -> R,
    ) -> Result<R> {
        self.with_checked(design, db, trial, f, |_| true)
    }

    /// [`Sessions::with`], the trial forgotten too when `keep` says its memory may no longer
    /// match the file (a step taken whose write failed), before any other request sees it.
    pub fn with_checked<R>(
        &self,
        design: &Design,
        db: &Mutex<Db>,
        trial: &Trial,
        f: impl FnOnce(&mut Playing) -> R,
        keep: impl FnOnce(&R) -> bool,
    ) -> Result<R> {
        let entry = self.entry(trial.id);
        let mut slot = entry.playing.lock().unwrap_or_else(PoisonError::into_inner);
        if slot.is_none() {
            self.replays.fetch_add(1, Ordering::Relaxed);
            let replayed = catch_unwind(AssertUnwindSafe(|| replay(design, db, trial)));
            *slot = Some(panicked(trial, replayed).and_then(|r| r)?);
        }
        let Some(playing) = slot.as_mut() else { bail!("trial {} is not in memory", trial.public_id) };
        let done = panicked(trial, catch_unwind(AssertUnwindSafe(|| f(playing))));
        if !done.as_ref().is_ok_and(keep) {
            *slot = None;
        }
        done
    }

    /// Trial `id`'s entry, made when missing, marked as used now.
    fn entry(&self, id: i64) -> Arc<Entry> {
        let mut live = self.lock();
        let entry = live
            .entry(id)
            .or_insert_with(|| Arc::new(Entry { playing: Mutex::new(None), used: Mutex::new(Instant::now()) }));
        *entry.used.lock().unwrap_or_else(PoisonError::into_inner) = Instant::now();
        entry.clone()
    }

    fn lock(&self) -> MutexGuard<'_, HashMap<i64, Arc<Entry>>> {
        self.live.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Forget trial `trial` (over, or its memory no longer matches the database).
    pub fn drop_trial(&self, trial: i64) {
        self.lock().remove(&trial);
    }

    /// Forget the trials not asked for in `idle`.
    pub fn evict_idle(&self, idle: Duration) {
        self.lock().retain(|_, e| e.used.lock().unwrap_or_else(PoisonError::into_inner).elapsed() < idle);
    }

    /// How many replays were started (the study's tests count them).
    #[cfg(test)]
    pub fn replays(&self) -> u64 {
        self.replays.load(Ordering::Relaxed)
    }

    /// How many trials are in memory.
    #[cfg(test)]
    pub fn in_memory(&self) -> usize {
        self.lock().len()
    }
}

/// Trial `trial` rebuilt from its start and its stored steps, checked against them.
fn replay(design: &Design, db: &Mutex<Db>, trial: &Trial) -> Result<Playing> {
    let (steps, messages) = {
        let db = db::lock(db);
        (db.steps(trial.id)?, db.messages(trial.id)?)
    };
    let clock = Instant::now();
    let mut live = design.live(&trial.plan)?;
    let seed = live.record().seed;
    if seed != trial.seed {
        bail!(
            "trial {} was made with another design (seed {}, the design now gives {seed}): serve it with the study's own --config",
            trial.public_id,
            trial.seed,
        );
    }
    for step in &steps {
        let heard = heard_at(&messages, step.t);
        let done = live.step(&step.action, &heard).with_context(|| format!("replaying step {}", step.t))?;
        if done.assistant_action != step.assistant_action {
            bail!(
                "replaying trial {} diverged at step {}: the assistant did `{}`, the database says `{}`",
                trial.public_id,
                step.t,
                done.assistant_action,
                step.assistant_action
            );
        }
    }
    if !steps.is_empty() {
        eprintln!(
            "trial {} replayed: {} steps in {:.0} ms",
            trial.public_id,
            steps.len(),
            clock.elapsed().as_secs_f64() * 1e3
        );
    }
    Ok(Playing::new(live))
}

/// The symbolic messages the assistant heard at step `t`.
fn heard_at(messages: &[Message], t: u32) -> Vec<String> {
    messages
        .iter()
        .filter(|m| m.sender == Sender::Participant && m.heard_at == Some(t))
        .flat_map(|m| m.symbolic.clone())
        .collect()
}

/// A step taken and stored: the step, and the row ids of the assistant's messages (in order).
pub struct Played {
    /// The step.
    pub step: goma_envs::study::live::LiveStep,
    /// The stored assistant messages.
    pub said: Vec<i64>,
}

/// Why a step was not taken and stored.
#[derive(Debug)]
pub enum PlayError {
    /// The trial refused the step (an action or a message it does not take): the participant's
    /// to mend, nothing was stored.
    Refused(LiveError),
    /// The server failed: the file, or the record.
    Failed(anyhow::Error),
}

impl From<anyhow::Error> for PlayError {
    fn from(e: anyhow::Error) -> Self {
        PlayError::Failed(e)
    }
}

/// Take the participant's `action` in `playing` (trial `trial`), the pending messages heard, and
/// store the step, the assistant's messages in the templates' words; the record too when it
/// ends the trial. On a failed write the caller must drop the trial from memory.
pub fn play(db: &Mutex<Db>, trial: &Trial, playing: &mut Playing, action: &str) -> Result<Played, PlayError> {
    let pending: Vec<Message> = db::lock(db)
        .messages(trial.id)?
        .into_iter()
        .filter(|m| m.sender == Sender::Participant && m.heard_at.is_none())
        .collect();
    let heard: Vec<String> = pending.iter().flat_map(|m| m.symbolic.clone()).collect();
    let view = playing.view.to_string();
    let live = playing.live.as_mut();
    let clock = Instant::now();
    let step = live.step(action, &heard).map_err(PlayError::Refused)?;
    let ms = clock.elapsed().as_secs_f64() * 1e3;
    #[cfg(test)]
    tests::maybe_panic(&trial.public_id);
    let record =
        live.is_done().then(|| serde_json::to_string(&live.record())).transpose().map_err(anyhow::Error::from)?;
    let ids: Vec<i64> = pending.iter().map(|m| m.id).collect();
    let new = NewStep { step: &step, action, view: &view, ms, heard: &ids, record: record.as_deref() };
    let said = db::lock(db).add_step(trial.id, &new)?;
    playing.view = playing.live.view();
    Ok(Played { step, said })
}

/// The trial's state as the participant's page reads it (see `docs/study.md`).
pub fn state(trial: &Trial, playing: &Playing, messages: &[Message]) -> serde_json::Value {
    let live = playing.live();
    let chat: Vec<serde_json::Value> = messages
        .iter()
        .filter(|m| m.sender == Sender::Assistant || m.heard_at.is_some())
        .map(|m| json!({"from": if m.sender == Sender::Assistant { "assistant" } else { "you" }, "text": m.text, "t": m.t}))
        .collect();
    let pending: Vec<&str> = messages
        .iter()
        .filter(|m| m.sender == Sender::Participant && m.heard_at.is_none())
        .map(|m| m.text.as_str())
        .collect();
    json!({
        "id": trial.public_id,
        "domain": live.domain(),
        "label": trial.label,
        "t": live.t(),
        "done": live.is_done(),
        "success": live.success(),
        "steps_limit": live.steps_limit(),
        "goal": live.goal(),
        "chat": chat,
        "pending": pending,
        "has_chat": live.has_chat(),
        "rated": trial.rated,
        "view": playing.view,
    })
}

#[cfg(test)]
pub mod tests {
    use std::sync::Mutex;

    /// Set by a test: the next step of this trial (its public id) panics after the domain took
    /// it, before it is stored.
    pub static PANIC_NEXT_STEP: Mutex<Option<String>> = Mutex::new(None);

    pub fn maybe_panic(trial: &str) {
        let mut armed = PANIC_NEXT_STEP.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        if armed.as_deref() == Some(trial) {
            *armed = None;
            drop(armed);
            panic!("the test hook's panic in a step");
        }
    }
}
