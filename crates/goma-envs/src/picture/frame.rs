//! An RGB picture in memory, and the flat shapes the renderers draw into it.

/// An RGB colour.
pub type Rgb = [u8; 3];

/// An RGB picture, row-major, three bytes a pixel.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Frame {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// `height × width × 3` bytes.
    pub rgb: Vec<u8>,
}

impl Frame {
    /// A frame of one colour.
    pub fn new(width: usize, height: usize, colour: Rgb) -> Self {
        Self { width, height, rgb: colour.repeat(width * height) }
    }

    /// The colour at `(x, y)`.
    ///
    /// # Panics
    /// Outside the frame.
    pub fn pixel(&self, x: usize, y: usize) -> Rgb {
        let i = 3 * (y * self.width + x);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// Paint `(x, y)`; nothing outside the frame.
    pub fn put(&mut self, x: usize, y: usize, colour: Rgb) {
        if x < self.width && y < self.height {
            let i = 3 * (y * self.width + x);
            self.rgb[i..i + 3].copy_from_slice(&colour);
        }
    }

    /// Fill the rectangle of `w × h` pixels from `(x, y)` (clipped to the frame).
    pub fn fill(&mut self, x: usize, y: usize, w: usize, h: usize, colour: Rgb) {
        for yy in y..(y + h).min(self.height) {
            for xx in x..(x + w).min(self.width) {
                self.put(xx, yy, colour);
            }
        }
    }

    /// `frames` left to right, `gap` pixels of `background` between them, top-aligned on
    /// `background` (as tall as the tallest).
    pub fn side_by_side(frames: &[Frame], gap: usize, background: Rgb) -> Frame {
        let width = frames.iter().map(|f| f.width).sum::<usize>() + gap * frames.len().saturating_sub(1);
        let height = frames.iter().map(|f| f.height).max().unwrap_or(0);
        let mut out = Frame::new(width, height, background);
        let mut left = 0;
        for f in frames {
            for y in 0..f.height {
                let (from, to) = (3 * y * f.width, 3 * (y * width + left));
                out.rgb[to..to + 3 * f.width].copy_from_slice(&f.rgb[from..from + 3 * f.width]);
            }
            left += f.width + gap;
        }
        out
    }

    /// Fill the disc of radius `r` centred on `(cx, cy)`; with `inner`, only the ring outside
    /// radius `inner`.
    pub fn disc(&mut self, cx: f64, cy: f64, r: f64, inner: f64, colour: Rgb) {
        let (x0, y0) = ((cx - r).floor().max(0.0) as usize, (cy - r).floor().max(0.0) as usize);
        let (x1, y1) = ((cx + r).ceil() as usize, (cy + r).ceil() as usize);
        for y in y0..=y1 {
            for x in x0..=x1 {
                let (dx, dy) = (x as f64 + 0.5 - cx, y as f64 + 0.5 - cy);
                let d2 = dx * dx + dy * dy;
                if d2 <= r * r && d2 >= inner * inner {
                    self.put(x, y, colour);
                }
            }
        }
    }
}
