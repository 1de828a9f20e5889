//! The joint planner's heuristic: a lower bound on the steps a kitchen still needs until every
//! pending recipe is delivered, however many agents work on it.
//!
//! Each *part* of a dish — every ingredient instance and every plate in the kitchen — is followed
//! alone through a relaxed kitchen in which it is carried at one cell a step, prepared in one step
//! next to a board (or left on a stove for the cook time), merged in one step next to any cell
//! that holds objects, handed over a counter in the step it is put down, and picked up from a cell
//! as soon as *some* agent could have walked next to it (whatever else that agent has to do).
//! Every real history of the part is a path of this relaxed graph that is no faster, so the
//! earliest relaxed delivery `T` is a lower bound for that part. A recipe list needs, of every
//! ingredient, as many instances as the pending recipes name, and one plate per pending recipe:
//! the `m`-th smallest `T` among the instances of a thing needed `m` times bounds its last
//! delivery, and the bound is the largest of those. The parts of an object merged past every
//! pending recipe (a tomato and a lettuce together when only single-ingredient dishes are left)
//! can never be delivered and are not counted. Coldness is not bounded (it counts 0), so the
//! heuristic stays admissible for the planner's cost, steps plus coldness.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

use crate::overcooked::kitchen::{Kitchen, KitchenLayout, Location};
use crate::overcooked::level::{CellKind, Pos};
use crate::overcooked::object::{ItemState, Object};
use crate::overcooked::recipe::{Ingredient, Process};

/// What a kitchen whose recipes cannot all be delivered any more is given: more than any
/// episode can last, so the search never prefers it.
pub(super) const INFEASIBLE: u32 = 1 << 20;

/// How far a part is from delivery.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
enum Phase {
    /// Still to be chopped or cooked.
    Prepare(Process),
    /// Prepared, not yet part of a finished dish of a pending recipe.
    Merge,
    /// In a finished dish of a pending recipe.
    Deliver,
}

impl Phase {
    const fn index(self) -> usize {
        match self {
            Phase::Prepare(_) => 0,
            Phase::Merge => 1,
            Phase::Deliver => 2,
        }
    }
}

/// One part of a dish where it is: on the cell `at` (held there when `at` is floor), not to be
/// picked up before `ready` steps from now (a cooking item), in `phase`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
struct Part {
    at: usize,
    ready: u16,
    phase: Phase,
}

/// The level's cells as the relaxation walks them (by the level's cell index).
struct Cells {
    /// Per cell: its kind.
    kind: Vec<CellKind>,
    /// Per cell: the neighbours an agent can stand on.
    floor_next: Vec<Vec<usize>>,
    /// Per walkable cell: the neighbouring cells that hold objects.
    holders_next: Vec<Vec<usize>>,
    /// Per walkable cell: next to a cutting board / the delivery window.
    next_to: Vec<[bool; 2]>,
}

const BOARD: usize = 0;
const WINDOW: usize = 1;

impl Cells {
    fn new(layout: &KitchenLayout) -> Self {
        let level = layout.level();
        let n = level.cells().len();
        let index = |p: Pos| level.index(p);
        let neighbours = |i: usize| level.pos_of(i).neighbours().filter_map(index).collect::<Vec<_>>();
        let walkable = |i: usize| layout.is_walkable(level.pos_of(i));
        let kind: Vec<CellKind> = level.cells().to_vec();
        let floor_next = (0..n).map(|i| neighbours(i).into_iter().filter(|&j| walkable(j)).collect()).collect();
        let holders_next = (0..n)
            .map(|i| {
                let next = neighbours(i).into_iter().filter(|&j| kind[j].holds_objects());
                if walkable(i) {
                    next.collect()
                } else {
                    Vec::new()
                }
            })
            .collect();
        let next_to = (0..n)
            .map(|i| {
                let has = |k: CellKind| walkable(i) && neighbours(i).iter().any(|&j| kind[j] == k);
                [has(CellKind::CuttingBoard), has(CellKind::Delivery)]
            })
            .collect();
        Self { kind, floor_next, holders_next, next_to }
    }

    fn is_floor(&self, i: usize) -> bool {
        !self.kind[i].holds_objects()
    }
}

/// The heuristic of one plan: the level's cells, its cook time and the bounds already computed.
pub(super) struct Remaining {
    cells: Cells,
    cook_time: u16,
    /// Per walkable cell (by index), the walking distances from it (by cell index).
    walks: Vec<Vec<Option<u16>>>,
    /// Bounds computed, by the agents' cells (packed, [`pack`]) and the part.
    memo: HashMap<(u64, Part), u32>,
}

impl Remaining {
    /// The heuristic over `layout`.
    pub(super) fn new(layout: &KitchenLayout) -> Self {
        let level = layout.level();
        let n = level.cells().len();
        let walks = (0..n)
            .map(|i| {
                let p = level.pos_of(i);
                if layout.is_walkable(p) {
                    layout.distances(p)
                } else {
                    Vec::new()
                }
            })
            .collect();
        Self { cells: Cells::new(layout), cook_time: level.cook_time(), walks, memo: HashMap::new() }
    }

    /// The lower bound for `kitchen` ([`INFEASIBLE`] when some pending recipe lacks a part or a
    /// way to the window).
    pub(super) fn bound(&mut self, kitchen: &Kitchen) -> u32 {
        if kitchen.all_delivered() {
            return 0;
        }
        let level = kitchen.level();
        let agents: Vec<u16> = kitchen.agents().iter().filter_map(|a| level.index(a.pos)).map(|i| i as u16).collect();
        let mut needed: Vec<(Option<Ingredient>, usize, Vec<u32>)> = Vec::new();
        let mut need = |what: Option<Ingredient>| match needed.iter_mut().find(|(w, ..)| *w == what) {
            Some(entry) => entry.1 += 1,
            None => needed.push((what, 1, Vec::new())),
        };
        for (_, recipe) in kitchen.pending() {
            need(None);
            recipe.ingredients().iter().for_each(|&i| need(Some(i)));
        }
        for (what, part) in parts(kitchen) {
            if let Some(entry) = needed.iter_mut().find(|(w, ..)| *w == what) {
                let t = self.part_bound(&agents, part);
                entry.2.push(t);
            }
        }
        let mut bound = 0;
        for (_, count, mut times) in needed {
            if times.len() < count {
                return INFEASIBLE;
            }
            times.sort_unstable();
            bound = bound.max(times[count - 1]);
        }
        bound
    }

    /// The earliest relaxed delivery of `part` with the agents on the cells `agents`.
    fn part_bound(&mut self, agents: &[u16], part: Part) -> u32 {
        let Some(key) = pack(agents).map(|a| (a, part)) else { return self.relaxed_delivery(agents, part) };
        if let Some(&t) = self.memo.get(&key) {
            return t;
        }
        let t = self.relaxed_delivery(agents, part);
        self.memo.insert(key, t);
        t
    }

    /// Per cell, the fewest steps after which some agent can stand on it.
    fn arrival(&self, agents: &[u16]) -> Vec<u32> {
        let n = self.cells.kind.len();
        let mut out = vec![u32::MAX; n];
        for &a in agents {
            let Some(walk) = self.walks.get(usize::from(a)) else { continue };
            for (cell, d) in walk.iter().enumerate() {
                if let Some(d) = d {
                    out[cell] = out[cell].min(u32::from(*d));
                }
            }
        }
        out
    }

    /// Dijkstra over (cell, phase) by earliest time: [`INFEASIBLE`] when the part never reaches
    /// the window.
    fn relaxed_delivery(&self, agents: &[u16], part: Part) -> u32 {
        let arrival = self.arrival(agents);
        let mut best = vec![u32::MAX; self.cells.kind.len() * 3];
        let mut open = BinaryHeap::new();
        let start = u32::from(part.ready);
        open.push(Reverse((start, part.at, part.phase.index(), part.phase)));
        while let Some(Reverse((t, at, _, phase))) = open.pop() {
            let slot = at * 3 + phase.index();
            if best[slot] <= t {
                continue;
            }
            best[slot] = t;
            if self.cells.is_floor(at) {
                if phase == Phase::Deliver && self.cells.next_to[at][WINDOW] {
                    return t + 1;
                }
                for (next, t2, phase2) in self.held_moves(at, t, phase) {
                    open.push(Reverse((t2, next, phase2.index(), phase2)));
                }
            } else {
                for (next, t2, phase2) in self.pick_ups(at, t, phase, &arrival) {
                    open.push(Reverse((t2, next, phase2.index(), phase2)));
                }
            }
        }
        INFEASIBLE
    }

    /// A part held on floor cell `at` at time `t`: walk on, put down (a fresh cookable on a
    /// stove starts cooking), chop next to a board, or merge next to any cell that holds objects.
    fn held_moves(&self, at: usize, t: u32, phase: Phase) -> Vec<(usize, u32, Phase)> {
        let mut out: Vec<(usize, u32, Phase)> = self.cells.floor_next[at].iter().map(|&q| (q, t + 1, phase)).collect();
        for &c in &self.cells.holders_next[at] {
            let cooks = phase == Phase::Prepare(Process::Cook) && self.cells.kind[c] == CellKind::Stove;
            if cooks {
                out.push((c, t + 1 + u32::from(self.cook_time), Phase::Merge));
            } else {
                out.push((c, t + 1, phase));
            }
        }
        match phase {
            Phase::Prepare(Process::Chop) if self.cells.next_to[at][BOARD] => out.push((at, t + 1, Phase::Merge)),
            Phase::Merge if !self.cells.holders_next[at].is_empty() => out.push((at, t + 1, Phase::Deliver)),
            _ => {}
        }
        out
    }

    /// A part on cell `at` from time `t`: picked up (merged into a dish, when it needs one) from
    /// any floor beside it, in the step it was put there at the earliest and only once some agent
    /// could stand there.
    fn pick_ups(&self, at: usize, t: u32, phase: Phase, arrival: &[u32]) -> Vec<(usize, u32, Phase)> {
        let mut out = Vec::new();
        for &q in &self.cells.floor_next[at] {
            if arrival[q] == u32::MAX {
                continue;
            }
            let t2 = t.max(arrival[q] + 1);
            out.push((q, t2, phase));
            if phase == Phase::Merge {
                out.push((q, t2, Phase::Deliver));
            }
        }
        out
    }
}

/// The agents' cells in one number (up to four agents; `None` for more, which are not memoised).
fn pack(agents: &[u16]) -> Option<u64> {
    (agents.len() <= 4).then(|| agents.iter().fold(0u64, |key, &a| (key << 16) | u64::from(a)))
}

/// Whether the ingredients of `object` are all among those of some pending recipe of
/// `kitchen` (as many times as it names them): otherwise nothing can be taken off it again.
fn fits_a_pending_recipe(kitchen: &Kitchen, object: &Object) -> bool {
    kitchen.pending().any(|(_, recipe)| {
        let mut left = recipe.ingredients().to_vec();
        object.items().iter().all(|item| match left.iter().position(|&i| i == item.ingredient) {
            Some(k) => {
                left.swap_remove(k);
                true
            }
            None => false,
        })
    })
}

/// Every part of a dish in `kitchen`: each ingredient instance (by ingredient) and each plate
/// (`None`), where it is and how far.
fn parts(kitchen: &Kitchen) -> Vec<(Option<Ingredient>, Part)> {
    let level = kitchen.level();
    let mut out = Vec::new();
    for (location, object) in kitchen.all_objects() {
        let pos = match location {
            Location::Cell(p) => p,
            Location::Held(i) => kitchen.agents()[i].pos,
        };
        let Some(at) = level.index(pos) else { continue };
        if !fits_a_pending_recipe(kitchen, object) {
            continue; // merged past any dish still to deliver: its parts never will be
        }
        let finished = object.dish().is_some_and(|d| kitchen.pending().any(|(_, r)| r == d));
        let after_preparing = if finished { Phase::Deliver } else { Phase::Merge };
        if object.has_plate() {
            out.push((None, Part { at, ready: 0, phase: after_preparing }));
        }
        for item in object.items() {
            let (phase, ready) = match item.state {
                ItemState::Cooking { left } => (Phase::Merge, left),
                _ if item.is_prepared() => (after_preparing, 0),
                _ => (Phase::Prepare(item.ingredient.process()), 0),
            };
            out.push((Some(item.ingredient), Part { at, ready, phase }));
        }
    }
    out
}
