//! The floor plan of an episode and the trace of both agents over it: what the paper's Fig. 5
//! draws, as data in plan metres ([`PlanProjection::plan_rect`]), for any picture backend.
//!
//! - [`FloorPlan::of`]: rooms, doors, furniture and containers from their bounding boxes, each
//!   with the side it faces (its transform's forward), and the objects that can be picked up;
//! - [`Trace`]: where each agent stands after every step (the centre of what it last walked to;
//!   at the start, its room's centre), what it opened, grabbed and put where, and the messages
//!   said, step by step. It reads only the world and the step log, the same for every method.

use nalgebra::{Point2, Vector2};

use super::env::World;
use super::executor::{ScriptLine, Verb};
use super::geometry::{PlanProjection, Rect};
use super::graph::{Node, NodeId, Relation, SceneGraph, ASSISTANT_ID, HUMAN_ID};
use super::message::Message;
use crate::experiment::step_log::SentMessage;
use crate::household::error::HouseholdError;

/// What a drawn thing is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlanKind {
    /// A room.
    Room,
    /// A door or door jamb.
    Door,
    /// Furniture or an appliance; `container` when it can be opened.
    Furniture {
        /// It can be opened (a cabinet, the fridge).
        container: bool,
    },
    /// Something that can be picked up.
    Object,
}

/// One thing on the plan.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanItem {
    /// Its node.
    pub id: NodeId,
    /// Its class name.
    pub class: String,
    /// What it is.
    pub kind: PlanKind,
    /// Its footprint, in plan metres.
    pub rect: Rect,
    /// The side it faces (unit length, plan axes), from its transform.
    pub facing: Option<Vector2<f64>>,
}

/// An episode's apartment seen from above.
#[derive(Debug, Clone, PartialEq)]
pub struct FloorPlan {
    /// Rooms first, then doors, furniture (largest first) and objects.
    pub items: Vec<PlanItem>,
    /// The rectangle around every room.
    pub extent: Rect,
    /// Each door drawn, with the two rooms it is `BETWEEN`.
    pub doors: Vec<(NodeId, [NodeId; 2])>,
}

/// Furniture and objects smaller than this (square metres) are drawn as points, not boxes.
const TINY_M2: f64 = 0.0025;

impl FloorPlan {
    /// The plan of `graph`; an error naming `episode` when no room has a bounding box.
    pub fn of(graph: &SceneGraph, episode: &str) -> Result<FloorPlan, HouseholdError> {
        let mut items: Vec<PlanItem> = graph.nodes().iter().filter_map(item).collect();
        let rooms = graph.nodes().iter().filter(|n| n.is_room()).count();
        let extent =
            Rect::around(items.iter().filter(|i| i.kind == PlanKind::Room).flat_map(|i| [i.rect.min, i.rect.max]))
                .ok_or_else(|| HouseholdError::NoGeometry {
                    episode: episode.to_string(),
                    what: format!("none of its {rooms} room(s) has a bounding_box"),
                })?;
        items.sort_by(|a, b| {
            rank(a.kind).cmp(&rank(b.kind)).then(b.rect.area().total_cmp(&a.rect.area())).then(a.id.cmp(&b.id))
        });
        let doors = doors(graph, &items);
        Ok(FloorPlan { items, extent, doors })
    }

    /// The door centres on the way from room `from` to room `to`, in order (fewest doors; none
    /// when they are the same room or no doors join them).
    pub fn route(&self, from: NodeId, to: NodeId) -> Vec<Point2<f64>> {
        let mut came: std::collections::BTreeMap<NodeId, (NodeId, NodeId)> = std::collections::BTreeMap::new();
        let mut frontier = std::collections::VecDeque::from([from]);
        while let Some(room) = frontier.pop_front() {
            if room == to {
                break;
            }
            for &(door, [a, b]) in &self.doors {
                let next = if a == room {
                    b
                } else if b == room {
                    a
                } else {
                    continue;
                };
                if next != from && !came.contains_key(&next) {
                    came.insert(next, (room, door));
                    frontier.push_back(next);
                }
            }
        }
        let mut way = Vec::new();
        let mut at = to;
        while let Some(&(prev, door)) = came.get(&at) {
            way.extend(self.item(door).map(|d| d.rect.center()));
            at = prev;
        }
        way.reverse();
        way
    }

    /// The item of node `id`.
    pub fn item(&self, id: NodeId) -> Option<&PlanItem> {
        self.items.iter().find(|i| i.id == id)
    }

    /// The rooms.
    pub fn rooms(&self) -> impl Iterator<Item = &PlanItem> {
        self.items.iter().filter(|i| i.kind == PlanKind::Room)
    }
}

/// How far outside a room's box a door may stand and still join it (metres).
const DOOR_REACH_M: f64 = 0.3;

/// The drawn doors joining two rooms, one per pair of rooms, by id: the rooms a door is
/// `BETWEEN`, or, for a door (jamb) the graph joins to nothing, the two rooms whose boxes it
/// stands on.
fn doors(graph: &SceneGraph, items: &[PlanItem]) -> Vec<(NodeId, [NodeId; 2])> {
    let mut out: Vec<(NodeId, [NodeId; 2])> = Vec::new();
    let rooms: Vec<&PlanItem> = items.iter().filter(|i| i.kind == PlanKind::Room).collect();
    for door in items.iter().filter(|i| i.kind == PlanKind::Door) {
        let mut joined: Vec<NodeId> =
            graph.targets(door.id, Relation::Between).filter(|r| graph.node(*r).is_some_and(Node::is_room)).collect();
        if joined.len() != 2 {
            let c = door.rect.center();
            let grow = Vector2::new(DOOR_REACH_M, DOOR_REACH_M);
            joined = rooms
                .iter()
                .filter(|r| (r.rect.min - grow).x <= c.x && c.x <= (r.rect.max + grow).x)
                .filter(|r| (r.rect.min - grow).y <= c.y && c.y <= (r.rect.max + grow).y)
                .map(|r| r.id)
                .collect();
        }
        if let [a, b] = joined[..] {
            let pair = [a.min(b), a.max(b)];
            if !out.iter().any(|(_, p)| *p == pair) {
                out.push((door.id, pair));
            }
        }
    }
    out.sort_unstable_by_key(|&(d, p)| (p, d));
    out
}

fn rank(kind: PlanKind) -> u8 {
    match kind {
        PlanKind::Room => 0,
        PlanKind::Door => 1,
        PlanKind::Furniture { .. } => 2,
        PlanKind::Object => 3,
    }
}

fn item(node: &Node) -> Option<PlanItem> {
    let placement = node.placement?;
    let kind = if node.is_room() {
        PlanKind::Room
    } else if node.is_door() {
        PlanKind::Door
    } else if node.is_grabbable() {
        PlanKind::Object
    } else if node.is_character() {
        return None;
    } else {
        PlanKind::Furniture { container: node.can_open() }
    };
    let rect = PlanProjection::plan_rect(&placement.bounds);
    if matches!(kind, PlanKind::Furniture { .. }) && rect.area() < TINY_M2 {
        return None;
    }
    let facing = placement.transform.and_then(|t| {
        let f = t.forward();
        Vector2::new(f.x, -f.z).try_normalize(1e-9)
    });
    Some(PlanItem { id: node.id, class: node.class_name.clone(), kind, rect, facing })
}

/// What an agent did at a step that the plan shows.
#[derive(Debug, Clone, PartialEq)]
pub enum Deed {
    /// Opened a container.
    Opened(NodeId),
    /// Picked an object up.
    Grabbed(NodeId),
    /// Put an object on or into a place.
    Put {
        /// The object.
        object: NodeId,
        /// Where it went.
        place: NodeId,
        /// INSIDE (`true`) or ON.
        inside: bool,
    },
}

/// A message said at a step.
#[derive(Debug, Clone, PartialEq)]
pub struct Said {
    /// 0 the human, 1 the assistant.
    pub seat: usize,
    /// Its template English (`plate(459) is inside fridge(306)`).
    pub text: String,
}

/// One step as the plan shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct TracedStep {
    /// The step's number, from 1.
    pub t: u32,
    /// Where each agent stands after it, in plan metres.
    pub at: [Point2<f64>; 2],
    /// The room each agent is in after it.
    pub rooms: [Option<NodeId>; 2],
    /// What each agent did (successful actions only).
    pub deeds: [Option<Deed>; 2],
    /// The messages said.
    pub said: Vec<Said>,
}

/// Both agents' way through an episode.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// Where each agent starts, in plan metres.
    pub start: [Point2<f64>; 2],
    /// The room each agent starts in.
    pub start_rooms: [Option<NodeId>; 2],
    /// Every step, in order.
    pub steps: Vec<TracedStep>,
}

/// The character node of each seat (0 the human, 1 the assistant).
pub(crate) const SEAT_IDS: [NodeId; 2] = [HUMAN_ID, ASSISTANT_ID];

/// How far apart the two agents start when they share a room (metres).
const START_APART_M: f64 = 0.6;

impl Trace {
    /// The agents at the start of `world`'s episode, each at its room's centre (set apart when
    /// they share one). An agent whose room has no box starts at the plan's centre.
    pub fn start(plan: &FloorPlan, world: &World) -> Trace {
        let rooms = SEAT_IDS.map(|c| world.graph.room_of(c));
        let at = rooms.map(|r| r.and_then(|r| plan.item(r)).map_or(plan.extent.center(), |i| i.rect.center()));
        let shift = Vector2::new(START_APART_M / 2.0, 0.0);
        let start = if (at[0] - at[1]).norm() < START_APART_M { [at[0] - shift, at[1] + shift] } else { at };
        Trace { start, start_rooms: rooms, steps: Vec::new() }
    }

    /// Add the step just taken in `world`, with the messages said in it (a
    /// [`HouseholdStepLog`](super::runner::HouseholdStepLog)'s `messages`).
    pub fn record(&mut self, plan: &FloorPlan, world: &World, messages: &[SentMessage]) {
        let before = self.steps.last().map_or(self.start, |s| s.at);
        let mut at = before;
        let mut deeds = [None, None];
        for seat in 0..2 {
            let (line, ok) = &world.last[seat];
            let Some(line) = line.as_ref().filter(|_| *ok) else { continue };
            if line.verb == Verb::Walk {
                if let Some(p) = plan.item(line.args[0].id).map(|i| i.rect.center()) {
                    at[seat] = p;
                }
            }
            deeds[seat] = deed(line);
        }
        let said = messages
            .iter()
            .map(|m| Said { seat: usize::from(m.from != "human"), text: english(world, &m.message) })
            .collect();
        let rooms = SEAT_IDS.map(|c| world.graph.room_of(c));
        self.steps.push(TracedStep { t: world.t, at, rooms, deeds, said });
    }

    /// Each agent's way: its start, then every place it walked to, through the doors between
    /// rooms when it changed room.
    pub fn path(&self, plan: &FloorPlan, seat: usize) -> Vec<Point2<f64>> {
        let mut way = vec![self.start[seat]];
        let mut room = self.start_rooms[seat];
        for s in &self.steps {
            if let (Some(from), Some(to)) = (room, s.rooms[seat]) {
                way.extend(plan.route(from, to));
            }
            room = s.rooms[seat];
            if way.last() != Some(&s.at[seat]) {
                way.push(s.at[seat]);
            }
        }
        way
    }
}

/// Metres a character of [`text_picture`] stands for, across and down (characters are about
/// twice as tall as wide).
const TEXT_CELL_M: (f64, f64) = (0.5, 1.0);
/// The widest text picture, in characters.
const TEXT_MAX_COLUMNS: usize = 100;

/// The plan as text (PettingZoo's `ansi` mode): the rooms' outlines and names, the human `H`
/// and the assistant `A` where they stand (`*` both), then a line per agent: its room, what it
/// holds and its last action.
pub fn text_picture(plan: &FloorPlan, trace: &Trace, world: &World) -> String {
    let size = plan.extent.size();
    let cell = TEXT_CELL_M.0.max(size.x / TEXT_MAX_COLUMNS as f64);
    let (cols, rows) =
        ((size.x / cell).ceil() as usize + 1, (size.y / (cell * TEXT_CELL_M.1 / TEXT_CELL_M.0)).ceil() as usize + 1);
    let at = |p: &Point2<f64>| {
        let d = p - plan.extent.min;
        let x = ((d.x / size.x.max(1e-9)) * (cols - 1) as f64).round() as usize;
        let y = ((d.y / size.y.max(1e-9)) * (rows - 1) as f64).round() as usize;
        (x.min(cols - 1), y.min(rows - 1))
    };
    let mut grid = vec![vec![' '; cols]; rows];
    let corners = |room: &PlanItem| (at(&room.rect.min), at(&room.rect.max));
    for ((x0, y0), (x1, y1)) in plan.rooms().map(corners) {
        for x in x0..=x1 {
            grid[y0][x] = '-';
            grid[y1][x] = '-';
        }
        for row in &mut grid[y0..=y1] {
            row[x0] = '|';
            row[x1] = '|';
        }
        for (x, y) in [(x0, y0), (x1, y0), (x0, y1), (x1, y1)] {
            grid[y][x] = '+';
        }
    }
    for room in plan.rooms() {
        let ((x0, y0), (x1, y1)) = corners(room);
        for (k, c) in room.class.chars().take(x1.saturating_sub(x0 + 1)).enumerate() {
            if y0 + 1 < y1 {
                grid[y0 + 1][x0 + 1 + k] = c;
            }
        }
    }
    let now = trace.steps.last().map_or(trace.start, |s| s.at);
    let (h, a) = (at(&now[0]), at(&now[1]));
    grid[h.1][h.0] = 'H';
    grid[a.1][a.0] = if a == h { '*' } else { 'A' };
    let mut out: Vec<String> =
        grid.into_iter().map(|r| r.into_iter().collect::<String>().trim_end().to_string()).collect();
    for (seat, (name, id)) in [("human", HUMAN_ID), ("assistant", ASSISTANT_ID)].into_iter().enumerate() {
        let room = world.graph.room_of(id).and_then(|r| world.graph.node(r)).map_or("?", |n| n.class_name.as_str());
        let held: Vec<String> =
            world.graph.held_by(id).iter().filter_map(|&o| world.graph.node(o)).map(ToString::to_string).collect();
        let last = world.last[seat]
            .0
            .as_ref()
            .map_or_else(|| "-".to_string(), |l| format!("{l}{}", if world.last[seat].1 { "" } else { " (failed)" }));
        let held = if held.is_empty() { "nothing".to_string() } else { held.join(", ") };
        out.push(format!("{name}: in {room}, holding {held}; last: {last}"));
    }
    out.push(format!("step {}/{}", world.t, super::runner::MAX_STEPS));
    out.join("\n")
}

fn deed(line: &ScriptLine) -> Option<Deed> {
    let id = |k: usize| line.args.get(k).map(|a| a.id);
    match line.verb {
        Verb::Open => id(0).map(Deed::Opened),
        Verb::Grab => id(0).map(Deed::Grabbed),
        Verb::PutBack | Verb::PutIn => {
            Some(Deed::Put { object: id(0)?, place: id(1)?, inside: line.verb == Verb::PutIn })
        }
        _ => None,
    }
}

/// A message's template English; its symbolic form when it does not parse in this world.
fn english(world: &World, symbolic: &str) -> String {
    let class_of = |id| world.graph.node(id).map(|n| n.class_name.clone());
    Message::parse(symbolic, class_of)
        .map_or_else(|_| symbolic.to_string(), |m| m.text(|id| class_of(id).unwrap_or_default()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::household::builtin_episodes;

    #[test]
    fn every_room_of_the_built_in_apartments_is_drawn_and_none_overlaps() {
        for ep in builtin_episodes().unwrap().iter().step_by(5) {
            let plan = FloorPlan::of(&ep.graph, &ep.name).unwrap();
            let rooms: Vec<&PlanItem> = plan.rooms().collect();
            assert_eq!(rooms.len(), ep.graph.nodes().iter().filter(|n| n.is_room()).count(), "{}", ep.name);
            assert!(rooms.len() >= 4, "{}", ep.name);
            for (i, a) in rooms.iter().enumerate() {
                for b in &rooms[i + 1..] {
                    let overlap = Rect { min: a.rect.min.sup(&b.rect.min), max: a.rect.max.inf(&b.rect.max) };
                    assert!(overlap.area() < 0.05, "{}: {} and {} overlap", ep.name, a.class, b.class);
                }
            }
            // Furniture stands inside the plan.
            for f in plan.items.iter().filter(|i| matches!(i.kind, PlanKind::Furniture { .. })) {
                let c = f.rect.center();
                assert!(plan.extent.min.x <= c.x && c.x <= plan.extent.max.x, "{} outside", f.class);
            }
        }
    }

    #[test]
    fn a_graph_without_boxes_is_an_error_naming_the_episode() {
        let mut ep = builtin_episodes().unwrap().remove(0);
        let ids: Vec<NodeId> = ep.graph.nodes().iter().map(|n| n.id).collect();
        for id in ids {
            ep.graph.node_mut(id).unwrap().placement = None;
        }
        let e = FloorPlan::of(&ep.graph, &ep.name).unwrap_err().to_string();
        assert!(e.contains(&ep.name) && e.contains("bounding_box"), "{e}");
    }
}
