//! What the household assistant says: one [`Speaker`] per method, each holding its own state.
//! The assistant ([`Helper`]) keeps the body, the belief, goal inference and acting; a speaker
//! only watches what the assistant perceives and does, and picks this step's messages.
//!
//! Adding a method is one speaker type here and one line in
//! [`super::runner::HouseholdMethod::speaker`].

use std::fmt;

use goma_core::{derive_seed, seeded_rng, Rng, Utterance};
use rand::RngExt;

use super::agents::SimHuman;
use super::assistant::Helper;
use super::executor::{ScriptLine, Verb};
use super::graph::{NodeId, SceneGraph};
use super::layout::{visible_objects, Layout, Observation};
use super::message::share_message;
use super::message::Message;
use super::oracle::oracle_share;

/// Fewest steps between two CoELA messages.
pub const COELA_GAP: u32 = 4;
/// Most CoELA messages in an episode.
pub const COELA_MAX: u32 = 4;

pub use crate::experiment::step_log::UtteranceScore;

/// Where the assistant stands when it speaks: the layout, the graph now, where it believes the
/// human is, and the step.
#[derive(Debug, Clone, Copy)]
pub struct Scene<'a> {
    /// The layout the agents plan on.
    pub layout: &'a Layout,
    /// The graph now.
    pub graph: &'a SceneGraph,
    /// The node the human last walked to, as far as the assistant knows.
    pub human_at: Option<NodeId>,
    /// The step.
    pub t: u32,
    /// The world itself, for speakers that play the episode out (`goma-value`), which stay
    /// silent without it.
    pub world: Option<&'a super::env::World>,
}

/// What a speaker said this step.
#[derive(Debug)]
pub struct Speech {
    /// The messages to the human.
    pub messages: Vec<Message>,
    /// Tracked objects (layout indices) talked about, with whether their location was shared
    /// (the assistant neither repeats them nor fetches a shared one: the human will).
    pub about: Vec<(usize, bool)>,
    /// The utterance, for the mind's propagation of the human's belief (GOMA's own; `None`
    /// for the others, whose words the particles do not follow).
    pub said: Utterance,
}

impl Default for Speech {
    /// Silence.
    fn default() -> Self {
        Self { messages: Vec::new(), about: Vec::new(), said: Utterance::None }
    }
}

// A speaker is copied whole, behind its box (`dyn_clone`): an assistant's copy (a Python step
// tried on a copy and kept only once it finishes) copies its speaker's state too.
dyn_clone::clone_trait_object!(Speaker);

/// One method's way of speaking.
pub trait Speaker: fmt::Debug + Send + Sync + dyn_clone::DynClone {
    /// Watch what the assistant perceived (`helper` has already taken it in).
    fn observe(&mut self, _scene: &Scene<'_>, _helper: &Helper, _obs: &Observation) {}

    /// Watch a successful action of the assistant's own.
    fn acted(&mut self, _scene: &Scene<'_>, _line: &ScriptLine) {}

    /// This step's speech (called once the human has asked for help). `insight` is the
    /// simulated human, given only by the episode runner, to speakers that
    /// [`Speaker::reads_the_human`].
    fn speak(&mut self, scene: &Scene<'_>, helper: &Helper, insight: Option<&SimHuman>) -> Speech;

    /// The scores of its last decision (GOMA's; empty for the others).
    fn scores(&self) -> &[UtteranceScore] {
        &[]
    }

    /// Whether it needs the simulated human's mind (a reference, not an assistant to drive).
    fn reads_the_human(&self) -> bool {
        false
    }

    /// Whether the assistant answers the human's questions (`Where is plate(459)?`) with what
    /// it knows: every speaking method does; `no-comm` does not. Simulated humans never ask, so
    /// this only matters with a person in the human's seat.
    fn answers_questions(&self) -> bool {
        true
    }
}

/// `no-comm`: never speaks.
#[derive(Debug, Clone, Default)]
pub struct Silent;

impl Speaker for Silent {
    fn speak(&mut self, _: &Scene<'_>, _: &Helper, _: Option<&SimHuman>) -> Speech {
        Speech::default()
    }

    fn answers_questions(&self) -> bool {
        false
    }
}

/// An object outside the goal classes, which `goal-agnostic` may talk about too.
#[derive(Debug, Clone)]
struct Untracked {
    id: NodeId,
    /// The assistant knows where it is.
    known: bool,
    /// The human has seen it.
    human_seen: bool,
    /// It was mentioned.
    told: bool,
}

/// `goal-agnostic`: with probability 0.5 a step, shares a random known location of an object
/// the human has not seen (goal classes or not).
#[derive(Debug)]
pub struct GoalAgnostic {
    human_seen: Vec<bool>,
    others: Vec<Untracked>,
    rng: Rng,
}

impl Clone for GoalAgnostic {
    fn clone(&self) -> Self {
        Self { human_seen: self.human_seen.clone(), others: self.others.clone(), rng: goma_core::copy_rng(&self.rng) }
    }
}

impl GoalAgnostic {
    /// Seeded with the episode's seed; it knows each untracked object with the assistant's
    /// probability of knowing a location.
    pub fn new(layout: &Layout, graph: &SceneGraph, p_known: f64, seed: u64) -> Self {
        let mut rng = seeded_rng(derive_seed(seed, &[8]));
        let others = graph
            .nodes()
            .iter()
            .filter(|o| o.is_grabbable() && layout.object_of_node(o.id).is_none())
            .map(|o| Untracked { id: o.id, known: rng.random_bool(p_known), human_seen: false, told: false })
            .collect();
        Self { human_seen: vec![false; layout.objects.len()], others, rng: seeded_rng(derive_seed(seed, &[2])) }
    }
}

impl Speaker for GoalAgnostic {
    fn observe(&mut self, scene: &Scene<'_>, _: &Helper, obs: &Observation) {
        let with_human = obs.co_located.contains(&0);
        if with_human {
            for &(i, _) in &obs.seen {
                self.human_seen[i] = true;
            }
        }
        let visible = visible_objects(scene.graph, 1);
        for o in &mut self.others {
            if visible.contains(&o.id) {
                o.known = true;
                o.human_seen |= with_human;
            }
        }
    }

    fn speak(&mut self, scene: &Scene<'_>, helper: &Helper, _: Option<&SimHuman>) -> Speech {
        let mut speech = Speech::default();
        if !self.rng.random_bool(0.5) {
            return speech;
        }
        let (layout, belief) = (scene.layout, &helper.body.belief.belief);
        let tracked = (0..layout.objects.len()).filter(|&i| {
            let f = belief.factor(i);
            f.entropy() < helper.config.h_max
                && layout.holder_seat(f.argmax()).is_none()
                && !self.human_seen[i]
                && !helper.talked_about()[i]
        });
        let mut candidates: Vec<(NodeId, Option<usize>)> = tracked.map(|i| (layout.objects[i], Some(i))).collect();
        candidates.extend(self.others.iter().filter(|o| o.known && !o.human_seen && !o.told).map(|o| (o.id, None)));
        if candidates.is_empty() {
            return speech;
        }
        let (obj, tracked) = candidates[self.rng.random_range(0..candidates.len())];
        let value = match tracked {
            Some(i) => {
                speech.about.push((i, true));
                Some(belief.factor(i).argmax())
            }
            None => {
                if let Some(o) = self.others.iter_mut().find(|o| o.id == obj) {
                    o.told = true;
                }
                layout.locate(scene.graph, obj)
            }
        };
        speech.messages.extend(value.and_then(|v| share_message(layout, scene.graph, obj, v)));
        speech
    }
}

/// `coela`, an LLM-free stand-in for CoELA's observed behaviour: reports what it finds and
/// delivers for its *own* sub-goal (the request), at most [`COELA_MAX`] times an episode and
/// [`COELA_GAP`] steps apart.
#[derive(Debug, Clone)]
pub struct Coela {
    known_last_step: Vec<bool>,
    events: Vec<Message>,
    said: u32,
    last: Option<u32>,
}

impl Coela {
    /// Starting from what `helper` knows.
    pub fn new(layout: &Layout, helper: &Helper) -> Self {
        let known_last_step =
            (0..layout.objects.len()).map(|i| helper.body.belief.knows(i, helper.config.h_max)).collect();
        Self { known_last_step, events: Vec::new(), said: 0, last: None }
    }
}

impl Speaker for Coela {
    fn observe(&mut self, scene: &Scene<'_>, helper: &Helper, obs: &Observation) {
        let layout = scene.layout;
        let known_now: Vec<bool> =
            (0..layout.objects.len()).map(|i| helper.body.belief.knows(i, helper.config.h_max)).collect();
        for &(i, v) in &obs.seen {
            let mine = helper.request.iter().any(|p| p.class == layout.object_class[i]);
            if mine && !self.known_last_step[i] && known_now[i] {
                self.events.extend(share_message(layout, scene.graph, layout.objects[i], v));
            }
        }
        self.known_last_step = known_now;
    }

    fn acted(&mut self, scene: &Scene<'_>, line: &ScriptLine) {
        if matches!(line.verb, Verb::PutBack | Verb::PutIn) {
            let (layout, obj) = (scene.layout, line.args[0].id);
            if let (Some(_), Some(p)) = (layout.object_of_node(obj), layout.place_of_node(line.args[1].id)) {
                self.events.extend(share_message(layout, scene.graph, obj, p));
            }
        }
    }

    fn speak(&mut self, scene: &Scene<'_>, _: &Helper, _: Option<&SimHuman>) -> Speech {
        let ready = self.last.is_none_or(|l| scene.t >= l + COELA_GAP) && self.said < COELA_MAX;
        if !ready || self.events.is_empty() {
            return Speech::default();
        }
        self.said += 1;
        self.last = Some(scene.t);
        Speech { messages: vec![self.events.remove(0)], ..Speech::default() }
    }
}

/// `goma`: the utterance of highest `KL − C` (see [`goma_core::Mind::decide`]).
#[derive(Debug, Clone, Default)]
pub struct Goma {
    scores: Vec<UtteranceScore>,
}

impl Speaker for Goma {
    fn speak(&mut self, scene: &Scene<'_>, helper: &Helper, _: Option<&SimHuman>) -> Speech {
        self.scores.clear();
        let Some(mind) = helper.mind.as_ref() else { return Speech::default() };
        let (layout, graph) = (scene.layout, scene.graph);
        let view = helper.view(layout, graph, scene.human_at, helper.config.score_at_next_walk);
        let decision =
            mind.decide(&view, &helper.body.belief.belief, &helper.body.sample, helper.decision_seed(scene.t));
        self.scores = symbolic_scores(layout, &decision.scores);
        utterance_speech(layout, graph, decision.utterance)
    }

    fn scores(&self) -> &[UtteranceScore] {
        &self.scores
    }
}

/// Scored utterances in their symbolic form.
fn symbolic_scores(layout: &Layout, scores: &[goma_core::Scored]) -> Vec<UtteranceScore> {
    crate::experiment::step_log::symbolic_scores(scores, &super::goma::HouseholdVocabulary { layout })
}

/// GOMA's chosen utterance as the assistant's speech: the message, and the object talked about.
pub(crate) fn utterance_speech(layout: &Layout, graph: &SceneGraph, utterance: Utterance) -> Speech {
    let messages = match &utterance {
        Utterance::None => None,
        Utterance::Share { factor, value } => share_message(layout, graph, layout.objects[*factor], value.argmax()),
        Utterance::Request { factor } => {
            Some(Message::AskInfo { class: layout.object_class[*factor].clone(), object: layout.objects[*factor] })
        }
    };
    let about = utterance.factor().map(|n| (n, matches!(utterance, Utterance::Share { .. })));
    Speech { messages: messages.into_iter().collect(), about: about.into_iter().collect(), said: utterance }
}

/// `goma-value`: GOMA's mind, particles and candidate utterances, each judged by playing the
/// team out with and without it and said only when its saving's lower confidence bound pays
/// the [`UTTERANCE_COST`] the team is charged for it (see [`super::playout`]).
///
/// [`UTTERANCE_COST`]: crate::experiment::eval::UTTERANCE_COST
#[derive(Debug, Clone, Default)]
pub struct GomaValue {
    scores: Vec<UtteranceScore>,
}

impl Speaker for GomaValue {
    fn speak(&mut self, scene: &Scene<'_>, helper: &Helper, _: Option<&SimHuman>) -> Speech {
        self.scores.clear();
        let Some(world) = scene.world else { return Speech::default() };
        let (speech, scores) = super::playout::decide(scene, helper, world);
        self.scores = scores;
        speech
    }

    fn scores(&self) -> &[UtteranceScore] {
        &self.scores
    }
}

/// The `oracle` reference: reads the simulated human's goal, belief and guesses, and tells it,
/// one a step, where an object it lacks is; under the complementary condition it also asks it,
/// one a step, where an object the assistant lacks is, when the human knows (its rules are in
/// the crate-private `oracle` module). Silent without the human.
#[derive(Debug, Clone, Default)]
pub struct Oracle;

impl Speaker for Oracle {
    fn speak(&mut self, scene: &Scene<'_>, helper: &Helper, insight: Option<&SimHuman>) -> Speech {
        let Some(human) = insight else { return Speech::default() };
        let (told, h_max) = (helper.talked_about(), helper.config.h_max);
        let mut speech = Speech::default();
        if let Some((i, m)) = oracle_share(scene.layout, scene.graph, human, &helper.body.belief.belief, told, h_max) {
            speech.messages.push(m);
            speech.about.push((i, true));
        }
        speech
    }

    fn reads_the_human(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::household::agents::HouseholdConfig;
    use crate::household::env::World;
    use crate::household::episode::load_episode;
    use crate::household::goal::{goal_classes, Predicate};

    /// The tiny kitchen, its layout, and an assistant that knows where everything is and has
    /// heard the request for one fork on the table.
    fn asked_for_a_fork() -> (SceneGraph, Layout, Helper) {
        asked_for_a_fork_with(HouseholdConfig::default())
    }

    /// [`asked_for_a_fork`] with settings (the assistant still knows where everything is).
    fn asked_for_a_fork_with(config: HouseholdConfig) -> (SceneGraph, Layout, Helper) {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/tiny_kitchen.json");
        let graph = load_episode(&path).unwrap().graph;
        let layout = Layout::new(&graph, &goal_classes());
        let config = HouseholdConfig { assistant_p_known: 1.0, ..config };
        let mut helper = Helper::new(&layout, &graph, config.clone(), &[], 7);
        let request = Message::RequestHelp(vec![Predicate::parse("on_cutleryfork_20", 1).unwrap()]);
        helper.hear(&layout, &graph, &request, &config.goma);
        (graph, layout, helper)
    }

    fn at<'a>(layout: &'a Layout, graph: &'a SceneGraph, t: u32) -> Scene<'a> {
        Scene { layout, graph, human_at: None, t, world: None }
    }

    #[test]
    fn goal_agnostic_shares_only_known_locations_the_human_has_not_seen() {
        let (graph, layout, mut helper) = asked_for_a_fork();
        let mut s = GoalAgnostic::new(&layout, &graph, 0.0, 7);
        // The human was with the assistant when it saw every tracked object but plate 31.
        let plate = layout.object_of_node(31).unwrap();
        let seen = (0..layout.objects.len())
            .filter(|&i| i != plate)
            .map(|i| (i, layout.locate(&graph, layout.objects[i]).unwrap()))
            .collect();
        s.observe(
            &at(&layout, &graph, 0),
            &helper,
            &Observation { seen, co_located: vec![0], ..Observation::default() },
        );
        for o in &mut s.others {
            o.known = false;
        }
        let mut said = Vec::new();
        for t in 0..30 {
            let speech = s.speak(&at(&layout, &graph, t), &helper, None);
            helper.record(&speech);
            said.extend(speech.messages);
        }
        let cabinet = layout.place_of_node(24).unwrap();
        assert_eq!(said, share_message(&layout, &graph, 31, cabinet).into_iter().collect::<Vec<_>>());
        assert!(helper.talked_about()[plate], "what it shared is marked as said");
    }

    #[test]
    fn coela_reports_its_own_finds_at_most_four_times_four_steps_apart() {
        let (graph, layout, helper) = asked_for_a_fork();
        let mut s = Coela::new(&layout, &helper);
        // Finding the fork (its own sub-goal) is reported; finding a plate is not.
        s.known_last_step = vec![false; layout.objects.len()];
        let (fork, plate) = (layout.object_of_node(32).unwrap(), layout.object_of_node(30).unwrap());
        let loc = |i: usize| layout.locate(&graph, layout.objects[i]).unwrap();
        let obs = Observation { seen: vec![(fork, loc(fork)), (plate, loc(plate))], ..Observation::default() };
        s.observe(&at(&layout, &graph, 0), &helper, &obs);
        assert_eq!(s.events, share_message(&layout, &graph, 32, loc(fork)).into_iter().collect::<Vec<_>>());
        s.events.extend(std::iter::repeat_n(s.events[0].clone(), 5));
        let spoke: Vec<u32> =
            (0..30).filter(|&t| !s.speak(&at(&layout, &graph, t), &helper, None).messages.is_empty()).collect();
        assert_eq!(spoke, [0, 4, 8, 12]);
    }

    #[test]
    fn goma_is_silent_once_everything_was_said() {
        let (graph, layout, mut helper) = asked_for_a_fork();
        let mut g = Goma::default();
        g.speak(&at(&layout, &graph, 0), &helper, None);
        assert!(g.scores().len() > 1, "something to score at first: {:?}", g.scores());
        let all = Speech { about: (0..layout.objects.len()).map(|i| (i, true)).collect(), ..Speech::default() };
        helper.record(&all);
        let speech = g.speak(&at(&layout, &graph, 1), &helper, None);
        assert!(speech.messages.is_empty());
        assert!(g.scores().iter().all(|s| s.utterance == "none"), "{:?}", g.scores());
    }

    /// The tiny kitchen (goal: two plates and a fork on the kitchen table) as a world, with an
    /// assistant that knows where everything is, knows the goal and heard the request for the
    /// fork; the particles' human knows where everything is but what `forgotten` names.
    fn known_goal_world(forgotten: &[NodeId]) -> (World, Layout, Helper) {
        let config = HouseholdConfig { human_p_known: 1.0, known_goal: true, ..HouseholdConfig::default() };
        let (_, layout, mut helper) = asked_for_a_fork_with(config);
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/tiny_kitchen.json");
        let episode = load_episode(&path).unwrap();
        helper.know_goal(&episode.goal);
        let (prior, h_max) = (helper.body.belief.prior().clone(), helper.config.h_max);
        for &id in forgotten {
            let i = layout.object_of_node(id).unwrap();
            helper.mind.as_mut().unwrap().forget(i, &prior, h_max);
        }
        (World::new(episode), layout, helper)
    }

    fn in_world<'a>(layout: &'a Layout, world: &'a World, t: u32) -> Scene<'a> {
        Scene { layout, graph: &world.graph, human_at: None, t, world: Some(world) }
    }

    #[test]
    fn goma_value_is_silent_where_no_message_changes_the_outcome() {
        // The human does not know where the wineglass is, but the goal does not need it: a share
        // would change its belief and not one step of the team's.
        // And where the assistant, knowing the goal and every place, does the plates itself, a
        // share of a plate the human lacks saves nothing either.
        for forgotten in [&[34][..], &[34, 31]] {
            let (world, layout, helper) = known_goal_world(forgotten);
            let mut g = GomaValue::default();
            let speech = g.speak(&in_world(&layout, &world, 0), &helper, None);
            assert!(speech.messages.is_empty(), "{:?}", g.scores());
            let spoken = g.scores().iter().filter(|s| s.utterance != "none");
            assert!(
                spoken.clone().all(|s| s.score <= -crate::experiment::eval::UTTERANCE_COST + 1e-9),
                "{:?}",
                g.scores()
            );
        }
    }

    #[test]
    fn goma_value_silence_against_itself_saves_exactly_nothing() {
        // Common random numbers: two play-outs of silence on one sample are the same episode.
        let (world, layout, mut helper) = known_goal_world(&[31]);
        let fork = layout.object_of_node(32).unwrap();
        let prior = helper.body.belief.prior().clone();
        helper.body.belief.belief.set_factor(fork, prior);
        helper.body.refresh_samples();
        let scene = in_world(&layout, &world, 0);
        for index in 0..8 {
            let sample = goma_core::Sample { index, of: 8, seed: 40 + index as u64 };
            let a = super::super::playout::play_out_once(&scene, &helper, &world, None, sample);
            let b = super::super::playout::play_out_once(&scene, &helper, &world, None, sample);
            assert_eq!(a.to_bits(), b.to_bits());
            assert!(a >= 1.0);
        }
    }

    #[test]
    fn goma_value_is_silent_without_a_world_to_play_out() {
        let (graph, layout, helper) = asked_for_a_fork();
        let mut g = GomaValue::default();
        assert!(g.speak(&at(&layout, &graph, 0), &helper, None).messages.is_empty());
    }

    #[test]
    fn the_oracle_reads_the_human_or_says_nothing() {
        let (graph, layout, helper) = asked_for_a_fork();
        assert!(Oracle.reads_the_human() && !Goma::default().reads_the_human());
        assert!(Oracle.speak(&at(&layout, &graph, 0), &helper, None).messages.is_empty());
    }
}
