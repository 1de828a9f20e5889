//! The robot's level-1 mind and Algorithm 1 of the paper: goal inference, particles of the
//! human's belief, and the alignment optimizer that scores every utterance by the KL divergence
//! it would cause between plans (Eq. 2–4), evaluated in parallel over particles × augmented
//! beliefs.

use std::collections::BTreeMap;
use std::hash::Hash;

use rand::RngExt;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::belief::{Belief, Categorical};
use crate::goal::{GoalId, GoalPosterior};
use crate::policy::{kl, Policy};
use crate::seed::{derive_seed, seeded_rng, Rng};
use crate::utterance::Utterance;

pub mod playout;
pub use playout::{decide_by_playouts, PlayoutConfig, PlayoutDecision, Sample};

/// Whose plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Agent {
    /// The human H.
    Human,
    /// The robot assistant R.
    Robot,
}

/// GOMA's settings. Defaults: L = 10 particles (the paper's), β = 2 per step of cost,
/// ε = 0.05, `H_max` = 0.1 nats, C = 0.5 nats.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GomaConfig {
    /// Number of particles L of the human's belief.
    pub particles: usize,
    /// Boltzmann rationality β of policies over costs-to-go.
    pub beta: f64,
    /// ε of the smoothing that keeps KL finite.
    pub epsilon: f64,
    /// Entropy (nats) below which a sub-state is knowledge.
    pub h_max: f64,
    /// Communication cost C of one utterance, subtracted from its reward.
    pub comm_cost: f64,
    /// How GOMA-value plays the team out ([`playout`]).
    #[serde(default)]
    pub playout: PlayoutConfig,
}

impl Default for GomaConfig {
    fn default() -> Self {
        Self { particles: 10, beta: 2.0, epsilon: 0.05, h_max: 0.1, comm_cost: 0.5, playout: PlayoutConfig::default() }
    }
}

impl GomaConfig {
    /// Check the settings; the error names the bad one.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if self.particles == 0 {
            return Err(ConfigError::NoParticles);
        }
        for (name, value) in
            [("beta", self.beta), ("epsilon", self.epsilon), ("h_max", self.h_max), ("comm_cost", self.comm_cost)]
        {
            if !value.is_finite() || value < 0.0 {
                return Err(ConfigError::Negative { name, value });
            }
        }
        if self.epsilon == 0.0 || self.epsilon > 1.0 {
            return Err(ConfigError::Epsilon(self.epsilon));
        }
        let p = &self.playout;
        if p.playouts == 0 || p.horizon == 0 || p.candidates == 0 {
            return Err(ConfigError::Playout(format!(
                "playouts, horizon and candidates must be at least 1, got {}, {} and {}",
                p.playouts, p.horizon, p.candidates
            )));
        }
        if !(p.confidence > 0.0 && p.confidence < 1.0) {
            return Err(ConfigError::Playout(format!("confidence must be in (0, 1), got {}", p.confidence)));
        }
        Ok(())
    }
}

/// A [`GomaConfig`] that cannot be used; the message names the setting.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// `particles` is 0.
    #[error("particles must be at least 1")]
    NoParticles,
    /// A setting that must be a finite non-negative number is not.
    #[error("{name} must be a finite non-negative number, got {value}")]
    Negative {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// ε outside (0, 1].
    #[error("epsilon must be in (0, 1], got {0}")]
    Epsilon(f64),
    /// A play-out setting out of its range (the message names it).
    #[error("{0}")]
    Playout(String),
}

/// What GOMA needs from a domain: costs-to-go of next actions from an off-the-shelf planner,
/// and how the human observes. Implementations must be deterministic functions of their inputs.
pub trait GomaDomain: Sync {
    /// A next action of either agent.
    type Action: Clone + Eq + Hash + Send + Sync + std::fmt::Debug;

    /// Costs-to-go (lower is better; infinite for impossible) of `agent`'s next actions when it
    /// plans on the determinised state `sample` (one value per sub-state), knowing the sub-states
    /// its `belief` is certain about, toward goal `goal`. One call is one planner call.
    fn action_values(&self, agent: Agent, belief: &Belief, sample: &[usize], goal: GoalId) -> Vec<(Self::Action, f64)>;

    /// A key equal for two goals whenever they give `agent` the same action values now
    /// (lets GOMA plan once per key). Default: the goal itself.
    fn goal_key(&self, agent: Agent, goal: GoalId) -> u64 {
        let _ = agent;
        goal as u64
    }

    /// Whether sub-state `factor` can change `agent`'s plan toward `goal`: a pruning hint only.
    /// Returning `false` must be safe: GOMA then takes the merged plan to equal the plain one
    /// without asking the planner. Speaking rules belong in [`GomaDomain::may_say`]. Default:
    /// always.
    fn relevant(&self, agent: Agent, factor: usize, goal: GoalId) -> bool {
        let _ = (agent, factor, goal);
        true
    }

    /// Whether the robot may say `utterance` now (the domain's speaking rules, e.g. "nothing is
    /// said twice"). An utterance it may not say is neither planned for nor scored. Default:
    /// everything may be said.
    fn may_say(&self, utterance: &Utterance) -> bool {
        let _ = utterance;
        true
    }

    /// Sample what the human observes when the world is `state`, and fold it into `particle`.
    fn observe_human(&self, particle: &mut Belief, state: &[usize], rng: &mut Rng);
}

/// A likelihood of evidence under each goal, e.g. `P(a_H | g)` or `P(u_H | g)`. The built-in
/// [`BoltzmannActions`] is one; a Python or LLM callback is another.
pub trait GoalLikelihood<E> {
    /// Likelihood of `evidence` under `goal` (need not be normalised across goals).
    fn likelihood(&self, evidence: &E, goal: GoalId) -> f64;
}

impl<E, F: Fn(&E, GoalId) -> f64> GoalLikelihood<E> for F {
    fn likelihood(&self, evidence: &E, goal: GoalId) -> f64 {
        self(evidence, goal)
    }
}

/// Boltzmann inverse planning: `P(a_H | g) = E_l[π_H(a_H | b_H^l, g)]`, the human's policy under
/// each goal, averaged over the particles given. Goals with the same [`GomaDomain::goal_key`]
/// share one planner call per particle.
pub struct BoltzmannActions<'a, D: GomaDomain> {
    /// The domain.
    pub domain: &'a D,
    /// Particles and their determinised samples.
    pub particles: Vec<(&'a Belief, Vec<usize>)>,
    /// β and ε.
    pub config: &'a GomaConfig,
    cache: std::sync::Mutex<BTreeMap<u64, Vec<Policy<D::Action>>>>,
}

impl<'a, D: GomaDomain> BoltzmannActions<'a, D> {
    /// Build from particles and their samples.
    pub fn new(domain: &'a D, particles: Vec<(&'a Belief, Vec<usize>)>, config: &'a GomaConfig) -> Self {
        Self { domain, particles, config, cache: std::sync::Mutex::new(BTreeMap::new()) }
    }
}

impl<D: GomaDomain> GoalLikelihood<D::Action> for BoltzmannActions<'_, D> {
    fn likelihood(&self, action: &D::Action, goal: GoalId) -> f64 {
        let key = self.domain.goal_key(Agent::Human, goal);
        let mut cache = self.cache.lock().expect("likelihood cache");
        let policies = cache.entry(key).or_insert_with(|| {
            self.particles
                .iter()
                .map(|(b, s)| Policy::boltzmann(&self.domain.action_values(Agent::Human, b, s, goal), self.config.beta))
                .collect()
        });
        let n = policies.len().max(1) as f64;
        let eps = self.config.epsilon;
        policies.iter().map(|p| (1.0 - eps) * p.prob(action) + eps / p.outcomes().max(1) as f64).sum::<f64>() / n
    }
}

/// The robot's mind `M_R`: goal posterior and particles of the human's level-0 belief. The
/// robot's own level-0 belief is kept by the caller and passed in.
///
/// Each particle is a belief *and* the determinisation the human plans on under it: one committed
/// value per sub-state, kept while the belief allows it, as a planner that commits to a guess
/// does (redrawing it every step would make the modelled human change its mind at random).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mind {
    /// `b(g_H)`.
    goals: GoalPosterior,
    /// `{b_{H,0}^{(l)}}`.
    particles: Vec<Belief>,
    /// The determinised state each particle's human plans on (one value per sub-state).
    samples: Vec<Vec<usize>>,
    /// Settings.
    config: GomaConfig,
}

/// The goal posterior at one moment, to go back to when the evidence since turns out void
/// (e.g. a human action that then failed): see [`Mind::checkpoint`].
#[derive(Debug, Clone, PartialEq)]
pub struct GoalCheckpoint(GoalPosterior);

/// The score of one candidate utterance.
#[derive(Debug, Clone, PartialEq)]
pub struct Scored {
    /// The utterance.
    pub utterance: Utterance,
    /// Its reward `KL − C` (0 for `None`).
    pub reward: f64,
}

/// The outcome of one GOMA step.
#[derive(Debug, Clone)]
pub struct Decision<A> {
    /// The chosen utterance (the argmax; `None` when nothing beats 0).
    pub utterance: Utterance,
    /// Every candidate with its reward, `None` first.
    pub scores: Vec<Scored>,
    /// The robot's particle-averaged policy `Σ_l π_R(·|b_R, g^l) / L`.
    pub robot_policy: Policy<A>,
    /// The human policy expected by the robot, `E_l[π_H(·|b_H^l, s^l, g^l)]`.
    pub human_policy: Policy<A>,
    /// Planner calls made.
    pub planner_calls: usize,
}

impl Mind {
    /// A mind with a goal prior and initial particles (`config.particles` is set to their
    /// number); `seed` draws each particle's determinisation from its belief.
    pub fn new(goals: GoalPosterior, particles: Vec<Belief>, mut config: GomaConfig, seed: u64) -> Self {
        config.particles = particles.len();
        let samples = particles
            .iter()
            .enumerate()
            .map(|(l, p)| p.sample(&mut seeded_rng(derive_seed(seed, &[l as u64]))))
            .collect();
        Self { goals, particles, samples, config }
    }

    /// `b(g_H)`, the goal posterior.
    pub fn goals(&self) -> &GoalPosterior {
        &self.goals
    }

    /// The particles `{b_{H,0}^{(l)}}` of the human's belief.
    pub fn particles(&self) -> &[Belief] {
        &self.particles
    }

    /// The determinised state each particle's human plans on (one value per sub-state).
    pub fn samples(&self) -> &[Vec<usize>] {
        &self.samples
    }

    /// The settings.
    pub fn config(&self) -> &GomaConfig {
        &self.config
    }

    /// Replace the goal posterior (e.g. the goal was told, or an outside likelihood replaced
    /// the built-in one).
    pub fn replace_goals(&mut self, goals: GoalPosterior) {
        self.goals = goals;
    }

    /// The goal posterior now, to [`Mind::restore`] later.
    pub fn checkpoint(&self) -> GoalCheckpoint {
        GoalCheckpoint(self.goals.clone())
    }

    /// Go back to the goal posterior of `checkpoint`.
    pub fn restore(&mut self, checkpoint: GoalCheckpoint) {
        self.goals = checkpoint.0;
    }

    /// The human is known to believe sub-state `factor` has `value` (it said so): every
    /// particle observes it.
    pub fn tell(&mut self, factor: usize, value: usize) {
        for b in &mut self.particles {
            b.factor_mut(factor).observe(value);
        }
    }

    /// The human is known not to know sub-state `factor` (it said so): every particle that was
    /// certain of it (entropy below `h_max`) goes back to `prior` for it.
    pub fn forget(&mut self, factor: usize, prior: &Categorical, h_max: f64) {
        for b in &mut self.particles {
            if b.entropy(factor) < h_max {
                b.set_factor(factor, prior.clone());
            }
        }
    }

    /// Let each particle's human move its determinisation on: `propose(l, sample)` returns
    /// `(factor, value)` moves for particle `l` (computed from its sample before any move);
    /// a move is kept only where the particle's belief allows the value.
    pub fn move_samples(&mut self, mut propose: impl FnMut(usize, &[usize]) -> Vec<(usize, usize)>) {
        for (l, sample) in self.samples.iter_mut().enumerate() {
            for (factor, value) in propose(l, sample) {
                if self.particles[l].factor(factor).prob(value) > 1e-9 {
                    sample[factor] = value;
                }
            }
        }
    }

    /// This mind with `particles` particles, cycling the ones it has (for benchmarks that vary L).
    #[must_use]
    pub fn with_particle_count(&self, particles: usize) -> Mind {
        let mut mind = self.clone();
        if particles != mind.particles.len() && !mind.particles.is_empty() {
            mind.particles = (0..particles).map(|l| self.particles[l % self.particles.len()].clone()).collect();
            mind.samples = (0..particles).map(|l| self.samples[l % self.samples.len()].clone()).collect();
            mind.config.particles = particles;
        }
        mind
    }

    /// Particle `l`'s determinisation made consistent with its belief: a value the belief rules
    /// out, or one other than a value it is certain of, is redrawn (with `seed`).
    fn consistent_sample(&self, l: usize, seed: u64) -> Vec<usize> {
        let p = &self.particles[l];
        let mut s = self.samples.get(l).cloned().unwrap_or_default();
        s.resize(p.len(), usize::MAX);
        for (n, v) in s.iter_mut().enumerate() {
            let f = p.factor(n);
            let certain = f.prob(f.argmax()) > 0.999;
            if *v >= f.len() || f.prob(*v) <= 1e-9 || (certain && *v != f.argmax()) {
                *v = if certain {
                    f.argmax()
                } else {
                    f.sample(&mut seeded_rng(derive_seed(seed, &[l as u64, n as u64])))
                };
            }
        }
        s
    }

    /// Goal inference from an observed human action by Boltzmann inverse planning
    /// ([`BoltzmannActions`]) over the first `particles` particles, each planned on its committed
    /// determinisation (`seed` redraws what its belief has ruled out). Returns false (posterior unchanged) when no goal explains the action.
    pub fn infer_from_action<D: GomaDomain>(
        &mut self,
        domain: &D,
        action: &D::Action,
        particles: usize,
        seed: u64,
    ) -> bool {
        let parts: Vec<(&Belief, Vec<usize>)> = (0..self.particles.len().min(particles.max(1)))
            .map(|l| (&self.particles[l], self.consistent_sample(l, derive_seed(seed, &[l as u64]))))
            .collect();
        let likelihood = BoltzmannActions::new(domain, parts, &self.config);
        let mut goals = self.goals.clone();
        let ok = goals.update(|g| likelihood.likelihood(action, g));
        drop(likelihood);
        self.goals = goals;
        ok
    }

    /// Goal inference: `b(g) ∝ P(e | g) b(g)`. Returns false (posterior unchanged) when the
    /// evidence is impossible under every goal or the likelihood is not a finite number.
    pub fn update_goals<E>(&mut self, likelihood: &impl GoalLikelihood<E>, evidence: &E) -> bool {
        self.goals.update(|g| likelihood.likelihood(evidence, g))
    }

    /// Propagate the particles one step: each samples a world state from the robot's belief,
    /// the human's observation of it, and takes in what the robot said last step; its
    /// determinisation keeps every value the new belief still allows.
    pub fn propagate<D: GomaDomain>(&mut self, domain: &D, robot_belief: &Belief, said: &Utterance, seed: u64) {
        let results: Vec<Belief> = self
            .particles
            .par_iter()
            .enumerate()
            .map(|(l, p)| {
                let mut rng = seeded_rng(derive_seed(seed, &[l as u64]));
                let mut p = p.clone();
                let state = robot_belief.sample(&mut rng);
                domain.observe_human(&mut p, &state, &mut rng);
                if let Utterance::Share { factor, value } = said {
                    p.set_factor(*factor, value.clone());
                }
                p
            })
            .collect();
        self.particles = results;
        self.samples =
            (0..self.particles.len()).map(|l| self.consistent_sample(l, derive_seed(seed, &[l as u64, 3]))).collect();
    }

    /// The union of the particles' knowledge `K̂_H` (requests are scored for its sub-states the
    /// robot does not know).
    pub fn human_knowledge(&self) -> Vec<usize> {
        let mut k: Vec<usize> = self.particles.iter().flat_map(|p| p.knowledge(self.config.h_max)).collect();
        k.sort_unstable();
        k.dedup();
        k
    }

    /// One GOMA step (Algorithm 1, lines 10–30): sample goals and determinisations, plan for every
    /// particle × augmented belief in parallel, score every utterance and pick the best.
    /// `robot_sample` is the robot's determinised state; `seed` fixes this step's samples, so the
    /// result is the same for any number of threads.
    pub fn decide<D: GomaDomain>(
        &self,
        domain: &D,
        robot_belief: &Belief,
        robot_sample: &[usize],
        seed: u64,
    ) -> Decision<D::Action> {
        let draws = self.draw(seed);
        let robot = RobotState { belief: robot_belief, sample: robot_sample };
        let k_r = robot_belief.knowledge(self.config.h_max);
        let table = JobTable::build(self, domain, &robot, &k_r, &draws.goals);
        let policies = table.run(self, domain, &robot, &draws);
        let plans = BasePlans::new(self, domain, &table, &policies, &draws.goals);
        let mut scores = vec![Scored { utterance: Utterance::None, reward: 0.0 }];
        scores.extend(self.score_shares(&table, &policies, &plans, &robot, &k_r));
        scores.extend(self.score_requests(domain, &table, &policies, &plans, &draws.goals));
        let best = best_score(&scores);
        Decision {
            utterance: scores[best].utterance.clone(),
            scores,
            robot_policy: plans.robot_policy,
            human_policy: plans.human_policy,
            planner_calls: table.jobs.len(),
        }
    }

    /// Per particle: a goal and a determinised human state for this step.
    fn draw(&self, seed: u64) -> Draws {
        let l_count = self.particles.len();
        let mut draws = Draws { goals: Vec::with_capacity(l_count), human_samples: Vec::with_capacity(l_count) };
        for l in 0..l_count {
            let mut rng = seeded_rng(derive_seed(seed, &[l as u64, 1]));
            draws.goals.push(sample_goal(&self.goals, &mut rng));
            draws.human_samples.push(self.consistent_sample(l, derive_seed(seed, &[l as u64, 2])));
        }
        draws
    }

    /// The reward of sharing each sub-state the robot knows: the KL between the human's
    /// plans with and without it, less C (Eq. 3).
    fn score_shares<A: Clone + Eq + Hash>(
        &self,
        table: &JobTable,
        policies: &[Policy<A>],
        plans: &BasePlans<A>,
        robot: &RobotState<'_>,
        k_r: &[usize],
    ) -> Vec<Scored> {
        let l_count = self.particles.len();
        let mut scores = Vec::new();
        for &n in k_r {
            if (0..l_count).all(|l| !table.human.contains_key(&(l, Some(n)))) {
                continue; // no particle's plan can change (or it may not be said): KL would be 0
            }
            let merged: Vec<Policy<A>> = (0..l_count)
                .map(|l| {
                    table.human.get(&(l, Some(n))).map_or_else(|| plans.human_base[l].clone(), |&j| policies[j].clone())
                })
                .collect();
            let reward =
                kl(&Policy::mixture(&merged), &plans.human_policy, self.config.epsilon) - self.config.comm_cost;
            scores.push(Scored { utterance: share(n, robot.belief), reward });
        }
        scores
    }

    /// The reward of asking about each sub-state some particle's human knows and the robot
    /// does not: the KL between the robot's plans with and without the answer, less C (Eq. 4).
    fn score_requests<D: GomaDomain>(
        &self,
        domain: &D,
        table: &JobTable,
        policies: &[Policy<D::Action>],
        plans: &BasePlans<D::Action>,
        goals: &[GoalId],
    ) -> Vec<Scored> {
        let cfg = &self.config;
        let mut scores = Vec::new();
        for &n in &table.request_candidates {
            let merged: Vec<Policy<D::Action>> = (0..self.particles.len())
                .map(|l| {
                    let key = domain.goal_key(Agent::Robot, goals[l]);
                    let known = self.particles[l].entropy(n) < cfg.h_max;
                    let v = self.particles[l].factor(n).argmax();
                    match table.robot.get(&(key, Some((n, v)))) {
                        Some(&j) if known => policies[j].clone(),
                        _ => plans.robot_base[l].clone(),
                    }
                })
                .collect();
            let reward = kl(&Policy::mixture(&merged), &plans.robot_policy, cfg.epsilon) - cfg.comm_cost;
            scores.push(Scored { utterance: Utterance::Request { factor: n }, reward });
        }
        scores
    }
}

/// The robot's own belief and determinisation, as GOMA plans for it.
struct RobotState<'a> {
    belief: &'a Belief,
    sample: &'a [usize],
}

/// What one decision draws per particle.
struct Draws {
    goals: Vec<GoalId>,
    human_samples: Vec<Vec<usize>>,
}

fn share(factor: usize, robot_belief: &Belief) -> Utterance {
    Utterance::Share { factor, value: robot_belief.factor(factor).clone() }
}

/// One planner call of a decision.
enum Job {
    Human { l: usize, merged: Option<usize> },
    Robot { key_goal: GoalId, merged: Option<(usize, usize)> },
}

/// The planner calls of one decision: the human's base plan per particle and one per relevant
/// robot knowledge merged into it; the robot's base plan per goal key and one per relevant
/// human knowledge merged into it, deduplicated by goal key and merged value.
struct JobTable {
    jobs: Vec<Job>,
    human: BTreeMap<(usize, Option<usize>), usize>,
    robot: BTreeMap<(u64, Option<(usize, usize)>), usize>,
    request_candidates: Vec<usize>,
}

/// What the job table is built from.
struct JobInputs<'a, D> {
    mind: &'a Mind,
    domain: &'a D,
    robot: &'a RobotState<'a>,
    k_r: &'a [usize],
}

impl JobTable {
    fn build<D: GomaDomain>(mind: &Mind, domain: &D, robot: &RobotState<'_>, k_r: &[usize], goals: &[GoalId]) -> Self {
        let mut table = JobTable {
            jobs: Vec::new(),
            human: BTreeMap::new(),
            robot: BTreeMap::new(),
            request_candidates: Vec::new(),
        };
        let inputs = JobInputs { mind, domain, robot, k_r };
        for l in 0..mind.particles.len() {
            table.add_human_jobs(&inputs, l, goals[l]);
        }
        for l in 0..mind.particles.len() {
            table.add_robot_jobs(&inputs, l, goals[l]);
        }
        table.request_candidates.sort_unstable();
        table
    }

    /// Particle `l`'s plain plan, and one per robot knowledge that may change it.
    fn add_human_jobs<D: GomaDomain>(&mut self, inputs: &JobInputs<'_, D>, l: usize, goal: GoalId) {
        let JobInputs { mind, domain, robot, k_r } = inputs;
        self.human.insert((l, None), self.jobs.len());
        self.jobs.push(Job::Human { l, merged: None });
        for &n in *k_r {
            if mind.particles[l].factor(n) == robot.belief.factor(n)
                || !domain.relevant(Agent::Human, n, goal)
                || !domain.may_say(&share(n, robot.belief))
            {
                continue;
            }
            self.human.insert((l, Some(n)), self.jobs.len());
            self.jobs.push(Job::Human { l, merged: Some(n) });
        }
    }

    /// The robot's plain plan for particle `l`'s goal key, and one per answer it may get.
    fn add_robot_jobs<D: GomaDomain>(&mut self, inputs: &JobInputs<'_, D>, l: usize, goal: GoalId) {
        let JobInputs { mind, domain, robot, k_r } = inputs;
        let key = domain.goal_key(Agent::Robot, goal);
        let jobs = &mut self.jobs;
        self.robot.entry((key, None)).or_insert_with(|| {
            jobs.push(Job::Robot { key_goal: goal, merged: None });
            jobs.len() - 1
        });
        // Requests are for what the robot does not know: merging a human's belief into a
        // sub-state the robot is certain of could only make it wrong.
        let particle = &mind.particles[l];
        for n in particle.knowledge(mind.config.h_max).into_iter().filter(|n| !k_r.contains(n)) {
            if !domain.may_say(&Utterance::Request { factor: n }) {
                continue;
            }
            if !self.request_candidates.contains(&n) {
                self.request_candidates.push(n);
            }
            let v = particle.factor(n).argmax();
            if robot.belief.factor(n) == particle.factor(n) || !domain.relevant(Agent::Robot, n, goal) {
                continue;
            }
            let jobs = &mut self.jobs;
            self.robot.entry((key, Some((n, v)))).or_insert_with(|| {
                jobs.push(Job::Robot { key_goal: goal, merged: Some((n, v)) });
                jobs.len() - 1
            });
        }
    }

    /// Every planner call, in parallel; one policy per job.
    fn run<D: GomaDomain>(
        &self,
        mind: &Mind,
        domain: &D,
        robot: &RobotState<'_>,
        draws: &Draws,
    ) -> Vec<Policy<D::Action>> {
        let beta = mind.config.beta;
        self.jobs
            .par_iter()
            .map(|job| match *job {
                Job::Human { l, merged } => {
                    let (belief, sample) = match merged {
                        None => (mind.particles[l].clone(), draws.human_samples[l].clone()),
                        Some(n) => {
                            let mut s = draws.human_samples[l].clone();
                            s[n] = robot.sample[n];
                            (mind.particles[l].merge(n, robot.belief), s)
                        }
                    };
                    Policy::boltzmann(&domain.action_values(Agent::Human, &belief, &sample, draws.goals[l]), beta)
                }
                Job::Robot { key_goal, merged } => {
                    let (belief, sample) = match merged {
                        None => (robot.belief.clone(), robot.sample.to_vec()),
                        Some((n, v)) => {
                            let mut b = robot.belief.clone();
                            b.set_factor(n, Categorical::delta(b.factor(n).len(), v));
                            let mut s = robot.sample.to_vec();
                            s[n] = v;
                            (b, s)
                        }
                    };
                    Policy::boltzmann(&domain.action_values(Agent::Robot, &belief, &sample, key_goal), beta)
                }
            })
            .collect()
    }
}

/// The plain (unmerged) plans of a decision and their particle mixtures.
struct BasePlans<A> {
    human_base: Vec<Policy<A>>,
    robot_base: Vec<Policy<A>>,
    human_policy: Policy<A>,
    robot_policy: Policy<A>,
}

impl<A: Clone + Eq + Hash> BasePlans<A> {
    fn new<D: GomaDomain<Action = A>>(
        mind: &Mind,
        domain: &D,
        table: &JobTable,
        policies: &[Policy<A>],
        goals: &[GoalId],
    ) -> Self {
        let l_count = mind.particles.len();
        let human_base: Vec<Policy<A>> = (0..l_count).map(|l| policies[table.human[&(l, None)]].clone()).collect();
        let robot_base: Vec<Policy<A>> = (0..l_count)
            .map(|l| policies[table.robot[&(domain.goal_key(Agent::Robot, goals[l]), None)]].clone())
            .collect();
        let human_policy = Policy::mixture(&human_base);
        let robot_policy = Policy::mixture(&robot_base);
        BasePlans { human_base, robot_base, human_policy, robot_policy }
    }
}

/// The index of the best score (the first of equals; `None`, at 0, unless something beats it).
fn best_score(scores: &[Scored]) -> usize {
    let mut best = 0;
    for (i, s) in scores.iter().enumerate() {
        if s.reward > scores[best].reward + 1e-12 {
            best = i;
        }
    }
    best
}

fn sample_goal(post: &GoalPosterior, rng: &mut Rng) -> GoalId {
    let u: f64 = rng.random();
    let mut acc = 0.0;
    for (g, p) in post.probs().iter().enumerate() {
        acc += p;
        if u < acc {
            return g;
        }
    }
    post.len() - 1
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::belief::Categorical;

    /// A domain whose human, on each observation, rules out one value of one sub-state.
    struct RulesOut(Option<(usize, usize)>);

    impl GomaDomain for RulesOut {
        type Action = u8;
        fn action_values(&self, _: Agent, _: &Belief, _: &[usize], _: GoalId) -> Vec<(u8, f64)> {
            vec![(0, 1.0)]
        }
        fn observe_human(&self, particle: &mut Belief, _: &[usize], _: &mut Rng) {
            if let Some((n, v)) = self.0 {
                particle.factor_mut(n).rule_out(v);
            }
        }
    }

    #[test]
    fn determinisations_stay_committed_until_the_belief_rules_them_out() {
        let belief = Belief::new(vec![Categorical::uniform(6); 3]);
        let mut mind = Mind::new(GoalPosterior::uniform(1), vec![belief.clone(); 4], GomaConfig::default(), 11);
        let start = mind.samples.clone();
        for t in 0..5 {
            mind.propagate(&RulesOut(None), &belief, &Utterance::None, t);
        }
        assert_eq!(mind.samples, start, "nothing observed: every particle keeps its guess");
        // Particle 0's guess for sub-state 1 is ruled out: only that value is redrawn.
        let guess = start[0][1];
        mind.propagate(&RulesOut(Some((1, guess))), &belief, &Utterance::None, 9);
        assert_ne!(mind.samples[0][1], guess);
        assert!(mind.particles[0].factor(1).prob(mind.samples[0][1]) > 0.0);
        assert_eq!((mind.samples[0][0], mind.samples[0][2]), (start[0][0], start[0][2]));
        for l in 1..4 {
            if start[l][1] != guess {
                assert_eq!(mind.samples[l], start[l], "particle {l} lost a guess its belief allows");
            }
        }
        // A share settles the sub-state: every particle's guess becomes the shared value.
        let said = Utterance::Share { factor: 2, value: Categorical::delta(6, 4) };
        mind.propagate(&RulesOut(None), &belief, &said, 10);
        assert!(mind.samples.iter().all(|s| s[2] == 4));
    }

    /// A domain where the human's plan follows sub-state 0 (two values, two actions), and
    /// the robot may be forbidden to share it.
    struct Follows {
        may_share: bool,
    }

    impl GomaDomain for Follows {
        type Action = u8;
        fn action_values(&self, _: Agent, belief: &Belief, sample: &[usize], _: GoalId) -> Vec<(u8, f64)> {
            let v = if belief.entropy(0) < 0.1 { belief.factor(0).argmax() } else { sample[0] };
            vec![(0, if v == 0 { 0.0 } else { 5.0 }), (1, if v == 1 { 0.0 } else { 5.0 })]
        }
        fn may_say(&self, utterance: &Utterance) -> bool {
            self.may_share || !matches!(utterance, Utterance::Share { .. })
        }
        fn observe_human(&self, _: &mut Belief, _: &[usize], _: &mut Rng) {}
    }

    #[test]
    fn a_share_that_changes_the_plan_is_chosen_unless_the_domain_forbids_it() {
        // The robot knows sub-state 0 is 1; the human believes it is 0.
        let robot = Belief::new(vec![Categorical::delta(2, 1)]);
        let human = Belief::new(vec![Categorical::delta(2, 0)]);
        let mind = Mind::new(GoalPosterior::uniform(1), vec![human; 3], GomaConfig::default(), 0);
        let d = mind.decide(&Follows { may_share: true }, &robot, &[1], 1);
        assert!(matches!(d.utterance, Utterance::Share { factor: 0, .. }), "{:?}", d.scores);
        let quiet = mind.decide(&Follows { may_share: false }, &robot, &[1], 1);
        assert_eq!(quiet.utterance, Utterance::None);
        assert_eq!(quiet.scores.len(), 1, "a share it may not say is not even scored");
        assert!(quiet.planner_calls < d.planner_calls, "nor planned for");
    }

    #[test]
    fn tell_forget_checkpoint_and_restore_change_only_what_they_say() {
        let prior = Categorical::uniform(4);
        let mut mind = Mind::new(
            GoalPosterior::uniform(2),
            vec![Belief::new(vec![prior.clone(); 2]); 3],
            GomaConfig::default(),
            5,
        );
        mind.tell(1, 3);
        assert!(mind.particles().iter().all(|p| p.factor(1).prob(3) > 0.999 && p.entropy(0) > 1.0));
        mind.forget(1, &prior, 0.1);
        assert!(mind.particles().iter().all(|p| p.factor(1) == &prior));
        let saved = mind.checkpoint();
        assert!(mind.update_goals(&|(): &(), g: GoalId| if g == 0 { 0.9 } else { 0.1 }, &()));
        assert!(mind.goals().prob(0) > 0.85);
        mind.restore(saved);
        assert!((mind.goals().prob(0) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn moved_samples_keep_only_values_the_belief_allows() {
        let mut belief = Belief::new(vec![Categorical::uniform(3)]);
        belief.factor_mut(0).rule_out(2);
        let mut mind = Mind::new(GoalPosterior::uniform(1), vec![belief; 2], GomaConfig::default(), 3);
        mind.move_samples(|l, _| vec![(0, if l == 0 { 2 } else { 1 })]);
        assert_ne!(mind.samples()[0][0], 2, "particle 0's belief rules 2 out");
        assert_eq!(mind.samples()[1][0], 1);
        let more = mind.with_particle_count(5);
        assert_eq!((more.particles().len(), more.config().particles), (5, 5));
        assert_eq!(more.samples()[3], mind.samples()[1]);
    }
}
