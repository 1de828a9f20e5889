//! Overcooked's template translator on sentences written as new participants would write them
//! (none of them the study page's own examples): asking how far the assistant is, saying how far
//! one's own food is, social lines. At least 90% must be understood as the right symbolic message
//! — the right item and, for an answer, the right stage; social lines are accepted, not refused.

use goma_envs::overcooked::agents::KitchenMessage;
use goma_envs::overcooked::builtin::builtin_level;
use goma_envs::overcooked::env::KitchenWorld;
use goma_envs::overcooked::phrase::understand;
use goma_envs::overcooked::work::{Stage, WorkSplit, HUMAN};

/// What a sentence should be understood as.
#[derive(Debug, Clone, Copy)]
enum Meant {
    /// `ask_info` of the item of this ingredient.
    Ask(&'static str),
    /// `ask_info` of items the assistant prepares (a question about a dish or about its work).
    AskTheirs,
    /// `share_info` of the item of this ingredient at that stage.
    Share(&'static str, Stage),
    /// Chat with nothing to act on.
    Social,
}

use Meant::{Ask, AskTheirs, Share, Social};
use Stage::{Assembled, Cooking, Fresh, Held, Ready};

/// (built-in level, the sentence, what it means).
const PHRASINGS: &[(&str, &str, Meant)] = &[
    ("burger", "my fries are in the pan", Share("potato", Cooking)),
    ("burger", "how far are you with the burger?", AskTheirs),
    ("burger", "is your patty cooked yet?", Ask("patty")),
    ("burger", "the tomato is chopped", Share("tomato", Ready)),
    ("burger", "lettuce done!", Share("lettuce", Ready)),
    ("burger", "I'm cutting the lettuce now", Share("lettuce", Cooking)),
    ("burger", "got the potato in my hand", Share("potato", Held)),
    ("burger", "haven't touched the tomato yet", Share("tomato", Fresh)),
    ("burger", "where's the patty at?", Ask("patty")),
    ("burger", "status on the fries?", Ask("potato")),
    ("burger", "tomatoes are plated", Share("tomato", Assembled)),
    ("burger", "potato's frying", Share("potato", Cooking)),
    ("burger", "my burger patty is on the stove", Share("patty", Cooking)),
    ("burger", "how are the potatoes coming along", Ask("potato")),
    ("burger", "lettuce is ready to go", Share("lettuce", Ready)),
    ("burger", "thanks!", Social),
    ("burger", "ok cool", Social),
    ("pasta", "spaghetti's boiling", Share("spaghetti", Cooking)),
    ("pasta", "how's the pasta going?", Ask("spaghetti")),
    ("pasta", "the mushrooms are done", Share("mushroom", Ready)),
    ("pasta", "basil chopped and on the plate", Share("basil", Assembled)),
    ("pasta", "have you started the cream sauce?", Ask("cream")),
    ("pasta", "I'm holding the basil", Share("basil", Held)),
    ("ramen", "noodles are cooking", Share("noodle", Cooking)),
    ("ramen", "is the egg ready?", Ask("egg")),
    ("ramen", "how long until the noodles are done?", Ask("noodle")),
    ("ramen", "scallions chopped", Share("scallion", Ready)),
    ("ramen", "got the green onions", Share("scallion", Held)),
    ("ramen", "where are you at with the mushrooms", Ask("mushroom")),
    ("steak_fries", "steak's on the grill", Share("beef", Cooking)),
    ("steak_fries", "how is the steak coming?", Ask("beef")),
    ("steak_fries", "parsley is cut", Share("parsley", Ready)),
    ("steak_fries", "my fries are ready", Share("potato", Ready)),
    ("steak_fries", "hey there", Social),
    ("steak_fries", "nice one, thank you", Social),
    ("steak_fries", "fries are still raw", Share("potato", Fresh)),
    ("steak_fries", "how far along is the steak", Ask("beef")),
    ("burger", "tomatoe is chopped", Share("tomato", Ready)),
    ("pasta", "spagetti is done", Share("spaghetti", Ready)),
];

fn ingredient(plan: &WorkSplit, item: usize) -> &'static str {
    plan.items[item].ingredient.name()
}

/// Whether `got` is what `meant` says.
fn is_meant(plan: &WorkSplit, got: &[KitchenMessage], meant: Meant) -> bool {
    match meant {
        Social => got.is_empty(),
        Ask(name) => {
            !got.is_empty()
                && got.iter().all(|m| matches!(*m, KitchenMessage::Ask { item } if ingredient(plan, item) == name))
        }
        AskTheirs => {
            !got.is_empty()
                && got.iter().all(|m| matches!(*m, KitchenMessage::Ask { item } if plan.items[item].processor != HUMAN))
        }
        Share(name, stage) => {
            !got.is_empty()
                && got.iter().all(
                    |m| matches!(*m, KitchenMessage::Share { item, stage: s } if ingredient(plan, item) == name && s == stage),
                )
        }
    }
}

#[test]
fn at_least_nine_in_ten_kitchen_phrasings_are_understood_rightly_and_social_lines_are_accepted() {
    assert!(PHRASINGS.len() >= 20, "at least 20 phrasings");
    let mut wrong = Vec::new();
    for &(level, text, meant) in PHRASINGS {
        let world = KitchenWorld::new(&builtin_level(level).expect("a built-in level"), 2).expect("a kitchen");
        let got = understand(text, world.plan());
        if matches!(meant, Social) {
            assert_eq!(got, Ok(Vec::new()), "a social line is accepted with nothing to act on: {text:?}");
        }
        match got {
            Ok(m) if is_meant(world.plan(), &m, meant) => {}
            other => wrong.push(format!("{text:?} ({level}): expected {meant:?}, got {other:?}")),
        }
    }
    let right = PHRASINGS.len() - wrong.len();
    eprintln!("kitchen chat: {right} of {} phrasings understood rightly", PHRASINGS.len());
    for w in &wrong {
        eprintln!("  not right: {w}");
    }
    assert!(
        right * 10 >= PHRASINGS.len() * 9,
        "{right} of {} understood rightly:\n{}",
        PHRASINGS.len(),
        wrong.join("\n")
    );
}
