//! The one error of every picture.

use std::path::PathBuf;

use super::font::FontError;
use crate::household::error::HouseholdError;
use crate::overcooked::error::KitchenError;

/// A picture that cannot be drawn: a results folder or summary that is missing or malformed, an
/// unknown picture format, no font, a file that cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum PictureError {
    /// A path that is not a folder.
    #[error("{}: no such folder", dir.display())]
    NoFolder {
        /// The path given.
        dir: PathBuf,
    },
    /// A folder with neither `summary.json` nor `grid.json`.
    #[error("{}: no summary.json (from `goma eval --out`) or grid.json (from `goma grid --out`)", dir.display())]
    NoResults {
        /// The folder.
        dir: PathBuf,
    },
    /// A results file that cannot be read.
    #[error("{}: cannot read: {error}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error (in the message, not a `source`: the message is the whole line).
        error: std::io::Error,
    },
    /// A summary or grid document that is not one.
    #[error("{origin}: malformed: {msg}")]
    Malformed {
        /// The file, or `summary` for a document given in memory.
        origin: String,
        /// What is wrong, with the field or line.
        msg: String,
    },
    /// A summary with no method to draw.
    #[error("{origin}: no methods to draw")]
    NoMethods {
        /// The folder, or `summary` for a document given in memory.
        origin: String,
    },
    /// A picture file whose extension is not one of the formats this picture is made in.
    #[error("{}: unknown picture format (give a {expected} file)", path.display())]
    Format {
        /// The file asked for.
        path: PathBuf,
        /// The formats it may have, e.g. `.svg or .png`.
        expected: String,
    },
    /// No font for the picture's text.
    #[error(transparent)]
    Font(#[from] FontError),
    /// Drawing or encoding failed.
    #[error("{}: cannot draw: {msg}", path.display())]
    Draw {
        /// The picture file.
        path: PathBuf,
        /// What failed.
        msg: String,
    },
    /// The picture file cannot be written.
    #[error("{}: cannot write: {error}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The I/O error (in the message, not a `source`: the message is the whole line).
        error: std::io::Error,
    },
    /// No method to draw.
    #[error("no method to draw: give at least one")]
    NoMethod,
    /// The household episode to draw has no geometry to draw it from.
    #[error(transparent)]
    Household(#[from] HouseholdError),
    /// The Overcooked episode to draw could not be played (its kitchen cannot be set up).
    #[error(transparent)]
    Kitchen(#[from] KitchenError),
}
