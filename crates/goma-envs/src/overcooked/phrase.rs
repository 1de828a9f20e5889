//! Overcooked's messages as English, both ways, for a person in the human's seat: the same
//! sentences as Python's `goma.llm.TemplateTranslator` (`share_info potato_cooking` ⇄ "My potato
//! is cooking.", `ask_info tomato` ⇄ "How far is your tomato?"), and free text understood by
//! words: an item named as people name it (`fries` for the potato, `steak` for the beef, `green
//! onion` for the scallion; plurals, one slip of the keyboard; `tomato2` or `second tomato` for a
//! second dish's), or a dish (`the burger`: its items). In this order:
//! - a symbolic message as is;
//! - a social line (`thanks`, `ok cool`): understood, nothing to act on;
//! - a question (`?`, `how far`, `where`, `status`, `is your …`): `ask_info` of each item named,
//!   else of the assistant's items;
//! - a stage (`fresh`, `raw`, `holding`, `in the pan`, `chopping`, `done`, `chopped`, `plated`, …,
//!   the latest stage a text names, `almost done` still cooking): `share_info` of each item
//!   named, else of the person's only item.

use super::agents::KitchenMessage;
use super::work::{Stage, WorkSplit, HUMAN};
use crate::study::live::{NotUnderstood, MAX_TEXT};
use crate::study::phrase::{self as words, Text};

/// What each stage is called in a sentence.
fn stage_words(stage: Stage) -> &'static str {
    match stage {
        Stage::Fresh => "is still fresh (not started)",
        Stage::Held => "is in hand, about to go on",
        Stage::Cooking => "is cooking",
        Stage::Ready => "is ready",
        Stage::Assembled => "is on the plate",
    }
}

/// The words a person may use for each stage, in the order they are looked for: the latest
/// stage first, and "almost done" (still cooking) before "done".
const STAGE_KEYWORDS: [(Stage, &[&str]); 6] = [
    (
        Stage::Assembled,
        &[
            "plate",
            "plated",
            "assembled",
            "delivered",
            "passed",
            "served",
            "sent over",
            "on the pass",
            "dished up",
            "handed over",
            "in the window",
            "plating",
        ],
    ),
    (
        Stage::Cooking,
        &[
            "almost done",
            "almost ready",
            "nearly done",
            "nearly ready",
            "not done",
            "not ready",
            "still cooking",
            "in progress",
            "not finished",
            "halfway",
        ],
    ),
    (
        Stage::Ready,
        &[
            "ready", "done", "chopped", "cooked", "cut", "finished", "prepared", "sliced", "diced", "all set",
            "grilled", "fried", "boiled", "complete",
        ],
    ),
    (
        Stage::Cooking,
        &[
            "cooking",
            "chopping",
            "cutting",
            "slicing",
            "dicing",
            "stove",
            "pot",
            "pan",
            "boiling",
            "frying",
            "grilling",
            "grill",
            "oven",
            "simmering",
            "board",
            "baking",
            "on the go",
            "in the works",
            "on the fire",
        ],
    ),
    (
        Stage::Held,
        &[
            "held",
            "holding",
            "hand",
            "hands",
            "carrying",
            "picked",
            "got the",
            "have the",
            "grabbed",
            "i have",
            "ive got",
            "took",
            "taking",
            "bringing",
            "got my",
            "got it in",
        ],
    ),
    (
        Stage::Fresh,
        &[
            "fresh",
            "raw",
            "untouched",
            "not started",
            "havent started",
            "not touched",
            "havent touched",
            "not yet",
            "uncut",
            "uncooked",
            "didnt start",
            "not begun",
            "still on the counter",
            "waiting",
        ],
    ),
];

/// Asking how far the other is.
const KITCHEN_QUESTION: &[&str] = &[
    "how", "hows", "where", "wheres", "status", "far", "what", "whats", "progress", "update", "eta", "when", "is your",
    "are your", "have you", "did you", "are you", "is the", "are the",
];

/// What people call each ingredient (its own name too).
fn names_of(ingredient: &str) -> &'static [&'static str] {
    match ingredient {
        "tomato" => &["tomato", "cherry tomato", "tomatoe"],
        "lettuce" => &["lettuce", "salad", "greens", "lettuce leaves", "leaves"],
        "onion" => &["onion", "red onion"],
        "basil" => &["basil", "herbs", "basil leaves"],
        "scallion" => &["scallion", "green onion", "spring onion", "chives"],
        "parsley" => &["parsley", "herbs", "garnish"],
        "patty" => &["patty", "patties", "burger patty", "meat", "beef patty", "burger meat"],
        "potato" => &["potato", "fries", "chips", "french fries", "potatoes", "spuds"],
        "spaghetti" => &["spaghetti", "pasta", "noodles"],
        "mushroom" => &["mushroom", "shrooms", "mushies"],
        "cream" => &["cream", "cream sauce", "sauce"],
        "noodle" => &["noodle", "noodles", "ramen", "ramen noodles"],
        "egg" => &["egg", "eggs", "boiled egg"],
        "beef" => &["beef", "steak", "meat"],
        _ => &[],
    }
}

/// Dishes by name: `burger` is the Burger's items.
const DISHES: &[(&str, &str)] = &[("burger", "Burger"), ("hamburger", "Burger"), ("steak and fries", "SteakFries")];

/// `message` as the sentence a person reads.
pub fn say(message: KitchenMessage, plan: &WorkSplit) -> String {
    let name = |item: usize| plan.items.get(item).map_or("item", |it| it.name.as_str());
    match message {
        KitchenMessage::Share { item, stage } => format!("My {} {}.", name(item), stage_words(stage)),
        KitchenMessage::Ask { item } => format!("How far is your {}?", name(item)),
    }
}

/// The symbolic messages a person's `text` says (none for a social line); `Err` with the
/// sentence to show when nothing in it is understood.
pub fn understand(text: &str, plan: &WorkSplit) -> Result<Vec<KitchenMessage>, NotUnderstood> {
    if text.len() > MAX_TEXT {
        return Err(NotUnderstood(format!("a message is at most {MAX_TEXT} bytes")));
    }
    if let Ok(m) = KitchenMessage::parse(text.trim(), plan) {
        return Ok(vec![m]);
    }
    let words = Text::of(text);
    if words::is_social(&words) {
        return Ok(Vec::new());
    }
    let question = words.asks || words.has_any(KITCHEN_QUESTION) && !words.has_any(&["i", "im", "my", "ive"]);
    let named = items_named(&words, plan, question);
    let out: Vec<KitchenMessage> = if question {
        let items = if named.is_empty() { theirs(plan) } else { named };
        items.into_iter().map(|item| KitchenMessage::Ask { item }).collect()
    } else {
        let items = if named.is_empty() { only_mine(plan) } else { named };
        let stage = STAGE_KEYWORDS.iter().find(|(_, w)| w.iter().any(|k| words.find(k).is_some())).map(|(s, _)| *s);
        stage.map_or_else(Vec::new, |stage| {
            items.into_iter().map(|item| KitchenMessage::Share { item, stage }).collect()
        })
    };
    if out.is_empty() {
        return Err(not_understood(text, plan));
    }
    Ok(out)
}

/// The items a text names: by their message name (`tomato2`) or an everyday name of their
/// ingredient (all dishes' unless an ordinal says which: `second tomato`); else by their dish
/// (`the burger`), those of the asker's side (`question`: the assistant's) when it has any.
fn items_named(words: &Text, plan: &WorkSplit, question: bool) -> Vec<usize> {
    let by_name: Vec<usize> = (0..plan.items.len()).filter(|&j| names_item(words, plan, j)).collect();
    if !by_name.is_empty() {
        return by_name;
    }
    let of_dish = |j: &usize| {
        DISHES.iter().any(|(name, recipe)| words.find(name).is_some() && dish_is(plan, plan.items[*j].dish, recipe))
    };
    let by_dish: Vec<usize> = (0..plan.items.len()).filter(of_dish).collect();
    let side: Vec<usize> =
        by_dish.iter().copied().filter(|&j| (plan.items[j].processor == HUMAN) != question).collect();
    if side.is_empty() {
        by_dish
    } else {
        side
    }
}

/// Whether the text names item `j` by its own name or its ingredient's.
fn names_item(words: &Text, plan: &WorkSplit, j: usize) -> bool {
    let it = &plan.items[j];
    let said = |name: &str| -> Option<usize> {
        let parts: Vec<&str> = name.split(' ').collect();
        (0..words.tokens.len()).find(|&i| {
            i + parts.len() <= words.tokens.len()
                && parts.iter().enumerate().all(|(k, p)| words::is_word(&words.tokens[i + k], p))
        })
    };
    let at = names_of(it.ingredient.name()).iter().filter_map(|n| said(n)).min();
    let ordinal = at.and_then(|i| i.checked_sub(1)).and_then(|i| words::ordinal(&words.tokens[i]));
    words.tokens.contains(&it.name) || at.is_some() && ordinal.is_none_or(|o| o == it.dish + 1)
}

/// Whether dish `dish` of the level is the recipe called `recipe`.
fn dish_is(plan: &WorkSplit, dish: usize, recipe: &str) -> bool {
    let ingredients: Vec<&str> =
        plan.items.iter().filter(|it| it.dish == dish).map(|it| it.ingredient.name()).collect();
    super::recipe::Recipe::from_name(recipe)
        .is_some_and(|r| r.ingredients().iter().all(|i| ingredients.contains(&i.name())))
}

/// The items the assistant prepares (every item when it prepares none).
fn theirs(plan: &WorkSplit) -> Vec<usize> {
    let of: Vec<usize> = (0..plan.items.len()).filter(|&j| plan.items[j].processor != HUMAN).collect();
    if of.is_empty() {
        (0..plan.items.len()).collect()
    } else {
        of
    }
}

/// The person's item, when they prepare exactly one.
fn only_mine(plan: &WorkSplit) -> Vec<usize> {
    let mine: Vec<usize> = (0..plan.items.len()).filter(|&j| plan.items[j].processor == HUMAN).collect();
    if mine.len() == 1 {
        mine
    } else {
        Vec::new()
    }
}

fn not_understood(text: &str, plan: &WorkSplit) -> NotUnderstood {
    let names: Vec<&str> = plan.items.iter().map(|it| it.name.as_str()).collect();
    let first = names.first().unwrap_or(&"tomato");
    NotUnderstood(format!(
        "I did not understand \"{}\". Name an item ({}) and ask how far it is (\"How far is your {first}?\") \
         or say how far yours is (\"My {first} is ready.\").",
        text.trim(),
        names.join(", "),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::overcooked::builtin::builtin_levels;
    use crate::overcooked::env::KitchenWorld;

    fn world() -> KitchenWorld {
        let level = builtin_levels().expect("built-in levels").remove(0);
        KitchenWorld::new(&level, 2).expect("a kitchen")
    }

    #[test]
    fn every_message_reads_back_from_its_sentence() {
        let w = world();
        for m in w.vocabulary() {
            let text = say(m, w.plan());
            assert_eq!(understand(&text, w.plan()).expect("understood"), vec![m], "{text}");
        }
    }

    #[test]
    fn free_text_and_nonsense() {
        let w = world();
        let name = w.plan().items[0].name.clone();
        assert_eq!(understand(&format!("where's the {name}"), w.plan()), Ok(vec![KitchenMessage::Ask { item: 0 }]));
        assert_eq!(
            understand(&format!("{name} chopped!"), w.plan()),
            Ok(vec![KitchenMessage::Share { item: 0, stage: Stage::Ready }])
        );
        assert_eq!(
            understand(&format!("haven't started the {name}"), w.plan()),
            Ok(vec![KitchenMessage::Share { item: 0, stage: Stage::Fresh }])
        );
        assert_eq!(understand("hello there", w.plan()), Ok(Vec::new()), "a social line");
        let err = understand("the weather is nice today", w.plan()).expect_err("no item");
        assert!(err.0.starts_with("I did not understand \"the weather is nice today\""), "{err}");
    }
}
