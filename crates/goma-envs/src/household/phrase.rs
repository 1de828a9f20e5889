//! The household's messages as English, both ways, for a person in the human's seat: what the
//! assistant says as a sentence ([`say`]), and a person's free text as symbolic messages
//! ([`understand`]) — the template translator of the human study.
//!
//! Understanding is by keywords, not grammar. Objects are named by class (`plate`, `plates`),
//! optionally with their id (`plate(459)`, `plate 459`); places likewise (`fridge`,
//! `kitchentable(231)`). Four intents, in this order:
//! - a symbolic message as is (`ask_info plate_459`);
//! - *help* (`Help me with the plates`, the sentence the page offers): `request_help` of the
//!   goal's predicates whose class or target is named, or of the whole goal when none is;
//! - *don't know* (`I don't know`, `no idea`, `not sure`): `dont_know` of the objects named, else
//!   of those the assistant asked about last;
//! - *where* (`Where is the plate?`): `ask_info` of each object named (by id, else every object of
//!   that class, at most [`MAX_ASKED`]);
//! - *is on / in* (`the plate is in the fridge`): `share_info` of the object named (by id, else
//!   the one the assistant asked about, else the only one of its class the person sees) at the
//!   place named (by id, else the one of that class in the person's room, else the first).

use super::env::World;
use super::graph::{NodeId, SceneGraph, HUMAN_ID};
use super::message::Message;
use crate::live::{NotUnderstood, MAX_TEXT};

/// Objects one *where* question may name by class alone.
pub const MAX_ASKED: usize = 4;

/// `message` as the sentence a person reads, e.g. `plate(459) is inside fridge(306).`
pub fn say(message: &Message, graph: &SceneGraph) -> String {
    let class_of = |id: NodeId| graph.node(id).map_or_else(|| "node".to_string(), |n| n.class_name.clone());
    match message {
        Message::DontKnow { class, object } => format!("Sorry, I don't know where {class}({object}) is."),
        Message::AskInfo { .. } => message.text(class_of),
        other => format!("{}.", other.text(class_of)),
    }
}

/// The symbolic messages a person's `text` says in `world` (from the human's seat), given the
/// objects the assistant asked about last (`asked`); `Err` with the sentence to show when
/// nothing in it is understood.
pub fn understand(text: &str, world: &World, asked: &[NodeId]) -> Result<Vec<Message>, NotUnderstood> {
    let not_understood = || {
        NotUnderstood(format!(
            "I did not understand \"{}\". I understand asking for help (\"Help me with the plates\"), \
             questions (\"Where is the plate?\"), answers (\"The plate is in the fridge\", \
             \"I don't know\").",
            text.trim()
        ))
    };
    if text.len() > MAX_TEXT {
        return Err(NotUnderstood(format!("a message is at most {MAX_TEXT} bytes")));
    }
    if let Ok(m) = world.parse_messages(&[text.trim().to_string()]) {
        return Ok(m);
    }
    let words = Words::of(text);
    let found = intent(&words, world, asked);
    if found.is_empty() {
        Err(not_understood())
    } else {
        Ok(found)
    }
}

/// The first intent of the module docs that `words` say something with.
fn intent(words: &Words, world: &World, asked: &[NodeId]) -> Vec<Message> {
    let graph = &world.graph;
    let objects = words.mentions(graph, super::graph::Node::is_grabbable);
    if words.has_any(&["help"]) {
        return request(words, world);
    }
    if words.has_any(&["don't", "dont", "idea", "sure", "unsure"]) {
        let named: Vec<NodeId> = objects.iter().flat_map(|m| m.nodes(MAX_ASKED)).collect();
        let about = if named.is_empty() { asked.to_vec() } else { named };
        return about.into_iter().filter_map(|o| object_message(graph, o, true)).collect();
    }
    if words.has_any(&["where", "seen", "find"]) || words.raw.trim_end().ends_with('?') {
        return objects
            .iter()
            .flat_map(|m| m.nodes(MAX_ASKED))
            .filter_map(|o| object_message(graph, o, false))
            .collect();
    }
    share(words, world, &objects, asked).into_iter().collect()
}

/// `ask_info` (or `dont_know`) of `object`.
fn object_message(graph: &SceneGraph, object: NodeId, dont_know: bool) -> Option<Message> {
    let class = graph.node(object)?.class_name.clone();
    Some(if dont_know { Message::DontKnow { class, object } } else { Message::AskInfo { class, object } })
}

/// `request_help` of the goal's predicates `words` name (by class or target), or all of them.
fn request(words: &Words, world: &World) -> Vec<Message> {
    let goal = &world.episode.goal;
    let target_class = |id: NodeId| world.graph.node(id).map(|n| n.class_name.clone()).unwrap_or_default();
    let named: Vec<_> = goal
        .iter()
        .filter(|p| words.names_class(&p.class) || words.names_class(&target_class(p.target)))
        .cloned()
        .collect();
    vec![Message::RequestHelp(if named.is_empty() { goal.clone() } else { named })]
}

/// `share_info` of an object at a place, when `words` name both (see the module docs).
fn share(words: &Words, world: &World, objects: &[Mention], asked: &[NodeId]) -> Option<Message> {
    let graph = &world.graph;
    let layout = world.layout();
    if !words.has_any(&["on", "in", "inside", "is", "are"]) {
        return None;
    }
    let mention = objects.first()?;
    let object = mention.id.or_else(|| mention.pick(asked)).or_else(|| mention.only_seen(world))?;
    let places = words.mentions(graph, |n| !n.is_grabbable() && !n.is_character() && !n.is_door());
    let here = graph.room_of(HUMAN_ID);
    let place = places.iter().find_map(|m| {
        m.id.or_else(|| m.candidates.iter().copied().find(|&p| graph.room_of(p) == here || Some(p) == here))
            .or_else(|| m.candidates.first().copied())
            .filter(|&p| layout.place_of_node(p).is_some())
    })?;
    super::agents::share_message(&layout, graph, object, layout.place_of_node(place)?)
}

/// The words of a text, lower case, with `class(id)` and `class id` kept findable.
struct Words {
    raw: String,
    tokens: Vec<String>,
}

/// A class named in a text: its nodes in the graph, and the id given with it, if any.
struct Mention {
    candidates: Vec<NodeId>,
    id: Option<NodeId>,
}

impl Mention {
    /// The node given by id, else the first `most` of the class.
    fn nodes(&self, most: usize) -> Vec<NodeId> {
        self.id.map_or_else(|| self.candidates.iter().copied().take(most).collect(), |id| vec![id])
    }

    /// The first of `asked` that is of this class.
    fn pick(&self, asked: &[NodeId]) -> Option<NodeId> {
        asked.iter().copied().find(|a| self.candidates.contains(a))
    }

    /// The only node of this class the human sees now.
    fn only_seen(&self, world: &World) -> Option<NodeId> {
        let view = world.view(0);
        let nodes = world.nodes();
        let seen: Vec<NodeId> = self
            .candidates
            .iter()
            .copied()
            .filter(|c| nodes.iter().position(|n| n == c).is_some_and(|i| view[i * super::env::VIEW_FIELDS] == 1))
            .collect();
        (seen.len() == 1).then(|| seen[0])
    }
}

impl Words {
    fn of(text: &str) -> Words {
        let lower = text.to_lowercase();
        let spaced: String = lower.chars().map(|c| if c.is_alphanumeric() || c == '\'' { c } else { ' ' }).collect();
        Words { raw: lower, tokens: spaced.split_whitespace().map(str::to_string).collect() }
    }

    fn has_any(&self, words: &[&str]) -> bool {
        self.tokens.iter().any(|t| words.contains(&t.as_str()))
    }

    /// Whether a token is `class` or its plural.
    fn names_class(&self, class: &str) -> bool {
        !class.is_empty() && self.tokens.iter().any(|t| is_class_word(t, class))
    }

    /// The classes of nodes accepted by `keep` that the text names, in order of the text.
    fn mentions(&self, graph: &SceneGraph, keep: impl Fn(&super::graph::Node) -> bool) -> Vec<Mention> {
        let mut out: Vec<(usize, Mention)> = Vec::new();
        let mut classes: Vec<&str> = graph.nodes().iter().filter(|n| keep(n)).map(|n| n.class_name.as_str()).collect();
        classes.sort_unstable();
        classes.dedup();
        for class in classes {
            let Some(at) = self.tokens.iter().position(|t| is_class_word(t, class)) else { continue };
            let mut candidates: Vec<NodeId> =
                graph.nodes().iter().filter(|n| n.class_name == class && keep(n)).map(|n| n.id).collect();
            candidates.sort_unstable();
            let id = self.tokens.get(at + 1).and_then(|t| t.parse::<NodeId>().ok()).filter(|i| candidates.contains(i));
            out.push((at, Mention { candidates, id }));
        }
        out.sort_by_key(|(at, _)| *at);
        out.into_iter().map(|(_, m)| m).collect()
    }
}

/// Whether `token` is `class` or its plural.
fn is_class_word(token: &str, class: &str) -> bool {
    let class = class.to_lowercase();
    token == class || token.strip_suffix('s').is_some_and(|t| t == class || t.strip_suffix('e') == Some(&class))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::household::builtin::builtin_episodes;

    fn world() -> World {
        World::new(builtin_episodes().expect("built-in")[0].clone())
    }

    #[test]
    fn a_help_request_names_the_goal_and_every_sentence_the_assistant_says_reads_back() {
        let w = world();
        let help = understand("Can you help me?", &w, &[]).expect("understood");
        assert_eq!(help, vec![Message::RequestHelp(w.episode.goal.clone())]);
        let said = say(&help[0], &w.graph);
        assert_eq!(understand(&said, &w, &[]).expect("its own sentence"), help, "{said}");
        let vocabulary = w.vocabulary().entries().to_vec();
        for m in vocabulary.iter().filter(|m| matches!(m, Message::ShareInfo { .. } | Message::AskInfo { .. })).take(40)
        {
            let text = say(m, &w.graph);
            assert_eq!(understand(&text, &w, &[]).expect("understood"), vec![m.clone()], "{text}");
        }
    }

    #[test]
    fn questions_answers_and_nonsense() {
        let w = world();
        let goal_class = w.episode.goal[0].class.clone();
        let asked = understand(&format!("where are the {goal_class}s?"), &w, &[]).expect("a question");
        assert!(!asked.is_empty() && asked.len() <= MAX_ASKED);
        assert!(asked.iter().all(|m| matches!(m, Message::AskInfo { class, .. } if *class == goal_class)));
        let Message::AskInfo { object, .. } = asked[0] else { unreachable!() };
        let dont = understand("Sorry, no idea.", &w, &[object]).expect("an answer");
        assert!(matches!(dont[..], [Message::DontKnow { object: o, .. }] if o == object));
        let err = understand("the weather is nice", &w, &[]).expect_err("nothing in it");
        assert!(err.0.starts_with("I did not understand \"the weather is nice\""), "{err}");
        assert!(understand(&"x".repeat(MAX_TEXT + 1), &w, &[]).is_err());
    }
}
