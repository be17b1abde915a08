//! `reproduction.md`: each claim of the study beside what the runs measured, with errors and a
//! verdict computed from the data by the rules stated in the report itself. The claims are
//! defined in `super::claims`; this module lays them out with the tables around them.

use std::fmt::Write;

use super::claims::{self, drop, g_stat, pm, rate, sci, tau, z, z_text, Claim, Ctx};
use super::data::{stat, Group};
use super::figures::stem;
use super::plan::Scale;
use crate::config::Config;
use crate::regime::thresholds::{ROUNDS_LOG_DROP, Z_DIFFERENT};

fn verdict(ok: Option<bool>) -> &'static str {
    match ok {
        Some(true) => "**reproduces**",
        Some(false) => "**does not reproduce**",
        None => "not enough data",
    }
}

/// The claims' verdicts at one neighbour of the defaults.
#[derive(Debug, Clone)]
pub struct Neighbour {
    pub label: String,
    pub temperature: f64,
    pub lambda: f64,
    /// One per claim, in the report's order ([`verdicts`]).
    pub verdicts: Vec<Option<bool>>,
    /// Complete runs behind them.
    pub runs: usize,
    /// Runs whose initial foam could not be built there (missing data).
    pub failed_starts: usize,
}

/// A verdict at the defaults read with the verdicts one step away.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Robust {
    /// Reproduces at the defaults and at every neighbour that has the data.
    Reproduces,
    /// Reproduces at the defaults, not at some neighbour.
    Fragile,
    /// Does not reproduce at the defaults (`true`: but does at some neighbour).
    DoesNot(bool),
    NoData,
}

impl Robust {
    pub fn of(at_defaults: Option<bool>, away: &[Option<bool>]) -> Self {
        match at_defaults {
            None => Robust::NoData,
            Some(true) if away.contains(&Some(false)) => Robust::Fragile,
            Some(true) => Robust::Reproduces,
            Some(false) => Robust::DoesNot(away.contains(&Some(true))),
        }
    }

    fn words(self) -> &'static str {
        match self {
            Robust::Reproduces => "**reproduces**",
            Robust::Fragile => "**fragile** (reproduces at the defaults only)",
            Robust::DoesNot(false) => "**does not reproduce**",
            Robust::DoesNot(true) => "**does not reproduce** (fragile: reproduces one step away)",
            Robust::NoData => "not enough data",
        }
    }
}

fn short(v: Option<bool>) -> &'static str {
    match v {
        Some(true) => "reproduces",
        Some(false) => "does not",
        None => "no data",
    }
}

/// One claim judged at the defaults and at each neighbour.
struct Judged {
    claim: Box<dyn Claim>,
    at_defaults: Option<bool>,
    /// The verdict at each neighbour, in their order.
    away: Vec<Option<bool>>,
    robust: Robust,
    /// The neighbours whose verdict has data and differs from the defaults'.
    flips: Vec<String>,
}

fn judge(c: &Ctx, neighbours: &[Neighbour]) -> Vec<Judged> {
    claims::all()
        .into_iter()
        .enumerate()
        .map(|(k, claim)| {
            let at_defaults = claim.verdict(c);
            let away: Vec<Option<bool>> = neighbours.iter().map(|n| n.verdicts[k]).collect();
            let flips = neighbours
                .iter()
                .zip(&away)
                .filter(|(_, x)| x.is_some() && **x != at_defaults)
                .map(|(n, _)| n.label.clone())
                .collect();
            Judged {
                robust: Robust::of(at_defaults, &away),
                claim,
                at_defaults,
                away,
                flips,
            }
        })
        .collect()
}

/// The claims' verdicts for `groups` run at the defaults `base` (at a neighbour, say), in the
/// report's order.
pub fn verdicts(groups: &[Group], s: &Scale, base: &Config) -> Vec<Option<bool>> {
    let c = Ctx::new(groups, s, base);
    claims::all()
        .iter()
        .map(|claim| claim.verdict(&c))
        .collect()
}

/// The report's markdown. `seconds` is the wall time of the runs; `neighbours` the verdicts
/// one step away from the defaults in the regime map; `regime` a section on where the
/// defaults come from, placed before the claims.
pub fn render(
    groups: &[Group],
    s: &Scale,
    base: &Config,
    seconds: f64,
    command: &str,
    neighbours: &[Neighbour],
    regime: Option<&str>,
) -> String {
    let c = Ctx::new(groups, s, base);
    let mut o = String::new();
    header(&mut o, &c, base, seconds, command);
    o.push_str(regime.unwrap_or_default());
    let judged = judge(&c, neighbours);
    claims_table(&mut o, &c, neighbours, &judged);
    controls_table(&mut o, &c);
    diagnosis(&mut o, &c, &judged);
    grid_table(&mut o, groups);
    figures_list(&mut o);
    closing(&mut o, &c, &judged);
    o
}

/// The title, where the report comes from and the rules of its verdicts.
fn header(o: &mut String, c: &Ctx, base: &Config, seconds: f64, command: &str) {
    let (s, groups) = (c.s, c.groups);
    let _ = writeln!(o, "# Reproduction report: *Simulations of viscous shape relaxation in shuffled foam clusters*\n");
    let _ = writeln!(
        o,
        "Generated by `{command}` (froth {}, git {}) from the runs' data; nothing here is typed by hand. Scale `{}`: {}×{} bubbles of {} and {} sites, {} cycles of 4 × ({} MCS at T + {} MCS at T = 0), {} replicates per point, default start {}, T = {}, λ = {} (chosen from the regime map by the criterion of [regime.md](regime.md)), order-{} energy. The {} runs took {:.0} s of single-core dynamics in all (their `meta.json`); this invocation spent {:.0} s of wall time running the runs it lacked.\n",
        env!("CARGO_PKG_VERSION"),
        crate::experiment::output::GIT_REVISION.unwrap_or("unknown"),
        s.name, s.bubbles, s.bubbles, s.area_small, s.area_large, s.cycles, s.hot_mcs, s.cold_mcs, s.replicates,
        match base.foam.init {
            crate::config::InitSource::Generated(a) => crate::regime::table::start_name(a),
            _ => "from a file",
        },
        base.protocol.temperature, base.model.lambda_bubble, base.model.neighbor_order,
        groups.iter().map(|g| g.runs.len() + g.vanished).sum::<usize>(),
        groups.iter().flat_map(|g| g.runs.iter().map(|r| r.wall_seconds)).filter(|x| x.is_finite()).sum::<f64>(),
        seconds
    );
    let _ = writeln!(
        o,
        "Errors are standard errors of the mean over replicates (different seeds). τ_c is fitted per run by least squares of ln e against MCS on half-cycle points, over the window of `[analysis]` (skip {} cycle(s), stop at the noise floor e < {} or at saturation, see `src/fit/window.rs`); rates are 1/τ_c. Two means *differ* when |Δ| > {Z_DIFFERENT} combined standard errors; a cavity *rounds* when ln e falls by more than {ROUNDS_LOG_DROP} between the end of the transient and the end of the run (`log_e_drop`).\n",
        base.analysis.fit_skip_cycles, base.analysis.fit_noise_floor
    );
}

/// One row per claim: the study, the measure, the verdict here and one step away.
fn claims_table(o: &mut String, c: &Ctx, neighbours: &[Neighbour], judged: &[Judged]) {
    let away: Vec<String> = neighbours
        .iter()
        .map(|n| {
            let failed = if n.failed_starts > 0 {
                format!(", {} could not start", n.failed_starts)
            } else {
                String::new()
            };
            format!(
                "T = {}, λ = {} ({} runs{failed})",
                n.temperature, n.lambda, n.runs
            )
        })
        .collect();
    let _ = writeln!(
        o,
        "## Claims\n\nEach claim is judged at the defaults and again at the neighbours of the defaults in the regime map (one step in T and in λ each way: {}; {} seeds per point there). A verdict that flips at any neighbour is **fragile** and is not counted as reproduced.\n\n| # | the study | measured here | at the defaults | one step away | verdict |\n|---|---|---|---|---|---|",
        if away.is_empty() { "none".to_string() } else { away.join("; ") },
        c.s.neighbour_replicates
    );
    for j in judged {
        let cells: Vec<String> = neighbours
            .iter()
            .zip(&j.away)
            .map(|(n, x)| format!("{}: {}", n.label, short(*x)))
            .collect();
        let _ = writeln!(
            o,
            "| {} | {} | {} | {} | {} | {} |",
            j.claim.id(),
            j.claim.statement(),
            j.claim.measured(c),
            verdict(j.at_defaults),
            if cells.is_empty() {
                "—".to_string()
            } else {
                cells.join(", ")
            },
            j.robust.words()
        );
    }
}

/// Every grid point's numbers.
fn grid_table(o: &mut String, groups: &[Group]) {
    let _ = writeln!(o, "\n## Every grid point\n\n| point | runs | τ_c (MCS) | τ_c (cycles) | rate (1/MCS) | R² | ln e drop | MSD slope (sites²/MCS) | T1 pairs per sub-step | e final | cavity gone |\n|---|---|---|---|---|---|---|---|---|---|---|");
    for g in groups {
        if g.runs.is_empty() {
            continue;
        }
        let _ = writeln!(
            o,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            g.point.label(),
            g.runs.len(),
            pm(stat(g, tau), 0),
            pm(stat(g, |x| x.analysis.tau_cycles), 1),
            sci(stat(g, rate)),
            pm(stat(g, claims::r2), 2),
            pm(stat(g, drop), 3),
            sci(stat(g, claims::msd_slope)),
            pm(stat(g, claims::t1), 1),
            pm(stat(g, |x| Some(x.eccentricity_final)), 3),
            g.vanished,
        );
    }
}

/// Each figure with its title.
fn figures_list(o: &mut String) {
    let _ = writeln!(o, "\n## Figures\n");
    let titles = [
        (
            1,
            "one shear cycle (start, +θ, 0, −θ, 0); animation: `figures/fig1_shear_cycle.gif`",
        ),
        (
            2,
            "ln e against MCS at three angles, elliptical and rectangular cavities",
        ),
        (3, "τ_c against maximal angle, two bubble sizes"),
        (4, "ln e against MCS for four cavity sizes"),
        (
            5,
            "τ_c against cavity size, half-cycle and integer-cycle fits",
        ),
        (6, "cavity centre-of-mass tracks, four sizes"),
        (7, "(R_CM − R₀)² against MCS, four sizes"),
        (8, "(R_CM − R₀)² against MCS, three angles"),
        (
            9,
            "controls: thermal only, shear only at T = 0, neither, beside shear + temperature",
        ),
        (10, "ln e and T1 rearrangements per cycle"),
        (
            11,
            "calibration: rounding against temperature without shear and at two angles",
        ),
    ];
    for (n, t) in titles {
        let _ = writeln!(
            o,
            "**{}** — {t}\n\n![{}](figures/{}.png)\n",
            stem(n),
            stem(n),
            stem(n)
        );
    }
    let _ = writeln!(
        o,
        "Every figure has its data beside it as `figures/<name>.csv`, and an SVG; `figures/all_runs.csv` and `figures/all_points.csv` hold every run's and every point's fitted numbers (the sweep tables).\n"
    );
}

/// What did not reproduce, and the calibration behind the default temperature.
fn closing(o: &mut String, c: &Ctx, judged: &[Judged]) {
    let s = c.s;
    let big = s.largest_ratio();
    let _ = writeln!(o, "## Closing note\n");
    let ids = |f: &dyn Fn(Robust) -> bool| -> Vec<&str> {
        judged
            .iter()
            .filter(|j| f(j.robust))
            .map(|j| j.claim.id())
            .collect()
    };
    let ok = ids(&|r| r == Robust::Reproduces);
    let fragile = ids(&|r| r == Robust::Fragile);
    let failed = ids(&|r| matches!(r, Robust::DoesNot(_)));
    let missing = ids(&|r| r == Robust::NoData);
    let list = |v: &[&str]| {
        if v.is_empty() {
            String::new()
        } else {
            format!(" (claims {})", v.join(", "))
        }
    };
    let _ = writeln!(
        o,
        "Of {} claims checked, {} reproduce by the rules above at the defaults and one step away{}, {} are fragile{}, {} do not reproduce{}{}.\n",
        judged.len(),
        ok.len(),
        list(&ok),
        fragile.len(),
        list(&fragile),
        failed.len(),
        list(&failed),
        if missing.is_empty() {
            String::new()
        } else {
            format!("; claims {} lack data", missing.join(", "))
        },
    );
    calibration_table(o, c, big);
    let _ = writeln!(
        o,
        "\nEvery number in this report is recomputed from the run directories by `froth paper`; rerunning the same command reuses complete runs and rewrites the report."
    );
    let _ = writeln!(
        o,
        "\nThe study's closing question (do the bubbles diffuse under the shear cycles, even where the cavity does not?) is answered apart, in `docs/open_question.md` (`froth sweep examples/open_question.toml`, then `froth effective-temperature`): it needs 100-cycle runs of the thermal control at five temperatures, which this report's runs do not hold."
    );
}

/// The rounding of the cavity of ratio `big` against temperature, without shear and at two
/// angles.
fn calibration_table(o: &mut String, c: &Ctx, big: f64) {
    let s = c.s;
    let _ = writeln!(
        o,
        "Calibration tried: the ln e drop after the transient (mean ± SE over replicates) of the elliptical cavity of ratio {big}, against the hot-phase temperature, without shear and at two angles (the default is T = {}; T = 0 is the shear-only control):\n",
        c.t
    );
    let mut temps: Vec<f64> = s.calibration_temperatures.clone();
    temps.push(c.t);
    temps.push(0.0);
    temps.sort_by(f64::total_cmp);
    temps.dedup();
    let angles = [0.0, s.smallest_angle(), s.largest_angle()];
    let head: Vec<String> = angles
        .iter()
        .map(|a| {
            if *a == 0.0 {
                "no shear".to_string()
            } else {
                format!("{a}°")
            }
        })
        .collect();
    let _ = writeln!(
        o,
        "| T | {} |\n|---|{}",
        head.join(" | "),
        "---|".repeat(angles.len())
    );
    for &t in &temps {
        let cells: Vec<String> = angles
            .iter()
            .map(|&a| pm(g_stat(c.ellipse(a, t), drop), 3))
            .collect();
        let _ = writeln!(o, "| {t} | {} |", cells.join(" | "));
    }
}

/// The default run's rounding beside both controls, at every angle.
fn controls_table(o: &mut String, c: &Ctx) {
    let big = c.s.largest_ratio();
    let t = c.t;
    let thermal = g_stat(c.ellipse(0.0, t), drop);
    let _ = writeln!(
        o,
        "\n## Shear and temperature against either alone\n\nThe ln e drop after the transient (mean ± SE over seeds) of the elliptical cavity of ratio {big} at the defaults (T = {t}), beside the thermal-only control (same T, no shear) and the shear-only control (T = 0, same angle). The separation is shear + temperature minus the larger control over their combined standard error; together they *beat both* when it exceeds {Z_DIFFERENT} and the cavity rounds (drop > {ROUNDS_LOG_DROP}).\n\n| angle | shear + temperature | thermal only | shear only | separation (SE) | beats both |\n|---|---|---|---|---|---|"
    );
    for &a in &c.s.angles {
        let both = g_stat(c.ell(a), drop);
        let shear = g_stat(c.ellipse(a, 0.0), drop);
        let ctrl = match (thermal, shear) {
            (Some(x), Some(y)) => Some(if x.mean >= y.mean { x } else { y }),
            (x, y) => x.or(y),
        };
        let zz = z(both, ctrl);
        let beats = match (both, zz) {
            (Some(b), Some(v)) => {
                if v > Z_DIFFERENT && b.mean > ROUNDS_LOG_DROP {
                    "yes"
                } else {
                    "no"
                }
            }
            _ => "—",
        };
        let _ = writeln!(
            o,
            "| {a}° | {} | {} | {} | {} | {beats} |",
            pm(both, 3),
            pm(thermal, 3),
            pm(shear, 3),
            z_text(zz)
        );
    }
}

/// For each claim that does not reproduce (or is fragile), the measured reason.
fn diagnosis(o: &mut String, c: &Ctx, judged: &[Judged]) {
    let s = c.s;
    let bad: Vec<&Judged> = judged
        .iter()
        .filter(|j| matches!(j.robust, Robust::Fragile | Robust::DoesNot(_)))
        .collect();
    let _ = writeln!(o, "\n## Where a claim does not reproduce\n");
    if bad.is_empty() {
        let _ = writeln!(o, "Every claim reproduces.\n");
        return;
    }
    let _ = writeln!(
        o,
        "What was tried for all of them: the defaults chosen from the regime map by its stated criterion ([regime.md](regime.md)), {} cycles and {} seeds per point, the verdicts recomputed one step away in T and in λ, and for claims 5a and 5b a cavity held at its initial area. The reasons below are computed from the same runs.\n",
        s.cycles, s.replicates
    );
    for j in bad {
        let status = match j.robust {
            Robust::Fragile => format!(
                "fragile: reproduces at the defaults, not at {}",
                j.flips.join(", ")
            ),
            Robust::DoesNot(true) => format!(
                "does not reproduce at the defaults; does at {}",
                j.flips.join(", ")
            ),
            _ => "does not reproduce".to_string(),
        };
        let _ = writeln!(
            o,
            "- **Claim {}** ({status}): {}",
            j.claim.id(),
            j.claim.diagnosis(c)
        );
    }
    let _ = writeln!(o);
}
