//! One Overcooked episode as pictures — an animated GIF (the start, then one frame a step) or a
//! PNG of the last frame; `goma render` and `goma.render_episode` call `render_episodes`.
//!
//! The episode is played by the same loop as `goma overcooked run`
//! ([`overcooked::run_episode_watched`]); each frame is [`overcooked::render::render`] of the
//! kitchen with a strip below it: one marker per message said that step, in its speaker's seat
//! colour (a filled square shares a stage, a hollow one asks), and a bar of the steps taken out
//! of the step limit. In a GIF each frame also carries the step's messages as text in a comment
//! block.

use std::path::Path;

use super::encode::{self, Format};
use super::frame::{Frame, Rgb};
use super::EpisodePictures;
use crate::overcooked::agents::KitchenConfig;
use crate::overcooked::env::KitchenWorld;
use crate::overcooked::render::{self, SEAT_COLOURS};
use crate::overcooked::runner::KitchenStepLog;
use crate::overcooked::{self, Level, OvercookedMethod, MAX_STEPS};
use crate::picture::error::PictureError;

/// Height of the strip under the kitchen, in pixels.
pub const STRIP_PX: usize = 14;
/// A GIF frame's delay, in hundredths of a second.
const DELAY_CS: u16 = 25;
const STRIP: Rgb = [245, 245, 245];
const STEPS_BAR: Rgb = [100, 100, 100];

/// Play the episode of `level` with each of `methods` (run `run`, base seed `seed`) and draw
/// them side by side into `out`: a `.gif` of every step or a `.png` of the end (the extension is
/// checked before playing). An episode that ends sooner stays on its last frame.
pub fn render_episodes(
    level: &Level,
    methods: &[OvercookedMethod],
    run: u32,
    seed: u64,
    config: &KitchenConfig,
    out: &Path,
) -> Result<EpisodePictures, PictureError> {
    let format = Format::of(out, &[Format::Gif, Format::Png])?;
    if methods.is_empty() {
        return Err(PictureError::NoMethod);
    }
    let mut played = Vec::new();
    for &method in methods {
        played.push(play(level, method, run, seed, config)?);
    }
    let (frames, notes) = side_by_side(&played);
    let records = played.into_iter().map(|p| p.record).collect();
    let written = if format == Format::Gif {
        encode::write_gif(out, &frames, &notes, DELAY_CS)?;
        frames.len()
    } else {
        // The watcher sees the start, so there is always a last frame.
        let no_frame = || PictureError::Draw { path: out.to_path_buf(), msg: "the episode gave no frame".into() };
        let last = frames.last().ok_or_else(no_frame)?;
        encode::write_png(out, last)?;
        1
    };
    Ok(EpisodePictures { path: out.to_path_buf(), frames: written, records })
}

/// Pixels between two methods' kitchens.
const SEPARATOR_PX: usize = 6;

/// One method's episode as pictures.
struct Played {
    method: OvercookedMethod,
    /// The start, then one frame a step.
    frames: Vec<Frame>,
    /// Each frame's messages.
    notes: Vec<String>,
    record: crate::experiment::eval::EpisodeRecord,
}

/// The frames of every method's episode put side by side, step by step (an episode that ended
/// stays on its last frame), and their notes (each prefixed by its method when there are several).
fn side_by_side(played: &[Played]) -> (Vec<Frame>, Vec<String>) {
    let longest = played.iter().map(|p| p.frames.len()).max().unwrap_or(0);
    let (mut frames, mut notes) = (Vec::new(), Vec::new());
    for k in 0..longest {
        let at = |p: &Played| p.frames[k.min(p.frames.len() - 1)].clone();
        frames.push(Frame::side_by_side(&played.iter().map(at).collect::<Vec<_>>(), SEPARATOR_PX, STRIP));
        notes.push(match played {
            [one] => one.notes[k].clone(),
            _ => {
                let said = played.iter().filter_map(|p| p.notes.get(k).map(|n| format!("{}: {n}", p.method.name())));
                said.collect::<Vec<_>>().join(" | ")
            }
        });
    }
    (frames, notes)
}

/// One method's frames (the start, then one a step), their notes and its record.
fn play(
    level: &Level,
    method: OvercookedMethod,
    run: u32,
    seed: u64,
    config: &KitchenConfig,
) -> Result<Played, PictureError> {
    let (mut frames, mut notes) = (Vec::new(), Vec::new());
    let mut watch = |world: &KitchenWorld, step: Option<&KitchenStepLog>| {
        frames.push(with_strip(&render::render(world.kitchen()), world.t(), step));
        notes.push(note(step));
    };
    let (record, _) = overcooked::run_episode_watched(level, method, run, seed, config, &mut watch)?;
    Ok(Played { method, frames, notes, record })
}

/// A frame's messages as text: `start`, or `step N: who: message; ...` (`-` when nobody spoke).
fn note(step: Option<&KitchenStepLog>) -> String {
    step.map_or_else(
        || "start".to_string(),
        |s| {
            let said: Vec<String> = s.messages.iter().map(|m| format!("{}: {}", m.from, m.message)).collect();
            format!("step {}: {}", s.t + 1, if said.is_empty() { "-".to_string() } else { said.join("; ") })
        },
    )
}

/// `kitchen` with the strip below: the step's messages as markers and the steps taken.
fn with_strip(kitchen: &Frame, t: u16, step: Option<&KitchenStepLog>) -> Frame {
    let mut f = Frame::new(kitchen.width, kitchen.height + STRIP_PX, STRIP);
    f.rgb[..kitchen.rgb.len()].copy_from_slice(&kitchen.rgb);
    let top = kitchen.height;
    let side = STRIP_PX - 6;
    for (k, m) in step.map(|s| s.messages.as_slice()).unwrap_or_default().iter().enumerate() {
        let colour = SEAT_COLOURS[usize::from(m.from != "human")];
        let x = 2 + k * (side + 3);
        f.fill(x, top + 2, side, side, colour);
        if !m.message.starts_with("share") {
            f.fill(x + 2, top + 4, side - 4, side - 4, STRIP);
        }
    }
    let filled = f.width * usize::from(t) / usize::from(MAX_STEPS);
    f.fill(0, top + STRIP_PX - 2, filled, 2, STEPS_BAR);
    f
}
