//! The household with a person in the human's seat ([`crate::study::live::Live`]): each step is
//! the runner's team step (`runner::team_step`, the human's seat a `HumanSeat::Person`) with the
//! person's action and chat where the simulated human's were.

use serde_json::json;

use super::agents::HouseholdConfig;
use super::env::{AssistantPolicy, World, SEATS, VIEW_FIELDS};
use super::executor::{ScriptLine, Verb};
use super::graph::{NodeId, Relation, SceneGraph, HUMAN_ID};
use super::message::Message;
use super::phrase;
use super::runner::{team_step, HouseholdMethod, HumanSeat, MAX_STEPS};
use crate::experiment::eval::{episode_seed, EpisodeRecord};
use crate::study::live::{Live, LiveError, LiveStep, NotUnderstood, Said};

/// A household trial in progress.
pub struct HouseholdLive {
    world: World,
    method: HouseholdMethod,
    run: u32,
    seed: u64,
    assistant: Option<AssistantPolicy>,
    utterances: u32,
    /// The objects the assistant asked about at the last step (what "I don't know" is about).
    asked: Vec<NodeId>,
    last_error: Option<String>,
}

impl HouseholdLive {
    /// The episode of `start` (a world at its start: a clone shares its action list) with
    /// `method`'s assistant (none for `single`), run `run` of the study's `seed`: the episode
    /// seed `goma eval` gives. References that read the simulated human (`oracle`) have no one
    /// to read: an error.
    pub fn new(
        start: &World,
        method: HouseholdMethod,
        run: u32,
        seed: u64,
        config: &HouseholdConfig,
    ) -> Result<HouseholdLive, crate::refusal::NotAnAssistant> {
        let world = start.clone();
        let seed = episode_seed(&world.episode.name, run, seed);
        let assistant = if method.is_team() { Some(AssistantPolicy::new(&world, method, config, seed)?) } else { None };
        Ok(HouseholdLive { world, method, run, seed, assistant, utterances: 0, asked: Vec::new(), last_error: None })
    }

    /// The action index `action` names (`0` does nothing).
    fn action_index(&self, action: &str) -> Result<usize, LiveError> {
        let count = self.world.actions().len();
        action.trim().parse::<usize>().ok().filter(|&i| i <= count).ok_or_else(|| LiveError::UnknownAction {
            action: action.chars().take(40).collect(),
            expected: format!("an action number from 0 to {count}"),
        })
    }

    fn messages(&self, heard: &[String]) -> Result<Vec<Message>, LiveError> {
        self.world.parse_messages(heard).map_err(|e| LiveError::Message(e.to_string()))
    }
}

impl Live for HouseholdLive {
    fn domain(&self) -> &'static str {
        "household"
    }

    fn t(&self) -> u32 {
        self.world.t
    }

    fn steps_limit(&self) -> u32 {
        MAX_STEPS
    }

    fn is_done(&self) -> bool {
        self.world.is_done()
    }

    fn success(&self) -> bool {
        self.world.goal_satisfied()
    }

    fn has_chat(&self) -> bool {
        self.assistant.is_some()
    }

    fn goal(&self) -> String {
        let graph = &self.world.graph;
        let parts: Vec<String> = self
            .world
            .episode
            .goal
            .iter()
            .map(|p| format!("{} {} {} {}", p.count, p.class, p.relation.word(), name(graph, p.target)))
            .collect();
        format!("Put {}.", parts.join(" and "))
    }

    fn view(&self) -> serde_json::Value {
        let (world, graph) = (&self.world, &self.world.graph);
        let seen = seen_objects(world);
        let mask = world.action_mask(0);
        let actions: Vec<serde_json::Value> =
            std::iter::once(json!({"action": "0", "text": "wait", "kind": "wait"}))
                .chain(world.actions().iter().enumerate().filter(|(i, _)| mask[i + 1]).map(
                    |(i, l)| json!({"action": (i + 1).to_string(), "text": describe(graph, l), "kind": kind(l.verb)}),
                ))
                .collect();
        json!({
            "room": graph.room_of(HUMAN_ID).map(|r| name(graph, r)),
            "rooms": world.nodes().iter().filter(|&&id| graph.node(id).is_some_and(super::graph::Node::is_room))
                .map(|&id| name(graph, id)).collect::<Vec<_>>(),
            "holding": held(graph, HUMAN_ID).into_iter().map(|id| name(graph, id)).collect::<Vec<_>>(),
            "seen": seen,
            "actions": actions,
            "last_error": self.last_error,
        })
    }

    fn understand(&self, text: &str) -> Result<Vec<String>, NotUnderstood> {
        phrase::understand(text, &self.world, &self.asked).map(|ms| ms.iter().map(Message::symbolic).collect())
    }

    fn step(&mut self, action: &str, heard: &[String]) -> Result<LiveStep, LiveError> {
        if self.world.is_done() {
            return Err(LiveError::Over { t: self.world.t });
        }
        let index = self.action_index(action)?;
        let heard = self.messages(heard)?;
        let h = index.checked_sub(1).map(|i| self.world.actions()[i].clone());
        let t = self.world.t;
        let step = team_step(&mut self.world, HumanSeat::Person(h), self.assistant.as_mut(), &heard, &mut |_, _| {});
        let text =
            |l: &Option<ScriptLine>| l.as_ref().map_or_else(|| "wait".to_string(), |l| describe(&self.world.graph, l));
        let [h, a] = &step.lines;
        let (human_action, assistant_action) =
            (text(h), if self.assistant.is_some() { text(a) } else { String::new() });
        let [human_error, assistant_error] = step.errors;
        let says = step.assistant_says;
        self.utterances += says.len() as u32;
        self.asked = says
            .iter()
            .filter_map(|m| if let Message::AskInfo { object, .. } = m { Some(*object) } else { None })
            .collect();
        self.last_error.clone_from(&human_error);
        let assistant_says =
            says.iter().map(|m| Said { symbolic: m.symbolic(), text: phrase::say(m, &self.world.graph) }).collect();
        Ok(LiveStep { t, human_action, assistant_action, human_error, assistant_error, assistant_says })
    }

    fn record(&self) -> EpisodeRecord {
        super::runner::record(&self.world, self.method, self.run, self.seed, self.utterances)
    }
}

/// `class(id)`.
fn name(graph: &SceneGraph, id: NodeId) -> String {
    graph.node(id).map_or_else(|| id.to_string(), |n| format!("{}({id})", n.class_name))
}

/// What a character holds.
fn held(graph: &SceneGraph, who: NodeId) -> Vec<NodeId> {
    graph.out_edges(who).filter(|(r, _)| matches!(r, Relation::HoldsRh | Relation::HoldsLh)).map(|(_, id)| id).collect()
}

/// The objects and furniture the human sees, each with where it is (and, for what opens, whether
/// it is open).
fn seen_objects(world: &World) -> Vec<serde_json::Value> {
    let (graph, view) = (&world.graph, world.view(0));
    world
        .nodes()
        .iter()
        .enumerate()
        .filter(|&(i, _)| view[i * VIEW_FIELDS] == 1 && view[i * VIEW_FIELDS + 1] == 0)
        .filter_map(|(i, &id)| {
            let n = graph.node(id)?;
            if n.is_room() || n.is_character() || n.is_door() {
                return None;
            }
            // Where it stands: on or inside furniture rather than in its room, which holds it too.
            let places: Vec<(Relation, NodeId)> =
                graph.out_edges(id).filter(|(r, _)| matches!(r, Relation::On | Relation::Inside)).collect();
            let furniture = places.iter().find(|(_, p)| graph.node(*p).is_some_and(|n| !n.is_room()));
            let place = furniture.or(places.first()).copied();
            let at = place.map_or_else(String::new, |(r, p)| {
                format!("{} {}", if r == Relation::On { "on" } else { "inside" }, name(graph, p))
            });
            let open = match view[i * VIEW_FIELDS + 2] {
                1 => Some(false),
                2 => Some(true),
                _ => None,
            };
            Some(json!({"name": name(graph, id), "where": at, "open": open, "object": n.is_grabbable()}))
        })
        .collect()
}

/// The kind of action a verb is, for grouping on the page.
fn kind(verb: Verb) -> &'static str {
    match verb {
        Verb::Walk => "walk",
        Verb::Open => "open",
        Verb::Close => "close",
        Verb::Grab => "grab",
        Verb::PutBack | Verb::PutIn => "put",
        Verb::SwitchOn | Verb::SwitchOff => "switch",
    }
}

/// A script line as a person reads it: `walk to kitchen(11)`, `put plate(459) on kitchentable(231)`.
fn describe(graph: &SceneGraph, line: &ScriptLine) -> String {
    let arg = |k: usize| line.args.get(k).map_or_else(String::new, |a| name(graph, a.id));
    match line.verb {
        Verb::Walk => format!("walk to {}", arg(0)),
        Verb::Open => format!("open {}", arg(0)),
        Verb::Close => format!("close {}", arg(0)),
        Verb::Grab => format!("grab {}", arg(0)),
        Verb::PutBack => format!("put {} on {}", arg(0), arg(1)),
        Verb::PutIn => format!("put {} inside {}", arg(0), arg(1)),
        Verb::SwitchOn => format!("switch on {}", arg(0)),
        Verb::SwitchOff => format!("switch off {}", arg(0)),
    }
}

/// Seat 0 is the person's.
const _: () = assert!(SEATS[0] == HUMAN_ID);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::household::builtin::builtin_episodes;

    #[test]
    fn a_replayed_trial_is_the_same_trial_and_bad_actions_change_nothing() {
        let world = World::new(builtin_episodes().expect("built-in").remove(0));
        let config = HouseholdConfig::default();
        let play = || {
            let mut live = HouseholdLive::new(&world, HouseholdMethod::Goma, 0, 7, &config).expect("a trial");
            let help = live.understand("Help me, please").expect("understood");
            let mut said = Vec::new();
            for k in 0..12 {
                let first = live.view()["actions"][1 + k % 3]["action"].as_str().unwrap_or("0").to_string();
                let heard = if k == 0 { help.clone() } else { Vec::new() };
                said.push(live.step(&first, &heard).expect("a step"));
            }
            (said, live.record())
        };
        let (a, b) = (play(), play());
        assert_eq!(a, b);
        assert!(a.0.iter().any(|s| !s.assistant_says.is_empty()), "GOMA said nothing after a help request");
        let mut live = HouseholdLive::new(&world, HouseholdMethod::Goma, 0, 7, &config).expect("a trial");
        assert!(matches!(live.step("99999999", &[]), Err(LiveError::UnknownAction { .. })));
        assert!(matches!(live.step("0", &["nonsense".into()]), Err(LiveError::Message(_))));
        assert_eq!(live.t(), 0);
    }
}
