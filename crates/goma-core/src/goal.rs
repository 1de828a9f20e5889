//! Goal inference over a finite goal space: `b(g) ∝ P(a|g) P(u|g) b(g)`.
//!
//! The posterior knows goals only by their index in the goal space the environment defines.
//! Likelihoods are plain numbers supplied by the caller, so an inverse planner, a rule or a
//! language model can all feed the same posterior.

use serde::{Deserialize, Serialize};

/// Index of a goal in a goal space.
pub type GoalId = usize;

/// A posterior distribution over a finite goal space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GoalPosterior {
    probs: Vec<f64>,
}

impl GoalPosterior {
    /// Uniform prior over `n` goals (`n > 0`).
    pub fn uniform(n: usize) -> Self {
        assert!(n > 0, "a goal space needs at least one goal");
        Self { probs: vec![1.0 / n as f64; n] }
    }

    /// A prior proportional to non-negative `weights`; `None` when they are empty, negative,
    /// not finite or all zero.
    pub fn from_weights(weights: &[f64]) -> Option<Self> {
        crate::belief::Categorical::from_weights(weights.to_vec()).map(|c| Self { probs: c.probs().to_vec() })
    }

    /// Number of goals in the space.
    pub fn len(&self) -> usize {
        self.probs.len()
    }

    /// True when the space is empty (never, by construction).
    pub fn is_empty(&self) -> bool {
        self.probs.is_empty()
    }

    /// Posterior probability of goal `g`.
    pub fn prob(&self, g: GoalId) -> f64 {
        self.probs[g]
    }

    /// All probabilities, indexed by goal.
    pub fn probs(&self) -> &[f64] {
        &self.probs
    }

    /// Multiply by a likelihood per goal and renormalise. Evidence that every goal deems
    /// impossible (or non-finite likelihoods) leaves the posterior unchanged and returns `false`.
    pub fn update(&mut self, likelihood: impl Fn(GoalId) -> f64) -> bool {
        let post: Vec<f64> = self.probs.iter().enumerate().map(|(g, p)| p * likelihood(g)).collect();
        match Self::from_weights(&post) {
            Some(updated) => {
                *self = updated;
                true
            }
            None => false,
        }
    }

    /// The most probable goal (lowest index on ties).
    pub fn map(&self) -> GoalId {
        let mut best = 0;
        for (g, p) in self.probs.iter().enumerate() {
            if *p > self.probs[best] + 1e-12 {
                best = g;
            }
        }
        best
    }

    /// Expected value of `f(g)` under the posterior.
    pub fn expect(&self, f: impl Fn(GoalId) -> f64) -> f64 {
        self.probs.iter().enumerate().map(|(g, p)| p * f(g)).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn update_stays_normalised_and_concentrates() {
        let mut post = GoalPosterior::uniform(4);
        for _ in 0..5 {
            assert!(post.update(|g| if g == 2 { 0.9 } else { 0.1 }));
            assert!((post.probs().iter().sum::<f64>() - 1.0).abs() < 1e-12);
        }
        assert_eq!(post.map(), 2);
        assert!(post.prob(2) > 0.99);
    }

    #[test]
    fn impossible_evidence_is_refused() {
        let mut post = GoalPosterior::uniform(3);
        assert!(!post.update(|_| 0.0));
        assert!(!post.update(|_| f64::NAN));
        assert_eq!(post, GoalPosterior::uniform(3));
    }
}
