//! The Overcooked episode loop and the methods.
//!
//! Each step both agents observe (their own room), take in last step's messages, speak, and
//! choose an action; the kitchen then steps both actions. Messages arrive at the next step. The
//! episode ends when every recipe is delivered or after [`MAX_STEPS`]. Cost = `L + U + coldness`
//! with `U` the assistant's utterances (the human's answers are not counted).
//!
//! Methods (all team methods share the assistant's planner and belief and differ only in what
//! the assistant says):
//! - `single`: the human alone (seat 0, doors open) does everything;
//! - `no-comm`: the assistant never speaks;
//! - `heur-comm`: the assistant shares an item's stage every time one of its items advances (a
//!   completed sub-goal) and asks about one of the human's unassembled items (round robin) every
//!   [`AgentConfig::ask_every`] steps;
//! - `goma`: GOMA's alignment optimizer ([`super::goma`]) picks at most one utterance a step
//!   (L = 10 particles, C = 0.5 by default);
//! - references, not methods: `oracle` (both agents see the whole kitchen every step) and
//!   `stage-oracle` (both are told the true stage of each other's items every step, for free:
//!   the most any speaker of progress stages can convey, without paying for it).
//!
//! Seeds: the episode seed is derived from the base seed, the level's name and the run
//! ([`goma_core::derive_seed`]); the human, the assistant and GOMA draw from seeds derived from
//! it, so an episode is the same for any number of threads and wherever the level stands in a
//! list. Records carry `coldness` ([`EpisodeRecord::coldness`]); failed episodes count the
//! step limit as their length.

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use goma_core::{derive_seed, seeded_rng, Rng};
use serde::Serialize;

use super::agents::{plates_passed, AgentConfig, Message, ProgressBelief, SimHuman};
use super::goma::GomaAssistant;
use super::kitchen::{Action, Kitchen, Layout};
use super::level::Level;
use super::plan::{Stage, TaskPlan, ASSISTANT, HUMAN};
use super::planner::{action_values, best_action, Ctx};
use super::MAX_STEPS;
use crate::error::KitchenError;
pub use crate::eval::stable_hash;
use crate::eval::{EpisodeRecord, UTTERANCE_COST};

/// The methods of the Overcooked experiment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum OvercookedMethod {
    /// One agent, doors open.
    Single,
    /// Two agents, no messages.
    NoComm,
    /// Shares on every completed sub-goal, asks every k steps.
    HeurComm,
    /// GOMA.
    Goma,
    /// Reference bound, not a method: both agents see each other's progress every step, for free.
    Oracle,
    /// Reference bound, not a method: both agents are told the true stage of each other's items
    /// every step, for free — the most that any speaker of progress stages can convey.
    StageOracle,
}

impl OvercookedMethod {
    /// Every method, in report order.
    pub const ALL: [Self; 6] =
        [Self::Single, Self::NoComm, Self::HeurComm, Self::Goma, Self::Oracle, Self::StageOracle];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Single => "single",
            Self::NoComm => "no-comm",
            Self::HeurComm => "heur-comm",
            Self::Goma => "goma",
            Self::Oracle => "oracle",
            Self::StageOracle => "stage-oracle",
        }
    }
}

impl fmt::Display for OvercookedMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for OvercookedMethod {
    type Err = crate::error::UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .iter()
            .copied()
            .find(|m| m.name() == s)
            .ok_or_else(|| crate::error::UnknownName::new("overcooked method", s, Self::ALL.iter().map(|m| m.name())))
    }
}

/// One step of an episode, for inspection.
#[derive(Debug, Clone, Serialize)]
pub struct StepLog {
    /// Step index.
    pub t: u16,
    /// Actions, by seat.
    pub actions: Vec<String>,
    /// Messages sent this step as `(speaker, symbolic)`.
    pub messages: Vec<(String, String)>,
    /// The true stage of every item after the step, as `<item>_<stage>`.
    pub stages: Vec<String>,
    /// What each seat holds after the step (`-` for nothing).
    pub holding: Vec<String>,
    /// GOMA's best-scored utterances this step as `(symbolic, KL − C)` (empty for other methods).
    pub scores: Vec<(String, f64)>,
}

/// What the assistant says.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Talk {
    /// Nothing.
    Silent,
    /// Heuristic sharing and asking.
    Heuristic,
    /// GOMA.
    Goma,
}

/// The assistant (seat 1).
pub struct Assistant {
    /// Its belief of the human's progress.
    pub belief: ProgressBelief,
    /// Plates it passed.
    pub plates_sent: usize,
    /// What it says.
    pub talk: Talk,
    /// GOMA's mind, for [`Talk::Goma`].
    pub goma: Option<GomaAssistant>,
    last_own: Vec<Stage>,
    next_ask: usize,
    rng: Rng,
}

impl Assistant {
    /// A new assistant.
    pub fn new(plan: &TaskPlan, kitchen: &Kitchen, talk: Talk, config: &AgentConfig, seed: u64) -> Self {
        let goma =
            (talk == Talk::Goma).then(|| GomaAssistant::new(plan, kitchen, &config.goma, derive_seed(seed, &[7])));
        Self {
            belief: ProgressBelief::new(plan, ASSISTANT),
            plates_sent: 0,
            talk,
            goma,
            last_own: plan.stages(kitchen),
            next_ask: 0,
            rng: seeded_rng(seed),
        }
    }

    /// The planner's context.
    pub fn ctx(&self, plan: &TaskPlan, kitchen: &Kitchen) -> Ctx {
        Ctx { world: Some(self.belief.picture(plan, kitchen)), plates_sent: self.plates_sent, order: Vec::new() }
    }

    /// Observe and take in the human's messages.
    pub fn perceive(&mut self, plan: &TaskPlan, kitchen: &Kitchen, heard: &[Message]) {
        self.belief.update(plan, kitchen, &mut self.rng);
        for m in heard {
            if let Message::Share { item, stage } = *m {
                self.belief.hear(item, stage);
            }
        }
    }

    /// What it says this step.
    pub fn speak(&mut self, plan: &TaskPlan, kitchen: &Kitchen, t: u16, ask_every: u32) -> Vec<Message> {
        let truth = plan.stages(kitchen);
        let mut out = Vec::new();
        match self.talk {
            Talk::Silent => {}
            Talk::Heuristic => {
                for j in plan.items_of(ASSISTANT) {
                    if truth[j] != self.last_own[j] {
                        out.push(Message::Share { item: j, stage: truth[j] });
                    }
                }
                if ask_every > 0 && t > 0 && u32::from(t) % ask_every == 0 {
                    let human: Vec<usize> = plan
                        .items_of(HUMAN)
                        .filter(|&j| self.belief.belief.factor(j).prob(Stage::Assembled as usize) < 0.999)
                        .collect();
                    if !human.is_empty() {
                        out.push(Message::Ask { item: human[self.next_ask % human.len()] });
                        self.next_ask += 1;
                    }
                }
            }
            Talk::Goma => {
                if let Some(g) = self.goma.as_mut() {
                    let ctx = Ctx { world: None, plates_sent: self.plates_sent, order: Vec::new() };
                    out.extend(g.step(plan, kitchen, &self.belief, &ctx, t));
                }
            }
        }
        self.last_own = truth;
        out
    }

    /// Its action.
    pub fn act(&mut self, plan: &TaskPlan, kitchen: &Kitchen) -> Action {
        let a = best_action(&action_values(kitchen, plan, ASSISTANT, &self.ctx(plan, kitchen)));
        self.belief.note_action(a);
        a
    }
}

/// The seed of episode `run` of `level` from base seed `seed` (it follows the level's name, not
/// its place in a list).
pub fn episode_seed(level: &Level, run: u32, seed: u64) -> u64 {
    derive_seed(seed, &[stable_hash(level.name()), u64::from(run)])
}

/// The seed of the agent on `seat` in an episode with seed `episode`.
pub fn seat_seed(episode: u64, seat: usize) -> u64 {
    derive_seed(episode, &[seat as u64 + 1])
}

/// Run one episode of `level` with `method`; the episode's seed follows the level's name and
/// `run`, so every method meets the same human for the same level and run.
pub fn run_episode(
    level: &Level,
    method: OvercookedMethod,
    run: u32,
    seed: u64,
    config: &AgentConfig,
) -> Result<(EpisodeRecord, Vec<StepLog>), KitchenError> {
    run_episode_timed(level, method, run, seed, config, None)
}

/// Wall-clock decision times of one episode, in milliseconds per step (for benchmarks only;
/// nothing decides by the clock).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DecisionTimes {
    /// The simulated human's perceive + answer + act, per step.
    pub human_ms: Vec<f64>,
    /// The assistant's perceive + speak + act (GOMA's decision included), per step.
    pub assistant_ms: Vec<f64>,
}

/// [`run_episode`], recording decision times into `times` when given.
pub fn run_episode_timed(
    level: &Level,
    method: OvercookedMethod,
    run: u32,
    seed: u64,
    config: &AgentConfig,
    mut times: Option<&mut DecisionTimes>,
) -> Result<(EpisodeRecord, Vec<StepLog>), KitchenError> {
    let ep_seed = episode_seed(level, run, seed);
    let team = method != OvercookedMethod::Single;
    let mut kitchen = Kitchen::from_layout(Arc::new(Layout::new(level.clone(), if team { 2 } else { 1 })?));
    let plan = TaskPlan::new(&kitchen);
    let mut human = SimHuman::new(&plan, HUMAN, config, seat_seed(ep_seed, HUMAN));
    let talk = match method {
        OvercookedMethod::Single => None,
        OvercookedMethod::NoComm | OvercookedMethod::Oracle | OvercookedMethod::StageOracle => Some(Talk::Silent),
        OvercookedMethod::HeurComm => Some(Talk::Heuristic),
        OvercookedMethod::Goma => Some(Talk::Goma),
    };
    let mut assistant = talk.map(|t| Assistant::new(&plan, &kitchen, t, config, seat_seed(ep_seed, ASSISTANT)));
    // The oracle reference: both agents see the whole kitchen.
    if method == OvercookedMethod::Oracle {
        human.belief.sees_all = true;
        if let Some(a) = assistant.as_mut() {
            a.belief.sees_all = true;
        }
    }
    let mut to_human: Vec<Message> = Vec::new();
    let mut to_assistant: Vec<Message> = Vec::new();
    let mut utterances = 0u32;
    let mut log = Vec::new();
    while !kitchen.is_done() {
        let t = kitchen.step_count();
        let mut messages = Vec::new();
        let clock = std::time::Instant::now();
        human.perceive(&plan, &kitchen, &std::mem::take(&mut to_human));
        if method == OvercookedMethod::StageOracle {
            human.belief.hear_truth(&plan, &kitchen);
        }
        let human_says = human.answers(&plan, &kitchen);
        let mut actions = vec![human.act(&plan, &kitchen)];
        if let Some(ts) = times.as_deref_mut() {
            ts.human_ms.push(clock.elapsed().as_secs_f64() * 1e3);
        }
        let mut assistant_says = Vec::new();
        if let Some(a) = assistant.as_mut() {
            let clock = std::time::Instant::now();
            a.perceive(&plan, &kitchen, &std::mem::take(&mut to_assistant));
            if method == OvercookedMethod::StageOracle {
                a.belief.hear_truth(&plan, &kitchen);
            }
            assistant_says = a.speak(&plan, &kitchen, t, config.ask_every);
            actions.push(a.act(&plan, &kitchen));
            if let Some(ts) = times.as_deref_mut() {
                ts.assistant_ms.push(clock.elapsed().as_secs_f64() * 1e3);
            }
        }
        let outcome = kitchen.step(&actions);
        human.plates_sent += plates_passed(&kitchen, &outcome.events, HUMAN);
        if let Some(a) = assistant.as_mut() {
            a.plates_sent += plates_passed(&kitchen, &outcome.events, ASSISTANT);
        }
        for m in &human_says {
            messages.push(("human".to_string(), m.symbolic(&plan)));
        }
        for m in &assistant_says {
            messages.push(("assistant".to_string(), m.symbolic(&plan)));
        }
        utterances += assistant_says.len() as u32;
        to_assistant = human_says;
        to_human = assistant_says;
        let stages = plan.stages(&kitchen);
        log.push(StepLog {
            t,
            actions: actions.iter().map(ToString::to_string).collect(),
            messages,
            stages: stages.iter().enumerate().map(|(j, s)| format!("{}_{}", plan.items[j].name, s.name())).collect(),
            holding: kitchen
                .agents()
                .iter()
                .map(|a| a.holding.map_or_else(|| "-".to_string(), |o| o.to_string()))
                .collect(),
            scores: assistant.as_ref().and_then(|a| a.goma.as_ref()).map(|g| g.last_scores.clone()).unwrap_or_default(),
        });
    }
    let success = kitchen.all_delivered();
    let steps = if success { u32::from(kitchen.step_count()) } else { u32::from(MAX_STEPS) };
    let coldness = f64::from(kitchen.coldness());
    let record = EpisodeRecord {
        domain: "overcooked".into(),
        scenario: level.name().to_string(),
        method: method.name().into(),
        run,
        seed: ep_seed,
        steps,
        utterances,
        cost: f64::from(steps) + UTTERANCE_COST * f64::from(utterances) + coldness,
        success,
        coldness: Some(coldness),
    };
    Ok((record, log))
}

/// The methods an evaluation runs when none are named (the Overcooked references are left out).
pub const DEFAULT_METHODS: &str = "single,no-comm,heur-comm,goma";

/// Evaluate `methods` (their CLI names) on `levels`, `runs` runs each, on the current rayon
/// pool — what `goma eval overcooked` runs. `progress` is called after every episode.
pub fn evaluate(
    levels: &[Level],
    methods: &[String],
    runs: u32,
    seed: u64,
    config: &AgentConfig,
    progress: &(dyn Fn() + Sync),
) -> Result<crate::eval::Batch, crate::eval::BatchError> {
    let names: Vec<String> = levels.iter().map(|l| l.name().to_string()).collect();
    crate::eval::run_batch("overcooked", &names, methods, OvercookedMethod::Single, runs, progress, |s, m, r| {
        run_episode(&levels[s], m, r, seed, config).map(|(rec, _)| rec)
    })
}
