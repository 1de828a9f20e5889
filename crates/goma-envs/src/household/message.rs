//! Symbolic messages of the household (`request_help`, `ask_info`, `share_info`) with their
//! template natural-language rendering. Natural language proper is a translation layer on top.

use std::fmt;

use serde::{Deserialize, Serialize};

use super::goal::{PlaceRelation, Predicate};
use super::graph::NodeId;

/// A message between the two agents.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub enum Message {
    /// `request_help <pred:count> …`: please work on these predicates.
    RequestHelp(Vec<Predicate>),
    /// `ask_info <class>_<id>`: where is this object?
    AskInfo {
        /// Object class.
        class: String,
        /// Object id.
        object: NodeId,
    },
    /// `share_info <rel>_<class>_<id>_<place>`: this object is on/inside that place.
    ShareInfo {
        /// Object class.
        class: String,
        /// Object id.
        object: NodeId,
        /// ON a surface, INSIDE a container or room.
        relation: PlaceRelation,
        /// Class of the place.
        place_class: String,
        /// Id of the place.
        place: NodeId,
    },
    /// The answer to a question the speaker cannot answer.
    DontKnow {
        /// Object class.
        class: String,
        /// Object id.
        object: NodeId,
    },
}

impl Message {
    /// The symbolic form, e.g. `share_info inside_plate_459_306`.
    pub fn symbolic(&self) -> String {
        match self {
            Self::RequestHelp(preds) => {
                let parts: Vec<String> = preds.iter().map(ToString::to_string).collect();
                format!("request_help {}", parts.join(" "))
            }
            Self::AskInfo { class, object } => format!("ask_info {class}_{object}"),
            Self::ShareInfo { class, object, relation, place, .. } => {
                format!("share_info {}_{class}_{object}_{place}", relation.word())
            }
            Self::DontKnow { class, object } => format!("dont_know {class}_{object}"),
        }
    }

    /// A template English rendering, e.g. `plate(459) is inside fridge(306)`.
    pub fn text(&self, class_of: impl Fn(NodeId) -> String) -> String {
        match self {
            Self::RequestHelp(preds) => {
                let parts: Vec<String> = preds
                    .iter()
                    .map(|p| {
                        format!(
                            "putting {} {} {} {}({})",
                            p.count,
                            p.class,
                            p.relation.word(),
                            class_of(p.target),
                            p.target
                        )
                    })
                    .collect();
                format!("Help me with {}", parts.join(" and "))
            }
            Self::AskInfo { class, object } => format!("Where is {class}({object})?"),
            Self::ShareInfo { class, object, relation, place_class, place } => {
                format!("{class}({object}) is {} {place_class}({place})", relation.word())
            }
            Self::DontKnow { .. } => "sorry, I don't know".to_string(),
        }
    }
}

impl fmt::Display for Message {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.symbolic())
    }
}
