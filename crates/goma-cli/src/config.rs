//! `--config FILE.toml`: flags by name in a TOML file (`runs = 3`, `h-max = 0.2` or `h_max =
//! 0.2`), filled into the parsed arguments wherever the command line did not give the flag;
//! and the `--help` texts that show the library's defaults.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Result};
use clap::parser::ValueSource;
use clap::ArgMatches;
use goma_envs::experiment::settings::{self, SettingValue, Settings, SETTING_NAMES};
use goma_envs::SettingsError;

use crate::{BatchArgs, EvalArgs, GridArgs};

/// A flag's help text with the library's default appended, `TEXT (default: VALUE)`: read from
/// the library ([`Settings::defaults`]), so help and behaviour cannot drift apart.
pub fn default_help(name: &str, text: &str) -> String {
    let default = Settings::defaults().into_iter().find(|(n, _)| *n == name).map(|(_, v)| v);
    match default {
        Some(v) => format!("{text} (default: {v})"),
        None => text.to_string(),
    }
}

/// A clap value parser for a count flag: a whole number checked by the library's `check`
/// ([`goma_envs::experiment::settings::runs`], `jobs`, ...), its error naming `flag` and the bounds.
pub fn count<T: 'static>(
    flag: &'static str,
    check: fn(&str, i128) -> Result<T, SettingsError>,
) -> impl Fn(&str) -> Result<T, String> + Clone + Send + Sync + 'static {
    move |text: &str| {
        let t = text.trim();
        let value = match t.parse::<i128>() {
            Ok(v) => v,
            // Digits too many for any bound: out of range, not malformed.
            Err(_) if !t.is_empty() && t.trim_start_matches('-').bytes().all(|b| b.is_ascii_digit()) => {
                if t.starts_with('-') {
                    i128::MIN
                } else {
                    i128::MAX
                }
            }
            Err(_) => return Err(format!("`{text}` is not a whole number")),
        };
        check(flag, value).map_err(|e| e.to_string())
    }
}

/// The keys of a config file besides the settings ([`SETTING_NAMES`]), as their flags spell
/// them (`_` may stand for `-`).
const EVAL_KEYS: [&str; 10] =
    ["domain", "methods", "runs", "seeds", "seed", "episodes", "levels", "jobs", "out", "force"];
const GRID_KEYS: [&str; 11] =
    ["condition", "conditions", "methods", "runs", "seeds", "seed", "episodes", "levels", "jobs", "out", "markdown"];

/// A parsed config file: its path (for errors), its keys (with `-` as `_`) and the settings it
/// gives, checked by the library.
pub struct ConfigFile {
    path: PathBuf,
    table: toml::Table,
    settings: Settings,
}

impl ConfigFile {
    /// Read and check `path`: every key must be one of `keys` or a setting (when `settings`),
    /// every setting's value valid; errors are one line naming the file and the key.
    fn read(path: &Path, keys: &[&str], settings: bool) -> Result<ConfigFile> {
        let bytes = goma_envs::input::read_limited(path, goma_envs::input::CONFIG)?;
        let text = String::from_utf8(bytes).map_err(|_| anyhow!("{}: not UTF-8 text", path.display()))?;
        let raw: toml::Table = text.parse().map_err(|e: toml::de::Error| {
            let line = e.span().and_then(|s| text.get(..s.start)).map_or(1, |t| t.matches('\n').count() + 1);
            anyhow!("{}: line {line}: {}", path.display(), e.message().trim())
        })?;
        let mut table = toml::Table::new();
        let mut s = Settings::default();
        for (key, value) in raw {
            let name = key.replace('-', "_");
            let here = |e: &dyn std::fmt::Display| anyhow!("{}: `{key}`: {e}", path.display());
            if settings && SETTING_NAMES.contains(&name.as_str()) {
                let v = match &value {
                    toml::Value::Integer(i) => SettingValue::Number(*i as f64),
                    toml::Value::Float(f) => SettingValue::Number(*f),
                    toml::Value::Boolean(b) => SettingValue::Bool(*b),
                    toml::Value::String(t) => SettingValue::Text(t.clone()),
                    other => {
                        return Err(here(&format!("takes a number, a truth value or a name, not {}", other.type_str())))
                    }
                };
                s.set(&name, &v).map_err(|e| here(&e))?;
                s.household().and_then(|_| s.overcooked()).map_err(|e| here(&e))?;
            } else if !keys.contains(&name.as_str()) {
                let mut known: Vec<String> = keys.iter().map(|k| k.replace('_', "-")).collect();
                if settings {
                    known.extend(SETTING_NAMES.iter().map(|k| k.replace('_', "-")));
                }
                bail!("{}: unknown key `{key}` (known: {})", path.display(), known.join(", "));
            }
            table.insert(name, value);
        }
        Ok(ConfigFile { path: path.to_path_buf(), table, settings: s })
    }

    /// The value of `key` (or of its alias), as `T`; an error naming the file and key when it is
    /// of the wrong type.
    fn get<T: serde::de::DeserializeOwned>(&self, keys: &[&str]) -> Result<Option<T>> {
        for key in keys {
            if let Some(v) = self.table.get(*key) {
                return v.clone().try_into().map(Some).map_err(|e: toml::de::Error| {
                    anyhow!("{}: `{}`: {}", self.path.display(), key.replace('_', "-"), e.message().trim())
                });
            }
        }
        Ok(None)
    }
}

/// Whether flag `id` was given on the command line (its value then wins over the file's).
fn given(m: &ArgMatches, id: &str) -> bool {
    m.value_source(id) == Some(ValueSource::CommandLine)
}

/// Fill `slot` with the file's value of `keys` unless flag `id` was given.
fn fill<T: serde::de::DeserializeOwned>(
    m: &ArgMatches,
    c: &ConfigFile,
    id: &str,
    keys: &[&str],
    slot: &mut Option<T>,
) -> Result<()> {
    if !given(m, id) {
        if let Some(v) = c.get(keys)? {
            *slot = Some(v);
        }
    }
    Ok(())
}

/// The batch flags (`runs`, `seed`, `episodes`, `levels`, `jobs`) and `methods`, `out`.
fn fill_batch(
    m: &ArgMatches,
    c: &ConfigFile,
    b: &mut BatchArgs,
    methods: &mut Option<Vec<String>>,
    out: &mut Option<PathBuf>,
) -> Result<()> {
    if !given(m, "seeds") {
        fill(m, c, "runs", &["runs", "seeds"], &mut b.runs)?;
    }
    fill(m, c, "episodes", &["episodes"], &mut b.episodes)?;
    fill(m, c, "levels", &["levels"], &mut b.levels)?;
    fill(m, c, "jobs", &["jobs"], &mut b.jobs)?;
    fill(m, c, "methods", &["methods"], methods)?;
    fill(m, c, "out", &["out"], out)?;
    let mut seed = None;
    fill(m, c, "seed", &["seed"], &mut seed)?;
    if let Some(s) = seed {
        b.seed = s;
    }
    let here = |key: &str, e: SettingsError| anyhow!("{}: `{key}`: {e}", c.path.display());
    if let Some(n) = b.runs {
        settings::runs("runs", n.into()).map_err(|e| here("runs", e))?;
    }
    if let Some(n) = b.jobs {
        settings::jobs("jobs", n as i128).map_err(|e| here("jobs", e))?;
    }
    Ok(())
}

/// `goma eval --config FILE`: the file's flags wherever the command line gave none.
pub fn apply_eval(m: &ArgMatches, args: &mut EvalArgs) -> Result<()> {
    args.batch.runs = args.batch.seeds.or(args.batch.runs);
    let Some(path) = args.config.clone() else { return Ok(()) };
    let c = ConfigFile::read(&path, &EVAL_KEYS, true)?;
    fill(m, &c, "domain", &["domain"], &mut args.domain)?;
    fill_batch(m, &c, &mut args.batch, &mut args.methods, &mut args.out)?;
    let mut force = None;
    fill(m, &c, "force", &["force"], &mut force)?;
    args.force |= force.unwrap_or(false);
    let s = &c.settings;
    let g = &mut args.goma;
    macro_rules! setting {
        ($($field:ident => $slot:expr),* $(,)?) => {
            $(if !given(m, stringify!($field)) && s.$field.is_some() {
                $slot = s.$field;
            })*
        };
    }
    setting!(
        particles => g.particles, beta => g.beta, epsilon => g.epsilon, h_max => g.h_max,
        comm_cost => g.comm_cost, human_knows => g.human_knows, assistant_knows => g.assistant_knows,
        knowledge => g.knowledge, planner => g.planner, dawdle => args.dawdle, ask_every => args.ask_every,
        playouts => g.playouts, horizon => g.horizon, candidates => g.candidates, confidence => g.confidence,
    );
    if !given(m, "known_goal") {
        g.known_goal |= s.known_goal;
    }
    Ok(())
}

/// `goma grid --config FILE`: the file's flags wherever the command line gave none (settings
/// belong in `condition`).
pub fn apply_grid(m: &ArgMatches, args: &mut GridArgs) -> Result<()> {
    args.batch.runs = args.batch.seeds.or(args.batch.runs);
    let Some(path) = args.config.clone() else { return Ok(()) };
    let c = ConfigFile::read(&path, &GRID_KEYS, false)?;
    fill_batch(m, &c, &mut args.batch, &mut args.methods, &mut args.out)?;
    if !given(m, "conditions") {
        if let Some(list) = c.get::<Vec<String>>(&["condition", "conditions"])? {
            args.conditions = list;
        }
    }
    let mut flag = None;
    fill(m, &c, "markdown", &["markdown"], &mut flag)?;
    args.markdown |= flag.unwrap_or(false);
    Ok(())
}
