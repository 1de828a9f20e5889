//! `goma._goma`: the Python extension module, a thin layer over `goma-envs`.
//!
//! It runs episodes and whole evaluations of both domains with the same code as the `goma`
//! CLI (so the same seed gives the same records), releasing the GIL while they run, and turns
//! every error into an exception of one hierarchy rooted at `goma.GomaError` that names what
//! was wrong. Records and summaries cross as JSON text parsed by Python's `json`, so they are
//! exactly what `goma eval` writes to `episodes.jsonl` and `summary.json`.

// pyo3 extracts the arguments of Python-facing functions as owned values.
#![allow(clippy::needless_pass_by_value)]
// Getters are methods for Python even when the value is the same for every kitchen.
#![allow(clippy::unused_self)]

use std::path::PathBuf;

use goma_envs::eval::{Batch, BatchError, EpisodeRecord};
use goma_envs::household::{self, Episode, HouseholdMethod};
use goma_envs::overcooked::{self, Level, OvercookedMethod};
use goma_envs::settings::{SettingValue, Settings};
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};

pyo3::create_exception!(goma, GomaError, PyException, "Base of every error goma raises.");
pyo3::create_exception!(goma, LevelError, GomaError, "An Overcooked level that is missing or malformed.");
pyo3::create_exception!(
    goma,
    EpisodeError,
    GomaError,
    "A household episode or scene graph that is missing or malformed."
);
pyo3::create_exception!(goma, SettingsError, GomaError, "A bad argument: unknown method, domain, scenario or setting.");
pyo3::create_exception!(goma, ActionError, GomaError, "An action that is not one of the environment's.");
pyo3::create_exception!(goma, MessageError, GomaError, "A message that is not one of the domain's (symbolic form).");

/// The goma version string.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// The two domains.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Domain {
    Household,
    Overcooked,
}

impl Domain {
    fn parse(name: &str) -> PyResult<Domain> {
        match name {
            "household" => Ok(Domain::Household),
            "overcooked" => Ok(Domain::Overcooked),
            other => {
                Err(SettingsError::new_err(format!("unknown domain `{other}` (expected household or overcooked)")))
            }
        }
    }
}

/// Settings from a Python dict of keyword values (`None`: the defaults).
fn settings(dict: Option<&Bound<'_, PyDict>>) -> PyResult<Settings> {
    let mut s = Settings::default();
    let Some(dict) = dict else { return Ok(s) };
    for (key, value) in dict.iter() {
        let name: String = key.extract().map_err(|_| SettingsError::new_err("setting names must be strings"))?;
        let v = if value.is_instance_of::<PyBool>() {
            SettingValue::Bool(value.extract::<bool>()?)
        } else {
            let n: f64 = value.extract().map_err(|_| {
                SettingsError::new_err(format!("setting `{name}`: expected a number, got {}", type_name(&value)))
            })?;
            SettingValue::Number(n)
        };
        s.set(&name, v).map_err(SettingsError::new_err)?;
    }
    Ok(s)
}

fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type().name().map_or_else(|_| "?".to_string(), |n| n.to_string())
}

/// The levels to run: `path` (a file or folder), else the built-in named `scenario`, else all
/// built-ins.
fn levels(scenario: Option<&str>, path: Option<PathBuf>) -> PyResult<Vec<Level>> {
    let out = match (path, scenario) {
        (Some(p), _) => Level::load_all(&p),
        (None, Some(name)) => overcooked::builtin_level(name).map(|l| vec![l]),
        (None, None) => overcooked::builtin_levels(),
    };
    out.map_err(|e| LevelError::new_err(e.to_string()))
}

/// The household episodes to run, the same way.
fn episodes(scenario: Option<&str>, path: Option<PathBuf>) -> PyResult<Vec<Episode>> {
    let all = match path {
        Some(p) => household::load_episodes(&p).map_err(|e| EpisodeError::new_err(e.to_string()))?,
        None => household::builtin_episodes().map_err(|e| EpisodeError::new_err(e.to_string()))?,
    };
    match scenario {
        None => Ok(all),
        Some(name) => {
            let names: Vec<String> = all.iter().map(|e| e.name.clone()).collect();
            let found: Vec<Episode> = all.into_iter().filter(|e| e.name == name).collect();
            if found.is_empty() {
                return Err(SettingsError::new_err(format!(
                    "no household scenario `{name}` (known: {})",
                    names.join(", ")
                )));
            }
            Ok(found)
        }
    }
}

/// Run `f`, turning a Rust panic (a bug) into a `GomaError` instead of letting it reach Python.
fn guarded<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or_else(|panic| {
        let what = panic
            .downcast_ref::<&str>()
            .map(ToString::to_string)
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_string());
        Err(GomaError::new_err(format!("internal error in goma (please report it): {what}")))
    })
}

/// Parse JSON text into Python objects with the standard library.
fn from_json(py: Python<'_>, text: &str) -> PyResult<Py<PyAny>> {
    Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
}

fn record_json(record: &EpisodeRecord) -> String {
    serde_json::to_string(record).unwrap_or_default()
}

/// The names of the built-in scenarios of `domain` (recipes, or household scenarios).
#[pyfunction]
fn builtin_scenarios(domain: &str) -> PyResult<Vec<String>> {
    Ok(match Domain::parse(domain)? {
        Domain::Overcooked => overcooked::BUILTIN_LEVELS.iter().map(|s| (*s).to_string()).collect(),
        Domain::Household => episodes(None, None)?.into_iter().map(|e| e.name).collect(),
    })
}

/// Run one episode and return its record (a dict, as one line of `episodes.jsonl`); with
/// `log=True` the dict also holds `"log"`, the step log `goma ... run` prints.
#[pyfunction]
#[pyo3(signature = (domain, method = "goma", *, scenario = None, path = None, run = 0, seed = 0, settings = None, log = false))]
#[allow(clippy::too_many_arguments)]
fn run_episode(
    py: Python<'_>,
    domain: &str,
    method: &str,
    scenario: Option<String>,
    path: Option<PathBuf>,
    run: u32,
    seed: u64,
    settings: Option<&Bound<'_, PyDict>>,
    log: bool,
) -> PyResult<Py<PyAny>> {
    guarded(|| {
        let domain = Domain::parse(domain)?;
        let s = self::settings(settings)?;
        let text = match domain {
            Domain::Overcooked => {
                let m: OvercookedMethod = method.parse().map_err(SettingsError::new_err)?;
                let config = s.overcooked().map_err(SettingsError::new_err)?;
                let level = levels(scenario.as_deref(), path)?
                    .into_iter()
                    .next()
                    .ok_or_else(|| LevelError::new_err("no level"))?;
                let out = py.detach(|| overcooked::run_episode(&level, m, run, seed, &config));
                let (record, steps) = out.map_err(|e| LevelError::new_err(format!("level `{}`: {e}", level.name())))?;
                with_log(&record, log.then(|| serde_json::to_value(&steps).unwrap_or_default()))
            }
            Domain::Household => {
                let m: HouseholdMethod = method.parse().map_err(SettingsError::new_err)?;
                let config = s.household().map_err(SettingsError::new_err)?;
                let ep = episodes(scenario.as_deref(), path)?
                    .into_iter()
                    .next()
                    .ok_or_else(|| EpisodeError::new_err("no episode"))?;
                let (record, steps) = py.detach(|| household::run_episode(&ep, 0, m, run, seed, &config));
                with_log(&record, log.then(|| serde_json::to_value(&steps).unwrap_or_default()))
            }
        };
        from_json(py, &text)
    })
}

fn with_log(record: &EpisodeRecord, log: Option<serde_json::Value>) -> String {
    match log {
        None => record_json(record),
        Some(steps) => {
            let mut v = serde_json::to_value(record).unwrap_or_default();
            if let Some(map) = v.as_object_mut() {
                map.insert("log".into(), steps);
            }
            v.to_string()
        }
    }
}

fn batch_error(e: BatchError, domain: Domain) -> PyErr {
    match e {
        BatchError::UnknownMethod(m) => SettingsError::new_err(m),
        BatchError::NoMethods => SettingsError::new_err("methods: give at least one method"),
        BatchError::Episode { .. } if domain == Domain::Overcooked => LevelError::new_err(e.to_string()),
        BatchError::Episode { .. } => EpisodeError::new_err(e.to_string()),
    }
}

/// Evaluate methods on a domain's scenarios (both domains when `domain` is None), as `goma
/// eval` does: returns `{"records": [...], "summary": {...}}`, the records of `episodes.jsonl`
/// and the document of `summary.json`.
#[pyfunction]
#[pyo3(signature = (domain = None, methods = None, *, runs = None, seed = 0, path = None, jobs = None, settings = None))]
#[allow(clippy::too_many_arguments)]
fn evaluate(
    py: Python<'_>,
    domain: Option<&str>,
    methods: Option<Vec<String>>,
    runs: Option<u32>,
    seed: u64,
    path: Option<PathBuf>,
    jobs: Option<usize>,
    settings: Option<&Bound<'_, PyDict>>,
) -> PyResult<Py<PyAny>> {
    guarded(|| {
        let domains = match domain {
            Some(d) => vec![Domain::parse(d)?],
            None if path.is_some() => {
                return Err(SettingsError::new_err("path: name the domain it holds scenarios of"));
            }
            None => vec![Domain::Household, Domain::Overcooked],
        };
        let s = self::settings(settings)?;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(jobs.unwrap_or(0))
            .build()
            .map_err(|e| GomaError::new_err(format!("cannot start worker threads: {e}")))?;
        let mut batches: Vec<Batch> = Vec::new();
        for d in domains {
            let batch = match d {
                Domain::Overcooked => {
                    let names = methods.clone().unwrap_or_else(|| split(overcooked::runner::DEFAULT_METHODS));
                    let config = s.overcooked().map_err(SettingsError::new_err)?;
                    let levels = levels(None, path.clone())?;
                    py.detach(|| {
                        pool.install(|| {
                            overcooked::evaluate(&levels, &names, runs.unwrap_or(10), seed, &config, &|| {})
                        })
                    })
                }
                Domain::Household => {
                    let names = methods.clone().unwrap_or_else(|| split(household::runner::DEFAULT_METHODS));
                    let config = s.household().map_err(SettingsError::new_err)?;
                    let episodes = episodes(None, path.clone())?;
                    py.detach(|| {
                        pool.install(|| {
                            household::evaluate(&episodes, &names, runs.unwrap_or(3), seed, &config, &|| {})
                        })
                    })
                }
            };
            batches.push(batch.map_err(|e| batch_error(e, d))?);
        }
        let records: Vec<EpisodeRecord> = batches.iter().flat_map(|b| b.records.iter().cloned()).collect();
        let doc = serde_json::json!({ "records": records, "summary": goma_envs::eval::summary_json(&batches) });
        from_json(py, &doc.to_string())
    })
}

fn split(list: &str) -> Vec<String> {
    list.split(',').map(str::to_string).collect()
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
        overcooked::Kitchen::new(level, 2).map_err(|e| LevelError::new_err(format!("level `{}`: {e}", level.name())))
    }
}

#[pymethods]
impl OvercookedKitchen {
    /// The built-in recipe `scenario`, or the first level of `path`, or Burger.
    #[new]
    #[pyo3(signature = (scenario = None, path = None))]
    fn new(scenario: Option<String>, path: Option<PathBuf>) -> PyResult<Self> {
        let level = levels(scenario.as_deref().or(Some("burger")).filter(|_| path.is_none()), path)?
            .into_iter()
            .next()
            .ok_or_else(|| LevelError::new_err("no level"))?;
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
            return Err(ActionError::new_err(format!("give one action per seat (2), got {}", actions.len())));
        }
        let mut acts = Vec::with_capacity(2);
        for (seat, &a) in actions.iter().enumerate() {
            let act =
                usize::try_from(a).ok().and_then(|i| overcooked::Action::ALL.get(i).copied()).ok_or_else(|| {
                    ActionError::new_err(format!(
                        "seat {seat}: action {a} is not one of 0..5 (up, down, left, right, stay)"
                    ))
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
        if seat >= 2 {
            return Err(ActionError::new_err(format!("no seat {seat}: the kitchen has 2")));
        }
        Ok(self.kitchen.view_grid(seat))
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
    heard.iter().map(|m| overcooked::agents::Message::parse(m, plan).map_err(MessageError::new_err)).collect()
}

fn symbolic(messages: &[overcooked::agents::Message], plan: &overcooked::plan::TaskPlan) -> Vec<String> {
    messages.iter().map(|m| m.symbolic(plan)).collect()
}

fn seat_checked(seat: usize) -> PyResult<usize> {
    if seat < 2 {
        Ok(seat)
    } else {
        Err(SettingsError::new_err(format!("no seat {seat}: the kitchen has 2")))
    }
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
        let seat = seat_checked(seat)?;
        let config = self::settings(settings)?.overcooked().map_err(SettingsError::new_err)?;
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
        let m: OvercookedMethod = method.parse().map_err(SettingsError::new_err)?;
        let talk = match m {
            OvercookedMethod::NoComm => overcooked::runner::Talk::Silent,
            OvercookedMethod::HeurComm => overcooked::runner::Talk::Heuristic,
            OvercookedMethod::Goma => overcooked::runner::Talk::Goma,
            other => {
                return Err(SettingsError::new_err(format!(
                    "`{other}` is not an assistant one can drive (expected goma, no-comm or heur-comm)"
                )))
            }
        };
        let config = self::settings(settings)?.overcooked().map_err(SettingsError::new_err)?;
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
            doc["particles"] = serde_json::json!(g.mind.particles.len());
        }
        from_json(py, &doc.to_string())
    }
}

/// A household episode played step by step: the state behind `goma.envs.HouseholdEnv`.
#[pyclass(module = "goma._goma")]
struct HouseholdWorld {
    world: household::env::World,
}

#[pymethods]
impl HouseholdWorld {
    /// The built-in scenario `scenario`, or the first episode of `path`, or the first built-in.
    #[new]
    #[pyo3(signature = (scenario = None, path = None))]
    fn new(scenario: Option<String>, path: Option<PathBuf>) -> PyResult<Self> {
        let ep = episodes(scenario.as_deref(), path)?
            .into_iter()
            .next()
            .ok_or_else(|| EpisodeError::new_err("no episode"))?;
        Ok(Self { world: household::env::World::new(ep) })
    }

    /// Back to the start of the episode.
    fn reset(&mut self) {
        self.world.reset();
    }

    /// Do `actions[i]` (an index into `action_names()`, 0 nothing) for the human (0) and the
    /// assistant (1); returns each seat's failure message (None: done). A failed action changes
    /// nothing; an index out of range is an `ActionError` and nothing is done.
    fn step(&mut self, actions: Vec<i64>) -> PyResult<Vec<Option<String>>> {
        if actions.len() != 2 {
            return Err(ActionError::new_err(format!("give one action per seat (2), got {}", actions.len())));
        }
        let mut idx = [0usize; 2];
        for (seat, &a) in actions.iter().enumerate() {
            idx[seat] =
                usize::try_from(a).map_err(|_| ActionError::new_err(format!("seat {seat}: action {a} is negative")))?;
        }
        self.world.step(idx).map(Vec::from).map_err(ActionError::new_err)
    }

    /// Seat `seat`'s view: `len(node_ids) * 4` codes (seen, held by, openness, room).
    fn view(&self, seat: usize) -> PyResult<Vec<i64>> {
        Ok(self.world.view(seat_checked(seat)?))
    }

    /// The actions, as VirtualHome script lines (index i + 1 of a step; 0 does nothing).
    fn action_names(&self) -> Vec<String> {
        self.world.actions.iter().map(ToString::to_string).collect()
    }

    /// The node ids, in the order of view rows.
    #[getter]
    fn node_ids(&self) -> Vec<u32> {
        self.world.nodes.clone()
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

/// Parse household messages against `world`'s graph, naming the first not understood.
fn household_messages(heard: &[String], world: &household::env::World) -> PyResult<Vec<household::Message>> {
    heard
        .iter()
        .map(|m| {
            household::Message::parse(m, |id| world.graph.node(id).map(|n| n.class_name.clone()))
                .map_err(|e| MessageError::new_err(format!("message `{m}`: {e}")))
        })
        .collect()
}

/// The household's simulated human (its goal, its belief, its planner) as a policy for seat 0
/// of a [`HouseholdWorld`]; seeded as in episode `run` of base seed `seed`. With
/// `asks_for_help` it asks the assistant for help at the first step, as in a team episode.
#[pyclass(module = "goma._goma")]
struct HouseholdHuman {
    policy: household::env::HumanPolicy,
}

#[pymethods]
impl HouseholdHuman {
    #[new]
    #[pyo3(signature = (world, *, run = 0, seed = 0, asks_for_help = false, settings = None))]
    fn new(
        world: &HouseholdWorld,
        run: u32,
        seed: u64,
        asks_for_help: bool,
        settings: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let config = self::settings(settings)?.household().map_err(SettingsError::new_err)?;
        let ep_seed = household::runner::episode_seed(&world.world.episode, run, seed);
        let policy = if asks_for_help {
            household::env::HumanPolicy::with_assistant(&world.world, &config, ep_seed)
        } else {
            household::env::HumanPolicy::new(&world.world, &config, ep_seed)
        };
        Ok(Self { policy })
    }

    /// Its next action index in `world` (no messages).
    fn act(&mut self, world: &HouseholdWorld) -> usize {
        self.policy.act(&world.world)
    }

    /// Take in `heard` (the assistant's messages of the last step, symbolic), and return its
    /// action index and what it says (the request at the first step, answers).
    #[pyo3(signature = (world, heard = Vec::new()))]
    fn step(&mut self, world: &HouseholdWorld, heard: Vec<String>) -> PyResult<(usize, Vec<String>)> {
        let heard = household_messages(&heard, &world.world)?;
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
        run: u32,
        seed: u64,
        settings: Option<&Bound<'_, PyDict>>,
        message_likelihood: Option<Py<PyAny>>,
    ) -> PyResult<Self> {
        let m: HouseholdMethod = method.parse().map_err(SettingsError::new_err)?;
        let config = self::settings(settings)?.household().map_err(SettingsError::new_err)?;
        let ep_seed = household::runner::episode_seed(&world.world.episode, run, seed);
        let policy =
            household::env::AssistantPolicy::new(&world.world, m, &config, ep_seed).map_err(SettingsError::new_err)?;
        Ok(Self { policy, method: m.name().to_string(), message_likelihood })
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
        let heard = household_messages(&heard, &world.world)?;
        let cb = self.message_likelihood.as_ref().map(|c| c.clone_ref(py));
        let mut hook = |m: &household::Message,
                        goals: &[Vec<household::Predicate>]|
         -> Result<Option<Vec<f64>>, String> {
            let Some(cb) = &cb else { return Ok(None) };
            let goals: Vec<Vec<String>> = goals.iter().map(|g| g.iter().map(ToString::to_string).collect()).collect();
            let r = cb.bind(py).call1((m.symbolic(), goals)).map_err(|e| format!("raised {e}"))?;
            if r.is_none() {
                return Ok(None);
            }
            r.extract::<Vec<f64>>()
                .map(Some)
                .map_err(|_| format!("returned {}, expected a list of numbers or None", type_name(&r)))
        };
        let policy = &mut self.policy;
        let w = &world.world;
        let (heard_ok, (a, says)) = guarded(|| {
            let heard_ok = policy.hear(w, &heard, &mut hook);
            Ok((heard_ok, py.detach(|| policy.decide(w, human_action))))
        })?;
        let says: Vec<String> = says.iter().map(household::Message::symbolic).collect();
        if let Err(e) = heard_ok {
            let kwargs = PyDict::new(py);
            kwargs.set_item("action", a)?;
            kwargs.set_item("messages", says)?;
            let err =
                py.import("goma.llm")?.getattr("CallbackError")?.call(("message_likelihood", e), Some(&kwargs))?;
            return Err(PyErr::from_value(err));
        }
        Ok((a, says))
    }

    /// The method's name.
    #[getter]
    fn method(&self) -> String {
        self.method.clone()
    }

    /// The assistant's mind as plain data: `knowledge` (the objects whose location it knows, as
    /// `class(id)`), `request` (the predicates asked for), `inferred`
    /// (what it believes the goal holds beyond them), `goal_posterior` (the ten likeliest goals
    /// with their probabilities), `scores` (its last decision's best candidate utterances with
    /// `KL − C`).
    fn mind(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let a = &self.policy.assistant;
        let preds = |v: &[household::Predicate]| v.iter().map(ToString::to_string).collect::<Vec<_>>();
        let posterior: Vec<serde_json::Value> = a
            .goal_posterior()
            .into_iter()
            .take(10)
            .map(|(g, p)| serde_json::json!({ "goal": preds(&g), "p": p }))
            .collect();
        let mut scores = a.last_scores.clone();
        scores.sort_by(|x, y| y.reward.total_cmp(&x.reward));
        let knowledge: Vec<String> =
            self.policy.knowledge().into_iter().map(|(class, id)| format!("{class}({id})")).collect();
        let doc = serde_json::json!({
            "knowledge": knowledge,
            "request": preds(&a.request),
            "inferred": preds(&a.inferred_extra()),
            "goal_posterior": posterior,
            "scores": scores,
        });
        from_json(py, &doc.to_string())
    }
}

/// The native module.
#[pymodule]
fn _goma(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add_function(wrap_pyfunction!(builtin_scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(run_episode, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    m.add("GomaError", py.get_type::<GomaError>())?;
    m.add("LevelError", py.get_type::<LevelError>())?;
    m.add("EpisodeError", py.get_type::<EpisodeError>())?;
    m.add("SettingsError", py.get_type::<SettingsError>())?;
    m.add("ActionError", py.get_type::<ActionError>())?;
    m.add("MessageError", py.get_type::<MessageError>())?;
    m.add_class::<OvercookedAssistant>()?;
    m.add_class::<HouseholdWorld>()?;
    m.add_class::<HouseholdHuman>()?;
    m.add_class::<HouseholdAssistant>()?;
    m.add_class::<OvercookedKitchen>()?;
    m.add_class::<OvercookedHuman>()?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
