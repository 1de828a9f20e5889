//! Results that survive faults: `episodes.jsonl` written as episodes finish, `--resume` after
//! kill -9 giving the bytes of an uninterrupted run, SIGINT/SIGTERM stopping cleanly, a locked
//! output folder, `--out` checked before any episode, a closed stdout.

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

mod common;

use common::{goma, temp};

/// A household batch of a few seconds: long enough to be stopped in the middle.
const BATCH: [&str; 8] = ["eval", "household", "--runs", "1", "--methods", "single,no-comm,goma", "--jobs", "2"];

fn batch(out: &Path, extra: &[&str]) -> Command {
    let mut c = goma();
    c.args(BATCH).arg("--out").arg(out).args(extra).stdout(Stdio::null()).stderr(Stdio::piped());
    c
}

fn run_to_end(out: &Path, extra: &[&str]) -> String {
    let done = batch(out, extra).output().unwrap();
    let err = String::from_utf8_lossy(&done.stderr).to_string();
    assert!(done.status.success(), "{err}");
    err
}

/// Wait for `child` at most `limit`; kill it (and fail) if it is still running then.
fn wait_at_most(child: &mut Child, limit: Duration) -> (std::process::ExitStatus, Duration) {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return (status, start.elapsed());
        }
        if start.elapsed() > limit {
            child.kill().unwrap();
            panic!("still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Send SIG`name` to `child` (through the shell's own `kill`, there on every machine).
fn signal(child: &Child, name: &str) {
    let line = format!("kill -{name} {}", child.id());
    assert!(Command::new("sh").args(["-c", &line]).status().unwrap().success());
}

fn summary(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// Every line of the journal is a whole record.
fn journal_lines(dir: &Path) -> usize {
    let text = std::fs::read_to_string(dir.join("episodes.jsonl")).unwrap();
    assert!(text.is_empty() || text.ends_with('\n'));
    for line in text.lines() {
        let r: Value = serde_json::from_str(line).unwrap_or_else(|e| panic!("{e}: {line}"));
        assert!(r["steps"].is_u64() && r["method"].is_string(), "{line}");
    }
    text.lines().count()
}

/// Moments in (0.1 s, 2.6 s) from a fixed-seed generator: the same every run of the test.
fn moments(n: usize) -> Vec<Duration> {
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    (0..n)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            Duration::from_millis(100 + x % 2500)
        })
        .collect()
}

#[test]
fn kill_9_at_five_moments_then_resume_gives_the_bytes_of_an_uninterrupted_run() {
    let d = temp("kill9");
    run_to_end(&d.join("whole"), &[]);
    let whole = std::fs::read(d.join("whole/episodes.jsonl")).unwrap();
    assert_eq!(summary(&d.join("whole"))["complete"], true);
    for (i, at) in moments(5).into_iter().enumerate() {
        let out = d.join(format!("killed{i}"));
        let mut child = batch(&out, &[]).spawn().unwrap();
        std::thread::sleep(at);
        child.kill().unwrap();
        child.wait().unwrap();
        let kept = journal_lines(&out);
        let err = run_to_end(&out, &["--resume"]);
        assert_eq!(std::fs::read(out.join("episodes.jsonl")).unwrap(), whole, "killed at {at:?} after {kept} episodes");
        let (s, w) = (summary(&out), summary(&d.join("whole")));
        assert_eq!(s, w, "killed at {at:?}");
        if kept > 0 {
            assert!(err.contains("resuming"), "{err}");
        }
    }
}

#[test]
fn a_signal_stops_after_the_episodes_in_flight_with_every_file_valid() {
    let d = temp("sigint");
    for (name, code) in [("INT", 130), ("TERM", 143)] {
        let out = d.join(name);
        let mut child = batch(&out, &[]).spawn().unwrap();
        std::thread::sleep(Duration::from_millis(700));
        signal(&child, name);
        let (status, took) = wait_at_most(&mut child, Duration::from_secs(20));
        let mut err = String::new();
        std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
        assert_eq!(status.code(), Some(code), "SIG{name} after {took:?}: {err}");
        assert!(err.contains("interrupted") && err.contains("--resume"), "{err}");
        assert!(journal_lines(&out) > 0);
        assert_eq!(summary(&out)["complete"], false);
        run_to_end(&out, &["--resume"]);
        assert_eq!(summary(&out)["complete"], true);
    }
}

#[test]
fn a_second_run_into_a_folder_in_use_refuses_and_a_resume_must_match() {
    let d = temp("lock");
    let mut first = batch(&d, &[]).spawn().unwrap();
    std::thread::sleep(Duration::from_millis(300));
    let second = batch(&d, &["--force"]).output().unwrap();
    let err = String::from_utf8_lossy(&second.stderr);
    assert_eq!(second.status.code(), Some(2), "{err}");
    assert!(err.contains("another goma run is writing into this folder"), "{err}");
    assert!(wait_at_most(&mut first, Duration::from_secs(120)).0.success());
    let other = goma().args(BATCH).args(["--seed", "3", "--resume", "--out"]).arg(&d).output().unwrap();
    let err = String::from_utf8_lossy(&other.stderr);
    assert_eq!(other.status.code(), Some(2), "{err}");
    assert!(err.contains("was started with another seed"), "{err}");
    // Resuming a folder with no run yet just starts one (a scheduler may always say --resume).
    let fresh =
        goma().args(["eval", "overcooked", "--runs", "1", "--resume", "--out"]).arg(d.join("new")).output().unwrap();
    assert!(fresh.status.success(), "{}", String::from_utf8_lossy(&fresh.stderr));
    assert_eq!(summary(&d.join("new"))["complete"], true);
}

#[test]
fn out_is_checked_before_any_episode_and_a_closed_stdout_is_no_error() {
    let d = temp("outfile");
    let file = d.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let st = goma().args(["eval", "overcooked", "--out"]).arg(&file).output().unwrap();
    let err = String::from_utf8_lossy(&st.stderr);
    assert_eq!(st.status.code(), Some(2), "{err}");
    assert!(err.contains("not a folder") && !err.contains("episodes in"), "{err}");
    for args in [&["household", "run", "--scenario", "3"][..], &["eval", "overcooked", "--runs", "1"]] {
        let mut child = goma().args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
        drop(child.stdout.take());
        let done = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&done.stderr);
        assert!(done.status.success(), "{args:?}: {err}");
        assert!(!err.contains("error") && !err.contains("panicked"), "{args:?}: {err}");
    }
}
