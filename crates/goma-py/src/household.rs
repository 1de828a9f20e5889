//! The household world, its simulated human and its assistants, played step by step from
//! Python (behind `goma.envs.HouseholdEnv` and `goma.HouseholdAssistant`).

// Getters are methods for Python even when the value is the same for every world.
#![allow(clippy::unused_self)]

use std::path::PathBuf;

use goma_envs::household::env::LikelihoodError;
use goma_envs::household::{self, Episode, HouseholdMethod};
use goma_envs::picture::floor_plan::Watcher;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use crate::convert::{from_json, run_and_seed, settings, type_name, MadeFor};
use crate::errors::{guarded, PyGomaError};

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
#[pyclass(module = "goma._goma")]
struct HouseholdWorld {
    world: household::env::World,
    /// Where the episode came from (`__reduce__` re-creates the world from it).
    source: (Option<String>, Option<PathBuf>),
    /// The actions of every step since the start, as given (a pickle replays them).
    history: Vec<Vec<i64>>,
    /// Each seat's action mask of the step it was computed at.
    masks: [Option<(u32, Vec<u8>)>; 2],
    /// The floor plan and the trace so far, for pictures (an error message when the episode
    /// has no geometry).
    watcher: Result<Watcher, String>,
}

#[pymethods]
impl HouseholdWorld {
    /// The built-in scenario `scenario`, or the first episode of `path`, or the first built-in.
    #[new]
    #[pyo3(signature = (scenario = None, path = None))]
    fn new(scenario: Option<String>, path: Option<PathBuf>) -> PyResult<Self> {
        let ep = first_episode(scenario.as_deref(), path.clone())?;
        let world = household::env::World::new(ep);
        let watcher = Watcher::new(&world).map_err(|e| e.to_string());
        Ok(Self { world, watcher, source: (scenario, path), history: Vec::new(), masks: [None, None] })
    }

    /// Pickling: the world is re-created from its scenario or path and the actions of its
    /// steps are replayed (the executor is deterministic), so a copy is the same world.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> crate::convert::Reduced<'py> {
        let me = slf.borrow();
        (slf.get_type(), me.source.clone(), me.history.clone())
    }

    /// Back to the start, then the steps of `history` (what `__reduce__` gives).
    fn __setstate__(&mut self, history: Vec<Vec<i64>>) -> PyResult<()> {
        self.reset();
        for actions in history {
            self.apply(actions)?;
        }
        Ok(())
    }

    /// The actions of every step since the start (`[human, assistant]` each).
    #[getter]
    fn history(&self) -> Vec<Vec<i64>> {
        self.history.clone()
    }

    /// Seat `seat`'s action mask: `len(action_names()) + 1` bytes, 1 for each action it could do
    /// now (0, nothing, always), from the executor's preconditions; computed once a step.
    fn action_mask<'py>(&mut self, py: Python<'py>, seat: usize) -> PyResult<Bound<'py, PyBytes>> {
        self.world.view_checked(seat).map_err(PyGomaError::from)?;
        let t = self.world.t;
        let cached = self.masks[seat].as_ref().filter(|(at, _)| *at == t).map(|(_, m)| m.clone());
        let mask = cached.unwrap_or_else(|| {
            let world = &self.world;
            let m: Vec<u8> = py.detach(|| world.action_mask(seat).into_iter().map(u8::from).collect());
            self.masks[seat] = Some((t, m.clone()));
            m
        });
        Ok(PyBytes::new(py, &mask))
    }

    /// Back to the start of the episode.
    fn reset(&mut self) {
        self.history.clear();
        self.masks = [None, None];
        self.world.reset();
        if let Ok(w) = &mut self.watcher {
            w.reset(&self.world);
        }
    }

    /// Do `actions[i]` (an index into `action_names()`, 0 nothing) for the human (0) and the
    /// assistant (1); returns each seat's failure message (None: done). A failed action changes
    /// nothing; an index out of range is an `ActionError` and nothing is done.
    fn step(&mut self, actions: &Bound<'_, PyAny>) -> PyResult<Vec<Option<String>>> {
        self.apply(crate::convert::action_indices(actions)?)
    }

    /// The floor plan drawn now, both agents' paths so far: `(height, width, rgb)` with
    /// `height * width * 3` bytes, row-major, the same size every step (the Rust
    /// `picture::floor_plan::Watcher::frame`). An `EpisodeError` when the episode has no geometry.
    fn frame<'py>(&self, py: Python<'py>) -> PyResult<(usize, usize, Bound<'py, PyBytes>)> {
        let f = self.watcher().map(Watcher::frame)?;
        Ok((f.height, f.width, PyBytes::new(py, &f.rgb)))
    }

    /// The floor plan as text: rooms, `H` and `A` where the agents stand, what each holds.
    fn text_picture(&self) -> PyResult<String> {
        self.watcher().map(|w| w.text(&self.world))
    }

    /// Seat `seat`'s view: `len(node_ids) * 4` codes (seen, held by, openness, room).
    fn view(&self, seat: usize) -> PyResult<Vec<i64>> {
        Ok(self.world.view_checked(seat).map_err(PyGomaError::from)?)
    }

    /// Every message either agent may say, symbolic, numbered (the Rust
    /// `household::message::MessageVocabulary`): `request_help` of single predicates, then per
    /// object that can be carried `ask_info`, `dont_know` and `share_info` at every place.
    fn vocabulary(&self) -> Vec<String> {
        self.world.vocabulary().entries().iter().map(household::Message::symbolic).collect()
    }

    /// The messages said by naming vocabulary entries `said` (symbolic; the `request_help`
    /// entries named join one request). An index out of range is a `MessageError`.
    fn messages_of(&self, said: Vec<usize>) -> PyResult<Vec<String>> {
        let messages = self.world.vocabulary().messages(&said).map_err(PyGomaError::from)?;
        Ok(messages.iter().map(household::Message::symbolic).collect())
    }

    /// The vocabulary entries that say `messages` (symbolic; a request is one entry per
    /// predicate). A message that is malformed or outside the vocabulary is a `MessageError`.
    fn indices_of(&self, messages: Vec<String>) -> PyResult<Vec<usize>> {
        let parsed = self.world.parse_messages(&messages).map_err(PyGomaError::from)?;
        Ok(self.world.vocabulary().indices(&parsed).map_err(PyGomaError::from)?)
    }

    /// The actions, as VirtualHome script lines (index i + 1 of a step; 0 does nothing).
    fn action_names(&self) -> Vec<String> {
        self.world.actions().iter().map(ToString::to_string).collect()
    }

    /// The node ids, in the order of view rows.
    #[getter]
    fn node_ids(&self) -> Vec<u32> {
        self.world.nodes().to_vec()
    }
    /// Each node's class name, by id.
    #[getter]
    fn node_classes(&self) -> std::collections::BTreeMap<u32, String> {
        self.world.graph.nodes().iter().map(|n| (n.id, n.class_name.clone())).collect()
    }
    /// The episode's name.
    #[getter]
    fn name(&self) -> String {
        self.world.episode.name.clone()
    }
    /// The goal predicates, in VirtualHome's form.
    #[getter]
    fn goal(&self) -> Vec<String> {
        self.world.episode.goal.iter().map(ToString::to_string).collect()
    }
    /// Steps taken.
    #[getter]
    fn step_count(&self) -> u32 {
        self.world.t
    }
    /// The step limit.
    #[getter]
    fn max_steps(&self) -> u32 {
        household::runner::MAX_STEPS
    }
    /// Whether the goal holds.
    #[getter]
    fn goal_satisfied(&self) -> bool {
        self.world.goal_satisfied()
    }
    /// Whether the episode is over (goal, or step limit).
    #[getter]
    fn is_done(&self) -> bool {
        self.world.is_done()
    }
}

impl HouseholdWorld {
    /// Which world this is, for the policies made for it.
    fn made_for(&self) -> MadeFor {
        let goal = self.world.episode.goal.iter().map(ToString::to_string).collect::<Vec<_>>().join(" ");
        let sizes = format!("{} {}", self.world.nodes().len(), self.world.actions().len());
        MadeFor::new(&self.world.episode.name, &[goal, sizes])
    }

    /// [`HouseholdWorld::step`] with the indices read, and kept in the history.
    fn apply(&mut self, actions: Vec<i64>) -> PyResult<Vec<Option<String>>> {
        let errors = self.world.step_indices(&actions).map(Vec::from).map_err(PyGomaError::from)?;
        self.history.push(actions);
        if let Ok(w) = &mut self.watcher {
            w.record(&self.world, &[]);
        }
        Ok(errors)
    }

    fn watcher(&self) -> PyResult<&Watcher> {
        self.watcher.as_ref().map_err(|e| crate::errors::EpisodeError::new_err(e.clone()))
    }
}

/// The household's simulated human (its goal, its belief, its planner) as a policy for seat 0
/// of a [`HouseholdWorld`]; seeded as in episode `run` of base seed `seed`. With
/// `asks_for_help` it asks the assistant for help at the first step, as in a team episode.
#[pyclass(module = "goma._goma")]
struct HouseholdHuman {
    policy: household::env::HumanPolicy,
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
        let ep_seed = household::runner::episode_seed(&world.world.episode, run, seed);
        let policy = if asks_for_help {
            household::env::HumanPolicy::with_assistant(&world.world, &config, ep_seed)
        } else {
            household::env::HumanPolicy::new(&world.world, &config, ep_seed)
        };
        Ok(Self { policy, made_for: world.made_for() })
    }

    /// Its next action index in `world` (no messages).
    fn act(&mut self, world: &HouseholdWorld) -> PyResult<usize> {
        self.made_for.check(&world.made_for(), "human")?;
        Ok(self.policy.act(&world.world))
    }

    /// Take in `heard` (the assistant's messages of the last step, symbolic), and return its
    /// action index and what it says (the request at the first step, answers).
    #[pyo3(signature = (world, heard = Vec::new()))]
    fn step(&mut self, world: &HouseholdWorld, heard: Vec<String>) -> PyResult<(usize, Vec<String>)> {
        self.made_for.check(&world.made_for(), "human")?;
        let heard = world.world.parse_messages(&heard).map_err(PyGomaError::from)?;
        guarded(|| {
            let (a, says) = self.policy.step(&world.world, &heard);
            Ok((a, says.iter().map(household::Message::symbolic).collect()))
        })
    }
}

/// The household assistant (`goma`, `no-comm`, `goal-agnostic`, `coela`) driven step by step
/// on a [`HouseholdWorld`]; seeded as in episode `run` of base seed `seed`.
#[pyclass(module = "goma._goma")]
struct HouseholdAssistant {
    policy: household::env::AssistantPolicy,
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
        let ep_seed = household::runner::episode_seed(&world.world.episode, run, seed);
        let policy =
            household::env::AssistantPolicy::new(&world.world, m, &config, ep_seed).map_err(PyGomaError::from)?;
        Ok(Self { policy, made_for: world.made_for(), method: m.name().to_string(), message_likelihood })
    }

    /// Take in the human's messages `heard` (symbolic), perceive, speak and act; `human_action`
    /// is the action index the human chose this step (goal inference watches it). Returns the
    /// action index and the messages. The GIL is released while it plans.
    #[pyo3(signature = (world, heard = Vec::new(), human_action = 0))]
    fn step(
        &mut self,
        py: Python<'_>,
        world: &HouseholdWorld,
        heard: Vec<String>,
        human_action: usize,
    ) -> PyResult<(usize, Vec<String>)> {
        self.made_for.check(&world.made_for(), "assistant")?;
        let heard = world.world.parse_messages(&heard).map_err(PyGomaError::from)?;
        let cb = self.message_likelihood.as_ref().map(|c| c.clone_ref(py));
        // A BaseException that is no Exception (KeyboardInterrupt, SystemExit) is not the
        // callback's failure but the user's wish: it propagates unchanged.
        let mut stopped: Option<PyErr> = None;
        let mut hook = |m: &household::Message,
                        goals: &[Vec<household::Predicate>]|
         -> Result<Option<Vec<f64>>, LikelihoodError> {
            let Some(cb) = &cb else { return Ok(None) };
            let hook_error = |reason: String| LikelihoodError::Hook { reason };
            let goals: Vec<Vec<String>> = goals.iter().map(|g| g.iter().map(ToString::to_string).collect()).collect();
            let r = cb.bind(py).call1((m.symbolic(), goals)).map_err(|e| {
                let reason = format!("raised {e}");
                if !e.is_instance_of::<pyo3::exceptions::PyException>(py) {
                    stopped = Some(e);
                }
                hook_error(reason)
            })?;
            if r.is_none() {
                return Ok(None);
            }
            r.extract::<Vec<f64>>()
                .map(Some)
                .map_err(|_| hook_error(format!("returned {}, expected a list of numbers or None", type_name(&r))))
        };
        let policy = &mut self.policy;
        let w = &world.world;
        let (heard_ok, (a, says)) = guarded(|| {
            let heard_ok = policy.hear(w, &heard, &mut hook);
            Ok((heard_ok, py.detach(|| policy.decide(w, human_action))))
        })?;
        if let Some(e) = stopped {
            return Err(e);
        }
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
        let doc = serde_json::to_value(self.policy.report()).expect("a mind report is plain data");
        from_json(py, &doc)
    }
}
