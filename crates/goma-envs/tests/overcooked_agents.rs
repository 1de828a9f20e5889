//! The Overcooked agents and methods on the built-in layouts and gym-cooking's levels.

mod common;

use goma_envs::overcooked::agents::KitchenConfig;
use goma_envs::overcooked::{builtin_levels, run_episode, Level, OvercookedMethod};

fn gym_levels() -> Vec<Level> {
    let Some(dir) = common::overcooked_levels_dir() else { return Vec::new() };
    let mut v: Vec<Level> = std::fs::read_dir(dir).unwrap().map(|e| Level::load(e.unwrap().path()).unwrap()).collect();
    v.sort_by(|a, b| a.name().cmp(b.name()));
    v
}

fn steps(level: &Level, m: OvercookedMethod, runs: u32) -> Vec<u32> {
    let cfg = KitchenConfig::default();
    (0..runs)
        .map(|run| {
            let (r, _) = run_episode(level, m, run, 0, &cfg).unwrap();
            assert!(r.success, "{} {m} run {run}: not delivered in {} steps", level.name(), r.steps);
            assert!((r.cost - (f64::from(r.steps) + f64::from(r.utterances) + r.coldness.unwrap())).abs() < 1e-9);
            r.steps
        })
        .collect()
}

fn mean(v: &[u32]) -> f64 {
    v.iter().map(|&s| f64::from(s)).sum::<f64>() / v.len() as f64
}

#[test]
fn every_builtin_is_solved_by_single_and_no_comm_and_the_team_is_faster() {
    for level in builtin_levels().unwrap() {
        let single = steps(&level, OvercookedMethod::Single, 4);
        let team = steps(&level, OvercookedMethod::NoComm, 4);
        assert!(mean(&team) < mean(&single), "{}: no-comm {team:?} vs single {single:?}", level.name());
    }
}

#[test]
fn gym_cooking_levels_are_solved_by_no_comm() {
    for level in gym_levels() {
        let s = steps(&level, OvercookedMethod::NoComm, 10);
        if level.name() == "full-divider_tomato" {
            assert!(mean(&s) <= 20.0, "tomato: {s:?}");
        }
    }
}

#[test]
fn episodes_are_reproducible() {
    let level = &builtin_levels().unwrap()[0];
    let cfg = KitchenConfig::default();
    // joint-optimal searches a two-room kitchen for a minute: `overcooked_joint` tests it.
    for m in OvercookedMethod::ALL.into_iter().filter(|&m| m != OvercookedMethod::JointOptimal) {
        let a = run_episode(level, m, 3, 9, &cfg).unwrap().0;
        let b = run_episode(level, m, 3, 9, &cfg).unwrap().0;
        assert_eq!(a, b);
    }
}

#[test]
#[ignore = "debug printout"]
fn debug_log() {
    let name = std::env::var("OCLEVEL").unwrap_or_else(|_| "burger".into());
    let m: OvercookedMethod = std::env::var("OCMETHOD").unwrap_or_else(|_| "no-comm".into()).parse().unwrap();
    let run: u32 = std::env::var("OCRUN").map_or(0, |r| r.parse().unwrap());
    let level = builtin_levels().unwrap().into_iter().chain(gym_levels()).find(|l| l.name() == name).unwrap();
    let (r, log) = run_episode(&level, m, run, 0, &KitchenConfig::default()).unwrap();
    for s in &log {
        println!("{}", serde_json::to_string(s).unwrap());
    }
    println!("{r:?}");
}

/// The timing gate uses what an agent knows of the other room: with the whole kitchen in view
/// (the `oracle` reference) the team's total cost (steps + coldness) is lower than on prior
/// beliefs alone (`no-comm`), recipe by recipe summed over runs.
#[test]
fn knowing_the_other_room_lowers_the_cost_of_timing() {
    let blind = summed(OvercookedMethod::NoComm, |r| r.cost);
    let seeing = summed(OvercookedMethod::Oracle, |r| r.cost);
    assert!(seeing < blind, "oracle {seeing} vs no-comm {blind}");
}

/// `metric` of `method`'s episodes summed over every built-in recipe and runs 0..4.
fn summed(method: OvercookedMethod, metric: impl Fn(&goma_envs::EpisodeRecord) -> f64) -> f64 {
    let cfg = KitchenConfig::default();
    builtin_levels()
        .unwrap()
        .iter()
        .flat_map(|level| (0..4).map(move |run| (level, run)))
        .map(|(level, run)| metric(&run_episode(level, method, run, 0, &cfg).unwrap().0))
        .sum()
}

/// An agent's picture of an untouched other room is that room; with the other seat's work all
/// assembled its items are on the pass-through counters or the dish, not at their sources.
#[test]
fn the_picture_of_the_other_room_follows_the_belief_sample() {
    use goma_envs::overcooked::rollout::{imagine_room, picture};
    use goma_envs::overcooked::work::{Stage, WorkSplit, ASSISTANT, HUMAN};
    use goma_envs::overcooked::Kitchen;
    for level in builtin_levels().unwrap() {
        let k = Kitchen::new(&level, 2).unwrap();
        let plan = WorkSplit::new(&k);
        let fresh = vec![Stage::Fresh as usize; plan.items.len()];
        assert_eq!(picture(&k, &plan, ASSISTANT, &fresh), k, "{}", level.name());
        assert_eq!(picture(&k, &plan, HUMAN, &fresh), k, "{}", level.name());
        let mut done = k.clone();
        imagine_room(&mut done, &plan, HUMAN, &vec![Stage::Assembled as usize; plan.items.len()], true);
        for j in plan.items_of(HUMAN) {
            assert!(done.object_at(plan.items[j].source).is_none(), "{} item {j}", level.name());
        }
        let stages = plan.stages(&done);
        for j in plan.items_of(HUMAN) {
            assert_eq!(stages[j], Stage::Assembled, "{} item {j}", level.name());
        }
        for j in plan.items_of(ASSISTANT) {
            assert_eq!(stages[j], Stage::Fresh, "{} item {j}", level.name());
        }
    }
}

/// A believer that has stood still for a few steps on an unchanged belief pictures the other
/// room played on for that long (the other agent has walked off from its start), while its own
/// room stays exactly as it is; with no waiting the picture is the plain one.
#[test]
fn a_waiting_believer_pictures_the_other_room_moving_on() {
    use goma_envs::overcooked::rollout::{picture, picture_after};
    use goma_envs::overcooked::work::{Stage, WorkSplit, ASSISTANT, HUMAN};
    use goma_envs::overcooked::Kitchen;
    for level in builtin_levels().unwrap() {
        let k = Kitchen::new(&level, 2).unwrap();
        let plan = WorkSplit::new(&k);
        let fresh = vec![Stage::Fresh as usize; plan.items.len()];
        assert_eq!(picture_after(&k, &plan, HUMAN, &fresh, 0), picture(&k, &plan, HUMAN, &fresh));
        let moved = picture_after(&k, &plan, HUMAN, &fresh, 4);
        assert_ne!(moved.agents()[ASSISTANT], k.agents()[ASSISTANT], "{}: the assistant stood still", level.name());
        assert_eq!(moved.agents()[HUMAN], k.agents()[HUMAN], "{}", level.name());
        assert_eq!(moved.step_count(), k.step_count(), "{}", level.name());
        let human_room = k.room_of_agent(HUMAN);
        for &p in k.rooms().cells(human_room) {
            if !k.rooms().is_shared(p) {
                assert_eq!(moved.object_at(p), k.object_at(p), "{} cell {p:?}", level.name());
            }
        }
    }
}

/// Being told the other room's true stages every step (the `stage-oracle` reference) lowers the
/// coldness of the hot items against silence, summed over every recipe and 4 runs: stage
/// messages carry timing information, which is what GOMA's shares can use.
#[test]
fn knowing_the_other_rooms_stages_lowers_the_coldness() {
    let blind = summed(OvercookedMethod::NoComm, |r| r.coldness.unwrap());
    let told = summed(OvercookedMethod::StageOracle, |r| r.coldness.unwrap());
    assert!(told < blind, "stage-oracle coldness {told} vs no-comm {blind}");
}

/// Once the other seat's work has begun and its hands are free, it is pictured next to the
/// source of its next fresh item, cold (chopped) ones first.
#[test]
fn an_idle_other_agent_is_pictured_at_its_next_item() {
    use goma_envs::overcooked::rollout::picture;
    use goma_envs::overcooked::work::{Stage, WorkSplit, ASSISTANT, HUMAN};
    use goma_envs::overcooked::Kitchen;
    let mut checked = 0;
    for level in builtin_levels().unwrap() {
        let k = Kitchen::new(&level, 2).unwrap();
        let plan = WorkSplit::new(&k);
        let theirs: Vec<usize> = plan.items_of(ASSISTANT).collect();
        if theirs.len() < 2 {
            continue;
        }
        // The first of its items is done; the next is the first fresh one, cold before hot.
        let mut sample = vec![Stage::Fresh as usize; plan.items.len()];
        sample[theirs[0]] = Stage::Assembled as usize;
        let next = theirs[1..].iter().copied().min_by_key(|&j| (plan.items[j].is_hot(), j)).unwrap();
        let p = picture(&k, &plan, HUMAN, &sample);
        let at = p.agents()[ASSISTANT].pos;
        assert_eq!(at.manhattan(plan.items[next].source), 1, "{}: assistant at {at:?}", level.name());
        checked += 1;
    }
    assert!(checked >= 2);
}
