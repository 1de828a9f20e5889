//! # goma-core
//!
//! The domain-agnostic heart of GOMA (Goal-Oriented Mental Alignment): typed beliefs over factored
//! sub-states, goal inference over a finite goal space, and the search used by every planner.
//!
//! Nothing in this crate names a kitchen or a fridge: environments (see `goma-envs`) describe their
//! sub-states as factors of a [`Belief`] and their goals as entries of a [`GoalPosterior`].
//!
//! ```
//! use goma_core::{astar, Belief, Categorical};
//!
//! // A belief over two sub-states: where the key is (3 rooms) and whether the door is open.
//! let mut b = Belief::new(vec![Categorical::uniform(3), Categorical::delta(2, 1)]);
//! assert!(b.entropy(0) > 1.0);
//! b.factor_mut(0).rule_out(2);
//! assert!((b.factor(0).prob(0) - 0.5).abs() < 1e-12);
//!
//! // A* over integers: reach 10 from 0 with steps of +1 (cost 1.0) or +3 (cost 2.5).
//! let (path, cost) = astar(
//!     &0_i32,
//!     |&n| vec![(n + 1, 1.0), (n + 3, 2.5)],
//!     |&n| f64::from((10 - n).max(0)) * 2.5 / 3.0,
//!     |&n| n == 10,
//! )
//! .unwrap();
//! assert_eq!(*path.last().unwrap(), 10);
//! assert!((cost - 8.5).abs() < 1e-9);
//! ```

#![deny(missing_docs)]

pub mod astar;
pub mod belief;
pub mod goal;
pub mod mind;
pub mod policy;
pub mod seed;
pub mod utterance;

pub use astar::{astar, astar_limited, Cost, NodeHasher, SearchLimit};
pub use belief::{Belief, Categorical};
pub use goal::{GoalId, GoalPosterior};
pub use mind::{
    decide_by_playouts, Agent, BoltzmannActions, ConfigError, Decision, GoalCheckpoint, GoalLikelihood, GomaConfig,
    GomaDomain, Mind, PlayoutConfig, PlayoutDecision, Sample, Scored,
};
pub use policy::{kl, Policy};
pub use seed::{copy_rng, derive_seed, seeded_rng, Rng};
pub use utterance::{Utterance, UtteranceError, Vocabulary};
