//! One Overcooked episode as pictures — an animated GIF (the start, then one frame a step) or a
//! PNG of the last frame; `goma render` and `goma.render_episode` call [`render_episode`].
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
use crate::error::{Error, PictureError};
use crate::overcooked::agents::KitchenConfig;
use crate::overcooked::env::KitchenWorld;
use crate::overcooked::render::{self, SEAT_COLOURS};
use crate::overcooked::runner::KitchenStepLog;
use crate::overcooked::{self, Level, OvercookedMethod, MAX_STEPS};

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
) -> Result<EpisodePictures, Error> {
    let format = Format::of(out, &[Format::Gif, Format::Png])?;
    if methods.is_empty() {
        return Err(PictureError::NoMethod.into());
    }
    let mut played = Vec::new();
    for &method in methods {
        played.push(play(level, method, run, seed, config)?);
    }
    let longest = played.iter().map(|p| p.0.len()).max().unwrap_or(0);
    let (mut frames, mut notes, mut records) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..longest {
        let at = |v: &[Frame]| v[k.min(v.len() - 1)].clone();
        frames.push(Frame::side_by_side(&played.iter().map(|p| at(&p.0)).collect::<Vec<_>>(), SEPARATOR_PX, STRIP));
        notes.push(match &played[..] {
            [one] => one.1[k].clone(),
            _ => {
                let said =
                    played.iter().zip(methods).filter_map(|(p, m)| p.1.get(k).map(|n| format!("{}: {n}", m.name())));
                said.collect::<Vec<_>>().join(" | ")
            }
        });
    }
    for p in played {
        records.push(p.2);
    }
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

/// One method's frames (the start, then one a step), their notes and its record.
fn play(
    level: &Level,
    method: OvercookedMethod,
    run: u32,
    seed: u64,
    config: &KitchenConfig,
) -> Result<(Vec<Frame>, Vec<String>, crate::eval::EpisodeRecord), Error> {
    let (mut frames, mut notes) = (Vec::new(), Vec::new());
    let mut watch = |world: &KitchenWorld, step: Option<&KitchenStepLog>| {
        frames.push(with_strip(&render::render(world.kitchen()), world.t(), step));
        notes.push(note(step));
    };
    let (record, _) = overcooked::run_episode_watched(level, method, run, seed, config, &mut watch)?;
    Ok((frames, notes, record))
}

/// A frame's messages as text: `start`, or `step N: who: message; ...` (`-` when nobody spoke).
fn note(step: Option<&KitchenStepLog>) -> String {
    step.map_or_else(
        || "start".to_string(),
        |s| {
            let said: Vec<String> = s.messages.iter().map(|(who, m)| format!("{who}: {m}")).collect();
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
    for (k, (who, text)) in step.map(|s| s.messages.as_slice()).unwrap_or_default().iter().enumerate() {
        let colour = SEAT_COLOURS[usize::from(who != "human")];
        let x = 2 + k * (side + 3);
        f.fill(x, top + 2, side, side, colour);
        if !text.starts_with("share") {
            f.fill(x + 2, top + 4, side - 4, side - 4, STRIP);
        }
    }
    let filled = f.width * usize::from(t) / usize::from(MAX_STEPS);
    f.fill(0, top + STRIP_PX - 2, filled, 2, STEPS_BAR);
    f
}
