//! The Overcooked kitchen, its simulated human and its assistants, played step by step from
//! Python (behind `goma.envs.OvercookedEnv` and `goma.OvercookedAssistant`).

// Getters are methods for Python even when the value is the same for every kitchen.
#![allow(clippy::unused_self)]

use std::path::PathBuf;

use goma_envs::overcooked::env::{KitchenAssistantPolicy, KitchenHumanPolicy, KitchenWorld};
use goma_envs::overcooked::runner::episode_seed;
use goma_envs::overcooked::{self, Level, OvercookedMethod};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use crate::convert::{from_json, run_and_seed, settings, MadeFor};
use crate::errors::{guarded, PyGomaError};

/// The first level of `path`, else the built-in `scenario`, else Burger.
fn first_level(scenario: Option<&str>, path: Option<PathBuf>) -> PyResult<Level> {
    let name = if path.is_none() { Some(scenario.unwrap_or("burger")) } else { scenario };
    let levels = goma_envs::domain::select_levels(path.as_deref(), name).map_err(PyGomaError::from)?;
    Ok(levels.into_iter().next().expect("at least one level is selected, or an error"))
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
    world: KitchenWorld,
    /// Where the level came from (`__reduce__` re-creates the kitchen from it).
    source: (Option<String>, Option<PathBuf>),
    /// The actions of every step since the start, as given (a pickle replays them).
    history: Vec<Vec<i64>>,
    /// The level's name and its kitchen at the start.
    made_for: MadeFor,
}

#[pymethods]
impl OvercookedKitchen {
    /// The built-in recipe `scenario`, or the first level of `path`, or Burger.
    #[new]
    #[pyo3(signature = (scenario = None, path = None))]
    fn new(scenario: Option<String>, path: Option<PathBuf>) -> PyResult<Self> {
        let level = first_level(scenario.as_deref(), path.clone())?;
        let world = KitchenWorld::new(&level, 2).map_err(PyGomaError::from)?;
        let made_for = MadeFor::new(level.name(), &[world.kitchen().to_string()]);
        Ok(Self { world, source: (scenario, path), history: Vec::new(), made_for })
    }

    /// Pickling: the kitchen is re-created from its scenario or path and the actions of its
    /// steps are replayed (the kitchen has no randomness), so a copy is the same kitchen.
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

    /// Back to the start of the level.
    fn reset(&mut self) {
        self.history.clear();
        self.world.reset();
    }

    /// Step both seats (`actions[i]` an index into up, down, left, right, stay); returns
    /// whether the episode is over. A bad action changes nothing.
    fn step(&mut self, actions: &Bound<'_, PyAny>) -> PyResult<bool> {
        self.apply(crate::convert::action_indices(actions)?)
    }

    /// Seat `seat`'s view as one-hot channels: `height * width * len(channel_names)` bytes of
    /// 0/1, row-major (the Rust `Kitchen::view_one_hot`).
    fn view_one_hot<'py>(&self, py: Python<'py>, seat: usize) -> PyResult<Bound<'py, PyBytes>> {
        self.world.view(seat).map_err(PyGomaError::from)?;
        Ok(PyBytes::new(py, &self.world.kitchen().view_one_hot(seat)))
    }

    /// The names of the one-hot channels, in order (`visible`, `cell:<kind>`, `agent:self`,
    /// `agent:other`, `object:plate`, `object:<ingredient>_<stage>`, `held:...`).
    #[getter]
    fn channel_names(&self) -> Vec<String> {
        overcooked::one_hot_channels()
    }

    /// Every message of the level, symbolic: per item `share_info <item>_<stage>` of each stage,
    /// then `ask_info <item>`.
    fn vocabulary(&self) -> Vec<String> {
        self.world.symbolic(&self.world.vocabulary())
    }

    /// Seat `seat`'s view: `height * width * channels` codes, row-major (see the Rust docs of
    /// `Kitchen::view_grid`).
    fn view(&self, seat: usize) -> PyResult<Vec<i64>> {
        Ok(self.world.view(seat).map_err(PyGomaError::from)?)
    }

    /// The level's name.
    #[getter]
    fn name(&self) -> String {
        self.world.level().name().to_string()
    }
    /// Grid width.
    #[getter]
    fn width(&self) -> u16 {
        self.world.level().width()
    }
    /// Grid height.
    #[getter]
    fn height(&self) -> u16 {
        self.world.level().height()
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
        self.world.t()
    }
    /// The step limit.
    #[getter]
    fn max_steps(&self) -> u16 {
        overcooked::MAX_STEPS
    }
    /// Summed coldness of the dishes delivered so far.
    #[getter]
    fn coldness(&self) -> u32 {
        self.world.kitchen().coldness()
    }
    /// Whether every recipe is delivered.
    #[getter]
    fn all_delivered(&self) -> bool {
        self.world.kitchen().all_delivered()
    }
    /// Whether the episode is over (delivered, or the step limit).
    #[getter]
    fn is_done(&self) -> bool {
        self.world.is_done()
    }
    /// The whole kitchen drawn now: `(height, width, rgb)` with `height * width * 3` bytes,
    /// row-major (the Rust `overcooked::render`, 32 pixels a cell).
    fn frame<'py>(&self, py: Python<'py>) -> (usize, usize, Bound<'py, PyBytes>) {
        let f = overcooked::render::render(self.world.kitchen());
        (f.height, f.width, PyBytes::new(py, &f.rgb))
    }
    /// The kitchen drawn as text.
    fn __str__(&self) -> String {
        self.world.kitchen().to_string()
    }
}

impl OvercookedKitchen {
    /// Which kitchen this is, for the policies made for it.
    fn made_for(&self) -> MadeFor {
        self.made_for.clone()
    }

    /// [`OvercookedKitchen::step`] with the indices read, and kept in the history.
    fn apply(&mut self, actions: Vec<i64>) -> PyResult<bool> {
        let done = self.world.step_indices(&actions).map_err(PyGomaError::from)?;
        self.history.push(actions);
        Ok(done)
    }
}

/// The simulated human (the shared planner on its belief of the other room) as a policy for
/// either seat of an [`OvercookedKitchen`].
#[pyclass(module = "goma._goma")]
struct OvercookedHuman {
    policy: KitchenHumanPolicy,
    made_for: MadeFor,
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
        run: i128,
        seed: i128,
        settings: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let (run, seed) = run_and_seed(run, seed)?;
        let config = self::settings(settings)?.overcooked().map_err(PyGomaError::from)?;
        let world = &kitchen.world;
        let episode = episode_seed(world.level(), run, seed);
        let policy = KitchenHumanPolicy::new(world, seat, &config, episode).map_err(PyGomaError::from)?;
        Ok(Self { policy, made_for: kitchen.made_for() })
    }

    /// Observe `kitchen` (its own room), take in `heard` (the other seat's messages of the last
    /// step, symbolic), and return its action index (0..5) and its messages (answers to last
    /// step's questions).
    #[pyo3(signature = (kitchen, heard = Vec::new()))]
    fn step(&mut self, kitchen: &OvercookedKitchen, heard: Vec<String>) -> PyResult<(usize, Vec<String>)> {
        self.made_for.check(&kitchen.made_for(), "human")?;
        let world = &kitchen.world;
        let heard = world.parse_messages(&heard).map_err(PyGomaError::from)?;
        let (a, says) = self.policy.step(world, &heard);
        Ok((a.index(), world.symbolic(&says)))
    }

    /// [`OvercookedHuman::step`] without messages, returning only the action.
    fn act(&mut self, kitchen: &OvercookedKitchen) -> PyResult<usize> {
        Ok(self.step(kitchen, Vec::new())?.0)
    }
}

/// The assistant on seat 1 of an [`OvercookedKitchen`], driven step by step: `goma`,
/// `goma-value`, or the `no-comm` / `heur-comm` baselines (all share its action planner).
#[pyclass(module = "goma._goma")]
struct OvercookedAssistant {
    policy: KitchenAssistantPolicy,
    made_for: MadeFor,
    method: OvercookedMethod,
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
        run: i128,
        seed: i128,
        settings: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let method: OvercookedMethod = method.parse().map_err(PyGomaError::from)?;
        let (run, seed) = run_and_seed(run, seed)?;
        let config = self::settings(settings)?.overcooked().map_err(PyGomaError::from)?;
        let world = &kitchen.world;
        let episode = episode_seed(world.level(), run, seed);
        let policy = KitchenAssistantPolicy::new(world, method, &config, episode).map_err(PyGomaError::from)?;
        Ok(Self { policy, made_for: kitchen.made_for(), method })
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
        self.made_for.check(&kitchen.made_for(), "assistant")?;
        guarded(|| {
            let world = &kitchen.world;
            let heard = world.parse_messages(&heard).map_err(PyGomaError::from)?;
            let policy = &mut self.policy;
            let (a, says) = py.detach(|| policy.step(world, &heard));
            Ok((a.index(), world.symbolic(&says)))
        })
    }

    /// The method's name.
    #[getter]
    fn method(&self) -> String {
        self.method.name().to_string()
    }

    /// The assistant's mind as plain data: `belief` (per item, the probability of each stage
    /// by name: `{"patty": {"fresh": p, "held": p, "cooking": p, "ready": p, "assembled": p}}`), `knowledge` (items it is certain of) and, for
    /// GOMA, `scores` (its last decision's best candidate utterances, best first, as
    /// `{"utterance", "score"}` with the score `KL − C`) and
    /// `particles`.
    fn mind(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let doc = serde_json::to_value(self.policy.mind())
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
        from_json(py, &doc)
    }
}
