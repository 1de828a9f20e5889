//! The VirtualHome scene graph: nodes with properties and states, typed directed edges.
//!
//! Edges are kept in ordered sets (out- and in-adjacency) so that every query and every printed
//! trace is deterministic.

use std::collections::{BTreeSet, HashMap};
use std::fmt;

use serde::{Deserialize, Serialize};

/// A node id as it appears in VirtualHome graphs and scripts.
pub type NodeId = u32;

/// Id of the human character (VirtualHome `char_index` 0).
pub const HUMAN_ID: NodeId = 1;
/// Id of the assistant character (VirtualHome `char_index` 1).
pub const ASSISTANT_ID: NodeId = 2;

/// Edge relations. The order is alphabetical by VirtualHome name, which is the order traces print.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Relation {
    /// `BETWEEN`: a door between two rooms.
    Between,
    /// `CLOSE`: within reach.
    Close,
    /// `FACING`.
    Facing,
    /// `HOLDS_LH`: character holds the object in its left hand.
    HoldsLh,
    /// `HOLDS_RH`: character holds the object in its right hand.
    HoldsRh,
    /// `INSIDE`.
    Inside,
    /// `ON`.
    On,
}

impl Relation {
    /// Parse a VirtualHome relation name (upper case).
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "BETWEEN" => Self::Between,
            "CLOSE" => Self::Close,
            "FACING" => Self::Facing,
            "HOLDS_LH" => Self::HoldsLh,
            "HOLDS_RH" => Self::HoldsRh,
            "INSIDE" => Self::Inside,
            "ON" => Self::On,
            _ => return None,
        })
    }

    /// The VirtualHome name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Between => "BETWEEN",
            Self::Close => "CLOSE",
            Self::Facing => "FACING",
            Self::HoldsLh => "HOLDS_LH",
            Self::HoldsRh => "HOLDS_RH",
            Self::Inside => "INSIDE",
            Self::On => "ON",
        }
    }
}

impl fmt::Display for Relation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A node of the scene graph.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Node {
    /// Id, unique in the graph.
    pub id: NodeId,
    /// Category; trusted only for `Rooms`, `Characters` and `Doors`.
    pub category: String,
    /// Class name, e.g. `plate`.
    pub class_name: String,
    /// Prefab name (kept for round-trips).
    pub prefab_name: String,
    /// Properties such as `GRABBABLE`, `CAN_OPEN`.
    pub properties: BTreeSet<String>,
    /// States such as `CLOSED`, `OPEN`, `ON`, `OFF`.
    pub states: BTreeSet<String>,
    /// Where it is in the scene (its bounding box and transform), when the file says.
    #[serde(skip)]
    pub placement: Option<super::geometry::Placement>,
}

impl Node {
    /// Whether the node has the property (upper-case name).
    pub fn has(&self, property: &str) -> bool {
        self.properties.contains(property)
    }
    /// Whether the node is in the state (upper-case name).
    pub fn is(&self, state: &str) -> bool {
        self.states.contains(state)
    }
    /// A room.
    pub fn is_room(&self) -> bool {
        self.category == "Rooms"
    }
    /// A character.
    pub fn is_character(&self) -> bool {
        self.category == "Characters"
    }
    /// A door or door jamb.
    pub fn is_door(&self) -> bool {
        self.category == "Doors" || self.class_name == "door" || self.class_name == "doorjamb"
    }
    /// Can be picked up.
    pub fn is_grabbable(&self) -> bool {
        self.has("GRABBABLE")
    }
    /// Can be opened and closed.
    pub fn can_open(&self) -> bool {
        self.has("CAN_OPEN")
    }
    /// In state CLOSED: it hides its contents and must be opened before they are grabbed. As for
    /// the reference executor, an openable node with neither OPEN nor CLOSED (e.g. a coffee maker
    /// whose only state is OFF) is not closed and cannot be opened.
    pub fn is_closed(&self) -> bool {
        self.is("CLOSED")
    }
}

impl fmt::Display for Node {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "<{}> ({})", self.class_name, self.id)
    }
}

/// A scene graph with ordered adjacency.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneGraph {
    nodes: Vec<Node>,
    index: HashMap<NodeId, usize>,
    out: Vec<BTreeSet<(Relation, NodeId)>>,
    inc: Vec<BTreeSet<(Relation, NodeId)>>,
}

impl SceneGraph {
    /// A graph with the given nodes and no edges. Ids must be unique (checked by the loader).
    pub fn new(nodes: Vec<Node>) -> Self {
        let index = nodes.iter().enumerate().map(|(i, n)| (n.id, i)).collect();
        let n = nodes.len();
        Self { nodes, index, out: vec![BTreeSet::new(); n], inc: vec![BTreeSet::new(); n] }
    }

    /// All nodes in file order.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The node with this id.
    pub fn node(&self, id: NodeId) -> Option<&Node> {
        self.index.get(&id).map(|&i| &self.nodes[i])
    }

    /// Mutable node.
    pub fn node_mut(&mut self, id: NodeId) -> Option<&mut Node> {
        self.index.get(&id).map(|&i| &mut self.nodes[i])
    }

    /// Whether the id exists.
    pub fn contains(&self, id: NodeId) -> bool {
        self.index.contains_key(&id)
    }

    /// Add a node (replacing nothing; the caller guarantees a fresh id).
    pub fn push_node(&mut self, node: Node) {
        self.index.insert(node.id, self.nodes.len());
        self.nodes.push(node);
        self.out.push(BTreeSet::new());
        self.inc.push(BTreeSet::new());
    }

    fn idx(&self, id: NodeId) -> usize {
        self.index[&id]
    }

    /// Add the edge `from -rel-> to` (no-op for self-loops and unknown ids).
    pub fn add_edge(&mut self, from: NodeId, rel: Relation, to: NodeId) {
        if from == to || !self.contains(from) || !self.contains(to) {
            return;
        }
        let (f, t) = (self.idx(from), self.idx(to));
        self.out[f].insert((rel, to));
        self.inc[t].insert((rel, from));
    }

    /// Add `from -rel-> to` and `to -rel-> from`.
    pub fn add_edge_both(&mut self, a: NodeId, rel: Relation, b: NodeId) {
        self.add_edge(a, rel, b);
        self.add_edge(b, rel, a);
    }

    /// Remove the edge `from -rel-> to` if present.
    pub fn remove_edge(&mut self, from: NodeId, rel: Relation, to: NodeId) {
        if let (Some(&f), Some(&t)) = (self.index.get(&from), self.index.get(&to)) {
            self.out[f].remove(&(rel, to));
            self.inc[t].remove(&(rel, from));
        }
    }

    /// Remove every out-edge of `from` with a relation in `rels`; with `reverse`, also the edges
    /// `to -rel-> from` back from each removed target (VirtualHome's `delete_reverse`).
    pub fn remove_out_edges(&mut self, from: NodeId, rels: &[Relation], reverse: bool) {
        let targets: Vec<(Relation, NodeId)> = self.out_edges(from).filter(|(r, _)| rels.contains(r)).collect();
        for (r, to) in targets {
            self.remove_edge(from, r, to);
            if reverse {
                self.remove_edge(to, r, from);
            }
        }
    }

    /// Whether `from -rel-> to` exists.
    pub fn has_edge(&self, from: NodeId, rel: Relation, to: NodeId) -> bool {
        self.index.get(&from).is_some_and(|&f| self.out[f].contains(&(rel, to)))
    }

    /// Out-edges of a node, ordered by (relation, target id).
    pub fn out_edges(&self, from: NodeId) -> impl Iterator<Item = (Relation, NodeId)> + '_ {
        self.index.get(&from).into_iter().flat_map(move |&f| self.out[f].iter().copied())
    }

    /// In-edges of a node as (relation, source id).
    pub fn in_edges(&self, to: NodeId) -> impl Iterator<Item = (Relation, NodeId)> + '_ {
        self.index.get(&to).into_iter().flat_map(move |&t| self.inc[t].iter().copied())
    }

    /// Targets of `from`'s edges with relation `rel`, in id order.
    pub fn targets(&self, from: NodeId, rel: Relation) -> impl Iterator<Item = NodeId> + '_ {
        self.out_edges(from).filter(move |(r, _)| *r == rel).map(|(_, t)| t)
    }

    /// Sources of edges `x -rel-> to`, in id order.
    pub fn sources(&self, to: NodeId, rel: Relation) -> impl Iterator<Item = NodeId> + '_ {
        self.in_edges(to).filter(move |(r, _)| *r == rel).map(|(_, s)| s)
    }

    /// Every edge as (from, relation, to), ordered by source node order then (relation, to).
    pub fn edges(&self) -> impl Iterator<Item = (NodeId, Relation, NodeId)> + '_ {
        self.nodes.iter().enumerate().flat_map(move |(i, n)| self.out[i].iter().map(move |&(r, t)| (n.id, r, t)))
    }

    /// The room a node is in: itself for a room, else the first room up its INSIDE chain
    /// (a direct INSIDE-room edge wins when there are several parents, as in VirtualHome).
    pub fn room_of(&self, id: NodeId) -> Option<NodeId> {
        let node = self.node(id)?;
        if node.is_room() {
            return Some(id);
        }
        let parents: Vec<NodeId> = self.targets(id, Relation::Inside).collect();
        if parents.len() > 1 {
            return parents.into_iter().find(|p| self.node(*p).is_some_and(Node::is_room));
        }
        let mut current = parents.first().copied();
        let mut guard = 0;
        while let Some(p) = current {
            if self.node(p).is_some_and(Node::is_room) {
                return Some(p);
            }
            current = self.targets(p, Relation::Inside).next();
            guard += 1;
            if guard > 64 {
                return None;
            }
        }
        None
    }

    /// The objects a character holds, right hand first.
    pub fn held_by(&self, character: NodeId) -> Vec<NodeId> {
        let mut held: Vec<NodeId> = self.targets(character, Relation::HoldsRh).collect();
        held.extend(self.targets(character, Relation::HoldsLh));
        held
    }

    /// The character holding `obj`, if any.
    pub fn holder_of(&self, obj: NodeId) -> Option<NodeId> {
        self.in_edges(obj).find(|(r, _)| matches!(r, Relation::HoldsLh | Relation::HoldsRh)).map(|(_, c)| c)
    }
}
