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

use super::agents::{observe_progress, start_belief, KitchenConfig, KitchenMessage, Planner};
use super::kitchen::{Action, Kitchen};
use super::planner::{self, Ctx};
use super::rollout::{fill_plate, imagine_room};
use super::work::{WorkSplit, ASSISTANT, HUMAN};
use crate::experiment::step_log::{symbolic_scores, UtteranceScore};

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
    /// The planner both agents time hot items with (the configured one; `eager` by default).
    pub planner: Planner,
    /// The entropy below which an agent counts an item as known (for `eager`).
    pub h_max: f64,
    /// The human's costs-to-go by the stages it times against (they depend on nothing else).
    human_memo: Mutex<HashMap<Vec<usize>, ActionValues>>,
}

impl<'a> KitchenDomain<'a> {
    /// The domain at one step.
    pub fn new(plan: &'a WorkSplit, kitchen: &'a Kitchen, template: &'a Kitchen, robot_ctx: Ctx) -> Self {
        Self {
            plan,
            kitchen,
            template,
            robot_ctx,
            robot_waited: 0,
            planner: Planner::default(),
            h_max: GomaConfig::default().h_max,
            human_memo: Mutex::new(HashMap::new()),
        }
    }

    /// The whole kitchen as a human holding the determinised state `sample` pictures it (see
    /// the module docs): both rooms rebuilt from the sample on the start of the episode.
    pub fn human_world(&self, sample: &[usize]) -> Kitchen {
        let mut k = self.template.clone();
        imagine_room(&mut k, self.plan, HUMAN, sample, true);
        imagine_room(&mut k, self.plan, ASSISTANT, sample, false);
        if self.planner == Planner::Eager && self.plan.assembler == HUMAN {
            let room = k.room_of_agent(HUMAN);
            let now = k.step_count();
            fill_plate(&mut k, self.plan, room, now);
        }
        k
    }

    fn has_hot(&self, seat: usize) -> bool {
        self.plan.items_of(seat).any(|j| self.plan.items[j].is_hot())
    }
}

impl GomaDomain for KitchenDomain<'_> {
    type Action = Action;

    fn action_values(&self, agent: Agent, belief: &Belief, sample: &[usize], _goal: GoalId) -> Vec<(Action, f64)> {
        match agent {
            Agent::Robot => {
                let stages = self.planner.timing_stages(self.plan, ASSISTANT, belief, sample, self.h_max);
                let world = self.planner.picture(self.kitchen, self.plan, ASSISTANT, &stages, self.robot_waited);
                let ctx = Ctx { world: Some(world), ..self.robot_ctx.clone() };
                planner::action_values(self.kitchen, self.plan, ASSISTANT, &ctx)
            }
            Agent::Human => {
                let stages = self.planner.timing_stages(self.plan, HUMAN, belief, sample, self.h_max);
                if let Some(q) = self.human_memo.lock().ok().and_then(|m| m.get(&stages).cloned()) {
                    return q;
                }
                let world = self.human_world(&stages);
                let ctx = Ctx { world: Some(world.clone()), ..Ctx::default() };
                let q = planner::action_values(&world, self.plan, HUMAN, &ctx);
                if let Ok(mut m) = self.human_memo.lock() {
                    m.insert(stages, q.clone());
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
#[derive(Clone)]
pub struct GomaAssistant {
    /// Particles of the human's belief.
    pub mind: Mind,
    /// The kitchen at the start (for hypothetical human rooms).
    pub template: Kitchen,
    said: Utterance,
    seed: u64,
    /// How it scores utterances: by KL (`goma`) or by the team cost they save (`goma-value`).
    scoring: Scoring,
    /// The configured planner (both agents time hot items with it).
    planner: Planner,
    /// The kitchen's settings (goma-value's play-outs run the simulated human with them).
    config: KitchenConfig,
    /// The last decision's scores, best first (top 4).
    pub last_scores: Vec<UtteranceScore>,
}

/// How a [`GomaAssistant`] scores candidate utterances.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scoring {
    /// Algorithm 1: `KL − C` ([`Mind::decide`]), the `goma` method.
    Kl,
    /// The team cost an utterance saves when the episode is played out with and without it,
    /// said only when its lower confidence bound pays [`UTTERANCE_COST`](crate::experiment::eval::UTTERANCE_COST)
    /// ([`super::playout`]), the `goma-value` method.
    Value,
}

impl GomaAssistant {
    /// A mind whose particles all start with the human's initial belief, scoring by `scoring`,
    /// timing hot items (its own and, in its model, the human's) with `planner`.
    pub fn new(plan: &WorkSplit, kitchen: &Kitchen, config: &KitchenConfig, scoring: Scoring, seed: u64) -> Self {
        let goma = &config.goma;
        let start = start_belief(plan);
        let mind = Mind::new(GoalPosterior::uniform(1), vec![start; goma.particles.max(1)], goma.clone(), seed);
        Self {
            mind,
            template: kitchen.clone(),
            said: Utterance::None,
            seed,
            scoring,
            planner: config.planner,
            config: config.clone(),
            last_scores: Vec::new(),
        }
    }

    /// One step: propagate the particles (with what was said last step), walk their samples of
    /// the assistant's items along the prior, decide, and return the message (at most one).
    pub fn step(&mut self, now: &super::speaker::Now<'_>, ctx: &Ctx) -> Option<KitchenMessage> {
        let (plan, kitchen, belief, t) = (now.plan, now.kitchen, now.belief, now.t);
        let mut domain = KitchenDomain::new(plan, kitchen, &self.template, ctx.clone());
        domain.robot_waited = belief.waited;
        domain.planner = self.planner;
        domain.h_max = self.mind.config().h_max;
        let said = std::mem::replace(&mut self.said, Utterance::None);
        self.mind.propagate(&domain, &belief.belief, &said, derive_seed(self.seed, &[u64::from(t), 0]));
        let seed = self.seed;
        self.mind.move_samples(|l, sample| {
            let mut rng = seeded_rng(derive_seed(seed, &[u64::from(t), 1, l as u64]));
            let hands = plan.hands(ASSISTANT, |j, s| f64::from(u8::from(sample[j] == s)));
            plan.items_of(ASSISTANT).map(|j| (j, plan.walk_sample(j, sample[j], hands, &mut rng))).collect()
        });
        let seed = derive_seed(self.seed, &[u64::from(t), 2]);
        let (utterance, scored) = match self.scoring {
            Scoring::Kl => {
                let d = self.mind.decide(&domain, &belief.belief, &belief.sample, seed);
                (d.utterance, d.scores)
            }
            Scoring::Value => {
                let start = super::playout::Start {
                    world: now.world,
                    belief,
                    plates_sent: now.plates_sent,
                    human_plates: now.human_plates,
                    mind: &self.mind,
                    config: &self.config,
                };
                super::playout::decide(&start, seed)
            }
        };
        let mut scores = symbolic_scores(&scored, plan);
        scores.sort_by(|a, b| b.score.total_cmp(&a.score));
        scores.truncate(4);
        self.last_scores = scores;
        let message = KitchenMessage::from_utterance(&utterance);
        self.said = utterance;
        message
    }
}
