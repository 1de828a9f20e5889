//! The Overcooked kitchen stepped from outside: the one episode loop's parts. The batch runner
//! ([`super::runner`]) and the Python environment both drive these types, so there is a
//! single step sequence.
//!
//! - [`KitchenWorld`]: the kitchen, its work split and what the last step did; [`KitchenWorld::step`]
//!   takes one action per seat (a bad one is an [`ActionError`] and changes nothing).
//! - [`KitchenHumanPolicy`]: the simulated human ([`SimCook`]) for either seat, with its
//!   plates-passed bookkeeping.
//! - [`KitchenAssistantPolicy`]: the assistant on seat 1 with any team method: its body (belief,
//!   plates, planner) is the same for all; what it says is the method's [`Speaker`].
//!
//! Each step every agent observes (its own room), takes in last step's messages, speaks and
//! chooses an action; then the world steps all actions. Messages arrive at the next step.

use std::collections::BTreeMap;

use goma_core::{seeded_rng, Rng};
use serde::Serialize;

use super::agents::{plates_passed, KitchenConfig, KitchenMessage, ProgressBelief, SimCook};
use super::joint::Together;
use super::kitchen::{Action, Event, Kitchen};
use super::level::Level;
use super::runner::{seat_seed, OvercookedMethod};
use super::speaker::{Now, Speaker};
use super::work::{WorkSplit, ASSISTANT};
use crate::experiment::step_log::UtteranceScore;
use crate::overcooked::error::KitchenError;
use crate::refusal::ActionError;
use crate::refusal::MessageError;
use crate::refusal::NotAnAssistant;

/// The actions' names, as error messages list them.
const ACTION_NAMES: &str = " (up, down, left, right, stay)";

/// The kitchen of one episode played step by step.
#[derive(Clone)]
pub struct KitchenWorld {
    level: Level,
    kitchen: Kitchen,
    plan: WorkSplit,
    /// What the last step did (plates passed are counted from it).
    events: Vec<Event>,
}

impl KitchenWorld {
    /// `level` at its start with `seats` agents (1: the human alone, doors open; 2: a team).
    pub fn new(level: &Level, seats: usize) -> Result<Self, KitchenError> {
        let kitchen = Kitchen::new(level, seats)?;
        let plan = WorkSplit::new(&kitchen);
        Ok(Self { level: level.clone(), kitchen, plan, events: Vec::new() })
    }

    /// Back to the start of the level.
    pub fn reset(&mut self) {
        self.kitchen.reset();
        self.events.clear();
    }

    /// The same world in `kitchen` instead (a play-out's imagined kitchen, of the same level).
    pub(crate) fn imagine(&mut self, kitchen: Kitchen) {
        self.kitchen = kitchen;
    }

    /// The level.
    pub fn level(&self) -> &Level {
        &self.level
    }

    /// The kitchen now.
    pub fn kitchen(&self) -> &Kitchen {
        &self.kitchen
    }

    /// The team's work split (from the start of the episode).
    pub fn plan(&self) -> &WorkSplit {
        &self.plan
    }

    /// What the last step did.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// Steps taken.
    pub fn t(&self) -> u16 {
        self.kitchen.step_count()
    }

    /// Agents in play.
    pub fn seats(&self) -> usize {
        self.kitchen.num_agents()
    }

    /// Whether the episode is over (delivered, or the step limit).
    pub fn is_done(&self) -> bool {
        self.kitchen.is_done()
    }

    /// Step every seat (`actions[seat]`); returns whether the episode is over. Not one action
    /// per seat is an error and changes nothing.
    pub fn step(&mut self, actions: &[Action]) -> Result<bool, ActionError> {
        if actions.len() != self.seats() {
            return Err(ActionError::SeatCount { expected: self.seats(), got: actions.len() });
        }
        let out = self.kitchen.step(actions);
        self.events = out.events;
        Ok(out.done)
    }

    /// [`KitchenWorld::step`] with action indices into [`Action::ALL`]; an index out of range
    /// is an error naming the seat, and changes nothing.
    pub fn step_indices(&mut self, actions: &[i64]) -> Result<bool, ActionError> {
        if actions.len() != self.seats() {
            return Err(ActionError::SeatCount { expected: self.seats(), got: actions.len() });
        }
        let actions = actions
            .iter()
            .enumerate()
            .map(|(seat, &a)| {
                usize::try_from(a).ok().and_then(|i| Action::ALL.get(i).copied()).ok_or_else(|| {
                    ActionError::OutOfRange { seat, action: a, count: Action::ALL.len(), names: ACTION_NAMES.into() }
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        self.step(&actions)
    }

    /// Seat `seat`'s view (see [`Kitchen::view_grid`]).
    pub fn view(&self, seat: usize) -> Result<Vec<i64>, ActionError> {
        Ok(self.kitchen.view_grid(self.seat_checked(seat)?))
    }

    fn seat_checked(&self, seat: usize) -> Result<usize, ActionError> {
        if seat < self.seats() {
            Ok(seat)
        } else {
            Err(ActionError::NoSeat { seat, world: "kitchen".into(), seats: self.seats() })
        }
    }

    /// Plates `seat` put on a pass-through counter in the last step.
    pub fn plates_passed(&self, seat: usize) -> usize {
        plates_passed(&self.kitchen, &self.events, seat)
    }

    /// Messages in their symbolic form, parsed; the error names the first not understood.
    pub fn parse_messages<S: AsRef<str>>(&self, texts: &[S]) -> Result<Vec<KitchenMessage>, MessageError> {
        texts.iter().map(|m| KitchenMessage::parse(m.as_ref(), &self.plan)).collect()
    }

    /// Every message of this level, the vocabulary of an environment's message channel: for
    /// each item of the work split, `share_info` of each stage, then `ask_info`.
    pub fn vocabulary(&self) -> Vec<KitchenMessage> {
        let stages = super::work::Stage::ALL;
        (0..self.plan.items.len())
            .flat_map(|item| {
                stages
                    .iter()
                    .map(move |&stage| KitchenMessage::Share { item, stage })
                    .chain([KitchenMessage::Ask { item }])
            })
            .collect()
    }

    /// The symbolic form of `messages`.
    pub fn symbolic(&self, messages: &[KitchenMessage]) -> Vec<String> {
        messages.iter().map(|m| m.symbolic(&self.plan)).collect()
    }
}

/// What the runner grants both agents beyond their own room: the references' advantage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Insight {
    /// Nothing: each agent sees its own room (every method).
    #[default]
    None,
    /// Both agents see the whole kitchen (`oracle`: `ProgressBelief::sees_all`).
    SeesAll,
    /// Both agents are told the true stage of each other's items every step, for free
    /// (`stage-oracle`: [`ProgressBelief::hear_truth`]).
    StageTruth,
}

impl Insight {
    /// Grant it to `belief` once, at the start.
    fn grant(self, belief: &mut ProgressBelief) {
        belief.sees_all = self == Insight::SeesAll;
    }

    /// Apply it after the believer's own observation of the step.
    fn after_observing(self, belief: &mut ProgressBelief, plan: &WorkSplit, kitchen: &Kitchen) {
        if self == Insight::StageTruth {
            belief.hear_truth(plan, kitchen);
        }
    }
}

/// Plates a seat passed, counted once per step of the world it looks at.
#[derive(Debug, Clone, Default)]
struct PlateCount {
    sent: usize,
    /// The step it last looked at.
    seen: Option<u16>,
}

impl PlateCount {
    /// Count the plates of the last step if that step is new to it.
    fn update(&mut self, world: &KitchenWorld, seat: usize) -> usize {
        let t = world.t();
        if self.seen.is_some_and(|s| s < t) {
            self.sent += world.plates_passed(seat);
        }
        self.seen = Some(t);
        self.sent
    }
}

/// The simulated human as a policy for either seat of a [`KitchenWorld`].
#[derive(Debug)]
pub struct KitchenHumanPolicy {
    human: SimCook,
    insight: Insight,
    plates: PlateCount,
}

impl KitchenHumanPolicy {
    /// The human on `seat` of `world` (at its start), seeded as that seat of the episode with
    /// seed `episode_seed` ([`crate::experiment::eval::episode_seed`]).
    pub fn new(
        world: &KitchenWorld,
        seat: usize,
        config: &KitchenConfig,
        episode_seed: u64,
    ) -> Result<Self, ActionError> {
        let seat = world.seat_checked(seat)?;
        let human = SimCook::new(world.plan(), seat, config, seat_seed(episode_seed, seat));
        Ok(Self { human, insight: Insight::None, plates: PlateCount::default() })
    }

    /// The same human with `insight` (a reference's).
    #[must_use]
    pub fn with_insight(mut self, insight: Insight) -> Self {
        insight.grant(&mut self.human.belief);
        self.insight = insight;
        self
    }

    /// Observe `world` (its own room), take in `heard` (the other seat's messages of the last
    /// step), and return its action and its messages (answers to last step's questions).
    pub fn step(&mut self, world: &KitchenWorld, heard: &[KitchenMessage]) -> (Action, Vec<KitchenMessage>) {
        let (plan, kitchen) = (world.plan(), world.kitchen());
        self.human.plates_sent = self.plates.update(world, self.human.seat);
        self.human.perceive(plan, kitchen, heard);
        self.insight.after_observing(&mut self.human.belief, plan, kitchen);
        let says = self.human.answers(plan, kitchen);
        let bumped = super::traffic::bumped(world.events(), self.human.seat);
        (self.human.act(plan, kitchen, bumped), says)
    }

    /// A play-out's human: `cook`, having passed `plates` plates, at step `t` (it has taken
    /// that step in: its first action is [`KitchenHumanPolicy::act_now`]).
    pub(crate) fn imagined(cook: SimCook, plates: usize, t: u16) -> Self {
        Self { human: cook, insight: Insight::None, plates: PlateCount { sent: plates, seen: Some(t) } }
    }

    /// Its action on what it holds now, without a new look (a play-out's first step).
    pub(crate) fn act_now(&mut self, world: &KitchenWorld) -> Action {
        let bumped = super::traffic::bumped(world.events(), self.human.seat);
        self.human.act(world.plan(), world.kitchen(), bumped)
    }

    /// The simulated human itself.
    pub fn human(&self) -> &SimCook {
        &self.human
    }
}

/// Add to `says` the answers to the questions in `heard` about the assistant's own items: each
/// item's true stage (the assistant sees its own room), once.
fn answer(says: &mut Vec<KitchenMessage>, heard: &[KitchenMessage], plan: &WorkSplit, kitchen: &Kitchen) {
    let truth = plan.stages(kitchen);
    for m in heard {
        if let KitchenMessage::Ask { item } = *m {
            let own = plan.items.get(item).is_some_and(|it| it.processor == ASSISTANT);
            let reply = KitchenMessage::Share { item, stage: truth[item] };
            if own && !says.contains(&reply) {
                says.push(reply);
            }
        }
    }
}

/// The assistant on seat 1 of a [`KitchenWorld`]: one body (belief, plates, the shared
/// planner) and the method's [`Speaker`].
pub struct KitchenAssistantPolicy {
    /// Its belief of the human's progress.
    belief: ProgressBelief,
    plates: PlateCount,
    /// The plates the human passed, as the assistant sees them arrive.
    human_plates: PlateCount,
    speaker: Box<dyn Speaker>,
    insight: Insight,
    /// The entropy below which it counts an item as known (GOMA's `h_max`).
    h_max: f64,
    /// The items' names, for [`KitchenAssistantPolicy::mind`].
    item_names: Vec<String>,
    /// Its share of the team's joint plan, when it shares its room with the human.
    together: Together,
    rng: Rng,
}

impl Clone for KitchenAssistantPolicy {
    fn clone(&self) -> Self {
        Self {
            belief: self.belief.clone(),
            plates: self.plates.clone(),
            human_plates: self.human_plates.clone(),
            speaker: self.speaker.clone(),
            insight: self.insight,
            h_max: self.h_max,
            item_names: self.item_names.clone(),
            together: self.together.clone(),
            rng: goma_core::copy_rng(&self.rng),
        }
    }
}

impl KitchenAssistantPolicy {
    /// The assistant with `method` for `world` (at its start), seeded as seat 1 of the episode
    /// with seed `episode_seed`. Only the methods one can drive from outside (`goma`,
    /// `goma-value`, `no-comm`, `heur-comm`); the references need the runner's [`Insight`] for
    /// both agents.
    pub fn new(
        world: &KitchenWorld,
        method: OvercookedMethod,
        config: &KitchenConfig,
        episode_seed: u64,
    ) -> Result<Self, NotAnAssistant> {
        let drivable = method.insight() == Insight::None && !method.reads_the_human();
        drivable.then(|| Self::with_insight(world, method, config, episode_seed)).flatten().ok_or_else(|| {
            NotAnAssistant::new(
                &method.to_string(),
                "is not an assistant one can drive (expected goma, goma-value, no-comm or heur-comm)",
            )
        })
    }

    /// [`KitchenAssistantPolicy::new`] for any team method, references included (with their
    /// [`OvercookedMethod::insight`]; the human needs the same); `None` for `single`.
    pub fn with_insight(
        world: &KitchenWorld,
        method: OvercookedMethod,
        config: &KitchenConfig,
        episode_seed: u64,
    ) -> Option<Self> {
        let seed = seat_seed(episode_seed, ASSISTANT);
        let speaker = method.speaker(world, config, seed)?;
        let mut belief = ProgressBelief::new(world.plan(), ASSISTANT, config);
        method.insight().grant(&mut belief);
        Some(Self {
            belief,
            plates: PlateCount::default(),
            human_plates: PlateCount::default(),
            speaker,
            insight: method.insight(),
            h_max: config.goma.h_max,
            item_names: world.plan().items.iter().map(|it| it.name.clone()).collect(),
            together: Together::default(),
            rng: seeded_rng(seed),
        })
    }

    /// A play-out's assistant: `belief`, having passed `plates` plates, at step `t`, silent,
    /// its random stream seeded with `seed` (its first action is
    /// [`KitchenAssistantPolicy::act_now`]).
    pub(crate) fn continuation(
        belief: ProgressBelief,
        plates: usize,
        t: u16,
        config: &KitchenConfig,
        seed: u64,
    ) -> Self {
        Self {
            belief,
            plates: PlateCount { sent: plates, seen: Some(t) },
            human_plates: PlateCount::default(),
            speaker: Box::new(super::speaker::Silent),
            insight: Insight::None,
            h_max: config.goma.h_max,
            item_names: Vec::new(),
            together: Together::default(),
            rng: seeded_rng(seed),
        }
    }

    /// Its action on what it believes now, without a new look (a play-out's first step).
    pub(crate) fn act_now(&mut self, world: &KitchenWorld) -> Action {
        let plates_sent = self.plates.sent;
        self.act(world, plates_sent)
    }

    /// Its action on its belief, having passed `plates_sent` plates: its half of the team's
    /// joint plan where the two share a room ([`Together`]), else the shared planner's best.
    fn act(&mut self, world: &KitchenWorld, plates_sent: usize) -> Action {
        let kitchen = world.kitchen();
        let a = if Together::applies(kitchen) {
            self.together.action(kitchen, ASSISTANT)
        } else {
            let bumped = super::traffic::bumped(world.events(), ASSISTANT);
            self.belief.best_action(world.plan(), kitchen, plates_sent, &[], bumped)
        };
        self.belief.note_action(a);
        a
    }

    /// Observe `world` (its own room), take in the human's messages `heard`, speak and act:
    /// returns its action and its messages.
    pub fn step(&mut self, world: &KitchenWorld, heard: &[KitchenMessage]) -> (Action, Vec<KitchenMessage>) {
        self.step_reading(world, heard, None)
    }

    /// [`KitchenAssistantPolicy::step`] with the simulated human shown to a speaker that reads
    /// it (the runner's, for the `stage-teller` reference).
    pub(crate) fn step_reading(
        &mut self,
        world: &KitchenWorld,
        heard: &[KitchenMessage],
        human: Option<&SimCook>,
    ) -> (Action, Vec<KitchenMessage>) {
        let (plan, kitchen) = (world.plan(), world.kitchen());
        let plates_sent = self.plates.update(world, ASSISTANT);
        let human_plates = if world.seats() > 1 { self.human_plates.update(world, super::work::HUMAN) } else { 0 };
        self.belief.update(plan, kitchen, &mut self.rng);
        for m in heard {
            if let KitchenMessage::Share { item, stage } = *m {
                self.belief.hear(item, stage);
            }
        }
        self.insight.after_observing(&mut self.belief, plan, kitchen);
        let human = human.filter(|_| self.speaker.reads_the_human());
        let now = Now { plan, kitchen, belief: &self.belief, plates_sent, t: world.t(), human, world, human_plates };
        self.speaker.observe(&now);
        let mut says = self.speaker.speak(&now);
        if self.speaker.answers_questions() {
            answer(&mut says, heard, plan, kitchen);
        }
        (self.act(world, plates_sent), says)
    }

    /// Its belief of the human's progress.
    pub fn belief(&self) -> &ProgressBelief {
        &self.belief
    }

    /// Where it shares a room with the human: how often it replanned the team's joint plan after
    /// the human deviated from it, by a repair and by a new search ([`Together::replans`]).
    pub fn joint_replans(&self) -> (usize, usize) {
        self.together.replans()
    }

    /// The speaker's last best-scored utterances, best first (GOMA's; empty for the others).
    pub fn last_scores(&self) -> &[UtteranceScore] {
        self.speaker.last_scores()
    }

    /// Its belief of how far the human's items are: per item of the human's room, each stage
    /// of non-zero probability, with it.
    pub fn stage_belief(&self, plan: &WorkSplit) -> BTreeMap<String, BTreeMap<&'static str, f64>> {
        let stages = |j: usize| {
            let probs = self.belief.belief.factor(j).probs();
            super::work::Stage::ALL.iter().zip(probs).filter(|(_, &p)| p > 0.0).map(|(s, &p)| (s.name(), p)).collect()
        };
        plan.items_of(super::work::HUMAN).map(|j| (plan.items[j].name.clone(), stages(j))).collect()
    }

    /// Its mind as plain data.
    pub fn mind(&self) -> AssistantMind {
        let (b, names) = (&self.belief.belief, &self.item_names);
        let particles = self.speaker.particles();
        AssistantMind {
            belief: names
                .iter()
                .enumerate()
                .map(|(j, name)| {
                    let stages = super::work::Stage::ALL.iter().map(|s| s.name().to_string());
                    (name.clone(), stages.zip(b.factor(j).probs().iter().copied()).collect())
                })
                .collect(),
            knowledge: b.knowledge(self.h_max).into_iter().filter_map(|j| names.get(j).cloned()).collect(),
            scores: particles.map(|_| self.speaker.last_scores().to_vec()),
            particles,
        }
    }
}

/// The assistant's mind as plain data ([`KitchenAssistantPolicy::mind`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AssistantMind {
    /// Per item, the probability of each stage by name (`fresh`, `held`, `cooking`, `ready`,
    /// `assembled`).
    pub belief: BTreeMap<String, BTreeMap<String, f64>>,
    /// The items it is certain of (entropy below `h_max`).
    pub knowledge: Vec<String>,
    /// For GOMA: its last decision's best candidate utterances with `KL − C`, best first.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scores: Option<Vec<UtteranceScore>>,
    /// For GOMA: how many particles of the human's belief it keeps.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub particles: Option<usize>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::eval::episode_seed;
    use crate::overcooked::runner::run_episode;
    use crate::overcooked::work::HUMAN;
    use crate::overcooked::{builtin_level, builtin_levels};

    /// One episode driven the way the Python environment drives it: action indices and
    /// symbolic messages, the policies created from the world.
    fn python_loop(level: &Level, method: OvercookedMethod, run: u32) -> (u16, u32, u32, Vec<Vec<String>>) {
        let config = KitchenConfig::default();
        let seed = episode_seed(level.name(), run, 0);
        let team = method != OvercookedMethod::Single;
        let mut world = KitchenWorld::new(level, if team { 2 } else { 1 }).unwrap();
        let mut human = KitchenHumanPolicy::new(&world, HUMAN, &config, seed).unwrap().with_insight(method.insight());
        let mut assistant = KitchenAssistantPolicy::with_insight(&world, method, &config, seed);
        assert_eq!(assistant.is_some(), team);
        let (mut to_h, mut to_a, mut said, mut actions) = (Vec::new(), Vec::new(), 0u32, Vec::new());
        while !world.is_done() {
            let heard = world.parse_messages(&to_h).unwrap();
            let (h, h_says) = human.step(&world, &heard);
            let mut step = vec![i64::try_from(h.index()).unwrap()];
            let mut a_says = Vec::new();
            if let Some(a) = assistant.as_mut() {
                let heard = world.parse_messages(&to_a).unwrap();
                let (act, says) = a.step(&world, &heard);
                step.push(i64::try_from(act.index()).unwrap());
                a_says = says;
            }
            actions.push(step.iter().map(|&i| Action::ALL[usize::try_from(i).unwrap()].to_string()).collect());
            world.step_indices(&step).unwrap();
            said += a_says.len() as u32;
            to_h = world.symbolic(&a_says);
            to_a = world.symbolic(&h_says);
        }
        (world.t(), said, world.kitchen().coldness(), actions)
    }

    #[test]
    fn a_python_style_loop_over_the_policies_replays_the_runner_for_every_method() {
        let config = KitchenConfig::default();
        for level in builtin_levels().unwrap().iter().take(2) {
            // A reference that reads the simulated human (stage-teller) is no policy to drive.
            for method in OvercookedMethod::ALL.into_iter().filter(|m| !m.reads_the_human()) {
                let (record, log) = run_episode(level, method, 1, 0, &config).unwrap();
                let (t, said, coldness, actions) = python_loop(level, method, 1);
                let what = format!("{method} {}", level.name());
                assert_eq!((u32::from(t), said), (record.steps, record.utterances), "{what}");
                assert!((f64::from(coldness) - record.coldness.unwrap()).abs() < 1e-9, "{what}");
                let logged: Vec<Vec<String>> = log
                    .iter()
                    .map(|s| std::iter::once(&s.human).chain(&s.assistant).filter_map(|a| a.action.clone()).collect())
                    .collect();
                assert_eq!(actions, logged, "{what}");
            }
        }
    }

    #[test]
    fn a_bad_action_is_an_action_error_and_changes_nothing() {
        let mut world = KitchenWorld::new(&builtin_level("burger").unwrap(), 2).unwrap();
        let before = world.kitchen().clone();
        assert_eq!(world.step_indices(&[0]), Err(ActionError::SeatCount { expected: 2, got: 1 }));
        assert!(matches!(world.step_indices(&[0, 5]), Err(ActionError::OutOfRange { seat: 1, action: 5, .. })));
        assert!(matches!(world.step_indices(&[-1, 0]), Err(ActionError::OutOfRange { seat: 0, action: -1, .. })));
        assert!(world.step(&[Action::Up; 3]).is_err());
        assert!(matches!(world.view(2), Err(ActionError::NoSeat { seat: 2, seats: 2, .. })));
        assert!(world.kitchen() == &before && world.t() == 0 && world.events().is_empty());
        let e = world.step_indices(&[0, 9]).unwrap_err().to_string();
        assert!(e.contains("seat 1") && e.contains("(up, down, left, right, stay)"), "{e}");
        assert_eq!(world.step_indices(&[4, 4]), Ok(false));
        assert_eq!(world.t(), 1);
    }

    #[test]
    fn only_goma_goma_value_no_comm_and_heur_comm_are_assistants_to_drive() {
        let world = KitchenWorld::new(&builtin_level("burger").unwrap(), 2).unwrap();
        let config = KitchenConfig::default();
        for method in OvercookedMethod::ALL {
            let driven = KitchenAssistantPolicy::new(&world, method, &config, 0);
            let drivable = matches!(
                method,
                OvercookedMethod::Goma
                    | OvercookedMethod::GomaValue
                    | OvercookedMethod::NoComm
                    | OvercookedMethod::HeurComm
            );
            match driven {
                Ok(_) => assert!(drivable, "{method}"),
                Err(e) => {
                    assert!(!drivable, "{method}");
                    let text = e.to_string();
                    assert!(
                        text.contains(
                            "is not an assistant one can drive (expected goma, goma-value, no-comm or heur-comm)"
                        ),
                        "{text}"
                    );
                }
            }
        }
        assert!(KitchenAssistantPolicy::with_insight(&world, OvercookedMethod::Single, &config, 0).is_none());
        assert!(KitchenHumanPolicy::new(&world, 2, &config, 0).is_err());
    }

    #[test]
    fn messages_round_trip_and_bad_ones_name_the_message_and_the_part() {
        let world = KitchenWorld::new(&builtin_level("burger").unwrap(), 2).unwrap();
        let plan = world.plan();
        for j in 0..plan.items.len() {
            let mut all = vec![KitchenMessage::Ask { item: j }];
            all.extend(super::super::work::Stage::ALL.map(|stage| KitchenMessage::Share { item: j, stage }));
            let texts = world.symbolic(&all);
            assert_eq!(world.parse_messages(&texts).unwrap(), all);
        }
        let e = world.parse_messages(&["ask_info soup"]).unwrap_err().to_string();
        assert!(e.contains("message `ask_info soup`") && e.contains("no item `soup`"), "{e}");
        let e = world.parse_messages(&["shout patty"]).unwrap_err().to_string();
        assert!(e.contains("unknown kind `shout`"), "{e}");
        let e = world.parse_messages(&["share_info patty_burnt"]).unwrap_err().to_string();
        assert!(e.contains("`patty_burnt` is not <item>_<stage>"), "{e}");
        // `none` is an utterance but no message.
        assert!(world.parse_messages(&["none"]).is_err());
    }

    #[test]
    fn the_mind_counts_knowledge_with_the_configured_h_max() {
        let world = KitchenWorld::new(&builtin_level("burger").unwrap(), 2).unwrap();
        let mut config = KitchenConfig::default();
        let mut goma = KitchenAssistantPolicy::new(&world, OvercookedMethod::Goma, &config, 0).unwrap();
        // At the start every item is certain (fresh): all known with the default h_max, none
        // when nothing counts as certain.
        assert_eq!(goma.mind().knowledge.len(), world.plan().items.len());
        goma.step(&world, &[]);
        let mind = goma.mind();
        assert_eq!(mind.belief.len(), world.plan().items.len());
        assert_eq!(mind.particles, Some(config.goma.particles));
        assert!(mind.scores.is_some_and(|s| !s.is_empty()));
        config.goma.h_max = 0.0;
        let silent = KitchenAssistantPolicy::new(&world, OvercookedMethod::NoComm, &config, 0).unwrap();
        let mind = silent.mind();
        assert!(mind.knowledge.is_empty() && mind.particles.is_none() && mind.scores.is_none());
    }

    #[test]
    fn a_copy_of_an_assistant_mid_episode_goes_on_exactly_as_the_original() {
        let config = KitchenConfig::default();
        let level = builtin_level("burger").unwrap();
        for method in [OvercookedMethod::Goma, OvercookedMethod::GomaValue, OvercookedMethod::HeurComm] {
            let seed = episode_seed(level.name(), 0, 0);
            let mut world = KitchenWorld::new(&level, 2).unwrap();
            let mut human = KitchenHumanPolicy::new(&world, HUMAN, &config, seed).unwrap();
            let mut assistant = KitchenAssistantPolicy::new(&world, method, &config, seed).unwrap();
            let mut copy: Option<KitchenAssistantPolicy> = None;
            let (mut to_h, mut to_a) = (Vec::new(), Vec::new());
            while !world.is_done() && world.t() < 30 {
                if world.t() == 5 {
                    copy = Some(assistant.clone());
                }
                let (h, h_says) = human.step(&world, &to_h);
                let (a, a_says) = assistant.step(&world, &to_a);
                if let Some(c) = copy.as_mut() {
                    assert_eq!(c.step(&world, &to_a), (a, a_says.clone()), "{method} at step {}", world.t());
                }
                world.step(&[h, a]).unwrap();
                (to_h, to_a) = (a_says, h_says);
            }
            assert!(copy.is_some(), "{method}: the copy was stepped");
        }
    }
}
