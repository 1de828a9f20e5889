//! Household episodes end to end: the simulated human alone and with the no-comm assistant.

mod common;

use goma_envs::experiment::eval::{speedups, summarize};
use goma_envs::experiment::stats::ci95;
use goma_envs::household::agents::HouseholdConfig;
use goma_envs::household::{builtin_episodes, load_episode, run_episode, HouseholdMethod};

#[test]
fn builtin_scenarios_cover_four_goal_types_in_five_apartments() {
    let eps = builtin_episodes().unwrap();
    assert_eq!(eps.len(), 25);
    for t in ["setup_table", "put_fridge", "prepare_food", "put_dishwasher"] {
        let apts: std::collections::BTreeSet<i64> = eps.iter().filter(|e| e.task_name == t).map(|e| e.env_id).collect();
        assert_eq!(apts.len(), 5, "{t} is not in all five apartments");
    }
}

#[test]
fn tiny_episode_is_solved_by_both_methods() {
    let ep = load_episode(&common::tiny_episode_path()).unwrap();
    for m in HouseholdMethod::ALL {
        let (rec, log) = run_episode(&ep, 0, m, 0, 7, &HouseholdConfig::default());
        assert!(rec.success, "{m}: {log:?}");
        assert!(rec.steps <= 20, "{m} took {} steps", rec.steps);
        assert_eq!(log.len() as u32, rec.steps);
    }
}

#[test]
fn a_failed_episode_says_how_far_it_got_and_a_solved_one_writes_no_failure() {
    let ep = load_episode(&common::tiny_episode_path()).unwrap();
    let needed: u32 = ep.goal.iter().map(|p| p.count).sum();
    // A planner with no expansions finds no plan: the human never starts.
    let stuck = HouseholdConfig { max_expansions: 0, ..HouseholdConfig::default() };
    let (rec, _) = run_episode(&ep, 0, HouseholdMethod::Single, 0, 7, &stuck);
    assert!(!rec.success);
    let expected = format!("step limit {} reached with 0 of {needed} goal objects in place", rec.steps);
    assert_eq!(rec.failure.as_deref(), Some(expected.as_str()));
    let (rec, _) = run_episode(&ep, 0, HouseholdMethod::Single, 0, 7, &HouseholdConfig::default());
    assert!(rec.success && rec.failure.is_none());
    assert!(!serde_json::to_string(&rec).unwrap().contains("failure"));
}

#[test]
fn same_seed_same_episode() {
    let eps = builtin_episodes().unwrap();
    let cfg = HouseholdConfig::default();
    let a = run_episode(&eps[4], 4, HouseholdMethod::NoComm, 1, 3, &cfg).0;
    let b = run_episode(&eps[4], 4, HouseholdMethod::NoComm, 1, 3, &cfg).0;
    assert_eq!(a, b);
    let single = run_episode(&eps[4], 4, HouseholdMethod::Single, 1, 3, &cfg).0;
    assert_eq!(a.seed, single.seed, "methods are paired on the same seed");
}

#[test]
fn no_comm_is_faster_than_single_on_builtin_scenarios() {
    let eps = builtin_episodes().unwrap();
    let cfg = HouseholdConfig::default();
    let mut records = Vec::new();
    for (i, ep) in eps.iter().enumerate() {
        for m in HouseholdMethod::ALL {
            for run in 0..2 {
                records.push(run_episode(ep, i, m, run, 11, &cfg).0);
            }
        }
    }
    let names = vec!["single".to_string(), "no-comm".to_string()];
    let s = summarize(&records, &names);
    for n in &names {
        assert!(s[n].success_rate >= 0.95, "{n}: success {}", s[n].success_rate);
    }
    let (lo, _) = ci95(&speedups(&records, "no-comm"));
    assert!(lo > 0.0, "speedup CI lower bound {lo}");
    assert!(s["no-comm"].steps_mean < s["single"].steps_mean);
}

#[test]
fn oracle_tells_only_hidden_objects_and_beats_silence() {
    let eps = builtin_episodes().unwrap();
    let cfg = HouseholdConfig::default();
    let (mut silent, mut oracle, mut told) = (0, 0, 0);
    for ep in eps.iter().take(10) {
        silent += run_episode(ep, 0, HouseholdMethod::NoComm, 0, 5, &cfg).0.steps;
        let (rec, log) = run_episode(ep, 0, HouseholdMethod::Oracle, 0, 5, &cfg);
        assert!(rec.success, "{}", ep.name);
        oracle += rec.steps;
        for m in log.iter().flat_map(|s| &s.messages).filter(|m| m.from == "assistant") {
            assert!(m.message.starts_with("share_info inside_"), "{m:?} is not a hidden location");
            told += 1;
        }
    }
    assert!(told > 0, "the oracle never spoke");
    assert!(oracle < silent, "knowing what the human lacks must help: {oracle} vs {silent} steps");
}

#[test]
fn an_openable_that_is_neither_open_nor_closed_is_searched_without_opening() {
    // Real VirtualHome graphs have such nodes (a coffee maker with CAN_OPEN whose only state is
    // OFF): the executor will not open it, and its contents are in view. Agents that took it for
    // closed tried to open it forever.
    let mut ep = load_episode(&common::tiny_episode_path()).unwrap();
    let cabinet = ep.graph.node_mut(24).unwrap();
    cabinet.states.clear();
    cabinet.states.insert("OFF".to_string());
    for m in [HouseholdMethod::Single, HouseholdMethod::NoComm] {
        let (rec, log) = run_episode(&ep, 0, m, 0, 3, &HouseholdConfig::default());
        assert!(rec.success, "{m}: not done after {} steps", rec.steps);
        let failed_opens = log
            .iter()
            .map(|s| &s.human)
            .filter(|h| h.action.as_ref().is_some_and(|a| a.starts_with("[open]")) && h.error.is_some());
        assert_eq!(failed_opens.count(), 0, "{m}: the human tried to open what cannot be opened");
    }
}

#[test]
fn a_graph_far_larger_than_real_apartments_is_warned_about_before_goma_runs_on_it() {
    // The tiny episode with 6,000 extra nodes (copies of an object, in its room).
    let mut doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(common::tiny_episode_path()).unwrap()).unwrap();
    let graph = &mut doc["init_graph"];
    let room = graph["nodes"].as_array().unwrap().iter().find(|n| n["category"] == "Rooms").unwrap()["id"].clone();
    let object = graph["nodes"].as_array().unwrap().iter().find(|n| n["category"] == "Props").unwrap().clone();
    for k in 0..6000 {
        let mut copy = object.clone();
        copy["id"] = serde_json::json!(100_000 + k);
        graph["nodes"].as_array_mut().unwrap().push(copy);
        let edge = serde_json::json!({"from_id": 100_000 + k, "to_id": room, "relation_type": "INSIDE"});
        graph["edges"].as_array_mut().unwrap().push(edge);
    }
    let dir = common::temp_dir("large-graph");
    let path = dir.join("large.json");
    std::fs::write(&path, doc.to_string()).unwrap();
    let scenarios = goma_envs::domain::find("household").unwrap().scenarios(Some(&path), None).unwrap();
    let warnings = scenarios.warnings(&["goma".to_string()]);
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].contains("nodes, over ten times the largest real WAH apartment"), "{}", warnings[0]);
    assert!(scenarios.warnings(&["single".to_string(), "no-comm".to_string()]).is_empty());
    let real = goma_envs::domain::find("household").unwrap().scenarios(None, None).unwrap();
    assert!(real.warnings(&["goma".to_string()]).is_empty(), "the built-in apartments are ordinary");
}
