//! The `joint-optimal` reference: both seats planned together over the true kitchen.
//!
//! `tests/data/joint/handover_salad.txt` is small enough to solve by hand. Two rooms of one
//! cell each, joined by one pass-through counter; the tomato, a board and the plate beside the
//! left cell, the lettuce, a board and the window beside the right one. The tomato is picked,
//! chopped and plated by the left agent (three steps, one each, in that order: nobody else
//! reaches it or the plate), must then cross the counter (a fourth step, the left agent's put;
//! the right agent can take it in that same step only if it acts later, i.e. has the higher
//! seat) and be delivered from the right cell (a fifth step at the earliest, a sixth when the
//! right agent acts first). Five steps are also enough: both pick up (1), both chop (2), the left
//! agent merges the tomato onto the plate (3) and puts it on the counter, where the right agent
//! merges its lettuce with it in the same step (4), and delivers (5). With the seats swapped
//! (`handover_salad_late.txt`) the same plan loses a step at the hand-over: six.

mod common;

use std::path::PathBuf;

use goma_envs::experiment::eval::{Control, PlanBound};
use goma_envs::overcooked::agents::KitchenConfig;
use goma_envs::overcooked::joint::{self, BUDGET};
use goma_envs::overcooked::{evaluate, run_episode, Kitchen, Level, OvercookedMethod};

fn data(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(path)
}

fn level(path: &str) -> Level {
    Level::load(data(path)).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_handover_salad_takes_five_steps_when_the_giver_has_the_lower_seat_and_six_otherwise() {
    for (file, optimum) in [("joint/handover_salad.txt", 5), ("joint/handover_salad_late.txt", 6)] {
        let level = level(file);
        let plan = joint::plan(&Kitchen::new(&level, 2).unwrap(), BUDGET);
        assert_eq!((plan.steps.len(), plan.bound), (optimum, PlanBound::Exact), "{file}: {plan:?}");
        let (record, log) =
            run_episode(&level, OvercookedMethod::JointOptimal, 0, 0, &KitchenConfig::default()).unwrap();
        assert!(record.success, "{file}: {record:?}");
        assert_eq!((record.steps, record.utterances, record.bound), (optimum as u32, 0, Some(PlanBound::Exact)));
        assert_eq!(log.len(), optimum);
        let json = serde_json::to_string(&record).unwrap();
        assert!(json.ends_with(r#","bound":"exact"}"#), "{json}");
    }
}

/// The shared-room levels of `tests/data/shared_rooms`, and gym-cooking's full dividers when
/// `../shared` holds them.
fn room_levels() -> Vec<Level> {
    let mut files: Vec<PathBuf> =
        std::fs::read_dir(data("shared_rooms")).unwrap().flatten().map(|e| e.path()).collect();
    files.sort();
    if let Some(d) = common::overcooked_levels_dir() {
        files.extend(["full-divider_salad.txt", "full-divider_tl.txt", "full-divider_tomato.txt"].map(|f| d.join(f)));
    }
    files.iter().map(|f| Level::load(f).unwrap_or_else(|e| panic!("{e}"))).collect()
}

/// Along an exact plan, the heuristic never promises more than the steps the plan still takes.
#[test]
fn the_lower_bound_never_exceeds_what_an_optimal_plan_still_needs() {
    let mut levels = vec![level("joint/handover_salad.txt"), level("joint/handover_salad_late.txt")];
    levels.extend(
        room_levels().into_iter().filter(|l| l.name().ends_with("tomato") || l.name() == "partial-divider_salad"),
    );
    for level in levels {
        let mut kitchen = Kitchen::new(&level, 2).unwrap();
        let plan = joint::plan(&kitchen, BUDGET);
        assert_eq!(plan.bound, PlanBound::Exact, "{}", level.name());
        for (t, actions) in plan.steps.iter().enumerate() {
            let left = (plan.steps.len() - t) as u32;
            let h = joint::lower_bound(&kitchen);
            assert!(h <= left, "{} step {t}: bound {h} > {left} steps left", level.name());
            kitchen.step(actions);
        }
        assert!(kitchen.all_delivered() && joint::lower_bound(&kitchen) == 0, "{}", level.name());
    }
}

/// No team delivers with fewer `steps + coldness` than an exact `joint-optimal`; its records
/// (and only its) say how exact they are, and the summaries' `optimal_ratio` follows them.
#[test]
fn no_team_beats_joint_optimal_where_it_is_exact() {
    let levels = room_levels();
    let methods: Vec<String> = ["no-comm", "goma", "joint-optimal"].map(String::from).to_vec();
    let batch = evaluate(&levels, &methods, 2, 0, &KitchenConfig::default(), &Control::NONE).unwrap();
    let planned = |r: &goma_envs::experiment::eval::EpisodeRecord| f64::from(r.steps) + r.coldness.unwrap_or(0.0);
    let mut exact = 0;
    for optimal in batch.records.iter().filter(|r| r.method == "joint-optimal") {
        assert!(optimal.success && optimal.utterances == 0, "{optimal:?}");
        if optimal.bound != Some(PlanBound::Exact) {
            assert_eq!(optimal.bound, Some(PlanBound::Budget));
            continue;
        }
        exact += 1;
        for team in batch.records.iter().filter(|r| r.scenario == optimal.scenario && r.run == optimal.run) {
            assert!(planned(team) >= planned(optimal), "{team:?} beats {optimal:?}");
        }
    }
    // Within its budget the search is exact on every one of these levels but one-room_two-dishes.
    assert!(exact >= 2 * (levels.len() - 1), "exact in only {exact} episodes");
    for r in batch.records.iter().filter(|r| r.method != "joint-optimal") {
        assert!(r.bound.is_none() && !serde_json::to_string(r).unwrap().contains("bound"), "{r:?}");
    }
    assert_eq!(batch.table["joint-optimal"].optimal_ratio, Some(1.0));
    assert!(batch.table["no-comm"].optimal_ratio.is_some_and(|q| q > 1.0), "{:?}", batch.table["no-comm"]);
    let without = evaluate(&levels[..1], &methods[..1], 1, 0, &KitchenConfig::default(), &Control::NONE).unwrap();
    assert!(without.table.values().all(|s| s.optimal_ratio.is_none()));
    assert!(!serde_json::to_string(&without.table).unwrap().contains("optimal_ratio"));
}

/// The same records on one thread and on two, and from a single episode as from a batch.
#[test]
fn joint_optimal_is_the_same_for_any_number_of_threads() {
    let levels = vec![level("joint/handover_salad.txt"), level("shared_rooms/partial-divider_salad.txt")];
    let methods = vec!["joint-optimal".to_string()];
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| evaluate(&levels, &methods, 3, 5, &KitchenConfig::default(), &Control::NONE).unwrap().records)
    };
    let (one, two) = (on(1), on(2));
    assert_eq!(one, two);
    let alone = run_episode(&levels[1], OvercookedMethod::JointOptimal, 2, 5, &KitchenConfig::default()).unwrap().0;
    assert!(one.contains(&alone), "{alone:?}");
}

#[test]
#[ignore = "a measurement: cargo test -p goma-envs --test overcooked_joint -- --ignored --nocapture \
            (JOINT_BUDGET=N, JOINT_LEVELS=part of a name)"]
fn plan_timing_on_shared_rooms() {
    // The budget to measure with (default the reference's), and the levels (a name part).
    let budget = std::env::var("JOINT_BUDGET").map_or(BUDGET, |b| b.parse().expect("JOINT_BUDGET: a count"));
    let only = std::env::var("JOINT_LEVELS").unwrap_or_default();
    for level in room_levels().into_iter().filter(|l| l.name().contains(only.as_str())) {
        let kitchen = Kitchen::new(&level, 2).unwrap();
        let clock = std::time::Instant::now();
        let plan = joint::plan(&kitchen, budget);
        eprintln!(
            "{}: lower bound {} at the start, {} steps {:?}, {} nodes expanded in {:.2} s",
            level.name(),
            joint::lower_bound(&kitchen),
            plan.steps.len(),
            plan.bound,
            plan.expanded,
            clock.elapsed().as_secs_f64()
        );
    }
}
