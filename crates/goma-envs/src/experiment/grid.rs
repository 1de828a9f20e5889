//! A grid of conditions: the same methods evaluated under several settings of one or more
//! domains, each condition a batch of its own with its bounds (`goma grid`).
//!
//! A condition is written `DOMAIN[:NAME=VALUE,...]` with the names of
//! [`crate::experiment::settings::SETTING_NAMES`], e.g. `household:human_knows=0.5,assistant_knows=1` or
//! `overcooked:planner=prior`. Values are numbers, `true`/`false`, or names.

use std::fmt;
use std::path::Path;

use crate::domain::{self, Domain};
use crate::error::Error;
use crate::experiment::eval::{Batch, OPTIMAL, REFERENCES, SILENT, TESTED};
use crate::experiment::settings::SettingsError;
use crate::experiment::settings::{SettingValue, Settings};

/// One condition of a grid: a domain and the settings that differ from its defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct Condition {
    /// The domain's name.
    pub domain: String,
    /// Settings by name, in the order written.
    pub settings: Vec<(String, SettingValue)>,
}

impl Condition {
    /// Parse `DOMAIN[:NAME=VALUE,...]`; the error names the part that is wrong.
    pub fn parse(text: &str) -> Result<Condition, Error> {
        let text = text.trim();
        let (name, rest) = text.split_once(':').unwrap_or((text, ""));
        let domain = domain::find(name.trim())?.name().to_string();
        let mut settings = Vec::new();
        for pair in rest.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let Some((key, value)) = pair.split_once('=') else {
                let message = format!("condition `{text}`: `{pair}` is not NAME=VALUE");
                return Err(SettingsError::value(pair, message).into());
            };
            settings.push((key.trim().to_string(), value_of(value.trim())));
        }
        let condition = Condition { domain, settings };
        condition.settings()?;
        Ok(condition)
    }

    /// The condition's settings over the defaults, checked.
    pub fn settings(&self) -> Result<Settings, SettingsError> {
        let mut s = Settings::default();
        for (name, value) in &self.settings {
            s.set(name, value)?;
        }
        s.household()?;
        s.overcooked()?;
        Ok(s)
    }

    /// A name fit for a folder: `household-human_knows=0.5-assistant_knows=1`.
    pub fn slug(&self) -> String {
        self.to_string().replace([':', ','], "-")
    }
}

impl fmt::Display for Condition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.domain)?;
        for (k, (name, value)) in self.settings.iter().enumerate() {
            let v = match value {
                SettingValue::Number(n) => n.to_string(),
                SettingValue::Bool(b) => b.to_string(),
                SettingValue::Text(t) => t.clone(),
            };
            write!(f, "{}{name}={v}", if k == 0 { ':' } else { ',' })?;
        }
        Ok(())
    }
}

fn value_of(text: &str) -> SettingValue {
    match text {
        "true" => SettingValue::Bool(true),
        "false" => SettingValue::Bool(false),
        _ => text.parse().map_or_else(|_| SettingValue::Text(text.to_string()), SettingValue::Number),
    }
}

/// The conditions of issue 13's grid: the household's random knowledge at human-knows 0,
/// 0.15, 0.5 × assistant-knows 0.5, 0.85, 1; its complementary knowledge (the paper's Fig. 5);
/// Overcooked with the eager (the paper's) and the prior planner.
pub fn paper_grid() -> Vec<Condition> {
    let mut texts = Vec::new();
    for human in ["0", "0.15", "0.5"] {
        for assistant in ["0.5", "0.85", "1"] {
            texts.push(format!("household:human_knows={human},assistant_knows={assistant}"));
        }
    }
    texts.push("household:knowledge=complementary".to_string());
    texts.push("overcooked:planner=eager".to_string());
    texts.push("overcooked:planner=prior".to_string());
    texts.iter().map(|t| Condition::parse(t).expect("the built-in grid parses")).collect()
}

/// The methods a grid runs in `domain` when none are named: no-comm, the tested speakers and
/// every reference the domain has but [`OPTIMAL`] (it plays no simulated human, so no setting of
/// a condition changes it, and its search takes seconds a level).
pub fn grid_methods(domain: &dyn Domain) -> Vec<String> {
    let about = domain.about();
    std::iter::once(SILENT)
        .chain(TESTED)
        .chain(REFERENCES)
        .filter(|m| about.methods.contains(m) && *m != OPTIMAL)
        .map(str::to_string)
        .collect()
}

/// What a grid runs besides its conditions.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GridPlan<'a> {
    /// Methods for every condition (default: [`grid_methods`] of its domain).
    pub methods: Option<Vec<String>>,
    /// Runs per scenario (default: the domain's).
    pub runs: Option<u32>,
    /// Base seed.
    pub seed: u64,
    /// Scenario files per domain name (default: the built-in scenarios).
    pub sources: Vec<(&'a str, &'a Path)>,
}

/// Evaluate every condition in turn (each batch in parallel on the current rayon pool);
/// `progress(condition, batch)` is called as each condition finishes, so a long grid shows
/// how far it is and loses nothing done when a later condition fails.
pub fn run_grid(
    conditions: &[Condition],
    plan: &GridPlan<'_>,
    progress: &mut dyn FnMut(&Condition, &Batch),
) -> Result<Vec<Batch>, Error> {
    let mut out = Vec::new();
    for c in conditions {
        let d = domain::find(&c.domain)?;
        let source = plan.sources.iter().find(|(name, _)| *name == c.domain).map(|(_, p)| *p);
        let scenarios = d.scenarios(source, None)?;
        let methods = plan.methods.clone().unwrap_or_else(|| grid_methods(d));
        let runs = plan.runs.unwrap_or_else(|| d.default_runs());
        let batch =
            scenarios.evaluate(&methods, runs, plan.seed, &c.settings()?, &crate::experiment::eval::Control::NONE)?;
        progress(c, &batch);
        out.push(batch);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conditions_parse_print_and_name_what_is_wrong() {
        let c = Condition::parse("household:human_knows=0.5, knowledge=complementary").unwrap();
        assert_eq!(c.to_string(), "household:human_knows=0.5,knowledge=complementary");
        assert_eq!(c.slug(), "household-human_knows=0.5-knowledge=complementary");
        let s = c.settings().unwrap();
        assert_eq!(s.human_knows, Some(0.5));
        assert_eq!(Condition::parse("overcooked").unwrap().settings, vec![]);
        for (bad, says) in [
            ("kitchen:planner=eager", "unknown domain `kitchen`"),
            ("overcooked:planner", "`planner` is not NAME=VALUE"),
            ("overcooked:planner=lazy", "unknown planner `lazy`"),
            ("household:human_knows=2", "human_knows must be a probability"),
            ("household:particels=3", "unknown setting `particels`"),
        ] {
            let e = Condition::parse(bad).unwrap_err().to_string();
            assert!(e.contains(says), "{bad}: {e}");
        }
        assert_eq!(paper_grid().len(), 12);
    }

    #[test]
    fn a_grid_runs_each_condition_with_its_settings() {
        let conditions = [
            Condition::parse("overcooked:planner=prior").unwrap(),
            Condition::parse("overcooked:planner=prior,dawdle=0.5").unwrap(),
        ];
        let plan =
            GridPlan { methods: Some(vec!["no-comm".into(), "oracle".into()]), runs: Some(2), ..Default::default() };
        let mut seen = Vec::new();
        let batches = run_grid(&conditions, &plan, &mut |c, b| seen.push((c.to_string(), b.records.len()))).unwrap();
        assert_eq!(
            seen,
            [("overcooked:planner=prior".to_string(), 16), ("overcooked:planner=prior,dawdle=0.5".to_string(), 16)]
        );
        assert!(batches.iter().all(|b| b.bounds.contains_key("oracle")));
        assert!(batches[1].table["no-comm"].steps_mean > batches[0].table["no-comm"].steps_mean, "a slower human");
    }
}
