//! The trials being played, kept in memory: each one's [`Live`] behind its own lock, rebuilt
//! from the database when it is not there (after a restart, or after a write failed) by replaying
//! its stored steps and the messages heard at each — the episodes are deterministic, and a replay
//! that would differ from what was stored is an error, never a silent change.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use anyhow::{bail, Context, Result};
use goma_envs::live::Live;
use serde_json::json;

use super::db::{Db, Message, NewStep, Trial};
use super::design::Design;
use super::translator::Translator;

/// A live trial, locked while a step runs.
pub type Slot = Arc<Mutex<Playing>>;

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
}

impl std::ops::Deref for Playing {
    type Target = dyn Live;

    fn deref(&self) -> &(dyn Live + 'static) {
        self.live.as_ref()
    }
}

/// The trials in memory.
#[derive(Default)]
pub struct Sessions {
    live: Mutex<HashMap<i64, Slot>>,
}

impl Sessions {
    /// Trial `trial`'s live state, replayed from `db` when not in memory.
    pub fn get(&self, design: &Design, db: &Mutex<Db>, trial: &Trial) -> Result<Slot> {
        if let Some(slot) = self.live.lock().expect("sessions lock").get(&trial.id) {
            return Ok(slot.clone());
        }
        let (steps, messages) = {
            let db = db.lock().expect("db lock");
            (db.steps(trial.id)?, db.messages(trial.id)?)
        };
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
        let slot: Slot = Arc::new(Mutex::new(Playing::new(live)));
        Ok(self.live.lock().expect("sessions lock").entry(trial.id).or_insert(slot).clone())
    }

    /// Forget trial `trial` (over, or its memory no longer matches the database).
    pub fn drop_trial(&self, trial: i64) {
        self.live.lock().expect("sessions lock").remove(&trial);
    }
}

/// The symbolic messages the assistant heard at step `t`.
fn heard_at(messages: &[Message], t: u32) -> Vec<String> {
    messages
        .iter()
        .filter(|m| m.sender == "participant" && m.heard_at == Some(t))
        .flat_map(|m| m.symbolic.clone())
        .collect()
}

/// Take the participant's `action` in `live` (trial `trial`), the pending messages heard, and
/// store the step (the assistant's messages as `translator` says them); the record too when it ends the trial. On a failed write the caller must
/// drop the trial from memory.
pub fn play(
    db: &Mutex<Db>,
    translator: &Translator,
    trial: &Trial,
    playing: &mut Playing,
    action: &str,
) -> Result<goma_envs::live::LiveStep> {
    let pending: Vec<Message> = db
        .lock()
        .expect("db lock")
        .messages(trial.id)?
        .into_iter()
        .filter(|m| m.sender == "participant" && m.heard_at.is_none())
        .collect();
    let heard: Vec<String> = pending.iter().flat_map(|m| m.symbolic.clone()).collect();
    let view = playing.view.to_string();
    let live = playing.live.as_mut();
    let clock = std::time::Instant::now();
    let mut step = live.step(action, &heard)?;
    let ms = clock.elapsed().as_secs_f64() * 1e3;
    for said in &mut step.assistant_says {
        said.text = translator.say(live.domain(), &said.symbolic, &said.text);
    }
    let record = live.is_done().then(|| serde_json::to_string(&live.record())).transpose()?;
    let ids: Vec<i64> = pending.iter().map(|m| m.id).collect();
    let new = NewStep { step: &step, action, view: &view, ms, heard: &ids, record: record.as_deref() };
    db.lock().expect("db lock").add_step(trial.id, &new)?;
    playing.view = playing.live.view();
    Ok(step)
}

/// The trial's state as the participant's page reads it (see `docs/study.md`).
pub fn state(trial: &Trial, playing: &Playing, messages: &[Message]) -> serde_json::Value {
    let live = playing.live();
    let chat: Vec<serde_json::Value> = messages
        .iter()
        .filter(|m| m.sender == "assistant" || m.heard_at.is_some())
        .map(|m| json!({"from": if m.sender == "assistant" { "assistant" } else { "you" }, "text": m.text, "t": m.t}))
        .collect();
    let pending: Vec<&str> = messages
        .iter()
        .filter(|m| m.sender == "participant" && m.heard_at.is_none())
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
