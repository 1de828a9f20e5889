//! The study's HTTP server (axum): the participant's pages and API, the researcher's page and
//! API, every input checked (see `docs/study.md`). Blocking work — a step of the assistant, the
//! database — runs on tokio's blocking threads; no lock is held across a call of the
//! translator's model, and the database's lock only around the database.

use std::sync::{Arc, Mutex};

use axum::extract::rejection::JsonRejection;
use axum::extract::{DefaultBodyLimit, Path, Request, State};
use axum::http::{header, HeaderMap, StatusCode};
use axum::middleware::Next;
use axum::response::{Html, IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use serde::Deserialize;
use serde_json::json;

use super::db::{self, Db, Participant, Sender, Trial};
use super::design::Design;
use super::origin::Origins;
use super::session::{self, Playing, Sessions};
use super::translator::Language;
use super::{pages, random_hex, report};
use goma_envs::study::live::MAX_TEXT;
use goma_envs::study::ratings::Scores;

/// The most chat messages that may wait for the participant's next step.
pub const MAX_PENDING: usize = 5;

/// The largest request body, in bytes.
const MAX_BODY: usize = 16 * 1024;

/// What every handler shares.
pub struct App {
    /// The design.
    pub design: Design,
    /// The database.
    pub db: Mutex<Db>,
    /// Held while a participant is added (their number is the next free one).
    pub adding: Mutex<()>,
    /// The trials in memory.
    pub sessions: Sessions,
    /// The researcher's token.
    pub admin_token: String,
    /// The chat's translator.
    pub translator: super::translator::Translator,
    /// The hosts and origins it answers.
    pub origins: Origins,
}

/// An error answer: a status and a message, as `{"error": …}` (with the trial's state, when the
/// page should show it instead).
#[derive(Debug)]
pub struct Failure {
    status: StatusCode,
    message: String,
    state: Option<serde_json::Value>,
}

impl Failure {
    fn new(status: StatusCode, message: impl Into<String>) -> Failure {
        Failure { status, message: message.into(), state: None }
    }
}

impl IntoResponse for Failure {
    fn into_response(self) -> Response {
        let mut body = json!({"error": self.message});
        if let Some(state) = self.state {
            body["state"] = state;
        }
        (self.status, Json(body)).into_response()
    }
}

impl From<anyhow::Error> for Failure {
    /// The detail goes to the server's log under an id; the client reads the id only. A write
    /// the file refused is 503 (the machine's trouble, worth a retry), anything else 500.
    fn from(e: anyhow::Error) -> Failure {
        let id = random_hex(4);
        eprintln!("error {id}: {e:#}");
        if db::is_unwritable(&e) {
            let why = format!("the study's file cannot be written now; please try again in a minute (error {id})");
            return Failure::new(StatusCode::SERVICE_UNAVAILABLE, why);
        }
        Failure::new(StatusCode::INTERNAL_SERVER_ERROR, format!("internal error {id}"))
    }
}

type Answer<T> = Result<T, Failure>;

/// The router of the whole study.
pub fn router(app: Arc<App>) -> Router {
    Router::new()
        .route("/", get(|| async { Html(pages::INDEX) }))
        .route("/p/{token}", get(participant_page))
        .route("/admin", get(|| async { Html(pages::ADMIN) }))
        .route("/static/{file}", get(static_file))
        .route("/api/p/{token}", get(participant_state))
        .route("/api/p/{token}/consent", post(consent))
        .route("/api/p/{token}/trial/{id}", get(trial_state))
        .route("/api/p/{token}/trial/{id}/step", post(step))
        .route("/api/p/{token}/trial/{id}/chat", post(chat))
        .route("/api/p/{token}/trial/{id}/rating", post(rate))
        .route("/api/admin/progress", get(admin_progress))
        .route("/api/admin/participants", post(admin_new_participant))
        .route("/api/admin/summary", get(admin_summary))
        .route("/api/admin/fig3.svg", get(admin_fig3))
        .fallback(|| async { Failure::new(StatusCode::NOT_FOUND, "no such page") })
        .method_not_allowed_fallback(|| async {
            Failure::new(StatusCode::METHOD_NOT_ALLOWED, "method not allowed here")
        })
        .layer(DefaultBodyLimit::max(MAX_BODY))
        .layer(axum::middleware::from_fn(read_body))
        .layer(axum::middleware::from_fn_with_state(app.clone(), check_host))
        .layer(axum::middleware::map_response(secure_headers))
        .with_state(app)
}

/// Refuse (421) a request whose `Host` is not one this server answers to, before any handler.
async fn check_host(State(app): State<Arc<App>>, request: Request, next: Next) -> Response {
    let host = request.headers().get(header::HOST).and_then(|h| h.to_str().ok()).unwrap_or("");
    if app.origins.host_allowed(host) {
        return next.run(request).await;
    }
    let shown: String = host.chars().take(80).collect();
    let why = format!("this server does not answer to host {shown:?} (see allowed_hosts in docs/study.md)");
    Failure::new(StatusCode::MISDIRECTED_REQUEST, why).into_response()
}

/// Read the whole body within [`super::listen::BODY_TIMEOUT`] and [`MAX_BODY`] (408, 413), so
/// that no handler waits for a client that trickles it.
async fn read_body(request: Request, next: Next) -> Response {
    let (parts, body) = request.into_parts();
    let limit = super::listen::BODY_TIMEOUT;
    match tokio::time::timeout(limit, axum::body::to_bytes(body, MAX_BODY)).await {
        Ok(Ok(bytes)) => next.run(Request::from_parts(parts, axum::body::Body::from(bytes))).await,
        Ok(Err(e)) if too_large(&e) => {
            Failure::new(StatusCode::PAYLOAD_TOO_LARGE, format!("a request body is at most {MAX_BODY} bytes"))
                .into_response()
        }
        Ok(Err(_)) => Failure::new(StatusCode::BAD_REQUEST, "the request's body could not be read").into_response(),
        Err(_) => {
            let why = format!("the request's body did not arrive within {} s", limit.as_secs());
            Failure::new(StatusCode::REQUEST_TIMEOUT, why).into_response()
        }
    }
}

/// Headers every answer carries: no framing, no referrer (the URL holds the participant's
/// token), only this server's scripts and styles.
async fn secure_headers(mut response: Response) -> Response {
    let h = response.headers_mut();
    h.insert(header::REFERRER_POLICY, header::HeaderValue::from_static("no-referrer"));
    h.insert(header::X_FRAME_OPTIONS, header::HeaderValue::from_static("DENY"));
    h.insert(header::X_CONTENT_TYPE_OPTIONS, header::HeaderValue::from_static("nosniff"));
    h.insert(
        header::CONTENT_SECURITY_POLICY,
        header::HeaderValue::from_static(
            "default-src 'self'; img-src 'self' blob: data:; style-src 'self'; frame-ancestors 'none'; form-action 'self'",
        ),
    );
    response
}

/// Whether a body was refused for its size.
fn too_large(e: &axum::Error) -> bool {
    std::error::Error::source(e).is_some_and(<dyn std::error::Error>::is::<http_body_util::LengthLimitError>)
}

/// Run `f` on a blocking thread (a panic in it is an internal error, its text in the log).
async fn blocking<T: Send + 'static>(f: impl FnOnce() -> Answer<T> + Send + 'static) -> Answer<T> {
    tokio::task::spawn_blocking(f).await.map_err(|e| Failure::from(anyhow::anyhow!("a handler failed: {e}")))?
}

async fn static_file(Path(file): Path<String>) -> Answer<Response> {
    let (body, kind) = match file.as_str() {
        "study.js" => (pages::STUDY_JS, "text/javascript; charset=utf-8"),
        "admin.js" => (pages::ADMIN_JS, "text/javascript; charset=utf-8"),
        "study.css" => (pages::STUDY_CSS, "text/css; charset=utf-8"),
        _ => return Err(Failure::new(StatusCode::NOT_FOUND, "no such file")),
    };
    Ok(([(header::CONTENT_TYPE, kind), (header::CACHE_CONTROL, "no-cache")], body).into_response())
}

/// A token is 32 hex digits; anything else is no participant's (checked before the database).
fn well_formed(token: &str) -> bool {
    token.len() == 32 && token.bytes().all(|b| b.is_ascii_hexdigit())
}

fn find_participant(app: &App, token: &str) -> Answer<Participant> {
    let none = || Failure::new(StatusCode::NOT_FOUND, "no such participant link");
    if !well_formed(token) {
        return Err(none());
    }
    db::lock(&app.db).participant(token)?.ok_or_else(none)
}

async fn participant_page(State(app): State<Arc<App>>, Path(token): Path<String>) -> Answer<Response> {
    blocking(move || find_participant(&app, &token)).await?;
    Ok(Html(pages::PARTICIPANT).into_response())
}

/// A POST's checks: the participant's CSRF value in `X-Goma-Csrf`, and no foreign `Origin` (one
/// of the allowed hosts, or the public origin).
fn check_post(origins: &Origins, headers: &HeaderMap, participant: &Participant) -> Answer<()> {
    if let Some(origin) = headers.get(header::ORIGIN) {
        let origin = origin.to_str().unwrap_or("");
        if !origins.origin_allowed(origin) {
            let shown: String = origin.chars().take(80).collect();
            return Err(Failure::new(StatusCode::FORBIDDEN, format!("requests from {shown} are refused")));
        }
    }
    let csrf = headers.get("x-goma-csrf").and_then(|h| h.to_str().ok()).unwrap_or("");
    if csrf.is_empty() || csrf != participant.csrf {
        return Err(Failure::new(StatusCode::FORBIDDEN, "missing or wrong X-Goma-Csrf header (reload the page)"));
    }
    Ok(())
}

/// The request's JSON body.
type Body = Result<Json<serde_json::Value>, JsonRejection>;

/// A JSON object body as `T`, or a 4xx naming what is wrong with it (serde would also take an
/// array of the fields in order: refused).
fn body<T: serde::de::DeserializeOwned>(json: Body) -> Answer<T> {
    let Json(value) = json.map_err(|e| Failure::new(e.status(), format!("bad request body: {}", e.body_text())))?;
    if !value.is_object() {
        return Err(Failure::new(StatusCode::UNPROCESSABLE_ENTITY, "bad request body: expected a JSON object"));
    }
    serde_json::from_value(value)
        .map_err(|e| Failure::new(StatusCode::UNPROCESSABLE_ENTITY, format!("bad request body: {e}")))
}

/// The trial this participant may act in now: its first trial not both over and rated.
fn current(trials: &[Trial]) -> Option<&Trial> {
    trials.iter().find(|t| !(t.record.is_some() && t.rated))
}

async fn participant_state(State(app): State<Arc<App>>, Path(token): Path<String>) -> Answer<Json<serde_json::Value>> {
    blocking(move || {
        let p = find_participant(&app, &token)?;
        let trials = db::lock(&app.db).trials(Some(p.id))?;
        let list: Vec<serde_json::Value> = trials
            .iter()
            .map(|t| json!({"id": t.public_id, "position": t.plan.position, "domain": t.plan.domain,
                            "label": t.label, "done": t.record.is_some(), "rated": t.rated}))
            .collect();
        let now = current(&trials).map(|t| t.public_id.clone());
        Ok(Json(json!({"consented": p.consented, "csrf": p.csrf, "trials": list, "finished": now.is_none(), "current": now})))
    })
    .await
}

async fn consent(
    State(app): State<Arc<App>>,
    Path(token): Path<String>,
    headers: HeaderMap,
    json: Body,
) -> Answer<StatusCode> {
    blocking(move || {
        let p = poster(&app, &token, &headers)?;
        body::<serde_json::Map<String, serde_json::Value>>(json)?;
        db::lock(&app.db).consent(p.id)?;
        Ok(StatusCode::NO_CONTENT)
    })
    .await
}

/// The participant's trial `id`: 404 unless it is theirs.
fn find_trial(app: &App, p: &Participant, id: &str) -> Answer<(Trial, Vec<Trial>)> {
    let trials = db::lock(&app.db).trials(Some(p.id))?;
    let trial = trials.iter().find(|t| t.public_id == id).cloned();
    trial.map(|t| (t, trials)).ok_or_else(|| Failure::new(StatusCode::NOT_FOUND, "no such trial"))
}

/// The participant may act in `trial` now: consented, and every earlier trial over and rated.
fn may_play(p: &Participant, trial: &Trial, trials: &[Trial]) -> Answer<()> {
    if !p.consented {
        return Err(Failure::new(StatusCode::CONFLICT, "consent first"));
    }
    is_current(trial, trials)
}

/// `trial` is the participant's current one (the only one kept in memory for them).
fn is_current(trial: &Trial, trials: &[Trial]) -> Answer<()> {
    if current(trials).is_none_or(|c| c.id != trial.id) {
        return Err(Failure::new(
            StatusCode::CONFLICT,
            "this is not the current trial (an earlier one is not over and rated, or this one is rated)",
        ));
    }
    Ok(())
}

/// The participant of a POST, its CSRF value and origin checked.
fn poster(app: &App, token: &str, headers: &HeaderMap) -> Answer<Participant> {
    let p = find_participant(app, token)?;
    check_post(&app.origins, headers, &p)?;
    Ok(p)
}

/// The participant's trial `id`, when they may act in it now.
fn playable(app: &App, p: &Participant, id: &str) -> Answer<Trial> {
    let (trial, trials) = find_trial(app, p, id)?;
    may_play(p, &trial, &trials)?;
    Ok(trial)
}

/// `f` on the trial's live state (replayed first when not in memory).
fn with_trial<R>(app: &App, trial: &Trial, f: impl FnOnce(&mut Playing) -> R) -> Answer<R> {
    Ok(app.sessions.with(&app.design, &app.db, trial, f)?)
}

/// The trial's state as the page reads it (see `docs/study.md`).
fn state_of(app: &App, trial: &Trial, playing: &Playing) -> Answer<serde_json::Value> {
    let messages = db::lock(&app.db).messages(trial.id)?;
    Ok(session::state(trial, playing, &messages))
}

async fn trial_state(
    State(app): State<Arc<App>>,
    Path((token, id)): Path<(String, String)>,
) -> Answer<Json<serde_json::Value>> {
    blocking(move || {
        let p = find_participant(&app, &token)?;
        let (trial, trials) = find_trial(&app, &p, &id)?;
        is_current(&trial, &trials)?;
        Ok(Json(with_trial(&app, &trial, |playing| state_of(&app, &trial, playing))??))
    })
    .await
}

/// `POST …/step`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StepBody {
    t: u32,
    action: String,
}

async fn step(
    State(app): State<Arc<App>>,
    Path((token, id)): Path<(String, String)>,
    headers: HeaderMap,
    json: Body,
) -> Answer<Json<serde_json::Value>> {
    blocking(move || {
        let p = poster(&app, &token, &headers)?;
        let request: StepBody = body(json)?;
        let trial = playable(&app, &p, &id)?;
        // A step whose write failed is forgotten with the trial's memory (replayed from the file).
        let keep = |r: &Answer<session::Played>| r.as_ref().err().is_none_or(|f| !f.status.is_server_error());
        let stepped = |playing: &mut Playing| take_step(&app, &trial, playing, &request);
        let played = app.sessions.with_checked(&app.design, &app.db, &trial, stepped, keep)??;
        reword(&app, &trial, &played);
        Ok(Json(with_trial(&app, &trial, |playing| state_of(&app, &trial, playing))??))
    })
    .await
}

/// The step `request` asks for, when it is the trial's next and its action is offered now
/// (nothing is stored otherwise).
fn take_step(app: &App, trial: &Trial, playing: &mut Playing, request: &StepBody) -> Answer<session::Played> {
    let t = playing.live().t();
    let why = if playing.live().is_done() {
        Some("the trial is over".to_string())
    } else if request.t < t {
        Some("that step was taken already".to_string())
    } else if request.t > t {
        Some(format!("the trial is at step {t}"))
    } else {
        None
    };
    if let Some(why) = why {
        return Err(Failure { state: Some(state_of(app, trial, playing)?), ..Failure::new(StatusCode::CONFLICT, why) });
    }
    if !playing.offers(&request.action) {
        let shown: String = request.action.chars().take(40).collect();
        let why = format!("action {shown:?} is not offered now (choose one of the view's actions)");
        return Err(Failure::new(StatusCode::UNPROCESSABLE_ENTITY, why));
    }
    session::play(&app.db, trial, playing, &request.action).map_err(|e| match e {
        session::PlayError::Refused(bad) => Failure::new(StatusCode::UNPROCESSABLE_ENTITY, bad.to_string()),
        session::PlayError::Failed(e) => e.into(),
    })
}

/// The assistant's messages of `played` in the model's words, when there is a model (no lock
/// held while it answers; the template's sentence stays when it fails).
fn reword(app: &App, trial: &Trial, played: &session::Played) {
    if !app.translator.has_model() {
        return;
    }
    let language = match Language::of(&trial.plan.domain) {
        Ok(language) => language,
        Err(e) => return eprintln!("warning: the template's sentences stay: {e:#}"),
    };
    for (said, id) in played.step.assistant_says.iter().zip(&played.said) {
        let text = app.translator.say(language, &said.symbolic, &said.text);
        if text != said.text {
            if let Err(e) = db::lock(&app.db).reword(*id, &text) {
                eprintln!("warning: the model's sentence for message {id} was not stored ({e:#})");
            }
        }
    }
}

/// `POST …/chat`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ChatBody {
    text: String,
}

async fn chat(
    State(app): State<Arc<App>>,
    Path((token, id)): Path<(String, String)>,
    headers: HeaderMap,
    json: Body,
) -> Answer<Json<serde_json::Value>> {
    blocking(move || {
        let p = poster(&app, &token, &headers)?;
        let text = chat_text(body::<ChatBody>(json)?.text)?;
        let trial = playable(&app, &p, &id)?;
        let by_templates = with_trial(&app, &trial, |playing| {
            may_chat(&app, &trial, playing).map(|()| playing.live().understand(&text))
        })??;
        let understood = match by_templates {
            Ok(symbolic) => symbolic,
            Err(not_understood) if !app.translator.has_model() => {
                return Err(Failure::new(StatusCode::UNPROCESSABLE_ENTITY, not_understood.0));
            }
            Err(not_understood) => {
                let lines = app.translator.ask_symbolic(Language::of(&trial.plan.domain)?, &text);
                let checked = with_trial(&app, &trial, |playing| super::translator::accepted(playing.live(), lines))?;
                checked.ok_or_else(|| Failure::new(StatusCode::UNPROCESSABLE_ENTITY, not_understood.0))?
            }
        };
        let state = with_trial(&app, &trial, |playing| {
            may_chat(&app, &trial, playing)?;
            db::lock(&app.db).add_chat(trial.id, playing.live().t(), &text, &understood)?;
            state_of(&app, &trial, playing)
        })??;
        Ok(Json(json!({"understood": understood, "state": state})))
    })
    .await
}

/// A chat message's text, checked: at most [`MAX_TEXT`] bytes, not blank, no control characters.
fn chat_text(text: String) -> Answer<String> {
    if text.len() > MAX_TEXT {
        return Err(Failure::new(StatusCode::PAYLOAD_TOO_LARGE, format!("a message is at most {MAX_TEXT} bytes")));
    }
    if text.trim().is_empty() || text.chars().any(|c| c.is_control() && c != '\n') {
        return Err(Failure::new(
            StatusCode::UNPROCESSABLE_ENTITY,
            "a message is text, not empty, without control characters",
        ));
    }
    Ok(text)
}

/// The participant may chat in `playing` now: it has an assistant, is not over, and fewer than
/// [`MAX_PENDING`] messages wait.
fn may_chat(app: &App, trial: &Trial, playing: &Playing) -> Answer<()> {
    if playing.live().is_done() || !playing.live().has_chat() {
        return Err(Failure::new(StatusCode::CONFLICT, "no chat now (the trial is over, or has no assistant)"));
    }
    let messages = db::lock(&app.db).messages(trial.id)?;
    if messages.iter().filter(|m| m.sender == Sender::Participant && m.heard_at.is_none()).count() >= MAX_PENDING {
        let why = format!("at most {MAX_PENDING} messages wait for your next move");
        return Err(Failure::new(StatusCode::TOO_MANY_REQUESTS, why));
    }
    Ok(())
}

async fn rate(
    State(app): State<Arc<App>>,
    Path((token, id)): Path<(String, String)>,
    headers: HeaderMap,
    json: Body,
) -> Answer<StatusCode> {
    blocking(move || {
        let p = poster(&app, &token, &headers)?;
        let ratings = body::<Scores>(json)?
            .checked()
            .map_err(|bad| Failure::new(StatusCode::UNPROCESSABLE_ENTITY, bad.to_string()))?;
        let (trial, _) = find_trial(&app, &p, &id)?;
        if trial.record.is_none() {
            return Err(Failure::new(StatusCode::CONFLICT, "the trial is not over yet"));
        }
        if !db::lock(&app.db).rate(trial.id, ratings)? {
            return Err(Failure::new(StatusCode::CONFLICT, "this trial is rated already"));
        }
        app.sessions.drop_trial(trial.id);
        Ok(StatusCode::NO_CONTENT)
    })
    .await
}

/// The researcher's token in `Authorization: Bearer …`, or 401.
fn admin(app: &App, headers: &HeaderMap) -> Answer<()> {
    let given =
        headers.get(header::AUTHORIZATION).and_then(|h| h.to_str().ok()).and_then(|h| h.strip_prefix("Bearer "));
    match given {
        Some(t) if constant_time_eq(t.as_bytes(), app.admin_token.as_bytes()) => Ok(()),
        _ => Err(Failure::new(StatusCode::UNAUTHORIZED, "missing or wrong admin token")),
    }
}

/// Equality that takes as long for any two strings of one length.
fn constant_time_eq(a: &[u8], b: &[u8]) -> bool {
    a.len() == b.len() && a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

async fn admin_progress(State(app): State<Arc<App>>, headers: HeaderMap) -> Answer<Json<serde_json::Value>> {
    admin(&app, &headers)?;
    blocking(move || {
        let (stored, participants) = {
            let db = db::lock(&app.db);
            (report::Stored::read(&db)?, db.participants()?)
        };
        Ok(Json(report::progress(&stored, &participants)))
    })
    .await
}

async fn admin_new_participant(
    State(app): State<Arc<App>>,
    headers: HeaderMap,
    json: Body,
) -> Answer<Json<serde_json::Value>> {
    admin(&app, &headers)?;
    body::<serde_json::Map<String, serde_json::Value>>(json)?;
    blocking(move || {
        let added = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            super::add_participant(&app.design, &app.db, &app.adding)
        }));
        let p = added.map_err(|_| anyhow::anyhow!("adding a participant panicked"))??;
        Ok(Json(json!({"token": p.token, "link": format!("/p/{}", p.token), "number": p.number})))
    })
    .await
}

async fn admin_summary(State(app): State<Arc<App>>, headers: HeaderMap) -> Answer<Json<serde_json::Value>> {
    admin(&app, &headers)?;
    blocking(move || {
        let stored = report::Stored::read(&db::lock(&app.db))?;
        let export = report::Export::of_stored(&stored, &app.design.methods(), app.design.seed)?;
        Ok(Json(export.summary))
    })
    .await
}

async fn admin_fig3(State(app): State<Arc<App>>, headers: HeaderMap) -> Answer<Response> {
    admin(&app, &headers)?;
    blocking(move || {
        let stored = report::Stored::read(&db::lock(&app.db))?;
        let export = report::Export::of_stored(&stored, &app.design.methods(), app.design.seed)?;
        let svg = goma_envs::picture::fig3::summary_svg(&export.summary)
            .map_err(|e| Failure::new(StatusCode::CONFLICT, format!("no plot yet: {e}")))?;
        Ok(([(header::CONTENT_TYPE, "image/svg+xml")], svg).into_response())
    })
    .await
}

/// A fresh random id (for trials).
pub fn trial_id() -> String {
    random_hex(8)
}
