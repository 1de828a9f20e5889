//! The household goal space: the paper's four goal types (Table II) as templates, instantiated
//! over the apartment's target furniture and object counts, and conditioned on what the human
//! asked for.

use serde::Serialize;

use super::{Goal, PlaceRelation, Predicate};
use crate::household::graph::SceneGraph;

/// A goal type: relation, possible target classes, and the object classes it may ask for, each
/// with the prior probability that a goal of this type includes it.
#[derive(Debug, Clone, Serialize)]
pub struct GoalTemplate {
    /// WAH task name.
    pub task_name: &'static str,
    /// ON or INSIDE.
    pub relation: PlaceRelation,
    /// Classes of furniture the objects go to.
    pub targets: &'static [&'static str],
    /// Object classes with their prior probability of being part of the goal.
    pub slots: &'static [(&'static str, f64)],
}

/// The four goal types of the paper.
pub const TEMPLATES: [GoalTemplate; 4] = [
    GoalTemplate {
        task_name: "setup_table",
        relation: PlaceRelation::On,
        targets: &["kitchentable", "coffeetable"],
        slots: &[("plate", 0.9), ("cutleryfork", 0.9), ("waterglass", 0.5), ("wineglass", 0.5)],
    },
    GoalTemplate {
        task_name: "put_fridge",
        relation: PlaceRelation::Inside,
        targets: &["fridge", "cabinet"],
        slots: &[("apple", 0.5), ("salmon", 0.5), ("pudding", 0.5), ("cupcake", 0.5)],
    },
    GoalTemplate {
        task_name: "prepare_food",
        relation: PlaceRelation::On,
        targets: &["kitchentable", "coffeetable"],
        slots: &[("apple", 0.5), ("salmon", 0.5), ("pudding", 0.5), ("cupcake", 0.5)],
    },
    GoalTemplate {
        task_name: "put_dishwasher",
        relation: PlaceRelation::Inside,
        targets: &["dishwasher"],
        slots: &[("plate", 0.5), ("cutleryfork", 0.5), ("waterglass", 0.5), ("wineglass", 0.5)],
    },
];

/// Every object class any goal type mentions.
pub fn goal_classes() -> Vec<String> {
    let mut v: Vec<String> = TEMPLATES.iter().flat_map(|t| t.slots.iter().map(|(c, _)| (*c).to_string())).collect();
    v.sort();
    v.dedup();
    v
}

/// Largest count a hypothesis gives one class.
pub const MAX_COUNT: u32 = 6;

/// Prior weight of a count: the paper's tasks ask for one to three objects of a class ("set the
/// table for two"), more only rarely, so counts above three weigh a fifth as much.
pub fn count_weight(count: u32) -> f64 {
    if count <= 3 {
        1.0
    } else {
        0.2
    }
}

/// Every predicate a goal hypothesis of `graph`'s apartment may hold: per goal type, each
/// target node of its classes, each object class it asks for and each count from 1 to what the
/// apartment supplies (at most [`MAX_COUNT`]), sorted. What a help request can name.
pub fn predicate_alphabet(graph: &SceneGraph) -> Vec<Predicate> {
    let available =
        |class: &str| graph.nodes().iter().filter(|n| n.is_grabbable() && n.class_name == class).count() as u32;
    let mut out = Vec::new();
    for tpl in &TEMPLATES {
        for target in graph.nodes().iter().filter(|n| tpl.targets.contains(&n.class_name.as_str())) {
            for &(class, _) in tpl.slots {
                for count in 1..=available(class).min(MAX_COUNT) {
                    out.push(Predicate { relation: tpl.relation, class: class.to_string(), target: target.id, count });
                }
            }
        }
    }
    out.sort();
    out.dedup();
    out
}

/// A finite goal space: the hypotheses the assistant weighs.
#[derive(Debug, Clone, Serialize)]
pub struct GoalSpace {
    /// The hypotheses.
    pub goals: Vec<Goal>,
    /// Prior weight of each hypothesis: every slot the request leaves open is used with its
    /// template's probability, with a count weighted by [`count_weight`].
    pub prior: Vec<f64>,
}

impl GoalSpace {
    /// The goals consistent with a help request: every goal type whose template contains the
    /// requested predicates (same relation, a target of its classes, requested counts exactly),
    /// with every other slot given any count from 0 to what the apartment can supply.
    pub fn from_request(graph: &SceneGraph, request: &[Predicate]) -> Self {
        let mut goals = Vec::new();
        let mut prior = Vec::new();
        let Some(first) = request.first() else { return Self { goals, prior } };
        let target = first.target;
        let target_class = graph.node(target).map(|n| n.class_name.clone()).unwrap_or_default();
        let available =
            |class: &str| graph.nodes().iter().filter(|n| n.is_grabbable() && n.class_name == class).count() as u32;
        // Templates for this kind of target; any template with the relation when none names it.
        let strict =
            TEMPLATES.iter().any(|t| t.relation == first.relation && t.targets.contains(&target_class.as_str()));
        for tpl in &TEMPLATES {
            if tpl.relation != first.relation || (strict && !tpl.targets.contains(&target_class.as_str())) {
                continue;
            }
            if request.iter().any(|p| {
                p.target != target || p.relation != tpl.relation || !tpl.slots.iter().any(|(c, _)| *c == p.class)
            }) {
                continue;
            }
            // Expand class by class: absent, or present with any count.
            let mut partial: Vec<(Goal, f64)> = vec![(Vec::new(), 1.0)];
            for &(class, p_used) in tpl.slots {
                let requested: Vec<&Predicate> = request.iter().filter(|p| p.class == class).collect();
                let mut next = Vec::new();
                for (g, w) in &partial {
                    if let Some(p) = requested.first() {
                        let mut g2 = g.clone();
                        g2.push((*p).clone());
                        next.push((g2, *w));
                        continue;
                    }
                    next.push((g.clone(), w * (1.0 - p_used))); // class not in the goal
                    let counts = available(class).min(MAX_COUNT);
                    let total: f64 = (1..=counts).map(count_weight).sum();
                    for count in 1..=counts {
                        let mut g2 = g.clone();
                        g2.push(Predicate { relation: tpl.relation, class: class.to_string(), target, count });
                        next.push((g2, w * p_used * count_weight(count) / total));
                    }
                }
                partial = next;
            }
            for (mut g, w) in partial {
                g.sort();
                match goals.iter().position(|x| *x == g) {
                    Some(i) => prior[i] += w,
                    None => {
                        goals.push(g);
                        prior.push(w);
                    }
                }
            }
        }
        if goals.is_empty() {
            goals.push(request.to_vec());
            prior.push(1.0);
        }
        Self { goals, prior }
    }

    /// Number of hypotheses.
    pub fn len(&self) -> usize {
        self.goals.len()
    }

    /// True when there are no hypotheses.
    pub fn is_empty(&self) -> bool {
        self.goals.is_empty()
    }
}

/// Probability that the simulated human's request ([`SimHuman::request_help`]) names a given
/// `k` of its goal's `n` predicates: each predicate is named with probability 1/2, and a draw
/// naming none or (for n > 1) all of them is replaced by one predicate chosen uniformly.
///
/// [`SimHuman::request_help`]: crate::household::agents::SimHuman::request_help
pub fn request_probability(n: usize, k: usize) -> f64 {
    if k == 0 || k > n || (k == n && n > 1) {
        return 0.0;
    }
    let each = 0.5f64.powi(i32::try_from(n).unwrap_or(i32::MAX));
    let redrawn = if n > 1 { 2.0 * each } else { each };
    each + if k == 1 { redrawn / n as f64 } else { 0.0 }
}

/// The built-in message likelihood `P(u_H | g)` of a help request: zero for a goal that does not
/// contain the requested predicates (counts included), else [`request_probability`]. Smaller
/// goals explain a request better: a human who wants a lot asks for more.
#[derive(Debug, Clone, Copy)]
pub struct RequestLikelihood<'a> {
    /// The hypotheses the goal ids index.
    pub space: &'a GoalSpace,
}

impl goma_core::GoalLikelihood<Vec<Predicate>> for RequestLikelihood<'_> {
    fn likelihood(&self, request: &Vec<Predicate>, goal: goma_core::GoalId) -> f64 {
        let Some(g) = self.space.goals.get(goal) else { return 0.0 };
        if request.iter().all(|r| g.contains(r)) {
            request_probability(g.len(), request.len())
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn request_probabilities_sum_to_one_over_the_subsets() {
        for n in 1..=6usize {
            // Σ_k C(n, k) · P(one particular subset of size k).
            let mut total = 0.0;
            for k in 1..=n {
                let subsets = (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64);
                total += subsets * request_probability(n, k);
            }
            assert!((total - 1.0).abs() < 1e-12, "n = {n}: {total}");
        }
        assert!(request_probability(3, 3).abs() < f64::EPSILON, "the whole goal is never requested");
        assert!(request_probability(2, 1) > request_probability(3, 1), "a single request favours small goals");
    }
}
