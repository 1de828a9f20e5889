//! The planner every Overcooked agent uses: sub-task sequencing over what its room holds, moves
//! by breadth-first search on the grid, and costs-to-go of all five actions (`Q(a) = 1 + cost of
//! the best plan after a`) for Boltzmann policies.
//!
//! **Sub-tasks**, from what the agent sees in its own room (see [`super::work`] for who does
//! what): pick up a fresh ingredient it processes (or passes on), chop it on an empty board or
//! put it on an empty stove, bring prepared ingredients (and plates, when the assembler's room
//! has none) to the pass-through counter that gets them to the delivery soonest. The assembler
//! sets its prepared ingredients (and its plate) down near the delivery while it still has fresh
//! work, then collects everything with the plate in hand and delivers; waiting for a passed plate
//! it stands beside the pass counter nearest the delivery. Order: a finished dish first, then
//! (not the assembler) prepared items to pass on, then fresh work — cold (chopped) before hot in
//! a team, since a hot item done before the cold work would wait through it; alone, hot first so
//! it cooks while the agent works — then a cooked item blocking a needed stove, then plating.
//!
//! **Timing, the paper's point.** A cooked item cools from the step it is done until delivery,
//! so starting a hot item is gated, both when fetching it and when putting it on the stove
//! (`Intent::Gate`). The agent plays the rest of the episode on its picture of the kitchen
//! ([`Ctx::world`]: its own room as it is, the other room from its belief, see
//! [`super::rollout`]) with both agents on the ungated planner, twice: going on now, and
//! staying one step first. If both deliver the dish at the same step, waiting is free and the
//! coldness it saves is the *gain* of waiting; while that is positive `Q(stay)` is the best
//! move's `Q` minus the gain, so the agent waits until starting the item no longer finishes it
//! before it can be used. If waiting delays the dish the agent goes on — and it also goes on
//! when the two continuations deliver at different steps for another reason (a one-step
//! shift can send the greedy continuation down another route); counting such route artefacts
//! as gains made both agents wait for each other. With a true picture the agents wait exactly
//! as long as it pays; a wrong picture of the other room shows up as coldness (started too
//! early) or as lost steps (started too late), which is what messages can fix. The gate opens
//! unconditionally after `GATE_DEADLINE` (60) steps, and without
//! a picture (alone, or inside a rollout) there is no gate.

use super::kitchen::{Action, Kitchen};
use super::level::{CellKind, Pos};
use super::object::{ItemState, Object};
use super::recipe::{Ingredient, Process};
use super::rollout::rollout;
use super::traffic;
use super::work::WorkSplit;

/// Step from which hot items are started without waiting.
pub(crate) const GATE_DEADLINE: u16 = 60;

/// Extra cost of an action that would interact with something other than the planned target.
const HARM: f64 = 3.0;

/// What the planner needs beyond the kitchen: the agent's picture of the other room.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Ctx {
    /// The agent's picture of the whole kitchen ([`super::rollout::picture`]): its own room as
    /// it is, the other from its belief. `None`: no timing gate (alone, or inside a rollout).
    pub world: Option<Kitchen>,
    /// Plates this agent has passed so far.
    pub plates_sent: usize,
    /// Preference order of the agent's items (indices into [`WorkSplit::items`]); items not
    /// listed come after, by index.
    pub order: Vec<usize>,
    /// Whether the agent's move collided last step with the move of an agent of higher
    /// priority in its room ([`super::traffic::bumped`]).
    pub bumped: bool,
}

/// What the agent is about to do.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Intent {
    /// Walk next to `target` and interact with it.
    Interact {
        /// The cell.
        target: Pos,
    },
    /// Walk onto the floor cell `cell` and wait there.
    Stand {
        /// The cell.
        cell: Pos,
    },
    /// Fetching a hot item (or putting it on the stove) now costs `gain` more coldness than
    /// waiting a step first, and waiting does not delay the dish.
    Gate {
        /// Cost saved by waiting one step.
        gain: f64,
    },
    /// Nothing useful to do now.
    Wait,
}

struct View<'a> {
    k: &'a Kitchen,
    plan: &'a WorkSplit,
    seat: usize,
    room: usize,
    dist: Vec<Option<u16>>,
}

impl View<'_> {
    fn in_room(&self, p: Pos) -> bool {
        self.k.rooms().in_room(p, self.room)
    }
    fn reach(&self, target: Pos) -> Option<u16> {
        let layout = self.k.layout();
        target
            .neighbours()
            .filter(|&q| layout.is_walkable(q))
            .filter_map(|q| layout.level().index(q).and_then(|i| self.dist[i]))
            .min()
    }
    fn objects(&self) -> impl Iterator<Item = (Pos, Object)> + '_ {
        self.k.objects().iter().filter(|(p, _)| self.in_room(*p)).copied()
    }
    fn nearest(&self, cells: impl Iterator<Item = Pos>) -> Option<Pos> {
        cells.filter_map(|p| self.reach(p).map(|d| (d, p))).min().map(|(_, p)| p)
    }
    fn free(&self, kind: CellKind, shared: Option<bool>) -> Option<Pos> {
        let rs = self.k.rooms();
        self.nearest(
            self.k
                .layout()
                .cells_of_kind(kind)
                .iter()
                .copied()
                .filter(|&p| self.in_room(p) && self.k.object_at(p).is_none())
                .filter(|&p| shared.is_none_or(|s| rs.is_shared(p) == s)),
        )
    }
    fn can_process(&self, ing: Ingredient) -> bool {
        let kind = match ing.process() {
            Process::Chop => CellKind::CuttingBoard,
            Process::Cook => CellKind::Stove,
        };
        self.k.layout().cells_of_kind(kind).iter().any(|&p| self.in_room(p))
    }
    fn is_assembler(&self) -> bool {
        self.seat == self.plan.assembler || self.k.num_agents() == 1
    }
    /// Whether the assembler is another agent of this agent's room.
    fn assembler_here(&self) -> bool {
        !self.is_assembler() && self.k.room_of_agent(self.plan.assembler.min(self.k.num_agents() - 1)) == self.room
    }
    /// Where a prepared item (or plate) goes for the assembler: a pass-through counter when
    /// the assembler is in another room, the free counter nearest the delivery when it is in
    /// this one (for it to collect).
    fn hand_over(&self) -> Option<Pos> {
        if self.assembler_here() {
            self.staging()
        } else {
            self.pass_cell()
        }
    }
    /// Whether other agents stand in this agent's room.
    fn has_mates(&self) -> bool {
        !traffic::mates(self.k, self.seat).is_empty()
    }
    /// Whether `obj` could still become a pending dish (its ingredients fit one).
    fn fits(&self, obj: &Object) -> bool {
        self.k.pending().any(|(_, r)| {
            let mut need: Vec<Ingredient> = r.ingredients().to_vec();
            obj.items().iter().all(|i| need.iter().position(|&n| n == i.ingredient).map(|k| need.remove(k)).is_some())
        })
    }
    fn needed(&self, ing: Ingredient) -> bool {
        self.k.pending().any(|(_, r)| r.ingredients().contains(&ing))
    }
    /// The free pass-through counter that gets an object to the delivery soonest: the agent's
    /// walk there plus the assembler's walk from it to the delivery window.
    fn pass_cell(&self) -> Option<Pos> {
        if self.k.num_agents() == 1 {
            return None;
        }
        let rs = self.k.rooms();
        self.k
            .layout()
            .cells_of_kind(CellKind::Counter)
            .iter()
            .copied()
            .filter(|&p| self.in_room(p) && rs.is_shared(p) && self.k.object_at(p).is_none())
            .filter_map(|p| self.reach(p).map(|d| (f64::from(d) + self.plan.downstream(p), p)))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
            .map(|(_, p)| p)
    }
    /// Where the assembler parks its plate: the free counter (not a pass-through one) nearest
    /// the delivery window, so collecting and delivering later is short.
    fn staging(&self) -> Option<Pos> {
        let layout = self.k.layout();
        let deliveries: Vec<Pos> =
            layout.cells_of_kind(CellKind::Delivery).iter().copied().filter(|&p| self.in_room(p)).collect();
        let rs = self.k.rooms();
        layout
            .cells_of_kind(CellKind::Counter)
            .iter()
            .copied()
            .filter(|&p| {
                self.in_room(p) && !rs.is_shared(p) && self.k.object_at(p).is_none() && self.reach(p).is_some()
            })
            .min_by_key(|&p| (deliveries.iter().map(|&d| d.manhattan(p)).min().unwrap_or(0), self.reach(p), p))
            .or_else(|| self.free(CellKind::Counter, None))
            .filter(|_| self.k.num_agents() > 1)
            .or_else(|| self.free(CellKind::Counter, Some(false)).or_else(|| self.free(CellKind::Counter, None)))
    }

    /// Where to wait for a plate the other room passes: beside the free pass-through counter
    /// nearest the delivery.
    fn plate_arrival(&self) -> Intent {
        if !self.plan.plates_passed || self.k.num_agents() == 1 {
            return Intent::Wait;
        }
        let rs = self.k.rooms();
        let best = rs
            .shared()
            .iter()
            .copied()
            .filter(|&p| {
                self.in_room(p) && self.k.object_at(p).is_none() && self.k.layout().kind(p) == Some(CellKind::Counter)
            })
            .map(|p| (self.plan.downstream(p), p))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let side = best.and_then(|(_, p)| p.neighbours().find(|&q| rs.room_of_floor(q) == Some(self.room)));
        side.map_or(Intent::Wait, |cell| Intent::Stand { cell })
    }

    /// Fresh ingredients on this room's cells this agent should pick up (to process or pass).
    fn fresh_work(&self) -> Vec<(Pos, Ingredient)> {
        let rs = self.k.rooms();
        let shared_room = self.has_mates();
        self.objects()
            .filter_map(|(p, o)| {
                let i = o.as_single()?;
                (i.state == ItemState::Fresh && self.needed(i.ingredient)).then_some((p, i.ingredient))
            })
            .filter(|&(p, ing)| !shared_room || self.plan.fetcher(p, ing) == Some(self.seat))
            .filter(|&(p, ing)| {
                if self.k.num_agents() == 1 {
                    return ing.process() != Process::Cook || self.free(CellKind::Stove, None).is_some();
                }
                if self.can_process(ing) {
                    ing.process() != Process::Cook || self.free(CellKind::Stove, None).is_some()
                } else {
                    !rs.is_shared(p)
                }
            })
            .collect()
    }
}

/// What waiting one step saves, in coldness, on the agent's picture of the kitchen
/// ([`super::rollout`]): the rest of the episode is played twice, going on now and staying one
/// step first. If the two deliver the dish at different steps, waiting is not free (it delays
/// the dish, or the two continuations took different routes and say nothing about timing) and
/// the gain is 0; otherwise it is the coldness saved, `cost(go) − cost(stay)`, at least 0. Also
/// 0 without a picture, alone, or after [`GATE_DEADLINE`].
fn delay_gain(v: &View<'_>, ctx: &Ctx) -> f64 {
    let Some(world) = ctx.world.as_ref() else { return 0.0 };
    if v.k.step_count() >= GATE_DEADLINE || v.k.num_agents() == 1 {
        return 0.0;
    }
    let mut plates = [0; 2];
    plates[v.seat.min(1)] = ctx.plates_sent;
    let order = (v.seat, ctx.order.as_slice());
    let Some(go) = rollout(world, v.plan, None, plates, order) else { return 0.0 };
    let Some(wait) = rollout(world, v.plan, Some(v.seat), plates, order) else { return 0.0 };
    if wait.steps != go.steps {
        return 0.0;
    }
    (go.cost - wait.cost).max(0.0)
}

/// The agent's next sub-task in `kitchen` (it reads only cells of its own room).
pub(crate) fn intent(kitchen: &Kitchen, plan: &WorkSplit, seat: usize, ctx: &Ctx) -> Intent {
    let me = kitchen.agents()[seat];
    let v =
        View { k: kitchen, plan, seat, room: kitchen.room_of_agent(seat), dist: kitchen.layout().distances(me.pos) };
    let fresh = v.fresh_work();
    match me.holding {
        Some(h) if h.has_plate() => plate_intent(&v, h, &fresh),
        Some(h) => {
            let fresh_item = h.as_single().filter(|item| item.state == ItemState::Fresh);
            match fresh_item {
                Some(item) => fresh_item_intent(&v, ctx, item.ingredient),
                None => prepared_intent(&v, h, &fresh),
            }
        }
        None => empty_hands_intent(&v, ctx, &fresh),
    }
}

/// Go and interact with `p`, or wait when there is nowhere to go.
fn go(p: Option<Pos>) -> Intent {
    p.map_or(Intent::Wait, |target| Intent::Interact { target })
}

/// Holding a plate (empty, or with a dish or part of one).
fn plate_intent(v: &View<'_>, h: Object, fresh: &[(Pos, Ingredient)]) -> Intent {
    let kitchen = v.k;
    if h.dish().is_some_and(|r| kitchen.pending().any(|(_, p)| p == r)) {
        if let Some(d) =
            v.nearest(kitchen.layout().cells_of_kind(CellKind::Delivery).iter().copied().filter(|&p| v.in_room(p)))
        {
            return go(Some(d));
        }
        return go(v.pass_cell());
    }
    if !v.is_assembler() {
        return go(v.hand_over());
    }
    // Fresh work first (a hot item must not wait for the collecting), then collect.
    if !fresh.is_empty() {
        return go(v.staging());
    }
    let collect = v.nearest(
        v.objects()
            .filter(|(_, o)| !o.has_plate() && o.is_prepared() && h.merged(o).is_some_and(|m| v.fits(&m)))
            .map(|(p, _)| p),
    );
    if collect.is_some() {
        return go(collect);
    }
    Intent::Wait
}

/// Holding a lone fresh ingredient: process it here (a hot one timed by the gate), or pass it.
fn fresh_item_intent(v: &View<'_>, ctx: &Ctx, ingredient: Ingredient) -> Intent {
    if !v.can_process(ingredient) {
        return go(v.pass_cell());
    }
    match ingredient.process() {
        Process::Chop => go(v.free(CellKind::CuttingBoard, None)),
        Process::Cook => match v.free(CellKind::Stove, None) {
            Some(target) => {
                let gain = delay_gain(v, ctx);
                if gain > 0.0 {
                    Intent::Gate { gain }
                } else {
                    Intent::Interact { target }
                }
            }
            // Every stove busy: park it if a cooked item waits on one.
            None => {
                let cooked_waiting =
                    v.objects().any(|(p, o)| v.k.layout().kind(p) == Some(CellKind::Stove) && !o.is_cooking());
                if cooked_waiting {
                    go(v.free(CellKind::Counter, Some(false)))
                } else {
                    Intent::Wait
                }
            }
        },
    }
}

/// Holding prepared ingredient(s) without a plate.
fn prepared_intent(v: &View<'_>, h: Object, fresh: &[(Pos, Ingredient)]) -> Intent {
    if !v.is_assembler() {
        return go(v.hand_over());
    }
    // With fresh work left in a team, set it down near the delivery (merging onto the
    // plate would put the plate in hand, to be parked again).
    if !fresh.is_empty() && v.k.num_agents() > 1 {
        return go(v.staging());
    }
    let plate = v.nearest(
        v.objects().filter(|(_, o)| o.has_plate() && o.merged(&h).is_some_and(|m| v.fits(&m))).map(|(p, _)| p),
    );
    if plate.is_some() {
        return go(plate);
    }
    if !fresh.is_empty() {
        return go(v.free(CellKind::Counter, Some(false)).or_else(|| v.free(CellKind::Counter, None)));
    }
    v.plate_arrival()
}

/// Empty hands: a finished dish, then prepared items, fresh work, a blocked stove, plating up
/// or passing plates.
fn empty_hands_intent(v: &View<'_>, ctx: &Ctx, fresh: &[(Pos, Ingredient)]) -> Intent {
    let (kitchen, rs) = (v.k, v.k.rooms());
    // A finished dish first.
    let dish = v.nearest(
        v.objects()
            .filter(|(p, o)| {
                o.dish().is_some_and(|r| kitchen.pending().any(|(_, q)| q == r))
                    && (v.is_assembler() || !rs.is_shared(*p))
            })
            .map(|(p, _)| p),
    );
    if dish.is_some() {
        return go(dish);
    }
    if !v.is_assembler() {
        // A cooked item on a stove, then prepared items lying in the room (not those handed
        // over already when the assembler shares the room).
        let handed = |p: Pos| v.assembler_here() && kitchen.layout().kind(p) != Some(CellKind::Stove);
        let ready = v.nearest(
            v.objects()
                .filter(|(p, o)| !rs.is_shared(*p) && !handed(*p) && !o.has_plate() && o.is_prepared() && v.fits(o))
                .map(|(p, _)| p),
        );
        if ready.is_some() {
            return go(ready);
        }
    }
    if !fresh.is_empty() {
        return fetch_intent(v, ctx, fresh);
    }
    if let Some(cooked) = blocking_cooked(v) {
        return go(Some(cooked));
    }
    if v.is_assembler() {
        // Plate up: the fullest plate that can still become a dish.
        let plate = v
            .objects()
            .filter(|(_, o)| o.has_plate() && v.fits(o))
            .filter_map(|(p, o)| v.reach(p).map(|d| (std::cmp::Reverse(o.items().len()), d, p)))
            .min()
            .map(|(_, _, p)| p);
        return go(plate);
    }
    if v.plan.plates_passed && ctx.plates_sent < kitchen.level().recipes().len() {
        let plate_waiting = v.objects().any(|(p, o)| rs.is_shared(p) && o.is_empty_plate());
        if !plate_waiting {
            return go(v.nearest(v.objects().filter(|(p, o)| !rs.is_shared(*p) && o.is_empty_plate()).map(|(p, _)| p)));
        }
    }
    Intent::Wait
}

/// Fetch the next fresh ingredient ([`pick_fresh`]), unless it is hot and the gate says wait.
fn fetch_intent(v: &View<'_>, ctx: &Ctx, fresh: &[(Pos, Ingredient)]) -> Intent {
    let p = pick_fresh(v, ctx, fresh);
    // Timing starts at the fetch: a hot item is not even picked up while the other room is
    // far behind (the same gate as at the stove).
    let hot = fresh.iter().any(|&(q, i)| q == p && i.process() == Process::Cook);
    if hot {
        let gain = delay_gain(v, ctx);
        if gain > 0.0 {
            return Intent::Gate { gain };
        }
    }
    go(Some(p))
}

/// A cooked item to take off the stove a fresh cookable of this room needs (every stove
/// taken), if any.
fn blocking_cooked(v: &View<'_>) -> Option<Pos> {
    let blocked = v.objects().any(|(_, o)| {
        o.as_single().is_some_and(|i| {
            i.state == ItemState::Fresh
                && i.ingredient.process() == Process::Cook
                && v.needed(i.ingredient)
                && v.can_process(i.ingredient)
        })
    });
    if !blocked || v.free(CellKind::Stove, None).is_some() {
        return None;
    }
    v.nearest(
        v.objects()
            .filter(|(p, o)| v.k.layout().kind(*p) == Some(CellKind::Stove) && !o.is_cooking() && o.is_prepared())
            .map(|(p, _)| p),
    )
}

/// Which fresh ingredient to fetch: cold (chopped) work first while the other room is the one
/// the dish waits for, hot work first otherwise; then the agent's preference order, then nearest.
fn pick_fresh(v: &View<'_>, ctx: &Ctx, fresh: &[(Pos, Ingredient)]) -> Pos {
    // Cold work first in a team: done after a hot item it would make that item wait (coldness
    // on every hot item), done before it only delays the start of cooking. Alone, hot first.
    let _ = ctx;
    let hot_first = v.k.num_agents() == 1 || !fresh.iter().any(|&(_, ing)| ing.process() == Process::Chop);
    let rank = |ing: Ingredient| -> usize {
        let j = v.plan.items.iter().position(|it| it.ingredient == ing).unwrap_or(usize::MAX);
        ctx.order.iter().position(|&o| o == j).unwrap_or(ctx.order.len() + j.min(1000))
    };
    fresh
        .iter()
        .map(|&(p, ing)| {
            let hot = ing.process() == Process::Cook;
            let class = usize::from(hot != hot_first);
            (class, rank(ing), v.reach(p).unwrap_or(u16::MAX), p)
        })
        .min()
        .map_or(fresh[0].0, |t| t.3)
}

fn harmful(k: &Kitchen, seat: usize, cell: Pos) -> bool {
    let held = k.agents()[seat].holding;
    let there = k.object_at(cell);
    let kind = k.layout().kind(cell);
    match (held, there) {
        (None, Some(o)) => !o.is_cooking(),
        (Some(_), None) => kind.is_some_and(CellKind::holds_objects),
        (Some(h), Some(o)) => h.merged(o).is_some(),
        (None, None) => false,
    }
}

/// Costs-to-go of all five actions of seat `seat` (lower is better): `1 +` the steps its plan
/// needs after the action, plus the coldness of starting a hot item early.
pub(crate) fn action_values(kitchen: &Kitchen, plan: &WorkSplit, seat: usize, ctx: &Ctx) -> Vec<(Action, f64)> {
    let it = traffic::steer(kitchen, plan, seat, intent(kitchen, plan, seat, ctx), ctx.bumped);
    let me = kitchen.agents()[seat];
    let layout = kitchen.layout();
    // Mates' cells (and where mates of higher priority step next) are walked around, see
    // `traffic`; agents of other rooms never meet this one.
    let mates = traffic::keep_clear(kitchen, plan, seat);
    let occupied =
        |p: Pos| mates.contains(&p) || kitchen.agents().iter().enumerate().any(|(i, a)| i != seat && a.pos == p);
    match it {
        Intent::Wait => Action::ALL
            .iter()
            .map(|&a| {
                let q = match a.target(me.pos) {
                    Some(p) if p == me.pos => 1.0,
                    Some(p) if layout.is_walkable(p) => 2.0,
                    Some(p) if harmful(kitchen, seat, p) => 1.0 + HARM,
                    _ => 1.5,
                };
                (a, q)
            })
            .collect(),
        Intent::Stand { cell } => {
            let d = layout.distances_avoiding(cell, &mates);
            let togo = |p: Pos| layout.level().index(p).and_then(|i| d[i]).map_or(1e3, f64::from);
            Action::ALL
                .iter()
                .map(|&a| {
                    let q = match a.target(me.pos) {
                        Some(p) if p == me.pos => 1.0 + togo(p),
                        Some(p) if layout.is_walkable(p) && !occupied(p) => 1.0 + togo(p),
                        Some(p) if harmful(kitchen, seat, p) => 1.0 + togo(me.pos) + HARM,
                        _ => 1.5 + togo(me.pos),
                    };
                    (a, q)
                })
                .collect()
        }
        Intent::Gate { gain } => {
            // Ungated values, with staying `gain` cheaper than the best move.
            let mut q = action_values(kitchen, plan, seat, &Ctx { world: None, ..ctx.clone() });
            let best = q.iter().map(|&(_, v)| v).fold(f64::INFINITY, f64::min);
            for (a, v) in &mut q {
                if *a == Action::Stay {
                    *v = best - gain;
                }
            }
            q
        }
        Intent::Interact { target } => {
            let togo = |from: Pos| -> f64 {
                let d = layout.distances_avoiding(from, &mates);
                let r = target
                    .neighbours()
                    .filter(|&q| layout.is_walkable(q))
                    .filter_map(|q| layout.level().index(q).and_then(|i| d[i]))
                    .min();
                r.map_or(1e3, |r| f64::from(r) + 1.0)
            };
            let here = togo(me.pos);
            Action::ALL
                .iter()
                .map(|&a| {
                    let q = match a.target(me.pos) {
                        Some(p) if p == target && a != Action::Stay => 1.0,
                        Some(p) if p == me.pos => 1.0 + here,
                        Some(p) if layout.is_walkable(p) && !occupied(p) => 1.0 + togo(p),
                        Some(p) if layout.is_walkable(p) => 1.0 + here + 0.5,
                        Some(p) if harmful(kitchen, seat, p) => 1.0 + here + HARM,
                        _ => 1.0 + here + 0.5,
                    };
                    (a, q)
                })
                .collect()
        }
    }
}

/// The best action (lowest cost-to-go; ties go to the earlier of [`Action::ALL`]).
pub(crate) fn best_action(values: &[(Action, f64)]) -> Action {
    let mut best = (Action::Stay, f64::INFINITY);
    for &(a, q) in values {
        if q < best.1 - 1e-9 {
            best = (a, q);
        }
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::overcooked::agents::{KitchenConfig, Planner, ProgressBelief};
    use crate::overcooked::builtin_level;
    use crate::overcooked::rollout::picture;
    use crate::overcooked::work::{Stage, ASSISTANT, HUMAN};
    use goma_core::belief::{Belief, Categorical};

    fn burger() -> (Kitchen, WorkSplit) {
        let k = Kitchen::new(&builtin_level("burger").unwrap(), 2).unwrap();
        let plan = WorkSplit::new(&k);
        (k, plan)
    }

    fn item(plan: &WorkSplit, name: &str) -> usize {
        plan.items.iter().position(|it| it.name == name).unwrap()
    }

    /// The human's planner context with the assistant's items pictured at `stage`.
    fn ctx_with_other_at(k: &Kitchen, plan: &WorkSplit, stage: Stage) -> Ctx {
        let mut sample: Vec<usize> = plan.stages(k).into_iter().map(|s| s as usize).collect();
        for j in plan.items_of(ASSISTANT) {
            sample[j] = stage as usize;
        }
        Ctx { world: Some(picture(k, plan, HUMAN, &sample)), plates_sent: 0, order: Vec::new(), bumped: false }
    }

    #[test]
    fn a_hot_item_waits_while_the_other_room_is_behind_and_goes_on_the_stove_when_it_is_not() {
        let (mut k, plan) = burger();
        let patty = item(&plan, "patty");
        assert_eq!(plan.items[patty].processor, HUMAN);
        let fresh = k.set_object(plan.items[patty].source, None).unwrap();
        k.set_holding(HUMAN, fresh).unwrap();
        let behind = intent(&k, &plan, HUMAN, &ctx_with_other_at(&k, &plan, Stage::Fresh));
        assert!(matches!(behind, Intent::Gate { gain } if gain > 0.0), "{behind:?}");
        let ahead = intent(&k, &plan, HUMAN, &ctx_with_other_at(&k, &plan, Stage::Assembled));
        match ahead {
            Intent::Interact { target } => assert_eq!(k.layout().kind(target), Some(CellKind::Stove)),
            other => panic!("expected the stove, got {other:?}"),
        }
        // Without a picture of the other room (alone, or inside a rollout) there is no gate.
        assert!(matches!(intent(&k, &plan, HUMAN, &Ctx::default()), Intent::Interact { .. }));
    }

    /// The human holding a fresh patty by a free stove, with `belief` of the assistant's items
    /// (its sample of them: fresh, far behind) and `planner`: what it does next.
    fn with_fresh_patty(planner: Planner, theirs: &Categorical) -> Intent {
        let (mut k, plan) = burger();
        let patty = item(&plan, "patty");
        let fresh = k.set_object(plan.items[patty].source, None).unwrap();
        k.set_holding(HUMAN, fresh).unwrap();
        let config = KitchenConfig { planner, ..KitchenConfig::default() };
        let mut human = ProgressBelief::new(&plan, HUMAN, &config);
        human.sample = plan.stages(&k).into_iter().map(|s| s as usize).collect();
        human.belief = Belief::new(human.sample.iter().map(|&s| Categorical::delta(5, s)).collect());
        for j in plan.items_of(ASSISTANT) {
            human.belief.set_factor(j, theirs.clone());
        }
        intent(&k, &plan, HUMAN, &Ctx { world: Some(human.picture(&plan, &k)), ..Ctx::default() })
    }

    #[test]
    fn an_eager_agent_starts_a_hot_item_at_once_unless_it_knows_the_other_room_is_behind() {
        let unknown = Categorical::uniform(5);
        let known_fresh = Categorical::delta(5, Stage::Fresh as usize);
        // Knowing nothing of the other room, the eager human puts the patty on the stove now.
        match with_fresh_patty(Planner::Eager, &unknown) {
            Intent::Interact { target } => {
                let (k, _) = burger();
                assert_eq!(k.layout().kind(target), Some(CellKind::Stove));
            }
            other => panic!("expected the stove, got {other:?}"),
        }
        // Knowing the other room has not started, it waits.
        let known = with_fresh_patty(Planner::Eager, &known_fresh);
        assert!(matches!(known, Intent::Gate { gain } if gain > 0.0), "{known:?}");
        // The prior planner waits on its guess (the sample: fresh) even knowing nothing.
        let prior = with_fresh_patty(Planner::Prior, &unknown);
        assert!(matches!(prior, Intent::Gate { gain } if gain > 0.0), "{prior:?}");
    }

    #[test]
    fn empty_hands_fetch_cold_work_first_in_a_team() {
        let (k, plan) = burger();
        let (tomato, patty) = (item(&plan, "tomato"), item(&plan, "patty"));
        let ctx = ctx_with_other_at(&k, &plan, Stage::Fresh);
        // Even preferring the patty, the human starts with the chopped tomato (a hot item
        // fetched first would wait for the cold work, cooling).
        let ctx = Ctx { order: vec![patty, tomato], ..ctx };
        assert_eq!(intent(&k, &plan, HUMAN, &ctx), Intent::Interact { target: plan.items[tomato].source });
    }
}
