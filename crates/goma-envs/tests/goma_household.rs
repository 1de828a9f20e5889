//! GOMA in the household: it shares exactly the goal-relevant location the human lacks.

mod common;

use goma_core::{Belief, GoalPosterior, GomaConfig, Mind, Utterance};
use goma_envs::household::belief::LocationBelief;
use goma_envs::household::goal::{goal_classes, GoalSpace};
use goma_envs::household::goma::{HouseholdView, PlanMemo};
use goma_envs::household::layout::Layout;
use goma_envs::household::load_episode;

#[test]
fn shares_the_one_missing_relevant_location_and_nothing_else() {
    let ep = load_episode(&common::tiny_episode_path()).unwrap();
    let graph = &ep.graph;
    let layout = Layout::new(graph, &goal_classes());
    // The robot knows every location.
    let mut robot = LocationBelief::uninformed(&layout);
    for (i, &o) in layout.objects.iter().enumerate() {
        robot.tell(i, layout.locate(graph, o).unwrap());
    }
    // The human knows every location but plate 31's (in the living-room cabinet).
    let plate = layout.object_of_node(31).unwrap();
    let mut human = robot.belief.clone();
    human.set_factor(plate, robot.prior().clone());
    // The human asked for the fork; its own part is the two plates. The goal is known.
    let request: Vec<_> = ep.goal.iter().filter(|p| p.class == "cutleryfork").cloned().collect();
    let mut goal = ep.goal.clone();
    goal.sort();
    let space = GoalSpace { goals: vec![goal], prior: vec![1.0] };
    let config = GomaConfig::default();
    let skip = vec![false; layout.objects.len()];
    let view = HouseholdView {
        layout: &layout,
        graph,
        goal_space: &space,
        request: &request,
        robot_belief: &robot.belief,
        at: [None, None],
        prior: robot.prior(),
        h_max: config.h_max,
        max_expansions: 400,
        skip: &skip,
        memo: PlanMemo::default(),
        at_next_walk: false,
    };
    let particles: Vec<Belief> = vec![human; config.particles];
    let pricey_config = goma_core::GomaConfig { comm_cost: 50.0, ..config.clone() };
    let mind = Mind::new(GoalPosterior::uniform(1), particles.clone(), config, 0);
    let sample: Vec<usize> = robot.belief.factors().iter().map(goma_core::Categorical::argmax).collect();
    let d = mind.decide(&view, &robot.belief, &sample, 1);
    match &d.utterance {
        Utterance::Share { factor, .. } => assert_eq!(*factor, plate, "shared the wrong sub-state: {:?}", d.utterance),
        other => panic!("expected a share of plate 31, got {other:?}; scores {:?}", d.scores),
    }
    // Nothing else is worth saying: every other candidate scores below 0 (None).
    for s in &d.scores {
        if s.utterance.factor() != Some(plate) && s.utterance != Utterance::None {
            assert!(s.reward < 0.0, "{:?} scored {}", s.utterance, s.reward);
        }
    }
    // When nothing is worth its cost, the optimizer says nothing.
    let pricey = Mind::new(GoalPosterior::uniform(1), particles, pricey_config, 0);
    let quiet = pricey.decide(&view, &robot.belief, &sample, 1);
    assert_eq!(quiet.utterance, Utterance::None);
    assert!(quiet.scores.iter().skip(1).all(|s| s.reward < 0.0));
    // Once the location is shared (the particles know it), GOMA goes quiet.
    let mut told = mind.clone();
    told.tell(plate, robot.belief.factor(plate).argmax());
    assert_eq!(told.decide(&view, &robot.belief, &sample, 2).utterance, Utterance::None);
}

#[test]
fn goma_is_deterministic_for_any_thread_count() {
    let ep = goma_envs::household::builtin_episodes().unwrap().remove(4);
    let cfg = goma_envs::household::agents::HouseholdConfig::default();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            goma_envs::household::run_episode(&ep, 4, goma_envs::household::HouseholdMethod::Goma, 0, 9, &cfg)
        })
    };
    let (a, la) = run(1);
    let (b, lb) = run(2);
    assert_eq!(a, b);
    let msgs =
        |l: &[goma_envs::household::runner::HouseholdStepLog]| l.iter().map(|s| s.messages.clone()).collect::<Vec<_>>();
    assert_eq!(msgs(&la), msgs(&lb));
}

#[test]
fn utterances_round_trip_through_the_household_vocabulary() {
    use goma_envs::household::goma::HouseholdVocabulary;
    let ep = load_episode(&common::tiny_episode_path()).unwrap();
    let layout = Layout::new(&ep.graph, &goal_classes());
    let vocab = HouseholdVocabulary { layout: &layout };
    let plate = layout.object_of_node(30).unwrap();
    let fridge = layout.place_of_node(21).unwrap();
    let share = Utterance::Share { factor: plate, value: goma_core::Categorical::delta(layout.domain(), fridge) };
    assert_eq!(share.symbolic(&vocab), "share_info inside_plate_30_21");
    assert_eq!(Utterance::parse(&share.symbolic(&vocab), &vocab).unwrap(), share);
    let ask = Utterance::Request { factor: plate };
    assert_eq!(ask.symbolic(&vocab), "ask_info plate_30");
    assert_eq!(Utterance::parse("ask_info plate_30", &vocab).unwrap(), ask);
    assert_eq!(Utterance::parse("none", &vocab).unwrap(), Utterance::None);
    for bad in ["ask_info plate_99", "share_info inside_plate_30_99", "yell plate_30", "ask_info fork_30"] {
        assert!(Utterance::parse(bad, &vocab).is_err(), "{bad} parsed");
    }
}

/// The posterior probability that the human's goal has a predicate of `class`.
fn class_marginal(a: &goma_envs::household::assistant::Helper, class: &str) -> f64 {
    let mind = a.mind.as_ref().expect("a mind after the request");
    a.goal_space
        .goals
        .iter()
        .zip(mind.goals().probs())
        .filter(|(g, _)| g.iter().any(|p| p.class == class))
        .map(|(_, p)| p)
        .sum()
}

/// An assistant in the tiny kitchen that has heard the request for one fork on the table.
fn assistant_asked_for_a_fork() -> (goma_envs::household::SceneGraph, Layout, goma_envs::household::assistant::Helper) {
    use goma_envs::household::agents::HouseholdConfig;
    use goma_envs::household::assistant::Helper;
    use goma_envs::household::Message;
    let graph = load_episode(&common::tiny_episode_path()).unwrap().graph;
    let layout = Layout::new(&graph, &goal_classes());
    let config = HouseholdConfig::default();
    let mut a = Helper::new(&layout, &graph, config.clone(), &[], 7);
    a.hear(&layout, &graph, &Message::RequestHelp(vec![fork_on_table(1)]), &config.goma);
    (graph, layout, a)
}

fn on_table(class: &str, count: u32) -> goma_envs::household::Predicate {
    use goma_envs::household::goal::PlaceRelation;
    goma_envs::household::Predicate { relation: PlaceRelation::On, class: class.into(), target: 20, count }
}

fn fork_on_table(count: u32) -> goma_envs::household::Predicate {
    on_table("cutleryfork", count)
}

#[test]
fn goal_inference_learns_from_the_request_and_from_a_grab_it_sees() {
    use goma_envs::household::graph::HUMAN_ID;
    use goma_envs::household::{execute, ScriptLine};

    let (mut graph, layout, mut a) = assistant_asked_for_a_fork();
    // The request is evidence: a human who names one predicate more likely wants one more thing
    // than three more, so each open class sits below the prior's conditional share.
    let before = class_marginal(&a, "plate");
    assert!(before > 0.0 && before < 0.9, "plate marginal after the request: {before}");
    // The human, at the open fridge, grabs plate 30: scored in the state it chose it in.
    for line in ["[walk] <fridge> (21)", "[open] <fridge> (21)"] {
        execute(&mut graph, HUMAN_ID, &ScriptLine::parse(line).unwrap()).unwrap();
    }
    let grab = ScriptLine::parse("[grab] <plate> (30)").unwrap();
    a.see_human_act(&layout, &graph, Some(21), &grab, 3);
    let after = class_marginal(&a, "plate");
    assert!(after > before + 0.05, "a seen grab of a plate raises its marginal: {before} -> {after}");
    let post: f64 = a.mind.as_ref().unwrap().goals().probs().iter().sum();
    assert!((post - 1.0).abs() < 1e-9);
}

#[test]
fn planner_memo_tells_a_known_location_from_a_guessed_one() {
    use goma_core::{Agent, GomaDomain};
    let ep = load_episode(&common::tiny_episode_path()).unwrap();
    let graph = &ep.graph;
    let layout = Layout::new(graph, &goal_classes());
    let mut robot = LocationBelief::uninformed(&layout);
    for (i, &o) in layout.objects.iter().enumerate() {
        robot.tell(i, layout.locate(graph, o).unwrap());
    }
    let sample: Vec<usize> = robot.belief.factors().iter().map(goma_core::Categorical::argmax).collect();
    // The same world, but plate 30 (in the closed fridge) only guessed there.
    let mut guessing = robot.belief.clone();
    guessing.set_factor(layout.object_of_node(30).unwrap(), robot.prior().clone());
    let mut goal = ep.goal.clone();
    goal.sort();
    let space = GoalSpace { goals: vec![goal], prior: vec![1.0] };
    let skip = vec![false; layout.objects.len()];
    let view = || HouseholdView {
        layout: &layout,
        graph,
        goal_space: &space,
        request: &[],
        robot_belief: &robot.belief,
        at: [None, None],
        prior: robot.prior(),
        h_max: 0.1,
        max_expansions: 400,
        skip: &skip,
        memo: PlanMemo::default(),
        at_next_walk: false,
    };
    let shared = view();
    let knowing = shared.action_values(Agent::Human, &robot.belief, &sample, 0);
    let guessed = shared.action_values(Agent::Human, &guessing, &sample, 0);
    assert_eq!(
        guessed,
        view().action_values(Agent::Human, &guessing, &sample, 0),
        "memo returned another input's values"
    );
    assert_ne!(knowing, guessed, "a guess costs more than a known location");
}

#[test]
fn an_assistant_that_can_fetch_nothing_delivers_what_it_holds_instead_of_wandering() {
    use goma_envs::household::graph::{ASSISTANT_ID, HUMAN_ID};
    use goma_envs::household::{execute, ScriptLine, Verb};

    let (mut graph, layout, mut a) = assistant_asked_for_a_fork();
    // The assistant puts the requested fork on the table and picks up the apple; the human holds
    // both plates.
    for (t, (who, line)) in [
        (ASSISTANT_ID, "[walk] <kitchencabinet> (22)"),
        (ASSISTANT_ID, "[open] <kitchencabinet> (22)"),
        (ASSISTANT_ID, "[grab] <cutleryfork> (32)"),
        (ASSISTANT_ID, "[walk] <kitchentable> (20)"),
        (ASSISTANT_ID, "[putback] <cutleryfork> (32) <kitchentable> (20)"),
        (HUMAN_ID, "[walk] <fridge> (21)"),
        (HUMAN_ID, "[open] <fridge> (21)"),
        (HUMAN_ID, "[grab] <plate> (30)"),
        (HUMAN_ID, "[walk] <cabinet> (24)"),
        (HUMAN_ID, "[open] <cabinet> (24)"),
        (HUMAN_ID, "[grab] <plate> (31)"),
        (ASSISTANT_ID, "[walk] <coffeetable> (23)"),
        (ASSISTANT_ID, "[grab] <apple> (33)"),
    ]
    .into_iter()
    .enumerate()
    {
        let line = ScriptLine::parse(line).unwrap();
        execute(&mut graph, who, &line).unwrap();
        if who == ASSISTANT_ID {
            a.acted(&line);
        }
        let t = u32::try_from(t).unwrap();
        a.perceive(&layout, &graph, Some(24).filter(|_| t >= 8), t);
    }
    // It believes the goal wants two plates (which only the human has) and, less likely, an apple.
    let mut plates = vec![fork_on_table(1), on_table("plate", 2)];
    let mut apple = vec![fork_on_table(1), on_table("apple", 1)];
    plates.sort();
    apple.sort();
    a.goal_space = GoalSpace { goals: vec![plates, apple], prior: vec![0.9, 0.1] };
    a.mind.as_mut().unwrap().replace_goals(GoalPosterior::from_weights(&[0.9, 0.1]).unwrap());
    let action = a.act(&layout, &graph).expect("it has something to do");
    assert_eq!(action.verb, Verb::Walk);
    assert_eq!(action.args[0].id, 20, "it should take the apple to the table, not search: {action}");
}

/// goma-value speaks where a share pays: built-in scenario 19 under the complementary
/// condition with the goal told (condition 1), run 0, at step 1 — the human's part is two
/// waterglasses it does not know are in the kitchen cabinet, the assistant does. Played out,
/// telling it saves the team at least 3 steps (the lower confidence bound), and it is said.
#[test]
fn goma_value_shares_where_the_play_outs_show_a_saving_of_three_steps() {
    use goma_envs::experiment::settings::Settings;
    use goma_envs::household::env::{AssistantPolicy, World};
    use goma_envs::household::runner::{run_episode_with, HouseholdMethod};
    let episodes = goma_envs::household::builtin::builtin_episodes().unwrap();
    let settings = Settings {
        knowledge: Some(goma_envs::household::agents::Knowledge::Complementary),
        known_goal: true,
        ..Settings::default()
    };
    let config = settings.household().unwrap();
    let mut at_step_one: Option<(World, AssistantPolicy)> = None;
    run_episode_with(&episodes[19], HouseholdMethod::GomaValue, 0, 0, &config, &mut |w, a| {
        if w.t == 1 {
            at_step_one = Some((w.clone(), a.clone()));
        }
    });
    let (world, mut policy) = at_step_one.expect("the episode reaches step 1");
    let (_, said) = policy.speak_and_act(&world);
    let symbolic: Vec<String> = said.iter().map(goma_envs::household::Message::symbolic).collect();
    assert_eq!(symbolic.len(), 1, "{symbolic:?}");
    assert!(symbolic[0].starts_with("share_info inside_waterglass"), "{symbolic:?}");
    let best = &policy.top_scores(1)[0];
    assert_eq!(best.utterance, symbolic[0]);
    assert!(best.score + 1.0 >= 3.0, "its saving's lower bound: {best:?}");
}
