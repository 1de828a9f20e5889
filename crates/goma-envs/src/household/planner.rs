//! The household action planner: A* over macro actions on a *determinised* belief (one sampled
//! location per object), shared by the simulated human and by every assistant.
//!
//! The plan state is the agent's position (the node it walked to), what it holds, which candidate
//! objects it has delivered and which containers it has opened. Every macro action costs one step.

use std::collections::HashMap;

use goma_core::{astar_limited, SearchLimit};

use super::bitset::{BitSet, Wide};
use super::executor::{ScriptLine, Verb};
use super::goal::Predicate;
use super::graph::{NodeId, SceneGraph};
use super::layout::{Layout, PlaceKind};

/// A unit of work: a predicate and how many more objects it needs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Task {
    /// The predicate.
    pub predicate: Predicate,
    /// Objects still to deliver.
    pub need: u32,
}

/// The first action of a plan and the plan's cost (steps to finish the tasks).
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// What to do now; `None` when there is nothing to do (or nothing reachable).
    pub first: Option<ScriptLine>,
    /// Steps the plan takes.
    pub cost: f64,
    /// Whether the search finished (false: `first` comes from the best partial plan).
    pub complete: bool,
}

/// What the planner needs to know about the agent and its beliefs.
#[derive(Debug, Clone)]
pub struct PlanInput<'a> {
    /// The apartment (only its static structure and container states are read).
    pub graph: &'a SceneGraph,
    /// Places and tracked objects.
    pub layout: &'a Layout,
    /// The node the agent last walked to.
    pub at: Option<NodeId>,
    /// Objects in the agent's hands.
    pub hands: Vec<NodeId>,
    /// Sampled location value per tracked object.
    pub locations: &'a [usize],
    /// Which objects' locations the agent actually knows.
    pub known: &'a [bool],
    /// Objects the agent must not use (e.g. held by the other agent).
    pub excluded: &'a [bool],
    /// The tasks to plan for.
    pub tasks: &'a [Task],
    /// Search budget.
    pub max_expansions: usize,
    /// For [`action_values`]: score the actions at the plan's next walk instead of now (the
    /// grabs, opens and puts before it are the same whatever the agent is told).
    pub at_next_walk: bool,
}

#[derive(Debug, Clone)]
struct Cand {
    obj: NodeId,
    task: usize,
    /// Nodes to walk to, in order, before the object can be grabbed.
    chain: Vec<NodeId>,
    /// Index into `containers` of a closed container to open first.
    blocker: Option<usize>,
    place: Option<usize>,
    /// Its location is only sampled: grabbing it costs [`GUESS_COST`] more.
    guessed: bool,
}

impl Cand {
    /// Steps the plan model charges for grabbing it.
    fn grab_cost(&self) -> u32 {
        1 + if self.guessed { GUESS_COST } else { 0 }
    }
}

#[derive(Debug, Clone, PartialEq, Eq, Hash)]
struct State<O> {
    at: NodeId,
    hands: [u8; 2],
    /// Candidates delivered, by index (at most [`MAX_CANDS`], so one `u32`).
    delivered: u32,
    /// Containers opened, by index into the model's `containers` (as many as the episode has:
    /// a `u32` when they fit, else [`Wide`]).
    opened: O,
}

/// The most candidate objects one plan considers: their set is a `u32`, a hand holds an index
/// as a `u8`.
const MAX_CANDS: usize = 30;
const _: () = assert!(MAX_CANDS <= 32 && MAX_CANDS < u8::MAX as usize);

/// Candidates kept per task beyond its need (the cheapest by a one-step estimate).
pub const SPARE_CANDIDATES: usize = 1;

/// Extra steps the plan model charges for fetching an object whose location is only sampled:
/// the look that may find nothing (a walk and an open). An agent prefers a location it knows
/// (seen, or told) to a guess that looks up to this many steps cheaper, as a searcher that
/// weighs its uncertainty would.
pub const GUESS_COST: u32 = 2;

/// Actions whose cost-to-go is provably more than this many steps above the best are not
/// evaluated by [`action_values`] (their Boltzmann weight is below e^(-β·slack)).
pub const VALUE_SLACK: u32 = 3;

/// Plan toward `tasks` and return the first action.
pub fn plan(input: &PlanInput<'_>) -> Plan {
    let Some(model) = Model::new(input) else { return NOTHING_TO_DO };
    match model.start::<u32>() {
        Some(start) => plan_from(&model, &start, input),
        None => plan_from(&model, &model.start::<Wide>().expect("any count"), input),
    }
}

/// [`plan`] from `start`.
fn plan_from<O: BitSet>(model: &Model<'_>, start: &State<O>, input: &PlanInput<'_>) -> Plan {
    let limit = SearchLimit { max_expansions: input.max_expansions };
    let result = astar_limited(
        start,
        &|s: &State<O>| model.successors(s),
        &|s: &State<O>| model.heuristic(s),
        &|s: &State<O>| model.is_goal(s),
        limit,
    );
    let (path, cost, complete) = match result {
        Ok(Some((p, c))) => (p, c, true),
        Ok(None) => return NOTHING_TO_DO,
        Err((p, c)) => {
            let h = model.heuristic(p.last().expect("non-empty"));
            (p, c + h, false)
        }
    };
    let first = path.get(1).map(|next| model.action_between(&path[0], next));
    Plan { first, cost: f64::from(cost), complete }
}

/// The plan when there is nothing to do, or nothing reachable.
const NOTHING_TO_DO: Plan = Plan { first: None, cost: f64::INFINITY, complete: true };

/// Costs-to-go of every next action the plan model allows: `Q(a) = 1 + cost of the best plan
/// after a` (one A* per action). Empty when there is nothing to do.
pub fn action_values(input: &PlanInput<'_>) -> Vec<(ScriptLine, f64)> {
    let Some(model) = Model::new(input) else { return Vec::new() };
    match model.start::<u32>() {
        Some(start) => values_from(&model, &start, input),
        None => values_from(&model, &model.start::<Wide>().expect("any count"), input),
    }
}

/// [`action_values`] from `start`.
fn values_from<O: BitSet>(model: &Model<'_>, start: &State<O>, input: &PlanInput<'_>) -> Vec<(ScriptLine, f64)> {
    if model.is_goal(start) {
        return Vec::new();
    }
    let limit = SearchLimit { max_expansions: input.max_expansions };
    // Costs-to-go proved by earlier searches are a perfect heuristic for later ones.
    let mut exact: HashMap<State<O>, u32> = HashMap::new();
    // The best plan first: actions whose lower bound exceeds its cost by more than
    // VALUE_SLACK steps carry negligible Boltzmann mass and are left out.
    let (origin, best) = model.best_plan(start, input.at_next_walk, limit, &mut exact);
    let mut values = Vec::new();
    for (next, step) in model.successors(&origin) {
        if let Some(b) = best {
            if step + model.heuristic(&next) > b + VALUE_SLACK {
                continue;
            }
        }
        let h = |x: &State<O>| exact.get(x).copied().unwrap_or_else(|| model.heuristic(x));
        let succ = |s: &State<O>| model.successors(s);
        let rest = match astar_limited(&next, &succ, h, &|s: &State<O>| model.is_goal(s), limit) {
            Ok(Some((path, c))) => {
                for (node, l) in path.iter().cloned().zip(model.to_go(&path, c)) {
                    exact.entry(node).or_insert(l);
                }
                f64::from(c)
            }
            Ok(None) => continue,
            Err((p, c)) => f64::from(c + model.heuristic(p.last().expect("non-empty"))),
        };
        values.push((model.action_between(&origin, &next), f64::from(step) + rest));
    }
    values
}

/// The plan model of one call: the candidate objects, the closed containers, the tasks capped at
/// what the candidates can achieve, and the tables the search reads.
struct Model<'a> {
    graph: &'a SceneGraph,
    cands: Vec<Cand>,
    /// Closed containers (blockers of candidates, then of targets), by index.
    containers: Vec<NodeId>,
    /// Per task, the index of its closed target container.
    target_blocker: Vec<Option<usize>>,
    tasks: Vec<Task>,
    /// Per candidate, the previous interchangeable one (same task, place, chain and guess).
    prev_twin: Vec<Option<usize>>,
    /// Per task, the bit mask of its candidates.
    task_mask: Vec<u32>,
    /// Where the agent starts and its hands (candidate index + 1, `u8::MAX` for another object).
    start: (NodeId, [u8; 2]),
    /// Some candidate's source is some task's target.
    source_is_target: bool,
}

/// The index of container `id` in `containers`, added if new.
fn container_of(id: NodeId, containers: &mut Vec<NodeId>) -> usize {
    if let Some(i) = containers.iter().position(|&c| c == id) {
        i
    } else {
        containers.push(id);
        containers.len() - 1
    }
}

fn is_closed(graph: &SceneGraph, id: NodeId) -> bool {
    graph.node(id).is_some_and(super::graph::Node::is_closed)
}

/// The candidate objects of every task (the cheapest few by a one-step estimate), registering
/// the closed containers they sit in.
fn candidates(input: &PlanInput<'_>, containers: &mut Vec<NodeId>) -> Vec<Cand> {
    let layout = input.layout;
    let mut cands: Vec<Cand> = Vec::new();
    for (t, task) in input.tasks.iter().enumerate() {
        if task.need == 0 {
            continue;
        }
        let target_place = layout.place_of_node(task.predicate.target);
        let mut mine: Vec<(u32, Cand)> = Vec::new();
        for (i, &obj) in layout.objects.iter().enumerate() {
            if layout.object_class[i] != task.predicate.class || input.excluded[i] {
                continue;
            }
            if cands.iter().any(|c| c.obj == obj) {
                continue;
            }
            let v = input.locations[i];
            if input.hands.contains(&obj) {
                mine.push((0, Cand { obj, task: t, chain: vec![], blocker: None, place: None, guessed: false }));
                continue;
            }
            if layout.holder_seat(v).is_some() || Some(v) == target_place {
                continue;
            }
            let place = &layout.places[v];
            let chain = match (place.kind, input.known[i]) {
                (PlaceKind::Room | PlaceKind::Container, false) => vec![place.id, obj],
                _ => vec![layout.approach(v, obj)],
            };
            let blocker = (place.kind == PlaceKind::Openable && is_closed(input.graph, place.id))
                .then(|| container_of(place.id, containers));
            let cand = Cand { obj, task: t, chain, blocker, place: Some(v), guessed: !input.known[i] };
            // One-step estimate; a guess costs what its grab costs beyond one step more.
            let est = u32::from(Some(cand.chain[0]) != input.at)
                + u32::from(cand.blocker.is_some())
                + cand.chain.len() as u32
                + (cand.grab_cost() - 1);
            mine.push((est, cand));
        }
        mine.sort_by_key(|(e, c)| (*e, c.obj));
        mine.truncate(task.need as usize + SPARE_CANDIDATES);
        cands.extend(mine.into_iter().map(|(_, c)| c));
    }
    cands.truncate(MAX_CANDS);
    cands
}

impl<'a> Model<'a> {
    /// The model of `input`; None when the candidates can achieve nothing.
    fn new(input: &PlanInput<'a>) -> Option<Self> {
        let mut containers: Vec<NodeId> = Vec::new();
        let cands = candidates(input, &mut containers);
        let target_blocker: Vec<Option<usize>> = input
            .tasks
            .iter()
            .map(|t| {
                let id = t.predicate.target;
                (t.predicate.relation == super::goal::PlaceRelation::Inside && is_closed(input.graph, id))
                    .then(|| container_of(id, &mut containers))
            })
            .collect();
        let mut hands = [0u8; 2];
        for (k, h) in input.hands.iter().take(2).enumerate() {
            hands[k] = cands.iter().position(|c| c.obj == *h).map_or(u8::MAX, |i| i as u8 + 1);
        }
        hands.sort_unstable();
        let start = (input.at.unwrap_or(0), hands);
        // Plan for what the candidates can achieve: a goal that needs objects nobody can see yet
        // still lets the agent deliver what it can.
        let tasks: Vec<Task> = input
            .tasks
            .iter()
            .enumerate()
            .map(|(t, task)| Task {
                predicate: task.predicate.clone(),
                need: task.need.min(cands.iter().filter(|c| c.task == t).count() as u32),
            })
            .collect();
        if tasks.iter().all(|t| t.need == 0) {
            return None;
        }
        let prev_twin = (0..cands.len())
            .map(|i| {
                (0..i).rev().find(|&j| {
                    cands[j].task == cands[i].task
                        && cands[j].place == cands[i].place
                        && cands[j].chain == cands[i].chain
                        && cands[j].guessed == cands[i].guessed
                })
            })
            .collect();
        let task_mask = (0..tasks.len())
            .map(|t| cands.iter().enumerate().filter(|(_, c)| c.task == t).fold(0u32, |m, (i, _)| m | 1 << i))
            .collect();
        let source_is_target = cands.iter().any(|c| tasks.iter().any(|t| c.chain.last() == Some(&t.predicate.target)));
        let model = Model {
            graph: input.graph,
            cands,
            containers,
            target_blocker,
            tasks,
            prev_twin,
            task_mask,
            source_is_target,
            start,
        };
        Some(model)
    }

    /// The start state, its opened containers an `O`; `None` when they do not fit one.
    fn start<O: BitSet>(&self) -> Option<State<O>> {
        let (at, hands) = self.start;
        Some(State { at, hands, delivered: 0, opened: O::empty(self.containers.len())? })
    }

    fn delivered_for<O: BitSet>(&self, s: &State<O>, t: usize) -> u32 {
        (s.delivered & self.task_mask[t]).count_ones()
    }

    fn held_for<O: BitSet>(&self, s: &State<O>, t: usize) -> u32 {
        s.hands.iter().filter(|&&h| h != 0 && h != u8::MAX && self.cands[h as usize - 1].task == t).count() as u32
    }

    fn is_goal<O: BitSet>(&self, s: &State<O>) -> bool {
        self.tasks.iter().enumerate().all(|(t, task)| self.delivered_for(s, t) >= task.need)
    }

    /// Admissible: every remaining object needs a put and (unless held) a grab; with two hands a
    /// target with r objects to go needs ceil(r/2) visits and u objects to fetch need ceil(u/2)
    /// source visits, less the one the agent is at; a closed container must be opened when the
    /// open sources cannot supply a task, and a closed target before its first put.
    fn heuristic<O: BitSet>(&self, s: &State<O>) -> u32 {
        let mut h = 0;
        let mut ungrabbed_total = 0;
        let mut opens = 0;
        let mut per_target: Vec<(NodeId, u32, Option<usize>)> = Vec::new();
        for (t, task) in self.tasks.iter().enumerate() {
            let rem = task.need.saturating_sub(self.delivered_for(s, t));
            if rem == 0 {
                continue;
            }
            let held = self.held_for(s, t).min(rem);
            let ungrabbed = rem - held;
            h += rem + ungrabbed;
            ungrabbed_total += ungrabbed;
            if ungrabbed > 0 && self.open_supply(s, t) < ungrabbed {
                opens = 1;
            }
            match per_target.iter_mut().find(|(id, _, _)| *id == task.predicate.target) {
                Some(e) => e.1 += rem,
                None => per_target.push((task.predicate.target, rem, self.target_blocker[t])),
            }
        }
        let mut target_walks = 0;
        for &(id, rem, blocker) in &per_target {
            target_walks += rem.div_ceil(2).saturating_sub(u32::from(s.at == id));
            if blocker.is_some_and(|b| !s.opened.contains(b)) {
                h += 1;
            }
        }
        let at_source = ungrabbed_total > 0
            && self.cands.iter().enumerate().any(|(i, c)| {
                c.chain.last() == Some(&s.at) && s.delivered >> i & 1 == 0 && !s.hands.contains(&(i as u8 + 1))
            });
        let source_walks = ungrabbed_total.div_ceil(2).saturating_sub(u32::from(at_source));
        let walks = if self.source_is_target { target_walks.max(source_walks) } else { target_walks + source_walks };
        h + walks + opens
    }

    /// Candidates of task `t` still at their place, not behind a closed container.
    fn open_supply<O: BitSet>(&self, s: &State<O>, t: usize) -> u32 {
        (0..self.cands.len())
            .filter(|&i| {
                let c = &self.cands[i];
                self.task_mask[t] >> i & 1 == 1
                    && c.place.is_some()
                    && s.delivered >> i & 1 == 0
                    && !s.hands.contains(&(i as u8 + 1))
                    && c.blocker.is_none_or(|b| s.opened.contains(b))
            })
            .count() as u32
    }

    /// The next states of the plan model with their step costs: deliver what is held, fetch
    /// more, and the walks these need.
    fn successors<O: BitSet>(&self, s: &State<O>) -> Vec<(State<O>, u32)> {
        let mut out = Vec::new();
        let mut walks: Vec<NodeId> = Vec::new();
        self.deliveries(s, &mut out, &mut walks);
        self.fetches(s, &mut out, &mut walks);
        walks.sort_unstable();
        walks.dedup();
        for w in walks {
            out.push((State { at: w, ..s.clone() }, 1));
        }
        out
    }

    /// Put held objects at their targets (opening a closed target first), or walk there.
    fn deliveries<O: BitSet>(&self, s: &State<O>, out: &mut Vec<(State<O>, u32)>, walks: &mut Vec<NodeId>) {
        let free = usize::from(s.hands[0] == 0) + usize::from(s.hands[1] == 0);
        for &h in &s.hands {
            if h == 0 || h == u8::MAX {
                continue;
            }
            let i = h as usize - 1;
            let task = &self.tasks[self.cands[i].task];
            let target = task.predicate.target;
            if self.delivered_for(s, self.cands[i].task) >= task.need {
                continue;
            }
            if s.at == target {
                match self.target_blocker[self.cands[i].task] {
                    Some(b) if !s.opened.contains(b) => {
                        if free > 0 {
                            out.push((State { opened: s.opened.with(b), ..s.clone() }, 1));
                        }
                    }
                    _ => {
                        let mut hands = s.hands;
                        let k = hands.iter().position(|&x| x == h).expect("held");
                        hands[k] = 0;
                        hands.sort_unstable();
                        out.push((State { hands, delivered: s.delivered | 1 << i, ..s.clone() }, 1));
                    }
                }
            } else {
                walks.push(target);
            }
        }
    }

    /// Grab more candidates with a free hand (opening their container first), or walk to them.
    fn fetches<O: BitSet>(&self, s: &State<O>, out: &mut Vec<(State<O>, u32)>, walks: &mut Vec<NodeId>) {
        let free = usize::from(s.hands[0] == 0) + usize::from(s.hands[1] == 0);
        if free == 0 {
            return;
        }
        let in_hand = |i: usize| s.hands.contains(&(i as u8 + 1));
        for (i, c) in self.cands.iter().enumerate() {
            if in_hand(i) || s.delivered >> i & 1 == 1 || c.place.is_none() {
                continue;
            }
            let t = c.task;
            if self.delivered_for(s, t) + self.held_for(s, t) >= self.tasks[t].need {
                continue;
            }
            // Symmetry: interchangeable candidates (same task, same place) are fetched in order.
            if let Some(j) = self.prev_twin[i] {
                if !in_hand(j) && s.delivered >> j & 1 == 0 {
                    continue;
                }
            }
            let last = *c.chain.last().expect("non-empty chain");
            if s.at == last {
                match c.blocker {
                    Some(b) if !s.opened.contains(b) => {
                        out.push((State { opened: s.opened.with(b), ..s.clone() }, 1));
                    }
                    _ => {
                        let mut hands = s.hands;
                        let k = hands.iter().position(|&x| x == 0).expect("free hand");
                        hands[k] = i as u8 + 1;
                        hands.sort_unstable();
                        out.push((State { hands, ..s.clone() }, c.grab_cost()));
                    }
                }
            } else if c.chain.len() == 2 && s.at == c.chain[0] {
                walks.push(c.chain[1]);
            } else {
                walks.push(c.chain[0]);
            }
        }
    }

    /// Cost-to-go of every node on a path: every step costs 1 but a grab, which costs its
    /// candidate's grab cost (the one hand that is new after the step).
    fn to_go<O: BitSet>(&self, path: &[State<O>], total: u32) -> Vec<u32> {
        let mut left = total;
        let mut out = vec![total];
        for w in path.windows(2) {
            let grabbed = w[1].hands.iter().find(|&&h| h != 0 && h != u8::MAX && !w[0].hands.contains(&h));
            left = left.saturating_sub(grabbed.map_or(1, |&h| self.cands[h as usize - 1].grab_cost()));
            out.push(left);
        }
        out
    }

    /// The best plan from `start`: the state actions are scored from (`start`, or the plan's
    /// state before its first walk with `at_next_walk`) and its cost-to-go, recording the
    /// plan's costs-to-go in `exact`. No cost when the search fails.
    fn best_plan<O: BitSet>(
        &self,
        start: &State<O>,
        at_next_walk: bool,
        limit: SearchLimit,
        exact: &mut HashMap<State<O>, u32>,
    ) -> (State<O>, Option<u32>) {
        let mut origin = start.clone();
        let found = astar_limited(
            start,
            &|s: &State<O>| self.successors(s),
            &|s: &State<O>| self.heuristic(s),
            &|s: &State<O>| self.is_goal(s),
            limit,
        );
        let Ok(Some((path, c))) = found else { return (origin, None) };
        let left = self.to_go(&path, c);
        let mut from = 0;
        if at_next_walk {
            if let Some(k) = path.windows(2).position(|w| w[0].at != w[1].at) {
                from = k;
                origin = path[k].clone();
            }
        }
        let best = left[from];
        for (node, l) in path.into_iter().zip(left) {
            exact.insert(node, l);
        }
        (origin, Some(best))
    }

    /// The script line that takes plan state `a` to `b`.
    fn action_between<O: BitSet>(&self, a: &State<O>, b: &State<O>) -> ScriptLine {
        action_between(self.graph, &self.cands, &self.containers, &self.tasks, a, b)
    }
}

fn class(graph: &SceneGraph, id: NodeId) -> &str {
    graph.node(id).map_or("unknown", |n| n.class_name.as_str())
}

fn action_between<O: BitSet>(
    graph: &SceneGraph,
    cands: &[Cand],
    containers: &[NodeId],
    tasks: &[Task],
    a: &State<O>,
    b: &State<O>,
) -> ScriptLine {
    if a.at != b.at {
        return ScriptLine::new(Verb::Walk, class(graph, b.at), b.at);
    }
    if a.opened != b.opened {
        let k = (0..containers.len()).find(|&k| b.opened.contains(k) && !a.opened.contains(k)).expect("one opened");
        return ScriptLine::new(Verb::Open, class(graph, containers[k]), containers[k]);
    }
    if a.delivered != b.delivered {
        let i = (a.delivered ^ b.delivered).trailing_zeros() as usize;
        let p = &tasks[cands[i].task].predicate;
        let verb = match p.relation {
            super::goal::PlaceRelation::On => Verb::PutBack,
            super::goal::PlaceRelation::Inside => Verb::PutIn,
        };
        let obj = cands[i].obj;
        return ScriptLine::new2(verb, (class(graph, obj), obj), (class(graph, p.target), p.target));
    }
    let new = b.hands.iter().find(|h| **h != 0 && !a.hands.contains(h)).copied().unwrap_or(1);
    let obj = cands[new as usize - 1].obj;
    ScriptLine::new(Verb::Grab, class(graph, obj), obj)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::household::episode::load_episode;
    use crate::household::executor::execute;
    use crate::household::goal::goal_classes;
    use crate::household::graph::HUMAN_ID;

    fn tiny() -> (SceneGraph, Layout, Vec<Predicate>) {
        let ep = load_episode(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/tiny_kitchen.json"))
            .unwrap();
        let layout = Layout::new(&ep.graph, &goal_classes());
        (ep.graph, layout, ep.goal)
    }

    #[test]
    fn optimal_plan_with_full_knowledge_and_execution_reaches_the_goal() {
        let (mut graph, layout, goal) = tiny();
        let known = vec![true; layout.objects.len()];
        let excluded = vec![false; layout.objects.len()];
        let mut at = None;
        let mut steps = 0;
        let mut first_cost = None;
        while !crate::household::goal::goal_satisfied(&goal, &graph) {
            let locations: Vec<usize> = layout.objects.iter().map(|&o| layout.locate(&graph, o).unwrap()).collect();
            let tasks: Vec<Task> =
                goal.iter().map(|p| Task { predicate: p.clone(), need: p.count - p.satisfied_count(&graph) }).collect();
            let hands = graph.held_by(HUMAN_ID);
            let p = plan(&PlanInput {
                graph: &graph,
                layout: &layout,
                at,
                hands,
                locations: &locations,
                known: &known,
                excluded: &excluded,
                tasks: &tasks,
                max_expansions: 100_000,
                at_next_walk: false,
            });
            assert!(p.complete);
            first_cost.get_or_insert(p.cost);
            let line = p.first.expect("a plan exists");
            execute(&mut graph, HUMAN_ID, &line).unwrap_or_else(|e| panic!("{line}: {e}"));
            if line.verb == Verb::Walk {
                at = Some(line.args[0].id);
            }
            steps += 1;
            assert!(steps < 30);
        }
        // 3 objects: 3 grabs + 3 puts, 3 containers to open, 5 walks (fridge, cabinet, table, cabinet, table).
        assert_eq!(first_cost, Some(14.0));
        assert_eq!(steps, 14, "executing the plan step by step keeps its cost");
    }

    #[test]
    fn a_known_location_beats_an_equally_far_guess() {
        let (graph, layout, _) = tiny();
        // One plate for the table; plate 30 is in the kitchen fridge, plate 31 in the
        // living-room cabinet: the same number of macro steps either way.
        let task = Task {
            predicate: Predicate {
                relation: super::super::goal::PlaceRelation::On,
                class: "plate".into(),
                target: 20,
                count: 1,
            },
            need: 1,
        };
        let locations: Vec<usize> = layout.objects.iter().map(|&o| layout.locate(&graph, o).unwrap()).collect();
        let excluded = vec![false; layout.objects.len()];
        let first_walk = |known_plate: NodeId| {
            let known: Vec<bool> = layout.objects.iter().map(|&o| o == known_plate).collect();
            let p = plan(&PlanInput {
                graph: &graph,
                layout: &layout,
                at: Some(20),
                hands: vec![],
                locations: &locations,
                known: &known,
                excluded: &excluded,
                tasks: std::slice::from_ref(&task),
                max_expansions: 10_000,
                at_next_walk: false,
            });
            p.first.expect("a plan").args[0].id
        };
        assert_eq!(first_walk(31), 24, "goes to the cabinet it knows, not the fridge it guesses");
        assert_eq!(first_walk(30), 21, "goes to the fridge it knows");
    }

    #[test]
    fn nothing_to_do_gives_no_action() {
        let (graph, layout, goal) = tiny();
        let locations: Vec<usize> = layout.objects.iter().map(|&o| layout.locate(&graph, o).unwrap()).collect();
        let flags = vec![false; layout.objects.len()];
        let tasks: Vec<Task> = goal.iter().map(|p| Task { predicate: p.clone(), need: 0 }).collect();
        let p = plan(&PlanInput {
            graph: &graph,
            layout: &layout,
            at: None,
            hands: vec![],
            locations: &locations,
            known: &flags,
            excluded: &flags,
            tasks: &tasks,
            max_expansions: 1000,
            at_next_walk: false,
        });
        assert!(p.first.is_none());
    }

    #[test]
    fn closed_containers_hide_their_contents() {
        let (mut graph, layout, _) = tiny();
        execute(&mut graph, HUMAN_ID, &ScriptLine::parse("[walk] <fridge> (21)").unwrap()).unwrap();
        let plate = layout.object_of_node(30).unwrap();
        let obs = crate::household::layout::observe(&layout, &graph, 0);
        assert!(!obs.seen.iter().any(|(i, _)| *i == plate), "plate inside the closed fridge is hidden");
        execute(&mut graph, HUMAN_ID, &ScriptLine::parse("[open] <fridge> (21)").unwrap()).unwrap();
        let obs = crate::household::layout::observe(&layout, &graph, 0);
        let fridge = layout.place_of_node(21).unwrap();
        assert!(obs.seen.contains(&(plate, fridge)));
        // The apple on the living-room coffee table is in another room: not seen.
        let apple = layout.object_of_node(33).unwrap();
        assert!(!obs.seen.iter().any(|(i, _)| *i == apple));
    }
}
