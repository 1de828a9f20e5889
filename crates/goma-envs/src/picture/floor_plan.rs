//! The household episode seen from above — the paper's Fig. 5 for any method: the apartment's
//! rooms, doors and furniture from their bounding boxes ([`FloorPlan`]), both agents' paths step
//! by step ([`Trace`]), what they opened, grabbed and put where, and the messages, numbered on
//! the plan where they were said and written out below it.
//!
//! Drawn with plotters onto any backend: SVG and PNG for `goma render`, and, without any text
//! (no font needed, the same on every machine), the RGB frames of PettingZoo's `rgb_array`.
//! Colours: Okabe–Ito, the human blue and the assistant vermillion; rooms in light tints.

use nalgebra::{Point2, Vector2};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::frame::Frame;
use crate::experiment::step_log::SentMessage;
use crate::household::env::World;
use crate::household::error::HouseholdError;
use crate::household::geometry::{PlanProjection, Rect};
use crate::household::graph::NodeId;
use crate::household::plan::{text_picture, Deed, FloorPlan, PlanItem, PlanKind, Trace};

/// Each seat's colour: the human blue, the assistant vermillion.
pub const SEAT_COLOURS: [RGBColor; 2] = [RGBColor(0, 114, 178), RGBColor(213, 94, 0)];
const SEAT_NAMES: [&str; 2] = ["human", "assistant"];
const WALL: RGBColor = RGBColor(90, 90, 90);
const FURNITURE: RGBColor = RGBColor(215, 212, 205);
const FURNITURE_EDGE: RGBColor = RGBColor(150, 146, 138);
const CONTAINER_EDGE: RGBColor = RGBColor(95, 90, 80);
const DOOR: RGBColor = RGBColor(139, 90, 43);
const OBJECT: RGBColor = RGBColor(120, 120, 120);
const INK: RGBColor = RGBColor(30, 30, 30);
const FONT: &str = "sans-serif";

/// Pixels of the title line, of a caption line, and around the plan.
const TITLE_PX: u32 = 30;
const CAPTION_PX: u32 = 19;
const MARGIN_PX: f64 = 12.0;
/// Messages written out below a plan; more are counted in one last line.
pub const MAX_CAPTIONS: usize = 14;

/// One method's episode as drawn: its plan, its trace and a title.
pub struct Panel<'a> {
    /// The apartment.
    pub plan: &'a FloorPlan,
    /// Both agents' way through it.
    pub trace: &'a Trace,
    /// E.g. `goma — 31 steps, 2 messages`.
    pub title: String,
}

/// Whether the picture carries text (titles, room names, step numbers, captions).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Text {
    /// With text (needs a registered font, see [`super::font`]).
    On,
    /// Shapes only (frames for learning agents).
    Off,
}

/// Height in pixels of a plan `width` pixels wide.
pub fn plan_height(plan: &FloorPlan, width: u32) -> u32 {
    let s = plan.extent.size();
    let inner = f64::from(width) - 2.0 * MARGIN_PX;
    (inner * s.y / s.x.max(1e-6) + 2.0 * MARGIN_PX).round().clamp(80.0, 4.0 * f64::from(width)) as u32
}

/// The size of a picture of `panels` side by side, each plan `width` pixels wide.
pub fn picture_size(panels: &[Panel<'_>], width: u32, text: Text) -> (u32, u32) {
    let plan = panels.iter().map(|p| plan_height(p.plan, width)).max().unwrap_or(0);
    let extra = match text {
        Text::On => TITLE_PX + CAPTION_PX * (captions(panels) as u32 + 1) + 8,
        Text::Off => 0,
    };
    (width * panels.len() as u32, plan + extra)
}

/// Caption lines the tallest panel needs (its messages, at most [`MAX_CAPTIONS`] and one line
/// for the rest).
fn captions(panels: &[Panel<'_>]) -> usize {
    let said = |p: &Panel<'_>| p.trace.steps.iter().map(|s| s.said.len()).sum::<usize>();
    panels
        .iter()
        .map(|p| {
            let n = said(p);
            if n > MAX_CAPTIONS {
                MAX_CAPTIONS + 1
            } else {
                n
            }
        })
        .max()
        .unwrap_or(0)
}

/// Draw `panels` side by side on `root` (sized by [`picture_size`]).
pub fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, panels: &[Panel<'_>], text: Text) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let columns = root.split_evenly((1, panels.len().max(1)));
    for (area, panel) in columns.iter().zip(panels) {
        draw_panel(area, panel, text).map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())
}

type Drawn<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel<'_>, text: Text) -> Drawn<DB> {
    let (width, _) = area.dim_in_pixel();
    let top = if text == Text::On { TITLE_PX } else { 0 };
    let height = plan_height(panel.plan, width);
    let projection = PlanProjection::fit(&panel.plan.extent, f64::from(width), f64::from(height), MARGIN_PX);
    let (title, rest) = area.split_vertically(top);
    let (plan_area, caption_area) = rest.split_vertically(height);
    let on = PlanPen { area: &plan_area, projection: &projection, text };
    on.rooms(panel.plan)?;
    on.furniture(panel.plan, panel.trace)?;
    if text == Text::On {
        on.room_names(panel.plan)?;
    }
    on.deeds(panel.plan, panel.trace)?;
    for seat in 0..2 {
        on.path(panel.plan, panel.trace, seat)?;
    }
    on.messages(panel.trace)?;
    if text == Text::On {
        title.draw_text(&panel.title, &font(17, INK), (8, 6))?;
        write_captions(&caption_area, panel.trace)?;
    }
    Ok(())
}

fn font(size: u32, colour: RGBColor) -> TextStyle<'static> {
    let mut style = TextStyle::from((FONT, size).into_font());
    style.color = colour.to_backend_color();
    style
}

fn px(p: Point2<f64>) -> (i32, i32) {
    (p.x.round() as i32, p.y.round() as i32)
}

/// The plan area and how plan metres land on it.
struct PlanPen<'a, DB: DrawingBackend> {
    area: &'a DrawingArea<DB, Shift>,
    projection: &'a PlanProjection,
    text: Text,
}

impl<DB: DrawingBackend> PlanPen<'_, DB> {
    fn at(&self, p: &Point2<f64>) -> Point2<f64> {
        self.projection.plan_to_picture(p)
    }

    fn corners(&self, r: &Rect) -> [(i32, i32); 2] {
        [px(self.at(&r.min)), px(self.at(&r.max))]
    }

    fn rooms(&self, plan: &FloorPlan) -> Drawn<DB> {
        for room in plan.rooms() {
            self.area.draw(&Rectangle::new(self.corners(&room.rect), room_tint(&room.class).filled()))?;
        }
        for room in plan.rooms() {
            self.area.draw(&Rectangle::new(self.corners(&room.rect), WALL.stroke_width(2)))?;
        }
        for door in plan.items.iter().filter(|i| i.kind == PlanKind::Door) {
            let c = px(self.at(&door.rect.center()));
            self.area.draw(&Rectangle::new([(c.0 - 4, c.1 - 4), (c.0 + 4, c.1 + 4)], DOOR.filled()))?;
        }
        Ok(())
    }

    fn room_names(&self, plan: &FloorPlan) -> Drawn<DB> {
        for room in plan.rooms() {
            let (x, y) = px(self.at(&room.rect.min));
            let (w, h) = self.area.estimate_text_size(&room.class, &font(14, WALL))?;
            let back = [(x + 3, y + 3), (x + 7 + w as i32, y + 5 + h as i32)];
            self.area.draw(&Rectangle::new(back, WHITE.mix(0.8).filled()))?;
            self.area.draw_text(&room.class, &font(14, WALL), (x + 5, y + 4))?;
        }
        Ok(())
    }

    /// Furniture as boxes (containers with a darker edge, a container someone opened with a
    /// thick edge in the opener's colour), a tick on the side each piece faces; objects as dots.
    fn furniture(&self, plan: &FloorPlan, trace: &Trace) -> Drawn<DB> {
        for item in &plan.items {
            match item.kind {
                PlanKind::Furniture { container } => {
                    let [a, b] = self.corners(&item.rect);
                    self.area.draw(&Rectangle::new([a, b], FURNITURE.filled()))?;
                    let edge = match opened_by(trace, item.id) {
                        Some(seat) => SEAT_COLOURS[seat].stroke_width(3),
                        None if container => CONTAINER_EDGE.stroke_width(2),
                        None => FURNITURE_EDGE.stroke_width(1),
                    };
                    self.area.draw(&Rectangle::new([a, b], edge))?;
                    self.facing_tick(item)?;
                }
                PlanKind::Object => {
                    self.area.draw(&Circle::new(px(self.at(&item.rect.center())), 2, OBJECT.filled()))?;
                }
                PlanKind::Room | PlanKind::Door => {}
            }
        }
        Ok(())
    }

    /// A short mark from the middle of an item's front edge inwards.
    fn facing_tick(&self, item: &PlanItem) -> Drawn<DB> {
        let Some(f) = item.facing else { return Ok(()) };
        let half = item.rect.size() / 2.0;
        let reach = [half.x / f.x.abs().max(1e-9), half.y / f.y.abs().max(1e-9)].into_iter().fold(f64::MAX, f64::min);
        let edge = self.at(&(item.rect.center() + f * reach));
        let inner = edge - f * 4.0;
        self.area.draw(&PathElement::new(vec![px(edge), px(inner)], CONTAINER_EDGE.stroke_width(2)))
    }

    /// Grabbed objects ringed where they lay, put objects as squares where they went, each in
    /// its agent's colour.
    fn deeds(&self, plan: &FloorPlan, trace: &Trace) -> Drawn<DB> {
        let mut placed_at: Vec<(i32, i32)> = Vec::new();
        for step in &trace.steps {
            for (seat, deed) in step.deeds.iter().enumerate() {
                let colour = SEAT_COLOURS[seat];
                match deed {
                    Some(Deed::Grabbed(object)) => {
                        if let Some(item) = plan.item(*object) {
                            self.area.draw(&Circle::new(
                                px(self.at(&item.rect.center())),
                                5,
                                colour.stroke_width(2),
                            ))?;
                        }
                    }
                    Some(Deed::Put { place, .. }) => {
                        let Some(item) = plan.item(*place) else { continue };
                        let (x, y) = px(self.at(&item.rect.center()));
                        let k = placed_at.iter().filter(|&&p| p == (x, y)).count() as i32;
                        placed_at.push((x, y));
                        let (x, y) = (x - 8 + 7 * (k % 3), y - 3 + 7 * (k / 3));
                        self.area.draw(&Rectangle::new([(x - 3, y - 3), (x + 3, y + 3)], colour.filled()))?;
                    }
                    Some(Deed::Opened(_)) | None => {}
                }
            }
        }
        Ok(())
    }

    /// One agent's path: a line through the doors to every place it walked to (the two agents
    /// drawn a little apart so both stay visible), a dot at each arrival with, with text, its
    /// step number, a ring at the start and a square at the end.
    fn path(&self, plan: &FloorPlan, trace: &Trace, seat: usize) -> Drawn<DB> {
        let colour = SEAT_COLOURS[seat];
        let shift = Vector2::new(3.0, 3.0) * if seat == 0 { -1.0 } else { 1.0 };
        let on = |p: &Point2<f64>| px(self.at(p) + shift);
        let way: Vec<(i32, i32)> = trace.path(plan, seat).iter().map(on).collect();
        self.area.draw(&PathElement::new(way, colour.stroke_width(2)))?;
        let start = on(&trace.start[seat]);
        self.area.draw(&Circle::new(start, 6, colour.stroke_width(3)))?;
        let mut last = start;
        for step in &trace.steps {
            let p = on(&step.at[seat]);
            if p == last {
                continue;
            }
            last = p;
            self.area.draw(&Circle::new(p, 3, colour.filled()))?;
            if self.text == Text::On {
                let v = if seat == 0 { VPos::Bottom } else { VPos::Top };
                let style = font(10, colour).pos(Pos::new(HPos::Left, v));
                self.area.draw_text(&step.t.to_string(), &style, (p.0 + 3, p.1 + if seat == 0 { -2 } else { 2 }))?;
            }
        }
        self.area.draw(&Rectangle::new([(last.0 - 4, last.1 - 4), (last.0 + 4, last.1 + 4)], colour.filled()))
    }

    /// Each message as a numbered disc where its speaker stood.
    fn messages(&self, trace: &Trace) -> Drawn<DB> {
        let mut k = 0;
        for step in &trace.steps {
            for said in &step.said {
                k += 1;
                let (x, y) = px(self.at(&step.at[said.seat]));
                let (x, y) = (x + 9, y - 9);
                self.area.draw(&Circle::new((x, y), 8, WHITE.filled()))?;
                self.area.draw(&Circle::new((x, y), 8, SEAT_COLOURS[said.seat].stroke_width(2)))?;
                if self.text == Text::On {
                    let style = font(10, INK).pos(Pos::new(HPos::Center, VPos::Center));
                    self.area.draw_text(&k.to_string(), &style, (x, y))?;
                }
            }
        }
        Ok(())
    }
}

/// Which seat first opened `container`, if anyone did.
fn opened_by(trace: &Trace, container: NodeId) -> Option<usize> {
    trace.steps.iter().find_map(|s| s.deeds.iter().position(|d| *d == Some(Deed::Opened(container))))
}

/// The messages written out, numbered as on the plan, each in its speaker's colour.
fn write_captions<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, trace: &Trace) -> Drawn<DB> {
    let said: Vec<(u32, usize, &str)> =
        trace.steps.iter().flat_map(|s| s.said.iter().map(move |m| (s.t, m.seat, m.text.as_str()))).collect();
    let line = |k: usize| 6 + CAPTION_PX as i32 * k as i32;
    for (k, (t, seat, text)) in said.iter().take(MAX_CAPTIONS).enumerate() {
        let caption = format!("{}  step {t}, {}: {text}", k + 1, SEAT_NAMES[*seat]);
        area.draw_text(&caption, &font(13, SEAT_COLOURS[*seat]), (8, line(k)))?;
    }
    if said.len() > MAX_CAPTIONS {
        let more = format!("… and {} more message(s)", said.len() - MAX_CAPTIONS);
        area.draw_text(&more, &font(13, INK), (8, line(MAX_CAPTIONS)))?;
    }
    let legend = "human blue, assistant vermillion · ring: start, square: end, numbers: steps · \
                  ringed: grabbed, small squares: put there, thick edge: opened";
    let rows = said.len().min(MAX_CAPTIONS + 1);
    area.draw_text(legend, &font(11, WALL), (8, line(rows)))
}

/// A light tint per room type.
fn room_tint(class: &str) -> RGBColor {
    match class {
        "kitchen" => RGBColor(252, 243, 214),
        "livingroom" => RGBColor(224, 240, 224),
        "bedroom" => RGBColor(222, 233, 247),
        "bathroom" => RGBColor(240, 228, 242),
        _ => RGBColor(238, 238, 238),
    }
}

/// Width in pixels of [`Watcher::frame`]'s frames; their height follows the apartment.
pub const FRAME_WIDTH: u32 = 480;

/// A household world's picture kept step by step — its plan and both agents' trace so far —
/// for PettingZoo's `rgb_array` (shapes, no text: the same on every machine) and `ansi` modes.
#[derive(Debug, Clone)]
pub struct Watcher {
    plan: FloorPlan,
    trace: Trace,
}

impl Watcher {
    /// Watch `world` from where it is now; an error when its episode has no geometry.
    pub fn new(world: &World) -> Result<Watcher, HouseholdError> {
        let plan = FloorPlan::of(&world.episode.graph, &world.episode.name)?;
        let trace = Trace::start(&plan, world);
        Ok(Watcher { plan, trace })
    }

    /// Start again from `world` (after a reset).
    pub fn reset(&mut self, world: &World) {
        self.trace = Trace::start(&self.plan, world);
    }

    /// The step just taken in `world`, with its messages (as in a step log).
    pub fn record(&mut self, world: &World, messages: &[SentMessage]) {
        self.trace.record(&self.plan, world, messages);
    }

    /// The plan.
    pub fn plan(&self) -> &FloorPlan {
        &self.plan
    }

    /// The trace so far.
    pub fn trace(&self) -> &Trace {
        &self.trace
    }

    /// The picture now: [`FRAME_WIDTH`] pixels wide, the same height every step.
    pub fn frame(&self) -> Frame {
        let panel = [Panel { plan: &self.plan, trace: &self.trace, title: String::new() }];
        let (w, h) = picture_size(&panel, FRAME_WIDTH, Text::Off);
        let mut rgb = vec![0u8; 3 * w as usize * h as usize];
        // Drawing shapes into a buffer of the right size cannot fail.
        let drawn = draw(&BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area(), &panel, Text::Off);
        debug_assert!(drawn.is_ok(), "{drawn:?}");
        Frame { width: w as usize, height: h as usize, rgb }
    }

    /// The picture now as text ([`text_picture`]).
    pub fn text(&self, world: &World) -> String {
        text_picture(&self.plan, &self.trace, world)
    }
}
