//! A* search with no graph type: a start node, a successor closure returning `(node, cost)`
//! pairs, an admissible heuristic and a goal predicate.
//!
//! Costs may be floats: the open list orders entries with [`Cost`]'s `PartialOrd` and breaks ties
//! by insertion order, so the search is deterministic for a deterministic successor function.

use std::cmp::Ordering;
use std::collections::hash_map::Entry;
use std::collections::{BinaryHeap, HashMap};
use std::hash::{BuildHasherDefault, Hash, Hasher};
use std::ops::Add;

/// A small, fast, deterministic hasher for search nodes (multiply-rotate, as in rustc's Fx):
/// the one the searches' node maps use, for callers that hash nodes themselves.
#[derive(Debug, Default, Clone, Copy)]
pub struct NodeHasher(u64);

impl Hasher for NodeHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut buf = [0u8; 8];
            buf[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(buf));
        }
    }
    fn write_u64(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(5) ^ i).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_u32(&mut self, i: u32) {
        self.write_u64(u64::from(i));
    }
    fn write_u8(&mut self, i: u8) {
        self.write_u64(u64::from(i));
    }
    fn write_u16(&mut self, i: u16) {
        self.write_u64(u64::from(i));
    }
    fn write_usize(&mut self, i: usize) {
        self.write_u64(i as u64);
    }
}

type NodeMap<N> = HashMap<N, usize, BuildHasherDefault<NodeHasher>>;

/// What a path cost must support: ordering, addition and a zero (`Default`).
pub trait Cost: PartialOrd + Add<Output = Self> + Copy + Default {}
impl<T: PartialOrd + Add<Output = T> + Copy + Default> Cost for T {}

/// How much work a search may do before it gives up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SearchLimit {
    /// Maximum number of node expansions.
    pub max_expansions: usize,
}

/// An open-list entry: smallest `f` first, then highest `g` (deeper), then oldest.
struct Scored<C> {
    f: C,
    g: C,
    order: usize,
    index: usize,
}

impl<C: PartialOrd> PartialEq for Scored<C> {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl<C: PartialOrd> Eq for Scored<C> {}
impl<C: PartialOrd> PartialOrd for Scored<C> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl<C: PartialOrd> Ord for Scored<C> {
    fn cmp(&self, other: &Self) -> Ordering {
        // BinaryHeap is a max-heap: "greater" means "pop first".
        let by_f = other.f.partial_cmp(&self.f).unwrap_or(Ordering::Equal);
        let by_g = self.g.partial_cmp(&other.g).unwrap_or(Ordering::Equal);
        by_f.then(by_g).then_with(|| other.order.cmp(&self.order))
    }
}

/// Shortest path from `start` to a node satisfying `success`.
///
/// Returns the path (start first) and its cost, or `None` when no goal is reachable.
///
/// ```
/// use goma_core::astar;
/// // Walk on a line from 1 to 4, each step costs 1.
/// let (path, cost) = astar(&1, |&n| vec![(n + 1, 1u32), (n - 1, 1)], |&n| 4u32.abs_diff(n), |&n| n == 4).unwrap();
/// assert_eq!(path, vec![1, 2, 3, 4]);
/// assert_eq!(cost, 3);
/// ```
pub fn astar<N, C, FN, IN, FH, FS>(start: &N, successors: FN, heuristic: FH, success: FS) -> Option<(Vec<N>, C)>
where
    N: Eq + Hash + Clone,
    C: Cost,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = (N, C)>,
    FH: FnMut(&N) -> C,
    FS: FnMut(&N) -> bool,
{
    astar_limited(start, successors, heuristic, success, SearchLimit { max_expansions: usize::MAX }).ok().flatten()
}

/// [`astar`] with a bound on the work done: `Err(best)` when the limit was reached first, where
/// `best` is the path to the expanded node with the lowest heuristic (a useful partial plan).
#[allow(clippy::type_complexity)]
pub fn astar_limited<N, C, FN, IN, FH, FS>(
    start: &N,
    mut successors: FN,
    mut heuristic: FH,
    mut success: FS,
    limit: SearchLimit,
) -> Result<Option<(Vec<N>, C)>, (Vec<N>, C)>
where
    N: Eq + Hash + Clone,
    C: Cost,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = (N, C)>,
    FH: FnMut(&N) -> C,
    FS: FnMut(&N) -> bool,
{
    // nodes[i] = (node, parent index, best g)
    let mut nodes: Vec<(N, usize, C)> = vec![(start.clone(), usize::MAX, C::default())];
    let mut index: NodeMap<N> = NodeMap::default();
    index.insert(start.clone(), 0);
    let mut open = BinaryHeap::new();
    let h0 = heuristic(start);
    open.push(Scored { f: h0, g: C::default(), order: 0, index: 0 });
    let mut order = 1usize;
    let mut expansions = 0usize;
    let mut best_partial: (usize, C) = (0, h0);

    while let Some(Scored { g, index: i, .. }) = open.pop() {
        if g > nodes[i].2 {
            continue; // stale entry
        }
        if success(&nodes[i].0) {
            return Ok(Some((reconstruct(&nodes, i), g)));
        }
        expansions += 1;
        if expansions > limit.max_expansions {
            let (bi, _) = best_partial;
            return Err((reconstruct(&nodes, bi), nodes[bi].2));
        }
        let current = nodes[i].0.clone();
        for (next, step) in successors(&current) {
            let ng = g + step;
            let ni = match index.entry(next) {
                Entry::Vacant(e) => {
                    let ni = nodes.len();
                    nodes.push((e.key().clone(), i, ng));
                    e.insert(ni);
                    ni
                }
                Entry::Occupied(e) => {
                    let ni = *e.get();
                    if ng < nodes[ni].2 {
                        nodes[ni].1 = i;
                        nodes[ni].2 = ng;
                        ni
                    } else {
                        continue;
                    }
                }
            };
            let h = heuristic(&nodes[ni].0);
            if h < best_partial.1 {
                best_partial = (ni, h);
            }
            open.push(Scored { f: ng + h, g: ng, order, index: ni });
            order += 1;
        }
    }
    Ok(None)
}

fn reconstruct<N: Clone, C>(nodes: &[(N, usize, C)], mut i: usize) -> Vec<N> {
    let mut path = vec![nodes[i].0.clone()];
    while nodes[i].1 != usize::MAX {
        i = nodes[i].1;
        path.push(nodes[i].0.clone());
    }
    path.reverse();
    path
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_shortest_path_with_float_costs() {
        // 5x5 grid, diagonal moves cost sqrt(2); a wall at x=2 except y=4.
        let wall = |x: i32, y: i32| x == 2 && y != 4;
        let succ = |&(x, y): &(i32, i32)| {
            let mut v = Vec::new();
            for dx in -1..=1 {
                for dy in -1..=1 {
                    if (dx, dy) == (0, 0) {
                        continue;
                    }
                    let (nx, ny) = (x + dx, y + dy);
                    if (0..5).contains(&nx) && (0..5).contains(&ny) && !wall(nx, ny) {
                        let c = if dx != 0 && dy != 0 { std::f64::consts::SQRT_2 } else { 1.0 };
                        v.push(((nx, ny), c));
                    }
                }
            }
            v
        };
        let (path, cost) =
            astar(&(0, 0), succ, |&(x, y)| f64::from((4 - x).abs().max((0 - y).abs())), |&p| p == (4, 0)).unwrap();
        assert_eq!(path.first(), Some(&(0, 0)));
        assert_eq!(path.last(), Some(&(4, 0)));
        assert!(path.iter().all(|&(x, y)| !wall(x, y)));
        // Must go around through y=4: 0,0 -> ... -> 2,4 -> ... -> 4,0
        assert!(path.contains(&(2, 4)));
        // Optimal detour: two diagonals and two straight moves on each side of the wall.
        assert!((cost - (4.0 + 4.0 * std::f64::consts::SQRT_2)).abs() < 1e-9, "cost {cost}");
    }

    #[test]
    fn unreachable_goal_is_none() {
        let r = astar(&0u8, |&n| if n < 5 { vec![(n + 1, 1u32)] } else { vec![] }, |_| 0, |&n| n == 9);
        assert!(r.is_none());
    }

    #[test]
    fn limit_returns_best_partial_path() {
        let r = astar_limited(
            &0i64,
            |&n| vec![(n + 1, 1i64)],
            |&n| 1000 - n,
            |&n| n == 1000,
            SearchLimit { max_expansions: 10 },
        );
        let (partial, _) = r.unwrap_err();
        assert_eq!(partial[0], 0);
        assert!(partial.len() > 5);
    }

    #[test]
    fn deterministic_tie_breaking() {
        let run = || {
            astar(&(0u8, 0u8), |&(x, y)| vec![((x + 1, y), 1u32), ((x, y + 1), 1u32)], |_| 0, |&p| p == (3, 3)).unwrap()
        };
        assert_eq!(run(), run());
    }
}
