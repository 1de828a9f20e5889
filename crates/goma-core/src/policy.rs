//! Policies as distributions over next actions, and the KL divergence between them.
//!
//! A planner gives costs-to-go `Q(a)` for the next actions; the policy is the Boltzmann
//! distribution `π(a) ∝ exp(−β Q(a))`. To make KL finite and meaningful between policies whose
//! supports differ (a merged belief opens up new actions), [`kl`] smooths both policies with ε
//! over the union of their actions first.

use std::collections::HashMap;
use std::hash::Hash;

/// A distribution over next actions, plus the probability of *no* action: an agent with
/// nothing left to do (under its goal, on its belief) is idle, and that is an outcome like any
/// other. Mixing an idle particle with a busy one keeps the idle mass, so a message that changes
/// only the busy particles' plans is weighed by how likely they are.
#[derive(Debug, Clone, PartialEq)]
pub struct Policy<A> {
    entries: Vec<(A, f64)>,
    idle: f64,
}

impl<A: Clone + Eq + Hash> Policy<A> {
    /// Boltzmann policy over costs-to-go: `π(a) ∝ exp(−β Q(a))`. Non-finite costs get no mass;
    /// an empty or all-infinite input gives the idle policy.
    pub fn boltzmann(costs: &[(A, f64)], beta: f64) -> Self {
        let finite: Vec<&(A, f64)> = costs.iter().filter(|(_, q)| q.is_finite()).collect();
        let Some(min) = finite.iter().map(|(_, q)| *q).reduce(f64::min) else { return Self::idle() };
        let weights: Vec<f64> = finite.iter().map(|(_, q)| (-beta * (q - min)).exp()).collect();
        let total: f64 = weights.iter().sum();
        Self { entries: finite.iter().zip(weights).map(|((a, _), w)| (a.clone(), w / total)).collect(), idle: 0.0 }
    }

    /// The policy of an agent with nothing to do.
    pub fn idle() -> Self {
        Self { entries: Vec::new(), idle: 1.0 }
    }

    /// A policy from explicit `(action, probability)` pairs (normalised; duplicates merged; no
    /// positive mass gives the idle policy).
    pub fn from_probs(pairs: Vec<(A, f64)>) -> Self {
        Self::mixture(&[Self { entries: pairs, idle: 0.0 }])
    }

    /// The uniform mixture of policies (the expectation over particles), idle mass included.
    /// No policies, or none with mass, give the idle policy.
    pub fn mixture(policies: &[Self]) -> Self {
        let mut index: HashMap<A, usize> = HashMap::new();
        let mut entries: Vec<(A, f64)> = Vec::new();
        let mut idle = 0.0;
        let w = 1.0 / policies.len().max(1) as f64;
        let mut mass = 0.0;
        for p in policies {
            let total: f64 = p.entries.iter().map(|(_, q)| q.max(0.0)).sum::<f64>() + p.idle.max(0.0);
            if total <= 0.0 {
                continue;
            }
            mass += w;
            idle += w * p.idle.max(0.0) / total;
            for (a, q) in &p.entries {
                let i = *index.entry(a.clone()).or_insert_with(|| {
                    entries.push((a.clone(), 0.0));
                    entries.len() - 1
                });
                entries[i].1 += w * q.max(0.0) / total;
            }
        }
        if mass <= 0.0 {
            return Self::idle();
        }
        for e in &mut entries {
            e.1 /= mass;
        }
        Self { entries, idle: idle / mass }
    }

    /// Probability of `a` (0 when absent).
    pub fn prob(&self, a: &A) -> f64 {
        self.entries.iter().find(|(b, _)| b == a).map_or(0.0, |(_, p)| *p)
    }

    /// Probability of no action.
    pub fn idle_prob(&self) -> f64 {
        self.idle
    }

    /// The actions with their probabilities, in insertion order (idle mass not included).
    pub fn entries(&self) -> &[(A, f64)] {
        &self.entries
    }

    /// Number of outcomes with mass: the actions, and idleness when it has any.
    pub fn outcomes(&self) -> usize {
        self.entries.len() + usize::from(self.idle > 0.0)
    }

    /// True when the policy has no action (the agent is idle).
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The most probable action (first on ties; idleness is not an action).
    pub fn argmax(&self) -> Option<&A> {
        let mut best: Option<&(A, f64)> = None;
        for e in &self.entries {
            if best.is_none_or(|b| e.1 > b.1 + 1e-12) {
                best = Some(e);
            }
        }
        best.map(|(a, _)| a)
    }
}

/// `KL(p || q)` in nats after ε-smoothing both policies over the union of their outcomes (their
/// actions, and idleness when either is ever idle): `p̃(x) = (1 − ε) p(x) + ε / |U|`. Always ≥ 0,
/// and 0 exactly when the smoothed policies agree.
pub fn kl<A: Clone + Eq + Hash>(p: &Policy<A>, q: &Policy<A>, epsilon: f64) -> f64 {
    let mut union: Vec<Option<&A>> = Vec::new();
    for (a, _) in p.entries.iter().chain(&q.entries) {
        if !union.contains(&Some(a)) {
            union.push(Some(a));
        }
    }
    if p.idle > 0.0 || q.idle > 0.0 {
        union.push(None);
    }
    if union.is_empty() {
        return 0.0;
    }
    let eps = epsilon.clamp(1e-9, 1.0);
    let u = eps / union.len() as f64;
    let smooth = |pol: &Policy<A>, x: Option<&A>| (1.0 - eps) * x.map_or(pol.idle, |a| pol.prob(a)) + u;
    let d: f64 = union
        .iter()
        .map(|&x| {
            let (px, qx) = (smooth(p, x), smooth(q, x));
            px * (px / qx).ln()
        })
        .sum();
    d.max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boltzmann_prefers_cheaper_actions() {
        let p = Policy::boltzmann(&[("a", 3.0), ("b", 4.0), ("c", f64::INFINITY)], 1.0);
        assert!(p.prob(&"a") > p.prob(&"b"));
        assert!(p.prob(&"c").abs() < f64::EPSILON);
        assert!((p.prob(&"a") / p.prob(&"b") - std::f64::consts::E).abs() < 1e-9);
        assert_eq!(p.argmax(), Some(&"a"));
    }

    #[test]
    fn kl_is_zero_only_for_equal_policies() {
        let p = Policy::boltzmann(&[("a", 1.0), ("b", 2.0)], 1.0);
        let q = Policy::boltzmann(&[("a", 2.0), ("b", 1.0)], 1.0);
        assert!(kl(&p, &p, 0.05).abs() < 1e-12);
        assert!(kl(&p, &q, 0.05) > 0.0);
        // Disjoint supports stay finite thanks to smoothing.
        let r = Policy::boltzmann(&[("c", 1.0)], 1.0);
        let d = kl(&p, &r, 0.05);
        assert!(d.is_finite() && d > 1.0);
    }

    #[test]
    fn idle_particles_keep_their_mass_in_a_mixture() {
        let busy = Policy::from_probs(vec![("a", 1.0)]);
        let m = Policy::mixture(&[busy.clone(), Policy::idle(), Policy::idle(), Policy::idle()]);
        assert!((m.prob(&"a") - 0.25).abs() < 1e-12);
        assert!((m.idle_prob() - 0.75).abs() < 1e-12);
        // A change in the busy quarter only weighs a quarter.
        let moved =
            Policy::mixture(&[Policy::from_probs(vec![("b", 1.0)]), Policy::idle(), Policy::idle(), Policy::idle()]);
        let alone = kl(&Policy::from_probs(vec![("b", 1.0)]), &busy, 0.05);
        let diluted = kl(&moved, &m, 0.05);
        assert!(diluted > 0.0 && diluted < 0.5 * alone, "{diluted} vs {alone}");
        assert_eq!(Policy::<&str>::boltzmann(&[], 1.0), Policy::idle());
        assert!(kl(&Policy::<&str>::idle(), &Policy::idle(), 0.05).abs() < 1e-12);
    }

    #[test]
    fn mixture_averages() {
        let p = Policy::from_probs(vec![("a", 1.0)]);
        let q = Policy::from_probs(vec![("b", 1.0)]);
        let m = Policy::mixture(&[p, q]);
        assert!((m.prob(&"a") - 0.5).abs() < 1e-12);
        assert!((m.prob(&"b") - 0.5).abs() < 1e-12);
    }
}
