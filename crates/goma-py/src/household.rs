//! The household world, its simulated human and its assistants, played step by step from
//! Python (behind `goma.envs.HouseholdEnv` and `goma.HouseholdAssistant`).

// Getters are methods for Python even when the value is the same for every world.
#![allow(clippy::unused_self)]

use std::path::PathBuf;
use std::sync::Arc;

use goma_envs::household::env::LikelihoodError;
use goma_envs::household::{self, Episode, HouseholdMethod};
use goma_envs::picture::floor_plan::Watcher;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use crate::convert::{from_json, run_and_seed, settings, type_name, MadeFor, Replayed};
use crate::errors::{guarded, PyGomaError};
use crate::shared::Shared;

/// The first episode of `path`, else the built-in `scenario`, else the first built-in.
fn first_episode(scenario: Option<&str>, path: Option<PathBuf>) -> PyResult<Episode> {
    let episodes = goma_envs::domain::select_episodes(path.as_deref(), scenario).map_err(PyGomaError::from)?;
    Ok(episodes.into_iter().next().expect("at least one episode is selected, or an error"))
}

/// Add the classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<HouseholdWorld>()?;
    m.add_class::<HouseholdHuman>()?;
    m.add_class::<HouseholdAssistant>()?;
    Ok(())
}

/// A household episode played step by step: the state behind `goma.envs.HouseholdEnv`.
#[pyclass(module = "goma._goma", frozen)]
struct HouseholdWorld {
    /// Which world this is, for the policies made for it.
    made_for: MadeFor,
    state: Shared<WorldState>,
}

/// What a [`HouseholdWorld`]'s steps change.
struct WorldState {
    /// Shared with the assistant's step in progress, which plans on it off the GIL (a step of
    /// the world meanwhile changes a copy).
    world: Arc<household::env::World>,
    /// Its source and steps, for pickling.
    replayed: Replayed,
    /// Each seat's action mask of the step it was computed at.
    masks: [Option<(u32, Vec<u8>)>; 2],
    /// The floor plan and the trace so far, for pictures (the error, raised at each picture
    /// asked for, when the episode has no geometry).
    watcher: Result<Watcher, goma_envs::Error>,
}

#[pymethods]
impl HouseholdWorld {
    /// The built-in scenario `scenario`, or the first episode of `path`, or the first built-in.
    #[new]
    #[pyo3(signature = (scenario = None, path = None))]
    fn new(scenario: Option<String>, path: Option<PathBuf>) -> PyResult<Self> {
        let ep = first_episode(scenario.as_deref(), path.clone())?;
        let world = household::env::World::new(ep);
        let goal = world.episode.goal.iter().map(ToString::to_string).collect::<Vec<_>>().join(" ");
        let sizes = format!("{} {}", world.nodes().len(), world.actions().len());
        let made_for = MadeFor::new(&world.episode.name, &[goal, sizes]);
        let watcher = Watcher::new(&world).map_err(goma_envs::Error::from);
        let replayed = Replayed::new((scenario, path));
        let state = WorldState { world: Arc::new(world), replayed, masks: [None, None], watcher };
        Ok(Self { made_for, state: Shared::new("HouseholdWorld", state) })
    }

    /// Pickling: the world is re-created from its scenario or path and the actions of its
    /// steps are replayed (the executor is deterministic), so a copy is the same world.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<crate::convert::Reduced<'py>> {
        Ok(slf.get().state.read()?.replayed.reduce(slf.get_type()))
    }

    /// Back to the start, then the steps of `history` (what `__reduce__` gives).
    fn __setstate__(&self, history: Vec<Vec<i64>>) -> PyResult<()> {
        crate::convert::replay(&mut *self.state.write()?, history, WorldState::reset, |s, a| s.apply(a).map(drop))
    }

    /// The actions of every step since the start (`[human, assistant]` each).
    #[getter]
    fn history(&self) -> PyResult<Vec<Vec<i64>>> {
        Ok(self.state.read()?.replayed.history().to_vec())
    }

    /// Seat `seat`'s action mask: `len(action_names()) + 1` bytes, 1 for each action it could do
    /// now (0, nothing, always), from the executor's preconditions; computed once a step.
    fn action_mask<'py>(&self, py: Python<'py>, seat: usize) -> PyResult<Bound<'py, PyBytes>> {
        let world = self.world()?;
        world.view_checked(seat).map_err(PyGomaError::from)?;
        let cached = self.state.read()?.masks[seat].as_ref().filter(|(at, _)| *at == world.t).map(|(_, m)| m.clone());
        let mask = match cached {
            Some(m) => m,
            None => {
                let m: Vec<u8> = py.detach(|| world.action_mask(seat).into_iter().map(u8::from).collect());
                let mut state = self.state.write()?;
                // Kept only if the world was not stepped meanwhile (a step changes a copy).
                if Arc::ptr_eq(&state.world, &world) {
                    state.masks[seat] = Some((world.t, m.clone()));
                }
                m
            }
        };
        Ok(PyBytes::new(py, &mask))
    }

    /// Back to the start of the episode.
    fn reset(&self) -> PyResult<()> {
        self.state.write()?.reset();
        Ok(())
    }

    /// Do `actions[i]` (an index into `action_names()`, 0 nothing) for the human (0) and the
    /// assistant (1); returns each seat's failure message (None: done). A failed action changes
    /// nothing; an index out of range is an `ActionError` and nothing is done.
    fn step(&self, actions: &Bound<'_, PyAny>) -> PyResult<Vec<Option<String>>> {
        let actions = crate::convert::action_indices(actions)?;
        self.state.write()?.apply(actions)
    }

    /// The floor plan drawn now, both agents' paths so far: `(height, width, rgb)` with
    /// `height * width * 3` bytes, row-major (the Rust
    /// `picture::floor_plan::Watcher::frame`). An `EpisodeError` when the episode has no geometry.
    fn frame<'py>(&self, py: Python<'py>) -> PyResult<(usize, usize, Bound<'py, PyBytes>)> {
        let f = self.state.read()?.watcher().map(Watcher::frame)?;
        Ok((f.height, f.width, PyBytes::new(py, &f.rgb)))
    }

    /// The floor plan as text: rooms, `H` and `A` where the agents stand, what each holds.
    fn text_picture(&self) -> PyResult<String> {
        let state = self.state.read()?;
        state.watcher().map(|w| w.text(&state.world))
    }

    /// Seat `seat`'s view: `len(node_ids) * 4` codes (seen, held by, openness, room).
    fn view(&self, seat: usize) -> PyResult<Vec<i64>> {
        Ok(self.world()?.view_checked(seat).map_err(PyGomaError::from)?)
    }

    /// Every message either agent may say, symbolic, numbered (the Rust
    /// `household::message::MessageVocabulary`): `request_help` of single predicates, then per
    /// object that can be carried `ask_info`, `dont_know` and `share_info` at every place.
    fn vocabulary(&self) -> PyResult<Vec<String>> {
        Ok(self.world()?.vocabulary().entries().iter().map(household::Message::symbolic).collect())
    }

    /// The messages said by naming vocabulary entries `said` (symbolic; the `request_help`
    /// entries named join one request). An index out of range is a `MessageError`.
    fn messages_of(&self, said: Vec<usize>) -> PyResult<Vec<String>> {
        let messages = self.world()?.vocabulary().messages(&said).map_err(PyGomaError::from)?;
        Ok(messages.iter().map(household::Message::symbolic).collect())
    }

    /// The vocabulary entries that say `messages` (symbolic; a request is one entry per
    /// predicate). A message that is malformed or outside the vocabulary is a `MessageError`.
    fn indices_of(&self, messages: Vec<String>) -> PyResult<Vec<usize>> {
        let world = self.world()?;
        let parsed = world.parse_messages(&messages).map_err(PyGomaError::from)?;
        Ok(world.vocabulary().indices(&parsed).map_err(PyGomaError::from)?)
    }

    /// The actions, as VirtualHome script lines (index i + 1 of a step; 0 does nothing).
    fn action_names(&self) -> PyResult<Vec<String>> {
        Ok(self.world()?.actions().iter().map(ToString::to_string).collect())
    }

    /// The node ids, in the order of view rows.
    #[getter]
    fn node_ids(&self) -> PyResult<Vec<u32>> {
        Ok(self.world()?.nodes().to_vec())
    }
    /// Each node's class name, by id.
    #[getter]
    fn node_classes(&self) -> PyResult<std::collections::BTreeMap<u32, String>> {
        Ok(self.world()?.graph.nodes().iter().map(|n| (n.id, n.class_name.clone())).collect())
    }
    /// The episode's name.
    #[getter]
    fn name(&self) -> PyResult<String> {
        Ok(self.world()?.episode.name.clone())
    }
    /// The goal predicates, in VirtualHome's form.
    #[getter]
    fn goal(&self) -> PyResult<Vec<String>> {
        Ok(self.world()?.episode.goal.iter().map(ToString::to_string).collect())
    }
    /// Steps taken.
    #[getter]
    fn step_count(&self) -> PyResult<u32> {
        Ok(self.world()?.t)
    }
    /// The step limit.
    #[getter]
    fn max_steps(&self) -> u32 {
        household::runner::MAX_STEPS
    }
    /// Whether the goal holds.
    #[getter]
    fn goal_satisfied(&self) -> PyResult<bool> {
        Ok(self.world()?.goal_satisfied())
    }
    /// Whether the episode is over (goal, or step limit).
    #[getter]
    fn is_done(&self) -> PyResult<bool> {
        Ok(self.world()?.is_done())
    }
}

impl HouseholdWorld {
    /// The world as it is now (a step of it meanwhile changes its own copy).
    fn world(&self) -> PyResult<Arc<household::env::World>> {
        Ok(Arc::clone(&self.state.read()?.world))
    }
}

impl WorldState {
    fn reset(&mut self) {
        self.replayed.clear();
        self.masks = [None, None];
        Arc::make_mut(&mut self.world).reset();
        if let Ok(w) = &mut self.watcher {
            w.reset(&self.world);
        }
    }

    /// [`HouseholdWorld::step`] with the indices read, and kept in the history.
    fn apply(&mut self, actions: Vec<i64>) -> PyResult<Vec<Option<String>>> {
        let world = Arc::make_mut(&mut self.world);
        let errors = world.step_indices(&actions).map(Vec::from).map_err(PyGomaError::from)?;
        self.replayed.record(actions);
        if let Ok(w) = &mut self.watcher {
            w.record(&self.world, &[]);
        }
        Ok(errors)
    }

    fn watcher(&self) -> PyResult<&Watcher> {
        self.watcher.as_ref().map_err(crate::errors::exception_of)
    }
}

/// The household's simulated human (its goal, its belief, its planner) as a policy for seat 0
/// of a [`HouseholdWorld`]; seeded as in episode `run` of base seed `seed`. With
/// `asks_for_help` it asks the assistant for help at the first step, as in a team episode.
#[pyclass(module = "goma._goma", frozen)]
struct HouseholdHuman {
    policy: Shared<household::env::HumanPolicy>,
    made_for: MadeFor,
}

#[pymethods]
impl HouseholdHuman {
    #[new]
    #[pyo3(signature = (world, *, run = 0, seed = 0, asks_for_help = false, settings = None))]
    fn new(
        world: &HouseholdWorld,
        run: i128,
        seed: i128,
        asks_for_help: bool,
        settings: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let (run, seed) = run_and_seed(run, seed)?;
        let config = self::settings(settings)?.household().map_err(PyGomaError::from)?;
        let w = world.world()?;
        let ep_seed = goma_envs::experiment::eval::episode_seed(&w.episode.name, run, seed);
        let policy = if asks_for_help {
            household::env::HumanPolicy::with_assistant(&w, &config, ep_seed)
        } else {
            household::env::HumanPolicy::new(&w, &config, ep_seed)
        };
        Ok(Self { policy: Shared::new("HouseholdHuman", policy), made_for: world.made_for.clone() })
    }

    /// Its next action index in `world` (no messages).
    fn act(&self, world: &HouseholdWorld) -> PyResult<usize> {
        self.made_for.check(&world.made_for, "human")?;
        let mut policy = self.policy.write()?;
        Ok(policy.act(&*world.world()?))
    }

    /// Take in `heard` (the assistant's messages of the last step, symbolic), and return its
    /// action index and what it says (the request at the first step, answers).
    #[pyo3(signature = (world, heard = Vec::new()))]
    fn step(&self, world: &HouseholdWorld, heard: Vec<String>) -> PyResult<(usize, Vec<String>)> {
        self.made_for.check(&world.made_for, "human")?;
        let mut policy = self.policy.write()?;
        let w = world.world()?;
        let heard = w.parse_messages(&heard).map_err(PyGomaError::from)?;
        guarded(|| {
            let (a, says) = policy.step(&w, &heard);
            Ok((a, says.iter().map(household::Message::symbolic).collect()))
        })
    }
}

/// The household assistant (`goma`, `no-comm`, `goal-agnostic`, `coela`) driven step by step
/// on a [`HouseholdWorld`]; seeded as in episode `run` of base seed `seed`.
#[pyclass(module = "goma._goma", frozen)]
struct HouseholdAssistant {
    policy: Shared<household::env::AssistantPolicy>,
    made_for: MadeFor,
    method: String,
    message_likelihood: Option<Py<PyAny>>,
}

#[pymethods]
impl HouseholdAssistant {
    /// `message_likelihood(message, goals) -> list[float] | None`, when given, replaces the
    /// built-in `P(u | g)` of the human's request (one weight per goal hypothesis, each a list
    /// of predicate strings; None keeps the built-in one) — the hook for an LLM.
    #[new]
    #[pyo3(signature = (world, method = "goma", *, run = 0, seed = 0, settings = None, message_likelihood = None))]
    fn new(
        world: &HouseholdWorld,
        method: &str,
        run: i128,
        seed: i128,
        settings: Option<&Bound<'_, PyDict>>,
        message_likelihood: Option<Py<PyAny>>,
    ) -> PyResult<Self> {
        let m: HouseholdMethod = method.parse().map_err(PyGomaError::from)?;
        let (run, seed) = run_and_seed(run, seed)?;
        let config = self::settings(settings)?.household().map_err(PyGomaError::from)?;
        let w = world.world()?;
        let ep_seed = goma_envs::experiment::eval::episode_seed(&w.episode.name, run, seed);
        let policy = household::env::AssistantPolicy::new(&w, m, &config, ep_seed).map_err(PyGomaError::from)?;
        Ok(Self {
            policy: Shared::new("HouseholdAssistant", policy),
            made_for: world.made_for.clone(),
            method: m.name().to_string(),
            message_likelihood,
        })
    }

    /// Take in the human's messages `heard` (symbolic), perceive, speak and act; `human_action`
    /// is the action index the human chose this step (goal inference watches it). Returns the
    /// action index and the messages. It plans off the GIL, on a copy of itself kept only when
    /// the step is done: Ctrl-C (a `KeyboardInterrupt`, raised within a tenth of a second, also
    /// from the callback) leaves it as it was, the step not taken. The planning in progress
    /// cannot be stopped part-way: it runs on to its end in the background, its result dropped.
    #[pyo3(signature = (world, heard = Vec::new(), human_action = 0))]
    fn step(
        &self,
        py: Python<'_>,
        world: &HouseholdWorld,
        heard: Vec<String>,
        human_action: usize,
    ) -> PyResult<(usize, Vec<String>)> {
        self.made_for.check(&world.made_for, "assistant")?;
        let mut policy = self.policy.write()?;
        let w = world.world()?;
        let heard = w.parse_messages(&heard).map_err(PyGomaError::from)?;
        let mut trial = policy.clone();
        let mut stopped: Option<PyErr> = None;
        let cb = self.message_likelihood.as_ref().map(|c| c.bind(py));
        let heard_ok = guarded(|| Ok(trial.hear(&w, &heard, &mut |m, goals| likelihood(cb, m, goals, &mut stopped))))?;
        if let Some(e) = stopped {
            return Err(e);
        }
        let (trial, (a, says)) = crate::interrupt::abandonable(py, move || {
            let decided = trial.decide(&w, human_action);
            (trial, decided)
        })?;
        *policy = trial;
        let says: Vec<String> = says.iter().map(household::Message::symbolic).collect();
        if let Err(e) = heard_ok {
            let kwargs = PyDict::new(py);
            kwargs.set_item("action", a)?;
            kwargs.set_item("messages", says)?;
            let err = py
                .import("goma.llm")?
                .getattr("CallbackError")?
                .call(("message_likelihood", e.to_string()), Some(&kwargs))?;
            return Err(PyErr::from_value(err));
        }
        Ok((a, says))
    }

    /// The method's name.
    #[getter]
    fn method(&self) -> String {
        self.method.clone()
    }

    /// The assistant's mind as plain data: `belief` (per tracked object `class(id)`, the
    /// probability of each location it may be at: `class(id)` of a place, `held_by_human`,
    /// `held_by_assistant`), `knowledge` (the objects whose location it knows, as
    /// `class(id)`), `request` (the predicates asked for), `inferred`
    /// (what it believes the goal holds beyond them), `goal_posterior` (the ten likeliest goals
    /// with their probabilities), `scores` (its last decision's best candidate utterances, best
    /// first, as `{"utterance", "score"}` with the score `KL − C`).
    fn mind(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let doc = serde_json::to_value(self.policy.read()?.report()).expect("a mind report is plain data");
        from_json(py, &doc)
    }
}

/// The Python `message_likelihood(message, goals)` of a [`HouseholdAssistant`] (`None`: the
/// built-in one) as the hook of `AssistantPolicy::hear`. A `BaseException` that is no
/// `Exception` (`KeyboardInterrupt`, `SystemExit`) is not the callback's failure but the user's
/// wish: it goes to `stopped`, to propagate unchanged.
fn likelihood(
    cb: Option<&Bound<'_, PyAny>>,
    m: &household::Message,
    goals: &[Vec<household::Predicate>],
    stopped: &mut Option<PyErr>,
) -> Result<Option<Vec<f64>>, LikelihoodError> {
    let Some(cb) = cb else { return Ok(None) };
    let hook_error = |reason: String| LikelihoodError::Hook { reason };
    let goals: Vec<Vec<String>> = goals.iter().map(|g| g.iter().map(ToString::to_string).collect()).collect();
    let r = cb.call1((m.symbolic(), goals)).map_err(|e| {
        let reason = format!("raised {e}");
        if !e.is_instance_of::<pyo3::exceptions::PyException>(cb.py()) {
            *stopped = Some(e);
        }
        hook_error(reason)
    })?;
    if r.is_none() {
        return Ok(None);
    }
    r.extract::<Vec<f64>>()
        .map(Some)
        .map_err(|_| hook_error(format!("returned {}, expected a list of numbers or None", type_name(&r))))
}
