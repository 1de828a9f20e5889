//! GOMA in the household: the domain view `goma-core` plans through (costs-to-go from the shared
//! A* planner, the human's sampled observations) and the vocabulary of its messages.
//!
//! Sub-states are the locations of the tracked objects (one factor each, see
//! [`Layout`]). The assistant tracks where the human is and what it carries; it does not see
//! what the human sees, and infers that with particles.

use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};

use goma_core::{Agent, Belief, Categorical, GoalId, GomaDomain, Rng, Utterance, Vocabulary};

use super::agents::{guess_off_targets, tasks_with_need};
use super::belief::observe_into;
use super::executor::ScriptLine;
use super::goal::GoalSpace;
use super::goal::{PlaceRelation, Predicate};
use super::graph::{NodeId, SceneGraph};
use super::layout::{observation, Layout, Observation, PlaceKind, CHARACTERS};
use super::message::{location_name, object_name, parse_location_name, parse_object_name};
use super::planner::{action_values, plan, PlanInput, Task};

/// One step's view of the household for GOMA's planner calls.
pub struct HouseholdView<'a> {
    /// Places and tracked objects.
    pub layout: &'a Layout,
    /// The apartment: structure and container states (known to all), positions and hands.
    pub graph: &'a SceneGraph,
    /// Hypotheses about the human's goal.
    pub goal_space: &'a GoalSpace,
    /// What the human asked the assistant to do.
    pub request: &'a [Predicate],
    /// The assistant's own belief (for the work it believes remains).
    pub robot_belief: &'a Belief,
    /// The node each seat last walked to.
    pub at: [Option<NodeId>; 2],
    /// Prior of an object the human has not seen.
    pub prior: &'a Categorical,
    /// Entropy below which a location is known.
    pub h_max: f64,
    /// A* budget per search.
    pub max_expansions: usize,
    /// Sub-states already talked about (not shared or asked again).
    pub skip: &'a [bool],
    /// Memo of planner results by their inputs (plans are pure functions of them).
    pub memo: PlanMemo,
    /// Score policies at each agent's next walk rather than its very next action (GOMA's
    /// decisions); goal inference scores the action actually taken, so it leaves this off.
    pub at_next_walk: bool,
}

/// A memo of action values and plan costs keyed by everything the planner reads; safe to share
/// across threads (equal inputs give equal outputs, so which thread fills an entry never
/// changes a result).
#[derive(Debug, Default)]
pub struct PlanMemo {
    values: std::sync::Mutex<std::collections::HashMap<u64, Vec<(ScriptLine, f64)>>>,
    costs: std::sync::Mutex<std::collections::HashMap<u64, f64>>,
}

/// What the planner reads of one agent beyond the view: its hands, the locations it plans on,
/// which it knows, which it leaves alone.
struct AgentInput {
    hands: Vec<NodeId>,
    locations: Vec<usize>,
    known: Vec<bool>,
    excluded: Vec<bool>,
}

impl HouseholdView<'_> {
    fn with_need(&self, belief: &Belief, seat: usize, preds: &[Predicate]) -> Vec<Task> {
        tasks_with_need(self.layout, self.graph, belief, seat, preds)
    }

    /// Whether the assistant believes the request still needs objects.
    fn robot_on_request(&self) -> bool {
        self.with_need(self.robot_belief, 1, self.request).iter().any(|t| t.need > 0)
    }

    /// The human's part of goal `g`: the predicates it did not delegate.
    pub fn human_own(&self, goal: GoalId) -> Vec<Predicate> {
        self.goal_space.goals[goal]
            .iter()
            .filter(|p| !self.request.iter().any(|r| r.class == p.class && r.target == p.target))
            .cloned()
            .collect()
    }

    /// The tasks `agent` works on under goal `g`, with the need its belief leaves: the human its
    /// own part, then what it delegated; the assistant the request, then the rest of `g`.
    pub fn tasks(&self, agent: Agent, belief: &Belief, goal: GoalId) -> Vec<Task> {
        let own = self.human_own(goal);
        let groups: [Vec<Predicate>; 2] = match agent {
            Agent::Human => [own, self.request.to_vec()],
            Agent::Robot => [self.request.to_vec(), own],
        };
        let seat = usize::from(agent == Agent::Robot);
        for group in &groups {
            let tasks = self.with_need(belief, seat, group);
            if tasks.iter().any(|t| t.need > 0) {
                return tasks;
            }
        }
        Vec::new()
    }

    /// Classes `agent` works on now under goal `g` (by the assistant's belief of what remains).
    fn classes(&self, agent: Agent, goal: GoalId) -> Vec<String> {
        self.tasks(agent, self.robot_belief, goal).into_iter().map(|t| t.predicate.class).collect()
    }

    /// The observation the human would make if the world were `state` (the one observation
    /// model, [`observation`], on imagined locations: an object is in view where its place is).
    pub fn human_observation(&self, state: &[usize]) -> Observation {
        let in_view = |room, _, v| self.layout.place_in_view(self.graph, v, room);
        observation(self.layout, self.graph, 0, state.iter().copied().enumerate(), in_view)
    }
}

impl HouseholdView<'_> {
    /// What the planner reads of `seat` planning toward `tasks` on (`belief`, `sample`): never
    /// fetch from a target an object only sampled there, objects in hand are in hand, objects
    /// the other seat holds are left alone.
    fn agent_input(&self, seat: usize, belief: &Belief, sample: &[usize], tasks: &[Task]) -> AgentInput {
        let n = self.layout.objects.len();
        let known: Vec<bool> = (0..n).map(|i| belief.entropy(i) < self.h_max).collect();
        let excluded: Vec<bool> = (0..n).map(|i| self.layout.holder_seat(sample[i]) == Some(1 - seat)).collect();
        let hands = self.graph.held_by(CHARACTERS[seat]);
        let mut locations = sample.to_vec();
        for (i, loc) in locations.iter_mut().enumerate() {
            if !known[i] {
                *loc = guess_off_targets(self.layout, belief.factor(i), &self.layout.object_class[i], tasks, *loc);
            }
            if hands.contains(&self.layout.objects[i]) {
                *loc = self.layout.held_value(seat);
            }
        }
        AgentInput { hands, locations, known, excluded }
    }

    /// The memo key of a planner call: only objects of the tasks' classes reach the planner.
    fn plan_key(&self, seat: usize, tasks: &[Task], input: &AgentInput, at_next_walk: bool) -> u64 {
        let mut h = DefaultHasher::new();
        (seat, self.at[seat], &input.hands, at_next_walk).hash(&mut h);
        for t in tasks {
            (&t.predicate, t.need).hash(&mut h);
        }
        for i in 0..self.layout.objects.len() {
            if tasks.iter().any(|t| t.predicate.class == self.layout.object_class[i]) {
                // Whether a location is known changes the plan everywhere (a guess costs
                // GUESS_COST more), so it is part of the key.
                (i, input.locations[i], input.known[i], input.excluded[i]).hash(&mut h);
            }
        }
        h.finish()
    }

    fn plan_input<'b>(
        &'b self,
        seat: usize,
        tasks: &'b [Task],
        input: &'b AgentInput,
        at_next_walk: bool,
    ) -> PlanInput<'b> {
        PlanInput {
            graph: self.graph,
            layout: self.layout,
            at: self.at[seat],
            hands: input.hands.clone(),
            locations: &input.locations,
            known: &input.known,
            excluded: &input.excluded,
            tasks,
            max_expansions: self.max_expansions,
            at_next_walk,
        }
    }

    /// The steps the shared planner predicts `agent` needs for the work it does now under goal
    /// `goal` ([`HouseholdView::tasks`]), planning on (`belief`, `sample`) from where it stands:
    /// the cost of its best plan, a guessed location charged [`GUESS_COST`] more (the look that
    /// may find nothing); the plan's cost plus the heuristic's bound on the rest when the search
    /// budget runs out; 0 when it has nothing to do or nothing it can fetch.
    ///
    /// [`GUESS_COST`]: super::planner::GUESS_COST
    pub fn plan_cost(&self, agent: Agent, belief: &Belief, sample: &[usize], goal: GoalId) -> f64 {
        let seat = usize::from(agent == Agent::Robot);
        let tasks = self.tasks(agent, belief, goal);
        if tasks.is_empty() {
            return 0.0;
        }
        let input = self.agent_input(seat, belief, sample, &tasks);
        let key = self.plan_key(seat, &tasks, &input, false);
        if let Some(&c) = self.memo.costs.lock().expect("plan memo").get(&key) {
            return c;
        }
        let cost = plan(&self.plan_input(seat, &tasks, &input, false)).cost;
        let cost = if cost.is_finite() { cost } else { 0.0 };
        self.memo.costs.lock().expect("plan memo").insert(key, cost);
        cost
    }
}

impl GomaDomain for HouseholdView<'_> {
    type Action = ScriptLine;

    fn action_values(&self, agent: Agent, belief: &Belief, sample: &[usize], goal: GoalId) -> Vec<(ScriptLine, f64)> {
        let seat = usize::from(agent == Agent::Robot);
        let tasks = self.tasks(agent, belief, goal);
        if tasks.is_empty() {
            return Vec::new();
        }
        let input = self.agent_input(seat, belief, sample, &tasks);
        let key = self.plan_key(seat, &tasks, &input, self.at_next_walk);
        if let Some(v) = self.memo.values.lock().expect("plan memo").get(&key) {
            return v.clone();
        }
        let values = action_values(&self.plan_input(seat, &tasks, &input, self.at_next_walk));
        self.memo.values.lock().expect("plan memo").insert(key, values.clone());
        values
    }

    fn goal_key(&self, agent: Agent, goal: GoalId) -> u64 {
        let mut h = DefaultHasher::new();
        match agent {
            // The robot works on the request while it believes any of it remains.
            Agent::Robot if self.robot_on_request() => {
                0u8.hash(&mut h);
            }
            // Otherwise the plans depend on which classes go where (counts matter only near the end).
            _ => {
                1u8.hash(&mut h);
                let own = self.human_own(goal);
                let mut k: Vec<(&str, NodeId)> = own.iter().map(|p| (p.class.as_str(), p.target)).collect();
                k.sort_unstable();
                k.hash(&mut h);
            }
        }
        h.finish()
    }

    /// A pruning hint: only objects of the classes `agent` works on now under `goal` can
    /// change its plan.
    fn relevant(&self, agent: Agent, factor: usize, goal: GoalId) -> bool {
        self.classes(agent, goal).contains(&self.layout.object_class[factor])
    }

    /// The household's speaking rules (whatever the goal): nothing is said twice; objects in
    /// someone's hands are neither shared as locations nor asked about; and a share tells the
    /// human nothing it sees where it stands, nor about the request's objects while the
    /// assistant still works on the request.
    fn may_say(&self, utterance: &Utterance) -> bool {
        let Some(factor) = utterance.factor() else { return true };
        if self.skip.get(factor).copied().unwrap_or(false) {
            return false;
        }
        let value = match utterance {
            Utterance::Share { value, .. } => value.argmax(),
            _ => self.robot_belief.factor(factor).argmax(),
        };
        if self.layout.holder_seat(value).is_some() {
            return false;
        }
        if !matches!(utterance, Utterance::Share { .. }) {
            return true;
        }
        // The human sees what is where it stands (it walked there to look) without being told.
        if self.at[0].is_some() && self.layout.places.get(value).map(|p| p.id) == self.at[0] {
            return false;
        }
        // While the assistant still works on the request, objects of the request are its own to
        // fetch: telling the human about them could only make both go for them.
        let class = &self.layout.object_class[factor];
        !(self.request.iter().any(|p| &p.class == class) && self.robot_on_request())
    }

    fn observe_human(&self, particle: &mut Belief, state: &[usize], _rng: &mut Rng) {
        let obs = self.human_observation(state);
        observe_into(particle, self.prior, self.layout, &obs, 0);
    }
}

/// Names of the household's sub-states: `plate_459`, and `inside_plate_459_306` for a value.
pub struct HouseholdVocabulary<'a> {
    /// Places and tracked objects.
    pub layout: &'a Layout,
}

impl HouseholdVocabulary<'_> {
    fn relation(&self, place: usize) -> PlaceRelation {
        match self.layout.places[place].kind {
            PlaceKind::Surface => PlaceRelation::On,
            _ => PlaceRelation::Inside,
        }
    }
}

impl Vocabulary for HouseholdVocabulary<'_> {
    fn factor_name(&self, factor: usize) -> String {
        object_name(&self.layout.object_class[factor], self.layout.objects[factor])
    }

    fn value_name(&self, factor: usize, value: usize) -> String {
        let (class, id) = (&self.layout.object_class[factor], self.layout.objects[factor]);
        match self.layout.places.get(value) {
            Some(p) => location_name(self.relation(value), class, id, p.id),
            None => format!("held_{}_{}", self.factor_name(factor), CHARACTERS[value - self.layout.places.len()]),
        }
    }

    fn parse_factor(&self, name: &str) -> Option<usize> {
        let (_, id) = parse_object_name(name).ok()?;
        let i = self.layout.object_of_node(id)?;
        (self.factor_name(i) == name).then_some(i)
    }

    /// The messages' location names (one parser with [`super::message::Message::parse`]), and
    /// `held_plate_459_1` for an object in a character's hands.
    fn parse_value(&self, name: &str) -> Option<(usize, usize)> {
        let (factor, value) = if let Some(rest) = name.strip_prefix("held_") {
            let (obj, who) = rest.rsplit_once('_')?;
            let who: NodeId = who.parse().ok()?;
            (self.parse_factor(obj)?, self.layout.held_value(CHARACTERS.iter().position(|&c| c == who)?))
        } else {
            let (_, obj, place) = parse_location_name(name).ok()?;
            (self.parse_factor(obj)?, self.layout.place_of_node(place)?)
        };
        (self.value_name(factor, value) == name).then_some((factor, value))
    }

    fn domain_size(&self, _factor: usize) -> usize {
        self.layout.domain()
    }
}
