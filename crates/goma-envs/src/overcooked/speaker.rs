//! What the assistant says: one [`Speaker`] per method, each holding its own state.
//!
//! Every team method shares the assistant's body, belief and planner
//! ([`super::env::KitchenAssistantPolicy`]) and differs only in its speaker:
//! - [`Silent`]: `no-comm` (and the references, whose advantage is an
//!   [`super::env::Insight`], not talk);
//! - [`HeuristicSpeaker`]: `heur-comm`, shares an item's stage every time one of its items
//!   advances and asks about one of the human's unassembled items (round robin) every
//!   [`KitchenConfig::ask_every`] steps;
//! - [`GomaAssistant`]: GOMA's alignment optimizer ([`super::goma`]), at most one utterance a
//!   step;
//! - [`StageTeller`]: the `stage-teller` reference, which reads the simulated human.
//!
//! [`super::runner::OvercookedMethod::speaker`] is the one place a method picks its speaker.

use super::agents::{KitchenConfig, KitchenMessage, ProgressBelief};
use super::goma::GomaAssistant;
use super::kitchen::Kitchen;
use super::planner::Ctx;
use super::work::{Stage, WorkSplit, ASSISTANT, HUMAN};
use crate::experiment::step_log::UtteranceScore;

/// What a speaker may look at when the assistant speaks: the step, after the assistant took
/// in its room and the human's messages.
pub struct Now<'a> {
    /// The work split.
    pub plan: &'a WorkSplit,
    /// The kitchen (a speaker reads only the assistant's own items of it).
    pub kitchen: &'a Kitchen,
    /// The assistant's belief of the human's progress.
    pub belief: &'a ProgressBelief,
    /// Plates the assistant passed so far.
    pub plates_sent: usize,
    /// The step index.
    pub t: u16,
    /// The simulated human, shown only to speakers that read it (the `stage-teller`
    /// reference) by the episode runner.
    pub human: Option<&'a super::agents::SimCook>,
    /// The world itself, for speakers that play the episode out (`goma-value`).
    pub world: &'a super::env::KitchenWorld,
    /// Plates the human passed, as the assistant saw them arrive.
    pub human_plates: usize,
}

// A speaker is copied whole, behind its box (see the household's speakers).
dyn_clone::clone_trait_object!(Speaker);

/// One method's way of talking to the human.
pub trait Speaker: Send + Sync + dyn_clone::DynClone {
    /// Take in the step before speaking (nothing by default).
    fn observe(&mut self, _now: &Now<'_>) {}

    /// The messages to send this step.
    fn speak(&mut self, now: &Now<'_>) -> Vec<KitchenMessage>;

    /// The last decision's best-scored utterances, best first, for speakers that score
    /// candidates (empty otherwise).
    fn last_scores(&self) -> &[UtteranceScore] {
        &[]
    }

    /// How many particles of the human's belief it keeps, for speakers that model it.
    fn particles(&self) -> Option<usize> {
        None
    }

    /// Whether the assistant answers the human's questions (`ask_info tomato`) with its own
    /// item's stage: every speaking method does; `no-comm` does not. Simulated humans never
    /// ask, so this only matters with a person in the human's seat.
    fn answers_questions(&self) -> bool {
        true
    }

    /// Whether it needs the simulated human's mind (a reference, not an assistant to drive).
    fn reads_the_human(&self) -> bool {
        false
    }
}

/// Says nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Speaker for Silent {
    fn speak(&mut self, _now: &Now<'_>) -> Vec<KitchenMessage> {
        Vec::new()
    }

    fn answers_questions(&self) -> bool {
        false
    }
}

/// `heur-comm`: shares every advance of its own items, asks every `ask_every` steps.
#[derive(Debug, Clone)]
pub struct HeuristicSpeaker {
    ask_every: u32,
    /// Its own items' stages when it last spoke.
    last_own: Vec<Stage>,
    /// Round-robin position among the human's unassembled items.
    next_ask: usize,
}

impl HeuristicSpeaker {
    /// At the start of `kitchen`'s episode.
    pub fn new(plan: &WorkSplit, kitchen: &Kitchen, config: &KitchenConfig) -> Self {
        Self { ask_every: config.ask_every, last_own: plan.stages(kitchen), next_ask: 0 }
    }
}

impl Speaker for HeuristicSpeaker {
    fn speak(&mut self, now: &Now<'_>) -> Vec<KitchenMessage> {
        let truth = now.plan.stages(now.kitchen);
        let mut out = Vec::new();
        for j in now.plan.items_of(ASSISTANT) {
            if truth[j] != self.last_own[j] {
                out.push(KitchenMessage::Share { item: j, stage: truth[j] });
            }
        }
        if self.ask_every > 0 && now.t > 0 && u32::from(now.t) % self.ask_every == 0 {
            let human: Vec<usize> = now
                .plan
                .items_of(HUMAN)
                .filter(|&j| now.belief.belief.factor(j).prob(Stage::Assembled as usize) < 0.999)
                .collect();
            if !human.is_empty() {
                out.push(KitchenMessage::Ask { item: human[self.next_ask % human.len()] });
                self.next_ask += 1;
            }
        }
        self.last_own = truth;
        out
    }
}

/// The `stage-teller` reference: it reads the simulated human (its belief and the action it
/// would take) and tells it the true stage of one of the assistant's items — the first, in item
/// order, it does not know — whenever hearing it would change the human's next action, paying
/// for every message like any speaker. Its gain over `no-comm` is what a speaker of GOMA's
/// vocabulary (stages of the assistant's items) can win after paying.
#[derive(Debug, Clone, Copy, Default)]
pub struct StageTeller;

impl Speaker for StageTeller {
    fn speak(&mut self, now: &Now<'_>) -> Vec<KitchenMessage> {
        let Some(human) = now.human else { return Vec::new() };
        let truth = now.plan.stages(now.kitchen);
        let next =
            |belief: &ProgressBelief| belief.best_action(now.plan, now.kitchen, human.plates_sent, &human.order, false);
        let planned = next(&human.belief);
        for j in now.plan.items_of(ASSISTANT) {
            if human.belief.belief.factor(j).prob(truth[j] as usize) > 0.999 {
                continue;
            }
            let mut told = human.belief.clone();
            told.hear(j, truth[j]);
            if next(&told) != planned {
                return vec![KitchenMessage::Share { item: j, stage: truth[j] }];
            }
        }
        Vec::new()
    }

    fn reads_the_human(&self) -> bool {
        true
    }
}

impl Speaker for GomaAssistant {
    fn speak(&mut self, now: &Now<'_>) -> Vec<KitchenMessage> {
        // GOMA plans the human's room from its particles, not the assistant's picture of it.
        let ctx = Ctx { plates_sent: now.plates_sent, ..Ctx::default() };
        self.step(now, &ctx).into_iter().collect()
    }

    fn last_scores(&self) -> &[UtteranceScore] {
        &self.last_scores
    }

    fn particles(&self) -> Option<usize> {
        Some(self.mind.particles().len())
    }
}
