//! The Overcooked kitchen, its simulated human and its assistants, played step by step from
//! Python (behind `goma.envs.OvercookedEnv` and `goma.OvercookedAssistant`).

// Getters are methods for Python even when the value is the same for every kitchen.
#![allow(clippy::unused_self)]

use std::path::PathBuf;

use goma_envs::overcooked::{self, Level, OvercookedMethod};
use goma_envs::ActionError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{from_json, seat_checked, settings};
use crate::errors::{guarded, PyGomaError};

/// The first level of `path`, else the built-in `scenario`, else Burger.
fn first_level(scenario: Option<&str>, path: Option<PathBuf>) -> PyResult<Level> {
    let levels = match path {
        Some(p) => Level::load_all(&p).map_err(PyGomaError::from)?,
        None => vec![overcooked::builtin_level(scenario.unwrap_or("burger")).map_err(PyGomaError::from)?],
    };
    Ok(levels.into_iter().next().expect("load_all gives at least one level"))
}

/// Add the classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<OvercookedKitchen>()?;
    m.add_class::<OvercookedHuman>()?;
    m.add_class::<OvercookedAssistant>()?;
    Ok(())
}

/// A two-room Overcooked kitchen played step by step (seat 0 the human's room, seat 1 the
/// assistant's): the state behind `goma.envs.OvercookedEnv`.
#[pyclass(module = "goma._goma")]
struct OvercookedKitchen {
    level: Level,
    kitchen: overcooked::Kitchen,
    /// What the last step did (plates passed are counted from it).
    last_events: Vec<overcooked::Event>,
}

impl OvercookedKitchen {
    /// Plates `seat` passed in the last step, if it is a step the caller (which last looked at
    /// step `*seen`) has not counted yet; marks the current step seen.
    fn plates_since(&self, seen: &mut Option<u16>, seat: usize) -> usize {
        let t = self.kitchen.step_count();
        let new = seen.is_some_and(|s| s < t);
        *seen = Some(t);
        if new {
            overcooked::agents::plates_passed(&self.kitchen, &self.last_events, seat)
        } else {
            0
        }
    }

    fn start(level: &Level) -> PyResult<overcooked::Kitchen> {
        Ok(overcooked::Kitchen::new(level, 2).map_err(PyGomaError::from)?)
    }
}

#[pymethods]
impl OvercookedKitchen {
    /// The built-in recipe `scenario`, or the first level of `path`, or Burger.
    #[new]
    #[pyo3(signature = (scenario = None, path = None))]
    fn new(scenario: Option<String>, path: Option<PathBuf>) -> PyResult<Self> {
        let level = first_level(scenario.as_deref(), path)?;
        let kitchen = Self::start(&level)?;
        Ok(Self { level, kitchen, last_events: Vec::new() })
    }

    /// Back to the start of the level.
    fn reset(&mut self) -> PyResult<()> {
        self.kitchen = Self::start(&self.level)?;
        self.last_events.clear();
        Ok(())
    }

    /// Step both seats (`actions[i]` an index into up, down, left, right, stay); returns
    /// whether the episode is over. A bad action changes nothing.
    fn step(&mut self, actions: Vec<i64>) -> PyResult<bool> {
        if actions.len() != 2 {
            return Err(PyGomaError::from(ActionError::SeatCount { expected: 2, got: actions.len() }).into());
        }
        let mut acts = Vec::with_capacity(2);
        for (seat, &a) in actions.iter().enumerate() {
            let act =
                usize::try_from(a).ok().and_then(|i| overcooked::Action::ALL.get(i).copied()).ok_or_else(|| {
                    let names = " (up, down, left, right, stay)".to_string();
                    PyGomaError::from(ActionError::OutOfRange { seat, action: a, count: 5, names })
                })?;
            acts.push(act);
        }
        let out = self.kitchen.step(&acts);
        self.last_events = out.events;
        Ok(out.done)
    }

    /// Seat `seat`'s view: `height * width * channels` codes, row-major (see the Rust docs of
    /// `Kitchen::view_grid`).
    fn view(&self, seat: usize) -> PyResult<Vec<i64>> {
        Ok(self.kitchen.view_grid(seat_checked(seat, "kitchen")?))
    }

    /// The level's name.
    #[getter]
    fn name(&self) -> String {
        self.level.name().to_string()
    }
    /// Grid width.
    #[getter]
    fn width(&self) -> u16 {
        self.level.width()
    }
    /// Grid height.
    #[getter]
    fn height(&self) -> u16 {
        self.level.height()
    }
    /// Channels of a view.
    #[getter]
    fn channels(&self) -> usize {
        overcooked::VIEW_CHANNELS
    }
    /// One more than the largest code in a view.
    #[getter]
    fn code_limit(&self) -> i64 {
        overcooked::VIEW_CODE_LIMIT
    }
    /// Steps taken.
    #[getter]
    fn step_count(&self) -> u16 {
        self.kitchen.step_count()
    }
    /// The step limit.
    #[getter]
    fn max_steps(&self) -> u16 {
        overcooked::MAX_STEPS
    }
    /// Summed coldness of the dishes delivered so far.
    #[getter]
    fn coldness(&self) -> u32 {
        self.kitchen.coldness()
    }
    /// Whether every recipe is delivered.
    #[getter]
    fn all_delivered(&self) -> bool {
        self.kitchen.all_delivered()
    }
    /// Whether the episode is over (delivered, or the step limit).
    #[getter]
    fn is_done(&self) -> bool {
        self.kitchen.is_done()
    }
    /// The kitchen drawn as text.
    fn __str__(&self) -> String {
        self.kitchen.to_string()
    }
}

/// Parse symbolic messages for `plan`, naming the first that is not understood.
fn parse_messages(heard: &[String], plan: &overcooked::plan::TaskPlan) -> PyResult<Vec<overcooked::agents::Message>> {
    heard.iter().map(|m| Ok(overcooked::agents::Message::parse(m, plan).map_err(PyGomaError::from)?)).collect()
}

fn symbolic(messages: &[overcooked::agents::Message], plan: &overcooked::plan::TaskPlan) -> Vec<String> {
    messages.iter().map(|m| m.symbolic(plan)).collect()
}

/// The simulated human (the shared planner on its belief of the other room) as a policy for
/// either seat of an [`OvercookedKitchen`].
#[pyclass(module = "goma._goma")]
struct OvercookedHuman {
    plan: overcooked::plan::TaskPlan,
    human: overcooked::agents::SimHuman,
    steps_seen: Option<u16>,
}

#[pymethods]
impl OvercookedHuman {
    /// A human on `seat` of `kitchen` (at its start). Its seed is that of the seat in episode
    /// `run` of the batch runner with base seed `seed`, so a loop that drives it reproduces
    /// `goma.run_episode`.
    #[new]
    #[pyo3(signature = (kitchen, seat = 0, *, run = 0, seed = 0, settings = None))]
    fn new(
        kitchen: &OvercookedKitchen,
        seat: usize,
        run: u32,
        seed: u64,
        settings: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let seat = seat_checked(seat, "kitchen")?;
        let config = self::settings(settings)?.overcooked().map_err(PyGomaError::from)?;
        let plan = overcooked::plan::TaskPlan::new(&kitchen.kitchen);
        let ep = overcooked::runner::episode_seed(&kitchen.level, run, seed);
        let human = overcooked::agents::SimHuman::new(&plan, seat, &config, overcooked::runner::seat_seed(ep, seat));
        Ok(Self { plan, human, steps_seen: None })
    }

    /// Observe `kitchen` (its own room), take in `heard` (the other seat's messages of the last
    /// step, symbolic), and return its action index (0..5) and its messages (answers to last
    /// step's questions).
    #[pyo3(signature = (kitchen, heard = Vec::new()))]
    fn step(&mut self, kitchen: &OvercookedKitchen, heard: Vec<String>) -> PyResult<(usize, Vec<String>)> {
        let heard = parse_messages(&heard, &self.plan)?;
        self.human.plates_sent += kitchen.plates_since(&mut self.steps_seen, self.human.seat);
        self.human.perceive(&self.plan, &kitchen.kitchen, &heard);
        let says = self.human.answers(&self.plan, &kitchen.kitchen);
        let a = self.human.act(&self.plan, &kitchen.kitchen);
        Ok((action_index(a), symbolic(&says, &self.plan)))
    }

    /// [`OvercookedHuman::step`] without messages, returning only the action.
    fn act(&mut self, kitchen: &OvercookedKitchen) -> PyResult<usize> {
        Ok(self.step(kitchen, Vec::new())?.0)
    }
}

fn action_index(a: overcooked::Action) -> usize {
    overcooked::Action::ALL.iter().position(|&x| x == a).unwrap_or(4)
}

/// The assistant on seat 1 of an [`OvercookedKitchen`], driven step by step: `goma`, or the
/// `no-comm` / `heur-comm` baselines (all share its action planner).
#[pyclass(module = "goma._goma")]
struct OvercookedAssistant {
    plan: overcooked::plan::TaskPlan,
    assistant: overcooked::runner::Assistant,
    method: String,
    ask_every: u32,
    steps_seen: Option<u16>,
}

#[pymethods]
impl OvercookedAssistant {
    /// An assistant with `method` for `kitchen` (at its start); seeds as for
    /// [`OvercookedHuman::new`].
    #[new]
    #[pyo3(signature = (kitchen, method = "goma", *, run = 0, seed = 0, settings = None))]
    fn new(
        kitchen: &OvercookedKitchen,
        method: &str,
        run: u32,
        seed: u64,
        settings: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let m: OvercookedMethod = method.parse().map_err(PyGomaError::from)?;
        let talk = match m {
            OvercookedMethod::NoComm => overcooked::runner::Talk::Silent,
            OvercookedMethod::HeurComm => overcooked::runner::Talk::Heuristic,
            OvercookedMethod::Goma => overcooked::runner::Talk::Goma,
            other => {
                let reason = "is not an assistant one can drive (expected goma, no-comm or heur-comm)".to_string();
                return Err(
                    PyGomaError::from(goma_envs::Error::NotAnAssistant { method: other.to_string(), reason }).into()
                );
            }
        };
        let config = self::settings(settings)?.overcooked().map_err(PyGomaError::from)?;
        let plan = overcooked::plan::TaskPlan::new(&kitchen.kitchen);
        let ep = overcooked::runner::episode_seed(&kitchen.level, run, seed);
        let seat = overcooked::plan::ASSISTANT;
        let assistant = overcooked::runner::Assistant::new(
            &plan,
            &kitchen.kitchen,
            talk,
            &config,
            overcooked::runner::seat_seed(ep, seat),
        );
        Ok(Self { plan, assistant, method: m.name().to_string(), ask_every: config.ask_every, steps_seen: None })
    }

    /// Observe `kitchen` (its own room), take in the human's messages `heard` (symbolic),
    /// decide what to say and do: returns the action index (0..5) and the messages (at most
    /// one for GOMA). The GIL is released while GOMA plans.
    #[pyo3(signature = (kitchen, heard = Vec::new()))]
    fn step(
        &mut self,
        py: Python<'_>,
        kitchen: &OvercookedKitchen,
        heard: Vec<String>,
    ) -> PyResult<(usize, Vec<String>)> {
        guarded(|| {
            let heard = parse_messages(&heard, &self.plan)?;
            let t = kitchen.kitchen.step_count();
            self.assistant.plates_sent += kitchen.plates_since(&mut self.steps_seen, overcooked::plan::ASSISTANT);
            let (plan, k, ask_every) = (&self.plan, &kitchen.kitchen, self.ask_every);
            let assistant = &mut self.assistant;
            let (says, a) = py.detach(|| {
                assistant.perceive(plan, k, &heard);
                let says = assistant.speak(plan, k, t, ask_every);
                let a = assistant.act(plan, k);
                (says, a)
            });
            Ok((action_index(a), symbolic(&says, &self.plan)))
        })
    }

    /// The method's name.
    #[getter]
    fn method(&self) -> String {
        self.method.clone()
    }

    /// The assistant's mind as plain data: `belief` (per item, the probability of each stage
    /// fresh, held, cooking, ready, assembled), `knowledge` (items it is certain of) and, for
    /// GOMA, `scores` (its last decision's best candidate utterances with `KL − C`) and
    /// `particles`.
    fn mind(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let b = &self.assistant.belief.belief;
        let belief: serde_json::Map<String, serde_json::Value> = self
            .plan
            .items
            .iter()
            .enumerate()
            .map(|(j, it)| (it.name.clone(), serde_json::json!(b.factor(j).probs())))
            .collect();
        let knowledge: Vec<String> =
            b.knowledge(0.1).into_iter().filter_map(|j| self.plan.items.get(j).map(|it| it.name.clone())).collect();
        let mut doc = serde_json::json!({ "belief": belief, "knowledge": knowledge });
        if let Some(g) = &self.assistant.goma {
            doc["scores"] = serde_json::json!(g.last_scores);
            doc["particles"] = serde_json::json!(g.mind.particles().len());
        }
        from_json(py, &doc)
    }
}
