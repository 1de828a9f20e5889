//! A sweep: a grid of axes — conditions, settings, base seeds, scenario folders — expanded into
//! cells, each one `goma eval` run (one domain, its settings, seed and scenarios, every method);
//! the cells' episodes run in shards anywhere (the Python package's `goma.sweep` runs them on a
//! thread pool or as Ray tasks) and are gathered into one results folder per cell, the folder
//! `goma eval --out` writes for the same run, byte for byte.
//!
//! A sweep's folder:
//! - `sweep.json`: the grid as given, its cells and goma's version, written before any episode
//!   runs; a rerun of the same grid into the folder resumes it, another grid is refused.
//!   `"complete": true` once every cell is.
//! - `<cell>/episodes.jsonl`, `<cell>/summary.json`: the cell's results folder
//!   ([`crate::experiment::results`]): a journal of finished episodes while it runs (each shard's records
//!   appended as whole lines; a rerun runs only the episodes missing, and a record already there
//!   is not written twice), then the records in order and the summary.
//! - `grid.json`, `grid.md`: the grid table of the cells that are complete ([`crate::experiment::table`]);
//!   `goma plot DIR` draws `grid.json`.
//! - `.goma.lock` while a sweep writes into it.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use serde::{Deserialize, Serialize};

use crate::domain::{self, Domain, Planned, Scenarios};
use crate::error::Error;
use crate::experiment::eval::{batch_episodes, key_of, Control, EpisodeKey, EpisodeRecord};
use crate::experiment::grid::{grid_methods, Condition};
use crate::experiment::results::{self, Claimed, Mode, ResultsError};
use crate::experiment::settings::SettingsError;
use crate::experiment::settings::{self, SettingValue, Settings, SETTING_NAMES};
use crate::experiment::table::{self, DomainSummary, GridEntry};
use crate::refusal::UnknownName;

/// The sweep's own file: the grid, its cells, the version.
pub const SWEEP: &str = "sweep.json";

/// Why a sweep cannot be planned, started or finished.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A grid that says something wrong; the message names the part.
    #[error("grid: {0}")]
    Grid(String),
    /// The folder holds a sweep of another grid.
    #[error("{}: holds a sweep of another grid ({what}); give another folder, or force to start afresh in it", dir.display())]
    OtherGrid {
        /// The folder.
        dir: PathBuf,
        /// What differs.
        what: String,
    },
    /// A folder that holds files but no sweep.
    #[error("{}: exists, is not empty and holds no {SWEEP}; give another folder, or force to start afresh in it", .0.display())]
    NotASweep(PathBuf),
    /// A record given to a cell that is not one of its episodes.
    #[error("cell {cell}: {what}")]
    Foreign {
        /// The cell's name.
        cell: String,
        /// What was wrong with it.
        what: String,
    },
    /// Scenarios loaded where a shard runs that are not the ones the sweep was planned with.
    #[error("cell {cell}: the scenarios at {place} here hash {found}, not {expected} as where the sweep was planned; every machine needs the same files at the same path")]
    Scenarios {
        /// The cell's name.
        cell: String,
        /// Where they were loaded from.
        place: String,
        /// The planned hash.
        expected: String,
        /// This machine's.
        found: String,
    },
    /// The results folder.
    #[error(transparent)]
    Results(#[from] ResultsError),
    /// The domain's work a cell runs through the registry: its scenarios, settings, batch.
    #[error(transparent)]
    Run(#[from] Error),
}

impl From<SettingsError> for SweepError {
    fn from(e: SettingsError) -> Self {
        Self::Run(e.into())
    }
}

impl From<UnknownName> for SweepError {
    fn from(e: UnknownName) -> Self {
        Self::Run(e.into())
    }
}

fn grid_error(message: impl Into<String>) -> SweepError {
    SweepError::Grid(message.into())
}

/// One value, or a list of them (an axis).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
enum OneOrMany<T> {
    Many(Vec<T>),
    One(T),
}

impl<T: Clone> OneOrMany<T> {
    fn values(&self) -> Vec<T> {
        match self {
            OneOrMany::Many(v) => v.clone(),
            OneOrMany::One(v) => vec![v.clone()],
        }
    }
}

/// The methods of every cell, or per domain.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
enum Methods {
    All(Vec<String>),
    ByDomain(BTreeMap<String, Vec<String>>),
}

/// A grid as written (a TOML, YAML or JSON document, or a Python dict): every key is optional
/// but one of `conditions` and `domains`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// Domains at their default settings (each the condition `DOMAIN`).
    #[serde(default)]
    domains: Vec<String>,
    /// Conditions `DOMAIN[:NAME=VALUE,...]`, as `goma grid --condition` takes them.
    #[serde(default)]
    conditions: Vec<String>,
    /// Every cell's methods (a list), or per domain (a table); default: [`grid_methods`].
    #[serde(default)]
    methods: Option<Methods>,
    /// Runs per scenario in every cell (default: the domain's).
    #[serde(default)]
    runs: Option<u64>,
    /// Base seeds, one cell each (default: 0).
    #[serde(default)]
    seeds: Option<OneOrMany<u64>>,
    /// Setting axes by name: each value (or list of values) crossed with every condition whose
    /// domain takes the setting.
    #[serde(default)]
    settings: BTreeMap<String, OneOrMany<serde_json::Value>>,
    /// Scenario files or folders per domain (default: the built-in ones); a list is an axis.
    #[serde(default)]
    scenarios: BTreeMap<String, OneOrMany<PathBuf>>,
}

/// One cell of a sweep: what one `goma eval` run of one domain runs.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cell {
    /// Its folder's name in the sweep's folder.
    pub name: String,
    /// `DOMAIN[:NAME=VALUE,...]`: the condition's settings, then the setting axes'.
    pub condition: String,
    /// The base seed.
    pub seed: u64,
    /// The scenario file or folder (`None`: the built-in scenarios).
    pub source: Option<PathBuf>,
    /// The methods asked for.
    pub methods: Vec<String>,
    /// Runs per scenario.
    pub runs: u32,
    /// The scenarios' hash where the sweep was planned (`fnv1a64:…`, as `summary.json`'s
    /// `sources` writes it): a shard refuses other files.
    pub hash: String,
}

/// A cell's scenarios, loaded, with its settings.
pub struct Loaded {
    /// The domain.
    pub domain: &'static dyn Domain,
    /// Its settings.
    pub settings: Settings,
    /// Its scenarios (shared by the cells of the same source).
    pub scenarios: Arc<dyn Scenarios>,
}

/// Scenarios loaded in this process by (domain, source, hash): every shard of a cell a worker
/// runs loads them once.
static LOADED: Mutex<Vec<(LoadKey, Arc<dyn Scenarios>)>> = Mutex::new(Vec::new());

/// Domain, source and hash of loaded scenarios.
type LoadKey = (String, Option<PathBuf>, String);

/// How many scenario sets [`LOADED`] keeps.
const KEEP_LOADED: usize = 8;

fn source_hash(scenarios: &dyn Scenarios) -> Result<String, SweepError> {
    let p = scenarios.provenance(0, &Settings::default())?;
    Ok(p.source.json()["hash"].as_str().unwrap_or_default().to_string())
}

/// The scenarios of `domain` at `source`: from [`LOADED`] when they were loaded with `hash`;
/// without a hash (planning a sweep) always read afresh, so that files changed since an earlier
/// sweep of this process are seen. Returns them with the hash of what was read.
fn scenarios_of(
    domain: &dyn Domain,
    source: Option<&Path>,
    hash: Option<&str>,
) -> Result<(Arc<dyn Scenarios>, String), SweepError> {
    let same = |d: &str, s: Option<&Path>| d == domain.name() && s == source;
    if let Some(want) = hash {
        let cache = LOADED.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some((_, scenarios)) = cache.iter().find(|((d, s, h), _)| same(d, s.as_deref()) && h == want) {
            return Ok((Arc::clone(scenarios), want.to_string()));
        }
    }
    let scenarios: Arc<dyn Scenarios> = Arc::from(domain.scenarios(source, None)?);
    let found = source_hash(&*scenarios)?;
    let mut cache = LOADED.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    cache.retain(|((d, s, h), _)| !(same(d, s.as_deref()) && *h == found));
    if cache.len() >= KEEP_LOADED {
        cache.remove(0);
    }
    cache.push(((domain.name().to_string(), source.map(Path::to_path_buf), found.clone()), Arc::clone(&scenarios)));
    Ok((scenarios, found))
}

impl Cell {
    /// How the grid table and `grid.json` name it: its condition, seed and (when not built in)
    /// scenario source.
    pub fn label(&self) -> String {
        let source = self.source.as_ref().map(|p| format!(" {}", p.display())).unwrap_or_default();
        format!("{} seed={}{source}", self.condition, self.seed)
    }

    /// Its domain and settings.
    pub fn settings(&self) -> Result<(&'static dyn Domain, Settings), SweepError> {
        let c = Condition::parse(&self.condition)?;
        Ok((domain::find(&c.domain)?, c.settings()?))
    }

    /// Its scenarios and settings, refused when the scenarios here are not the ones it was
    /// planned with.
    pub fn load(&self) -> Result<Loaded, SweepError> {
        let (domain, settings) = self.settings()?;
        let (scenarios, found) = scenarios_of(domain, self.source.as_deref(), Some(&self.hash))?;
        if found != self.hash {
            let place = self.source.as_ref().map_or_else(|| "builtin".to_string(), |p| p.display().to_string());
            let (cell, expected) = (self.name.clone(), self.hash.clone());
            return Err(SweepError::Scenarios { cell, place, expected, found });
        }
        Ok(Loaded { domain, settings, scenarios })
    }

    /// Every episode of the cell, in the order `goma eval` runs them (with `single` and
    /// `no-comm` when its batch needs them).
    pub fn episodes(&self, loaded: &Loaded) -> Vec<EpisodeKey> {
        batch_episodes(&loaded.scenarios.names(), &self.methods, self.runs)
    }

    /// What `goma eval --out` begins the cell's folder with: its plan and provenance.
    pub fn manifest(&self, loaded: &Loaded) -> Result<serde_json::Value, SweepError> {
        let plan = Planned {
            domain: loaded.domain,
            methods: self.methods.clone(),
            runs: self.runs,
            scenarios: loaded.scenarios.clone(),
        };
        Ok(domain::manifest(&[plan], self.seed, &loaded.settings)?)
    }

    /// Run `episodes` of the cell (on the current rayon pool), their records in that order;
    /// each must be one of [`Cell::episodes`]. A shard: what runs anywhere.
    pub fn run(&self, episodes: &[EpisodeKey]) -> Result<Vec<EpisodeRecord>, SweepError> {
        use rayon::prelude::*;
        let loaded = self.load()?;
        let names = loaded.scenarios.names();
        let methods = crate::experiment::eval::batch_methods(&self.methods);
        episodes
            .par_iter()
            .map(|(scenario, method, run)| {
                let index = names
                    .iter()
                    .position(|n| n == scenario)
                    .ok_or_else(|| UnknownName::new("scenario", scenario, names.iter().map(String::as_str)))?;
                if !methods.contains(method) || *run >= self.runs {
                    let what = format!("({scenario}, {method}, run {run}) is not one of its episodes");
                    return Err(SweepError::Foreign { cell: self.name.clone(), what });
                }
                Ok(loaded.scenarios.run_episode(index, method, *run, self.seed, &loaded.settings)?.record)
            })
            .collect()
    }
}

impl Grid {
    /// Read a grid from its JSON form (what a TOML or YAML file, or a Python dict, becomes); the
    /// error names an unknown key or a value of the wrong kind.
    pub fn from_json(doc: &serde_json::Value) -> Result<Grid, SweepError> {
        Grid::deserialize(doc).map_err(|e| grid_error(e.to_string()))
    }

    /// The cells, in order: by condition, then setting axes (by name, each in the order of its
    /// values), then scenario source, then seed. Relative scenario paths are taken from `base`
    /// (the grid file's folder). Every name and value is checked and every cell's scenarios
    /// loaded, so that a mistake is found before any episode runs.
    pub fn cells(&self, base: Option<&Path>) -> Result<Vec<Cell>, SweepError> {
        let conditions = self.conditions()?;
        let axes = self.axes()?;
        let seeds = self.seeds.as_ref().map_or_else(|| vec![0], OneOrMany::values);
        if seeds.is_empty() {
            return Err(grid_error("seeds: give at least one seed"));
        }
        if let Some(twice) = seeds.iter().enumerate().find(|(i, s)| seeds[..*i].contains(s)) {
            return Err(grid_error(format!("seeds: {} is listed twice", twice.1)));
        }
        let runs = self.runs.map(|n| settings::runs("runs", i128::from(n))).transpose()?;
        for d in self.scenarios.keys() {
            domain::find(d).map_err(|e| grid_error(format!("scenarios: {e}")))?;
        }
        let mut used = vec![false; axes.len()];
        let mut cells = Vec::new();
        for c in &conditions {
            let d = domain::find(&c.domain)?;
            let methods = self.methods_of(d)?;
            let runs = runs.unwrap_or_else(|| d.default_runs());
            let sources = self.sources(d.name(), base);
            for point in Grid::points(c, &axes, &mut used)? {
                for (k, source) in sources.iter().enumerate() {
                    let (_, hash) = scenarios_of(d, source.as_deref(), None)?;
                    for &seed in &seeds {
                        let which = if sources.len() > 1 { format!("-scenarios={k}") } else { String::new() };
                        let name = format!("{}-seed={seed}{which}", point.slug());
                        let (condition, source, methods) = (point.to_string(), source.clone(), methods.clone());
                        cells.push(Cell {
                            name: folder_name(&name),
                            condition,
                            seed,
                            source,
                            methods,
                            runs,
                            hash: hash.clone(),
                        });
                    }
                }
            }
        }
        if let Some(k) = used.iter().position(|u| !u) {
            let name = &axes[k].0;
            let belongs = settings::domain_of(name).unwrap_or("every domain");
            return Err(grid_error(format!("settings: `{name}` ({belongs}) applies to none of the conditions")));
        }
        check_unique(&cells)?;
        Ok(cells)
    }

    fn conditions(&self) -> Result<Vec<Condition>, SweepError> {
        let texts = self.domains.iter().chain(&self.conditions);
        let conditions: Vec<Condition> = texts
            .map(|t| Condition::parse(t).map_err(|e| grid_error(format!("conditions: {e}"))))
            .collect::<Result<_, _>>()?;
        if conditions.is_empty() {
            return Err(grid_error("give `conditions` (DOMAIN[:NAME=VALUE,...]) or `domains`"));
        }
        Ok(conditions)
    }

    /// The setting axes by name, each value checked to be a number, truth value or name.
    fn axes(&self) -> Result<Vec<(String, Vec<SettingValue>)>, SweepError> {
        let mut out = Vec::new();
        for (name, values) in &self.settings {
            if !SETTING_NAMES.contains(&name.as_str()) {
                return Err(UnknownName::new("setting", name, SETTING_NAMES).into());
            }
            let values = values.values().iter().map(|v| setting_value(name, v)).collect::<Result<Vec<_>, _>>()?;
            if values.is_empty() {
                return Err(grid_error(format!("settings: `{name}` has no values")));
            }
            out.push((name.clone(), values));
        }
        Ok(out)
    }

    /// Condition `c` at every point of the axes its domain takes (marked `used`), checked.
    fn points(
        c: &Condition,
        axes: &[(String, Vec<SettingValue>)],
        used: &mut [bool],
    ) -> Result<Vec<Condition>, SweepError> {
        let mut points = vec![c.clone()];
        for (k, (name, values)) in axes.iter().enumerate() {
            if settings::domain_of(name).is_some_and(|d| d != c.domain) {
                continue;
            }
            used[k] = true;
            if c.settings.iter().any(|(n, _)| n == name) {
                return Err(grid_error(format!("`{name}` is set both by the condition `{c}` and as an axis")));
            }
            points = points
                .iter()
                .flat_map(|p| {
                    values.iter().map(move |v| {
                        let mut q = p.clone();
                        q.settings.push((name.clone(), v.clone()));
                        q
                    })
                })
                .collect();
        }
        for p in &points {
            p.settings().map_err(|e| grid_error(format!("{p}: {e}")))?;
        }
        Ok(points)
    }

    /// The methods of `d`'s cells, each one of its methods.
    fn methods_of(&self, d: &dyn Domain) -> Result<Vec<String>, SweepError> {
        let methods = match &self.methods {
            None => grid_methods(d),
            Some(Methods::All(m)) => m.clone(),
            Some(Methods::ByDomain(by)) => {
                if let Some(other) = by.keys().find(|k| domain::find(k).is_err()) {
                    return Err(grid_error(format!(
                        "methods: {}",
                        domain::find(other).err().map(|e| e.to_string()).unwrap_or_default()
                    )));
                }
                by.get(d.name()).cloned().unwrap_or_else(|| grid_methods(d))
            }
        };
        if methods.is_empty() {
            return Err(grid_error(format!("methods: give at least one method for {}", d.name())));
        }
        let known = d.about().methods;
        if let Some(m) = methods.iter().find(|m| !known.contains(&m.as_str())) {
            return Err(grid_error(format!(
                "methods: {}",
                UnknownName::new(&format!("{} method", d.name()), m, known)
            )));
        }
        Ok(methods)
    }

    /// The scenario sources of domain `d` (built in when the grid names none).
    fn sources(&self, d: &str, base: Option<&Path>) -> Vec<Option<PathBuf>> {
        match self.scenarios.get(d) {
            None => vec![None],
            Some(paths) => {
                paths.values().into_iter().map(|p| Some(base.map_or_else(|| p.clone(), |b| b.join(&p)))).collect()
            }
        }
    }
}

/// A grid's setting value as the settings take it.
fn setting_value(name: &str, v: &serde_json::Value) -> Result<SettingValue, SweepError> {
    match v {
        serde_json::Value::Number(n) => Ok(SettingValue::Number(n.as_f64().unwrap_or(f64::NAN))),
        serde_json::Value::Bool(b) => Ok(SettingValue::Bool(*b)),
        serde_json::Value::String(s) => Ok(SettingValue::Text(s.clone())),
        other => Err(SettingsError::value(
            name,
            format!("settings: `{name}` takes numbers, truth values or names, not {other}"),
        )
        .into()),
    }
}

/// `name` with every character but letters, digits and `._=+-` replaced by `_`.
fn folder_name(name: &str) -> String {
    name.chars().map(|ch| if ch.is_ascii_alphanumeric() || "._=+-".contains(ch) { ch } else { '_' }).collect()
}

fn check_unique(cells: &[Cell]) -> Result<(), SweepError> {
    let mut seen = HashMap::new();
    for c in cells {
        if let Some(first) = seen.insert(c.name.as_str(), c) {
            return Err(grid_error(format!("`{}` and `{}` make the same cell twice", first.label(), c.label())));
        }
    }
    Ok(())
}

/// A sweep's folder, claimed: `sweep.json` written, its cells opened one by one.
#[derive(Debug)]
pub struct SweepDir {
    dir: PathBuf,
    fresh: bool,
    /// `sweep.json` as written.
    doc: serde_json::Value,
    _claimed: Claimed,
}

impl SweepDir {
    /// Claim `dir` for a sweep of `cells` (from `grid`, as given): a folder that is missing or
    /// empty, or holds a sweep of the same cells (resumed). With `force`, any folder is started
    /// afresh (each cell's journal emptied; files of other names are left).
    pub fn open(dir: &Path, grid: &serde_json::Value, cells: &[Cell], force: bool) -> Result<SweepDir, SweepError> {
        let claimed = results::claim(dir, Mode::Resume)?;
        let path = dir.join(SWEEP);
        if !force {
            match fs::read_to_string(&path) {
                Ok(text) => same_sweep(dir, &text, cells)?,
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                    let others = fs::read_dir(dir)
                        .map_err(|source| ResultsError::Io { path: dir.to_path_buf(), source })?
                        .filter_map(Result::ok)
                        .any(|e| e.file_name() != results::LOCK);
                    if others {
                        return Err(SweepError::NotASweep(dir.to_path_buf()));
                    }
                }
                Err(source) => return Err(ResultsError::Io { path, source }.into()),
            }
        }
        let doc = serde_json::json!({
            "version": env!("CARGO_PKG_VERSION"),
            "grid": grid,
            "cells": cells,
            "complete": false,
        });
        results::write_json(&path, &doc)?;
        Ok(SweepDir { dir: dir.to_path_buf(), fresh: force, doc, _claimed: claimed })
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Open `cell`'s results folder: its journal read (and, for a sweep started afresh,
    /// emptied), its manifest checked against the one it began with, and written.
    pub fn cell(&self, cell: &Cell) -> Result<CellDir, SweepError> {
        let loaded = cell.load()?;
        let dir = self.dir.join(&cell.name);
        fs::create_dir_all(&dir).map_err(|source| SweepError::from(ResultsError::Io { path: dir.clone(), source }))?;
        let journal = dir.join(results::EPISODES);
        if self.fresh {
            results::write_atomic(&journal, b"").map_err(SweepError::from)?;
            let _ = fs::remove_file(dir.join(results::SUMMARY));
        }
        let manifest = cell.manifest(&loaded)?;
        let complete = is_complete(&dir, &manifest);
        let keys = cell.episodes(&loaded);
        let planned: HashSet<EpisodeKey> = keys.iter().cloned().collect();
        let mut done = HashMap::new();
        if !complete {
            for r in results::read_journal(&journal).map_err(SweepError::from)? {
                if !planned.contains(&key_of(&r)) || r.domain != loaded.domain.name() {
                    let what = format!("{}: holds an episode that is not one of the cell's: {r:?}", journal.display());
                    return Err(SweepError::Foreign { cell: cell.name.clone(), what });
                }
                done.insert(key_of(&r), r);
            }
            results::begin(&dir, !done.is_empty(), true, &manifest).map_err(SweepError::from)?;
        }
        Ok(CellDir { cell: cell.clone(), dir, loaded, manifest, keys, planned, done, complete })
    }

    /// After the cells: `grid.json` and `grid.md` of those complete (`summaries`: each cell
    /// with its `summary.json` document), and `sweep.json` marked complete when `all` are.
    /// Returns the table as aligned text.
    pub fn finish(&self, summaries: &[(Cell, serde_json::Value)], all: bool) -> Result<String, SweepError> {
        let labels: Vec<String> = summaries.iter().map(|(c, _)| c.label()).collect();
        let mut read = Vec::new();
        for (c, doc) in summaries {
            let (d, _) = c.settings()?;
            let summary: DomainSummary = serde_json::from_value(doc["domains"][d.name()].clone())
                .map_err(|e| grid_error(format!("cell {}: its summary.json cannot be read: {e}", c.name)))?;
            read.push((crate::experiment::eval::with_silent(&c.methods), summary));
        }
        let entries: Vec<GridEntry<'_>> =
            labels.iter().zip(&read).map(|(label, (order, summary))| GridEntry { label, order, summary }).collect();
        let rows = table::grid_rows(&entries);
        let docs: Vec<(&str, &serde_json::Value)> =
            labels.iter().map(String::as_str).zip(summaries.iter().map(|(_, d)| d)).collect();
        let err = SweepError::from;
        results::write_json(&self.dir.join("grid.json"), &table::grid_json(&docs)).map_err(err)?;
        results::write_atomic(&self.dir.join("grid.md"), table::render_rows(&rows, true).as_bytes()).map_err(err)?;
        if all {
            let mut doc = self.doc.clone();
            doc["complete"] = serde_json::Value::Bool(true);
            results::write_json(&self.dir.join(SWEEP), &doc).map_err(err)?;
        }
        Ok(table::render_rows(&rows, false))
    }
}

/// Whether the folder `dir`'s `summary.json` is a complete one of `manifest`'s run.
fn is_complete(dir: &Path, manifest: &serde_json::Value) -> bool {
    let Ok(text) = fs::read_to_string(dir.join(results::SUMMARY)) else { return false };
    let Ok(doc) = serde_json::from_str::<serde_json::Value>(&text) else { return false };
    doc["complete"] == serde_json::Value::Bool(true) && results::differs(&doc, manifest).is_none()
}

/// Refuse a folder whose `sweep.json` (`text`) is of other cells.
fn same_sweep(dir: &Path, text: &str, cells: &[Cell]) -> Result<(), SweepError> {
    let other = |what: String| SweepError::OtherGrid { dir: dir.to_path_buf(), what };
    let was: serde_json::Value =
        serde_json::from_str(text).map_err(|e| other(format!("{SWEEP} cannot be read: {e}")))?;
    let version = was["version"].as_str().unwrap_or_default();
    if version != env!("CARGO_PKG_VERSION") {
        return Err(other(format!("goma {version}")));
    }
    let was: Vec<Cell> =
        serde_json::from_value(was["cells"].clone()).map_err(|e| other(format!("its cells cannot be read: {e}")))?;
    if was.len() != cells.len() {
        return Err(other(format!("{} cells, not {}", was.len(), cells.len())));
    }
    for (a, b) in was.iter().zip(cells) {
        if a != b {
            let what = if a.name == b.name && a.hash != b.hash {
                format!("cell {}: its scenarios have changed since ({} then, {} now)", a.name, a.hash, b.hash)
            } else {
                format!("cell {} was {}", b.name, serde_json::to_string(a).unwrap_or_default())
            };
            return Err(other(what));
        }
    }
    Ok(())
}

/// One cell's results folder while a sweep runs.
pub struct CellDir {
    cell: Cell,
    dir: PathBuf,
    loaded: Loaded,
    manifest: serde_json::Value,
    keys: Vec<EpisodeKey>,
    /// `keys`, to look records up in.
    planned: HashSet<EpisodeKey>,
    done: HashMap<EpisodeKey, EpisodeRecord>,
    complete: bool,
}

impl CellDir {
    /// Its episodes not run yet, in order (none once the cell is complete).
    pub fn pending(&self) -> Vec<EpisodeKey> {
        if self.complete {
            return Vec::new();
        }
        self.keys.iter().filter(|k| !self.done.contains_key(*k)).cloned().collect()
    }

    /// Every episode it runs, in order.
    pub fn episodes(&self) -> &[EpisodeKey] {
        &self.keys
    }

    /// Whether its folder holds its complete results.
    pub fn is_complete(&self) -> bool {
        self.complete
    }

    /// Append a shard's `records` to the journal — those not there yet (a retried shard's are);
    /// each must be one of the cell's episodes. Returns how many were new.
    pub fn append(&mut self, records: Vec<EpisodeRecord>) -> Result<usize, SweepError> {
        let mut new: HashMap<EpisodeKey, EpisodeRecord> = HashMap::new();
        let mut order = Vec::new();
        for r in records {
            let key = key_of(&r);
            if !self.planned.contains(&key) || r.domain != self.loaded.domain.name() {
                let what = format!("({}, {}, run {}) is not one of its episodes", r.scenario, r.method, r.run);
                return Err(SweepError::Foreign { cell: self.cell.name.clone(), what });
            }
            if !self.done.contains_key(&key) && !new.contains_key(&key) {
                order.push(key.clone());
                new.insert(key, r);
            }
        }
        let lines: Vec<EpisodeRecord> = order.iter().filter_map(|k| new.get(k).cloned()).collect();
        results::append_journal(&self.dir.join(results::EPISODES), &lines).map_err(SweepError::from)?;
        self.done.extend(new);
        Ok(lines.len())
    }

    /// Once every episode is in: the folder `goma eval --out` writes for the cell (records in
    /// order, the summary), and its `summary.json` document returned. A complete folder is read.
    pub fn finish(&mut self) -> Result<serde_json::Value, SweepError> {
        let path = self.dir.join(results::SUMMARY);
        if !self.complete {
            if let Some(missing) = self.pending().first() {
                let what = format!("cannot finish with ({}, {}, run {}) missing", missing.0, missing.1, missing.2);
                return Err(SweepError::Foreign { cell: self.cell.name.clone(), what });
            }
            let control = Control { done: Some(&self.done), ..Control::NONE };
            let l = &self.loaded;
            let batch =
                l.scenarios.evaluate(&self.cell.methods, self.cell.runs, self.cell.seed, &l.settings, &control)?;
            let summary = crate::experiment::eval::summary_json(std::slice::from_ref(&batch));
            let plan = self.manifest.get("plan").cloned();
            let written = results::finish(&self.dir, &batch.records, &summary, plan).map_err(SweepError::from)?;
            self.complete = true;
            return Ok(written);
        }
        let text = fs::read_to_string(&path)
            .map_err(|source| SweepError::from(ResultsError::Io { path: path.clone(), source }))?;
        serde_json::from_str(&text).map_err(|e| grid_error(format!("{}: {e}", path.display())))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(doc: &serde_json::Value) -> Result<Vec<Cell>, SweepError> {
        Grid::from_json(doc)?.cells(None)
    }

    #[test]
    fn a_grid_crosses_conditions_axes_and_seeds_into_named_cells() {
        let cells = grid(&serde_json::json!({
            "conditions": ["overcooked:planner=eager", "household:knowledge=complementary"],
            "methods": {"overcooked": ["no-comm", "goma"]},
            "runs": 2,
            "seeds": [0, 7],
            "settings": {"dawdle": [0, 0.2], "comm_cost": 0.5},
        }))
        .unwrap();
        let names: Vec<&str> = cells.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "overcooked-planner=eager-comm_cost=0.5-dawdle=0-seed=0",
                "overcooked-planner=eager-comm_cost=0.5-dawdle=0-seed=7",
                "overcooked-planner=eager-comm_cost=0.5-dawdle=0.2-seed=0",
                "overcooked-planner=eager-comm_cost=0.5-dawdle=0.2-seed=7",
                "household-knowledge=complementary-comm_cost=0.5-seed=0",
                "household-knowledge=complementary-comm_cost=0.5-seed=7",
            ]
        );
        assert_eq!(cells[0].methods, ["no-comm", "goma"]);
        assert_eq!(cells[4].methods, grid_methods(domain::find("household").unwrap()));
        assert_eq!((cells[0].runs, cells[1].seed), (2, 7));
        assert_eq!(cells[2].label(), "overcooked:planner=eager,comm_cost=0.5,dawdle=0.2 seed=0");
        assert!(cells[0].hash.starts_with("fnv1a64:"));
    }

    #[test]
    fn a_wrong_grid_is_named_before_anything_runs() {
        for (doc, says) in [
            (serde_json::json!({}), "give `conditions`"),
            (serde_json::json!({"domains": ["overcooked"], "seed": 1}), "unknown field `seed`"),
            (serde_json::json!({"domains": ["kitchen"]}), "unknown domain `kitchen`"),
            (
                serde_json::json!({"domains": ["overcooked"], "methods": ["goma", "coela"]}),
                "unknown overcooked method `coela`",
            ),
            (
                serde_json::json!({"domains": ["overcooked"], "settings": {"particels": 3}}),
                "unknown setting `particels`",
            ),
            (serde_json::json!({"domains": ["overcooked"], "settings": {"human_knows": 0.5}}), "applies to none"),
            (serde_json::json!({"conditions": ["overcooked:dawdle=0.1"], "settings": {"dawdle": [0.2]}}), "set both"),
            (serde_json::json!({"domains": ["overcooked"], "settings": {"dawdle": [2]}}), "must be a probability"),
            (serde_json::json!({"domains": ["overcooked"], "seeds": [1, 1]}), "listed twice"),
            (serde_json::json!({"domains": ["overcooked"], "runs": 0}), "runs"),
            (serde_json::json!({"domains": ["overcooked", "overcooked"]}), "same cell twice"),
            (
                serde_json::json!({"domains": ["overcooked"], "scenarios": {"overcooked": "/no/such/levels"}}),
                "/no/such/levels",
            ),
        ] {
            let e = grid(&doc).unwrap_err().to_string();
            assert!(e.contains(says), "{doc}: {e}");
        }
    }

    fn small() -> Vec<Cell> {
        grid(&serde_json::json!({"conditions": ["overcooked:planner=prior"], "methods": ["no-comm", "oracle"], "runs": 2}))
            .unwrap()
    }

    #[test]
    fn shards_appended_in_any_order_make_the_folder_goma_eval_writes() {
        let cells = small();
        let tmp = std::env::temp_dir().join(format!("goma-sweep-test-{}", std::process::id()));
        let _ = fs::remove_dir_all(&tmp);
        let dir = SweepDir::open(&tmp, &serde_json::json!({}), &cells, false).unwrap();
        let mut cell = dir.cell(&cells[0]).unwrap();
        let pending = cell.pending();
        assert_eq!(pending.len(), 4 * 3 * 2, "single joins no-comm and oracle");
        let (first, rest) = pending.split_at(5);
        let mut records = cells[0].run(rest).unwrap();
        records.reverse();
        assert_eq!(cell.append(records).unwrap(), rest.len());
        assert_eq!(cell.append(cells[0].run(&first[..2]).unwrap()).unwrap(), 2);
        assert_eq!(cell.append(cells[0].run(first).unwrap()).unwrap(), 3, "a retried shard adds only what is new");
        let summary = cell.finish().unwrap();
        let (d, settings) = cells[0].settings().unwrap();
        let batch =
            d.scenarios(None, None).unwrap().evaluate(&cells[0].methods, 2, 0, &settings, &Control::NONE).unwrap();
        let jsonl = fs::read_to_string(tmp.join(&cells[0].name).join(results::EPISODES)).unwrap();
        assert_eq!(jsonl, crate::experiment::eval::episodes_jsonl(&batch.records));
        assert_eq!(summary["domains"], crate::experiment::eval::summary_json(&[batch])["domains"]);
        assert_eq!(summary["complete"], true);
        let foreign = EpisodeRecord { run: 9, ..cells[0].run(&first[..1]).unwrap().remove(0) };
        assert!(cell.append(vec![foreign]).unwrap_err().to_string().contains("not one of its episodes"));
        let table = dir.finish(&[(cells[0].clone(), summary)], true).unwrap();
        assert!(table.contains("overcooked:planner=prior seed=0"), "{table}");
        drop(dir);
        // The same sweep again: nothing pending; another grid is refused.
        let again = SweepDir::open(&tmp, &serde_json::json!({}), &cells, false).unwrap();
        assert!(again.cell(&cells[0]).unwrap().pending().is_empty());
        drop(again);
        let other = grid(&serde_json::json!({"domains": ["overcooked"], "runs": 1})).unwrap();
        let e = SweepDir::open(&tmp, &serde_json::json!({}), &other, false).unwrap_err().to_string();
        assert!(e.contains("another grid"), "{e}");
        let _ = fs::remove_dir_all(&tmp);
    }
}
