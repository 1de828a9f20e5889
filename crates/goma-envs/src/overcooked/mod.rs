//! The two-room, partially observable Overcooked kitchen of the GOMA paper: gym-cooking's
//! dynamics (Wu et al. 2021, "Too many cooks") extended with stoves, cooling, doors and
//! per-room observation.
//!
//! - [`Level`] reads level files ([format below](#the-level-format)); [`builtin_levels`] gives
//!   the paper's four recipes, each in its own two-room layout.
//! - [`Kitchen`] is the state and [`Kitchen::step`] the dynamics ([rules below](#dynamics));
//!   [`KitchenLayout`] is what stays fixed during an episode, [`Rooms`] the rooms that follow from it.
//! - [`Kitchen::observe`] gives an agent's [`RoomObservation`]: its own room only.
//! - The agents and the experiment: [`work`] (seats, work split, progress sub-states),
//!   [`planner`] (sub-tasks, moves, costs-to-go, timing of hot items), [`rollout`]
//!   (imagined kitchens and rollouts for that timing), [`agents`] (beliefs, the simulated
//!   human, messages), [`goma`] (the GOMA domain), [`speaker`] (what each method says),
//!   [`env`](mod@env) (the step API: world, human and assistant policies — the one episode loop),
//!   [`runner`] (methods, batch episodes over the step API) and [`joint`] (both seats searched
//!   together: the `joint-optimal` reference's plan, and [`joint::together`], how agents that
//!   share a room plan as a team; [`traffic`] keeps the way clear for the planner of agents
//!   alone in their rooms).
//!
//! ```
//! use goma_envs::overcooked::{Action, Kitchen, Level};
//!
//! let level = Level::parse("-t-\n/ *\n-p-\n\nSimpleTomato\n\n1 1\n", "tiny").unwrap();
//! let mut k = Kitchen::new(&level, 1).unwrap();
//! // pick the tomato up, chop it on the board, take the plate onto it, deliver
//! for a in [Action::Up, Action::Left, Action::Down, Action::Right] {
//!     k.step(&[a]);
//! }
//! assert!(k.is_done() && k.all_delivered());
//! assert_eq!(k.step_count(), 4);
//! ```
//!
//! # The level format
//!
//! A level is a text file of sections separated by blank lines. The first three are
//! gym-cooking's, read unchanged; the optional ones after them are goma's.
//!
//! 1. **Grid**, one text row per `y` (top row `y = 0`), column = `x`. The width is the longest
//!    row; shorter rows are padded with floor. The grid ends at the first empty line (a line of
//!    spaces inside the grid is a row of floor).
//!
//!    | char | cell |
//!    |---|---|
//!    | space | floor |
//!    | `-` | counter (walls are counters too) |
//!    | `/` | cutting board |
//!    | `*` | delivery window |
//!    | `t` `l` `o` | a counter holding one fresh tomato / lettuce / onion |
//!    | `p` | a counter holding an empty plate |
//!    | `S` | stove (goma) |
//!    | `D` | door (goma): floor when one agent plays; a wall when two or more play, so each team agent stays in its own room |
//!    | other | a counter holding one fresh ingredient, declared in `[legend]` (goma) |
//!
//! 2. **Recipes**, one name a line; every one must be delivered, each on its own plate. gym-cooking's
//!    `SimpleTomato`, `SimpleLettuce`, `Salad` (tomato + lettuce), `OnionSalad` (tomato +
//!    lettuce + onion), all chopped; and the paper's `Burger`, `Pasta`, `Ramen`, `SteakFries`
//!    (`Steak&Fries` accepted), see [`Recipe::ingredients`]. Names are case-sensitive.
//!
//! 3. **Agent start positions**, `x y` a line; agent `i` starts at line `i`, and only the first
//!    `N` are used by `N` agents. Each must be a distinct floor cell on the grid.
//!
//! 4. **Optional sections**, each introduced by a header line `[name]`, each at most once:
//!    - `[legend]`: lines `<char> <ingredient>` (e.g. `k patty`) declaring a grid character for
//!      a counter holding that fresh ingredient. The character must be a single non-space
//!      character other than the built-in ones (`-/*tlopSD`) and `[`; ingredient names are those
//!      of [`Ingredient::name`], case-insensitive.
//!    - `[cook_time]`: one integer from 1 to [`MAX_STEPS`], the steps an item needs on a stove
//!      (default [`DEFAULT_COOK_TIME`] = 4).
//!
//!    Any other header, or a headerless section after the agent positions, is an error.
//!
//! Ingredients are chopped (tomato, lettuce, onion, basil, scallion, parsley) or cooked (patty,
//! potato, spaghetti, mushroom, cream, noodle, egg, beef), see [`Ingredient::process`].
//!
//! A level is rejected, with an error naming the file (or the name it was parsed under), the
//! 1-based line and column, and the problem, when: a grid character is unknown; a section is
//! missing, malformed or repeated; a recipe or ingredient name is unknown; a legend character
//! clashes with a built-in or earlier one; an agent start is off the grid, not on floor, repeated
//! or not two integers; or the recipes need something the level lacks: a delivery window, a
//! plate per recipe, a cutting board (for chopped ingredients), a stove (for cooked ones), or
//! enough of each ingredient (counted over all recipes). Whether the level is *solvable*
//! (reachability, the step limit) is not checked. Grids are at most [`level::MAX_SIDE`] cells a side.
//!
//! # Dynamics
//!
//! Each step every agent chooses an [`Action`]: one of the four moves, or stay.
//!
//! - A move onto walkable floor moves there. A move into any other cell interacts with it and
//!   the agent stays in place:
//!   - empty hands, an object on a counter, cutting board or stove: pick it up (not while it is
//!     cooking);
//!   - holding a lone fresh choppable ingredient, an empty cutting board: chop it in one step,
//!     the agent keeps holding it (now chopped);
//!   - holding anything else, an empty counter, cutting board or stove: put it down; a lone
//!     fresh cookable ingredient put on a stove starts cooking (anything else just stands there);
//!   - holding X, object Y on the cell, X and Y mergeable (every ingredient on both fully
//!     prepared, at most one plate between them, at most [`MAX_ITEMS`] ingredients): the merged
//!     object is now in the agent's hand and the cell is empty;
//!   - holding a finished dish of a pending recipe (on a plate, exactly the recipe's
//!     ingredients, each prepared), the delivery window: delivered, the hands are empty;
//!   - anything else (a closed door, a delivery with no matching dish, ...) does nothing.
//! - Collisions, as in gym-cooking: two agents that would end in the same cell, or swap cells,
//!   both stay; then interactions run in agent order (agent 0 first), each seeing the effects of
//!   the earlier ones. Interactions never collide.
//! - Cooking: an item put on a stove in step `p` cooks during the next `cook_time` steps and is
//!   cooked at the end of step `p + cook_time`; it is then *hot since* `L_i = p + cook_time`,
//!   and keeps that stamp wherever it goes (it cools on the stove too). A cooking item cannot be
//!   taken off the stove. There is no burning.
//! - Cooling: a dish delivered in step `L` has coldness `Σ (L − L_i)` over its cooked items
//!   ([`Dish::coldness`]; [`Kitchen::coldness`] sums the dishes). With the episode length `L`
//!   and `U` utterances, the paper's total cost is `L + U + coldness`.
//! - The episode ends when every recipe is delivered, or after [`MAX_STEPS`] = 100 steps.
//!
//! # Rooms and observation
//!
//! Rooms are flood-filled over walkable cells (doors are walls in team play); a non-walkable
//! cell belongs to every room whose floor touches one of its four sides, so a counter between
//! two rooms is a *pass-through* counter in both ([`Rooms`]). An agent observes only its own
//! room: those cells, the objects on them and the agents standing there (with what they hold).

pub mod agents;
pub mod builtin;
pub mod env;
pub mod error;
pub mod goma;
pub mod joint;
pub mod kitchen;
pub mod level;
pub mod live;
pub mod object;
pub mod observation;
pub mod phrase;
pub mod planner;
pub mod playout;
pub mod recipe;
pub mod render;
pub mod rollout;
pub mod rooms;
pub mod runner;
pub mod speaker;
pub mod traffic;
pub mod work;

pub use builtin::{builtin_level, builtin_levels, BUILTIN_LEVELS};
pub use kitchen::{
    Action, CollisionKind, Cook, Dish, Event, Kitchen, KitchenLayout, Location, ParseActionError, StepOutcome,
    MAX_AGENTS,
};
pub use level::{CellKind, Level, Pos, DEFAULT_COOK_TIME};
pub use object::{Item, ItemState, Object, MAX_ITEMS};
pub use observation::{
    object_code, one_hot_channels, RoomObservation, ONE_HOT_CHANNELS, VIEW_CHANNELS, VIEW_CODE_LIMIT,
};
pub use recipe::{Ingredient, Process, Recipe};
pub use rooms::Rooms;
pub use runner::{evaluate, run_episode, run_episode_timed, run_episode_watched, DecisionTimes, OvercookedMethod};

pub use error::{KitchenError, LevelError};

/// Steps after which an episode ends, delivered or not (gym-cooking's limit).
pub const MAX_STEPS: u16 = 100;
