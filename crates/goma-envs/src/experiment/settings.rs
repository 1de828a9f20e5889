//! The settings a user may change, by name, as the CLI flags and the Python keyword arguments
//! give them: every field is optional (the library's default when absent) and checked when the
//! domain's configuration is built, with an error naming the setting.

use crate::refusal::UnknownName;
use crate::{household, overcooked};

/// A setting with a bad value, or one a domain does not take; the message names the setting.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SettingsError {
    /// No setting of that name.
    #[error(transparent)]
    Unknown(#[from] UnknownName),
    /// A value out of range or of the wrong kind.
    #[error("{message}")]
    Value {
        /// The setting's name.
        name: String,
        /// What is wrong, naming the setting.
        message: String,
    },
}

impl SettingsError {
    /// Setting `name` has a bad value: `message` says what is wrong (and names it).
    pub fn value(name: &str, message: impl Into<String>) -> Self {
        Self::Value { name: name.to_string(), message: message.into() }
    }
}

/// Optional overrides of GOMA's and the domains' settings.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Settings {
    /// Particles L of the human's belief (10).
    pub particles: Option<usize>,
    /// Boltzmann rationality β of policies (2).
    pub beta: Option<f64>,
    /// ε smoothing of policies before KL (0.05).
    pub epsilon: Option<f64>,
    /// Entropy threshold H_max of knowledge, nats (0.1).
    pub h_max: Option<f64>,
    /// Communication cost C subtracted from utterance rewards (0.5).
    pub comm_cost: Option<f64>,
    /// Household: probability the human knows an object's location at the start (0.15).
    pub human_knows: Option<f64>,
    /// Household: probability the assistant knows an object's location at the start (0.85).
    pub assistant_knows: Option<f64>,
    /// Household: tell the assistant the human's whole goal (condition 1) instead of inferring it.
    pub known_goal: bool,
    /// Household: who knows where which objects are at the start (`random`).
    pub knowledge: Option<household::agents::Knowledge>,
    /// Overcooked: how agents time hot items against the other room (`eager`).
    pub planner: Option<overcooked::agents::Planner>,
    /// Overcooked: probability a step that the simulated human dawdles (0.1).
    pub dawdle: Option<f64>,
    /// Overcooked: `heur-comm` asks every this many steps (5).
    pub ask_every: Option<u32>,
    /// `goma-value`: play-outs per candidate in each of its two sets (16).
    pub playouts: Option<usize>,
    /// `goma-value`: most steps of a play-out (100).
    pub horizon: Option<u32>,
    /// `goma-value`: most candidates played out per decision (8).
    pub candidates: Option<usize>,
    /// `goma-value`: one-sided confidence of the saving's lower bound (0.9).
    pub confidence: Option<f64>,
}

/// The most particles L a run may ask for (memory and time grow linearly with them).
pub const MAX_PARTICLES: usize = 10_000;

/// The most runs (Overcooked seeds) per scenario a batch may ask for; run indices are below it.
pub const MAX_RUNS: u32 = 100_000;

/// Worker threads allowed per core: `--jobs` and `jobs=` take at most [`max_jobs`].
pub const JOBS_PER_CORE: usize = 4;

/// The most worker threads a batch may start: [`JOBS_PER_CORE`] per available core.
pub fn max_jobs() -> usize {
    JOBS_PER_CORE * std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
}

/// `value`, given for `name` (a flag or an argument, as the caller spells it), if it is a whole
/// number from `lo` to `hi`; else an error naming `name` and the bounds.
pub fn bounded(name: &str, value: i128, lo: i128, hi: i128) -> Result<i128, SettingsError> {
    if (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(SettingsError::value(name, format!("{name} must be a whole number from {lo} to {hi}, got {value}")))
    }
}

/// Runs per scenario given for `name`: 1 to [`MAX_RUNS`].
pub fn runs(name: &str, value: i128) -> Result<u32, SettingsError> {
    Ok(bounded(name, value, 1, i128::from(MAX_RUNS))? as u32)
}

/// A run index given for `name`: 0 to [`MAX_RUNS`] − 1.
pub fn run_index(name: &str, value: i128) -> Result<u32, SettingsError> {
    Ok(bounded(name, value, 0, i128::from(MAX_RUNS) - 1)? as u32)
}

/// A base seed given for `name`: any 64-bit unsigned number.
pub fn seed(name: &str, value: i128) -> Result<u64, SettingsError> {
    Ok(bounded(name, value, 0, i128::from(u64::MAX))? as u64)
}

/// Worker threads given for `name`: 1 to [`max_jobs`].
pub fn jobs(name: &str, value: i128) -> Result<usize, SettingsError> {
    let most = max_jobs();
    if (1..=most as i128).contains(&value) {
        Ok(value as usize)
    } else {
        let cores = most / JOBS_PER_CORE;
        Err(SettingsError::value(
            name,
            format!(
                "{name} must be a whole number from 1 to {most} ({JOBS_PER_CORE} per core, {cores} cores), got {value}"
            ),
        ))
    }
}

/// Particles given for `name`: 1 to [`MAX_PARTICLES`].
pub fn particles(name: &str, value: i128) -> Result<usize, SettingsError> {
    Ok(bounded(name, value, 1, MAX_PARTICLES as i128)? as usize)
}

/// The names [`Settings::set`] takes.
pub const SETTING_NAMES: [&str; 16] = [
    "particles",
    "beta",
    "epsilon",
    "h_max",
    "comm_cost",
    "human_knows",
    "assistant_knows",
    "known_goal",
    "knowledge",
    "planner",
    "dawdle",
    "ask_every",
    "playouts",
    "horizon",
    "candidates",
    "confidence",
];

/// The domain a setting belongs to (`household`, `overcooked`), or `None` for GOMA's own,
/// which every domain takes.
pub fn domain_of(name: &str) -> Option<&'static str> {
    match name {
        "human_knows" | "assistant_knows" | "known_goal" | "knowledge" => Some("household"),
        "planner" | "dawdle" | "ask_every" => Some("overcooked"),
        _ => None,
    }
}

/// A value given for a setting.
#[derive(Debug, Clone, PartialEq)]
pub enum SettingValue {
    /// A number.
    Number(f64),
    /// A truth value.
    Bool(bool),
    /// A name (`knowledge`, `planner`).
    Text(String),
}

fn probability(name: &str, v: f64) -> Result<f64, SettingsError> {
    if (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(SettingsError::value(name, format!("{name} must be a probability in [0, 1], got {v}")))
    }
}

impl Settings {
    /// Set the setting called `name` (one of [`SETTING_NAMES`]).
    pub fn set(&mut self, name: &str, value: &SettingValue) -> Result<(), SettingsError> {
        let number = || match *value {
            SettingValue::Number(v) => Ok(v),
            SettingValue::Bool(_) => {
                Err(SettingsError::value(name, format!("{name} takes a number, not a truth value")))
            }
            SettingValue::Text(ref t) => {
                Err(SettingsError::value(name, format!("{name} takes a number, not the text `{t}`")))
            }
        };
        let text = || match *value {
            SettingValue::Text(ref t) => Ok(t.as_str()),
            _ => Err(SettingsError::value(name, format!("{name} takes a name"))),
        };
        let count = |v: f64| -> Result<u64, SettingsError> {
            if v.fract() == 0.0 && (0.0..=1e9).contains(&v) {
                Ok(v as u64)
            } else {
                Err(SettingsError::value(name, format!("{name} takes a whole number, got {v}")))
            }
        };
        match name {
            "particles" => self.particles = Some(count(number()?)? as usize),
            "ask_every" => self.ask_every = Some(count(number()?)? as u32),
            "playouts" => self.playouts = Some(count(number()?)? as usize),
            "horizon" => self.horizon = Some(count(number()?)? as u32),
            "candidates" => self.candidates = Some(count(number()?)? as usize),
            "confidence" => self.confidence = Some(number()?),
            "beta" => self.beta = Some(number()?),
            "epsilon" => self.epsilon = Some(number()?),
            "h_max" => self.h_max = Some(number()?),
            "comm_cost" => self.comm_cost = Some(number()?),
            "human_knows" => self.human_knows = Some(number()?),
            "assistant_knows" => self.assistant_knows = Some(number()?),
            "dawdle" => self.dawdle = Some(number()?),
            "known_goal" => match *value {
                SettingValue::Bool(b) => self.known_goal = b,
                _ => return Err(SettingsError::value(name, "known_goal takes a truth value")),
            },
            "knowledge" => self.knowledge = Some(text()?.parse()?),
            "planner" => self.planner = Some(text()?.parse()?),
            other => return Err(UnknownName::new("setting", other, SETTING_NAMES).into()),
        }
        Ok(())
    }

    /// The names of the settings given (not left at their defaults), in [`SETTING_NAMES`] order.
    pub fn given(&self) -> Vec<&'static str> {
        let given = [
            self.particles.is_some(),
            self.beta.is_some(),
            self.epsilon.is_some(),
            self.h_max.is_some(),
            self.comm_cost.is_some(),
            self.human_knows.is_some(),
            self.assistant_knows.is_some(),
            self.known_goal,
            self.knowledge.is_some(),
            self.planner.is_some(),
            self.dawdle.is_some(),
            self.ask_every.is_some(),
            self.playouts.is_some(),
            self.horizon.is_some(),
            self.candidates.is_some(),
            self.confidence.is_some(),
        ];
        SETTING_NAMES.iter().zip(given).filter(|(_, g)| *g).map(|(n, _)| *n).collect()
    }

    /// The settings given that belong to a domain other than `domain` ([`domain_of`]): what a
    /// run of `domain` alone would silently ignore.
    pub fn foreign(&self, domain: &str) -> Vec<&'static str> {
        self.given().into_iter().filter(|n| domain_of(n).is_some_and(|d| d != domain)).collect()
    }

    /// Every setting `domain` takes (GOMA's and its own) with its effective value, defaults
    /// included, by name ([`SETTING_NAMES`]); what `summary.json` records.
    pub fn effective(&self, domain: &str) -> Result<serde_json::Map<String, serde_json::Value>, SettingsError> {
        use serde_json::json;
        let g = self.goma()?;
        let mut out = serde_json::Map::new();
        for (name, value) in [
            ("particles", json!(g.particles)),
            ("beta", json!(g.beta)),
            ("epsilon", json!(g.epsilon)),
            ("h_max", json!(g.h_max)),
            ("comm_cost", json!(g.comm_cost)),
            ("playouts", json!(g.playout.playouts)),
            ("horizon", json!(g.playout.horizon)),
            ("candidates", json!(g.playout.candidates)),
            ("confidence", json!(g.playout.confidence)),
        ] {
            out.insert(name.to_string(), value);
        }
        let own: Vec<(&str, serde_json::Value)> = match domain {
            "household" => {
                let c = self.household()?;
                vec![
                    ("human_knows", json!(c.human_p_known)),
                    ("assistant_knows", json!(c.assistant_p_known)),
                    ("known_goal", json!(c.known_goal)),
                    ("knowledge", json!(c.knowledge.name())),
                ]
            }
            "overcooked" => {
                let c = self.overcooked()?;
                vec![
                    ("planner", json!(c.planner.name())),
                    ("dawdle", json!(c.dawdle)),
                    ("ask_every", json!(c.ask_every)),
                ]
            }
            _ => Vec::new(),
        };
        out.extend(own.into_iter().map(|(n, v)| (n.to_string(), v)));
        Ok(out)
    }

    /// The default of every setting, by name ([`SETTING_NAMES`]), as text (`0.15`, `random`);
    /// what `--help` shows.
    pub fn defaults() -> Vec<(&'static str, String)> {
        let mut all = Settings::default().effective("household").unwrap_or_default();
        all.extend(Settings::default().effective("overcooked").unwrap_or_default());
        SETTING_NAMES
            .iter()
            .filter_map(|n| {
                all.get(*n).map(|v| {
                    (*n, v.as_str().map_or_else(|| v.as_f64().map_or(v.to_string(), |f| f.to_string()), str::to_string))
                })
            })
            .collect()
    }

    /// GOMA's settings: the defaults with these overrides, checked.
    pub fn goma(&self) -> Result<goma_core::GomaConfig, SettingsError> {
        let mut g = goma_core::GomaConfig::default();
        for (field, v) in [
            (&mut g.beta, self.beta),
            (&mut g.epsilon, self.epsilon),
            (&mut g.h_max, self.h_max),
            (&mut g.comm_cost, self.comm_cost),
        ] {
            if let Some(v) = v {
                *field = v;
            }
        }
        if let Some(v) = self.particles {
            // 0 is left to GOMA's own check ("at least 1").
            if v > MAX_PARTICLES {
                return Err(SettingsError::value(
                    "particles",
                    format!("particles must be at most {MAX_PARTICLES}, got {v}"),
                ));
            }
            g.particles = v;
        }
        let p = &mut g.playout;
        p.playouts = self.playouts.unwrap_or(p.playouts);
        p.horizon = self.horizon.unwrap_or(p.horizon);
        p.candidates = self.candidates.unwrap_or(p.candidates);
        p.confidence = self.confidence.unwrap_or(p.confidence);
        g.validate().map_err(|e| SettingsError::value("goma", format!("GOMA settings: {e}")))?;
        Ok(g)
    }

    /// The household's settings.
    pub fn household(&self) -> Result<household::agents::HouseholdConfig, SettingsError> {
        let mut c = household::agents::HouseholdConfig { goma: self.goma()?, ..Default::default() };
        c.known_goal = self.known_goal;
        if let Some(k) = self.knowledge {
            c.knowledge = k;
        }
        if let Some(v) = self.human_knows {
            c.human_p_known = probability("human_knows", v)?;
        }
        if let Some(v) = self.assistant_knows {
            c.assistant_p_known = probability("assistant_knows", v)?;
        }
        Ok(c)
    }

    /// The Overcooked settings.
    pub fn overcooked(&self) -> Result<overcooked::agents::KitchenConfig, SettingsError> {
        let mut c = overcooked::agents::KitchenConfig { goma: self.goma()?, ..Default::default() };
        if let Some(p) = self.planner {
            c.planner = p;
        }
        if let Some(v) = self.dawdle {
            c.dawdle = probability("dawdle", v)?;
        }
        if let Some(v) = self.ask_every {
            c.ask_every = v;
        }
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_by_name_reach_the_configs_and_bad_ones_are_named() {
        let mut s = Settings::default();
        s.set("particles", &SettingValue::Number(20.0)).unwrap();
        s.set("dawdle", &SettingValue::Number(0.3)).unwrap();
        s.set("known_goal", &SettingValue::Bool(true)).unwrap();
        assert_eq!(s.overcooked().unwrap().goma.particles, 20);
        assert!((s.overcooked().unwrap().dawdle - 0.3).abs() < 1e-12);
        assert!(s.household().unwrap().known_goal);
        s.set("knowledge", &SettingValue::Text("complementary".into())).unwrap();
        s.set("planner", &SettingValue::Text("prior".into())).unwrap();
        assert_eq!(s.household().unwrap().knowledge, household::agents::Knowledge::Complementary);
        assert_eq!(s.overcooked().unwrap().planner, overcooked::agents::Planner::Prior);
        let e = s.set("planner", &SettingValue::Text("lazy".into())).unwrap_err().to_string();
        assert!(e.contains("unknown planner `lazy`") && e.contains("eager"), "{e}");
        assert!(s.set("knowledge", &SettingValue::Number(1.0)).unwrap_err().to_string().contains("takes a name"));
        let e = s.set("particels", &SettingValue::Number(1.0)).unwrap_err().to_string();
        assert!(e.contains("unknown setting `particels`"), "{e}");
        assert!(s.set("particles", &SettingValue::Number(2.5)).unwrap_err().to_string().contains("whole number"));
        let e = Settings { particles: Some(10_001), ..Settings::default() }.goma().unwrap_err().to_string();
        assert_eq!(e, "particles must be at most 10000, got 10001");
        s.set("beta", &SettingValue::Number(-1.0)).unwrap();
        assert!(s.goma().unwrap_err().to_string().contains("beta"));
        let mut t = Settings::default();
        t.set("human_knows", &SettingValue::Number(1.5)).unwrap();
        assert!(t.household().unwrap_err().to_string().contains("human_knows"));
    }

    #[test]
    fn counts_are_bounded_and_errors_name_what_was_given() {
        assert_eq!(runs("--runs", 3).unwrap(), 3);
        assert_eq!(runs("runs", 0).unwrap_err().to_string(), "runs must be a whole number from 1 to 100000, got 0");
        assert!(runs("--seeds", -1).unwrap_err().to_string().starts_with("--seeds must be"));
        assert_eq!(run_index("run", 99_999).unwrap(), 99_999);
        assert!(run_index("run", -1).is_err() && run_index("run", 100_000).is_err());
        assert_eq!(seed("seed", i128::from(u64::MAX)).unwrap(), u64::MAX);
        assert!(seed("seed", 1 << 64).unwrap_err().to_string().contains("from 0 to 18446744073709551615"));
        assert!(jobs("--jobs", 0).is_err() && jobs("--jobs", 1).is_ok());
        assert!(jobs("--jobs", max_jobs() as i128).is_ok() && jobs("--jobs", max_jobs() as i128 + 1).is_err());
        assert!(particles("--particles", 10_001).is_err());
    }

    #[test]
    fn effective_settings_name_every_default_and_foreign_ones_are_found() {
        let mut s = Settings { dawdle: Some(0.3), known_goal: true, ..Settings::default() };
        let h = Settings::default().effective("household").unwrap();
        let keys: Vec<&str> = h.keys().map(String::as_str).collect();
        assert!(keys.contains(&"particles") && keys.contains(&"knowledge") && !keys.contains(&"dawdle"), "{keys:?}");
        assert_eq!(h["knowledge"], "random");
        assert_eq!(s.effective("overcooked").unwrap()["dawdle"], 0.3);
        assert_eq!(s.foreign("overcooked"), ["known_goal"]);
        assert_eq!(s.foreign("household"), ["dawdle"]);
        s.particles = Some(3);
        assert_eq!(s.given(), ["particles", "known_goal", "dawdle"]);
        let d = Settings::defaults();
        assert_eq!(d.len(), SETTING_NAMES.len());
        assert!(
            d.contains(&("dawdle", "0.1".to_string())) && d.contains(&("known_goal", "false".to_string())),
            "{d:?}"
        );
        assert!(SETTING_NAMES.iter().all(|n| domain_of(n).is_none()
            || Settings::default().effective(domain_of(n).unwrap()).unwrap().contains_key(*n)));
    }
}
