//! The household as a [`Domain`].

use std::path::Path;

use super::{log_json, split, Domain, EpisodeRun, Scenarios};
use crate::error::{Error, UnknownName};
use crate::eval::Batch;
use crate::household::{self, Episode, HouseholdMethod};
use crate::settings::Settings;

pub(super) struct Household;

impl Domain for Household {
    fn name(&self) -> &'static str {
        "household"
    }

    fn methods(&self) -> Vec<&'static str> {
        HouseholdMethod::ALL.iter().map(|m| m.name()).collect()
    }

    fn default_methods(&self) -> Vec<String> {
        split(household::runner::DEFAULT_METHODS)
    }

    fn default_runs(&self) -> u32 {
        3
    }

    fn bench(&self, plan: &super::BenchPlan, note: &(dyn Fn(&str) + Sync)) -> Result<Vec<super::BenchRow>, Error> {
        super::bench::household(plan, note)
    }

    fn scenario_flag(&self) -> &'static str {
        "episodes"
    }

    fn scenarios(&self, path: Option<&Path>, name: Option<&str>) -> Result<Box<dyn Scenarios>, Error> {
        let all = match path {
            Some(p) => household::load_episodes(p)?,
            None => household::builtin_episodes()?,
        };
        let Some(name) = name else { return Ok(Box::new(Episodes(all))) };
        let names: Vec<String> = all.iter().map(|e| e.name.clone()).collect();
        let found: Vec<Episode> = all.into_iter().filter(|e| e.name == name).collect();
        if found.is_empty() {
            return Err(UnknownName::new("household scenario", name, names).into());
        }
        Ok(Box::new(Episodes(found)))
    }
}

struct Episodes(Vec<Episode>);

impl Scenarios for Episodes {
    fn names(&self) -> Vec<String> {
        self.0.iter().map(|e| e.name.clone()).collect()
    }

    fn evaluate(
        &self,
        methods: &[String],
        runs: u32,
        seed: u64,
        settings: &Settings,
        progress: &(dyn Fn() + Sync),
    ) -> Result<Batch, Error> {
        let config = settings.household()?;
        Ok(household::evaluate(&self.0, methods, runs, seed, &config, progress)?)
    }

    fn run_episode(
        &self,
        index: usize,
        method: &str,
        run: u32,
        seed: u64,
        settings: &Settings,
    ) -> Result<EpisodeRun, Error> {
        let method: HouseholdMethod = method.parse()?;
        let config = settings.household()?;
        let episode = &self.0[index];
        let (record, log) = household::run_episode(episode, index, method, run, seed, &config);
        Ok(EpisodeRun { record, log: log_json(&log) })
    }
}
