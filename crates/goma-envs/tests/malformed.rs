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
