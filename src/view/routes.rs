//! Requests to replies. GET (and HEAD) read; POST is taken only by the live controls; every
//! other request is refused. Anything not routed here is 404, whatever it looks like.

use std::io::Read;
use std::sync::Arc;
use std::time::Duration;

use serde_json::{json, Value};

use super::live::Live;
use super::runs::{self, Listing, Run};
use super::target::{digits, Target};

/// What `froth view` serves: finished (or growing) run directories, or a live simulation.
pub enum App {
    Runs(Listing),
    Live(Arc<Live>),
}

/// A reply to send.
pub struct Reply {
    pub status: u16,
    pub content_type: &'static str,
    pub body: Vec<u8>,
    pub headers: Vec<(&'static str, String)>,
}

impl Reply {
    fn ok(content_type: &'static str, body: Vec<u8>) -> Self {
        Self {
            status: 200,
            content_type,
            body,
            headers: Vec::new(),
        }
    }

    fn json(value: &Value) -> Self {
        Self::ok("application/json", value.to_string().into_bytes())
    }

    fn error(status: u16, message: &str) -> Self {
        Self {
            status,
            content_type: "application/json",
            body: json!({ "error": message }).to_string().into_bytes(),
            headers: Vec::new(),
        }
    }

    fn not_found() -> Self {
        Self::error(404, "not found")
    }

    fn method_not_allowed(allow: &'static str) -> Self {
        let mut r = Self::error(405, "method not allowed");
        r.headers.push(("Allow", allow.to_string()));
        r
    }
}

/// A request, as far as the routes need it.
pub struct Request<'a> {
    pub method: &'a str,
    pub url: &'a str,
    /// Only `application/json` bodies are taken: a page elsewhere cannot send one to this
    /// server without the browser asking first (and it is never answered).
    pub json_body: bool,
    pub body: &'a mut dyn Read,
}

/// The most a control's body may hold.
const MAX_BODY: u64 = 4096;

/// How long a frame request waits for a frame newer than the one it names.
const LONG_POLL: Duration = Duration::from_secs(10);

pub fn handle(app: &App, request: Request) -> Reply {
    let Some(target) = Target::parse(request.url) else {
        return Reply::not_found();
    };
    match request.method {
        "GET" | "HEAD" => get(app, &target),
        "POST" => match (app, target.segments.as_slice()) {
            (App::Live(live), ["api", "live", action]) => post(live, action, request),
            _ => Reply::method_not_allowed("GET, HEAD"),
        },
        _ => Reply::method_not_allowed("GET, HEAD"),
    }
}

fn get(app: &App, target: &Target) -> Reply {
    let segments = target.segments.as_slice();
    match segments {
        [] => asset("index.html"),
        [name] => asset(name),
        ["api", "info"] => Reply::json(&json!({
            "mode": match app { App::Runs(_) => "runs", App::Live(_) => "live" },
            "version": env!("CARGO_PKG_VERSION"),
        })),
        ["api", "runs"] => match app {
            App::Runs(listing) => Reply::json(&Value::Array(
                listing
                    .runs
                    .iter()
                    .enumerate()
                    .map(|(i, r)| runs::info(i, r, listing))
                    .collect(),
            )),
            App::Live(_) => Reply::json(&json!([])),
        },
        ["api", "sweeps"] => match app {
            App::Runs(listing) => Reply::json(&listing.sweeps_json()),
            App::Live(_) => Reply::json(&json!([])),
        },
        ["api", "run", index, rest @ ..] => match app {
            App::Runs(listing) => {
                let Some(i) = digits(index)
                    .and_then(|i| usize::try_from(i).ok())
                    .filter(|&i| i < listing.len())
                else {
                    return Reply::not_found();
                };
                if rest == ["figures"] {
                    return match listing.figures(i) {
                        Ok(v) => Reply::json(&v),
                        Err(e) => Reply::error(422, &e.to_string()),
                    };
                }
                run_file(&listing.runs[i], rest)
            }
            App::Live(_) => Reply::not_found(),
        },
        ["api", "live", rest @ ..] => match app {
            App::Live(live) => live_get(live, rest, target),
            App::Runs(_) => Reply::not_found(),
        },
        _ => Reply::not_found(),
    }
}

fn asset(name: &str) -> Reply {
    match super::assets::asset(name) {
        Some((content_type, bytes)) => Reply::ok(content_type, bytes.to_vec()),
        None => Reply::not_found(),
    }
}

/// A file of `run`: one of its fixed files, its snapshot list, or a snapshot its listing holds.
fn run_file(run: &Run, rest: &[&str]) -> Reply {
    let read = |path: &std::path::Path, content_type| match std::fs::read(path) {
        Ok(bytes) => Reply::ok(content_type, bytes),
        Err(_) => Reply::not_found(),
    };
    match rest {
        ["snapshots"] => Reply::json(&Value::Array(
            runs::snapshots(run)
                .into_iter()
                .map(|s| json!({ "name": s.name, "mcs": s.mcs }))
                .collect(),
        )),
        ["snapshot", name] => match runs::snapshot_named(run, name) {
            Some(s) => read(&s.path, "application/octet-stream"),
            None => Reply::not_found(),
        },
        [what] => match runs::FILES.iter().find(|(route, _, _)| route == what) {
            Some((_, file, content_type)) => read(&run.root.join(file), content_type),
            None => Reply::not_found(),
        },
        _ => Reply::not_found(),
    }
}

fn live_get(live: &Live, rest: &[&str], target: &Target) -> Reply {
    match rest {
        ["state"] => {
            live.viewer_arrived();
            match serde_json::to_value(live.status()) {
                Ok(v) => Reply::json(&v),
                Err(_) => Reply::error(500, "cannot encode the state"),
            }
        }
        ["frame"] => {
            live.viewer_arrived();
            match live.frame_after(target.number("after"), LONG_POLL) {
                Some(frame) => {
                    let mut r = Reply::ok("application/octet-stream", frame.npy().to_vec());
                    r.headers = vec![
                        ("X-Froth-Generation", frame.generation.to_string()),
                        ("X-Froth-Mcs", frame.mcs.to_string()),
                        ("X-Froth-Angle", frame.angle_deg.to_string()),
                    ];
                    r
                }
                // Nothing newer yet: ask again.
                None => Reply {
                    status: 204,
                    content_type: "application/json",
                    body: Vec::new(),
                    headers: Vec::new(),
                },
            }
        }
        ["rows"] => {
            let from = target.number("from").unwrap_or(0);
            let from = usize::try_from(from).unwrap_or(usize::MAX);
            let rows = live.rows_from(from);
            match serde_json::to_value(&rows) {
                Ok(v) => Reply::json(&json!({ "from": from, "rows": v })),
                Err(_) => Reply::error(500, "cannot encode the rows"),
            }
        }
        ["figures"] => Reply::json(&live.figures()),
        ["config"] => Reply::ok(
            "text/plain; charset=utf-8",
            live.config_toml.clone().into_bytes(),
        ),
        _ => Reply::not_found(),
    }
}

/// A live control: `pause`, `resume`, `step`, `save` (no body needed), `temperature`
/// (`{"temperature": T}`) or `angle` (`{"angle_deg": θ}`).
fn post(live: &Live, action: &str, request: Request) -> Reply {
    if !matches!(
        action,
        "pause" | "resume" | "step" | "save" | "temperature" | "angle"
    ) {
        return Reply::method_not_allowed("GET, HEAD");
    }
    let mut bytes = Vec::new();
    if request
        .body
        .take(MAX_BODY + 1)
        .read_to_end(&mut bytes)
        .is_err()
    {
        return Reply::error(400, "the request body could not be read");
    }
    if bytes.len() as u64 > MAX_BODY {
        return Reply::error(
            413,
            "the body is too large (a control is a small JSON object)",
        );
    }
    if !request.json_body {
        return Reply::error(415, "controls take Content-Type: application/json");
    }
    let body: Value = if bytes.iter().all(u8::is_ascii_whitespace) {
        json!({})
    } else {
        match serde_json::from_slice(&bytes) {
            Ok(v @ Value::Object(_)) => v,
            _ => return Reply::error(400, "the body must be a JSON object"),
        }
    };
    let number = |key: &str, bound: crate::bounds::Real| -> Result<f64, Reply> {
        body.get(key).and_then(Value::as_f64).ok_or_else(|| {
            Reply::error(
                400,
                &format!("expected {{\"{key}\": <number>}}, {}", bound.allowed()),
            )
        })
    };
    let done = || Reply::json(&json!({ "ok": true }));
    match action {
        "pause" => {
            live.pause();
            done()
        }
        "resume" => {
            live.resume();
            done()
        }
        "step" => {
            live.step();
            done()
        }
        "temperature" => match number("temperature", crate::bounds::TEMPERATURE) {
            Ok(t) => match live.set_temperature(t) {
                Ok(()) => done(),
                Err(e) => Reply::error(400, &e.0),
            },
            Err(r) => r,
        },
        "angle" => match number("angle_deg", crate::bounds::SHEAR_ANGLE) {
            Ok(a) => match live.set_angle(a) {
                Ok(()) => done(),
                Err(e) => Reply::error(400, &e.0),
            },
            Err(r) => r,
        },
        _ => match live.save() {
            Ok(dir) => Reply::json(&json!({ "ok": true, "dir": dir.display().to_string() })),
            Err(e) => Reply::error(500, &e),
        },
    }
}
