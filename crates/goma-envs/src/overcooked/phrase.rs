//! Overcooked's messages as English, both ways, for a person in the human's seat: the same
//! sentences as Python's `goma.llm.TemplateTranslator` (`share_info potato_cooking` ⇄ "My potato
//! is cooking.", `ask_info tomato` ⇄ "How far is your tomato?"), and free text understood by
//! keywords: an item's name (`tomato`, `tomato2`) with a question (`how far`, `where`, `status`,
//! `?`) asks about it; with a stage word (`fresh`, `raw`, `holding`, `cooking`, `chopping`,
//! `ready`, `done`, `chopped`, `plated`, …) it shares that stage.

use super::agents::KitchenMessage;
use super::work::{Stage, WorkSplit};
use crate::live::{NotUnderstood, MAX_TEXT};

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

/// The words a person may use for each stage, the latest stage first.
const STAGE_KEYWORDS: [(Stage, &[&str]); 5] = [
    (Stage::Assembled, &["plate", "plated", "assembled", "delivered", "passed", "served"]),
    (Stage::Ready, &["ready", "done", "chopped", "cooked", "cut", "finished", "prepared"]),
    (Stage::Cooking, &["cooking", "chopping", "stove", "pot", "pan", "boiling", "frying"]),
    (Stage::Held, &["held", "holding", "hand", "carrying", "picked"]),
    (Stage::Fresh, &["fresh", "raw", "started", "untouched"]),
];

/// `message` as the sentence a person reads.
pub fn say(message: KitchenMessage, plan: &WorkSplit) -> String {
    let name = |item: usize| plan.items.get(item).map_or("item", |it| it.name.as_str());
    match message {
        KitchenMessage::Share { item, stage } => format!("My {} {}.", name(item), stage_words(stage)),
        KitchenMessage::Ask { item } => format!("How far is your {}?", name(item)),
    }
}

/// The symbolic messages a person's `text` says; `Err` with the sentence to show when nothing in
/// it is understood.
pub fn understand(text: &str, plan: &WorkSplit) -> Result<Vec<KitchenMessage>, NotUnderstood> {
    if text.len() > MAX_TEXT {
        return Err(NotUnderstood(format!("a message is at most {MAX_TEXT} bytes")));
    }
    if let Ok(m) = KitchenMessage::parse(text.trim(), plan) {
        return Ok(vec![m]);
    }
    let lower = text.to_lowercase();
    let tokens: Vec<&str> = lower.split(|c: char| !c.is_alphanumeric()).filter(|t| !t.is_empty()).collect();
    let has = |words: &[&str]| tokens.iter().any(|t| words.contains(t));
    let items: Vec<usize> =
        plan.items.iter().enumerate().filter(|(_, it)| has(&[it.name.as_str()])).map(|(j, _)| j).collect();
    let question = lower.trim_end().ends_with('?') || has(&["how", "where", "status", "far", "what"]);
    let out: Vec<KitchenMessage> = if question {
        items.into_iter().map(|item| KitchenMessage::Ask { item }).collect()
    } else {
        // "not started" is fresh, though "started" alone is not a stage.
        let stage = STAGE_KEYWORDS.iter().find(|(_, words)| has(words)).map(|(s, _)| *s);
        let stage = if has(&["not", "haven't", "havent"]) && has(&["started"]) { Some(Stage::Fresh) } else { stage };
        stage.map_or_else(Vec::new, |stage| {
            items.into_iter().map(|item| KitchenMessage::Share { item, stage }).collect()
        })
    };
    if out.is_empty() {
        let names: Vec<&str> = plan.items.iter().map(|it| it.name.as_str()).collect();
        return Err(NotUnderstood(format!(
            "I did not understand \"{}\". Name an item ({}) and ask how far it is (\"How far is your {}?\") \
             or say how far yours is (\"My {} is ready.\").",
            text.trim(),
            names.join(", "),
            names.first().unwrap_or(&"tomato"),
            names.first().unwrap_or(&"tomato"),
        )));
    }
    Ok(out)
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
        let err = understand("hello there", w.plan()).expect_err("no item");
        assert!(err.0.starts_with("I did not understand \"hello there\""), "{err}");
    }
}
