//! Picture files: the format a file name asks for, frames as PNG (the `png` crate) or as an
//! animated GIF (the `gif` crate), written whole or not at all.

use std::collections::HashMap;
use std::path::Path;

use super::frame::{Frame, Rgb};
use crate::picture::error::PictureError;

/// A picture file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics (figures only).
    Svg,
    /// 8-bit RGB PNG.
    Png,
    /// Animated GIF over one palette.
    Gif,
}

impl Format {
    /// The extension, with its dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Svg => ".svg",
            Format::Png => ".png",
            Format::Gif => ".gif",
        }
    }

    /// The format `path`'s extension names (any case), when it is one of `allowed`; else an
    /// error naming the file and the allowed extensions.
    pub fn of(path: &Path, allowed: &[Format]) -> Result<Format, PictureError> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        let found = allowed.iter().copied().find(|f| ext.as_deref() == Some(&f.extension()[1..]));
        found.ok_or_else(|| {
            let names: Vec<&str> = allowed.iter().map(|f| f.extension()).collect();
            PictureError::Format { path: path.to_path_buf(), expected: names.join(" or ") }
        })
    }
}

/// Write `bytes` to `path`, naming it in the error.
pub fn write(path: &Path, bytes: &[u8]) -> Result<(), PictureError> {
    std::fs::write(path, bytes).map_err(|error| PictureError::Write { path: path.to_path_buf(), error })
}

/// An encoding error of the picture at `path` as one line.
fn encoding(path: &Path) -> impl Fn(&dyn std::fmt::Display) -> PictureError + '_ {
    move |e| PictureError::Draw { path: path.to_path_buf(), msg: e.to_string() }
}

/// `frame` as an 8-bit RGB PNG file at `path`.
pub fn write_png(path: &Path, frame: &Frame) -> Result<(), PictureError> {
    let fail = encoding(path);
    let (w, h) = (u32::try_from(frame.width), u32::try_from(frame.height));
    let (Ok(w), Ok(h)) = (w, h) else { return Err(fail(&"too large for a PNG")) };
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    // Flat pictures: Paeth and the best deflate make a third of the default size (a floor plan
    // 97 kB instead of 316 kB) for 0.2 s more; files for papers and READMEs, not a hot loop.
    encoder.set_compression(png::Compression::Best);
    encoder.set_filter(png::FilterType::Paeth);
    let mut writer = encoder.write_header().map_err(|e| fail(&e))?;
    writer.write_image_data(&frame.rgb).map_err(|e| fail(&e))?;
    writer.finish().map_err(|e| fail(&e))?;
    write(path, &out)
}

/// `frames` (all of the first one's size) as a looping animated GIF file at `path`, each shown
/// for `delay_cs` hundredths of a second after a comment block of its entry in `comments`, over
/// one palette of the frames' colours (at most 256: the renderers draw from fixed palettes).
pub fn write_gif(path: &Path, frames: &[Frame], comments: &[String], delay_cs: u16) -> Result<(), PictureError> {
    let fail = encoding(path);
    let Some(first) = frames.first() else { return Err(fail(&"no frames")) };
    let (w, h) = (u16::try_from(first.width), u16::try_from(first.height));
    let (Ok(w), Ok(h)) = (w, h) else { return Err(fail(&"too large for a GIF")) };
    let mut palette: Vec<Rgb> = Vec::new();
    let mut index: HashMap<Rgb, u8> = HashMap::new();
    let mut indexed = Vec::with_capacity(frames.len());
    for f in frames {
        if (f.width, f.height) != (first.width, first.height) {
            return Err(fail(&"frames of different sizes"));
        }
        let mut px = Vec::with_capacity(f.width * f.height);
        for c in f.rgb.chunks(3) {
            let rgb = [c[0], c[1], c[2]];
            let i = match index.get(&rgb) {
                Some(&i) => i,
                None => {
                    let i = u8::try_from(palette.len()).map_err(|_| fail(&"more than 256 colours in the frames"))?;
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
        let mut encoder = gif::Encoder::new(&mut out, w, h, &flat).map_err(|e| fail(&e))?;
        encoder.set_repeat(gif::Repeat::Infinite).map_err(|e| fail(&e))?;
        for (k, px) in indexed.iter().enumerate() {
            if let Some(comment) = comments.get(k) {
                let blocks: Vec<&[u8]> = comment.as_bytes().chunks(255).collect();
                encoder.write_raw_extension(gif::Extension::Comment.into(), &blocks).map_err(|e| fail(&e))?;
            }
            let frame = gif::Frame { width: w, height: h, delay: delay_cs, buffer: px.into(), ..gif::Frame::default() };
            encoder.write_frame(&frame).map_err(|e| fail(&e))?;
        }
    }
    write(path, &out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_format_comes_from_the_extension_in_any_case() {
        let both = [Format::Svg, Format::Png];
        assert_eq!(Format::of(Path::new("a/F.PNG"), &both).unwrap(), Format::Png);
        assert_eq!(Format::of(Path::new("f.svg"), &both).unwrap(), Format::Svg);
        let e = Format::of(Path::new("f.gif"), &both).unwrap_err().to_string();
        assert_eq!(e, "f.gif: unknown picture format (give a .svg or .png file)");
        assert!(Format::of(Path::new("noext"), &[Format::Gif]).is_err());
    }

    #[test]
    fn a_gif_of_too_many_colours_is_an_error_not_a_panic() {
        let mut f = Frame::new(20, 20, [0, 0, 0]);
        for k in 0..400 {
            f.put(k % 20, k / 20, [(k % 256) as u8, (k / 256) as u8, 7]);
        }
        let path = std::env::temp_dir().join(format!("goma-encode-{}.gif", std::process::id()));
        let e = write_gif(&path, &[f], &[], 10).unwrap_err().to_string();
        assert!(e.contains("more than 256 colours"), "{e}");
        assert!(!path.exists());
    }
}
