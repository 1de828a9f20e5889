//! The paper's Fig. 3 (speedup, total cost and, for Overcooked, coldness per method) from a
//! `summary.json` document (`goma eval --out`), or one cost panel per condition from a `grid.json`
//! one (`goma grid --out`): [`plot_dir`] for a results folder, [`plot_summary`] for a document
//! already parsed (what `goma.evaluate` returns). `goma plot` and `goma.plot` call these.
//!
//! Per panel one horizontal bar per method, in the paper's order, references (free insight)
//! grey below a line; speedup with its 95% interval as whiskers. The paired tests of
//! `summary.json` are marked after each bar: `*` for goma's test against that method, `†` for
//! goma-value's, one to three marks by p-value, as the figure's note says.
//!
//! A domain whose entry has `"ratings"` (the human study's, [`crate::study::ratings`]) gets one more
//! row, the paper's Fig. 3d: one panel per Likert item, each method's mean rating on the fixed
//! 1..7 scale with its 95% interval. [`summary_svg`] gives the figure as SVG text in memory.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::Deserialize;

use super::encode::{self, Format};
use super::font::{load_font, FAMILY as FONT};
use super::frame::Frame;
use crate::experiment::eval::TESTED;
use crate::picture::error::PictureError;
use crate::study::ratings::{RatingSummary, ITEMS, SCALE, TITLES};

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
    /// The human study's ratings per method, when the domain has any.
    #[serde(default)]
    ratings: BTreeMap<String, RatingSummary>,
}

#[derive(Deserialize)]
struct MethodRow {
    /// `null` when `single` failed every episode of every scenario.
    speedup_mean: Option<f64>,
    speedup_ci95: Option<[f64; 2]>,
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
const REFERENCES: [&str; 4] = ["oracle", "stage-oracle", "stage-teller", "joint-optimal"];
/// The mark of each tested method's paired tests, in [`TESTED`]'s order: `*` goma, `†` goma-value.
const MARKS: [(&str, char); 2] = [(TESTED[0], '*'), (TESTED[1], '\u{2020}')];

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
            Metric::Speedup => row.speedup_mean.map(|m| (m, row.speedup_ci95)),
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
    /// The marks of the paired tests against this method, e.g. `** †`.
    marks: String,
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
    /// A fixed x axis (the Likert scale's), bars starting at its low end; `None`: from 0 to
    /// past the longest bar.
    range: Option<(f64, f64)>,
}

/// How many marks a p-value earns: 1 for p < 0.05, 2 for p < 0.01, 3 for p < 0.001.
fn marks(p: Option<f64>) -> usize {
    match p {
        Some(p) if p < 0.001 => 3,
        Some(p) if p < 0.01 => 2,
        Some(p) if p < 0.05 => 1,
        _ => 0,
    }
}

/// The marks of method `m`'s bar: each tested method's paired test against `m` on `metric`, when
/// there is one (`goma-value_vs_goma` is not: `goma_vs_goma-value` marks the goma-value bar).
fn bar_marks(summary: &DomainSummary, metric: Metric, m: &str) -> String {
    let groups: Vec<String> = MARKS
        .iter()
        .filter(|(tested, _)| *tested != m)
        .filter_map(|(tested, mark)| {
            let test = summary.tests.get(&format!("{tested}_vs_{m}"))?;
            let n = marks(metric.p(test));
            (n > 0).then(|| mark.to_string().repeat(n))
        })
        .collect();
    groups.join(" ")
}

/// The methods of a summary in drawing order: team methods, then references.
fn ordered<V>(methods: &BTreeMap<String, V>) -> (Vec<&str>, Vec<&str>) {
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
        Some(Bar { method: m.to_string(), value, ci, reference, marks: bar_marks(summary, metric, m) })
    };
    let (team, refs) = ordered(&summary.methods);
    // Speedup is over single: single's own bar says nothing.
    let team = team.into_iter().filter(|m| !(metric == Metric::Speedup && *m == "single"));
    Panel { title, axis: metric.axis(cold), slots: slots(team, &refs, bar), range: None }
}

/// The bars of `team`'s methods, then, below a gap, of the references `refs`: each one `bar`
/// gives (told whether it is a reference).
fn slots<'a>(
    team: impl IntoIterator<Item = &'a str>,
    refs: &[&str],
    bar: impl Fn(&str, bool) -> Option<Bar>,
) -> Vec<Option<Bar>> {
    let mut slots: Vec<Option<Bar>> = team.into_iter().filter_map(|m| bar(m, false).map(Some)).collect();
    let refs: Vec<Bar> = refs.iter().filter_map(|m| bar(m, true)).collect();
    if !refs.is_empty() && !slots.is_empty() {
        slots.push(None);
    }
    slots.extend(refs.into_iter().map(Some));
    slots
}

/// The x axis of the ratings panels: the 7-point scale.
const LIKERT: (f64, f64) = (SCALE.0 as f64, SCALE.1 as f64);

/// The ratings row of `domain`: one panel per Likert item, titled with its short statement, one
/// bar per rated method (its mean; whiskers: its 95% interval, clipped to the scale).
fn rating_panels(domain: &str, summary: &DomainSummary) -> Vec<Panel> {
    let (team, refs) = ordered(&summary.ratings);
    let clip = |x: f64| x.clamp(LIKERT.0, LIKERT.1);
    ITEMS
        .iter()
        .zip(TITLES)
        .map(|(item, title)| {
            let bar = |m: &str, reference: bool| {
                let s = summary.ratings[m].items.get(*item)?;
                let ci = Some(s.ci95.map(clip));
                Some(Bar { method: m.to_string(), value: s.mean, ci, reference, marks: String::new() })
            };
            let slots = slots(team.iter().copied(), &refs, bar);
            Panel { title: format!("{domain}: {title}"), axis: RATING_AXIS, slots, range: Some(LIKERT) }
        })
        .collect()
}

const RATING_AXIS: &str = "mean rating (1 disagree .. 7 agree)";
const RATING_NOTE: &str =
    "Ratings: means of the 7-point Likert items after each trial; whiskers: 95% confidence interval.";

/// The rows of panels of a results folder, and what the figure's note says.
struct Figure {
    rows: Vec<Vec<Panel>>,
    note: Vec<String>,
}

const STAR_NOTE: &str = "* p<0.05, ** p<0.01, *** p<0.001: paired Wilcoxon signed-rank test";
const DAGGER_NOTE: &str = "\u{2020} p<0.05, \u{2020}\u{2020} p<0.01, \u{2020}\u{2020}\u{2020} p<0.001: the same test";
const REFERENCE_NOTE: &str =
    "Grey, below the line: references that read the truth (oracle, stage-oracle, stage-teller).";

/// The note's lines on the marks: goma's (`*`), then goma-value's (`†`) when `summaries` hold any
/// of its tests; `of` says which metric each test compares.
fn mark_note<'a>(summaries: impl IntoIterator<Item = &'a DomainSummary>, of: &str) -> Vec<String> {
    let value_tested =
        summaries.into_iter().any(|s| s.tests.keys().any(|k| k.starts_with(&format!("{}_vs_", TESTED[1]))));
    let mut note = vec![STAR_NOTE.to_string(), format!("of {} against that method{of}.", TESTED[0])];
    if value_tested {
        note.push(format!("{DAGGER_NOTE} of {} against that method.", TESTED[1]));
    }
    note
}

/// The row of a domain's metrics: speedup, cost and, when it has one, coldness.
fn metric_panels(domain: &str, summary: &DomainSummary) -> Vec<Panel> {
    let cold = summary.methods.values().any(|r| r.coldness_mean.is_some());
    let metrics: &[Metric] =
        if cold { &[Metric::Speedup, Metric::Cost, Metric::Coldness] } else { &[Metric::Speedup, Metric::Cost] };
    metrics.iter().map(|&m| panel(format!("{domain}: {}", m.name()), summary, m)).collect()
}

fn fig3(summary: &Summary) -> Figure {
    let mut rows = Vec::new();
    for (d, s) in &summary.domains {
        rows.push(metric_panels(d, s));
        if !s.ratings.is_empty() {
            rows.push(rating_panels(d, s));
        }
    }
    let mut note = mark_note(summary.domains.values(), " (speedup: of steps; cost; coldness)");
    note.push("Bars: means; whiskers: 95% confidence interval of speedup.".to_string());
    if summary.domains.values().any(|s| !s.ratings.is_empty()) {
        note.push(RATING_NOTE.to_string());
    }
    note.push(REFERENCE_NOTE.to_string());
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
    let mut note = vec!["Bars: mean total cost per condition.".to_string()];
    note.extend(mark_note(grid.conditions.iter().map(|c| &c.summary), " (cost)"));
    note.push(REFERENCE_NOTE.to_string());
    Figure { rows, note }
}

/// A results document: `summary.json`'s or `grid.json`'s.
enum Document {
    Summary(Summary),
    Grid(Grid),
}

impl Document {
    /// The document `value` is (a grid when it has `conditions`); `origin` names it in errors.
    fn from_value(value: &serde_json::Value, origin: &str) -> Result<Self, PictureError> {
        let malformed =
            |e: serde_json::Error| PictureError::Malformed { origin: origin.to_string(), msg: e.to_string() };
        if value.get("conditions").is_some() {
            Ok(Document::Grid(Grid::deserialize(value).map_err(malformed)?))
        } else {
            Ok(Document::Summary(Summary::deserialize(value).map_err(malformed)?))
        }
    }

    fn figure(&self) -> Figure {
        match self {
            Document::Summary(s) => fig3(s),
            Document::Grid(g) => grid_figure(g),
        }
    }
}

/// Read `path` as JSON of type `T`, naming the file in any error.
fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, PictureError> {
    let text = fs::read_to_string(path).map_err(|error| PictureError::Read { path: path.to_path_buf(), error })?;
    serde_json::from_str(&text)
        .map_err(|e| PictureError::Malformed { origin: path.display().to_string(), msg: e.to_string() })
}

/// The figure of a results folder — `grid.json` when there is one, else `summary.json` — at
/// `out` (default: `DIR/fig3.svg`, `DIR/grid.svg` for a grid), a `.svg` or `.png` file; returns
/// the file written.
pub fn plot_dir(dir: &Path, out: Option<&Path>) -> Result<PathBuf, PictureError> {
    let grid_path = dir.join("grid.json");
    let summary_path = dir.join("summary.json");
    let (document, default) = if grid_path.is_file() {
        (Document::Grid(read_json(&grid_path)?), "grid.svg")
    } else if summary_path.is_file() {
        (Document::Summary(read_json(&summary_path)?), "fig3.svg")
    } else if dir.is_dir() {
        return Err(PictureError::NoResults { dir: dir.to_path_buf() });
    } else {
        return Err(PictureError::NoFolder { dir: dir.to_path_buf() });
    };
    let out = out.map_or_else(|| dir.join(default), Path::to_path_buf);
    draw_file(&document.figure(), &dir.display().to_string(), &out)?;
    Ok(out)
}

/// The figure of a `summary.json` or `grid.json` document already parsed (e.g. the `"summary"`
/// of what `goma.evaluate` returns) at `out`, a `.svg` or `.png` file.
pub fn plot_summary(document: &serde_json::Value, out: &Path) -> Result<(), PictureError> {
    draw_file(&Document::from_value(document, IN_MEMORY)?.figure(), IN_MEMORY, out)
}

/// The figure of a `summary.json` or `grid.json` document already parsed, as the text of an SVG
/// file: what [`plot_summary`] writes to a `.svg` file.
pub fn summary_svg(document: &serde_json::Value) -> Result<String, PictureError> {
    let figure = Document::from_value(document, IN_MEMORY)?.figure();
    ready(&figure, IN_MEMORY)?;
    svg(&figure).map_err(|e| PictureError::Draw { path: PathBuf::from(IN_MEMORY), msg: e.0 })
}

/// What errors name a document given in memory by.
const IN_MEMORY: &str = "summary";

/// Whether `figure` (of the results `origin` names) can be drawn: it has a bar, and there is a
/// font.
fn ready(figure: &Figure, origin: &str) -> Result<(), PictureError> {
    if figure.rows.iter().all(|r| r.iter().all(|p| p.slots.is_empty())) {
        return Err(PictureError::NoMethods { origin: origin.to_string() });
    }
    load_font()?;
    Ok(())
}

/// `figure` as the text of an SVG file.
fn svg(figure: &Figure) -> Result<String, DrawError> {
    let mut svg = String::new();
    draw(&SVGBackend::with_string(&mut svg, figure_size(figure)).into_drawing_area(), figure)?;
    Ok(svg)
}

/// Draw `figure` (of the results `origin` names) into the file `out`, in the format its extension
/// names.
fn draw_file(figure: &Figure, origin: &str, out: &Path) -> Result<(), PictureError> {
    let format = Format::of(out, &[Format::Svg, Format::Png])?;
    ready(figure, origin)?;
    let drawing = |e: DrawError| PictureError::Draw { path: out.to_path_buf(), msg: e.0 };
    if format == Format::Svg {
        encode::write(out, svg(figure).map_err(drawing)?.as_bytes())
    } else {
        let size = figure_size(figure);
        let (width, height) = (size.0 as usize, size.1 as usize);
        let mut rgb = vec![0u8; 3 * width * height];
        draw(&BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area(), figure).map_err(drawing)?;
        encode::write_png(out, &Frame { width, height, rgb })
    }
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

/// A drawing error of plotters, as one line.
struct DrawError(String);

/// Turn a drawing error of plotters into one line.
fn drawing<E: std::fmt::Display>(e: E) -> DrawError {
    DrawError(e.to_string())
}

type Drawn = Result<(), DrawError>;

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, figure: &Figure) -> Drawn {
    root.fill(&WHITE).map_err(drawing)?;
    let (_, height) = root.dim_in_pixel();
    let note_height = NOTE_LINE * figure.note.len() as u32 + 12;
    let (plots, note) = root.split_vertically(height - note_height);
    let cols = columns(figure);
    let areas = plots.split_evenly((figure.rows.len(), cols));
    for (r, row) in figure.rows.iter().enumerate() {
        for (c, p) in row.iter().enumerate() {
            // Every bar as high as in the tallest panel.
            let (area, _) = areas[r * cols + c].split_vertically(panel_height(p.slots.len().max(1)));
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
fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel) -> Drawn {
    // An empty panel (every speedup `null`: single failed everywhere) keeps one empty slot.
    let n = (panel.slots.len() as i32).max(1);
    let top = panel.slots.iter().flatten().map(Bar::tip).fold(0.0, f64::max);
    let (xmin, xmax) = panel.range.unwrap_or(if top > 0.0 { (0.0, top * 1.2) } else { (0.0, 1.0) });
    // A fixed axis labels each whole number of it (the Likert scale's points).
    let x_labels = panel.range.map_or(5, |(lo, hi)| (hi - lo) as usize + 1);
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
        .build_cartesian_2d(xmin..xmax, (0..n - 1).into_segmented())
        .map_err(drawing)?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(n as usize)
        .y_label_formatter(&label)
        .x_labels(x_labels)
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
                vec![(xmin, SegmentValue::CenterOf(i)), (xmax, SegmentValue::CenterOf(i))],
                RGBColor(0x77, 0x77, 0x77).stroke_width(1),
            );
            chart.draw_series(std::iter::once(line)).map_err(drawing)?;
            continue;
        };
        draw_bar(&mut chart, b, i, xmin)?;
    }
    Ok(())
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, SegmentedCoord>>;
type SegmentedCoord = plotters::coord::ranged1d::SegmentedCoord<plotters::coord::types::RangedCoordi32>;

/// A bar in segment `i` from `base`: its rectangle, whiskers and marker.
fn draw_bar<DB: DrawingBackend>(chart: &mut Chart<'_, DB>, b: &Bar, i: i32, base: f64) -> Drawn {
    let fill = if b.reference { REFERENCE_GREY } else { colour(&b.method) };
    let mut rect =
        Rectangle::new([(base, SegmentValue::Exact(i)), (b.value, SegmentValue::Exact(i + 1))], fill.filled());
    rect.set_margin(5, 5, 0, 0);
    let mut edge =
        Rectangle::new([(base, SegmentValue::Exact(i)), (b.value, SegmentValue::Exact(i + 1))], BLACK.stroke_width(1));
    edge.set_margin(5, 5, 0, 0);
    chart.draw_series([rect, edge]).map_err(drawing)?;
    if let Some([lo, hi]) = b.ci {
        let c = SegmentValue::CenterOf(i);
        let line = PathElement::new(vec![(lo, c.clone()), (hi, c.clone())], BLACK.stroke_width(1));
        chart.draw_series(std::iter::once(line)).map_err(drawing)?;
        let caps = [lo, hi].map(|x| EmptyElement::at((x, c.clone())) + PathElement::new(vec![(0, -6), (0, 6)], BLACK));
        chart.draw_series(caps).map_err(drawing)?;
    }
    if !b.marks.is_empty() {
        let style = TextStyle::from((FONT, 20).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
        let mark = EmptyElement::at((b.tip(), SegmentValue::CenterOf(i))) + Text::new(b.marks.clone(), (5, 0), style);
        chart.draw_series(std::iter::once(mark)).map_err(drawing)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// A summary of one domain: `methods` with made-up means, and `tests` as given.
    fn summary(methods: &[&str], tests: &serde_json::Value) -> serde_json::Value {
        let rows: serde_json::Map<String, serde_json::Value> = methods
            .iter()
            .enumerate()
            .map(|(k, m)| {
                let v = 1.0 + k as f64 / 10.0;
                (
                    m.to_string(),
                    json!({"speedup_mean": v, "speedup_ci95": [v - 0.1, v + 0.1], "cost_mean": 20.0 - k as f64}),
                )
            })
            .collect();
        json!({"domains": {"household": {"methods": rows, "tests": tests}}})
    }

    fn test(steps_p: f64, cost_p: f64) -> serde_json::Value {
        json!({"steps_p": steps_p, "cost_p": cost_p, "coldness_p": null, "pairs": 10})
    }

    /// The SVG of `doc` as text.
    fn svg_of(doc: &serde_json::Value, tag: &str) -> String {
        let out = std::env::temp_dir().join(format!("goma-fig3-{}-{tag}.svg", std::process::id()));
        plot_summary(doc, &out).unwrap();
        let svg = fs::read_to_string(&out).unwrap();
        let _ = fs::remove_file(&out);
        svg
    }

    #[test]
    fn goma_value_tests_are_marked_with_daggers_and_goma_tests_with_stars() {
        let tests = json!({
            "goma_vs_no-comm": test(0.003, 0.2),
            "goma-value_vs_no-comm": test(0.0004, 0.04),
            "goma_vs_goma-value": test(0.5, 0.5),
        });
        let doc = summary(&["single", "no-comm", "goma", "goma-value"], &tests);
        let svg = svg_of(&doc, "marks");
        // no-comm's speedup bar: goma's ** and goma-value's †††; its cost bar: goma-value's †.
        assert!(svg.contains("\n** \u{2020}\u{2020}\u{2020}\n"), "no speedup marks");
        assert!(svg.contains("\n\u{2020}\n"), "no cost mark");
        assert!(svg.contains("the same test of goma-value against that method."), "no dagger note");
        // One bar per method per panel (speedup leaves single out).
        let bars = |fill: &str| {
            svg.lines().filter(|l| l.starts_with("<rect") && l.contains(&format!("fill=\"{fill}\""))).count()
        };
        assert_eq!((bars("#D55E00"), bars("#0072B2"), bars("#56B4E9"), bars("#F0E442")), (2, 2, 2, 1));
    }

    #[test]
    fn without_goma_value_tests_there_are_no_daggers() {
        let doc = summary(&["no-comm", "goma"], &json!({"goma_vs_no-comm": test(0.02, 0.5)}));
        let svg = svg_of(&doc, "stars");
        assert!(svg.contains("\n*\n") && !svg.contains('\u{2020}'));
    }

    #[test]
    fn a_document_that_is_not_a_summary_names_what_is_wrong() {
        let out = Path::new("unused.svg");
        let e = plot_summary(&json!({"records": []}), out).unwrap_err().to_string();
        assert!(e.starts_with("summary: malformed: missing field `domains`"), "{e}");
        let e = plot_summary(&json!({"domains": {}}), out).unwrap_err().to_string();
        assert_eq!(e, "summary: no methods to draw");
        let e = plot_summary(&summary(&["goma"], &json!({})), Path::new("f.pdf")).unwrap_err().to_string();
        assert_eq!(e, "f.pdf: unknown picture format (give a .svg or .png file)");
        assert!(!out.exists());
    }

    /// The figure of `doc`, as drawn.
    fn figure_of(doc: &serde_json::Value) -> Figure {
        Document::from_value(doc, "test").unwrap().figure()
    }

    /// `doc` with made-up ratings of `methods` in its household entry.
    fn with_some_ratings(mut doc: serde_json::Value, methods: &[&str]) -> serde_json::Value {
        let ratings: Vec<crate::study::ratings::Rating> = methods
            .iter()
            .enumerate()
            .flat_map(|(k, m)| {
                (0..3u8).map(move |p| {
                    serde_json::from_value(json!({
                        "participant": p, "trial": format!("t{p}{k}"), "domain": "human", "scenario": "s",
                        "method": m, "run": 0, "helpful": 2 + p + k as u8, "understands": 3, "useful": 4,
                        "too_much": 7 - p,
                    }))
                    .unwrap()
                })
            })
            .collect();
        let names: Vec<String> = methods.iter().map(ToString::to_string).collect();
        crate::study::ratings::with_ratings(
            &mut doc["domains"]["household"],
            &crate::study::ratings::summarize_ratings(&ratings, &names),
        );
        doc
    }

    #[test]
    fn ratings_get_a_row_of_one_panel_per_item_on_the_likert_scale() {
        let doc =
            with_some_ratings(summary(&["single", "no-comm", "goma", "oracle"], &json!({})), &["goma", "no-comm"]);
        let figure = figure_of(&doc);
        assert_eq!(figure.rows.len(), 2);
        let row = &figure.rows[1];
        let titles: Vec<&str> = row.iter().map(|p| p.title.as_str()).collect();
        assert_eq!(titles, TITLES.map(|t| format!("household: {t}")));
        for p in row {
            assert_eq!(p.range, Some((1.0, 7.0)));
            let methods: Vec<&str> = p.slots.iter().flatten().map(|b| b.method.as_str()).collect();
            assert_eq!(methods, ["no-comm", "goma"], "the figure's method order");
        }
        let helpful = row[0].slots[1].as_ref().unwrap();
        assert!((helpful.value - 3.0).abs() < 1e-12, "goma's helpful: 2, 3, 4");
        // 3 ± 2.48, clipped to the scale.
        let [lo, hi] = helpful.ci.unwrap();
        assert!((lo - 1.0).abs() < 1e-12 && (hi - 5.484).abs() < 1e-3, "{lo} {hi}");
        let svg = summary_svg(&doc).unwrap();
        for title in TITLES {
            assert!(svg.contains(&format!("household: {title}")), "no panel {title}");
        }
        assert!(svg.contains(RATING_NOTE));
        assert_eq!(svg, svg_of(&doc, "ratings"), "summary_svg draws what plot_summary writes");
    }

    #[test]
    fn a_summary_without_ratings_draws_as_before() {
        let doc = summary(&["single", "no-comm", "goma"], &json!({}));
        let figure = figure_of(&doc);
        let panels: Vec<usize> = figure.rows.iter().map(Vec::len).collect();
        assert_eq!(panels, [2], "speedup and cost only");
        assert!(figure.rows.iter().flatten().all(|p| p.range.is_none()));
        assert!(!figure.note.iter().any(|l| l == RATING_NOTE));
        assert_eq!(figure_size(&figure), (2 * PANEL_WIDTH, panel_height(3) + NOTE_LINE * 4 + 12));
        let svg = summary_svg(&doc).unwrap();
        assert!(!svg.contains("Helpful") && !svg.contains("mean rating"));
        assert_eq!(svg, svg_of(&doc, "plain"));
        // Empty ratings are no ratings.
        let mut empty = doc.clone();
        empty["domains"]["household"]["ratings"] = json!({});
        assert_eq!(summary_svg(&empty).unwrap(), svg);
    }
}
