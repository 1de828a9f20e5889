//! What the `goma` binary's integration tests share.

use std::path::PathBuf;
use std::process::Command;

/// The `goma` binary under test.
pub fn goma() -> Command {
    Command::new(env!("CARGO_BIN_EXE_goma"))
}

/// A tiny household episode file.
#[allow(dead_code)] // not every test file uses it
pub fn tiny() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../goma-envs/tests/data/tiny_kitchen.json")
}

/// A fresh, empty folder for one test.
pub fn temp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("goma-cli-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}
