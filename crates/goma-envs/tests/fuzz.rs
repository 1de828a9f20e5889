//! Fuzzing the parsers of everything a user hands goma: Overcooked levels, household episodes,
//! VirtualHome scripts and both domains' messages. Each input is a seed from real files (the
//! built-in levels, gym-cooking's levels when `../shared` is there, the tiny episode, a real WAH
//! episode when present, scripts and messages of both domains) mutated by a few random byte
//! edits; every parser must answer `Ok` or an error of one line, never panic. What parses is
//! also set up as a world, the first place where a strange but valid input could trip the code.
//!
//! `GOMA_FUZZ_CASES` inputs per target (default 3,000, what the test command runs); the longer
//! run of the guide (docs/guide/src/limits.md, Fuzzing) sets it to 1,000,000.

mod common;

use std::path::Path;

use goma_envs::household::env::World;
use goma_envs::household::episode::parse_episode;
use goma_envs::household::script::parse_script;
use goma_envs::household::Message;
use goma_envs::overcooked::agents::KitchenMessage;
use goma_envs::overcooked::env::KitchenWorld;
use goma_envs::overcooked::{builtin, Level};
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};

fn config() -> Config {
    let cases = std::env::var("GOMA_FUZZ_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(3000);
    Config {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        max_shrink_iters: 2000,
        ..Config::default()
    }
}

/// One edit of a text's bytes.
#[derive(Debug, Clone)]
enum Edit {
    Flip(usize, u8),
    Delete(usize, usize),
    Insert(usize, Vec<u8>),
    Repeat(usize, usize),
    Digits(usize, u64),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::Flip(i, b)),
        (any::<usize>(), 0usize..40).prop_map(|(i, n)| Edit::Delete(i, n)),
        (any::<usize>(), proptest::collection::vec(any::<u8>(), 1..12)).prop_map(|(i, b)| Edit::Insert(i, b)),
        (any::<usize>(), 1usize..200).prop_map(|(i, n)| Edit::Repeat(i, n)),
        (any::<usize>(), any::<u64>()).prop_map(|(i, n)| Edit::Digits(i, n)),
    ]
}

fn apply(seed: &str, edits: &[Edit]) -> String {
    let mut b = seed.as_bytes().to_vec();
    for e in edits {
        let at = |i: usize, len: usize| if len == 0 { 0 } else { i % (len + 1) };
        match e {
            Edit::Flip(i, x) if !b.is_empty() => {
                let i = i % b.len();
                b[i] ^= x;
            }
            Edit::Flip(..) => {}
            Edit::Delete(i, n) => {
                let i = at(*i, b.len());
                b.drain(i..(i + n).min(b.len()));
            }
            Edit::Insert(i, bytes) => {
                let i = at(*i, b.len());
                b.splice(i..i, bytes.iter().copied());
            }
            Edit::Repeat(i, n) => {
                let i = at(*i, b.len());
                let piece: Vec<u8> = b[i..(i + n).min(b.len())].to_vec();
                b.splice(i..i, piece);
            }
            Edit::Digits(i, n) => {
                let i = at(*i, b.len());
                b.splice(i..i, n.to_string().into_bytes());
            }
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

/// A seed and a few edits of it.
fn mutated(seeds: Vec<String>) -> impl Strategy<Value = String> {
    (proptest::sample::select(seeds), proptest::collection::vec(edit(), 0..6)).prop_map(|(s, e)| apply(&s, &e))
}

fn one_line(e: &impl std::fmt::Display) {
    let text = e.to_string();
    assert!(!text.trim().is_empty() && !text.contains('\n'), "not one line: {text:?}");
}

fn level_seeds() -> Vec<String> {
    let mut seeds: Vec<String> = builtin::builtin_texts().iter().map(|t| (*t).to_string()).collect();
    if let Some(dir) = common::overcooked_levels_dir() {
        let mut files: Vec<_> = std::fs::read_dir(dir).unwrap().flatten().map(|e| e.path()).collect();
        files.sort();
        seeds.extend(files.iter().take(6).filter_map(|f| std::fs::read_to_string(f).ok()));
    }
    seeds
}

fn episode_seeds() -> Vec<String> {
    let mut seeds = vec![std::fs::read_to_string(common::tiny_episode_path()).unwrap()];
    if let Some(dir) = common::virtualhome_dir() {
        // One real WAH episode, read here and never copied into the repository.
        let files = goma_envs::household::episode::episode_files(&dir.join("episodes")).unwrap_or_default();
        if let Some(gz) = files.iter().find(|p| p.to_string_lossy().ends_with(".json.gz")) {
            let mut text = String::new();
            let file = std::fs::File::open(gz).unwrap();
            std::io::Read::read_to_string(&mut flate2::read::GzDecoder::new(file), &mut text).unwrap();
            seeds.push(text);
        }
    }
    seeds
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn level_parser(text in mutated(level_seeds())) {
        match Level::parse(&text, "fuzz") {
            Ok(level) => {
                let _ = KitchenWorld::new(&level, 2).map_err(|e| one_line(&e));
            }
            Err(e) => one_line(&e),
        }
    }

    #[test]
    fn episode_loader(text in mutated(episode_seeds())) {
        match parse_episode(&text, Path::new("fuzz.json"), "fuzz".into()) {
            Ok(ep) => {
                let world = World::new(ep);
                let _ = world.action_mask(0);
                let _ = world.vocabulary().len();
            }
            Err(e) => one_line(&e),
        }
    }

    #[test]
    fn script_parser(text in mutated(vec![
        "[walk] <kitchen> (11)\n[open] <fridge> (21)\n[grab] <plate> (459)\n".to_string(),
        "[putback] <plate> (459) <kitchentable> (231)\n[putin] <apple> (12) <fridge> (21)\n[switchon] <tv> (3)\n".to_string(),
    ])) {
        if let Err(e) = parse_script(&text, Path::new("fuzz.txt")) {
            one_line(&e);
        }
    }

    #[test]
    fn message_parsers(text in mutated(vec![
        "request_help on_plate_231:2 on_cutleryfork_231:1".to_string(),
        "share_info inside_plate_459_306".to_string(),
        "ask_info plate_459".to_string(),
        "dont_know plate_459".to_string(),
        "share_info patty_cooking".to_string(),
        "ask_info lettuce".to_string(),
    ])) {
        let class_of = |id: u32| match id {
            231 => Some("kitchentable".to_string()),
            306 => Some("fridge".to_string()),
            459 => Some("plate".to_string()),
            _ => None,
        };
        if let Err(e) = Message::parse(&text, class_of) {
            one_line(&e);
        }
        let world = KitchenWorld::new(&builtin::builtin_level("burger").unwrap(), 2).unwrap();
        if let Err(e) = KitchenMessage::parse(&text, world.plan()) {
            one_line(&e);
        }
    }
}
