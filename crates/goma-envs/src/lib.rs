//! # goma-envs
//!
//! The two domains of the GOMA paper on top of `goma-core`: a VirtualHome-style household that
//! loads real Watch-And-Help episodes (and ships its own apartments), with simulated humans, the
//! paper's baselines, the episode runner and the paper's metrics; and a two-room, partially
//! observable Overcooked kitchen with cooking and cooling ([`overcooked`]); and their pictures
//! ([`picture`]: the paper's Fig. 3 from results, Overcooked episodes as GIF/PNG); and the human
//! study's Likert ratings of the assistants ([`study::ratings`]).

#![warn(missing_docs)]

pub mod domain;
pub mod error;
pub mod experiment;
pub mod household;
pub mod input;
pub mod overcooked;
pub mod picture;
pub mod refusal;
pub mod study;

// The modules' paths before they were gathered into `experiment` and `study`.
pub use experiment::{eval, grid, results, settings, stats, step_log, sweep, table};
pub use study::{live, phrase, ratings};

pub use error::Error;
pub use experiment::eval::{EpisodeRecord, MethodSummary};
pub use experiment::settings::SettingsError;
pub use household::error::HouseholdError;
pub use overcooked::error::{KitchenError, LevelError};
pub use picture::error::PictureError;
pub use picture::font::FontError;
pub use refusal::{ActionError, MessageError, NotAnAssistant, UnknownName};
pub use study::ratings::RatingError;

/// The Rust blocks of the README and the guide, run as doc tests so that what they show keeps
/// compiling and working (`tests/python/test_docs.py` checks that every file with one is here).
#[cfg(doctest)]
mod docs {
    #[doc = include_str!("../../../README.md")]
    struct Readme;
    #[doc = include_str!("../../../docs/guide/src/embedding.md")]
    struct Embedding;
}
