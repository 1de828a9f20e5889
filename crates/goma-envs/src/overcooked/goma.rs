//! GOMA in the kitchen: the [`GomaDomain`] of an Overcooked view, and the assistant that runs
//! [`Mind`] with it.
//!
//! - **Sub-states**: one per task item, its [`Stage`] ([`super::plan`]).
//! - **Goal**: the level's recipes, known to both agents — a goal space of one (condition 1 of
//!   the paper).
//! - **Actions**: the five grid actions. The assistant's costs-to-go come from the shared
//!   [`super::planner`] on the real kitchen (it reads only its own room) with the
//!   human's progress taken from the determinised sample. The human's come from the same planner
//!   on a *hypothetical* kitchen built from the sample: the human's room at its start, each of
//!   its items moved to where its sampled stage puts it (held next to its station, cooking on a
//!   stove, ready in its hand, or on a pass-through counter), and its estimate of the
//!   assistant's progress from the sample's assistant items. So a share of the assistant's
//!   progress changes the human's predicted policy exactly where the human times a hot item
//!   (put it on the stove or wait) or chooses hot before cold work — and nowhere else.
//! - **Human observation**: its own room's items are certain; the assistant's follow the prior
//!   progress model, and are seen once assembled on a pass-through counter when the human is the
//!   assembler.
//! - `relevant`: another seat's item matters to an agent only if that agent has a hot item to time.

use goma_core::belief::{Belief, Categorical};
use goma_core::goal::{GoalId, GoalPosterior};
use goma_core::mind::{Agent, GomaConfig, GomaDomain, Mind};
use goma_core::utterance::Utterance;
use goma_core::{derive_seed, seeded_rng, Rng};

use super::agents::{sees_assembled, Message, ProgressBelief};
use super::kitchen::{Action, Kitchen};
use super::level::{CellKind, Pos};
use super::object::{Item, ItemState, Object};
use super::plan::{Stage, TaskPlan, ASSISTANT, HUMAN};
use super::planner::{self, Ctx};

/// The kitchen as GOMA sees it at one step.
pub struct KitchenDomain<'a> {
    /// The work split.
    pub plan: &'a TaskPlan,
    /// The real kitchen (the assistant plans on its own room of it).
    pub kitchen: &'a Kitchen,
    /// The kitchen at the start of the episode (hypothetical human rooms are built on it).
    pub template: &'a Kitchen,
    /// The assistant's planner context (its progress estimate is replaced by the sample's).
    pub robot_ctx: Ctx,
}

fn prepared(item: &super::plan::TaskItem) -> Object {
    let state = if item.is_hot() { ItemState::Cooked { since: 0 } } else { ItemState::Chopped };
    Object::single(Item { ingredient: item.ingredient, state })
}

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
    if let Some(q) = target.neighbours().find(|&q| k.layout().is_walkable(q) && k.rooms().room_of_floor(q) == room) {
        let _ = k.set_agent_pos(seat, q);
    }
}

impl KitchenDomain<'_> {
    /// The human's room as the sample has it (see the module docs).
    pub fn human_view(&self, sample: &[usize]) -> Kitchen {
        let plan = self.plan;
        let mut k = self.template.clone();
        let room = k.room_of_agent(HUMAN);
        let mut held = false;
        for j in plan.items_of(HUMAN) {
            let it = &plan.items[j];
            let stage = sample.get(j).copied().unwrap_or(0);
            if stage == 0 {
                continue;
            }
            let _ = k.set_object(it.source, None);
            let station = if it.is_hot() { CellKind::Stove } else { CellKind::CuttingBoard };
            match stage {
                1 | 3 if !held => {
                    held = true;
                    let obj = if stage == 1 { Object::fresh(it.ingredient) } else { prepared(it) };
                    let _ = k.set_holding(HUMAN, Some(obj));
                    if let Some(s) = free_cell(&k, room, station, None) {
                        stand_next_to(&mut k, HUMAN, s);
                    }
                }
                1 => {
                    let _ = k.set_object(it.source, Some(Object::fresh(it.ingredient)));
                }
                2 if it.is_hot() => {
                    let cooking = Object::single(Item {
                        ingredient: it.ingredient,
                        state: ItemState::Cooking { left: (plan.cook_time / 2).max(1) },
                    });
                    if let Some(s) = free_cell(&k, room, CellKind::Stove, None) {
                        let _ = k.set_object(s, Some(cooking));
                    }
                }
                4 => {
                    if let Some(c) = free_cell(&k, room, CellKind::Counter, Some(true)) {
                        let _ = k.set_object(c, Some(prepared(it)));
                    }
                }
                _ => {
                    if let Some(c) = free_cell(&k, room, CellKind::Counter, Some(false)) {
                        let _ = k.set_object(c, Some(prepared(it)));
                    }
                }
            }
        }
        k
    }

    fn has_hot(&self, seat: usize) -> bool {
        self.plan.items_of(seat).any(|j| self.plan.items[j].is_hot())
    }
}

impl GomaDomain for KitchenDomain<'_> {
    type Action = Action;

    fn action_values(&self, agent: Agent, _belief: &Belief, sample: &[usize], _goal: GoalId) -> Vec<(Action, f64)> {
        let stages = Stage::of_sample(sample);
        match agent {
            Agent::Robot => {
                let ctx = Ctx { other_eta: self.plan.eta(HUMAN, &stages), ..self.robot_ctx.clone() };
                planner::action_values(self.kitchen, self.plan, ASSISTANT, &ctx)
            }
            Agent::Human => {
                let view = self.human_view(sample);
                let ctx = Ctx { other_eta: self.plan.eta(ASSISTANT, &stages), plates_sent: 0, order: Vec::new() };
                planner::action_values(&view, self.plan, HUMAN, &ctx)
            }
        }
    }

    fn relevant(&self, agent: Agent, factor: usize, _goal: GoalId) -> bool {
        let Some(it) = self.plan.items.get(factor) else { return false };
        match agent {
            Agent::Human => it.processor == ASSISTANT && self.has_hot(HUMAN),
            Agent::Robot => it.processor == HUMAN && self.has_hot(ASSISTANT),
        }
    }

    fn observe_human(&self, particle: &mut Belief, state: &[usize], _rng: &mut Rng) {
        let hands = self.plan.hands(ASSISTANT, |j, s| particle.factor(j).prob(s));
        for (j, it) in self.plan.items.iter().enumerate() {
            let s = state.get(j).copied().unwrap_or(0);
            if it.processor == HUMAN {
                particle.set_factor(j, Categorical::delta(5, s));
                continue;
            }
            let mut f = self.plan.advance(j, particle.factor(j), hands);
            if sees_assembled(self.plan, HUMAN, j) {
                if s == Stage::Assembled as usize {
                    f = Categorical::delta(5, s);
                } else {
                    f.rule_out(4);
                }
            }
            particle.set_factor(j, f);
        }
    }
}

/// The GOMA assistant's mind and what it said last.
pub struct GomaAssistant {
    /// Particles of the human's belief.
    pub mind: Mind,
    /// The kitchen at the start (for hypothetical human rooms).
    pub template: Kitchen,
    said: Utterance,
    seed: u64,
    /// The last decision's scores as `(symbolic, reward)`, best first (top 4).
    pub last_scores: Vec<(String, f64)>,
}

impl GomaAssistant {
    /// A mind whose particles all start with the human's initial belief.
    pub fn new(plan: &TaskPlan, kitchen: &Kitchen, config: &GomaConfig, seed: u64) -> Self {
        let start = ProgressBelief::new(plan, HUMAN).belief;
        let mind = Mind::new(GoalPosterior::uniform(1), vec![start; config.particles.max(1)], config.clone(), seed);
        Self { mind, template: kitchen.clone(), said: Utterance::None, seed, last_scores: Vec::new() }
    }

    /// One step: propagate the particles (with what was said last step), walk their samples of
    /// the assistant's items along the prior, decide, and return the message (at most one).
    pub fn step(
        &mut self,
        plan: &TaskPlan,
        kitchen: &Kitchen,
        belief: &ProgressBelief,
        ctx: &Ctx,
        t: u16,
    ) -> Option<Message> {
        let domain = KitchenDomain { plan, kitchen, template: &self.template, robot_ctx: ctx.clone() };
        let said = std::mem::replace(&mut self.said, Utterance::None);
        self.mind.propagate(&domain, &belief.belief, &said, derive_seed(self.seed, &[u64::from(t), 0]));
        for (l, sample) in self.mind.samples.iter_mut().enumerate() {
            let mut rng = seeded_rng(derive_seed(self.seed, &[u64::from(t), 1, l as u64]));
            let hands = plan.hands(ASSISTANT, |j, s| f64::from(u8::from(sample[j] == s)));
            for j in plan.items_of(ASSISTANT) {
                let next = plan.walk_sample(j, sample[j], hands, &mut rng);
                if self.mind.particles[l].factor(j).prob(next) > 1e-9 {
                    sample[j] = next;
                }
            }
        }
        let decision =
            self.mind.decide(&domain, &belief.belief, &belief.sample, derive_seed(self.seed, &[u64::from(t), 2]));
        let mut scores: Vec<(String, f64)> =
            decision.scores.iter().map(|s| (s.utterance.symbolic(plan), s.reward)).collect();
        scores.sort_by(|a, b| b.1.total_cmp(&a.1));
        scores.truncate(4);
        self.last_scores = scores;
        self.said = decision.utterance.clone();
        match decision.utterance {
            Utterance::None => None,
            Utterance::Share { factor, value } => Some(Message::Share {
                item: factor,
                stage: Stage::from_index(value.argmax()).unwrap_or(Stage::Assembled),
            }),
            Utterance::Request { factor } => Some(Message::Ask { item: factor }),
        }
    }
}
