//! Agents that share a room plan together (`overcooked::joint::together`): each runs the joint
//! planner on the kitchen it sees, plays its half, and replans when the other deviates.
//!
//! `tests/data/together/gap_swap.txt` is ours: one room cut by a thick wall with a corridor one cell wide and two long; the
//! tomato and the window above it, the board and the plate below, the human starting above by
//! the window and the assistant below by the board — work that has to cross the gap both ways.

mod common;

use std::path::PathBuf;

use goma_envs::eval::PlanBound;
use goma_envs::overcooked::agents::KitchenConfig;
use goma_envs::overcooked::env::{KitchenAssistantPolicy, KitchenWorld};
use goma_envs::overcooked::joint::{self, together, Together, BUDGET};
use goma_envs::overcooked::{run_episode, Action, Kitchen, Level, OvercookedMethod, Pos};

fn level(path: &str) -> Level {
    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(path);
    Level::load(file).unwrap_or_else(|e| panic!("{e}"))
}

/// A config whose simulated human never dawdles.
fn steady() -> KitchenConfig {
    KitchenConfig { dawdle: 0.0, ..KitchenConfig::default() }
}

/// Each agent's cells, step by step, when `steps` are played from `kitchen`.
fn trail(kitchen: &Kitchen, steps: &[Vec<Action>]) -> Vec<Vec<Pos>> {
    let mut k = kitchen.clone();
    let mut out = vec![k.agents().iter().map(|a| a.pos).collect::<Vec<_>>()];
    for joint in steps {
        k.step(joint);
        out.push(k.agents().iter().map(|a| a.pos).collect());
    }
    out
}

#[test]
fn two_agents_pass_each_other_through_a_one_cell_gap_and_play_the_optimum() {
    let level = level("together/gap_swap.txt");
    let kitchen = Kitchen::new(&level, 2).unwrap();
    let optimum = joint::plan(&kitchen, BUDGET);
    assert_eq!(optimum.bound, PlanBound::Exact, "{optimum:?}");
    // The optimum sends each agent through the gap, in opposite directions.
    let cells = trail(&kitchen, &optimum.steps);
    let side = |p: Pos| (p.y > 2).then_some(1).or((p.y < 2).then_some(0));
    let sides = |seat: usize| {
        let mut seen: Vec<usize> = cells.iter().filter_map(|c| side(c[seat])).collect();
        seen.dedup();
        seen
    };
    let (down, up) = (sides(0), sides(1));
    assert!(down.len() >= 2 && up.len() >= 2, "both cross: {down:?} {up:?}, {cells:?}");
    for run in 0..3 {
        let (team, _) = run_episode(&level, OvercookedMethod::NoComm, run, 0, &steady()).unwrap();
        let (alone, _) = run_episode(&level, OvercookedMethod::Single, run, 0, &steady()).unwrap();
        assert!(team.success && alone.success, "{team:?} {alone:?}");
        assert_eq!(team.steps as usize, optimum.steps.len(), "run {run}: the team plays the joint optimum");
        assert!(team.steps < alone.steps, "{team:?} {alone:?}");
    }
}

/// The team on `level` with the assistant `no-comm` and the human driven from outside by the
/// same joint planner, its planned action replaced by `deviate(step, planned)`: the steps taken
/// and the assistant's replans (by repair, by search).
fn play_deviating(level: &Level, deviate: impl Fn(usize, Action) -> Action) -> (usize, (usize, usize)) {
    let mut world = KitchenWorld::new(level, 2).unwrap();
    let mut assistant = KitchenAssistantPolicy::new(&world, OvercookedMethod::NoComm, &steady(), 0).unwrap();
    let mut human = Together::default();
    let mut t = 0;
    while !world.kitchen().is_done() {
        let h = deviate(t, human.action(world.kitchen(), 0));
        let (a, _) = assistant.step(&world, &[]);
        world.step(&[h, a]).unwrap();
        t += 1;
    }
    assert!(world.kitchen().all_delivered(), "{}: not delivered in {t} steps", level.name());
    (t, assistant.joint_replans())
}

#[test]
fn a_human_who_dawdles_makes_the_assistant_replan_and_the_team_still_finishes() {
    let level = level("shared_rooms/partial-divider_salad.txt");
    let planned = together::start_plan(&Kitchen::new(&level, 2).unwrap()).len();
    let (steps, replans) = play_deviating(&level, |_, a| a);
    assert_eq!((steps, replans), (planned, (0, 0)), "followed, the plan is played as planned");
    // Two dawdles where the human meant to act: each a replan, each at most a step later.
    let dawdle = |t: usize, a: Action| if t == 3 || t == 7 { Action::Stay } else { a };
    assert_ne!(together::start_plan(&Kitchen::new(&level, 2).unwrap())[3][0], Action::Stay);
    let (steps, (repairs, searches)) = play_deviating(&level, dawdle);
    assert!(repairs + searches >= 1, "the assistant replanned");
    assert!(steps <= planned + 2, "{steps} steps against {planned} planned");
}

#[test]
fn a_human_who_plays_otherwise_is_planned_around_and_the_team_still_finishes() {
    let level = level("shared_rooms/open-divider_salad.txt");
    // Five steps of its own at the start (down, right, up, up, left), then the shared plan.
    let own = [Action::Down, Action::Right, Action::Up, Action::Up, Action::Left];
    let (steps, (repairs, searches)) = play_deviating(&level, |t, a| own.get(t).copied().unwrap_or(a));
    assert!(repairs + searches >= 1);
    assert!(steps < 100, "{steps}");
}

#[test]
#[ignore = "a measurement: cargo test --release -p goma-envs --test overcooked_together -- --ignored --nocapture"]
fn assistant_step_times_against_a_human_who_ignores_the_plan() {
    // The human plays a fixed pseudo-random walk for 60 steps, then the plan; the assistant's
    // slowest step is a replan's search.
    for name in ["partial-divider_salad", "open-divider_tl", "pillar_onion"] {
        let level = level(&format!("shared_rooms/{name}.txt"));
        let mut world = KitchenWorld::new(&level, 2).unwrap();
        let mut assistant = KitchenAssistantPolicy::new(&world, OvercookedMethod::NoComm, &steady(), 0).unwrap();
        let mut human = Together::default();
        let mut times = Vec::new();
        let mut t = 0usize;
        while !world.kitchen().is_done() {
            let h = if t < 60 { Action::ALL[(t * 7 + t / 3) % 5] } else { human.action(world.kitchen(), 0) };
            let clock = std::time::Instant::now();
            let (a, _) = assistant.step(&world, &[]);
            times.push(clock.elapsed().as_secs_f64() * 1e3);
            world.step(&[h, a]).unwrap();
            t += 1;
        }
        let first = times[0];
        let mut later = times[1..].to_vec();
        later.sort_by(f64::total_cmp);
        eprintln!(
            "{name}: {t} steps, delivered {}, first step {first:.0} ms, later p50 {:.2} ms, max {:.0} ms, replans {:?}",
            world.kitchen().all_delivered(),
            later[later.len() / 2],
            later.last().unwrap(),
            assistant.joint_replans()
        );
    }
}
