//! The Overcooked kitchen, its simulated human and its assistants, played step by step from
//! Python (behind `goma.envs.OvercookedEnv` and `goma.OvercookedAssistant`).

// Getters are methods for Python even when the value is the same for every kitchen.
#![allow(clippy::unused_self)]

use std::path::PathBuf;
use std::sync::Arc;

use goma_envs::experiment::eval::episode_seed;
use goma_envs::overcooked::env::{KitchenAssistantPolicy, KitchenHumanPolicy, KitchenWorld};
use goma_envs::overcooked::{self, Level, OvercookedMethod};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use crate::convert::{from_json, run_and_seed, settings, MadeFor, Replayed};
use crate::errors::PyGomaError;
use crate::shared::Shared;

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
#[pyclass(module = "goma._goma", frozen)]
struct OvercookedKitchen {
    /// The level's name and its kitchen at the start.
    made_for: MadeFor,
    state: Shared<KitchenState>,
}

/// What an [`OvercookedKitchen`]'s steps change.
struct KitchenState {
    /// Shared with the assistant's step in progress, which plans on it off the GIL (a step of
    /// the kitchen meanwhile changes a copy).
    world: Arc<KitchenWorld>,
    /// Its source and steps, for pickling.
    replayed: Replayed,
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
        let state = KitchenState { world: Arc::new(world), replayed: Replayed::new((scenario, path)) };
        Ok(Self { made_for, state: Shared::new("OvercookedKitchen", state) })
    }

    /// Pickling: the kitchen is re-created from its scenario or path and the actions of its
    /// steps are replayed (the kitchen has no randomness), so a copy is the same kitchen.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<crate::convert::Reduced<'py>> {
        Ok(slf.get().state.read()?.replayed.reduce(slf.get_type()))
    }

    /// Back to the start, then the steps of `history` (what `__reduce__` gives).
    fn __setstate__(&self, history: Vec<Vec<i64>>) -> PyResult<()> {
        crate::convert::replay(&mut *self.state.write()?, history, KitchenState::reset, |s, a| s.apply(a).map(drop))
    }

    /// The actions of every step since the start (`[human, assistant]` each).
    #[getter]
    fn history(&self) -> PyResult<Vec<Vec<i64>>> {
        Ok(self.state.read()?.replayed.history().to_vec())
    }

    /// Back to the start of the level.
    fn reset(&self) -> PyResult<()> {
        self.state.write()?.reset();
        Ok(())
    }

    /// Step both seats (`actions[i]` an index into up, down, left, right, stay); returns
    /// whether the episode is over. A bad action changes nothing.
    fn step(&self, actions: &Bound<'_, PyAny>) -> PyResult<bool> {
        let actions = crate::convert::action_indices(actions)?;
        self.state.write()?.apply(actions)
    }

    /// Seat `seat`'s view as one-hot channels: `height * width * len(channel_names)` bytes of
    /// 0/1, row-major (the Rust `Kitchen::view_one_hot`).
    fn view_one_hot<'py>(&self, py: Python<'py>, seat: usize) -> PyResult<Bound<'py, PyBytes>> {
        let world = self.world()?;
        world.view(seat).map_err(PyGomaError::from)?;
        Ok(PyBytes::new(py, &world.kitchen().view_one_hot(seat)))
    }

    /// The names of the one-hot channels, in order (`visible`, `cell:<kind>`, `agent:self`,
    /// `agent:other`, `object:plate`, `object:<ingredient>_<stage>`, `held:...`).
    #[getter]
    fn channel_names(&self) -> Vec<String> {
        overcooked::one_hot_channels()
    }

    /// Every message of the level, symbolic: per item `share_info <item>_<stage>` of each stage,
    /// then `ask_info <item>`.
    fn vocabulary(&self) -> PyResult<Vec<String>> {
        let world = self.world()?;
        Ok(world.symbolic(&world.vocabulary()))
    }

    /// Seat `seat`'s view: `height * width * channels` codes, row-major (see the Rust docs of
    /// `Kitchen::view_grid`).
    fn view(&self, seat: usize) -> PyResult<Vec<i64>> {
        Ok(self.world()?.view(seat).map_err(PyGomaError::from)?)
    }

    /// The level's name.
    #[getter]
    fn name(&self) -> PyResult<String> {
        Ok(self.world()?.level().name().to_string())
    }
    /// Grid width.
    #[getter]
    fn width(&self) -> PyResult<u16> {
        Ok(self.world()?.level().width())
    }
    /// Grid height.
    #[getter]
    fn height(&self) -> PyResult<u16> {
        Ok(self.world()?.level().height())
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
    fn step_count(&self) -> PyResult<u16> {
        Ok(self.world()?.t())
    }
    /// The step limit.
    #[getter]
    fn max_steps(&self) -> u16 {
        overcooked::MAX_STEPS
    }
    /// Summed coldness of the dishes delivered so far.
    #[getter]
    fn coldness(&self) -> PyResult<u32> {
        Ok(self.world()?.kitchen().coldness())
    }
    /// Whether every recipe is delivered.
    #[getter]
    fn all_delivered(&self) -> PyResult<bool> {
        Ok(self.world()?.kitchen().all_delivered())
    }
    /// Whether the episode is over (delivered, or the step limit).
    #[getter]
    fn is_done(&self) -> PyResult<bool> {
        Ok(self.world()?.is_done())
    }
    /// The whole kitchen drawn now: `(height, width, rgb)` with `height * width * 3` bytes,
    /// row-major (the Rust `overcooked::render`, 32 pixels a cell).
    fn frame<'py>(&self, py: Python<'py>) -> PyResult<(usize, usize, Bound<'py, PyBytes>)> {
        let f = overcooked::render::render(self.world()?.kitchen());
        Ok((f.height, f.width, PyBytes::new(py, &f.rgb)))
    }
    /// The kitchen drawn as text.
    fn __str__(&self) -> PyResult<String> {
        Ok(self.world()?.kitchen().to_string())
    }
}

impl OvercookedKitchen {
    /// The kitchen as it is now (a step of it meanwhile changes its own copy).
    fn world(&self) -> PyResult<Arc<KitchenWorld>> {
        Ok(Arc::clone(&self.state.read()?.world))
    }
}

impl KitchenState {
    fn reset(&mut self) {
        self.replayed.clear();
        Arc::make_mut(&mut self.world).reset();
    }

    /// [`OvercookedKitchen::step`] with the indices read, and kept in the history.
    fn apply(&mut self, actions: Vec<i64>) -> PyResult<bool> {
        let done = Arc::make_mut(&mut self.world).step_indices(&actions).map_err(PyGomaError::from)?;
        self.replayed.record(actions);
        Ok(done)
    }
}

/// The simulated human (the shared planner on its belief of the other room) as a policy for
/// either seat of an [`OvercookedKitchen`].
#[pyclass(module = "goma._goma", frozen)]
struct OvercookedHuman {
    policy: Shared<KitchenHumanPolicy>,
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
        let world = kitchen.world()?;
        let episode = episode_seed(world.level().name(), run, seed);
        let policy = KitchenHumanPolicy::new(&world, seat, &config, episode).map_err(PyGomaError::from)?;
        Ok(Self { policy: Shared::new("OvercookedHuman", policy), made_for: kitchen.made_for.clone() })
    }

    /// Observe `kitchen` (its own room), take in `heard` (the other seat's messages of the last
    /// step, symbolic), and return its action index (0..5) and its messages (answers to last
    /// step's questions).
    #[pyo3(signature = (kitchen, heard = Vec::new()))]
    fn step(&self, kitchen: &OvercookedKitchen, heard: Vec<String>) -> PyResult<(usize, Vec<String>)> {
        self.made_for.check(&kitchen.made_for, "human")?;
        let mut policy = self.policy.write()?;
        let world = kitchen.world()?;
        let heard = world.parse_messages(&heard).map_err(PyGomaError::from)?;
        let (a, says) = policy.step(&world, &heard);
        Ok((a.index(), world.symbolic(&says)))
    }

    /// [`OvercookedHuman::step`] without messages, returning only the action.
    fn act(&self, kitchen: &OvercookedKitchen) -> PyResult<usize> {
        Ok(self.step(kitchen, Vec::new())?.0)
    }
}

/// The assistant on seat 1 of an [`OvercookedKitchen`], driven step by step: `goma`,
/// `goma-value`, or the `no-comm` / `heur-comm` baselines (all share its action planner).
#[pyclass(module = "goma._goma", frozen)]
struct OvercookedAssistant {
    policy: Shared<KitchenAssistantPolicy>,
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
        let world = kitchen.world()?;
        let episode = episode_seed(world.level().name(), run, seed);
        let policy = KitchenAssistantPolicy::new(&world, method, &config, episode).map_err(PyGomaError::from)?;
        Ok(Self { policy: Shared::new("OvercookedAssistant", policy), made_for: kitchen.made_for.clone(), method })
    }

    /// Observe `kitchen` (its own room), take in the human's messages `heard` (symbolic),
    /// decide what to say and do: returns the action index (0..5) and the messages (at most
    /// one for GOMA). It plans off the GIL, on a copy of itself kept only when the step is
    /// done: Ctrl-C (a `KeyboardInterrupt` within a tenth of a second) leaves it as it was, the
    /// step not taken; the planning in progress runs on to its end in the background, its
    /// result dropped.
    #[pyo3(signature = (kitchen, heard = Vec::new()))]
    fn step(&self, py: Python<'_>, kitchen: &OvercookedKitchen, heard: Vec<String>) -> PyResult<(usize, Vec<String>)> {
        self.made_for.check(&kitchen.made_for, "assistant")?;
        let mut policy = self.policy.write()?;
        let world = kitchen.world()?;
        let heard = world.parse_messages(&heard).map_err(PyGomaError::from)?;
        let mut trial = policy.clone();
        let (trial, a, says) = crate::interrupt::abandonable(py, move || {
            let (a, says) = trial.step(&world, &heard);
            (trial, a.index(), world.symbolic(&says))
        })?;
        *policy = trial;
        Ok((a, says))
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
        let doc = serde_json::to_value(self.policy.read()?.mind())
            .map_err(|e| crate::errors::bug(&format!("the mind as data: {e}")))?;
        from_json(py, &doc)
    }
}
