//! Agents that share a room coordinate instead of livelocking: on every level shape of
//! gym-cooking — full dividers (two rooms joined by pass-through counters), partial dividers
//! (one room with a gap in the divider), open dividers (one room) — and on levels of our own
//! with both agents in one small room, every team method delivers in every episode, in no
//! more steps than the human alone (`single`) wherever it delivers. The shared-room levels in
//! `tests/data/shared_rooms` are ours, in gym-cooking's format; its full-divider levels are read
//! from `../shared` when present.

mod common;

use std::path::PathBuf;

use goma_envs::experiment::eval::Control;
use goma_envs::overcooked::agents::KitchenConfig;
use goma_envs::overcooked::{evaluate, Kitchen, Level};

const TEAM: [&str; 6] = ["no-comm", "heur-comm", "goma", "goma-value", "oracle", "stage-oracle"];
const RUNS: u32 = 5;

fn shared_room_levels() -> Vec<Level> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/shared_rooms");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir).unwrap().flatten().map(|e| e.path()).collect();
    files.sort();
    files.iter().map(|f| Level::load(f).unwrap_or_else(|e| panic!("{e}"))).collect()
}

/// Each team method's episodes on `levels`: all delivered, none slower than `single`'s
/// episode of the same level and run when that one delivered.
fn assert_teams_deliver(levels: &[Level]) {
    let methods: Vec<String> = std::iter::once("single").chain(TEAM).map(String::from).collect();
    let batch = evaluate(levels, &methods, RUNS, 0, &KitchenConfig::default(), &Control::NONE).unwrap();
    let single = |scenario: &str, run: u32| {
        batch.records.iter().find(|r| r.method == "single" && r.scenario == scenario && r.run == run).unwrap()
    };
    let mut slower = Vec::new();
    for r in batch.records.iter().filter(|r| r.method != "single") {
        assert!(r.success, "{} {} run {}: not delivered in {} steps", r.scenario, r.method, r.run, r.steps);
        let alone = single(&r.scenario, r.run);
        if alone.success && r.steps > alone.steps {
            slower
                .push(format!("{} {} run {}: {} steps, single {}", r.scenario, r.method, r.run, r.steps, alone.steps));
        }
    }
    assert!(slower.is_empty(), "slower than the human alone:\n{}", slower.join("\n"));
}

#[test]
fn the_shared_room_levels_put_both_agents_in_one_room() {
    for level in shared_room_levels() {
        let k = Kitchen::new(&level, 2).unwrap();
        assert_eq!(k.room_of_agent(0), k.room_of_agent(1), "{}", level.name());
    }
}

#[test]
fn every_team_method_delivers_where_agents_share_a_room_and_is_no_slower_than_single() {
    assert_teams_deliver(&shared_room_levels());
}

#[test]
fn every_team_method_delivers_on_gym_cookings_full_dividers() {
    let Some(dir) = common::overcooked_levels_dir() else { return };
    let levels: Vec<Level> = ["full-divider_salad.txt", "full-divider_tl.txt", "full-divider_tomato.txt"]
        .iter()
        .map(|f| Level::load(dir.join(f)).unwrap())
        .collect();
    assert_teams_deliver(&levels);
}

#[test]
fn a_failed_episode_says_why_in_its_record_and_a_delivered_one_writes_no_failure() {
    // Two rooms joined by pass-through counters: the board and the window on the left, the
    // tomato and the plate on the right; alone (no door) the human cannot deliver.
    let level = Level::parse("-----t-\n/  -  -\n*  -  p\n-------\n\nSimpleTomato\n\n1 1\n5 1\n", "divided").unwrap();
    let methods = vec!["single".to_string(), "no-comm".to_string()];
    let batch = evaluate(&[level], &methods, 1, 0, &KitchenConfig::default(), &Control::NONE).unwrap();
    let (alone, team) = (&batch.records[0], &batch.records[1]);
    assert_eq!((alone.method.as_str(), alone.success), ("single", false));
    assert_eq!(alone.failure.as_deref(), Some("step limit 100 reached with 0 of 1 dishes delivered"));
    assert!(serde_json::to_string(alone).unwrap().contains(r#""failure":"step limit 100"#));
    assert!(team.success && team.failure.is_none());
    assert!(!serde_json::to_string(team).unwrap().contains("failure"));
}
