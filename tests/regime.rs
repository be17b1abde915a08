//! The regime map: the criterion's choice on small synthetic tables (a clear winner, ties, a
//! fallback angle, a table where nothing qualifies), the map's aggregation of runs into cells,
//! the CSV round trip, stage 1 against its sweep file, and the committed map against the
//! defaults.

use froth::config::{Arrangement, Config, InitSource};
use froth::regime::criterion::{decide, separation, Criterion, Shortfall};
use froth::regime::table::{self, Cell, MapPoint, RunOutcome};
use froth::regime::Scale;
use froth::sweep::GroupStats;

const HEX: Arrangement = Arrangement::Hexagonal;

fn crit() -> Criterion {
    Criterion {
        min_runs: 6,
        rounds_log_drop: 0.2,
        area_tolerance: 0.03,
        min_separation: 2.0,
    }
}

/// A healthy cell of 6 runs with the given mean ln e drop and standard error.
fn cell(start: Arrangement, lambda: f64, t: f64, angle: f64, mean: f64, se: f64) -> Cell {
    Cell {
        point: MapPoint {
            start,
            lambda,
            temperature: t,
            angle,
        },
        runs: 6,
        drop: Some(GroupStats {
            n: 6,
            mean,
            stderr: se,
        }),
        r2: None,
        t1: None,
        fragmented_runs: 0,
        fragmented_max: 0,
        area_mean: Some(GroupStats {
            n: 6,
            mean: 0.995,
            stderr: 0.001,
        }),
        area_spread: None,
        vanished: 0,
        failed_runs: 0,
    }
}

/// The three cells of a candidate (T, λ) at `angle`: shear + T, thermal only, shear only.
fn candidate(lambda: f64, t: f64, angle: f64, both: f64, thermal: f64, shear: f64) -> Vec<Cell> {
    vec![
        cell(HEX, lambda, t, angle, both, 0.02),
        cell(HEX, lambda, t, 0.0, thermal, 0.02),
        cell(HEX, lambda, 0.0, angle, shear, 0.02),
    ]
}

#[test]
fn a_clear_winner_is_chosen_with_its_separation() {
    let mut cells = candidate(1.0, 3.0, 9.0, 0.60, 0.10, 0.15);
    cells.extend(candidate(2.0, 3.0, 9.0, 0.30, 0.10, 0.12));
    let d = decide(&cells, &crit(), &[9.0]);
    let c = d.pick().expect("a point qualifies");
    assert_eq!((c.temperature, c.lambda, c.angle), (3.0, 1.0, 9.0));
    // (0.60 − 0.15) / sqrt(0.02² + 0.02²)
    assert!((c.separation - 0.45 / (0.0008f64).sqrt()).abs() < 1e-9);
    assert!(c.qualifies());
    assert_eq!(d.angles[0].candidates.len(), 2);
}

#[test]
fn ties_go_to_the_smaller_temperature_then_the_larger_lambda() {
    // Same separation (same numbers) at T = 2 and T = 3, and at λ = 1 and λ = 2 for T = 2.
    let mut cells = candidate(1.0, 3.0, 9.0, 0.50, 0.10, 0.10);
    cells.extend(candidate(1.0, 2.0, 9.0, 0.50, 0.10, 0.10));
    cells.extend(candidate(2.0, 2.0, 9.0, 0.50, 0.10, 0.10));
    let d = decide(&cells, &crit(), &[9.0]);
    let c = d.pick().unwrap();
    assert_eq!((c.temperature, c.lambda), (2.0, 2.0));
    let order: Vec<(f64, f64)> = d.angles[0]
        .candidates
        .iter()
        .map(|c| (c.temperature, c.lambda))
        .collect();
    assert_eq!(order, vec![(2.0, 2.0), (2.0, 1.0), (3.0, 1.0)]);
}

#[test]
fn each_rule_is_a_shortfall() {
    // Thermal control rounds.
    let cells = candidate(1.0, 4.0, 9.0, 0.9, 0.3, 0.1);
    let d = decide(&cells, &crit(), &[9.0]);
    assert!(d.pick().is_none());
    let b = d.angles[0].best_failing.as_ref().unwrap();
    assert!(b
        .shortfalls
        .iter()
        .any(|s| matches!(s, Shortfall::ThermalRounds { .. })));
    // Shear control rounds; shear + T does not round.
    let cells = candidate(1.0, 4.0, 9.0, 0.15, 0.0, 0.25);
    let b = decide(&cells, &crit(), &[9.0]).angles[0]
        .best_failing
        .clone()
        .unwrap();
    assert!(b
        .shortfalls
        .iter()
        .any(|s| matches!(s, Shortfall::ShearRounds { .. })));
    assert!(b
        .shortfalls
        .iter()
        .any(|s| matches!(s, Shortfall::DoesNotRound { .. })));
    // A fragmented bubble, an area off target, a failed start, too few runs.
    let mut cells = candidate(1.0, 4.0, 9.0, 0.9, 0.1, 0.1);
    cells[0].fragmented_runs = 1;
    cells[1].area_mean = Some(GroupStats {
        n: 6,
        mean: 0.95,
        stderr: 0.01,
    });
    cells[2].failed_runs = 2;
    cells[2].drop = Some(GroupStats {
        n: 4,
        mean: 0.1,
        stderr: 0.02,
    });
    let b = decide(&cells, &crit(), &[9.0]).angles[0]
        .best_failing
        .clone()
        .unwrap();
    let kinds: Vec<String> = b.shortfalls.iter().map(|s| format!("{s:?}")).collect();
    for want in ["Fragmented", "AreaOff", "FailedStart", "TooFewRuns"] {
        assert!(
            kinds.iter().any(|k| k.starts_with(want)),
            "{want} in {kinds:?}"
        );
    }
    // Just below the separation threshold fails, just above qualifies.
    let se = (0.0008f64).sqrt();
    let cells = candidate(1.0, 4.0, 9.0, 0.2 + 1.99 * se, 0.1, 0.2);
    assert!(decide(&cells, &crit(), &[9.0]).pick().is_none());
    let cells = candidate(1.0, 4.0, 9.0, 0.2 + 2.01 * se, 0.1, 0.2);
    assert!(decide(&cells, &crit(), &[9.0]).pick().is_some());
}

#[test]
fn no_point_at_the_smallest_angle_falls_back_to_the_next_and_says_why() {
    // At 9° the best separates by only 1 SE; at 27° one qualifies.
    let mut cells = candidate(1.0, 2.0, 9.0, 0.13 + (0.0008f64).sqrt(), 0.05, 0.13);
    cells.extend(candidate(1.0, 2.0, 27.0, 1.1, 0.05, 0.12));
    cells.push(cell(HEX, 1.0, 2.0, 0.0, 0.05, 0.02));
    let d = decide(&cells, &crit(), &[27.0, 9.0]);
    assert_eq!(d.angles[0].angle, 9.0, "angles are tried from the smallest");
    assert!(d.angles[0].chosen.is_none());
    let b = d.angles[0].best_failing.as_ref().unwrap();
    assert_eq!(
        b.shortfalls.len(),
        2,
        "does not round and separation: {:?}",
        b.shortfalls
    );
    assert!(matches!(
        b.shortfalls.last(),
        Some(Shortfall::SeparationTooSmall { z }) if (z - 1.0).abs() < 1e-6
    ));
    let pick = d.pick().unwrap();
    assert_eq!(pick.angle, 27.0);
}

#[test]
fn a_table_where_nothing_qualifies_picks_nothing() {
    let mut cells = candidate(1.0, 2.0, 9.0, 0.1, 0.1, 0.1);
    cells.extend(candidate(2.0, 2.0, 27.0, 0.5, 0.3, 0.1));
    let d = decide(&cells, &crit(), &[9.0, 27.0]);
    assert!(d.pick().is_none());
    for a in &d.angles {
        assert!(a.chosen.is_none());
        assert!(
            a.best_failing.is_some(),
            "the best point is shown at {}°",
            a.angle
        );
    }
    // An empty table: no candidate at all, and no pick.
    let d = decide(&[], &crit(), &[9.0]);
    assert!(d.pick().is_none() && d.angles[0].best_failing.is_none());
}

#[test]
fn separation_uses_the_larger_control_and_handles_zero_errors() {
    let b = cell(HEX, 1.0, 2.0, 9.0, 0.5, 0.03);
    let t = cell(HEX, 1.0, 2.0, 0.0, 0.2, 0.04);
    let s = cell(HEX, 1.0, 0.0, 9.0, 0.1, 0.01);
    assert!((separation(Some(&b), Some(&t), Some(&s)) - 0.3 / 0.05).abs() < 1e-12);
    let z0 = |m: f64| {
        let b = cell(HEX, 1.0, 2.0, 9.0, m, 0.0);
        let t = cell(HEX, 1.0, 2.0, 0.0, 0.0, 0.0);
        separation(Some(&b), Some(&t), Some(&t))
    };
    assert_eq!(z0(0.1), f64::INFINITY);
    assert_eq!(z0(0.0), 0.0);
    assert!(separation(Some(&b), None, Some(&s)).is_nan());
}

fn outcome(drop: f64, area: f64) -> RunOutcome {
    RunOutcome {
        log_e_drop: Some(drop),
        r2: Some(0.9),
        t1_per_substep: 1.0,
        fragmented: 0,
        area_mean: area,
        area_spread: 0.05,
        cavity_vanished: false,
        failed_start: false,
    }
}

#[test]
fn the_map_aggregates_runs_into_cells() {
    let p = MapPoint {
        start: HEX,
        lambda: 1.0,
        temperature: 2.0,
        angle: 9.0,
    };
    let q = p.with(2.0, 0.0);
    let mut vanished = outcome(f64::NAN, 1.0);
    vanished.log_e_drop = None;
    vanished.cavity_vanished = true;
    let mut fragmented = outcome(0.4, 0.98);
    fragmented.fragmented = 3;
    let runs = vec![
        (p, outcome(0.1, 1.0)),
        (q, outcome(0.0, 1.0)),
        (p, outcome(0.3, 0.99)),
        (p, vanished),
        (p, fragmented),
        (p, RunOutcome::failed_start()),
    ];
    let cells = table::cells(&runs);
    assert_eq!(cells.len(), 2);
    let c = table::find(&cells, p).unwrap();
    assert_eq!(c.runs, 5);
    let d = c.drop.unwrap();
    assert_eq!(
        d.n, 3,
        "the vanished cavity and the failed start enter no mean"
    );
    assert!((d.mean - 0.8 / 3.0).abs() < 1e-12);
    // SE of {0.1, 0.3, 0.4}: sd / sqrt(3).
    let m = 0.8 / 3.0;
    let sd = (((0.1f64 - m).powi(2) + (0.3 - m).powi(2) + (0.4 - m).powi(2)) / 2.0).sqrt();
    assert!((d.stderr - sd / 3f64.sqrt()).abs() < 1e-12);
    assert_eq!((c.fragmented_runs, c.fragmented_max), (1, 3));
    assert_eq!((c.vanished, c.failed_runs), (1, 1));
    assert_eq!(c.area_mean.unwrap().n, 4, "a failed start has no area");
    // The CSV round trip keeps what the criterion reads.
    let bytes = table::csv(&cells).unwrap();
    let back = table::read_csv(&bytes, "map.csv").unwrap();
    assert_eq!(back.len(), 2);
    let b = table::find(&back, p).unwrap();
    assert_eq!(b.drop.unwrap().n, 3);
    assert!((b.drop.unwrap().mean - d.mean).abs() < 1e-12);
    assert!((b.drop.unwrap().stderr - d.stderr).abs() < 1e-12);
    assert_eq!((b.fragmented_runs, b.failed_runs, b.vanished), (1, 1, 1));
    assert!(table::read_csv(b"start,lambda\nhexagonal,1\n", "bad.csv").is_err());
}

#[test]
fn area_spread_is_read_from_a_cells_csv() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cells_0.csv");
    std::fs::write(
        &path,
        "id,type,area,perimeter,sides,x,y\n0,0,500,1,0,1,1\n1,1,60,1,6,1,1\n2,1,66,1,6,1,1\n",
    )
    .unwrap();
    let s = table::area_spread_of_cells_csv(&path, 63.0).unwrap();
    // Ratios 60/63 and 66/63: SD = 6/63/√2.
    assert!((s - 6.0 / 63.0 / 2f64.sqrt()).abs() < 1e-12);
}

#[test]
fn stage_one_is_the_committed_sweep_file() {
    let text = Scale::full().coarse_sweep_toml();
    let file = include_str!("../examples/regime/map.toml");
    assert_eq!(
        text, file,
        "examples/regime/map.toml is stage 1 as froth calibrate builds it"
    );
    let runs = Scale::full().coarse_runs().unwrap();
    assert_eq!(runs.len(), 2 * 5 * 13 * 4 * 2);
    let c = &runs[0].config;
    assert_eq!(c.protocol.cycles, 40);
    assert_eq!(
        (c.foam.bubbles_x, c.foam.bubbles_y, c.foam.bubble_area),
        (20, 20, 63)
    );
}

#[test]
fn refining_runs_have_stable_distinct_seeds() {
    let s = Scale::full();
    let p = MapPoint {
        start: HEX,
        lambda: 1.0,
        temperature: 2.5,
        angle: 9.0,
    };
    let a = s.refine_runs(&[(p, 2)]).unwrap();
    let b = s.refine_runs(&[(p.with(2.75, 9.0), 0), (p, 2)]).unwrap();
    assert_eq!(a.len(), 4);
    assert_eq!(b.len(), 10);
    // The same point gets the same seeds whatever else is refined beside it.
    let seeds = |v: &[froth::sweep::RunSpec], name: &str| {
        v.iter()
            .filter(|r| r.name.starts_with(name))
            .map(|r| r.config.seed)
            .collect::<Vec<_>>()
    };
    assert_eq!(
        seeds(&a, "hexagonal-l1-T2.5-a9"),
        seeds(&b, "hexagonal-l1-T2.5-a9")
    );
    let mut all: Vec<u64> = b.iter().map(|r| r.config.seed).collect();
    all.sort();
    all.dedup();
    assert_eq!(all.len(), 10);
}

/// The committed full map, read back and decided again, picks the defaults of this build.
#[test]
fn the_committed_map_picks_the_defaults() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/figures/regime_map.csv");
    let bytes = std::fs::read(path).expect("docs/figures/regime_map.csv is committed");
    let cells = table::read_csv(&bytes, path).unwrap();
    let s = Scale::full();
    let d = decide(&cells, &s.criterion, &s.sheared_angles());
    let pick = d.pick().expect("the committed map has a qualifying point");
    let def = Config::default();
    assert_eq!(def.protocol.temperature, pick.temperature);
    assert_eq!(def.model.lambda_bubble, pick.lambda);
    assert_eq!(def.foam.init, InitSource::Generated(pick.start));
}

#[test]
fn calibrate_quick_writes_the_maps_and_the_report_and_resumes() {
    use std::process::Command;
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("regime");
    let run = || {
        Command::new(env!("CARGO_BIN_EXE_froth"))
            .args(["calibrate", "--quick", "--jobs", "2", "--out"])
            .arg(&out)
            .output()
            .unwrap()
    };
    let o = run();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for stem in froth::regime::figures::stems(&Scale::quick()) {
        for ext in ["svg", "png", "csv"] {
            let p = out.join("figures").join(format!("{stem}.{ext}"));
            let len = std::fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
            assert!(len > 50, "{} missing or empty", p.display());
        }
    }
    let report = std::fs::read_to_string(out.join("regime.md")).unwrap();
    for needle in [
        "## The criterion",
        "## The decision",
        "### Candidates at 9°",
        "regime_separation_9deg.png",
        "froth calibrate --quick",
    ] {
        assert!(report.contains(needle), "regime.md lacks {needle}");
    }
    let judged = std::fs::read_to_string(out.join("figures/regime_candidates.csv")).unwrap();
    assert!(judged.starts_with("angle_deg,rank,start,temperature,lambda,"));
    let chosen = judged.lines().filter(|l| l.contains(",true,true,")).count();
    assert!(chosen <= Scale::quick().sheared_angles().len());
    let map = std::fs::read(out.join("figures/regime_map.csv")).unwrap();
    let cells = table::read_csv(&map, "regime_map.csv").unwrap();
    let s = Scale::quick();
    assert!(
        cells.len() >= s.starts.len() * s.lambdas.len() * s.temperatures.len() * s.angles.len()
    );
    // The report's decision is the criterion's on the map it wrote.
    let d = decide(&cells, &s.criterion, &s.sheared_angles());
    match d.pick() {
        Some(c) => assert!(report.contains(&format!(
            "**Where the choice fell: T = {}, λ = {}",
            c.temperature, c.lambda
        ))),
        None => assert!(report.contains("No point of the map meets the criterion at any angle")),
    }
    // Again: every run is reused.
    let again = run();
    assert!(again.status.success());
    assert!(!String::from_utf8_lossy(&again.stderr).contains("done in"));
    let printed = Command::new(env!("CARGO_BIN_EXE_froth"))
        .args(["calibrate", "--print-sweep"])
        .output()
        .unwrap();
    assert_eq!(
        String::from_utf8_lossy(&printed.stdout),
        include_str!("../examples/regime/map.toml")
    );
}
