//! Between goma's symbolic messages and a participant's language: the domains' templates
//! (`goma_envs::*::phrase`), and, when the design names one (`[translator]`), an
//! OpenAI-compatible chat model — asked for what the templates do not understand, and to say
//! the assistant's messages in its own words. A model that fails, or answers with anything
//! goma does not understand, changes nothing: the template sentence stands, or the participant
//! reads "I did not understand". At most [`MAX_MODEL_CALLS`] calls wait for the model at once (a
//! call beyond is not made: as if the model failed); the server calls it with no trial locked.

use std::time::Duration;

use anyhow::{bail, Context, Result};
use goma_envs::study::live::Live;
use serde::Deserialize;
use serde_json::json;

/// `[translator]` of `study.toml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// The API's base URL, e.g. `http://127.0.0.1:8000/v1` (its `/chat/completions` is called).
    pub base_url: String,
    /// The model's name.
    pub model: String,
    /// The environment variable holding the API key (none: no key is sent).
    pub api_key_env: Option<String>,
    /// Seconds a call may take (default 30).
    #[serde(default = "default_timeout")]
    pub timeout_secs: f64,
}

fn default_timeout() -> f64 {
    30.0
}

/// How the study translates.
pub enum Translator {
    /// The templates only.
    Templates,
    /// The templates, then the model.
    Model(Model),
}

/// The most calls of the model at once.
pub const MAX_MODEL_CALLS: usize = 8;

/// An OpenAI-compatible chat model.
pub struct Model {
    agent: ureq::Agent,
    url: String,
    name: String,
    key: Option<String>,
    calls: tokio::sync::Semaphore,
}

impl Translator {
    /// The translator the design asks for.
    pub fn new(file: Option<&ModelFile>) -> Result<Translator> {
        let Some(f) = file else { return Ok(Translator::Templates) };
        if !(f.base_url.starts_with("http://") || f.base_url.starts_with("https://")) {
            bail!("[translator] base_url must start with http:// or https://, not {:?}", f.base_url);
        }
        if !(f.timeout_secs.is_finite() && (0.1..=600.0).contains(&f.timeout_secs)) {
            bail!("[translator] timeout_secs must be between 0.1 and 600");
        }
        let key = match &f.api_key_env {
            Some(var) => {
                Some(std::env::var(var).with_context(|| format!("[translator] api_key_env: ${var} is not set"))?)
            }
            None => None,
        };
        // ureq's TLS needs one process-wide provider; a second install (another translator) is a
        // no-op. rustls deprecates ring's for lacking post-quantum key exchange; aws-lc-rs, which
        // has it, would add a CMake build of a C library to every install.
        #[allow(deprecated)]
        let _ = rustls::crypto::ring::default_provider().install_default();
        let config = ureq::Agent::config_builder()
            .timeout_global(Some(Duration::from_secs_f64(f.timeout_secs)))
            .http_status_as_error(false)
            .build();
        let url = format!("{}/chat/completions", f.base_url.trim_end_matches('/'));
        let calls = tokio::sync::Semaphore::new(MAX_MODEL_CALLS);
        Ok(Translator::Model(Model { agent: config.into(), url, name: f.model.clone(), key, calls }))
    }

    /// The assistant's message as the participant reads it: the model's sentence, or the
    /// template's (`template`) when there is no model or it fails.
    pub fn say(&self, language: Language, symbolic: &str, template: &str) -> String {
        match self {
            Translator::Templates => template.to_string(),
            Translator::Model(m) => {
                let asked = m.ask(&prompt(language, Direction::ToText), symbolic);
                match asked {
                    Ok(text) if !text.is_empty() && text.len() <= goma_envs::study::live::MAX_TEXT => text,
                    Ok(_) => template.to_string(),
                    Err(e) => {
                        eprintln!("warning: the translator's model failed ({e:#}); the template sentence is shown");
                        template.to_string()
                    }
                }
            }
        }
    }

    /// Whether there is a model to ask.
    pub fn has_model(&self) -> bool {
        matches!(self, Translator::Model(_))
    }

    /// The model's symbolic lines for a participant's `text` in `language` (none without a model,
    /// or when it fails); [`accepted`] checks them against the trial.
    pub fn ask_symbolic(&self, language: Language, text: &str) -> Vec<String> {
        let Translator::Model(m) = self else { return Vec::new() };
        match m.ask(&prompt(language, Direction::FromText), text) {
            Ok(answer) => answer
                .lines()
                .map(|l| l.trim().trim_matches('`').to_string())
                .filter(|l| !l.is_empty() && !l.eq_ignore_ascii_case("none"))
                .collect(),
            Err(e) => {
                eprintln!("warning: the translator's model failed ({e:#})");
                Vec::new()
            }
        }
    }
}

/// The model's `lines` when every one is a message `live` understands as it stands.
pub fn accepted(live: &dyn Live, lines: Vec<String>) -> Option<Vec<String>> {
    let valid = |l: &String| live.understand(l).is_ok_and(|m| m == std::slice::from_ref(l));
    (!lines.is_empty() && lines.iter().all(valid)).then_some(lines)
}

impl Model {
    /// One chat completion: the system prompt and few-shot pairs of `prompt`, then `text`.
    fn ask(&self, prompt: &Prompt, text: &str) -> Result<String> {
        let Ok(_call) = self.calls.try_acquire() else {
            bail!("{MAX_MODEL_CALLS} calls wait for the model already");
        };
        let mut messages = vec![json!({"role": "system", "content": prompt.system})];
        for (q, a) in prompt.shots {
            messages.push(json!({"role": "user", "content": q}));
            messages.push(json!({"role": "assistant", "content": a}));
        }
        messages.push(json!({"role": "user", "content": text}));
        let body = json!({"model": self.name, "messages": messages, "temperature": 0});
        let mut request = self.agent.post(&self.url);
        if let Some(key) = &self.key {
            request = request.header("Authorization", &format!("Bearer {key}"));
        }
        let mut response = request.send_json(&body).context("the model's server")?;
        let status = response.status();
        let reply: serde_json::Value =
            response.body_mut().with_config().limit(1 << 20).read_json().context("the model's answer is not JSON")?;
        if !status.is_success() {
            bail!("the model's server answered {status}: {reply}");
        }
        let content = reply.pointer("/choices/0/message/content").and_then(serde_json::Value::as_str);
        Ok(content.context("the model's answer has no choices[0].message.content")?.trim().to_string())
    }
}

/// Which way a prompt translates.
#[derive(Clone, Copy)]
enum Direction {
    ToText,
    FromText,
}

/// The language of a domain's symbolic messages: the translator has a prompt for each.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Language {
    /// The household's messages (objects with ids, places, requests of several predicates).
    Household,
    /// The Overcooked kitchen's (items and their stages).
    Overcooked,
}

impl Language {
    /// The language of the domain named `domain` (as a trial's plan names it).
    pub fn of(domain: &str) -> anyhow::Result<Language> {
        match domain {
            "household" => Ok(Language::Household),
            "overcooked" => Ok(Language::Overcooked),
            other => anyhow::bail!("the translator has no prompt for domain `{other}`"),
        }
    }
}

/// A system prompt and its few-shot pairs.
struct Prompt {
    system: &'static str,
    shots: &'static [(&'static str, &'static str)],
}

fn prompt(language: Language, direction: Direction) -> Prompt {
    const KITCHEN: &str = "You translate between a cooking assistant's symbolic messages and short English sentences. \
        Symbolic messages are `share_info <item>_<stage>` (stages: fresh, held, cooking, ready, assembled) and \
        `ask_info <item>`. Answer with the translation only; for English to symbolic, one message a line, or `none`.";
    const HOUSE: &str = "You translate between a household assistant's symbolic messages and short English sentences. \
        Objects are <class>_<id> in symbolic messages and <class>(<id>) in English; keep every id. Symbolic messages \
        are `request_help <on|inside>_<class>_<target id>:<count> ...`, `ask_info <class>_<id>`, \
        `share_info <on|inside>_<class>_<id>_<place id>` and `dont_know <class>_<id>`. Answer with the translation \
        only; for English to symbolic, one message a line, or `none`.";
    let system = match language {
        Language::Household => HOUSE,
        Language::Overcooked => KITCHEN,
    };
    let shots: &'static [(&str, &str)] = match (language, direction) {
        (Language::Overcooked, Direction::ToText) => &[("share_info potato_cooking", "My potato is cooking.")],
        (Language::Overcooked, Direction::FromText) => {
            &[("My patty is on the stove now.", "share_info patty_cooking"), ("Hello!", "none")]
        }
        (Language::Household, Direction::ToText) => {
            &[("share_info inside_plate_459_306", "The plate (459) is in the fridge (306).")]
        }
        (Language::Household, Direction::FromText) => {
            &[("The plate 459 is in the fridge 306.", "share_info inside_plate_459_306"), ("Hello!", "none")]
        }
    };
    Prompt { system, shots }
}
