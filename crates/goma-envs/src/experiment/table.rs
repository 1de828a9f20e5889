//! The tables of a grid of conditions as text (`goma grid`, a sweep's `grid.md`) and its
//! `grid.json` document, with the number formats every table of goma prints.

use std::collections::BTreeMap;

use serde::Deserialize;

use crate::experiment::eval::{Batch, Bound, MethodSummary, PairedTest, SILENT};

/// A p-value as the tables print it.
pub fn p_value(p: f64) -> String {
    if p < 1e-15 {
        "<1e-15".to_string()
    } else {
        format!("{p:.3e}")
    }
}

/// A method's share of a bound as a percentage; `-` when the reference gained nothing (a share
/// of no gain, or of a loss, means nothing; `summary.json` keeps the number).
pub fn captured(bound: &Bound, method: &str) -> String {
    match bound.captured.get(method).copied().flatten() {
        Some(c) if bound.gain > 0.0 => format!("{:.0}%", 100.0 * c + 0.0),
        _ => "-".to_string(),
    }
}

/// A batch's methods in the order they ran.
pub fn order_of(b: &Batch) -> Vec<String> {
    let mut seen: Vec<String> = Vec::new();
    for r in &b.records {
        if !seen.contains(&r.method) {
            seen.push(r.method.clone());
        }
    }
    seen
}

/// A domain's entry of `summary.json` (`{"methods", "tests"[, "bounds"]}`), read back.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct DomainSummary {
    /// Per method.
    pub methods: BTreeMap<String, MethodSummary>,
    /// The paired tests.
    #[serde(default)]
    pub tests: BTreeMap<String, PairedTest>,
    /// The references' bounds.
    #[serde(default)]
    pub bounds: BTreeMap<String, Bound>,
}

impl DomainSummary {
    /// A batch's.
    pub fn of(b: &Batch) -> DomainSummary {
        DomainSummary { methods: b.table.clone(), tests: b.tests.clone(), bounds: b.bounds.clone() }
    }
}

/// One condition of the grid table: its name, the order its methods ran in, its summary.
#[derive(Debug, Clone, Copy)]
pub struct GridEntry<'a> {
    /// The condition as the table names it.
    pub label: &'a str,
    /// The methods in the order they ran.
    pub order: &'a [String],
    /// Its summary.
    pub summary: &'a DomainSummary,
}

/// The grid table: a header, then one row per (condition, method) — cost, utterances,
/// coldness, share of each reference's bound (the reference's own row: its gain and p-value),
/// and the cost difference to no-comm with its paired p-value.
pub fn grid_rows(entries: &[GridEntry<'_>]) -> Vec<Vec<String>> {
    let head = ["condition", "method", "cost", "utter.", "cold", "of oracle", "of stage-oracle", "vs no-comm (p)"];
    let mut rows = vec![head.map(str::to_string).to_vec()];
    for e in entries {
        let b = e.summary;
        let silent = b.methods.get(SILENT).map(|s| s.cost_mean);
        for (m, s) in e.order.iter().filter_map(|m| b.methods.get(m).map(|s| (m, s))) {
            let of = |r: &str| match b.bounds.get(r) {
                Some(bound) if r == m => format!("{:.2} gain (p {})", bound.gain, p_value(bound.gain_p)),
                Some(bound) => captured(bound, m),
                None => "-".to_string(),
            };
            let versus = match (silent, b.tests.get(&format!("{m}_vs_{SILENT}"))) {
                (Some(base), Some(t)) => format!("{:+.2} ({})", s.cost_mean - base, p_value(t.cost_p)),
                _ => "-".to_string(),
            };
            rows.push(vec![
                e.label.to_string(),
                m.clone(),
                format!("{:.2}", s.cost_mean),
                format!("{:.2}", s.utterances_mean),
                s.coldness_mean.map_or_else(|| "-".to_string(), |v| format!("{v:.2}")),
                of("oracle"),
                of("stage-oracle"),
                versus,
            ]);
        }
    }
    rows
}

/// Rows as aligned columns, or as a Markdown table; one line each, with its newline.
pub fn render_rows(rows: &[Vec<String>], markdown: bool) -> String {
    let Some(first) = rows.first() else { return String::new() };
    let widths: Vec<usize> =
        (0..first.len()).map(|i| rows.iter().map(|r| r[i].chars().count()).max().unwrap_or(0)).collect();
    let mut out = String::new();
    for (k, r) in rows.iter().enumerate() {
        if markdown {
            out.push_str(&["| ", &r.join(" | "), " |\n"].concat());
            if k == 0 {
                out.push_str(&["|", &vec!["---"; r.len()].join("|"), "|\n"].concat());
            }
        } else {
            let cells: Vec<String> = r.iter().zip(&widths).map(|(c, w)| format!("{c:<w$}")).collect();
            out.push_str(cells.join("  ").trim_end());
            out.push('\n');
        }
    }
    out
}

/// `grid.json` of conditions, each a name and the `summary.json` document of its one domain
/// (as [`crate::experiment::eval::summary_json`] writes it): per condition its name, domain, effective
/// settings and summary entry, beside the first condition's seed, goma's version and each
/// domain's scenario source (without `settings`, which differ); what `goma plot` draws one cost
/// panel each of.
pub fn grid_json(conditions: &[(&str, &serde_json::Value)]) -> serde_json::Value {
    let mut entries = Vec::new();
    let mut sources = serde_json::Map::new();
    for (label, doc) in conditions {
        let domains = doc["domains"].as_object().cloned().unwrap_or_default();
        for (domain, summary) in domains {
            if let Some(source) = doc["sources"].get(&domain) {
                sources.insert(domain.clone(), source.clone());
            }
            entries.push(serde_json::json!({
                "condition": label,
                "domain": domain,
                "settings": doc["settings"],
                "summary": summary
            }));
        }
    }
    let seed = conditions.first().map_or(serde_json::json!(0), |(_, d)| d["seed"].clone());
    serde_json::json!({
        "seed": seed,
        "version": env!("CARGO_PKG_VERSION"),
        "sources": sources,
        "conditions": entries,
    })
}
