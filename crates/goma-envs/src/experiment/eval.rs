//! Batch evaluation: episode records, per-method summaries (success, steps, speedup over
//! `single` with a 95% CI, cost, utterances) and their JSON forms.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::experiment::stats::{ci95, mean, wilcoxon_signed_rank_p};
use crate::refusal::UnknownName;

/// Cost of one assistant utterance in the total cost, in steps (both domains: `L + U`, plus
/// coldness in Overcooked).
pub const UTTERANCE_COST: f64 = 1.0;

/// FNV-1a of a scenario or level name: episode seeds follow the name, not its position in a list.
pub fn stable_hash(name: &str) -> u64 {
    fnv1a(FNV_OFFSET, name.as_bytes())
}

/// The seed of run `run` of the scenario named `scenario` from base seed `seed`, in both
/// domains: it follows the scenario's name, not its place in a list, so every method meets the
/// same human for the same scenario and run; the human and the assistant both draw from it.
pub fn episode_seed(scenario: &str, run: u32, seed: u64) -> u64 {
    goma_core::derive_seed(seed, &[stable_hash(scenario), u64::from(run)])
}

/// The 64-bit FNV-1a offset basis: the hash of no bytes.
pub const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// 64-bit FNV-1a of `bytes`, continuing from `hash` (start from [`FNV_OFFSET`]; feeding several
/// pieces in turn hashes their concatenation).
pub fn fnv1a(hash: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(hash, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// Where a batch's scenarios came from: `summary.json`'s `sources` entry of its domain.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Source {
    /// The file or folder given, or `None` for the built-in scenarios.
    pub path: Option<std::path::PathBuf>,
    /// 64-bit FNV-1a over the bytes read (each file in sorted path order; the built-in data as
    /// shipped).
    pub hash: u64,
}

impl Source {
    /// The source of `files` (sorted by path), read from `path` as given.
    pub fn of_files(path: &std::path::Path, files: &[std::path::PathBuf]) -> std::io::Result<Source> {
        let mut hash = FNV_OFFSET;
        for f in files {
            hash = fnv1a(hash, &std::fs::read(f)?);
        }
        Ok(Source { path: Some(path.to_path_buf()), hash })
    }

    /// The built-in scenarios, whose data is `texts` as shipped.
    pub fn builtin<'a>(texts: impl IntoIterator<Item = &'a str>) -> Source {
        Source { path: None, hash: texts.into_iter().fold(FNV_OFFSET, |h, t| fnv1a(h, t.as_bytes())) }
    }

    /// `{"source": "builtin" | PATH, "hash": "fnv1a64:<16 hex digits>"}`.
    pub fn json(&self) -> serde_json::Value {
        let source = self.path.as_ref().map_or_else(|| "builtin".to_string(), |p| p.display().to_string());
        serde_json::json!({ "source": source, "hash": format!("fnv1a64:{:016x}", self.hash) })
    }
}

/// What a batch ran with, beside its records: the effective settings of its domain (defaults
/// included), the base seed and the scenario source.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Provenance {
    /// Every setting of the domain and GOMA by name ([`crate::experiment::settings::SETTING_NAMES`]) with
    /// its effective value.
    pub settings: serde_json::Map<String, serde_json::Value>,
    /// The base seed.
    pub seed: u64,
    /// Where the scenarios came from.
    pub source: Source,
}

/// `Display` (the method's name) and `FromStr` (by name, an [`UnknownName`] listing every
/// name otherwise) for a domain's method enum with `ALL` and `name()`.
///
/// [`UnknownName`]: crate::refusal::UnknownName
macro_rules! method_names {
    ($method:ty, $kind:literal) => {
        impl std::fmt::Display for $method {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $method {
            type Err = $crate::refusal::UnknownName;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                Self::ALL
                    .iter()
                    .copied()
                    .find(|m| m.name() == s)
                    .ok_or_else(|| $crate::refusal::UnknownName::new($kind, s, Self::ALL.iter().map(|m| m.name())))
            }
        }
    };
}
pub(crate) use method_names;

/// One episode's outcome (one line of `episodes.jsonl`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRecord {
    /// `household` or `overcooked`.
    pub domain: String,
    /// Scenario name.
    pub scenario: String,
    /// Method name.
    pub method: String,
    /// Run index.
    pub run: u32,
    /// The episode's derived seed.
    pub seed: u64,
    /// Steps until the goal held (the limit when it never did).
    pub steps: u32,
    /// Utterances of the assistant.
    pub utterances: u32,
    /// Total cost: steps plus one per assistant utterance (`L + U`), plus the coldness in
    /// Overcooked (`L + U + coldness`).
    pub cost: f64,
    /// Whether the goal held within the step limit.
    pub success: bool,
    /// Overcooked only: the summed coldness of the delivered dishes, `Σ_hot (L − L_i)`. Absent
    /// (not written) for the household, whose records are unchanged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coldness: Option<f64>,
    /// Why the episode failed, when it did (absent, not written, when it succeeded): e.g.
    /// `step limit 100 reached with 1 of 2 dishes delivered`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
    /// A planning reference only (Overcooked's `joint-optimal`): whether its plan is the optimum
    /// (`exact`) or the best found within its search budget (`budget`). Absent (not written)
    /// for every other method, whose records are unchanged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bound: Option<PlanBound>,
}

/// How a planning reference's plan stands to the optimum it searches for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PlanBound {
    /// The search finished: the plan is optimal, a floor for every team.
    Exact,
    /// The search ran out of its budget of expanded nodes: the best plan it found, no floor.
    Budget,
}

/// A method's row of the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MethodSummary {
    /// Number of episodes.
    pub episodes: usize,
    /// Fraction that succeeded.
    pub success_rate: f64,
    /// Mean steps.
    pub steps_mean: f64,
    /// Mean speedup over `single`, per matched scenario and run: `L_single / L_team − 1`;
    /// scenarios where `single` failed every run are left out, and it is `None` (`null`) when
    /// that leaves none.
    pub speedup_mean: Option<f64>,
    /// 95% CI of the mean speedup (Student t); `None` with the mean.
    pub speedup_ci95: Option<[f64; 2]>,
    /// Mean total cost.
    pub cost_mean: f64,
    /// Mean utterances.
    pub utterances_mean: f64,
    /// Mean coldness, when the records have one (Overcooked).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coldness_mean: Option<f64>,
    /// When the planning reference [`OPTIMAL`] ran: the mean, over the episodes paired with its
    /// own (scenario, run), of this method's `steps + coldness` over the reference's — what the
    /// reference minimises, so at least 1 for every team where its plan was exact; the steps
    /// ratio wherever nothing cools. Absent (not written) otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimal_ratio: Option<f64>,
}

/// The scenarios where `single` ran and failed every episode, in order of first appearance:
/// a speedup against them means nothing.
pub fn single_failed(records: &[EpisodeRecord]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for r in records.iter().filter(|r| r.method == "single") {
        if !out.contains(&r.scenario)
            && records.iter().filter(|o| o.method == "single" && o.scenario == r.scenario).all(|o| !o.success)
        {
            out.push(r.scenario.clone());
        }
    }
    out
}

/// Speedups of `method` over `single`, matched by (scenario, run), leaving out the scenarios
/// of [`single_failed`].
pub fn speedups(records: &[EpisodeRecord], method: &str) -> Vec<f64> {
    let failed = single_failed(records);
    let single: BTreeMap<(&str, u32), u32> =
        records.iter().filter(|r| r.method == "single").map(|r| ((r.scenario.as_str(), r.run), r.steps)).collect();
    records
        .iter()
        .filter(|r| r.method == method && !failed.contains(&r.scenario))
        .filter_map(|r| {
            single.get(&(r.scenario.as_str(), r.run)).map(|&s| f64::from(s) / f64::from(r.steps.max(1)) - 1.0)
        })
        .collect()
}

/// Summaries per method, in the order given.
pub fn summarize(records: &[EpisodeRecord], methods: &[String]) -> BTreeMap<String, MethodSummary> {
    let mut out = BTreeMap::new();
    for m in methods {
        let rs: Vec<&EpisodeRecord> = records.iter().filter(|r| &r.method == m).collect();
        let col = |f: &dyn Fn(&EpisodeRecord) -> f64| -> Vec<f64> { rs.iter().map(|r| f(r)).collect() };
        let sp = speedups(records, m);
        let (lo, hi) = ci95(&sp);
        out.insert(
            m.clone(),
            MethodSummary {
                episodes: rs.len(),
                success_rate: mean(&col(&|r| if r.success { 1.0 } else { 0.0 })),
                steps_mean: mean(&col(&|r| f64::from(r.steps))),
                speedup_mean: (!sp.is_empty()).then(|| mean(&sp)),
                speedup_ci95: (!sp.is_empty()).then_some([lo, hi]),
                cost_mean: mean(&col(&|r| r.cost)),
                utterances_mean: mean(&col(&|r| f64::from(r.utterances))),
                coldness_mean: rs
                    .iter()
                    .all(|r| r.coldness.is_some())
                    .then(|| mean(&col(&|r| r.coldness.unwrap_or(0.0))))
                    .filter(|_| !rs.is_empty()),
                optimal_ratio: optimal_ratio(records, m),
            },
        );
    }
    out
}

/// The planning reference whose episodes are the floor [`MethodSummary::optimal_ratio`] is
/// measured against.
pub const OPTIMAL: &str = "joint-optimal";

/// What [`MethodSummary::optimal_ratio`] compares: the episode's cost without its utterances.
fn planned_cost(r: &EpisodeRecord) -> f64 {
    f64::from(r.steps) + r.coldness.unwrap_or(0.0)
}

/// [`MethodSummary::optimal_ratio`] of `method`: `None` when [`OPTIMAL`] did not run or no
/// episode of `method` pairs with one of its.
fn optimal_ratio(records: &[EpisodeRecord], method: &str) -> Option<f64> {
    let optimal = by_pair(records, OPTIMAL);
    let ratios: Vec<f64> = by_pair(records, method)
        .iter()
        .filter_map(|(k, r)| optimal.get(k).map(|o| planned_cost(r) / planned_cost(o).max(1.0)))
        .collect();
    (!ratios.is_empty()).then(|| mean(&ratios))
}

/// Paired comparison of GOMA with another method over matched (scenario, run) pairs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairedTest {
    /// Two-sided Wilcoxon signed-rank p-value of the steps.
    pub steps_p: f64,
    /// Two-sided Wilcoxon signed-rank p-value of the total cost.
    pub cost_p: f64,
    /// Two-sided Wilcoxon signed-rank p-value of the coldness, when the records have one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coldness_p: Option<f64>,
    /// Number of matched pairs.
    pub pairs: usize,
}

/// The methods whose paired tests a report carries: the paper's speaker and ours.
pub const TESTED: [&str; 2] = ["goma", "goma-value"];

/// The reference methods (perfect information of some kind; `stage-teller` pays for its words;
/// `joint-optimal` plans both seats) whose gain over `no-comm` bounds what a speaker can win.
pub const REFERENCES: [&str; 4] = ["oracle", "stage-oracle", "stage-teller", "joint-optimal"];

/// The method bounds are measured from: the same team, silent.
pub const SILENT: &str = "no-comm";

/// Records of method `m` by (scenario, run).
fn by_pair<'a>(records: &'a [EpisodeRecord], m: &str) -> BTreeMap<(&'a str, u32), &'a EpisodeRecord> {
    records.iter().filter(|r| r.method == m).map(|r| ((r.scenario.as_str(), r.run), r)).collect()
}

/// `<speaker>_vs_<method>` for each of [`TESTED`] present and every other method present
/// (`goma-value_vs_goma` is left out: `goma_vs_goma-value` is the same test).
pub fn paired_tests(records: &[EpisodeRecord], methods: &[String]) -> BTreeMap<String, PairedTest> {
    let mut out = BTreeMap::new();
    for (k, speaker) in TESTED.iter().enumerate() {
        if methods.iter().any(|m| m == speaker) {
            let others: Vec<&String> =
                methods.iter().filter(|m| m != speaker && !TESTED[..k].contains(&m.as_str())).collect();
            out.extend(paired_tests_of(records, speaker, &others));
        }
    }
    out
}

/// `<speaker>_vs_<method>` for each of `others`.
fn paired_tests_of(records: &[EpisodeRecord], speaker: &str, others: &[&String]) -> BTreeMap<String, PairedTest> {
    let mut out = BTreeMap::new();
    let goma = by_pair(records, speaker);
    for m in others {
        let other = by_pair(records, m);
        let pairs: Vec<(&EpisodeRecord, &EpisodeRecord)> =
            goma.iter().filter_map(|(k, g)| other.get(k).map(|o| (*g, *o))).collect();
        let col = |f: &dyn Fn(&EpisodeRecord) -> f64, first: bool| -> Vec<f64> {
            pairs.iter().map(|(g, o)| if first { f(g) } else { f(o) }).collect()
        };
        let steps = |r: &EpisodeRecord| f64::from(r.steps);
        let cost = |r: &EpisodeRecord| r.cost;
        let cold = |r: &EpisodeRecord| r.coldness.unwrap_or(0.0);
        out.insert(
            format!("{speaker}_vs_{m}"),
            PairedTest {
                steps_p: wilcoxon_signed_rank_p(&col(&steps, true), &col(&steps, false)),
                cost_p: wilcoxon_signed_rank_p(&col(&cost, true), &col(&cost, false)),
                coldness_p: (!pairs.is_empty()
                    && pairs.iter().all(|(g, o)| g.coldness.is_some() && o.coldness.is_some()))
                .then(|| wilcoxon_signed_rank_p(&col(&cold, true), &col(&cold, false))),
                pairs: pairs.len(),
            },
        );
    }
    out
}

/// How much a reference wins over silence, and how much of that each method gets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Bound {
    /// `cost(no-comm) − cost(reference)`, means over the same episodes.
    pub gain: f64,
    /// Two-sided Wilcoxon signed-rank p-value of the reference's cost against no-comm's.
    pub gain_p: f64,
    /// Per method: `(cost(no-comm) − cost(method)) / gain` (`null` when the gain is 0).
    pub captured: BTreeMap<String, Option<f64>>,
}

/// One [`Bound`] per reference method present ([`REFERENCES`]), measured from [`SILENT`]
/// (which `records` must hold); `captured` for every other method of `methods`.
pub fn bounds(records: &[EpisodeRecord], methods: &[String]) -> BTreeMap<String, Bound> {
    let mut out = BTreeMap::new();
    let silent = by_pair(records, SILENT);
    let mean_cost = |m: &str| mean(&records.iter().filter(|r| r.method == m).map(|r| r.cost).collect::<Vec<_>>());
    if silent.is_empty() {
        return out;
    }
    let base = mean_cost(SILENT);
    for reference in REFERENCES.iter().filter(|r| methods.iter().any(|m| m == *r)) {
        let pairs: Vec<(f64, f64)> =
            by_pair(records, reference).iter().filter_map(|(k, r)| silent.get(k).map(|s| (r.cost, s.cost))).collect();
        let (ours, theirs): (Vec<f64>, Vec<f64>) = pairs.into_iter().unzip();
        let gain = base - mean_cost(reference);
        let captured = methods
            .iter()
            .filter(|m| *m != reference)
            .map(|m| (m.clone(), (gain.abs() > 1e-9).then(|| (base - mean_cost(m)) / gain)))
            .collect();
        out.insert((*reference).to_string(), Bound { gain, gain_p: wilcoxon_signed_rank_p(&ours, &theirs), captured });
    }
    out
}

/// One domain's evaluation: its records, the per-method table and GOMA's paired tests.
#[derive(Debug, Clone, PartialEq)]
pub struct Batch {
    /// The domain (`household` or `overcooked`).
    pub domain: String,
    /// Every episode of the requested methods, by scenario, method, run.
    pub records: Vec<EpisodeRecord>,
    /// Per requested method.
    pub table: BTreeMap<String, MethodSummary>,
    /// `goma_vs_<method>` and `goma-value_vs_<method>`, when those were requested.
    pub tests: BTreeMap<String, PairedTest>,
    /// Per reference method requested ([`REFERENCES`]): its gain over no-comm and what each
    /// method captures of it.
    pub bounds: BTreeMap<String, Bound>,
    /// The scenarios where `single` failed every run ([`single_failed`]): left out of the
    /// speedups.
    pub single_failed: Vec<String>,
    /// The settings, seed and scenario source it ran with (set by the domain's `evaluate`).
    pub provenance: Provenance,
}

impl Batch {
    /// This domain's entry of `summary.json`: `{"methods": table, "tests": tests}`, and
    /// `"bounds"` when a reference method ran.
    pub fn summary_json(&self) -> serde_json::Value {
        let mut doc = serde_json::json!({ "methods": self.table, "tests": self.tests });
        if !self.bounds.is_empty() {
            doc["bounds"] = serde_json::json!(self.bounds);
        }
        doc
    }
}

/// `summary.json` of some domains' batches: `{"domains": {<domain>: {methods, tests[, bounds]}},
/// "settings", "seed", "version", "sources"}` — [`provenance_json`] beside the domains.
pub fn summary_json(batches: &[Batch]) -> serde_json::Value {
    let domains: serde_json::Map<String, serde_json::Value> =
        batches.iter().map(|b| (b.domain.clone(), b.summary_json())).collect();
    let mut doc = provenance_json(batches);
    doc["domains"] = serde_json::Value::Object(domains);
    doc
}

/// What some batches ran with: `settings` (every setting of their domains with its effective
/// value; GOMA's are shared), `seed` (the first batch's), `version` (goma's) and `sources`
/// (per domain, `{"source": "builtin" | PATH, "hash": "fnv1a64:…"}`).
pub fn provenance_json(batches: &[Batch]) -> serde_json::Value {
    provenance_of(batches.iter().map(|b| (b.domain.as_str(), &b.provenance)))
}

/// [`provenance_json`] of each domain's provenance, known before its batch runs.
pub fn provenance_of<'a>(domains: impl IntoIterator<Item = (&'a str, &'a Provenance)>) -> serde_json::Value {
    let mut settings = serde_json::Map::new();
    let mut sources = serde_json::Map::new();
    let mut seed = None;
    for (domain, p) in domains {
        settings.extend(p.settings.clone());
        sources.insert(domain.to_string(), p.source.json());
        seed.get_or_insert(p.seed);
    }
    serde_json::json!({
        "settings": settings,
        "seed": seed.unwrap_or(0),
        "version": env!("CARGO_PKG_VERSION"),
        "sources": sources,
    })
}

/// `episodes.jsonl`: one record a line.
pub fn episodes_jsonl(records: &[EpisodeRecord]) -> String {
    let mut out = String::new();
    for r in records {
        out.push_str(&serde_json::to_string(r).unwrap_or_default());
        out.push('\n');
    }
    out
}

/// Why a batch could not be run; `E` is what one of its episodes fails with (the domain's
/// error, [`std::convert::Infallible`] where an episode cannot fail).
#[derive(Debug, thiserror::Error)]
pub enum BatchError<E: std::error::Error + 'static> {
    /// A method name was not one of the domain's.
    #[error(transparent)]
    UnknownMethod(#[from] UnknownName),
    /// No method was given.
    #[error("give at least one method")]
    NoMethods,
    /// The batch was stopped ([`Control::stop`]) before every episode ran; the episodes that
    /// finished were passed to [`Control::finished`].
    #[error("stopped before every episode ran")]
    Interrupted,
    /// An episode failed (a malformed scenario).
    #[error("{scenario}: {source}")]
    Episode {
        /// The scenario's name.
        scenario: String,
        /// What went wrong.
        source: Box<E>,
    },
}

impl<E: std::error::Error + 'static> BatchError<E> {
    /// The same error with an episode's failure turned into `F` by `into`.
    pub fn map_episode<F: std::error::Error + 'static>(self, into: impl FnOnce(E) -> F) -> BatchError<F> {
        match self {
            Self::UnknownMethod(e) => BatchError::UnknownMethod(e),
            Self::NoMethods => BatchError::NoMethods,
            Self::Interrupted => BatchError::Interrupted,
            Self::Episode { scenario, source } => BatchError::Episode { scenario, source: Box::new(into(*source)) },
        }
    }
}

/// The methods a batch reports: `names`, and [`SILENT`] too (first, after `single`) when a
/// reference method is among them without it, since its bound is measured from it.
pub fn with_silent(names: &[String]) -> Vec<String> {
    let mut out = names.to_vec();
    if names.iter().any(|m| REFERENCES.contains(&m.as_str())) && !names.iter().any(|m| m == SILENT) {
        out.insert(usize::from(names.first().is_some_and(|m| m == "single")), SILENT.to_string());
    }
    out
}

/// The method every team's speedup is measured against.
pub const SINGLE: &str = "single";

/// Every method a batch of `names` runs, in order: [`SINGLE`] first when missing (speedup needs
/// it; its records are left out again), then [`with_silent`]`(names)`.
pub fn batch_methods(names: &[String]) -> Vec<String> {
    let mut out = with_silent(names);
    if !out.iter().any(|m| m == SINGLE) {
        out.insert(0, SINGLE.to_string());
    }
    out
}

/// Every episode a batch of `names` on `scenarios` runs, in the order [`run_batch`] runs them:
/// by scenario, then [`batch_methods`], then run.
pub fn batch_episodes(scenarios: &[String], names: &[String], runs: u32) -> Vec<EpisodeKey> {
    let methods = batch_methods(names);
    let mut out = Vec::new();
    for s in scenarios {
        for m in &methods {
            out.extend((0..runs).map(|r| (s.clone(), m.clone(), r)));
        }
    }
    out
}

/// An episode of a batch by what names it: scenario, method and run (within one domain, seed
/// and settings).
pub type EpisodeKey = (String, String, u32);

/// The key of `record`.
pub fn key_of(record: &EpisodeRecord) -> EpisodeKey {
    (record.scenario.clone(), record.method.clone(), record.run)
}

/// What the caller of a batch controls while it runs.
#[derive(Clone, Copy)]
pub struct Control<'a> {
    /// Called once per episode run (not for those taken from `done`), from worker threads, with
    /// its record: progress bars, and the results folder's journal.
    pub finished: &'a (dyn Fn(&EpisodeRecord) + Sync),
    /// Episodes already run (a resumed batch): taken as they are instead of run again.
    pub done: Option<&'a std::collections::HashMap<EpisodeKey, EpisodeRecord>>,
    /// When raised, episodes not started yet are not started and the batch ends
    /// [`BatchError::Interrupted`] once those in flight are done.
    pub stop: Option<&'a std::sync::atomic::AtomicBool>,
}

impl Control<'_> {
    /// Nothing to call, nothing done, never stopped.
    pub const NONE: Control<'static> = Control { finished: &|_| {}, done: None, stop: None };

    /// Only `finished`.
    pub fn notify(finished: &(dyn Fn(&EpisodeRecord) + Sync)) -> Control<'_> {
        Control { finished, done: None, stop: None }
    }

    fn stopped(&self) -> bool {
        self.stop.is_some_and(|s| s.load(std::sync::atomic::Ordering::Relaxed))
    }
}

/// Every (scenario, method, run) episode of one domain, in parallel on the current rayon pool.
/// `single` is run too when missing (speedup needs it) and left out of the records again;
/// `no-comm` joins the methods when a reference runs ([`with_silent`]).
/// `control.finished` is called once per episode run (from worker threads), episodes in
/// `control.done` are taken as they are, and `control.stop` ends the batch early. Records come
/// out in (scenario, method, run) order whatever the number of threads.
pub fn run_batch<M, E>(
    domain: &str,
    scenarios: &[String],
    names: &[String],
    runs: u32,
    control: &Control<'_>,
    episode: impl Fn(usize, M, u32) -> Result<EpisodeRecord, E> + Sync,
) -> Result<Batch, BatchError<E>>
where
    M: Copy + PartialEq + Send + Sync + std::fmt::Display + std::str::FromStr<Err = UnknownName>,
    E: std::error::Error + Send + 'static,
{
    use rayon::prelude::*;
    let names = &with_silent(names);
    if names.is_empty() {
        return Err(BatchError::NoMethods);
    }
    let all_methods: Vec<M> =
        batch_methods(names).iter().map(|m| m.parse().map_err(BatchError::UnknownMethod)).collect::<Result<_, _>>()?;
    let jobs: Vec<(usize, M, u32)> = (0..scenarios.len())
        .flat_map(|s| all_methods.iter().flat_map(move |&m| (0..runs).map(move |r| (s, m, r))))
        .collect();
    let key = |s: usize, m: M, r: u32| (scenarios[s].clone(), m.to_string(), r);
    let ran: Vec<Option<EpisodeRecord>> = jobs
        .par_iter()
        .map(|&(s, m, r)| {
            if let Some(done) = control.done.and_then(|d| d.get(&key(s, m, r))) {
                return Ok(Some(done.clone()));
            }
            if control.stopped() {
                return Ok(None);
            }
            let out = episode(s, m, r)
                .map_err(|e| BatchError::Episode { scenario: scenarios[s].clone(), source: Box::new(e) })?;
            (control.finished)(&out);
            Ok(Some(out))
        })
        .collect::<Result<_, BatchError<E>>>()?;
    let mut records: Vec<EpisodeRecord> = ran.into_iter().collect::<Option<_>>().ok_or(BatchError::Interrupted)?;
    let table = summarize(&records, names);
    let bounds = bounds(&records, names);
    let single_failed = single_failed(&records);
    records.retain(|r| names.contains(&r.method));
    let tests = paired_tests(&records, names);
    let provenance = Provenance::default();
    Ok(Batch { domain: domain.to_string(), records, table, tests, bounds, single_failed, provenance })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(scenario: &str, method: &str, run: u32, cost: f64) -> EpisodeRecord {
        EpisodeRecord {
            domain: "test".into(),
            scenario: scenario.into(),
            method: method.into(),
            run,
            seed: 0,
            steps: cost as u32,
            utterances: 0,
            cost,
            success: true,
            coldness: None,
            failure: None,
            bound: None,
        }
    }

    /// Twelve matched episodes: no-comm costs 20 + r, the oracle 4 less, goma 1 less, goma-value 2
    /// less, and every speaker 0.5 less again in one run of three.
    fn records() -> Vec<EpisodeRecord> {
        let mut out = Vec::new();
        for run in 0..12 {
            let base = 20.0 + f64::from(run);
            for (m, saved) in [("no-comm", 0.0), ("oracle", 4.0), ("goma", 1.0), ("goma-value", 2.0)] {
                out.push(record("a", m, run, base - saved - if run % 3 == 0 && m != "no-comm" { 0.5 } else { 0.0 }));
            }
        }
        out
    }

    #[test]
    fn bounds_give_the_references_gain_and_what_each_method_captures() {
        let names: Vec<String> = ["no-comm", "goma", "goma-value", "oracle"].map(String::from).to_vec();
        let b = bounds(&records(), &names);
        assert_eq!(b.keys().collect::<Vec<_>>(), ["oracle"], "only references that ran");
        let o = &b["oracle"];
        assert!((o.gain - (4.0 + 1.0 / 6.0)).abs() < 1e-9, "{}", o.gain);
        assert!(o.gain_p < 0.01, "twelve consistent pairs: {}", o.gain_p);
        let goma = o.captured["goma"].unwrap();
        assert!((goma - (1.0 + 1.0 / 6.0) / (4.0 + 1.0 / 6.0)).abs() < 1e-9, "{goma}");
        assert!(o.captured["goma-value"].unwrap() > goma);
        assert_eq!(o.captured["no-comm"], Some(0.0));
        assert!(!o.captured.contains_key("oracle"));
        let no_reference: Vec<String> = ["no-comm", "goma"].map(String::from).to_vec();
        assert!(bounds(&records(), &no_reference).is_empty());
        // A reference that wins nothing has no captured share to give.
        let flat: Vec<EpisodeRecord> = records()
            .into_iter()
            .filter(|r| r.method == "no-comm")
            .flat_map(|r| [r.clone(), EpisodeRecord { method: "oracle".into(), ..r }])
            .collect();
        let f = &bounds(&flat, &["no-comm".to_string(), "oracle".to_string()])["oracle"];
        assert_eq!((f.gain, f.captured["no-comm"]), (0.0, None));
    }

    #[test]
    fn both_speakers_are_tested_against_every_other_method_once() {
        let names: Vec<String> = ["no-comm", "goma", "goma-value", "oracle"].map(String::from).to_vec();
        let t = paired_tests(&records(), &names);
        let keys: Vec<&str> = t.keys().map(String::as_str).collect();
        assert_eq!(
            keys,
            [
                "goma-value_vs_no-comm",
                "goma-value_vs_oracle",
                "goma_vs_goma-value",
                "goma_vs_no-comm",
                "goma_vs_oracle"
            ]
        );
        assert!(t["goma-value_vs_no-comm"].cost_p < 0.01);
        assert_eq!(t["goma_vs_no-comm"].pairs, 12);
    }
}
