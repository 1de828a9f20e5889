//! The crate-wide error: every error of the domains' work in one enum, for callers that handle
//! them in one place (the domain registry returns it; the Python module maps each variant to
//! its exception class). Each error is defined beside the module that raises it; this one
//! wraps them from above, and no module below the registry names it.

use crate::experiment::eval::BatchError;
use crate::experiment::settings::SettingsError;
use crate::household::error::HouseholdError;
use crate::overcooked::error::{KitchenError, LevelError};
use crate::picture::error::PictureError;
use crate::refusal::{ActionError, MessageError, NotAnAssistant, UnknownName};

/// Every error of the domains' work (a sweep's own are [`crate::experiment::sweep::SweepError`],
/// which wraps this one).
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
    #[error(transparent)]
    NotAnAssistant(#[from] NotAnAssistant),
    /// A batch that could not run (an episode's failure as one of these).
    #[error(transparent)]
    Batch(BatchError<Error>),
    /// A picture that cannot be drawn.
    #[error(transparent)]
    Picture(#[from] PictureError),
}

impl<E: Into<Error> + std::error::Error + 'static> From<BatchError<E>> for Error {
    fn from(e: BatchError<E>) -> Self {
        Self::Batch(e.map_episode(Into::into))
    }
}

impl From<std::convert::Infallible> for Error {
    fn from(never: std::convert::Infallible) -> Self {
        match never {}
    }
}
