//! GOMA in the kitchen: the [`GomaDomain`] of an Overcooked view, and the assistant that runs
//! [`Mind`] with it.
//!
//! - **Sub-states**: one per task item, its [`Stage`](super::work::Stage) ([`super::work`]).
//! - **Goal**: the level's recipes, known to both agents — a goal space of one (condition 1 of
//!   the paper).
//! - **Actions**: the five grid actions. The assistant's costs-to-go come from the shared
//!   [`super::planner`] on the real kitchen (it reads only its own room), its picture of the
//!   human's room built from the determinised sample ([`super::rollout::picture`]). The
//!   human's come from the same planner on a *hypothetical* kitchen built wholly from the
//!   sample ([`KitchenDomain::human_world`]): both rooms at their start, each item moved to
//!   where its sampled stage puts it ([`imagine_room`]). So a share of the assistant's progress
//!   changes the human's predicted policy exactly where the human times a hot item (the
//!   rollouts of its gate see a different assistant room) — and nowhere else.
//! - **Human observation**: its own room's items are certain; the assistant's follow the prior
//!   progress model, and are seen once assembled on a pass-through counter when the human is the
//!   assembler.
//! - `relevant`: another seat's item matters to an agent only if that agent has a hot item to time.

use std::collections::HashMap;
use std::sync::Mutex;

use goma_core::belief::Belief;
use goma_core::goal::{GoalId, GoalPosterior};
use goma_core::mind::{Agent, GomaConfig, GomaDomain, Mind};
use goma_core::utterance::Utterance;
use goma_core::{derive_seed, seeded_rng, Rng};

use super::agents::{observe_progress, KitchenMessage, ProgressBelief};
use super::kitchen::{Action, Kitchen};
use super::planner::{self, Ctx};
use super::rollout::{imagine_room, picture_after};
use super::work::{WorkSplit, ASSISTANT, HUMAN};

/// Costs-to-go of the five actions.
type ActionValues = Vec<(Action, f64)>;

/// The kitchen as GOMA sees it at one step.
pub struct KitchenDomain<'a> {
    /// The work split.
    pub plan: &'a WorkSplit,
    /// The real kitchen (the assistant plans on its own room of it).
    pub kitchen: &'a Kitchen,
    /// The kitchen at the start of the episode (hypothetical human rooms are built on it).
    pub template: &'a Kitchen,
    /// The assistant's planner context (its picture of the human's room is the sample's).
    pub robot_ctx: Ctx,
    /// Steps the assistant has stood still on an unchanged belief (see
    /// [`super::rollout::picture_after`]); 0 from [`KitchenDomain::new`].
    pub robot_waited: u16,
    /// The human's costs-to-go by determinised state (they depend on nothing else).
    human_memo: Mutex<HashMap<Vec<usize>, ActionValues>>,
}

impl<'a> KitchenDomain<'a> {
    /// The domain at one step.
    pub fn new(plan: &'a WorkSplit, kitchen: &'a Kitchen, template: &'a Kitchen, robot_ctx: Ctx) -> Self {
        Self { plan, kitchen, template, robot_ctx, robot_waited: 0, human_memo: Mutex::new(HashMap::new()) }
    }

    /// The whole kitchen as a human holding the determinised state `sample` pictures it (see
    /// the module docs): both rooms rebuilt from the sample on the start of the episode.
    pub fn human_world(&self, sample: &[usize]) -> Kitchen {
        let mut k = self.template.clone();
        imagine_room(&mut k, self.plan, HUMAN, sample, true);
        imagine_room(&mut k, self.plan, ASSISTANT, sample, false);
        k
    }

    fn has_hot(&self, seat: usize) -> bool {
        self.plan.items_of(seat).any(|j| self.plan.items[j].is_hot())
    }
}

impl GomaDomain for KitchenDomain<'_> {
    type Action = Action;

    fn action_values(&self, agent: Agent, _belief: &Belief, sample: &[usize], _goal: GoalId) -> Vec<(Action, f64)> {
        match agent {
            Agent::Robot => {
                let world = picture_after(self.kitchen, self.plan, ASSISTANT, sample, self.robot_waited);
                let ctx = Ctx { world: Some(world), ..self.robot_ctx.clone() };
                planner::action_values(self.kitchen, self.plan, ASSISTANT, &ctx)
            }
            Agent::Human => {
                if let Some(q) = self.human_memo.lock().ok().and_then(|m| m.get(sample).cloned()) {
                    return q;
                }
                let world = self.human_world(sample);
                let ctx = Ctx { world: Some(world.clone()), plates_sent: 0, order: Vec::new() };
                let q = planner::action_values(&world, self.plan, HUMAN, &ctx);
                if let Ok(mut m) = self.human_memo.lock() {
                    m.insert(sample.to_vec(), q.clone());
                }
                q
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
        observe_progress(self.plan, HUMAN, particle, state);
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
    pub fn new(plan: &WorkSplit, kitchen: &Kitchen, config: &GomaConfig, seed: u64) -> Self {
        let start = ProgressBelief::new(plan, HUMAN).belief;
        let mind = Mind::new(GoalPosterior::uniform(1), vec![start; config.particles.max(1)], config.clone(), seed);
        Self { mind, template: kitchen.clone(), said: Utterance::None, seed, last_scores: Vec::new() }
    }

    /// One step: propagate the particles (with what was said last step), walk their samples of
    /// the assistant's items along the prior, decide, and return the message (at most one).
    pub fn step(
        &mut self,
        plan: &WorkSplit,
        kitchen: &Kitchen,
        belief: &ProgressBelief,
        ctx: &Ctx,
        t: u16,
    ) -> Option<KitchenMessage> {
        let mut domain = KitchenDomain::new(plan, kitchen, &self.template, ctx.clone());
        domain.robot_waited = belief.waited;
        let said = std::mem::replace(&mut self.said, Utterance::None);
        self.mind.propagate(&domain, &belief.belief, &said, derive_seed(self.seed, &[u64::from(t), 0]));
        let seed = self.seed;
        self.mind.move_samples(|l, sample| {
            let mut rng = seeded_rng(derive_seed(seed, &[u64::from(t), 1, l as u64]));
            let hands = plan.hands(ASSISTANT, |j, s| f64::from(u8::from(sample[j] == s)));
            plan.items_of(ASSISTANT).map(|j| (j, plan.walk_sample(j, sample[j], hands, &mut rng))).collect()
        });
        let decision =
            self.mind.decide(&domain, &belief.belief, &belief.sample, derive_seed(self.seed, &[u64::from(t), 2]));
        let mut scores: Vec<(String, f64)> =
            decision.scores.iter().map(|s| (s.utterance.symbolic(plan), s.reward)).collect();
        scores.sort_by(|a, b| b.1.total_cmp(&a.1));
        scores.truncate(4);
        self.last_scores = scores;
        let message = KitchenMessage::from_utterance(&decision.utterance);
        self.said = decision.utterance;
        message
    }
}
