//! Policies as distributions over next actions, and the KL divergence between them.
//!
//! A planner gives costs-to-go `Q(a)` for the next actions; the policy is the Boltzmann
//! distribution `π(a) ∝ exp(−β Q(a))`. To make KL finite and meaningful between policies whose
//! supports differ (a merged belief opens up new actions), [`kl`] smooths both policies with ε
//! over the union of their actions first.

use std::collections::HashMap;
use std::hash::Hash;

/// A distribution over next actions.
#[derive(Debug, Clone, PartialEq)]
pub struct Policy<A> {
    entries: Vec<(A, f64)>,
}

impl<A: Clone + Eq + Hash> Policy<A> {
    /// Boltzmann policy over costs-to-go: `π(a) ∝ exp(−β Q(a))`. Non-finite costs get no mass;
    /// an empty or all-infinite input gives the empty policy.
    pub fn boltzmann(costs: &[(A, f64)], beta: f64) -> Self {
        let finite: Vec<&(A, f64)> = costs.iter().filter(|(_, q)| q.is_finite()).collect();
        let Some(min) = finite.iter().map(|(_, q)| *q).reduce(f64::min) else { return Self { entries: Vec::new() } };
        let weights: Vec<f64> = finite.iter().map(|(_, q)| (-beta * (q - min)).exp()).collect();
        let total: f64 = weights.iter().sum();
        Self { entries: finite.iter().zip(weights).map(|((a, _), w)| (a.clone(), w / total)).collect() }
    }

    /// A policy from explicit `(action, probability)` pairs (normalised; duplicates merged).
    pub fn from_probs(pairs: Vec<(A, f64)>) -> Self {
        Self::mixture(&[Self { entries: pairs }])
    }

    /// The uniform mixture of policies (the expectation over particles). Empty policies are skipped.
    pub fn mixture(policies: &[Self]) -> Self {
        let mut index: HashMap<A, usize> = HashMap::new();
        let mut entries: Vec<(A, f64)> = Vec::new();
        let nonempty: Vec<&Self> = policies.iter().filter(|p| !p.entries.is_empty()).collect();
        if nonempty.is_empty() {
            return Self { entries };
        }
        let w = 1.0 / nonempty.len() as f64;
        for p in &nonempty {
            let total: f64 = p.entries.iter().map(|(_, q)| q.max(0.0)).sum();
            if total <= 0.0 {
                continue;
            }
            for (a, q) in &p.entries {
                let i = *index.entry(a.clone()).or_insert_with(|| {
                    entries.push((a.clone(), 0.0));
                    entries.len() - 1
                });
                entries[i].1 += w * q.max(0.0) / total;
            }
        }
        let total: f64 = entries.iter().map(|(_, q)| q).sum();
        if total > 0.0 {
            for e in &mut entries {
                e.1 /= total;
            }
        }
        Self { entries }
    }

    /// Probability of `a` (0 when absent).
    pub fn prob(&self, a: &A) -> f64 {
        self.entries.iter().find(|(b, _)| b == a).map_or(0.0, |(_, p)| *p)
    }

    /// The actions with their probabilities, in insertion order.
    pub fn entries(&self) -> &[(A, f64)] {
        &self.entries
    }

    /// True when the policy has no action.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The most probable action (first on ties).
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

/// `KL(p || q)` in nats after ε-smoothing both policies over the union of their actions:
/// `p̃(a) = (1 − ε) p(a) + ε / |U|`. Always ≥ 0, and 0 exactly when the smoothed policies agree.
/// Two empty policies have divergence 0.
pub fn kl<A: Clone + Eq + Hash>(p: &Policy<A>, q: &Policy<A>, epsilon: f64) -> f64 {
    let mut union: Vec<&A> = Vec::new();
    for (a, _) in p.entries.iter().chain(&q.entries) {
        if !union.contains(&a) {
            union.push(a);
        }
    }
    if union.is_empty() {
        return 0.0;
    }
    let eps = epsilon.clamp(1e-9, 1.0);
    let u = eps / union.len() as f64;
    // An empty policy is "no information": uniform over the union.
    let smooth = |pol: &Policy<A>, a: &A| {
        if pol.entries.is_empty() {
            1.0 / union.len() as f64
        } else {
            (1.0 - eps) * pol.prob(a) + u
        }
    };
    let d: f64 = union
        .iter()
        .map(|a| {
            let (pa, qa) = (smooth(p, a), smooth(q, a));
            pa * (pa / qa).ln()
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
    fn mixture_averages() {
        let p = Policy::from_probs(vec![("a", 1.0)]);
        let q = Policy::from_probs(vec![("b", 1.0)]);
        let m = Policy::mixture(&[p, q]);
        assert!((m.prob(&"a") - 0.5).abs() < 1e-12);
        assert!((m.prob(&"b") - 0.5).abs() < 1e-12);
    }
}
