//! GOMA-value, a speaker beyond the paper: the same mind, particles and candidate utterances as
//! Algorithm 1, but an utterance's reward is the *expected reduction of the team's remaining
//! cost* it causes, as the domain's planner predicts it over the particles, minus the cost the
//! team is charged for saying it. KL can prefer a message that changes a plan without shortening
//! it; this reward is in the units the team is scored in, so a message is said only when the
//! planner expects it to pay for itself.
//!
//! Estimator, per particle `l` (its goal `g^l` and determinisation `s^l` drawn as in
//! [`Mind::decide`]): `c_l(∅)` = [`TeamCost::team_cost`] with the human on `(b_H^l, s^l)` and
//! the robot on `(b_R, s_R)`; for a share of sub-state `n` the human's belief and sample take the
//! robot's value of `n`; for a request of `n` the robot's take particle `l`'s value where that
//! human knows `n` (elsewhere the answer is "I don't know" and nothing changes). The reward is
//! `E_l[c_l(∅) − c_l(u)] − cost(u)`. Both sides of a difference are predicted on the same
//! world: for a request, the world the answer reveals (the robot's sample with particle `l`'s
//! value of `n`) is taken as true for `c_l(∅)` as well, so the reward is what *knowing* the
//! answer saves there, not the difference between two guesses of the world.

use rayon::prelude::*;

use super::{share, Mind, RobotState};
use crate::belief::{Belief, Categorical};
use crate::goal::GoalId;
use crate::mind::{GomaDomain, Scored};
use crate::utterance::Utterance;

/// One agent's view as the planner takes it: its belief and the determinisation it plans on.
#[derive(Debug, Clone, Copy)]
pub struct Planned<'a> {
    /// The agent's belief.
    pub belief: &'a Belief,
    /// One value per sub-state.
    pub sample: &'a [usize],
}

/// What GOMA-value needs beyond [`GomaDomain`]: the team's remaining cost, predicted by the
/// domain's own planner. Must be a deterministic function of its inputs.
pub trait TeamCost: GomaDomain {
    /// The team's remaining cost (in the units the domain scores episodes in, without
    /// utterances) when the human plans on `human` and the robot on `robot`, toward goal `goal`.
    /// `world` is the state the prediction takes as true: the robot's sample, with the value a
    /// request would bring in. A non-finite cost means the domain cannot predict this case: a
    /// particle with one on either side of a comparison counts as saving nothing.
    fn team_cost(&self, human: Planned<'_>, robot: Planned<'_>, world: &[usize], goal: GoalId) -> f64;
}

/// The outcome of one GOMA-value step.
#[derive(Debug, Clone)]
pub struct ValueDecision {
    /// The chosen utterance (`None` unless some utterance's reward is above 0).
    pub utterance: Utterance,
    /// Every candidate with its reward (expected cost saved less its cost), `None` first at 0.
    pub scores: Vec<Scored>,
    /// [`TeamCost::team_cost`] calls made.
    pub planner_calls: usize,
}

/// One prediction: particle `l` with nothing said, or with one utterance.
#[derive(Clone, Copy)]
enum Variant {
    Base,
    Share(usize),
    Request(usize),
    /// Nothing said, on the world a request of the factor would reveal (its baseline).
    Unasked(usize),
}

impl Mind {
    /// One GOMA-value step: score every share of what the robot knows and every request of what
    /// some particle's human knows (the candidates of [`Mind::decide`], under the domain's
    /// `may_say`) by the expected team cost it saves, less `utterance_cost`; pick the best.
    /// `seed` fixes the step's draws, so the result is the same for any number of threads.
    pub fn decide_by_value<D: TeamCost>(
        &self,
        domain: &D,
        robot_belief: &Belief,
        robot_sample: &[usize],
        utterance_cost: f64,
        seed: u64,
    ) -> ValueDecision {
        let draws = self.draw(seed);
        let robot = RobotState { belief: robot_belief, sample: robot_sample };
        let k_r = robot_belief.knowledge(self.config.h_max);
        let shares: Vec<usize> = k_r.iter().copied().filter(|&n| domain.may_say(&share(n, robot_belief))).collect();
        let requests: Vec<usize> = self
            .human_knowledge()
            .into_iter()
            .filter(|n| !k_r.contains(n) && domain.may_say(&Utterance::Request { factor: *n }))
            .collect();
        let variants: Vec<Variant> = std::iter::once(Variant::Base)
            .chain(shares.iter().map(|&n| Variant::Share(n)))
            .chain(requests.iter().map(|&n| Variant::Request(n)))
            .chain(requests.iter().map(|&n| Variant::Unasked(n)))
            .collect();
        let candidates = 1 + shares.len() + requests.len();
        let l_count = self.particles.len();
        let jobs: Vec<(usize, Variant)> = (0..l_count).flat_map(|l| variants.iter().map(move |&v| (l, v))).collect();
        let costs: Vec<Option<f64>> = jobs
            .par_iter()
            .map(|&(l, v)| self.predict(domain, &robot, &draws.human_samples[l], l, draws.goals[l], v))
            .collect();
        let planner_calls = costs.iter().filter(|c| c.is_some()).count();
        let cost = |l: usize, k: usize| costs[l * variants.len() + k];
        let mut scores = vec![Scored { utterance: Utterance::None, reward: 0.0 }];
        for (k, v) in variants.iter().enumerate().take(candidates).skip(1) {
            // A request's baseline is its twin `Unasked`, on the same world.
            let base = if k > shares.len() { k + requests.len() } else { 0 };
            let saved: f64 = (0..l_count)
                .map(|l| match (cost(l, base), cost(l, k)) {
                    (Some(before), Some(after)) if before.is_finite() && after.is_finite() => before - after,
                    _ => 0.0,
                })
                .sum::<f64>()
                / l_count.max(1) as f64;
            let utterance = match *v {
                Variant::Share(n) => share(n, robot_belief),
                Variant::Request(n) => Utterance::Request { factor: n },
                Variant::Base | Variant::Unasked(_) => Utterance::None,
            };
            scores.push(Scored { utterance, reward: saved - utterance_cost });
        }
        let best = super::best_score(&scores);
        ValueDecision { utterance: scores[best].utterance.clone(), scores, planner_calls }
    }

    /// Particle `l`'s predicted team cost under `variant`; `None` when the utterance would
    /// change nothing for this particle (its cost is the base cost, no planner call is made).
    fn predict<D: TeamCost>(
        &self,
        domain: &D,
        robot: &RobotState<'_>,
        human_sample: &[usize],
        l: usize,
        goal: GoalId,
        variant: Variant,
    ) -> Option<f64> {
        let particle = &self.particles[l];
        let mut human = (particle.clone(), human_sample.to_vec());
        let mut own = (robot.belief.clone(), robot.sample.to_vec());
        let mut world = robot.sample.to_vec();
        match variant {
            Variant::Base => {}
            Variant::Share(n) => {
                if particle.factor(n) == robot.belief.factor(n) {
                    return None;
                }
                human.0 = particle.merge(n, robot.belief);
                human.1[n] = robot.sample[n];
            }
            Variant::Request(n) | Variant::Unasked(n) => {
                if particle.entropy(n) >= self.config.h_max {
                    return None;
                }
                let v = particle.factor(n).argmax();
                world[n] = v;
                if matches!(variant, Variant::Request(_)) {
                    own.0.set_factor(n, Categorical::delta(own.0.factor(n).len(), v));
                    own.1[n] = v;
                }
            }
        }
        let cost = domain.team_cost(
            Planned { belief: &human.0, sample: &human.1 },
            Planned { belief: &own.0, sample: &own.1 },
            &world,
            goal,
        );
        Some(cost)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::belief::Categorical;
    use crate::goal::GoalPosterior;
    use crate::mind::{Agent, GomaConfig};
    use crate::seed::Rng;

    /// Two sub-states the human plans by: sub-state 0 decides where it walks (the wrong place
    /// costs `detour` more); sub-state 1 changes which way it walks but not how far.
    struct Walk {
        detour: f64,
    }

    impl GomaDomain for Walk {
        type Action = u8;
        fn action_values(&self, _: Agent, belief: &Belief, sample: &[usize], _: GoalId) -> Vec<(u8, f64)> {
            let v = if belief.entropy(1) < 0.1 { belief.factor(1).argmax() } else { sample[1] };
            vec![(u8::from(v == 1), 1.0)]
        }
        fn observe_human(&self, _: &mut Belief, _: &[usize], _: &mut Rng) {}
    }

    impl TeamCost for Walk {
        fn team_cost(&self, human: Planned<'_>, _: Planned<'_>, world: &[usize], _: GoalId) -> f64 {
            let guess = if human.belief.entropy(0) < 0.1 { human.belief.factor(0).argmax() } else { human.sample[0] };
            4.0 + if guess == world[0] { 0.0 } else { self.detour }
        }
    }

    fn wrong_human() -> Mind {
        let human = Belief::new(vec![Categorical::delta(2, 0), Categorical::delta(2, 0)]);
        Mind::new(GoalPosterior::uniform(1), vec![human; 3], GomaConfig::default(), 0)
    }

    #[test]
    fn speaks_only_when_the_message_saves_more_than_it_costs() {
        // The robot knows both sub-states are 1; the human believes both are 0.
        let robot = Belief::new(vec![Categorical::delta(2, 1), Categorical::delta(2, 1)]);
        let mind = wrong_human();
        let d = mind.decide_by_value(&Walk { detour: 3.0 }, &robot, &[1, 1], 1.0, 7);
        assert!(matches!(d.utterance, Utterance::Share { factor: 0, .. }), "{:?}", d.scores);
        let share_1 = d.scores.iter().find(|s| s.utterance.factor() == Some(1)).expect("scored");
        assert!((share_1.reward + 1.0).abs() < 1e-12, "a share that changes the plan but not its cost saves 0");
        // A detour shorter than the message's cost: silence.
        let quiet = mind.decide_by_value(&Walk { detour: 0.5 }, &robot, &[1, 1], 1.0, 7);
        assert_eq!(quiet.utterance, Utterance::None, "{:?}", quiet.scores);
    }

    #[test]
    fn a_request_is_worth_what_the_answer_saves_the_robot() {
        struct Asks;
        impl GomaDomain for Asks {
            type Action = u8;
            fn action_values(&self, _: Agent, _: &Belief, _: &[usize], _: GoalId) -> Vec<(u8, f64)> {
                vec![(0, 1.0)]
            }
            fn observe_human(&self, _: &mut Belief, _: &[usize], _: &mut Rng) {}
        }
        impl TeamCost for Asks {
            fn team_cost(&self, _: Planned<'_>, robot: Planned<'_>, _: &[usize], _: GoalId) -> f64 {
                if robot.belief.entropy(0) < 0.1 {
                    2.0
                } else {
                    6.0
                }
            }
        }
        // The human knows sub-state 0, the robot does not.
        let robot = Belief::new(vec![Categorical::uniform(2), Categorical::delta(2, 0)]);
        let mind = wrong_human();
        let d = mind.decide_by_value(&Asks, &robot, &[1, 0], 1.0, 3);
        assert_eq!(d.utterance, Utterance::Request { factor: 0 }, "{:?}", d.scores);
        assert!((d.scores.iter().find(|s| s.utterance == d.utterance).unwrap().reward - 3.0).abs() < 1e-12);
    }

    #[test]
    fn a_request_is_not_credited_with_the_difference_between_two_guesses_of_the_world() {
        // The team's cost depends on the world alone (what the answer reveals), not on what the
        // robot knows of it: asking saves nothing, however far the robot's guess is from the
        // human's knowledge.
        struct WorldOnly;
        impl GomaDomain for WorldOnly {
            type Action = u8;
            fn action_values(&self, _: Agent, _: &Belief, _: &[usize], _: GoalId) -> Vec<(u8, f64)> {
                vec![(0, 1.0)]
            }
            fn observe_human(&self, _: &mut Belief, _: &[usize], _: &mut Rng) {}
        }
        impl TeamCost for WorldOnly {
            fn team_cost(&self, _: Planned<'_>, _: Planned<'_>, world: &[usize], _: GoalId) -> f64 {
                if world[0] == 1 {
                    10.0
                } else {
                    2.0
                }
            }
        }
        // The robot guesses sub-state 0 is 1 (costly); the human knows it is 0.
        let robot = Belief::new(vec![Categorical::uniform(2), Categorical::delta(2, 0)]);
        let d = wrong_human().decide_by_value(&WorldOnly, &robot, &[1, 0], 1.0, 3);
        assert_eq!(d.utterance, Utterance::None, "{:?}", d.scores);
        let ask = d.scores.iter().find(|s| s.utterance == Utterance::Request { factor: 0 }).expect("scored");
        assert!((ask.reward + 1.0).abs() < 1e-12, "{:?}", d.scores);
    }
}
