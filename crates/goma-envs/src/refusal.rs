//! What a user gives that is refused, in the words every module shares: a name that is not one
//! of the known ones, an action or a seat that is not the environment's, a message that is not
//! the domain's, a method that is no assistant to drive. Each error is a value naming what was
//! given; the modules that refuse them stand above this one.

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

/// A method that cannot be driven as an assistant from outside: no assistant (`single`), or a
/// reference that reads the simulated human's mind or grants both agents insight.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{method}` {reason}")]
pub struct NotAnAssistant {
    /// The method's name.
    pub method: String,
    /// Why not, e.g. `is not an assistant one can drive (expected goma, no-comm or heur-comm)`.
    pub reason: String,
}

impl NotAnAssistant {
    /// `method` is no assistant to drive because of `reason`.
    pub fn new(method: &str, reason: impl Into<String>) -> Self {
        Self { method: method.to_string(), reason: reason.into() }
    }
}
