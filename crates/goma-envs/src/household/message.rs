//! Symbolic messages of the household (`request_help`, `ask_info`, `share_info`) with their
//! template natural-language rendering. Natural language proper is a translation layer on top.

use std::collections::HashMap;
use std::fmt;

use serde::{Deserialize, Serialize};

use super::goal::space::predicate_alphabet;
use super::goal::{PlaceRelation, Predicate};
use super::graph::{NodeId, SceneGraph};
use super::layout::{Layout, PlaceKind};
use crate::refusal::MessageError;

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
            Self::AskInfo { class, object } => format!("ask_info {}", object_name(class, *object)),
            Self::ShareInfo { class, object, relation, place, .. } => {
                format!("share_info {}", location_name(*relation, class, *object, *place))
            }
            Self::DontKnow { class, object } => format!("dont_know {}", object_name(class, *object)),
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

impl Message {
    /// Parse the symbolic form back (`request_help on_plate_231:2 …`, `ask_info plate_459`,
    /// `share_info inside_plate_459_306`, `dont_know plate_459`). Classes of places and objects
    /// come from `class_of`, which returns `None` for an unknown id; the error names the message
    /// and what is wrong with it.
    pub fn parse(text: &str, class_of: impl Fn(NodeId) -> Option<String>) -> Result<Self, MessageError> {
        Self::parse_reason(text, class_of).map_err(|reason| MessageError::new(text, reason))
    }

    fn parse_reason(text: &str, class_of: impl Fn(NodeId) -> Option<String>) -> Result<Self, String> {
        let text = text.trim();
        let (kind, rest) = text.split_once(' ').ok_or_else(|| format!("`{text}`: expected `<kind> <argument>`"))?;
        let rest = rest.trim();
        let object = |arg: &str| -> Result<(String, NodeId), String> {
            let (class, id) = parse_object_name(arg)?;
            match class_of(id) {
                Some(c) if c == class => Ok((c, id)),
                Some(c) => Err(format!("`{arg}`: node {id} is a {c}, not a {class}")),
                None => Err(format!("`{arg}`: no node {id}")),
            }
        };
        match kind {
            "request_help" => {
                let mut preds = Vec::new();
                for part in rest.split_whitespace() {
                    let (key, count) =
                        part.rsplit_once(':').ok_or_else(|| format!("`{part}` is not <predicate>:<count>"))?;
                    let count = count.parse().map_err(|_| format!("`{part}`: `{count}` is not a count"))?;
                    let p = Predicate::parse(key, count).map_err(|e| e.to_string())?;
                    if class_of(p.target).is_none() {
                        return Err(format!("`{part}`: no node {}", p.target));
                    }
                    preds.push(p);
                }
                if preds.is_empty() {
                    return Err("request_help names no predicate".into());
                }
                Ok(Self::RequestHelp(preds))
            }
            "ask_info" => object(rest).map(|(class, object)| Self::AskInfo { class, object }),
            "dont_know" => object(rest).map(|(class, object)| Self::DontKnow { class, object }),
            "share_info" => {
                let (relation, obj, place) = parse_location_name(rest)?;
                let (class, object) = object(obj)?;
                let place_class = class_of(place).ok_or_else(|| format!("`{rest}`: no node {place}"))?;
                Ok(Self::ShareInfo { class, object, relation, place_class, place })
            }
            other => Err(format!("`{other}` is not a message kind (request_help, ask_info, share_info, dont_know)")),
        }
    }
}

/// Every message an agent of one episode may say, numbered: the message channel of the step
/// API (`messages=True` in Python). First `request_help` of each single predicate a help request
/// can name ([`predicate_alphabet`], and the episode's own goal predicates should one lie
/// outside it); then, per object that can be carried (in id order: the goal's classes or not),
/// `ask_info`, `dont_know` and `share_info` at every place. Requesting several predicates is saying several `request_help` entries at once: they
/// make one message, in the vocabulary's order.
#[derive(Debug, Clone)]
pub struct MessageVocabulary {
    entries: Vec<Message>,
    index: HashMap<String, usize>,
}

impl MessageVocabulary {
    /// The vocabulary of an episode with `layout` on `graph` whose goal is `goal`.
    pub fn new(layout: &Layout, graph: &SceneGraph, goal: &[Predicate]) -> Self {
        let mut requests = predicate_alphabet(graph);
        requests.extend(goal.iter().cloned());
        requests.sort();
        requests.dedup();
        let mut entries: Vec<Message> = requests.into_iter().map(|p| Message::RequestHelp(vec![p])).collect();
        let mut objects: Vec<(NodeId, &str)> =
            graph.nodes().iter().filter(|n| n.is_grabbable()).map(|n| (n.id, n.class_name.as_str())).collect();
        objects.sort_unstable();
        for (object, class) in objects {
            let class = class.to_string();
            entries.push(Message::AskInfo { class: class.clone(), object });
            entries.push(Message::DontKnow { class, object });
            entries.extend((0..layout.places.len()).filter_map(|v| share_message(layout, graph, object, v)));
        }
        let index = entries.iter().enumerate().map(|(i, m)| (m.symbolic(), i)).collect();
        Self { entries, index }
    }

    /// The entries, in order.
    pub fn entries(&self) -> &[Message] {
        &self.entries
    }

    /// The number of entries.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether there are none (never, for an episode with a goal).
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The messages said by naming entries `said` (in the vocabulary's order; every
    /// `request_help` entry named joins one request, where the first of them stands). An index
    /// out of range is an error naming it.
    pub fn messages(&self, said: &[usize]) -> Result<Vec<Message>, MessageError> {
        let mut said = said.to_vec();
        said.sort_unstable();
        said.dedup();
        let mut out: Vec<Message> = Vec::new();
        for i in said {
            let entry = self.entries.get(i).ok_or_else(|| {
                MessageError::new(&i.to_string(), format!("no entry {i} in a vocabulary of {}", self.entries.len()))
            })?;
            match (entry, out.iter_mut().find(|m| matches!(m, Message::RequestHelp(_)))) {
                (Message::RequestHelp(p), Some(Message::RequestHelp(request))) => request.extend(p.iter().cloned()),
                _ => out.push(entry.clone()),
            }
        }
        Ok(out)
    }

    /// The entries that say `messages` (a request is one entry per predicate); a message
    /// outside the vocabulary is an error naming it.
    pub fn indices(&self, messages: &[Message]) -> Result<Vec<usize>, MessageError> {
        let mut out = Vec::new();
        for m in messages {
            let parts = match m {
                Message::RequestHelp(preds) => preds.iter().map(|p| Message::RequestHelp(vec![p.clone()])).collect(),
                other => vec![other.clone()],
            };
            for part in parts {
                let i = self
                    .index
                    .get(&part.symbolic())
                    .ok_or_else(|| MessageError::new(&m.symbolic(), "not in this episode's vocabulary of messages"))?;
                out.push(*i);
            }
        }
        Ok(out)
    }
}

/// The name of an object in messages (and of a sub-state in GOMA's): `plate_459`.
pub fn object_name(class: &str, id: NodeId) -> String {
    format!("{class}_{id}")
}

/// The name of an object's location in messages (and of a sub-state's value in GOMA's):
/// `inside_plate_459_306`.
pub fn location_name(relation: PlaceRelation, class: &str, id: NodeId, place: NodeId) -> String {
    format!("{}_{}_{place}", relation.word(), object_name(class, id))
}

/// `plate_459` back to (`plate`, 459); the error says what is wrong.
pub(crate) fn parse_object_name(name: &str) -> Result<(&str, NodeId), String> {
    let (class, id) = name.rsplit_once('_').ok_or_else(|| format!("`{name}` is not <class>_<id>"))?;
    let id = id.parse().map_err(|_| format!("`{name}`: `{id}` is not a node id"))?;
    Ok((class, id))
}

/// `inside_plate_459_306` back to (inside, `plate_459`, 306); the error says what is wrong.
pub(crate) fn parse_location_name(name: &str) -> Result<(PlaceRelation, &str, NodeId), String> {
    let (rel, rest) = name.split_once('_').ok_or_else(|| format!("`{name}` is not <rel>_<class>_<id>_<place>"))?;
    let relation =
        PlaceRelation::parse(rel).ok_or_else(|| format!("`{name}`: relation `{rel}` is neither `on` nor `inside`"))?;
    let (obj, place) = rest.rsplit_once('_').ok_or_else(|| format!("`{name}` has no place id"))?;
    let place = place.parse().map_err(|_| format!("`{name}`: `{place}` is not a node id"))?;
    Ok((relation, obj, place))
}

impl fmt::Display for Message {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.symbolic())
    }
}

/// `share_info` for an object at location value `value` (None for "in someone's hands").
pub fn share_message(layout: &Layout, graph: &SceneGraph, object: NodeId, value: usize) -> Option<Message> {
    let place = layout.places.get(value)?;
    let relation = match place.kind {
        PlaceKind::Surface => PlaceRelation::On,
        _ => PlaceRelation::Inside,
    };
    Some(Message::ShareInfo {
        class: graph.node(object).map(|n| n.class_name.clone()).unwrap_or_default(),
        object,
        relation,
        place_class: place.class.clone(),
        place: place.id,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn class_of(id: NodeId) -> Option<String> {
        Some(
            match id {
                231 => "kitchentable",
                306 => "fridge",
                459 | 460 => "plate",
                _ => return None,
            }
            .to_string(),
        )
    }

    #[test]
    fn every_kind_round_trips() {
        let msgs = [
            Message::RequestHelp(vec![Predicate::parse("on_plate_231", 2).unwrap()]),
            Message::AskInfo { class: "plate".into(), object: 459 },
            Message::DontKnow { class: "plate".into(), object: 460 },
            Message::ShareInfo {
                class: "plate".into(),
                object: 459,
                relation: PlaceRelation::Inside,
                place_class: "fridge".into(),
                place: 306,
            },
        ];
        for m in msgs {
            assert_eq!(Message::parse(&m.symbolic(), class_of).unwrap(), m);
        }
        let share = Message::parse("share_info inside_plate_459_306", class_of).unwrap();
        assert_eq!(share.text(|id| class_of(id).unwrap_or_default()), "plate(459) is inside fridge(306)");
    }

    #[test]
    fn malformed_messages_say_what_is_wrong() {
        for (text, needle) in [
            ("share_info under_plate_459_306", "neither"),
            ("share_info inside_plate_459_999", "no node 999"),
            ("ask_info fridge_459", "is a plate, not a fridge"),
            ("ask_info plate_x", "not a node id"),
            ("request_help on_plate_231", "<predicate>:<count>"),
            ("shout plate_459", "not a message kind"),
            ("hello", "expected"),
        ] {
            let e = Message::parse(text, class_of).unwrap_err();
            assert!(e.reason.contains(needle), "{text}: {e}");
            assert!(e.to_string().starts_with(&format!("message `{text}`")), "{e}");
        }
    }
}
