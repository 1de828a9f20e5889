//! Scripted solutions: the dynamics allow what gym-cooking's agents did on its levels, and every
//! built-in layout is solvable alone (through the door) within the step limit, and faster by
//! the team that splits the work between the rooms.

mod common;

use common::scripts::{actions, run_targets, Task, Task::Do, Task::Take};
use goma_envs::overcooked::{builtin_level, Kitchen, Level, Recipe, MAX_STEPS};

#[test]
fn full_divider_tomato_by_two_agents_within_20_steps() {
    let Some(dir) = common::overcooked_levels_dir() else { return };
    let level = Level::load(dir.join("full-divider_tomato.txt")).unwrap();
    let mut k = Kitchen::new(&level, 2).unwrap();
    // Agent 1 (right room) fetches the tomato and a plate and hands both over the divider;
    // agent 0 (left room) chops, plates and delivers.
    let a0 = actions("SSSS R L L R D D D D R U U L L");
    let a1 = actions("R U L L R D D D D R L L");
    let mut delivered_at = None;
    for t in 0..a0.len().max(a1.len()) {
        let acts = [a0.get(t).copied().unwrap_or_default(), a1.get(t).copied().unwrap_or_default()];
        let out = k.step(&acts);
        if out.done {
            delivered_at = Some(k.step_count());
            break;
        }
    }
    assert_eq!(k.delivered().len(), 1, "{k}");
    assert_eq!(k.delivered()[0].recipe, Recipe::SimpleTomato);
    let steps = delivered_at.unwrap();
    assert!(steps <= 20, "took {steps} steps (gym-cooking's agents took 20)");
    assert_eq!(k.coldness(), 0, "nothing cooked");
}

fn solo_and_team(name: &str, solo: &[Task], team: [&[Task]; 2]) -> (u16, u16) {
    let level = builtin_level(name).unwrap();
    let mut k = Kitchen::new(&level, 1).unwrap();
    let l_single = run_targets(&mut k, &[solo.to_vec()]);
    assert!(k.all_delivered(), "{name}: the single agent did not deliver\n{k}");
    assert!(l_single <= MAX_STEPS);
    let mut k = Kitchen::new(&level, 2).unwrap();
    let l_team = run_targets(&mut k, &[team[0].to_vec(), team[1].to_vec()]);
    assert!(k.all_delivered(), "{name}: the team did not deliver\n{k}");
    eprintln!("{name}: single {l_single} steps, team {l_team} steps, team coldness {}", k.coldness());
    assert!(l_team < l_single, "{name}: team {l_team} is not faster than single {l_single}");
    (l_single, l_team)
}

#[test]
fn burger_is_solvable_alone_and_faster_together() {
    solo_and_team(
        "burger",
        &[
            Do(1, 0),
            Do(2, 0),
            Do(0, 2),
            Do(0, 1),
            Do(3, 1),
            Do(6, 3),
            Do(5, 0),
            Do(4, 0),
            Do(6, 2),
            Take(3, 1),
            Do(6, 5),
            Take(5, 0),
            Take(2, 0),
            Do(6, 1),
        ],
        [
            &[Do(1, 0), Do(2, 0), Do(0, 2), Do(0, 1), Do(3, 1), Take(2, 0), Do(3, 2)],
            &[Do(6, 3), Do(5, 0), Do(4, 0), Do(6, 2), Take(3, 1), Do(6, 5), Take(5, 0), Take(3, 2), Do(6, 1)],
        ],
    );
}

#[test]
fn pasta_is_solvable_alone_and_faster_together() {
    solo_and_team(
        "pasta",
        &[
            Do(1, 0),
            Do(2, 0),
            Do(3, 0),
            Do(0, 2),
            Do(5, 6),
            Do(7, 5),
            Do(7, 3),
            Do(7, 2),
            Do(6, 6),
            Take(7, 5),
            Take(2, 0),
            Take(0, 2),
            Do(7, 1),
        ],
        [
            &[Do(1, 0), Do(2, 0), Do(3, 0), Do(0, 2), Take(2, 0), Do(4, 1), Take(0, 2), Do(4, 2)],
            &[Do(5, 6), Do(7, 5), Do(7, 3), Do(7, 2), Do(6, 6), Take(7, 5), Take(4, 1), Take(4, 2), Do(7, 1)],
        ],
    );
}

#[test]
fn ramen_is_solvable_alone_and_faster_together() {
    solo_and_team(
        "ramen",
        &[
            Do(1, 0),
            Do(3, 0),
            Do(5, 0),
            Do(3, 6),
            Do(5, 6),
            Do(0, 5),
            Do(7, 6),
            Take(3, 6),
            Take(3, 0),
            Do(2, 3),
            Do(1, 6),
            Do(3, 6),
            Take(3, 6),
            Take(2, 3),
            Do(8, 4),
        ],
        [
            &[Do(1, 0), Do(3, 0), Take(3, 0), Do(3, 3), Do(5, 0), Do(3, 0), Take(3, 0), Do(5, 3)],
            &[Do(1, 6), Do(3, 6), Do(5, 6), Do(0, 5), Do(7, 6), Take(3, 6), Take(3, 3), Take(5, 3), Do(8, 4)],
        ],
    );
}

#[test]
fn steak_fries_is_solvable_alone_and_faster_together() {
    solo_and_team(
        "steak_fries",
        &[
            Do(1, 0),
            Do(2, 0),
            Do(0, 1),
            Do(0, 2),
            Do(3, 2),
            Do(6, 3),
            Do(6, 2),
            Do(6, 4),
            Take(3, 2),
            Take(6, 2),
            Take(2, 0),
            Do(6, 1),
        ],
        [
            &[Do(1, 0), Do(2, 0), Do(0, 1), Do(0, 2), Do(3, 2), Take(2, 0), Do(3, 3)],
            &[Do(6, 3), Do(6, 2), Do(6, 4), Take(3, 2), Take(6, 2), Take(3, 3), Do(6, 1)],
        ],
    );
}
