//! What one agent sees: the cells of its own room (its floor and every cell touching it,
//! pass-through counters included), the objects on them and the agents standing there with what
//! they hold. Nothing of another room is visible: its progress must be told.

use super::kitchen::{Cook, Kitchen};
use super::level::{CellKind, Pos};
use super::object::{ItemState, Object};
use super::recipe::Ingredient;

/// One agent's view of the kitchen at one step.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct RoomObservation {
    /// The observing agent.
    pub agent: usize,
    /// The kitchen's step count.
    pub step: u16,
    /// The observer's room.
    pub room: usize,
    /// The visible cells, in reading order.
    pub cells: Vec<Pos>,
    /// The objects on visible cells, in reading order.
    pub objects: Vec<(Pos, Object)>,
    /// The visible agents (the observer included) as `(index, agent)`, by index.
    pub agents: Vec<(usize, Cook)>,
}

impl RoomObservation {
    /// Whether the cell is visible.
    pub fn sees(&self, pos: Pos) -> bool {
        self.cells.binary_search(&pos).is_ok()
    }

    /// The object seen on `pos`; `None` if there is none or the cell is not visible.
    pub fn object_at(&self, pos: Pos) -> Option<&Object> {
        self.objects.binary_search_by_key(&pos, |(p, _)| *p).ok().map(|i| &self.objects[i].1)
    }

    /// Agent `agent` as seen, if it is visible.
    pub fn agent(&self, agent: usize) -> Option<&Cook> {
        self.agents.iter().find(|(i, _)| *i == agent).map(|(_, a)| a)
    }

    /// What the observer holds.
    pub fn holding(&self) -> Option<Object> {
        self.agent(self.agent).and_then(|a| a.holding)
    }
}

impl Kitchen {
    /// What agent `agent` observes now.
    ///
    /// # Panics
    /// If there is no such agent.
    pub fn observe(&self, agent: usize) -> RoomObservation {
        let room = self.room_of_agent(agent);
        let rooms = self.rooms();
        let cells = rooms.cells(room).to_vec();
        let objects = self.objects().iter().filter(|(p, _)| rooms.in_room(*p, room)).copied().collect();
        let agents = self
            .agents()
            .iter()
            .enumerate()
            .filter(|(i, a)| *i == agent || rooms.in_room(a.pos, room))
            .map(|(i, a)| (i, *a))
            .collect();
        RoomObservation { agent, step: self.step_count(), room, cells, objects, agents }
    }
}

/// Channels of [`Kitchen::view_grid`].
pub const VIEW_CHANNELS: usize = 4;

/// One more than the largest code of [`Kitchen::view_grid`] in any channel (object codes are
/// bit sets below `2^(1 + 4 · ingredients)`).
pub const VIEW_CODE_LIMIT: i64 = 1 << (1 + 4 * Ingredient::ALL.len());

/// An object as a bit set: bit 0 a plate, bit `1 + 4·i + s` ingredient `i` of
/// [`Ingredient::ALL`] in state `s` (0 fresh, 1 chopped, 2 cooking, 3 cooked); 0 for nothing.
pub fn object_code(object: Option<&Object>) -> i64 {
    let Some(o) = object else { return 0 };
    let mut code = i64::from(o.has_plate());
    for item in o.items() {
        let i = Ingredient::ALL.iter().position(|&g| g == item.ingredient).unwrap_or(0);
        let s = match item.state {
            ItemState::Fresh => 0,
            ItemState::Chopped => 1,
            ItemState::Cooking { .. } => 2,
            ItemState::Cooked { .. } => 3,
        };
        code |= 1 << (1 + 4 * i + s);
    }
    code
}

impl Kitchen {
    /// Agent `agent`'s view as a `height × width ×` [`VIEW_CHANNELS`] array of codes, row-major:
    /// channel 0 the cell's kind (0 not visible, else 1 + its index in [`CellKind::ALL`]),
    /// channel 1 who stands there (0 nobody or not visible, 1 the observer, 2 another agent),
    /// channel 2 the object on the cell and channel 3 what the agent standing there holds (both
    /// [`object_code`]). Only the observer's own room is visible ([`Kitchen::observe`]).
    ///
    /// # Panics
    /// If there is no such agent.
    pub fn view_grid(&self, agent: usize) -> Vec<i64> {
        let obs = self.observe(agent);
        let (w, h) = (usize::from(self.level().width()), usize::from(self.level().height()));
        let mut grid = vec![0i64; w * h * VIEW_CHANNELS];
        for &p in &obs.cells {
            let at = (usize::from(p.y) * w + usize::from(p.x)) * VIEW_CHANNELS;
            let kind =
                self.layout().kind(p).and_then(|k| CellKind::ALL.iter().position(|&c| c == k)).map_or(0, |i| i + 1);
            grid[at] = kind as i64;
            grid[at + 2] = object_code(obs.object_at(p));
        }
        for (i, a) in &obs.agents {
            let at = (usize::from(a.pos.y) * w + usize::from(a.pos.x)) * VIEW_CHANNELS;
            grid[at + 1] = if *i == agent { 1 } else { 2 };
            grid[at + 3] = object_code(a.holding.as_ref());
        }
        grid
    }
}

/// Bits of an [`object_code`]: a plate, then four stages of every ingredient.
const OBJECT_BITS: usize = 1 + 4 * Ingredient::ALL.len();

/// Channels of [`Kitchen::view_one_hot`] ([`one_hot_channels`] names them).
pub const ONE_HOT_CHANNELS: usize = 1 + CellKind::ALL.len() + 2 + 2 * OBJECT_BITS;

/// The names of [`Kitchen::view_one_hot`]'s channels, in order: `visible`; `cell:<kind>` for
/// floor, door, counter, cutting_board, delivery, stove; `agent:self`, `agent:other` (who
/// stands there); `object:plate` and `object:<ingredient>_<stage>` (what lies on the cell, a
/// channel per ingredient of [`Ingredient::ALL`] and stage fresh, chopped, cooking, cooked); the
/// same with `held:` for what the agent standing there holds.
pub fn one_hot_channels() -> Vec<String> {
    let cells = ["floor", "door", "counter", "cutting_board", "delivery", "stove"];
    let objects = |prefix: &str| {
        let mut v = vec![format!("{prefix}:plate")];
        for g in Ingredient::ALL {
            for stage in ["fresh", "chopped", "cooking", "cooked"] {
                v.push(format!("{prefix}:{}_{stage}", g.name()));
            }
        }
        v
    };
    let mut out = vec!["visible".to_string()];
    out.extend(cells.iter().map(|c| format!("cell:{c}")));
    out.extend(["agent:self".to_string(), "agent:other".to_string()]);
    out.extend(objects("object"));
    out.extend(objects("held"));
    out
}

impl Kitchen {
    /// Agent `agent`'s view as a `height × width ×` [`ONE_HOT_CHANNELS`] array of 0/1,
    /// row-major: the information of [`Kitchen::view_grid`] with one channel per cell kind,
    /// agent and ingredient stage ([`one_hot_channels`]). Only the own room is visible.
    ///
    /// # Panics
    /// If there is no such agent.
    pub fn view_one_hot(&self, agent: usize) -> Vec<u8> {
        const CELLS: usize = 1;
        const AGENTS: usize = CELLS + CellKind::ALL.len();
        const OBJECTS: usize = AGENTS + 2;
        const HELD: usize = OBJECTS + OBJECT_BITS;
        let codes = self.view_grid(agent);
        let mut out = vec![0u8; codes.len() / VIEW_CHANNELS * ONE_HOT_CHANNELS];
        for (c, o) in codes.chunks(VIEW_CHANNELS).zip(out.chunks_mut(ONE_HOT_CHANNELS)) {
            if let Some(kind) = usize::try_from(c[0]).ok().and_then(|k| k.checked_sub(1)) {
                o[0] = 1;
                o[CELLS + kind] = 1;
            }
            if let Some(who) = usize::try_from(c[1]).ok().and_then(|k| k.checked_sub(1)) {
                o[AGENTS + who] = 1;
            }
            for bit in 0..OBJECT_BITS {
                o[OBJECTS + bit] = u8::from((c[2] >> bit) & 1 == 1);
                o[HELD + bit] = u8::from((c[3] >> bit) & 1 == 1);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::overcooked::builtin_level;

    #[test]
    fn the_view_grid_shows_the_own_room_only_with_codes_of_objects_and_agents() {
        let k = Kitchen::new(&builtin_level("burger").unwrap(), 2).unwrap();
        let (w, h) = (usize::from(k.level().width()), usize::from(k.level().height()));
        let at = |p: Pos| (usize::from(p.y) * w + usize::from(p.x)) * VIEW_CHANNELS;
        let g = k.view_grid(0);
        assert_eq!(g.len(), w * h * VIEW_CHANNELS);
        let obs = k.observe(0);
        for y in 0..h {
            for x in 0..w {
                let p = Pos { x: x as u16, y: y as u16 };
                assert_eq!(g[at(p)] != 0, obs.sees(p), "cell {p:?}");
                assert_eq!(g[at(p) + 2], object_code(obs.object_at(p)));
                assert!(g[at(p) + 2] < VIEW_CODE_LIMIT && g[at(p) + 3] < VIEW_CODE_LIMIT);
            }
        }
        let me = k.agents()[0].pos;
        assert_eq!(g[at(me) + 1], 1);
        assert_eq!(
            g.iter().skip(1).step_by(VIEW_CHANNELS).filter(|&&c| c == 2).count(),
            0,
            "the other room's agent is hidden"
        );
        // The patty on its counter: fresh patty bit, no plate bit.
        let patty =
            obs.objects.iter().find(|(_, o)| o.items().iter().any(|i| i.ingredient == Ingredient::Patty)).unwrap();
        let i = Ingredient::ALL.iter().position(|&g| g == Ingredient::Patty).unwrap();
        assert_eq!(g[at(patty.0) + 2], 1 << (1 + 4 * i));
        // The same in one-hot channels.
        let names = one_hot_channels();
        assert_eq!(names.len(), ONE_HOT_CHANNELS);
        let one = k.view_one_hot(0);
        let cell = |p: Pos| &one[(usize::from(p.y) * w + usize::from(p.x)) * ONE_HOT_CHANNELS..][..ONE_HOT_CHANNELS];
        let on =
            |p: Pos| names.iter().zip(cell(p)).filter(|(_, &v)| v == 1).map(|(n, _)| n.as_str()).collect::<Vec<_>>();
        assert_eq!(on(patty.0), ["visible", "cell:counter", "object:patty_fresh"]);
        assert_eq!(on(me)[..3], ["visible", "cell:floor", "agent:self"]);
        assert!(one.iter().map(|&v| usize::from(v)).sum::<usize>() >= obs.cells.len() * 2);
    }
}
