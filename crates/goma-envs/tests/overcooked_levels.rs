//! Level files: gym-cooking's levels load unchanged with the right rooms, the built-in layouts
//! are two-room kitchens with work in both rooms, and malformed levels are rejected with the
//! line and column of the problem, never a panic.

mod common;

use std::collections::BTreeSet;

use goma_envs::overcooked::{
    builtin_level, builtin_levels, run_episode, CellKind, Ingredient, Kitchen, Level, LevelError, OvercookedMethod,
    Pos, Process, Recipe, BUILTIN_LEVELS, DEFAULT_COOK_TIME,
};

#[test]
fn gym_cooking_levels_load_unchanged_with_two_rooms() {
    let Some(dir) = common::overcooked_levels_dir() else { return };
    let expected = [
        ("full-divider_salad.txt", vec![Recipe::Salad]),
        ("full-divider_tl.txt", vec![Recipe::SimpleTomato, Recipe::SimpleLettuce]),
        ("full-divider_tomato.txt", vec![Recipe::SimpleTomato]),
    ];
    for (file, recipes) in expected {
        let level = Level::load(dir.join(file)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((level.width(), level.height()), (7, 7), "{file}");
        assert_eq!(level.recipes(), &recipes[..], "{file}");
        assert_eq!(level.starts(), &[Pos::new(2, 1), Pos::new(4, 1), Pos::new(4, 4), Pos::new(2, 4)], "{file}");
        assert_eq!(level.cook_time(), DEFAULT_COOK_TIME);
        assert_eq!(level.cells_of_kind(CellKind::CuttingBoard), vec![Pos::new(0, 1), Pos::new(0, 2)]);
        assert_eq!(level.cells_of_kind(CellKind::Delivery), vec![Pos::new(0, 3)]);
        let objects: Vec<String> = level.initial_objects().iter().map(|(p, o)| format!("{p} {o}")).collect();
        assert_eq!(
            objects,
            ["(5, 0) Fresh(Tomato)", "(6, 1) Fresh(Lettuce)", "(6, 5) Plate[]", "(5, 6) Plate[]"],
            "{file}"
        );

        let k = Kitchen::new(&level, 2).unwrap();
        let rooms = k.rooms();
        assert_eq!(rooms.count(), 2, "{file}");
        assert_ne!(k.room_of_agent(0), k.room_of_agent(1), "{file}: agents share a room");
        let divider: Vec<Pos> = (1..=5).map(|y| Pos::new(3, y)).collect();
        assert_eq!(rooms.shared(), &divider[..], "{file}: the divider counters are the shared ones");
        // Left room: the boards and the delivery; right room: the food and the plates.
        let left = k.room_of_agent(0);
        assert!(rooms.in_room(Pos::new(0, 3), left) && rooms.in_room(Pos::new(0, 1), left));
        assert!(!rooms.in_room(Pos::new(5, 0), left) && !rooms.in_room(Pos::new(6, 5), left));
        // The corner counters touch no floor and belong to no room.
        assert!(rooms.rooms_of(Pos::new(0, 0)).is_empty());
    }
}

#[test]
fn levels_round_trip_through_their_text() {
    let mut levels = builtin_levels().unwrap();
    if let Some(dir) = common::overcooked_levels_dir() {
        levels.push(Level::load(dir.join("full-divider_tl.txt")).unwrap());
    }
    for level in levels {
        let again = Level::parse(&level.to_text(), level.name()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(again.to_text(), level.to_text());
        assert_eq!(again.cells(), level.cells());
        assert_eq!(again.initial_objects(), level.initial_objects());
    }
}

#[test]
fn every_builtin_layout_has_needed_work_in_both_rooms() {
    let levels = builtin_levels().unwrap();
    assert_eq!(levels.len(), 4);
    let recipes: Vec<Recipe> = levels.iter().flat_map(|l| l.recipes().to_vec()).collect();
    assert_eq!(recipes, [Recipe::Burger, Recipe::Pasta, Recipe::Ramen, Recipe::SteakFries]);
    for (level, name) in levels.iter().zip(BUILTIN_LEVELS) {
        assert_eq!(level.name(), name);
        assert!(level.width() <= 10 && level.height() <= 10, "{name} is not compact");
        let k = Kitchen::new(level, 2).unwrap();
        let rooms = k.rooms();
        assert_eq!(rooms.count(), 2, "{name}");
        let (r0, r1) = (k.room_of_agent(0), k.room_of_agent(1));
        assert_ne!(r0, r1, "{name}: one agent starts in each room");
        assert!(!rooms.shared().is_empty(), "{name}: no pass-through counter");
        let recipe = level.recipes()[0];
        for room in [r0, r1] {
            let needed: BTreeSet<Ingredient> = level
                .initial_objects()
                .iter()
                .filter(|(p, _)| rooms.in_room(*p, room))
                .filter_map(|(_, o)| o.as_single().map(|i| i.ingredient))
                .filter(|i| recipe.ingredients().contains(i))
                .collect();
            assert!(needed.iter().any(|i| i.process() == Process::Cook), "{name}: room {room} has nothing to cook");
            let stoves = level.cells_of_kind(CellKind::Stove);
            assert!(stoves.iter().any(|&s| rooms.in_room(s, room)), "{name}: room {room} has no stove");
        }
        // Every ingredient of the recipe is in one of the rooms.
        for ing in recipe.ingredients() {
            let at = level.initial_objects().iter().find(|(_, o)| o.as_single().is_some_and(|i| i.ingredient == *ing));
            let (p, _) = at.unwrap_or_else(|| panic!("{name}: no {ing}"));
            assert!(!rooms.rooms_of(*p).is_empty(), "{name}: {ing} is out of reach");
        }
        // One room also plates and delivers; chopping happens somewhere.
        let delivery_room =
            level.cells_of_kind(CellKind::Delivery).iter().flat_map(|&p| rooms.rooms_of(p).to_vec()).next().unwrap();
        let mut plates = level.initial_objects().iter().filter(|(_, o)| o.is_empty_plate());
        assert!(plates.any(|(p, _)| rooms.in_room(*p, delivery_room)), "{name}: no plate by the delivery");
        let boards = level.cells_of_kind(CellKind::CuttingBoard);
        assert!(boards.iter().any(|&p| !rooms.rooms_of(p).is_empty()), "{name}: no reachable cutting board");
        // A door joins the rooms for a lone agent.
        assert_eq!(level.cells_of_kind(CellKind::Door).len(), 1, "{name}");
        let solo = Kitchen::new(level, 1).unwrap();
        assert_eq!(solo.rooms().count(), 1, "{name}: the door does not join the rooms");
    }
}

#[test]
fn unknown_builtin_is_an_error() {
    let e = builtin_level("sushi").unwrap_err().to_string();
    assert!(e.contains("sushi") && e.contains("burger"), "{e}");
}

const GOOD: &str = "-k-S-\n/   *\n-p-t-\n\nSimpleTomato\n\n1 1\n2 1\n\n[legend]\nk patty\n";

/// `(line, column, words the message must contain)` of the error for `text`.
fn error_at(text: &str) -> (usize, usize, String) {
    match Level::parse(text, "bad.txt") {
        Err(LevelError::Format { origin, line, column, msg }) => {
            assert_eq!(origin, "bad.txt");
            (line, column, msg)
        }
        Err(e) => panic!("unexpected error {e}"),
        Ok(_) => panic!("accepted:\n{text}"),
    }
}

#[track_caller]
fn check(text: &str, line: usize, column: usize, words: &[&str]) {
    let (l, c, msg) = error_at(text);
    assert_eq!((l, c), (line, column), "wrong place for `{msg}` in:\n{text}");
    for w in words {
        assert!(msg.contains(w), "`{msg}` does not mention `{w}`");
    }
}

#[test]
fn the_good_level_itself_loads() {
    let l = Level::parse(GOOD, "good").unwrap();
    assert_eq!(l.legend(), &[('k', Ingredient::Patty)]);
    assert_eq!(l.kind(Pos::new(3, 0)), Some(CellKind::Stove));
}

#[test]
fn malformed_levels_name_line_and_column() {
    check(&GOOD.replace("/   *", "/ x *"), 2, 3, &["unknown grid character `x`", "[legend]"]);
    check(&GOOD.replace("SimpleTomato", "Sushi"), 5, 1, &["unknown recipe `Sushi`", "SimpleTomato"]);
    check(&GOOD.replace("SimpleTomato", "  SimpleTomato extra"), 5, 16, &["one recipe name a line"]);
    check(&GOOD.replace("2 1\n", "9 1\n"), 8, 1, &["off the grid"]);
    check(&GOOD.replace("2 1\n", "0 1\n"), 8, 1, &["cuttingboard", "not floor"]);
    check(&GOOD.replace("2 1\n", "2 x\n"), 8, 3, &["y coordinate `x`"]);
    check(&GOOD.replace("2 1\n", "2 1 3\n"), 8, 5, &["`x y`"]);
    check(&GOOD.replace("2 1\n", "-1 1\n"), 8, 1, &["x coordinate `-1`"]);
    check(&GOOD.replace("2 1\n", "1 1\n"), 8, 1, &["already listed on line 7"]);
    check(&GOOD.replace("k patty", "t patty"), 11, 1, &["clashes"]);
    check(&GOOD.replace("k patty", "k patty\nk egg"), 12, 1, &["already declared on line 11"]);
    check(&GOOD.replace("k patty", "k pizza"), 11, 3, &["unknown ingredient `pizza`"]);
    check(&GOOD.replace("k patty", "kk patty"), 11, 1, &["single character"]);
    check(&GOOD.replace("[legend]", "[sauce]"), 10, 1, &["unknown section `[sauce]`"]);
    check(&GOOD.replace("[legend]", "[legend"), 10, 1, &["malformed section header"]);
    check(&format!("{GOOD}\n[cook_time]\nsoon\n"), 14, 1, &["cook time `soon`"]);
    check(&format!("{GOOD}\n[cook_time]\n0\n"), 14, 1, &["cook time `0`"]);
    check(&format!("{GOOD}\n[cook_time]\n"), 13, 12, &["needs one integer"]);
    check(&format!("{GOOD}\n[legend]\nq egg\n"), 13, 1, &["already given on line 10"]);
    check(&format!("{GOOD}\nstray\n"), 13, 1, &["must start with a header"]);
    check("-t-\n/ *\n-p-\n", 4, 1, &["missing the recipe section"]);
    check("-t-\n/ *\n-p-\n\nSimpleTomato\n", 6, 1, &["missing the agent start positions"]);
    check("-t-\n/ *\n-p-\n\nSimpleTomato\n\n[legend]\n", 7, 1, &["expected the agent start positions"]);
    check("", 1, 1, &["missing the grid"]);
}

#[test]
fn recipes_needing_what_the_level_lacks_are_rejected() {
    // No stove for the patty; no second tomato; no plate for a second dish; no delivery; a
    // recipe ingredient without a legend character.
    check(&GOOD.replace("-k-S-", "-k---").replace("SimpleTomato", "Burger"), 5, 1, &["needs a stove"]);
    check(&GOOD.replace("SimpleTomato", "SimpleTomato\nSalad"), 6, 1, &["plate"]);
    check(&GOOD.replace("-p-t-", "-pp--"), 5, 1, &["needs 1 Tomato", "has 0"]);
    check(&GOOD.replace("/   *", "/    "), 5, 1, &["delivery"]);
    check(&GOOD.replace("/   *", "-   *"), 5, 1, &["cutting board"]);
    check(&GOOD.replace("SimpleTomato", "SteakFries"), 5, 1, &["Parsley", "[legend]"]);
    // Steak&Fries is the paper's spelling of SteakFries.
    let text = "-fSay\n/   *\n-p---\n\nSteak&Fries\n\n1 1\n\n[legend]\nf beef\na potato\ny parsley\n";
    assert_eq!(Level::parse(text, "s").unwrap().recipes(), &[Recipe::SteakFries]);
}

#[test]
fn errors_from_files_name_the_path() {
    let dir = common::temp_dir("overcooked");
    let path = dir.join("broken_level.txt");
    std::fs::write(&path, GOOD.replace("/   *", "/ x *")).unwrap();
    let e = Level::load(&path).unwrap_err().to_string();
    assert!(e.starts_with(&format!("{}:2:3: ", path.display())), "{e}");
    assert!(!e.contains('\n'));
    let e = Level::load(dir.join("missing.txt")).unwrap_err().to_string();
    assert!(e.contains("missing.txt") && e.contains("cannot read"), "{e}");
    let ok = dir.join("fine.txt");
    std::fs::write(&ok, GOOD.replace('\n', "\r\n")).unwrap();
    assert_eq!(Level::load(&ok).unwrap().name(), "fine", "CRLF files load");
}

/// A tiny deterministic generator, so the garbage is the same on every run.
struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
}

#[test]
fn garbage_and_truncated_levels_never_panic() {
    let texts: Vec<String> = BUILTIN_LEVELS
        .iter()
        .map(|n| goma_envs::overcooked::builtin::builtin_level_text(n).unwrap().to_owned())
        .chain([GOOD.to_owned()])
        .collect();
    let alphabet: Vec<char> = " \n\n-/*tlopSDk[]0123456789 x\r\té".chars().collect();
    let mut rng = XorShift(0x9e37_79b9_7f4a_7c15);
    let mut cases = Vec::new();
    for text in &texts {
        let chars: Vec<char> = text.chars().collect();
        for cut in 0..=chars.len() {
            cases.push(chars[..cut].iter().collect::<String>());
        }
        for _ in 0..200 {
            let mut c = chars.clone();
            for _ in 0..=rng.next() % 4 {
                let i = (rng.next() as usize) % c.len().max(1);
                let ch = alphabet[(rng.next() as usize) % alphabet.len()];
                match rng.next() % 3 {
                    0 if !c.is_empty() => c[i] = ch,
                    1 if !c.is_empty() => {
                        c.remove(i);
                    }
                    _ => c.insert(i.min(c.len()), ch),
                }
            }
            cases.push(c.into_iter().collect());
        }
    }
    for _ in 0..300 {
        let n = (rng.next() % 80) as usize;
        cases.push((0..n).map(|_| alphabet[(rng.next() as usize) % alphabet.len()]).collect());
    }
    let mut accepted = 0;
    for text in &cases {
        if let Ok(level) = Level::parse(text, "garbage") {
            accepted += 1;
            // Whatever loads also plays without panicking.
            for agents in 1..=level.starts().len().min(2) {
                let mut k = Kitchen::new(&level, agents).unwrap();
                for t in 0..30u64 {
                    let acts: Vec<_> = (0..agents)
                        .map(|i| goma_envs::overcooked::Action::ALL[((t * 7 + i as u64 * 3) % 5) as usize])
                        .collect();
                    k.step(&acts);
                    let _ = k.observe(agents - 1);
                }
            }
        } else {
            let e = Level::parse(text, "garbage").unwrap_err().to_string();
            assert!(e.starts_with("garbage:") && !e.contains('\n'), "{e}");
        }
    }
    assert!(accepted > 0 && accepted < cases.len(), "{accepted} of {} accepted", cases.len());
}

#[test]
fn a_delivery_window_no_one_can_reach_is_refused_at_load() {
    let open = "-----t-\n/  -  l\n/  -  -\n*     -\n-  -  -\n-  -  p\n-----p-\n\nSimpleTomato\n\n2 1\n4 1\n";
    assert!(goma_envs::overcooked::Level::parse(open, "open").is_ok());
    let walled = open.replace("*     -", "*-    -");
    let e = goma_envs::overcooked::Level::parse(&walled, "walled").unwrap_err().to_string();
    assert!(e.contains("walled:4:1") && e.contains("no agent can reach the delivery window"), "{e}");
}

#[test]
fn the_largest_grid_plays_without_keeping_every_distance() {
    // 256 × 256 cells, almost all floor: distances from every cell to every cell would be
    // 17 GB; the layout searches them when asked instead, and the episode ends at the limit
    // with its reason (the window is 254 rows from the tomato).
    let side = goma_envs::overcooked::level::MAX_SIDE;
    let mut rows = vec![format!("---t{}", "-".repeat(side - 4))];
    rows.extend((2..side).map(|_| format!("-{}-", " ".repeat(side - 2))));
    rows.push(format!("---p-/-*{}", "-".repeat(side - 8)));
    let text = format!("{}\n\nSimpleTomato\n\n1 1\n2 1\n", rows.join("\n"));
    let level = Level::parse(&text, "huge").unwrap();
    let config = goma_envs::overcooked::agents::KitchenConfig::default();
    for method in [OvercookedMethod::Single, OvercookedMethod::NoComm] {
        let (rec, log) = run_episode(&level, method, 0, 0, &config).unwrap();
        assert!(!rec.success && log.len() == 100, "{method}");
        assert_eq!(rec.failure.as_deref(), Some("step limit 100 reached with 0 of 1 dishes delivered"));
    }
}
