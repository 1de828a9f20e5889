//! Scripted Overcooked play for tests: each agent works through a list of cells to interact
//! with, walking there by a shortest route and retrying an interaction (waiting) until it does
//! something. Not a planner: the lists are written by hand.

use goma_envs::overcooked::{Action, Event, Kitchen, Pos};

/// Parse `"UUL.R"`-style action strings (`U D L R S .`).
pub fn actions(s: &str) -> Vec<goma_envs::overcooked::Action> {
    s.chars().filter(|c| !c.is_whitespace()).map(|c| Action::from_char(c).expect("action letter")).collect()
}

fn acted(events: &[Event], agent: usize) -> bool {
    events.iter().any(|e| match *e {
        Event::Picked { agent: a, .. }
        | Event::Put { agent: a, .. }
        | Event::Chopped { agent: a, .. }
        | Event::Merged { agent: a, .. }
        | Event::Delivered { agent: a, .. } => a == agent,
        _ => false,
    })
}

/// One scripted interaction.
#[derive(Debug, Clone, Copy)]
pub enum Task {
    /// Walk to the cell and interact with it (retrying until something happens).
    Do(u16, u16),
    /// Like `Do`, but wait next to the cell until a finished (not cooking) object stands there:
    /// a hand-over from the other room, or a pot that is still cooking.
    Take(u16, u16),
}

impl Task {
    fn pos(self) -> Pos {
        match self {
            Task::Do(x, y) | Task::Take(x, y) => Pos::new(x, y),
        }
    }
}

/// Run until every agent has done every interaction of its list (or the episode ends); returns
/// the kitchen's step count. Panics if a target cannot be reached.
pub fn run_targets(k: &mut Kitchen, targets: &[Vec<Task>]) -> u16 {
    let n = k.num_agents();
    let mut next = vec![0usize; n];
    while !k.is_done() && (0..n).any(|i| next[i] < targets.get(i).map_or(0, Vec::len)) {
        let mut acts = vec![Action::Stay; n];
        let mut interacting = vec![false; n];
        for i in 0..n {
            let Some(&task) = targets.get(i).and_then(|l| l.get(next[i])) else { continue };
            let t = task.pos();
            let route =
                k.layout().route(k.agents()[i].pos, t).unwrap_or_else(|| panic!("agent {i} cannot reach {t}\n{k}"));
            let ready = match task {
                Task::Do(..) => true,
                Task::Take(..) => k.object_at(t).is_some_and(|o| !o.is_cooking()),
            };
            if route.len() == 1 && !ready {
                continue;
            }
            acts[i] = route[0];
            interacting[i] = route.len() == 1;
        }
        let out = k.step(&acts);
        for i in 0..n {
            if interacting[i] && acted(&out.events, i) {
                next[i] += 1;
            }
        }
    }
    k.step_count()
}
