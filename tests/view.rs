//! `froth view` as a client meets it: the run list and files over HTTP, traversal attempts
//! (sent raw, so that no client library tidies the path first), refused writes, bad command
//! lines, and live mode: controls, validation, saving, and clients that stall or vanish
//! without holding the simulation back.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

fn froth() -> Command {
    Command::new(env!("CARGO_BIN_EXE_froth"))
}

/// A `froth view` process, killed when dropped.
struct Server {
    child: Child,
    port: u16,
}

/// The body of a chunked HTTP/1.1 response: each chunk's size in hex on its own line, then
/// its bytes, to a chunk of size 0.
fn dechunk(mut rest: &[u8]) -> Vec<u8> {
    let mut body = Vec::new();
    loop {
        let line_end = rest
            .windows(2)
            .position(|w| w == b"\r\n")
            .expect("a chunk size line");
        let size_text = String::from_utf8_lossy(&rest[..line_end]).to_string();
        let size = usize::from_str_radix(size_text.split(';').next().unwrap().trim(), 16)
            .unwrap_or_else(|_| panic!("a chunk size, got {size_text:?}"));
        rest = &rest[line_end + 2..];
        if size == 0 {
            return body;
        }
        body.extend_from_slice(&rest[..size]);
        rest = &rest[size + 2..];
    }
}

impl Server {
    fn start(args: &[&str]) -> Self {
        let mut child = froth()
            .arg("view")
            .args(["--port", "0"])
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        assert!(line.starts_with("froth view: "), "printed {line:?}");
        let port = line
            .trim()
            .rsplit(':')
            .next()
            .and_then(|p| p.trim_end_matches('/').parse().ok())
            .unwrap_or_else(|| panic!("no port in {line:?}"));
        Self { child, port }
    }

    /// Sends `request` as written and returns the status and body.
    fn raw(&self, request: &str) -> (u16, Vec<u8>) {
        let mut s = TcpStream::connect(("127.0.0.1", self.port)).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
        s.write_all(request.as_bytes()).unwrap();
        let mut bytes = Vec::new();
        s.read_to_end(&mut bytes).unwrap();
        let head_end = bytes
            .windows(4)
            .position(|w| w == b"\r\n\r\n")
            .expect("a whole response");
        let head = String::from_utf8_lossy(&bytes[..head_end]).to_string();
        let status = head.split(' ').nth(1).unwrap().parse().unwrap();
        let body = &bytes[head_end + 4..];
        // The server sends a long body to an HTTP/1.1 client in chunks (tiny_http: over 32 KiB).
        let chunked = head
            .to_ascii_lowercase()
            .contains("transfer-encoding: chunked");
        (
            status,
            if chunked {
                dechunk(body)
            } else {
                body.to_vec()
            },
        )
    }

    fn get(&self, target: &str) -> (u16, Vec<u8>) {
        self.raw(&format!(
            "GET {target} HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nConnection: close\r\n\r\n",
            self.port
        ))
    }

    fn json(&self, target: &str) -> Value {
        let (status, body) = self.get(target);
        assert_eq!(status, 200, "GET {target}");
        serde_json::from_slice(&body).unwrap()
    }

    fn post(&self, target: &str, content_type: &str, body: &str) -> (u16, Value) {
        let (status, reply) = self.raw(&format!(
            "POST {target} HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nContent-Type: {content_type}\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
            self.port,
            body.len()
        ));
        (
            status,
            serde_json::from_slice(&reply).unwrap_or(Value::Null),
        )
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A small finished run (well under a second).
/// The string field `key` of every object in the JSON array `list`.
fn strings<'a>(list: &'a Value, key: &str) -> Vec<&'a str> {
    list.as_array()
        .unwrap()
        .iter()
        .map(|v| v[key].as_str().unwrap())
        .collect()
}

fn make_run(out: &Path, seed: u64) {
    let status = froth()
        .args(["run", "--seed", &seed.to_string(), "--out"])
        .arg(out)
        .args([
            "--set",
            "foam.bubbles_x=8",
            "--set",
            "foam.bubbles_y=8",
            "--set",
            "cavity.area_ratio=4",
            "--set",
            "protocol.cycles=2",
            "--set",
            "protocol.hot_mcs=10",
            "--set",
            "protocol.cold_mcs=10",
        ])
        .stderr(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
}

/// The column `key` of a run's line in the list.
fn column<'a>(run: &'a Value, key: &str) -> &'a Value {
    run["columns"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["key"] == key)
        .unwrap_or_else(|| panic!("no column {key} in {run}"))
}

fn finished_run() -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    make_run(&run, 4);
    (tmp, run)
}

#[test]
fn the_runs_and_their_files_are_served_as_they_are_on_disk() {
    let (_tmp, run) = finished_run();
    let server = Server::start(&[run.to_str().unwrap()]);
    let runs = server.json("/api/runs");
    let summary: Value =
        serde_json::from_slice(&std::fs::read(run.join("summary.json")).unwrap()).unwrap();
    assert_eq!(runs.as_array().unwrap().len(), 1);
    assert_eq!(runs[0]["complete"], Value::Bool(true));
    assert_eq!(runs[0]["kind"], "study");
    assert_eq!(
        column(&runs[0], "eccentricity_final")["value"],
        summary["eccentricity_final"]
    );
    assert_eq!(column(&runs[0], "max_angle_deg")["value"], 9.0);
    let keys: Vec<&str> = runs[0]["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["label"].as_str().unwrap())
        .collect();
    assert_eq!(
        keys,
        ["T", "θ", "τ (cyc)", "R²", "e final"],
        "the study's columns"
    );

    let snapshots = server.json("/api/run/0/snapshots");
    let mut on_disk: Vec<String> = std::fs::read_dir(run.join("snapshots"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".npy"))
        .collect();
    on_disk.sort_by_key(|n| n[8..n.len() - 4].parse::<u64>().unwrap());
    let listed = strings(&snapshots, "name");
    assert_eq!(listed, on_disk);
    for name in &on_disk {
        let (status, bytes) = server.get(&format!("/api/run/0/snapshot/{name}"));
        assert_eq!(status, 200);
        assert_eq!(
            bytes,
            std::fs::read(run.join("snapshots").join(name)).unwrap()
        );
    }
    for (route, file) in [
        ("config", "config.toml"),
        ("summary", "summary.json"),
        ("timeseries", "timeseries.csv"),
    ] {
        let (status, bytes) = server.get(&format!("/api/run/0/{route}"));
        assert_eq!(status, 200, "{route}");
        assert_eq!(bytes, std::fs::read(run.join(file)).unwrap(), "{route}");
    }
    let (status, page) = server.get("/");
    assert_eq!(status, 200);
    assert!(String::from_utf8_lossy(&page).contains("<title>froth view</title>"));
    for asset in [
        "/app.js",
        "/npy.js",
        "/foam.js",
        "/flow.js",
        "/plot.js",
        "/style.css",
    ] {
        assert_eq!(server.get(asset).0, 200, "{asset}");
    }
    assert_eq!(server.get("/api/run/1/config").0, 404);
    assert_eq!(server.get("/api/run/0/snapshot/lattice_1.npy").0, 404);
    assert_eq!(server.get("/api/run/0/tracks").0, 404);
    // A run without flow fields has no `flow`; one with them serves its flow.csv as it is.
    assert_eq!(server.get("/api/run/0/flow").0, 404);
    let fields = "i,j,x,y,vx,vx_se,vy,vy_se\n0,0,4.0,4.0,0.04,0.003,-0.001,0.002\n";
    std::fs::write(run.join("flow.csv"), fields).unwrap();
    assert_eq!(
        server.get("/api/run/0/flow"),
        (200, fields.as_bytes().to_vec())
    );
}

#[test]
fn a_sweep_directory_is_searched_for_its_runs() {
    let tmp = tempfile::tempdir().unwrap();
    make_run(&tmp.path().join("sweep/T0.5/rep0"), 1);
    make_run(&tmp.path().join("sweep/T0.5/rep1"), 2);
    let server = Server::start(&[tmp.path().join("sweep").to_str().unwrap()]);
    let runs = server.json("/api/runs");
    let names = strings(&runs, "name");
    assert_eq!(names.len(), 2, "{names:?}");
    assert!(names[0].ends_with("T0.5/rep0") && names[1].ends_with("T0.5/rep1"));
}

#[test]
fn traversal_attempts_get_404_whatever_their_encoding() {
    let (_tmp, run) = finished_run();
    let server = Server::start(&[run.to_str().unwrap()]);
    let config = std::fs::read_to_string(run.join("config.toml")).unwrap();
    for target in [
        "/../config.toml",
        "/../../../../etc/passwd",
        "/%2e%2e/%2e%2e/etc/passwd",
        "/%2E%2E/config.toml",
        "/api/run/0/snapshot/../../config.toml",
        "/api/run/0/snapshot/..%2F..%2Fconfig.toml",
        "/api/run/0/snapshot/%2e%2e%2fsummary.json",
        "/api/run/0/snapshot/%252e%252e%252fsummary.json",
        "/api/run/0/snapshot/..%252F..%252Fconfig.toml",
        "/api/run/0/snapshot/..\\..\\config.toml",
        "/api/run/0/snapshot/%5c..%5cconfig.toml",
        "/api/run/0/snapshot//etc/passwd",
        "/api/run/0/snapshot/%2Fetc%2Fpasswd",
        "/api/run/0/snapshot/lattice_0.npy%00.txt",
        "/api/run/0/snapshot/.%2e/config.toml",
        "/api/run/0/..%2Fconfig",
        "/api/run/%2e%2e/config",
        "/api/run/-1/config",
        "/api/run/+0/config",
        "//etc/passwd",
        "/etc/passwd",
        &format!("/{}", run.join("config.toml").display()),
        "http://127.0.0.1/../config.toml",
        "C:\\Windows\\win.ini",
        "*",
    ] {
        let (status, body) = server.get(target);
        assert_eq!(status, 404, "{target} answered {status}");
        assert!(
            !String::from_utf8_lossy(&body).contains("[protocol]") || config.is_empty(),
            "{target} leaked the config"
        );
    }
    // A request naming another host (a page elsewhere rebinding its name to this machine).
    let (status, _) = server.raw(&format!(
        "GET /api/runs HTTP/1.1\r\nHost: evil.example:{}\r\nConnection: close\r\n\r\n",
        server.port
    ));
    assert_eq!(status, 403);
}

#[test]
fn writes_are_refused() {
    let (_tmp, run) = finished_run();
    let server = Server::start(&[run.to_str().unwrap()]);
    for (method, target) in [
        ("POST", "/api/runs"),
        ("POST", "/api/run/0/config"),
        ("PUT", "/api/run/0/config"),
        ("DELETE", "/api/run/0/snapshot/lattice_0.npy"),
        ("POST", "/api/live/temperature"),
        ("PATCH", "/"),
    ] {
        let (status, _) = server.raw(&format!(
            "{method} {target} HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nContent-Type: application/json\r\nContent-Length: 2\r\nConnection: close\r\n\r\n{{}}",
            server.port
        ));
        assert_eq!(status, 405, "{method} {target}");
    }
    let before = std::fs::read(run.join("config.toml")).unwrap();
    assert_eq!(std::fs::read(run.join("config.toml")).unwrap(), before);
}

#[test]
fn bad_command_lines_get_one_line_and_exit_code_2() {
    let tmp = tempfile::tempdir().unwrap();
    let empty = tmp.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let file = tmp.path().join("file.txt");
    std::fs::write(&file, "x").unwrap();
    let cases: Vec<Vec<String>> = vec![
        vec![tmp.path().join("missing").display().to_string()],
        vec![empty.display().to_string()],
        vec![file.display().to_string()],
        vec![],
        vec![
            "--live".into(),
            "--set".into(),
            "protocol.temperature=-3".into(),
        ],
        vec!["--live".into(), "--every".into(), "0".into()],
        vec!["--live".into(), "--max-mcs-per-second=-5".into()],
        vec![
            "--live".into(),
            tmp.path().join("nope.toml").display().to_string(),
        ],
    ];
    for args in cases {
        let out = froth()
            .arg("view")
            .args(["--port", "0"])
            .args(&args)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.starts_with("error: "), "{args:?}: {stderr}");
    }
}

/// `froth view --live` on a small foam with a long protocol, saving into `save`, with the
/// command-line `options` besides.
fn live_server(save: &Path, options: &[&str]) -> Server {
    let mut args = vec!["--live", "--save-dir", save.to_str().unwrap()];
    args.extend_from_slice(options);
    args.extend_from_slice(&[
        "--set",
        "foam.bubbles_x=10",
        "--set",
        "foam.bubbles_y=10",
        "--set",
        "protocol.cycles=100000",
    ]);
    Server::start(&args)
}

/// The options of the live runs the controls are tried on: a frame every MCS, a row every 20.
const STEERED: [&str; 6] = ["--seed", "3", "--every", "1", "--measure-every", "20"];

/// Polls `/api/live/state` until `done` holds (or 10 s pass).
fn wait_for(server: &Server, what: &str, done: impl Fn(&Value) -> bool) -> Value {
    let start = Instant::now();
    loop {
        let state = server.json("/api/live/state");
        if done(&state) {
            return state;
        }
        assert!(start.elapsed() < Duration::from_secs(10), "{what}: {state}");
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn stalled_and_vanished_clients_do_not_hold_the_simulation_back() {
    let tmp = tempfile::tempdir().unwrap();
    let server = live_server(tmp.path(), &STEERED);
    let port = server.port;
    let mcs = |s: &Value| s["mcs"].as_u64().unwrap();
    let first = wait_for(&server, "the run starts", |s| mcs(s) > 0);
    // A client that asks for thousands of frames and reads none: its connection's writes
    // block once the socket buffers are full (tens of MB of frames).
    let mut hog = TcpStream::connect(("127.0.0.1", port)).unwrap();
    let ask = format!("GET /api/live/frame HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n\r\n");
    for _ in 0..2000 {
        hog.write_all(ask.as_bytes()).unwrap();
    }
    // One that sends half a request and stalls; one that asks and vanishes.
    let mut half = TcpStream::connect(("127.0.0.1", port)).unwrap();
    half.write_all(b"GET /api/live/fra").unwrap();
    {
        let mut gone = TcpStream::connect(("127.0.0.1", port)).unwrap();
        gone.write_all(ask.as_bytes()).unwrap();
    }
    std::thread::sleep(Duration::from_millis(300));
    let a = mcs(&server.json("/api/live/state"));
    // The run goes on while they hang: 200 MCS more (a fraction of a second here; a loaded
    // machine only takes longer, within wait_for's hang guard), where a simulation blocked
    // behind them would never get.
    let b = wait_for(
        &server,
        &format!("the run to go on past MCS {a} + 200 behind slow clients ({first})"),
        |s| mcs(s) > a + 200,
    );
    // Frames still reach a client that reads them, and are the lattice as npy.
    let (status, npy) = server.get(&format!(
        "/api/live/frame?after={}",
        b["generation"].as_u64().unwrap()
    ));
    assert_eq!(status, 200);
    let labels = froth::io::npy::decode_labels(&npy).unwrap();
    assert_eq!(labels.width as u64, b["width"].as_u64().unwrap());
    assert_eq!(labels.height as u64, b["height"].as_u64().unwrap());
    assert!(labels.ids.contains(&0), "the cavity is in the frame");
    drop((hog, half));
}

#[test]
fn live_controls_steer_the_run_and_bad_ones_get_400() {
    let tmp = tempfile::tempdir().unwrap();
    let server = live_server(tmp.path(), &STEERED);
    wait_for(&server, "the run starts", |s| s["mcs"].as_u64() > Some(0));
    let json = "application/json";
    for (target, body, want) in [
        ("/api/live/temperature", r#"{"temperature": -1}"#, "≥ 0"),
        ("/api/live/temperature", r#"{"temperature": "hot"}"#, "≥ 0"),
        ("/api/live/temperature", r#"{"t": 1}"#, "temperature"),
        ("/api/live/temperature", "nonsense", "JSON object"),
        ("/api/live/temperature", "[1]", "JSON object"),
        ("/api/live/angle", r#"{"angle_deg": 50}"#, "-45 and 45"),
        ("/api/live/angle", r#"{"angle_deg": 1e999}"#, "JSON object"),
    ] {
        let (status, reply) = server.post(target, json, body);
        assert_eq!(status, 400, "{target} {body}: {reply}");
        let message = reply["error"].as_str().unwrap();
        assert!(message.contains(want), "{body}: {message}");
    }
    assert_eq!(
        server
            .post(
                "/api/live/temperature",
                "text/plain",
                r#"{"temperature": 1}"#
            )
            .0,
        415
    );
    assert_eq!(server.post("/api/live/reboot", json, "{}").0, 405);

    let (status, _) = server.post("/api/live/temperature", json, r#"{"temperature": 1.25}"#);
    assert_eq!(status, 200);
    let state = wait_for(&server, "the temperature is taken", |s| {
        s["temperature"] == 1.25 && s["mode"] == "manual"
    });
    let start = state["mcs"].as_u64().unwrap();
    wait_for(&server, "MCS advance at the new temperature", |s| {
        s["mcs"].as_u64().unwrap() > start + 100
    });
    let rows = server.json("/api/live/rows?from=0");
    let temperatures: Vec<f64> = rows["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["temperature"].as_f64().unwrap())
        .collect();
    // The protocol's rows, then (and only then) rows at the temperature set.
    let first = temperatures.iter().position(|&t| t == 1.25);
    assert!(first.is_some_and(|i| i > 0), "{temperatures:?}");
    let (before, after) = temperatures.split_at(first.unwrap());
    assert!(before.iter().all(|&t| t == 0.5), "{temperatures:?}");
    assert!(after.iter().all(|&t| t == 1.25), "{temperatures:?}");

    assert_eq!(server.post("/api/live/pause", json, "").0, 200);
    let paused = wait_for(&server, "paused", |s| s["paused"] == true);
    std::thread::sleep(Duration::from_millis(300));
    let still = server.json("/api/live/state");
    assert_eq!(still["mcs"], paused["mcs"], "a paused run stays put");
    assert_eq!(server.post("/api/live/step", json, "{}").0, 200);
    let stepped = wait_for(&server, "one step", |s| s["mcs"] != paused["mcs"]);
    assert_eq!(
        stepped["mcs"].as_u64().unwrap() % 20,
        0,
        "a step ends at a row"
    );

    assert_eq!(
        server
            .post("/api/live/angle", json, r#"{"angle_deg": 5}"#)
            .0,
        200
    );
    wait_for(&server, "the slide", |s| {
        (s["angle_deg"].as_f64().unwrap() - 5.0).abs() < 0.2
    });

    let (status, saved) = server.post("/api/live/save", json, "{}");
    assert_eq!(status, 200, "{saved}");
    let dir = PathBuf::from(saved["dir"].as_str().unwrap());
    assert!(dir.starts_with(tmp.path()), "{}", dir.display());
    assert!(froth::experiment::output::is_complete(&dir));
    let rows = froth::experiment::output::read_rows(&dir).unwrap();
    assert!(rows.iter().any(|r| r.temperature == 1.25));
    assert!(dir.join("snapshots/lattice_0.npy").is_file());
    // A saved state is a run the viewer (and the rest of the CLI) reads like any other.
    let viewer = Server::start(&[dir.to_str().unwrap()]);
    assert_eq!(viewer.json("/api/runs")[0]["complete"], Value::Bool(true));
}

/// The limit by the engine's own clock: over the seconds it spent running (`running_seconds`,
/// which a slow or loaded machine only lengthens), no more MCS than the rate allows. With a
/// frame every MCS each MCS waits for its turn, so the only slack is rounding. Unlimited, this
/// foam runs at thousands of MCS/s: a limit that did not hold would be far over.
#[test]
fn a_speed_limit_holds_the_live_run_to_its_rate() {
    const RATE: f64 = 100.0;
    let tmp = tempfile::tempdir().unwrap();
    let server = live_server(
        tmp.path(),
        &["--every", "1", "--max-mcs-per-second", &RATE.to_string()],
    );
    let mcs = |s: &Value| s["mcs"].as_u64().unwrap();
    let running = |s: &Value| s["running_seconds"].as_f64().unwrap();
    let first = wait_for(&server, "the run starts", |s| mcs(s) > 0);
    let last = wait_for(&server, "200 MCS more", |s| mcs(s) >= mcs(&first) + 200);
    let ran = (mcs(&last) - mcs(&first)) as f64;
    let seconds = running(&last) - running(&first);
    assert!(
        ran <= RATE * seconds + 1.0,
        "{ran} MCS in {seconds:.3} s of running, over {RATE} MCS/s ({first} then {last})"
    );
}

#[test]
fn a_seed_beyond_i64_still_lists_the_run_parameters() {
    // Sweeps derive seeds over the whole u64 range; TOML integers stop at i64::MAX.
    let tmp = tempfile::tempdir().unwrap();
    let seed = u64::MAX - 12;
    make_run(&tmp.path().join("big"), seed);
    let server = Server::start(&[tmp.path().join("big").to_str().unwrap()]);
    let runs = server.json("/api/runs");
    assert_eq!(runs[0]["seed"].as_u64(), Some(seed), "{runs}");
    assert_eq!(
        column(&runs[0], "temperature")["value"].as_f64(),
        Some(0.5),
        "{runs}"
    );
}

#[test]
fn a_3d_run_is_served_with_its_lattices_as_written_and_its_3d_figure() {
    let tmp = tempfile::tempdir().unwrap();
    let config = tmp.path().join("c.toml");
    std::fs::write(
        &config,
        "[model]\nboundary_y = \"periodic\"\nlambda_bubble = 0.0\nneighbor_order = 3\n\
         [foam]\ninit = \"voronoi\"\nwidth = 20\nheight = 16\ndepth = 12\nbubbles = 30\nrelax_mcs = 0\n\
         [cavity]\narea_ratio = 0.0\n\
         [protocol]\nkind = \"coarsening\"\ntemperature = 0.0\nmcs = 10\nmeasurements = 2\nspacing = \"even\"\n",
    )
    .unwrap();
    let run = tmp.path().join("run3");
    let status = froth()
        .args(["run", "--out"])
        .arg(&run)
        .arg(&config)
        .stderr(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    let server = Server::start(&[run.to_str().unwrap()]);
    let snapshots = server.json("/api/run/0/snapshots");
    assert_eq!(
        strings(&snapshots, "name"),
        ["lattice_0.npy", "lattice_5.npy", "lattice_10.npy"]
    );
    for name in strings(&snapshots, "name") {
        let (status, bytes) = server.get(&format!("/api/run/0/snapshot/{name}"));
        assert_eq!(status, 200);
        assert_eq!(
            bytes,
            std::fs::read(run.join("snapshots").join(name)).unwrap()
        );
        // A (D, H, W) array, as the page's npy.js reads it.
        assert!(String::from_utf8_lossy(&bytes[..128]).contains("'shape': (12, 16, 20, )"));
    }
    let figures = server.json("/api/run/0/figures");
    let names: Vec<&str> = figures["figures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["coarsening3d"]);
    assert_eq!(figures["colourings"][0]["key"], "bubble");
    // The run list has it as a 3D foam, its columns from its timeseries.
    let runs = server.json("/api/runs");
    assert_eq!(runs[0]["kind"], "3d");
    let columns = runs[0]["columns"].as_array().unwrap();
    let keys: Vec<&str> = columns.iter().map(|c| c["key"].as_str().unwrap()).collect();
    assert_eq!(keys, ["bubbles", "volume_mean", "faces_mean", "faces_m2"]);
    assert!(
        columns.iter().all(|c| c["value"].is_number()),
        "{columns:?}"
    );
    // The page has the slice controls, its scripts read 3-D arrays and slice them.
    let page = String::from_utf8(server.get("/").1).unwrap();
    assert!(page.contains("id=\"depth\"") && page.contains("id=\"plane\""));
    assert!(String::from_utf8(server.get("/npy.js").1)
        .unwrap()
        .contains("shape.length === 3"));
    assert!(String::from_utf8(server.get("/foam.js").1)
        .unwrap()
        .contains("export function sliceOf"));
}
