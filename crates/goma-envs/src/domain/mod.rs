//! The one seam between a domain and its users: the CLI and the Python module find a domain
//! by name here and go through [`Domain`] and [`Scenarios`] alone, so a new domain is one more
//! entry in [`registry`] (and its own module), not a new branch in every caller.

use std::path::Path;

use crate::error::Error;
use crate::experiment::eval::{Batch, Control, EpisodeRecord, Provenance};
use crate::experiment::settings::Settings;
use crate::picture::EpisodePictures;
use crate::refusal::UnknownName;

pub mod bench;
mod household;
mod overcooked;

pub use bench::{BenchPlan, BenchRow};
pub use household::select_episodes;
pub use overcooked::select_levels;

/// What a domain is called and what it runs by default.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct About {
    /// Its name, as in records (`household`, `overcooked`).
    pub name: &'static str,
    /// Every method, in report order (references included).
    pub methods: Vec<&'static str>,
    /// The methods an evaluation runs when none are named (references left out).
    pub default_methods: &'static [&'static str],
    /// Runs per scenario when none are given.
    pub default_runs: u32,
    /// The command-line flag (without `--`) that names this domain's scenario files.
    pub scenario_flag: &'static str,
}

/// A domain of experiments: its methods, its scenarios and their defaults.
pub trait Domain: Sync {
    /// Its name, methods and defaults.
    fn about(&self) -> About;
    /// The scenarios to run: those of `path` (a file or a folder) when given, else the
    /// built-in ones; with `name`, only the one of that name.
    fn scenarios(&self, path: Option<&Path>, name: Option<&str>) -> Result<Box<dyn Scenarios>, Error>;
    /// Decision-time measurements (`goma bench`); `note` receives progress lines for stderr.
    fn bench(&self, plan: &BenchPlan, note: &(dyn Fn(&str) + Sync)) -> Result<Vec<BenchRow>, Error>;

    /// Its name, as in records.
    fn name(&self) -> &'static str {
        self.about().name
    }
    /// The methods an evaluation runs when none are named.
    fn default_methods(&self) -> Vec<String> {
        self.about().default_methods.iter().map(|m| (*m).to_string()).collect()
    }
    /// Runs per scenario when none are given.
    fn default_runs(&self) -> u32 {
        self.about().default_runs
    }
}

/// Loaded scenarios of a domain, ready to run.
pub trait Scenarios: Send + Sync {
    /// Their names, in order.
    fn names(&self) -> Vec<String>;
    /// What a user should know before running `methods` on them, one line each (e.g. a size
    /// that makes decisions slow); none by default.
    fn warnings(&self, _methods: &[String]) -> Vec<String> {
        Vec::new()
    }
    /// Every (scenario, method, run) episode on the current rayon pool (what `goma eval`
    /// runs), under `control` (progress, resumed episodes, stopping: [`Control`]).
    fn evaluate(
        &self,
        methods: &[String],
        runs: u32,
        seed: u64,
        settings: &Settings,
        control: &Control<'_>,
    ) -> Result<Batch, Error>;
    /// What a batch of these scenarios with `seed` and `settings` runs with (its
    /// [`Batch::provenance`]), known before it runs.
    fn provenance(&self, seed: u64, settings: &Settings) -> Result<Provenance, Error>;
    /// One episode of scenario `index` with its step log (one JSON object a step).
    fn run_episode(
        &self,
        index: usize,
        method: &str,
        run: u32,
        seed: u64,
        settings: &Settings,
    ) -> Result<EpisodeRun, Error>;
    /// Scenario `index` with `method`'s assistant and a person in the human's seat, run `run`
    /// of `seed` (the episode seed `run_episode` gives): a trial of the human study.
    fn live(
        &self,
        index: usize,
        method: &str,
        run: u32,
        seed: u64,
        settings: &Settings,
    ) -> Result<Box<dyn crate::study::live::Live>, Error>;
    /// The episode of scenario `index` played by each of `methods` (same run and seed), drawn
    /// side by side into the picture file `out` (its extension names the format); what
    /// `goma render` and `goma.render_episode` write.
    fn render_episode(
        &self,
        index: usize,
        methods: &[String],
        run: u32,
        seed: u64,
        settings: &Settings,
        out: &Path,
    ) -> Result<EpisodePictures, Error>;
}

/// One episode's record and its step log.
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodeRun {
    /// The record (a line of `episodes.jsonl`).
    pub record: EpisodeRecord,
    /// One JSON object a step, as text with the step's fields in their order (what `goma ...
    /// run` prints, one a line).
    pub log: Vec<String>,
}

/// Every domain, in report order.
pub fn registry() -> [&'static dyn Domain; 2] {
    [&household::Household, &overcooked::Overcooked]
}

/// The domain called `name`.
pub fn find(name: &str) -> Result<&'static dyn Domain, UnknownName> {
    registry()
        .into_iter()
        .find(|d| d.name() == name)
        .ok_or_else(|| UnknownName::new("domain", name, registry().map(Domain::name)))
}

/// One domain of a batch run, loaded before any episode runs: its methods, runs and scenarios.
#[derive(Clone)]
pub struct Planned {
    /// The domain.
    pub domain: &'static dyn Domain,
    /// The methods asked for.
    pub methods: Vec<String>,
    /// Runs per scenario.
    pub runs: u32,
    /// The scenarios (shared: a sweep's cells of one source load them once).
    pub scenarios: std::sync::Arc<dyn Scenarios>,
}

/// What a results folder's run is started with (and resumed only with): `"plan"`, per domain
/// its methods, runs and scenarios, beside the provenance of `seed` and `settings`
/// ([`crate::experiment::eval::provenance_of`]). `goma eval --out` and every cell of a sweep begin with it.
pub fn manifest(plans: &[Planned], seed: u64, settings: &Settings) -> Result<serde_json::Value, Error> {
    let mut provenance = Vec::new();
    let mut plan = serde_json::Map::new();
    for p in plans {
        provenance.push((p.domain.name(), p.scenarios.provenance(seed, settings)?));
        let entry = serde_json::json!({ "methods": p.methods, "runs": p.runs, "scenarios": p.scenarios.names() });
        plan.insert(p.domain.name().to_string(), entry);
    }
    let mut doc = crate::experiment::eval::provenance_of(provenance.iter().map(|(d, p)| (*d, p)));
    doc["plan"] = serde_json::Value::Object(plan);
    Ok(doc)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn domains_are_found_by_name_and_unknown_ones_are_named() {
        assert_eq!(registry().map(Domain::name), ["household", "overcooked"]);
        assert_eq!(find("overcooked").unwrap().default_runs(), 10);
        let e = find("kitchen").map(|_| ()).unwrap_err().to_string();
        assert!(e.contains("unknown domain `kitchen`") && e.contains("household, overcooked"), "{e}");
    }

    #[test]
    fn every_domain_runs_an_episode_of_its_first_scenario_and_the_batch_gives_the_same_record() {
        for d in registry() {
            let scenarios = d.scenarios(None, None).unwrap();
            let first = scenarios.names()[0].clone();
            let one = d.scenarios(None, Some(&first)).unwrap();
            assert_eq!(one.names(), vec![first.clone()]);
            let s = Settings::default();
            let run = one.run_episode(0, "no-comm", 1, 0, &s).unwrap();
            assert_eq!(run.log.len() as u32, run.record.steps.min(100), "{}", d.name());
            let batch = one.evaluate(&["no-comm".to_string()], 2, 0, &s, &Control::NONE).unwrap();
            assert_eq!(batch.records[1], run.record, "{}", d.name());
            assert!(one.run_episode(0, "chatty", 0, 0, &s).unwrap_err().to_string().contains("unknown"));
        }
    }
}
