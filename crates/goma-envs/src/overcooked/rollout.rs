//! Imagined kitchens and rollouts: how an agent judges *when* to start a hot item.
//!
//! An agent sees only its own room. Its picture of the whole kitchen ([`imagine_room`],
//! [`picture`]) keeps what it sees and rebuilds the other seat's room from a determinised sample
//! of its belief of that seat's progress ([`super::work::Stage`] per item): the room as it was
//! at the start, each item moved to where its sampled stage puts it (held in hand next to its
//! station, cooking on a stove, ready in hand or on a counter, on a pass-through counter or on
//! the dish), and whatever is missing from the dish (items already merged onto the plate out of
//! sight) on the plate. An agent with empty hands whose work has begun is pictured next to its
//! next fresh item (cold ones first), about to fetch it; an assembler whose own items are all
//! prepared is pictured plating, the plate (with what is already on it) in its hand. A believer
//! that has stood still for `w` steps on an unchanged sample pictures the other room played on
//! for `w` steps ([`picture_after`]):
//! the stage sample says nothing about progress *within* a stage, and a picture frozen between
//! stage changes made one more step of waiting look free for ever.
//!
//! `rollout` plays the rest of the episode on such a picture with
//! both agents following the *ungated* planner (no waiting for anyone) and returns when the
//! dish is delivered and the paper's cost of the rest (steps + coldness `Σ (L − L_i)`). The
//! planner's timing gate plays it twice, going on now and staying one step first, and waits
//! while the dish comes at the same step and the wait saves coldness ([`super::planner`]). A
//! wrong picture of the other room (what messages fix) shows up as coldness (started too
//! early) or as lost steps (started too late).

use super::agents::plates_passed;
use super::kitchen::{Action, Kitchen};
use super::level::{CellKind, Pos};
use super::object::{Item, ItemState, Object};
use super::planner::{action_values, best_action, Ctx};
use super::recipe::Ingredient;
use super::traffic::bumped;
use super::work::{Stage, WorkSplit};

/// The prepared form of `ingredient`, done at step `now` if cooked.
fn prepared(ingredient: Ingredient, hot: bool, now: u16) -> Object {
    let state = if hot { ItemState::Cooked { since: now } } else { ItemState::Chopped };
    Object::single(Item { ingredient, state })
}

/// A free cell of `kind` in `room` (shared or not, when `shared` says).
fn free_cell(k: &Kitchen, room: usize, kind: CellKind, shared: Option<bool>) -> Option<Pos> {
    let rs = k.rooms();
    k.layout()
        .cells_of_kind(kind)
        .iter()
        .copied()
        .filter(|&p| rs.in_room(p, room) && k.object_at(p).is_none())
        .find(|&p| shared.is_none_or(|s| rs.is_shared(p) == s))
}

fn stand_next_to(k: &mut Kitchen, seat: usize, target: Pos) {
    let room = k.rooms().room_of_floor(k.agents()[seat].pos);
    if let Some(q) = target.neighbours().find(|&q| {
        k.layout().is_walkable(q) && k.rooms().room_of_floor(q) == room && k.agent_at(q).is_none_or(|a| a == seat)
    }) {
        let _ = k.set_agent_pos(seat, q);
    }
}

/// The cells of `room` that hold objects and are not pass-through counters (what only the
/// room's agent sees).
fn private_cells(k: &Kitchen, room: usize) -> Vec<Pos> {
    let rs = k.rooms();
    rs.cells(room)
        .iter()
        .copied()
        .filter(|&p| !rs.is_shared(p) && k.layout().kind(p).is_some_and(CellKind::holds_objects))
        .collect()
}

/// Rebuild seat `seat`'s room of `k` from `sample` (one stage index per task item; only the
/// seat's own items are read): its cells that are not pass-through counters as at the start,
/// the seat's agent at its start with empty hands, then each of its items where its stage puts
/// it. A non-assembler's assembled items go on a free pass-through counter when
/// `place_passed` (else they are taken to be on the counters or the plate already). Last, when
/// `seat` is the assembler, ingredients the pending dishes need that are nowhere in the kitchen
/// are put on its plate.
pub fn imagine_room(k: &mut Kitchen, plan: &WorkSplit, seat: usize, sample: &[usize], place_passed: bool) {
    let start = Kitchen::from_layout(std::sync::Arc::clone(k.layout_arc()));
    let room = start.room_of_agent(seat);
    let now = k.step_count();
    for p in private_cells(k, room) {
        let _ = k.set_object(p, start.object_at(p).copied());
    }
    let _ = k.set_holding(seat, None);
    if k.agent_at(start.agents()[seat].pos).is_none_or(|a| a == seat) {
        let _ = k.set_agent_pos(seat, start.agents()[seat].pos);
    }
    let assembler = seat == plan.assembler;
    let stage_of = |j: usize| sample.get(j).copied().unwrap_or(0);
    let mut hands_free = true;
    for j in plan.items_of(seat) {
        let it = &plan.items[j];
        let stage = Stage::from_index(stage_of(j)).unwrap_or(Stage::Assembled);
        if stage == Stage::Fresh {
            continue;
        }
        let _ = k.set_object(it.source, None);
        let hot = it.is_hot();
        let station = if hot { CellKind::Stove } else { CellKind::CuttingBoard };
        match stage {
            Stage::Held | Stage::Ready if hands_free && !(assembler && stage == Stage::Ready) => {
                hands_free = false;
                let obj =
                    if stage == Stage::Held { Object::fresh(it.ingredient) } else { prepared(it.ingredient, hot, now) };
                let _ = k.set_holding(seat, Some(obj));
                if stage == Stage::Held {
                    if let Some(s) = free_cell(k, room, station, None) {
                        stand_next_to(k, seat, s);
                    }
                }
            }
            Stage::Held => {
                let _ = k.set_object(it.source, Some(Object::fresh(it.ingredient)));
            }
            Stage::Cooking if hot => {
                let left = (plan.cook_time / 2).max(1);
                let cooking = Object::single(Item { ingredient: it.ingredient, state: ItemState::Cooking { left } });
                match free_cell(k, room, CellKind::Stove, None) {
                    Some(s) => {
                        let _ = k.set_object(s, Some(cooking));
                    }
                    None => {
                        let _ = k.set_object(it.source, Some(prepared(it.ingredient, hot, now)));
                    }
                }
            }
            Stage::Assembled if assembler || !place_passed => {}
            Stage::Assembled => {
                if let Some(c) = free_cell(k, room, CellKind::Counter, Some(true)) {
                    let _ = k.set_object(c, Some(prepared(it.ingredient, hot, now)));
                }
            }
            _ => {
                let c = free_cell(k, room, CellKind::Counter, Some(false)).unwrap_or(it.source);
                let _ = k.set_object(c, Some(prepared(it.ingredient, hot, now)));
            }
        }
    }
    // Hands free but work begun: it is about to fetch its next fresh item (cold ones first).
    let begun = plan.items_of(seat).any(|j| stage_of(j) > 0);
    if hands_free && begun {
        let next = plan.items_of(seat).filter(|&j| stage_of(j) == 0).min_by_key(|&j| (plan.items[j].is_hot(), j));
        if let Some(j) = next {
            stand_next_to(k, seat, plan.items[j].source);
        }
    }
    if assembler {
        fill_plate(k, plan, room, now);
        // Plating: with all its own items prepared, the assembler goes round with the plate in
        // hand (as its planner does), so the plate is pictured there rather than at its source.
        let plating = plan.items_of(seat).all(|j| stage_of(j) >= Stage::Ready as usize);
        if plating && hands_free {
            let rs = k.rooms();
            let plate =
                k.objects().iter().find(|(p, o)| o.has_plate() && rs.in_room(*p, room) && !rs.is_shared(*p)).copied();
            if let Some((p, o)) = plate {
                let _ = k.set_object(p, None);
                let _ = k.set_holding(seat, Some(o));
            }
        }
    }
}

/// Put on a plate of `room` every task item whose ingredient is nowhere in `k` (merged onto the
/// dish out of the believer's sight).
pub(crate) fn fill_plate(k: &mut Kitchen, plan: &WorkSplit, room: usize, now: u16) {
    let mut present: Vec<Ingredient> =
        k.all_objects().flat_map(|(_, o)| o.items().iter().map(|i| i.ingredient)).collect();
    let delivered: Vec<usize> = k.delivered().iter().map(|d| d.index).collect();
    for it in plan.items.iter().filter(|it| !delivered.contains(&it.dish)) {
        if let Some(i) = present.iter().position(|&g| g == it.ingredient) {
            present.remove(i);
            continue;
        }
        let item = prepared(it.ingredient, it.is_hot(), now);
        let plate = k
            .objects()
            .iter()
            .find(|(p, o)| o.has_plate() && k.rooms().in_room(*p, room) && o.merged(&item).is_some())
            .map(|(p, o)| (*p, o.merged(&item)));
        match plate {
            Some((p, merged)) => {
                let _ = k.set_object(p, merged);
            }
            None => {
                if let Some(c) = free_cell(k, room, CellKind::Counter, Some(false)) {
                    let _ = k.set_object(c, Some(item));
                }
            }
        }
    }
}

/// Seat `believer`'s picture of `kitchen`: what it sees as it is, the other seat's room rebuilt
/// from `sample` ([`imagine_room`]).
pub fn picture(kitchen: &Kitchen, plan: &WorkSplit, believer: usize, sample: &[usize]) -> Kitchen {
    picture_after(kitchen, plan, believer, sample, 0)
}

/// [`picture`] with the other seat's room played on for `waited` steps: the believer has been
/// waiting that long on an unchanged belief, and the other agent has not stood still meanwhile
/// (without this, a believer waiting on a picture that does not change would find one more
/// step of waiting free for ever).
pub fn picture_after(kitchen: &Kitchen, plan: &WorkSplit, believer: usize, sample: &[usize], waited: u16) -> Kitchen {
    let mut k = kitchen.clone();
    if kitchen.num_agents() > 1 {
        let other = 1 - believer.min(1);
        imagine_room(&mut k, plan, other, sample, false);
        if waited > 0 {
            fast_forward(&mut k, plan, other, waited);
        }
    }
    k
}

/// Play seat `seat` alone (the other standing still) for `steps` steps on a copy of `k`, and
/// put what that did to the seat's room (its cells that are not pass-through counters, its
/// position and hands) into `k`; everything else of `k` is left as it is.
fn fast_forward(k: &mut Kitchen, plan: &WorkSplit, seat: usize, steps: u16) {
    let mut sim = k.clone();
    let ctx = Ctx::default();
    let mut actions = vec![Action::Stay; sim.num_agents()];
    for _ in 0..steps {
        if sim.is_done() {
            break;
        }
        actions[seat] = best_action(&action_values(&sim, plan, seat, &ctx));
        sim.step(&actions);
    }
    for p in private_cells(k, k.room_of_agent(seat)) {
        let _ = k.set_object(p, sim.object_at(p).copied());
    }
    let me = sim.agents()[seat];
    let _ = k.set_holding(seat, me.holding);
    if k.agent_at(me.pos).is_none_or(|a| a == seat) {
        let _ = k.set_agent_pos(seat, me.pos);
    }
}

/// How a rollout ended: every dish delivered after `steps` more steps, with the paper's cost of
/// those steps, `steps + coldness`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rollout {
    /// Steps until the last dish was delivered.
    pub steps: u16,
    /// `steps` plus the delivered dishes' coldness.
    pub cost: f64,
}

/// Play `world` to its end with both agents on the ungated planner, seat `first_stay` (if any)
/// staying in the first step; `None` if a dish is missing at the step limit. `plates` are the
/// plates each seat passed so far, `order` a seat and its preference order of items (the other
/// plays in index order).
pub(crate) fn rollout(
    world: &Kitchen,
    plan: &WorkSplit,
    first_stay: Option<usize>,
    plates: [usize; 2],
    order: (usize, &[usize]),
) -> Option<Rollout> {
    let mut k = world.clone();
    let n = k.num_agents();
    let start = k.step_count();
    let mut ctxs: Vec<Ctx> = (0..n)
        .map(|s| Ctx {
            world: None,
            plates_sent: plates[s.min(1)],
            order: if s == order.0 { order.1.to_vec() } else { Vec::new() },
            bumped: false,
        })
        .collect();
    let mut actions = vec![Action::Stay; n];
    let mut first = true;
    while !k.is_done() {
        for (s, a) in actions.iter_mut().enumerate() {
            *a = if first && first_stay == Some(s) {
                Action::Stay
            } else {
                best_action(&action_values(&k, plan, s, &ctxs[s]))
            };
        }
        first = false;
        let out = k.step(&actions);
        for (s, ctx) in ctxs.iter_mut().enumerate() {
            ctx.plates_sent += plates_passed(&k, &out.events, s);
            ctx.bumped = bumped(&out.events, s);
        }
    }
    k.all_delivered().then(|| {
        let steps = k.step_count() - start;
        Rollout { steps, cost: f64::from(steps) + f64::from(k.coldness()) }
    })
}
