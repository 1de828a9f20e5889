//! Rooms: the parts of a kitchen an agent can walk around in and see.
//!
//! A room is a connected component (4-neighbourhood) of walkable cells: floor, plus doors when
//! they are open (an agent playing alone). A non-walkable cell belongs to every room whose floor
//! touches one of its sides; a cell in two rooms is a pass-through (shared) counter, the only
//! way to hand things from one room to the other. A cell touching no floor belongs to no room.
//! Rooms are numbered in reading order of their first floor cell.

use std::collections::VecDeque;

use super::level::{CellKind, Level, Pos};

/// The rooms of a level, for doors open (solo play) or closed (team play).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rooms {
    width: u16,
    doors_open: bool,
    walkable: Vec<bool>,
    floor_room: Vec<Option<usize>>,
    of_cell: Vec<Vec<usize>>,
    cells_of: Vec<Vec<Pos>>,
    shared: Vec<Pos>,
}

impl Rooms {
    /// The rooms of `level`; doors count as floor when `doors_open`.
    pub fn new(level: &Level, doors_open: bool) -> Self {
        let n = level.cells().len();
        let walkable: Vec<bool> =
            level.cells().iter().map(|&k| k == CellKind::Floor || (doors_open && k == CellKind::Door)).collect();
        let mut floor_room = vec![None; n];
        let mut rooms = 0;
        let mut queue = VecDeque::new();
        for start in 0..n {
            if !walkable[start] || floor_room[start].is_some() {
                continue;
            }
            floor_room[start] = Some(rooms);
            queue.push_back(level.pos_of(start));
            while let Some(p) = queue.pop_front() {
                for q in p.neighbours() {
                    if let Some(j) = level.index(q) {
                        if walkable[j] && floor_room[j].is_none() {
                            floor_room[j] = Some(rooms);
                            queue.push_back(q);
                        }
                    }
                }
            }
            rooms += 1;
        }
        let mut of_cell = vec![Vec::new(); n];
        let mut cells_of = vec![Vec::new(); rooms];
        for i in 0..n {
            let p = level.pos_of(i);
            let mut mine: Vec<usize> = match floor_room[i] {
                Some(r) => vec![r],
                None => p.neighbours().filter_map(|q| level.index(q).and_then(|j| floor_room[j])).collect(),
            };
            mine.sort_unstable();
            mine.dedup();
            for &r in &mine {
                cells_of[r].push(p);
            }
            of_cell[i] = mine;
        }
        let shared = (0..n).filter(|&i| of_cell[i].len() > 1).map(|i| level.pos_of(i)).collect();
        Self { width: level.width(), doors_open, walkable, floor_room, of_cell, cells_of, shared }
    }

    fn idx(&self, pos: Pos) -> Option<usize> {
        let h = self.walkable.len() / usize::from(self.width.max(1));
        (pos.x < self.width && usize::from(pos.y) < h)
            .then(|| usize::from(pos.y) * usize::from(self.width) + usize::from(pos.x))
    }

    /// Whether doors are open (solo play).
    pub fn doors_open(&self) -> bool {
        self.doors_open
    }

    /// Number of rooms.
    pub fn count(&self) -> usize {
        self.cells_of.len()
    }

    /// Whether an agent can stand on `pos` (floor, or an open door).
    pub fn is_walkable(&self, pos: Pos) -> bool {
        self.idx(pos).is_some_and(|i| self.walkable[i])
    }

    /// The room of a walkable cell; `None` for other cells and off the grid.
    pub fn room_of_floor(&self, pos: Pos) -> Option<usize> {
        self.idx(pos).and_then(|i| self.floor_room[i])
    }

    /// The rooms a cell belongs to, ascending: one for a walkable cell, any number for the rest.
    pub fn rooms_of(&self, pos: Pos) -> &[usize] {
        self.idx(pos).map_or(&[], |i| &self.of_cell[i])
    }

    /// Whether `pos` belongs to room `room`.
    pub fn in_room(&self, pos: Pos, room: usize) -> bool {
        self.rooms_of(pos).contains(&room)
    }

    /// Every cell of room `room` (its floor and the cells touching it), in reading order; empty
    /// for a room that does not exist.
    pub fn cells(&self, room: usize) -> &[Pos] {
        self.cells_of.get(room).map_or(&[], Vec::as_slice)
    }

    /// The cells in more than one room (pass-through counters), in reading order.
    pub fn shared(&self) -> &[Pos] {
        &self.shared
    }

    /// Whether `pos` is in more than one room.
    pub fn is_shared(&self, pos: Pos) -> bool {
        self.rooms_of(pos).len() > 1
    }
}

/// Per cell of `level` (row-major): whether it is floor that is not a cut vertex of its room,
/// so that an agent standing there leaves the rest of the room's floor connected.
pub(crate) fn quiet_cells(level: &Level, rooms: &Rooms) -> Vec<bool> {
    let cut = cut_vertices(level, rooms);
    (0..level.cells().len()).map(|i| rooms.is_walkable(level.pos_of(i)) && !cut[i]).collect()
}

/// The cut vertices of the floor graph (4-neighbourhood), by an iterative depth-first search
/// with low points.
fn cut_vertices(level: &Level, rooms: &Rooms) -> Vec<bool> {
    let n = level.cells().len();
    let walkable = |i: usize| rooms.is_walkable(level.pos_of(i));
    let next_to = |i: usize| -> Vec<usize> {
        level.pos_of(i).neighbours().filter_map(|q| level.index(q)).filter(|&j| walkable(j)).collect()
    };
    // Discovery time (0 = not yet seen) and low point of every cell.
    let (mut found, mut low, mut cut) = (vec![0usize; n], vec![0usize; n], vec![false; n]);
    let mut time = 0;
    for root in (0..n).filter(|&i| walkable(i)) {
        if found[root] != 0 {
            continue;
        }
        time += 1;
        (found[root], low[root]) = (time, time);
        let mut children = 0;
        let mut stack = vec![(root, usize::MAX, next_to(root), 0usize)];
        while let Some((v, parent, around, k)) = stack.last_mut() {
            let (v, parent) = (*v, *parent);
            if let Some(&w) = around.get(*k) {
                *k += 1;
                if found[w] == 0 {
                    time += 1;
                    (found[w], low[w]) = (time, time);
                    children += usize::from(v == root);
                    stack.push((w, v, next_to(w), 0));
                } else if w != parent {
                    low[v] = low[v].min(found[w]);
                }
                continue;
            }
            stack.pop();
            if let Some(&(u, ..)) = stack.last() {
                low[u] = low[u].min(low[v]);
                if u != root && low[v] >= found[u] {
                    cut[u] = true;
                }
            }
        }
        cut[root] = children > 1;
    }
    cut
}
