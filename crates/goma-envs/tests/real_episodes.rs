//! The real Watch-And-Help episodes load with the standard preprocessing.

mod common;

use goma_envs::household::graph::{Relation, ASSISTANT_ID, HUMAN_ID};
use goma_envs::household::load_episodes;

#[test]
fn all_real_episodes_load_and_are_preprocessed() {
    let Some(dir) = common::virtualhome_dir() else {
        return;
    };
    let episodes = load_episodes(&dir.join("episodes")).unwrap();
    assert_eq!(episodes.len(), 41);
    let mut goal_objects_max = 0;
    for ep in &episodes {
        let g = &ep.graph;
        assert!(
            g.nodes().iter().all(|n| !["floor", "wall", "ceiling"].contains(&n.class_name.as_str())),
            "{}",
            ep.name
        );
        for (id, room) in [(HUMAN_ID, &ep.init_rooms[0]), (ASSISTANT_ID, &ep.init_rooms[1])] {
            let r = g.room_of(id).unwrap();
            assert_eq!(&g.node(r).unwrap().class_name, room, "{}: character {id}", ep.name);
        }
        for n in g.nodes() {
            let inside: Vec<_> = g.targets(n.id, Relation::Inside).collect();
            assert!(inside.len() <= 1, "{}: node {} keeps {} INSIDE parents", ep.name, n.id, inside.len());
        }
        goal_objects_max = goal_objects_max.max(ep.goal.iter().map(|p| p.count).sum::<u32>());
    }
    assert!(goal_objects_max >= 9);
}
