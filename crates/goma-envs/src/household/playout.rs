//! GOMA-value's play-outs in the household ([`goma_core::mind::playout`]): a candidate
//! utterance is worth the steps it saves when the rest of the episode is played through the
//! step API — the same [`World`], [`HumanPolicy`] and [`AssistantPolicy`] `goma eval` runs.
//!
//! **A sample** (one seed) draws, from the assistant's mind only:
//! - the human's goal from the goal posterior, and one particle of the human's belief;
//! - a world: every tracked object the assistant does not know is moved to where that
//!   particle's human knows it is, else to a place drawn from the assistant's belief (within
//!   what the particle allows); what the assistant knows and what anyone holds stay as they are;
//! - the human: the simulated human's own policy on that particle, pursuing that goal, having
//!   asked for the request the assistant heard, at the node the assistant tracks it at;
//! - the assistant's continuation: its own body, belief and work list, its mind frozen (no
//!   propagation, no goal inference) and silent after this step ([`Helper::frozen`]).
//!
//! **A play-out** from a sample: at this step the human chooses on its own and the assistant
//! acts after saying the candidate (or nothing); the message reaches the human at the next step,
//! as the environment delivers it; then the team steps (`runner::team_step`) until the
//! sampled goal holds, the step limit, or the horizon. Its cost is the steps taken. Both
//! branches of a comparison run on one sample with the same seeds (common random numbers).
//!
//! **Candidates** are GOMA's own: every share of what the assistant knows and every request of
//! what some particle's human knows that [`goma_core::GomaDomain::may_say`] allows. The cheap
//! bound that prunes them: a share is played out only if some particle's human lacks the
//! object and some likely goal (posterior above [`NEEDED`]) names its class; a request only if
//! some particle's human knows the object and some likely goal names its class. Those left are
//! ordered by that goal probability times the share of particles the message would inform, and
//! the first [`goma_core::PlayoutConfig::candidates`] are played out.

use goma_core::{
    decide_by_playouts, derive_seed, seeded_rng, Belief, Categorical, GomaDomain, Mind, Rng, Sample, Utterance,
};
use rand::RngExt;

use super::agents::{Body, SimHuman};
use super::assistant::Helper;
use super::env::{AssistantPolicy, HumanPolicy, World};
use super::goal::{goal_satisfied, Goal};
use super::layout::{relocate, Layout};
use super::speaker::{utterance_speech, Scene, Speech};
use crate::eval::UTTERANCE_COST;
use crate::step_log::UtteranceScore;

/// A goal hypothesis counts as likely for the cheap bound above this posterior probability.
pub const NEEDED: f64 = 0.01;

/// One GOMA-value decision: the speech, and every candidate's score (its mean saving on the
/// selection set less the price; the chosen one's lower confidence bound less the price).
pub(crate) fn decide(scene: &Scene<'_>, helper: &Helper, world: &World) -> (Speech, Vec<UtteranceScore>) {
    let Some(mind) = helper.mind.as_ref() else { return (Speech::default(), Vec::new()) };
    let candidates = candidates(scene, helper, mind);
    let config = &helper.config.goma.playout;
    let start = Start { scene, helper, mind, world, frozen: helper.frozen() };
    let play = |k: Option<usize>, s: Sample| start.play_out(k.map(|k| &candidates[k]), s, config.horizon);
    let d = decide_by_playouts(candidates.len(), UTTERANCE_COST, config, helper.decision_seed(scene.t), play);
    let mut scored = vec![goma_core::Scored { utterance: Utterance::None, reward: 0.0 }];
    for (k, u) in candidates.iter().enumerate() {
        let reward = match d.estimate {
            Some((best, _, lower)) if best == k => lower,
            _ => d.selection[k],
        };
        scored.push(goma_core::Scored { utterance: u.clone(), reward: reward - UTTERANCE_COST });
    }
    let scores = crate::step_log::symbolic_scores(&scored, &super::goma::HouseholdVocabulary { layout: scene.layout });
    let said = d.chosen.map_or(Utterance::None, |k| candidates[k].clone());
    (utterance_speech(scene.layout, scene.graph, said), scores)
}

/// One play-out of `said` (`None`: silence) on `sample` from the decision `scene` and `helper`
/// face in `world` (for tests and inspection; [`decide`] runs many).
#[cfg(test)]
pub(crate) fn play_out_once(
    scene: &Scene<'_>,
    helper: &Helper,
    world: &World,
    said: Option<&Utterance>,
    sample: Sample,
) -> f64 {
    let Some(mind) = helper.mind.as_ref() else { return f64::NAN };
    Start { scene, helper, mind, world, frozen: helper.frozen() }.play_out(
        said,
        sample,
        helper.config.goma.playout.horizon,
    )
}

/// GOMA's candidates that pass the cheap bound, most promising first, at most as many as the
/// settings play out.
fn candidates(scene: &Scene<'_>, helper: &Helper, mind: &Mind) -> Vec<Utterance> {
    let (layout, h_max) = (scene.layout, helper.config.h_max);
    let view = helper.view(layout, scene.graph, scene.human_at, false);
    let robot = &helper.body.belief.belief;
    let particles = mind.particles();
    let knows = |b: &Belief, n: usize| b.entropy(n) < h_max;
    let share_informed = |n: usize| particles.iter().filter(|b| !knows(b, n)).count();
    let request_informed = |n: usize| particles.iter().filter(|b| knows(b, n)).count();
    let wanted = |n: usize| class_probability(helper, mind, &layout.object_class[n]);
    let mut ranked: Vec<(f64, Utterance)> = Vec::new();
    for n in 0..layout.objects.len() {
        let (u, informed) = if knows(robot, n) {
            (Utterance::Share { factor: n, value: robot.factor(n).clone() }, share_informed(n))
        } else {
            (Utterance::Request { factor: n }, request_informed(n))
        };
        let p = wanted(n);
        if informed > 0 && p > 0.0 && view.may_say(&u) {
            ranked.push((p * informed as f64 / particles.len().max(1) as f64, u));
        }
    }
    // Stable: ties keep the objects' order.
    ranked.sort_by(|a, b| b.0.total_cmp(&a.0));
    ranked.into_iter().take(helper.config.goma.playout.candidates).map(|(_, u)| u).collect()
}

/// The posterior probability, over likely goals, that the goal names `class`.
fn class_probability(helper: &Helper, mind: &Mind, class: &str) -> f64 {
    let goals = &helper.goal_space.goals;
    mind.goals()
        .probs()
        .iter()
        .zip(goals)
        .filter(|(&p, g)| p > NEEDED && g.iter().any(|q| q.class == class))
        .map(|(&p, _)| p)
        .sum()
}

/// What every play-out of one decision starts from.
struct Start<'a> {
    scene: &'a Scene<'a>,
    helper: &'a Helper,
    mind: &'a Mind,
    world: &'a World,
    /// The assistant's continuation ([`Helper::frozen`]), copied into every play-out.
    frozen: Helper,
}

impl Start<'_> {
    /// The steps the team takes from now on, `said` said now (`None`: silence), on `sample`,
    /// at most `horizon`. Sample `j` of `n` takes particle `j mod L` and the goal at the
    /// posterior's quantile `(j + u) / n` (stratified draws: less noise for the same play-outs).
    fn play_out(&self, said: Option<&Utterance>, sample: Sample, horizon: u32) -> f64 {
        let (layout, t, seed) = (self.scene.layout, self.scene.t, sample.seed);
        let mut rng = seeded_rng(derive_seed(seed, &[0]));
        let u = (sample.index as f64 + rng.random::<f64>()) / sample.of.max(1) as f64;
        let goal = self.goal_at(u);
        let particles = self.mind.particles();
        let particle = &particles[sample.index % particles.len()];
        let mut world = self.world.clone();
        self.imagine_world(&mut world, particle, &mut rng);
        let mut human = HumanPolicy::imagined(layout.clone(), self.imagined_human(particle, &goal, seed), t);
        let mut frozen = self.frozen.clone();
        frozen.body.reseed(derive_seed(seed, &[2]));
        let mut assistant = AssistantPolicy::continuation(layout, frozen, self.scene.human_at, t);
        let speech = said.map_or_else(Speech::default, |u| utterance_speech(layout, self.scene.graph, u.clone()));
        let (h, mut to_assistant) = human.step_line(&world, &[]);
        let a = assistant.act_after(&world, &speech);
        world.step_lines([h, a]);
        assistant.take_outcomes(&world);
        let mut to_human = speech.messages;
        let mut steps = 1;
        let limit = super::runner::MAX_STEPS;
        while !goal_satisfied(&goal, &world.graph) && world.t < limit && steps < horizon {
            let step = super::runner::team_step(
                &mut world,
                &mut human,
                Some(&mut assistant),
                &to_human,
                &to_assistant,
                &mut |_, _| {},
            );
            to_human = step.assistant_says;
            to_assistant = step.human_says;
            steps += 1;
        }
        f64::from(steps)
    }

    /// The goal at quantile `u` of the posterior.
    fn goal_at(&self, mut u: f64) -> Goal {
        let probs = self.mind.goals().probs();
        let mut g = probs.len() - 1;
        for (i, &p) in probs.iter().enumerate() {
            if u < p {
                g = i;
                break;
            }
            u -= p;
        }
        self.helper.goal_space.goals.get(g).cloned().unwrap_or_else(|| self.helper.request.clone())
    }

    /// Move every tracked object the assistant does not know, and nobody holds, to where
    /// `particle`'s human knows it is, else to a place drawn from the assistant's belief within
    /// what the particle allows.
    fn imagine_world(&self, world: &mut World, particle: &Belief, rng: &mut Rng) {
        let (layout, h_max) = (self.scene.layout, self.helper.config.h_max);
        let robot = &self.helper.body.belief.belief;
        for (n, &object) in layout.objects.iter().enumerate() {
            if robot.entropy(n) < h_max || world.graph.holder_of(object).is_some() {
                continue;
            }
            let value = imagined_place(layout, robot.factor(n), particle.factor(n), particle.entropy(n) < h_max, rng);
            if let Some(v) = value {
                relocate(&mut world.graph, layout, object, v);
            }
        }
    }

    /// The simulated human on `particle`, pursuing `goal`, having asked for the request.
    fn imagined_human(&self, particle: &Belief, goal: &Goal, seed: u64) -> SimHuman {
        let mut belief = self.helper.body.belief.clone();
        belief.belief = particle.clone();
        let body = Body::imagined(0, belief, self.scene.human_at, derive_seed(seed, &[1]));
        SimHuman::imagined(body, goal.clone(), self.helper.request.clone(), self.helper.config.clone())
    }
}

/// Where an unknown object is imagined: the particle's value when its human knows it (and the
/// assistant's belief allows it), else a draw from the assistant's belief times the particle's
/// over places (hands excluded), else from the assistant's belief alone.
fn imagined_place(
    layout: &Layout,
    robot: &Categorical,
    particle: &Categorical,
    particle_knows: bool,
    rng: &mut Rng,
) -> Option<usize> {
    let places = layout.places.len();
    if particle_knows && particle.argmax() < places && robot.prob(particle.argmax()) > 0.0 {
        return Some(particle.argmax());
    }
    let joint: Vec<f64> =
        (0..robot.len()).map(|v| if v < places { robot.prob(v) * particle.prob(v) } else { 0.0 }).collect();
    let alone: Vec<f64> = (0..robot.len()).map(|v| if v < places { robot.prob(v) } else { 0.0 }).collect();
    let pick = Categorical::from_weights(joint).or_else(|| Categorical::from_weights(alone))?;
    Some(pick.sample(rng))
}
