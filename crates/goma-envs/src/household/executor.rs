//! The VirtualHome action executor: walk, open, close, grab, putback, putin, switchon, switchoff,
//! with the preconditions, effects and error messages of the reference evolving-graph executor.
//!
//! One deliberate difference: when a character walks to another room, the objects it holds move
//! with it to the new room at once (the reference executor leaves them one walk behind; the Unity
//! simulator, like goma, keeps rooms correct).

use std::fmt;
use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use super::graph::{Node, NodeId, Relation, SceneGraph};

/// The verbs goma executes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Verb {
    /// Go next to a node (or into a room). One step, whatever the distance.
    Walk,
    /// Open a closed container.
    Open,
    /// Close an open container.
    Close,
    /// Pick up an object with a free hand.
    Grab,
    /// Put a held object ON a surface.
    PutBack,
    /// Put a held object INSIDE a container.
    PutIn,
    /// Switch an appliance on.
    SwitchOn,
    /// Switch an appliance off.
    SwitchOff,
}

impl Verb {
    /// Parse a lower-case script verb.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s.to_lowercase().as_str() {
            "walk" | "walktowards" => Self::Walk,
            "open" => Self::Open,
            "close" => Self::Close,
            "grab" => Self::Grab,
            "putback" => Self::PutBack,
            "putin" => Self::PutIn,
            "switchon" => Self::SwitchOn,
            "switchoff" => Self::SwitchOff,
            _ => return None,
        })
    }
    /// The script name, lower case.
    pub fn name(self) -> &'static str {
        match self {
            Self::Walk => "walk",
            Self::Open => "open",
            Self::Close => "close",
            Self::Grab => "grab",
            Self::PutBack => "putback",
            Self::PutIn => "putin",
            Self::SwitchOn => "switchon",
            Self::SwitchOff => "switchoff",
        }
    }
    /// Number of object arguments.
    pub fn arity(self) -> usize {
        match self {
            Self::PutBack | Self::PutIn => 2,
            _ => 1,
        }
    }
}

/// One argument of a script line: `<class> (id)`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ScriptObject {
    /// Class name as written.
    pub class: String,
    /// Node id.
    pub id: NodeId,
}

impl fmt::Display for ScriptObject {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "<{}> ({})", self.class, self.id)
    }
}

/// A macro action: `[verb] <class> (id)` or `[verb] <class> (id) <class> (id)`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ScriptLine {
    /// The verb.
    pub verb: Verb,
    /// One or two arguments.
    pub args: Vec<ScriptObject>,
}

impl ScriptLine {
    /// A one-argument line.
    pub fn new(verb: Verb, class: &str, id: NodeId) -> Self {
        Self { verb, args: vec![ScriptObject { class: class.to_string(), id }] }
    }

    /// A two-argument line (`putback`, `putin`).
    pub fn new2(verb: Verb, obj: (&str, NodeId), dest: (&str, NodeId)) -> Self {
        Self {
            verb,
            args: vec![
                ScriptObject { class: obj.0.to_string(), id: obj.1 },
                ScriptObject { class: dest.0.to_string(), id: dest.1 },
            ],
        }
    }

    /// Parse `[walk] <kitchen> (207)`. The error says what is wrong with the line.
    pub fn parse(line: &str) -> Result<Self, ScriptLineError> {
        let s = line.trim();
        let bad = |reason: String| ScriptLineError { line: s.to_string(), reason };
        let rest = s.strip_prefix('[').ok_or_else(|| bad("expected `[verb]` at the start".into()))?;
        let (verb, mut rest) = rest.split_once(']').ok_or_else(|| bad("missing `]` after the verb".into()))?;
        let verb = Verb::parse(verb.trim()).ok_or_else(|| bad(format!("unknown verb `{}`", verb.trim())))?;
        let mut args = Vec::new();
        loop {
            rest = rest.trim_start();
            if rest.is_empty() {
                break;
            }
            let r = rest.strip_prefix('<').ok_or_else(|| bad(format!("expected `<class> (id)` at `{rest}`")))?;
            let (class, r) = r.split_once('>').ok_or_else(|| bad("missing `>`".into()))?;
            let r = r.trim_start().strip_prefix('(').ok_or_else(|| bad(format!("expected `(id)` after <{class}>")))?;
            let (id, r) = r.split_once(')').ok_or_else(|| bad("missing `)`".into()))?;
            let id = id.trim().parse().map_err(|_| bad(format!("`{}` is not a node id", id.trim())))?;
            args.push(ScriptObject { class: class.trim().to_string(), id });
            rest = r;
        }
        if args.len() != verb.arity() {
            return Err(bad(format!("[{}] takes {} argument(s), found {}", verb.name(), verb.arity(), args.len())));
        }
        Ok(Self { verb, args })
    }
}

impl fmt::Display for ScriptLine {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{}]", self.verb.name())?;
        for a in &self.args {
            write!(f, " {a}")?;
        }
        Ok(())
    }
}

/// A failed action, with the reference executor's message: what failed, and the line as the
/// reference prints it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{failure} when executing \"{line}\"")]
pub struct ExecutionError {
    /// What failed, e.g. `<plate> (30) is inside other closed thing`.
    pub failure: String,
    /// The line, e.g. `[GRAB] <plate> (30) [1]`.
    pub line: String,
}

/// A script line that cannot be parsed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{line}`: {reason}")]
pub struct ScriptLineError {
    /// The line as given (trimmed).
    pub line: String,
    /// What is wrong with it.
    pub reason: String,
}

/// Execute one script line as `character` on `graph`. On failure the graph is unchanged.
pub fn execute(graph: &mut SceneGraph, character: NodeId, line: &ScriptLine) -> Result<(), ExecutionError> {
    let context = {
        let mut c = format!("[{}]", line.verb.name().to_uppercase());
        for a in &line.args {
            let _ = write!(c, " {a}");
        }
        // The reference prints the script line index; goma executes each step as a one-line script.
        c.push_str(" [1]");
        c
    };
    let fail = |failure: String| ExecutionError { failure, line: context.clone() };
    let mut nodes = Vec::new();
    for a in &line.args {
        match graph.node(a.id) {
            Some(n) if n.class_name == a.class => nodes.push(n.clone()),
            _ => return Err(fail(format!("{a} cannot be found"))),
        }
    }
    let ch =
        graph.node(character).cloned().ok_or_else(|| fail(format!("<character> ({character}) cannot be found")))?;
    let result = match line.verb {
        Verb::Walk => walk(graph, &ch, &nodes[0]),
        Verb::Grab => grab(graph, &ch, &nodes[0]),
        Verb::Open => open_close(graph, &ch, &nodes[0], false),
        Verb::Close => open_close(graph, &ch, &nodes[0], true),
        Verb::PutBack => put(graph, &ch, &nodes[0], &nodes[1], Relation::On),
        Verb::PutIn => put(graph, &ch, &nodes[0], &nodes[1], Relation::Inside),
        Verb::SwitchOn => switch(graph, &ch, &nodes[0], true),
        Verb::SwitchOff => switch(graph, &ch, &nodes[0], false),
    };
    result.map_err(fail)
}

/// The reference executor's closeness test: a CLOSE edge, or (loose rule) a CLOSE node that is
/// itself CLOSE to the target or that the target stands ON.
pub fn is_close(graph: &SceneGraph, character: NodeId, node: NodeId) -> bool {
    if graph.has_edge(character, Relation::Close, node) {
        return true;
    }
    graph
        .targets(character, Relation::Close)
        .any(|c| graph.has_edge(c, Relation::Close, node) || graph.has_edge(node, Relation::On, c))
}

/// Inside a closed container that is not a room.
pub fn is_inside_closed(graph: &SceneGraph, node: NodeId) -> bool {
    graph.targets(node, Relation::Inside).any(|p| graph.node(p).is_some_and(|n| n.is("CLOSED") && !n.is_room()))
}

fn free_hand(graph: &SceneGraph, character: NodeId) -> Option<Relation> {
    if graph.targets(character, Relation::HoldsRh).next().is_none() {
        Some(Relation::HoldsRh)
    } else if graph.targets(character, Relation::HoldsLh).next().is_none() {
        Some(Relation::HoldsLh)
    } else {
        None
    }
}

fn walk(graph: &mut SceneGraph, ch: &Node, node: &Node) -> Result<(), String> {
    let c = ch.id;
    let room = graph.room_of(node.id).ok_or_else(|| format!("{node} is not in any room"))?;
    let containers: Vec<NodeId> =
        graph.targets(node.id, Relation::Inside).filter(|&p| !graph.node(p).is_some_and(Node::is_room)).collect();
    let body_parts: Vec<NodeId> = graph.nodes().iter().filter(|n| n.has("BODY_PART")).map(|n| n.id).collect();
    let held = graph.held_by(c);
    let inside: Vec<NodeId> =
        if node.can_open() { graph.sources(node.id, Relation::Inside).collect() } else { Vec::new() };
    let supports: Vec<NodeId> = graph.targets(node.id, Relation::On).collect();

    graph.remove_out_edges(c, &[Relation::Inside, Relation::Close, Relation::Facing], true);
    graph.add_edge(c, Relation::Inside, room);
    if room != node.id {
        for x in containers.iter().chain(&body_parts).chain(std::iter::once(&node.id)) {
            graph.add_edge_both(c, Relation::Close, *x);
        }
    }
    for &h in &held {
        graph.remove_out_edges(h, &[Relation::Inside, Relation::Close, Relation::Facing], true);
    }
    for &h in &held {
        graph.add_edge_both(c, Relation::Close, h);
        graph.add_edge(h, Relation::Inside, room);
    }
    for x in inside.iter().chain(&supports) {
        graph.add_edge_both(c, Relation::Close, *x);
    }
    Ok(())
}

fn grab(graph: &mut SceneGraph, ch: &Node, node: &Node) -> Result<(), String> {
    let c = ch.id;
    if !node.is_grabbable() && node.class_name != "water" && node.class_name != "child" {
        return Err(format!("{node} is not grabbable"));
    }
    if graph.holder_of(node.id).is_some() {
        return Err(format!("{node} already grabbed"));
    }
    if !is_close(graph, c, node.id) {
        return Err(format!("{ch} is not close to {node}"));
    }
    if is_inside_closed(graph, node.id) {
        return Err(format!("{node} is inside other closed thing"));
    }
    let hand = free_hand(graph, c).ok_or_else(|| format!("{ch} does not have a free hand"))?;
    let room = graph.room_of(c).ok_or_else(|| format!("{ch} is not in any room"))?;
    let new_close = [Relation::On, Relation::Inside, Relation::Close]
        .iter()
        .find_map(|&r| graph.targets(node.id, r).find(|&t| !graph.node(t).is_some_and(Node::is_room)));
    graph.remove_out_edges(node.id, &[Relation::On, Relation::Inside, Relation::Close], true);
    graph.add_edge_both(c, Relation::Close, node.id);
    graph.add_edge(c, hand, node.id);
    graph.add_edge(node.id, Relation::Inside, room);
    if let Some(x) = new_close {
        graph.add_edge_both(c, Relation::Close, x);
    }
    Ok(())
}

fn open_close(graph: &mut SceneGraph, ch: &Node, node: &Node, close: bool) -> Result<(), String> {
    if !node.can_open() && node.class_name != "desk" && node.class_name != "window" {
        return Err(format!("{node} can not be opened"));
    }
    if !is_close(graph, ch.id, node.id) {
        return Err(format!("{ch} is not close to {node}"));
    }
    if !close && free_hand(graph, ch.id).is_none() {
        return Err(format!("{ch} does not have a free hand"));
    }
    let (from, to) = if close { ("OPEN", "CLOSED") } else { ("CLOSED", "OPEN") };
    if !node.is(from) {
        return Err(format!("{node} is not {}", from.to_lowercase()));
    }
    if !close && node.is("ON") {
        return Err(format!("{node} is still on"));
    }
    let n = graph.node_mut(node.id).expect("checked above");
    n.states.remove(from);
    n.states.insert(to.to_string());
    Ok(())
}

fn put(graph: &mut SceneGraph, ch: &Node, obj: &Node, dest: &Node, rel: Relation) -> Result<(), String> {
    let c = ch.id;
    let held = graph.has_edge(c, Relation::HoldsRh, obj.id) || graph.has_edge(c, Relation::HoldsLh, obj.id);
    if !held {
        return Err(format!("{ch} is not holding {obj}"));
    }
    if !is_close(graph, c, dest.id) {
        return Err(format!("{ch} is not close to {dest}"));
    }
    if rel == Relation::Inside && dest.can_open() && !dest.is("OPEN") {
        return Err(format!("{dest} is not open or is not openable"));
    }
    graph.remove_edge(c, Relation::HoldsLh, obj.id);
    graph.remove_edge(c, Relation::HoldsRh, obj.id);
    graph.add_edge_both(c, Relation::Close, dest.id);
    graph.add_edge_both(obj.id, Relation::Close, dest.id);
    graph.add_edge(obj.id, rel, dest.id);
    Ok(())
}

fn switch(graph: &mut SceneGraph, ch: &Node, node: &Node, on: bool) -> Result<(), String> {
    if !node.has("HAS_SWITCH") {
        return Err(format!("{node} does not have a switch"));
    }
    if !is_close(graph, ch.id, node.id) {
        return Err(format!("{ch} is not close to {node}"));
    }
    let (from, to) = if on { ("OFF", "ON") } else { ("ON", "OFF") };
    if !node.is(from) {
        return Err(format!("{node} is not {}", from.to_lowercase()));
    }
    if on && node.is("PLUGGED_OUT") {
        return Err(format!("{node} is unplugged"));
    }
    let n = graph.node_mut(node.id).expect("checked above");
    n.states.remove(from);
    n.states.insert(to.to_string());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_one_and_two_argument_lines() {
        let l = ScriptLine::parse("[walk] <kitchen> (207)").unwrap();
        assert_eq!(l.verb, Verb::Walk);
        assert_eq!(l.args[0].id, 207);
        let l = ScriptLine::parse("[putin] <plate> (459) <fridge> (306)").unwrap();
        assert_eq!(l.args.len(), 2);
        assert_eq!(l.to_string(), "[putin] <plate> (459) <fridge> (306)");
    }

    #[test]
    fn rejects_malformed_lines_with_reasons() {
        for (line, needle) in [
            ("walk <kitchen> (207)", "[verb]"),
            ("[fly] <kitchen> (207)", "unknown verb"),
            ("[walk] <kitchen> (abc)", "not a node id"),
            ("[putin] <plate> (459)", "takes 2"),
            ("[walk] kitchen (207)", "<class> (id)"),
        ] {
            let e = ScriptLine::parse(line).unwrap_err();
            assert!(e.reason.contains(needle), "{line}: {e}");
        }
    }
}
