//! `goma serve` on a study file it cannot write: refused at start with exit 2 and a line naming
//! the file, before any link is printed. Run as root, the server runs as `nobody` (`setpriv`);
//! as another user, the file is made read-only for them.

mod common;

use std::os::unix::fs::PermissionsExt;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::Duration;

use common::{goma, temp};

/// A study file with one participant, made by a real `goma serve` that is then stopped.
fn make_study(db: &Path) {
    let mut child = goma()
        .args(["serve", "--admin-token", "study-test-admin-token", "--addr", "127.0.0.1:0", "--participants", "1"])
        .arg("--db")
        .arg(db)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("goma serve");
    let mut out = String::new();
    let stdout = child.stdout.take().expect("its stdout");
    let reader = std::thread::spawn(move || {
        use std::io::BufRead;
        let mut lines = std::io::BufReader::new(stdout).lines();
        let mut seen = String::new();
        while let Some(Ok(line)) = lines.next() {
            seen.push_str(&line);
            seen.push('\n');
            if line.starts_with("participant 0") {
                break;
            }
        }
        seen
    });
    for _ in 0..300 {
        if reader.is_finished() {
            break;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    if reader.is_finished() {
        out = reader.join().expect("the reader");
    }
    let _ = Command::new("kill").arg("-TERM").arg(child.id().to_string()).status();
    let status = child.wait().expect("it stops");
    assert!(out.contains("participant 0"), "goma serve did not start: {out}");
    assert!(status.success(), "goma serve stopped with {status}");
}

/// `goma serve` on `db` as a user who cannot write it; `None` when that cannot be arranged.
fn serve_unwritable(dir: &Path, db: &Path) -> Option<Output> {
    let is_root = Command::new("id").arg("-u").output().ok().is_some_and(|o| o.stdout.starts_with(b"0\n"));
    let mut command = if is_root {
        // `nobody` must reach the binary and the folder, and must not own the file.
        let bin = dir.join("goma");
        std::fs::copy(env!("CARGO_BIN_EXE_goma"), &bin).expect("the binary copied");
        for p in [dir, bin.as_path()] {
            std::fs::set_permissions(p, std::fs::Permissions::from_mode(0o755)).expect("permissions");
        }
        std::fs::set_permissions(db, std::fs::Permissions::from_mode(0o644)).expect("permissions");
        let setpriv = ["/usr/bin/setpriv", "/bin/setpriv"].into_iter().find(|p| Path::new(p).is_file())?;
        let mut c = Command::new(setpriv);
        c.args(["--reuid=nobody", "--regid=nogroup", "--clear-groups"]).arg(bin);
        c
    } else {
        std::fs::set_permissions(db, std::fs::Permissions::from_mode(0o444)).expect("permissions");
        goma()
    };
    command.args(["serve", "--admin-token", "study-test-admin-token", "--addr", "127.0.0.1:0"]).arg("--db").arg(db);
    Some(command.stdin(Stdio::null()).output().expect("goma serve ran"))
}

#[test]
fn a_study_file_the_server_cannot_write_is_refused_before_any_link() {
    let dir = temp("study-read-only");
    let db = dir.join("study.sqlite");
    make_study(&db);
    let Some(out) = serve_unwritable(&dir, &db) else {
        eprintln!("skipped: running as root without setpriv, no user who cannot write the file");
        return;
    };
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert_eq!(out.status.code(), Some(2), "stdout: {stdout}\nstderr: {stderr}");
    assert!(!stdout.contains("participant") && !stdout.contains("/p/"), "a link was printed: {stdout}");
    assert!(stderr.contains(&db.display().to_string()), "the file is not named: {stderr}");
    assert!(stderr.contains("cannot be written") && stderr.contains("read-only"), "no reason: {stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}
