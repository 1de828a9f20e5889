//! The household's errors: a scenario file or folder that cannot be loaded, each error naming
//! the file, line or field that was wrong.

use std::path::PathBuf;

/// Errors from loading or running household episodes.
#[derive(Debug, thiserror::Error)]
pub enum HouseholdError {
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
    /// A field is missing, malformed or inconsistent.
    #[error("{}: field `{field}`: {msg}", path.display())]
    Field {
        /// The file.
        path: PathBuf,
        /// Where in the file, e.g. `init_graph.nodes[3].id`.
        field: String,
        /// What is wrong.
        msg: String,
    },
    /// A folder with no episode files.
    #[error("{}: no episode files (.json or .json.gz) found", path.display())]
    Empty {
        /// The folder.
        path: PathBuf,
    },
    /// An episode whose graph has no geometry to draw (no room with a `bounding_box`).
    #[error("{episode}: no geometry to draw a floor plan from: {what}")]
    NoGeometry {
        /// The episode's name.
        episode: String,
        /// What is missing.
        what: String,
    },
    /// A script line that cannot be parsed.
    #[error("{}: line {line}: {msg}", path.display())]
    Script {
        /// The script file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        msg: String,
    },
}
