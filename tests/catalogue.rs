//! The one catalogue of figures (`froth::catalogue`): which figures, columns and colourings a
//! study run, a coarsening run, a sheared stage run and a sweep get, and that `froth plot`
//! writes and `froth view` serves the same list for each.

mod common;

use std::collections::BTreeSet;
use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::process::{froth, spawn_view};
use froth::catalogue::{self, Content};
use serde_json::Value;

fn ok(cmd: &mut Command) {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{cmd:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

const SMALL: [&str; 8] = [
    "--set",
    "foam.bubbles_x=8",
    "--set",
    "foam.bubbles_y=8",
    "--set",
    "cavity.area_ratio=4",
    "--set",
    "protocol.cycles=2",
];

/// The four kinds of run directory, made once per test.
struct Runs {
    _tmp: tempfile::TempDir,
    study: PathBuf,
    coarsening: PathBuf,
    steady: PathBuf,
    sweep: PathBuf,
}

fn examples(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name)
}

fn make_runs() -> Runs {
    let tmp = tempfile::tempdir().unwrap();
    let dir = |n: &str| tmp.path().join(n);
    ok(froth()
        .arg("run")
        .arg("--out")
        .arg(dir("study"))
        .args(SMALL));
    ok(froth()
        .arg("run")
        .arg(examples("coarsening.toml"))
        .args(["--seed", "442511062514212596", "--out"])
        .arg(dir("coarsening"))
        .args(["--set", "foam.bubbles_x=16", "--set", "foam.bubbles_y=16"])
        .args([
            "--set",
            "protocol.mcs=300",
            "--set",
            "protocol.measurements=12",
        ]));
    ok(froth()
        .arg("run")
        .arg(examples("steady_shear.toml"))
        .arg("--out")
        .arg(dir("steady")));
    let spec = dir("sweep.toml");
    std::fs::write(
        &spec,
        "replicates = 2\nseed = 3\n[set]\n\"foam.bubbles_x\" = 8\n\"foam.bubbles_y\" = 8\n\"cavity.area_ratio\" = 4\n\"protocol.cycles\" = 2\n[grid]\n\"protocol.max_angle_deg\" = [9.0, 27.0]\n",
    )
    .unwrap();
    ok(froth()
        .arg("sweep")
        .arg(&spec)
        .arg("--out")
        .arg(dir("sweep"))
        .args(["--jobs", "2"]));
    Runs {
        study: dir("study"),
        coarsening: dir("coarsening"),
        steady: dir("steady"),
        sweep: dir("sweep"),
        _tmp: tmp,
    }
}

fn names(dir: &Path) -> Vec<&'static str> {
    catalogue::of_dir(dir).unwrap().names()
}

/// The figure stems `froth plot DIR` wrote.
fn plotted(dir: &Path) -> BTreeSet<String> {
    let out = dir.with_extension("plots");
    ok(froth().arg("plot").arg(dir).arg("--out").arg(&out));
    std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect()
}

fn get(port: u16, target: &str) -> Value {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    write!(
        s,
        "GET {target} HTTP/1.0\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut bytes = Vec::new();
    s.read_to_end(&mut bytes).unwrap();
    let body = bytes.windows(4).position(|w| w == b"\r\n\r\n").unwrap() + 4;
    let head = String::from_utf8_lossy(&bytes[..body]);
    assert!(head.contains(" 200 "), "GET {target}: {head}");
    serde_json::from_slice(&bytes[body..]).unwrap()
}

fn labels(run: &Value) -> Vec<&str> {
    run["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["label"].as_str().unwrap())
        .collect()
}

#[test]
fn each_kind_gets_its_figures_in_plot_and_view_alike() {
    let runs = make_runs();
    let expected: [(&Path, &[&str]); 4] = [
        (
            &runs.study,
            &["timeseries", "rheology", "diffusion", "foam", "sides"],
        ),
        (
            &runs.coarsening,
            &["timeseries", "diffusion", "foam", "sides"],
        ),
        (
            &runs.steady,
            &["timeseries", "rheology", "diffusion", "foam", "sides"],
        ),
        (&runs.sweep, &["groups"]),
    ];
    for (dir, want) in expected {
        assert_eq!(names(dir), want, "{}", dir.display());
        let want: BTreeSet<String> = want.iter().map(|s| s.to_string()).collect();
        assert_eq!(plotted(dir), want, "froth plot {}", dir.display());
    }

    let (mut child, port) = spawn_view(
        froth()
            .arg("view")
            .args(["--port", "0"])
            .arg(&runs.study)
            .arg(&runs.coarsening)
            .arg(&runs.steady)
            .arg(&runs.sweep),
    );
    let list = get(port, "/api/runs");
    let list = list.as_array().unwrap();
    assert_eq!(list.len(), 3 + 4, "three runs and the sweep's four");
    for (i, run) in list.iter().enumerate() {
        let root = PathBuf::from(run["name"].as_str().unwrap());
        let served: Vec<String> = get(port, &format!("/api/run/{i}/figures"))["figures"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f["name"].as_str().unwrap().to_string())
            .collect();
        assert_eq!(
            served,
            names(&root),
            "the viewer's figures for {}",
            root.display()
        );
        let want_labels: &[&str] = match run["kind"].as_str().unwrap() {
            "study" if run["group"].is_string() => {
                &["max_angle_deg", "T", "θ", "τ (cyc)", "R²", "e final"]
            }
            "study" => &["T", "θ", "τ (cyc)", "R²", "e final"],
            "coarsening" => &["N", "Ā exponent", "μ₂"],
            "rheology" => &["γ reached", "G", "yield γ", "plateau σ"],
            other => panic!("unexpected kind {other}"),
        };
        assert_eq!(labels(run), want_labels, "{}", root.display());
    }
    let sweeps = get(port, "/api/sweeps");
    assert_eq!(sweeps.as_array().unwrap().len(), 1);
    assert_eq!(
        sweeps[0]["keys"],
        serde_json::json!(["protocol.max_angle_deg"])
    );
    assert_eq!(sweeps[0]["runs"].as_array().unwrap().len(), 4);
    assert_eq!(sweeps[0]["figures"]["figures"][0]["name"], "groups");
    let _ = child.kill();
    let _ = child.wait();
}

#[test]
fn axes_notes_and_columns_follow_the_data() {
    let runs = make_runs();
    let panel = |dir: &Path, figure: &str, title: &str| {
        let c = catalogue::of_dir(dir).unwrap();
        let e = c.figures.into_iter().find(|f| f.name == figure).unwrap();
        let Content::Chart(fig) = e.content else {
            panic!("{figure} is not a chart")
        };
        fig.panels
            .into_iter()
            .find(|p| p.title.starts_with(title))
            .unwrap_or_else(|| panic!("no panel {title} in {figure}"))
    };
    // Coarsening spans decades in time: N(t) on log–log axes; the study's rows, evenly
    // spaced, on linear ones.
    let n = panel(&runs.coarsening, "foam", "Bubbles N(t)");
    assert!(n.log_x && n.log_y, "{n:?}");
    let e = panel(&runs.study, "timeseries", "Cavity eccentricity");
    assert!(!e.log_x && !e.log_y);
    assert!(e.x_is_mcs);
    let pn = panel(&runs.coarsening, "foam", "Side distribution");
    assert!(!pn.log_x && !pn.log_y, "a distribution over n stays linear");

    let c = catalogue::of_dir(&runs.coarsening).unwrap();
    assert!(
        c.notes.iter().any(|n| n.contains("no cavity")),
        "{:?}",
        c.notes
    );
    assert!(
        !c.figures.iter().any(|f| match &f.content {
            Content::Chart(fig) => fig.panels.iter().any(|p| p.title.contains("Cavity")),
            Content::Pictures(_) => false,
        }),
        "no cavity panel in a run without a cavity"
    );
    let keys: Vec<&str> = c.colourings.iter().map(|c| c.key()).collect();
    assert_eq!(keys, ["bubble", "sides", "area"]);

    // Every panel of a complete run has data, or says why not.
    for dir in [&runs.study, &runs.coarsening, &runs.steady, &runs.sweep] {
        for f in catalogue::of_dir(dir).unwrap().figures {
            if let Content::Chart(fig) = f.content {
                for p in fig.panels {
                    assert!(
                        p.has_data() || p.empty.is_some(),
                        "{}: {} / {} is empty and says nothing",
                        dir.display(),
                        f.name,
                        p.title
                    );
                }
            }
        }
    }

    // The list's columns carry the summary's numbers.
    let brief = froth::catalogue::columns::Brief::read(&runs.steady);
    let cols = froth::catalogue::columns::columns(catalogue::RunKind::Rheology, &brief, &[]);
    let summary: Value =
        serde_json::from_slice(&std::fs::read(runs.steady.join("summary.json")).unwrap()).unwrap();
    assert_eq!(cols[1].value, summary["rheology"]["modulus"]);
    assert_eq!(cols[3].value, summary["rheology"]["plateau_stress"]);
    let brief = froth::catalogue::columns::Brief::read(&runs.coarsening);
    assert_eq!(brief.seed, Some(442511062514212596));
    let cols = froth::catalogue::columns::columns(catalogue::RunKind::Coarsening, &brief, &[]);
    assert_eq!(
        cols[0].text,
        format!(
            "{} → {}",
            summary_of(&runs.coarsening)["foam"]["bubbles_initial"],
            summary_of(&runs.coarsening)["foam"]["bubbles_final"]
        )
    );
}

fn summary_of(dir: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap()
}
