//! Agents that plan together when they share a room: each runs the joint planner ([`super::plan`])
//! on its own picture of the kitchen — in one room, what it sees is the whole kitchen — takes its
//! seat's half of the joint plan, and keeps to it while the kitchen is where the plan said it
//! would be. When it is not (someone deviated: the simulated human dawdled, a person did something
//! else), it replans: first by repairs of the plan in hand — the step that went wrong redone by
//! whoever missed it while the others wait, or the missed agent's remaining moves shifted one step
//! later — each played out on a copy of the kitchen and kept if it still delivers every dish
//! (the cheapest such); when no repair delivers, by a new search from the kitchen as it is.
//!
//! Every agent holds its own [`Together`], yet all hold the same plan: each plans from the same
//! kitchen with the same deterministic planner and repairs by the same rule — which is how each
//! knows the other's intent without a word. A plan is a pure function of the kitchen it starts
//! from, so searches are remembered across agents and episodes ([`start_plan`]): the same level
//! starts from the same kitchen in every run, and is searched once a process.

use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::sync::{Arc, Mutex, OnceLock};

use super::super::kitchen::{Action, Kitchen};
use super::super::level::Level;
use super::Node;

/// The expanded nodes a team's search may take (per search of [`super::plan`]): the exact plans
/// of the small shared-room levels within it, a good plan of the others (about 3 s a search in a
/// release build; remembered, so a level's start is searched once a process).
pub const TEAM_BUDGET: usize = 150_000;

/// The expanded nodes a search takes when the team replans mid-episode and no repair of its
/// plan delivers (a person who plays otherwise than planned): the slowest assistant step 0.4–1.1 s
/// against a human walking at random, release build on this loaded 2-core machine
/// (`assistant_step_times_against_a_human_who_ignores_the_plan`, `--ignored`). A replan searches
/// on from the best node, budget after budget, as [`super::plan`] does: one search a step instead
/// took the p99 of a shared-room step from 0.4 ms to 12 ms (`goma bench overcooked --levels`).
pub const REPLAN_BUDGET: usize = 20_000;

/// A search as the team makes it: expanded nodes a search, and how many searches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
struct Search {
    budget: usize,
    searches: usize,
}

/// The search from the start of an episode: remembered, so as long as it takes.
const TEAM_START: Search = Search { budget: TEAM_BUDGET, searches: super::MAX_SEARCHES };

/// The search of a replan mid-episode.
const TEAM_REPLAN: Search = Search { budget: REPLAN_BUDGET, searches: super::MAX_SEARCHES };

/// The largest level (in cells) a team plans together on: the search's heuristic keeps the walk
/// from every floor cell to every cell (4 MB at 1,024 cells; a 256 × 256 level would need 17 GB),
/// and its plans grow with the floor. gym-cooking's levels and ours have 35–49 cells.
pub const MAX_CELLS: usize = 1024;

/// The most plans remembered before the memory is cleared (it only saves time).
const REMEMBERED: usize = 4096;

/// One agent's share of planning together: the joint plan it follows and where it is in it.
#[derive(Clone, Default)]
pub struct Together {
    /// Each step's actions, one per agent, from the step the plan was made.
    plan: Arc<Vec<Vec<Action>>>,
    /// The next step of the plan to play.
    at: usize,
    /// The kitchen the plan expects next (after the step just played).
    expect: Option<Node>,
    /// Replans so far by a repair of the plan in hand, and by a new search.
    repairs: usize,
    searches: usize,
}

impl std::fmt::Debug for Together {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Together")
            .field("steps", &self.plan.len())
            .field("at", &self.at)
            .field("repairs", &self.repairs)
            .field("searches", &self.searches)
            .finish_non_exhaustive()
    }
}

impl Together {
    /// Whether the agents of `kitchen` plan together: a team sharing its one room (each sees
    /// the whole kitchen), on a level of at most [`MAX_CELLS`] cells. Agents alone in their
    /// rooms play as the paper's; on larger levels a team keeps the traffic rules.
    pub fn applies(kitchen: &Kitchen) -> bool {
        kitchen.num_agents() == 2 && kitchen.rooms().count() == 1 && kitchen.level().cells().len() <= MAX_CELLS
    }

    /// `seat`'s action now: its half of the joint plan, replanned first when the kitchen is not
    /// where the plan expected it.
    pub fn action(&mut self, kitchen: &Kitchen, seat: usize) -> Action {
        let now = Node::new(kitchen.clone());
        let deviated = self.expect.as_ref().is_some_and(|e| *e != now);
        if deviated || self.expect.is_none() || self.at >= self.plan.len() {
            self.replan(kitchen, deviated);
        }
        let joint = self.plan.get(self.at).cloned().unwrap_or_else(|| vec![Action::Stay; kitchen.num_agents()]);
        let mut next = kitchen.clone();
        next.step(&joint);
        self.expect = Some(Node::new(next));
        self.at += 1;
        joint.get(seat).copied().unwrap_or(Action::Stay)
    }

    /// How often this agent replanned after a deviation: by a repair of its plan, and by a new
    /// search.
    pub fn replans(&self) -> (usize, usize) {
        (self.repairs, self.searches)
    }

    /// A new plan from `kitchen`: a repair of the plan in hand after a deviation, else a search.
    fn replan(&mut self, kitchen: &Kitchen, deviated: bool) {
        let repairs = if deviated { self.repairs(kitchen.num_agents()) } else { Vec::new() };
        let repaired = repairs.into_iter().filter_map(|p| delivers(kitchen, &p)).min_by_key(|(cost, _)| *cost);
        self.plan = match repaired {
            Some((_, plan)) => {
                self.repairs += 1;
                Arc::new(plan)
            }
            None => {
                self.searches += usize::from(deviated);
                remembered(kitchen, if kitchen.step_count() == 0 { TEAM_START } else { TEAM_REPLAN })
            }
        };
        self.at = 0;
    }

    /// The repairs of the plan in hand after its step `at - 1` went wrong: that step redone by
    /// one agent while the others wait, then the rest; that agent's moves shifted a step later;
    /// the rest as it stands.
    fn repairs(&self, agents: usize) -> Vec<Vec<Vec<Action>>> {
        let Some(missed) = self.at.checked_sub(1).filter(|&m| m < self.plan.len()) else { return Vec::new() };
        let (from_missed, rest) = (&self.plan[missed..], &self.plan[self.at..]);
        let mut out = vec![rest.to_vec()];
        for d in 0..agents {
            let mut redo = vec![Action::Stay; agents];
            redo[d] = from_missed[0][d];
            out.push([vec![redo], rest.to_vec()].concat());
            let len = from_missed.len().max(rest.len());
            out.push(
                (0..len)
                    .map(|i| {
                        (0..agents)
                            .map(|s| {
                                let own = if s == d { from_missed } else { rest };
                                own.get(i).map_or(Action::Stay, |a| a[s])
                            })
                            .collect()
                    })
                    .collect(),
            );
        }
        out
    }
}

/// `plan` played from `kitchen` on a copy: its cost (steps and coldness) and the plan cut where
/// the dishes are delivered, if they are.
fn delivers(kitchen: &Kitchen, plan: &[Vec<Action>]) -> Option<(u32, Vec<Vec<Action>>)> {
    let mut k = kitchen.clone();
    let start = (u32::from(k.step_count()), k.coldness());
    for (i, joint) in plan.iter().enumerate() {
        if k.is_done() {
            break;
        }
        k.step(joint);
        if k.all_delivered() {
            let cost = u32::from(k.step_count()) - start.0 + k.coldness() - start.1;
            return Some((cost, plan[..=i].to_vec()));
        }
    }
    None
}

/// A level's kitchen as the key of a remembered plan.
struct Key {
    level: Level,
    node: Node,
    search: Search,
}

impl PartialEq for Key {
    fn eq(&self, other: &Self) -> bool {
        self.node == other.node && self.search == other.search && self.level == other.level
    }
}

impl Eq for Key {}

impl Hash for Key {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.node.hash(state);
    }
}

type Memory = Mutex<HashMap<Key, Arc<OnceLock<Arc<Vec<Vec<Action>>>>>>>;

/// The team's joint plan from `kitchen` at the start of an episode ([`super::plan`] with
/// [`TEAM_BUDGET`]), searched once for every agent, episode and thread that asks for it.
pub fn start_plan(kitchen: &Kitchen) -> Arc<Vec<Vec<Action>>> {
    remembered(kitchen, TEAM_START)
}

/// The team's joint plan from `kitchen` by `search`, searched once for every agent, episode and
/// thread that asks for the same kitchen.
fn remembered(kitchen: &Kitchen, search: Search) -> Arc<Vec<Vec<Action>>> {
    static MEMORY: OnceLock<Memory> = OnceLock::new();
    let key = Key { level: kitchen.level().clone(), node: Node::new(kitchen.clone()), search };
    let cell = {
        let mut memory = MEMORY.get_or_init(Memory::default).lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        if memory.len() >= REMEMBERED {
            memory.clear();
        }
        Arc::clone(memory.entry(key).or_default())
    };
    Arc::clone(cell.get_or_init(|| Arc::new(super::plan_within(kitchen, search.budget, search.searches).steps)))
}
