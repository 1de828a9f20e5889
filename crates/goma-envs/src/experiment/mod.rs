//! The experiment machinery both domains share: a batch of episodes run and summarized
//! ([`eval`], [`stats`]), the one shape of a step's log ([`step_log`]), the user's settings by
//! name ([`settings`]), a results folder that loses nothing ([`results`]), a grid of conditions
//! and its tables ([`grid`], [`table`]), and a sweep of cells run anywhere ([`sweep`]).
//!
//! The domains fill in records and step logs and run their batches through [`eval::run_batch`];
//! the grid and the sweep sit above the domain registry ([`crate::domain`]) and run through it.

pub mod eval;
pub mod grid;
pub mod results;
pub mod settings;
pub mod stats;
pub mod step_log;
pub mod sweep;
pub mod table;
