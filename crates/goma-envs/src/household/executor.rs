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
    let refs: Vec<&Node> = nodes.iter().collect();
    check(graph, &ch, line.verb, &refs).map_err(|f| fail(f.to_string()))?;
    apply(graph, &ch, line.verb, &refs);
    Ok(())
}

/// Whether `character` could execute `line` now ([`execute`] would succeed), without changing
/// anything or writing a message: the action mask's test, run on thousands of lines a step.
pub fn can_execute(graph: &SceneGraph, character: NodeId, line: &ScriptLine) -> bool {
    let mut nodes: [Option<&Node>; 2] = [None, None];
    for (slot, a) in nodes.iter_mut().zip(&line.args) {
        match graph.node(a.id) {
            Some(n) if n.class_name == a.class => *slot = Some(n),
            _ => return false,
        }
    }
    let Some(ch) = graph.node(character) else { return false };
    let refs: Vec<&Node> = nodes.iter().take(line.args.len()).flatten().copied().collect();
    refs.len() == line.verb.arity() && check(graph, ch, line.verb, &refs).is_ok()
}

/// Why a line cannot be executed now; the message is written only when asked for.
#[derive(Debug, Clone, Copy)]
enum Failure<'a> {
    NoRoom(&'a Node),
    NotGrabbable(&'a Node),
    AlreadyGrabbed(&'a Node),
    NotClose(&'a Node, &'a Node),
    InsideClosed(&'a Node),
    NoFreeHand(&'a Node),
    CannotOpen(&'a Node),
    NotInState(&'a Node, &'static str),
    StillOn(&'a Node),
    NotHolding(&'a Node, &'a Node),
    NotOpen(&'a Node),
    NoSwitch(&'a Node),
    Unplugged(&'a Node),
}

impl fmt::Display for Failure<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoRoom(n) => write!(f, "{n} is not in any room"),
            Self::NotGrabbable(n) => write!(f, "{n} is not grabbable"),
            Self::AlreadyGrabbed(n) => write!(f, "{n} already grabbed"),
            Self::NotClose(ch, n) => write!(f, "{ch} is not close to {n}"),
            Self::InsideClosed(n) => write!(f, "{n} is inside other closed thing"),
            Self::NoFreeHand(ch) => write!(f, "{ch} does not have a free hand"),
            Self::CannotOpen(n) => write!(f, "{n} can not be opened"),
            Self::NotInState(n, state) => write!(f, "{n} is not {}", state.to_lowercase()),
            Self::StillOn(n) => write!(f, "{n} is still on"),
            Self::NotHolding(ch, n) => write!(f, "{ch} is not holding {n}"),
            Self::NotOpen(n) => write!(f, "{n} is not open or is not openable"),
            Self::NoSwitch(n) => write!(f, "{n} does not have a switch"),
            Self::Unplugged(n) => write!(f, "{n} is unplugged"),
        }
    }
}

/// The preconditions of `verb` on `nodes` (its arguments) for `ch`, in the reference's order.
fn check<'a>(graph: &SceneGraph, ch: &'a Node, verb: Verb, nodes: &[&'a Node]) -> Result<(), Failure<'a>> {
    let node = nodes[0];
    let close = |n: &'a Node| if is_close(graph, ch.id, n.id) { Ok(()) } else { Err(Failure::NotClose(ch, n)) };
    match verb {
        Verb::Walk => graph.room_of(node.id).map(|_| ()).ok_or(Failure::NoRoom(node)),
        Verb::Grab => {
            if !node.is_grabbable() && node.class_name != "water" && node.class_name != "child" {
                return Err(Failure::NotGrabbable(node));
            }
            if graph.holder_of(node.id).is_some() {
                return Err(Failure::AlreadyGrabbed(node));
            }
            close(node)?;
            if is_inside_closed(graph, node.id) {
                return Err(Failure::InsideClosed(node));
            }
            free_hand(graph, ch.id).ok_or(Failure::NoFreeHand(ch))?;
            graph.room_of(ch.id).map(|_| ()).ok_or(Failure::NoRoom(ch))
        }
        Verb::Open | Verb::Close => {
            let closing = verb == Verb::Close;
            if !node.can_open() && node.class_name != "desk" && node.class_name != "window" {
                return Err(Failure::CannotOpen(node));
            }
            close(node)?;
            if !closing && free_hand(graph, ch.id).is_none() {
                return Err(Failure::NoFreeHand(ch));
            }
            let from = if closing { "OPEN" } else { "CLOSED" };
            if !node.is(from) {
                return Err(Failure::NotInState(node, from));
            }
            if !closing && node.is("ON") {
                return Err(Failure::StillOn(node));
            }
            Ok(())
        }
        Verb::PutBack | Verb::PutIn => {
            let dest = nodes[1];
            let held =
                graph.has_edge(ch.id, Relation::HoldsRh, node.id) || graph.has_edge(ch.id, Relation::HoldsLh, node.id);
            if !held {
                return Err(Failure::NotHolding(ch, node));
            }
            close(dest)?;
            if verb == Verb::PutIn && dest.can_open() && !dest.is("OPEN") {
                return Err(Failure::NotOpen(dest));
            }
            Ok(())
        }
        Verb::SwitchOn | Verb::SwitchOff => {
            let on = verb == Verb::SwitchOn;
            if !node.has("HAS_SWITCH") {
                return Err(Failure::NoSwitch(node));
            }
            close(node)?;
            let from = if on { "OFF" } else { "ON" };
            if !node.is(from) {
                return Err(Failure::NotInState(node, from));
            }
            if on && node.is("PLUGGED_OUT") {
                return Err(Failure::Unplugged(node));
            }
            Ok(())
        }
    }
}

/// The effects of `verb`, once [`check`] passed.
fn apply(graph: &mut SceneGraph, ch: &Node, verb: Verb, nodes: &[&Node]) {
    match verb {
        Verb::Walk => walk(graph, ch, nodes[0]),
        Verb::Grab => grab(graph, ch, nodes[0]),
        Verb::Open => set_state(graph, nodes[0], "CLOSED", "OPEN"),
        Verb::Close => set_state(graph, nodes[0], "OPEN", "CLOSED"),
        Verb::PutBack => put(graph, ch, nodes[0], nodes[1], Relation::On),
        Verb::PutIn => put(graph, ch, nodes[0], nodes[1], Relation::Inside),
        Verb::SwitchOn => set_state(graph, nodes[0], "OFF", "ON"),
        Verb::SwitchOff => set_state(graph, nodes[0], "ON", "OFF"),
    }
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

fn walk(graph: &mut SceneGraph, ch: &Node, node: &Node) {
    let c = ch.id;
    let room = graph.room_of(node.id).expect("checked");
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
}

fn grab(graph: &mut SceneGraph, ch: &Node, node: &Node) {
    let c = ch.id;
    let hand = free_hand(graph, c).expect("checked");
    let room = graph.room_of(c).expect("checked");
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
}

fn set_state(graph: &mut SceneGraph, node: &Node, from: &str, to: &str) {
    let n = graph.node_mut(node.id).expect("checked");
    n.states.remove(from);
    n.states.insert(to.to_string());
}

fn put(graph: &mut SceneGraph, ch: &Node, obj: &Node, dest: &Node, rel: Relation) {
    let c = ch.id;
    graph.remove_edge(c, Relation::HoldsLh, obj.id);
    graph.remove_edge(c, Relation::HoldsRh, obj.id);
    graph.add_edge_both(c, Relation::Close, dest.id);
    graph.add_edge_both(obj.id, Relation::Close, dest.id);
    graph.add_edge(obj.id, rel, dest.id);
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
