//! What the study's database says, in the formats of `goma eval`: the finished trials as
//! episode records of domain `human`, the ratings, and `summary.json` with the same table and
//! paired tests (`goma study export`, and the researcher's page).

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result};
use goma_envs::experiment::eval::{self, EpisodeRecord};
use goma_envs::study::ratings::{self, Rating, Scores};
use serde_json::json;

use super::db::Db;

/// The domain name of the study's records.
pub const HUMAN: &str = "human";

/// A study, exported.
pub struct Export {
    /// The finished trials' records (domain `human`), by participant and position.
    pub records: Vec<EpisodeRecord>,
    /// Every rating.
    pub ratings: Vec<Rating>,
    /// `summary.json`.
    pub summary: serde_json::Value,
}

/// What an export reads from the database (read under its lock; the export is computed after).
pub struct Stored {
    trials: Vec<super::db::Trial>,
    numbers: BTreeMap<i64, u32>,
    rated: BTreeMap<i64, Scores>,
}

impl Stored {
    /// The trials, participants' numbers and ratings of `db`.
    pub fn read(db: &Db) -> Result<Stored> {
        let trials = db.trials(None)?;
        let numbers: BTreeMap<i64, u32> = db.participants()?.iter().map(|p| (p.id, p.number)).collect();
        let rated: BTreeMap<i64, Scores> = db.ratings()?.into_iter().collect();
        Ok(Stored { trials, numbers, rated })
    }
}

impl Export {
    /// The study in `db`, summarised over `methods` (the design's; `None`: those that appear).
    pub fn of(db: &Db, methods: &[String], seed: u64) -> Result<Export> {
        Export::of_stored(&Stored::read(db)?, methods, seed)
    }

    /// The study `stored`, summarised over `methods`.
    pub fn of_stored(stored: &Stored, methods: &[String], seed: u64) -> Result<Export> {
        let Stored { trials, numbers, rated } = stored;
        let mut records = Vec::new();
        let mut all_ratings = Vec::new();
        for t in trials {
            let Some(text) = &t.record else { continue };
            let mut record: EpisodeRecord = serde_json::from_str(text)
                .with_context(|| format!("trial {}: its record is not readable", t.public_id))?;
            record.domain = HUMAN.into();
            if let Some(r) = rated.get(&t.id) {
                all_ratings.push(Rating {
                    participant: numbers.get(&t.participant).copied().unwrap_or(0),
                    trial: t.public_id.clone(),
                    domain: t.plan.domain.clone(),
                    scenario: t.plan.scenario.clone(),
                    method: t.plan.method.clone(),
                    run: t.plan.run,
                    helpful: r.helpful,
                    understands: r.understands,
                    useful: r.useful,
                    too_much: r.too_much,
                });
            }
            records.push(record);
        }
        let summary = summary(&records, &all_ratings, methods, seed, numbers.len());
        Ok(Export { records, ratings: all_ratings, summary })
    }

    /// Write `episodes.jsonl`, `ratings.csv` and `summary.json` into `dir` (created if needed),
    /// each file replaced whole.
    pub fn write(&self, dir: &Path) -> Result<()> {
        std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
        let write = |name: &str, text: &str| {
            let path = dir.join(name);
            goma_envs::experiment::results::write_atomic(&path, text.as_bytes())
                .with_context(|| format!("{}: cannot write", path.display()))
        };
        write("episodes.jsonl", &eval::episodes_jsonl(&self.records))?;
        write("ratings.csv", &ratings::ratings_csv(&self.ratings))?;
        write("summary.json", &format!("{}\n", serde_json::to_string_pretty(&self.summary)?))
    }
}

/// `summary.json` of the study: `{"domains": {"human": {methods, tests, ratings}}, "seed",
/// "version", "study": {participants, trials}}`.
fn summary(
    records: &[EpisodeRecord],
    rated: &[Rating],
    methods: &[String],
    seed: u64,
    participants: usize,
) -> serde_json::Value {
    let mut domain = json!({
        "methods": eval::summarize(records, methods),
        "tests": eval::paired_tests(records, methods),
    });
    ratings::with_ratings(&mut domain, &ratings::summarize_ratings(rated, methods));
    json!({
        "domains": {HUMAN: domain},
        "seed": seed,
        "version": env!("CARGO_PKG_VERSION"),
        "study": {"participants": participants, "trials": records.len(), "ratings": rated.len()},
    })
}

/// The researcher's progress view: every participant's link and trials.
pub fn progress(stored: &Stored, participants: &[super::db::Participant]) -> serde_json::Value {
    let trials = &stored.trials;
    let people: Vec<serde_json::Value> = participants
        .iter()
        .map(|p| {
            let mine: Vec<_> = trials.iter().filter(|t| t.participant == p.id).collect();
            json!({
                "number": p.number,
                "link": format!("/p/{}", p.token),
                "consented": p.consented,
                "trials": mine.len(),
                "done": mine.iter().filter(|t| t.record.is_some()).count(),
                "rated": mine.iter().filter(|t| t.rated).count(),
            })
        })
        .collect();
    let done = trials.iter().filter(|t| t.record.is_some()).count();
    json!({"participants": people, "trials": trials.len(), "done": done})
}
