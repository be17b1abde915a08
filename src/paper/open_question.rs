//! The study's open question, answered from runs: "If periodic shearing represents an input of
//! energy equivalent to a thermal bath of finite temperature, individual bubbles could
//! diffuse, even if the cavity does not." `froth effective-temperature DIR` reads the runs of
//! a sweep of the study's cycles (θ > 0) and of its thermal control (θ = 0) at several
//! temperatures (`examples/open_question.toml`), and writes a report section with a figure.
//!
//! Rules, stated in the section it writes:
//! - D is each run's `bubble_diffusion` (non-affine MSD at zero strain, drift removed, bubbles
//!   off walls and cavity), averaged over the seeds of a (θ, T) point with the standard error
//!   over seeds; the cavity's D is its centre's MSD slope / 4 likewise.
//! - Shear drives diffusion at T when D(θ, T) exceeds D(0, T) by more than 3 combined SE.
//! - The effective temperature of shearing at T is where the thermal control's D(0, T') —
//!   linear between the temperatures run — reaches D(θ, T); its range is where it reaches
//!   D(θ, T) ± SE. Outside the temperatures run it is given as a bound.

use std::fmt::Write;
use std::path::{Path, PathBuf};

use crate::config::Config;
use crate::error::{FrothError, Result};
use crate::experiment::output::{is_complete, read_summary};
use crate::io::write_atomic;
use crate::plot::chart::{Chart, Figure, Series, Style};
use crate::sweep::GroupStats;

/// One (θ, T) point over its seeds.
#[derive(Debug, Clone)]
pub struct Group {
    pub angle_deg: f64,
    pub temperature: f64,
    pub runs: usize,
    pub bubble_d: Option<GroupStats>,
    pub exponent: Option<GroupStats>,
    pub cavity_d: Option<GroupStats>,
    pub bubbles: usize,
    /// The longest run's MCS.
    pub mcs: u64,
}

/// The complete run directories under `dir` (itself, its children, or its `runs/` folder).
fn run_dirs(dir: &Path) -> Result<Vec<PathBuf>> {
    if !dir.is_dir() {
        return Err(FrothError::Input {
            path: dir.to_path_buf(),
            message:
                "is not a directory (give a sweep's directory, or a directory of run directories)"
                    .into(),
        });
    }
    let base = if dir.join("runs").is_dir() {
        dir.join("runs")
    } else {
        dir.to_path_buf()
    };
    if is_complete(&base) {
        return Ok(vec![base]);
    }
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&base)
        .map_err(|e| FrothError::io(format!("cannot read {}", base.display()), e))?
        .flatten()
        .map(|e| e.path())
        .filter(|p| is_complete(p))
        .collect();
    dirs.sort();
    Ok(dirs)
}

/// The groups of the runs under `dir`, thermal (θ = 0) and sheared, by temperature.
pub fn groups(dir: &Path) -> Result<Vec<Group>> {
    let mut runs = Vec::new();
    for d in run_dirs(dir)? {
        let config = Config::from_file(&d.join("config.toml"))?;
        let summary = read_summary(&d)?;
        runs.push((config, summary));
    }
    if runs.is_empty() {
        return Err(FrothError::Input {
            path: dir.to_path_buf(),
            message: "holds no complete run (a sweep's directory, or run directories)".into(),
        });
    }
    let mut keys: Vec<(f64, f64)> = runs
        .iter()
        .map(|(c, _)| (c.protocol.max_angle_deg, c.protocol.temperature))
        .collect();
    keys.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    keys.dedup();
    Ok(keys
        .into_iter()
        .map(|(angle, t)| {
            let members: Vec<_> = runs
                .iter()
                .filter(|(c, _)| c.protocol.max_angle_deg == angle && c.protocol.temperature == t)
                .map(|(_, s)| s)
                .collect();
            let diff =
                |f: &dyn Fn(&crate::experiment::diffusion::BubbleDiffusion) -> Option<f64>| {
                    GroupStats::of(
                        members
                            .iter()
                            .filter_map(|s| s.bubble_diffusion.as_ref().and_then(f)),
                    )
                };
            Group {
                angle_deg: angle,
                temperature: t,
                runs: members.len(),
                bubble_d: diff(&|d| d.diffusion),
                exponent: diff(&|d| d.exponent),
                cavity_d: GroupStats::of(
                    members
                        .iter()
                        .filter_map(|s| s.analysis.msd.as_ref().map(|m| m.diffusion)),
                ),
                bubbles: members
                    .iter()
                    .filter_map(|s| s.bubble_diffusion.as_ref().map(|d| d.bubbles))
                    .min()
                    .unwrap_or(0),
                mcs: members.iter().map(|s| s.mcs).max().unwrap_or(0),
            }
        })
        .collect())
}

/// Where the thermal curve `(T, D)` (by increasing T) reaches `d`, linear between points:
/// `Ok(T)`, or `Err(bound)` with the text of a bound when it does not within the range.
pub fn crossing(thermal: &[(f64, f64)], d: f64) -> std::result::Result<f64, String> {
    let (first, last) = (thermal.first(), thermal.last());
    for w in thermal.windows(2) {
        let ((t0, d0), (t1, d1)) = (w[0], w[1]);
        if (d0 <= d && d <= d1) || (d1 <= d && d <= d0) {
            if d1 == d0 {
                return Ok(t0);
            }
            return Ok(t0 + (t1 - t0) * (d - d0) / (d1 - d0));
        }
    }
    match (first, last) {
        (Some(&(t0, d0)), _) if d < d0 => Err(format!("below T = {t0} (D there {d0:.2e})")),
        (_, Some(&(t1, d1))) if d > d1 => Err(format!("above T = {t1} (D there {d1:.2e})")),
        _ => Err("not reached (the thermal D is not monotone there)".into()),
    }
}

fn pm(g: Option<GroupStats>) -> String {
    match g {
        Some(g) if g.stderr.is_finite() => format!("{:.3e} ± {:.1e}", g.mean, g.stderr),
        Some(g) => format!("{:.3e}", g.mean),
        None => "—".into(),
    }
}

/// Writes the section (`out`, markdown) and its figure (`figures/open_question.*` beside it)
/// from the runs under `dir`; returns the files written.
pub fn write_report(dir: &Path, out: &Path, command: &str) -> Result<Vec<PathBuf>> {
    let groups = groups(dir)?;
    let thermal: Vec<&Group> = groups.iter().filter(|g| g.angle_deg == 0.0).collect();
    let sheared: Vec<&Group> = groups.iter().filter(|g| g.angle_deg > 0.0).collect();
    if thermal.len() < 2 || sheared.is_empty() {
        return Err(FrothError::Input {
            path: dir.to_path_buf(),
            message: format!(
                "needs the thermal control (max_angle_deg = 0) at two temperatures or more and sheared runs; found {} thermal and {} sheared points",
                thermal.len(),
                sheared.len()
            ),
        });
    }
    let mut s = String::new();
    intro(&mut s, command, &groups);
    let verdicts = table(&mut s, &thermal, &sheared);
    findings(&mut s, &groups, &verdicts);
    if let Some(dir_out) = out.parent() {
        std::fs::create_dir_all(dir_out.join("figures"))
            .map_err(|e| FrothError::io(format!("cannot create {}", dir_out.display()), e))?;
    }
    let stem = out
        .parent()
        .unwrap_or(Path::new("."))
        .join("figures/open_question");
    let figure = figure(&thermal, &sheared);
    figure.write(&stem)?;
    write_atomic(&stem.with_extension("csv"), &figure.csv()?)?;
    write_atomic(out, s.as_bytes())?;
    Ok(vec![
        out.to_path_buf(),
        stem.with_extension("svg"),
        stem.with_extension("png"),
        stem.with_extension("csv"),
    ])
}

/// A sheared point's verdict: (T, whether shear drives diffusion, (D ratio, SE excess), T_eff).
type Verdict = (f64, &'static str, Option<(f64, f64)>, Option<String>);

/// The question, the rules and the table's head.
fn intro(s: &mut String, command: &str, groups: &[Group]) {
    let _ = writeln!(
        s,
        "## Do sheared bubbles diffuse? The study's open question\n\n\
         Generated by `{command}` from {} runs. The study closes: \"If periodic shearing \
         represents an input of energy equivalent to a thermal bath of finite temperature, \
         individual bubbles could diffuse, even if the cavity does not.\"\n",
        groups.iter().map(|g| g.runs).sum::<usize>()
    );
    let _ = writeln!(
        s,
        "**Rules.** D: the mean squared non-affine displacement of the bubbles at zero strain \
         (every half cycle), drift of the whole foam removed, bubbles touching a wall or the \
         cavity left out, slope / 4 (sites² per MCS); mean ± standard error over seeds. The \
         cavity's D: its centre's MSD slope / 4. Shear drives diffusion at T when D(θ, T) \
         exceeds D(0, T) by more than 3 combined standard errors. The effective temperature \
         of the shearing at T is where the thermal control's D(0, T′), linear between the \
         temperatures run, reaches D(θ, T); its range is where it reaches D(θ, T) ± SE.\n"
    );
    let _ = writeln!(
        s,
        "| T | D thermal (θ = 0) | D sheared | θ | late MSD slope, thermal / sheared | cavity D thermal / sheared | shear drives diffusion? | T_eff |\n|---|---|---|---|---|---|---|---|"
    );
}

/// One row per sheared point beside the thermal control at its T, and its verdict.
fn table(s: &mut String, thermal: &[&Group], sheared: &[&Group]) -> Vec<Verdict> {
    let curve: Vec<(f64, f64)> = thermal
        .iter()
        .filter_map(|g| g.bubble_d.map(|d| (g.temperature, d.mean)))
        .collect();
    let mut verdicts = Vec::new();
    for g in sheared {
        let th = thermal.iter().find(|t| t.temperature == g.temperature);
        let (drives, excess) = match (g.bubble_d, th.and_then(|t| t.bubble_d)) {
            (Some(a), Some(b)) => {
                let se = (a.stderr.powi(2) + b.stderr.powi(2)).sqrt();
                let k = (a.mean - b.mean) / se;
                (
                    if k > 3.0 { "yes" } else { "no" },
                    Some((a.mean / b.mean.max(f64::MIN_POSITIVE), k)),
                )
            }
            _ => ("—", None),
        };
        let teff = g.bubble_d.map(|d| {
            let mid = crossing(&curve, d.mean);
            let lo = crossing(&curve, d.mean - d.stderr);
            let hi = crossing(&curve, d.mean + d.stderr);
            match (mid, lo, hi) {
                (Ok(m), Ok(a), Ok(b)) => format!("{m:.2} ({:.2}–{:.2})", a.min(b), a.max(b)),
                (Ok(m), _, _) => format!("{m:.2}"),
                (Err(bound), _, _) => bound,
            }
        });
        let _ = writeln!(
            s,
            "| {} | {} | {} | {}° | {} / {} | {} / {} | {} | {} |",
            g.temperature,
            pm(th.and_then(|t| t.bubble_d)),
            pm(g.bubble_d),
            g.angle_deg,
            th.and_then(|t| t.exponent)
                .map_or("—".into(), |e| format!("{:.2}", e.mean)),
            g.exponent.map_or("—".into(), |e| format!("{:.2}", e.mean)),
            pm(th.and_then(|t| t.cavity_d)),
            pm(g.cavity_d),
            drives,
            teff.clone().unwrap_or_else(|| "—".into()),
        );
        verdicts.push((g.temperature, drives, excess, teff));
    }
    verdicts
}

/// The figure's link and what the data show, point by point, with the caveat on the MSD's
/// late slope.
fn findings(s: &mut String, groups: &[Group], verdicts: &[Verdict]) {
    let _ = writeln!(s, "\n![D against T](figures/open_question.png)\n");
    let _ = writeln!(s, "**What the data show.**\n");
    for (t, drives, excess, teff) in verdicts {
        let teff = teff.clone().unwrap_or_else(|| "—".into());
        let equal = if teff.starts_with("above") || teff.starts_with("below") {
            format!(
                "the thermal control does not reach it within the temperatures run (T_eff {teff})"
            )
        } else {
            format!("it equals the thermal control's at T_eff = {teff}")
        };
        let _ = match excess {
            Some((ratio, k)) => writeln!(
                s,
                "- At T = {t}: the sheared foam's D is {ratio:.2}× the thermal control's ({k:+.1} SE): {}; {equal}.",
                if *drives == "yes" {
                    "shearing makes the bubbles move beyond the bath"
                } else {
                    "no shear-driven motion beyond the bath is resolved"
                },
            ),
            None => writeln!(s, "- At T = {t}: no diffusion fit."),
        };
    }
    let slopes: Vec<f64> = groups
        .iter()
        .filter(|g| g.temperature > 0.0 || g.angle_deg > 0.0)
        .filter_map(|g| g.exponent.map(|e| e.mean))
        .collect();
    let top = slopes.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if top.is_finite() && top < 0.8 {
        let low = slopes.iter().copied().fold(f64::INFINITY, f64::min);
        let mcs = groups.iter().map(|g| g.mcs).max().unwrap_or(0);
        let _ = writeln!(
            s,
            "- Caveat: over these runs ({mcs} MCS) the MSD grows as t^a with a late slope a between {low:.2} and {top:.2}, well below 1. \
             The bubbles are caged by their neighbours and have not reached a diffusive regime, so D is \
             the mean slope of the MSD over the run, not a diffusion constant (with a < 1 it falls as runs get \
             longer), and T_eff compares those slopes. Whether the shear-driven motion becomes \
             diffusive at still longer times is not settled by these runs."
        );
    }
}

/// D against T for the bubbles and the cavity, thermal and sheared.
fn figure(thermal: &[&Group], sheared: &[&Group]) -> Figure {
    let series =
        |label: &str, gs: &[&Group], f: &dyn Fn(&Group) -> Option<GroupStats>, color| Series {
            label: label.into(),
            points: gs
                .iter()
                .filter_map(|g| f(g).map(|d| (g.temperature, d.mean, d.stderr)))
                .filter(|p| p.1 > 0.0)
                .collect(),
            style: Style::LineMarkers,
            color,
            filled: color % 2 == 0,
        };
    let angle = sheared[0].angle_deg;
    Figure {
        panels: vec![
            Chart {
                title: "Bubble diffusion at zero strain".into(),
                x_label: "temperature T".into(),
                y_label: "D (sites² / MCS)".into(),
                series: vec![
                    series("thermal only (θ = 0)", thermal, &|g| g.bubble_d, 0),
                    series(
                        &format!("sheared (θ = {angle}°)"),
                        sheared,
                        &|g| g.bubble_d,
                        1,
                    ),
                ],
                log_x: false,
                log_y: true,
                ..Default::default()
            },
            Chart {
                title: "Cavity centre diffusion".into(),
                x_label: "temperature T".into(),
                y_label: "D (sites² / MCS)".into(),
                series: vec![
                    series("thermal only (θ = 0)", thermal, &|g| g.cavity_d, 2),
                    series(
                        &format!("sheared (θ = {angle}°)"),
                        sheared,
                        &|g| g.cavity_d,
                        3,
                    ),
                ],
                log_x: false,
                log_y: true,
                ..Default::default()
            },
        ],
        columns: 2,
        panel_size: (560, 420),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_thermal_curve_is_crossed_by_linear_interpolation_or_bounded() {
        let c = [(0.0, 1.0), (1.0, 3.0), (2.0, 7.0)];
        assert_eq!(crossing(&c, 2.0), Ok(0.5));
        assert_eq!(crossing(&c, 5.0), Ok(1.5));
        assert!(crossing(&c, 0.5).unwrap_err().starts_with("below T = 0"));
        assert!(crossing(&c, 9.0).unwrap_err().starts_with("above T = 2"));
    }
}
