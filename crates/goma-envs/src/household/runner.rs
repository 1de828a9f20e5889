//! The household episode loop: both agents observe, speak and act once per step; messages arrive
//! at the next step; the episode ends when the goal holds or after 100 steps.

use std::fmt;
use std::str::FromStr;

use goma_core::derive_seed;
use serde::Serialize;

use super::agents::{AgentConfig, SimHuman};
use super::assistant::{Assistant, Talk};
use super::episode::Episode;
use super::executor::{execute, ScriptLine, Verb};
use super::goal::goal_satisfied;
use super::goals::goal_classes;
use super::graph::{ASSISTANT_ID, HUMAN_ID};
use super::message::Message;
use super::oracle::oracle_share;
use super::world::Layout;
use crate::eval::EpisodeRecord;

/// Step limit of a household episode.
pub const MAX_STEPS: u32 = 100;

pub use crate::eval::{stable_hash, UTTERANCE_COST};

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
    /// Reference bound, not a real assistant: reads the human's goal, belief and guesses and
    /// tells it, one a step, where an object it lacks is (see [`super::oracle`]).
    Oracle,
}

impl HouseholdMethod {
    /// Every method, in report order.
    pub const ALL: [Self; 6] = [Self::Single, Self::NoComm, Self::GoalAgnostic, Self::Coela, Self::Goma, Self::Oracle];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Single => "single",
            Self::NoComm => "no-comm",
            Self::GoalAgnostic => "goal-agnostic",
            Self::Coela => "coela",
            Self::Goma => "goma",
            Self::Oracle => "oracle",
        }
    }

    /// Whether an assistant takes part.
    pub fn is_team(self) -> bool {
        !matches!(self, Self::Single)
    }

    /// What the assistant says under this method (None for `single`).
    pub fn talk(self) -> Option<Talk> {
        match self {
            Self::Single => None,
            // The oracle's assistant is silent itself; the runner speaks for it from the human's mind.
            Self::NoComm | Self::Oracle => Some(Talk::Silent),
            Self::GoalAgnostic => Some(Talk::GoalAgnostic),
            Self::Coela => Some(Talk::Coela),
            Self::Goma => Some(Talk::Goma),
        }
    }
}

impl fmt::Display for HouseholdMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for HouseholdMethod {
    type Err = crate::error::UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .iter()
            .copied()
            .find(|m| m.name() == s)
            .ok_or_else(|| crate::error::UnknownName::new("household method", s, Self::ALL.iter().map(|m| m.name())))
    }
}

/// One step of an episode, for inspection.
#[derive(Debug, Clone, Serialize)]
pub struct StepLog {
    /// Step index.
    pub t: u32,
    /// The human's action and its error, if any.
    pub human: Option<(String, Option<String>)>,
    /// The assistant's action and its error, if any.
    pub assistant: Option<(String, Option<String>)>,
    /// Messages sent this step as `(speaker, symbolic)`.
    pub messages: Vec<(String, String)>,
    /// GOMA's best-scored candidate utterances this step (empty for other methods).
    pub scores: Vec<super::assistant::UtteranceScore>,
    /// The predicates the assistant believes the human's goal has beyond the request, after this
    /// step (empty without an assistant).
    pub inferred: Vec<String>,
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
    config: &AgentConfig,
) -> (EpisodeRecord, Vec<StepLog>) {
    let _ = scenario;
    run_episode_with(episode, method, run, seed, config, &mut |_, _, _, _, _| {})
}

/// The assistant's state just before it speaks at a step, for benchmarks and inspection.
pub type AssistantHook<'h> =
    dyn FnMut(u32, &Layout, &super::graph::SceneGraph, &Assistant, Option<super::graph::NodeId>) + 'h;

/// [`run_episode`] with a hook called every step, before the assistant speaks.
#[allow(clippy::too_many_lines)] // TEMP-SPLIT
pub fn run_episode_with(
    episode: &Episode,
    method: HouseholdMethod,
    run: u32,
    seed: u64,
    config: &AgentConfig,
    hook: &mut AssistantHook<'_>,
) -> (EpisodeRecord, Vec<StepLog>) {
    let ep_seed = episode_seed(episode, run, seed);
    let mut graph = episode.graph.clone();
    let layout = episode_layout(episode);
    let mut human = SimHuman::new(&layout, &graph, episode.goal.clone(), config.clone(), ep_seed);
    let mut assistant = method.talk().map(|talk| Assistant::new(&layout, &graph, config.clone(), talk, ep_seed));

    let mut to_human: Vec<Message> = Vec::new();
    let mut to_assistant: Vec<Message> = Vec::new();
    let mut utterances = 0u32;
    let mut log = Vec::new();
    let mut steps = MAX_STEPS;
    for t in 0..MAX_STEPS {
        if goal_satisfied(&episode.goal, &graph) {
            steps = t;
            break;
        }
        let mut messages = Vec::new();
        // The human perceives, hears, speaks and picks an action.
        human.body.perceive(&layout, &graph);
        for m in std::mem::take(&mut to_human) {
            human.hear(&layout, &m);
        }
        let mut human_says = Vec::new();
        if t == 0 && assistant.is_some() {
            human_says.push(human.request_help());
        }
        human_says.extend(human.answers(&layout, &graph));
        let human_action = human.act(&layout, &graph);

        // The assistant does the same.
        let human_at = human.body.at;
        let (assistant_action, assistant_says) = match assistant.as_mut() {
            Some(a) => {
                for m in std::mem::take(&mut to_assistant) {
                    a.hear(&layout, &graph, &m, &config.goma);
                    if config.known_goal && matches!(m, Message::RequestHelp(_)) {
                        a.know_goal(&episode.goal);
                    }
                }
                a.perceive(&layout, &graph, human_at, t);
                hook(t, &layout, &graph, a, human_at);
                let mut says = a.speak(&layout, &graph, human_at, t);
                if method == HouseholdMethod::Oracle && !a.request.is_empty() {
                    let told = a.talked_about();
                    if let Some((i, m)) =
                        oracle_share(&layout, &graph, &human, &a.body.belief.belief, told, config.h_max)
                    {
                        a.told_human(i);
                        says.push(m);
                    }
                }
                (a.act(&layout, &graph), says)
            }
            None => (None, Vec::new()),
        };

        // Goal inference scores the human's action in the state it was chosen in; the assistant
        // sees the human's actions in its own room, and its walks anywhere (it tracks where the
        // human is). An action that then fails is not evidence, and the posterior goes back.
        let before_inference = match (assistant.as_mut(), &human_action) {
            (Some(a), Some(line))
                if line.verb == Verb::Walk || graph.room_of(HUMAN_ID) == graph.room_of(ASSISTANT_ID) =>
            {
                let saved = a.mind.as_ref().map(goma_core::Mind::checkpoint);
                a.see_human_act(&layout, &graph, human_at, line, t);
                saved
            }
            _ => None,
        };
        // Execute, human first.
        let human_result = human_action.as_ref().map(|line| run_line(&mut graph, HUMAN_ID, line));
        if let (Some(line), Some(Ok(()))) = (&human_action, &human_result) {
            human.body.moved(line);
        } else if let (Some(goals), Some(mind)) = (before_inference, assistant.as_mut().and_then(|a| a.mind.as_mut())) {
            mind.restore(goals);
        }
        let assistant_result = assistant_action.as_ref().map(|line| run_line(&mut graph, ASSISTANT_ID, line));
        if let (Some(line), Some(Ok(())), Some(a)) = (&assistant_action, &assistant_result, assistant.as_mut()) {
            a.acted(&layout, &graph, line);
        }

        for m in &human_says {
            messages.push(("human".to_string(), m.symbolic()));
        }
        for m in &assistant_says {
            messages.push(("assistant".to_string(), m.symbolic()));
        }
        utterances += assistant_says.len() as u32;
        to_assistant = human_says;
        to_human = assistant_says;
        log.push(StepLog {
            t,
            human: human_action.map(|l| (l.to_string(), human_result.and_then(Result::err))),
            assistant: assistant_action.map(|l| (l.to_string(), assistant_result.and_then(Result::err))),
            messages,
            scores: assistant.as_ref().map(top_scores).unwrap_or_default(),
            inferred: assistant
                .as_ref()
                .map(|a| a.inferred_extra().iter().map(ToString::to_string).collect())
                .unwrap_or_default(),
        });
    }
    let success = goal_satisfied(&episode.goal, &graph);
    let record = EpisodeRecord {
        domain: "household".into(),
        scenario: episode.name.clone(),
        method: method.name().into(),
        run,
        seed: ep_seed,
        steps,
        utterances,
        cost: f64::from(steps) + UTTERANCE_COST * f64::from(utterances),
        success,
        coldness: None,
    };
    (record, log)
}

fn top_scores(a: &Assistant) -> Vec<super::assistant::UtteranceScore> {
    let mut v = a.last_scores.clone();
    v.sort_by(|x, y| y.reward.total_cmp(&x.reward));
    v.truncate(4);
    v
}

fn run_line(graph: &mut super::graph::SceneGraph, who: u32, line: &ScriptLine) -> Result<(), String> {
    execute(graph, who, line).map_err(|e| e.0)
}

/// Fixed mid-episode GOMA states for benchmarks: steps 2, 5 and 8 of the first eight built-in
/// scenarios (run 0, seed 0, default settings).
pub fn benchmark_states() -> Result<Vec<super::assistant::DecisionSnapshot>, crate::error::HouseholdError> {
    let episodes = super::builtin::builtin_episodes()?;
    let config = AgentConfig::default();
    let mut states = Vec::new();
    for ep in episodes.iter().take(8) {
        let mut hook = |t: u32, layout: &Layout, graph: &super::graph::SceneGraph, a: &Assistant, human_at| {
            if [2, 5, 8].contains(&t) {
                if let Some(s) = a.snapshot(layout, graph, human_at, t) {
                    states.push(s);
                }
            }
        };
        run_episode_with(ep, HouseholdMethod::Goma, 0, 0, &config, &mut hook);
    }
    Ok(states)
}

/// The seed of run `run` of `episode` from base seed `seed` (it follows the episode's name, not
/// its place in a list); the human and the assistant both draw from it.
pub fn episode_seed(episode: &Episode, run: u32, seed: u64) -> u64 {
    derive_seed(seed, &[stable_hash(&episode.name), u64::from(run)])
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
pub const DEFAULT_METHODS: &str = "single,no-comm,goal-agnostic,coela,goma";

/// Evaluate `methods` (their CLI names) on `episodes`, `runs` runs each, on the current rayon
/// pool — what `goma eval household` runs. `progress` is called after every episode.
pub fn evaluate(
    episodes: &[Episode],
    methods: &[String],
    runs: u32,
    seed: u64,
    config: &AgentConfig,
    progress: &(dyn Fn() + Sync),
) -> Result<crate::eval::Batch, crate::eval::BatchError> {
    let names: Vec<String> = episodes.iter().map(|e| e.name.clone()).collect();
    crate::eval::run_batch("household", &names, methods, HouseholdMethod::Single, runs, progress, |s, m, r| {
        Ok::<_, std::convert::Infallible>(run_episode(&episodes[s], s, m, r, seed, config).0)
    })
}
