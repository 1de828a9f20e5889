//! Apartments with more closed containers than a `u32` has bits: the planner's set of opened
//! containers must hold any count (the tests run with overflow checks on).

mod common;

use goma_envs::household::agents::HouseholdConfig;
use goma_envs::household::{load_episode, run_episode, HouseholdMethod};
use serde_json::{json, Value};

fn node(id: u32, class: &str, properties: &[&str], states: &[&str]) -> Value {
    json!({
        "id": id, "category": "Props", "class_name": class, "prefab_name": format!("TEST_{class}"),
        "obj_transform": {"position": [0, 0, 0], "rotation": [0, 0, 0, 1], "scale": [1, 1, 1]},
        "bounding_box": {"center": [0, 0, 0], "size": [1, 1, 1]},
        "properties": properties, "states": states,
    })
}

/// The tiny kitchen with its goal objects replaced by one fork and one plate wanted on the
/// table, `per_class` forks and `per_class` plates, each alone in a closed cabinet of its own.
/// Whichever task the planner looks at second, its objects' cabinets come after the first
/// task's `per_class`: with 32 or more a class, the object fetched sits beyond the 32nd.
fn apartment(per_class: u32) -> Value {
    let text = std::fs::read_to_string(common::tiny_episode_path()).unwrap();
    let mut ep: Value = serde_json::from_str(&text).unwrap();
    ep["task_goal"] = json!({"0": {"on_cutleryfork_20": 1, "on_plate_20": 1}, "1": {}});
    let graph = &mut ep["init_graph"];
    let goal_objects = [30, 31, 32];
    graph["nodes"].as_array_mut().unwrap().retain(|n| !goal_objects.contains(&n["id"].as_u64().unwrap()));
    graph["edges"].as_array_mut().unwrap().retain(|e| !goal_objects.contains(&e["from_id"].as_u64().unwrap()));
    for k in 0..2 * per_class {
        let (cabinet, object) = (100 + k, 1000 + k);
        let class = if k < per_class { "cutleryfork" } else { "plate" };
        graph["nodes"].as_array_mut().unwrap().push(node(cabinet, "cabinet", &["CAN_OPEN", "CONTAINERS"], &["CLOSED"]));
        graph["nodes"].as_array_mut().unwrap().push(node(object, class, &["GRABBABLE", "MOVABLE"], &[]));
        for (from, to) in [(cabinet, 10), (object, cabinet), (object, 10)] {
            graph["edges"]
                .as_array_mut()
                .unwrap()
                .push(json!({"from_id": from, "relation_type": "INSIDE", "to_id": to}));
        }
    }
    ep
}

#[test]
fn an_apartment_with_more_closed_containers_than_a_u32_has_bits_is_planned_correctly() {
    let dir = common::temp_dir("many-containers");
    // 32 containers fit the planner's `u32`; 64 and 80 do not.
    for per_class in [16, 32, 40] {
        let path = dir.join(format!("cabinets_{}.json", 2 * per_class));
        std::fs::write(&path, apartment(per_class).to_string()).unwrap();
        let ep = load_episode(&path).unwrap();
        let config = HouseholdConfig { human_p_known: 1.0, ..HouseholdConfig::default() };
        let (rec, log) = run_episode(&ep, 0, HouseholdMethod::Single, 0, 7, &config);
        assert!(rec.success, "{per_class} a class: {log:?}");
        let opened: Vec<&str> =
            log.iter().filter_map(|s| s.human.action.as_deref()).filter(|a| a.starts_with("[open]")).collect();
        assert_eq!(opened.len(), 2, "one cabinet a class: {opened:?}");
        assert!(rec.steps <= 12, "{} steps: {log:?}", rec.steps);
    }
}
