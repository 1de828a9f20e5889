//! The kitchen's state and its dynamics: agents move, pick up, put down, chop, cook, merge and
//! deliver, as in gym-cooking, plus stoves, doors and cooling.
//!
//! A [`Kitchen`] is the dynamic state (step count, agents, objects on cells, deliveries) over a
//! shared, immutable [`KitchenLayout`] (the level, the agent count and the rooms that follow from it).
//! Cloning a kitchen copies four small vectors and bumps one reference count; hashing and
//! equality look at the dynamic state only, so planners can put kitchens in hash sets.

use std::fmt;
use std::hash::{Hash, Hasher};
use std::str::FromStr;
use std::sync::Arc;

use super::level::{CellKind, Level, Pos};
use super::object::{Item, ItemState, Object};
use super::recipe::{Ingredient, Process, Recipe};
use super::rooms::Rooms;
use super::MAX_STEPS;
use crate::overcooked::error::KitchenError;

/// The most agents a kitchen seats.
pub const MAX_AGENTS: usize = 8;

/// One agent's action for one step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub enum Action {
    /// Towards `y − 1`.
    Up,
    /// Towards `y + 1`.
    Down,
    /// Towards `x − 1`.
    Left,
    /// Towards `x + 1`.
    Right,
    /// Do nothing.
    #[default]
    Stay,
}

impl Action {
    /// Every action: the four moves, then stay.
    pub const ALL: [Action; 5] = [Action::Up, Action::Down, Action::Left, Action::Right, Action::Stay];

    /// Its index in [`Action::ALL`] (the environments' action number).
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The `(dx, dy)` it moves by.
    pub const fn delta(self) -> (i32, i32) {
        match self {
            Action::Up => (0, -1),
            Action::Down => (0, 1),
            Action::Left => (-1, 0),
            Action::Right => (1, 0),
            Action::Stay => (0, 0),
        }
    }

    /// The cell it is aimed at from `pos` (`pos` itself for stay; `None` past the top or left edge).
    pub fn target(self, pos: Pos) -> Option<Pos> {
        let (dx, dy) = self.delta();
        pos.offset(dx, dy)
    }

    /// The move from `from` to the neighbouring cell `to`, if they are neighbours (stay if equal).
    pub fn between(from: Pos, to: Pos) -> Option<Action> {
        Action::ALL.into_iter().find(|a| a.target(from) == Some(to))
    }

    /// One-letter form: `U` `D` `L` `R` `S` (either case; `.` also means stay).
    pub fn from_char(c: char) -> Option<Action> {
        match c.to_ascii_uppercase() {
            'U' => Some(Action::Up),
            'D' => Some(Action::Down),
            'L' => Some(Action::Left),
            'R' => Some(Action::Right),
            'S' | '.' => Some(Action::Stay),
            _ => None,
        }
    }

    /// The lowercase name: `up`, `down`, `left`, `right`, `stay`.
    pub const fn name(self) -> &'static str {
        match self {
            Action::Up => "up",
            Action::Down => "down",
            Action::Left => "left",
            Action::Right => "right",
            Action::Stay => "stay",
        }
    }
}

impl fmt::Display for Action {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A string that is not an action.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown action `{0}` (expected up, down, left, right, stay, or one of U D L R S)")]
pub struct ParseActionError(pub String);

impl FromStr for Action {
    type Err = ParseActionError;

    /// A name (`up`, `down`, `left`, `right`, `stay`, any case) or its one-letter form.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim();
        let mut cs = t.chars();
        if let (Some(c), None) = (cs.next(), cs.clone().next()) {
            if let Some(a) = Action::from_char(c) {
                return Ok(a);
            }
        }
        Action::ALL.into_iter().find(|a| a.name().eq_ignore_ascii_case(t)).ok_or_else(|| ParseActionError(s.to_owned()))
    }
}

/// A cook (an agent in the kitchen): where it stands and what it holds. Named apart from
/// [`goma_core::Agent`], the human-or-robot role in GOMA.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Cook {
    /// Its cell (always walkable, never shared with another agent).
    pub pos: Pos,
    /// What it carries, if anything.
    pub holding: Option<Object>,
}

/// A delivered dish.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Dish {
    /// What it was.
    pub recipe: Recipe,
    /// Which entry of the level's recipe list it fulfilled.
    pub index: usize,
    /// Who delivered it.
    pub agent: usize,
    /// The step it was delivered in (1-based: the kitchen's step count after that step).
    pub step: u16,
    /// Its coldness: the sum over its cooked items of `step − L_i`.
    pub coldness: u32,
}

/// Which kind of collision.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CollisionKind {
    /// Both would end in the same cell (one of them possibly standing still there).
    SameCell,
    /// They would swap cells.
    Swap,
}

/// Something that happened during a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Event {
    /// Two agents' moves collided; the moving ones stayed where they were.
    Collision {
        /// The two agents, lower index first.
        agents: [usize; 2],
        /// How.
        kind: CollisionKind,
    },
    /// An agent picked `object` up from cell `at`.
    Picked {
        /// Who.
        agent: usize,
        /// From where.
        at: Pos,
        /// What.
        object: Object,
    },
    /// An agent put `object` down on cell `at`.
    Put {
        /// Who.
        agent: usize,
        /// Where.
        at: Pos,
        /// What (as it was when put; see [`Event::StartedCooking`]).
        object: Object,
    },
    /// A fresh cookable ingredient put on a stove started cooking.
    StartedCooking {
        /// Who put it there.
        agent: usize,
        /// The stove.
        at: Pos,
        /// What.
        ingredient: Ingredient,
    },
    /// An ingredient finished cooking on a stove (it is hot from this step on).
    Cooked {
        /// The stove.
        at: Pos,
        /// What.
        ingredient: Ingredient,
    },
    /// An agent chopped the ingredient in its hand on the cutting board `at`.
    Chopped {
        /// Who.
        agent: usize,
        /// The cutting board.
        at: Pos,
        /// What.
        ingredient: Ingredient,
    },
    /// An agent merged what it held with what stood on `at`; it now holds `object`.
    Merged {
        /// Who.
        agent: usize,
        /// The cell the other part stood on.
        at: Pos,
        /// The merged object, now in the agent's hand.
        object: Object,
    },
    /// An agent delivered a dish at the delivery window `at`.
    Delivered {
        /// Who.
        agent: usize,
        /// The delivery window.
        at: Pos,
        /// The dish.
        dish: Dish,
    },
}

/// What a step did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct StepOutcome {
    /// What happened, in order: cooking that finished, collisions, then each agent's
    /// interaction in agent order.
    pub events: Vec<Event>,
    /// Whether the episode is over (every recipe delivered, or the step limit reached).
    pub done: bool,
}

/// At most this many walking distances are kept per layout (64 MiB): beyond, a level with
/// `walkable × cells` more than this searches them when asked.
const WALK_CACHE_ENTRIES: usize = 16 << 20;

/// What stays fixed during an episode: the level, how many agents play, and the rooms that
/// follow (doors are open only when one agent plays).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KitchenLayout {
    level: Level,
    agents: usize,
    rooms: Rooms,
    by_kind: [Vec<Pos>; CellKind::ALL.len()],
    /// Walking distances from every walkable cell (row-major; empty rows elsewhere): the
    /// planner asks for them many times a step, and the layout never changes.
    walks: Vec<Vec<Option<u16>>>,
    /// Per cell: floor whose occupant leaves the rest of its room connected
    /// ([`super::rooms::quiet_cells`]; team play only).
    quiet: Vec<bool>,
}

impl KitchenLayout {
    /// The layout of `level` played by `agents` agents (seated at the first `agents` start
    /// positions).
    pub fn new(level: Level, agents: usize) -> Result<Self, KitchenError> {
        if agents == 0 || agents > level.starts().len() || agents > MAX_AGENTS {
            return Err(KitchenError::AgentCount {
                level: level.name().to_owned(),
                requested: agents,
                available: level.starts().len(),
                max: MAX_AGENTS,
            });
        }
        let rooms = Rooms::new(&level, agents == 1);
        let by_kind = CellKind::ALL.map(|k| level.cells_of_kind(k));
        let quiet = if agents > 1 { super::rooms::quiet_cells(&level, &rooms) } else { Vec::new() };
        let mut layout = Self { level, agents, rooms, by_kind, walks: Vec::new(), quiet };
        let cells = layout.level.cells().len();
        let walkable = (0..cells).filter(|&i| layout.is_walkable(layout.level.pos_of(i))).count();
        if walkable.saturating_mul(cells) > WALK_CACHE_ENTRIES {
            // A huge level: distances are searched when asked, not kept for every cell.
            return Ok(layout);
        }
        layout.walks = (0..cells)
            .map(|i| {
                let p = layout.level.pos_of(i);
                if layout.is_walkable(p) {
                    layout.breadth_first(p, &[])
                } else {
                    Vec::new()
                }
            })
            .collect();
        Ok(layout)
    }

    /// The level.
    pub fn level(&self) -> &Level {
        &self.level
    }

    /// How many agents play.
    pub fn num_agents(&self) -> usize {
        self.agents
    }

    /// Whether two or more agents play (doors are walls then).
    pub fn is_team(&self) -> bool {
        self.agents > 1
    }

    /// The rooms.
    pub fn rooms(&self) -> &Rooms {
        &self.rooms
    }

    /// The cells of `kind`, in reading order.
    pub fn cells_of_kind(&self, kind: CellKind) -> &[Pos] {
        &self.by_kind[kind.index()]
    }

    /// What the cell at `pos` is (`None` off the grid).
    pub fn kind(&self, pos: Pos) -> Option<CellKind> {
        self.level.kind(pos)
    }

    /// Whether an agent can stand on `pos`.
    pub fn is_walkable(&self, pos: Pos) -> bool {
        self.rooms.is_walkable(pos)
    }

    /// Walking distances from `from` to every cell (row-major, `None` where unreachable),
    /// ignoring other agents.
    pub fn distances(&self, from: Pos) -> Vec<Option<u16>> {
        match self.level.index(from).and_then(|i| self.walks.get(i)) {
            Some(row) if !row.is_empty() => row.clone(),
            _ => self.breadth_first(from, &[]),
        }
    }

    /// [`KitchenLayout::distances`] around the cells of `blocked` (other agents' cells): they
    /// are never entered, so they and what lies only behind them stay `None`.
    pub fn distances_avoiding(&self, from: Pos, blocked: &[Pos]) -> Vec<Option<u16>> {
        if blocked.is_empty() {
            self.distances(from)
        } else {
            self.breadth_first(from, blocked)
        }
    }

    /// Whether an agent standing on `pos` leaves the rest of its room's floor connected
    /// (team play; always false alone).
    pub fn is_quiet(&self, pos: Pos) -> bool {
        self.level.index(pos).and_then(|i| self.quiet.get(i).copied()).unwrap_or(false)
    }

    /// [`KitchenLayout::distances_avoiding`] by breadth-first search.
    fn breadth_first(&self, from: Pos, blocked: &[Pos]) -> Vec<Option<u16>> {
        let mut dist = vec![None; self.level.cells().len()];
        let Some(i) = self.level.index(from) else { return dist };
        dist[i] = Some(0);
        let mut queue = std::collections::VecDeque::from([from]);
        while let Some(p) = queue.pop_front() {
            let d = self.level.index(p).and_then(|i| dist[i]).unwrap_or(0);
            for q in p.neighbours() {
                if let Some(j) = self.level.index(q) {
                    if dist[j].is_none() && self.is_walkable(q) && !blocked.contains(&q) {
                        dist[j] = Some(d + 1);
                        queue.push_back(q);
                    }
                }
            }
        }
        dist
    }

    /// A shortest action sequence, ignoring other agents, that takes an agent standing on
    /// `from` to `target`: if `target` is walkable, the moves onto it; otherwise the moves to a
    /// walkable neighbour of it followed by the action into it (which interacts). `None` if
    /// there is no way; an empty list if `from == target`.
    pub fn route(&self, from: Pos, target: Pos) -> Option<Vec<Action>> {
        let dist = self.distances(from);
        let d = |p: Pos| self.level.index(p).and_then(|i| dist[i]);
        let (mut at, mut path) = if self.is_walkable(target) {
            (target, Vec::new())
        } else {
            let best =
                target.neighbours().filter(|&q| self.is_walkable(q)).filter_map(|q| d(q).map(|k| (k, q))).min()?;
            (best.1, vec![Action::between(best.1, target)?])
        };
        // Walk back from `at` to `from` along decreasing distances.
        while at != from {
            let k = d(at)?.checked_sub(1)?;
            let prev = at.neighbours().find(|&q| self.is_walkable(q) && d(q) == Some(k))?;
            path.push(Action::between(prev, at)?);
            at = prev;
        }
        path.reverse();
        Some(path)
    }
}

/// The dynamic state of a kitchen over its shared [`KitchenLayout`].
#[derive(Clone)]
pub struct Kitchen {
    layout: Arc<KitchenLayout>,
    t: u16,
    agents: Vec<Cook>,
    /// Objects on cells, sorted by cell.
    objects: Vec<(Pos, Object)>,
    delivered: Vec<Dish>,
    /// The level's recipes delivered, by index: a level lists at most `MAX_RECIPES` (checked
    /// when it is read), so one `u64` holds them.
    delivered_mask: u64,
}

const _: () = assert!(super::level::MAX_RECIPES <= u64::BITS as usize);

impl Kitchen {
    /// The start of an episode of `level` played by `agents` agents.
    pub fn new(level: &Level, agents: usize) -> Result<Self, KitchenError> {
        Ok(Self::from_layout(Arc::new(KitchenLayout::new(level.clone(), agents)?)))
    }

    /// The start of an episode over an existing layout.
    pub fn from_layout(layout: Arc<KitchenLayout>) -> Self {
        let agents = layout.level.starts()[..layout.agents].iter().map(|&pos| Cook { pos, holding: None }).collect();
        let mut objects = layout.level.initial_objects().to_vec();
        objects.sort_by_key(|(p, _)| *p);
        Self { layout, t: 0, agents, objects, delivered: Vec::new(), delivered_mask: 0 }
    }

    /// Back to the start of the episode.
    pub fn reset(&mut self) {
        *self = Self::from_layout(Arc::clone(&self.layout));
    }

    /// The shared layout.
    pub fn layout(&self) -> &KitchenLayout {
        &self.layout
    }

    /// The shared layout, for building more kitchens over it.
    pub fn layout_arc(&self) -> &Arc<KitchenLayout> {
        &self.layout
    }

    /// The level.
    pub fn level(&self) -> &Level {
        &self.layout.level
    }

    /// The rooms.
    pub fn rooms(&self) -> &Rooms {
        &self.layout.rooms
    }

    /// Steps taken so far (0 at the start). After the step that delivers the last dish this is
    /// the episode length `L`.
    pub fn step_count(&self) -> u16 {
        self.t
    }

    /// Number of agents.
    pub fn num_agents(&self) -> usize {
        self.agents.len()
    }

    /// The agents, by index.
    pub fn agents(&self) -> &[Cook] {
        &self.agents
    }

    /// The agent standing on `pos`, if any.
    pub fn agent_at(&self, pos: Pos) -> Option<usize> {
        self.agents.iter().position(|a| a.pos == pos)
    }

    /// The room agent `agent` is in.
    ///
    /// # Panics
    /// If there is no such agent.
    pub fn room_of_agent(&self, agent: usize) -> usize {
        self.rooms().room_of_floor(self.agents[agent].pos).unwrap_or(0)
    }

    /// Every object standing on a cell, in reading order of the cells.
    pub fn objects(&self) -> &[(Pos, Object)] {
        &self.objects
    }

    /// The object on `pos`, if any.
    pub fn object_at(&self, pos: Pos) -> Option<&Object> {
        self.objects.binary_search_by_key(&pos, |(p, _)| *p).ok().map(|i| &self.objects[i].1)
    }

    /// Every object in the kitchen, on cells or in hands, with where it is.
    pub fn all_objects(&self) -> impl Iterator<Item = (Location, &Object)> {
        let held =
            self.agents.iter().enumerate().filter_map(|(i, a)| a.holding.as_ref().map(|o| (Location::Held(i), o)));
        self.objects.iter().map(|(p, o)| (Location::Cell(*p), o)).chain(held)
    }

    /// The recipes still to deliver, as `(index into the level's list, recipe)`.
    pub fn pending(&self) -> impl Iterator<Item = (usize, Recipe)> + '_ {
        self.level().recipes().iter().copied().enumerate().filter(|(i, _)| self.delivered_mask & (1 << i) == 0)
    }

    /// The level's recipes delivered so far, one bit per index of its recipe list.
    pub(crate) fn delivered_mask(&self) -> u64 {
        self.delivered_mask
    }

    /// The dishes delivered so far, in order.
    pub fn delivered(&self) -> &[Dish] {
        &self.delivered
    }

    /// The summed coldness of the dishes delivered so far: `Σ_hot (L − L_i)`.
    pub fn coldness(&self) -> u32 {
        self.delivered.iter().map(|d| d.coldness).sum()
    }

    /// Whether every recipe has been delivered.
    pub fn all_delivered(&self) -> bool {
        self.delivered.len() == self.level().recipes().len()
    }

    /// Whether the episode is over: every recipe delivered, or [`MAX_STEPS`] steps taken.
    pub fn is_done(&self) -> bool {
        self.all_delivered() || self.t >= MAX_STEPS
    }

    /// Advance one step. `actions[i]` is agent `i`'s action; agents without one stay, extra
    /// actions are ignored. Once the episode is over this changes nothing and reports `done`.
    ///
    /// Order within a step: (1) items on stoves advance their cooking (so an item put on a
    /// stove in step `p` is cooked at the end of step `p + cook_time`, stamped `L_i = p +
    /// cook_time`); (2) each agent's action is aimed at a cell: a move onto a walkable cell is
    /// a move, a move into anything else is an interaction (and the agent stays); (3) collisions
    /// among moves are resolved: two agents that would end in the same cell, or swap cells, both
    /// stay (repeated until no conflict remains); (4) moves happen, then interactions run in
    /// agent order, each seeing the effects of the ones before.
    pub fn step(&mut self, actions: &[Action]) -> StepOutcome {
        let mut events = Vec::new();
        if self.is_done() {
            return StepOutcome { events, done: true };
        }
        self.t += 1;
        for (pos, obj) in &mut self.objects {
            if self.layout.kind(*pos) == Some(CellKind::Stove) {
                if let Some(ingredient) = obj.tick(self.t) {
                    events.push(Event::Cooked { at: *pos, ingredient });
                }
            }
        }

        let n = self.agents.len();
        let mut dest = [Pos::default(); MAX_AGENTS];
        let mut interact: [Option<Pos>; MAX_AGENTS] = [None; MAX_AGENTS];
        for (i, agent) in self.agents.iter().enumerate() {
            let action = actions.get(i).copied().unwrap_or(Action::Stay);
            dest[i] = agent.pos;
            if action == Action::Stay {
                continue;
            }
            match action.target(agent.pos) {
                Some(t) if self.layout.is_walkable(t) => dest[i] = t,
                Some(t) if self.layout.level.contains(t) => interact[i] = Some(t),
                _ => {}
            }
        }
        let mut changed = true;
        while changed {
            changed = false;
            for i in 0..n {
                for j in i + 1..n {
                    let (pi, pj) = (self.agents[i].pos, self.agents[j].pos);
                    let kind = if dest[i] == dest[j] {
                        CollisionKind::SameCell
                    } else if dest[i] == pj && dest[j] == pi {
                        CollisionKind::Swap
                    } else {
                        continue;
                    };
                    dest[i] = pi;
                    dest[j] = pj;
                    changed = true;
                    events.push(Event::Collision { agents: [i, j], kind });
                }
            }
        }
        for i in 0..n {
            self.agents[i].pos = dest[i];
        }
        for i in 0..n {
            if let Some(t) = interact[i] {
                self.interact(i, t, &mut events);
            }
        }
        StepOutcome { events, done: self.is_done() }
    }

    fn interact(&mut self, agent: usize, at: Pos, events: &mut Vec<Event>) {
        let Some(kind) = self.layout.kind(at) else { return };
        if !kind.holds_objects() && kind != CellKind::Delivery {
            return; // a closed door is a wall
        }
        let slot = self.objects.binary_search_by_key(&at, |(p, _)| *p);
        let here = slot.ok().map(|i| self.objects[i].1);
        let held = self.agents[agent].holding;
        match (held, here) {
            (None, Some(obj)) => {
                if !obj.is_cooking() {
                    if let Ok(i) = slot {
                        self.objects.remove(i);
                    }
                    self.agents[agent].holding = Some(obj);
                    events.push(Event::Picked { agent, at, object: obj });
                }
            }
            (Some(obj), None) if kind == CellKind::Delivery => {
                let Some(recipe) = obj.dish() else { return };
                let Some((index, _)) = self.pending().find(|&(_, r)| r == recipe) else { return };
                let dish = Dish { recipe, index, agent, step: self.t, coldness: obj.coldness(self.t) };
                self.agents[agent].holding = None;
                self.delivered.push(dish);
                self.delivered_mask |= 1 << index;
                events.push(Event::Delivered { agent, at, dish });
            }
            (Some(obj), None) => {
                let single = obj.as_single().filter(|i| i.state == ItemState::Fresh);
                if kind == CellKind::CuttingBoard {
                    if let Some(item) = single.filter(|i| i.ingredient.process() == Process::Chop) {
                        let ingredient = item.ingredient;
                        self.agents[agent].holding =
                            Some(Object::single(Item { ingredient, state: ItemState::Chopped }));
                        events.push(Event::Chopped { agent, at, ingredient });
                        return;
                    }
                }
                let mut placed = obj;
                let cooks = kind == CellKind::Stove;
                let cookable = single.filter(|i| cooks && i.ingredient.process() == Process::Cook);
                if let Some(item) = cookable {
                    placed = Object::single(Item {
                        ingredient: item.ingredient,
                        state: ItemState::Cooking { left: self.layout.level.cook_time() },
                    });
                }
                if let Err(i) = slot {
                    self.objects.insert(i, (at, placed));
                }
                self.agents[agent].holding = None;
                events.push(Event::Put { agent, at, object: obj });
                if let Some(item) = cookable {
                    events.push(Event::StartedCooking { agent, at, ingredient: item.ingredient });
                }
            }
            (Some(obj), Some(there)) => {
                if let Some(merged) = obj.merged(&there) {
                    if let Ok(i) = slot {
                        self.objects.remove(i);
                    }
                    self.agents[agent].holding = Some(merged);
                    events.push(Event::Merged { agent, at, object: merged });
                }
            }
            (None, None) => {}
        }
    }

    /// Put `object` on `pos` (or clear it with `None`), returning what was there. For setting
    /// up hypothetical states (e.g. a belief's guess about the other room). The cell must hold
    /// objects (counter, cutting board, stove); a cooking object only goes on a stove.
    pub fn set_object(&mut self, pos: Pos, object: Option<Object>) -> Result<Option<Object>, KitchenError> {
        let cell = |msg: &str| KitchenError::Cell { x: pos.x, y: pos.y, msg: msg.to_owned() };
        let kind = self.layout.kind(pos).ok_or_else(|| cell("off the grid"))?;
        if !kind.holds_objects() {
            return Err(cell(&format!("a {kind:?} cannot hold objects")));
        }
        if object.is_some_and(|o| o.is_cooking()) && kind != CellKind::Stove {
            return Err(cell("a cooking object can only stand on a stove"));
        }
        let slot = self.objects.binary_search_by_key(&pos, |(p, _)| *p);
        Ok(match (slot, object) {
            (Ok(i), Some(o)) => Some(std::mem::replace(&mut self.objects[i].1, o)),
            (Ok(i), None) => Some(self.objects.remove(i).1),
            (Err(i), Some(o)) => {
                self.objects.insert(i, (pos, o));
                None
            }
            (Err(_), None) => None,
        })
    }

    /// Set what agent `agent` holds, returning what it held. A cooking object cannot be held.
    pub fn set_holding(&mut self, agent: usize, object: Option<Object>) -> Result<Option<Object>, KitchenError> {
        let count = self.agents.len();
        let a = self.agents.get_mut(agent).ok_or(KitchenError::NoSuchAgent { agent, count })?;
        if object.is_some_and(|o| o.is_cooking()) {
            let p = a.pos;
            return Err(KitchenError::Cell { x: p.x, y: p.y, msg: "a cooking object cannot be held".into() });
        }
        Ok(std::mem::replace(&mut a.holding, object))
    }

    /// Move agent `agent` to `pos` (walkable and free).
    pub fn set_agent_pos(&mut self, agent: usize, pos: Pos) -> Result<(), KitchenError> {
        let count = self.agents.len();
        if agent >= count {
            return Err(KitchenError::NoSuchAgent { agent, count });
        }
        let cell = |msg: String| KitchenError::Cell { x: pos.x, y: pos.y, msg };
        if !self.layout.is_walkable(pos) {
            return Err(cell("not walkable".into()));
        }
        if let Some(other) = self.agent_at(pos).filter(|&o| o != agent) {
            return Err(cell(format!("agent {other} stands there")));
        }
        self.agents[agent].pos = pos;
        Ok(())
    }

    /// The grid as text: agents as their index digit, an empty plate `p`, a fresh ingredient its
    /// level character, any other object `#`, cells as in the level format.
    pub fn render_grid(&self) -> String {
        let lvl = self.level();
        let mut out = String::new();
        for y in 0..lvl.height() {
            for x in 0..lvl.width() {
                let p = Pos::new(x, y);
                let c = if let Some(i) = self.agent_at(p) {
                    char::from_digit(i as u32, 10).unwrap_or('A')
                } else if let Some(o) = self.object_at(p) {
                    if o.is_empty_plate() {
                        'p'
                    } else {
                        o.as_single()
                            .filter(|i| i.state == ItemState::Fresh)
                            .and_then(|i| lvl.char_of(i.ingredient))
                            .unwrap_or('#')
                    }
                } else {
                    lvl.kind(p).map_or(' ', CellKind::char)
                };
                out.push(c);
            }
            out.push('\n');
        }
        out
    }
}

/// Where an object is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Location {
    /// Standing on a cell.
    Cell(Pos),
    /// In an agent's hands.
    Held(usize),
}

impl PartialEq for Kitchen {
    fn eq(&self, other: &Self) -> bool {
        self.t == other.t
            && self.agents == other.agents
            && self.objects == other.objects
            && self.delivered == other.delivered
            && (Arc::ptr_eq(&self.layout, &other.layout) || self.layout == other.layout)
    }
}

impl Eq for Kitchen {}

impl Hash for Kitchen {
    /// Hashes the dynamic state only (the layout is shared by every state of an episode).
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.t.hash(state);
        self.agents.hash(state);
        self.objects.hash(state);
        self.delivered.hash(state);
    }
}

impl fmt::Debug for Kitchen {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Kitchen")
            .field("level", &self.level().name())
            .field("step", &self.t)
            .field("agents", &self.agents)
            .field("objects", &self.objects)
            .field("delivered", &self.delivered)
            .finish_non_exhaustive()
    }
}

impl fmt::Display for Kitchen {
    /// The grid (see [`Kitchen::render_grid`]) followed by the step, agents and objects.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render_grid())?;
        writeln!(f, "step {}/{MAX_STEPS}", self.t)?;
        for (i, a) in self.agents.iter().enumerate() {
            match &a.holding {
                Some(o) => writeln!(f, "agent {i} at {} holding {o}", a.pos)?,
                None => writeln!(f, "agent {i} at {}", a.pos)?,
            }
        }
        for (p, o) in &self.objects {
            writeln!(f, "{p}: {o}")?;
        }
        for d in &self.delivered {
            writeln!(f, "delivered {} at step {} (coldness {})", d.recipe, d.step, d.coldness)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::overcooked::{Ingredient, ItemState};

    /// A one-room kitchen: tomato above the start, a board to the left, a stove to the right.
    fn tiny(agents: usize) -> Kitchen {
        let level = Level::parse("-t--\n/  S\n-p*-\n\nSimpleTomato\n\n1 1\n2 1\n", "tiny").unwrap();
        Kitchen::new(&level, agents).unwrap()
    }

    #[test]
    fn actions_number_parse_and_aim_as_listed() {
        for (i, a) in Action::ALL.into_iter().enumerate() {
            assert_eq!(a.index(), i);
            assert_eq!(a.name().parse::<Action>(), Ok(a));
            if a != Action::Stay {
                let from = Pos::new(5, 5);
                assert_eq!(Action::between(from, a.target(from).unwrap()), Some(a));
            }
        }
        assert!("jump".parse::<Action>().is_err());
    }

    #[test]
    fn moves_onto_floor_move_and_moves_into_anything_else_stay() {
        let mut k = tiny(1);
        k.step(&[Action::Right]);
        assert_eq!(k.agents()[0].pos, Pos::new(2, 1), "floor: moved");
        let out = k.step(&[Action::Down]);
        assert_eq!(k.agents()[0].pos, Pos::new(2, 1), "delivery window: stays");
        assert!(out.events.is_empty(), "empty hands at the window do nothing: {:?}", out.events);
        // Missing actions are stays; a stay changes nothing but the clock.
        let before = k.agents().to_vec();
        k.step(&[]);
        assert_eq!(k.agents(), &before[..]);
        assert_eq!(k.step_count(), 3);
    }

    #[test]
    fn a_fresh_cookable_put_on_the_stove_cooks_and_cannot_be_taken_until_done() {
        let mut k = tiny(1);
        let patty = Object::fresh(Ingredient::Patty);
        k.set_agent_pos(0, Pos::new(2, 1)).unwrap();
        k.set_holding(0, Some(patty)).unwrap();
        let out = k.step(&[Action::Right]);
        let stove = Pos::new(3, 1);
        assert!(out.events.iter().any(|e| matches!(e, Event::StartedCooking { at, .. } if *at == stove)));
        assert!(k.agents()[0].holding.is_none() && k.object_at(stove).unwrap().is_cooking());
        k.step(&[Action::Right]);
        assert!(k.agents()[0].holding.is_none(), "a cooking item stays on the stove");
        for _ in 0..k.level().cook_time() {
            k.step(&[Action::Stay]);
        }
        k.step(&[Action::Right]);
        let held = k.agents()[0].holding.expect("cooked: taken");
        // Put on in step 1: cooked at the end of step 1 + cook_time.
        let done = 1 + k.level().cook_time();
        assert_eq!(held.items()[0].state, ItemState::Cooked { since: done }, "stamped when it finished");
    }

    #[test]
    fn state_edits_are_checked() {
        let mut k = tiny(2);
        assert!(matches!(k.set_holding(2, None), Err(KitchenError::NoSuchAgent { agent: 2, count: 2 })));
        assert!(matches!(k.set_agent_pos(0, Pos::new(2, 1)), Err(KitchenError::Cell { .. })), "agent 1 stands there");
        assert!(matches!(k.set_agent_pos(0, Pos::new(0, 0)), Err(KitchenError::Cell { .. })), "a counter");
        assert!(matches!(k.set_object(Pos::new(1, 1), None), Err(KitchenError::Cell { .. })), "floor");
        let tomato = k.set_object(Pos::new(1, 0), None).unwrap();
        assert!(tomato.is_some() && k.object_at(Pos::new(1, 0)).is_none());
    }
}
