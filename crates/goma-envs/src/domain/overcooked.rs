//! The Overcooked kitchen as a [`Domain`].

use std::path::Path;

use super::{About, BenchPlan, BenchRow, Domain, EpisodeRun, Scenarios};
use crate::error::Error;
use crate::experiment::eval::{Batch, Control, Provenance, Source};
use crate::experiment::settings::Settings;
use crate::overcooked::error::LevelError;
use crate::overcooked::{self, Level, OvercookedMethod};
use crate::picture::{self, EpisodePictures};
use crate::refusal::UnknownName;

pub(super) struct Overcooked;

impl Domain for Overcooked {
    fn about(&self) -> About {
        About {
            name: "overcooked",
            methods: OvercookedMethod::ALL.iter().map(|m| m.name()).collect(),
            default_methods: overcooked::runner::DEFAULT_METHODS,
            default_runs: 10,
            scenario_flag: "levels",
        }
    }

    fn bench(&self, plan: &BenchPlan, note: &(dyn Fn(&str) + Sync)) -> Result<Vec<BenchRow>, Error> {
        super::bench::overcooked(plan, &select_levels(plan.levels.as_deref(), None)?, note)
    }

    fn scenarios(&self, path: Option<&Path>, name: Option<&str>) -> Result<Box<dyn Scenarios>, Error> {
        let levels = select_levels(path, name)?;
        let source = match path {
            Some(p) => Source::of_files(p, &Level::files(p)?)
                .map_err(|source| LevelError::Io { path: p.to_path_buf(), source })?,
            None => Source::builtin(overcooked::builtin::builtin_texts()),
        };
        Ok(Box::new(Levels(levels, source)))
    }
}

/// The levels of `path` (a file or a folder) when given, else the built-in recipes; with
/// `name`, only the one of that name (an error naming the known ones when there is none).
pub fn select_levels(path: Option<&Path>, name: Option<&str>) -> Result<Vec<Level>, Error> {
    let Some(p) = path else {
        return Ok(match name {
            Some(name) => vec![overcooked::builtin_level(name)?],
            None => overcooked::builtin_levels()?,
        });
    };
    let all = Level::load_all(p)?;
    let Some(name) = name else { return Ok(all) };
    let names: Vec<String> = all.iter().map(|l| l.name().to_string()).collect();
    let found: Vec<Level> = all.into_iter().filter(|l| l.name() == name).collect();
    if found.is_empty() {
        return Err(UnknownName::new("level", name, names).into());
    }
    Ok(found)
}

struct Levels(Vec<Level>, Source);

impl Scenarios for Levels {
    fn names(&self) -> Vec<String> {
        self.0.iter().map(|l| l.name().to_string()).collect()
    }

    fn evaluate(
        &self,
        methods: &[String],
        runs: u32,
        seed: u64,
        settings: &Settings,
        control: &Control<'_>,
    ) -> Result<Batch, Error> {
        let config = settings.overcooked()?;
        let mut batch = overcooked::evaluate(&self.0, methods, runs, seed, &config, control)?;
        batch.provenance = self.provenance(seed, settings)?;
        Ok(batch)
    }

    fn provenance(&self, seed: u64, settings: &Settings) -> Result<Provenance, Error> {
        Ok(Provenance { settings: settings.effective("overcooked")?, seed, source: self.1.clone() })
    }

    fn run_episode(
        &self,
        index: usize,
        method: &str,
        run: u32,
        seed: u64,
        settings: &Settings,
    ) -> Result<EpisodeRun, Error> {
        let method: OvercookedMethod = method.parse()?;
        let config = settings.overcooked()?;
        let (record, log) = overcooked::run_episode(&self.0[index], method, run, seed, &config)?;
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
        let method: OvercookedMethod = method.parse()?;
        let config = settings.overcooked()?;
        Ok(Box::new(overcooked::live::KitchenLive::new(&self.0[index], method, run, seed, &config)?))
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
        let methods = methods.iter().map(|m| m.parse()).collect::<Result<Vec<OvercookedMethod>, _>>()?;
        let config = settings.overcooked()?;
        picture::kitchen::render_episodes(&self.0[index], &methods, run, seed, &config, out).map_err(Error::from)
    }
}
