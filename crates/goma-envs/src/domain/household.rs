//! The household as a [`Domain`].

use std::path::Path;

use super::{About, BenchPlan, BenchRow, Domain, EpisodeRun, Scenarios};
use crate::error::Error;
use crate::experiment::eval::{Batch, Control, Provenance, Source};
use crate::experiment::settings::Settings;
use crate::household::error::HouseholdError;
use crate::household::{self, Episode, HouseholdMethod};
use crate::picture::{self, EpisodePictures};
use crate::refusal::UnknownName;

pub(super) struct Household;

impl Domain for Household {
    fn about(&self) -> About {
        About {
            name: "household",
            methods: HouseholdMethod::ALL.iter().map(|m| m.name()).collect(),
            default_methods: household::runner::DEFAULT_METHODS,
            default_runs: 3,
            scenario_flag: "episodes",
        }
    }

    fn bench(&self, plan: &BenchPlan, note: &(dyn Fn(&str) + Sync)) -> Result<Vec<BenchRow>, Error> {
        super::bench::household(plan, note)
    }

    fn scenarios(&self, path: Option<&Path>, name: Option<&str>) -> Result<Box<dyn Scenarios>, Error> {
        let episodes = select_episodes(path, name)?;
        let source = match path {
            Some(p) => Source::of_files(p, &household::episode::episode_files(p)?)
                .map_err(|source| HouseholdError::Io { path: p.to_path_buf(), source })?,
            None => Source::builtin(household::builtin::builtin_texts()),
        };
        let worlds = episodes.iter().map(|_| std::sync::OnceLock::new()).collect();
        Ok(Box::new(Episodes(episodes, source, worlds)))
    }
}

/// The episodes of `path` (a file or a folder) when given, else the built-in ones; with
/// `name`, only the one of that name (an error naming the known ones when there is none).
pub fn select_episodes(path: Option<&Path>, name: Option<&str>) -> Result<Vec<Episode>, Error> {
    let all = match path {
        Some(p) => household::load_episodes(p)?,
        None => household::builtin_episodes()?,
    };
    let Some(name) = name else { return Ok(all) };
    let names: Vec<String> = all.iter().map(|e| e.name.clone()).collect();
    let found: Vec<Episode> = all.into_iter().filter(|e| e.name == name).collect();
    if found.is_empty() {
        return Err(UnknownName::new("household scenario", name, names).into());
    }
    Ok(found)
}

/// The episodes, their source, and each one's start [`World`] once a trial needed it (its
/// numbered action list is built once and shared by every trial of the episode).
struct Episodes(Vec<Episode>, Source, Vec<std::sync::OnceLock<household::env::World>>);

/// Scene graphs above this many nodes are more than ten times the largest real WAH apartment
/// (446 nodes).
const LARGE_GRAPH: usize = 5000;

impl Episodes {
    /// Episode `index`'s start world, shared.
    fn world(&self, index: usize) -> &household::env::World {
        self.2[index].get_or_init(|| household::env::World::new(self.0[index].clone()))
    }
}

impl Scenarios for Episodes {
    fn names(&self) -> Vec<String> {
        self.0.iter().map(|e| e.name.clone()).collect()
    }

    fn warnings(&self, methods: &[String]) -> Vec<String> {
        if !methods.iter().any(|m| m.starts_with("goma")) {
            return Vec::new();
        }
        let large = self.0.iter().filter(|e| e.graph.nodes().len() > LARGE_GRAPH);
        large
            .map(|e| {
                format!(
                    "{}: {} nodes, over ten times the largest real WAH apartment (446); GOMA's decisions grow \
                     with the objects the assistant knows: expect minutes an episode (an apartment copied 50 \
                     times, 17,112 nodes, took 15 min, release build, one thread)",
                    e.name,
                    e.graph.nodes().len()
                )
            })
            .collect()
    }

    fn evaluate(
        &self,
        methods: &[String],
        runs: u32,
        seed: u64,
        settings: &Settings,
        control: &Control<'_>,
    ) -> Result<Batch, Error> {
        let config = settings.household()?;
        let mut batch = household::evaluate(&self.0, methods, runs, seed, &config, control)?;
        batch.provenance = self.provenance(seed, settings)?;
        Ok(batch)
    }

    fn provenance(&self, seed: u64, settings: &Settings) -> Result<Provenance, Error> {
        Ok(Provenance { settings: settings.effective("household")?, seed, source: self.1.clone() })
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
        Ok(EpisodeRun { record, log: crate::experiment::step_log::log_json(&log) })
    }

    fn live(
        &self,
        index: usize,
        method: &str,
        run: u32,
        seed: u64,
        settings: &Settings,
    ) -> Result<Box<dyn crate::study::live::Live>, Error> {
        let method: HouseholdMethod = method.parse()?;
        let config = settings.household()?;
        Ok(Box::new(household::live::HouseholdLive::new(self.world(index), method, run, seed, &config)?))
    }

    fn render_episode(
        &self,
        index: usize,
        methods: &[String],
        run: u32,
        seed: u64,
        settings: &Settings,
        out: &Path,
    ) -> Result<EpisodePictures, Error> {
        let methods = methods.iter().map(|m| m.parse()).collect::<Result<Vec<HouseholdMethod>, _>>()?;
        let config = settings.household()?;
        picture::household::render_episodes(&self.0[index], &methods, run, seed, &config, out).map_err(Error::from)
    }
}
