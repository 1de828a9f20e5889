//! The font of every picture with text (plotters draws text through a registered TrueType font,
//! and the systems goma runs on have no font plotters finds by itself).

use std::path::PathBuf;
use std::sync::OnceLock;

use plotters::style::FontStyle;

/// No usable font for a picture's text; cloneable, as the font is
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

/// The family name text styles use once [`load_font`] succeeded, e.g. `(FAMILY, 18)`.
pub const FAMILY: &str = "sans-serif";

/// Where DejaVu Sans (or a look-alike) usually is.
const PATHS: [&str; 5] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/Library/Fonts/Arial.ttf",
];

/// Register a system font as [`FAMILY`]: the `.ttf` file `GOMA_FONT` names when set, else the
/// first of a few usual paths of DejaVu Sans or Liberation Sans. Looked up once a process: later
/// calls give the first call's result.
pub fn load_font() -> Result<(), FontError> {
    static LOADED: OnceLock<Result<(), FontError>> = OnceLock::new();
    LOADED
        .get_or_init(|| {
            let path = match std::env::var_os("GOMA_FONT") {
                Some(p) => PathBuf::from(p),
                None => PATHS.iter().map(PathBuf::from).find(|p| p.is_file()).ok_or(FontError::Missing)?,
            };
            let bytes = std::fs::read(&path).map_err(|e| FontError::Read { path: path.clone(), msg: e.to_string() })?;
            plotters::style::register_font(FAMILY, FontStyle::Normal, Box::leak(bytes.into_boxed_slice()))
                .map_err(|_| FontError::NotTrueType { path })
        })
        .clone()
}
