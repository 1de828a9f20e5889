//! The Overcooked methods and the batch runner: a short loop over the step API
//! ([`super::env`]).
//!
//! Each step both agents observe (their own room), take in last step's messages, speak, and
//! choose an action; the kitchen then steps both actions. Messages arrive at the next step. The
//! episode ends when every recipe is delivered or after [`MAX_STEPS`]. Cost = `L + U + coldness`
//! with `U` the assistant's utterances (the human's answers are not counted).
//!
//! Methods (all team methods share the assistant's planner and belief and differ only in what
//! the assistant says, its [`Speaker`], chosen by [`OvercookedMethod::speaker`]):
//! - `single`: the human alone (seat 0, doors open) does everything;
//! - `no-comm`: the assistant never speaks;
//! - `heur-comm`: the assistant shares an item's stage every time one of its items advances (a
//!   completed sub-goal) and asks about one of the human's unassembled items (round robin) every
//!   [`KitchenConfig::ask_every`] steps;
//! - `goma`: GOMA's alignment optimizer ([`super::goma`]) picks at most one utterance a step
//!   (L = 10 particles, C = 0.5 by default);
//! - `goma-value`: the same mind, particles and candidate utterances, each scored by the team
//!   cost (steps + coldness) the shared planner predicts it saves, less the 1 it costs
//!   ([`super::goma::Scoring::Value`]);
//! - references, not methods: `oracle` (both agents see the whole kitchen every step) and
//!   `stage-oracle` (both are told the true stage of each other's items every step, for free:
//!   the most any speaker of progress stages can convey, without paying for it): silent
//!   assistants with an [`Insight`] granted to both agents ([`OvercookedMethod::insight`]);
//!   `stage-teller` reads the simulated human and tells it a true stage of the assistant's
//!   items whenever that would change its next action, paying 1 per message; `joint-optimal`
//!   plays both seats itself, one plan of every agent's moves searched together over the true
//!   kitchen ([`super::joint`]): the optimum, a floor under every team, when its record says
//!   `"bound": "exact"`.
//!
//! Seeds: the episode seed is derived from the base seed, the level's name and the run
//! ([`goma_core::derive_seed`]); the human, the assistant and GOMA draw from seeds derived from
//! it, so an episode is the same for any number of threads and wherever the level stands in a
//! list. Records carry `coldness` ([`EpisodeRecord::coldness`]); failed episodes count the
//! step limit as their length.

use std::collections::BTreeMap;
use std::sync::OnceLock;

use goma_core::derive_seed;
use serde::Serialize;

use super::agents::{KitchenConfig, KitchenMessage};
use super::env::{Insight, KitchenAssistantPolicy, KitchenHumanPolicy, KitchenWorld};
use super::goma::{GomaAssistant, Scoring};
use super::joint::{self, JointPlan};
use super::kitchen::{Action, Kitchen};
use super::level::Level;
use super::speaker::{HeuristicSpeaker, Silent, Speaker};
use super::work::{ASSISTANT, HUMAN};
use super::MAX_STEPS;
pub use crate::experiment::eval::stable_hash;
use crate::experiment::eval::{episode_seed, EpisodeRecord, UTTERANCE_COST};
use crate::experiment::step_log::{sent, AgentStep, SentMessage, StepLog};
use crate::overcooked::error::KitchenError;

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
    /// GOMA-value: GOMA's mind and candidates, utterances scored by the team cost they save.
    GomaValue,
    /// Reference bound, not a method: both agents see each other's progress every step, for free.
    Oracle,
    /// Reference bound, not a method: both agents are told the true stage of each other's items
    /// every step, for free — the most that any speaker of progress stages can convey.
    StageOracle,
    /// Reference bound, not a method: reads the human and tells it the true stage of one of the
    /// assistant's items whenever that would change its next action, paying 1 per message
    /// ([`super::speaker::StageTeller`]).
    StageTeller,
    /// Reference bound, not a method: both seats played by one plan, every agent's moves
    /// searched together over the true kitchen ([`super::joint`]), no messages: the fewest
    /// `steps + coldness` any team can take (when its record says `"bound": "exact"`).
    JointOptimal,
}

impl OvercookedMethod {
    /// Every method, in report order.
    pub const ALL: [Self; 9] = [
        Self::Single,
        Self::NoComm,
        Self::HeurComm,
        Self::Goma,
        Self::GomaValue,
        Self::Oracle,
        Self::StageOracle,
        Self::StageTeller,
        Self::JointOptimal,
    ];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Single => "single",
            Self::NoComm => "no-comm",
            Self::HeurComm => "heur-comm",
            Self::Goma => "goma",
            Self::GomaValue => "goma-value",
            Self::Oracle => "oracle",
            Self::StageOracle => "stage-oracle",
            Self::StageTeller => "stage-teller",
            Self::JointOptimal => "joint-optimal",
        }
    }

    /// Whether it needs the simulated human itself: its assistant reads the human's mind
    /// (`stage-teller`), or it plays the human's seat too (`joint-optimal`). A reference: no
    /// assistant one can drive from outside.
    pub fn reads_the_human(self) -> bool {
        matches!(self, Self::StageTeller | Self::JointOptimal)
    }
}

impl OvercookedMethod {
    /// The assistant's speaker for this method, seeded with the assistant's seat seed (`None`
    /// for `single`, which has no assistant): the one place a method chooses what is said.
    pub fn speaker(self, world: &KitchenWorld, config: &KitchenConfig, seed: u64) -> Option<Box<dyn Speaker>> {
        let plan = world.plan();
        match self {
            Self::Single => None,
            Self::NoComm | Self::Oracle | Self::StageOracle | Self::JointOptimal => Some(Box::new(Silent)),
            Self::StageTeller => Some(Box::new(super::speaker::StageTeller)),
            Self::HeurComm => Some(Box::new(HeuristicSpeaker::new(plan, world.kitchen(), config))),
            Self::Goma | Self::GomaValue => {
                let scoring = if self == Self::Goma { Scoring::Kl } else { Scoring::Value };
                Some(Box::new(GomaAssistant::new(plan, world.kitchen(), config, scoring, derive_seed(seed, &[7]))))
            }
        }
    }

    /// What the runner grants both agents beyond their own room (the references' advantage).
    pub fn insight(self) -> Insight {
        match self {
            Self::Oracle => Insight::SeesAll,
            Self::StageOracle => Insight::StageTruth,
            Self::Single
            | Self::NoComm
            | Self::HeurComm
            | Self::Goma
            | Self::GomaValue
            | Self::StageTeller
            | Self::JointOptimal => Insight::None,
        }
    }
}

crate::experiment::eval::method_names!(OvercookedMethod, "overcooked method");

/// One step of an Overcooked episode (see [`crate::experiment::step_log`] for the shape both domains share).
pub type KitchenStepLog = StepLog<StageBelief, KitchenState>;

/// The Overcooked `belief` of a step: the recipe is known, so what the assistant believes is
/// how far the human's items are.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StageBelief {
    /// Per item of the human's room, each stage of non-zero probability, with it.
    pub stages: BTreeMap<String, BTreeMap<&'static str, f64>>,
}

/// The Overcooked `state` of a step: facts of the kitchen after it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct KitchenState {
    /// The true stage of every item (`fresh`, `held`, `cooking`, `ready`, `assembled`).
    pub stages: BTreeMap<String, &'static str>,
    /// The coldness of the dishes delivered so far.
    pub coldness: u32,
}

/// The seed of the agent on `seat` in an episode with seed `episode`.
pub(crate) fn seat_seed(episode: u64, seat: usize) -> u64 {
    derive_seed(episode, &[seat as u64 + 1])
}

/// Run one episode of `level` with `method`; the episode's seed follows the level's name and
/// `run`, so every method meets the same human for the same level and run.
pub fn run_episode(
    level: &Level,
    method: OvercookedMethod,
    run: u32,
    seed: u64,
    config: &KitchenConfig,
) -> Result<(EpisodeRecord, Vec<KitchenStepLog>), KitchenError> {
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
    config: &KitchenConfig,
    times: Option<&mut DecisionTimes>,
) -> Result<(EpisodeRecord, Vec<KitchenStepLog>), KitchenError> {
    play(level, method, run, seed, config, times, &mut |_, _| {})
}

/// What [`run_episode_watched`] calls: the world at the start (`None`), then after each step
/// with that step's log.
pub type StepWatcher<'a> = dyn FnMut(&KitchenWorld, Option<&KitchenStepLog>) + 'a;

/// [`run_episode`], showing `watch` the world at the start and after every step (the same
/// episode, step for step: for pictures of it).
pub fn run_episode_watched(
    level: &Level,
    method: OvercookedMethod,
    run: u32,
    seed: u64,
    config: &KitchenConfig,
    watch: &mut StepWatcher<'_>,
) -> Result<(EpisodeRecord, Vec<KitchenStepLog>), KitchenError> {
    play(level, method, run, seed, config, None, watch)
}

/// The episode loop behind [`run_episode_timed`] and [`run_episode_watched`].
fn play(
    level: &Level,
    method: OvercookedMethod,
    run: u32,
    seed: u64,
    config: &KitchenConfig,
    mut times: Option<&mut DecisionTimes>,
    watch: &mut StepWatcher<'_>,
) -> Result<(EpisodeRecord, Vec<KitchenStepLog>), KitchenError> {
    let ep_seed = episode_seed(level.name(), run, seed);
    if method == OvercookedMethod::JointOptimal {
        let plan = joint::plan(&Kitchen::new(level, 2)?, joint::BUDGET);
        return play_plan(level, run, ep_seed, &plan, watch);
    }
    let team = method != OvercookedMethod::Single;
    let mut world = KitchenWorld::new(level, if team { 2 } else { 1 })?;
    let mut human = KitchenHumanPolicy::new(&world, HUMAN, config, ep_seed)?.with_insight(method.insight());
    let mut assistant = KitchenAssistantPolicy::with_insight(&world, method, config, ep_seed);
    let (mut to_human, mut to_assistant) = (Vec::new(), Vec::new());
    let mut utterances = 0u32;
    let mut log = Vec::new();
    watch(&world, None);
    while !world.is_done() {
        let t = world.t();
        let seat = HumanSeat::Simulated { human: &mut human, heard: &to_human };
        let step = team_step(&mut world, seat, assistant.as_mut(), &to_assistant, times.as_deref_mut())?;
        let messages = sent(world.symbolic(&step.human_says), world.symbolic(&step.assistant_says));
        utterances += step.assistant_says.len() as u32;
        let logged = step_log(&world, t, &step.actions, messages, assistant.as_ref());
        to_assistant = step.human_says;
        to_human = step.assistant_says;
        watch(&world, Some(&logged));
        log.push(logged);
    }
    Ok((record(&world, method, run, ep_seed, utterances), log))
}

/// An episode of `joint-optimal`: both seats play `plan` (then stay, should it end before the
/// dishes are delivered); nothing is said.
fn play_plan(
    level: &Level,
    run: u32,
    ep_seed: u64,
    plan: &JointPlan,
    watch: &mut StepWatcher<'_>,
) -> Result<(EpisodeRecord, Vec<KitchenStepLog>), KitchenError> {
    let mut world = KitchenWorld::new(level, 2)?;
    let mut log = Vec::new();
    watch(&world, None);
    let stay = vec![Action::Stay; 2];
    let mut steps = plan.steps.iter();
    while !world.is_done() {
        let t = world.t();
        let actions = steps.next().unwrap_or(&stay);
        world.step(actions)?;
        let logged = step_log(&world, t, actions, Vec::new(), None);
        watch(&world, Some(&logged));
        log.push(logged);
    }
    let mut rec = record(&world, OvercookedMethod::JointOptimal, run, ep_seed, 0);
    rec.bound = Some(plan.bound);
    Ok((rec, log))
}

/// What one team step did: both actions and what each agent said.
pub(crate) struct TeamStep {
    /// Each seat's action.
    pub actions: Vec<Action>,
    /// The human's messages (they reach the assistant at the next step).
    pub human_says: Vec<KitchenMessage>,
    /// The assistant's messages (they reach the human at the next step).
    pub assistant_says: Vec<KitchenMessage>,
}

/// Who is in the human's seat for a step.
pub(crate) enum HumanSeat<'h> {
    /// The simulated human, taking in `heard` (the assistant's messages of the last step); a
    /// speaker that reads the human is shown it.
    Simulated {
        /// Its policy.
        human: &'h mut KitchenHumanPolicy,
        /// What it hears.
        heard: &'h [KitchenMessage],
    },
    /// A person, who chose this action and whose chat is the assistant's `to_assistant`.
    Person(Action),
}

/// One step of the team in the kitchen's order, the one every loop over the step API takes
/// (the batch runner, GOMA-value's play-outs, a person's trial): the human's seat chooses; the
/// assistant takes in `to_assistant`, looks, speaks (a speaker that reads the simulated human
/// is shown it) and chooses; the kitchen steps both. Decision times go into `times` when given.
pub(crate) fn team_step(
    world: &mut KitchenWorld,
    seat: HumanSeat<'_>,
    assistant: Option<&mut KitchenAssistantPolicy>,
    to_assistant: &[KitchenMessage],
    mut times: Option<&mut DecisionTimes>,
) -> Result<TeamStep, KitchenError> {
    let (h, human_says, mind) = match seat {
        HumanSeat::Simulated { human, heard } => {
            let clock = std::time::Instant::now();
            let (h, says) = human.step(world, heard);
            if let Some(ts) = times.as_deref_mut() {
                ts.human_ms.push(clock.elapsed().as_secs_f64() * 1e3);
            }
            (h, says, Some(&*human))
        }
        HumanSeat::Person(h) => (h, Vec::new(), None),
    };
    let mut actions = vec![h];
    let mut assistant_says = Vec::new();
    if let Some(a) = assistant {
        let clock = std::time::Instant::now();
        let (act, says) = a.step_reading(world, to_assistant, mind.map(KitchenHumanPolicy::human));
        actions.push(act);
        assistant_says = says;
        if let Some(ts) = times {
            ts.assistant_ms.push(clock.elapsed().as_secs_f64() * 1e3);
        }
    }
    world.step(&actions)?;
    Ok(TeamStep { actions, human_says, assistant_says })
}

/// The log of step `t` of `world` (just stepped with `actions`).
fn step_log(
    world: &KitchenWorld,
    t: u16,
    actions: &[Action],
    messages: Vec<SentMessage>,
    assistant: Option<&KitchenAssistantPolicy>,
) -> KitchenStepLog {
    let (plan, kitchen) = (world.plan(), world.kitchen());
    let agent = |seat: usize, action: &Action| AgentStep {
        action: Some(action.to_string()),
        error: None,
        holding: kitchen.agents()[seat].holding.map(|o| o.names()).unwrap_or_default(),
    };
    let stages = plan.stages(kitchen);
    StepLog {
        t: u32::from(t),
        human: agent(HUMAN, &actions[HUMAN]),
        assistant: actions.get(ASSISTANT).map(|a| agent(ASSISTANT, a)),
        messages,
        goal: world.level().recipes().iter().map(|r| r.name().to_string()).collect(),
        belief: assistant.map(|a| StageBelief { stages: a.stage_belief(plan) }),
        scores: assistant.map(|a| a.last_scores().to_vec()).unwrap_or_default(),
        state: KitchenState {
            stages: stages.iter().enumerate().map(|(j, s)| (plan.items[j].name.clone(), s.name())).collect(),
            coldness: kitchen.coldness(),
        },
    }
}

/// The record of a finished episode.
pub(crate) fn record(
    world: &KitchenWorld,
    method: OvercookedMethod,
    run: u32,
    seed: u64,
    utterances: u32,
) -> EpisodeRecord {
    let kitchen = world.kitchen();
    let success = kitchen.all_delivered();
    let steps = if success { u32::from(kitchen.step_count()) } else { u32::from(MAX_STEPS) };
    let coldness = f64::from(kitchen.coldness());
    EpisodeRecord {
        domain: "overcooked".into(),
        scenario: world.level().name().to_string(),
        method: method.name().into(),
        run,
        seed,
        steps,
        utterances,
        cost: f64::from(steps) + UTTERANCE_COST * f64::from(utterances) + coldness,
        success,
        coldness: Some(coldness),
        failure: (!success).then(|| {
            let (delivered, dishes) = (kitchen.delivered().len(), kitchen.level().recipes().len());
            format!("step limit {MAX_STEPS} reached with {delivered} of {dishes} dishes delivered")
        }),
        bound: None,
    }
}

/// The methods an evaluation runs when none are named (the Overcooked references are left out).
pub const DEFAULT_METHODS: &[&str] = &["single", "no-comm", "heur-comm", "goma"];

/// Evaluate `methods` (their CLI names) on `levels`, `runs` runs each, on the current rayon
/// pool — what `goma eval overcooked` runs, under `control` ([`crate::experiment::eval::Control`]).
pub fn evaluate(
    levels: &[Level],
    methods: &[String],
    runs: u32,
    seed: u64,
    config: &KitchenConfig,
    control: &crate::experiment::eval::Control<'_>,
) -> Result<crate::experiment::eval::Batch, crate::experiment::eval::BatchError<KitchenError>> {
    let names: Vec<String> = levels.iter().map(|l| l.name().to_string()).collect();
    // joint-optimal plays the same plan in every run of a level: searched once.
    let plans: Vec<OnceLock<JointPlan>> = levels.iter().map(|_| OnceLock::new()).collect();
    crate::experiment::eval::run_batch("overcooked", &names, methods, runs, control, |s, m, r| {
        if m != OvercookedMethod::JointOptimal {
            return run_episode(&levels[s], m, r, seed, config).map(|(rec, _)| rec);
        }
        let kitchen = Kitchen::new(&levels[s], 2)?;
        let plan = plans[s].get_or_init(|| joint::plan(&kitchen, joint::BUDGET));
        play_plan(&levels[s], r, episode_seed(levels[s].name(), r, seed), plan, &mut |_, _| {}).map(|(rec, _)| rec)
    })
}
