//! The household goal space: the paper's four goal types (Table II) as templates, instantiated
//! over the apartment's target furniture and object counts, and conditioned on what the human
//! asked for.

use serde::Serialize;

use super::goal::{Goal, PlaceRelation, Predicate};
use super::graph::SceneGraph;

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

/// A finite goal space: the hypotheses the assistant weighs.
#[derive(Debug, Clone, Serialize)]
pub struct GoalSpace {
    /// The hypotheses.
    pub goals: Vec<Goal>,
    /// Prior weight of each hypothesis: every slot the request leaves open is used with
    /// probability 1/2, its class alternatives and counts equally likely.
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
                    for count in 1..=counts {
                        let mut g2 = g.clone();
                        g2.push(Predicate { relation: tpl.relation, class: class.to_string(), target, count });
                        next.push((g2, w * p_used / f64::from(counts)));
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
