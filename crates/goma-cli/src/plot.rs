//! `goma plot`: the paper's Fig. 3 (speedup, total cost and, for Overcooked, coldness per method)
//! from a folder written by `goma eval --out`, or one cost panel per condition from `goma grid --out`.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use anyhow::{anyhow, bail, Context, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::Deserialize;

/// `summary.json` as `goma eval --out` writes it (only the fields the figure needs).
#[derive(Deserialize)]
struct Summary {
    domains: BTreeMap<String, DomainSummary>,
}

/// One domain's (or one grid condition's) methods and paired tests.
#[derive(Deserialize)]
struct DomainSummary {
    methods: BTreeMap<String, MethodRow>,
    #[serde(default)]
    tests: BTreeMap<String, Test>,
}

#[derive(Deserialize)]
struct MethodRow {
    speedup_mean: f64,
    speedup_ci95: [f64; 2],
    cost_mean: f64,
    coldness_mean: Option<f64>,
}

/// A paired test's p-values (`null` in JSON when undefined).
#[derive(Deserialize)]
struct Test {
    #[serde(rename = "steps_p")]
    steps: Option<f64>,
    #[serde(rename = "cost_p")]
    cost: Option<f64>,
    #[serde(rename = "coldness_p")]
    coldness: Option<f64>,
}

/// `grid.json` as `goma grid --out` writes it.
#[derive(Deserialize)]
struct Grid {
    conditions: Vec<GridEntry>,
}

#[derive(Deserialize)]
struct GridEntry {
    condition: String,
    summary: DomainSummary,
}

/// Team methods in the order the paper draws them; others follow alphabetically.
const ORDER: [&str; 7] = ["single", "no-comm", "goal-agnostic", "heur-comm", "coela", "goma", "goma-value"];
/// Methods given free insight: drawn grey, below a separating line.
const REFERENCES: [&str; 2] = ["oracle", "stage-oracle"];
/// The method whose paired tests are marked.
const TESTED: &str = "goma";

/// Okabe-Ito colours, one per team method (colour-blind safe).
fn colour(method: &str) -> RGBColor {
    match method {
        "single" => RGBColor(0xF0, 0xE4, 0x42),
        "no-comm" => RGBColor(0x56, 0xB4, 0xE9),
        "goal-agnostic" | "heur-comm" => RGBColor(0x00, 0x9E, 0x73),
        "coela" => RGBColor(0xCC, 0x79, 0xA7),
        "goma" => RGBColor(0xD5, 0x5E, 0x00),
        "goma-value" => RGBColor(0x00, 0x72, 0xB2),
        _ => RGBColor(0xE6, 0x9F, 0x00),
    }
}

/// The fill of reference bars.
const REFERENCE_GREY: RGBColor = RGBColor(0xBB, 0xBB, 0xBB);
const FONT: &str = "sans-serif";
const PANEL_WIDTH: u32 = 440;
const SLOT_HEIGHT: u32 = 30;

#[derive(Clone, Copy, PartialEq)]
enum Metric {
    Speedup,
    Cost,
    Coldness,
}

impl Metric {
    fn name(self) -> &'static str {
        match self {
            Metric::Speedup => "speedup",
            Metric::Cost => "total cost",
            Metric::Coldness => "coldness",
        }
    }

    fn axis(self, cold: bool) -> &'static str {
        match self {
            Metric::Speedup => "speedup over single",
            Metric::Cost if cold => "total cost (steps + utterances + coldness)",
            Metric::Cost => "total cost (steps + utterances)",
            Metric::Coldness => "coldness (steps hot items wait)",
        }
    }

    /// The method's mean and, for speedup, its 95% interval.
    fn value(self, row: &MethodRow) -> Option<(f64, Option<[f64; 2]>)> {
        match self {
            Metric::Speedup => Some((row.speedup_mean, Some(row.speedup_ci95))),
            Metric::Cost => Some((row.cost_mean, None)),
            Metric::Coldness => row.coldness_mean.map(|c| (c, None)),
        }
    }

    /// The p-value of the paired test behind this metric (speedup comes from steps).
    fn p(self, test: &Test) -> Option<f64> {
        match self {
            Metric::Speedup => test.steps,
            Metric::Cost => test.cost,
            Metric::Coldness => test.coldness,
        }
    }
}

/// One bar: a method's value, its interval and its significance marker.
struct Bar {
    method: String,
    value: f64,
    ci: Option<[f64; 2]>,
    reference: bool,
    stars: &'static str,
}

impl Bar {
    /// Where the bar, its interval and its marker end.
    fn tip(&self) -> f64 {
        self.ci.map_or(self.value, |c| c[1].max(self.value))
    }
}

/// One panel: a metric of one domain or condition, its bars top to bottom (`None`: the gap
/// before the references).
struct Panel {
    title: String,
    axis: &'static str,
    slots: Vec<Option<Bar>>,
}

/// `*` p < 0.05, `**` p < 0.01, `***` p < 0.001.
fn stars(p: Option<f64>) -> &'static str {
    match p {
        Some(p) if p < 0.001 => "***",
        Some(p) if p < 0.01 => "**",
        Some(p) if p < 0.05 => "*",
        _ => "",
    }
}

/// The methods of a summary in drawing order: team methods, then references.
fn ordered(methods: &BTreeMap<String, MethodRow>) -> (Vec<&str>, Vec<&str>) {
    let mut team: Vec<&str> = ORDER.iter().copied().filter(|m| methods.contains_key(*m)).collect();
    let others = methods.keys().map(String::as_str).filter(|m| !ORDER.contains(m) && !REFERENCES.contains(m));
    team.extend(others);
    let refs = REFERENCES.iter().copied().filter(|m| methods.contains_key(*m)).collect();
    (team, refs)
}

fn panel(title: String, summary: &DomainSummary, metric: Metric) -> Panel {
    let cold = summary.methods.values().any(|r| r.coldness_mean.is_some());
    let bar = |m: &str, reference: bool| {
        let (value, ci) = metric.value(&summary.methods[m])?;
        let test = summary.tests.get(&format!("{TESTED}_vs_{m}"));
        let stars = if m == TESTED { "" } else { stars(test.and_then(|t| metric.p(t))) };
        Some(Bar { method: m.to_string(), value, ci, reference, stars })
    };
    let (team, refs) = ordered(&summary.methods);
    // Speedup is over single: single's own bar says nothing.
    let skip = |m: &&str| !(metric == Metric::Speedup && *m == "single");
    let mut slots: Vec<Option<Bar>> = team.into_iter().filter(skip).filter_map(|m| bar(m, false).map(Some)).collect();
    let refs: Vec<Bar> = refs.into_iter().filter_map(|m| bar(m, true)).collect();
    if !refs.is_empty() && !slots.is_empty() {
        slots.push(None);
    }
    slots.extend(refs.into_iter().map(Some));
    Panel { title, axis: metric.axis(cold), slots }
}

/// The rows of panels of a results folder, and what the figure's note says.
struct Figure {
    rows: Vec<Vec<Panel>>,
    note: Vec<String>,
}

const STAR_NOTE: &str = "* p<0.05, ** p<0.01, *** p<0.001: paired Wilcoxon signed-rank test";
const REFERENCE_NOTE: &str = "Grey, below the line: references with free insight (oracle, stage-oracle).";

fn fig3(summary: &Summary) -> Figure {
    let rows = summary
        .domains
        .iter()
        .map(|(d, s)| {
            let cold = s.methods.values().any(|r| r.coldness_mean.is_some());
            let metrics: &[Metric] = if cold {
                &[Metric::Speedup, Metric::Cost, Metric::Coldness]
            } else {
                &[Metric::Speedup, Metric::Cost]
            };
            metrics.iter().map(|&m| panel(format!("{d}: {}", m.name()), s, m)).collect()
        })
        .collect();
    let note = vec![
        STAR_NOTE.to_string(),
        format!("of {TESTED} against that method (speedup: of steps; cost; coldness)."),
        "Bars: means; whiskers: 95% confidence interval of speedup.".to_string(),
        REFERENCE_NOTE.to_string(),
    ];
    Figure { rows, note }
}

fn grid_figure(grid: &Grid) -> Figure {
    let panels: Vec<Panel> =
        grid.conditions.iter().map(|c| panel(c.condition.clone(), &c.summary, Metric::Cost)).collect();
    let mut rows = Vec::new();
    let mut it = panels.into_iter().peekable();
    while it.peek().is_some() {
        rows.push(it.by_ref().take(3).collect());
    }
    let note = vec![
        "Bars: mean total cost per condition.".to_string(),
        STAR_NOTE.to_string(),
        format!("of {TESTED}'s cost against that method's."),
        REFERENCE_NOTE.to_string(),
    ];
    Figure { rows, note }
}

/// Read `path` as JSON of type `T`, naming the file in any error.
fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T> {
    let text = fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{}: malformed", path.display()))
}

/// Register a system font as the figure's `sans-serif` (once a process): `GOMA_FONT` when set,
/// else the first of a few usual paths of DejaVu Sans or Liberation Sans.
fn load_font() -> Result<()> {
    const PATHS: [&str; 5] = [
        "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
        "/usr/share/fonts/TTF/DejaVuSans.ttf",
        "/usr/share/fonts/dejavu/DejaVuSans.ttf",
        "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
        "/Library/Fonts/Arial.ttf",
    ];
    static LOADED: OnceLock<Result<(), String>> = OnceLock::new();
    let loaded = LOADED.get_or_init(|| {
        let path = match std::env::var_os("GOMA_FONT") {
            Some(p) => PathBuf::from(p),
            None => PATHS.iter().map(PathBuf::from).find(|p| p.is_file()).ok_or_else(|| {
                "no font for the figure's text: install DejaVu Sans (apt-get install fonts-dejavu-core) \
                 or set GOMA_FONT to a .ttf file"
                    .to_string()
            })?,
        };
        let bytes = fs::read(&path).map_err(|e| format!("GOMA_FONT {}: cannot read: {e}", path.display()))?;
        plotters::style::register_font(FONT, FontStyle::Normal, Box::leak(bytes.into_boxed_slice()))
            .map_err(|_| format!("{}: not a TrueType font", path.display()))
    });
    loaded.clone().map_err(|e| anyhow!(e))
}

/// `goma plot DIR [--out FILE]`: draw the figure of a results folder; returns the file written.
pub fn plot(dir: &Path, out: Option<&Path>) -> Result<PathBuf> {
    let grid_path = dir.join("grid.json");
    let summary_path = dir.join("summary.json");
    let (figure, default) = if grid_path.is_file() {
        (grid_figure(&read_json(&grid_path)?), "grid.svg")
    } else if summary_path.is_file() {
        (fig3(&read_json(&summary_path)?), "fig3.svg")
    } else if dir.is_dir() {
        bail!("{}: no summary.json (from `goma eval --out`) or grid.json (from `goma grid --out`)", dir.display());
    } else {
        bail!("{}: no such folder", dir.display());
    };
    let out = out.map_or_else(|| dir.join(default), Path::to_path_buf);
    let ext = out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let svg = match ext.as_deref() {
        Some("svg") => true,
        Some("png") => false,
        _ => bail!("--out {}: unknown picture format (give a .svg or .png file)", out.display()),
    };
    if figure.rows.iter().all(|r| r.iter().all(|p| p.slots.is_empty())) {
        bail!("{}: no methods to draw", dir.display());
    }
    load_font()?;
    let size = figure_size(&figure);
    if svg {
        draw(&SVGBackend::new(&out, size).into_drawing_area(), &figure)
            .with_context(|| format!("{}: cannot draw", out.display()))?;
    } else {
        let mut rgb = vec![0u8; 3 * size.0 as usize * size.1 as usize];
        draw(&BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area(), &figure)
            .with_context(|| format!("{}: cannot draw", out.display()))?;
        write_png(&out, size, &rgb).with_context(|| format!("{}: cannot write", out.display()))?;
    }
    Ok(out)
}

/// An RGB buffer as a PNG file.
fn write_png(path: &Path, (width, height): (u32, u32), rgb: &[u8]) -> Result<()> {
    let file = std::io::BufWriter::new(fs::File::create(path)?);
    let mut encoder = png::Encoder::new(file, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(rgb)?;
    writer.finish()?;
    Ok(())
}

/// Pixels of one panel's height for `slots` bars.
fn panel_height(slots: usize) -> u32 {
    90 + SLOT_HEIGHT * slots as u32
}

const NOTE_LINE: u32 = 22;

/// Panels a row has room for: the longest row's, and at least two (room for the note).
fn columns(figure: &Figure) -> usize {
    figure.rows.iter().map(Vec::len).max().unwrap_or(1).max(2)
}

fn figure_size(figure: &Figure) -> (u32, u32) {
    let cols = columns(figure) as u32;
    let slots = figure.rows.iter().flatten().map(|p| p.slots.len()).max().unwrap_or(1);
    let rows = figure.rows.len() as u32;
    (cols * PANEL_WIDTH, rows * panel_height(slots) + NOTE_LINE * figure.note.len() as u32 + 12)
}

/// A drawing error as one line.
fn drawing<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("{e}")
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, figure: &Figure) -> Result<()> {
    root.fill(&WHITE).map_err(drawing)?;
    let (_, height) = root.dim_in_pixel();
    let note_height = NOTE_LINE * figure.note.len() as u32 + 12;
    let (plots, note) = root.split_vertically(height - note_height);
    let cols = columns(figure);
    let areas = plots.split_evenly((figure.rows.len(), cols));
    for (r, row) in figure.rows.iter().enumerate() {
        for (c, p) in row.iter().enumerate() {
            // Every bar as high as in the tallest panel.
            let (area, _) = areas[r * cols + c].split_vertically(panel_height(p.slots.len()));
            draw_panel(&area, p)?;
        }
    }
    let style = TextStyle::from((FONT, 17).into_font()).color(&BLACK);
    for (k, line) in figure.note.iter().enumerate() {
        note.draw_text(line, &style, (10, 4 + NOTE_LINE as i32 * k as i32)).map_err(drawing)?;
    }
    root.present().map_err(drawing)
}

/// One panel: horizontal bars, first method on top, the interval as whiskers, the marker after.
fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel) -> Result<()> {
    let n = panel.slots.len() as i32;
    let top = panel.slots.iter().flatten().map(Bar::tip).fold(0.0, f64::max);
    let xmax = if top > 0.0 { top * 1.2 } else { 1.0 };
    // Slot k (from the top) is segment n - 1 - k.
    let names: Vec<String> =
        panel.slots.iter().rev().map(|s| s.as_ref().map_or_else(String::new, |b| b.method.clone())).collect();
    let label = |v: &SegmentValue<i32>| match v {
        SegmentValue::CenterOf(i) => names.get(*i as usize).cloned().unwrap_or_default(),
        _ => String::new(),
    };
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FONT, 21))
        .margin(6)
        .margin_right(14)
        .x_label_area_size(52)
        .y_label_area_size(120)
        .build_cartesian_2d(0.0..xmax, (0..n - 1).into_segmented())
        .map_err(drawing)?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(n as usize)
        .y_label_formatter(&label)
        .x_labels(5)
        .x_label_formatter(&|x| format!("{x}"))
        .x_desc(panel.axis)
        .light_line_style(TRANSPARENT)
        .label_style((FONT, 18))
        .axis_desc_style((FONT, 18))
        .draw()
        .map_err(drawing)?;
    for (k, slot) in panel.slots.iter().enumerate() {
        let i = n - 1 - k as i32;
        let Some(b) = slot else {
            let line = PathElement::new(
                vec![(0.0, SegmentValue::CenterOf(i)), (xmax, SegmentValue::CenterOf(i))],
                RGBColor(0x77, 0x77, 0x77).stroke_width(1),
            );
            chart.draw_series(std::iter::once(line)).map_err(drawing)?;
            continue;
        };
        draw_bar(&mut chart, b, i)?;
    }
    Ok(())
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, SegmentedCoord>>;
type SegmentedCoord = plotters::coord::ranged1d::SegmentedCoord<plotters::coord::types::RangedCoordi32>;

/// A bar in segment `i`: its rectangle, whiskers and marker.
fn draw_bar<DB: DrawingBackend>(chart: &mut Chart<'_, DB>, b: &Bar, i: i32) -> Result<()> {
    let fill = if b.reference { REFERENCE_GREY } else { colour(&b.method) };
    let mut rect =
        Rectangle::new([(0.0, SegmentValue::Exact(i)), (b.value, SegmentValue::Exact(i + 1))], fill.filled());
    rect.set_margin(5, 5, 0, 0);
    let mut edge =
        Rectangle::new([(0.0, SegmentValue::Exact(i)), (b.value, SegmentValue::Exact(i + 1))], BLACK.stroke_width(1));
    edge.set_margin(5, 5, 0, 0);
    chart.draw_series([rect, edge]).map_err(drawing)?;
    if let Some([lo, hi]) = b.ci {
        let c = SegmentValue::CenterOf(i);
        let line = PathElement::new(vec![(lo, c.clone()), (hi, c.clone())], BLACK.stroke_width(1));
        chart.draw_series(std::iter::once(line)).map_err(drawing)?;
        let caps = [lo, hi].map(|x| EmptyElement::at((x, c.clone())) + PathElement::new(vec![(0, -6), (0, 6)], BLACK));
        chart.draw_series(caps).map_err(drawing)?;
    }
    if !b.stars.is_empty() {
        let style = TextStyle::from((FONT, 20).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
        let mark = EmptyElement::at((b.tip(), SegmentValue::CenterOf(i))) + Text::new(b.stars, (5, 0), style);
        chart.draw_series(std::iter::once(mark)).map_err(drawing)?;
    }
    Ok(())
}
