//! The human study: `goma serve` (people play goma's assistants in a browser, chat with them and
//! rate them; everything kept in one SQLite file) and `goma study export` (that file in the
//! formats of `goma eval`). See `docs/study.md`.
//!
//! `design` (the parts and the counterbalanced trials), `db` (the SQLite file), `session` (the
//! trials in memory, replayed from the file after a restart), `server` (the HTTP routes),
//! `origin` (the hosts and origins it answers), `listen` (its connections, bounded in number and
//! time), `report` (records, ratings, `summary.json`), `translator` (templates, or an
//! OpenAI-compatible model), `pages` (the HTML/JS/CSS).

mod db;
mod design;
mod listen;
mod origin;
mod pages;
mod report;
mod server;
mod session;
#[cfg(test)]
mod tests;
mod translator;

use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use anyhow::{Context, Result};

use db::{Db, Participant};
use design::{Design, StudyFile};

/// Arguments of `goma serve`.
#[derive(clap::Args)]
pub struct ServeArgs {
    /// The study's SQLite file (created when missing; a study resumes from it).
    #[arg(long, default_value = "study.sqlite")]
    pub db: PathBuf,
    /// Where to listen (port 0: any free port, printed).
    #[arg(long, default_value = "127.0.0.1:8080")]
    pub addr: SocketAddr,
    /// The study's design, TOML (default: the paper's: household, five assistants).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// The researcher's token for /admin (default: the config's `admin_token`, else a random one,
    /// printed).
    #[arg(long)]
    pub admin_token: Option<String>,
    /// Participant links to create at start (added to those the file has).
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u32).range(0..=1000))]
    pub participants: u32,
}

/// `goma study …`.
#[derive(clap::Subcommand)]
pub enum StudyCommand {
    /// Write a study's episodes.jsonl, ratings.csv and summary.json (domain `human`, the formats
    /// of `goma eval`; `goma plot DIR` draws them, ratings included).
    Export {
        /// The study's SQLite file.
        #[arg(long)]
        db: PathBuf,
        /// The folder to write.
        #[arg(long)]
        out: PathBuf,
        /// The study's design (for the methods' order; default: the paper's).
        #[arg(long)]
        config: Option<PathBuf>,
    },
}

/// `n` random bytes as hex (the operating system's random source).
pub fn random_hex(n: usize) -> String {
    let mut bytes = vec![0u8; n];
    getrandom::fill(&mut bytes).expect("the operating system's random source");
    bytes.iter().fold(String::with_capacity(2 * n), |mut s, b| {
        use std::fmt::Write;
        let _ = write!(s, "{b:02x}");
        s
    })
}

/// A new participant with its trials. The trials' starts are built outside the database's lock
/// (`adding` keeps two additions from taking one number).
pub fn add_participant(design: &Design, db: &Mutex<Db>, adding: &Mutex<()>) -> Result<Participant> {
    let _one_at_a_time = adding.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let number = db::lock(db).next_number()?;
    // A trial's seed is the episode seed its start gives (what a replay checks it against).
    let plans = design
        .trials_of(number)
        .into_iter()
        .map(|plan| {
            let seed = design.live(&plan)?.record().seed;
            Ok((plan, seed, server::trial_id()))
        })
        .collect::<Result<Vec<_>>>()?;
    db::lock(db).add_participant(number, &random_hex(16), &random_hex(16), &plans)
}

fn load_design(config: Option<&std::path::Path>) -> Result<(StudyFile, Design)> {
    let file = config.map_or_else(|| Ok(StudyFile::paper()), StudyFile::read)?;
    let design = Design::load(&file).context("the study design")?;
    Ok((file, design))
}

/// `goma study export`.
pub fn export(cmd: &StudyCommand) -> Result<PathBuf> {
    let StudyCommand::Export { db, out, config } = cmd;
    if !db.is_file() {
        anyhow::bail!("{}: no such study database", db.display());
    }
    let (file, design) = load_design(config.as_deref())?;
    let db = Db::open(db)?;
    let export = report::Export::of(&db, &design.methods(), file.seed)?;
    export.write(out)?;
    Ok(out.clone())
}

/// `goma serve`: until SIGINT or SIGTERM (requests in flight finish first).
pub fn serve(args: &ServeArgs) -> Result<()> {
    let (file, design) = load_design(args.config.as_deref())?;
    let db = Db::open_writable(&args.db)?;
    let (db, adding) = (Mutex::new(db), Mutex::new(()));
    for _ in 0..args.participants {
        add_participant(&design, &db, &adding)?;
    }
    let admin_token = args.admin_token.clone().or_else(|| file.admin_token.clone()).unwrap_or_else(|| random_hex(16));
    check_token(&admin_token)?;
    let translator = translator::Translator::new(file.translator.as_ref())?;
    // The hosts are checked before anything listens (the address is known once bound).
    origin::Origins::new(args.addr, &file.allowed_hosts, file.public_origin.as_deref())?;
    let runtime =
        tokio::runtime::Builder::new_multi_thread().enable_all().build().context("cannot start the server")?;
    runtime.block_on(async {
        let listener = tokio::net::TcpListener::bind(args.addr)
            .await
            .with_context(|| format!("cannot listen on {}", args.addr))?;
        let addr = listener.local_addr()?;
        let origins = origin::Origins::new(addr, &file.allowed_hosts, file.public_origin.as_deref())?;
        let sessions = session::Sessions::default();
        let app = server::App { design, db, adding, sessions, admin_token, translator, origins };
        listen(listener, Arc::new(app), args.admin_token.is_none()).await
    })
}

async fn listen(listener: tokio::net::TcpListener, app: Arc<server::App>, show_token: bool) -> Result<()> {
    let addr = listener.local_addr()?;
    if !addr.ip().is_loopback() {
        eprintln!("warning: listening on {addr}, reachable from other machines");
    }
    announce(&app, addr, show_token)?;
    let stop = Arc::new(tokio::sync::Notify::new());
    let signalled = stop.clone();
    let shutdown = async move {
        stopped().await;
        signalled.notify_one();
    };
    let evicting = tokio::spawn(evict_idle_trials(app.clone()));
    let serving = listen::serve(listener, server::router(app), shutdown);
    // Requests in flight get `GRACE` to finish; a client that never finishes sending does not
    // keep the server up.
    let deadline = async {
        stop.notified().await;
        tokio::time::sleep(GRACE).await;
    };
    tokio::select! {
        () = serving => {}
        () = deadline => eprintln!("stopping: requests still open after {} s are dropped", GRACE.as_secs()),
    }
    evicting.abort();
    eprintln!("stopped");
    Ok(())
}

/// Every minute, forget the trials nobody asked for in [`session::IDLE`] (replayed when asked
/// again).
async fn evict_idle_trials(app: Arc<server::App>) {
    loop {
        tokio::time::sleep(std::time::Duration::from_secs(60)).await;
        app.sessions.evict_idle(session::IDLE);
    }
}

/// A researcher's token is 12 to 256 visible ASCII characters: a short one is guessed, and an
/// empty one would open the researcher's API to `Authorization: Bearer ` alone.
fn check_token(token: &str) -> Result<()> {
    if !(12..=256).contains(&token.len()) || !token.bytes().all(|b| b.is_ascii_graphic()) {
        anyhow::bail!("the admin token must be 12 to 256 visible ASCII characters (no spaces)");
    }
    Ok(())
}

/// How long requests in flight have to finish once the server is told to stop.
const GRACE: std::time::Duration = std::time::Duration::from_secs(10);

/// Print where the study is, the participants' links, and (when it was not given) the token.
fn announce(app: &server::App, addr: SocketAddr, show_token: bool) -> Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let base = app.origins.base();
    writeln!(out, "listening on http://{addr}")?;
    writeln!(out, "researcher: {base}/admin")?;
    if show_token {
        writeln!(out, "admin token: {}", app.admin_token)?;
    }
    for p in db::lock(&app.db).participants()? {
        writeln!(out, "participant {}: {base}/p/{}", p.number, p.token)?;
    }
    Ok(out.flush()?)
}

/// SIGINT or SIGTERM.
async fn stopped() {
    use tokio::signal::unix::{signal, SignalKind};
    let (Ok(mut term), Ok(mut int)) = (signal(SignalKind::terminate()), signal(SignalKind::interrupt())) else {
        return std::future::pending().await;
    };
    tokio::select! {
        _ = term.recv() => {}
        _ = int.recv() => {}
    }
    eprintln!("stopping: finishing the requests in flight");
}
