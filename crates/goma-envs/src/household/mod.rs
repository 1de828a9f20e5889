//! The VirtualHome-style household: real WAH scene graphs, the reference executor, partial
//! observation ([`layout`]), the simulated human, the assistant ([`assistant::Helper`]) and
//! what each method says ([`speaker`]), the step API ([`env`](mod@env)) and the episode runner, a loop
//! over it ([`runner`]).

pub mod agents;
pub mod assistant;
pub mod belief;
mod bitset;
pub mod builtin;
pub mod env;
pub mod episode;
pub mod error;
pub mod executor;
pub mod geometry;
pub mod goal;
pub mod goma;
pub mod graph;
pub mod layout;
pub mod live;
pub mod message;
pub(crate) mod oracle;
pub mod phrase;
pub mod phrase_names;
pub mod plan;
pub mod planner;
pub mod playout;
pub mod runner;
pub mod script;
pub mod speaker;

pub use builtin::builtin_episodes;
pub use episode::{load_episode, load_episodes, Episode};
pub use error::HouseholdError;
pub use executor::{execute, ScriptLine, Verb};
pub use goal::{Goal, Predicate};
pub use graph::{NodeId, Relation, SceneGraph};
pub use message::Message;
pub use runner::{evaluate, run_episode, run_episode_watched, HouseholdMethod};
