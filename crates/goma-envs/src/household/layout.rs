//! What agents know of the world: the floor plan (rooms and furniture, known to everyone), the
//! *places* an object can be at, where each tracked object is, and what an agent observes.
//!
//! An object's location is a sub-state with values `0..places` (a surface, a container or a room
//! floor) plus one value per character ("in that character's hands").

use std::collections::HashMap;

use serde::Serialize;

use super::executor::is_inside_closed;
use super::graph::{Node, NodeId, Relation, SceneGraph, ASSISTANT_ID, HUMAN_ID};

/// The two seats of a household episode.
pub const CHARACTERS: [NodeId; 2] = [HUMAN_ID, ASSISTANT_ID];

/// What kind of place.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum PlaceKind {
    /// A room's floor.
    Room,
    /// A surface (things stand ON it).
    Surface,
    /// A container that opens and closes (hides its contents when closed).
    Openable,
    /// A container that is always open (e.g. a bookshelf).
    Container,
}

/// A place an object can be at.
#[derive(Debug, Clone, Serialize)]
pub struct Place {
    /// Node id of the furniture or room.
    pub id: NodeId,
    /// Class name.
    pub class: String,
    /// The room it is in.
    pub room: NodeId,
    /// Its kind.
    pub kind: PlaceKind,
}

/// The static structure of an apartment plus the objects goma tracks in beliefs.
#[derive(Debug, Clone)]
pub struct Layout {
    /// Every place, rooms first.
    pub places: Vec<Place>,
    place_index: HashMap<NodeId, usize>,
    /// Tracked objects (grabbable, of a goal-relevant class), in id order.
    pub objects: Vec<NodeId>,
    /// Class of each tracked object.
    pub object_class: Vec<String>,
    object_index: HashMap<NodeId, usize>,
}

impl Layout {
    /// Build the layout of `graph`, tracking grabbable objects whose class is in `classes`.
    pub fn new(graph: &SceneGraph, classes: &[String]) -> Self {
        let mut places = Vec::new();
        for n in graph.nodes().iter().filter(|n| n.is_room()) {
            places.push(Place { id: n.id, class: n.class_name.clone(), room: n.id, kind: PlaceKind::Room });
        }
        for n in graph.nodes() {
            if n.is_room() || n.is_character() || n.is_door() || n.is_grabbable() {
                continue;
            }
            let kind = if n.has("CONTAINERS") && n.can_open() {
                PlaceKind::Openable
            } else if n.has("CONTAINERS") {
                PlaceKind::Container
            } else if n.has("SURFACES") {
                PlaceKind::Surface
            } else {
                continue;
            };
            if let Some(room) = graph.room_of(n.id) {
                places.push(Place { id: n.id, class: n.class_name.clone(), room, kind });
            }
        }
        let place_index = places.iter().enumerate().map(|(i, p)| (p.id, i)).collect();
        let mut objects: Vec<NodeId> = graph
            .nodes()
            .iter()
            .filter(|n| n.is_grabbable() && classes.contains(&n.class_name))
            .map(|n| n.id)
            .collect();
        objects.sort_unstable();
        let object_class =
            objects.iter().map(|&o| graph.node(o).map(|n| n.class_name.clone()).unwrap_or_default()).collect();
        let object_index = objects.iter().enumerate().map(|(i, &o)| (o, i)).collect();
        Self { places, place_index, objects, object_class, object_index }
    }

    /// Number of location values of an object factor: places plus one per character.
    pub fn domain(&self) -> usize {
        self.places.len() + CHARACTERS.len()
    }

    /// Index of a place node.
    pub fn place_of_node(&self, id: NodeId) -> Option<usize> {
        self.place_index.get(&id).copied()
    }

    /// Factor index of a tracked object.
    pub fn object_of_node(&self, id: NodeId) -> Option<usize> {
        self.object_index.get(&id).copied()
    }

    /// Location value meaning "held by seat `seat`" (0 human, 1 assistant).
    pub fn held_value(&self, seat: usize) -> usize {
        self.places.len() + seat
    }

    /// The seat holding an object, if the value is a hands value.
    pub fn holder_seat(&self, value: usize) -> Option<usize> {
        value.checked_sub(self.places.len())
    }

    /// The location value of `obj` in `graph`.
    pub fn locate(&self, graph: &SceneGraph, obj: NodeId) -> Option<usize> {
        self.locate_depth(graph, obj, 0)
    }

    fn locate_depth(&self, graph: &SceneGraph, obj: NodeId, depth: usize) -> Option<usize> {
        if depth > 8 {
            return None;
        }
        if let Some(h) = graph.holder_of(obj) {
            return CHARACTERS.iter().position(|&c| c == h).map(|s| self.held_value(s));
        }
        let not_room = |p: &NodeId| !graph.node(*p).is_some_and(Node::is_room);
        if let Some(c) = graph.targets(obj, Relation::Inside).find(not_room) {
            return match self.place_of_node(c) {
                Some(p) => Some(p),
                None => self.locate_depth(graph, c, depth + 1),
            };
        }
        if let Some(s) = graph.targets(obj, Relation::On).next() {
            return match self.place_of_node(s) {
                Some(p) => Some(p),
                None => self.locate_depth(graph, s, depth + 1),
            };
        }
        graph.room_of(obj).and_then(|r| self.place_of_node(r))
    }

    /// The node an agent walks to in order to be close to an object at `place`: the container
    /// for openable ones, the surface for surfaces, the object itself otherwise.
    pub fn approach(&self, place: usize, obj: NodeId) -> NodeId {
        match self.places[place].kind {
            PlaceKind::Openable | PlaceKind::Surface => self.places[place].id,
            PlaceKind::Room | PlaceKind::Container => obj,
        }
    }
}

impl Layout {
    /// Whether one standing in `room` sees the contents of place `v`: it is in that room and
    /// not a closed container.
    pub fn place_in_view(&self, graph: &SceneGraph, v: usize, room: NodeId) -> bool {
        let p = &self.places[v];
        p.room == room && !(p.kind == PlaceKind::Openable && graph.node(p.id).is_some_and(Node::is_closed))
    }
}

/// Move `obj` (held by nobody) to location value `value` of `layout` (a place, not a hand):
/// inside a room, on a surface, or inside a container, in that place's room.
pub fn relocate(graph: &mut SceneGraph, layout: &Layout, obj: NodeId, value: usize) {
    let Some(place) = layout.places.get(value) else { return };
    graph.remove_out_edges(obj, &[Relation::On, Relation::Inside, Relation::Close], true);
    graph.add_edge(obj, Relation::Inside, place.room);
    match place.kind {
        PlaceKind::Room => return,
        PlaceKind::Surface => graph.add_edge(obj, Relation::On, place.id),
        PlaceKind::Openable | PlaceKind::Container => graph.add_edge(obj, Relation::Inside, place.id),
    }
    graph.add_edge_both(obj, Relation::Close, place.id);
}

/// One agent's observation at a step.
#[derive(Debug, Clone, Default)]
pub struct Observation {
    /// The room the agent is in.
    pub room: NodeId,
    /// Tracked objects seen, with their location value.
    pub seen: Vec<(usize, usize)>,
    /// Places whose contents the agent sees (in its room, not closed).
    pub open_places: Vec<usize>,
    /// Seats of the other characters in the same room.
    pub co_located: Vec<usize>,
}

/// What `seat` observes: small objects in its room outside closed containers, plus what it holds.
pub fn observe(layout: &Layout, graph: &SceneGraph, seat: usize) -> Observation {
    let located = layout.objects.iter().enumerate().filter_map(|(i, &o)| layout.locate(graph, o).map(|v| (i, v)));
    let in_view = |room, i: usize, _| {
        let o = layout.objects[i];
        graph.room_of(o) == Some(room) && !hidden(graph, o)
    };
    observation(layout, graph, seat, located, in_view)
}

/// The one observation model: what `seat` sees when each tracked object `i` is at location
/// `v` for the `(i, v)` in `located` — what it holds, what another character in its room holds,
/// the objects `in_view(room, i, v)` shows it in its room — and the places whose contents it
/// sees. [`observe`] applies it to the graph; GOMA to the states it imagines
/// ([`super::goma::HouseholdView::human_observation`]).
pub fn observation(
    layout: &Layout,
    graph: &SceneGraph,
    seat: usize,
    located: impl IntoIterator<Item = (usize, usize)>,
    in_view: impl Fn(NodeId, usize, usize) -> bool,
) -> Observation {
    let room = graph.room_of(CHARACTERS[seat]).unwrap_or(0);
    let seen = located
        .into_iter()
        .filter(|&(i, v)| match layout.holder_seat(v) {
            Some(s) => s == seat || graph.room_of(CHARACTERS[s]) == Some(room),
            None => in_view(room, i, v),
        })
        .collect();
    let open_places = (0..layout.places.len()).filter(|&v| layout.place_in_view(graph, v, room)).collect();
    let co_located =
        (0..CHARACTERS.len()).filter(|&s| s != seat && graph.room_of(CHARACTERS[s]) == Some(room)).collect();
    Observation { room, seen, open_places, co_located }
}

/// Every grabbable object `seat` sees now, tracked or not (its room, outside closed
/// containers), plus what it holds.
pub fn visible_objects(graph: &SceneGraph, seat: usize) -> Vec<NodeId> {
    let me = CHARACTERS[seat];
    let room = graph.room_of(me);
    graph
        .nodes()
        .iter()
        .filter(|n| n.is_grabbable())
        .filter(|n| graph.holder_of(n.id) == Some(me) || (graph.room_of(n.id) == room && !hidden(graph, n.id)))
        .map(|n| n.id)
        .collect()
}

/// Hidden from view: inside a closed container, directly or through what it stands on or in.
pub fn hidden(graph: &SceneGraph, obj: NodeId) -> bool {
    let mut current = obj;
    for _ in 0..8 {
        if is_inside_closed(graph, current) {
            return true;
        }
        let parent = graph
            .targets(current, Relation::Inside)
            .find(|p| !graph.node(*p).is_some_and(Node::is_room))
            .or_else(|| graph.targets(current, Relation::On).next());
        match parent {
            Some(p)
                if graph.node(p).is_some_and(Node::is_grabbable)
                    || graph.node(p).is_some_and(|n| n.has("CONTAINERS")) =>
            {
                current = p;
            }
            _ => return false,
        }
    }
    false
}
