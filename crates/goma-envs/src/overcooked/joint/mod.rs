//! The joint planner of the `joint-optimal` reference: every agent's moves planned together over
//! the true kitchen, by A* ([`goma_core::astar_limited`]) over joint actions (5 per agent, 25 a
//! step for two), each successor a copy of the kitchen stepped by [`Kitchen::step`] — so
//! collisions, swaps and the agent order of interactions are the dynamics' own.
//!
//! What it minimises is the episode's cost without utterances: one per step plus the coldness of
//! each dish in the step it is delivered (`L + coldness`, the cost of every method, which says
//! nothing). Its heuristic (`remaining`) bounds the steps still needed and counts no coldness,
//! so it is admissible and the search, when it finishes, returns an optimal plan: no team of
//! the same kitchen — whoever plays its seats, whatever they say — delivers with a lower
//! `steps + coldness` ([`PlanBound::Exact`]). Where nothing is cooked, as on every shared-room
//! level, that is the fewest steps.
//!
//! Kitchens are searched as what is left of the episode: two kitchens with the agents on the same
//! cells holding the same things, the same objects on the same cells, the same recipes still
//! pending, and cooked items as old, are one node whatever their step count.
//!
//! Over [`BUDGET`] expanded nodes the search stops and the plan so far goes to the node that
//! looked closest to done; from there it searches again, budget by budget, until the dishes are
//! delivered, the episode's step limit or [`MAX_SEARCHES`] ([`PlanBound::Budget`]: a plan, no
//! longer a bound). A node keeps the kitchen it was first reached with, whose step count may be
//! above the node's best cost; the step limit is checked on it, which can only cut plans of 99
//! steps or more.

mod remaining;

use std::hash::{Hash, Hasher};

use goma_core::{astar_limited, SearchLimit};

use super::kitchen::{Action, Kitchen};
use super::object::{Item, ItemState, Object};
use super::MAX_STEPS;
pub use crate::eval::PlanBound;

/// The expanded nodes one search may take before it settles for the best plan it has found
/// (a search that uses it all takes about 40 s and 4.5 GB on a shared-room level, 7 GB on the
/// paper's two-room kitchens, release build; the exact plans of the shared-room levels need up
/// to 1.4 million).
pub const BUDGET: usize = 2_000_000;

/// The most searches one plan runs: past them, a plan that has not delivered ends there (its
/// agents then stay).
pub const MAX_SEARCHES: usize = 16;

/// A plan for every agent of a kitchen.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JointPlan {
    /// Each step's actions, one per agent.
    pub steps: Vec<Vec<Action>>,
    /// Whether the search finished (the plan is optimal) or ran out of budget.
    pub bound: PlanBound,
    /// The nodes expanded, over every search.
    pub expanded: usize,
}

/// A kitchen as what is left of its episode: equal and hashed by the agents, the objects
/// (cooked items by how long they have been hot) and the recipes pending, not by its step count.
#[derive(Clone)]
struct Node(Kitchen);

/// `item` with its hot-since stamp replaced by its age at step `now`.
fn aged(item: Item, now: u16) -> Item {
    match item.state {
        ItemState::Cooked { since } => Item { state: ItemState::Cooked { since: now.saturating_sub(since) }, ..item },
        _ => item,
    }
}

/// Whether `a` at step `ta` and `b` at step `tb` hold the same items, as old.
fn same_object(a: &Object, ta: u16, b: &Object, tb: u16) -> bool {
    a.has_plate() == b.has_plate()
        && a.items().len() == b.items().len()
        && a.items().iter().zip(b.items()).all(|(x, y)| aged(*x, ta) == aged(*y, tb))
}

fn hash_object<H: Hasher>(o: &Object, now: u16, state: &mut H) {
    o.has_plate().hash(state);
    for item in o.items() {
        aged(*item, now).hash(state);
    }
}

impl PartialEq for Node {
    fn eq(&self, other: &Self) -> bool {
        let (a, b) = (&self.0, &other.0);
        let (ta, tb) = (a.step_count(), b.step_count());
        let same = |x: &Option<Object>, y: &Option<Object>| match (x, y) {
            (Some(x), Some(y)) => same_object(x, ta, y, tb),
            (None, None) => true,
            _ => false,
        };
        a.delivered_mask() == b.delivered_mask()
            && a.agents().len() == b.agents().len()
            && a.agents().iter().zip(b.agents()).all(|(x, y)| x.pos == y.pos && same(&x.holding, &y.holding))
            && a.objects().len() == b.objects().len()
            && a.objects().iter().zip(b.objects()).all(|((p, x), (q, y))| p == q && same_object(x, ta, y, tb))
    }
}

impl Eq for Node {}

impl Hash for Node {
    fn hash<H: Hasher>(&self, state: &mut H) {
        let k = &self.0;
        let now = k.step_count();
        k.delivered_mask().hash(state);
        for a in k.agents() {
            a.pos.hash(state);
            a.holding.is_some().hash(state);
            if let Some(o) = &a.holding {
                hash_object(o, now, state);
            }
        }
        for (p, o) in k.objects() {
            p.hash(state);
            hash_object(o, now, state);
        }
    }
}

/// Every joint action of `agents` agents, the first agent's action varying slowest.
fn joint_actions(agents: usize) -> Vec<Vec<Action>> {
    let mut out = vec![Vec::new()];
    for _ in 0..agents {
        out = out.into_iter().flat_map(|prefix| Action::ALL.map(|a| [prefix.clone(), vec![a]].concat())).collect();
    }
    out
}

/// The kitchens one joint step from `node`, each once, with the cost of the step (1 plus the
/// coldness of a dish it delivers); none once the step limit is reached.
fn successors(node: &Node, joint: &[Vec<Action>]) -> Vec<(Node, u32)> {
    let mut out: Vec<(Node, u32)> = Vec::new();
    if node.0.step_count() >= MAX_STEPS {
        return out;
    }
    for actions in joint {
        let mut next = node.0.clone();
        next.step(actions);
        let next = Node(next);
        if next == *node || out.iter().any(|(n, _)| *n == next) {
            continue;
        }
        let cost = 1 + next.0.coldness() - node.0.coldness();
        out.push((next, cost));
    }
    out
}

/// The joint action that takes `from` to `to`.
fn action_between(from: &Node, to: &Node, joint: &[Vec<Action>]) -> Option<Vec<Action>> {
    joint
        .iter()
        .find(|actions| {
            let mut next = from.0.clone();
            next.step(actions);
            Node(next) == *to
        })
        .cloned()
}

/// One A* search from `start` within `budget` expanded nodes: the path (start first), whether it
/// finished, and the nodes it expanded. A finished search without a path (the recipes cannot be
/// delivered) gives the start alone.
fn search(start: &Node, joint: &[Vec<Action>], budget: usize) -> (Vec<Node>, bool, usize) {
    let mut remaining = remaining::Remaining::new(start.0.layout());
    let mut expanded = 0usize;
    let found = astar_limited(
        start,
        |n: &Node| {
            expanded += 1;
            successors(n, joint)
        },
        |n: &Node| remaining.bound(&n.0),
        |n: &Node| n.0.all_delivered(),
        SearchLimit { max_expansions: budget },
    );
    match found {
        Ok(Some((path, _))) => (path, true, expanded),
        Ok(None) => (vec![start.clone()], true, expanded),
        Err((path, _)) => (path, false, expanded),
    }
}

/// The search's heuristic on `kitchen`: a lower bound on the steps until every pending recipe is
/// delivered (`remaining`; `2^20` when they cannot all be).
pub fn lower_bound(kitchen: &Kitchen) -> u32 {
    remaining::Remaining::new(kitchen.layout()).bound(kitchen)
}

/// Plan every agent's moves from `kitchen` together, within `budget` expanded nodes per search
/// ([`BUDGET`] is the reference's): optimal when the first search finishes ([`PlanBound::Exact`]);
/// otherwise searched again from the best node of each search until the dishes are delivered,
/// the step limit is reached, a search makes no progress or [`MAX_SEARCHES`] searches ran
/// ([`PlanBound::Budget`]).
pub fn plan(kitchen: &Kitchen, budget: usize) -> JointPlan {
    let joint = joint_actions(kitchen.num_agents());
    let mut at = Node(kitchen.clone());
    let mut out = JointPlan { steps: Vec::new(), bound: PlanBound::Exact, expanded: 0 };
    for _ in 0..MAX_SEARCHES {
        let (path, finished, expanded) = search(&at, &joint, budget);
        out.expanded += expanded;
        for pair in path.windows(2) {
            match action_between(&pair[0], &pair[1], &joint) {
                Some(actions) => out.steps.push(actions),
                None => return out,
            }
        }
        if finished {
            return out;
        }
        out.bound = PlanBound::Budget;
        // Replayed from the start: the path's kitchens may carry another step count.
        let mut replayed = kitchen.clone();
        out.steps.iter().for_each(|actions| drop(replayed.step(actions)));
        if path.len() < 2 || replayed.is_done() {
            return out;
        }
        at = Node(replayed);
    }
    out
}
