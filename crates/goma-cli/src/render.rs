//! `goma render`: one Overcooked episode as pictures — an animated GIF (the start, then one
//! frame a step) or a PNG of the last frame.
//!
//! The episode is played by the same loop as `goma overcooked run`
//! ([`goma_envs::overcooked::run_episode_watched`]); each frame is
//! [`goma_envs::overcooked::render::render`] of the kitchen with a strip below it: one marker
//! per message said that step, in its speaker's seat colour (a filled square shares a stage, a
//! hollow one asks), and a bar of the steps taken out of the step limit. In a GIF each frame
//! also carries the step's messages as text in a comment block.
//!
//! PNG through the `png` crate, GIF through `gif` over the renderer's palette (fewer than 256
//! colours).

use std::collections::HashMap;
use std::fs;
use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use goma_envs::overcooked::render::{self, Frame, Rgb, SEAT_COLOURS};
use goma_envs::overcooked::runner::KitchenStepLog;
use goma_envs::overcooked::{self, Level, OvercookedMethod, MAX_STEPS};

use super::KitchenEpisodeArgs;

/// Height of the strip under the kitchen, in pixels.
const STRIP_PX: usize = 14;
/// A GIF frame's delay, in hundredths of a second.
const DELAY_CS: u16 = 25;
const STRIP: Rgb = [245, 245, 245];
const STEPS_BAR: Rgb = [100, 100, 100];

/// Arguments of `goma render`.
#[derive(clap::Args)]
pub struct RenderArgs {
    /// Where to write: FILE.gif (every step) or FILE.png (the last frame).
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    episode: KitchenEpisodeArgs,
}

/// What to write.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Format {
    Gif,
    Png,
}

/// Play the episode and write its pictures.
pub fn render(args: &RenderArgs) -> Result<()> {
    let format = match args.out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("gif") => Format::Gif,
        Some("png") => Format::Png,
        _ => bail!("--out: {}: give a .gif or .png file", args.out.display()),
    };
    let level = match &args.episode.level {
        Some(p) => goma_envs::domain::select_levels(Some(p), None)?.remove(0),
        None => overcooked::builtin_level(&args.episode.recipe).context("--recipe")?,
    };
    let method: OvercookedMethod = args.episode.play.method.parse().context("--method")?;
    let config = args.episode.play.goma.settings(args.episode.dawdle, None).overcooked()?;
    let (frames, notes) = play(&level, method, args, &config)?;
    let bytes = match format {
        Format::Gif => gif(&frames, &notes)?,
        Format::Png => png(frames.last().expect("the start is a frame"))?,
    };
    fs::write(&args.out, bytes).with_context(|| format!("{}: cannot write", args.out.display()))?;
    eprintln!("{}: {} frame(s) of {} steps", args.out.display(), frames.len(), frames.len() - 1);
    Ok(())
}

/// The episode's frames (the start, then one a step) and each frame's messages as text.
fn play(
    level: &Level,
    method: OvercookedMethod,
    args: &RenderArgs,
    config: &overcooked::agents::KitchenConfig,
) -> Result<(Vec<Frame>, Vec<String>)> {
    let (mut frames, mut notes) = (Vec::new(), Vec::new());
    let mut watch = |world: &overcooked::env::KitchenWorld, step: Option<&KitchenStepLog>| {
        frames.push(with_strip(&render::render(world.kitchen()), world.t(), step));
        notes.push(step.map_or_else(
            || "start".to_string(),
            |s| {
                let said: Vec<String> = s.messages.iter().map(|(who, m)| format!("{who}: {m}")).collect();
                format!("step {}: {}", s.t + 1, if said.is_empty() { "-".to_string() } else { said.join("; ") })
            },
        ));
    };
    overcooked::run_episode_watched(level, method, args.episode.play.run, args.episode.play.seed, config, &mut watch)?;
    Ok((frames, notes))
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

/// A PNG of `frame` (8-bit RGB).
fn png(frame: &Frame) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, u32::try_from(frame.width)?, u32::try_from(frame.height)?);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&frame.rgb)?;
    writer.finish()?;
    Ok(out)
}

/// An animated GIF of `frames` (same size), looping, each with its note as a comment, over one
/// palette of the renderer's colours (fewer than 256).
fn gif(frames: &[Frame], notes: &[String]) -> Result<Vec<u8>> {
    let first = &frames[0];
    let (w, h) = (u16::try_from(first.width)?, u16::try_from(first.height)?);
    let mut palette: Vec<Rgb> = Vec::new();
    let mut index: HashMap<Rgb, u8> = HashMap::new();
    let mut indexed = Vec::with_capacity(frames.len());
    for f in frames {
        let mut px = Vec::with_capacity(f.width * f.height);
        for c in f.rgb.chunks(3) {
            let rgb = [c[0], c[1], c[2]];
            let i = match index.get(&rgb) {
                Some(&i) => i,
                None => {
                    let i = u8::try_from(palette.len()).context("more than 256 colours in the frames")?;
                    palette.push(rgb);
                    index.insert(rgb, i);
                    i
                }
            };
            px.push(i);
        }
        indexed.push(px);
    }
    let mut out = Vec::new();
    {
        let flat: Vec<u8> = palette.iter().flatten().copied().collect();
        let mut encoder = gif::Encoder::new(&mut out, w, h, &flat)?;
        encoder.set_repeat(gif::Repeat::Infinite)?;
        for (px, note) in indexed.iter().zip(notes) {
            let blocks: Vec<&[u8]> = note.as_bytes().chunks(255).collect();
            encoder.write_raw_extension(gif::Extension::Comment.into(), &blocks)?;
            let frame = gif::Frame { width: w, height: h, delay: DELAY_CS, buffer: px.into(), ..gif::Frame::default() };
            encoder.write_frame(&frame)?;
        }
    }
    Ok(out)
}
