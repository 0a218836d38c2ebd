//! The page's web server (axum on its own tokio thread; the learning loop
//! stays synchronous and never sees it).
//!
//! Safe by default: it binds where it is told (the command's default is
//! 127.0.0.1), every request must carry the session's random token (query
//! parameter `token` or header `x-teach-token`), answers are POSTs with a
//! small validated JSON body, and it serves only its own page and API —
//! no files from disk.

use super::board::{Board, NotTaken, Refusal};
use super::review::Review;
use anyhow::{Context, Result};
use axum::extract::{DefaultBodyLimit, Query, Request, State};
use axum::http::{header, HeaderValue, StatusCode};
use axum::middleware::{self, Next};
use axum::response::{Html, IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use serde::Deserialize;
use std::net::SocketAddr;
use std::sync::Arc;
use swarm_ppl_shared::teacher::Answer;

/// Largest request body accepted (an answer is ~40 bytes).
pub const MAX_BODY_BYTES: usize = 1024;

/// The header that may carry the token instead of the query parameter.
pub const TOKEN_HEADER: &str = "x-teach-token";

/// What the server shows: a live session's board, or a finished run.
#[derive(Clone)]
pub enum Source {
    /// A live session: the pending comparison and the answers so far.
    Teach(Arc<Board>),
    /// A finished run, read-only.
    Review(Arc<Review>),
}

#[derive(Clone)]
struct App {
    source: Source,
    token: Arc<str>,
    arena: Arc<serde_json::Value>,
    settings: Arc<serde_json::Value>,
}

/// A running server: its address, and a handle to stop it.
pub struct Server {
    addr: SocketAddr,
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

/// A fresh session token: 128 bits from the OS's RNG, hex.
pub fn new_token() -> Result<String> {
    use rand::TryRngCore;
    let mut bytes = [0u8; 16];
    rand::rngs::OsRng
        .try_fill_bytes(&mut bytes)
        .context("reading the OS random number generator for the session token")?;
    Ok(bytes.iter().map(|b| format!("{b:02x}")).collect())
}

impl Server {
    /// Bind `listen` and serve `source` on a thread of its own; every
    /// state carries `arena` (what is drawn) and `settings` (the run's
    /// settings, [`super::view::settings`]).
    pub fn start(
        listen: SocketAddr,
        token: String,
        source: Source,
        arena: serde_json::Value,
        settings: serde_json::Value,
    ) -> Result<Server> {
        let listener = std::net::TcpListener::bind(listen)
            .with_context(|| format!("binding {listen} for the teach page"))?;
        listener.set_nonblocking(true)?;
        let addr = listener.local_addr()?;
        let app = App {
            source,
            token: token.into(),
            arena: Arc::new(arena),
            settings: Arc::new(settings),
        };
        let router = router(app);
        let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
        let rt = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()?;
        let thread = std::thread::Builder::new()
            .name("teach-server".into())
            .spawn(move || {
                rt.block_on(async move {
                    let listener = match tokio::net::TcpListener::from_std(listener) {
                        Ok(l) => l,
                        Err(e) => {
                            tracing::error!("teach server: {e}");
                            return;
                        }
                    };
                    let served = axum::serve(listener, router)
                        .with_graceful_shutdown(async {
                            let _ = stopped.await;
                        })
                        .await;
                    if let Err(e) = served {
                        tracing::error!("teach server: {e}");
                    }
                })
            })?;
        Ok(Server {
            addr,
            stop: Some(stop),
            thread: Some(thread),
        })
    }

    /// The address it listens on.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Stop serving and wait for the server thread.
    pub fn stop(mut self) {
        self.shut();
    }

    fn shut(&mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.shut();
    }
}

fn router(app: App) -> Router {
    Router::new()
        .route("/", get(page))
        .route("/api/state", get(state))
        .route("/api/answer", post(answer))
        .fallback(not_found)
        .layer(DefaultBodyLimit::max(MAX_BODY_BYTES))
        .layer(middleware::from_fn_with_state(app.clone(), guard))
        .with_state(app)
}

/// Every request: the token, then no caching, no sniffing, no referrer
/// (the token is in the page's URL), a strict content policy.
async fn guard(State(app): State<App>, req: Request, next: Next) -> Response {
    let from_query = req.uri().query().and_then(|q| {
        q.split('&')
            .find_map(|kv| kv.strip_prefix("token="))
            .map(str::to_string)
    });
    let from_header = req
        .headers()
        .get(TOKEN_HEADER)
        .and_then(|v| v.to_str().ok())
        .map(str::to_string);
    let given = from_header.or(from_query);
    let mut response = match given {
        Some(t) if same(t.as_bytes(), app.token.as_bytes()) => next.run(req).await,
        Some(_) => refuse(
            StatusCode::FORBIDDEN,
            "wrong token: use the URL teach printed",
        ),
        None => refuse(
            StatusCode::UNAUTHORIZED,
            "a token is required: use the URL teach printed (…/?token=…)",
        ),
    };
    let h = response.headers_mut();
    h.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
    h.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    h.insert(
        header::REFERRER_POLICY,
        HeaderValue::from_static("no-referrer"),
    );
    h.insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static(
            "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; \
             connect-src 'self'; img-src 'self' data:; frame-ancestors 'none'",
        ),
    );
    response
}

/// Compare tokens in time independent of where they differ.
fn same(a: &[u8], b: &[u8]) -> bool {
    a.len() == b.len() && a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

fn refuse(status: StatusCode, message: impl Into<String>) -> Response {
    (status, Json(serde_json::json!({ "error": message.into() }))).into_response()
}

async fn not_found() -> Response {
    refuse(StatusCode::NOT_FOUND, "no such page: the page is at /")
}

/// The page: HTML with its script and style inlined (embedded in the
/// binary; nothing is read from disk).
async fn page() -> Html<String> {
    Html(super::page::html())
}

/// The state request's own parameter; the token is checked (and the rest
/// of the query ignored) by the middleware before this handler runs.
#[derive(Deserialize)]
struct StateQuery {
    item: Option<usize>,
}

async fn state(State(app): State<App>, Query(q): Query<StateQuery>) -> Response {
    let mut body = match &app.source {
        Source::Teach(board) => board.snapshot(),
        Source::Review(review) => match review.snapshot(q.item.unwrap_or(0)) {
            Some(v) => v,
            None => {
                return refuse(
                    StatusCode::NOT_FOUND,
                    format!("no comparison {} in this run", q.item.unwrap_or(0)),
                )
            }
        },
    };
    body["arena"] = (*app.arena).clone();
    body["settings"] = (*app.settings).clone();
    Json(body).into_response()
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AnswerBody {
    id: u64,
    answer: Answer,
}

/// What an answer body must be, as every refusal of one says.
const EXPECTED_BODY: &str =
    "expected a JSON object {\"id\": <pending id>, \"answer\": \"better\"|\"worse\"|\"same\"|\"skip\"}";

/// The body as an [`AnswerBody`]: a JSON object only (serde would also
/// take the array `[id, answer]` for a struct, which the API does not
/// offer), else 400/415 (not JSON) or 422 (JSON of another shape).
fn answer_body(
    body: Result<Json<serde_json::Value>, axum::extract::rejection::JsonRejection>,
) -> Result<AnswerBody, (StatusCode, String)> {
    let Json(value) =
        body.map_err(|e| (e.status(), format!("{EXPECTED_BODY}: {}", e.body_text())))?;
    if !value.is_object() {
        return Err((
            StatusCode::UNPROCESSABLE_ENTITY,
            format!("{EXPECTED_BODY}, not {}", json_kind(&value)),
        ));
    }
    serde_json::from_value(value).map_err(|e| {
        (
            StatusCode::UNPROCESSABLE_ENTITY,
            format!("{EXPECTED_BODY}: {e}"),
        )
    })
}

fn json_kind(v: &serde_json::Value) -> &'static str {
    match v {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "a boolean",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Array(_) => "an array",
        serde_json::Value::Object(_) => "an object",
    }
}

async fn answer(
    State(app): State<App>,
    body: Result<Json<serde_json::Value>, axum::extract::rejection::JsonRejection>,
) -> Response {
    let body = match answer_body(body) {
        Ok(b) => b,
        Err((status, message)) => return refuse(status, message),
    };
    let Source::Teach(board) = &app.source else {
        return refuse(
            StatusCode::CONFLICT,
            "this is a review of a finished run: answers are not taken",
        );
    };
    match board.submit(body.id, body.answer) {
        Ok(()) => Json(serde_json::json!({ "ok": true, "id": body.id })).into_response(),
        Err(NotTaken::Refused(refusal)) => refuse(
            match refusal {
                Refusal::NothingPending | Refusal::Stale { .. } | Refusal::AlreadyAnswered => {
                    StatusCode::CONFLICT
                }
            },
            refusal.message(),
        ),
        Err(NotTaken::Unsaved(e)) => {
            tracing::error!("could not save an answer: {e:#}");
            refuse(
                StatusCode::INTERNAL_SERVER_ERROR,
                format!("the answer could not be saved ({e:#}); it was not taken"),
            )
        }
    }
}
