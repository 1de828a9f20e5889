//! Flags and files past the limits: refused at once with exit code 2 and one line naming the
//! flag or the file (before any episode runs or any thread starts).

mod common;

use std::process::Output;

use common::{goma, temp, tiny};

/// The first line of stderr, asserting exit code 2.
fn refused(out: &Output) -> String {
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "stdout {} stderr {err}", String::from_utf8_lossy(&out.stdout));
    err.lines().next().unwrap_or_default().to_string()
}

#[test]
fn huge_and_negative_counts_are_refused_naming_the_flag() {
    for (args, flag) in [
        (&["eval", "household", "--jobs", "1000000000"][..], "'--jobs <JOBS>'"),
        (&["eval", "household", "--jobs", "0"][..], "'--jobs <JOBS>'"),
        (&["eval", "overcooked", "--particles", "1000000000"][..], "'--particles <PARTICLES>'"),
        (&["eval", "overcooked", "--runs", "1000000000"][..], "'--runs <RUNS>'"),
        (&["eval", "overcooked", "--runs", "0"][..], "'--runs <RUNS>'"),
        (&["eval", "overcooked", "--seeds", "-1"][..], "'--seeds <SEEDS>'"),
        (&["eval", "overcooked", "--seeds", "99999999999999999999999999999999999999999999"][..], "'--seeds <SEEDS>'"),
        (&["eval", "overcooked", "--seed", "-1"][..], "'--seed <SEED>'"),
        (&["grid", "--runs", "1000000000"][..], "'--runs <RUNS>'"),
        (&["overcooked", "run", "--run", "100000"][..], "'--run <RUN>'"),
        (&["overcooked", "run", "--seed", "18446744073709551616"][..], "'--seed <SEED>'"),
        (&["bench", "household", "--threads", "1000000"][..], "'--threads <THREADS>'"),
        (&["bench", "household", "--particles", "10,1000000"][..], "'--particles <PARTICLES>'"),
    ] {
        let out = goma().args(args).output().unwrap();
        let line = refused(&out);
        assert!(line.starts_with("error: invalid value") && line.contains(flag), "{args:?}: {line}");
        assert!(line.contains("must be a whole number from"), "{args:?}: {line}");
    }
    let line = refused(&goma().args(["eval", "overcooked", "--jobs", "lots"]).output().unwrap());
    assert!(line.contains("'--jobs <JOBS>'") && line.contains("`lots` is not a whole number"), "{line}");
    let line = refused(&goma().args(["eval", "overcooked", "--runs", "2", "--seeds", "3"]).output().unwrap());
    assert!(line.contains("--seeds") && line.contains("--runs"), "{line}");
}

#[test]
fn seeds_is_the_same_flag_as_runs() {
    let level = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../goma-envs/data/overcooked/burger.txt");
    let d = temp("seeds-flag").join("out");
    let args = ["eval", "overcooked", "--methods", "single", "--levels"];
    let out = goma().args(args).arg(&level).args(["--seeds", "2", "--jobs", "1", "--out"]).arg(&d).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let lines = std::fs::read_to_string(d.join("episodes.jsonl")).unwrap();
    assert_eq!(lines.lines().count(), 2, "two seeds of one method on one level: {lines}");
}

#[test]
fn config_files_are_held_to_the_same_bounds() {
    let d = temp("config-bounds");
    let cfg = d.join("big.toml");
    std::fs::write(&cfg, "jobs = 1000000000\n").unwrap();
    let line = refused(&goma().args(["eval", "overcooked", "--config"]).arg(&cfg).output().unwrap());
    assert!(line.contains("big.toml: `jobs`: jobs must be a whole number from 1 to"), "{line}");
    let line = refused(&goma().args(["eval", "overcooked", "--config", "/dev/zero"]).output().unwrap());
    assert_eq!(line, "error: /dev/zero: not a regular file (a device); a config file must be one");
    std::fs::write(&cfg, "particles = 1000000\n").unwrap();
    let line = refused(&goma().args(["eval", "overcooked", "--config"]).arg(&cfg).output().unwrap());
    assert!(line.contains("big.toml: `particles`: particles must be at most 10000"), "{line}");
}

#[test]
fn scenario_files_that_are_not_regular_or_too_large_are_refused_naming_them() {
    let d = temp("bad-files");
    let pipe = d.join("pipe.txt");
    assert!(std::process::Command::new("mkfifo").arg(&pipe).status().unwrap().success());
    let line = refused(&goma().args(["eval", "overcooked", "--levels"]).arg(&pipe).output().unwrap());
    assert!(line.contains("pipe.txt: not a regular file (a FIFO)"), "{line}");
    let line = refused(&goma().args(["overcooked", "run", "--level", "/dev/zero"]).output().unwrap());
    assert_eq!(line, "error: /dev/zero: not a regular file (a device); a level file must be one");
    let line = refused(&goma().args(["household", "run", "--episode"]).arg(&pipe).output().unwrap());
    assert!(line.contains("pipe.txt: not a regular file (a FIFO); an episode file must be one"), "{line}");
    let trailing = d.join("trailing.json");
    std::fs::write(&trailing, std::fs::read_to_string(tiny()).unwrap() + "}").unwrap();
    let line = refused(&goma().args(["household", "run", "--episode"]).arg(&trailing).output().unwrap());
    assert!(line.contains("trailing.json: field `(end)`: more after the JSON document"), "{line}");
    let huge = d.join("huge.json");
    std::fs::File::create(&huge).unwrap().set_len(1 << 30).unwrap();
    let line = refused(&goma().args(["eval", "household", "--episodes"]).arg(&huge).output().unwrap());
    assert!(line.contains("huge.json: is more than 64 MiB, the limit for an episode file"), "{line}");
}
