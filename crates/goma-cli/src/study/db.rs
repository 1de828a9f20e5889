//! The study's SQLite file: WAL mode, a versioned schema migrated on open (`PRAGMA
//! user_version`), every write one transaction, every value bound as a parameter (no SQL is ever
//! built from input).

use std::path::Path;
use std::sync::{Mutex, MutexGuard, PoisonError};

use anyhow::{bail, Context, Result};
use rusqlite::{params, Connection, OptionalExtension, Transaction};

use super::design::TrialPlan;
use goma_envs::study::ratings::Scores;

/// The schema, one migration per version (version `k + 1` is `MIGRATIONS[k]`).
const MIGRATIONS: &[&str] = &[r"
CREATE TABLE participants (
    id INTEGER PRIMARY KEY,
    number INTEGER NOT NULL UNIQUE,
    token TEXT NOT NULL UNIQUE,
    csrf TEXT NOT NULL,
    created TEXT NOT NULL,
    consented TEXT
);
CREATE TABLE trials (
    id INTEGER PRIMARY KEY,
    public_id TEXT NOT NULL UNIQUE,
    participant INTEGER NOT NULL REFERENCES participants(id),
    position INTEGER NOT NULL,
    part INTEGER NOT NULL,
    domain TEXT NOT NULL,
    scenario TEXT NOT NULL,
    method TEXT NOT NULL,
    run INTEGER NOT NULL,
    seed INTEGER NOT NULL,
    label TEXT NOT NULL,
    started TEXT,
    finished TEXT,
    record TEXT,
    UNIQUE (participant, position)
);
CREATE TABLE steps (
    trial INTEGER NOT NULL REFERENCES trials(id),
    t INTEGER NOT NULL,
    human_action TEXT NOT NULL,
    assistant_action TEXT NOT NULL,
    human_error TEXT,
    assistant_error TEXT,
    view TEXT NOT NULL,
    ms REAL NOT NULL,
    at TEXT NOT NULL,
    PRIMARY KEY (trial, t)
);
CREATE TABLE messages (
    id INTEGER PRIMARY KEY,
    trial INTEGER NOT NULL REFERENCES trials(id),
    t INTEGER NOT NULL,
    sender TEXT NOT NULL CHECK (sender IN ('participant', 'assistant')),
    text TEXT NOT NULL,
    symbolic TEXT NOT NULL,
    heard_at INTEGER,
    at TEXT NOT NULL
);
CREATE INDEX messages_of_trial ON messages (trial, id);
CREATE TABLE ratings (
    trial INTEGER PRIMARY KEY REFERENCES trials(id),
    helpful INTEGER NOT NULL CHECK (helpful BETWEEN 1 AND 7),
    understands INTEGER NOT NULL CHECK (understands BETWEEN 1 AND 7),
    useful INTEGER NOT NULL CHECK (useful BETWEEN 1 AND 7),
    too_much INTEGER NOT NULL CHECK (too_much BETWEEN 1 AND 7),
    at TEXT NOT NULL
);
"];

/// The open database.
pub struct Db {
    conn: Connection,
}

/// The database behind its lock. A handler that panicked while holding it left no transaction
/// open (a dropped transaction rolls back), so the lock is taken whatever happened.
pub fn lock(db: &Mutex<Db>) -> MutexGuard<'_, Db> {
    db.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Why a write was refused, in a participant's and a researcher's words.
fn reason(e: &anyhow::Error) -> &'static str {
    use rusqlite::ErrorCode as C;
    let code =
        e.chain().filter_map(|c| c.downcast_ref::<rusqlite::Error>()).find_map(rusqlite::Error::sqlite_error_code);
    match code {
        Some(C::ReadOnly | C::PermissionDenied) => {
            "it is read-only for this user (the file, or the folder that holds it)"
        }
        Some(C::CannotOpen) => "it cannot be opened for writing (check the file's and its folder's permissions)",
        Some(C::DiskFull) => "the disk is full",
        Some(C::DatabaseBusy | C::DatabaseLocked) => "another program holds it locked",
        _ => "a test write failed",
    }
}

/// Whether `e` is a write the file refused (read-only, full, gone, locked by another program):
/// a condition of the machine, not a bug of the server.
pub fn is_unwritable(e: &anyhow::Error) -> bool {
    use rusqlite::ErrorCode as C;
    e.chain().filter_map(|c| c.downcast_ref::<rusqlite::Error>()).any(|r| {
        matches!(
            r.sqlite_error_code(),
            Some(
                C::ReadOnly
                    | C::DiskFull
                    | C::SystemIoFailure
                    | C::CannotOpen
                    | C::DatabaseBusy
                    | C::DatabaseLocked
                    | C::PermissionDenied
            )
        )
    })
}

/// A participant.
#[derive(Debug, Clone)]
pub struct Participant {
    /// Row id.
    pub id: i64,
    /// Order of creation (0 first): the Latin square's row and block.
    pub number: u32,
    /// The link's secret.
    pub token: String,
    /// The CSRF value its pages send back.
    pub csrf: String,
    /// Whether it has consented.
    pub consented: bool,
}

/// A trial, as stored.
#[derive(Debug, Clone)]
pub struct Trial {
    /// Row id.
    pub id: i64,
    /// The id its URLs name (random).
    pub public_id: String,
    /// Its participant's row id.
    pub participant: i64,
    /// What the design assigned.
    pub plan: TrialPlan,
    /// The episode seed.
    pub seed: u64,
    /// How the participant sees the assistant (`Assistant A`).
    pub label: String,
    /// The record (JSON) once over.
    pub record: Option<String>,
    /// Whether it is rated.
    pub rated: bool,
}

/// A stored step, for replaying a trial.
#[derive(Debug, Clone)]
pub struct Step {
    /// Its index.
    pub t: u32,
    /// The participant's action, as the trial named it.
    pub action: String,
    /// The assistant's action, as text (checked on replay).
    pub assistant_action: String,
}

/// Who sent a chat message (the `sender` column: `participant` or `assistant`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sender {
    /// The person in the human's seat.
    Participant,
    /// The assistant.
    Assistant,
}

impl rusqlite::types::FromSql for Sender {
    fn column_result(value: rusqlite::types::ValueRef<'_>) -> rusqlite::types::FromSqlResult<Self> {
        match value.as_str()? {
            "participant" => Ok(Sender::Participant),
            "assistant" => Ok(Sender::Assistant),
            _ => Err(rusqlite::types::FromSqlError::InvalidType),
        }
    }
}

/// A chat message.
#[derive(Debug, Clone)]
pub struct Message {
    /// Row id.
    pub id: i64,
    /// The step it was sent at.
    pub t: u32,
    /// Who sent it.
    pub sender: Sender,
    /// As typed or shown.
    pub text: String,
    /// Its symbolic messages.
    pub symbolic: Vec<String>,
    /// The step at which the assistant heard it (participant messages; `None`: pending).
    pub heard_at: Option<u32>,
}

/// A step to store: what happened, what the participant was shown, and the messages.
pub struct NewStep<'a> {
    /// The step.
    pub step: &'a goma_envs::study::live::LiveStep,
    /// The participant's action as given.
    pub action: &'a str,
    /// The view the participant chose it in (JSON).
    pub view: &'a str,
    /// Milliseconds the step took.
    pub ms: f64,
    /// Participant messages heard at this step.
    pub heard: &'a [i64],
    /// The record, when the trial ended with this step.
    pub record: Option<&'a str>,
}

/// Now, as RFC 3339 UTC with milliseconds.
fn now(tx: &Connection) -> rusqlite::Result<String> {
    tx.query_row("SELECT strftime('%Y-%m-%dT%H:%M:%fZ', 'now')", [], |r| r.get(0))
}

impl Db {
    /// Open (or create) the study file at `path` and migrate it to the current schema.
    pub fn open(path: &Path) -> Result<Db> {
        let conn =
            Connection::open(path).with_context(|| format!("{}: cannot open the study database", path.display()))?;
        let ctx = || format!("{}: cannot set up the study database", path.display());
        conn.pragma_update(None, "journal_mode", "WAL").with_context(ctx)?;
        conn.pragma_update(None, "synchronous", "NORMAL").with_context(ctx)?;
        conn.pragma_update(None, "foreign_keys", "ON").with_context(ctx)?;
        conn.busy_timeout(std::time::Duration::from_secs(5)).with_context(ctx)?;
        let mut db = Db { conn };
        db.migrate().with_context(ctx)?;
        Ok(db)
    }

    /// Open the study file for serving: it must be writable by this process (open read-only, on
    /// a read-only folder or disk, or not writable by this user: refused with the reason, in our
    /// words). One write that changes nothing (the schema version set to itself) proves it.
    pub fn open_writable(path: &Path) -> Result<Db> {
        let refused = |why: &str| anyhow::anyhow!("{}: the study's file cannot be written: {why}", path.display());
        let mut db = Db::open(path).map_err(|e| if is_unwritable(&e) { refused(reason(&e)) } else { e })?;
        if db.conn.is_readonly(rusqlite::MAIN_DB)? {
            return Err(refused("it is read-only for this user"));
        }
        let tx = db.conn.transaction()?;
        let version: i64 = tx.query_row("PRAGMA user_version", [], |r| r.get(0))?;
        let written = tx.pragma_update(None, "user_version", version).and_then(|()| tx.commit());
        written.map_err(|e| refused(reason(&e.into())))?;
        Ok(db)
    }

    fn migrate(&mut self) -> Result<()> {
        let tx = self.conn.transaction()?;
        let version: i64 = tx.query_row("PRAGMA user_version", [], |r| r.get(0))?;
        let version = usize::try_from(version).unwrap_or(usize::MAX);
        if version > MIGRATIONS.len() {
            bail!("the file's schema is version {version}, newer than this goma's ({})", MIGRATIONS.len());
        }
        for (k, sql) in MIGRATIONS.iter().enumerate().skip(version) {
            tx.execute_batch(sql)?;
            tx.pragma_update(None, "user_version", k as i64 + 1)?;
        }
        Ok(tx.commit()?)
    }

    /// The number the next participant gets.
    pub fn next_number(&self) -> Result<u32> {
        Ok(self.conn.query_row("SELECT COALESCE(MAX(number) + 1, 0) FROM participants", [], |r| r.get(0))?)
    }

    /// Participant `number` (from [`Db::next_number`]) with `token` and `csrf`, and its trials,
    /// each with its seed and random public id; all in one transaction.
    pub fn add_participant(
        &mut self,
        number: u32,
        token: &str,
        csrf: &str,
        trials: &[(TrialPlan, u64, String)],
    ) -> Result<Participant> {
        let tx = self.conn.transaction()?;
        let at = now(&tx)?;
        tx.execute(
            "INSERT INTO participants (number, token, csrf, created) VALUES (?1, ?2, ?3, ?4)",
            params![number, token, csrf, at],
        )?;
        let id = tx.last_insert_rowid();
        for (plan, seed, public_id) in trials {
            insert_trial(&tx, id, plan, *seed, public_id)?;
        }
        tx.commit()?;
        Ok(Participant { id, number, token: token.into(), csrf: csrf.into(), consented: false })
    }

    /// The participant whose link has `token`.
    pub fn participant(&self, token: &str) -> Result<Option<Participant>> {
        let sql = format!("SELECT {PARTICIPANT} FROM participants WHERE token = ?1");
        Ok(self.conn.query_row(&sql, [token], participant_row).optional()?)
    }

    /// Every participant, in order.
    pub fn participants(&self) -> Result<Vec<Participant>> {
        let mut q = self.conn.prepare(&format!("SELECT {PARTICIPANT} FROM participants ORDER BY number"))?;
        let rows = q.query_map([], participant_row)?;
        Ok(rows.collect::<rusqlite::Result<_>>()?)
    }

    /// Record the participant's consent (once).
    pub fn consent(&mut self, participant: i64) -> Result<()> {
        let tx = self.conn.transaction()?;
        let at = now(&tx)?;
        tx.execute(
            "UPDATE participants SET consented = ?2 WHERE id = ?1 AND consented IS NULL",
            params![participant, at],
        )?;
        Ok(tx.commit()?)
    }

    /// The participant's trials, in order (every participant's with `None`).
    pub fn trials(&self, participant: Option<i64>) -> Result<Vec<Trial>> {
        let mut q = self.conn.prepare(
            "SELECT t.id, t.public_id, t.participant, t.position, t.part, t.domain, t.scenario, t.method, t.run,
                    t.seed, t.label, t.record, r.trial IS NOT NULL
             FROM trials t LEFT JOIN ratings r ON r.trial = t.id
             WHERE ?1 IS NULL OR t.participant = ?1 ORDER BY t.participant, t.position",
        )?;
        let rows = q.query_map([participant], |r| {
            let seed: i64 = r.get(9)?;
            Ok(Trial {
                id: r.get(0)?,
                public_id: r.get(1)?,
                participant: r.get(2)?,
                plan: TrialPlan {
                    position: r.get(3)?,
                    part: r.get::<_, i64>(4)? as usize,
                    domain: r.get(5)?,
                    scenario: r.get(6)?,
                    method: r.get(7)?,
                    run: r.get(8)?,
                },
                seed: seed as u64,
                label: r.get(10)?,
                record: r.get(11)?,
                rated: r.get(12)?,
            })
        })?;
        Ok(rows.collect::<rusqlite::Result<_>>()?)
    }

    /// The steps of trial `trial`, in order.
    pub fn steps(&self, trial: i64) -> Result<Vec<Step>> {
        let mut q =
            self.conn.prepare("SELECT t, human_action, assistant_action FROM steps WHERE trial = ?1 ORDER BY t")?;
        let rows =
            q.query_map([trial], |r| Ok(Step { t: r.get(0)?, action: r.get(1)?, assistant_action: r.get(2)? }))?;
        Ok(rows.collect::<rusqlite::Result<_>>()?)
    }

    /// The chat of trial `trial`, in order.
    pub fn messages(&self, trial: i64) -> Result<Vec<Message>> {
        let mut q = self
            .conn
            .prepare("SELECT id, t, sender, text, symbolic, heard_at FROM messages WHERE trial = ?1 ORDER BY id")?;
        let rows = q.query_map([trial], |r| {
            let symbolic: String = r.get(4)?;
            Ok(Message {
                id: r.get(0)?,
                t: r.get(1)?,
                sender: r.get(2)?,
                text: r.get(3)?,
                symbolic: serde_json::from_str(&symbolic).unwrap_or_default(),
                heard_at: r.get(5)?,
            })
        })?;
        Ok(rows.collect::<rusqlite::Result<_>>()?)
    }

    /// A participant's chat message at step `t`, to be heard at its next step.
    pub fn add_chat(&mut self, trial: i64, t: u32, text: &str, symbolic: &[String]) -> Result<()> {
        let tx = self.conn.transaction()?;
        let at = now(&tx)?;
        tx.execute(
            "INSERT INTO messages (trial, t, sender, text, symbolic, at) VALUES (?1, ?2, 'participant', ?3, ?4, ?5)",
            params![trial, t, text, serde_json::to_string(symbolic)?, at],
        )?;
        Ok(tx.commit()?)
    }

    /// Store a step of trial `trial`: the step, the participant messages it delivered, the
    /// assistant's messages (their row ids returned, in order), and the record when it ended the
    /// trial. One transaction.
    pub fn add_step(&mut self, trial: i64, new: &NewStep<'_>) -> Result<Vec<i64>> {
        let tx = self.conn.transaction()?;
        let at = now(&tx)?;
        let s = new.step;
        tx.execute(
            "INSERT INTO steps (trial, t, human_action, assistant_action, human_error, assistant_error, view, ms, at)
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)",
            params![trial, s.t, new.action, s.assistant_action, s.human_error, s.assistant_error, new.view, new.ms, at],
        )?;
        tx.execute("UPDATE trials SET started = COALESCE(started, ?2) WHERE id = ?1", params![trial, at])?;
        for id in new.heard {
            tx.execute("UPDATE messages SET heard_at = ?3 WHERE id = ?1 AND trial = ?2", params![id, trial, s.t])?;
        }
        let mut said_ids = Vec::new();
        for said in &s.assistant_says {
            tx.execute(
                "INSERT INTO messages (trial, t, sender, text, symbolic, heard_at, at)
                 VALUES (?1, ?2, 'assistant', ?3, ?4, ?2, ?5)",
                params![trial, s.t, said.text, serde_json::to_string(&[&said.symbolic])?, at],
            )?;
            said_ids.push(tx.last_insert_rowid());
        }
        if let Some(record) = new.record {
            tx.execute("UPDATE trials SET finished = ?2, record = ?3 WHERE id = ?1", params![trial, at, record])?;
        }
        tx.commit()?;
        Ok(said_ids)
    }

    /// The assistant's message `id` as the translator's model said it (the template's sentence
    /// was stored with the step).
    pub fn reword(&mut self, id: i64, text: &str) -> Result<()> {
        self.conn.execute("UPDATE messages SET text = ?2 WHERE id = ?1 AND sender = 'assistant'", params![id, text])?;
        Ok(())
    }

    /// Store the ratings of trial `trial`; `false` when it was rated already (nothing changed).
    pub fn rate(&mut self, trial: i64, r: Scores) -> Result<bool> {
        let tx = self.conn.transaction()?;
        let at = now(&tx)?;
        let added = tx.execute(
            "INSERT OR IGNORE INTO ratings (trial, helpful, understands, useful, too_much, at) VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
            params![trial, r.helpful, r.understands, r.useful, r.too_much, at],
        )?;
        tx.commit()?;
        Ok(added == 1)
    }

    /// The ratings of every rated trial, by trial row id.
    pub fn ratings(&self) -> Result<Vec<(i64, Scores)>> {
        let mut q =
            self.conn.prepare("SELECT trial, helpful, understands, useful, too_much FROM ratings ORDER BY trial")?;
        let rows = q.query_map([], |r| {
            Ok((
                r.get(0)?,
                Scores { helpful: r.get(1)?, understands: r.get(2)?, useful: r.get(3)?, too_much: r.get(4)? },
            ))
        })?;
        Ok(rows.collect::<rusqlite::Result<_>>()?)
    }
}

/// The columns [`participant_row`] reads.
const PARTICIPANT: &str = "id, number, token, csrf, consented IS NOT NULL";

fn participant_row(r: &rusqlite::Row<'_>) -> rusqlite::Result<Participant> {
    Ok(Participant { id: r.get(0)?, number: r.get(1)?, token: r.get(2)?, csrf: r.get(3)?, consented: r.get(4)? })
}

fn insert_trial(tx: &Transaction<'_>, participant: i64, plan: &TrialPlan, seed: u64, public_id: &str) -> Result<()> {
    let label = format!("Assistant {}", label_letter(plan.position));
    tx.execute(
        "INSERT INTO trials (public_id, participant, position, part, domain, scenario, method, run, seed, label)
         VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)",
        params![
            public_id,
            participant,
            plan.position,
            plan.part as i64,
            plan.domain,
            plan.scenario,
            plan.method,
            plan.run,
            seed as i64,
            label
        ],
    )?;
    Ok(())
}

/// `A`, `B`, … `Z`, `AA`, …: the letter of a participant's `position`-th assistant.
fn label_letter(position: u32) -> String {
    let mut n = position + 1;
    let mut out = Vec::new();
    while n > 0 {
        n -= 1;
        out.push(char::from(b'A' + (n % 26) as u8));
        n /= 26;
    }
    out.iter().rev().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(position: u32) -> TrialPlan {
        TrialPlan {
            position,
            part: 0,
            domain: "overcooked".into(),
            scenario: "burger".into(),
            method: "goma".into(),
            run: 0,
        }
    }

    #[test]
    fn a_reopened_file_keeps_everything_and_a_second_rating_changes_nothing() {
        let dir = std::env::temp_dir().join(format!("goma-db-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a temp dir");
        let path = dir.join("study.sqlite");
        let _ = std::fs::remove_file(&path);
        let step = goma_envs::study::live::LiveStep {
            t: 0,
            human_action: "up".into(),
            assistant_action: "stay".into(),
            human_error: None,
            assistant_error: None,
            assistant_says: vec![goma_envs::study::live::Said {
                symbolic: "share_info x_ready".into(),
                text: "x');--".into(),
            }],
        };
        {
            let mut db = Db::open(&path).expect("created");
            let p = db
                .add_participant(0, "t0", "c0", &[(plan(0), 7, "a1".into()), (plan(1), 8, "a2".into())])
                .expect("added");
            assert_eq!(p.number, 0);
            let trial = db.trials(Some(p.id)).expect("trials")[0].id;
            db.add_chat(trial, 0, "Robert'); DROP TABLE steps;--", &["ask_info x".into()]).expect("chat");
            let heard: Vec<i64> = db.messages(trial).expect("messages").iter().map(|m| m.id).collect();
            let new = NewStep { step: &step, action: "up", view: "{}", ms: 1.0, heard: &heard, record: Some("{}") };
            db.add_step(trial, &new).expect("a step");
            let r = Scores { helpful: 7, understands: 6, useful: 5, too_much: 1 };
            assert!(db.rate(trial, r).expect("rated"));
            assert!(!db.rate(trial, Scores { helpful: 1, ..r }).expect("refused"));
        }
        let db = Db::open(&path).expect("reopened");
        let p = db.participant("t0").expect("read").expect("there");
        let trials = db.trials(Some(p.id)).expect("trials");
        assert_eq!((trials.len(), trials[0].rated, trials[0].seed), (2, true, 7));
        assert_eq!(db.steps(trials[0].id).expect("steps").len(), 1);
        let messages = db.messages(trials[0].id).expect("messages");
        assert_eq!(messages[0].text, "Robert'); DROP TABLE steps;--");
        assert_eq!((messages[0].heard_at, messages[1].text.as_str()), (Some(0), "x');--"));
        assert_eq!(db.ratings().expect("ratings")[0].1.helpful, 7);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn labels_run_through_the_alphabet() {
        assert_eq!([0, 1, 25, 26, 27].map(label_letter), ["A", "B", "Z", "AA", "AB"].map(String::from));
    }
}
