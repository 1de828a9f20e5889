//! Goal predicates of the household: `{on|inside}_{class}_{target}: count`.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::household::graph::{NodeId, Relation, SceneGraph};

/// The relation a predicate asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum PlaceRelation {
    /// `on_…`: objects ON a surface.
    On,
    /// `inside_…`: objects INSIDE a container.
    Inside,
}

impl PlaceRelation {
    /// The graph relation.
    pub fn relation(self) -> Relation {
        match self {
            Self::On => Relation::On,
            Self::Inside => Relation::Inside,
        }
    }
    /// Parse `on` or `inside`.
    pub fn parse(word: &str) -> Option<Self> {
        match word {
            "on" => Some(Self::On),
            "inside" => Some(Self::Inside),
            _ => None,
        }
    }

    /// `on` or `inside`.
    pub fn word(self) -> &'static str {
        match self {
            Self::On => "on",
            Self::Inside => "inside",
        }
    }
}

/// A goal predicate with its count: `count` objects of `class` stand in `relation` to `target`.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct Predicate {
    /// ON or INSIDE.
    pub relation: PlaceRelation,
    /// Class of the objects, e.g. `plate`.
    pub class: String,
    /// Id of the surface or container.
    pub target: NodeId,
    /// How many objects are needed.
    pub count: u32,
}

impl Predicate {
    /// Parse a WAH key such as `on_plate_231` with its count.
    pub fn parse(key: &str, count: u32) -> Result<Self, String> {
        let (rel, rest) =
            key.split_once('_').ok_or_else(|| format!("`{key}` is not of the form on|inside_<class>_<id>"))?;
        let relation = PlaceRelation::parse(rel)
            .ok_or_else(|| format!("`{key}`: relation `{rel}` is neither `on` nor `inside`"))?;
        let (class, id) = rest.rsplit_once('_').ok_or_else(|| format!("`{key}` has no target id"))?;
        if class.is_empty() {
            return Err(format!("`{key}` has an empty class"));
        }
        let target = id.parse().map_err(|_| format!("`{key}`: target `{id}` is not a node id"))?;
        Ok(Self { relation, class: class.to_string(), target, count })
    }

    /// The WAH key, e.g. `on_plate_231`.
    pub fn key(&self) -> String {
        format!("{}_{}_{}", self.relation.word(), self.class, self.target)
    }

    /// Whether `obj` (of this class) already satisfies the relation to the target.
    pub fn holds_for(&self, graph: &SceneGraph, obj: NodeId) -> bool {
        graph.has_edge(obj, self.relation.relation(), self.target)
    }

    /// How many objects currently satisfy the relation (capped at nothing: may exceed `count`).
    pub fn satisfied_count(&self, graph: &SceneGraph) -> u32 {
        graph
            .sources(self.target, self.relation.relation())
            .filter(|&s| graph.node(s).is_some_and(|n| n.class_name == self.class))
            .count() as u32
    }

    /// Whether the predicate holds in `graph`.
    pub fn is_satisfied(&self, graph: &SceneGraph) -> bool {
        self.satisfied_count(graph) >= self.count
    }
}

impl fmt::Display for Predicate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.key(), self.count)
    }
}

/// A goal: a conjunction of predicates.
pub type Goal = Vec<Predicate>;

/// Whether every predicate of `goal` holds.
pub fn goal_satisfied(goal: &[Predicate], graph: &SceneGraph) -> bool {
    goal.iter().all(|p| p.is_satisfied(graph))
}
