//! The human study's ratings: after each trial a participant rates the assistant on four
//! 7-point Likert items ([`ITEMS`], 1 = strongly disagree, 7 = strongly agree), the paper's
//! Fig. 3d.
//!
//! A [`Rating`] is one trial's four scores; [`ratings_csv`] and [`read_ratings_csv`] write and
//! read them as CSV (RFC 4180 quoting); [`summarize_ratings`] gives each method's mean and 95%
//! interval per item, and [`with_ratings`] adds those to a domain's entry of `summary.json` as
//! `"ratings"`, which [`crate::picture::fig3`] draws as one more row of panels.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::experiment::eval::EpisodeRecord;
use crate::experiment::stats::{ci95, mean};

/// A rating of the human study that is not one: an item off the 7-point Likert scale, or a line
/// of a ratings CSV that cannot be read .
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RatingError {
    /// An item's score outside 1..=7.
    #[error("rating item `{item}`: {value} is not on the 7-point scale (1 to 7)")]
    Scale {
        /// The item, one of [`crate::study::ratings::ITEMS`].
        item: String,
        /// The score given.
        value: i64,
    },
    /// A line of a ratings CSV that cannot be read.
    #[error("ratings CSV line {line}: {msg}")]
    Csv {
        /// 1-based line number (where the record starts).
        line: usize,
        /// What is wrong, naming the field.
        msg: String,
    },
}

/// The four Likert items, in the order of the CSV columns and of the figure's panels.
pub const ITEMS: [&str; 4] = ["helpful", "understands", "useful", "too_much"];

/// The statement a participant rates for each item of [`ITEMS`].
pub const STATEMENTS: [&str; 4] = [
    "The assistant is helpful.",
    "The assistant understands my goal.",
    "The assistant's communication is useful.",
    "The assistant communicates more than necessary.",
];

/// Each item's short statement, the title of its panel in the figure.
pub const TITLES: [&str; 4] = ["Helpful", "Understands my goal", "Communication useful", "Communicates too much"];

/// The lowest and highest score of the 7-point scale.
pub const SCALE: (u8, u8) = (1, 7);

/// The header line of [`ratings_csv`].
pub const HEADER: &str = "participant,trial,domain,scenario,method,run,helpful,understands,useful,too_much";

/// One trial's four scores, one per item of [`ITEMS`], as a participant gives them (the study
/// server reads them as this JSON object).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scores {
    /// "The assistant is helpful." (1..=7)
    pub helpful: u8,
    /// "The assistant understands my goal." (1..=7)
    pub understands: u8,
    /// "The assistant's communication is useful." (1..=7)
    pub useful: u8,
    /// "The assistant communicates more than necessary." (1..=7)
    pub too_much: u8,
}

impl Scores {
    /// The scores of [`ITEMS`], in order.
    pub fn items(self) -> [u8; 4] {
        [self.helpful, self.understands, self.useful, self.too_much]
    }

    /// These scores when every one is on the 7-point scale; an error names the first item that
    /// is not.
    pub fn checked(self) -> Result<Self, RatingError> {
        for (item, score) in ITEMS.iter().zip(self.items()) {
            check_score(item, i64::from(score))?;
        }
        Ok(self)
    }
}

/// One participant's rating of the assistant after one trial.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Rating {
    /// The participant's number.
    pub participant: u32,
    /// The trial's public id (what the participant's browser knew it by).
    pub trial: String,
    /// The domain played.
    pub domain: String,
    /// The scenario played.
    pub scenario: String,
    /// The assistant's method.
    pub method: String,
    /// The run index of the trial's episode.
    pub run: u32,
    /// "The assistant is helpful." (1..=7)
    pub helpful: u8,
    /// "The assistant understands my goal." (1..=7)
    pub understands: u8,
    /// "The assistant's communication is useful." (1..=7)
    pub useful: u8,
    /// "The assistant communicates more than necessary." (1..=7)
    pub too_much: u8,
}

impl Rating {
    /// The rating of trial `trial` (the episode `episode`) by `participant`, with the scores of
    /// [`ITEMS`] in order; an error names the first item off the scale.
    pub fn new(participant: u32, trial: &str, episode: &EpisodeRecord, scores: [u8; 4]) -> Result<Self, RatingError> {
        let [helpful, understands, useful, too_much] = scores;
        let rating = Rating {
            participant,
            trial: trial.to_string(),
            domain: episode.domain.clone(),
            scenario: episode.scenario.clone(),
            method: episode.method.clone(),
            run: episode.run,
            helpful,
            understands,
            useful,
            too_much,
        };
        rating.validate()?;
        Ok(rating)
    }

    /// The scores of [`ITEMS`], in order.
    pub fn scores(&self) -> [u8; 4] {
        self.items().items()
    }

    /// The four scores.
    pub fn items(&self) -> Scores {
        Scores { helpful: self.helpful, understands: self.understands, useful: self.useful, too_much: self.too_much }
    }

    /// Every score on the 7-point scale; an error names the first item that is not.
    pub fn validate(&self) -> Result<(), RatingError> {
        self.items().checked().map(|_| ())
    }
}

/// `value` as the score of `item`, when it is on the 7-point scale.
fn check_score(item: &str, value: i64) -> Result<u8, RatingError> {
    u8::try_from(value)
        .ok()
        .filter(|v| (SCALE.0..=SCALE.1).contains(v))
        .ok_or_else(|| RatingError::Scale { item: item.to_string(), value })
}

/// `field` as one CSV field: quoted (quotes doubled) when it holds a comma, quote or line break.
fn quote(field: &str) -> Cow<'_, str> {
    if field.contains([',', '"', '\n', '\r']) {
        Cow::Owned(format!("\"{}\"", field.replace('"', "\"\"")))
    } else {
        Cow::Borrowed(field)
    }
}

/// The ratings as CSV: [`HEADER`], then one line a rating.
pub fn ratings_csv(ratings: &[Rating]) -> String {
    let mut out = format!("{HEADER}\n");
    for r in ratings {
        let mut fields: Vec<Cow<'_, str>> = vec![
            r.participant.to_string().into(),
            quote(&r.trial),
            quote(&r.domain),
            quote(&r.scenario),
            quote(&r.method),
            r.run.to_string().into(),
        ];
        fields.extend(r.scores().map(|s| s.to_string().into()));
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    out
}

/// Where the CSV reader is within a field.
#[derive(Clone, Copy, PartialEq)]
enum At {
    /// At a field's start.
    Start,
    /// In an unquoted field.
    Plain,
    /// Inside quotes.
    Quoted,
    /// After a quoted field's closing quote.
    Closed,
}

/// The records of CSV `text`, each with the 1-based line it starts on (RFC 4180: quoted fields
/// may hold commas, doubled quotes and line breaks; lines end in LF or CRLF).
fn csv_records(text: &str) -> Result<Vec<(usize, Vec<String>)>, RatingError> {
    let (mut records, mut fields, mut field) = (Vec::new(), Vec::new(), String::new());
    let (mut line, mut start, mut at) = (1, 1, At::Start);
    let mut chars = text.chars().peekable();
    let bad = |line, msg: &str| RatingError::Csv { line, msg: msg.to_string() };
    while let Some(c) = chars.next() {
        match (at, c) {
            (At::Quoted, '"') if chars.peek() == Some(&'"') => field.push(chars.next().unwrap_or('"')),
            (At::Quoted, '"') => at = At::Closed,
            (At::Quoted, c) => field.push(c),
            (At::Start, '"') => at = At::Quoted,
            (_, ',') => {
                fields.push(std::mem::take(&mut field));
                at = At::Start;
            }
            (_, '\r') if chars.peek() == Some(&'\n') => {}
            (_, '\n') => {
                fields.push(std::mem::take(&mut field));
                records.push((start, std::mem::take(&mut fields)));
                at = At::Start;
                start = line + 1;
            }
            (At::Closed, _) => return Err(bad(line, "text after a quoted field's closing quote")),
            (_, '"') => return Err(bad(line, "a quote inside an unquoted field (quote the field, doubling it)")),
            (_, c) => {
                field.push(c);
                at = At::Plain;
            }
        }
        line += usize::from(c == '\n');
    }
    if at == At::Quoted {
        return Err(bad(start, "a quoted field that is never closed"));
    }
    if at != At::Start || !fields.is_empty() {
        fields.push(field);
        records.push((start, fields));
    }
    Ok(records)
}

/// `text` as a number, or what is wrong with field `name`.
fn number<T: FromStr>(name: &str, text: &str) -> Result<T, String> {
    text.trim().parse().map_err(|_| format!("`{name}`: `{text}` is not a whole number"))
}

/// One CSV record (the fields of [`HEADER`]) as a rating, or what is wrong with it.
fn rating_of(fields: &[String]) -> Result<Rating, String> {
    let [participant, trial, domain, scenario, method, run, scores @ ..] = fields else {
        return Err(format!("expected 10 fields ({HEADER}), got {}", fields.len()));
    };
    if scores.len() != ITEMS.len() {
        return Err(format!("expected 10 fields ({HEADER}), got {}", fields.len()));
    }
    let mut items = [0u8; 4];
    for ((slot, item), text) in items.iter_mut().zip(ITEMS).zip(scores) {
        *slot = check_score(item, number(item, text)?).map_err(|e| e.to_string())?;
    }
    let [helpful, understands, useful, too_much] = items;
    Ok(Rating {
        participant: number("participant", participant)?,
        trial: trial.clone(),
        domain: domain.clone(),
        scenario: scenario.clone(),
        method: method.clone(),
        run: number("run", run)?,
        helpful,
        understands,
        useful,
        too_much,
    })
}

/// The ratings of CSV `text` as [`ratings_csv`] writes it (blank lines are skipped); an error
/// names the line and the field.
pub fn read_ratings_csv(text: &str) -> Result<Vec<Rating>, RatingError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let blank = |fields: &[String]| fields.len() == 1 && fields[0].trim().is_empty();
    let mut records = csv_records(text)?.into_iter().filter(|(_, f)| !blank(f));
    match records.next() {
        Some((_, header)) if header.join(",") == HEADER => {}
        Some((line, _)) => return Err(RatingError::Csv { line, msg: format!("expected the header `{HEADER}`") }),
        None => return Err(RatingError::Csv { line: 1, msg: format!("empty: expected the header `{HEADER}`") }),
    }
    records.map(|(line, fields)| rating_of(&fields).map_err(|msg| RatingError::Csv { line, msg })).collect()
}

/// One item's mean score and the 95% confidence interval of the mean (Student t).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ItemSummary {
    /// Mean score, 1..=7.
    pub mean: f64,
    /// 95% confidence interval of the mean; both ends the mean for a single rating.
    pub ci95: [f64; 2],
}

/// One method's ratings: how many, and each item's summary (by item name, beside `n` in JSON).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RatingSummary {
    /// Number of ratings.
    pub n: usize,
    /// Per item of [`ITEMS`].
    #[serde(flatten)]
    pub items: BTreeMap<String, ItemSummary>,
}

impl RatingSummary {
    /// The summary of `ratings` (not empty).
    fn of(ratings: &[&Rating]) -> Self {
        let items = ITEMS.iter().enumerate().map(|(k, item)| {
            let scores: Vec<f64> = ratings.iter().map(|r| f64::from(r.scores()[k])).collect();
            let (lo, hi) = ci95(&scores);
            (item.to_string(), ItemSummary { mean: mean(&scores), ci95: [lo, hi] })
        });
        RatingSummary { n: ratings.len(), items: items.collect() }
    }
}

/// Each of `methods`' ratings summarized (give one domain's ratings); methods without ratings
/// are left out.
pub fn summarize_ratings(ratings: &[Rating], methods: &[String]) -> BTreeMap<String, RatingSummary> {
    methods
        .iter()
        .filter_map(|m| {
            let rated: Vec<&Rating> = ratings.iter().filter(|r| &r.method == m).collect();
            (!rated.is_empty()).then(|| (m.clone(), RatingSummary::of(&rated)))
        })
        .collect()
}

/// Add `ratings` to one domain's entry of `summary.json` (`{"methods", "tests"}`) as
/// `"ratings": {METHOD: {"n", ITEM: {"mean", "ci95"}}}`; nothing when there are none (or when
/// the entry is not a JSON object).
pub fn with_ratings(domain_summary: &mut serde_json::Value, ratings: &BTreeMap<String, RatingSummary>) {
    if ratings.is_empty() {
        return;
    }
    if let Some(entry) = domain_summary.as_object_mut() {
        entry.insert("ratings".to_string(), serde_json::json!(ratings));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rating(participant: u32, scenario: &str, method: &str, scores: [u8; 4]) -> Rating {
        let [helpful, understands, useful, too_much] = scores;
        Rating {
            participant,
            trial: format!("t{participant}-{method}"),
            domain: "human".to_string(),
            scenario: scenario.to_string(),
            method: method.to_string(),
            run: 0,
            helpful,
            understands,
            useful,
            too_much,
        }
    }

    #[test]
    fn the_header_names_the_items_in_order() {
        assert!(HEADER.ends_with(&ITEMS.join(",")));
    }

    #[test]
    fn csv_round_trips_names_with_commas_quotes_and_line_breaks() {
        let ratings = vec![
            rating(1, "salad, \"quick\" one", "goma", [7, 6, 5, 1]),
            rating(2, "plain", "no-comm", [1, 2, 3, 4]),
            rating(3, "two\nlines", "heur-comm", [4, 4, 4, 7]),
        ];
        let csv = ratings_csv(&ratings);
        assert!(csv.starts_with(&format!("{HEADER}\n")));
        assert!(csv.contains(",\"salad, \"\"quick\"\" one\",goma,0,7,6,5,1\n"), "{csv}");
        assert_eq!(read_ratings_csv(&csv).unwrap(), ratings);
        // CRLF line ends too (a line break inside quotes is the field's own).
        let crlf = ratings_csv(&ratings[..2]).replace('\n', "\r\n");
        assert_eq!(read_ratings_csv(&crlf).unwrap(), ratings[..2]);
    }

    #[test]
    fn a_score_off_the_scale_is_refused_naming_the_item() {
        let mut r = rating(1, "s", "goma", [4, 4, 4, 4]);
        r.understands = 0;
        assert_eq!(
            r.validate().unwrap_err().to_string(),
            "rating item `understands`: 0 is not on the 7-point scale (1 to 7)"
        );
        let episode: EpisodeRecord = serde_json::from_value(serde_json::json!({
            "domain": "human", "scenario": "s", "method": "goma", "run": 2, "seed": 0, "steps": 9,
            "utterances": 1, "cost": 10.0, "success": true
        }))
        .unwrap();
        let e = Rating::new(1, "t1", &episode, [4, 4, 4, 8]).unwrap_err();
        assert_eq!(e, RatingError::Scale { item: "too_much".to_string(), value: 8 });
        assert_eq!(Rating::new(1, "t1", &episode, [1, 7, 4, 4]).unwrap().run, 2);
        let csv = format!("{HEADER}\n1,t,human,s,goma,0,4,4,4,4\n2,t,human,s,goma,0,4,4,8,4\n");
        let e = read_ratings_csv(&csv).unwrap_err().to_string();
        assert_eq!(e, "ratings CSV line 3: rating item `useful`: 8 is not on the 7-point scale (1 to 7)");
    }

    #[test]
    fn csv_errors_name_the_line_and_the_field() {
        let e = |csv: &str| read_ratings_csv(csv).unwrap_err().to_string();
        assert!(e("").starts_with("ratings CSV line 1: empty"));
        assert!(e("a,b\n").starts_with("ratings CSV line 1: expected the header"));
        assert_eq!(
            e(&format!("{HEADER}\n\n1,t,human,s,goma,x,4,4,4,4\n")),
            "ratings CSV line 3: `run`: `x` is not a whole number"
        );
        assert!(e(&format!("{HEADER}\n1,t,human\n")).starts_with("ratings CSV line 2: expected 10 fields"));
        assert_eq!(e(&format!("{HEADER}\n1,\"t\n")), "ratings CSV line 2: a quoted field that is never closed");
        assert!(e(&format!("{HEADER}\n1,t\"x,h,s,g,0,4,4,4,4\n")).contains("line 2: a quote inside"));
    }

    #[test]
    fn summaries_give_each_rated_method_its_means_and_intervals() {
        let ratings = vec![
            rating(1, "a", "goma", [7, 6, 5, 1]),
            rating(2, "a", "goma", [5, 6, 3, 3]),
            rating(3, "b", "goma", [6, 6, 4, 2]),
            rating(1, "a", "no-comm", [2, 1, 1, 1]),
        ];
        let methods: Vec<String> = ["goma", "no-comm", "heur-comm"].map(String::from).to_vec();
        let s = summarize_ratings(&ratings, &methods);
        assert_eq!(s.keys().collect::<Vec<_>>(), ["goma", "no-comm"], "heur-comm has no ratings");
        let goma = &s["goma"];
        assert_eq!(goma.n, 3);
        let means: Vec<f64> = ITEMS.iter().map(|i| goma.items[*i].mean).collect();
        assert_eq!(means, [6.0, 6.0, 4.0, 2.0]);
        // helpful 7, 5, 6: sd 1, half-width t(0.975, 2) / sqrt(3) = 4.303 / 1.732.
        let [lo, hi] = goma.items["helpful"].ci95;
        assert!((hi - 6.0 - 2.484).abs() < 1e-3 && (6.0 - lo - 2.484).abs() < 1e-3, "{lo} {hi}");
        assert_eq!(goma.items["understands"], ItemSummary { mean: 6.0, ci95: [6.0, 6.0] }, "no spread");
        assert_eq!(s["no-comm"].items["helpful"], ItemSummary { mean: 2.0, ci95: [2.0, 2.0] });
    }

    #[test]
    fn ratings_go_into_a_domain_entry_only_when_there_are_some() {
        let mut entry = serde_json::json!({"methods": {}, "tests": {}});
        with_ratings(&mut entry, &BTreeMap::new());
        assert!(entry.get("ratings").is_none());
        let s = summarize_ratings(&[rating(1, "a", "goma", [7, 6, 5, 1])], &["goma".to_string()]);
        with_ratings(&mut entry, &s);
        assert_eq!(entry["ratings"]["goma"]["n"], 1);
        assert_eq!(entry["ratings"]["goma"]["too_much"], serde_json::json!({"mean": 1.0, "ci95": [1.0, 1.0]}));
        let back: BTreeMap<String, RatingSummary> = serde_json::from_value(entry["ratings"].clone()).unwrap();
        assert_eq!(back, s);
    }
}
