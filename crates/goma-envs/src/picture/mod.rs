//! Pictures of results and episodes, one picture code for the `goma` CLI and the Python module.
//!
//! - [`frame`]: [`Frame`], an RGB picture in memory, and the flat shapes renderers draw into it
//!   (the Overcooked kitchen: [`crate::overcooked::render`]);
//! - [`encode`]: picture files — the [`Format`] a file name asks for, PNG and animated GIF;
//! - [`font`]: the one font of every picture with text ([`load_font`], `GOMA_FONT`);
//! - [`fig3`]: the paper's Fig. 3 from `summary.json` or `grid.json` (`goma plot`, `goma.plot`), with
//!   the human study's ratings as Fig. 3d when a domain has them;
//! - [`kitchen`]: an Overcooked episode as a GIF or PNG (`goma render`, `goma.render_episode`);
//! - [`floor_plan`]: the household seen from above with both agents' paths and the messages,
//!   the paper's Fig. 5 (plotters), and the step-by-step [`floor_plan::Watcher`] of PettingZoo's
//!   render modes;
//! - [`household`]: household episodes of one or more methods side by side as SVG or PNG.
//!
//! Episode pictures go through the domain seam: [`crate::domain::Scenarios::render_episode`]
//! draws one episode of any domain into a file and says what it wrote ([`EpisodePictures`]).
//! Every error is a [`PictureError`] (or, for the episode played, the domain's own).

pub mod encode;
pub mod error;
pub mod fig3;
pub mod floor_plan;
pub mod font;
pub mod frame;
pub mod household;
pub mod kitchen;

use std::path::PathBuf;

pub use encode::Format;
pub use font::load_font;
pub use frame::{Frame, Rgb};

use crate::experiment::eval::EpisodeRecord;
pub use error::PictureError;
pub use font::FontError;

/// What drawing an episode wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodePictures {
    /// The file written.
    pub path: PathBuf,
    /// Frames in the file: for an Overcooked GIF the start and one a step (of the longest
    /// episode, when several are side by side), for a PNG or SVG one.
    pub frames: usize,
    /// Each episode's record, as `goma ... run` prints it, one per method drawn, in order.
    pub records: Vec<EpisodeRecord>,
}
