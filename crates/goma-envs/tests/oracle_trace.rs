//! Golden test: replay the reference executor's trace on GOMA episode 0 and match every record.

mod common;

use goma_envs::household::load_episode;
use goma_envs::household::script::{parse_script, run_script};
use serde_json::Value;

#[test]
fn replays_the_reference_executor_trace() {
    let Some(dir) = common::virtualhome_dir() else {
        return;
    };
    let oracle: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("oracle_trace_goma_ep00.json")).unwrap()).unwrap();
    let trace = oracle["trace"].as_array().unwrap();
    let episode = load_episode(&dir.join("episodes/goma_train__ep00_task5_setup_table_env0.json.gz")).unwrap();
    let script = trace.iter().map(|r| r["action"].as_str().unwrap()).collect::<Vec<_>>().join("\n");
    let lines = parse_script(&script, std::path::Path::new("oracle")).unwrap();
    let mut graph = episode.graph.clone();
    let records = run_script(&mut graph, &lines);
    assert_eq!(records.len(), trace.len());
    let mut failures = 0;
    for (i, (mine, want)) in records.iter().zip(trace).enumerate() {
        let mine = serde_json::to_value(mine).unwrap();
        for key in ["action", "success", "error", "char1_out_edges"] {
            if mine[key] != want[key] {
                eprintln!("record {i} ({}): {key}: want {} got {}", want["action"], want[key], mine[key]);
                failures += 1;
            }
        }
        for key in ["obj_out_edges", "states"] {
            for (id, v) in want[key].as_object().unwrap() {
                if &mine[key][id] != v {
                    eprintln!("record {i} ({}): {key}[{id}]: want {v} got {}", want["action"], mine[key][id]);
                    failures += 1;
                }
            }
        }
        // Nodes the oracle lists no states for have none.
        for (id, v) in mine["states"].as_object().unwrap() {
            if want["states"].get(id).is_none() {
                assert_eq!(v, &Value::Array(vec![]), "record {i}: node {id} has states the oracle does not list");
            }
        }
    }
    assert_eq!(failures, 0, "{failures} fields differ from the reference executor");
    // The trace exercises both failure kinds and both put verbs.
    assert!(trace.iter().any(|r| r["error"].as_str().unwrap().contains("inside other closed thing")));
    assert!(trace.iter().any(|r| r["error"].as_str().unwrap().contains("is not close to")));
}
