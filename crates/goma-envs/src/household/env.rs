//! The household stepped from outside, for environment wrappers (the Python PettingZoo env):
//! a fixed numbered action list per episode, per-agent views as arrays of codes, and the
//! simulated human as a policy over that list.
//!
//! **Actions.** Index 0 does nothing; then, over the nodes in id order: walk to every node that
//! is not a character, open and close every node that can be opened, grab every grabbable node,
//! put every grabbable node on every surface and in every container, switch every switchable
//! node on and off. An action that cannot be done now fails and changes nothing (VirtualHome's
//! executor decides, with its message).
//!
//! **Views.** One row of [`VIEW_FIELDS`] codes per node, in id order: whether the agent sees it
//! (rooms always; furniture in its room; objects in its room outside closed containers, and what
//! it holds), who holds it (0 nobody, 1 the agent, 2 the other), its openness (0 cannot open, 1
//! closed, 2 open) and the 1-based index (in id order) of the room it is in (0 when unseen).

use std::collections::{BTreeMap, HashMap};

use serde::Serialize;

use super::agents::{HouseholdConfig, SimHuman};
use super::assistant::{DecisionSnapshot, Helper};
use super::episode::Episode;
use super::executor::{can_execute, execute, ScriptLine, ScriptObject, Verb};
use super::goal::goal_satisfied;
use super::goal::Predicate;
use super::graph::{NodeId, Relation, SceneGraph, ASSISTANT_ID, HUMAN_ID};
use super::layout::{hidden, Layout};
use super::message::{Message, MessageVocabulary};
use super::runner::HouseholdMethod;
use super::speaker::{Scene, Speaker, Speech, UtteranceScore};
use goma_core::goal::GoalPosterior;

/// Codes per node in a view.
pub const VIEW_FIELDS: usize = 4;

/// The character node of each seat (0 the human, 1 the assistant).
pub const SEATS: [NodeId; 2] = [HUMAN_ID, ASSISTANT_ID];

fn line(verb: Verb, args: &[(&str, NodeId)]) -> ScriptLine {
    ScriptLine { verb, args: args.iter().map(|&(class, id)| ScriptObject { class: class.to_string(), id }).collect() }
}

/// The numbered actions of an episode starting from `graph` (index `i + 1` of the environment
/// is `lines[i]`; 0 does nothing).
pub fn action_list(graph: &SceneGraph) -> Vec<ScriptLine> {
    let mut nodes: Vec<_> = graph.nodes().iter().collect();
    nodes.sort_by_key(|n| n.id);
    let mut out = Vec::new();
    for n in nodes.iter().filter(|n| !n.is_character()) {
        out.push(line(Verb::Walk, &[(&n.class_name, n.id)]));
    }
    for n in nodes.iter().filter(|n| n.can_open()) {
        out.push(line(Verb::Open, &[(&n.class_name, n.id)]));
        out.push(line(Verb::Close, &[(&n.class_name, n.id)]));
    }
    let grabbable: Vec<_> = nodes.iter().filter(|n| n.is_grabbable()).collect();
    for n in &grabbable {
        out.push(line(Verb::Grab, &[(&n.class_name, n.id)]));
    }
    for (verb, property) in [(Verb::PutBack, "SURFACES"), (Verb::PutIn, "CONTAINERS")] {
        for o in &grabbable {
            for t in nodes.iter().filter(|t| t.has(property) && t.id != o.id) {
                out.push(line(verb, &[(&o.class_name, o.id), (&t.class_name, t.id)]));
            }
        }
    }
    for n in nodes.iter().filter(|n| n.has("HAS_SWITCH")) {
        out.push(line(Verb::SwitchOn, &[(&n.class_name, n.id)]));
        out.push(line(Verb::SwitchOff, &[(&n.class_name, n.id)]));
    }
    out
}

/// What stays fixed while an episode is played, shared by every copy of its [`World`]: the
/// view rows and the numbered actions — thousands of script lines in a real apartment, so they
/// are built only when someone asks for actions by number (the batch runner never does).
#[derive(Debug)]
struct Fixed {
    table: std::sync::OnceLock<ActionTable>,
    vocabulary: std::sync::OnceLock<MessageVocabulary>,
    nodes: Vec<NodeId>,
    /// The room nodes, in id order (a view's room code is 1 + an index here).
    rooms: Vec<NodeId>,
}

/// The numbered actions and the number of each.
#[derive(Debug)]
struct ActionTable {
    lines: Vec<ScriptLine>,
    index: HashMap<ScriptLine, usize>,
}

impl ActionTable {
    fn of(graph: &SceneGraph) -> Self {
        let lines = action_list(graph);
        let index = lines.iter().enumerate().map(|(i, l)| (l.clone(), i)).collect();
        Self { lines, index }
    }
}

/// An episode played step by step: the graph, its action list and step count. A clone shares
/// the episode and the action list (cheap: start many runs of one episode from one `World`).
#[derive(Debug, Clone)]
pub struct World {
    fixed: std::sync::Arc<Fixed>,
    /// The episode (start graph and goal).
    pub episode: std::sync::Arc<Episode>,
    /// The graph now.
    pub graph: SceneGraph,
    /// Steps taken.
    pub t: u32,
    /// Each seat's last action and whether it succeeded.
    pub last: [(Option<ScriptLine>, bool); 2],
}

impl World {
    /// The episode at its start.
    pub fn new(episode: Episode) -> World {
        let graph = episode.graph.clone();
        let mut nodes: Vec<NodeId> = graph.nodes().iter().map(|n| n.id).collect();
        nodes.sort_unstable();
        let rooms =
            nodes.iter().copied().filter(|&id| graph.node(id).is_some_and(super::graph::Node::is_room)).collect();
        let episode = std::sync::Arc::new(episode);
        let fixed = std::sync::Arc::new(Fixed {
            table: std::sync::OnceLock::new(),
            vocabulary: std::sync::OnceLock::new(),
            nodes,
            rooms,
        });
        World { fixed, episode, graph, t: 0, last: [(None, false), (None, false)] }
    }

    /// The numbered actions (index `i + 1` of a step is `actions()[i]`; see the module docs).
    pub fn actions(&self) -> &[ScriptLine] {
        &self.table().lines
    }

    fn table(&self) -> &ActionTable {
        self.fixed.table.get_or_init(|| ActionTable::of(&self.episode.graph))
    }

    /// The messages either agent may say, numbered ([`MessageVocabulary`]; built once per
    /// episode, from its start graph).
    pub fn vocabulary(&self) -> &MessageVocabulary {
        self.fixed
            .vocabulary
            .get_or_init(|| MessageVocabulary::new(&self.layout(), &self.episode.graph, &self.episode.goal))
    }

    /// The node ids, in the order of view rows.
    pub fn nodes(&self) -> &[NodeId] {
        &self.fixed.nodes
    }

    /// Back to the start (the action list and views stay what they are: they follow the
    /// episode's start graph).
    pub fn reset(&mut self) {
        self.graph = self.episode.graph.clone();
        self.t = 0;
        self.last = [(None, false), (None, false)];
    }

    /// The layout agents plan on ([`super::runner::episode_layout`]).
    pub fn layout(&self) -> Layout {
        super::runner::episode_layout(&self.episode)
    }

    /// Do action index `actions[seat]` for each seat, the human first; returns each seat's
    /// failure message (`None`: it did it, or did nothing). Out-of-range indices are errors of
    /// the caller, reported as `Err` with nothing done.
    pub fn step(&mut self, actions: [usize; 2]) -> Result<[Option<String>; 2], crate::error::ActionError> {
        let count = self.actions().len();
        if let Some((seat, &a)) = actions.iter().enumerate().find(|(_, &a)| a > count) {
            return Err(self.out_of_range(seat, i64::try_from(a).unwrap_or(i64::MAX)));
        }
        let lines = actions.map(|a| a.checked_sub(1).map(|i| self.actions()[i].clone()));
        Ok(self.step_lines(lines))
    }

    fn out_of_range(&self, seat: usize, action: i64) -> crate::error::ActionError {
        crate::error::ActionError::OutOfRange { seat, action, count: self.actions().len() + 1, names: String::new() }
    }

    /// Do each seat's script line (`None`: nothing), the human first; returns each seat's
    /// failure message. A line that cannot be done now fails and changes nothing.
    pub fn step_lines(&mut self, lines: [Option<ScriptLine>; 2]) -> [Option<String>; 2] {
        let mut errors = [None, None];
        for (seat, chosen) in lines.into_iter().enumerate() {
            let outcome = chosen.as_ref().map_or(Ok(()), |l| execute(&mut self.graph, SEATS[seat], l));
            if let Err(e) = &outcome {
                errors[seat] = Some(e.to_string());
            }
            self.last[seat] = (chosen, outcome.is_ok());
        }
        self.t += 1;
        errors
    }

    /// [`World::step`] with the actions as given from outside (one signed index per seat):
    /// a wrong number of actions or a negative index is an [`ActionError`](crate::error::ActionError)
    /// and nothing is done.
    pub fn step_indices(&mut self, actions: &[i64]) -> Result<[Option<String>; 2], crate::error::ActionError> {
        if actions.len() != SEATS.len() {
            return Err(crate::error::ActionError::SeatCount { expected: SEATS.len(), got: actions.len() });
        }
        let mut idx = [0usize; 2];
        for (seat, &a) in actions.iter().enumerate() {
            idx[seat] = usize::try_from(a).map_err(|_| self.out_of_range(seat, a))?;
        }
        self.step(idx)
    }

    /// Seat `seat`'s view ([`World::view`]), or an [`ActionError`](crate::error::ActionError)
    /// for a seat the world does not have.
    pub fn view_checked(&self, seat: usize) -> Result<Vec<i64>, crate::error::ActionError> {
        if seat < SEATS.len() {
            Ok(self.view(seat))
        } else {
            Err(crate::error::ActionError::NoSeat { seat, world: "world".into(), seats: SEATS.len() })
        }
    }

    /// Symbolic messages parsed against this world's graph; the error names the first one
    /// not understood.
    pub fn parse_messages(&self, texts: &[String]) -> Result<Vec<Message>, crate::error::MessageError> {
        texts.iter().map(|m| Message::parse(m, |id| self.graph.node(id).map(|n| n.class_name.clone()))).collect()
    }

    /// Whether the goal holds.
    pub fn goal_satisfied(&self) -> bool {
        goal_satisfied(&self.episode.goal, &self.graph)
    }

    /// Why the goal does not hold yet, for a failed episode's record: the step limit and how
    /// many of the goal's objects are in place.
    pub fn shortfall(&self) -> String {
        let goal = &self.episode.goal;
        let placed: u32 = goal.iter().map(|p| p.satisfied_count(&self.graph).min(p.count)).sum();
        let needed: u32 = goal.iter().map(|p| p.count).sum();
        format!("step limit {} reached with {placed} of {needed} goal objects in place", super::runner::MAX_STEPS)
    }

    /// Whether the episode is over: the goal holds or the step limit is reached.
    pub fn is_done(&self) -> bool {
        self.goal_satisfied() || self.t >= super::runner::MAX_STEPS
    }

    /// Seat `seat`'s view (see the module docs), `nodes.len() ×` [`VIEW_FIELDS`] codes.
    pub fn view(&self, seat: usize) -> Vec<i64> {
        let me = SEATS[seat.min(1)];
        let other = SEATS[1 - seat.min(1)];
        let room = self.graph.room_of(me);
        let mut out = Vec::with_capacity(self.fixed.nodes.len() * VIEW_FIELDS);
        for &id in &self.fixed.nodes {
            let Some(n) = self.graph.node(id) else {
                out.extend([0; VIEW_FIELDS]);
                continue;
            };
            let holder = self.graph.holder_of(id);
            let seen = n.is_room()
                || holder == Some(me)
                || (self.graph.room_of(id) == room && !(n.is_grabbable() && hidden(&self.graph, id)));
            let held = match holder {
                Some(h) if h == me => 1,
                Some(h) if h == other => 2,
                _ => 0,
            };
            let open = if !n.can_open() {
                0
            } else if n.is_closed() {
                1
            } else {
                2
            };
            let in_room =
                self.graph.room_of(id).and_then(|r| self.fixed.rooms.iter().position(|&x| x == r)).map_or(0, |i| i + 1);
            if seen {
                out.extend([1, held, open, in_room as i64]);
            } else {
                out.extend([0; VIEW_FIELDS]);
            }
        }
        out
    }

    /// Which of the numbered actions seat `seat` could do now: `actions().len() + 1` flags,
    /// index 0 (nothing) always set, index `i + 1` set when [`World::step`] would do
    /// `actions()[i]` rather than fail ([`executor::can_execute`](super::executor::can_execute):
    /// the executor's own preconditions, nothing changed).
    ///
    /// Most lines are puts of an object the agent does not hold, which the executor refuses
    /// first thing: they are ruled out by the holding alone (the mask is ~10× faster).
    pub fn action_mask(&self, seat: usize) -> Vec<bool> {
        let me = SEATS[seat.min(1)];
        let held: Vec<NodeId> = self
            .graph
            .out_edges(me)
            .filter(|(r, _)| matches!(r, Relation::HoldsRh | Relation::HoldsLh))
            .map(|(_, id)| id)
            .collect();
        let possible = |l: &ScriptLine| match l.verb {
            Verb::PutBack | Verb::PutIn if !l.args.first().is_some_and(|a| held.contains(&a.id)) => false,
            _ => can_execute(&self.graph, me, l),
        };
        std::iter::once(true).chain(self.actions().iter().map(possible)).collect()
    }

    /// The index of `line` in the action list (0 for none, or one the list lacks).
    pub fn index_of(&self, line: Option<&ScriptLine>) -> usize {
        line.and_then(|l| self.table().index.get(l)).map_or(0, |i| i + 1)
    }
}

/// The simulated human as a policy for seat 0 of a [`World`]: it pursues its goal, asks for
/// help at the first step when `asks` (there is an assistant), answers questions and takes in
/// what it is told.
#[derive(Debug)]
pub struct HumanPolicy {
    layout: Layout,
    human: SimHuman,
    seen_step: Option<u32>,
    asks: bool,
}

impl HumanPolicy {
    /// The human of `world`'s episode with `config`, seeded with `seed` (the episode's seed).
    pub fn new(world: &World, config: &HouseholdConfig, seed: u64) -> HumanPolicy {
        let layout = world.layout();
        let human = SimHuman::new(&layout, &world.graph, world.episode.goal.clone(), config.clone(), seed);
        HumanPolicy { layout, human, seen_step: None, asks: false }
    }

    /// The same, asking for help at the first step (playing with an assistant).
    pub fn with_assistant(world: &World, config: &HouseholdConfig, seed: u64) -> HumanPolicy {
        HumanPolicy { asks: true, ..HumanPolicy::new(world, config, seed) }
    }

    /// Its next action index in `world`, without messages.
    pub fn act(&mut self, world: &World) -> usize {
        self.step(world, &[]).0
    }

    /// Perceive, take in `heard` (the assistant's messages of the last step), and return its
    /// action index and what it says (the request at the first step, answers to questions).
    pub fn step(&mut self, world: &World, heard: &[Message]) -> (usize, Vec<Message>) {
        let (line, says) = self.step_line(world, heard);
        (world.index_of(line.as_ref()), says)
    }

    /// [`HumanPolicy::step`] with the action as a script line (`None`: nothing).
    pub fn step_line(&mut self, world: &World, heard: &[Message]) -> (Option<ScriptLine>, Vec<Message>) {
        if self.seen_step.is_some_and(|s| s < world.t) {
            if let (Some(l), true) = &world.last[0] {
                self.human.body.moved(l);
            }
        }
        self.seen_step = Some(world.t);
        self.human.body.perceive(&self.layout, &world.graph);
        for m in heard {
            self.human.hear(&self.layout, m);
        }
        let mut says = Vec::new();
        if world.t == 0 && self.asks {
            says.push(self.human.request_help());
        }
        says.extend(self.human.answers(&self.layout, &world.graph));
        (self.human.act(&self.layout, &world.graph), says)
    }

    /// A play-out's human: `human` in `layout`, having perceived the world of step `t` up to
    /// now (its next [`HumanPolicy::step_line`] at `t` perceives again, as the runner does).
    pub(crate) fn imagined(layout: Layout, human: SimHuman, t: u32) -> HumanPolicy {
        HumanPolicy { layout, human, seen_step: Some(t), asks: false }
    }

    /// The simulated human itself (for the `oracle` reference, which reads its mind).
    pub(crate) fn human(&self) -> &SimHuman {
        &self.human
    }
}

/// The assistant (seat 1) of a [`World`]: the [`Helper`] (body, belief, goal inference,
/// acting) and its method's [`Speaker`], stepped exactly as in the episode runner (which is a
/// loop over this and [`HumanPolicy`]).
#[derive(Debug, Clone)]
pub struct AssistantPolicy {
    layout: Layout,
    /// The assistant itself (its mind, belief, goal posterior).
    pub assistant: Helper,
    speaker: Box<dyn Speaker>,
    config: HouseholdConfig,
    seen_step: Option<u32>,
    human_at: Option<NodeId>,
    /// The goal posterior before the human's last action was taken as evidence: restored if
    /// the action then failed (a failed action is no evidence).
    saved_goals: Option<goma_core::GoalCheckpoint>,
    /// The objects the human asked about and the assistant has not answered yet.
    questions: Vec<NodeId>,
}

impl AssistantPolicy {
    /// The assistant with `method` for `world`'s episode, seeded with the episode's `seed`.
    /// Methods without an assistant (`single`) and references that read the simulated human's
    /// mind (`oracle`) are errors: they are no assistant to drive.
    pub fn new(
        world: &World,
        method: HouseholdMethod,
        config: &HouseholdConfig,
        seed: u64,
    ) -> Result<AssistantPolicy, crate::error::Error> {
        let not_an_assistant =
            |reason: &str| crate::error::Error::NotAnAssistant { method: method.to_string(), reason: reason.into() };
        let policy =
            Self::of_method(world, method, config, seed).ok_or_else(|| not_an_assistant("has no assistant"))?;
        if policy.speaker.reads_the_human() {
            return Err(not_an_assistant(
                "reads the simulated human's mind: it is a reference, not an assistant to drive",
            ));
        }
        Ok(policy)
    }

    /// A play-out's assistant: `assistant` (a [`Helper::frozen`] copy) with a silent speaker,
    /// at step `t`, believing the human at `human_at`; it has taken in step `t` up to its speech.
    pub(crate) fn continuation(
        layout: &Layout,
        assistant: Helper,
        human_at: Option<NodeId>,
        t: u32,
    ) -> AssistantPolicy {
        let config = assistant.config.clone();
        AssistantPolicy {
            layout: layout.clone(),
            assistant,
            speaker: Box::new(super::speaker::Silent),
            config,
            seen_step: Some(t),
            human_at,
            saved_goals: None,
            questions: Vec::new(),
        }
    }

    /// Its action at step `t` after `speech`, as [`AssistantPolicy::respond_line`] takes it
    /// once the speaker has spoken (a play-out's first step).
    pub(crate) fn act_after(&mut self, world: &World, speech: &Speech) -> Option<ScriptLine> {
        self.assistant.record(speech);
        self.assistant.act(&self.layout, &world.graph)
    }

    /// The assistant of `method`, references included (None for `single`).
    pub(crate) fn of_method(
        world: &World,
        method: HouseholdMethod,
        config: &HouseholdConfig,
        seed: u64,
    ) -> Option<AssistantPolicy> {
        let layout = world.layout();
        let mut assistant = Helper::new(&layout, &world.graph, config.clone(), &world.episode.goal, seed);
        let speaker = method.speaker(&layout, &world.graph, &assistant, seed)?;
        if speaker.reads_the_human() {
            assistant.told_what_the_human_knows_of_its_part(&layout, &world.graph, &world.episode.goal);
        }
        Some(AssistantPolicy {
            layout,
            assistant,
            speaker,
            config: config.clone(),
            seen_step: None,
            human_at: None,
            saved_goals: None,
            questions: Vec::new(),
        })
    }

    /// Take in `heard` (the human's messages of the last step), perceive, speak and choose an
    /// action; `human_action` is the action index the human chose this step (the assistant
    /// infers the goal from what it sees of it). Returns its action index and messages.
    pub fn step(&mut self, world: &World, heard: &[Message], human_action: usize) -> (usize, Vec<Message>) {
        self.listen(world, heard);
        self.decide(world, human_action)
    }

    /// [`AssistantPolicy::hear`] with the built-in likelihood (which never fails).
    pub(crate) fn listen(&mut self, world: &World, heard: &[Message]) {
        let _ = self.hear(world, heard, &mut |_, _| Ok(None));
    }

    /// The first half of [`AssistantPolicy::step`]: last step's outcomes, then the messages.
    /// `likelihood` may replace the built-in message likelihood `P(u | g)` of a request: given
    /// the request and the goal hypotheses it returns one weight per hypothesis (or `None` to
    /// keep the built-in one), and the goal posterior becomes prior × weights. A hook that
    /// fails, or weights that are not one finite non-negative number per goal with one above
    /// zero, is an `Err` naming what was wrong; the built-in posterior is kept then.
    pub fn hear(
        &mut self,
        world: &World,
        heard: &[Message],
        likelihood: &mut MessageLikelihood<'_>,
    ) -> Result<(), LikelihoodError> {
        self.take_outcomes(world);
        let mut outcome = Ok(());
        for m in heard {
            if let Message::AskInfo { object, .. } = m {
                self.questions.push(*object);
            }
            self.assistant.hear(&self.layout, &world.graph, m, &self.config.goma);
            if self.config.known_goal && matches!(m, Message::RequestHelp(_)) {
                self.assistant.know_goal(&world.episode.goal);
            }
            if matches!(m, Message::RequestHelp(_)) {
                if let Err(e) = self.replace_likelihood(m, likelihood) {
                    outcome = Err(e);
                }
            }
        }
        outcome
    }

    /// Take in the outcomes of the last [`World::step`] (once per step; later calls do
    /// nothing): where the human walked, the goal posterior back if the human's action failed,
    /// and its own successful action.
    pub fn take_outcomes(&mut self, world: &World) {
        if self.seen_step.is_some_and(|s| s < world.t) {
            match &world.last[0] {
                (Some(l), true) if l.verb == Verb::Walk => self.human_at = Some(l.args[0].id),
                (Some(_), false) => {
                    if let (Some(goals), Some(mind)) = (self.saved_goals.take(), self.assistant.mind.as_mut()) {
                        mind.restore(goals);
                    }
                }
                _ => {}
            }
            if let (Some(l), true) = &world.last[1] {
                self.assistant.acted(l);
                let scene = scene(&self.layout, world, self.human_at);
                self.speaker.acted(&scene, l);
            }
        }
        self.saved_goals = None;
        self.seen_step = Some(world.t);
    }

    fn replace_likelihood(
        &mut self,
        m: &Message,
        likelihood: &mut MessageLikelihood<'_>,
    ) -> Result<(), LikelihoodError> {
        let space = &self.assistant.goal_space;
        let Some(w) = likelihood(m, &space.goals)? else { return Ok(()) };
        if w.len() != space.goals.len() {
            return Err(LikelihoodError::Count { weights: w.len(), goals: space.goals.len() });
        }
        if let Some(&bad) = w.iter().find(|v| !v.is_finite() || **v < 0.0) {
            return Err(LikelihoodError::Invalid { value: bad });
        }
        let mut posterior = GoalPosterior::from_weights(&space.prior)
            .unwrap_or_else(|| GoalPosterior::uniform(space.goals.len().max(1)));
        if !posterior.update(|g| w[g]) {
            return Err(LikelihoodError::AllZero);
        }
        if let Some(mind) = self.assistant.mind.as_mut() {
            mind.replace_goals(posterior);
        }
        Ok(())
    }

    /// The objects whose location the assistant knows (belief entropy below its `h_max`), as
    /// `(class, id)`.
    pub fn knowledge(&self) -> Vec<(String, NodeId)> {
        let belief = &self.assistant.body.belief;
        (0..self.layout.objects.len())
            .filter(|&i| belief.knows(i, self.config.h_max))
            .map(|i| (self.layout.object_class[i].clone(), self.layout.objects[i]))
            .collect()
    }

    /// The second half of [`AssistantPolicy::step`]: perceive, speak, act, and watch the
    /// human's action for goal inference.
    pub fn decide(&mut self, world: &World, human_action: usize) -> (usize, Vec<Message>) {
        self.perceive(world);
        self.respond(world, human_action, None)
    }

    /// Perceive: the helper's belief and particles, then its speaker's watch.
    pub(crate) fn perceive(&mut self, world: &World) {
        let scene = scene(&self.layout, world, self.human_at);
        let obs = self.assistant.perceive(scene.layout, scene.graph, scene.human_at, scene.t);
        self.speaker.observe(&scene, &self.assistant, &obs);
    }

    /// After [`AssistantPolicy::perceive`]: speak (`insight` is the simulated human, for a
    /// speaker that reads it), act, and watch the human's action index `human_action`.
    pub(crate) fn respond(
        &mut self,
        world: &World,
        human_action: usize,
        insight: Option<&SimHuman>,
    ) -> (usize, Vec<Message>) {
        let human_line = human_action.checked_sub(1).and_then(|i| world.actions().get(i)).cloned();
        let (line, says) = self.respond_line(world, human_line.as_ref(), insight);
        (world.index_of(line.as_ref()), says)
    }

    /// [`AssistantPolicy::respond`] with the actions as script lines.
    pub(crate) fn respond_line(
        &mut self,
        world: &World,
        human_line: Option<&ScriptLine>,
        insight: Option<&SimHuman>,
    ) -> (Option<ScriptLine>, Vec<Message>) {
        let answers = self.answers(&world.graph);
        let scene = scene(&self.layout, world, self.human_at);
        let (layout, graph, t) = (scene.layout, scene.graph, scene.t);
        // Nothing to talk about before the human has said what it wants.
        let speech = if self.assistant.request.is_empty() {
            Speech::default()
        } else {
            self.speaker.speak(&scene, &self.assistant, insight)
        };
        self.assistant.record(&speech);
        let line = self.assistant.act(layout, graph);
        // Goal inference scores the human's action in the state it was chosen in; the assistant
        // sees the human's actions in its own room, and its walks anywhere (it tracks where the
        // human is). The checkpoint goes back if the action then fails.
        if let Some(h) = human_line {
            if h.verb == Verb::Walk || graph.room_of(HUMAN_ID) == graph.room_of(ASSISTANT_ID) {
                self.saved_goals = self.assistant.mind.as_ref().map(goma_core::Mind::checkpoint);
                self.assistant.see_human_act(layout, graph, self.human_at, h, t);
            }
        }
        (line, speech.messages.into_iter().chain(answers).collect())
    }

    /// Speak and choose an action now, not seeing the human's (a benchmark of one decision,
    /// after `AssistantPolicy::perceive`).
    pub fn speak_and_act(&mut self, world: &World) -> (Option<ScriptLine>, Vec<Message>) {
        self.respond_line(world, None, None)
    }

    /// Its answers to the human's questions since it last spoke: where it believes each object
    /// is when it knows (`share_info`), `dont_know` otherwise; none from a method that does not
    /// speak.
    fn answers(&mut self, graph: &SceneGraph) -> Vec<Message> {
        let asked = std::mem::take(&mut self.questions);
        if !self.speaker.answers_questions() {
            return Vec::new();
        }
        let (layout, belief) = (&self.layout, &self.assistant.body.belief);
        let mut out: Vec<Message> = Vec::new();
        for object in asked {
            let class = graph.node(object).map(|n| n.class_name.clone()).unwrap_or_default();
            let answer = layout
                .object_of_node(object)
                .filter(|&i| belief.knows(i, self.config.h_max))
                .and_then(|i| super::agents::share_message(layout, graph, object, belief.belief.factor(i).argmax()))
                .unwrap_or(Message::DontKnow { class, object });
            if !out.contains(&answer) {
                out.push(answer);
            }
        }
        out
    }

    /// The best-scored candidate utterances of the last decision, best first (all of them, or
    /// the first `most`).
    pub fn top_scores(&self, most: usize) -> Vec<UtteranceScore> {
        let mut v = self.speaker.scores().to_vec();
        v.sort_by(|x, y| y.score.total_cmp(&x.score));
        v.truncate(most);
        v
    }

    /// What one GOMA decision would read now (after it perceived this step), owned.
    pub fn snapshot(&self, world: &World) -> Option<DecisionSnapshot> {
        self.assistant.snapshot(&self.layout, &world.graph, self.human_at, world.t)
    }

    /// The assistant's mind as plain data, for inspection (see [`MindReport`]).
    pub fn report(&self) -> MindReport {
        let a = &self.assistant;
        let preds = |v: &[Predicate]| v.iter().map(ToString::to_string).collect::<Vec<_>>();
        let layout = &self.layout;
        let value_name = |v: usize| match layout.holder_seat(v) {
            Some(0) => "held_by_human".to_string(),
            Some(_) => "held_by_assistant".to_string(),
            None => format!("{}({})", layout.places[v].class, layout.places[v].id),
        };
        let belief = (0..layout.objects.len())
            .map(|i| {
                let probs = a.body.belief.belief.factor(i).probs();
                let where_: BTreeMap<String, f64> =
                    probs.iter().enumerate().filter(|(_, &p)| p > 0.0).map(|(v, &p)| (value_name(v), p)).collect();
                (format!("{}({})", layout.object_class[i], layout.objects[i]), where_)
            })
            .collect();
        MindReport {
            belief,
            knowledge: self.knowledge().into_iter().map(|(class, id)| format!("{class}({id})")).collect(),
            request: preds(&a.request),
            inferred: preds(&a.inferred_extra()),
            goal_posterior: a
                .goal_posterior()
                .into_iter()
                .take(10)
                .map(|(g, p)| GoalProbability { goal: preds(&g), p })
                .collect(),
            scores: self.top_scores(usize::MAX),
        }
    }
}

/// Where the assistant stands in `world`: what its speaker sees.
fn scene<'a>(layout: &'a Layout, world: &'a World, human_at: Option<NodeId>) -> Scene<'a> {
    Scene { layout, graph: &world.graph, human_at, t: world.t, world: Some(world) }
}

/// The assistant's mind as plain data ([`AssistantPolicy::report`]; `HouseholdAssistant.mind()`
/// in Python).
#[derive(Debug, Clone, Serialize)]
pub struct MindReport {
    /// Its belief of where each tracked object is: per object `class(id)`, each location of
    /// positive probability (`class(id)` of a place, `held_by_human`, `held_by_assistant`).
    pub belief: BTreeMap<String, BTreeMap<String, f64>>,
    /// The objects whose location it knows, as `class(id)`.
    pub knowledge: Vec<String>,
    /// The predicates asked for.
    pub request: Vec<String>,
    /// What it believes the goal holds beyond them.
    pub inferred: Vec<String>,
    /// The ten likeliest goals with their probabilities.
    pub goal_posterior: Vec<GoalProbability>,
    /// Its last decision's candidate utterances with `KL − C`, best first.
    pub scores: Vec<UtteranceScore>,
}

/// A goal hypothesis and its posterior probability.
#[derive(Debug, Clone, Serialize)]
pub struct GoalProbability {
    /// Its predicates.
    pub goal: Vec<String>,
    /// Its probability.
    pub p: f64,
}

/// What was wrong with a replacement of the message likelihood.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LikelihoodError {
    /// The hook itself failed; `reason` says how (e.g. `raised …`).
    #[error("{reason}")]
    Hook {
        /// What went wrong.
        reason: String,
    },
    /// Not one weight per goal.
    #[error("returned {weights} weights for {goals} goals")]
    Count {
        /// Weights returned.
        weights: usize,
        /// Goal hypotheses.
        goals: usize,
    },
    /// A weight that is negative or not finite.
    #[error("returned {value}: weights must be finite and non-negative")]
    Invalid {
        /// The weight.
        value: f64,
    },
    /// Every goal of positive prior got weight zero.
    #[error("gave every goal of positive prior a weight of zero")]
    AllZero,
}

/// A replacement of the message likelihood `P(u | g)`: the message and the goal hypotheses in,
/// one weight per hypothesis out (`None`: keep the built-in likelihood).
pub type MessageLikelihood<'a> =
    dyn FnMut(&Message, &[Vec<Predicate>]) -> Result<Option<Vec<f64>>, LikelihoodError> + 'a;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::household::{builtin_episodes, run_episode, HouseholdMethod};

    #[test]
    fn the_human_policy_alone_replays_the_single_method() {
        let config = HouseholdConfig::default();
        for ep in builtin_episodes().unwrap().into_iter().take(5) {
            let (record, _) = run_episode(&ep, 0, HouseholdMethod::Single, 0, 0, &config);
            let seed = super::super::runner::episode_seed(&ep, 0, 0);
            let mut world = World::new(ep.clone());
            let mut human = HumanPolicy::new(&world, &config, seed);
            while !world.is_done() {
                let a = human.act(&world);
                world.step([a, 0]).unwrap();
            }
            assert!(world.goal_satisfied(), "{}", ep.name);
            assert_eq!(world.t, record.steps, "{}", ep.name);
        }
    }

    #[test]
    fn a_loop_of_human_and_assistant_policies_replays_the_runner() {
        let config = HouseholdConfig::default();
        for method in
            [HouseholdMethod::Goma, HouseholdMethod::NoComm, HouseholdMethod::GoalAgnostic, HouseholdMethod::Coela]
        {
            for ep in builtin_episodes().unwrap().into_iter().take(3) {
                let (record, _) = run_episode(&ep, 0, method, 1, 0, &config);
                let seed = super::super::runner::episode_seed(&ep, 1, 0);
                let mut world = World::new(ep.clone());
                let mut human = HumanPolicy::with_assistant(&world, &config, seed);
                let mut assistant = AssistantPolicy::new(&world, method, &config, seed).unwrap();
                let (mut to_h, mut to_a, mut said) = (Vec::new(), Vec::new(), 0u32);
                // Every message goes through the numbered vocabulary, as in a message env.
                let vocabulary = world.vocabulary().clone();
                let channel = |says: &[Message]| vocabulary.messages(&vocabulary.indices(says).unwrap()).unwrap();
                while !world.is_done() {
                    let (h, h_says) = human.step(&world, &to_h);
                    let (a, a_says) = assistant.step(&world, &to_a, h);
                    world.step([h, a]).unwrap();
                    said += a_says.len() as u32;
                    to_h = channel(&a_says);
                    to_a = channel(&h_says);
                }
                assert_eq!((world.t, said), (record.steps, record.utterances), "{method} {}", ep.name);
            }
        }
    }

    #[test]
    fn the_action_mask_is_the_executors_test_of_every_line() {
        let config = HouseholdConfig::default();
        for ep in builtin_episodes().unwrap().into_iter().take(3) {
            let mut world = World::new(ep.clone());
            let mut human = HumanPolicy::new(&world, &config, 1);
            while !world.is_done() && world.t < 40 {
                for seat in 0..2 {
                    let slow: Vec<bool> = std::iter::once(true)
                        .chain(world.actions().iter().map(|l| can_execute(&world.graph, SEATS[seat], l)))
                        .collect();
                    assert_eq!(world.action_mask(seat), slow, "{} t={} seat {seat}", ep.name, world.t);
                }
                let a = human.act(&world);
                world.step([a, 0]).unwrap();
            }
        }
    }

    #[test]
    fn the_vocabulary_numbers_every_message_and_joins_requests() {
        let ep = builtin_episodes().unwrap().swap_remove(0);
        let world = World::new(ep.clone());
        let vocabulary = world.vocabulary();
        let request = Message::RequestHelp(ep.goal.clone());
        let parts = vocabulary.indices(std::slice::from_ref(&request)).unwrap();
        assert_eq!(parts.len(), ep.goal.len());
        let mut sorted = ep.goal.clone();
        sorted.sort();
        assert_eq!(vocabulary.messages(&parts).unwrap(), vec![Message::RequestHelp(sorted)]);
        let ask = vocabulary.entries().iter().position(|m| matches!(m, Message::AskInfo { .. })).unwrap();
        let both = vocabulary.messages(&[ask, parts[0]]).unwrap();
        assert!(matches!(both[..], [Message::RequestHelp(_), Message::AskInfo { .. }]), "{both:?}");
        let e = vocabulary.messages(&[vocabulary.entries().len()]).unwrap_err().to_string();
        assert!(e.contains("no entry"), "{e}");
        let stranger = Message::AskInfo { class: "plate".into(), object: 999_999 };
        assert!(vocabulary.indices(&[stranger]).unwrap_err().to_string().contains("not in this episode's vocabulary"));
    }

    /// The tiny kitchen, with the human walked to the kitchen fridge (beside the assistant) and
    /// a `goma` assistant that heard the request for one fork on the table.
    fn tiny_world_after_the_request() -> (World, AssistantPolicy) {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/tiny_kitchen.json");
        let mut world = World::new(crate::household::load_episode(&path).unwrap());
        let config = HouseholdConfig::default();
        let mut a = AssistantPolicy::new(&world, HouseholdMethod::Goma, &config, 3).unwrap();
        let walk = world.index_of(Some(&ScriptLine::new(Verb::Walk, "fridge", 21)));
        let (x, _) = a.step(&world, &[], walk);
        world.step([walk, x]).unwrap();
        let request = Message::RequestHelp(vec![Predicate::parse("on_cutleryfork_20", 1).unwrap()]);
        a.listen(&world, &[request]);
        (world, a)
    }

    fn posterior(a: &AssistantPolicy) -> Vec<f64> {
        a.assistant.mind.as_ref().unwrap().goals().probs().to_vec()
    }

    #[test]
    fn a_failed_human_action_is_no_evidence_and_a_done_one_is() {
        let cabinet = |w: &World| w.index_of(Some(&ScriptLine::new(Verb::Walk, "cabinet", 24)));
        for fails in [true, false] {
            let (mut world, mut a) = tiny_world_after_the_request();
            let before = posterior(&a);
            // The human is seen walking to the cabinet that holds a plate: evidence for plates.
            let (x, _) = a.decide(&world, cabinet(&world));
            let seen = posterior(&a);
            assert_ne!(seen, before, "the walk is evidence");
            // The world then runs the walk, or a grab that fails (the plate is out of reach).
            let grab = world.index_of(Some(&ScriptLine::new(Verb::Grab, "plate", 31)));
            let done = if fails { grab } else { cabinet(&world) };
            let errors = world.step([done, x]).unwrap();
            assert_eq!(errors[0].is_some(), fails);
            a.take_outcomes(&world);
            assert_eq!(posterior(&a), if fails { before } else { seen }, "fails: {fails}");
        }
    }

    #[test]
    fn under_complementary_knowledge_each_agent_knows_exactly_the_others_part() {
        use crate::household::agents::{complementary_request, Knowledge};
        let config = HouseholdConfig { knowledge: Knowledge::Complementary, ..HouseholdConfig::default() };
        let (mut own_parts, mut their_parts) = (0, 0);
        for ep in builtin_episodes().unwrap() {
            for run in 0..2 {
                let seed = super::super::runner::episode_seed(&ep, run, 0);
                let world = World::new(ep.clone());
                let mut human = HumanPolicy::with_assistant(&world, &config, seed);
                let a = AssistantPolicy::new(&world, HouseholdMethod::NoComm, &config, seed).unwrap();
                let request = complementary_request(&ep.goal, seed);
                let layout = world.layout();
                let in_request = |c: &str| request.iter().any(|p| p.class == c);
                let in_own = |c: &str| ep.goal.iter().any(|p| p.class == c && !request.contains(p));
                let h_max = config.h_max;
                for i in 0..layout.objects.len() {
                    let c = layout.object_class[i].as_str();
                    let (h, r) = (human.human().body.belief.knows(i, h_max), a.assistant.body.belief.knows(i, h_max));
                    let o = layout.objects[i];
                    match (in_request(c), in_own(c)) {
                        (true, false) => {
                            assert!(h && !r, "{} {c}({o}) of the request: human {h}, assistant {r}", ep.name);
                            their_parts += 1;
                        }
                        (false, true) => {
                            assert!(r && !h, "{} {c}({o}) of the human's part: human {h}, assistant {r}", ep.name);
                            own_parts += 1;
                        }
                        _ => {}
                    }
                }
                // (Checked before anyone looks around: what the agents see changes it.)
                let (_, says) = human.step_line(&world, &[]);
                assert_eq!(says[0], Message::RequestHelp(request), "the human asks for the settled part");
            }
        }
        assert!(own_parts > 0 && their_parts > 0, "both parts were checked: {own_parts} {their_parts}");
    }

    #[test]
    fn the_oracle_speaks_in_the_runner_and_cannot_be_driven() {
        let config = HouseholdConfig::default();
        let ep = builtin_episodes().unwrap().remove(0);
        let world = World::new(ep.clone());
        let e = AssistantPolicy::new(&world, HouseholdMethod::Oracle, &config, 0).unwrap_err();
        assert!(e.to_string().contains("reads the simulated human's mind"), "{e}");
        assert!(AssistantPolicy::new(&world, HouseholdMethod::Single, &config, 0).is_err());
        let said: u32 = builtin_episodes()
            .unwrap()
            .iter()
            .take(3)
            .map(|ep| run_episode(ep, 0, HouseholdMethod::Oracle, 0, 0, &config).0.utterances)
            .sum();
        assert!(said > 0, "the oracle told the human something");
    }

    #[test]
    fn the_action_mask_marks_exactly_the_actions_the_executor_does() {
        for ep in builtin_episodes().unwrap().into_iter().take(2) {
            let mut world = World::new(ep);
            let config = HouseholdConfig::default();
            let mut human = HumanPolicy::new(&world, &config, 1);
            for _ in 0..6 {
                for seat in 0..2 {
                    let mask = world.action_mask(seat);
                    assert_eq!(mask.len(), world.actions().len() + 1);
                    // Every action the mask allows, and a sample of the others (a clone each).
                    for (i, line) in world.actions().iter().enumerate().filter(|(i, _)| mask[i + 1] || i % 17 == 0) {
                        let mut g = world.graph.clone();
                        let done = execute(&mut g, SEATS[seat], line).is_ok();
                        assert_eq!(mask[i + 1], done, "{line}");
                    }
                }
                let a = human.act(&world);
                world.step([a, 0]).unwrap();
            }
        }
    }

    #[test]
    fn views_show_rooms_and_the_own_room_and_bad_actions_change_nothing() {
        let ep = builtin_episodes().unwrap().remove(0);
        let mut world = World::new(ep);
        let v = world.view(0);
        assert_eq!(v.len(), world.nodes().len() * VIEW_FIELDS);
        let seen = v.chunks(VIEW_FIELDS).filter(|r| r[0] == 1).count();
        assert!(seen > 0 && seen < world.nodes().len());
        assert!(world.step([world.actions().len() + 1, 0]).is_err());
        assert_eq!(world.t, 0);
        // Grabbing something far away fails with the executor's message, and the graph stays.
        let grab = world.actions().iter().position(|l| l.verb == Verb::Grab).unwrap() + 1;
        let before = world.graph.clone();
        let errors = world.step([grab, 0]).unwrap();
        assert!(errors[0].is_some());
        assert_eq!(world.graph, before);
        assert_eq!(world.t, 1);
    }

    #[test]
    fn a_copy_of_an_assistant_mid_episode_goes_on_exactly_as_the_original() {
        let config = HouseholdConfig::default();
        let ep = builtin_episodes().unwrap().remove(0);
        for method in
            [HouseholdMethod::Goma, HouseholdMethod::NoComm, HouseholdMethod::GoalAgnostic, HouseholdMethod::Coela]
        {
            let seed = super::super::runner::episode_seed(&ep, 0, 0);
            let mut world = World::new(ep.clone());
            let mut human = HumanPolicy::with_assistant(&world, &config, seed);
            let mut assistant = AssistantPolicy::new(&world, method, &config, seed).unwrap();
            let (mut to_h, mut to_a) = (Vec::new(), Vec::new());
            let mut copy: Option<AssistantPolicy> = None;
            while !world.is_done() && world.t < 12 {
                if world.t == 4 {
                    copy = Some(assistant.clone());
                }
                let (h, h_says) = human.step(&world, &to_h);
                let (a, a_says) = assistant.step(&world, &to_a, h);
                if let Some(c) = copy.as_mut() {
                    assert_eq!(c.step(&world, &to_a, h), (a, a_says.clone()), "{method} at step {}", world.t);
                }
                world.step([h, a]).unwrap();
                (to_h, to_a) = (a_says, h_says);
            }
            assert!(copy.is_some(), "{method}: the copy was stepped");
        }
    }
}
