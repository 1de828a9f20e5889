//! Running a VirtualHome script as character 1 and reporting, after each line, the fields of the
//! reference executor's trace: `action`, `success`, `error`, `char1_out_edges`,
//! `obj_out_edges` and `states` (of every node the script names).

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use super::executor::{execute, ScriptLine};
use super::graph::{NodeId, SceneGraph, HUMAN_ID};
use crate::household::error::HouseholdError;

/// One record per script line.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScriptRecord {
    /// The line as written.
    pub action: String,
    /// Whether it executed.
    pub success: bool,
    /// The executor's message ("" on success).
    pub error: String,
    /// Character 1's out-edges as `[relation, to_id]`, sorted.
    pub char1_out_edges: Vec<(String, NodeId)>,
    /// Out-edges of every node the script names, keyed by id.
    pub obj_out_edges: BTreeMap<String, Vec<(String, NodeId)>>,
    /// States of every node the script names, keyed by id.
    pub states: BTreeMap<String, Vec<String>>,
}

/// Read (a regular file within [`crate::input::SCRIPT`]) and parse the script file `path`.
pub fn load_script(path: &Path) -> Result<Vec<ScriptLine>, HouseholdError> {
    let bytes = crate::input::read_limited(path, crate::input::SCRIPT)?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let valid = std::str::from_utf8(&e.as_bytes()[..e.utf8_error().valid_up_to()]).unwrap_or_default();
        let line = valid.matches('\n').count() + 1;
        HouseholdError::Script { path: path.to_path_buf(), line, msg: "not UTF-8 text".into() }
    })?;
    parse_script(&text, path)
}

/// Parse a script file: one action a line; blank lines and `#` comments are skipped.
pub fn parse_script(text: &str, path: &Path) -> Result<Vec<ScriptLine>, HouseholdError> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        out.push(ScriptLine::parse(t).map_err(|e| HouseholdError::Script {
            path: path.to_path_buf(),
            line: i + 1,
            msg: e.to_string(),
        })?);
    }
    Ok(out)
}

fn out_edges(graph: &SceneGraph, id: NodeId) -> Vec<(String, NodeId)> {
    graph.out_edges(id).map(|(r, t)| (r.name().to_string(), t)).collect()
}

/// Execute `lines` as character 1 on `graph`, one record per line (a failed line changes nothing).
pub fn run_script(graph: &mut SceneGraph, lines: &[ScriptLine]) -> Vec<ScriptRecord> {
    let mut named: Vec<NodeId> = Vec::new();
    for l in lines {
        for a in &l.args {
            if !named.contains(&a.id) && graph.contains(a.id) {
                named.push(a.id);
            }
        }
    }
    lines
        .iter()
        .map(|line| {
            let result = execute(graph, HUMAN_ID, line);
            let obj_out_edges = named.iter().map(|&id| (id.to_string(), out_edges(graph, id))).collect();
            let states = named
                .iter()
                .map(|&id| {
                    (id.to_string(), graph.node(id).map(|n| n.states.iter().cloned().collect()).unwrap_or_default())
                })
                .collect();
            ScriptRecord {
                action: line.to_string(),
                success: result.is_ok(),
                error: result.err().map(|e| e.to_string()).unwrap_or_default(),
                char1_out_edges: out_edges(graph, HUMAN_ID),
                obj_out_edges,
                states,
            }
        })
        .collect()
}
