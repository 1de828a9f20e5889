//! GOMA-value's play-outs in the kitchen ([`goma_core::mind::playout`]): a candidate
//! utterance is worth the cost (steps + coldness) it saves when the rest of the episode is
//! played through the step API — the same [`KitchenWorld`], [`KitchenHumanPolicy`] and
//! [`KitchenAssistantPolicy`] `goma eval` runs.
//!
//! **A sample** (one seed) draws, from the assistant's mind only:
//! - a world: the assistant's room as it is, the human's room rebuilt from stages drawn from the
//!   assistant's belief ([`picture`]);
//! - the human: the simulated human's own policy (its planner, its dawdling, its own random
//!   stream) on one particle of its belief (round robin) with that particle's determinisation,
//!   its preference order among its items drawn at random (the assistant does not know it), the
//!   plates it passed as the assistant saw them arrive;
//! - the assistant's continuation: its own belief and plates, silent after this step.
//!
//! **A play-out**: at this step both act on what they hold (the human without a new look: the
//! particle has taken this step in); the candidate reaches the human at the next step, as the
//! environment delivers messages; then the team steps (`runner::team_step`) until every
//! dish is delivered, the step limit, or the horizon. Its cost is the steps taken plus the
//! coldness of the dishes delivered. Both branches of a comparison run on one sample with the
//! same seeds (common random numbers).
//!
//! **Candidates**: every share of one of the assistant's items and every request of one of the
//! human's, pruned by the cheap bound GOMA's domain already states
//! ([`goma_core::GomaDomain::relevant`] for [`super::goma::KitchenDomain`]): another seat's item
//! matters to an agent only if that agent has a hot item to time; a share only where some
//! particle's human is not sure of the item's true stage, a request only where the assistant is
//! not sure of the item's. They are ordered by the share of particles a share would inform (a
//! request after shares), and the first [`goma_core::PlayoutConfig::candidates`] are played out.

use goma_core::mind::Mind;
use goma_core::{decide_by_playouts, derive_seed, seeded_rng, Sample, Scored, Utterance};
use rand::seq::SliceRandom;

use super::agents::{KitchenConfig, KitchenMessage, ProgressBelief, SimCook};
use super::env::{KitchenAssistantPolicy, KitchenHumanPolicy, KitchenWorld};
use super::rollout::picture;
use super::work::{WorkSplit, ASSISTANT, HUMAN};
use crate::eval::UTTERANCE_COST;

/// What one decision starts from: the world, the assistant's belief and plates, the plates it
/// saw the human pass, its mind, the kitchen's settings.
pub(crate) struct Start<'a> {
    /// The world now.
    pub world: &'a KitchenWorld,
    /// The assistant's belief of the human's progress (this step's observation taken in).
    pub belief: &'a ProgressBelief,
    /// Plates the assistant passed.
    pub plates_sent: usize,
    /// Plates the human passed, as the assistant saw them arrive.
    pub human_plates: usize,
    /// Its mind (particles propagated to this step).
    pub mind: &'a Mind,
    /// The kitchen's settings (the simulated human's dawdling, the planner).
    pub config: &'a KitchenConfig,
}

/// One GOMA-value decision: the utterance, and every candidate with its score (mean saving on
/// the selection set less the price; the kept one's lower confidence bound less the price).
pub(crate) fn decide(start: &Start<'_>, seed: u64) -> (Utterance, Vec<Scored>) {
    let candidates = candidates(start);
    let config = &start.config.goma.playout;
    let play = |k: Option<usize>, s: Sample| start.play_out(k.map(|k| &candidates[k]), s, config.horizon);
    let d = decide_by_playouts(candidates.len(), UTTERANCE_COST, config, seed, play);
    let mut scored = vec![Scored { utterance: Utterance::None, reward: 0.0 }];
    for (k, u) in candidates.iter().enumerate() {
        let saving = match d.estimate {
            Some((best, _, lower)) if best == k => lower,
            _ => d.selection[k],
        };
        scored.push(Scored { utterance: u.clone(), reward: saving - UTTERANCE_COST });
    }
    (d.chosen.map_or(Utterance::None, |k| candidates[k].clone()), scored)
}

/// The candidates that pass the cheap bound (see the module docs), most promising first.
fn candidates(start: &Start<'_>) -> Vec<Utterance> {
    let plan = start.world.plan();
    let truth = plan.stages(start.world.kitchen());
    let h_max = start.config.goma.h_max;
    let particles = start.mind.particles();
    let has_hot = |seat: usize| plan.items_of(seat).any(|j| plan.items[j].is_hot());
    let mut ranked: Vec<(f64, Utterance)> = Vec::new();
    if has_hot(HUMAN) {
        for j in plan.items_of(ASSISTANT) {
            let unsure = particles.iter().filter(|b| b.factor(j).prob(truth[j] as usize) < 0.999).count();
            if unsure > 0 {
                let u = KitchenMessage::Share { item: j, stage: truth[j] }.to_utterance();
                ranked.push((1.0 + unsure as f64 / particles.len().max(1) as f64, u));
            }
        }
    }
    if has_hot(ASSISTANT) {
        for j in plan.items_of(HUMAN) {
            if start.belief.belief.entropy(j) >= h_max {
                ranked.push((start.belief.belief.entropy(j), Utterance::Request { factor: j }));
            }
        }
    }
    ranked.sort_by(|a, b| b.0.total_cmp(&a.0));
    ranked.into_iter().take(start.config.goma.playout.candidates).map(|(_, u)| u).collect()
}

impl Start<'_> {
    /// The team's cost (steps + coldness) from now on, `said` said now (`None`: silence), on
    /// `sample`, at most `horizon` steps.
    fn play_out(&self, said: Option<&Utterance>, sample: Sample, horizon: u32) -> f64 {
        let plan = self.world.plan();
        let t = self.world.t();
        let mut rng = seeded_rng(derive_seed(sample.seed, &[0]));
        let mut world = self.world.clone();
        world.imagine(picture(self.world.kitchen(), plan, ASSISTANT, &self.drawn_stages(plan, &mut rng)));
        let l = sample.index % self.mind.particles().len().max(1);
        let mut order: Vec<usize> = plan.items_of(HUMAN).collect();
        order.shuffle(&mut rng);
        let human_belief = ProgressBelief {
            belief: self.mind.particles()[l].clone(),
            sample: self.mind.samples()[l].clone(),
            ..ProgressBelief::new(plan, HUMAN, self.config)
        };
        let cook =
            SimCook::imagined(human_belief, order, self.human_plates, self.config, derive_seed(sample.seed, &[1]));
        let mut human = KitchenHumanPolicy::imagined(cook, self.human_plates, t);
        let mut assistant = KitchenAssistantPolicy::continuation(
            self.belief.clone(),
            self.plates_sent,
            t,
            self.config,
            derive_seed(sample.seed, &[2]),
        );
        let actions = [human.act_now(&world), assistant.act_now(&world)];
        if world.step(&actions).is_err() {
            return f64::NAN;
        }
        let mut to_human: Vec<KitchenMessage> = said.and_then(KitchenMessage::from_utterance).into_iter().collect();
        let mut to_assistant = Vec::new();
        let mut steps = 1;
        while !world.is_done() && steps < horizon {
            let Ok(step) =
                super::runner::team_step(&mut world, &mut human, Some(&mut assistant), &to_human, &to_assistant, None)
            else {
                return f64::NAN;
            };
            to_human = step.assistant_says;
            to_assistant = step.human_says;
            steps += 1;
        }
        f64::from(steps) + f64::from(world.kitchen().coldness())
    }

    /// The stages of every item as this sample takes them: the assistant's own as they are
    /// (its picture keeps its room), the human's drawn from its belief.
    fn drawn_stages(&self, plan: &WorkSplit, rng: &mut goma_core::Rng) -> Vec<usize> {
        let mut stages = self.belief.sample.clone();
        for j in plan.items_of(HUMAN) {
            stages[j] = self.belief.belief.factor(j).sample(rng);
        }
        stages
    }
}
