//! The household assistant's mind and body, shared by every team method: belief, goal
//! inference over the goal space, particles of the human's belief, and the shared action
//! planner. What it says is its [`super::speaker::Speaker`]'s business.
//!
//! (Named `Helper`, not `Assistant`: the Overcooked domain has its own assistant, and the Python
//! class `HouseholdAssistant` is the driven policy around this.)

use goma_core::{derive_seed, seeded_rng, Belief, Categorical, GoalPosterior, GomaConfig, Mind, Utterance};
use rand::RngExt;

use super::agents::{complementary_request, hear_location, starting_knowledge, Body, HouseholdConfig, Knowledge};
use super::executor::{ScriptLine, Verb};
use super::goal::{GoalSpace, PlaceRelation, Predicate, RequestLikelihood};
use super::goma::HouseholdView;
use super::graph::{NodeId, SceneGraph};
use super::layout::{Layout, Observation};
use super::message::Message;
use super::speaker::Speech;

/// The household assistant: body, belief, goal inference and acting.
#[derive(Debug, Clone)]
pub struct Helper {
    /// Belief, position, determinisation.
    pub body: Body,
    /// Hypotheses about the human's goal (empty until the request).
    pub goal_space: GoalSpace,
    /// What the human asked for.
    pub request: Vec<Predicate>,
    /// Goal posterior and particles of the human's belief (after the request).
    pub mind: Option<Mind>,
    /// Household settings.
    pub config: HouseholdConfig,
    prior: Categorical,
    talked_about: Vec<bool>,
    shared: Vec<bool>,
    last_said: Utterance,
    seed: u64,
    /// In a play-out the mind is frozen: no particles, no goal inference; the work beyond the
    /// request is what it inferred when the play-out began.
    frozen_extra: Option<Vec<Predicate>>,
}

impl Helper {
    /// The oracle's grant under the complementary condition: the assistant is told, for free,
    /// where the objects of its own part are (what the human knows of them), so the oracle
    /// bounds what answers to requests can buy as well as shares. Nothing changes under `Random`.
    pub fn told_what_the_human_knows_of_its_part(&mut self, layout: &Layout, graph: &SceneGraph, goal: &[Predicate]) {
        if self.config.knowledge != Knowledge::Complementary {
            return;
        }
        let request = complementary_request(goal, self.seed);
        for (i, human_knows) in starting_knowledge(layout, self.config.knowledge, goal, &request, 0).iter().enumerate()
        {
            if let (Some(true), Some(place)) = (human_knows, layout.locate(graph, layout.objects[i])) {
                self.body.belief.tell(i, place);
            }
        }
        self.body.refresh_samples();
    }

    /// An assistant with its settings, seeded with the episode's seed, in the episode with goal
    /// `goal` (which only decides what it knows at the start under the complementary condition:
    /// [`starting_knowledge`]; it learns the goal from the request like any assistant).
    pub fn new(layout: &Layout, graph: &SceneGraph, config: HouseholdConfig, goal: &[Predicate], seed: u64) -> Self {
        let request = match config.knowledge {
            Knowledge::Random => Vec::new(),
            Knowledge::Complementary => complementary_request(goal, seed),
        };
        let forced = starting_knowledge(layout, config.knowledge, goal, &request, 1);
        let body = Body::new(1, layout, graph, config.assistant_p_known, &forced, derive_seed(seed, &[1]));
        let n = layout.objects.len();
        let prior = body.belief.prior().clone();
        Self {
            body,
            goal_space: GoalSpace { goals: Vec::new(), prior: Vec::new() },
            request: Vec::new(),
            mind: None,
            config,
            prior,
            talked_about: vec![false; n],
            shared: vec![false; n],
            last_said: Utterance::None,
            seed,
            frozen_extra: None,
        }
    }

    /// The view GOMA plans through.
    pub fn view<'a>(
        &'a self,
        layout: &'a Layout,
        graph: &'a SceneGraph,
        human_at: Option<NodeId>,
        at_next_walk: bool,
    ) -> HouseholdView<'a> {
        HouseholdView {
            layout,
            graph,
            goal_space: &self.goal_space,
            request: &self.request,
            robot_belief: &self.body.belief.belief,
            at: [human_at, self.body.at],
            prior: &self.prior,
            h_max: self.config.h_max,
            max_expansions: self.config.value_expansions,
            skip: &self.talked_about,
            memo: super::goma::PlanMemo::default(),
            at_next_walk,
        }
    }

    /// Condition 1 of the paper: the human's goal is shared and known. Replaces the goal space by
    /// that one goal (call after the request).
    pub fn know_goal(&mut self, goal: &[Predicate]) {
        let mut g = goal.to_vec();
        g.sort();
        self.goal_space = GoalSpace { goals: vec![g], prior: vec![1.0] };
        if let Some(m) = self.mind.as_mut() {
            m.replace_goals(GoalPosterior::uniform(1));
        }
    }

    /// Take in a human message: a request builds the goal space and the particles; locations
    /// and "don't know" answers reach both the belief and the particles.
    pub fn hear(&mut self, layout: &Layout, graph: &SceneGraph, msg: &Message, goma: &GomaConfig) {
        match msg {
            Message::RequestHelp(preds) => {
                self.request.clone_from(preds);
                self.goal_space = GoalSpace::from_request(graph, preds);
                // The particles' human knows what the condition says it knows of the request
                // (the assistant's part, under the complementary condition) and the rest with
                // the human's probability, as the simulated human is drawn.
                let forced = starting_knowledge(layout, self.config.knowledge, preds, preds, 0);
                let mut particles = Vec::with_capacity(goma.particles);
                for l in 0..goma.particles {
                    let mut rng = seeded_rng(derive_seed(self.seed, &[3, l as u64]));
                    let mut b = Belief::new(vec![self.prior.clone(); layout.objects.len()]);
                    for i in 0..layout.objects.len() {
                        let drawn = rng.random_bool(self.config.human_p_known);
                        if forced[i].unwrap_or(drawn) {
                            let v = self.body.belief.belief.factor(i).sample(&mut rng);
                            b.factor_mut(i).observe(v);
                        }
                    }
                    particles.push(b);
                }
                let prior = GoalPosterior::from_weights(&self.goal_space.prior)
                    .unwrap_or_else(|| GoalPosterior::uniform(self.goal_space.len().max(1)));
                let mut mind = Mind::new(prior, particles, goma.clone(), derive_seed(self.seed, &[3, u64::MAX]));
                // The request itself is evidence: P(u_H | g) of the human's way of asking.
                mind.update_goals(&RequestLikelihood { space: &self.goal_space }, preds);
                self.mind = Some(mind);
            }
            Message::ShareInfo { object, place, .. } => {
                hear_location(&mut self.body, layout, msg);
                if let (Some(i), Some(p), Some(mind)) =
                    (layout.object_of_node(*object), layout.place_of_node(*place), self.mind.as_mut())
                {
                    mind.tell(i, p);
                }
            }
            Message::DontKnow { object, .. } => {
                if let (Some(i), Some(mind)) = (layout.object_of_node(*object), self.mind.as_mut()) {
                    mind.forget(i, &self.prior, self.config.h_max);
                }
            }
            Message::AskInfo { .. } => {}
        }
    }

    /// Perceive, and propagate the particles with the human's sampled observation and what was said.
    pub fn perceive(&mut self, layout: &Layout, graph: &SceneGraph, human_at: Option<NodeId>, t: u32) -> Observation {
        let obs = self.body.perceive(layout, graph);
        if self.mind.is_some() {
            let said = std::mem::replace(&mut self.last_said, Utterance::None);
            let seed = derive_seed(self.seed, &[4, u64::from(t)]);
            let belief = self.body.belief.belief.clone();
            let mut mind = self.mind.take().expect("checked");
            mind.propagate(&self.view(layout, graph, human_at, false), &belief, &said, seed);
            self.mind = Some(mind);
        }
        obs
    }

    /// Goal inference from a human action the assistant sees — grabs, puts, opens and walks
    /// (a walk to a cabinet is evidence for the goals whose objects the human may expect there) —
    /// by Boltzmann inverse planning. Call it with the state the action was chosen in, before it
    /// is executed.
    pub fn see_human_act(
        &mut self,
        layout: &Layout,
        graph: &SceneGraph,
        human_at: Option<NodeId>,
        action: &ScriptLine,
        t: u32,
    ) {
        let informative = matches!(action.verb, Verb::Grab | Verb::PutBack | Verb::PutIn | Verb::Open | Verb::Walk);
        if !informative || self.goal_space.len() < 2 {
            return;
        }
        let Some(mut mind) = self.mind.take() else { return };
        mind.infer_from_action(
            &self.view(layout, graph, human_at, false),
            action,
            2,
            derive_seed(self.seed, &[5, u64::from(t)]),
        );
        self.mind = Some(mind);
    }

    /// The predicates it believes the human's goal has beyond the request (marginal > 0.5, count
    /// the posterior mean given the class is wanted, rounded up).
    pub fn inferred_extra(&self) -> Vec<Predicate> {
        if let Some(extra) = &self.frozen_extra {
            return extra.clone();
        }
        let Some(mind) = &self.mind else { return Vec::new() };
        let post = mind.goals();
        let mut keys: Vec<(PlaceRelation, String, NodeId)> = Vec::new();
        for g in &self.goal_space.goals {
            for p in g {
                let k = (p.relation, p.class.clone(), p.target);
                if !keys.contains(&k) && !self.request.iter().any(|r| r.class == p.class && r.target == p.target) {
                    keys.push(k);
                }
            }
        }
        let mut out = Vec::new();
        for (relation, class, target) in keys {
            let count_in = |g: usize| {
                self.goal_space.goals[g]
                    .iter()
                    .find(|p| p.class == class && p.target == target)
                    .map_or(0.0, |p| f64::from(p.count))
            };
            let p_in = post.expect(|g| if count_in(g) > 0.0 { 1.0 } else { 0.0 });
            if p_in > 0.5 {
                let mean = post.expect(count_in) / p_in;
                out.push(Predicate { relation, class, target, count: mean.ceil() as u32 });
            }
        }
        out
    }

    /// The action toward its work list: the request, then the inferred rest (None when idle).
    pub fn act(&mut self, layout: &Layout, graph: &SceneGraph) -> Option<ScriptLine> {
        if self.request.is_empty() {
            return None;
        }
        for (k, group) in [self.request.clone(), self.inferred_extra()].into_iter().enumerate() {
            let tasks = self.body.tasks(layout, graph, &group);
            if tasks.iter().all(|t| t.need == 0) {
                continue;
            }
            // Helping with the human's part, it leaves alone what it told the human about: the
            // human will fetch those.
            let leave: &[bool] = if k == 0 { &[] } else { &self.shared };
            let p = self.body.plan_leaving(layout, graph, &tasks, self.config.max_expansions, self.config.h_max, leave);
            if let Some(first) = p.first {
                return Some(first);
            }
            // Nothing it believes in can be fetched: search, unless its hands are full of
            // things the human may need (kept, they block the team; deliver them below).
            if graph.held_by(self.id()).is_empty() {
                return Some(self.body.explore(layout, graph));
            }
            break;
        }
        // Nothing left it believes in (or can find), yet something in hand: deliver it where some
        // hypothesis wants its class rather than keep it from the human.
        let held = graph.held_by(self.id());
        let deliver: Vec<Predicate> = held
            .iter()
            .filter_map(|&o| {
                let class = &graph.node(o)?.class_name;
                let p = self.goal_space.goals.iter().flatten().find(|p| &p.class == class)?;
                Some(Predicate { count: p.count.max(1), ..p.clone() })
            })
            .collect();
        if deliver.is_empty() {
            return None;
        }
        let tasks: Vec<_> = self.body.tasks(layout, graph, &deliver).into_iter().filter(|t| t.need > 0).collect();
        self.body.plan(layout, graph, &tasks, self.config.max_expansions, self.config.h_max).first
    }

    fn id(&self) -> NodeId {
        super::layout::CHARACTERS[self.body.seat]
    }

    /// Record a successful action of its own.
    pub fn acted(&mut self, line: &ScriptLine) {
        self.body.moved(line);
    }

    /// Take in what its speaker said: the objects talked about are not repeated, the shared ones
    /// are left to the human, and the mind follows the utterance.
    pub fn record(&mut self, speech: &Speech) {
        for &(i, shared) in &speech.about {
            if let Some(t) = self.talked_about.get_mut(i) {
                *t = true;
            }
            if shared {
                if let Some(s) = self.shared.get_mut(i) {
                    *s = true;
                }
            }
        }
        self.last_said = speech.said.clone();
    }

    /// This assistant as a play-out continues it: the same body, belief and work list (the
    /// request, and the rest it infers now), its mind frozen — no particles, no goal inference:
    /// the play-out's cost is the plan it holds now. The goal space shrinks to the predicates
    /// of its hypotheses in order (all that its last resort, delivering what it holds, reads).
    #[must_use]
    pub fn frozen(&self) -> Self {
        let mut predicates: Vec<Predicate> = Vec::new();
        for p in self.goal_space.goals.iter().flatten() {
            if !predicates.contains(p) {
                predicates.push(p.clone());
            }
        }
        Self {
            frozen_extra: Some(self.inferred_extra()),
            mind: None,
            goal_space: GoalSpace { goals: vec![predicates], prior: vec![1.0] },
            ..self.clone_without_mind()
        }
    }

    /// A copy without the mind and goal space (cheap to clone from).
    fn clone_without_mind(&self) -> Self {
        Self {
            body: self.body.clone(),
            goal_space: GoalSpace { goals: Vec::new(), prior: Vec::new() },
            request: self.request.clone(),
            mind: None,
            config: self.config.clone(),
            prior: self.prior.clone(),
            talked_about: self.talked_about.clone(),
            shared: self.shared.clone(),
            last_said: self.last_said.clone(),
            seed: self.seed,
            frozen_extra: self.frozen_extra.clone(),
        }
    }

    /// The seed of GOMA's decision at step `t`.
    pub fn decision_seed(&self, t: u32) -> u64 {
        derive_seed(self.seed, &[6, u64::from(t)])
    }

    /// An owned copy of what one GOMA decision reads (None before the request).
    pub fn snapshot(
        &self,
        layout: &Layout,
        graph: &SceneGraph,
        human_at: Option<NodeId>,
        t: u32,
    ) -> Option<DecisionSnapshot> {
        Some(DecisionSnapshot {
            layout: layout.clone(),
            graph: graph.clone(),
            goal_space: self.goal_space.clone(),
            request: self.request.clone(),
            robot_belief: self.body.belief.belief.clone(),
            robot_sample: self.body.sample.clone(),
            at: [human_at, self.body.at],
            prior: self.prior.clone(),
            config: self.config.clone(),
            skip: self.talked_about.clone(),
            mind: self.mind.clone()?,
            seed: self.decision_seed(t),
        })
    }

    /// Per tracked object, whether it was shared or asked about already.
    pub fn talked_about(&self) -> &[bool] {
        &self.talked_about
    }

    /// The goal posterior as (goal, probability) pairs, most probable first.
    pub fn goal_posterior(&self) -> Vec<(Vec<Predicate>, f64)> {
        let Some(mind) = &self.mind else { return Vec::new() };
        let mut v: Vec<(Vec<Predicate>, f64)> =
            self.goal_space.goals.iter().cloned().zip(mind.goals().probs().iter().copied()).collect();
        v.sort_by(|a, b| b.1.total_cmp(&a.1));
        v
    }
}

/// Everything one GOMA decision reads, owned: replay a decision as often as a benchmark needs.
#[derive(Debug, Clone)]
pub struct DecisionSnapshot {
    layout: Layout,
    graph: SceneGraph,
    goal_space: GoalSpace,
    request: Vec<Predicate>,
    robot_belief: Belief,
    robot_sample: Vec<usize>,
    at: [Option<NodeId>; 2],
    prior: Categorical,
    config: HouseholdConfig,
    skip: Vec<bool>,
    /// The mind at that step.
    pub mind: Mind,
    seed: u64,
}

impl DecisionSnapshot {
    /// Run one decision, mind update included (particle propagation, then every planner call and
    /// the utterance choice), with `particles` particles (cycling the stored ones when more are
    /// asked for); returns the utterance and the planner calls.
    pub fn decide(&self, particles: usize) -> (Utterance, usize) {
        let view = HouseholdView {
            layout: &self.layout,
            graph: &self.graph,
            goal_space: &self.goal_space,
            request: &self.request,
            robot_belief: &self.robot_belief,
            at: self.at,
            prior: &self.prior,
            h_max: self.config.h_max,
            max_expansions: self.config.value_expansions,
            skip: &self.skip,
            memo: super::goma::PlanMemo::default(),
            at_next_walk: self.config.score_at_next_walk,
        };
        let mut mind = self.mind.with_particle_count(particles);
        mind.propagate(&view, &self.robot_belief, &Utterance::None, self.seed);
        let d = mind.decide(&view, &self.robot_belief, &self.robot_sample, self.seed);
        (d.utterance, d.planner_calls)
    }
}
