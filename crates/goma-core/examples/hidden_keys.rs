//! # Hidden keys: embedding GOMA in a domain of your own
//!
//! A 7×5 grid holds five chests and a door. Three keys are hidden in the chests; the human must
//! fetch one of them (its goal) and carry it to the door. The robot knows where every key is; the
//! human knows where keys 2 and 3 are but not key 1, which is the one it needs:
//!
//! ```text
//!   1 . 2 . 3 . 4      1–5: chests (key 2 in chest 2, key 3 in chest 4)
//!   . . . . . . .
//!   . . H . . . D      H: the human, D: the door
//!   . . . . . . .
//!   . . 5 . . . .      key 1 is in chest 5, the lone one the human would search last
//! ```
//!
//! GOMA only needs three things from a domain ([`GomaDomain`]): costs-to-go of the next actions
//! on a determinised state (here from [`goma_core::astar`]), which sub-states can matter for which
//! goal, and how the human observes. Everything else — goal inference, particles of the human's
//! belief, scoring every utterance by the KL divergence it causes between plans — is goma's.
//!
//! Sub-states (factors of a [`Belief`]): factor `n` is the chest key `n` is in. Goals: goal `g` is
//! "bring key `g` to the door". Agent positions are not factors: both agents see them, so there is
//! nothing to communicate about them, and the domain value carries them instead.
//!
//! The robot speaks only when GOMA says the utterance changes the human's expected plan by more
//! than its cost; here it shares `key_1_in_chest_5` at once, and stays quiet afterwards because
//! the human's belief then agrees with its own.
//!
//! Run with `cargo run -p goma-core --example hidden_keys`.

use goma_core::{
    astar, derive_seed, seeded_rng, Agent, Belief, BoltzmannActions, Categorical, GoalId, GoalPosterior, GomaConfig,
    GomaDomain, Mind, Rng, Utterance, Vocabulary,
};

/// A grid cell `(x, y)`, `y` growing downward.
type Cell = (i32, i32);

/// Grid width: x in `0..WIDTH`.
const WIDTH: i32 = 7;
/// Grid height: y in `0..HEIGHT`.
const HEIGHT: i32 = 5;
/// Where the human starts.
const START: Cell = (2, 2);
/// Where every key must be brought.
const DOOR: Cell = (6, 2);
/// The chest cells; a key's sub-state is an index into this list.
const CHESTS: [Cell; 5] = [(0, 0), (2, 0), (4, 0), (6, 0), (2, 4)];
/// Number of keys, hence of factors and of goals.
const KEYS: usize = 3;
/// The true world: key 1 in chest 5, key 2 in chest 2, key 3 in chest 4 (0-based indices).
const TRUTH: [usize; KEYS] = [4, 1, 3];
/// The human's real goal: key 1 (factor 0), the one whose chest it does not know.
const HUMAN_GOAL: GoalId = 0;
/// Base seed of the run; every step derives its own sub-seed from it.
const SEED: u64 = 8;
/// Safety bound on the simulated episode.
const MAX_STEPS: u64 = 40;

/// A next action of an agent. `Open` takes the keys out of the chest the agent stands on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Action {
    /// y − 1.
    Up,
    /// y + 1.
    Down,
    /// x − 1.
    Left,
    /// x + 1.
    Right,
    /// Do nothing (always legal, so a policy is never empty).
    Stay,
    /// Open the chest under the agent.
    Open,
}

impl Action {
    /// Every action, in the order used to break ties between equally good ones.
    const ALL: [Action; 6] = [Action::Up, Action::Down, Action::Left, Action::Right, Action::Stay, Action::Open];

    /// The cell this action leads to from `cell`, or `None` off the grid (`Stay`, `Open` stay put).
    fn moved(self, (x, y): Cell) -> Option<Cell> {
        let next = match self {
            Action::Up => (x, y - 1),
            Action::Down => (x, y + 1),
            Action::Left => (x - 1, y),
            Action::Right => (x + 1, y),
            Action::Stay | Action::Open => (x, y),
        };
        ((0..WIDTH).contains(&next.0) && (0..HEIGHT).contains(&next.1)).then_some(next)
    }

    /// The planner's transition: where the human goes from `(cell, has_key)` when its goal key is
    /// in the chest at `target`; `None` when illegal (off the grid, or opening where there is no
    /// chest). Opening the wrong chest is legal but useless, exactly as in the real world.
    fn apply(self, (cell, has_key): (Cell, bool), target: Cell) -> Option<(Cell, bool)> {
        match self {
            Action::Open => CHESTS.contains(&cell).then_some((cell, has_key || cell == target)),
            _ => self.moved(cell).map(|next| (next, has_key)),
        }
    }
}

/// Grid distance between two cells (an admissible heuristic: every move costs 1).
fn manhattan(a: Cell, b: Cell) -> f64 {
    f64::from(a.0.abs_diff(b.0) + a.1.abs_diff(b.1))
}

/// Cost of the cheapest plan from `start` that picks up the key in the chest at `target` and ends
/// at the door with it: one A* call on the determinised world.
fn cost_to_go(start: (Cell, bool), target: Cell) -> f64 {
    let successors = |&node: &(Cell, bool)| {
        // Stay is a self-loop and never shortens a path; A* discards it anyway.
        Action::ALL.into_iter().filter_map(move |a| a.apply(node, target)).map(|next| (next, 1.0))
    };
    let heuristic = |&(cell, has_key): &(Cell, bool)| {
        if has_key {
            manhattan(cell, DOOR)
        } else {
            manhattan(cell, target) + 1.0 + manhattan(target, DOOR)
        }
    };
    astar(&start, successors, heuristic, |&(cell, has_key)| has_key && cell == DOOR)
        .map_or(f64::INFINITY, |(_, cost)| cost)
}

/// The domain as GOMA sees it at one step: the observable part of the world (the human's cell and
/// the keys it carries). Beliefs about the hidden part (the chests) are passed in by goma.
struct HiddenKeys {
    /// The human's cell.
    human: Cell,
    /// `carrying[n]`: the human holds key `n`.
    carrying: [bool; KEYS],
}

impl HiddenKeys {
    /// Carry out the human's `action` in the true world `truth`.
    fn act(&mut self, action: Action, truth: &[usize]) {
        if let Some(cell) = action.moved(self.human) {
            self.human = cell;
        }
        if action == Action::Open {
            for (n, &chest) in truth.iter().enumerate() {
                self.carrying[n] |= CHESTS[chest] == self.human;
            }
        }
    }

    /// Whether the episode is over: the human is at the door with the key of `goal`.
    fn done(&self, goal: GoalId) -> bool {
        self.human == DOOR && self.carrying[goal]
    }
}

impl GomaDomain for HiddenKeys {
    type Action = Action;

    /// The human's next moves, each valued `1 + cost-to-go after it` on the determinised `sample`:
    /// it walks to the sampled chest of its goal key, opens it, then walks to the door. The robot
    /// here only talks, so its single action is `Stay` (its policy never changes, and no request
    /// can be worth making — it knows everything anyway).
    fn action_values(&self, agent: Agent, _belief: &Belief, sample: &[usize], goal: GoalId) -> Vec<(Action, f64)> {
        if agent == Agent::Robot {
            return vec![(Action::Stay, 1.0)];
        }
        let target = CHESTS[sample[goal]];
        let here = (self.human, self.carrying[goal]);
        Action::ALL
            .into_iter()
            .filter_map(|a| a.apply(here, target).map(|next| (a, 1.0 + cost_to_go(next, target))))
            .collect()
    }

    /// Only the goal key's chest can change the human's plan, and only until the key is in hand.
    /// Saying `false` lets GOMA skip planning (and scoring) the other shares.
    fn relevant(&self, agent: Agent, factor: usize, goal: GoalId) -> bool {
        agent == Agent::Human && factor == goal && !self.carrying[goal]
    }

    /// The human sees into the chests on or next to its cell: for each such chest and each key it
    /// learns whether the key is there. A particle whose certainty is contradicted (it cannot be,
    /// when particles start consistent with the truth, but a user's might) restarts from "anywhere
    /// but here" rather than keeping an impossible belief.
    fn observe_human(&self, particle: &mut Belief, state: &[usize], _rng: &mut Rng) {
        for (c, &chest) in CHESTS.iter().enumerate() {
            if manhattan(chest, self.human) > 1.0 {
                continue;
            }
            for (n, &actual) in state.iter().enumerate() {
                let factor = particle.factor_mut(n);
                if actual == c {
                    factor.observe(c);
                } else if !factor.rule_out(c) {
                    *factor = Categorical::uniform(CHESTS.len());
                    factor.rule_out(c);
                }
            }
        }
    }
}

/// The domain's message names: `key_1` for a factor, `key_1_in_chest_5` for one of its values
/// (1-based, as a person would say them; goma's indices are 0-based). A separate value from
/// [`HiddenKeys`] because naming does not depend on where anyone stands.
struct Names;

impl Vocabulary for Names {
    fn factor_name(&self, factor: usize) -> String {
        format!("key_{}", factor + 1)
    }

    fn value_name(&self, factor: usize, value: usize) -> String {
        format!("key_{}_in_chest_{}", factor + 1, value + 1)
    }

    fn parse_factor(&self, name: &str) -> Option<usize> {
        let n: usize = name.strip_prefix("key_")?.parse().ok()?;
        (1..=KEYS).contains(&n).then(|| n - 1)
    }

    fn parse_value(&self, name: &str) -> Option<(usize, usize)> {
        let (key, chest) = name.strip_prefix("key_")?.split_once("_in_chest_")?;
        let (n, c): (usize, usize) = (key.parse().ok()?, chest.parse().ok()?);
        ((1..=KEYS).contains(&n) && (1..=CHESTS.len()).contains(&c)).then(|| (n - 1, c - 1))
    }

    fn domain_size(&self, _factor: usize) -> usize {
        CHESTS.len()
    }
}

/// The human's own move: the cheapest action on its best guess of the world (the most probable
/// chest of each key), first in [`Action::ALL`] on ties. It re-plans every step as it learns.
fn human_move(world: &HiddenKeys, belief: &Belief) -> Action {
    let guess: Vec<usize> = belief.factors().iter().map(Categorical::argmax).collect();
    let values = world.action_values(Agent::Human, belief, &guess, HUMAN_GOAL);
    values.iter().min_by(|a, b| a.1.total_cmp(&b.1)).map_or(Action::Stay, |(a, _)| *a)
}

/// Play one episode. With `talk`, the robot says what GOMA decides and every step is printed;
/// without, it stays silent (the baseline). Returns the steps taken and the first utterance.
fn episode(talk: bool) -> (u64, Utterance) {
    let chests = CHESTS.len();
    let mut world = HiddenKeys { human: START, carrying: [false; KEYS] };
    // The robot is certain of every key; its determinised state is the truth itself.
    let robot_belief = Belief::new(TRUTH.iter().map(|&c| Categorical::delta(chests, c)).collect());
    let robot_sample = TRUTH.to_vec();
    // The human shares the robot's knowledge except for the goal key, about which it knows nothing.
    let mut human_belief = robot_belief.clone();
    human_belief.set_factor(HUMAN_GOAL, Categorical::uniform(chests));
    // The robot's mind: a goal prior (the human mentioned key 1 earlier, so it leads, but the
    // robot leaves room for doubt) and L = 8 particles of the human's belief, all equal to what
    // the robot knows the human knows. β = 3 per step: on a grid one wrong move costs only two
    // steps, so with the default β = 1 next-action policies are too flat for any share to beat
    // C = 0.5; a human who walks nearly optimally is the better model here.
    let config = GomaConfig { particles: 8, beta: 3.0, ..GomaConfig::default() };
    config.validate().expect("the example's settings are valid");
    let prior = GoalPosterior::from_weights(&[0.9, 0.05, 0.05]).expect("positive weights");
    let mut mind = Mind::new(prior, vec![human_belief.clone(); config.particles], config, SEED);
    if talk {
        let names = |k: Vec<usize>| k.into_iter().map(|n| Names.factor_name(n)).collect::<Vec<_>>().join(", ");
        let h_max = mind.config().h_max;
        println!(
            "robot knows {}; human knows {}",
            names(robot_belief.knowledge(h_max)),
            names(human_belief.knowledge(h_max))
        );
    }

    let mut first = None;
    let mut step = 0;
    while !world.done(HUMAN_GOAL) && step < MAX_STEPS {
        let seed = derive_seed(SEED, &[step]);
        let decision = mind.decide(&world, &robot_belief, &robot_sample, seed);
        let said = if talk { decision.utterance.clone() } else { Utterance::None };
        if talk && step == 0 {
            println!("step 0 candidates (reward = KL - C, C = {}):", mind.config().comm_cost);
            for s in &decision.scores {
                println!("  {:<28} {:+.3}", s.utterance.symbolic(&Names), s.reward);
            }
            println!("  ({} planner calls)", decision.planner_calls);
        }
        first.get_or_insert_with(|| decision.utterance.clone());
        // The human hears the share and takes it in as its own belief of that chest.
        if let Utterance::Share { factor, value } = &said {
            human_belief.set_factor(*factor, value.clone());
        }
        let action = human_move(&world, &human_belief);

        // Goal inference, before the world moves on: how likely is this action under each goal,
        // given the particles (with what was just said) and a determinisation of each?
        let heard: Vec<Belief> = mind
            .particles()
            .iter()
            .map(|p| match &said {
                Utterance::Share { factor, value } => {
                    let mut p = p.clone();
                    p.set_factor(*factor, value.clone());
                    p
                }
                _ => p.clone(),
            })
            .collect();
        let mut rng = seeded_rng(derive_seed(seed, &[2]));
        let samples: Vec<(&Belief, Vec<usize>)> = heard.iter().map(|p| (p, p.sample(&mut rng))).collect();
        let config = mind.config().clone();
        mind.update_goals(&BoltzmannActions::new(&world, samples, &config), &action);

        world.act(action, &TRUTH);
        world.observe_human(&mut human_belief, &TRUTH, &mut rng);
        mind.propagate(&world, &robot_belief, &said, seed);
        if talk {
            println!(
                "step {step:>2}: robot says {:<28} human {:<5} -> {:?}  carrying {:?}  P(goal = key_1) = {:.2}",
                format!("`{}`", said.symbolic(&Names)),
                format!("{action:?}"),
                world.human,
                world.carrying,
                mind.goals().prob(HUMAN_GOAL)
            );
        }
        step += 1;
    }
    assert!(world.done(HUMAN_GOAL), "the human must reach the door with its key within {MAX_STEPS} steps");
    (step, first.unwrap_or(Utterance::None))
}

fn main() {
    let (steps, first) = episode(true);
    let text = first.symbolic(&Names);
    println!("first utterance chosen by GOMA: {text}");

    // Symbolic form round-trips: a shared delta parses back to the same utterance.
    assert_eq!(Utterance::parse(&text, &Names).as_ref(), Ok(&first));
    for line in ["none", "ask_info key_2", "share_info key_3_in_chest_4"] {
        let parsed = Utterance::parse(line, &Names).expect("a well-formed utterance");
        assert_eq!(parsed.symbolic(&Names), line);
    }
    assert!(Utterance::parse("share_info key_9_in_chest_1", &Names).is_err(), "key 9 does not exist");

    let (silent_steps, _) = episode(false);
    println!("human reached the door with key_1 in {steps} steps (silent robot: {silent_steps})");

    // GOMA must share exactly the one location the human lacks, and that must help.
    assert!(
        matches!(&first, Utterance::Share { factor, value } if *factor == HUMAN_GOAL && value.argmax() == TRUTH[HUMAN_GOAL]),
        "expected the first utterance to share key_1's chest, got {text}"
    );
    assert!(steps < silent_steps, "sharing must shorten the episode ({steps} vs {silent_steps})");
}
