//! Scenario files the loaders refuse before parsing: what is not a regular file (checked before
//! it is opened: a FIFO must not block), what is larger than the limit (sparse files, so
//! nothing big is written), and an episode with more after its JSON.

mod common;

use std::path::{Path, PathBuf};

use goma_envs::household::load_episode;
use goma_envs::household::script::load_script;
use goma_envs::input::{EPISODE, LEVEL, SCRIPT};
use goma_envs::overcooked::Level;

fn sparse(path: &Path, len: u64) -> PathBuf {
    std::fs::File::create(path).unwrap().set_len(len).unwrap();
    path.to_path_buf()
}

fn fifo(dir: &Path) -> PathBuf {
    let path = dir.join("pipe.json");
    let st = std::process::Command::new("mkfifo").arg(&path).status().unwrap();
    assert!(st.success(), "mkfifo failed");
    path
}

#[test]
fn devices_fifos_and_folders_are_refused_without_blocking() {
    let dir = common::temp_dir("not-files");
    let pipe = fifo(&dir);
    let e = load_episode(&pipe).unwrap_err().to_string();
    assert_eq!(e, format!("{}: not a regular file (a FIFO); an episode file must be one", pipe.display()));
    let e = Level::load(&pipe).unwrap_err().to_string();
    assert!(e.contains("pipe.json: not a regular file (a FIFO); a level file must be one"), "{e}");
    let e = Level::load("/dev/zero").unwrap_err().to_string();
    assert_eq!(e, "/dev/zero: not a regular file (a device); a level file must be one");
    let e = load_episode(Path::new("/dev/zero")).unwrap_err().to_string();
    assert!(e.starts_with("/dev/zero: not a regular file (a device)"), "{e}");
    let e = Level::load(&dir).unwrap_err().to_string();
    assert!(e.ends_with("not a regular file (a folder); a level file must be one"), "{e}");
    // A FIFO given as the scenario path itself (not a folder of them) is refused too.
    let e = goma_envs::household::load_episodes(&pipe).unwrap_err().to_string();
    assert!(e.contains("(a FIFO)"), "{e}");
    let e = Level::load_all(&pipe).unwrap_err().to_string();
    assert!(e.contains("(a FIFO)"), "{e}");
}

#[test]
fn files_over_the_size_limit_are_refused_naming_the_file_and_the_limit() {
    let dir = common::temp_dir("too-large");
    let level = sparse(&dir.join("huge.txt"), LEVEL.bytes + 1);
    let e = Level::load(&level).unwrap_err().to_string();
    assert_eq!(e, format!("{}: is more than 16 MiB, the limit for a level file", level.display()));
    let episode = sparse(&dir.join("huge.json"), EPISODE.bytes + 1);
    let e = load_episode(&episode).unwrap_err().to_string();
    assert_eq!(e, format!("{}: is more than 64 MiB, the limit for an episode file", episode.display()));
    // At the limit the file is read (and then found not to be a level: all zero bytes).
    let edge = sparse(&dir.join("edge.txt"), 1 << 10);
    let e = Level::load(&edge).unwrap_err().to_string();
    assert!(!e.contains("limit"), "{e}");
}

#[test]
fn a_gz_episode_that_decompresses_past_the_limit_is_refused() {
    use std::io::Write;
    let dir = common::temp_dir("gz-bomb");
    let path = dir.join("bomb.json.gz");
    let mut gz = flate2::write::GzEncoder::new(std::fs::File::create(&path).unwrap(), flate2::Compression::fast());
    let block = vec![b' '; 1 << 20];
    for _ in 0..=EPISODE.bytes >> 20 {
        gz.write_all(&block).unwrap();
    }
    gz.finish().unwrap();
    assert!(std::fs::metadata(&path).unwrap().len() < EPISODE.bytes / 100, "the file itself is small");
    let e = load_episode(&path).unwrap_err().to_string();
    assert_eq!(e, format!("{}: decompresses to more than 64 MiB, the limit for an episode file", path.display()));
}

#[test]
fn trailing_data_after_an_episode_is_refused_naming_the_file() {
    let dir = common::temp_dir("trailing");
    let text = std::fs::read_to_string(common::tiny_episode_path()).unwrap();
    let path = dir.join("trailing.json");
    std::fs::write(&path, format!("{text}\n{{\"more\": 1}}\n")).unwrap();
    let e = load_episode(&path).unwrap_err().to_string();
    assert!(e.starts_with(&format!("{}: field `(end)`: more after the JSON document", path.display())), "{e}");
    std::fs::write(&path, format!("{text}\n\n")).unwrap();
    load_episode(&path).expect("white space after the document is fine");
}

#[test]
fn script_files_are_held_to_the_same_rules_and_must_be_text() {
    let dir = common::temp_dir("scripts");
    let pipe = fifo(&dir);
    let e = load_script(&pipe).unwrap_err().to_string();
    assert_eq!(e, format!("{}: not a regular file (a FIFO); a script file must be one", pipe.display()));
    let huge = sparse(&dir.join("huge.txt"), SCRIPT.bytes + 1);
    let e = load_script(&huge).unwrap_err().to_string();
    assert_eq!(e, format!("{}: is more than 1 MiB, the limit for a script file", huge.display()));
    let binary = dir.join("binary.txt");
    std::fs::write(&binary, b"[walk] <kitchen> (11)\n[grab] <plate> (4\xff59)\n").unwrap();
    let e = load_script(&binary).unwrap_err().to_string();
    assert_eq!(e, format!("{}: line 2: not UTF-8 text", binary.display()));
    let good = dir.join("good.txt");
    std::fs::write(&good, "# a comment\n[walk] <kitchen> (11)\n").unwrap();
    assert_eq!(load_script(&good).unwrap().len(), 1);
}
