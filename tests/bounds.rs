//! One rule per input: the same bad value sent through a config file, `--set` and the live
//! server's controls (over loopback) is refused with the same words, those of the bound in
//! `froth::bounds` (python/tests/test_bounds.py sends it through the Python API).

mod common;

use std::io::{Read, Write};
use std::net::TcpStream;
use std::process::Child;
use std::time::Duration;

use common::process::{froth, spawn_view};
use froth::bounds::{self, Real};

/// The one message of `bound` refusing `v`.
fn refusal(bound: Real, v: f64) -> String {
    bound.check(v).unwrap_err().to_string()
}

/// The one line `froth run` prints refusing its config (exit code 2, nothing written).
fn run_refuses(args: &[&str], config: Option<&str>) -> String {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("never");
    let mut cmd = froth();
    cmd.arg("run");
    if let Some(text) = config {
        let file = tmp.path().join("bad.toml");
        std::fs::write(&file, text).unwrap();
        cmd.arg(&file);
    }
    let o = cmd.args(args).arg("--out").arg(&out).output().unwrap();
    let err = String::from_utf8(o.stderr).unwrap();
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(!out.exists(), "nothing written for a refused config");
    err.trim().to_string()
}

/// A `froth view --live` server on a small foam, killed when dropped.
struct Live {
    child: Child,
    port: u16,
    _save: tempfile::TempDir,
}

impl Live {
    fn start() -> Self {
        let save = tempfile::tempdir().unwrap();
        let (child, port) = spawn_view(
            froth()
                .args(["view", "--live", "--port", "0", "--save-dir"])
                .arg(save.path())
                .args(["--set", "foam.bubbles_x=8", "--set", "foam.bubbles_y=8"])
                .args(["--set", "cavity.area_ratio=4"]),
        );
        Self {
            child,
            port,
            _save: save,
        }
    }

    /// POSTs the JSON `body` to the control `action`; the status and the reply's `error`.
    fn control(&self, action: &str, body: &str) -> (u16, String) {
        let mut s = TcpStream::connect(("127.0.0.1", self.port)).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
        write!(
            s,
            "POST /api/live/{action} HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
            self.port,
            body.len()
        )
        .unwrap();
        let mut reply = String::new();
        s.read_to_string(&mut reply).unwrap();
        let status = reply.split(' ').nth(1).unwrap().parse().unwrap();
        let json = reply.split_once("\r\n\r\n").map_or("", |(_, b)| b);
        let v: serde_json::Value = serde_json::from_str(json).unwrap_or_default();
        (status, v["error"].as_str().unwrap_or_default().to_string())
    }
}

impl Live {
    /// The reply's `error` to a control that must be refused (400).
    fn refuses(&self, action: &str, body: &str) -> String {
        let (status, error) = self.control(action, body);
        assert_eq!(status, 400, "{action} {body}: {error}");
        error
    }
}

/// Every path's message ends with the bound's words.
fn all_end_with(messages: &[&String], want: &str) {
    for m in messages {
        assert!(m.ends_with(want), "`{m}` does not end `{want}`");
    }
}

impl Drop for Live {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

#[test]
fn a_bad_temperature_gets_one_message_from_a_config_set_a_stage_and_live_mode() {
    let want = refusal(bounds::TEMPERATURE, -1.0);
    assert_eq!(want, "must be a finite number ≥ 0, got -1");

    let file = run_refuses(&[], Some("[protocol]\ntemperature = -1.0\n"));
    assert!(
        file.contains("bad.toml: key `protocol.temperature`: "),
        "{file}"
    );
    let set = run_refuses(&["--set", "protocol.temperature=-1"], None);
    assert!(set.contains("key `protocol.temperature`: "), "{set}");
    let relax = run_refuses(&["--set", "foam.relax_temperature=-1"], None);
    assert!(relax.contains("key `foam.relax_temperature`: "), "{relax}");
    let stage = run_refuses(
        &[],
        Some("[protocol]\nkind = \"stages\"\nstages = [{ do = \"hold\", mcs = 10, temperature = -1.0 }]\n"),
    );
    assert!(
        stage.contains("key `protocol.stages[1].temperature`: (hold stage) "),
        "{stage}"
    );

    let live = Live::start();
    let control = live.refuses("temperature", r#"{"temperature": -1}"#);
    assert_eq!(control, format!("temperature: {want}"));
    let typed = live.refuses("temperature", r#"{"temperature": "hot"}"#);
    assert!(typed.ends_with(&bounds::TEMPERATURE.allowed()), "{typed}");
    all_end_with(&[&file, &set, &relax, &stage, &control], &want);
    assert_eq!(live.control("temperature", r#"{"temperature": 0}"#).0, 200);
}

#[test]
fn a_bad_shear_angle_gets_one_message_from_a_stage_set_and_live_mode() {
    let want = refusal(bounds::SHEAR_ANGLE, 50.0);
    assert_eq!(
        want,
        "must be an angle strictly between -45 and 45 degrees, got 50"
    );
    let stages = "[{ do = \"slide\", to_deg = 50.0 }]";
    let file = run_refuses(
        &[],
        Some(&format!(
            "[protocol]\nkind = \"stages\"\nstages = {stages}\n"
        )),
    );
    assert!(
        file.contains("key `protocol.stages[1].to_deg`: (slide stage) "),
        "{file}"
    );
    let set = run_refuses(
        &[
            "--set",
            "protocol.kind=stages",
            "--set",
            &format!("protocol.stages={stages}"),
        ],
        None,
    );
    assert!(set.contains("protocol.stages[1].to_deg"), "{set}");
    let edge = run_refuses(
        &[],
        Some("[protocol]\nkind = \"stages\"\nstages = [{ do = \"slide\", to_deg = -45.0 }]\n"),
    );
    assert!(
        edge.ends_with(&refusal(bounds::SHEAR_ANGLE, -45.0)),
        "{edge}"
    );

    let live = Live::start();
    let control = live.refuses("angle", r#"{"angle_deg": 50}"#);
    assert_eq!(control, format!("angle_deg: {want}"));
    all_end_with(&[&file, &set, &control], &want);
    assert_eq!(live.control("angle", r#"{"angle_deg": 44.5}"#).0, 200);
}

#[test]
fn the_cycles_amplitude_is_bounded_where_a_hand_angle_is() {
    // [0, 45): every angle a cycle passes through, ±θ, is one a slide by hand may go to.
    let want = refusal(bounds::SHEAR_AMPLITUDE, 45.0);
    assert_eq!(want, "must be an angle in [0, 45) degrees, got 45");
    let set = run_refuses(&["--set", "protocol.max_angle_deg=45"], None);
    assert!(set.ends_with(&want), "{set}");
    assert!(bounds::SHEAR_ANGLE.contains(44.999) && !bounds::SHEAR_ANGLE.contains(45.0));
}

#[test]
fn counts_and_the_command_line_take_the_same_bounds() {
    let area = run_refuses(&["--set", "foam.bubble_area=2"], None);
    assert!(
        area.ends_with(&bounds::BUBBLE_AREA.check(2).unwrap_err().to_string()),
        "{area}"
    );
    let o = froth().args(["--grace=-1", "config"]).output().unwrap();
    let err = String::from_utf8(o.stderr).unwrap();
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.trim().ends_with(&refusal(bounds::SECONDS, -1.0)),
        "{err}"
    );
}
