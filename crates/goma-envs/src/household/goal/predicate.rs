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
    pub fn parse(key: &str, count: u32) -> Result<Self, PredicateError> {
        let form = || PredicateError::Form { key: key.to_string() };
        let (rel, rest) = key.split_once('_').ok_or_else(form)?;
        let relation = PlaceRelation::parse(rel)
            .ok_or_else(|| PredicateError::Relation { key: key.to_string(), relation: rel.to_string() })?;
        let (class, id) = rest.rsplit_once('_').ok_or_else(|| PredicateError::NoTarget { key: key.to_string() })?;
        if class.is_empty() {
            return Err(PredicateError::EmptyClass { key: key.to_string() });
        }
        let target = id.parse().map_err(|_| PredicateError::Target { key: key.to_string(), target: id.to_string() })?;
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

/// A predicate key that cannot be parsed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PredicateError {
    /// Not `relation_class_target`.
    #[error("`{key}` is not of the form on|inside_<class>_<id>")]
    Form {
        /// The key given.
        key: String,
    },
    /// A relation other than `on` and `inside`.
    #[error("`{key}`: relation `{relation}` is neither `on` nor `inside`")]
    Relation {
        /// The key given.
        key: String,
        /// The relation word.
        relation: String,
    },
    /// No `_<id>` at the end.
    #[error("`{key}` has no target id")]
    NoTarget {
        /// The key given.
        key: String,
    },
    /// Nothing between the relation and the target.
    #[error("`{key}` has an empty class")]
    EmptyClass {
        /// The key given.
        key: String,
    },
    /// A target that is not a node id.
    #[error("`{key}`: target `{target}` is not a node id")]
    Target {
        /// The key given.
        key: String,
        /// The target as written.
        target: String,
    },
}

/// A goal: a conjunction of predicates.
pub type Goal = Vec<Predicate>;

/// Whether every predicate of `goal` holds.
pub fn goal_satisfied(goal: &[Predicate], graph: &SceneGraph) -> bool {
    goal.iter().all(|p| p.is_satisfied(graph))
}
