//! Utterances: `None`, `Share(n)` (with the sharer's belief of sub-state n) and `Request(n)`,
//! and their symbolic text form through a domain's [`Vocabulary`].

use crate::belief::Categorical;

/// What the assistant says at a step.
#[derive(Debug, Clone, PartialEq)]
pub enum Utterance {
    /// Say nothing.
    None,
    /// Share the speaker's belief of sub-state `factor` (its payload).
    Share {
        /// The sub-state.
        factor: usize,
        /// The speaker's belief of it.
        value: Categorical,
    },
    /// Ask the listener about sub-state `factor`.
    Request {
        /// The sub-state.
        factor: usize,
    },
}

impl Utterance {
    /// The sub-state an utterance is about.
    pub fn factor(&self) -> Option<usize> {
        match self {
            Self::None => None,
            Self::Share { factor, .. } | Self::Request { factor } => Some(*factor),
        }
    }

    /// Symbolic form: `none`, `share_info <value-name>` or `ask_info <factor-name>`.
    pub fn symbolic(&self, vocabulary: &impl Vocabulary) -> String {
        match self {
            Self::None => "none".to_string(),
            Self::Share { factor, value } => format!("share_info {}", vocabulary.value_name(*factor, value.argmax())),
            Self::Request { factor } => format!("ask_info {}", vocabulary.factor_name(*factor)),
        }
    }

    /// Parse the symbolic form back. A shared value is certain (a delta on the named value).
    pub fn parse(text: &str, vocabulary: &impl Vocabulary) -> Result<Self, UtteranceError> {
        let text = text.trim();
        if text == "none" {
            return Ok(Self::None);
        }
        let (kind, arg) = text.split_once(' ').ok_or_else(|| UtteranceError::Form(text.to_string()))?;
        let arg = arg.trim();
        match kind {
            "share_info" => {
                let (factor, v) =
                    vocabulary.parse_value(arg).ok_or_else(|| UtteranceError::NoValue(arg.to_string()))?;
                Ok(Self::Share { factor, value: Categorical::delta(vocabulary.domain_size(factor), v) })
            }
            "ask_info" => {
                let factor = vocabulary.parse_factor(arg).ok_or_else(|| UtteranceError::NoFactor(arg.to_string()))?;
                Ok(Self::Request { factor })
            }
            other => Err(UtteranceError::Kind(other.to_string())),
        }
    }
}

/// Why a text is not an utterance; each variant carries the part not understood.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum UtteranceError {
    /// Not `kind argument` (nor `none`).
    #[error("`{0}`: expected `share_info X`, `ask_info X` or `none`")]
    Form(String),
    /// A `share_info` whose argument names no sub-state value.
    #[error("`{0}` names no known sub-state value")]
    NoValue(String),
    /// An `ask_info` whose argument names no sub-state.
    #[error("`{0}` names no known sub-state")]
    NoFactor(String),
    /// A kind other than `share_info`, `ask_info` and `none`.
    #[error("`{0}` is not an utterance kind (share_info, ask_info, none)")]
    Kind(String),
}

/// How a domain names its sub-states and their values in messages.
pub trait Vocabulary {
    /// Name of sub-state `factor`, e.g. `plate_459`.
    fn factor_name(&self, factor: usize) -> String;
    /// Name of sub-state `factor` taking `value`, e.g. `inside_plate_459_306`.
    fn value_name(&self, factor: usize, value: usize) -> String;
    /// The sub-state a name denotes.
    fn parse_factor(&self, name: &str) -> Option<usize>;
    /// The sub-state and value a value name denotes.
    fn parse_value(&self, name: &str) -> Option<(usize, usize)>;
    /// Size of the domain of sub-state `factor`.
    fn domain_size(&self, factor: usize) -> usize;
}
