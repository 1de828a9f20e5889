//! Errors of the environments, each naming the file, line or field that was wrong.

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
}

/// A name that is not one of the known ones: a method, domain, scenario or setting.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what} `{name}` (expected one of: {known})")]
pub struct UnknownName {
    /// What kind of name, e.g. `household method`.
    pub what: String,
    /// The name given.
    pub name: String,
    /// The known names, comma-separated.
    pub known: String,
}

impl UnknownName {
    /// `name` is not one of `known` names of `what`.
    pub fn new<S: AsRef<str>>(what: &str, name: &str, known: impl IntoIterator<Item = S>) -> Self {
        let known: Vec<String> = known.into_iter().map(|s| s.as_ref().to_string()).collect();
        Self { what: what.to_string(), name: name.to_string(), known: known.join(", ") }
    }
}

/// A setting with a bad value, or one a domain does not take; the message names the setting.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SettingsError {
    /// No setting of that name.
    #[error(transparent)]
    Unknown(#[from] UnknownName),
    /// A value out of range or of the wrong kind.
    #[error("{message}")]
    Value {
        /// The setting's name.
        name: String,
        /// What is wrong, naming the setting.
        message: String,
    },
}

impl SettingsError {
    /// Setting `name` has a bad value: `message` says what is wrong (and names it).
    pub fn value(name: &str, message: impl Into<String>) -> Self {
        Self::Value { name: name.to_string(), message: message.into() }
    }
}

/// An action that is not one of the environment's, or given to a seat that is not there.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ActionError {
    /// Not one action per seat.
    #[error("give one action per seat ({expected}), got {got}")]
    SeatCount {
        /// Seats in play.
        expected: usize,
        /// Actions given.
        got: usize,
    },
    /// An index past the action list (or negative).
    #[error("seat {seat}: action {action} is not one of 0..{count}{names}")]
    OutOfRange {
        /// The seat.
        seat: usize,
        /// The index given.
        action: i64,
        /// How many actions there are.
        count: usize,
        /// The actions' names, e.g. ` (up, down, left, right, stay)`, or empty.
        names: String,
    },
    /// A seat the environment does not have.
    #[error("no seat {seat}: the {world} has {seats}")]
    NoSeat {
        /// The seat asked for.
        seat: usize,
        /// What has the seats, e.g. `kitchen`.
        world: String,
        /// Its number of seats.
        seats: usize,
    },
}

/// A message (in its symbolic form) that is not one of the domain's. Shown on one line: control
/// characters of the message (a newline in it, say) are escaped.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}", escape_controls(&format!("message `{text}`: {reason}")))]
pub struct MessageError {
    /// The message as given.
    pub text: String,
    /// What was not understood.
    pub reason: String,
}

/// `text` with its control characters escaped (`\n`, `\u{1b}`, ...): user text in a one-line
/// error stays on one line.
pub fn escape_controls(text: &str) -> String {
    text.chars().map(|c| if c.is_control() { c.escape_default().to_string() } else { c.to_string() }).collect()
}

impl MessageError {
    /// `text` is not understood because of `reason`.
    pub fn new(text: &str, reason: impl Into<String>) -> Self {
        Self { text: text.trim().to_string(), reason: reason.into() }
    }
}

/// A rating of the human study that is not one: an item off the 7-point Likert scale, or a line
/// of a ratings CSV that cannot be read (see [`crate::study::ratings`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RatingError {
    /// An item's score outside 1..=7.
    #[error("rating item `{item}`: {value} is not on the 7-point scale (1 to 7)")]
    Scale {
        /// The item, one of [`crate::study::ratings::ITEMS`].
        item: String,
        /// The score given.
        value: i64,
    },
    /// A line of a ratings CSV that cannot be read.
    #[error("ratings CSV line {line}: {msg}")]
    Csv {
        /// 1-based line number (where the record starts).
        line: usize,
        /// What is wrong, naming the field.
        msg: String,
    },
}

/// A picture that cannot be drawn: a results folder or summary that is missing or malformed, an
/// unknown picture format, no font, a file that cannot be written (see [`crate::picture`]).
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
}

/// No usable font for a picture's text (see [`crate::picture::font`]); cloneable, as the font is
/// looked up once a process.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FontError {
    /// No font at any usual path and no `GOMA_FONT`.
    #[error(
        "no font for the figure's text: install DejaVu Sans (apt-get install fonts-dejavu-core) \
         or set GOMA_FONT to a .ttf file"
    )]
    Missing,
    /// The font file cannot be read.
    #[error("GOMA_FONT {}: cannot read: {msg}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error, as text.
        msg: String,
    },
    /// The file is not a TrueType font.
    #[error("{}: not a TrueType font", path.display())]
    NotTrueType {
        /// The file.
        path: PathBuf,
    },
}

/// Every error of goma-envs, for callers that handle them in one place (the Python module
/// maps each variant to its exception class).
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A household episode or scene graph.
    #[error(transparent)]
    Household(#[from] HouseholdError),
    /// An Overcooked level file.
    #[error(transparent)]
    Level(#[from] LevelError),
    /// An Overcooked kitchen that cannot be set up.
    #[error(transparent)]
    Kitchen(#[from] KitchenError),
    /// A bad setting.
    #[error(transparent)]
    Settings(#[from] SettingsError),
    /// An unknown method, domain or scenario.
    #[error(transparent)]
    UnknownName(#[from] UnknownName),
    /// A bad action.
    #[error(transparent)]
    Action(#[from] ActionError),
    /// A message not understood.
    #[error(transparent)]
    Message(#[from] MessageError),
    /// A method that cannot be driven as an assistant (e.g. a reference, or `single`).
    #[error("`{method}` {reason}")]
    NotAnAssistant {
        /// The method's name.
        method: String,
        /// Why not, e.g. `is not an assistant one can drive (expected goma, no-comm or heur-comm)`.
        reason: String,
    },
    /// A batch that could not run.
    #[error(transparent)]
    Batch(#[from] crate::experiment::eval::BatchError),
    /// A picture that cannot be drawn.
    #[error(transparent)]
    Picture(#[from] PictureError),
    /// A sweep that cannot be planned, started or finished.
    #[error(transparent)]
    Sweep(#[from] crate::experiment::sweep::SweepError),
}

impl From<std::convert::Infallible> for Error {
    fn from(never: std::convert::Infallible) -> Self {
        match never {}
    }
}
