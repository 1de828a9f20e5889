//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The shared data folder: `$GOMA_SHARED`, or `../shared` beside the repository.
pub fn shared_base() -> PathBuf {
    std::env::var_os("GOMA_SHARED")
        .map_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared"), PathBuf::from)
}

/// `<shared>/<sub>` if `<shared>/<sub>/<probe>` exists. Tests that need it print why they skip:
/// users do not have this folder.
pub fn shared_dir(sub: &str, probe: &str) -> Option<PathBuf> {
    let dir = shared_base().join(sub);
    if dir.join(probe).exists() {
        Some(dir)
    } else {
        eprintln!("skipped: {} not found (set GOMA_SHARED to the folder holding {sub}/)", dir.join(probe).display());
        None
    }
}

/// `../shared/virtualhome` beside the repository (or `$GOMA_SHARED/virtualhome`), if present.
pub fn virtualhome_dir() -> Option<PathBuf> {
    shared_dir("virtualhome", "episodes")
}

/// `../shared/overcooked/levels` (gym-cooking's level files), if present.
pub fn overcooked_levels_dir() -> Option<PathBuf> {
    shared_dir("overcooked", "levels").map(|d| d.join("levels"))
}

/// The tiny hand-made episode shipped with the tests.
pub fn tiny_episode_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/tiny_kitchen.json")
}

/// A fresh empty temporary folder.
pub fn temp_dir(tag: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let d = std::env::temp_dir().join(format!(
        "goma-test-{}-{tag}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::SeqCst)
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

pub mod scripts;
