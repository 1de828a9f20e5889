//! Property tests of GOMA's building blocks.

use goma_core::{kl, Belief, Categorical, GoalPosterior, Policy};
use proptest::prelude::*;

fn weights(n: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(0.0f64..10.0, n).prop_filter("some mass", |w| w.iter().sum::<f64>() > 1e-6)
}

fn policy(costs: &[f64]) -> Policy<usize> {
    let pairs: Vec<(usize, f64)> = costs.iter().copied().enumerate().collect();
    Policy::boltzmann(&pairs, 1.5)
}

proptest! {
    #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn kl_is_non_negative_and_zero_for_equal_policies(a in prop::collection::vec(0.0f64..20.0, 1..8), b in prop::collection::vec(0.0f64..20.0, 1..8), eps in 0.01f64..0.5) {
        let (p, q) = (policy(&a), policy(&b));
        prop_assert!(kl(&p, &q, eps) >= 0.0);
        prop_assert!(kl(&p, &p, eps).abs() < 1e-12);
        // Distributions that differ somewhere have positive divergence.
        let n = a.len().max(b.len());
        let differs = (0..n).any(|i| (p.prob(&i) - q.prob(&i)).abs() > 1e-6);
        if differs {
            prop_assert!(kl(&p, &q, eps) > 0.0);
        }
    }

    #[test]
    fn merging_a_factor_with_itself_is_the_identity(ws in prop::collection::vec(weights(4), 1..6), n in 0usize..6) {
        let b = Belief::new(ws.into_iter().map(|w| Categorical::from_weights(w).unwrap()).collect());
        let n = n % b.len();
        prop_assert_eq!(b.merge(n, &b), b);
    }

    #[test]
    fn knowledge_after_a_share_contains_the_shared_factor(ws in prop::collection::vec(weights(5), 2..6), n in 0usize..6, v in 0usize..5) {
        let human = Belief::new(ws.iter().cloned().map(|w| Categorical::from_weights(w).unwrap()).collect());
        let n = n % human.len();
        let mut robot = human.clone();
        robot.set_factor(n, Categorical::delta(5, v));
        let merged = human.merge(n, &robot);
        prop_assert!(merged.knowledge(0.1).contains(&n));
        // and nothing else changed
        for m in 0..human.len() {
            if m != n {
                prop_assert_eq!(merged.factor(m), human.factor(m));
            }
        }
    }

    #[test]
    fn goal_posterior_stays_normalised(prior in weights(6), evidence in prop::collection::vec(weights(6), 1..10)) {
        let mut post = GoalPosterior::from_weights(&prior).unwrap();
        for lik in evidence {
            let before = post.clone();
            let ok = post.update(|g| lik[g]);
            let total: f64 = post.probs().iter().sum();
            prop_assert!((total - 1.0).abs() < 1e-9);
            if !ok {
                prop_assert_eq!(&post, &before);
            }
        }
    }
}
