//! The Overcooked agents: each agent's belief of the other room's progress, the simulated human,
//! and messages.
//!
//! **Belief.** A [`ProgressBelief`] is a [`Belief`] with one factor per task item
//! ([`super::work`]): the agent's own items are certain (it sees its room); the other seat's
//! items follow the prior progress model `WorkSplit::advance` and are conditioned on what the
//! agent sees on its pass-through counters (an item of the other seat arriving there, when the
//! agent is the assembler). The agent plans on a committed *trajectory* sample of that belief:
//! each step every sampled stage of the other room advances with the prior's probability, and a
//! sample the belief rules out is redrawn — a planner that commits to a guess of how far the
//! other room is and keeps it until contradicted, like the household human.
//!
//! **Simulated human** (seat 0): the shared [`super::planner`] on its own room and its
//! sampled estimate of the assistant's progress; it takes in what it is told (a share sets that
//! item's belief and sample) and answers a progress question at the next step. Its variability
//! is seeded: its own items are worked in a random order (ties among equal sub-tasks), and each
//! step it dawdles (stays) with probability [`KitchenConfig::dawdle`].

use goma_core::belief::{Belief, Categorical};
use goma_core::utterance::{Utterance, UtteranceError, Vocabulary};

use crate::refusal::MessageError;
use goma_core::{seeded_rng, Rng};
use rand::seq::SliceRandom;
use rand::RngExt;

use super::joint::Together;
use super::kitchen::{Action, Event, Kitchen};
use super::planner::{action_values, best_action, Ctx};
use super::rollout::{fill_plate, picture_after};
use super::work::{Stage, WorkSplit, ASSISTANT, HUMAN};

/// How an agent times the items it cooks against the other room's work.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Planner {
    /// The paper's condition (gym-cooking's planner knows nothing of cooling): a hot item is
    /// timed only against the other room's stages the agent *knows* (heard or seen, belief
    /// entropy below `H_max`); otherwise it is started as soon as it can be.
    #[default]
    Eager,
    /// Hot items are timed against a prior model of the other room's progress.
    Prior,
}

impl Planner {
    /// Every planner.
    pub const ALL: [Planner; 2] = [Planner::Eager, Planner::Prior];

    /// The planner's name (`eager`, `prior`).
    pub fn name(self) -> &'static str {
        match self {
            Planner::Eager => "eager",
            Planner::Prior => "prior",
        }
    }
}

crate::experiment::eval::method_names!(Planner, "planner");

impl Planner {
    /// The stage of every item an agent on `seat` times its hot items against — **the one place
    /// the two planners differ**. Its own items are at `sample` (it sees its room). For the other
    /// seat's items, `prior` takes the committed sample of the belief (a guess drawn from the
    /// prior progress model); `eager` takes an item's stage only where the agent *knows* it
    /// (`belief` certain below `h_max`: heard, seen, or at a stage the prior does not leave) and
    /// pictures every other item as assembled, so it holds nothing up and a hot item is started
    /// as soon as it can be — gym-cooking's planner, which knows nothing of cooling, unless
    /// what the agent knows of the other room says waiting pays.
    pub fn timing_stages(
        self,
        plan: &WorkSplit,
        seat: usize,
        belief: &Belief,
        sample: &[usize],
        h_max: f64,
    ) -> Vec<usize> {
        match self {
            Planner::Prior => sample.to_vec(),
            Planner::Eager => sample
                .iter()
                .enumerate()
                .map(|(j, &s)| {
                    let theirs = plan.items.get(j).is_some_and(|it| it.processor != seat);
                    if theirs && belief.entropy(j) >= h_max {
                        Stage::Assembled as usize
                    } else if theirs {
                        belief.factor(j).argmax()
                    } else {
                        s
                    }
                })
                .collect(),
        }
    }

    /// Seat `believer`'s picture of `kitchen` for timing its hot items, the other seat's room
    /// rebuilt from `stages` ([`Planner::timing_stages`]) and played on for `waited` steps
    /// ([`picture_after`]). For `eager`, an assembler also finds the other room's items it
    /// pictures assembled on its plate (`rollout::fill_plate`), where they hold nothing up.
    pub fn picture(
        self,
        kitchen: &Kitchen,
        plan: &WorkSplit,
        believer: usize,
        stages: &[usize],
        waited: u16,
    ) -> Kitchen {
        let mut k = picture_after(kitchen, plan, believer, stages, waited);
        if self == Planner::Eager && believer == plan.assembler && kitchen.num_agents() > 1 {
            let room = k.room_of_agent(believer);
            let now = k.step_count();
            fill_plate(&mut k, plan, room, now);
        }
        k
    }
}

/// Settings of the Overcooked agents.
#[derive(Debug, Clone, PartialEq)]
pub struct KitchenConfig {
    /// How agents time hot items against the other room (`eager`, the paper's).
    pub planner: Planner,
    /// Probability per step that the simulated human dawdles (stays instead of acting), 0.1.
    pub dawdle: f64,
    /// `heur-comm` asks about the human's progress every this many steps (5).
    pub ask_every: u32,
    /// GOMA's settings (L = 10 particles, C = 0.5, ...).
    pub goma: goma_core::GomaConfig,
}

impl Default for KitchenConfig {
    fn default() -> Self {
        Self { planner: Planner::Eager, dawdle: 0.1, ask_every: 5, goma: goma_core::GomaConfig::default() }
    }
}

/// A message between the agents.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KitchenMessage {
    /// `share_info <item>_<stage>`: the speaker's own item `item` is at `stage`.
    Share {
        /// Task item index.
        item: usize,
        /// Its stage.
        stage: Stage,
    },
    /// `ask_info <item>`: how far is your item `item`?
    Ask {
        /// Task item index.
        item: usize,
    },
}

impl KitchenMessage {
    /// The message a GOMA utterance is, if any (`none` is no message; a share names its value's
    /// most likely stage).
    pub fn from_utterance(u: &Utterance) -> Option<KitchenMessage> {
        match u {
            Utterance::None => None,
            Utterance::Share { factor, value } => Some(KitchenMessage::Share {
                item: *factor,
                stage: Stage::from_index(value.argmax()).unwrap_or(Stage::Assembled),
            }),
            Utterance::Request { factor } => Some(KitchenMessage::Ask { item: *factor }),
        }
    }

    /// The message as a GOMA utterance (a share is certain of its stage).
    pub fn to_utterance(self) -> Utterance {
        match self {
            KitchenMessage::Share { item, stage } => {
                Utterance::Share { factor: item, value: Categorical::delta(Stage::ALL.len(), stage as usize) }
            }
            KitchenMessage::Ask { item } => Utterance::Request { factor: item },
        }
    }

    /// The symbolic form, e.g. `share_info patty_cooking`, `ask_info tomato` (the utterance's,
    /// [`Utterance::symbolic`]).
    pub fn symbolic(&self, plan: &WorkSplit) -> String {
        self.to_utterance().symbolic(plan)
    }

    /// Parse the symbolic form ([`KitchenMessage::symbolic`]) with the utterance parser
    /// ([`Utterance::parse`] over the work split's vocabulary); the error names the message and
    /// what was not understood, in the kitchen's words.
    pub fn parse(text: &str, plan: &WorkSplit) -> Result<KitchenMessage, MessageError> {
        let bad = |reason: String| MessageError::new(text, reason);
        let utterance = Utterance::parse(text, plan).map_err(|e| bad(not_understood(&e, plan)))?;
        KitchenMessage::from_utterance(&utterance)
            .ok_or_else(|| bad("expected `share_info <item>_<stage>` or `ask_info <item>`".to_string()))
    }
}

/// What the utterance parser did not understand, in the kitchen's words.
fn not_understood(e: &UtteranceError, plan: &WorkSplit) -> String {
    let items = plan.items.iter().map(|it| it.name.as_str()).collect::<Vec<_>>().join(", ");
    match e {
        UtteranceError::Form(_) => "expected `share_info <item>_<stage>` or `ask_info <item>`".to_string(),
        UtteranceError::NoValue(arg) => {
            format!("`{arg}` is not <item>_<stage> (items: {items}; stages: fresh, held, cooking, ready, assembled)")
        }
        UtteranceError::NoFactor(arg) => format!("no item `{arg}` (items: {items})"),
        UtteranceError::Kind(other) => format!("unknown kind `{other}` (expected share_info or ask_info)"),
    }
}

impl Vocabulary for WorkSplit {
    fn factor_name(&self, factor: usize) -> String {
        self.items.get(factor).map_or_else(|| format!("item{factor}"), |it| it.name.clone())
    }
    fn value_name(&self, factor: usize, value: usize) -> String {
        let stage = Stage::from_index(value).map_or("unknown", Stage::name);
        format!("{}_{stage}", self.factor_name(factor))
    }
    fn parse_factor(&self, name: &str) -> Option<usize> {
        self.items.iter().position(|it| it.name == name)
    }
    fn parse_value(&self, name: &str) -> Option<(usize, usize)> {
        let (item, stage) = name.rsplit_once('_')?;
        let f = self.parse_factor(item)?;
        let v = Stage::ALL.iter().position(|s| s.name() == stage)?;
        Some((f, v))
    }
    fn domain_size(&self, _factor: usize) -> usize {
        Stage::ALL.len()
    }
}

/// One agent's belief of every item's progress and the trajectory sample it plans on.
#[derive(Debug, Clone, PartialEq)]
pub struct ProgressBelief {
    /// Seat of the believer.
    pub seat: usize,
    /// One factor per task item.
    pub belief: Belief,
    /// The committed stage of each item it plans on.
    pub sample: Vec<usize>,
    /// Whether the believer sees the whole kitchen (the `oracle` reference): its picture is
    /// then the kitchen itself.
    pub sees_all: bool,
    /// Steps the believer has stood still while its sample of the other room stayed the same
    /// (its picture plays the other room on for that long, [`picture_after`]).
    pub waited: u16,
    /// How it times hot items against the other room ([`Planner::timing_stages`]).
    pub planner: Planner,
    /// The entropy below which it counts an item as known (GOMA's `h_max`, for `eager`).
    pub h_max: f64,
}

/// Every agent's belief at the start: every item fresh, and known.
pub fn start_belief(plan: &WorkSplit) -> Belief {
    Belief::new(vec![Categorical::delta(5, 0); plan.items.len()])
}

/// Whether `seat` sees item `j` once it is assembled: it is the assembler and the item is the
/// other seat's (it arrives on a pass-through counter of its room).
pub(crate) fn sees_assembled(plan: &WorkSplit, seat: usize, j: usize) -> bool {
    seat == plan.assembler && plan.items[j].processor != seat
}

/// The one observation model of the kitchen: what `seat` learns of every item's progress in
/// a step, taken into `belief`. Its own items are at their true stage (`stages[j]`, it sees its
/// room); the other seat's advance by the prior progress model and, when `seat` is the
/// assembler, are seen once assembled on a pass-through counter (and ruled out as assembled
/// while they are not there). Used by the simulated agents ([`ProgressBelief::update`]) and by
/// GOMA's sampled human observation ([`super::goma::KitchenDomain`]).
pub(crate) fn observe_progress(plan: &WorkSplit, seat: usize, belief: &mut Belief, stages: &[usize]) {
    let other = if seat == HUMAN { ASSISTANT } else { HUMAN };
    let hands = plan.hands(other, |j, s| belief.factor(j).prob(s));
    for (j, it) in plan.items.iter().enumerate() {
        let s = stages.get(j).copied().unwrap_or(0);
        if it.processor == seat {
            belief.set_factor(j, Categorical::delta(5, s));
            continue;
        }
        let mut f = plan.advance(j, belief.factor(j), hands);
        if sees_assembled(plan, seat, j) {
            if s == Stage::Assembled as usize {
                f = Categorical::delta(5, s);
            } else {
                f.rule_out(4);
            }
        }
        belief.set_factor(j, f);
    }
}

impl ProgressBelief {
    /// At the start every item is fresh, and both agents know it; hot items are timed with
    /// `config`'s planner (and its `h_max`).
    pub fn new(plan: &WorkSplit, seat: usize, config: &KitchenConfig) -> Self {
        Self {
            seat,
            belief: start_belief(plan),
            sample: vec![0; plan.items.len()],
            sees_all: false,
            waited: 0,
            planner: config.planner,
            h_max: config.goma.h_max,
        }
    }

    /// One step: own items from the kitchen (its room), the other's by the prior and what the
    /// pass-through counters show; the sample advances with the prior and is redrawn where ruled out.
    pub fn update(&mut self, plan: &WorkSplit, kitchen: &Kitchen, rng: &mut Rng) {
        let truth: Vec<usize> = plan.stages(kitchen).into_iter().map(|s| s as usize).collect();
        let before = self.sample.clone();
        let other = if self.seat == HUMAN { ASSISTANT } else { HUMAN };
        let sample_hands = plan.hands(other, |j, s| f64::from(u8::from(self.sample[j] == s)));
        observe_progress(plan, self.seat, &mut self.belief, &truth);
        for (j, it) in plan.items.iter().enumerate() {
            if it.processor == self.seat {
                self.sample[j] = truth[j];
                continue;
            }
            // The sample walks along the same chain (each stage left with the prior's probability,
            // one draw), redrawn from the belief where it rules the sample out.
            self.sample[j] = plan.walk_sample(j, self.sample[j], sample_hands, rng);
            let f = self.belief.factor(j);
            if f.prob(self.sample[j]) <= 1e-9 {
                self.sample[j] = f.sample(rng);
            }
        }
        if plan.items_of(other).any(|j| before[j] != self.sample[j]) {
            self.waited = 0;
        }
    }

    /// Take in a share: the item is at `stage`.
    pub fn hear(&mut self, item: usize, stage: Stage) {
        if item < self.sample.len() {
            self.belief.set_factor(item, Categorical::delta(5, stage as usize));
            if self.sample[item] != stage as usize {
                self.waited = 0;
            }
            self.sample[item] = stage as usize;
        }
    }

    /// Take in the true stage of every item of the other seat (the `stage-oracle` reference).
    pub fn hear_truth(&mut self, plan: &WorkSplit, kitchen: &Kitchen) {
        let truth = plan.stages(kitchen);
        let other = if self.seat == HUMAN { ASSISTANT } else { HUMAN };
        for j in plan.items_of(other) {
            self.hear(j, truth[j]);
        }
    }

    /// Count a step of standing still (`a` is the believer's action this step).
    pub fn note_action(&mut self, a: Action) {
        self.waited = if a == Action::Stay { self.waited.saturating_add(1) } else { 0 };
    }

    /// The shared planner's best action for the believer on its picture of `kitchen`, having
    /// passed `plates_sent` plates, working its items in `order` (empty: by index), `bumped`
    /// last step ([`super::traffic::bumped`]).
    pub(crate) fn best_action(
        &self,
        plan: &WorkSplit,
        kitchen: &Kitchen,
        plates_sent: usize,
        order: &[usize],
        bumped: bool,
    ) -> Action {
        let ctx = Ctx { world: Some(self.picture(plan, kitchen)), plates_sent, order: order.to_vec(), bumped };
        best_action(&action_values(kitchen, plan, self.seat, &ctx))
    }

    /// The believer's picture of `kitchen` for timing: its room as it is, the other from the
    /// stages its planner times against ([`Planner::timing_stages`], [`Planner::picture`]).
    pub fn picture(&self, plan: &WorkSplit, kitchen: &Kitchen) -> Kitchen {
        if self.sees_all {
            return kitchen.clone();
        }
        let stages = self.planner.timing_stages(plan, self.seat, &self.belief, &self.sample, self.h_max);
        self.planner.picture(kitchen, plan, self.seat, &stages, self.waited)
    }
}

/// Plates `seat` put on a pass-through counter during a step.
pub(crate) fn plates_passed(kitchen: &Kitchen, events: &[Event], seat: usize) -> usize {
    events
        .iter()
        .filter(|e| matches!(e, Event::Put { agent, at, object } if *agent == seat && object.is_empty_plate() && kitchen.rooms().is_shared(*at)))
        .count()
}

/// The simulated human.
#[derive(Debug)]
pub struct SimCook {
    /// Its seat (0).
    pub seat: usize,
    /// Its belief of the assistant's progress.
    pub belief: ProgressBelief,
    /// Preference order of its items (seeded).
    pub order: Vec<usize>,
    /// Plates it passed.
    pub plates_sent: usize,
    /// Items it was asked about, answered next step.
    pub asked: Vec<usize>,
    /// Its share of the team's joint plan, when it shares its room with the assistant.
    together: Together,
    dawdle: f64,
    rng: Rng,
}

impl SimCook {
    /// A human on seat `seat` with its own seeded order and dawdling.
    pub fn new(plan: &WorkSplit, seat: usize, config: &KitchenConfig, seed: u64) -> Self {
        let mut rng = seeded_rng(seed);
        let mut order: Vec<usize> = plan.items_of(seat).collect();
        order.shuffle(&mut rng);
        Self {
            seat,
            belief: ProgressBelief::new(plan, seat, config),
            order,
            plates_sent: 0,
            asked: Vec::new(),
            together: Together::default(),
            dawdle: config.dawdle,
            rng,
        }
    }

    /// A human imagined in a play-out: on `belief`, working its items in `order`, having
    /// passed `plates_sent` plates, dawdling as `config` says, with its own stream from `seed`.
    pub(crate) fn imagined(
        belief: ProgressBelief,
        order: Vec<usize>,
        plates_sent: usize,
        config: &KitchenConfig,
        seed: u64,
    ) -> Self {
        let seat = belief.seat;
        let together = Together::default();
        Self {
            seat,
            belief,
            order,
            plates_sent,
            asked: Vec::new(),
            together,
            dawdle: config.dawdle,
            rng: seeded_rng(seed),
        }
    }

    /// Observe the kitchen (its room) and take in messages.
    pub fn perceive(&mut self, plan: &WorkSplit, kitchen: &Kitchen, heard: &[KitchenMessage]) {
        self.belief.update(plan, kitchen, &mut self.rng);
        for m in heard {
            match *m {
                KitchenMessage::Share { item, stage } => self.belief.hear(item, stage),
                KitchenMessage::Ask { item } => {
                    if !self.asked.contains(&item) {
                        self.asked.push(item);
                    }
                }
            }
        }
    }

    /// Answers to last step's questions: its own items' true stages.
    pub fn answers(&mut self, plan: &WorkSplit, kitchen: &Kitchen) -> Vec<KitchenMessage> {
        let truth = plan.stages(kitchen);
        std::mem::take(&mut self.asked)
            .into_iter()
            .filter(|&j| plan.items.get(j).is_some_and(|it| it.processor == self.seat))
            .map(|j| KitchenMessage::Share { item: j, stage: truth[j] })
            .collect()
    }

    /// Its action: the planner's best, or a dawdle; `bumped` as [`super::traffic::bumped`]
    /// says of the last step.
    pub fn act(&mut self, plan: &WorkSplit, kitchen: &Kitchen, bumped: bool) -> Action {
        let a = if Together::applies(kitchen) {
            self.together.action(kitchen, self.seat)
        } else {
            self.belief.best_action(plan, kitchen, self.plates_sent, &self.order, bumped)
        };
        let a = if self.rng.random::<f64>() < self.dawdle { Action::Stay } else { a };
        self.belief.note_action(a);
        a
    }
}
