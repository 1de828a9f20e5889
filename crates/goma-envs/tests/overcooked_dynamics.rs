//! Scripted action sequences on small inline levels: each rule of the kitchen's dynamics.

mod common;

use common::scripts::actions;
use goma_envs::overcooked::{
    Action, CollisionKind, Event, Ingredient, Item, ItemState, Kitchen, Level, Object, Pos, Recipe,
};

fn kitchen(text: &str, agents: usize) -> Kitchen {
    let level = Level::parse(text, "inline").unwrap_or_else(|e| panic!("{e}"));
    Kitchen::new(&level, agents).unwrap()
}

fn run(k: &mut Kitchen, script: &str) -> Vec<Vec<Event>> {
    actions(script).into_iter().map(|a| k.step(&[a]).events).collect()
}

const TINY: &str = "-t-\n/ *\n-p-\n\nSimpleTomato\n\n1 1\n";

#[test]
fn chopping_happens_in_hand_in_one_step() {
    let mut k = kitchen(TINY, 1);
    let ev = run(&mut k, "U");
    assert!(matches!(ev[0][..], [Event::Picked { agent: 0, .. }]), "{ev:?}");
    let ev = run(&mut k, "L");
    assert_eq!(ev[0], vec![Event::Chopped { agent: 0, at: Pos::new(0, 1), ingredient: Ingredient::Tomato }]);
    let a = k.agents()[0];
    assert_eq!(a.pos, Pos::new(1, 1), "interacting does not move");
    assert_eq!(a.holding, Some(Object::single(Item { ingredient: Ingredient::Tomato, state: ItemState::Chopped })));
    assert!(k.object_at(Pos::new(0, 1)).is_none(), "the board stays empty");
    // Chopping again does nothing to a chopped tomato: it is put down on the board instead.
    let ev = run(&mut k, "L");
    assert!(matches!(ev[0][..], [Event::Put { .. }]), "{ev:?}");
}

#[test]
fn fresh_ingredients_do_not_merge_and_dishes_deliver_only_when_finished() {
    let mut k = kitchen(TINY, 1);
    // Fresh tomato onto the plate: no merge. Delivering it: nothing.
    let ev = run(&mut k, "U D R");
    assert!(ev[1].is_empty() && ev[2].is_empty(), "{ev:?}");
    assert!(k.agents()[0].holding.is_some_and(|o| o.as_single().is_some()));
    // Chop, then merge onto the plate in hand, then deliver: the episode ends.
    let ev = run(&mut k, "L D");
    assert!(matches!(ev[1][..], [Event::Merged { .. }]), "{ev:?}");
    let held = k.agents()[0].holding.unwrap();
    assert!(held.has_plate() && held.is_dish(Recipe::SimpleTomato), "{held}");
    assert!(k.object_at(Pos::new(1, 2)).is_none(), "the merge took the plate off the counter");
    assert!(!k.is_done());
    let out = k.step(&[Action::Right]);
    assert!(out.done && k.is_done() && k.all_delivered());
    assert!(matches!(out.events[..], [Event::Delivered { agent: 0, .. }]), "{:?}", out.events);
    assert_eq!(k.step_count(), 6);
    assert_eq!(k.delivered()[0].step, 6);
    assert!(k.agents()[0].holding.is_none());
    // After the end nothing changes.
    let before = k.clone();
    let out = k.step(&[Action::Left]);
    assert!(out.done && out.events.is_empty());
    assert_eq!(k, before);
}

/// Beef and potato to cook (two stoves), parsley to chop; cook time 3.
const STEAK: &str = "\
-fSaS-
y    /
-p-*--

SteakFries

1 1
4 1

[legend]
f beef
a potato
y parsley

[cook_time]
3
";

#[test]
fn cooking_takes_cook_time_steps_and_stamps_when_done() {
    let mut k = kitchen(STEAK, 1);
    let stove = Pos::new(2, 0);
    run(&mut k, "U R");
    let ev = run(&mut k, "U");
    assert!(ev[0].contains(&Event::StartedCooking { agent: 0, at: stove, ingredient: Ingredient::Beef }), "{ev:?}");
    assert_eq!(k.object_at(stove).unwrap().items()[0].state, ItemState::Cooking { left: 3 });
    // Put in step 3: cooking during steps 4, 5, 6; a cooking item cannot be taken.
    let ev = run(&mut k, "U S");
    assert!(ev.iter().all(Vec::is_empty), "{ev:?}");
    assert!(k.object_at(stove).unwrap().is_cooking());
    let ev = run(&mut k, "S");
    assert_eq!(ev[0], vec![Event::Cooked { at: stove, ingredient: Ingredient::Beef }]);
    assert_eq!(k.step_count(), 6);
    let beef = *k.object_at(stove).unwrap();
    assert_eq!(beef.items()[0].hot_since(), Some(6), "L_i is the step it finished");
    // Picked up and carried, it keeps its stamp.
    run(&mut k, "U L");
    assert_eq!(k.agents()[0].holding.unwrap().items()[0].hot_since(), Some(6));
    // A fresh choppable on a stove does not cook.
    let mut k = kitchen(STEAK, 1);
    run(&mut k, "L R U");
    let o = k.object_at(stove).unwrap();
    assert_eq!(o.items()[0].state, ItemState::Fresh, "{o}");
}

#[test]
fn coldness_is_delivery_step_minus_done_step_summed_over_cooked_items() {
    let mut k = kitchen(STEAK, 1);
    let mut done_at = Vec::new();
    // beef on stove (2,0) in step 3, potato on stove (4,0) in step 7, parsley chopped, plate,
    // beef, potato, deliver in step 26.
    let script = "U R U R U R U L L L L R R R R L L L D R U R R U L D";
    for (t, a) in actions(script).into_iter().enumerate() {
        let out = k.step(&[a]);
        for e in &out.events {
            if let Event::Cooked { .. } = e {
                done_at.push(t as u16 + 1);
            }
        }
    }
    assert_eq!(done_at, vec![6, 10], "beef put in step 3 and potato in step 7 cook for 3 steps");
    assert!(k.all_delivered(), "{k}");
    let l = k.step_count();
    assert_eq!(l, 26);
    let dish = k.delivered()[0];
    assert_eq!(dish.recipe, Recipe::SteakFries);
    assert_eq!(dish.coldness, u32::from((l - 6) + (l - 10)));
    assert_eq!(k.coldness(), 36);
}

#[test]
fn merging_builds_a_dish_in_any_order() {
    let mut k = kitchen(STEAK, 1);
    // Chop the parsley and put it back on its counter; pick the plate up; walk the plate into
    // the parsley: the plate in hand takes it.
    run(&mut k, "L R R R R");
    assert_eq!(k.agents()[0].holding.unwrap().items()[0].state, ItemState::Chopped);
    let ev = run(&mut k, "L L L L D");
    assert!(matches!(ev[3][..], [Event::Put { .. }]) && matches!(ev[4][..], [Event::Picked { .. }]), "{ev:?}");
    let ev = run(&mut k, "L");
    let Event::Merged { object, at, .. } = ev[0][0] else { panic!("{ev:?}") };
    assert_eq!(at, Pos::new(0, 1));
    assert!(object.has_plate() && object.items().len() == 1);
    assert!(k.object_at(at).is_none());
    // A second plate-less prepared item merges too, and the result is canonical.
    let a = Object::single(Item { ingredient: Ingredient::Potato, state: ItemState::Cooked { since: 2 } });
    let b = Object::single(Item { ingredient: Ingredient::Parsley, state: ItemState::Chopped });
    assert_eq!(a.merged(&b), b.merged(&a));
}

const OPEN: &str = "-t----\n/    *\n-    -\n-p----\n\nSimpleTomato\n\n1 1\n3 1\n2 1\n";

#[test]
fn two_agents_moving_into_the_same_cell_both_stay() {
    let mut k = kitchen(OPEN, 2);
    let out = k.step(&[Action::Right, Action::Left]);
    assert_eq!(out.events, vec![Event::Collision { agents: [0, 1], kind: CollisionKind::SameCell }]);
    assert_eq!((k.agents()[0].pos, k.agents()[1].pos), (Pos::new(1, 1), Pos::new(3, 1)));
    // Moving into a cell where an agent stands still is blocked too.
    let mut k = kitchen(OPEN, 3);
    k.step(&[Action::Stay, Action::Stay, Action::Left]);
    assert_eq!(k.agents()[2].pos, Pos::new(2, 1));
}

#[test]
fn swapping_agents_both_stay_but_following_is_allowed() {
    let mut k = kitchen(OPEN, 3);
    // Agents 0 (1,1) and 2 (2,1) swap: both stay.
    let out = k.step(&[Action::Right, Action::Stay, Action::Left]);
    assert_eq!(out.events, vec![Event::Collision { agents: [0, 2], kind: CollisionKind::Swap }]);
    assert_eq!((k.agents()[0].pos, k.agents()[2].pos), (Pos::new(1, 1), Pos::new(2, 1)));
    // Agent 0 follows agent 2 into the cell it leaves: both move.
    let out = k.step(&[Action::Right, Action::Down, Action::Down]);
    assert!(out.events.is_empty(), "{:?}", out.events);
    assert_eq!(k.agents()[0].pos, Pos::new(2, 1));
    assert_eq!(k.agents()[2].pos, Pos::new(2, 2));
    assert_eq!(k.agents()[1].pos, Pos::new(3, 2));
}

/// Two one-cell rooms joined by a door and nothing else.
const DOOR: &str = "-t-p-\n/ D *\n-----\n\nSimpleTomato\n\n1 1\n3 1\n";

#[test]
fn a_door_is_a_wall_in_team_play_and_floor_alone() {
    let mut team = kitchen(DOOR, 2);
    assert_eq!(team.rooms().count(), 2);
    assert!(team.rooms().is_shared(Pos::new(2, 1)));
    let out = team.step(&[Action::Right, Action::Left]);
    assert!(out.events.is_empty());
    assert_eq!(team.agents()[0].pos, Pos::new(1, 1));
    assert_eq!(team.agents()[1].pos, Pos::new(3, 1));
    // Holding something, the door still takes nothing.
    team.step(&[Action::Up, Action::Up]);
    let out = team.step(&[Action::Right, Action::Left]);
    assert!(out.events.is_empty(), "{:?}", out.events);
    assert!(team.agents()[0].holding.is_some());

    let mut solo = kitchen(DOOR, 1);
    assert_eq!(solo.rooms().count(), 1);
    run(&mut solo, "R");
    assert_eq!(solo.agents()[0].pos, Pos::new(2, 1));
    run(&mut solo, "R");
    assert_eq!(solo.agents()[0].pos, Pos::new(3, 1));
    // Alone, the agent can do everything: plate, tomato, chop, merge, deliver.
    run(&mut solo, "L L U L R R U R");
    assert!(solo.all_delivered(), "{solo}");
}

/// Two rooms with a two-cell divider of pass-through counters.
const ROOMS: &str = "-t---p-\n/  -  *\n-  -  -\n-------\n\nSimpleTomato\n\n1 1\n4 1\n";

#[test]
fn observation_shows_the_own_room_and_shared_counters_only() {
    let mut k = kitchen(ROOMS, 2);
    let divider = Pos::new(3, 1);
    let obs0 = k.observe(0);
    assert_eq!(obs0.room, k.room_of_agent(0));
    assert_ne!(k.room_of_agent(0), k.room_of_agent(1));
    assert!(obs0.sees(divider) && obs0.sees(Pos::new(1, 0)) && obs0.sees(Pos::new(0, 1)));
    assert!(!obs0.sees(Pos::new(5, 0)) && !obs0.sees(Pos::new(4, 1)) && !obs0.sees(Pos::new(6, 1)));
    assert_eq!(obs0.objects.len(), 1, "the tomato, not the plate: {obs0:?}");
    assert!(obs0.agent(1).is_none() && obs0.agent(0).is_some());
    // Agent 1 takes the plate in its room: agent 0's view does not change (but for the step).
    k.step(&[Action::Stay, Action::Right]);
    k.step(&[Action::Stay, Action::Up]);
    let mut later = k.observe(0);
    later.step = obs0.step;
    assert_eq!(later, obs0);
    assert!(k.observe(1).holding().is_some_and(|o| o.is_empty_plate()));
    // Agent 1 puts it on the divider: now both see it.
    k.step(&[Action::Stay, Action::Left]);
    k.step(&[Action::Stay, Action::Left]);
    assert!(k.observe(0).object_at(divider).is_some_and(Object::is_empty_plate));
    assert!(k.observe(1).object_at(divider).is_some_and(Object::is_empty_plate));
    assert!(k.observe(0).agent(1).is_none(), "the other agent stays hidden");
}

#[test]
fn interactions_run_in_agent_order() {
    let mut k = kitchen(ROOMS, 2);
    k.set_object(Pos::new(3, 1), Some(Object::plate())).unwrap();
    k.set_agent_pos(0, Pos::new(2, 1)).unwrap();
    let out = k.step(&[Action::Right, Action::Left]);
    assert!(matches!(out.events[..], [Event::Picked { agent: 0, .. }]), "{:?}", out.events);
    assert!(k.agents()[0].holding.is_some() && k.agents()[1].holding.is_none());
}

#[test]
fn the_episode_ends_at_the_step_limit() {
    let mut k = kitchen(TINY, 1);
    for _ in 0..99 {
        assert!(!k.step(&[Action::Stay]).done);
    }
    assert!(k.step(&[Action::Stay]).done);
    assert_eq!(k.step_count(), 100);
    assert!(!k.all_delivered());
}

#[test]
fn states_hash_by_content() {
    use std::collections::HashSet;
    let mut a = kitchen(TINY, 1);
    let b = a.clone();
    let mut set = HashSet::new();
    set.insert(b.clone());
    assert!(set.contains(&a));
    a.step(&[Action::Up]);
    assert!(!set.contains(&a));
    a.reset();
    assert!(set.contains(&a), "reset gives back the start");
}
