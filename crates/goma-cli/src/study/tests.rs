//! The study server from outside, in-process: a real server on 127.0.0.1 with a real SQLite
//! file, spoken to over TCP. Slow clients, foreign hosts, exact refusals, a step that panics
//! (the test-only hook of `session::tests`), one replay for many readers, and a translator that
//! sleeps. Every test stops its server; every socket has a timeout.

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use serde_json::{json, Value};

use super::db::{self, Db};
use super::design::{Design, PartFile, StudyFile};
use super::translator::{ModelFile, Translator};
use super::{add_participant, listen, origin, server, session};

/// A server running on its own thread until dropped.
struct Running {
    addr: SocketAddr,
    app: Arc<server::App>,
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
    dir: TempDir,
}

/// A folder removed when dropped.
struct TempDir(std::path::PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn design(domain: &str, methods: &[&str]) -> StudyFile {
    let mut file = StudyFile::paper();
    file.part = vec![PartFile {
        domain: domain.into(),
        methods: methods.iter().map(|m| (*m).to_string()).collect(),
        scenarios: Vec::new(),
        path: None,
    }];
    file
}

impl Running {
    fn start(file: &StudyFile) -> Running {
        let dir = std::env::temp_dir().join(format!("goma-study-{}-{}", std::process::id(), super::random_hex(4)));
        std::fs::create_dir_all(&dir).expect("a temp dir");
        let db = Db::open(&dir.join("study.sqlite")).expect("a study file");
        let listener = TcpListener::bind("127.0.0.1:0").expect("a loopback port");
        listener.set_nonblocking(true).expect("non-blocking");
        let addr = listener.local_addr().expect("its address");
        let app = Arc::new(server::App {
            design: Design::load(file).expect("the design"),
            db: Mutex::new(db),
            adding: Mutex::new(()),
            sessions: session::Sessions::default(),
            admin_token: "test-admin-token-0123".into(),
            translator: Translator::new(file.translator.as_ref()).expect("a translator"),
            origins: origin::Origins::new(addr, &file.allowed_hosts, file.public_origin.as_deref()).expect("hosts"),
        });
        let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
        let served = app.clone();
        let thread = std::thread::spawn(move || {
            let runtime = tokio::runtime::Builder::new_multi_thread().enable_all().build().expect("a runtime");
            runtime.block_on(async move {
                let listener = tokio::net::TcpListener::from_std(listener).expect("a tokio listener");
                let until = async {
                    let _ = stopped.await;
                };
                let serving = listen::serve(listener, server::router(served), until);
                let _ = tokio::time::timeout(Duration::from_secs(30), serving).await;
            });
            runtime.shutdown_timeout(Duration::from_secs(5));
        });
        Running { addr, app, stop: Some(stop), thread: Some(thread), dir: TempDir(dir) }
    }

    /// A new participant, consented: (token, csrf, their first trial's public id).
    fn participant(&self) -> (String, String, String) {
        let p = add_participant(&self.app.design, &self.app.db, &self.app.adding).expect("a participant");
        let trial = db::lock(&self.app.db).trials(Some(p.id)).expect("trials")[0].public_id.clone();
        let r = self.post(&format!("/api/p/{}/consent", p.token), &p.csrf, &json!({}));
        assert_eq!(r.0, 204, "{r:?}");
        (p.token, p.csrf, trial)
    }

    fn get(&self, path: &str) -> (u16, Value) {
        http(self.addr, "GET", path, &[], None)
    }

    fn post(&self, path: &str, csrf: &str, body: &Value) -> (u16, Value) {
        http(self.addr, "POST", path, &[("X-Goma-Csrf", csrf)], Some(body))
    }

    fn steps(&self) -> i64 {
        let db = db::lock(&self.app.db);
        db.trials(None).expect("trials").iter().map(|t| db.steps(t.id).expect("steps").len() as i64).sum()
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

/// One request on a fresh connection (`Host` is the server's unless `headers` name one);
/// the status and the JSON body (`Null` when it is not JSON).
fn http(addr: SocketAddr, method: &str, path: &str, headers: &[(&str, &str)], body: Option<&Value>) -> (u16, Value) {
    use std::fmt::Write as _;
    let mut s = TcpStream::connect(addr).expect("connected");
    s.set_read_timeout(Some(Duration::from_secs(60))).expect("a timeout");
    let body = body.map(Value::to_string).unwrap_or_default();
    let mut head = format!("{method} {path} HTTP/1.1\r\nConnection: close\r\nContent-Length: {}\r\n", body.len());
    if !headers.iter().any(|(k, _)| k.eq_ignore_ascii_case("host")) {
        let _ = write!(head, "Host: {addr}\r\n");
    }
    if method == "POST" {
        head += "Content-Type: application/json\r\n";
    }
    for (k, v) in headers {
        let _ = write!(head, "{k}: {v}\r\n");
    }
    s.write_all(format!("{head}\r\n{body}").as_bytes()).expect("sent");
    let mut answer = String::new();
    s.read_to_string(&mut answer).expect("an answer");
    let status = answer.split(' ').nth(1).and_then(|c| c.parse().ok()).unwrap_or(0);
    let json = answer.split_once("\r\n\r\n").and_then(|(_, b)| serde_json::from_str(b).ok()).unwrap_or(Value::Null);
    (status, json)
}

fn error(answer: &(u16, Value)) -> String {
    answer.1["error"].as_str().unwrap_or_default().to_string()
}

#[test]
fn a_connection_trickling_its_headers_is_closed_within_the_timeout_while_others_are_served() {
    let server = Running::start(&design("overcooked", &["single"]));
    let mut slow = TcpStream::connect(server.addr).expect("connected");
    slow.set_read_timeout(Some(Duration::from_millis(200))).expect("a timeout");
    let header = format!("GET /api/admin/progress HTTP/1.1\r\nHost: {}\r\nX-Slow: {}", server.addr, "a".repeat(200));
    let started = Instant::now();
    let limit = listen::HEADER_TIMEOUT + Duration::from_secs(5);
    let mut closed = None;
    for byte in header.bytes() {
        if slow.write_all(&[byte]).is_err() {
            closed = Some(started.elapsed());
            break;
        }
        let mut buf = [0u8; 64];
        match slow.read(&mut buf) {
            Err(e) if matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut) => {}
            Ok(n) if n > 0 => {}
            _ => {
                closed = Some(started.elapsed());
                break;
            }
        }
        // A normal client is served meanwhile.
        if started.elapsed().as_secs().is_multiple_of(3) {
            assert_eq!(server.get("/static/study.css").0, 200);
        }
        if started.elapsed() > limit {
            break;
        }
        std::thread::sleep(Duration::from_millis(300));
    }
    let closed = closed.expect("the trickling connection was not closed");
    assert!(closed + Duration::from_secs(1) >= listen::HEADER_TIMEOUT, "closed early: {closed:?}");
    assert!(closed <= listen::HEADER_TIMEOUT + Duration::from_secs(3), "closed late: {closed:?}");
}

#[test]
fn a_foreign_host_is_refused_before_any_handler_even_with_a_matching_origin() {
    let server = Running::start(&design("overcooked", &["single"]));
    let (token, csrf, trial) = server.participant();
    let path = format!("/api/p/{token}/trial/{trial}/step");
    let body = json!({"t": 0, "action": "stay"});
    for host in ["rebound.example", "localhost", "127.0.0.2"] {
        let with_port = format!("{host}:{}", server.addr.port());
        let origin = format!("http://{with_port}");
        let h = [("Host", with_port.as_str()), ("Origin", origin.as_str()), ("X-Goma-Csrf", csrf.as_str())];
        let r = http(server.addr, "POST", &path, &h, Some(&body));
        assert_eq!(r.0, 421, "{host}: {r:?}");
        assert!(error(&r).contains("does not answer to host"), "{r:?}");
        assert_eq!(http(server.addr, "GET", "/", &h[..1], None).0, 421, "{host}: the page too");
    }
    assert_eq!(server.steps(), 0, "nothing was stored");
    let own = format!("http://{}", server.addr);
    let r = http(server.addr, "POST", &path, &[("Origin", own.as_str()), ("X-Goma-Csrf", csrf.as_str())], Some(&body));
    assert_eq!(r.0, 200, "{r:?}");
}

#[test]
fn allowed_hosts_and_the_public_origin_are_accepted() {
    let mut file = design("overcooked", &["single"]);
    file.allowed_hosts = vec!["localhost".into()];
    file.public_origin = Some("https://study.example.org".into());
    let server = Running::start(&file);
    let (token, csrf, trial) = server.participant();
    let path = format!("/api/p/{token}/trial/{trial}/step");
    let local = format!("localhost:{}", server.addr.port());
    let cases = [
        (local.as_str(), format!("http://{local}"), 200),
        ("study.example.org", "https://study.example.org".to_string(), 200),
        ("study.example.org", "http://study.example.org".to_string(), 403),
    ];
    for (t, (host, origin, status)) in cases.into_iter().enumerate() {
        let body = json!({"t": t, "action": "stay"});
        let h = [("Host", host), ("Origin", origin.as_str()), ("X-Goma-Csrf", csrf.as_str())];
        let r = http(server.addr, "POST", &path, &h, Some(&body));
        assert_eq!(r.0, status, "{host} {origin}: {r:?}");
    }
}

#[test]
fn a_step_behind_ahead_or_not_offered_is_refused_by_name_and_nothing_is_stored() {
    let server = Running::start(&design("household", &["goma"]));
    let (token, csrf, trial) = server.participant();
    let path = format!("/api/p/{token}/trial/{trial}/step");
    for t in 0..2 {
        assert_eq!(server.post(&path, &csrf, &json!({"t": t, "action": "0"})).0, 200);
    }
    let before = server.steps();
    let behind = server.post(&path, &csrf, &json!({"t": 0, "action": "0"}));
    assert_eq!((behind.0, error(&behind).as_str()), (409, "that step was taken already"), "{behind:?}");
    let ahead = server.post(&path, &csrf, &json!({"t": 5, "action": "0"}));
    assert_eq!((ahead.0, error(&ahead).as_str()), (409, "the trial is at step 2"), "{ahead:?}");
    assert_eq!(ahead.1["state"]["t"], 2);
    let state = server.get(&format!("/api/p/{token}/trial/{trial}")).1;
    let offered: Vec<&str> =
        state["view"]["actions"].as_array().expect("actions").iter().filter_map(|a| a["action"].as_str()).collect();
    let unoffered = (1..20_000).map(|i| i.to_string()).find(|a| !offered.contains(&a.as_str())).expect("one");
    let r = server.post(&path, &csrf, &json!({"t": 2, "action": unoffered}));
    assert_eq!(r.0, 422, "{r:?}");
    assert!(error(&r).contains(&format!("action \"{unoffered}\" is not offered now")), "{r:?}");
    assert_eq!(server.steps(), before, "the step table is unchanged");
}

#[test]
fn a_step_that_panics_answers_500_without_its_text_and_the_trial_then_plays_on() {
    let server = Running::start(&design("household", &["goma"]));
    let (token, csrf, trial) = server.participant();
    let path = format!("/api/p/{token}/trial/{trial}/step");
    assert_eq!(server.post(&path, &csrf, &json!({"t": 0, "action": "0"})).0, 200);
    *session::tests::PANIC_NEXT_STEP.lock().expect("the hook") = Some(trial.clone());
    let r = server.post(&path, &csrf, &json!({"t": 1, "action": "0"}));
    assert_eq!(r.0, 500, "{r:?}");
    assert!(error(&r).starts_with("internal error "), "{r:?}");
    assert!(!r.1.to_string().contains("hook") && !r.1.to_string().contains("panic"), "{r:?}");
    assert_eq!(server.steps(), 1, "the panicked step was not stored");
    for t in 1..4u64 {
        let r = server.post(&path, &csrf, &json!({"t": t, "action": "0"}));
        assert_eq!((r.0, r.1["t"].as_u64()), (200, Some(t + 1)), "{r:?}");
    }
}

#[test]
fn twenty_parallel_reads_of_a_finished_trial_replay_it_once() {
    let server = Running::start(&design("overcooked", &["single"]));
    let (token, csrf, trial) = server.participant();
    let path = format!("/api/p/{token}/trial/{trial}");
    let mut t = 0;
    loop {
        let r = server.post(&format!("{path}/step"), &csrf, &json!({"t": t, "action": "stay"}));
        assert_eq!(r.0, 200, "{r:?}");
        t += 1;
        if r.1["done"] == true {
            break;
        }
    }
    // As after a restart: nothing in memory.
    let id = db::lock(&server.app.db).trials(None).expect("trials")[0].id;
    server.app.sessions.drop_trial(id);
    let replays = server.app.sessions.replays();
    let readers: Vec<_> = (0..20)
        .map(|_| {
            let (addr, path) = (server.addr, path.clone());
            std::thread::spawn(move || http(addr, "GET", &path, &[], None))
        })
        .collect();
    for r in readers {
        let r = r.join().expect("a reader");
        assert_eq!((r.0, r.1["done"].as_bool(), r.1["t"].as_u64()), (200, Some(true), Some(t)), "{r:?}");
    }
    assert_eq!(server.app.sessions.replays() - replays, 1, "one replay for twenty readers");
    // Rated, it leaves memory, and is not replayed when read.
    let ratings = json!({"helpful": 4, "understands": 4, "useful": 4, "too_much": 4});
    assert_eq!(server.post(&format!("{path}/rating"), &csrf, &ratings).0, 204);
    assert_eq!(server.get(&path).0, 409);
    assert_eq!(server.app.sessions.in_memory(), 0);
    assert_eq!(server.app.sessions.replays() - replays, 1);
}

/// A chat model on loopback that takes `delay` to answer `none` (at most `calls` calls).
fn sleeping_model(delay: Duration, calls: usize) -> String {
    let listener = TcpListener::bind("127.0.0.1:0").expect("a loopback port");
    let url = format!("http://{}/v1", listener.local_addr().expect("its address"));
    std::thread::spawn(move || {
        for stream in listener.incoming().take(calls).flatten() {
            std::thread::spawn(move || {
                let mut stream = stream;
                let _ = stream.set_read_timeout(Some(Duration::from_secs(5)));
                let mut buf = vec![0u8; 65536];
                let _ = stream.read(&mut buf);
                std::thread::sleep(delay);
                let body = json!({"choices": [{"message": {"role": "assistant", "content": "none"}}]}).to_string();
                let answer = format!(
                    "HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
                    body.len()
                );
                let _ = stream.write_all(answer.as_bytes());
            });
        }
    });
    url
}

/// The 99th percentile of `ms`.
fn p99(mut ms: Vec<f64>) -> f64 {
    ms.sort_by(f64::total_cmp);
    ms[((ms.len() as f64 * 0.99).ceil() as usize).clamp(1, ms.len()) - 1]
}

/// `n` steps of a trial, each one's milliseconds.
fn timed_steps(server: &Running, (token, csrf, trial): &(String, String, String), from: u32, n: u32) -> Vec<f64> {
    let path = format!("/api/p/{token}/trial/{trial}/step");
    (from..from + n)
        .map(|t| {
            let clock = Instant::now();
            let r = server.post(&path, csrf, &json!({"t": t, "action": "stay"}));
            assert_eq!(r.0, 200, "{r:?}");
            clock.elapsed().as_secs_f64() * 1e3
        })
        .collect()
}

#[test]
fn with_a_translator_that_sleeps_other_participants_steps_keep_their_p99() {
    let mut file = design("overcooked", &["no-comm"]);
    let delay = Duration::from_secs(5);
    let base_url = sleeping_model(delay, 200);
    file.translator = Some(ModelFile { base_url, model: "slow".into(), api_key_env: None, timeout_secs: 20.0 });
    let server = Running::start(&file);
    let (chatter, other) = (server.participant(), server.participant());
    let baseline = p99(timed_steps(&server, &other, 0, 30));
    // The chatter sends 40 messages at once that the templates do not understand: each asks the
    // sleeping model.
    let chat = format!("/api/p/{}/trial/{}/chat", chatter.0, chatter.2);
    let started = Instant::now();
    let senders: Vec<_> = (0..40)
        .map(|_| {
            let (addr, path, csrf) = (server.addr, chat.clone(), chatter.1.clone());
            let body = json!({"text": "qwerty zxcvb uiop"});
            std::thread::spawn(move || http(addr, "POST", &path, &[("X-Goma-Csrf", csrf.as_str())], Some(&body)))
        })
        .collect();
    std::thread::sleep(Duration::from_millis(300));
    let loaded = p99(timed_steps(&server, &other, 30, 30));
    let overlapped = senders.iter().any(|s| !s.is_finished());
    for s in senders {
        assert_eq!(s.join().expect("a sender").0, 422, "not understood, by the templates nor the model");
    }
    eprintln!("p99 of another participant's steps: {baseline:.1} ms alone, {loaded:.1} ms while a model sleeps");
    assert!(overlapped, "the steps were measured while the model slept ({:?})", started.elapsed());
    assert!(loaded <= (baseline * 4.0).max(baseline + 500.0), "p99 {loaded:.1} ms against {baseline:.1} ms alone");
}

#[test]
fn a_write_the_file_refuses_is_503_in_our_words_and_the_trial_then_plays_on() {
    let server = Running::start(&design("overcooked", &["single"]));
    let (token, csrf, trial) = server.participant();
    let path = format!("/api/p/{token}/trial/{trial}/step");
    // Another program holds the file locked for longer than the server waits (5 s).
    let other = rusqlite::Connection::open(server.dir.0.join("study.sqlite")).expect("a second connection");
    other.execute_batch("BEGIN EXCLUSIVE").expect("an exclusive lock");
    let r = server.post(&path, &csrf, &json!({"t": 0, "action": "stay"}));
    other.execute_batch("ROLLBACK").expect("released");
    assert_eq!(r.0, 503, "{r:?}");
    assert!(error(&r).starts_with("the study's file cannot be written now"), "{r:?}");
    assert!(!error(&r).contains("locked") && !error(&r).contains("SQL"), "SQLite's text: {r:?}");
    assert_eq!(server.steps(), 0);
    let r = server.post(&path, &csrf, &json!({"t": 0, "action": "stay"}));
    assert_eq!((r.0, r.1["t"].as_u64()), (200, Some(1)), "{r:?}");
}

#[test]
fn a_body_that_does_not_arrive_is_refused_at_its_timeout() {
    let server = Running::start(&design("overcooked", &["single"]));
    let (token, csrf, trial) = server.participant();
    let mut s = TcpStream::connect(server.addr).expect("connected");
    s.set_read_timeout(Some(listen::BODY_TIMEOUT + Duration::from_secs(10))).expect("a timeout");
    let head = format!(
        "POST /api/p/{token}/trial/{trial}/step HTTP/1.1\r\nHost: {}\r\nContent-Type: application/json\r\n\
         X-Goma-Csrf: {csrf}\r\nContent-Length: 100\r\n\r\n{{\"t\": 0,",
        server.addr
    );
    let started = Instant::now();
    s.write_all(head.as_bytes()).expect("sent");
    let mut answer = String::new();
    let _ = s.read_to_string(&mut answer);
    let took = started.elapsed();
    assert!(answer.starts_with("HTTP/1.1 408"), "{answer}");
    assert!(
        took + Duration::from_secs(1) >= listen::BODY_TIMEOUT && took <= listen::BODY_TIMEOUT + Duration::from_secs(3),
        "{took:?}"
    );
    assert_eq!(server.steps(), 0);
}

#[test]
fn at_most_max_connections_are_open_and_the_next_is_served_when_one_closes() {
    let server = Running::start(&design("overcooked", &["single"]));
    let idle: Vec<TcpStream> =
        (0..listen::MAX_CONNECTIONS).map(|_| TcpStream::connect(server.addr).expect("connected")).collect();
    std::thread::sleep(Duration::from_millis(500));
    // One more connects (the kernel queues it) but is not served while all are open.
    let (addr, started) = (server.addr, Instant::now());
    let waiting = std::thread::spawn(move || (http(addr, "GET", "/static/study.css", &[], None).0, started.elapsed()));
    std::thread::sleep(Duration::from_secs(2));
    assert!(!waiting.is_finished(), "a connection beyond the bound was served");
    drop(idle);
    let (status, took) = waiting.join().expect("the waiting client");
    assert_eq!(status, 200);
    assert!(took < listen::HEADER_TIMEOUT, "served once the others closed ({took:?})");
}

#[test]
fn an_idle_trial_is_evicted_and_replayed_when_asked_again() {
    let server = Running::start(&design("overcooked", &["single"]));
    let (token, csrf, trial) = server.participant();
    let path = format!("/api/p/{token}/trial/{trial}");
    assert_eq!(server.post(&format!("{path}/step"), &csrf, &json!({"t": 0, "action": "stay"})).0, 200);
    server.app.sessions.evict_idle(Duration::from_secs(3600));
    assert_eq!(server.app.sessions.in_memory(), 1, "not idle long enough");
    let replays = server.app.sessions.replays();
    server.app.sessions.evict_idle(Duration::ZERO);
    assert_eq!(server.app.sessions.in_memory(), 0);
    let r = server.get(&path);
    assert_eq!((r.0, r.1["t"].as_u64()), (200, Some(1)), "{r:?}");
    assert_eq!(server.app.sessions.replays() - replays, 1);
}
