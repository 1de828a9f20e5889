//! Messages, heur-comm and GOMA's domain in the kitchen.

use goma_core::belief::{Belief, Categorical};
use goma_core::goal::GoalPosterior;
use goma_core::mind::{GomaConfig, Mind};
use goma_core::utterance::Utterance;
use goma_envs::overcooked::agents::{KitchenConfig, KitchenMessage, SimCook};
use goma_envs::overcooked::goma::KitchenDomain;
use goma_envs::overcooked::planner::Ctx;
use goma_envs::overcooked::work::{Stage, WorkSplit, ASSISTANT, HUMAN};
use goma_envs::overcooked::ItemState;
use goma_envs::overcooked::{builtin_level, builtin_levels, run_episode, Kitchen, OvercookedMethod};

fn burger() -> (Kitchen, WorkSplit) {
    let k = Kitchen::new(&builtin_level("burger").unwrap(), 2).unwrap();
    let plan = WorkSplit::new(&k);
    (k, plan)
}

fn item(plan: &WorkSplit, name: &str) -> usize {
    plan.items.iter().position(|it| it.name == name).unwrap()
}

#[test]
fn the_burger_split_follows_the_rooms() {
    let (_, plan) = burger();
    assert_eq!(plan.assembler, ASSISTANT, "the assistant is in the room with the delivery");
    for (name, seat) in [("tomato", HUMAN), ("patty", HUMAN), ("lettuce", ASSISTANT), ("potato", ASSISTANT)] {
        assert_eq!(plan.items[item(&plan, name)].processor, seat, "{name}");
    }
}

#[test]
fn a_share_sets_the_humans_belief_and_a_question_is_answered_next_step() {
    let (k, plan) = burger();
    let mut human = SimCook::new(&plan, HUMAN, &KitchenConfig::default(), 3);
    let potato = item(&plan, "potato");
    for _ in 0..6 {
        human.perceive(&plan, &k, &[]);
    }
    let before = human.belief.belief.factor(potato).clone();
    assert!(before.entropy() > 0.1, "without messages the belief spreads: {before:?}");
    human.perceive(&plan, &k, &[KitchenMessage::Share { item: potato, stage: Stage::Fresh }]);
    assert_eq!(human.belief.belief.factor(potato), &Categorical::delta(5, 0));
    // Its picture of the assistant's room now has the potato where it starts, fresh.
    let source = plan.items[potato].source;
    let picture = human.belief.picture(&plan, &k);
    assert_eq!(
        picture.object_at(source).and_then(goma_envs::overcooked::Object::as_single).map(|i| i.state),
        Some(ItemState::Fresh)
    );
    let patty = item(&plan, "patty");
    human.perceive(&plan, &k, &[KitchenMessage::Ask { item: patty }]);
    assert_eq!(human.answers(&plan, &k), vec![KitchenMessage::Share { item: patty, stage: Stage::Fresh }]);
    assert_eq!(KitchenMessage::Share { item: patty, stage: Stage::Held }.symbolic(&plan), "share_info patty_held");
    assert_eq!(KitchenMessage::Ask { item: potato }.symbolic(&plan), "ask_info potato");
}

#[test]
fn heur_comm_speaks_the_most() {
    let cfg = KitchenConfig::default();
    let mut u = [0u32; 3];
    for level in builtin_levels().unwrap() {
        for run in 0..3 {
            for (i, m) in
                [OvercookedMethod::NoComm, OvercookedMethod::HeurComm, OvercookedMethod::Goma].into_iter().enumerate()
            {
                u[i] += run_episode(&level, m, run, 0, &cfg).unwrap().0.utterances;
            }
        }
    }
    assert_eq!(u[0], 0);
    assert!(u[1] > u[2], "heur-comm {} vs goma {}", u[1], u[2]);
}

/// The human holds its patty at its stove and believes the assistant's potato already on the
/// plate and its lettuce chopped (both agree on the lettuce), so the assistant is plating and
/// the patty is what the dish waits for: it starts it. In truth the potato is untouched, so the
/// assistant's side is the later one and the patty would only wait, cooling. Everything else
/// both agree on.
fn timing_state(comm_cost: f64) -> Utterance {
    let (k, plan) = burger();
    let template = k.clone();
    let (tomato, lettuce, patty, potato) =
        (item(&plan, "tomato"), item(&plan, "lettuce"), item(&plan, "patty"), item(&plan, "potato"));
    let delta = |v: Stage| Categorical::delta(5, v as usize);
    let mut robot = vec![Categorical::delta(5, 0); 4];
    robot[tomato] = delta(Stage::Assembled);
    robot[patty] = delta(Stage::Held);
    robot[lettuce] = delta(Stage::Ready);
    robot[potato] = delta(Stage::Fresh);
    let mut human = robot.clone();
    human[potato] = delta(Stage::Assembled);
    let robot_belief = Belief::new(robot);
    let robot_sample: Vec<usize> = robot_belief.factors().iter().map(Categorical::argmax).collect();
    let config = GomaConfig { comm_cost, ..GomaConfig::default() };
    let mind = Mind::new(GoalPosterior::uniform(1), vec![Belief::new(human); 10], config, 5);
    let domain = KitchenDomain::new(&plan, &k, &template, Ctx::default());
    mind.decide(&domain, &robot_belief, &robot_sample, 11).utterance
}

#[test]
fn goma_shares_the_timing_relevant_progress_the_human_lacks_and_nothing_else() {
    let (_, plan) = burger();
    match timing_state(0.5) {
        Utterance::Share { factor, value } => {
            assert_eq!(plan.items[factor].name, "potato");
            assert_eq!(value, Categorical::delta(5, Stage::Fresh as usize));
        }
        other => panic!("expected a share of the potato, got {other:?}"),
    }
}

#[test]
fn with_a_huge_communication_cost_goma_stays_silent() {
    assert_eq!(timing_state(1e6), Utterance::None);
}

#[test]
fn the_stage_teller_pays_for_every_message_it_says() {
    // The paying reference: every share it says is in the step log and in the record's cost.
    let config = KitchenConfig::default();
    let mut said = 0;
    for level in builtin_levels().unwrap() {
        for run in 0..3 {
            let (rec, log) = run_episode(&level, OvercookedMethod::StageTeller, run, 0, &config).unwrap();
            let logged = log.iter().flat_map(|s| &s.messages).filter(|m| m.from == "assistant").count() as u32;
            assert_eq!(rec.utterances, logged, "{} run {run}", level.name());
            let coldness = rec.coldness.unwrap();
            assert!((rec.cost - (f64::from(rec.steps) + f64::from(rec.utterances) + coldness)).abs() < 1e-9);
            said += rec.utterances;
        }
    }
    assert!(said > 0, "it spoke somewhere");
}

#[test]
fn goma_value_in_the_kitchen_plays_as_no_comm_whenever_it_stays_silent() {
    // Its play-outs run on copies with their own random streams: an episode in which it says
    // nothing is no-comm's, step for step; and it says at most one message a step.
    let config = KitchenConfig::default();
    for level in builtin_levels().unwrap() {
        let (silent, _) = run_episode(&level, OvercookedMethod::NoComm, 0, 0, &config).unwrap();
        let (value, log) = run_episode(&level, OvercookedMethod::GomaValue, 0, 0, &config).unwrap();
        if value.utterances == 0 {
            assert_eq!((value.steps, value.coldness), (silent.steps, silent.coldness), "{}", level.name());
        }
        assert!(log.iter().all(|s| s.messages.iter().filter(|m| m.from == "assistant").count() <= 1));
    }
}
