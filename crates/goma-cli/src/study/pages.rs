//! The pages the server sends: plain HTML, JavaScript and CSS in `pages/`, built into the binary
//! (no build step, nothing fetched from elsewhere).

/// `/`: what this server is.
pub const INDEX: &str = "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>goma study</title>\
<link rel=\"stylesheet\" href=\"/static/study.css\"></head><body><main class=\"index\"><h1>goma study</h1>\
<p>Participants: open the link you were given.</p><p>Researchers: <a href=\"/admin\">the study's page</a>.</p>\
</main></body></html>";
/// `/p/TOKEN`: the participant's page.
pub const PARTICIPANT: &str = include_str!("pages/participant.html");
/// `/admin`: the researcher's page.
pub const ADMIN: &str = include_str!("pages/admin.html");
/// `/static/study.js`.
pub const STUDY_JS: &str = include_str!("pages/study.js");
/// `/static/admin.js`.
pub const ADMIN_JS: &str = include_str!("pages/admin.js");
/// `/static/study.css`.
pub const STUDY_CSS: &str = include_str!("pages/study.css");
