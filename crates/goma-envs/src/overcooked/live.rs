//! Overcooked with a person in the human's seat (seat 0, [`crate::study::live::Live`]): each step
//! is the runner's team step (`runner::team_step`, the human's seat a `HumanSeat::Person`) with
//! the person's move and chat where the simulated cook's were. The
//! person sees only the room it stands in: the other room's cells are `?`.

use std::str::FromStr;

use serde_json::json;

use super::agents::{KitchenConfig, KitchenMessage};
use super::env::{KitchenAssistantPolicy, KitchenWorld};
use super::error::KitchenError;
use super::kitchen::Action;
use super::level::{Level, Pos};
use super::phrase;
use super::runner::{team_step, HumanSeat, OvercookedMethod};
use super::work::HUMAN;
use super::MAX_STEPS;
use crate::experiment::eval::{episode_seed, EpisodeRecord};
use crate::study::live::{Live, LiveError, LiveStep, NotUnderstood, Said};

/// An Overcooked trial in progress.
pub struct KitchenLive {
    world: KitchenWorld,
    method: OvercookedMethod,
    run: u32,
    seed: u64,
    assistant: Option<KitchenAssistantPolicy>,
    utterances: u32,
}

impl KitchenLive {
    /// `level` with `method`'s assistant (none for `single`: the person plays alone), run `run`
    /// of the study's `seed` (the episode seed `goma eval` gives). The references, which grant
    /// both agents insight, cannot be played by a person: an error.
    pub fn new(
        level: &Level,
        method: OvercookedMethod,
        run: u32,
        seed: u64,
        config: &KitchenConfig,
    ) -> Result<KitchenLive, KitchenError> {
        let team = method != OvercookedMethod::Single;
        let world = KitchenWorld::new(level, if team { 2 } else { 1 })?;
        let seed = episode_seed(level.name(), run, seed);
        let assistant = if team { Some(KitchenAssistantPolicy::new(&world, method, config, seed)?) } else { None };
        Ok(KitchenLive { world, method, run, seed, assistant, utterances: 0 })
    }

    /// The grid as the person sees it: cells of rooms it is not in are `?`.
    fn rows(&self) -> Vec<String> {
        let kitchen = self.world.kitchen();
        let rooms = kitchen.rooms();
        let here = rooms.room_of_floor(kitchen.agents()[HUMAN].pos);
        let grid = kitchen.render_grid();
        grid.lines()
            .enumerate()
            .map(|(y, line)| {
                line.chars()
                    .enumerate()
                    .map(|(x, c)| {
                        let p = Pos::new(x as _, y as _);
                        let hidden = here.is_some_and(|r| !rooms.rooms_of(p).is_empty() && !rooms.in_room(p, r));
                        if hidden {
                            '?'
                        } else {
                            c
                        }
                    })
                    .collect()
            })
            .collect()
    }

    /// What each character of [`KitchenLive::rows`] is.
    fn legend(&self) -> serde_json::Map<String, serde_json::Value> {
        let level = self.world.level();
        let mut legend = serde_json::Map::new();
        for (c, what) in [
            ("0", "you"),
            ("1", "the assistant"),
            (" ", "floor"),
            ("-", "counter"),
            ("/", "cutting board"),
            ("S", "stove"),
            ("*", "delivery"),
            ("p", "plate"),
            ("#", "prepared food or a dish"),
            ("?", "the other room (hidden)"),
        ] {
            legend.insert(c.into(), what.into());
        }
        for item in &self.world.plan().items {
            if let Some(c) = level.char_of(item.ingredient) {
                legend.insert(c.to_string(), format!("fresh {}", item.ingredient.name().to_lowercase()).into());
            }
        }
        legend
    }
}

impl Live for KitchenLive {
    fn domain(&self) -> &'static str {
        "overcooked"
    }

    fn t(&self) -> u32 {
        u32::from(self.world.t())
    }

    fn steps_limit(&self) -> u32 {
        u32::from(MAX_STEPS)
    }

    fn is_done(&self) -> bool {
        self.world.is_done()
    }

    fn success(&self) -> bool {
        self.world.kitchen().all_delivered()
    }

    fn has_chat(&self) -> bool {
        self.assistant.is_some()
    }

    fn goal(&self) -> String {
        let dishes: Vec<&str> = self.world.level().recipes().iter().map(|r| r.name()).collect();
        format!("Deliver {}.", dishes.join(" and "))
    }

    fn view(&self) -> serde_json::Value {
        let kitchen = self.world.kitchen();
        let holding = kitchen.agents()[HUMAN].holding.map(|o| o.names().join(" and "));
        json!({
            "rows": self.rows(),
            "legend": self.legend(),
            "holding": holding,
            "recipe": self.world.level().recipes().iter().map(|r| r.name().to_string()).collect::<Vec<_>>(),
            "delivered": kitchen.delivered().len(),
            "actions": Action::ALL.iter().map(|a| a.name()).collect::<Vec<_>>(),
            "last_error": null,
        })
    }

    fn understand(&self, text: &str) -> Result<Vec<String>, NotUnderstood> {
        phrase::understand(text, self.world.plan()).map(|ms| self.world.symbolic(&ms))
    }

    fn step(&mut self, action: &str, heard: &[String]) -> Result<LiveStep, LiveError> {
        if self.world.is_done() {
            return Err(LiveError::Over { t: self.t() });
        }
        let h = Action::from_str(action).map_err(|_| LiveError::UnknownAction {
            action: action.chars().take(40).collect(),
            expected: "up, down, left, right or stay".into(),
        })?;
        let heard: Vec<KitchenMessage> =
            self.world.parse_messages(heard).map_err(|e| LiveError::Message(e.to_string()))?;
        let t = self.t();
        // Every move is legal in the kitchen (into a wall or an agent it stays put).
        let step = team_step(&mut self.world, HumanSeat::Person(h), self.assistant.as_mut(), &heard, None)
            .map_err(|e| LiveError::Message(e.to_string()))?;
        let (actions, says) = (step.actions, step.assistant_says);
        self.utterances += says.len() as u32;
        let assistant_says = says
            .iter()
            .zip(self.world.symbolic(&says))
            .map(|(m, symbolic)| Said { symbolic, text: phrase::say(*m, self.world.plan()) })
            .collect();
        Ok(LiveStep {
            t,
            human_action: h.name().to_string(),
            assistant_action: actions.get(1).map_or_else(String::new, |a| a.name().to_string()),
            human_error: None,
            assistant_error: None,
            assistant_says,
        })
    }

    fn record(&self) -> EpisodeRecord {
        super::runner::record(&self.world, self.method, self.run, self.seed, self.utterances)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::overcooked::builtin::builtin_levels;

    #[test]
    fn the_person_sees_its_room_and_gets_answers() {
        let level = builtin_levels().expect("built-in").remove(0);
        let config = KitchenConfig::default();
        let mut live = KitchenLive::new(&level, OvercookedMethod::Goma, 0, 3, &config).expect("a trial");
        let rows = live.view()["rows"].as_array().expect("rows").clone();
        assert!(rows.iter().any(|r| r.as_str().is_some_and(|r| r.contains('?'))), "{rows:?}");
        assert!(rows.iter().any(|r| r.as_str().is_some_and(|r| r.contains('0'))), "{rows:?}");
        let theirs = live.world.plan().items.iter().find(|it| it.processor != HUMAN).map(|it| it.name.clone());
        let Some(theirs) = theirs else { return };
        let ask = live.understand(&format!("How far is your {theirs}?")).expect("understood");
        let step = live.step("stay", &ask).expect("a step");
        assert!(
            step.assistant_says.iter().any(|s| s.symbolic.starts_with(&format!("share_info {theirs}_"))),
            "{step:?}"
        );
        assert!(matches!(live.step("jump", &[]), Err(LiveError::UnknownAction { .. })));
        assert_eq!(live.t(), 1);
    }
}
