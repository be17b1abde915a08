//! `froth paper --quick` makes every figure (SVG, PNG, CSV; the cycle's GIF) and the report.

use std::process::Command;

#[test]
fn paper_quick_writes_every_figure_and_the_report() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("paper");
    let o = Command::new(env!("CARGO_BIN_EXE_froth"))
        .args(["paper", "--quick", "--jobs", "2", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stems = [
        "fig1_shear_cycle",
        "fig2_relaxation_vs_angle",
        "fig3_tau_vs_angle",
        "fig4_relaxation_vs_size",
        "fig5_tau_vs_size",
        "fig6_com_tracks",
        "fig7_msd_vs_size",
        "fig8_msd_vs_angle",
        "fig9_controls",
        "fig10_t1",
        "fig11_calibration",
    ];
    for stem in stems {
        for ext in ["svg", "png", "csv"] {
            let p = out.join("figures").join(format!("{stem}.{ext}"));
            let len = std::fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
            assert!(len > 100, "{} missing or empty", p.display());
        }
    }
    let gif = std::fs::read(out.join("figures/fig1_shear_cycle.gif")).unwrap();
    assert_eq!(&gif[..6], b"GIF89a");
    let png = std::fs::read(out.join("figures/fig3_tau_vs_angle.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let report = std::fs::read_to_string(out.join("reproduction.md")).unwrap();
    assert!(
        report.contains("docs/open_question.md"),
        "the report points to the open question's answer"
    );
    for needle in [
        "## Claims",
        "| 8 |",
        "fig11_calibration.png",
        "froth paper --quick",
        "| 5a held |",
        "one step away",
        "## Shear and temperature against either alone",
        "## Where a claim does not reproduce",
    ] {
        assert!(report.contains(needle), "report lacks {needle}");
    }
    assert!(out.join("runs/sweep.csv").is_file() && out.join("runs/groups.csv").is_file());
    // Every link of the report resolves in its output directory (regime.md included).
    for link in report.split("](").skip(1) {
        let target = &link[..link.find(')').unwrap()];
        assert!(
            out.join(target).is_file(),
            "the report links {target}, absent"
        );
    }
    assert!(std::fs::read_to_string(out.join("regime.md"))
        .unwrap()
        .contains("## The criterion"));
    // The console accounts for every run of each set: run now, reused or could not start,
    // as many as the report says could not start.
    let console = String::from_utf8_lossy(&o.stderr);
    let count = |line: &str, after: &str| -> usize {
        line.split(after).nth(1).map_or(0, |rest| {
            rest.trim_start()
                .split(|c: char| !c.is_ascii_digit())
                .next()
                .unwrap()
                .parse()
                .unwrap()
        })
    };
    let mut not_started = 0;
    for set in ["runs at the defaults:", "runs at the neighbours:"] {
        let line = console
            .lines()
            .find(|l| l.starts_with(set))
            .unwrap_or_else(|| panic!("no `{set}` line: {console}"));
        let total = count(line, set);
        let (now, reused) = (count(line, "("), count(line, "run now, "));
        let failed = line
            .split(", ")
            .find_map(|part| part.split_once(" could not start: missing data in the report"))
            .map_or(0, |(n, _)| n.parse().unwrap());
        assert_eq!(now + reused + failed, total, "{line}");
        not_started += failed;
    }
    let reported: usize = report
        .split(" could not start")
        .filter_map(|before| {
            before
                .rsplit(|c: char| !c.is_ascii_digit())
                .next()?
                .parse::<usize>()
                .ok()
        })
        .sum();
    assert_eq!(
        not_started, reported,
        "console and report agree on the runs that could not start"
    );
    if not_started > 0 {
        assert!(
            console
                .lines()
                .any(|l| l.trim_start().starts_with("could not start: ")),
            "{console}"
        );
    }

    // A second call reuses every complete run and makes one figure only.
    let again = Command::new(env!("CARGO_BIN_EXE_froth"))
        .args(["paper", "--quick", "--figure", "3", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(again.status.success());
    assert!(
        !String::from_utf8_lossy(&again.stderr).contains("done in"),
        "no run is repeated"
    );
    let bad = Command::new(env!("CARGO_BIN_EXE_froth"))
        .args(["paper", "--quick", "--figure", "12", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("figures are 1 to 11"));
}

#[test]
fn neighbours_are_one_step_away_in_t_and_lambda() {
    use froth::paper::plan::{neighbours, Scale};
    let s = Scale::full();
    let n: Vec<(f64, f64)> = neighbours(&s, 2.0, 1.0)
        .into_iter()
        .map(|(_, t, l)| (t, l))
        .collect();
    assert_eq!(n, vec![(1.5, 1.0), (2.5, 1.0), (2.0, 0.5), (2.0, 2.0)]);
    // Half a step down where a whole one reaches T = 0; none below the smallest λ.
    let n: Vec<(f64, f64)> = neighbours(&s, 0.5, 0.25)
        .into_iter()
        .map(|(_, t, l)| (t, l))
        .collect();
    assert_eq!(n, vec![(0.25, 0.25), (1.0, 0.25), (0.5, 0.5)]);
}

#[test]
fn a_verdict_that_flips_one_step_away_is_fragile() {
    use froth::paper::report::Robust;
    assert_eq!(
        Robust::of(Some(true), &[Some(true), None]),
        Robust::Reproduces
    );
    assert_eq!(
        Robust::of(Some(true), &[Some(true), Some(false)]),
        Robust::Fragile
    );
    assert_eq!(
        Robust::of(Some(false), &[Some(false)]),
        Robust::DoesNot(false)
    );
    assert_eq!(
        Robust::of(Some(false), &[Some(true)]),
        Robust::DoesNot(true)
    );
    assert_eq!(Robust::of(None, &[Some(true)]), Robust::NoData);
}

#[test]
fn the_held_cavity_variant_holds_the_cavity_and_nothing_else() {
    use froth::paper::plan::{claim_points, points, Scale};
    let s = Scale::full();
    let base = froth::Config::default();
    let all = points(&s, base.protocol.temperature);
    let held: Vec<_> = all.iter().filter(|p| p.hold_cavity).collect();
    assert_eq!(held.len(), s.ratios.len());
    for p in held {
        let c = p.config(&s, &base);
        assert_eq!(c.model.lambda_cavity, c.model.lambda_bubble);
        let free = froth::paper::Point {
            hold_cavity: false,
            ..*p
        }
        .config(&s, &base);
        assert_eq!(free.model.lambda_cavity, 0.0);
    }
    // The neighbours run every claim's points, the held variant last (so the others keep their
    // run indices and seeds), and no calibration point.
    let claims = claim_points(&s, base.protocol.temperature);
    let first_held = claims.iter().position(|p| p.hold_cavity).unwrap();
    assert!(claims[first_held..].iter().all(|p| p.hold_cavity));
    assert!(claims.len() < all.len());
}
