//! The household episode runner and its methods: both agents observe, speak and act once per
//! step; messages arrive at the next step; the episode ends when the goal holds or after 100
//! steps. The loop is the step API's ([`super::env`]), with the simulated human shown to a
//! speaker that reads it.

use std::collections::BTreeMap;

use serde::Serialize;

use super::agents::HouseholdConfig;
use super::assistant::{DecisionSnapshot, Helper};
use super::env::{AssistantPolicy, GoalProbability, HumanPolicy, MindReport, World};
use super::episode::Episode;
use super::executor::ScriptLine;
use super::goal::goal_classes;
use super::graph::{NodeId, SceneGraph, ASSISTANT_ID, HUMAN_ID};
use super::layout::Layout;
use super::message::Message;
use super::plan::SEAT_IDS;
use super::speaker::{self, Speaker};
use crate::experiment::eval::{episode_seed, EpisodeRecord};
use crate::experiment::step_log::{sent, AgentStep, StepLog};

/// Step limit of a household episode.
pub const MAX_STEPS: u32 = 100;

pub use crate::experiment::eval::{stable_hash, UTTERANCE_COST};

/// The methods of the household domain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum HouseholdMethod {
    /// The human alone does the whole goal.
    Single,
    /// The assistant joins after the initial request, infers the goal and helps; no messages.
    NoComm,
    /// Shares, with probability 0.5 a step, a random known location the human has not seen.
    GoalAgnostic,
    /// An LLM-free stand-in for CoELA: reports findings and progress on its own sub-goal.
    Coela,
    /// GOMA: KL-scored sharing and requesting.
    Goma,
    /// GOMA-value (beyond the paper): GOMA's candidates scored by the team cost the shared
    /// planner expects them to save, less their cost.
    GomaValue,
    /// Reference bound, not a real assistant: reads the human's goal, belief and guesses and
    /// tells it, one a step, where an object it lacks is (see [`super::speaker::Oracle`]).
    Oracle,
}

impl HouseholdMethod {
    /// Every method, in report order.
    pub const ALL: [Self; 7] =
        [Self::Single, Self::NoComm, Self::GoalAgnostic, Self::Coela, Self::Goma, Self::GomaValue, Self::Oracle];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Single => "single",
            Self::NoComm => "no-comm",
            Self::GoalAgnostic => "goal-agnostic",
            Self::Coela => "coela",
            Self::Goma => "goma",
            Self::GomaValue => "goma-value",
            Self::Oracle => "oracle",
        }
    }

    /// Whether an assistant takes part.
    pub fn is_team(self) -> bool {
        !matches!(self, Self::Single)
    }

    /// The assistant's speaker under this method (None for `single`, which has no assistant):
    /// the one place a method becomes a way of speaking.
    pub fn speaker(self, layout: &Layout, graph: &SceneGraph, helper: &Helper, seed: u64) -> Option<Box<dyn Speaker>> {
        Some(match self {
            Self::Single => return None,
            Self::NoComm => Box::new(speaker::Silent),
            Self::GoalAgnostic => {
                Box::new(speaker::GoalAgnostic::new(layout, graph, helper.config.assistant_p_known, seed))
            }
            Self::Coela => Box::new(speaker::Coela::new(layout, helper)),
            Self::Goma => Box::<speaker::Goma>::default(),
            Self::GomaValue => Box::<speaker::GomaValue>::default(),
            Self::Oracle => Box::new(speaker::Oracle),
        })
    }
}

crate::experiment::eval::method_names!(HouseholdMethod, "household method");

/// One step of a household episode (see [`crate::experiment::step_log`] for the shape both domains share).
pub type HouseholdStepLog = StepLog<GoalBelief, HouseholdState>;

/// The household `belief` of a step: the assistant's belief about the human's goal.
#[derive(Debug, Clone, Serialize)]
pub struct GoalBelief {
    /// The predicates the human asked for (empty until it has asked).
    pub request: Vec<String>,
    /// The predicates it believes the goal holds beyond them.
    pub inferred: Vec<String>,
    /// The [`LIKELIEST_GOALS`] likeliest goal hypotheses, most probable first (none before the
    /// request).
    pub goals: Vec<GoalProbability>,
}

/// How many goal hypotheses a step's [`GoalBelief`] lists.
pub const LIKELIEST_GOALS: usize = 3;

/// The household `state` of a step: facts of the world after it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct HouseholdState {
    /// The room each agent is in, `class(id)`: `human`, and `assistant` when there is one.
    pub rooms: BTreeMap<&'static str, String>,
    /// Per predicate of the true goal, how many objects satisfy it now.
    pub progress: BTreeMap<String, u32>,
}

/// Run one household episode. The episode's seed is derived from `seed`, the episode's name and
/// `run`, so every method sees the same human for the same scenario and run, wherever the
/// scenario stands in a list. (`scenario` is kept for callers that number their scenarios.)
pub fn run_episode(
    episode: &Episode,
    scenario: usize,
    method: HouseholdMethod,
    run: u32,
    seed: u64,
    config: &HouseholdConfig,
) -> (EpisodeRecord, Vec<HouseholdStepLog>) {
    let _ = scenario;
    run_episode_with(episode, method, run, seed, config, &mut |_, _| {})
}

/// The assistant just before it speaks at a step, for benchmarks and inspection.
pub type AssistantHook<'h> = dyn FnMut(&World, &AssistantPolicy) + 'h;

/// [`run_episode`] with a hook called every step, before the assistant speaks: a loop of the
/// step API ([`World`], [`HumanPolicy`], [`AssistantPolicy`]), the one the Python classes call,
/// with the simulated human shown to a speaker that reads it (the `oracle`).
pub fn run_episode_with(
    episode: &Episode,
    method: HouseholdMethod,
    run: u32,
    seed: u64,
    config: &HouseholdConfig,
    hook: &mut AssistantHook<'_>,
) -> (EpisodeRecord, Vec<HouseholdStepLog>) {
    play(episode, method, run, seed, config, hook, &mut |_, _| {})
}

/// What a watcher is shown: the world at the start (`None`), then after each step with that
/// step's log.
pub type StepWatcher<'w> = dyn FnMut(&World, Option<&HouseholdStepLog>) + 'w;

/// [`run_episode`] showing `watch` the world at the start and after every step (for pictures).
pub fn run_episode_watched(
    episode: &Episode,
    method: HouseholdMethod,
    run: u32,
    seed: u64,
    config: &HouseholdConfig,
    watch: &mut StepWatcher<'_>,
) -> (EpisodeRecord, Vec<HouseholdStepLog>) {
    play(episode, method, run, seed, config, &mut |_, _| {}, watch)
}

/// The episode loop of [`run_episode_with`] and [`run_episode_watched`].
fn play(
    episode: &Episode,
    method: HouseholdMethod,
    run: u32,
    seed: u64,
    config: &HouseholdConfig,
    hook: &mut AssistantHook<'_>,
    watch: &mut StepWatcher<'_>,
) -> (EpisodeRecord, Vec<HouseholdStepLog>) {
    let mut world = World::new(episode.clone());
    let ep_seed = episode_seed(&episode.name, run, seed);
    let mut human = if method.is_team() {
        HumanPolicy::with_assistant(&world, config, ep_seed)
    } else {
        HumanPolicy::new(&world, config, ep_seed)
    };
    let mut assistant = AssistantPolicy::of_method(&world, method, config, ep_seed);
    let (mut to_human, mut to_assistant) = (Vec::new(), Vec::new());
    let mut utterances = 0u32;
    let mut log = Vec::new();
    watch(&world, None);
    while !world.is_done() {
        let t = world.t;
        let seat = HumanSeat::Simulated { human: &mut human, heard: &to_human };
        let step = team_step(&mut world, seat, assistant.as_mut(), &to_assistant, hook);
        utterances += step.assistant_says.len() as u32;
        log.push(step_log(t, &world, step.errors, &step.human_says, &step.assistant_says, assistant.as_ref()));
        watch(&world, log.last());
        to_assistant = step.human_says;
        to_human = step.assistant_says;
    }
    (record(&world, method, run, ep_seed, utterances), log)
}

/// What one team step did: each seat's line, its failure message and what each agent said.
pub(crate) struct TeamStep {
    /// Each seat's line (`None`: nothing).
    pub lines: [Option<ScriptLine>; 2],
    /// Each seat's failure message (`None`: it did it, or did nothing).
    pub errors: [Option<String>; 2],
    /// The human's messages (they reach the assistant at the next step).
    pub human_says: Vec<Message>,
    /// The assistant's messages (they reach the human at the next step).
    pub assistant_says: Vec<Message>,
}

/// Who is in the human's seat for a step.
pub(crate) enum HumanSeat<'h> {
    /// The simulated human, taking in `heard` (the assistant's messages of the last step); a
    /// speaker that reads the human is shown it.
    Simulated {
        /// Its policy.
        human: &'h mut HumanPolicy,
        /// What it hears.
        heard: &'h [Message],
    },
    /// A person, who chose `line` and whose chat is the assistant's `to_assistant`.
    Person(Option<ScriptLine>),
}

/// One step of the team in the household's order, the one every loop over the step API
/// takes (the batch runner, GOMA-value's play-outs, a person's trial): the human's seat
/// chooses; the assistant takes in `to_assistant`, perceives, is shown to `hook`, speaks and
/// chooses (seeing the human's choice); the world does both, the human first; the assistant
/// takes in the outcomes.
pub(crate) fn team_step(
    world: &mut World,
    seat: HumanSeat<'_>,
    assistant: Option<&mut AssistantPolicy>,
    to_assistant: &[Message],
    hook: &mut AssistantHook<'_>,
) -> TeamStep {
    let (h, human_says, mind) = match seat {
        HumanSeat::Simulated { human, heard } => {
            let (line, says) = human.step_line(world, heard);
            (line, says, Some(&*human))
        }
        HumanSeat::Person(line) => (line, Vec::new(), None),
    };
    let Some(p) = assistant else {
        let errors = world.step_lines([h.clone(), None]);
        return TeamStep { lines: [h, None], errors, human_says, assistant_says: Vec::new() };
    };
    p.listen(world, to_assistant);
    p.perceive(world);
    hook(world, p);
    let (a, assistant_says) = p.respond_line(world, h.as_ref(), mind.map(HumanPolicy::human));
    let errors = world.step_lines([h.clone(), a.clone()]);
    p.take_outcomes(world);
    TeamStep { lines: [h, a], errors, human_says, assistant_says }
}

/// The record of `world`'s episode as it stands, played by `method` in run `run` with the
/// episode seed `seed`, its assistant having said `utterances` messages.
pub(crate) fn record(world: &World, method: HouseholdMethod, run: u32, seed: u64, utterances: u32) -> EpisodeRecord {
    let steps = world.t;
    let success = world.goal_satisfied();
    EpisodeRecord {
        domain: "household".into(),
        scenario: world.episode.name.clone(),
        method: method.name().into(),
        run,
        seed,
        steps,
        utterances,
        cost: f64::from(steps) + UTTERANCE_COST * f64::from(utterances),
        success,
        coldness: None,
        failure: (!success).then(|| world.shortfall()),
        bound: None,
    }
}

/// The log of step `t`, just taken in `world`.
fn step_log(
    t: u32,
    world: &World,
    errors: [Option<String>; 2],
    human_says: &[Message],
    assistant_says: &[Message],
    assistant: Option<&AssistantPolicy>,
) -> HouseholdStepLog {
    let graph = &world.graph;
    let name = |id: NodeId| graph.node(id).map_or_else(|| id.to_string(), |n| format!("{}({id})", n.class_name));
    let [human_error, assistant_error] = errors;
    let agent = |seat: usize, error| AgentStep {
        action: world.last[seat].0.as_ref().map(ToString::to_string),
        error,
        holding: graph.held_by(SEAT_IDS[seat]).into_iter().map(name).collect(),
    };
    let symbolic = |says: &[Message]| says.iter().map(Message::symbolic).collect();
    let seats = if assistant.is_some() { 2 } else { 1 };
    let goal = &world.episode.goal;
    let state = HouseholdState {
        rooms: [("human", HUMAN_ID), ("assistant", ASSISTANT_ID)]
            .into_iter()
            .take(seats)
            .filter_map(|(who, id)| graph.room_of(id).map(|r| (who, name(r))))
            .collect(),
        progress: goal.iter().map(|p| (p.to_string(), p.satisfied_count(graph))).collect(),
    };
    StepLog {
        t,
        human: agent(0, human_error),
        assistant: assistant.map(|_| agent(1, assistant_error)),
        messages: sent(symbolic(human_says), symbolic(assistant_says)),
        goal: goal.iter().map(ToString::to_string).collect(),
        belief: assistant.map(goal_belief),
        scores: assistant.map(|a| a.top_scores(4)).unwrap_or_default(),
        state,
    }
}

/// What `assistant` believes of the human's goal now.
fn goal_belief(assistant: &AssistantPolicy) -> GoalBelief {
    let MindReport { request, inferred, goal_posterior, .. } = assistant.report();
    GoalBelief { request, inferred, goals: goal_posterior.into_iter().take(LIKELIEST_GOALS).collect() }
}

/// Fixed mid-episode GOMA states for benchmarks: steps 2, 5 and 8 of the first eight built-in
/// scenarios (run 0, seed 0, default settings).
pub fn benchmark_states() -> Result<Vec<DecisionSnapshot>, crate::household::error::HouseholdError> {
    let episodes = super::builtin::builtin_episodes()?;
    let config = HouseholdConfig::default();
    let mut states = Vec::new();
    for ep in episodes.iter().take(8) {
        let mut hook = |world: &World, a: &AssistantPolicy| {
            if [2, 5, 8].contains(&world.t) {
                states.extend(a.snapshot(world));
            }
        };
        run_episode_with(ep, HouseholdMethod::Goma, 0, 0, &config, &mut hook);
    }
    Ok(states)
}

/// Fixed mid-episode goma-value states for benchmarks: the world and the assistant just before
/// it speaks at steps 2, 5 and 8 of the first eight built-in scenarios (run 0, seed 0, under
/// `config`).
pub fn value_benchmark_states(
    config: &HouseholdConfig,
) -> Result<Vec<(World, AssistantPolicy)>, crate::household::error::HouseholdError> {
    let episodes = super::builtin::builtin_episodes()?;
    let mut states = Vec::new();
    for ep in episodes.iter().take(8) {
        let mut hook = |world: &World, a: &AssistantPolicy| {
            if [2, 5, 8].contains(&world.t) {
                states.push((world.clone(), a.clone()));
            }
        };
        run_episode_with(ep, HouseholdMethod::GomaValue, 0, 0, config, &mut hook);
    }
    Ok(states)
}

/// The layout the agents of `episode` plan on: its start graph's rooms and furniture, and the
/// classes goals can name (the goal types' and the episode's own).
pub fn episode_layout(episode: &Episode) -> Layout {
    let mut classes = goal_classes();
    classes.extend(episode.goal.iter().map(|p| p.class.clone()));
    classes.sort();
    classes.dedup();
    Layout::new(&episode.graph, &classes)
}

/// The methods an evaluation runs when none are named (the household references are left out).
pub const DEFAULT_METHODS: &[&str] = &["single", "no-comm", "goal-agnostic", "coela", "goma"];

/// Evaluate `methods` (their CLI names) on `episodes`, `runs` runs each, on the current rayon
/// pool — what `goma eval household` runs, under `control` ([`crate::experiment::eval::Control`]).
pub fn evaluate(
    episodes: &[Episode],
    methods: &[String],
    runs: u32,
    seed: u64,
    config: &HouseholdConfig,
    control: &crate::experiment::eval::Control<'_>,
) -> Result<crate::experiment::eval::Batch, crate::experiment::eval::BatchError<std::convert::Infallible>> {
    let names: Vec<String> = episodes.iter().map(|e| e.name.clone()).collect();
    crate::experiment::eval::run_batch("household", &names, methods, runs, control, |s, m, r| {
        Ok::<_, std::convert::Infallible>(run_episode(&episodes[s], s, m, r, seed, config).0)
    })
}
