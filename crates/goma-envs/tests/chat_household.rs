//! The household's template translator on sentences written as new participants would write
//! them (none of them the study page's own examples): requests, questions, answers, don't-knows
//! and social lines. At least 90% must be understood as the right symbolic message — the right
//! kind and class (and place class for an answer); social lines must be accepted, never refused.

use goma_envs::household::env::World;
use goma_envs::household::phrase::understand;
use goma_envs::household::{builtin_episodes, Message, NodeId};

/// What a sentence should be understood as.
#[derive(Debug, Clone, Copy)]
enum Meant {
    /// `request_help` of exactly the goal's predicates of these classes (empty: the whole goal).
    Request(&'static [&'static str]),
    /// `ask_info` of objects of this class.
    Ask(&'static str),
    /// `share_info` of an object of this class at a place of that class.
    Share(&'static str, &'static str),
    /// `dont_know` of objects of this class.
    DontKnow(&'static str),
    /// Chat with nothing to act on.
    Social,
}

use Meant::{Ask, DontKnow, Request, Share, Social};

/// (built-in scenario, the class the assistant asked about last or "", the sentence, what it means).
/// Scenario 0: set the coffee table (plate, fork, wine glass); 1: four cupcakes into the fridge;
/// 3: a plate and two wine glasses into the dishwasher; 8: forks and water glasses into the
/// dishwasher (another apartment).
const PHRASINGS: &[(usize, &str, &str, Meant)] = &[
    (0, "", "I need two forks on the table please", Request(&["cutleryfork"])),
    (0, "", "can you fetch the wine glasses?", Request(&["wineglass"])),
    (0, "", "could you grab a plate for me", Request(&["plate"])),
    (0, "", "you do the plates, I'll get the rest", Request(&["plate"])),
    (0, "", "please put a fork on the coffee table", Request(&["cutleryfork"])),
    (0, "", "bring the glass over to the coffee table", Request(&["wineglass"])),
    (0, "", "would you mind setting the table?", Request(&[])),
    (0, "", "Can you take care of the cutlery?", Request(&["cutleryfork"])),
    (0, "", "get me the wineglass pls", Request(&["wineglass"])),
    (0, "", "go find a fork and put it on the table", Request(&["cutleryfork"])),
    (0, "", "any idea where the forks are?", Ask("cutleryfork")),
    (0, "", "have you seen a wine glass anywhere", Ask("wineglass")),
    (0, "", "which cabinet has the plates?", Ask("plate")),
    (0, "", "do you know where the plate is", Ask("plate")),
    (0, "", "where can i find a fork", Ask("cutleryfork")),
    (0, "", "wheres the glass?", Ask("wineglass")),
    (0, "", "Is there a plate in the kitchen?", Ask("plate")),
    (0, "", "seen any forks?", Ask("cutleryfork")),
    (0, "", "where did you put the wine glasses", Ask("wineglass")),
    (0, "", "fork location?", Ask("cutleryfork")),
    (0, "", "the plate is in the kitchen cupboard", Share("plate", "kitchencabinet")),
    (0, "", "there's a fork on the kitchen counter", Share("cutleryfork", "kitchencounter")),
    (0, "", "I saw two wine glasses in the dishwasher", Share("wineglass", "dishwasher")),
    (0, "", "forks are in the drawer", Share("cutleryfork", "kitchencounterdrawer")),
    (0, "plate", "it's in the fridge", Share("plate", "fridge")),
    (0, "wineglass", "in the fridge", Share("wineglass", "fridge")),
    (0, "", "The wine glass is on the kitchen table", Share("wineglass", "kitchentable")),
    (0, "", "plate's on the coffee table already", Share("plate", "coffeetable")),
    (0, "cutleryfork", "no idea, sorry", DontKnow("cutleryfork")),
    (0, "", "I haven't seen any plates", DontKnow("plate")),
    (0, "", "not sure where the glasses are", DontKnow("wineglass")),
    (0, "plate", "dunno", DontKnow("plate")),
    (0, "", "I can't find the forks either", DontKnow("cutleryfork")),
    (0, "wineglass", "no clue where it is", DontKnow("wineglass")),
    (0, "", "thanks!", Social),
    (0, "", "ok", Social),
    (0, "", "hi, I'm here", Social),
    (0, "", "thank you so much", Social),
    (0, "", "great job", Social),
    (0, "", "cool, thanks", Social),
    (0, "", "hello assistant", Social),
    (0, "", "sounds good to me", Social),
    (1, "", "can you put the cupcakes in the fridge", Request(&["cupcake"])),
    (1, "", "where are the cupcakes?", Ask("cupcake")),
    (1, "", "there are two cupcakes on the kitchen table", Share("cupcake", "kitchentable")),
    (1, "", "I'll do two, you do the other two cupcakes", Request(&["cupcake"])),
    (1, "", "help me put the muffins away", Request(&["cupcake"])),
    (3, "", "Could you load the dishwasher?", Request(&[])),
    (3, "", "where is the other glass", Ask("wineglass")),
    (3, "", "the glasses are in the sink", Share("wineglass", "sink")),
    (0, "", "can you grab the wineglases", Request(&["wineglass"])),
    (0, "", "the plate is in the fride", Share("plate", "fridge")),
    (1, "", "where are the cupcaks?", Ask("cupcake")),
    (0, "", "I need three plates", Request(&["plate"])),
    (8, "", "can you bring the water glasses to the dishwasher", Request(&["waterglass"])),
    (8, "", "where are the glasses?", Ask("waterglass")),
    (8, "", "any cups around?", Ask("waterglass")),
];

fn class_of(world: &World, id: NodeId) -> String {
    world.graph.node(id).map(|n| n.class_name.clone()).unwrap_or_default()
}

/// Whether `got` is what `meant` says.
fn is_meant(world: &World, got: &[Message], meant: Meant) -> bool {
    match meant {
        Social => got.is_empty(),
        Request(classes) => match got {
            [Message::RequestHelp(preds)] => {
                let goal = &world.episode.goal;
                let want: Vec<_> =
                    goal.iter().filter(|p| classes.is_empty() || classes.contains(&p.class.as_str())).collect();
                preds.len() == want.len() && want.iter().all(|w| preds.contains(w))
            }
            _ => false,
        },
        Ask(class) => {
            !got.is_empty() && got.iter().all(|m| matches!(m, Message::AskInfo { class: c, .. } if c == class))
        }
        DontKnow(class) => {
            !got.is_empty() && got.iter().all(|m| matches!(m, Message::DontKnow { class: c, .. } if c == class))
        }
        Share(class, place) => {
            !got.is_empty()
                && got.iter().all(|m| {
                    matches!(m, Message::ShareInfo { class: c, place: p, .. } if c == class && class_of(world, *p) == place)
                })
        }
    }
}

#[test]
fn at_least_nine_in_ten_household_phrasings_are_understood_rightly_and_social_lines_are_accepted() {
    let episodes = builtin_episodes().expect("built-in episodes");
    assert!(PHRASINGS.len() >= 40, "at least 40 phrasings");
    let mut wrong = Vec::new();
    for &(scenario, asked_class, text, meant) in PHRASINGS {
        let world = World::new(episodes[scenario].clone());
        let asked: Vec<NodeId> =
            world.graph.nodes().iter().filter(|n| n.class_name == asked_class).map(|n| n.id).take(1).collect();
        let got = understand(text, &world, &asked);
        if matches!(meant, Social) {
            assert_eq!(got, Ok(Vec::new()), "a social line is accepted with nothing to act on: {text:?}");
        }
        match got {
            Ok(m) if is_meant(&world, &m, meant) => {}
            other => wrong.push(format!("{text:?} (scenario {scenario}): expected {meant:?}, got {other:?}")),
        }
    }
    let right = PHRASINGS.len() - wrong.len();
    eprintln!("household chat: {right} of {} phrasings understood rightly", PHRASINGS.len());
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

/// Every goal class of the Watch-And-Help episodes (read from `../shared/virtualhome` when it is
/// there; its data is never copied here), asked for and asked about by its everyday name.
#[test]
fn the_goal_objects_of_the_watch_and_help_episodes_are_understood_by_their_everyday_names() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/virtualhome/episodes");
    if !dir.is_dir() {
        eprintln!("skipped: no Watch-And-Help episodes at {}", dir.display());
        return;
    }
    let episodes = goma_envs::household::load_episodes(&dir).expect("the WAH episodes");
    let mut wrong = Vec::new();
    let mut tried = 0;
    for episode in &episodes {
        let world = World::new(episode.clone());
        for p in &world.episode.goal {
            let names = goma_envs::household::phrase_names::names_of(&p.class);
            let name = names.get(1).copied().unwrap_or(names[0]);
            let cases = [
                (format!("could you bring me the {name}?"), Meant::Request(&[])),
                (format!("any idea where the {name} is?"), Meant::Ask("")),
            ];
            for (text, meant) in cases {
                tried += 1;
                let got = understand(&text, &world, &[]);
                let right = match (&got, meant) {
                    (Ok(m), Meant::Request(_)) => {
                        matches!(&m[..], [Message::RequestHelp(preds)] if preds.iter().all(|q| q.class == p.class))
                    }
                    (Ok(m), _) => {
                        !m.is_empty()
                            && m.iter().all(|m| matches!(m, Message::AskInfo { class, .. } if *class == p.class))
                    }
                    _ => false,
                };
                if !right {
                    wrong.push(format!("{} {text:?}: {got:?}", episode.name));
                }
            }
        }
    }
    eprintln!("WAH goal objects: {} of {tried} understood", tried - wrong.len());
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
