//! Malformed episode files give one-line errors that name the file and the field.

mod common;

use goma_envs::household::load_episode;
use serde_json::Value;

fn tiny() -> Value {
    serde_json::from_str(&std::fs::read_to_string(common::tiny_episode_path()).unwrap()).unwrap()
}

fn error_for(tag: &str, text: &str) -> String {
    let dir = common::temp_dir(tag);
    let path = dir.join(format!("{tag}.json"));
    std::fs::write(&path, text).unwrap();
    let err = load_episode(&path).expect_err("must be rejected").to_string();
    assert!(err.contains(&format!("{tag}.json")), "error does not name the file: {err}");
    assert!(!err.contains('\n'), "error is not one line: {err}");
    err
}

fn mutate(tag: &str, f: impl FnOnce(&mut Value)) -> String {
    let mut v = tiny();
    f(&mut v);
    error_for(tag, &v.to_string())
}

#[test]
fn the_tiny_episode_itself_loads() {
    let ep = load_episode(&common::tiny_episode_path()).unwrap();
    assert_eq!(ep.goal.len(), 2);
    assert!(ep.graph.node(35).is_none(), "floor nodes are dropped");
}

#[test]
fn syntax_error() {
    let e = error_for("syntax", "{\"task_id\": 1,");
    assert!(e.contains("field"), "{e}");
}

#[test]
fn wrong_type_names_the_path() {
    let e = mutate("wrongtype", |v| v["init_graph"]["nodes"][3]["id"] = Value::String("x".into()));
    assert!(e.contains("init_graph.nodes[3].id"), "{e}");
}

#[test]
fn missing_field() {
    let e = mutate("missing", |v| {
        v.as_object_mut().unwrap().remove("task_goal");
    });
    assert!(e.contains("task_goal"), "{e}");
}

#[test]
fn dangling_edge() {
    let e = mutate("dangling", |v| v["init_graph"]["edges"][0]["to_id"] = 9999.into());
    assert!(e.contains("init_graph.edges[0].to_id") && e.contains("9999"), "{e}");
}

#[test]
fn unknown_relation() {
    let e = mutate("relation", |v| v["init_graph"]["edges"][1]["relation_type"] = "NEAR".into());
    assert!(e.contains("init_graph.edges[1].relation_type") && e.contains("NEAR"), "{e}");
}

#[test]
fn duplicate_node_id() {
    let e = mutate("dup", |v| v["init_graph"]["nodes"][4]["id"] = 20.into());
    assert!(e.contains("duplicate node id 20"), "{e}");
}

#[test]
fn goal_with_unknown_target() {
    let e = mutate("target", |v| v["task_goal"]["0"] = serde_json::json!({"on_plate_777": 1}));
    assert!(e.contains("task_goal.0.on_plate_777") && e.contains("unknown target id 777"), "{e}");
}

#[test]
fn goal_that_cannot_be_satisfied() {
    let e = mutate("toomany", |v| v["task_goal"]["0"] = serde_json::json!({"on_plate_20": 5}));
    assert!(e.contains("task_goal.0.on_plate_20") && e.contains("cannot be satisfied"), "{e}");
    let e = mutate("notsurface", |v| v["task_goal"]["0"] = serde_json::json!({"inside_plate_20": 1}));
    assert!(e.contains("CONTAINERS"), "{e}");
}

#[test]
fn malformed_predicate_key() {
    let e = mutate("key", |v| v["task_goal"]["0"] = serde_json::json!({"under_plate_20": 1}));
    assert!(e.contains("task_goal.0.under_plate_20") && e.contains("neither"), "{e}");
}

#[test]
fn unknown_start_room() {
    let e = mutate("room", |v| v["init_rooms"][1] = "garage".into());
    assert!(e.contains("init_rooms[1]") && e.contains("garage"), "{e}");
}

#[test]
fn corrupt_gzip() {
    let dir = common::temp_dir("gz");
    let path = dir.join("broken.json.gz");
    std::fs::write(&path, b"not gzip at all").unwrap();
    let e = load_episode(&path).unwrap_err().to_string();
    assert!(e.contains("broken.json.gz"), "{e}");
}

#[test]
fn empty_folder() {
    let dir = common::temp_dir("empty");
    let e = goma_envs::household::load_episodes(&dir).unwrap_err().to_string();
    assert!(e.contains("no episode files"), "{e}");
}

/// The tiny episode with its graph edited by `f(nodes, edges)`, and the error for it.
fn graph_mutation(tag: &str, goal: Value, f: impl FnOnce(&mut Vec<Value>, &mut Vec<Value>)) -> String {
    mutate(tag, |v| {
        v["task_goal"]["0"] = goal;
        let g = v["init_graph"].as_object_mut().unwrap();
        let mut nodes = g["nodes"].as_array().unwrap().clone();
        let mut edges = g["edges"].as_array().unwrap().clone();
        f(&mut nodes, &mut edges);
        g.insert("nodes".into(), Value::Array(nodes));
        g.insert("edges".into(), Value::Array(edges));
    })
}

fn node_mut(nodes: &mut [Value], id: u64) -> &mut Value {
    nodes.iter_mut().find(|n| n["id"] == id).unwrap()
}

#[test]
fn goals_that_could_never_be_met_are_refused_at_load() {
    // The only fork lies in a cabinet (22) that is closed and cannot be opened.
    let e = graph_mutation("sealed", serde_json::json!({"on_cutleryfork_20": 1}), |nodes, _| {
        node_mut(nodes, 22)["properties"] = serde_json::json!(["CONTAINERS", "SURFACES"]);
    });
    assert!(e.contains("task_goal.0.on_cutleryfork_20") && e.contains("closed and cannot be opened"), "{e}");
    // The fork lies nowhere: no INSIDE edges from it.
    let e = graph_mutation("nowhere", serde_json::json!({"on_cutleryfork_20": 1}), |_, edges| {
        edges.retain(|x| x["from_id"] != 32);
    });
    assert!(e.contains("is in no room"), "{e}");
    // The fork's cabinet is inside the fridge, which is inside the cabinet.
    let e = graph_mutation("loop", serde_json::json!({"on_cutleryfork_20": 1}), |_, edges| {
        edges.push(serde_json::json!({"from_id": 22, "relation_type": "INSIDE", "to_id": 21}));
        edges.push(serde_json::json!({"from_id": 21, "relation_type": "INSIDE", "to_id": 22}));
    });
    assert!(e.contains("loop of INSIDE edges"), "{e}");
    // Two plates on a plate: the target plate cannot be on itself.
    let e = graph_mutation("onitself", serde_json::json!({"on_plate_30": 2}), |_, _| {});
    assert!(e.contains("needs 2 grabbable plate") && e.contains("has 1"), "{e}");
    // A sealed target for INSIDE.
    let e = graph_mutation("sealedtarget", serde_json::json!({"inside_apple_24": 1}), |nodes, _| {
        node_mut(nodes, 24)["properties"] = serde_json::json!(["CONTAINERS"]);
    });
    assert!(e.contains("closed and cannot be opened"), "{e}");
}
