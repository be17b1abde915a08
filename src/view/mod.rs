//! `froth view`: a local web server with one page that plays a run's snapshots, plots its
//! timeseries and shows its config and summary — or, live, runs a simulation and lets the
//! page watch and steer it. `target` checks request targets, `routes` answers them, `runs`
//! finds and reads run directories, `live` holds the simulation thread and its frame slot,
//! `assets` the page (from `web/`, built in).

pub mod assets;
pub mod live;
pub mod routes;
pub mod runs;
pub mod target;

use std::net::{IpAddr, SocketAddr};
use std::sync::Arc;

use crate::error::{FrothError, Result};
pub use live::{Live, LiveOptions};
pub use routes::App;

/// A bound server, not yet serving.
pub struct Server {
    http: tiny_http::Server,
    pub address: SocketAddr,
}

/// Listens on `host:port` (0: a free port).
pub fn bind(host: IpAddr, port: u16) -> Result<Server> {
    let wanted = SocketAddr::new(host, port);
    let http = tiny_http::Server::http(wanted).map_err(|e| {
        FrothError::config(
            "command line",
            "--port",
            format!("cannot listen on {wanted}: {e}; choose another --port (0 picks a free one)"),
        )
    })?;
    let address = match http.server_addr() {
        tiny_http::ListenAddr::IP(a) => a,
        #[allow(unreachable_patterns)]
        _ => wanted,
    };
    Ok(Server { http, address })
}

impl Server {
    /// The page's address.
    pub fn url(&self) -> String {
        format!("http://{}/", self.address)
    }

    /// Answers requests until the process ends, each on its own thread, so that a slow or
    /// stalled client holds up nothing but itself.
    pub fn serve(self, app: App) {
        let app = Arc::new(app);
        let hosts = allowed_hosts(self.address);
        let hosts = Arc::new(hosts);
        for request in self.http.incoming_requests() {
            let (app, hosts) = (app.clone(), hosts.clone());
            // A thread that cannot be started drops its request (the client sees it closed).
            let _ = std::thread::Builder::new()
                .name("froth-view-request".into())
                .spawn(move || respond(&app, &hosts, request));
        }
    }
}

/// Host headers a loopback server answers: a page on another site that resolves its own name
/// to 127.0.0.1 (DNS rebinding) sends its own name and is refused. `None`: any host.
fn allowed_hosts(address: SocketAddr) -> Option<Vec<String>> {
    if !address.ip().is_loopback() {
        return None;
    }
    let port = address.port();
    Some(vec![
        format!("127.0.0.1:{port}"),
        format!("localhost:{port}"),
        format!("[::1]:{port}"),
        address.to_string(),
    ])
}

fn respond(app: &App, hosts: &Option<Vec<String>>, mut request: tiny_http::Request) {
    let header = |name: &'static str| {
        request
            .headers()
            .iter()
            .find(|h| h.field.equiv(name))
            .map(|h| h.value.as_str().to_string())
    };
    let host = header("Host");
    let json_body = header("Content-Type").is_some_and(|t| {
        t.split(';')
            .next()
            .is_some_and(|m| m.trim().eq_ignore_ascii_case("application/json"))
    });
    let reply = match (hosts, &host) {
        (Some(allowed), Some(h)) if !allowed.iter().any(|a| a.eq_ignore_ascii_case(h)) => {
            routes::Reply {
                status: 403,
                content_type: "text/plain; charset=utf-8",
                body: b"froth view answers only requests to its own address".to_vec(),
                headers: Vec::new(),
            }
        }
        _ => {
            let method = request.method().as_str().to_string();
            let url = request.url().to_string();
            routes::handle(
                app,
                routes::Request {
                    method: &method,
                    url: &url,
                    json_body,
                    body: request.as_reader(),
                },
            )
        }
    };
    let mut response = tiny_http::Response::from_data(reply.body).with_status_code(reply.status);
    let fixed = [
        ("Content-Type", reply.content_type.to_string()),
        ("Cache-Control", "no-store".to_string()),
        ("X-Content-Type-Options", "nosniff".to_string()),
    ];
    for (name, value) in fixed.into_iter().chain(reply.headers) {
        if let Ok(h) = tiny_http::Header::from_bytes(name.as_bytes(), value.as_bytes()) {
            response.add_header(h);
        }
    }
    // A client that went away is no error of ours.
    let _ = request.respond(response);
}
