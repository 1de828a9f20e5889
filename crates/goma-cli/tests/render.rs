//! `goma render` as a user runs it: a GIF of one frame a step (and the start), a PNG of the end.

use std::path::PathBuf;
use std::process::Command;

fn goma() -> Command {
    Command::new(env!("CARGO_BIN_EXE_goma"))
}

fn temp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("goma-render-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The steps of the episode `goma overcooked run` plays with `args`.
fn steps_of(args: &[&str]) -> u64 {
    let out = goma().args(["overcooked", "run"]).args(args).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let record: serde_json::Value = serde_json::from_str(text.lines().last().unwrap()).unwrap();
    record["steps"].as_u64().unwrap()
}

/// Skip GIF sub-blocks from `i`; the index after the terminator.
fn skip_blocks(b: &[u8], mut i: usize) -> usize {
    while b[i] != 0 {
        i += 1 + usize::from(b[i]);
    }
    i + 1
}

/// The image frames and comments of a GIF, read by walking its blocks.
fn gif_frames(b: &[u8]) -> (u16, u16, usize, Vec<String>) {
    assert_eq!(&b[..6], b"GIF89a");
    let (w, h) = (u16::from_le_bytes([b[6], b[7]]), u16::from_le_bytes([b[8], b[9]]));
    let mut i = 13;
    if b[10] & 0x80 != 0 {
        i += 3 << ((b[10] & 7) + 1);
    }
    let (mut frames, mut comments) = (0, Vec::new());
    loop {
        match b[i] {
            0x3B => return (w, h, frames, comments),
            0x21 if b[i + 1] == 0xFE => {
                let end = skip_blocks(b, i + 2);
                comments.push(String::from_utf8_lossy(&b[i + 3..end - 1]).into_owned());
                i = end;
            }
            0x21 => i = skip_blocks(b, i + 2),
            0x2C => {
                assert_eq!(b[i + 9] & 0x80, 0, "no local colour table");
                frames += 1;
                i = skip_blocks(b, i + 11);
            }
            other => panic!("unexpected block {other:#x} at {i}"),
        }
    }
}

#[test]
fn a_gif_has_a_frame_for_the_start_and_each_step_of_the_episode_overcooked_run_plays() {
    let d = temp("gif");
    let out = d.join("ramen.gif");
    let args = ["--recipe", "ramen", "--method", "heur-comm", "--run", "1", "--seed", "3"];
    let st = goma().arg("render").args(args).arg("--out").arg(&out).output().unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let bytes = std::fs::read(&out).unwrap();
    let (w, h, frames, comments) = gif_frames(&bytes);
    let steps = steps_of(&args);
    assert_eq!(frames as u64, steps + 1);
    assert_eq!(comments.len(), frames);
    assert_eq!(comments[0], "start");
    assert!(comments.iter().any(|c| c.contains("assistant: share_info")), "heur-comm shares: {comments:?}");
    assert_eq!((w % 32, u32::from(h) > u32::from(w) / 2), (0, true));
}

#[test]
fn a_png_is_the_last_frame_at_the_levels_size() {
    let d = temp("png");
    let out = d.join("burger.png");
    let st = goma().args(["render", "--recipe", "burger", "--out"]).arg(&out).output().unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let b = std::fs::read(&out).unwrap();
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(&b[12..16], b"IHDR");
    let (w, h) = (u32::from_be_bytes(b[16..20].try_into().unwrap()), u32::from_be_bytes(b[20..24].try_into().unwrap()));
    // Burger is 7 × 7 cells of 32 px, and a 14 px strip for messages below.
    assert_eq!((w, h), (7 * 32, 7 * 32 + 14));
    assert_eq!(&b[b.len() - 8..b.len() - 4], b"IEND");
}

/// `goma render ARGS` fails with exit code 2 and one line naming `named`.
fn refused(args: &[String], named: &str) {
    let st = goma().arg("render").args(args).output().unwrap();
    let err = String::from_utf8_lossy(&st.stderr);
    assert_eq!(st.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("error: ") && err.contains(named), "{err}");
}

#[test]
fn bad_input_is_one_line_and_exit_code_2() {
    let d = temp("bad");
    let level = d.join("bad.txt");
    std::fs::write(&level, "-X-\n").unwrap();
    let cases: [(Vec<String>, &str); 4] = [
        (vec!["--out".into(), d.join("x.jpg").display().to_string()], "x.jpg"),
        (vec!["--recipe".into(), "soup".into(), "--out".into(), d.join("x.gif").display().to_string()], "soup"),
        (
            vec!["--level".into(), level.display().to_string(), "--out".into(), d.join("x.png").display().to_string()],
            "bad.txt",
        ),
        (vec!["--method".into(), "shout".into(), "--out".into(), d.join("x.png").display().to_string()], "shout"),
    ];
    for (args, named) in cases {
        refused(&args, named);
    }
    assert!(!d.join("x.gif").exists() && !d.join("x.png").exists());
}

/// The width and height in a PNG's header.
fn png_size(b: &[u8]) -> (u32, u32) {
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n");
    (u32::from_be_bytes(b[16..20].try_into().unwrap()), u32::from_be_bytes(b[20..24].try_into().unwrap()))
}

/// The record `goma household run` prints for `args`.
fn household_record(args: &[&str]) -> serde_json::Value {
    let out = goma().args(["household", "run"]).args(args).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_str(String::from_utf8(out.stdout).unwrap().lines().last().unwrap()).unwrap()
}

#[test]
fn a_household_plan_draws_each_method_side_by_side_with_its_messages() {
    let d = temp("plan");
    let svg = d.join("plan.svg");
    let st = goma()
        .args(["render", "--scenario", "6", "--methods", "no-comm,goma", "--run", "1", "--out"])
        .arg(&svg)
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let text = std::fs::read_to_string(&svg).unwrap();
    for method in ["no-comm", "goma"] {
        let r = household_record(&["--scenario", "6", "--method", method, "--run", "1"]);
        assert!(text.contains(&format!("{method} — {} steps", r["steps"])), "{method}: {r}");
    }
    // goma's utterances are written out below its plan, numbered as on the plan.
    let said = household_record(&["--scenario", "6", "--method", "goma", "--run", "1"]);
    if said["utterances"].as_u64().unwrap() > 0 {
        assert!(text.contains("assistant: "), "no caption of the assistant's messages");
    }
    let png = d.join("plan.png");
    let st =
        goma().args(["render", "--scenario", "6", "--methods", "no-comm,goma", "--out"]).arg(&png).output().unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let (w, h) = png_size(&std::fs::read(&png).unwrap());
    assert_eq!(w, 2 * 720, "two plans of 720 px");
    assert!(h > 150, "{h}");
}

#[test]
fn household_bad_input_is_one_line_and_exit_code_2() {
    let d = temp("household-bad");
    let flat = d.join("flat.json");
    let mut episode: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../goma-envs/tests/data/tiny_kitchen.json"))
            .unwrap(),
    )
    .unwrap();
    for node in episode["init_graph"]["nodes"].as_array_mut().unwrap() {
        node.as_object_mut().unwrap().remove("bounding_box");
    }
    std::fs::write(&flat, episode.to_string()).unwrap();
    let out = |name: &str| d.join(name).display().to_string();
    let cases: [(Vec<String>, &str); 4] = [
        (vec!["--episode".into(), flat.display().to_string(), "--out".into(), out("a.png")], "no geometry"),
        (vec!["--scenario".into(), "0".into(), "--out".into(), out("a.gif")], "give a .svg or .png file"),
        (vec!["--scenario".into(), "40".into(), "--out".into(), out("a.png")], "--scenario"),
        (
            vec![
                "--scenario".into(),
                "0".into(),
                "--methods".into(),
                "no-comm,shout".into(),
                "--out".into(),
                out("a.png"),
            ],
            "shout",
        ),
    ];
    for (args, named) in cases {
        refused(&args, named);
    }
    assert!(std::fs::read_dir(&d).unwrap().all(|e| e.unwrap().path() == flat), "nothing else written");
}

#[test]
fn overcooked_methods_side_by_side_last_as_long_as_the_longest_episode() {
    let d = temp("side");
    let out = d.join("pair.gif");
    let st =
        goma().args(["render", "--recipe", "pasta", "--methods", "single,goma", "--out"]).arg(&out).output().unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let (w, _, frames, comments) = gif_frames(&std::fs::read(&out).unwrap());
    let steps = ["single", "goma"].map(|m| steps_of(&["--recipe", "pasta", "--method", m]));
    assert_eq!(frames as u64, steps.iter().max().unwrap() + 1);
    assert_eq!(comments[0], "single: start | goma: start");
    // Two kitchens, 6 px apart.
    let single = goma().args(["render", "--recipe", "pasta", "--out"]).arg(d.join("one.gif")).output().unwrap();
    assert!(single.status.success());
    let (one, _, _, _) = gif_frames(&std::fs::read(d.join("one.gif")).unwrap());
    assert_eq!(w, 2 * one + 6);
}
