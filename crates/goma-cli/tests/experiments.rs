//! Experiments a researcher can repeat: provenance in `summary.json`, `--out` that never
//! overwrites silently, `--config`, flags refused for a domain they do not apply to, defaults in
//! `--help`, and a speedup against a `single` that failed.

use std::path::Path;
use std::process::Output;

use serde_json::Value;

mod common;

use common::{goma, temp, tiny};

/// Two rooms with a door: the team and `single` both finish.
const LEVEL: &str = "-----t-\n/  -  l\n/  -  -\n*     -\n-  -  -\n-  -  p\n-----p-\n\nSimpleTomato\n\n2 1\n4 1\n";

/// gym-cooking's full-divider_tomato: two rooms and no door, so `single` can never finish.
const DOORLESS: &str =
    "-----t-\n/  -  l\n/  -  -\n*  -  -\n-  -  -\n-  -  p\n-----p-\n\nSimpleTomato\n\n2 1\n4 1\n4 4\n2 4\n";

fn summary(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// The non-empty lines of a failed run's stderr, after checking the exit code is 2.
fn refused(out: &Output) -> Vec<String> {
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    err.lines().filter(|l| !l.trim().is_empty()).map(str::to_string).collect()
}

fn ok(out: &Output) {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn summary_records_settings_seed_version_and_a_hash_of_the_scenarios() {
    let d = temp("provenance");
    let level = d.join("levels");
    std::fs::create_dir_all(&level).unwrap();
    std::fs::write(level.join("a.txt"), LEVEL).unwrap();
    let run = |out: &str| {
        let st = goma()
            .args(["eval", "overcooked", "--methods", "no-comm", "--runs", "1", "--seed", "7", "--levels"])
            .arg(&level)
            .arg("--out")
            .arg(d.join(out))
            .output()
            .unwrap();
        ok(&st);
        summary(&d.join(out))
    };
    let first = run("one");
    assert_eq!(first["seed"], 7);
    assert_eq!(first["version"], env!("CARGO_PKG_VERSION"));
    let settings = first["settings"].as_object().unwrap();
    let want = goma_envs::experiment::settings::Settings::default().effective("overcooked").unwrap();
    assert_eq!(settings, &want, "every Overcooked and GOMA setting with its default");
    assert_eq!(settings["dawdle"], 0.1);
    assert!(!settings.contains_key("knowledge"), "household settings stay out of an Overcooked run");
    let source = &first["sources"]["overcooked"];
    assert_eq!(source["source"], level.display().to_string());
    let hash = source["hash"].as_str().unwrap().to_string();
    assert!(hash.starts_with("fnv1a64:") && hash.len() == 8 + 16, "{hash}");
    assert!(first["domains"]["overcooked"]["methods"]["no-comm"].is_object());
    assert_eq!(run("two")["sources"]["overcooked"]["hash"], hash.as_str(), "same files, same hash");
    std::fs::write(level.join("a.txt"), format!("{LEVEL}\n")).unwrap();
    assert_ne!(run("three")["sources"]["overcooked"]["hash"], hash.as_str(), "the hash follows the bytes");

    let st = goma()
        .args([
            "eval",
            "household",
            "--methods",
            "no-comm",
            "--runs",
            "1",
            "--knowledge",
            "complementary",
            "--episodes",
        ])
        .arg(tiny())
        .arg("--out")
        .arg(d.join("household"))
        .output()
        .unwrap();
    ok(&st);
    let h = summary(&d.join("household"));
    assert_eq!(h["settings"]["knowledge"], "complementary");
    assert_eq!(h["settings"]["human_knows"], 0.15);
    assert_eq!(h["sources"]["household"]["source"], tiny().display().to_string());
}

#[test]
fn out_into_a_folder_with_files_is_refused_unless_forced() {
    let d = temp("force");
    std::fs::write(d.join("notes.txt"), "mine").unwrap();
    std::fs::write(d.join("a.txt"), LEVEL).unwrap();
    let level = d.join("a.txt");
    let eval = |force: bool| {
        let mut c = goma();
        c.args(["eval", "overcooked", "--methods", "no-comm", "--runs", "1", "--levels"]).arg(&level);
        c.arg("--out").arg(&d);
        if force {
            c.arg("--force");
        }
        c.output().unwrap()
    };
    let lines = refused(&eval(false));
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(lines[0].contains(&d.display().to_string()) && lines[0].contains("--force"), "{lines:?}");
    let mut names: Vec<String> =
        std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
    names.sort();
    assert_eq!(names, ["a.txt", "notes.txt"], "nothing written when refused");
    ok(&eval(true));
    assert!(d.join("summary.json").exists() && d.join("notes.txt").exists());

    let grid = |force: bool| {
        let mut c = goma();
        c.args(["grid", "--condition", "overcooked", "--methods", "no-comm", "--runs", "1", "--levels"]).arg(&level);
        c.arg("--out").arg(&d);
        if force {
            c.arg("--force");
        }
        c.output().unwrap()
    };
    assert_eq!(refused(&grid(false)).len(), 1);
    assert!(!d.join("grid.json").exists());
    ok(&grid(true));
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(d.join("grid.json")).unwrap()).unwrap();
    assert_eq!(doc["version"], env!("CARGO_PKG_VERSION"));
    assert!(doc["sources"]["overcooked"]["hash"].is_string());
    assert_eq!(doc["conditions"][0]["settings"]["planner"], "eager");
}

#[test]
fn a_config_file_gives_flags_and_the_command_line_overrides_it() {
    let d = temp("config");
    std::fs::write(d.join("a.txt"), LEVEL).unwrap();
    let config = d.join("exp.toml");
    std::fs::write(
        &config,
        format!(
            "methods = [\"no-comm\", \"goma\"]\nruns = 2\nseed = 3\nparticles = 5\ndawdle = 0.2\nh-max = 0.2\nlevels = {:?}\n",
            d.join("a.txt").display().to_string()
        ),
    )
    .unwrap();
    let st =
        goma().args(["eval", "overcooked", "--config"]).arg(&config).arg("--out").arg(d.join("a")).output().unwrap();
    ok(&st);
    let s = summary(&d.join("a"));
    assert_eq!((s["seed"].as_u64(), s["settings"]["particles"].as_u64()), (Some(3), Some(5)));
    assert_eq!((s["settings"]["dawdle"].as_f64(), s["settings"]["h_max"].as_f64()), (Some(0.2), Some(0.2)));
    assert_eq!(s["domains"]["overcooked"]["methods"]["goma"]["episodes"], 2);
    let st = goma()
        .args(["eval", "overcooked", "--seed", "4", "--dawdle", "0.3", "--methods", "no-comm", "--config"])
        .arg(&config)
        .arg("--out")
        .arg(d.join("b"))
        .output()
        .unwrap();
    ok(&st);
    let s = summary(&d.join("b"));
    assert_eq!((s["seed"].as_u64(), s["settings"]["dawdle"].as_f64()), (Some(4), Some(0.3)));
    assert_eq!(s["settings"]["particles"], 5, "what the command line leaves alone comes from the file");
    assert!(s["domains"]["overcooked"]["methods"].get("goma").is_none());

    for (text, key) in [
        ("particels = 5\n", "particels"),
        ("runs = \"three\"\n", "runs"),
        ("dawdle = 2\n", "dawdle"),
        ("knowledge = \"psychic\"\n", "knowledge"),
        ("methods = 3\n", "methods"),
    ] {
        let bad = d.join("bad.toml");
        std::fs::write(&bad, text).unwrap();
        let lines = refused(&goma().args(["eval", "--config"]).arg(&bad).output().unwrap());
        assert_eq!(lines.len(), 1, "{text}: {lines:?}");
        assert!(lines[0].contains("bad.toml") && lines[0].contains(key), "{text}: {lines:?}");
    }
    let bad = d.join("grid.toml");
    std::fs::write(&bad, "particles = 5\n").unwrap();
    let lines = refused(&goma().args(["grid", "--config"]).arg(&bad).output().unwrap());
    assert!(lines.len() == 1 && lines[0].contains("particles"), "{lines:?}");
}

#[test]
fn flags_of_another_domain_are_refused_and_accepted_without_a_domain() {
    for (args, flag) in [
        (&["eval", "overcooked", "--knowledge", "complementary"][..], "--knowledge"),
        (&["overcooked", "run", "--known-goal"][..], "--known-goal"),
        (&["overcooked", "run", "--human-knows", "0.9"][..], "--human-knows"),
        (&["eval", "household", "--dawdle", "0.2"][..], "--dawdle"),
        (&["household", "run", "--planner", "prior"][..], "--planner"),
    ] {
        let lines = refused(&goma().args(args).output().unwrap());
        assert_eq!(lines.len(), 1, "{args:?}: {lines:?}");
        assert!(lines[0].contains(flag) && lines[0].contains("only"), "{args:?}: {lines:?}");
    }
    let d = temp("both");
    std::fs::write(d.join("a.txt"), LEVEL).unwrap();
    let st = goma()
        .args(["eval", "--methods", "no-comm", "--runs", "1", "--dawdle", "0.2", "--known-goal", "--levels"])
        .arg(d.join("a.txt"))
        .arg("--episodes")
        .arg(tiny())
        .arg("--out")
        .arg(d.join("out"))
        .output()
        .unwrap();
    ok(&st);
    let s = summary(&d.join("out"));
    assert_eq!((s["settings"]["dawdle"].as_f64(), s["settings"]["known_goal"].as_bool()), (Some(0.2), Some(true)));
}

#[test]
fn eval_help_shows_every_default_as_the_library_defines_it() {
    let st = goma().args(["eval", "--help"]).output().unwrap();
    ok(&st);
    let help = String::from_utf8(st.stdout).unwrap();
    // Each flag's block: from its `--name` line to the next flag's.
    let mut blocks: Vec<String> = Vec::new();
    for line in help.lines() {
        if line.trim_start().starts_with("--") {
            blocks.push(String::new());
        }
        if let Some(b) = blocks.last_mut() {
            b.push_str(line.trim());
            b.push(' ');
        }
    }
    for (name, value) in goma_envs::experiment::settings::Settings::defaults() {
        let flag = format!("--{}", name.replace('_', "-"));
        let block = blocks.iter().find(|b| b.starts_with(&format!("{flag} ")) || b.starts_with(&format!("{flag} <")));
        let block = block.unwrap_or_else(|| panic!("no {flag} in eval --help:\n{help}"));
        assert!(block.contains(&format!("(default: {value})")), "{flag} does not show its default {value}: {block}");
    }
}

#[test]
fn a_single_that_failed_every_run_gives_a_warning_and_no_speedup() {
    let d = temp("doorless");
    std::fs::write(d.join("full-divider_tomato.txt"), DOORLESS).unwrap();
    let st = goma()
        .args(["eval", "overcooked", "--methods", "no-comm", "--runs", "2", "--levels"])
        .arg(d.join("full-divider_tomato.txt"))
        .arg("--out")
        .arg(d.join("out"))
        .output()
        .unwrap();
    ok(&st);
    let err = String::from_utf8_lossy(&st.stderr);
    let warnings: Vec<&str> = err.lines().filter(|l| l.starts_with("warning")).collect();
    assert_eq!(warnings.len(), 1, "{err}");
    assert!(warnings[0].contains("overcooked") && warnings[0].contains("full-divider_tomato"), "{err}");
    let table = String::from_utf8_lossy(&st.stdout);
    let row = table.lines().find(|l| l.starts_with("no-comm")).unwrap();
    assert!(row.split_whitespace().any(|c| c == "-"), "{row}");
    let s = summary(&d.join("out"));
    let nc = &s["domains"]["overcooked"]["methods"]["no-comm"];
    assert!(nc["speedup_mean"].is_null() && nc["speedup_ci95"].is_null(), "{nc}");
    assert_eq!(nc["success_rate"], 1.0);
    let st = goma().args(["plot"]).arg(d.join("out")).output().unwrap();
    ok(&st);

    // Where single succeeds there is no warning and a number.
    std::fs::write(d.join("a.txt"), LEVEL).unwrap();
    let st = goma()
        .args(["eval", "overcooked", "--methods", "no-comm", "--runs", "1", "--levels"])
        .arg(d.join("a.txt"))
        .output()
        .unwrap();
    ok(&st);
    assert!(!String::from_utf8_lossy(&st.stderr).contains("warning"));
}

#[test]
fn a_built_in_household_scenario_is_named_by_index_or_by_the_name_python_uses() {
    let record = |scenario: &str| {
        let out = goma().args(["household", "run", "--method", "no-comm", "--scenario", scenario]).output().unwrap();
        ok(&out);
        String::from_utf8(out.stdout).unwrap().lines().last().unwrap().to_string()
    };
    assert_eq!(record("6"), record("builtin06_put_fridge_apt1"));
    let bad = refused(&goma().args(["household", "run", "--scenario", "builtin99_nothing"]).output().unwrap());
    assert_eq!(bad.len(), 1, "{bad:?}");
    assert!(bad[0].contains("no built-in scenario `builtin99_nothing`") && bad[0].contains("0-24"), "{bad:?}");
    let far = refused(&goma().args(["render", "--scenario", "25", "--out", "x.png"]).output().unwrap());
    assert!(far[0].contains("25 is out of range (0-24)"), "{far:?}");
}
