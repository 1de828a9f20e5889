//! Batch evaluation: episode records, per-method summaries (success, steps, speedup over
//! `single` with a 95% CI, cost, utterances) and their JSON forms.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::stats::{ci95, mean, wilcoxon_signed_rank_p};

/// Cost of one assistant utterance in the total cost, in steps (both domains: `L + U`, plus
/// coldness in Overcooked).
pub const UTTERANCE_COST: f64 = 1.0;

/// FNV-1a of a scenario or level name: episode seeds follow the name, not its position in a list.
pub fn stable_hash(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// `Display` (the method's name) and `FromStr` (by name, an [`UnknownName`] listing every
/// name otherwise) for a domain's method enum with `ALL` and `name()`.
///
/// [`UnknownName`]: crate::error::UnknownName
macro_rules! method_names {
    ($method:ty, $kind:literal) => {
        impl std::fmt::Display for $method {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $method {
            type Err = crate::error::UnknownName;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                Self::ALL
                    .iter()
                    .copied()
                    .find(|m| m.name() == s)
                    .ok_or_else(|| crate::error::UnknownName::new($kind, s, Self::ALL.iter().map(|m| m.name())))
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
    /// Mean speedup over `single`, per matched scenario and run: `L_single / L_team − 1`.
    pub speedup_mean: f64,
    /// 95% CI of the mean speedup (Student t).
    pub speedup_ci95: [f64; 2],
    /// Mean total cost.
    pub cost_mean: f64,
    /// Mean utterances.
    pub utterances_mean: f64,
    /// Mean coldness, when the records have one (Overcooked).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coldness_mean: Option<f64>,
}

/// Speedups of `method` over `single`, matched by (scenario, run).
pub fn speedups(records: &[EpisodeRecord], method: &str) -> Vec<f64> {
    let single: BTreeMap<(&str, u32), u32> =
        records.iter().filter(|r| r.method == "single").map(|r| ((r.scenario.as_str(), r.run), r.steps)).collect();
    records
        .iter()
        .filter(|r| r.method == method)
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
                speedup_mean: mean(&sp),
                speedup_ci95: [lo, hi],
                cost_mean: mean(&col(&|r| r.cost)),
                utterances_mean: mean(&col(&|r| f64::from(r.utterances))),
                coldness_mean: rs
                    .iter()
                    .all(|r| r.coldness.is_some())
                    .then(|| mean(&col(&|r| r.coldness.unwrap_or(0.0))))
                    .filter(|_| !rs.is_empty()),
            },
        );
    }
    out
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

/// `goma_vs_<method>` for every other method present, when `goma` is.
pub fn paired_tests(records: &[EpisodeRecord], methods: &[String]) -> BTreeMap<String, PairedTest> {
    let mut out = BTreeMap::new();
    if !methods.iter().any(|m| m == "goma") {
        return out;
    }
    let by = |m: &str| -> BTreeMap<(&str, u32), &EpisodeRecord> {
        records.iter().filter(|r| r.method == m).map(|r| ((r.scenario.as_str(), r.run), r)).collect()
    };
    let goma = by("goma");
    for m in methods.iter().filter(|m| *m != "goma") {
        let other = by(m);
        let pairs: Vec<(&EpisodeRecord, &EpisodeRecord)> =
            goma.iter().filter_map(|(k, g)| other.get(k).map(|o| (*g, *o))).collect();
        let col = |f: &dyn Fn(&EpisodeRecord) -> f64, first: bool| -> Vec<f64> {
            pairs.iter().map(|(g, o)| if first { f(g) } else { f(o) }).collect()
        };
        let steps = |r: &EpisodeRecord| f64::from(r.steps);
        let cost = |r: &EpisodeRecord| r.cost;
        let cold = |r: &EpisodeRecord| r.coldness.unwrap_or(0.0);
        out.insert(
            format!("goma_vs_{m}"),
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

/// One domain's evaluation: its records, the per-method table and GOMA's paired tests.
#[derive(Debug, Clone, PartialEq)]
pub struct Batch {
    /// The domain (`household` or `overcooked`).
    pub domain: String,
    /// Every episode of the requested methods, by scenario, method, run.
    pub records: Vec<EpisodeRecord>,
    /// Per requested method.
    pub table: BTreeMap<String, MethodSummary>,
    /// `goma_vs_<method>`, when `goma` was requested.
    pub tests: BTreeMap<String, PairedTest>,
}

impl Batch {
    /// This domain's entry of `summary.json`: `{"methods": table, "tests": tests}`.
    pub fn summary_json(&self) -> serde_json::Value {
        serde_json::json!({ "methods": self.table, "tests": self.tests })
    }
}

/// `summary.json` of some domains' batches: `{"domains": {<domain>: {methods, tests}}}`.
pub fn summary_json(batches: &[Batch]) -> serde_json::Value {
    let domains: serde_json::Map<String, serde_json::Value> =
        batches.iter().map(|b| (b.domain.clone(), b.summary_json())).collect();
    serde_json::json!({ "domains": domains })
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

/// Why a batch could not be run.
#[derive(Debug, thiserror::Error)]
pub enum BatchError {
    /// A method name was not one of the domain's.
    #[error(transparent)]
    UnknownMethod(#[from] crate::error::UnknownName),
    /// No method was given.
    #[error("give at least one method")]
    NoMethods,
    /// An episode failed (a malformed scenario).
    #[error("{scenario}: {source}")]
    Episode {
        /// The scenario's name.
        scenario: String,
        /// What went wrong.
        source: Box<crate::error::Error>,
    },
}

/// Every (scenario, method, run) episode of one domain, in parallel on the current rayon pool.
/// `single` is run too when missing (speedup needs it) and left out of the records again.
/// `progress` is called once per finished episode (from worker threads). Records come out in
/// (scenario, method, run) order whatever the number of threads.
pub fn run_batch<M, E>(
    domain: &str,
    scenarios: &[String],
    names: &[String],
    single: M,
    runs: u32,
    progress: &(dyn Fn() + Sync),
    episode: impl Fn(usize, M, u32) -> Result<EpisodeRecord, E> + Sync,
) -> Result<Batch, BatchError>
where
    M: Copy + PartialEq + Send + Sync + std::str::FromStr<Err = crate::error::UnknownName>,
    E: Into<crate::error::Error>,
{
    use rayon::prelude::*;
    let methods: Vec<M> =
        names.iter().map(|m| m.parse().map_err(BatchError::UnknownMethod)).collect::<Result<_, _>>()?;
    if methods.is_empty() {
        return Err(BatchError::NoMethods);
    }
    let mut all_methods = methods;
    if !all_methods.contains(&single) {
        all_methods.insert(0, single);
    }
    let jobs: Vec<(usize, M, u32)> = (0..scenarios.len())
        .flat_map(|s| all_methods.iter().flat_map(move |&m| (0..runs).map(move |r| (s, m, r))))
        .collect();
    let mut records: Vec<EpisodeRecord> = jobs
        .par_iter()
        .map(|&(s, m, r)| {
            let out = episode(s, m, r)
                .map_err(|e| BatchError::Episode { scenario: scenarios[s].clone(), source: Box::new(e.into()) });
            progress();
            out
        })
        .collect::<Result<_, _>>()?;
    let table = summarize(&records, names);
    records.retain(|r| names.contains(&r.method));
    let tests = paired_tests(&records, names);
    Ok(Batch { domain: domain.to_string(), records, table, tests })
}
