//! The paper's four Overcooked recipes, each in its own two-room layout, embedded in the library
//! in the level format (files under `data/overcooked/`).
//!
//! In every layout agent 0 starts in one room and agent 1 in the other. Both rooms hold needed
//! work: one room cooks some of the ingredients on its own stove(s), the other cooks the rest on
//! its stove and also chops, plates and delivers; pass-through counters join them, and a door
//! lets a lone agent (the single-agent method) reach both rooms. Because cooked items cool from
//! the step they are done, the two rooms must time their cooking to each other.

use super::level::Level;
use crate::overcooked::error::LevelError;

/// The built-in levels' names, in the order [`builtin_levels`] returns them.
pub const BUILTIN_LEVELS: [&str; 4] = ["burger", "pasta", "ramen", "steak_fries"];

const TEXTS: [&str; 4] = [
    include_str!("../../data/overcooked/burger.txt"),
    include_str!("../../data/overcooked/pasta.txt"),
    include_str!("../../data/overcooked/ramen.txt"),
    include_str!("../../data/overcooked/steak_fries.txt"),
];

/// The text of every built-in level, as shipped (what their source hash covers).
pub fn builtin_texts() -> [&'static str; 4] {
    TEXTS
}

/// The level text of built-in level `name`, as shipped.
pub fn builtin_level_text(name: &str) -> Option<&'static str> {
    BUILTIN_LEVELS.iter().position(|&n| n == name).map(|i| TEXTS[i])
}

/// Built-in level `name` (one of [`BUILTIN_LEVELS`]).
pub fn builtin_level(name: &str) -> Result<Level, LevelError> {
    let text = builtin_level_text(name)
        .ok_or_else(|| LevelError::UnknownBuiltin { name: name.to_owned(), known: BUILTIN_LEVELS.join(", ") })?;
    Level::parse_with_origin(text, name, &format!("<builtin>/{name}.txt"))
}

/// The four built-in levels (Burger, Pasta, Ramen, Steak & Fries), in a fixed order.
pub fn builtin_levels() -> Result<Vec<Level>, LevelError> {
    BUILTIN_LEVELS.iter().map(|n| builtin_level(n)).collect()
}
