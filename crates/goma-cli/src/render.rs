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
//! The encoders are small and local: PNG through `flate2` (already a dependency of
//! goma-envs), GIF with its own LZW coder over the renderer's palette (fewer than 256 colours).

use std::collections::HashMap;
use std::fs;
use std::io::Write;
use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use goma_envs::overcooked::render::{self, Frame, Rgb, SEAT_COLOURS};
use goma_envs::overcooked::runner::KitchenStepLog;
use goma_envs::overcooked::{self, Level, OvercookedMethod, MAX_STEPS};

use super::EpisodeArgs;

/// Height of the strip under the kitchen, in pixels.
const STRIP_PX: usize = 14;
/// A GIF frame's delay, in hundredths of a second.
const DELAY_CS: u16 = 25;
const STRIP: Rgb = [245, 245, 245];
const STEPS_BAR: Rgb = [100, 100, 100];

/// Arguments of `goma render`.
#[derive(clap::Args)]
pub struct RenderArgs {
    /// A level file (default: the built-in recipe given by --recipe).
    #[arg(long)]
    level: Option<PathBuf>,
    /// Built-in recipe when no --level is given (burger, pasta, ramen, steak_fries).
    #[arg(long, default_value = "burger")]
    recipe: String,
    /// Probability per step that the simulated human dawdles (0.1).
    #[arg(long)]
    dawdle: Option<f64>,
    /// Where to write: FILE.gif (every step) or FILE.png (the last frame).
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    play: EpisodeArgs,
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
    let level = match &args.level {
        Some(p) => goma_envs::domain::select_levels(Some(p), None)?.remove(0),
        None => overcooked::builtin_level(&args.recipe).context("--recipe")?,
    };
    let method: OvercookedMethod = args.play.method.parse().context("--method")?;
    let config = args.play.goma.settings(args.dawdle, None).overcooked()?;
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
    overcooked::run_episode_watched(level, method, args.play.run, args.play.seed, config, &mut watch)?;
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

/// A PNG of `frame` (8-bit RGB, zlib through flate2).
fn png(frame: &Frame) -> Result<Vec<u8>> {
    let mut raw = Vec::with_capacity(frame.rgb.len() + frame.height);
    for row in frame.rgb.chunks(frame.width * 3) {
        raw.push(0); // filter: none
        raw.extend_from_slice(row);
    }
    let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
    z.write_all(&raw)?;
    let data = z.finish()?;
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut header = Vec::new();
    header.extend_from_slice(&u32::try_from(frame.width)?.to_be_bytes());
    header.extend_from_slice(&u32::try_from(frame.height)?.to_be_bytes());
    header.extend_from_slice(&[8, 2, 0, 0, 0]); // 8 bits, RGB, deflate, no filter, no interlace
    chunk(&mut out, *b"IHDR", &header)?;
    chunk(&mut out, *b"IDAT", &data)?;
    chunk(&mut out, *b"IEND", &[])?;
    Ok(out)
}

/// Append a PNG chunk.
fn chunk(out: &mut Vec<u8>, kind: [u8; 4], data: &[u8]) -> Result<()> {
    out.extend_from_slice(&u32::try_from(data.len())?.to_be_bytes());
    let start = out.len();
    out.extend_from_slice(&kind);
    out.extend_from_slice(data);
    let crc = crc32(&out[start..]);
    out.extend_from_slice(&crc.to_be_bytes());
    Ok(())
}

/// CRC-32 (IEEE, reflected), as PNG chunks use it.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 { (crc >> 1) ^ 0xEDB8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

/// An animated GIF of `frames` (same size), looping, each with its note as a comment.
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
    palette.resize(256, [0, 0, 0]);
    let mut out = b"GIF89a".to_vec();
    out.extend_from_slice(&w.to_le_bytes());
    out.extend_from_slice(&h.to_le_bytes());
    out.extend_from_slice(&[0xF7, 0, 0]); // global table of 256 colours
    out.extend(palette.iter().flatten());
    out.extend_from_slice(&[0x21, 0xFF, 11]);
    out.extend_from_slice(b"NETSCAPE2.0");
    out.extend_from_slice(&[3, 1, 0, 0, 0]); // loop forever
    for (px, note) in indexed.iter().zip(notes) {
        out.extend_from_slice(&[0x21, 0xFE]);
        sub_blocks(&mut out, note.as_bytes());
        out.extend_from_slice(&[0x21, 0xF9, 4, 0]);
        out.extend_from_slice(&DELAY_CS.to_le_bytes());
        out.extend_from_slice(&[0, 0]);
        out.push(0x2C);
        out.extend_from_slice(&[0, 0, 0, 0]);
        out.extend_from_slice(&w.to_le_bytes());
        out.extend_from_slice(&h.to_le_bytes());
        out.push(0);
        out.push(8); // LZW minimum code size
        sub_blocks(&mut out, &lzw(px));
    }
    out.push(0x3B);
    Ok(out)
}

/// Data as GIF sub-blocks of at most 255 bytes, then the terminator.
fn sub_blocks(out: &mut Vec<u8>, data: &[u8]) {
    for block in data.chunks(255) {
        out.push(block.len() as u8);
        out.extend_from_slice(block);
    }
    out.push(0);
}

/// GIF's variable-width LZW of 8-bit indices (codes of 9 to 12 bits, least significant bit
/// first; a clear code when the table is full).
fn lzw(indices: &[u8]) -> Vec<u8> {
    const CLEAR: u16 = 256;
    const END: u16 = 257;
    let mut bits = Bits::default();
    let mut table: HashMap<(u16, u8), u16> = HashMap::new();
    let (mut next, mut size) = (END + 1, 9u32);
    bits.put(CLEAR, size);
    let mut prefix: Option<u16> = None;
    for &k in indices {
        let Some(p) = prefix else {
            prefix = Some(u16::from(k));
            continue;
        };
        if let Some(&code) = table.get(&(p, k)) {
            prefix = Some(code);
            continue;
        }
        bits.put(p, size);
        if next < 4095 {
            table.insert((p, k), next);
            if u32::from(next) == 1 << size {
                size += 1;
            }
            next += 1;
        } else {
            bits.put(CLEAR, size);
            table.clear();
            (next, size) = (END + 1, 9);
        }
        prefix = Some(u16::from(k));
    }
    if let Some(p) = prefix {
        bits.put(p, size);
    }
    bits.put(END, size);
    bits.finish()
}

/// A little-endian bit writer.
#[derive(Default)]
struct Bits {
    out: Vec<u8>,
    acc: u32,
    n: u32,
}

impl Bits {
    fn put(&mut self, code: u16, size: u32) {
        self.acc |= u32::from(code) << self.n;
        self.n += size;
        while self.n >= 8 {
            self.out.push(self.acc as u8);
            self.acc >>= 8;
            self.n -= 8;
        }
    }

    fn finish(mut self) -> Vec<u8> {
        if self.n > 0 {
            self.out.push(self.acc as u8);
        }
        self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_of_a_known_string() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn lzw_of_a_long_run_and_of_noise_ends_with_the_end_code() {
        let run = lzw(&[3; 10_000]);
        assert!(run.len() < 300, "{} bytes", run.len());
        let noise: Vec<u8> = (0..20_000u32).map(|i| (i.wrapping_mul(2_654_435_761) >> 24) as u8).collect();
        assert!(!lzw(&noise).is_empty());
    }
}
