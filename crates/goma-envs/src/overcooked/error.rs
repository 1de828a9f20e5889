//! Overcooked's errors: a level file that cannot be read (naming its line and column) and a
//! kitchen that cannot be set up or edited.

use std::path::PathBuf;

use crate::refusal::{ActionError, NotAnAssistant};

/// Errors from reading an Overcooked level file (see [`crate::overcooked`] for the format).
///
/// Every format error names where the level came from (its path, or the name it was given when
/// parsed from a string), the 1-based line and column, and what was wrong, on one line, in the
/// `origin:line:column: message` form editors understand.
#[derive(Debug, thiserror::Error)]
pub enum LevelError {
    /// The file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file was refused before parsing: not a regular file, or too large.
    #[error(transparent)]
    Input(#[from] crate::input::InputError),
    /// The text is not a valid level.
    #[error("{origin}:{line}:{column}: {msg}")]
    Format {
        /// The file path, or the name the level was parsed under (e.g. `<builtin>/burger.txt`).
        origin: String,
        /// 1-based line number.
        line: usize,
        /// 1-based column (in characters).
        column: usize,
        /// What is wrong.
        msg: String,
    },
    /// A folder with no level files.
    #[error("{}: no level files in this folder", path.display())]
    Empty {
        /// The folder.
        path: PathBuf,
    },
    /// No built-in level of that name.
    #[error("no built-in level `{name}` (known: {known})")]
    UnknownBuiltin {
        /// The name asked for.
        name: String,
        /// The built-in names, comma-separated.
        known: String,
    },
}

/// Errors from setting up or editing an Overcooked kitchen state.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum KitchenError {
    /// More agents asked for than the level lists start positions (or none, or too many).
    #[error("level `{level}`: cannot seat {requested} agent(s): it lists {available} start position(s) (1 to {max} agents allowed)")]
    AgentCount {
        /// The level's name.
        level: String,
        /// Agents asked for.
        requested: usize,
        /// Start positions the level lists.
        available: usize,
        /// The most agents a kitchen supports.
        max: usize,
    },
    /// An agent index past the last agent.
    #[error("no agent {agent}: the kitchen has {count}")]
    NoSuchAgent {
        /// The index given.
        agent: usize,
        /// Agents in the kitchen.
        count: usize,
    },
    /// A cell that cannot hold what was asked (off the grid, not a counter, occupied, ...).
    #[error("cell ({x}, {y}): {msg}")]
    Cell {
        /// Column.
        x: u16,
        /// Row.
        y: u16,
        /// What is wrong.
        msg: String,
    },
    /// A step given a bad action (see [`ActionError`]).
    #[error(transparent)]
    Action(#[from] ActionError),
    /// A method that is no assistant to drive (a kitchen set up for a person and its assistant).
    #[error(transparent)]
    NotAnAssistant(#[from] NotAnAssistant),
}
