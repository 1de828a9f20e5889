//! The step log, one shape for both domains: what `goma household run` and `goma overcooked
//! run` print, one JSON object a step, and what `goma.run_episode(..., log=True)` returns under
//! `"log"`. Only the `belief` and `state` parts are domain-specific; a key means the same thing
//! in both domains, every field is named, and every name is the domain's own vocabulary (never
//! a Rust `Debug` string).
//!
//! | field | meaning |
//! |---|---|
//! | `t` | the step, from 0 |
//! | `human`, `assistant` | each agent's step, [`AgentStep`]: `action` (its text, `null` if it did nothing), `error` (why the action failed, else `null`; Overcooked actions never fail), `holding` (what it holds after the step); `assistant` is `null` without one (`single`) |
//! | `messages` | the messages sent this step, the human's first, each [`SentMessage`]: `from` (`human` or `assistant`) and `message` (symbolic, e.g. `share_info inside_plate_459_306`); they arrive at the next step |
//! | `goal` | the true goal: household, its predicates (`on_plate_231:2`); Overcooked, the recipes to deliver (`Burger`) |
//! | `belief` | the assistant's belief about the goal after the step (`null` without an assistant): household [`GoalBelief`] (`request`, `inferred`, the likeliest `goals` with `p`); Overcooked, where the recipe is known, [`StageBelief`] (`stages`: per item of the human's room, each stage of non-zero probability) |
//! | `scores` | GOMA's best-scored candidate utterances this step, best first, each [`UtteranceScore`] (`utterance`, `score`); empty for other methods |
//! | `state` | facts of the world after the step: household [`HouseholdState`] (`rooms`, `progress`); Overcooked [`KitchenState`] (`stages`, `coldness`) |
//!
//! The fields of a serialized step keep this order (`t` first).
//!
//! [`GoalBelief`]: crate::household::runner::GoalBelief
//! [`HouseholdState`]: crate::household::runner::HouseholdState
//! [`StageBelief`]: crate::overcooked::runner::StageBelief
//! [`KitchenState`]: crate::overcooked::runner::KitchenState

use goma_core::{Scored, Vocabulary};
use serde::Serialize;

/// One step of an episode, in both domains; `B` is the domain's belief, `S` its state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepLog<B, S> {
    /// The step, from 0.
    pub t: u32,
    /// The human's step.
    pub human: AgentStep,
    /// The assistant's step (`None` without an assistant: `single`).
    pub assistant: Option<AgentStep>,
    /// The messages sent this step, the human's first (they arrive at the next step).
    pub messages: Vec<SentMessage>,
    /// The true goal (household: its predicates; Overcooked: the recipes to deliver).
    pub goal: Vec<String>,
    /// The assistant's belief about the goal after the step (`None` without an assistant).
    pub belief: Option<B>,
    /// GOMA's best-scored candidate utterances this step, best first (empty for other methods).
    pub scores: Vec<UtteranceScore>,
    /// Domain-specific facts of the world after the step.
    pub state: S,
}

/// What one agent did at a step.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct AgentStep {
    /// Its action (household `[walk] <kitchen> (11)`, Overcooked `up`), `None` if it did nothing.
    pub action: Option<String>,
    /// Why the action failed, if it did.
    pub error: Option<String>,
    /// What it holds after the step: household `class(id)` a hand; Overcooked its one object
    /// named thing by thing (`plate`, `tomato_chopped`, `patty_cooked`).
    pub holding: Vec<String>,
}

/// A message sent at a step.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct SentMessage {
    /// Who sent it: `human` or `assistant`.
    pub from: &'static str,
    /// Its symbolic form (`request_help on_plate_231:2`, `share_info patty_cooking`).
    pub message: String,
}

/// The messages of a step, the human's first.
pub fn sent(human: Vec<String>, assistant: Vec<String>) -> Vec<SentMessage> {
    let from = |who: &'static str| move |message| SentMessage { from: who, message };
    human.into_iter().map(from("human")).chain(assistant.into_iter().map(from("assistant"))).collect()
}

/// The score of a candidate utterance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UtteranceScore {
    /// Symbolic form (`none`, `share_info …`, `ask_info …`).
    pub utterance: String,
    /// `KL − C` (0 for `none`); for `goma-value`, the team cost it is expected to save less its
    /// cost.
    pub score: f64,
}

/// GOMA's scored candidates in their symbolic form, in their order.
pub fn symbolic_scores(scores: &[Scored], vocabulary: &impl Vocabulary) -> Vec<UtteranceScore> {
    scores.iter().map(|s| UtteranceScore { utterance: s.utterance.symbolic(vocabulary), score: s.reward }).collect()
}

/// Each step as one line of JSON (serialized directly, so the fields keep the order of
/// [`StepLog`]: a `serde_json::Value` would sort them).
pub fn log_json<B: Serialize, S: Serialize>(steps: &[StepLog<B, S>]) -> Vec<String> {
    steps.iter().map(|s| serde_json::to_string(s).unwrap_or_default()).collect()
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use super::*;
    use crate::overcooked::runner::{KitchenState, StageBelief};

    #[test]
    fn messages_are_named_the_humans_first_and_steps_keep_their_field_order() {
        let m = sent(vec!["ask_info tomato".into()], vec!["share_info patty_ready".into()]);
        assert_eq!(m[0], SentMessage { from: "human", message: "ask_info tomato".into() });
        assert_eq!(m[1].from, "assistant");
        let step = StepLog {
            t: 2,
            human: AgentStep { action: Some("up".into()), error: None, holding: vec!["plate".into()] },
            assistant: None,
            messages: m,
            goal: vec!["Burger".into()],
            belief: None::<StageBelief>,
            scores: vec![UtteranceScore { utterance: "none".into(), score: 0.0 }],
            state: KitchenState { stages: BTreeMap::from([("patty".into(), "cooking")]), coldness: 3 },
        };
        let line = &log_json(&[step])[0];
        assert!(
            line.starts_with(r#"{"t":2,"human":{"action":"up","error":null,"holding":["plate"]},"assistant":null,"#)
        );
        assert!(line.ends_with(
            r#""scores":[{"utterance":"none","score":0.0}],"state":{"stages":{"patty":"cooking"},"coldness":3}}"#
        ));
    }
}
