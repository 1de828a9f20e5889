//! What one agent sees: the cells of its own room (its floor and every cell touching it,
//! pass-through counters included), the objects on them and the agents standing there with what
//! they hold. Nothing of another room is visible: its progress must be told.

use super::kitchen::{Agent, Kitchen};
use super::level::Pos;
use super::object::Object;

/// One agent's view of the kitchen at one step.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Observation {
    /// The observing agent.
    pub agent: usize,
    /// The kitchen's step count.
    pub step: u16,
    /// The observer's room.
    pub room: usize,
    /// The visible cells, in reading order.
    pub cells: Vec<Pos>,
    /// The objects on visible cells, in reading order.
    pub objects: Vec<(Pos, Object)>,
    /// The visible agents (the observer included) as `(index, agent)`, by index.
    pub agents: Vec<(usize, Agent)>,
}

impl Observation {
    /// Whether the cell is visible.
    pub fn sees(&self, pos: Pos) -> bool {
        self.cells.binary_search(&pos).is_ok()
    }

    /// The object seen on `pos`; `None` if there is none or the cell is not visible.
    pub fn object_at(&self, pos: Pos) -> Option<&Object> {
        self.objects.binary_search_by_key(&pos, |(p, _)| *p).ok().map(|i| &self.objects[i].1)
    }

    /// Agent `agent` as seen, if it is visible.
    pub fn agent(&self, agent: usize) -> Option<&Agent> {
        self.agents.iter().find(|(i, _)| *i == agent).map(|(_, a)| a)
    }

    /// What the observer holds.
    pub fn holding(&self) -> Option<Object> {
        self.agent(self.agent).and_then(|a| a.holding)
    }
}

impl Kitchen {
    /// What agent `agent` observes now.
    ///
    /// # Panics
    /// If there is no such agent.
    pub fn observe(&self, agent: usize) -> Observation {
        let room = self.room_of_agent(agent);
        let rooms = self.rooms();
        let cells = rooms.cells(room).to_vec();
        let objects = self.objects().iter().filter(|(p, _)| rooms.in_room(*p, room)).copied().collect();
        let agents = self
            .agents()
            .iter()
            .enumerate()
            .filter(|(i, a)| *i == agent || rooms.in_room(a.pos, room))
            .map(|(i, a)| (i, *a))
            .collect();
        Observation { agent, step: self.step_count(), room, cells, objects, agents }
    }
}
