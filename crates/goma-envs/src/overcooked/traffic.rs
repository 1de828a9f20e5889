//! Agents sharing a room: walking around each other and giving way.
//!
//! In the paper's kitchens every agent has a room of its own. gym-cooking's partial and open
//! dividers, and any level whose agents start in one room, put several agents on one floor,
//! where planners that ignore each other block a gap in a divider forever. An agent that shares
//! its room with others (its *mates*) follows these rules, all decided from what it sees in its
//! room; priority goes by seat, seat 0 first.
//!
//! 1. It walks around the cells its mates stand on, and the cells mates of higher priority
//!    step into next (as it predicts them: their planner with the default context).
//! 2. **In the way** — a mate of higher priority next to it could reach its goal but for this
//!    agent's cell (its goal as this agent predicts it from the room: the planner's intent with
//!    the default context) — it parks. An idle agent gives way to every mate so.
//! 3. **Blocked** — its own goal reachable only through a mate's cell — it parks when a mate of
//!    higher priority blocks it and waits while only mates of lower priority do (they move on
//!    or give way).
//! 4. **Idle** — nothing to do, or waiting to start a hot item — it parks.
//! 5. **Parking**: it walks to the nearest cell where standing blocks nobody and stays there:
//!    not a cut vertex of the room's floor (`KitchenLayout::is_quiet`), not the only floor beside a
//!    station or an object, and not in a mate's predicted way. If there is none, it waits.
//! 6. **Bumped** — its move collided last step with the move of a mate of higher priority
//!    ([`bumped`]) — it stays one step, so the two do not try the same cell again and again.
//!
//! An agent alone in its room is never affected: the paper's kitchens play exactly as before.
//! A team of two whose kitchen is one room plans together instead ([`super::joint::together`]);
//! these rules remain the planner's where agents share one room of several, and in what the
//! planner predicts of an agent (GOMA's picture of the human's next action).

use super::kitchen::{Event, Kitchen, KitchenLayout};
use super::level::{CellKind, Pos};
use super::planner::{action_values, best_action, intent, Ctx, Intent};
use super::work::WorkSplit;

/// Whether `seat`'s move collided, in the step that produced `events`, with a move of an agent
/// of higher priority (a lower seat).
pub fn bumped(events: &[Event], seat: usize) -> bool {
    events.iter().any(|e| matches!(e, Event::Collision { agents: [a, b], .. } if *b == seat && *a < seat))
}

/// The seats of the other agents in `seat`'s room (its mates), ascending.
pub(crate) fn mates(kitchen: &Kitchen, seat: usize) -> Vec<usize> {
    let room = kitchen.room_of_agent(seat);
    (0..kitchen.num_agents()).filter(|&s| s != seat && kitchen.room_of_agent(s) == room).collect()
}

/// The cells `seat` walks around ([`super::planner::action_values`]): its mates' cells, and
/// the cell each mate of higher priority is predicted to step into; empty alone in a room.
pub(crate) fn keep_clear(kitchen: &Kitchen, plan: &WorkSplit, seat: usize) -> Vec<Pos> {
    let mut cells = Vec::new();
    for s in mates(kitchen, seat) {
        let at = kitchen.agents()[s].pos;
        cells.push(at);
        if s < seat {
            let next = best_action(&action_values(kitchen, plan, s, &Ctx::default())).target(at);
            cells.extend(next.filter(|&p| p != at && kitchen.layout().is_walkable(p)));
        }
    }
    cells
}

/// The floor cells an agent with `intent` walks to (beside its target, or its standing cell);
/// none when it waits.
fn goal_cells(layout: &KitchenLayout, intent: Intent) -> Vec<Pos> {
    match intent {
        Intent::Interact { target } => target.neighbours().filter(|&q| layout.is_walkable(q)).collect(),
        Intent::Stand { cell } => vec![cell],
        Intent::Gate { .. } | Intent::Wait => Vec::new(),
    }
}

/// Whether any of `goals` is reachable from `from` around the cells of `blocked`.
fn reachable(layout: &KitchenLayout, from: Pos, goals: &[Pos], blocked: &[Pos]) -> bool {
    let dist = layout.distances_avoiding(from, blocked);
    goals.iter().any(|&g| !blocked.contains(&g) && layout.level().index(g).is_some_and(|i| dist[i].is_some()))
}

/// A mate as the agent sees it: seat, cell, and the goal it predicts for it.
struct Mate {
    seat: usize,
    pos: Pos,
    goals: Vec<Pos>,
}

impl Mate {
    /// Whether a body on `cell` keeps this mate from its goal.
    fn kept_from_goal(&self, layout: &KitchenLayout, cell: Pos) -> bool {
        !self.goals.is_empty()
            && !self.goals.contains(&self.pos)
            && reachable(layout, self.pos, &self.goals, &[])
            && !reachable(layout, self.pos, &self.goals, &[cell])
    }
}

/// How `intent` of `seat` changes for the mates in its room (see the module's rules); `bumped`
/// from [`bumped`].
pub(crate) fn steer(kitchen: &Kitchen, plan: &WorkSplit, seat: usize, intent_now: Intent, bumped: bool) -> Intent {
    let layout = kitchen.layout();
    let me = kitchen.agents()[seat].pos;
    let mates: Vec<Mate> = mates(kitchen, seat)
        .into_iter()
        .map(|s| Mate {
            seat: s,
            pos: kitchen.agents()[s].pos,
            goals: goal_cells(layout, intent(kitchen, plan, s, &Ctx::default())),
        })
        .collect();
    if mates.is_empty() {
        return intent_now;
    }
    if bumped {
        return Intent::Wait;
    }
    let goals = goal_cells(layout, intent_now);
    let idle = goals.is_empty() || intent_now == (Intent::Stand { cell: me });
    let yields_to = |m: &Mate| idle || m.seat < seat;
    let in_way = |m: &Mate| m.pos.manhattan(me) == 1 && m.kept_from_goal(layout, me);
    if mates.iter().any(|m| yields_to(m) && in_way(m)) || (idle && !parkable(kitchen, &mates, me)) {
        return park(kitchen, &mates, me);
    }
    let cells: Vec<Pos> = mates.iter().map(|m| m.pos).collect();
    if idle || reachable(layout, me, &goals, &cells) || !reachable(layout, me, &goals, &[]) {
        return intent_now;
    }
    let lower: Vec<Pos> = mates.iter().filter(|m| m.seat > seat).map(|m| m.pos).collect();
    if reachable(layout, me, &goals, &lower) {
        park(kitchen, &mates, me)
    } else {
        Intent::Wait
    }
}

/// Whether standing on `cell` blocks nobody: a quiet cell, not the only floor beside a station
/// or an object, and not in a mate's way.
fn parkable(kitchen: &Kitchen, mates: &[Mate], cell: Pos) -> bool {
    let layout = kitchen.layout();
    let sole_access = cell.neighbours().any(|x| {
        let matters =
            layout.kind(x).is_some_and(|k| matches!(k, CellKind::CuttingBoard | CellKind::Stove | CellKind::Delivery))
                || kitchen.object_at(x).is_some();
        matters && !layout.is_walkable(x) && x.neighbours().filter(|&q| layout.is_walkable(q)).count() == 1
    });
    layout.is_quiet(cell) && !sole_access && mates.iter().all(|m| m.pos != cell && !m.kept_from_goal(layout, cell))
}

/// Stand on the nearest parkable cell reachable around the mates ([`Intent::Wait`] when the
/// agent is on one already, or there is none).
fn park(kitchen: &Kitchen, mates: &[Mate], me: Pos) -> Intent {
    let layout = kitchen.layout();
    let cells: Vec<Pos> = mates.iter().map(|m| m.pos).collect();
    let dist = layout.distances_avoiding(me, &cells);
    let mut options: Vec<(u16, Pos)> =
        (0..dist.len()).filter_map(|i| dist[i].map(|d| (d, layout.level().pos_of(i)))).collect();
    options.sort_unstable();
    match options.into_iter().find(|&(_, p)| parkable(kitchen, mates, p)) {
        Some((_, cell)) if cell != me => Intent::Stand { cell },
        _ => Intent::Wait,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::overcooked::kitchen::CollisionKind;
    use crate::overcooked::level::Level;
    use crate::overcooked::rooms::{quiet_cells, Rooms};

    fn level(grid: &str) -> Level {
        Level::parse(&format!("{grid}\n\nSimpleTomato\n\n1 1\n5 1\n"), "t").unwrap()
    }

    #[test]
    fn the_gap_in_a_divider_and_the_cells_beside_it_are_not_quiet_and_an_open_floor_is() {
        // A divider at x = 3 with one gap at (3, 1).
        let l = level("---t---\n/     -\n*  -  p\n-------");
        let quiet = quiet_cells(&l, &Rooms::new(&l, false));
        let at = |x, y| quiet[l.index(Pos::new(x, y)).unwrap()];
        assert!(!at(3, 1) && !at(2, 1) && !at(4, 1), "the gap and its two mouths cut the room");
        assert!(at(1, 1) && at(1, 2) && at(5, 2));
        assert!(!at(0, 1), "a board is no floor");
        let open = level("---t---\n/     -\n*     p\n-------");
        let quiet = quiet_cells(&open, &Rooms::new(&open, false));
        assert!((1..6).all(|x| quiet[open.index(Pos::new(x, 1)).unwrap()]));
    }

    #[test]
    fn only_a_collision_with_a_lower_seat_bumps() {
        let hit = |a, b| [Event::Collision { agents: [a, b], kind: CollisionKind::SameCell }];
        assert!(bumped(&hit(0, 1), 1));
        assert!(!bumped(&hit(0, 1), 0), "seat 0 has priority and goes on");
        assert!(!bumped(&hit(1, 2), 0) && !bumped(&[], 1));
    }
}
