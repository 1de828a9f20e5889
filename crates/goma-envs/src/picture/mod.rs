//! Pictures of results and episodes, one picture code for the `goma` CLI and the Python module.
//!
//! - [`frame`]: [`Frame`], an RGB picture in memory, and the flat shapes renderers draw into it
//!   (the Overcooked kitchen: [`crate::overcooked::render`]);
//! - [`encode`]: picture files — the [`Format`] a file name asks for, PNG and animated GIF;
//! - [`font`]: the one font of every picture with text ([`load_font`], `GOMA_FONT`);
//! - [`fig3`]: the paper's Fig. 3 from `summary.json` or `grid.json` (`goma plot`, `goma.plot`);
//! - [`kitchen`]: an Overcooked episode as a GIF or PNG (`goma render`, `goma.render_episode`).
//!
//! Episode pictures go through the domain seam: [`crate::domain::Scenarios::render_episode`]
//! draws one episode of any domain into a file and says what it wrote ([`EpisodePictures`]).
//! Every error is a [`PictureError`] (or, for the episode played, the domain's own).

pub mod encode;
pub mod fig3;
pub mod font;
pub mod frame;
pub mod kitchen;

use std::path::PathBuf;

pub use encode::Format;
pub use font::load_font;
pub use frame::{Frame, Rgb};

pub use crate::error::{FontError, PictureError};
use crate::eval::EpisodeRecord;

/// What drawing an episode wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodePictures {
    /// The file written.
    pub path: PathBuf,
    /// Frames in the file: for an Overcooked GIF the start and one a step, for a PNG one.
    pub frames: usize,
    /// The episode's record, as `goma ... run` prints it.
    pub record: EpisodeRecord,
}
