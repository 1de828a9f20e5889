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
use goma_core::mind::{Agent, GomaConfig, GomaDomain, Mind, Planned, TeamCost};
use goma_core::utterance::Utterance;
use goma_core::{derive_seed, seeded_rng, Rng};

use super::agents::{observe_progress, start_belief, KitchenConfig, KitchenMessage, Planner, ProgressBelief};
use super::kitchen::{Action, Kitchen};
use super::planner::{self, Ctx};
use super::rollout::{fill_plate, imagine_room, picture_after, play_out};
use super::work::{WorkSplit, ASSISTANT, HUMAN};
#[cfg(test)]
use crate::eval::UTTERANCE_COST;
use crate::step_log::{symbolic_scores, UtteranceScore};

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
    /// Team costs by their inputs (see [`TeamCost`] for [`KitchenDomain`]).
    team_memo: Mutex<HashMap<Vec<u64>, f64>>,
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
            team_memo: Mutex::new(HashMap::new()),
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

/// The team's remaining cost as the shared planner predicts it — GOMA-value's estimator
/// ([`Mind::decide_by_value`]).
///
/// The kitchen taken as true is the assistant's picture ([`picture_after`]): its own room as it
/// is, the human's rebuilt from `world` (the assistant's determinisation, with a request's
/// answer in it). On it the rest of the episode is played out (`rollout::play_out`) with both agents
/// on the configured planner, each timing its hot items on its own picture: the human from
/// `human` (a particle of its belief, with a share merged in, and its determinisation; its
/// preference order and plates passed unknown: index order, none), the assistant from `robot`
/// (with a request's answer merged in). After each step each agent sees its own room and
/// updates its belief of the other by the prior progress model ([`ProgressBelief::update`]),
/// as the simulated agents do; nobody speaks, dawdles or errs. The cost is the paper's, in the
/// units episodes are scored in: the steps until every dish is delivered plus the delivered
/// dishes' coldness (without utterances); infinite — no prediction — when the planner cannot
/// finish the imagined kitchen by the step limit (an artefact of a picture, e.g. an item
/// pictured assembled out of sight; GOMA-value then counts that particle as saving nothing). The utterance is
/// taken as heard from the first predicted step (in an episode it arrives one step later).
/// Deterministic (a `prior` agent's committed sample follows the prior's nominal trajectory,
/// not draws: with draws, the saving of an utterance was one noisy sample, and the best of
/// several noisy savings was said far too often); predictions are memoised on their inputs.
impl TeamCost for KitchenDomain<'_> {
    fn team_cost(&self, human: Planned<'_>, robot: Planned<'_>, world: &[usize], _goal: GoalId) -> f64 {
        let bits =
            |b: &Belief| b.factors().iter().flat_map(|f| f.probs().iter().map(|p| p.to_bits())).collect::<Vec<_>>();
        let as_u64 = |v: &[usize]| v.iter().map(|&x| x as u64).collect::<Vec<_>>();
        let key = [bits(human.belief), as_u64(human.sample), bits(robot.belief), as_u64(robot.sample), as_u64(world)]
            .join(&u64::MAX);
        if let Some(c) = self.team_memo.lock().ok().and_then(|m| m.get(&key).copied()) {
            return c;
        }
        let truth = picture_after(self.kitchen, self.plan, ASSISTANT, world, self.robot_waited);
        let mind = |seat: usize, p: Planned<'_>, waited: u16| ProgressBelief {
            seat,
            belief: p.belief.clone(),
            sample: p.sample.to_vec(),
            sees_all: false,
            waited,
            planner: self.planner,
            h_max: self.h_max,
        };
        let minds = [mind(HUMAN, human, 0), mind(ASSISTANT, robot, self.robot_waited)];
        let mut plates = [0; 2];
        plates[ASSISTANT] = self.robot_ctx.plates_sent;
        let cost = play_out(&truth, self.plan, minds, plates).unwrap_or(f64::INFINITY);
        if let Ok(mut m) = self.team_memo.lock() {
            m.insert(key, cost);
        }
        cost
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
    /// said only when its lower confidence bound pays `UTTERANCE_COST`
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::overcooked::builtin_level;
    use crate::overcooked::level::CellKind;
    use crate::overcooked::object::{Item, ItemState, Object};
    use crate::overcooked::work::Stage;
    use goma_core::belief::Categorical;
    use goma_core::utterance::Utterance;

    /// GOMA-value's decision in the burger kitchen at its start, except for the human's patty:
    /// in its hand (fresh) or already cooking. The assistant knows every stage; every particle
    /// of the human knows its own items and nothing of the assistant's, and guesses (its
    /// sample) that they are assembled, far ahead of the truth (fresh).
    fn value_decision(planner: Planner, patty_cooking: bool) -> (Utterance, WorkSplit) {
        let mut k = Kitchen::new(&builtin_level("burger").unwrap(), 2).unwrap();
        let plan = WorkSplit::new(&k);
        let template = k.clone();
        let patty = plan.items.iter().position(|it| it.name == "patty").unwrap();
        let fresh = k.set_object(plan.items[patty].source, None).unwrap();
        if patty_cooking {
            let room = k.room_of_agent(HUMAN);
            let stoves = k.layout().cells_of_kind(CellKind::Stove);
            let stove = stoves.iter().copied().find(|&p| k.rooms().in_room(p, room)).unwrap();
            let ingredient = fresh.unwrap().items()[0].ingredient;
            k.set_object(stove, Some(Object::single(Item { ingredient, state: ItemState::Cooking { left: 3 } })))
                .unwrap();
        } else {
            k.set_holding(HUMAN, fresh).unwrap();
        }
        let truth: Vec<usize> = plan.stages(&k).into_iter().map(|s| s as usize).collect();
        let robot = Belief::new(truth.iter().map(|&s| Categorical::delta(5, s)).collect());
        let mut human = robot.clone();
        let mut guess = vec![0.0; 5];
        guess[Stage::Assembled as usize] = 0.9;
        guess[Stage::Ready as usize] = 0.1;
        for j in plan.items_of(ASSISTANT) {
            human.set_factor(j, Categorical::from_weights(guess.clone()).unwrap());
        }
        let mind = Mind::new(GoalPosterior::uniform(1), vec![human; 10], GomaConfig::default(), 5);
        let mut domain = KitchenDomain::new(&plan, &k, &template, Ctx::default());
        domain.planner = planner;
        let d = mind.decide_by_value(&domain, &robot, &truth, UTTERANCE_COST, 11);
        (d.utterance, plan)
    }

    #[test]
    fn goma_value_speaks_where_a_share_shortens_the_teams_plan_and_is_silent_where_none_does() {
        // About to cook the patty while the assistant's potato is still fresh: told so, the
        // human (timing against its guess, `prior`) waits instead of letting the patty cool.
        match value_decision(Planner::Prior, false) {
            (Utterance::Share { factor, .. }, plan) => assert_eq!(plan.items[factor].name, "potato"),
            (other, _) => panic!("expected a share of the potato, got {other:?}"),
        }
        // The same wrong guess once the patty is on the stove: no decision of the human's
        // depends on it any more, so no message saves anything.
        assert_eq!(value_decision(Planner::Prior, true).0, Utterance::None);
        // An eager human forgets a share at its next step (the prior spreads it past h_max):
        // one step of waiting saves one unit of coldness, no more than the message costs.
        assert_eq!(value_decision(Planner::Eager, false).0, Utterance::None);
        assert_eq!(value_decision(Planner::Eager, true).0, Utterance::None);
    }
}
