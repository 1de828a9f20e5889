//! Factored categorical beliefs: one independent distribution per sub-state `s_n`.
//!
//! A level-0 belief `b_{i,0}` of the paper is a product of categoricals. Each factor is a
//! [`Categorical`] over the sub-state's finite domain; the [`Belief`] holds them all.

use rand::RngExt;
use serde::{Deserialize, Serialize};

/// Probabilities below this are treated as zero when reporting supports.
const EPS: f64 = 1e-12;

/// A categorical distribution over the values `0..len()` of one sub-state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Categorical {
    probs: Vec<f64>,
}

impl Categorical {
    /// Uniform over `k` values (`k > 0`).
    pub fn uniform(k: usize) -> Self {
        assert!(k > 0, "a categorical needs at least one value");
        Self { probs: vec![1.0 / k as f64; k] }
    }

    /// All mass on `value`.
    pub fn delta(k: usize, value: usize) -> Self {
        assert!(value < k, "delta value {value} outside domain of size {k}");
        let mut probs = vec![0.0; k];
        probs[value] = 1.0;
        Self { probs }
    }

    /// From non-negative weights, normalised. `None` when they are empty, negative, not finite or sum to 0.
    pub fn from_weights(weights: Vec<f64>) -> Option<Self> {
        let total: f64 = weights.iter().sum();
        if weights.is_empty()
            || !total.is_finite()
            || total <= 0.0
            || weights.iter().any(|w| *w < 0.0 || !w.is_finite())
        {
            return None;
        }
        Some(Self { probs: weights.into_iter().map(|w| w / total).collect() })
    }

    /// Size of the domain.
    pub fn len(&self) -> usize {
        self.probs.len()
    }

    /// Always false: a categorical has at least one value.
    pub fn is_empty(&self) -> bool {
        self.probs.is_empty()
    }

    /// Probability of `value` (0 outside the domain).
    pub fn prob(&self, value: usize) -> f64 {
        self.probs.get(value).copied().unwrap_or(0.0)
    }

    /// The probabilities, indexed by value.
    pub fn probs(&self) -> &[f64] {
        &self.probs
    }

    /// Shannon entropy in nats.
    pub fn entropy(&self) -> f64 {
        -self.probs.iter().filter(|p| **p > EPS).map(|p| p * p.ln()).sum::<f64>()
    }

    /// The most probable value (lowest index on ties).
    pub fn argmax(&self) -> usize {
        let mut best = 0;
        for (i, p) in self.probs.iter().enumerate() {
            if *p > self.probs[best] + EPS {
                best = i;
            }
        }
        best
    }

    /// Values with non-zero probability, in increasing order.
    pub fn support(&self) -> impl Iterator<Item = usize> + '_ {
        self.probs.iter().enumerate().filter(|(_, p)| **p > EPS).map(|(i, _)| i)
    }

    /// Set all mass on `value` (an observation of the sub-state).
    pub fn observe(&mut self, value: usize) {
        *self = Self::delta(self.len(), value);
    }

    /// Bayes update with a likelihood per value. Returns `false` (and leaves the factor unchanged)
    /// when the evidence has zero probability under the current belief.
    pub fn condition(&mut self, likelihood: impl Fn(usize) -> f64) -> bool {
        let post: Vec<f64> = self.probs.iter().enumerate().map(|(i, p)| p * likelihood(i).max(0.0)).collect();
        match Self::from_weights(post) {
            Some(c) => {
                *self = c;
                true
            }
            None => false,
        }
    }

    /// Remove `value` from the support. Returns `false` (unchanged) if it held all the mass.
    pub fn rule_out(&mut self, value: usize) -> bool {
        self.condition(|v| if v == value { 0.0 } else { 1.0 })
    }

    /// Draw a value.
    pub fn sample(&self, rng: &mut crate::Rng) -> usize {
        let u: f64 = rng.random();
        let mut acc = 0.0;
        let mut last = 0;
        for (i, p) in self.probs.iter().enumerate() {
            if *p <= EPS {
                continue;
            }
            acc += p;
            last = i;
            if u < acc {
                return i;
            }
        }
        last
    }
}

/// A factored belief: one [`Categorical`] per sub-state, indexed by factor number `n`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Belief {
    factors: Vec<Categorical>,
}

impl Belief {
    /// A belief from its factors.
    pub fn new(factors: Vec<Categorical>) -> Self {
        Self { factors }
    }

    /// Number of sub-states.
    pub fn len(&self) -> usize {
        self.factors.len()
    }

    /// True when there are no sub-states.
    pub fn is_empty(&self) -> bool {
        self.factors.is_empty()
    }

    /// Factor `n`.
    pub fn factor(&self, n: usize) -> &Categorical {
        &self.factors[n]
    }

    /// Factor `n`, mutable.
    pub fn factor_mut(&mut self, n: usize) -> &mut Categorical {
        &mut self.factors[n]
    }

    /// All factors.
    pub fn factors(&self) -> &[Categorical] {
        &self.factors
    }

    /// Entropy of factor `n` (nats).
    pub fn entropy(&self, n: usize) -> f64 {
        self.factors[n].entropy()
    }

    /// The knowledge `K(b)`: factors whose entropy is below `h_max`, in increasing order.
    pub fn knowledge(&self, h_max: f64) -> Vec<usize> {
        (0..self.len()).filter(|&n| self.entropy(n) < h_max).collect()
    }

    /// `Merge(b_i, b_j(s_n))`: a copy of `self` whose factor `n` is replaced by `other`'s.
    #[must_use]
    pub fn merge(&self, n: usize, other: &Belief) -> Belief {
        let mut merged = self.clone();
        merged.factors[n] = other.factors[n].clone();
        merged
    }

    /// Replace factor `n` in place with `factor` (e.g. a value received in a message).
    pub fn set_factor(&mut self, n: usize, factor: Categorical) {
        self.factors[n] = factor;
    }

    /// One joint sample (a determinised state): a value per factor.
    pub fn sample(&self, rng: &mut crate::Rng) -> Vec<usize> {
        self.factors.iter().map(|f| f.sample(rng)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seeded_rng;

    #[test]
    fn entropy_of_uniform_and_delta() {
        assert!((Categorical::uniform(4).entropy() - 4f64.ln()).abs() < 1e-12);
        assert!(Categorical::delta(4, 2).entropy().abs() < 1e-15);
    }

    #[test]
    fn rule_out_renormalises_and_refuses_contradiction() {
        let mut c = Categorical::uniform(3);
        assert!(c.rule_out(0));
        assert!((c.prob(1) - 0.5).abs() < 1e-12);
        assert!(c.rule_out(1));
        assert_eq!(c.argmax(), 2);
        assert!(!c.rule_out(2), "ruling out the only value must be refused");
        assert_eq!(c, Categorical::delta(3, 2));
    }

    #[test]
    fn knowledge_and_merge() {
        let human = Belief::new(vec![Categorical::uniform(5), Categorical::delta(5, 1)]);
        let robot = Belief::new(vec![Categorical::delta(5, 3), Categorical::uniform(5)]);
        assert_eq!(human.knowledge(0.1), vec![1]);
        let merged = human.merge(0, &robot);
        assert_eq!(merged.knowledge(0.1), vec![0, 1]);
        assert_eq!(merged.factor(0).argmax(), 3);
        assert_eq!(human.merge(1, &human), human, "merging a factor with itself is the identity");
    }

    #[test]
    fn samples_follow_support() {
        let mut rng = seeded_rng(3);
        let c = Categorical::from_weights(vec![0.0, 1.0, 3.0]).unwrap();
        let mut counts = [0usize; 3];
        for _ in 0..4000 {
            counts[c.sample(&mut rng)] += 1;
        }
        assert_eq!(counts[0], 0);
        assert!(counts[2] > 2 * counts[1], "{counts:?}");
    }

    #[test]
    fn from_weights_rejects_bad_input() {
        assert!(Categorical::from_weights(vec![]).is_none());
        assert!(Categorical::from_weights(vec![0.0, 0.0]).is_none());
        assert!(Categorical::from_weights(vec![1.0, f64::NAN]).is_none());
        assert!(Categorical::from_weights(vec![1.0, -1.0, 2.0]).is_none());
    }
}
