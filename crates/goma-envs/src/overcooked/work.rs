//! The team's work split and the progress model that GOMA reasons about.
//!
//! **Seats.** Seat 0 is the (simulated) human, seat 1 the assistant; in the built-in layouts the
//! human starts in the room without the delivery window. Each agent plays in the room it starts
//! in (doors are walls in team play).
//!
//! **Work split.** One [`TaskItem`] per recipe ingredient (recipe by recipe, in the recipe's
//! canonical order). It is fetched from a counter that holds it at the start, by the agent in
//! that counter's room (when several agents share the room, by the one with the least work so
//! far counting the walk to it: the items are split between them); it is *processed*
//! (chopped or cooked) by the agent whose room has the station — the owner of the source if its
//! room has one, else the other agent, to whom the owner passes it fresh over a pass-through
//! counter ([`super::Rooms::shared`]). The dish is assembled by the *assembler*, the agent in the
//! room with the delivery window; the other agent puts its prepared ingredients (and, when the
//! assembler's room has no plate, a plate) on a pass-through counter.
//!
//! **Progress, GOMA's sub-states.** One sub-state per task item, its [`Stage`]:
//! fresh → held (fresh, in hand) → cooking (on a stove; chopped items skip it) → ready (prepared,
//! in a hand or on a counter of the processor's room) → assembled (on a pass-through counter, on
//! a plate, or delivered). An agent sees the stages of what is in its own room; the other room's
//! are a belief that, without messages, follows `WorkSplit::advance`: each step an item leaves
//! its stage with probability one over the stage's nominal duration (from the layout's walking
//! distances and the cook time), so the belief spreads out as time passes.

use goma_core::belief::Categorical;

use super::kitchen::{Kitchen, KitchenLayout};
use super::level::{CellKind, Pos};
use super::object::ItemState;
use super::recipe::{Ingredient, Process};

/// Seat of the simulated human.
pub const HUMAN: usize = 0;
/// Seat of the assistant.
pub const ASSISTANT: usize = 1;

/// An item's progress stage (the values of one GOMA sub-state).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Stage {
    /// Fresh, on a counter.
    Fresh = 0,
    /// Fresh, in a hand.
    Held = 1,
    /// Cooking on a stove.
    Cooking = 2,
    /// Prepared, in the processor's room (in a hand or on a counter), not yet on a plate.
    Ready = 3,
    /// On a pass-through counter, on a plate, or delivered.
    Assembled = 4,
}

impl Stage {
    /// Every stage, in order.
    pub const ALL: [Stage; 5] = [Stage::Fresh, Stage::Held, Stage::Cooking, Stage::Ready, Stage::Assembled];

    /// The stage with index `i`.
    pub fn from_index(i: usize) -> Option<Stage> {
        Self::ALL.get(i).copied()
    }

    /// Its name in messages.
    pub const fn name(self) -> &'static str {
        match self {
            Stage::Fresh => "fresh",
            Stage::Held => "held",
            Stage::Cooking => "cooking",
            Stage::Ready => "ready",
            Stage::Assembled => "assembled",
        }
    }
}

/// One ingredient of one dish, and who handles it.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskItem {
    /// The ingredient.
    pub ingredient: Ingredient,
    /// Which entry of the level's recipe list it is for.
    pub dish: usize,
    /// The counter it starts on.
    pub source: Pos,
    /// Seat that fetches it.
    pub owner: usize,
    /// Seat that chops or cooks it.
    pub processor: usize,
    /// Name in messages: the ingredient's lowercase name, with the dish number after the first dish
    /// that needs it (`tomato`, `tomato2`).
    pub name: String,
    /// Nominal steps the processor spends in each stage (fresh, held, cooking, ready).
    pub durations: [f64; 4],
}

impl TaskItem {
    /// Whether it is cooked (its readiness time matters for coldness).
    pub fn is_hot(&self) -> bool {
        self.ingredient.process() == Process::Cook
    }
}

/// The work split of a level and its nominal timing.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkSplit {
    /// Task items, dish by dish.
    pub items: Vec<TaskItem>,
    /// The assembler's seat.
    pub assembler: usize,
    /// Room of each seat.
    pub rooms: Vec<usize>,
    /// Cook time of the level.
    pub cook_time: u16,
    /// Whether the assembler's room has no plate, so the other agent passes plates.
    pub plates_passed: bool,
    /// Per shared cell: the assembler's walk from it to the nearest delivery window.
    pub downstream: Vec<(Pos, f64)>,
}

fn station(kind_of: Process) -> CellKind {
    match kind_of {
        Process::Chop => CellKind::CuttingBoard,
        Process::Cook => CellKind::Stove,
    }
}

/// Walking distance from `from` to a cell next to `target` (0 when `from` touches it already).
fn reach(layout: &KitchenLayout, dist: &[Option<u16>], target: Pos) -> Option<u16> {
    target
        .neighbours()
        .filter(|&q| layout.is_walkable(q))
        .filter_map(|q| layout.level().index(q).and_then(|i| dist[i]))
        .min()
}

/// The assembler's nominal work of plating and delivering every dish: per dish, the walk from
/// its start to the nearest plate, from there to the delivery window, and the two interactions.
fn plating_work(kitchen: &Kitchen, assembler: usize) -> f64 {
    let layout = kitchen.layout();
    let start = layout.level().starts()[assembler];
    let from_start = layout.distances(start);
    let plate = kitchen
        .objects()
        .iter()
        .filter(|(_, o)| o.has_plate())
        .filter_map(|&(p, _)| reach(layout, &from_start, p).map(|d| (d, p)))
        .min();
    let Some((to_plate, plate)) = plate else { return 0.0 };
    let side = plate.neighbours().find(|&q| layout.is_walkable(q)).unwrap_or(start);
    let from_plate = layout.distances(side);
    let to_delivery = layout
        .cells_of_kind(CellKind::Delivery)
        .iter()
        .filter_map(|&d| reach(layout, &from_plate, d))
        .min()
        .unwrap_or(0);
    let dishes = layout.level().recipes().len() as f64;
    dishes * (f64::from(to_plate) + f64::from(to_delivery) + 2.0)
}

/// Who fetches the item starting on `source`: the first seat whose room holds it, unless
/// others share that room, then of them the one whose work so far (`load`) plus its walk from
/// its start to `source` is least (ties to the lower seat).
fn lightest(layout: &KitchenLayout, rooms: &[usize], load: &[f64], source: Pos) -> usize {
    let rs = layout.rooms();
    let Some(first) = (0..rooms.len()).find(|&s| rs.in_room(source, rooms[s])) else { return 0 };
    let walk = |s: usize| {
        let start = layout.level().starts()[s];
        f64::from(reach(layout, &layout.distances(start), source).unwrap_or(u16::MAX))
    };
    (first..rooms.len())
        .filter(|&s| rooms[s] == rooms[first])
        .map(|s| (load[s] + walk(s), s))
        .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
        .map_or(first, |(_, s)| s)
}

impl WorkSplit {
    /// The plan of a kitchen at its start (the layout and initial objects).
    pub fn new(kitchen: &Kitchen) -> WorkSplit {
        let layout = kitchen.layout();
        let n = layout.num_agents();
        let rooms: Vec<usize> = (0..n).map(|i| kitchen.room_of_agent(i)).collect();
        let rs = layout.rooms();
        let deliveries = layout.cells_of_kind(CellKind::Delivery);
        let assembler = (0..n).rev().find(|&i| deliveries.iter().any(|&d| rs.in_room(d, rooms[i]))).unwrap_or(0);
        let in_room = |p: Pos, seat: usize| rs.in_room(p, rooms[seat]);
        let has_station = |seat: usize, k: CellKind| layout.cells_of_kind(k).iter().any(|&p| in_room(p, seat));
        let plates_passed = !kitchen.objects().iter().any(|(p, o)| o.has_plate() && in_room(*p, assembler));
        let mut used: Vec<Pos> = Vec::new();
        let mut load = vec![0.0; n];
        load[assembler] = plating_work(kitchen, assembler);
        let mut items = Vec::new();
        let mut names: Vec<Ingredient> = Vec::new();
        for (dish, recipe) in layout.level().recipes().iter().enumerate() {
            for &ing in recipe.ingredients() {
                let source = kitchen
                    .objects()
                    .iter()
                    .filter(|(p, o)| {
                        !used.contains(p)
                            && o.as_single().is_some_and(|i| i.ingredient == ing && i.state == ItemState::Fresh)
                    })
                    .map(|(p, _)| *p)
                    .min_by_key(|p| (!(0..n).any(|s| in_room(*p, s) && s == assembler), *p));
                let Some(source) = source else { continue };
                used.push(source);
                let owner = lightest(layout, &rooms, &load, source);
                let kind = station(ing.process());
                let processor = if has_station(owner, kind) {
                    owner
                } else {
                    (0..n).find(|&s| has_station(s, kind)).unwrap_or(owner)
                };
                let count = names.iter().filter(|&&i| i == ing).count();
                names.push(ing);
                let name = if count == 0 {
                    ing.name().to_ascii_lowercase()
                } else {
                    format!("{}{}", ing.name().to_ascii_lowercase(), count + 1)
                };
                // Nominal durations from the owner's start: walk to the source, to the station,
                // cook, to the pass-through counter (or the plate, for the assembler).
                let start = layout.level().starts()[owner.min(layout.level().starts().len() - 1)];
                let d_start = layout.distances(start);
                let fetch = f64::from(reach(layout, &d_start, source).unwrap_or(4)) + 1.0;
                let stations: Vec<Pos> =
                    layout.cells_of_kind(kind).iter().copied().filter(|&p| in_room(p, processor)).collect();
                let d_src = layout.distances(source.neighbours().find(|&q| layout.is_walkable(q)).unwrap_or(start));
                let to_station = stations.iter().filter_map(|&p| reach(layout, &d_src, p)).min().unwrap_or(3);
                let carry = if processor == assembler { 2.0 } else { 3.0 };
                let cook = if ing.process() == Process::Cook { f64::from(layout.level().cook_time()) } else { 0.0 };
                load[owner] += fetch + f64::from(to_station) + 1.0 + carry;
                items.push(TaskItem {
                    ingredient: ing,
                    dish,
                    source,
                    owner,
                    processor,
                    name,
                    durations: [fetch, f64::from(to_station) + 1.0, cook, carry],
                });
            }
        }
        let mut downstream = Vec::new();
        for &p in rs.shared() {
            let side = p.neighbours().find(|&q| rs.room_of_floor(q) == Some(rooms[assembler]));
            let d = side.map_or(0.0, |q| {
                let dist = layout.distances(q);
                deliveries.iter().filter_map(|&t| reach(layout, &dist, t)).min().map_or(0.0, f64::from)
            });
            downstream.push((p, d));
        }
        WorkSplit { items, assembler, rooms, cook_time: layout.level().cook_time(), plates_passed, downstream }
    }

    /// The stage of every item in `kitchen` (the true progress), matched by ingredient: items of
    /// an ingredient take the most advanced objects of it first.
    pub fn stages(&self, kitchen: &Kitchen) -> Vec<Stage> {
        let rs = kitchen.rooms();
        let mut found: Vec<(Ingredient, Stage)> = Vec::new();
        for d in kitchen.delivered() {
            for &i in d.recipe.ingredients() {
                found.push((i, Stage::Assembled));
            }
        }
        for (loc, obj) in kitchen.all_objects() {
            let (held, shared) = match loc {
                super::kitchen::Location::Held(_) => (true, false),
                super::kitchen::Location::Cell(p) => (false, rs.is_shared(p)),
            };
            for item in obj.items() {
                let s = match item.state {
                    ItemState::Fresh if held => Stage::Held,
                    ItemState::Fresh => Stage::Fresh,
                    ItemState::Cooking { .. } => Stage::Cooking,
                    _ if obj.has_plate() || shared => Stage::Assembled,
                    _ => Stage::Ready,
                };
                found.push((item.ingredient, s));
            }
        }
        found.sort_by_key(|f| std::cmp::Reverse(f.1));
        self.items
            .iter()
            .map(|it| {
                let k = found.iter().position(|(i, _)| *i == it.ingredient);
                k.map_or(Stage::Assembled, |k| found.remove(k).1)
            })
            .collect()
    }

    /// The seat that fetches the fresh `ing` lying on `p`: the owner of the item that starts
    /// there, else the processor of the first item of `ing` (an item set down on its way).
    pub(crate) fn fetcher(&self, p: Pos, ing: Ingredient) -> Option<usize> {
        let starts_here = self.items.iter().find(|it| it.source == p && it.ingredient == ing).map(|it| it.owner);
        starts_here.or_else(|| self.items.iter().find(|it| it.ingredient == ing).map(|it| it.processor))
    }

    /// The assembler's walk from shared cell `p` to the delivery (0 for other cells).
    pub(crate) fn downstream(&self, p: Pos) -> f64 {
        self.downstream.iter().find(|(q, _)| *q == p).map_or(0.0, |(_, d)| *d)
    }

    /// Indices of the items seat `seat` processes.
    pub fn items_of(&self, seat: usize) -> impl Iterator<Item = usize> + '_ {
        self.items.iter().enumerate().filter(move |(_, it)| it.processor == seat).map(|(j, _)| j)
    }

    /// Expected number of seat `seat`'s items in a hands-on stage (fresh, held or ready) under
    /// `stage_prob(j, stage)`, at least 1.
    pub(crate) fn hands(&self, seat: usize, stage_prob: impl Fn(usize, usize) -> f64) -> f64 {
        self.items_of(seat).map(|j| stage_prob(j, 0) + stage_prob(j, 1) + stage_prob(j, 3)).sum::<f64>().max(1.0)
    }

    /// The stage item `j` goes to from `stage` in the prior progress model (chopped items go
    /// from held straight to ready; assembled stays).
    pub(crate) fn next_stage(&self, j: usize, stage: usize) -> usize {
        match stage {
            s if s >= 4 => 4,
            1 if !self.items[j].is_hot() => 3,
            s => s + 1,
        }
    }

    /// One step of a committed sample along the prior chain: from `stage`, item `j` moves on
    /// with probability [`WorkSplit::leave`] (one draw from `rng`, none once assembled).
    pub(crate) fn walk_sample(&self, j: usize, stage: usize, hands: f64, rng: &mut goma_core::Rng) -> usize {
        use rand::RngExt;
        if stage < 4 && rng.random::<f64>() < self.leave(j, stage, hands) {
            self.next_stage(j, stage)
        } else {
            stage
        }
    }

    /// The probability of leaving `stage` in one step for item `j` (see `WorkSplit::advance`).
    pub(crate) fn leave(&self, j: usize, stage: usize, hands: f64) -> f64 {
        if stage >= 4 {
            return 0.0;
        }
        let slow = if stage == 2 { 1.0 } else { hands.max(1.0) };
        1.0 / (self.items[j].durations[stage].max(1.0) * slow)
    }

    /// One step of the prior progress model of item `j`: each stage is left with probability
    /// one over its nominal duration (chopped items go from held straight to ready).
    ///
    /// `hands` is how many of the seat's items compete for its hands (see
    /// [`WorkSplit::hands`]): an agent works on one item at a time, so hands-on stages (fresh,
    /// held, ready) are left `hands` times more slowly; cooking runs by itself.
    pub(crate) fn advance(&self, j: usize, belief: &Categorical, hands: f64) -> Categorical {
        let mut w = vec![0.0; Stage::ALL.len()];
        for (s, &p) in belief.probs().iter().enumerate().take(Stage::ALL.len()) {
            let leave = self.leave(j, s, hands);
            w[s] += p * (1.0 - leave);
            w[self.next_stage(j, s)] += p * leave;
        }
        Categorical::from_weights(w).unwrap_or_else(|| belief.clone())
    }
}
