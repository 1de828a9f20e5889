//! Loading Watch-And-Help episodes (`.json` or `.json.gz`, one file or a folder) with the standard
//! preprocessing: floor/wall/ceiling nodes dropped, only the innermost INSIDE parent kept, the two
//! characters added as nodes 1 and 2 inside their start rooms.

use std::collections::{BTreeMap, BTreeSet, HashSet};
use std::fs;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::geometry::{Placement, SceneBox, Transform};
use super::goal::{Goal, PlaceRelation, Predicate};
use super::graph::{Node, NodeId, Relation, SceneGraph, ASSISTANT_ID, HUMAN_ID};
use crate::household::error::HouseholdError;

/// An episode as stored in Watch-And-Help JSON (the built-in scenarios build one from their
/// apartment's graph and their own fields).
#[derive(Debug, Deserialize)]
pub(crate) struct RawEpisode {
    /// WAH's task id (`-1` when absent).
    #[serde(default)]
    pub task_id: Option<i64>,
    /// WAH's task name, e.g. `setup_table`.
    pub task_name: String,
    /// The apartment's id.
    pub env_id: i64,
    /// The rooms the human and the assistant start in.
    pub init_rooms: Vec<String>,
    /// The goal by agent (`"0"`: the human's), predicate keys to counts.
    pub task_goal: BTreeMap<String, BTreeMap<String, u32>>,
    /// The start graph.
    pub init_graph: RawGraph,
}

/// A scene graph as stored in VirtualHome JSON.
#[derive(Debug, Deserialize)]
pub struct RawGraph {
    nodes: Vec<RawNode>,
    edges: Vec<RawEdge>,
}

#[derive(Debug, Deserialize)]
struct RawNode {
    id: NodeId,
    category: String,
    class_name: String,
    #[serde(default)]
    prefab_name: Option<String>,
    #[serde(default)]
    bounding_box: Option<RawBox>,
    #[serde(default)]
    obj_transform: Option<RawTransform>,
    #[serde(default)]
    properties: Vec<String>,
    #[serde(default)]
    states: Vec<String>,
}

#[derive(Debug, Deserialize)]
struct RawBox {
    center: [f64; 3],
    size: [f64; 3],
}

#[derive(Debug, Deserialize)]
struct RawTransform {
    position: [f64; 3],
    rotation: [f64; 4],
}

#[derive(Debug, Deserialize)]
struct RawEdge {
    from_id: NodeId,
    relation_type: String,
    to_id: NodeId,
}

/// One household episode, preprocessed and validated.
#[derive(Debug, Clone)]
pub struct Episode {
    /// A short name (file stem, or the built-in scenario name).
    pub name: String,
    /// WAH task id.
    pub task_id: i64,
    /// Goal type, e.g. `setup_table`.
    pub task_name: String,
    /// Apartment id.
    pub env_id: i64,
    /// Start room class names: `[human, assistant]`.
    pub init_rooms: [String; 2],
    /// The human's goal (`task_goal["0"]`).
    pub goal: Goal,
    /// The preprocessed initial graph, characters included.
    pub graph: SceneGraph,
}

/// A node's geometry: its box (when the file gives one) and its transform (when valid).
fn placement(bounds: Option<RawBox>, transform: Option<RawTransform>) -> Option<Placement> {
    let bounds = bounds.map(|b| SceneBox::new(b.center, b.size)).filter(SceneBox::is_valid)?;
    let transform = transform.and_then(|t| Transform::new(t.position, t.rotation));
    Some(Placement { bounds, transform })
}

const HOUSE_CLASSES: [&str; 3] = ["floor", "wall", "ceiling"];

fn field(path: &Path, field: impl Into<String>, msg: impl Into<String>) -> HouseholdError {
    HouseholdError::Field { path: path.to_path_buf(), field: field.into(), msg: msg.into() }
}

/// Read a file within [`crate::input::EPISODE`]'s limits, transparently gunzipping `.gz`.
fn read_text(path: &Path) -> Result<String, HouseholdError> {
    let bytes = crate::input::read_limited(path, crate::input::EPISODE)?;
    String::from_utf8(bytes).map_err(|_| field(path, "(file)", "not UTF-8 text"))
}

fn is_episode_file(p: &Path) -> bool {
    let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
    let lower = name.to_ascii_lowercase();
    let stem = lower.strip_suffix(".gz").unwrap_or(&lower);
    Path::new(stem).extension().is_some_and(|e| e == "json")
}

/// The episode files under `path`: the file itself, or a folder's `.json`/`.json.gz` files sorted by name.
pub fn episode_files(path: &Path) -> Result<Vec<PathBuf>, HouseholdError> {
    let meta = fs::metadata(path).map_err(|source| HouseholdError::Io { path: path.to_path_buf(), source })?;
    if !meta.is_dir() {
        // A file, or something that is none: loading it says which.
        return Ok(vec![path.to_path_buf()]);
    }
    let entries = fs::read_dir(path).map_err(|source| HouseholdError::Io { path: path.to_path_buf(), source })?;
    let mut files: Vec<PathBuf> =
        entries.filter_map(Result::ok).map(|e| e.path()).filter(|p| p.is_file() && is_episode_file(p)).collect();
    files.sort();
    if files.is_empty() {
        return Err(HouseholdError::Empty { path: path.to_path_buf() });
    }
    Ok(files)
}

/// Load every episode under `path` (a file or a folder).
pub fn load_episodes(path: &Path) -> Result<Vec<Episode>, HouseholdError> {
    episode_files(path)?.iter().map(|f| load_episode(f)).collect()
}

/// Load one episode file.
pub fn load_episode(path: &Path) -> Result<Episode, HouseholdError> {
    let text = read_text(path)?;
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("episode");
    let name = name.trim_end_matches(".gz").trim_end_matches(".json").to_string();
    parse_episode(&text, path, name)
}

fn parse_json<T: serde::de::DeserializeOwned>(text: &str, path: &Path) -> Result<T, HouseholdError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let value = serde_path_to_error::deserialize(&mut *de).map_err(|e| {
        let at = e.path().to_string();
        let inner = e.into_inner();
        let at = if at == "." || at.is_empty() { "(top level)".to_string() } else { at };
        field(path, at, format!("{inner}"))
    })?;
    de.end().map_err(|e| field(path, "(end)", format!("more after the JSON document: {e}")))?;
    Ok(value)
}

/// Parse an episode from JSON text; `path` is only used in error messages.
pub fn parse_episode(text: &str, path: &Path, name: String) -> Result<Episode, HouseholdError> {
    let raw: RawEpisode = parse_json(text, path)?;
    build_episode(raw, path, name)
}

/// Parse a bare scene graph (`{"nodes": [...], "edges": [...]}`), as in built-in apartments.
pub(crate) fn parse_graph_json(text: &str, path: &Path) -> Result<RawGraph, HouseholdError> {
    parse_json(text, path)
}

/// The episode `raw` (from `path`, named `name`), checked: two start rooms, a goal for the
/// human, every predicate satisfiable.
pub(crate) fn build_episode(raw: RawEpisode, path: &Path, name: String) -> Result<Episode, HouseholdError> {
    if raw.init_rooms.len() != 2 {
        return Err(field(path, "init_rooms", format!("expected 2 room names, found {}", raw.init_rooms.len())));
    }
    let graph = preprocess(raw.init_graph, path, &raw.init_rooms)?;
    let goal_map =
        raw.task_goal.get("0").ok_or_else(|| field(path, "task_goal", "missing the human's goal under key \"0\""))?;
    if goal_map.is_empty() {
        return Err(field(path, "task_goal.0", "the goal has no predicates"));
    }
    let mut goal = Vec::new();
    for (key, &count) in goal_map {
        let at = format!("task_goal.0.{key}");
        let pred = Predicate::parse(key, count).map_err(|e| field(path, &at, e.to_string()))?;
        check_satisfiable(&graph, &pred).map_err(|m| field(path, &at, m))?;
        goal.push(pred);
    }
    Ok(Episode {
        name,
        task_id: raw.task_id.unwrap_or(-1),
        task_name: raw.task_name,
        env_id: raw.env_id,
        init_rooms: [raw.init_rooms[0].clone(), raw.init_rooms[1].clone()],
        goal,
        graph,
    })
}

fn check_satisfiable(graph: &SceneGraph, pred: &Predicate) -> Result<(), String> {
    if pred.count == 0 {
        return Err("count must be at least 1".into());
    }
    let target = graph.node(pred.target).ok_or_else(|| format!("unknown target id {}", pred.target))?;
    let needed_property = match pred.relation {
        PlaceRelation::On => "SURFACES",
        PlaceRelation::Inside => "CONTAINERS",
    };
    if target.is_character() || target.is_room() || !target.has(needed_property) {
        return Err(format!("cannot be satisfied: target {target} has no {needed_property} property"));
    }
    if let Some(why) = unreachable(graph, target.id) {
        return Err(format!("cannot be satisfied: target {target} {why}"));
    }
    if pred.relation == PlaceRelation::Inside && target.is_closed() && !target.can_open() {
        return Err(format!("cannot be satisfied: target {target} is closed and cannot be opened"));
    }
    let candidates: Vec<&Node> =
        graph.nodes().iter().filter(|n| n.class_name == pred.class && n.is_grabbable() && n.id != target.id).collect();
    let lost: Vec<String> =
        candidates.iter().filter_map(|n| unreachable(graph, n.id).map(|why| format!("{n} {why}"))).collect();
    let available = candidates.len() - lost.len();
    if available < pred.count as usize {
        let why = if lost.is_empty() { String::new() } else { format!(" ({})", lost.join("; ")) };
        return Err(format!(
            "cannot be satisfied: needs {} grabbable {} that can be fetched but the graph has {available}{why}",
            pred.count, pred.class
        ));
    }
    Ok(())
}

/// Why node `id` can never be reached, if so: no room up its INSIDE chain (it lies nowhere, or
/// the chain loops), a loop of INSIDE edges above it, or a closed container above it that
/// cannot be opened.
fn unreachable(graph: &SceneGraph, id: NodeId) -> Option<String> {
    let holders = containers_above(graph, id);
    let mut sorted: Vec<NodeId> = holders.iter().copied().collect();
    sorted.sort_unstable();
    if let Some(p) = sorted.iter().find(|&&c| containers_above(graph, c).contains(&c)).and_then(|&c| graph.node(c)) {
        return Some(format!("is in a loop of INSIDE edges through {p}"));
    }
    if graph.room_of(id).is_none() {
        return Some("is in no room (no INSIDE edges lead to one)".into());
    }
    let sealed = sorted.iter().filter_map(|&c| graph.node(c)).find(|p| p.is_closed() && !p.can_open());
    sealed.map(|p| format!("is inside {p}, which is closed and cannot be opened"))
}

/// Every node other than a room that `id` is inside of, however deep.
fn containers_above(graph: &SceneGraph, id: NodeId) -> HashSet<NodeId> {
    let mut seen = HashSet::new();
    let mut todo = vec![id];
    while let Some(at) = todo.pop() {
        for parent in graph.targets(at, Relation::Inside) {
            if graph.node(parent).is_some_and(|p| !p.is_room()) && seen.insert(parent) {
                todo.push(parent);
            }
        }
    }
    seen
}

fn preprocess(raw: RawGraph, path: &Path, init_rooms: &[String]) -> Result<SceneGraph, HouseholdError> {
    let mut seen = HashSet::new();
    let mut nodes = Vec::new();
    let mut dropped = HashSet::new();
    for (i, n) in raw.nodes.into_iter().enumerate() {
        if !seen.insert(n.id) {
            return Err(field(path, format!("init_graph.nodes[{i}].id"), format!("duplicate node id {}", n.id)));
        }
        if HOUSE_CLASSES.contains(&n.class_name.to_lowercase().as_str()) || n.category == "Characters" {
            dropped.insert(n.id);
            continue;
        }
        if n.id == HUMAN_ID || n.id == ASSISTANT_ID {
            return Err(field(
                path,
                format!("init_graph.nodes[{i}].id"),
                format!("id {} is reserved for a character", n.id),
            ));
        }
        nodes.push(Node {
            id: n.id,
            category: n.category,
            class_name: n.class_name,
            prefab_name: n.prefab_name.unwrap_or_default(),
            properties: n.properties.into_iter().map(|p| p.to_uppercase()).collect(),
            states: n.states.into_iter().map(|s| s.to_uppercase()).collect(),
            placement: placement(n.bounding_box, n.obj_transform),
        });
    }
    let mut edges = Vec::new();
    for (i, e) in raw.edges.iter().enumerate() {
        let rel = Relation::parse(&e.relation_type).ok_or_else(|| {
            field(
                path,
                format!("init_graph.edges[{i}].relation_type"),
                format!("unknown relation `{}`", e.relation_type),
            )
        })?;
        for (end, id) in [("from_id", e.from_id), ("to_id", e.to_id)] {
            if !seen.contains(&id) {
                return Err(field(path, format!("init_graph.edges[{i}].{end}"), format!("unknown node id {id}")));
            }
        }
        if dropped.contains(&e.from_id) || dropped.contains(&e.to_id) {
            continue;
        }
        edges.push((e.from_id, rel, e.to_id));
    }
    let mut graph = SceneGraph::new(nodes);
    for &(f, r, t) in &edges {
        graph.add_edge(f, r, t);
    }
    keep_innermost_inside(&mut graph);

    for (k, (room, id)) in init_rooms.iter().zip([HUMAN_ID, ASSISTANT_ID]).enumerate() {
        let room_id = graph
            .nodes()
            .iter()
            .find(|n| n.is_room() && &n.class_name == room)
            .map(|n| n.id)
            .ok_or_else(|| field(path, format!("init_rooms[{k}]"), format!("no room `{room}` in the graph")))?;
        graph.push_node(Node {
            id,
            category: "Characters".into(),
            class_name: "character".into(),
            prefab_name: String::new(),
            properties: BTreeSet::new(),
            states: BTreeSet::new(),
            placement: None,
        });
        graph.add_edge(id, Relation::Inside, room_id);
    }
    Ok(graph)
}

/// INSIDE is stored transitively (object → container and → room): keep, for each node, only the
/// INSIDE parents that are not ancestors of another of its INSIDE parents.
fn keep_innermost_inside(graph: &mut SceneGraph) {
    let ids: Vec<NodeId> = graph.nodes().iter().map(|n| n.id).collect();
    let mut removals = Vec::new();
    for &id in &ids {
        let parents: Vec<NodeId> = graph.targets(id, Relation::Inside).collect();
        if parents.len() < 2 {
            continue;
        }
        for &p in &parents {
            let is_ancestor_of_other = parents.iter().any(|&q| q != p && inside_ancestors(graph, q).contains(&p));
            let is_room_beside_container = graph.node(p).is_some_and(Node::is_room)
                && parents.iter().any(|&q| q != p && !graph.node(q).is_some_and(Node::is_room));
            if is_ancestor_of_other || is_room_beside_container {
                removals.push((id, p));
            }
        }
    }
    for (id, p) in removals {
        graph.remove_edge(id, Relation::Inside, p);
    }
}

fn inside_ancestors(graph: &SceneGraph, id: NodeId) -> Vec<NodeId> {
    let mut out = Vec::new();
    let mut frontier = vec![id];
    while let Some(n) = frontier.pop() {
        for p in graph.targets(n, Relation::Inside) {
            if !out.contains(&p) && out.len() < 64 {
                out.push(p);
                frontier.push(p);
            }
        }
    }
    out
}
