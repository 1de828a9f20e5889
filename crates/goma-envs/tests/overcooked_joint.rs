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

use goma_envs::eval::{Control, PlanBound};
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
        let (record, log) = run_episode(&level, OvercookedMethod::JointOptimal, 0, 0, &KitchenConfig::default()).unwrap();
        assert!(record.success, "{file}: {record:?}");
        assert_eq!((record.steps, record.utterances, record.bound), (optimum as u32, 0, Some(PlanBound::Exact)));
        assert_eq!(log.len(), optimum);
        let json = serde_json::to_string(&record).unwrap();
        assert!(json.ends_with(r#","bound":"exact"}"#), "{json}");
    }
}

#[test]
fn plan_timing_on_shared_rooms() {
    let dir = data("shared_rooms");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir).unwrap().flatten().map(|e| e.path()).collect();
    files.sort();
    if let Some(d) = common::overcooked_levels_dir() {
        for f in ["full-divider_salad.txt", "full-divider_tl.txt", "full-divider_tomato.txt"] {
            files.push(d.join(f));
        }
    }
    for f in files {
        let level = Level::load(&f).unwrap();
        let clock = std::time::Instant::now();
        let plan = joint::plan(&Kitchen::new(&level, 2).unwrap(), BUDGET);
        eprintln!(
            "{}: h0 {} {} steps {:?} expanded {} in {:.2}s",
            level.name(),
            joint::lower_bound(&Kitchen::new(&level, 2).unwrap()),
            plan.steps.len(),
            plan.bound,
            plan.expanded,
            clock.elapsed().as_secs_f64()
        );
    }
    let _ = (evaluate, Control::NONE);
}
