//! The household's messages as English, both ways, for a person in the human's seat: what the
//! assistant says as a sentence ([`say`]), and a person's free text as symbolic messages
//! ([`understand`]) — the template translator of the human study.
//!
//! Understanding is by words, not grammar. Objects and places are named as people name them
//! (`phrase_names`: `fork`, `wine glass`, `cupboard`, `coffee table`; plurals, one slip of the
//! keyboard), optionally with their id (`plate(459)`, `plate 459`); where a name fits several
//! classes (`glass`), the goal's are meant, else the person is asked which. In this order:
//! - a symbolic message as is (`ask_info plate_459`);
//! - a social line (`thanks`, `ok`, `hi there`): understood, nothing to act on;
//! - *don't know* (`no idea`, `I haven't seen it`, `can't find the forks`): `dont_know` of the
//!   objects named, else of those the assistant asked about last;
//! - *where* (`any idea where the forks are?`, `have you seen a plate`, `which cabinet has the
//!   glasses`): `ask_info` of each object named (by id, else of that class, at most
//!   [`MAX_ASKED`]);
//! - *a request* (`can you fetch the plates`, `I need two forks on the table please`, `you do the
//!   glasses`): `request_help` of the goal's predicates whose class is named, else whose target
//!   is, else of the whole goal;
//! - *a question* by its `?` alone (`is the plate in the fridge?`): as *where*;
//! - *is on / in* (`the plate is in the fridge`, `there's a fork on the kitchen table`, `in the
//!   fridge` after a question): `share_info` of the object named (by id, else the one the
//!   assistant asked about, else the one of that class that is there) at the place named (by
//!   id, else the one holding it, else the one in the person's room, else the first).

use super::env::World;
use super::graph::{Node, NodeId, Relation, SceneGraph, HUMAN_ID};
use super::message::Message;
use super::phrase_names::names_of;
use crate::study::live::{NotUnderstood, MAX_TEXT};
use crate::study::phrase::{self as words, Text};

/// Objects one *where* question may name by class alone.
pub const MAX_ASKED: usize = 4;

/// Saying where something is (besides naming an object and a place).
const STATEMENT: &[&str] = &[
    "is", "are", "its", "was", "were", "theres", "there", "saw", "see", "found", "i put", "i left", "left", "sits",
    "sitting", "lying", "kept", "stored", "i placed", "theyre",
];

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
/// objects the assistant asked about last (`asked`): none for a social line; `Err` with the
/// sentence to show when nothing in it is understood.
pub fn understand(text: &str, world: &World, asked: &[NodeId]) -> Result<Vec<Message>, NotUnderstood> {
    if text.len() > MAX_TEXT {
        return Err(NotUnderstood(format!("a message is at most {MAX_TEXT} bytes")));
    }
    if let Ok(m) = world.parse_messages(&[text.trim().to_string()]) {
        return Ok(m);
    }
    let words = Text::of(text);
    if words::is_social(&words) {
        return Ok(Vec::new());
    }
    let found = intent(&Heard::new(&words, world, asked))?;
    if found.is_empty() {
        return Err(NotUnderstood(format!(
            "I did not understand \"{}\". I understand requests (\"Can you bring the plates?\"), questions \
             (\"Where is the plate?\"), answers (\"The plate is in the fridge\", \"I don't know\") and \"thanks\".",
            text.trim()
        )));
    }
    Ok(found)
}

/// A text with what it names in a world.
struct Heard<'a> {
    words: &'a Text,
    world: &'a World,
    asked: &'a [NodeId],
    objects: Vec<Mention>,
    places: Vec<Mention>,
}

impl<'a> Heard<'a> {
    fn new(words: &'a Text, world: &'a World, asked: &'a [NodeId]) -> Heard<'a> {
        let graph = &world.graph;
        let objects = mentions(words, graph, Node::is_grabbable);
        let places = mentions(words, graph, |n| !n.is_grabbable() && !n.is_character() && !n.is_door());
        Heard { words, world, asked, objects, places }
    }

    fn goal_classes(&self) -> Vec<String> {
        self.world.episode.goal.iter().map(|p| p.class.clone()).collect()
    }
}

/// The first intent of the module docs that the text says something with.
fn intent(h: &Heard<'_>) -> Result<Vec<Message>, NotUnderstood> {
    let w = h.words;
    if w.has_any(words::DONT_KNOW) {
        return dont_know(h);
    }
    if w.has_any(words::QUESTION) && !h.objects.is_empty() {
        return questions(h);
    }
    let requests = w.has_any(words::REQUEST);
    if requests && !w.has_any(STATEMENT) {
        return Ok(request(h));
    }
    if w.asks && !h.objects.is_empty() {
        return questions(h);
    }
    let shared = share(h)?;
    if shared.is_empty() && requests {
        return Ok(request(h));
    }
    Ok(shared)
}

/// A name found in a text: the classes it may be, the nodes of those, the number before it and
/// the id after it.
#[derive(Debug, Clone)]
struct Mention {
    classes: Vec<String>,
    nodes: Vec<NodeId>,
    id: Option<NodeId>,
}

/// The names of classes of nodes `keep` accepts that the text says, in its order (the longest
/// name at each word: `kitchen table` rather than `kitchen`).
fn mentions(words: &Text, graph: &SceneGraph, keep: impl Fn(&Node) -> bool) -> Vec<Mention> {
    let mut classes: Vec<&str> = graph.nodes().iter().filter(|n| keep(n)).map(|n| n.class_name.as_str()).collect();
    classes.sort_unstable();
    classes.dedup();
    let names: Vec<(Vec<&str>, &str)> =
        classes.iter().flat_map(|&c| names_of(c).into_iter().map(move |n| (n.split(' ').collect(), c))).collect();
    let tokens = &words.tokens;
    let mut out = Vec::new();
    let mut i = 0;
    while i < tokens.len() {
        let fits = |name: &Vec<&str>| {
            i + name.len() <= tokens.len() && name.iter().enumerate().all(|(k, w)| words::is_word(&tokens[i + k], w))
        };
        let longest = names.iter().filter(|(n, _)| fits(n)).map(|(n, _)| n.len()).max();
        let Some(len) = longest else {
            i += 1;
            continue;
        };
        let exact = |n: &Vec<&str>| n.iter().enumerate().all(|(k, w)| tokens[i + k] == *w);
        let matched: Vec<&(Vec<&str>, &str)> = names.iter().filter(|(n, _)| n.len() == len && fits(n)).collect();
        let best: Vec<&str> = if matched.iter().any(|(n, _)| exact(n)) {
            matched.iter().filter(|(n, _)| exact(n)).map(|(_, c)| *c).collect()
        } else {
            matched.iter().map(|(_, c)| *c).collect()
        };
        out.push(mention(graph, &keep, best, tokens.get(i + len)));
        i += len;
    }
    out
}

/// The mention of `classes` (followed by `next`, an id when it is one of theirs).
fn mention(graph: &SceneGraph, keep: &impl Fn(&Node) -> bool, classes: Vec<&str>, next: Option<&String>) -> Mention {
    let mut classes: Vec<String> = classes.into_iter().map(str::to_string).collect();
    classes.dedup();
    let mut nodes: Vec<NodeId> =
        graph.nodes().iter().filter(|n| keep(n) && classes.contains(&n.class_name)).map(|n| n.id).collect();
    nodes.sort_unstable();
    let id = next.and_then(|t| t.parse::<NodeId>().ok()).filter(|i| nodes.contains(i));
    if let Some(node) = id.and_then(|i| graph.node(i)) {
        classes = vec![node.class_name.clone()];
    }
    Mention { classes, nodes, id }
}

impl Mention {
    /// Its classes, the goal's first: only the goal's when it has any of them; several others
    /// are a question back.
    fn meant(&self, goal: &[String]) -> Result<Vec<String>, NotUnderstood> {
        let of_goal: Vec<String> = self.classes.iter().filter(|c| goal.contains(c)).cloned().collect();
        if !of_goal.is_empty() {
            return Ok(of_goal);
        }
        if self.classes.len() > 1 {
            let named: Vec<&str> = self.classes.iter().map(|c| *names_of(c).get(1).unwrap_or(&c.as_str())).collect();
            return Err(NotUnderstood(format!("Which do you mean: {}?", named.join(" or "))));
        }
        Ok(self.classes.clone())
    }

    /// Its nodes of `classes`: the one given by id, else the first `most`.
    fn nodes_of(&self, graph: &SceneGraph, classes: &[String], most: usize) -> Vec<NodeId> {
        if let Some(id) = self.id {
            return vec![id];
        }
        let of = |id: &NodeId| graph.node(*id).is_some_and(|n| classes.contains(&n.class_name));
        self.nodes.iter().copied().filter(of).take(most).collect()
    }
}

/// `ask_info` of each object named.
fn questions(h: &Heard<'_>) -> Result<Vec<Message>, NotUnderstood> {
    let graph = &h.world.graph;
    let mut out = Vec::new();
    for m in &h.objects {
        let classes = m.meant(&h.goal_classes())?;
        out.extend(m.nodes_of(graph, &classes, MAX_ASKED).into_iter().filter_map(|o| object_message(graph, o, false)));
    }
    Ok(out)
}

/// `dont_know` of the objects named (those the assistant asked about first), else of those it
/// asked about.
fn dont_know(h: &Heard<'_>) -> Result<Vec<Message>, NotUnderstood> {
    let graph = &h.world.graph;
    let mut about = Vec::new();
    for m in &h.objects {
        let classes = m.meant(&h.goal_classes())?;
        let asked: Vec<NodeId> =
            h.asked.iter().copied().filter(|a| m.nodes_of(graph, &classes, usize::MAX).contains(a)).collect();
        about.extend(if asked.is_empty() { m.nodes_of(graph, &classes, MAX_ASKED) } else { asked });
    }
    if about.is_empty() {
        about = h.asked.to_vec();
    }
    Ok(about.into_iter().filter_map(|o| object_message(graph, o, true)).collect())
}

/// `ask_info` (or `dont_know`) of `object`.
fn object_message(graph: &SceneGraph, object: NodeId, dont_know: bool) -> Option<Message> {
    let class = graph.node(object)?.class_name.clone();
    Some(if dont_know { Message::DontKnow { class, object } } else { Message::AskInfo { class, object } })
}

/// `request_help` of the goal's predicates whose class is named, else whose target is, else
/// all of them (help is asked for, whatever else is named).
fn request(h: &Heard<'_>) -> Vec<Message> {
    let goal = &h.world.episode.goal;
    let goal_classes = h.goal_classes();
    let mut classes = Vec::new();
    for m in &h.objects {
        classes.extend(m.meant(&goal_classes).unwrap_or_else(|_| m.classes.clone()));
    }
    let by_class: Vec<_> = goal.iter().filter(|p| classes.contains(&p.class)).cloned().collect();
    if !by_class.is_empty() {
        return vec![Message::RequestHelp(by_class)];
    }
    let by_target: Vec<_> =
        goal.iter().filter(|p| h.places.iter().any(|m| m.nodes.contains(&p.target))).cloned().collect();
    vec![Message::RequestHelp(if by_target.is_empty() { goal.clone() } else { by_target })]
}

/// `share_info` of each object named (or the one asked about) at the place named.
fn share(h: &Heard<'_>) -> Result<Vec<Message>, NotUnderstood> {
    let Some(place) = h.places.first() else { return Ok(Vec::new()) };
    let graph = &h.world.graph;
    let mut objects: Vec<Vec<NodeId>> = Vec::new();
    for m in &h.objects {
        let classes = m.meant(&h.goal_classes())?;
        objects.push(m.nodes_of(graph, &classes, usize::MAX));
    }
    if objects.is_empty() {
        objects.push(h.asked.first().copied().into_iter().collect());
    }
    Ok(objects.iter().filter_map(|candidates| share_one(h, candidates, place)).collect())
}

/// `share_info` of one of `candidates` at one of `place`'s nodes.
fn share_one(h: &Heard<'_>, candidates: &[NodeId], place: &Mention) -> Option<Message> {
    let (world, graph) = (h.world, &h.world.graph);
    let layout = world.layout();
    let places: Vec<NodeId> = place.id.map_or_else(
        || place.nodes.iter().copied().filter(|&p| layout.place_of_node(p).is_some()).collect(),
        |id| vec![id],
    );
    let holds = |p: NodeId, o: NodeId| {
        graph.out_edges(o).any(|(r, to)| to == p && matches!(r, Relation::On | Relation::Inside))
    };
    let object = candidates
        .iter()
        .copied()
        .find(|o| h.asked.contains(o))
        .or_else(|| candidates.iter().copied().find(|&o| places.iter().any(|&p| holds(p, o))))
        .or_else(|| candidates.iter().copied().find(|&o| seen_by_human(world, o)))
        .or_else(|| candidates.first().copied())?;
    let rooms = [graph.room_of(object), graph.room_of(HUMAN_ID)];
    let at = places
        .iter()
        .copied()
        .find(|&p| holds(p, object))
        .or_else(|| rooms.iter().find_map(|&r| places.iter().copied().find(|&p| r.is_some() && graph.room_of(p) == r)))
        .or_else(|| places.first().copied())?;
    super::message::share_message(&layout, graph, object, layout.place_of_node(at)?)
}

/// Whether the person sees `object` now.
fn seen_by_human(world: &World, object: NodeId) -> bool {
    let view = world.view(0);
    let at = world.nodes().iter().position(|&n| n == object);
    at.is_some_and(|i| view[i * super::env::VIEW_FIELDS] == 1)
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
        assert_eq!(understand("thanks, that's great", &w, &[]), Ok(Vec::new()), "a social line");
        let err = understand("the weather is nice", &w, &[]).expect_err("nothing in it");
        assert!(err.0.starts_with("I did not understand \"the weather is nice\""), "{err}");
        assert!(understand(&"x".repeat(MAX_TEXT + 1), &w, &[]).is_err());
    }
}

#[cfg(test)]
mod ambiguity {
    use super::*;
    use crate::household::builtin::builtin_episodes;

    #[test]
    fn a_name_of_two_classes_means_the_goals_else_the_person_is_asked_which() {
        let episodes = builtin_episodes().expect("built-in");
        // Scenario 0 sets a table with wine glasses; scenario 1 puts cupcakes away. Both
        // apartments have wine glasses and water glasses.
        let table = World::new(episodes[0].clone());
        let asked = understand("where's the glass?", &table, &[]).expect("the goal's glass");
        assert!(asked.iter().all(|m| matches!(m, Message::AskInfo { class, .. } if class == "wineglass")), "{asked:?}");
        let fridge = World::new(episodes[1].clone());
        let err = understand("where's the glass?", &fridge, &[]).expect_err("which glass");
        assert!(err.0.contains("wine glass") && err.0.contains("water glass"), "{err}");
    }
}
