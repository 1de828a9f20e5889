//! The kitchen as a picture: an RGB [`Frame`] of [`CELL_PX`] pixels a cell, drawn with flat shapes
//! (no text), for GIFs, PNGs and PettingZoo's `rgb_array` render mode.
//!
//! What is drawn, from the same accessors as [`Kitchen::render_grid`] and [`Kitchen::view_grid`]:
//! - cells: floor (light), counter (grey), pass-through counter (a counter of two rooms:
//!   grey with yellow stripes), cutting board (a wooden board on a counter), stove (dark with a
//!   burner ring), delivery window (green with a white tray), door (brown with a handle);
//! - objects: a plate is a white disc; each ingredient a shape in its own colour, in one
//!   quadrant of the cell per item: raw a disc, chopped three slices, on the stove a ring, cooked
//!   a square framed by its heat (vermillion just done, orange, sky blue, blue once
//!   [`COLD_AFTER`] steps cold);
//! - a stove's cook progress as a bar along the cell's bottom edge;
//! - agents as discs with a dark rim, seat 0 blue and seat 1 orange (Okabe–Ito colours, safe for
//!   colour-blind eyes; more seats take the next colours), what they hold drawn half size in the
//!   cell's top-right corner.
//!
//! Every colour comes from a fixed palette of fewer than 256 entries, so a frame converts to an
//! indexed image (a GIF) without loss.

use super::kitchen::Kitchen;
use super::level::{CellKind, Pos};
use super::object::{Item, ItemState, Object};
use super::recipe::Ingredient;
use crate::picture::{Frame, Rgb};

/// Pixels per cell, both ways.
pub const CELL_PX: usize = 32;

/// Steps after cooking at which a cooked item is drawn as fully cold.
pub const COLD_AFTER: u16 = 9;

const FLOOR: Rgb = [236, 228, 210];
const FLOOR_LINE: Rgb = [222, 212, 190];
const COUNTER: Rgb = [150, 150, 150];
const COUNTER_EDGE: Rgb = [110, 110, 110];
const PASS_STRIPE: Rgb = [240, 228, 66];
const BOARD: Rgb = [196, 150, 96];
const BOARD_EDGE: Rgb = [120, 84, 44];
const STOVE: Rgb = [60, 60, 64];
const BURNER: Rgb = [120, 120, 128];
const DELIVERY: Rgb = [0, 158, 115];
const TRAY: Rgb = [250, 250, 250];
const DOOR: Rgb = [139, 90, 43];
const DOOR_EDGE: Rgb = [90, 56, 24];
const HANDLE: Rgb = [240, 228, 66];
const PLATE: Rgb = [252, 252, 252];
const PLATE_RIM: Rgb = [170, 170, 170];
const DARK: Rgb = [30, 30, 30];
const HELD: Rgb = [215, 215, 215];
const BAR_BACK: Rgb = [20, 20, 20];
const BAR: Rgb = [230, 159, 0];
const BAR_DONE: Rgb = [213, 94, 0];

/// Seat colours (Okabe–Ito): blue, orange, reddish purple, bluish green, then repeat.
pub const SEAT_COLOURS: [Rgb; 4] = [[0, 114, 178], [230, 159, 0], [204, 121, 167], [0, 158, 115]];

/// Heat of a cooked item, from just done to cold: vermillion, orange, sky blue, blue.
const HEAT: [Rgb; 4] = [[213, 94, 0], [230, 159, 0], [86, 180, 233], [0, 114, 178]];

/// One colour per ingredient, in [`Ingredient::ALL`]'s order.
const INGREDIENT_COLOURS: [Rgb; 14] = [
    [220, 40, 40],   // tomato
    [90, 190, 60],   // lettuce
    [200, 160, 220], // onion
    [30, 120, 40],   // basil
    [150, 220, 120], // scallion
    [60, 160, 90],   // parsley
    [130, 70, 40],   // patty
    [225, 200, 120], // potato
    [245, 215, 90],  // spaghetti
    [180, 150, 120], // mushroom
    [255, 250, 225], // cream
    [250, 235, 160], // noodle
    [255, 200, 40],  // egg
    [170, 40, 60],   // beef
];

/// The frame size of a kitchen, `(width, height)` in pixels: [`CELL_PX`] a cell.
pub fn frame_size(kitchen: &Kitchen) -> (usize, usize) {
    (usize::from(kitchen.level().width()) * CELL_PX, usize::from(kitchen.level().height()) * CELL_PX)
}

/// The kitchen now as a frame of [`frame_size`].
pub fn render(kitchen: &Kitchen) -> Frame {
    let (w, h) = frame_size(kitchen);
    let mut frame = Frame::new(w, h, FLOOR);
    let level = kitchen.level();
    for y in 0..level.height() {
        for x in 0..level.width() {
            let p = Pos::new(x, y);
            draw_cell(&mut frame, kitchen, p);
            if let Some(o) = kitchen.object_at(p) {
                let (ox, oy) = origin(p);
                draw_object(&mut frame, o, ox as f64, oy as f64, CELL_PX as f64, kitchen.step_count());
                if kitchen.layout().kind(p) == Some(CellKind::Stove) {
                    draw_cook_bar(&mut frame, o, ox, oy, level.cook_time());
                }
            }
        }
    }
    for (i, a) in kitchen.agents().iter().enumerate() {
        let (ox, oy) = origin(a.pos);
        let c = CELL_PX as f64;
        let (cx, cy) = (ox as f64 + c / 2.0, oy as f64 + c / 2.0);
        frame.disc(cx, cy + 2.0, c * 0.36, 0.0, DARK);
        frame.disc(cx, cy + 2.0, c * 0.30, 0.0, SEAT_COLOURS[i % SEAT_COLOURS.len()]);
        if let Some(o) = &a.holding {
            let half = c * 0.55;
            let (hx, hy) = (ox as f64 + c - half, oy as f64);
            frame.disc(hx + half / 2.0, hy + half / 2.0, half / 2.0 + 1.0, 0.0, DARK);
            frame.disc(hx + half / 2.0, hy + half / 2.0, half / 2.0, 0.0, HELD);
            draw_object(&mut frame, o, hx, hy, half, kitchen.step_count());
        }
    }
    frame
}

/// The top-left pixel of cell `p`.
fn origin(p: Pos) -> (usize, usize) {
    (usize::from(p.x) * CELL_PX, usize::from(p.y) * CELL_PX)
}

/// Draw cell `p`'s kind.
fn draw_cell(frame: &mut Frame, kitchen: &Kitchen, p: Pos) {
    let (x, y) = origin(p);
    let c = CELL_PX;
    let counter = |frame: &mut Frame| {
        frame.fill(x, y, c, c, COUNTER_EDGE);
        frame.fill(x + 1, y + 1, c - 2, c - 2, COUNTER);
    };
    match kitchen.layout().kind(p) {
        None | Some(CellKind::Floor) => {
            frame.fill(x, y, c, c, FLOOR);
            frame.fill(x, y + c - 1, c, 1, FLOOR_LINE);
            frame.fill(x + c - 1, y, 1, c, FLOOR_LINE);
        }
        Some(CellKind::Counter) => {
            counter(frame);
            if kitchen.rooms().is_shared(p) {
                for dy in 2..c - 2 {
                    for dx in 2..c - 2 {
                        if (dx + dy) % 8 < 2 {
                            frame.put(x + dx, y + dy, PASS_STRIPE);
                        }
                    }
                }
                frame.fill(x, y, c, 2, PASS_STRIPE);
                frame.fill(x, y + c - 2, c, 2, PASS_STRIPE);
            }
        }
        Some(CellKind::CuttingBoard) => {
            counter(frame);
            frame.fill(x + 4, y + 6, c - 8, c - 12, BOARD_EDGE);
            frame.fill(x + 5, y + 7, c - 10, c - 14, BOARD);
        }
        Some(CellKind::Stove) => {
            frame.fill(x, y, c, c, STOVE);
            let m = c as f64 / 2.0;
            frame.disc(x as f64 + m, y as f64 + m, m * 0.8, m * 0.6, BURNER);
        }
        Some(CellKind::Delivery) => {
            frame.fill(x, y, c, c, DELIVERY);
            frame.fill(x + 6, y + 6, c - 12, c - 12, TRAY);
            frame.fill(x + 9, y + 9, c - 18, c - 18, DELIVERY);
        }
        Some(CellKind::Door) => {
            frame.fill(x, y, c, c, DOOR_EDGE);
            frame.fill(x + 3, y + 1, c - 6, c - 1, DOOR);
            frame.fill(x + c / 2 - 1, y + 1, 2, c - 1, DOOR_EDGE);
            frame.fill(x + c - 9, y + c / 2 - 2, 3, 4, HANDLE);
        }
    }
}

/// Draw `object` in the square of side `size` from `(x, y)` at step `now`: its plate, then its
/// items in quadrants (a lone item in the middle).
fn draw_object(frame: &mut Frame, object: &Object, x: f64, y: f64, size: f64, now: u16) {
    let m = size / 2.0;
    if object.has_plate() {
        frame.disc(x + m, y + m, m * 0.9, 0.0, PLATE_RIM);
        frame.disc(x + m, y + m, m * 0.78, 0.0, PLATE);
    }
    let items = object.items();
    if let [item] = items {
        draw_item(frame, *item, x + m, y + m, size * 0.32, now);
        return;
    }
    for (k, item) in items.iter().enumerate() {
        let (qx, qy) = (k % 2, k / 2);
        let cx = x + size * (0.3 + 0.4 * qx as f64);
        let cy = y + size * (0.3 + 0.4 * qy as f64);
        draw_item(frame, *item, cx, cy, size * 0.18, now);
    }
}

/// Draw one item centred on `(cx, cy)` with radius `r`: its ingredient's colour, its stage's
/// shape and, when cooked, its heat as a frame.
fn draw_item(frame: &mut Frame, item: Item, cx: f64, cy: f64, r: f64, now: u16) {
    let colour = ingredient_colour(item.ingredient);
    match item.state {
        ItemState::Fresh => {
            frame.disc(cx, cy, r, 0.0, DARK);
            frame.disc(cx, cy, r - 1.0, 0.0, colour);
        }
        ItemState::Chopped => {
            let w = (r * 2.0 / 3.0).max(1.0);
            for k in 0..3 {
                let sx = cx - r + f64::from(k) * w;
                square(frame, sx + w / 2.0, cy, w / 2.0, DARK);
                square(frame, sx + w / 2.0, cy, (w / 2.0 - 1.0).max(0.5), colour);
            }
        }
        ItemState::Cooking { .. } => {
            frame.disc(cx, cy, r, 0.0, DARK);
            frame.disc(cx, cy, r - 1.0, r * 0.45, colour);
        }
        ItemState::Cooked { since } => {
            square(frame, cx, cy, r, heat_colour(now.saturating_sub(since)));
            square(frame, cx, cy, r * 0.6, colour);
        }
    }
}

/// Fill the square of half-side `r` centred on `(cx, cy)`.
fn square(frame: &mut Frame, cx: f64, cy: f64, r: f64, colour: Rgb) {
    let x0 = (cx - r).round().max(0.0) as usize;
    let y0 = (cy - r).round().max(0.0) as usize;
    let side = (2.0 * r).round().max(1.0) as usize;
    frame.fill(x0, y0, side, side, colour);
}

/// The cook progress of what stands on a stove, as a bar along the bottom of the cell at
/// `(x, y)`: the share of `cook_time` done, full (and vermillion) once cooked.
fn draw_cook_bar(frame: &mut Frame, object: &Object, x: usize, y: usize, cook_time: u16) {
    let width = CELL_PX - 4;
    let done = object.items().iter().find_map(|i| match i.state {
        ItemState::Cooking { left } => {
            let t = usize::from(cook_time.max(1));
            Some((width * t.saturating_sub(usize::from(left)) / t, BAR))
        }
        ItemState::Cooked { .. } => Some((width, BAR_DONE)),
        _ => None,
    });
    if let Some((filled, colour)) = done {
        frame.fill(x + 2, y + CELL_PX - 6, width, 4, BAR_BACK);
        frame.fill(x + 2, y + CELL_PX - 6, filled, 4, colour);
    }
}

/// The colour of `ingredient`.
pub fn ingredient_colour(ingredient: Ingredient) -> Rgb {
    let i = Ingredient::ALL.iter().position(|&g| g == ingredient).unwrap_or(0);
    INGREDIENT_COLOURS[i % INGREDIENT_COLOURS.len()]
}

/// The heat frame of an item cooked `age` steps ago.
pub fn heat_colour(age: u16) -> Rgb {
    let band = usize::from(age) * (HEAT.len() - 1) / usize::from(COLD_AFTER);
    HEAT[band.min(HEAT.len() - 1)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::overcooked::{builtin_level, Action};

    #[test]
    fn frames_have_the_level_size_and_change_where_an_agent_moves() {
        let mut k = Kitchen::new(&builtin_level("burger").unwrap(), 2).unwrap();
        let before = render(&k);
        let (w, h) = frame_size(&k);
        assert_eq!((before.width, before.height, before.rgb.len()), (w, h, w * h * 3));
        assert_eq!((w, h), (7 * CELL_PX, 7 * CELL_PX));
        let from = k.agents()[0].pos;
        let action =
            Action::ALL[..4].iter().copied().find(|a| a.target(from).is_some_and(|p| k.layout().is_walkable(p)));
        let action = action.expect("agent 0 can move");
        let to = action.target(from).unwrap();
        let centre = |p: Pos| origin(p).0 + CELL_PX / 2;
        let middle = |p: Pos| origin(p).1 + CELL_PX / 2;
        assert_eq!(before.pixel(centre(from), middle(from)), SEAT_COLOURS[0]);
        k.step(&[action, Action::Stay]);
        let after = render(&k);
        assert_eq!(after.pixel(centre(to), middle(to)), SEAT_COLOURS[0]);
        assert_eq!(after.pixel(centre(from), middle(from)), FLOOR);
        assert_ne!(before.pixel(centre(to), middle(to)), after.pixel(centre(to), middle(to)));
        // The other agent did not move: its cell is unchanged.
        let other = k.agents()[1].pos;
        assert_eq!(before.pixel(centre(other), middle(other)), after.pixel(centre(other), middle(other)));
    }

    #[test]
    fn colours_stay_few_enough_for_an_indexed_image() {
        let k = Kitchen::new(&builtin_level("steak_fries").unwrap(), 2).unwrap();
        let f = render(&k);
        let colours: std::collections::BTreeSet<Rgb> = f.rgb.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
        assert!(colours.len() < 256, "{} colours", colours.len());
    }

    #[test]
    fn heat_goes_from_hot_to_cold() {
        assert_eq!(heat_colour(0), HEAT[0]);
        assert_eq!(heat_colour(COLD_AFTER), HEAT[3]);
        assert_eq!(heat_colour(500), HEAT[3]);
    }
}
