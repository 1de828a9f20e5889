//! The household agents: the simulated human and the assistant's shared machinery (belief,
//! determinisation, planning toward tasks, goal inference from observed actions).

use goma_core::{derive_seed, seeded_rng, Rng};
use rand::RngExt;

use super::belief::LocationBelief;
use super::executor::{ScriptLine, Verb};
use super::goal::{Goal, Predicate};
use super::graph::{NodeId, SceneGraph};
use super::layout::{observe, Layout, Observation, PlaceKind, CHARACTERS};
use super::message::{share_message, Message};
use super::planner::{plan, Plan, PlanInput, Task};

/// Who knows where which objects are at the start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Knowledge {
    /// Each agent knows each object's location independently, with probability
    /// `human_p_known` / `assistant_p_known` (the authors' code: 0.15 / 0.85).
    #[default]
    Random,
    /// The paper's Fig. 5 condition: each agent knows where the objects of the *other* agent's
    /// part of the goal are and none of its own part (the request is the assistant's part, the
    /// rest the human's); other objects as in `Random`.
    Complementary,
}

impl Knowledge {
    /// Every condition.
    pub const ALL: [Knowledge; 2] = [Knowledge::Random, Knowledge::Complementary];

    /// The condition's name (`random`, `complementary`).
    pub fn name(self) -> &'static str {
        match self {
            Knowledge::Random => "random",
            Knowledge::Complementary => "complementary",
        }
    }
}

crate::experiment::eval::method_names!(Knowledge, "knowledge condition");

/// Settings of the household agents, with the paper's defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct HouseholdConfig {
    /// Probability the human knows an object's location at the start (0.15).
    pub human_p_known: f64,
    /// Probability the assistant knows an object's location at the start (0.85).
    pub assistant_p_known: f64,
    /// Who knows what at the start (`random`).
    pub knowledge: Knowledge,
    /// Entropy below which a location counts as known (nats).
    pub h_max: f64,
    /// A* expansion budget of the plan an agent acts on.
    pub max_expansions: usize,
    /// A* expansion budget of each cost-to-go behind a policy (GOMA's planner calls, goal inference).
    pub value_expansions: usize,
    /// GOMA scores policies at each agent's next walk (true), not its very next macro action:
    /// the grabs and puts before a walk are the same whatever it is told, so a share that will
    /// redirect that walk is scored while it can still arrive in time.
    pub score_at_next_walk: bool,
    /// Condition 1 of the paper: the assistant is told the human's whole goal with the request
    /// (default false: it infers the goal, condition 2).
    pub known_goal: bool,
    /// GOMA's settings (particles, β, ε, H_max, C); `h_max` above is the household's own.
    pub goma: goma_core::GomaConfig,
}

impl Default for HouseholdConfig {
    fn default() -> Self {
        Self {
            human_p_known: 0.15,
            assistant_p_known: 0.85,
            knowledge: Knowledge::Random,
            h_max: 0.1,
            max_expansions: 4000,
            value_expansions: 150,
            known_goal: false,
            score_at_next_walk: true,
            goma: goma_core::GomaConfig::default(),
        }
    }
}

/// What every household agent carries: its seat, belief, position and committed determinisation.
#[derive(Debug)]
pub struct Body {
    /// 0 human, 1 assistant.
    pub seat: usize,
    /// Level-0 belief over object locations.
    pub belief: LocationBelief,
    /// The node it last walked to.
    pub at: Option<NodeId>,
    /// One committed sampled location per object, redrawn only when the belief rules it out.
    pub sample: Vec<usize>,
    rng: Rng,
    seed: u64,
    redraws: Vec<u64>,
}

impl Clone for Body {
    fn clone(&self) -> Self {
        Body {
            seat: self.seat,
            belief: self.belief.clone(),
            at: self.at,
            sample: self.sample.clone(),
            rng: goma_core::copy_rng(&self.rng),
            seed: self.seed,
            redraws: self.redraws.clone(),
        }
    }
}

impl Body {
    /// A body with an initial belief drawn with `p_known` where `forced` does not settle it
    /// ([`starting_knowledge`]).
    pub fn new(
        seat: usize,
        layout: &Layout,
        graph: &SceneGraph,
        p_known: f64,
        forced: &[Option<bool>],
        seed: u64,
    ) -> Self {
        let mut rng = seeded_rng(seed);
        let belief = LocationBelief::initial(layout, graph, p_known, forced, &mut rng);
        // One random stream per object: what happens to one object's belief (a message, a
        // sighting) never changes where the agent imagines the others (common random numbers
        // across methods, so paired comparisons measure the method, not the noise).
        let sample = (0..layout.objects.len())
            .map(|i| belief.belief.factor(i).sample(&mut seeded_rng(derive_seed(seed, &[7, i as u64, 0]))))
            .collect();
        Self { seat, belief, at: None, sample, rng, seed, redraws: vec![0; layout.objects.len()] }
    }

    /// A body imagined with `belief` at `at` (a play-out's human, from a particle of the
    /// assistant's mind): its determinisation is drawn from the belief as [`Body::new`] draws it.
    pub fn imagined(seat: usize, belief: LocationBelief, at: Option<NodeId>, seed: u64) -> Self {
        let sample = (0..belief.belief.len())
            .map(|i| belief.belief.factor(i).sample(&mut seeded_rng(derive_seed(seed, &[7, i as u64, 0]))))
            .collect();
        let redraws = vec![0; belief.belief.len()];
        Self { seat, belief, at, sample, rng: seeded_rng(seed), seed, redraws }
    }

    /// Its random streams drawn afresh from `seed` (a play-out's copy; the determinisation
    /// stays as it is).
    pub fn reseed(&mut self, seed: u64) {
        self.rng = seeded_rng(seed);
        self.seed = seed;
        self.redraws.iter_mut().for_each(|r| *r = 0);
    }

    /// Observe and keep the determinisation consistent with the belief.
    pub fn perceive(&mut self, layout: &Layout, graph: &SceneGraph) -> Observation {
        let obs = observe(layout, graph, self.seat);
        self.belief.observe(layout, &obs, self.seat);
        self.refresh_samples();
        obs
    }

    /// Redraw the samples that the belief now rules out (or that a message settled).
    pub fn refresh_samples(&mut self) {
        for i in 0..self.sample.len() {
            let f = self.belief.belief.factor(i);
            if f.prob(self.sample[i]) <= 1e-9 || f.prob(f.argmax()) > 0.999 {
                self.redraws[i] += 1;
                self.sample[i] = f.sample(&mut seeded_rng(derive_seed(self.seed, &[7, i as u64, self.redraws[i]])));
            }
        }
    }

    /// How many objects this agent believes already satisfy `p` (seen there).
    pub fn believed_satisfied(&self, layout: &Layout, p: &Predicate) -> u32 {
        believed_satisfied(layout, &self.belief.belief, p)
    }

    /// Tasks for predicates, with the need this agent believes remains. Objects of a predicate's
    /// class already in hand are always delivered: an extra one on the table costs nothing, one
    /// kept in hand can block the team.
    pub fn tasks(&self, layout: &Layout, graph: &SceneGraph, preds: &[Predicate]) -> Vec<Task> {
        tasks_with_need(layout, graph, &self.belief.belief, self.seat, preds)
    }

    /// Plan toward `tasks` on the committed determinisation.
    pub fn plan(&self, layout: &Layout, graph: &SceneGraph, tasks: &[Task], max_expansions: usize, h_max: f64) -> Plan {
        self.plan_leaving(layout, graph, tasks, max_expansions, h_max, &[])
    }

    /// [`Body::plan`] leaving alone the objects flagged in `leave` (e.g. those the other agent
    /// was told about and will fetch).
    pub fn plan_leaving(
        &self,
        layout: &Layout,
        graph: &SceneGraph,
        tasks: &[Task],
        max_expansions: usize,
        h_max: f64,
        leave: &[bool],
    ) -> Plan {
        let me = CHARACTERS[self.seat];
        let hands = graph.held_by(me);
        let other_seat = 1 - self.seat;
        let known: Vec<bool> = (0..layout.objects.len()).map(|i| self.belief.knows(i, h_max)).collect();
        let excluded: Vec<bool> = (0..layout.objects.len())
            .map(|i| layout.holder_seat(self.sample[i]) == Some(other_seat) || leave.get(i).copied().unwrap_or(false))
            .collect();
        let mut locations = self.sample.clone();
        // Never plan to fetch from a target an object only sampled there.
        for (i, loc) in locations.iter_mut().enumerate() {
            if !known[i] {
                *loc = guess_off_targets(layout, self.belief.belief.factor(i), &layout.object_class[i], tasks, *loc);
            }
        }
        for (i, &o) in layout.objects.iter().enumerate() {
            if hands.contains(&o) {
                locations[i] = layout.held_value(self.seat);
            }
        }
        plan(&PlanInput {
            graph,
            layout,
            at: self.at,
            hands,
            locations: &locations,
            known: &known,
            excluded: &excluded,
            tasks,
            max_expansions,
            at_next_walk: false,
        })
    }

    /// Walk somewhere not yet searched: a random room other than the current one.
    pub fn explore(&mut self, layout: &Layout, graph: &SceneGraph) -> ScriptLine {
        let here = graph.room_of(CHARACTERS[self.seat]);
        let rooms: Vec<_> = layout.places.iter().filter(|p| p.kind == PlaceKind::Room && Some(p.id) != here).collect();
        let pick = if rooms.is_empty() { &layout.places[0] } else { rooms[self.rng.random_range(0..rooms.len())] };
        ScriptLine::new(Verb::Walk, &pick.class, pick.id)
    }

    /// Draw from the agent's own random stream.
    pub fn rng(&mut self) -> &mut Rng {
        &mut self.rng
    }

    /// Record that a walk succeeded.
    pub fn moved(&mut self, line: &ScriptLine) {
        if line.verb == Verb::Walk {
            self.at = Some(line.args[0].id);
        }
    }

    /// The message answering a location question from this agent's knowledge.
    pub fn answer(&self, layout: &Layout, graph: &SceneGraph, object: NodeId, h_max: f64) -> Message {
        let class = graph.node(object).map(|n| n.class_name.clone()).unwrap_or_default();
        if let Some(i) = layout.object_of_node(object) {
            if self.belief.knows(i, h_max) {
                if let Some(m) = share_message(layout, graph, object, self.belief.belief.factor(i).argmax()) {
                    return m;
                }
            }
        }
        Message::DontKnow { class, object }
    }
}

/// Where an agent that does not know an object of class `class` plans to find it, given its
/// committed guess `guess`: the guess, unless it is a target of `tasks` for that class (fetching
/// from a target undoes a delivery, and what sits there already counts), then the most probable
/// value of `belief` that is no such target (lowest index on ties); the guess itself when every
/// value the belief allows is one. (Falling back to the plain most probable value, as before,
/// could land on the target again: the object was then never looked for and both agents
/// wandered until the step limit.)
pub fn guess_off_targets(
    layout: &Layout,
    belief: &goma_core::Categorical,
    class: &str,
    tasks: &[Task],
    guess: usize,
) -> usize {
    let is_target = |v: usize| {
        tasks.iter().any(|t| t.predicate.class == class && layout.place_of_node(t.predicate.target) == Some(v))
    };
    if !is_target(guess) {
        return guess;
    }
    let mut best: Option<usize> = None;
    for (v, &p) in belief.probs().iter().enumerate() {
        if p > 1e-12 && !is_target(v) && best.is_none_or(|b| p > belief.prob(b) + 1e-12) {
            best = Some(v);
        }
    }
    best.unwrap_or(guess)
}

/// Take in a message's location content.
pub fn hear_location(body: &mut Body, layout: &Layout, msg: &Message) {
    if let Message::ShareInfo { object, place, .. } = msg {
        if let (Some(i), Some(p)) = (layout.object_of_node(*object), layout.place_of_node(*place)) {
            body.belief.tell(i, p);
            body.refresh_samples();
        }
    }
}

/// The step-0 request rule of the simulated human: a random non-empty subset of `goal` (each
/// predicate with probability 1/2; the whole goal never, unless it has one predicate).
fn draw_request(goal: &[Predicate], rng: &mut Rng) -> Vec<Predicate> {
    let n = goal.len();
    let mut chosen: Vec<Predicate> = Vec::new();
    for p in goal {
        if rng.random_bool(0.5) {
            chosen.push(p.clone());
        }
    }
    if chosen.is_empty() || (chosen.len() == n && n > 1) {
        let k = rng.random_range(0..n);
        chosen = vec![goal[k].clone()];
    }
    chosen
}

/// The request the human of the episode with seed `seed` makes under
/// [`Knowledge::Complementary`]: drawn by the usual rule from a stream of its own before the
/// episode starts, since who knows what depends on it (under `Random` the human draws it at
/// step 0 from its own stream, as it always did).
pub fn complementary_request(goal: &[Predicate], seed: u64) -> Vec<Predicate> {
    draw_request(goal, &mut seeded_rng(derive_seed(seed, &[9])))
}

/// What `seat` (0 human, 1 assistant) knows at the start whatever the draw, per tracked object
/// (`None`: drawn with the seat's probability), when the goal splits into `request` (the
/// assistant's part) and the rest (the human's). Under [`Knowledge::Complementary`] each agent
/// knows every object of the other's part and none of its own, by class; a class named in both
/// parts, and every other class, is left to the draw. Under `Random` nothing is forced.
pub fn starting_knowledge(
    layout: &Layout,
    knowledge: Knowledge,
    goal: &[Predicate],
    request: &[Predicate],
    seat: usize,
) -> Vec<Option<bool>> {
    let n = layout.objects.len();
    if knowledge == Knowledge::Random {
        return vec![None; n];
    }
    let in_request = |c: &str| request.iter().any(|p| p.class == c);
    let in_own = |c: &str| goal.iter().any(|p| p.class == c && !request.contains(p));
    (0..n)
        .map(|i| {
            let c = layout.object_class[i].as_str();
            match (in_request(c), in_own(c)) {
                // The assistant's part: the human knows it, the assistant does not.
                (true, false) => Some(seat == 0),
                // The human's part: the assistant knows it, the human does not.
                (false, true) => Some(seat == 1),
                _ => None,
            }
        })
        .collect()
}

/// The simulated human: plans on its belief, searches when it does not know, asks for help at
/// step 0 with a subset of its goal, answers location questions and takes in shared locations.
#[derive(Debug)]
pub struct SimHuman {
    /// Belief, position, determinisation.
    pub body: Body,
    /// The full goal.
    pub goal: Goal,
    /// What it asked the assistant to do (empty when alone).
    pub delegated: Vec<Predicate>,
    pending_answers: Vec<NodeId>,
    /// The request settled before the episode (the complementary condition), if any.
    planned_request: Option<Vec<Predicate>>,
    config: HouseholdConfig,
}

impl SimHuman {
    /// A human with goal `goal`, seeded with the episode's seed; what it knows at the start
    /// follows `config.knowledge` ([`starting_knowledge`]). Under the complementary condition its
    /// request is settled here ([`complementary_request`]), and it knows the same with or
    /// without an assistant.
    pub fn new(layout: &Layout, graph: &SceneGraph, goal: Goal, config: HouseholdConfig, seed: u64) -> Self {
        let planned_request =
            (config.knowledge == Knowledge::Complementary).then(|| complementary_request(&goal, seed));
        let forced = starting_knowledge(layout, config.knowledge, &goal, planned_request.as_deref().unwrap_or(&[]), 0);
        let body = Body::new(0, layout, graph, config.human_p_known, &forced, derive_seed(seed, &[0]));
        Self { body, goal, delegated: Vec::new(), pending_answers: Vec::new(), planned_request, config }
    }

    /// A human imagined in a play-out: `body`, pursuing `goal`, having asked for `delegated`.
    pub fn imagined(body: Body, goal: Goal, delegated: Vec<Predicate>, config: HouseholdConfig) -> Self {
        Self { body, goal, delegated, pending_answers: Vec::new(), planned_request: None, config }
    }

    /// The step-0 request: a random non-empty subset of the goal (the whole goal never), the one
    /// settled before the episode under the complementary condition.
    pub fn request_help(&mut self) -> Message {
        let chosen = match &self.planned_request {
            Some(r) => r.clone(),
            None => draw_request(&self.goal, self.body.rng()),
        };
        self.delegated.clone_from(&chosen);
        Message::RequestHelp(chosen)
    }

    /// Take in a message from the assistant.
    pub fn hear(&mut self, layout: &Layout, msg: &Message) {
        match msg {
            Message::ShareInfo { .. } => hear_location(&mut self.body, layout, msg),
            Message::AskInfo { object, .. } => self.pending_answers.push(*object),
            Message::RequestHelp(_) | Message::DontKnow { .. } => {}
        }
    }

    /// Answers owed from the last step's questions.
    pub fn answers(&mut self, layout: &Layout, graph: &SceneGraph) -> Vec<Message> {
        let owed = std::mem::take(&mut self.pending_answers);
        owed.into_iter().map(|o| self.body.answer(layout, graph, o, self.config.h_max)).collect()
    }

    /// Its tasks in priority order: its own part first, then what it delegated.
    pub fn task_groups(&self) -> Vec<Vec<Predicate>> {
        if self.delegated.is_empty() {
            return vec![self.goal.clone()];
        }
        let own: Vec<Predicate> = self.goal.iter().filter(|p| !self.delegated.contains(p)).cloned().collect();
        vec![own, self.delegated.clone()]
    }

    /// Choose this step's action.
    pub fn act(&mut self, layout: &Layout, graph: &SceneGraph) -> Option<ScriptLine> {
        for group in self.task_groups() {
            let tasks = self.body.tasks(layout, graph, &group);
            if tasks.iter().all(|t| t.need == 0) {
                continue;
            }
            let p = self.body.plan(layout, graph, &tasks, self.config.max_expansions, self.config.h_max);
            return Some(p.first.unwrap_or_else(|| self.body.explore(layout, graph)));
        }
        None
    }
}

/// Likelihood of an observed human action under a goal (a Boltzmann-style rule: goal-consistent
/// actions are likely, others rare).
pub fn action_likelihood(graph: &SceneGraph, goal: &Goal, action: &ScriptLine) -> f64 {
    let class = graph.node(action.args[0].id).map_or("", |n| n.class_name.as_str());
    match action.verb {
        Verb::Grab => {
            if goal.iter().any(|p| p.class == class) {
                1.0
            } else {
                0.05
            }
        }
        Verb::PutBack | Verb::PutIn => {
            let target = action.args[1].id;
            if goal.iter().any(|p| p.class == class && p.target == target) {
                1.0
            } else {
                0.01
            }
        }
        _ => 1.0,
    }
}

/// How many objects a location belief holds to satisfy `p` already (more likely than not there).
pub fn believed_satisfied(layout: &Layout, belief: &goma_core::Belief, p: &Predicate) -> u32 {
    let Some(place) = layout.place_of_node(p.target) else {
        return 0;
    };
    (0..layout.objects.len())
        .filter(|&i| layout.object_class[i] == p.class && belief.factor(i).prob(place) > 0.5)
        .count() as u32
}

/// Tasks for `preds` with the need a belief leaves for `seat`. Objects of a predicate's class
/// already in that seat's hands are always delivered: an extra one on the table costs nothing,
/// one kept in hand can block the team.
pub fn tasks_with_need(
    layout: &Layout,
    graph: &SceneGraph,
    belief: &goma_core::Belief,
    seat: usize,
    preds: &[Predicate],
) -> Vec<Task> {
    let held = graph.held_by(CHARACTERS[seat]);
    preds
        .iter()
        .map(|p| {
            let in_hand =
                held.iter().filter(|&&o| graph.node(o).is_some_and(|n| n.class_name == p.class)).count() as u32;
            Task {
                predicate: p.clone(),
                need: p.count.saturating_sub(believed_satisfied(layout, belief, p)).max(in_hand),
            }
        })
        .collect()
}
