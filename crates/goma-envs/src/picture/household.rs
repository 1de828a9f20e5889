//! Household episodes as pictures — the paper's Fig. 5: one floor plan per method, side by side,
//! every method on the same scenario, run and seed; `goma render --episode …` and
//! `goma.render_episode("household", …)` call [`render_episodes`].
//!
//! Each method's episode is played by the loop of `goma household run`
//! ([`household::run_episode_watched`]) and traced step by step ([`Trace`]); the panels are
//! drawn by [`floor_plan::draw`] into an SVG, or into an RGB buffer written as a PNG.

use std::path::Path;

use plotters::prelude::*;

use super::encode::{self, Format};
use super::floor_plan::{self, Panel, Text};
use super::frame::Frame;
use super::EpisodePictures;
use crate::experiment::eval::EpisodeRecord;
use crate::household::agents::HouseholdConfig;
use crate::household::plan::{FloorPlan, Trace};
use crate::household::{self, Episode, HouseholdMethod};
use crate::picture::error::PictureError;

/// Width in pixels of one method's plan.
pub const PANEL_WIDTH: u32 = 720;

/// One method's episode, traced.
#[derive(Debug, Clone)]
pub struct TracedEpisode {
    /// The method.
    pub method: HouseholdMethod,
    /// Its record.
    pub record: EpisodeRecord,
    /// Both agents' way through the plan.
    pub trace: Trace,
}

/// Play `method` on `episode` and trace it on `plan`.
pub fn trace_episode(
    episode: &Episode,
    plan: &FloorPlan,
    method: HouseholdMethod,
    run: u32,
    seed: u64,
    config: &HouseholdConfig,
) -> TracedEpisode {
    let mut trace: Option<Trace> = None;
    let (record, _) = household::run_episode_watched(episode, method, run, seed, config, &mut |world, step| match (
        step,
        trace.as_mut(),
    ) {
        (Some(s), Some(t)) => t.record(plan, world, &s.messages),
        _ => trace = Some(Trace::start(plan, world)),
    });
    let trace = trace.expect("the watcher is shown the start");
    TracedEpisode { method, record, trace }
}

/// Play every method of `methods` on `episode` (run `run`, base seed `seed`) and draw them side
/// by side into `out`, `.svg` or `.png` (checked, with the geometry, before anything is played).
pub fn render_episodes(
    episode: &Episode,
    methods: &[HouseholdMethod],
    run: u32,
    seed: u64,
    config: &HouseholdConfig,
    out: &Path,
) -> Result<EpisodePictures, PictureError> {
    let format = Format::of(out, &[Format::Svg, Format::Png])?;
    if methods.is_empty() {
        return Err(PictureError::NoMethod);
    }
    let plan = FloorPlan::of(&episode.graph, &episode.name)?;
    super::font::load_font()?;
    let traced: Vec<TracedEpisode> =
        methods.iter().map(|&m| trace_episode(episode, &plan, m, run, seed, config)).collect();
    let panels: Vec<Panel<'_>> =
        traced.iter().map(|t| Panel { plan: &plan, trace: &t.trace, title: title(t) }).collect();
    draw_file(&panels, format, out)?;
    let records = traced.into_iter().map(|t| t.record).collect();
    Ok(EpisodePictures { path: out.to_path_buf(), frames: 1, records })
}

/// `no-comm — 24 steps, 0 assistant utterance(s)`.
fn title(t: &TracedEpisode) -> String {
    let ok = if t.record.success { "" } else { ", goal not reached" };
    format!("{} — {} steps, {} assistant utterance(s){ok}", t.method.name(), t.record.steps, t.record.utterances)
}

/// Draw `panels` side by side, with text, into the file `out` as `format` (SVG, else PNG); the
/// font must be loaded ([`super::font::load_font`]).
pub fn draw_file(panels: &[Panel<'_>], format: Format, out: &Path) -> Result<(), PictureError> {
    let size = floor_plan::picture_size(panels, PANEL_WIDTH, Text::On);
    let failed = |msg: String| PictureError::Draw { path: out.to_path_buf(), msg };
    if format == Format::Svg {
        let mut svg = String::new();
        floor_plan::draw(&SVGBackend::with_string(&mut svg, size).into_drawing_area(), panels, Text::On)
            .map_err(failed)?;
        return encode::write(out, svg.as_bytes());
    }
    let (w, h) = size;
    let mut rgb = vec![0u8; 3 * w as usize * h as usize];
    floor_plan::draw(&BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area(), panels, Text::On)
        .map_err(failed)?;
    encode::write_png(out, &Frame { width: w as usize, height: h as usize, rgb })
}
