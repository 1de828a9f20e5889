//! # goma-envs
//!
//! The two domains of the GOMA paper on top of `goma-core`: a VirtualHome-style household that
//! loads real Watch-And-Help episodes (and ships its own apartments), with simulated humans, the
//! paper's baselines, the episode runner and the paper's metrics; and a two-room, partially
//! observable Overcooked kitchen with cooking and cooling ([`overcooked`]); and their pictures
//! ([`picture`]: the paper's Fig. 3 from results, Overcooked episodes as GIF/PNG); and the human
//! study's Likert ratings of the assistants ([`ratings`]).

pub mod domain;
pub mod error;
pub mod eval;
pub mod grid;
pub mod household;
pub mod input;
pub mod live;
pub mod overcooked;
pub mod phrase;
pub mod picture;
pub mod ratings;
pub mod results;
pub mod settings;
pub mod stats;
pub mod step_log;
pub mod sweep;
pub mod table;

pub use error::{
    ActionError, Error, FontError, HouseholdError, KitchenError, LevelError, MessageError, PictureError, RatingError,
    SettingsError, UnknownName,
};
pub use eval::{EpisodeRecord, MethodSummary};

/// The Rust blocks of the README and the guide, run as doc tests so that what they show keeps
/// compiling and working (`tests/python/test_docs.py` checks that every file with one is here).
#[cfg(doctest)]
mod docs {
    #[doc = include_str!("../../../README.md")]
    struct Readme;
    #[doc = include_str!("../../../docs/guide/src/embedding.md")]
    struct Embedding;
}
