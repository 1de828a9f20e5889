//! The study's design (`study.toml`): its parts (a domain, its methods, its scenarios) and which
//! trials each participant plays — methods counterbalanced by a Latin square, scenarios without
//! repeats (see `docs/study.md`).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use goma_envs::domain::{self, Domain, Scenarios};
use goma_envs::experiment::settings::Settings;
use goma_envs::study::live::Live;
use serde::Deserialize;

/// The most methods or scenarios one part may list.
const MAX_LIST: usize = 1000;

/// `study.toml` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// The study's seed.
    #[serde(default)]
    pub seed: u64,
    /// The researcher's token (the `--admin-token` flag wins).
    pub admin_token: Option<String>,
    /// The parts, played in order.
    #[serde(default)]
    pub part: Vec<PartFile>,
    /// An OpenAI-compatible model for the chat (default: the templates only).
    pub translator: Option<super::translator::ModelFile>,
    /// Host names the server answers to besides the address it listens on (`name` or
    /// `name:port`), e.g. `localhost`.
    #[serde(default)]
    pub allowed_hosts: Vec<String>,
    /// The origin participants' browsers use when the server is behind a proxy (e.g.
    /// `https://study.example.org`): links are printed with it, and POSTs from it are accepted.
    pub public_origin: Option<String>,
}

/// One `[[part]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PartFile {
    /// `household` or `overcooked`.
    pub domain: String,
    /// Methods, one trial each.
    pub methods: Vec<String>,
    /// Scenario names (empty: every scenario, in order).
    #[serde(default)]
    pub scenarios: Vec<String>,
    /// Where to load the scenarios from (default: the built-in ones).
    pub path: Option<PathBuf>,
}

impl StudyFile {
    /// The paper's design: one household part with its five assistants.
    pub fn paper() -> StudyFile {
        let methods = ["single", "no-comm", "goal-agnostic", "coela", "goma"].map(String::from).to_vec();
        StudyFile {
            seed: 0,
            admin_token: None,
            translator: None,
            allowed_hosts: Vec::new(),
            public_origin: None,
            part: vec![PartFile { domain: "household".into(), methods, scenarios: Vec::new(), path: None }],
        }
    }

    /// Read `path` (TOML), naming it in errors.
    pub fn read(path: &Path) -> Result<StudyFile> {
        let bytes = goma_envs::input::read_limited(path, goma_envs::input::CONFIG)
            .with_context(|| format!("{}: cannot read the study design", path.display()))?;
        let text = String::from_utf8(bytes).with_context(|| format!("{}: not UTF-8", path.display()))?;
        toml::from_str(&text).with_context(|| format!("{}: not a study design", path.display()))
    }
}

/// A part ready to play.
pub struct Part {
    domain: &'static dyn Domain,
    scenarios: Box<dyn Scenarios>,
    /// Indices into `scenarios`, in the design's order.
    chosen: Vec<usize>,
    names: Vec<String>,
    methods: Vec<String>,
}

/// The design, loaded and checked.
pub struct Design {
    /// The study's seed.
    pub seed: u64,
    parts: Vec<Part>,
    settings: Settings,
}

/// One trial of a participant, as the design assigns it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TrialPlan {
    /// Its place among the participant's trials (0 first).
    pub position: u32,
    /// Which part of the design.
    pub part: usize,
    /// The domain.
    pub domain: String,
    /// The scenario's name.
    pub scenario: String,
    /// The method.
    pub method: String,
    /// The run: the participant's block of the Latin square.
    pub run: u32,
}

impl Design {
    /// Load every part's scenarios and check that each method can be played by a person.
    pub fn load(file: &StudyFile) -> Result<Design> {
        if file.part.is_empty() {
            bail!("the study design has no [[part]]");
        }
        let settings = Settings::default();
        let parts =
            file.part.iter().enumerate().map(|(k, p)| {
                load_part(p, file.seed, &settings).with_context(|| format!("part {} ({})", k + 1, p.domain))
            });
        Ok(Design { seed: file.seed, parts: parts.collect::<Result<_>>()?, settings })
    }

    /// The trials of participant number `participant`, in order.
    pub fn trials_of(&self, participant: u32) -> Vec<TrialPlan> {
        let mut out = Vec::new();
        for (k, part) in self.parts.iter().enumerate() {
            let m = part.methods.len() as u32;
            let (block, row) = (participant / m, participant % m);
            for i in 0..m {
                let s = ((block as usize) * (m as usize) + i as usize) % part.chosen.len();
                out.push(TrialPlan {
                    position: out.len() as u32,
                    part: k,
                    domain: part.domain.name().to_string(),
                    scenario: part.names[s].clone(),
                    method: part.methods[((row + i) % m) as usize].clone(),
                    run: block,
                });
            }
        }
        out
    }

    /// The methods of every part (for the summaries), in the design's order.
    pub fn methods(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for m in self.parts.iter().flat_map(|p| &p.methods) {
            if !out.contains(m) {
                out.push(m.clone());
            }
        }
        out
    }

    /// Trial `plan` at its start.
    pub fn live(&self, plan: &TrialPlan) -> Result<Box<dyn Live>> {
        let part = self.parts.get(plan.part).context("the trial's part is not in the design")?;
        let index = part.names.iter().position(|n| *n == plan.scenario).map(|s| part.chosen[s]);
        let index = index.with_context(|| format!("scenario {} is not in the design", plan.scenario))?;
        Ok(part.scenarios.live(index, &plan.method, plan.run, self.seed, &self.settings)?)
    }
}

fn load_part(file: &PartFile, seed: u64, settings: &Settings) -> Result<Part> {
    let domain = domain::find(&file.domain)?;
    if file.methods.is_empty() || file.methods.len() > MAX_LIST || file.scenarios.len() > MAX_LIST {
        bail!("a part lists 1 to {MAX_LIST} methods and at most {MAX_LIST} scenarios");
    }
    let scenarios = domain.scenarios(file.path.as_deref(), None)?;
    let all = scenarios.names();
    let chosen: Vec<usize> = if file.scenarios.is_empty() {
        (0..all.len()).collect()
    } else {
        let find = |n: &String| {
            all.iter().position(|a| a == n).with_context(|| format!("no scenario {n} (known: {})", all.join(", ")))
        };
        file.scenarios.iter().map(find).collect::<Result<_>>()?
    };
    if chosen.is_empty() {
        bail!("no scenarios");
    }
    for m in &file.methods {
        scenarios.live(chosen[0], m, 0, seed, settings).with_context(|| format!("method {m}"))?;
    }
    // Every scenario's first view once now, so that what a domain builds once per scenario (the
    // household's numbered action list) is not built while participants wait.
    for &i in &chosen {
        scenarios.live(i, &file.methods[0], 0, seed, settings)?.view();
    }
    let names = chosen.iter().map(|&i| all[i].clone()).collect();
    Ok(Part { domain, scenarios, chosen, names, methods: file.methods.clone() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_block_plays_each_scenario_with_each_method_and_nobody_repeats_a_scenario() {
        let design = Design::load(&StudyFile::paper()).expect("the paper's design");
        let m = 5;
        for block in 0..2u32 {
            let trials: Vec<Vec<TrialPlan>> = (block * m..(block + 1) * m).map(|p| design.trials_of(p)).collect();
            for t in &trials {
                let mut s: Vec<&String> = t.iter().map(|p| &p.scenario).collect();
                s.sort();
                s.dedup();
                assert_eq!(s.len(), m as usize, "a participant meets a scenario twice");
                assert!(t.iter().all(|p| p.run == block));
            }
            for i in 0..m as usize {
                let mut methods: Vec<&String> = trials.iter().map(|t| &t[i].method).collect();
                methods.sort();
                methods.dedup();
                assert_eq!(methods.len(), m as usize, "position {i} repeats a method");
            }
        }
    }

    #[test]
    fn allowed_hosts_and_the_public_origin_are_read_from_the_top_of_the_file() {
        let text = "allowed_hosts = [\"localhost\"]\npublic_origin = \"https://study.example.org\"\n\
                    [[part]]\ndomain = \"overcooked\"\nmethods = [\"goma\"]\n";
        let file: StudyFile = toml::from_str(text).expect("a design");
        assert_eq!(file.allowed_hosts, ["localhost"]);
        assert_eq!(file.public_origin.as_deref(), Some("https://study.example.org"));
    }

    #[test]
    fn a_method_a_person_cannot_play_is_refused_by_name() {
        let mut file = StudyFile::paper();
        file.part[0].methods.push("oracle".into());
        let err = format!("{:#}", Design::load(&file).err().expect("refused"));
        assert!(err.contains("method oracle") && err.contains("reads the simulated human"), "{err}");
    }
}
