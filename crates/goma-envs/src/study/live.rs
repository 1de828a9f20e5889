//! A trial played by a person in the human's seat, one step per action the person chooses:
//! what the human study's server drives. Each domain's [`Live`] is a loop of its step API (the
//! same world, assistant policy and team step as the episode runner; the simulated human's
//! place is taken by the person's actions and chat), so a trial's record is an
//! [`EpisodeRecord`] like any other, and replaying its stored steps rebuilds it exactly.
//!
//! Built by [`crate::domain::Scenarios::live`]; the household's is
//! [`crate::household::live::HouseholdLive`], Overcooked's
//! [`crate::overcooked::live::KitchenLive`].

use serde::Serialize;

use crate::experiment::eval::EpisodeRecord;

/// The longest chat text a trial reads, in bytes (both domains' templates, and the study's
/// server, which refuses longer ones before reading them).
pub const MAX_TEXT: usize = 500;

/// A trial in progress.
pub trait Live: Send {
    /// The domain's name (`household`, `overcooked`).
    fn domain(&self) -> &'static str;
    /// Steps taken.
    fn t(&self) -> u32;
    /// The step limit.
    fn steps_limit(&self) -> u32;
    /// Whether it is over: the goal reached or the step limit.
    fn is_done(&self) -> bool;
    /// Whether the goal holds.
    fn success(&self) -> bool;
    /// Whether there is an assistant to talk to (every method but `single`).
    fn has_chat(&self) -> bool;
    /// The goal, as the person reads it.
    fn goal(&self) -> String;
    /// What the person's character sees now, and the actions it may take (JSON; see
    /// `docs/study.md`).
    fn view(&self) -> serde_json::Value;
    /// The symbolic messages a person's chat text says (the domain's template translator);
    /// [`NotUnderstood`] with the sentence to show the person when nothing in it is understood.
    fn understand(&self, text: &str) -> Result<Vec<String>, NotUnderstood>;
    /// The person's action `action` (as the view names it) with the symbolic messages the
    /// assistant hears this step (`heard`, as [`Live::understand`] gave them); the assistant
    /// acts once. An action the trial does not have, or a step after the end, is an error and
    /// changes nothing.
    fn step(&mut self, action: &str, heard: &[String]) -> Result<LiveStep, LiveError>;
    /// The record of the trial so far (final once [`Live::is_done`]).
    fn record(&self) -> EpisodeRecord;
}

/// What one step did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LiveStep {
    /// The step's index (0 for the first).
    pub t: u32,
    /// The person's action, as text.
    pub human_action: String,
    /// The assistant's action, as text (empty without an assistant).
    pub assistant_action: String,
    /// Why the person's action failed, if it did (nothing changed for it).
    pub human_error: Option<String>,
    /// Why the assistant's action failed, if it did.
    pub assistant_error: Option<String>,
    /// What the assistant said this step.
    pub assistant_says: Vec<Said>,
}

/// One message, in both forms.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Said {
    /// Symbolic (`share_info inside_plate_459_306`).
    pub symbolic: String,
    /// The sentence a person reads.
    pub text: String,
}

/// A person's chat text that nothing in it is understood, with the sentence to show them.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct NotUnderstood(pub String);

/// A step a trial cannot take.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LiveError {
    /// The trial is over.
    #[error("the trial is over (step {t})")]
    Over {
        /// Steps taken.
        t: u32,
    },
    /// An action the trial does not have.
    #[error("`{action}` is not an action here ({expected})")]
    UnknownAction {
        /// What was given.
        action: String,
        /// What would be.
        expected: String,
    },
    /// A message that is not understood (it was not made by [`Live::understand`]).
    #[error("{0}")]
    Message(String),
}
