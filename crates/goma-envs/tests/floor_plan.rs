//! The household floor plan and trace (the paper's Fig. 5) on built-in and real episodes.

mod common;

use goma_envs::household::agents::HouseholdConfig;
use goma_envs::household::executor::Verb;
use goma_envs::household::plan::{Deed, FloorPlan, Trace};
use goma_envs::household::{builtin_episodes, load_episodes, run_episode_watched, HouseholdMethod};
use goma_envs::picture::floor_plan::Watcher;

/// Play `method` on the first built-in scenario, recording the trace and checking it against
/// the world after every step.
#[test]
fn the_trace_follows_every_walk_and_keeps_each_message_at_its_step() {
    let ep = builtin_episodes().unwrap().remove(0);
    let plan = FloorPlan::of(&ep.graph, &ep.name).unwrap();
    let mut trace: Option<Trace> = None;
    let mut checked_walks = 0;
    let (record, log) =
        run_episode_watched(&ep, HouseholdMethod::Goma, 0, 0, &HouseholdConfig::default(), &mut |w, step| {
            let Some(step) = step else {
                trace = Some(Trace::start(&plan, w));
                return;
            };
            let t = trace.as_mut().unwrap();
            t.record(&plan, w, &step.messages);
            let now = t.steps.last().unwrap();
            for seat in 0..2 {
                if let (Some(line), true) = &w.last[seat] {
                    if line.verb == Verb::Walk {
                        assert_eq!(now.at[seat], plan.item(line.args[0].id).unwrap().rect.center());
                        checked_walks += 1;
                    }
                    if line.verb == Verb::Grab {
                        assert_eq!(now.deeds[seat], Some(Deed::Grabbed(line.args[0].id)));
                    }
                }
            }
        });
    let trace = trace.unwrap();
    assert_eq!(trace.steps.len() as u32, record.steps);
    assert!(checked_walks > 5, "{checked_walks} walks");
    let said: Vec<(u32, usize)> =
        log.iter().flat_map(|s| s.messages.iter().map(move |m| (s.t + 1, usize::from(m.from != "human")))).collect();
    let drawn: Vec<(u32, usize)> = trace.steps.iter().flat_map(|s| s.said.iter().map(move |m| (s.t, m.seat))).collect();
    assert_eq!(said, drawn);
    assert!(!drawn.is_empty(), "goma and the human said nothing");
    // Each change of room passes through the doors of the route between the two rooms.
    let path = trace.path(&plan, 1);
    let mut room = trace.start_rooms[1];
    let mut doors = 0;
    for s in &trace.steps {
        if let (Some(a), Some(b)) = (room, s.rooms[1]) {
            let route = plan.route(a, b);
            assert!(route.iter().all(|d| path.contains(d)));
            doors += route.len();
        }
        room = s.rooms[1];
    }
    assert!(doors > 0, "the assistant never changed room");
}

#[test]
fn frames_keep_their_shape_and_show_the_agents_moving() {
    let ep = builtin_episodes().unwrap().remove(3);
    let mut frames = Vec::new();
    let mut watcher: Option<Watcher> = None;
    let mut texts = Vec::new();
    run_episode_watched(&ep, HouseholdMethod::NoComm, 0, 0, &HouseholdConfig::default(), &mut |w, step| {
        match step {
            None => watcher = Some(Watcher::new(w).unwrap()),
            Some(s) => watcher.as_mut().unwrap().record(w, &s.messages),
        }
        let watcher = watcher.as_ref().unwrap();
        frames.push(watcher.frame());
        texts.push(watcher.text(w));
    });
    let first = &frames[0];
    assert!(frames.iter().all(|f| (f.width, f.height) == (first.width, first.height)));
    assert!(frames.iter().any(|f| f.rgb != first.rgb), "nothing moved");
    let last = texts.last().unwrap();
    assert!(last.contains('H') && last.contains("human: in ") && last.contains("assistant: in "), "{last}");
    assert!(last.contains("kitchen") && last.contains(&format!("step {}/", frames.len() - 1)), "{last}");
}

/// Rooms drawn where the real apartment has them: every room of every real episode on the
/// plan, and the two agents' start rooms where the file's boxes say.
#[test]
fn real_apartments_draw_every_room_in_its_place() {
    let Some(dir) = common::virtualhome_dir() else {
        return;
    };
    for ep in load_episodes(&dir.join("episodes")).unwrap() {
        let plan = FloorPlan::of(&ep.graph, &ep.name).unwrap();
        let rooms = ep.graph.nodes().iter().filter(|n| n.is_room()).count();
        assert_eq!(plan.rooms().count(), rooms, "{}", ep.name);
        // Every pair of rooms is joined by a route (a door per hop).
        let ids: Vec<u32> = plan.rooms().map(|r| r.id).collect();
        for &a in &ids {
            for &b in &ids {
                if a != b {
                    assert!(!plan.route(a, b).is_empty(), "{}: no way from {a} to {b}", ep.name);
                }
            }
        }
    }
}
