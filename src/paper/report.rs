//! `reproduction.md`: each claim of the study beside what the runs measured, with errors and a
//! verdict computed from the data by the rules stated in the report itself.

use std::fmt::Write;

use super::data::{stat, Group};
use super::figures::stem;
use super::plan::{Point, Scale};
use crate::config::{CavityShape, Config};
use crate::experiment::Summary;
use crate::sweep::GroupStats;

/// |difference| / combined standard error above which two means differ.
pub const Z_DIFFERENT: f64 = 2.0;
/// A cavity "rounds" when ln e falls by more than this after the transient.
pub const ROUNDS_LOG_DROP: f64 = 0.2;

fn pm(g: Option<GroupStats>, digits: usize) -> String {
    match g {
        Some(g) if g.n > 1 => format!(
            "{:.*} ± {:.*} (n={})",
            digits, g.mean, digits, g.stderr, g.n
        ),
        Some(g) => format!("{:.*} (n=1)", digits, g.mean),
        None => "—".into(),
    }
}

fn sci(g: Option<GroupStats>) -> String {
    match g {
        Some(g) if g.n > 1 => format!("{:.3e} ± {:.1e} (n={})", g.mean, g.stderr, g.n),
        Some(g) => format!("{:.3e} (n=1)", g.mean),
        None => "—".into(),
    }
}

fn z(a: Option<GroupStats>, b: Option<GroupStats>) -> Option<f64> {
    let (a, b) = (a?, b?);
    let se = (a.stderr.powi(2) + b.stderr.powi(2)).sqrt();
    (se.is_finite() && se > 0.0).then(|| (a.mean - b.mean) / se)
}

fn rate(s: &Summary) -> Option<f64> {
    s.analysis.relaxation_half_cycle.rate_per_mcs
}

fn tau(s: &Summary) -> Option<f64> {
    s.analysis.tau_mcs
}

fn drop(s: &Summary) -> Option<f64> {
    s.analysis.log_e_drop
}

/// Notes the verdict of claim `id` for the closing section and returns its words.
fn record(v: &mut Vec<(String, Option<bool>)>, id: &str, ok: Option<bool>) -> &'static str {
    v.push((id.to_string(), ok));
    verdict(ok)
}

fn verdict(ok: Option<bool>) -> &'static str {
    match ok {
        Some(true) => "**reproduces**",
        Some(false) => "**does not reproduce**",
        None => "not enough data",
    }
}

struct Ctx<'a> {
    groups: &'a [Group],
    s: &'a Scale,
    t: f64,
}

impl Ctx<'_> {
    /// The first group with runs whose point passes `f` (the held-cavity variant never).
    fn get(&self, f: impl Fn(&Point) -> bool) -> Option<&Group> {
        self.groups
            .iter()
            .find(|g| !g.point.hold_cavity && f(&g.point) && !g.runs.is_empty())
    }
    /// The elliptical cavity of `ratio` at the smallest angle, free or held at its area.
    fn size(&self, ratio: f64, held: bool) -> Option<&Group> {
        let (t, a) = (self.t, self.s.angles[0]);
        self.groups.iter().find(|g| {
            let p = &g.point;
            p.hold_cavity == held
                && p.shape == CavityShape::Ellipse
                && p.ratio == ratio
                && !p.large_bubbles
                && p.angle == a
                && p.temperature == t
                && (!g.runs.is_empty() || g.vanished > 0)
        })
    }
    fn sheared(&self, shape: CavityShape, ratio: f64, large: bool, angle: f64) -> Option<&Group> {
        let t = self.t;
        self.get(|p| {
            p.shape == shape
                && p.ratio == ratio
                && p.large_bubbles == large
                && p.angle == angle
                && p.temperature == t
        })
    }
    fn ell(&self, angle: f64) -> Option<&Group> {
        self.sheared(CavityShape::Ellipse, self.s.ratios[3], false, angle)
    }
}

fn g_stat(g: Option<&Group>, f: impl Fn(&Summary) -> Option<f64>) -> Option<GroupStats> {
    g.and_then(|g| stat(g, f))
}

/// The claims' verdicts at one neighbour of the defaults.
#[derive(Debug, Clone)]
pub struct Neighbour {
    pub label: String,
    pub temperature: f64,
    pub lambda: f64,
    pub verdicts: Vec<(String, Option<bool>)>,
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

/// The report's markdown. `seconds` is the wall time of the runs; `neighbours` the verdicts
/// one step away from the defaults in the regime map.
pub fn render(
    groups: &[Group],
    s: &Scale,
    base: &Config,
    seconds: f64,
    command: &str,
    neighbours: &[Neighbour],
) -> String {
    let c = Ctx {
        groups,
        s,
        t: base.protocol.temperature,
    };
    let mut o = String::new();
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
        s.neighbour_replicates
    );
    let mut rows = String::new();
    let verdicts = claims(&c, &mut rows);
    let mut finals: Vec<(String, Robust)> = Vec::new();
    let mut flips: Vec<(String, Vec<String>)> = Vec::new();
    for (line, (id, v)) in rows.lines().zip(&verdicts) {
        let at: Vec<Option<bool>> = neighbours
            .iter()
            .map(|n| n.verdicts.iter().find(|(i, _)| i == id).and_then(|x| x.1))
            .collect();
        let cells: Vec<String> = neighbours
            .iter()
            .zip(&at)
            .map(|(n, x)| format!("{}: {}", n.label, short(*x)))
            .collect();
        let r = Robust::of(*v, &at);
        let differ: Vec<String> = neighbours
            .iter()
            .zip(&at)
            .filter(|(_, x)| x.is_some() && *x != v)
            .map(|(n, _)| n.label.clone())
            .collect();
        flips.push((id.clone(), differ));
        let _ = writeln!(
            o,
            "{line} {} | {} |",
            if cells.is_empty() {
                "—".to_string()
            } else {
                cells.join(", ")
            },
            r.words()
        );
        finals.push((id.clone(), r));
    }
    controls_table(&mut o, &c);
    diagnosis(&mut o, &c, &finals, &flips);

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
            pm(stat(g, |x| x.analysis.r2), 2),
            pm(stat(g, drop), 3),
            sci(stat(g, |x| x.analysis.msd.map(|m| m.slope))),
            pm(stat(g, |x| Some(x.analysis.t1_per_substep)), 1),
            pm(stat(g, |x| Some(x.eccentricity_final)), 3),
            g.vanished,
        );
    }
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
    closing(&mut o, &c, &finals);
    o
}

/// What did not reproduce, and the calibration behind the default temperature.
fn closing(o: &mut String, c: &Ctx, finals: &[(String, Robust)]) {
    let s = c.s;
    let big = s.ratios[3];
    let _ = writeln!(o, "## Closing note\n");
    let ids = |f: &dyn Fn(Robust) -> bool| -> Vec<&str> {
        finals
            .iter()
            .filter(|(_, r)| f(*r))
            .map(|(id, _)| id.as_str())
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
        finals.len(),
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
    let angles = [0.0, s.angles[0], s.angles[2]];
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
            .map(|&a| {
                let g = c.get(|p| {
                    p.shape == CavityShape::Ellipse
                        && p.ratio == big
                        && !p.large_bubbles
                        && p.angle == a
                        && p.temperature == t
                });
                pm(g_stat(g, drop), 3)
            })
            .collect();
        let _ = writeln!(o, "| {t} | {} |", cells.join(" | "));
    }
    let _ = writeln!(
        o,
        "\nEvery number in this report is recomputed from the run directories by `froth paper`; rerunning the same command reuses complete runs and rewrites the report."
    );
    let _ = writeln!(
        o,
        "\nThe study's closing question (do the bubbles diffuse under the shear cycles, even where the cavity does not?) is answered apart, in `docs/open_question.md` (`froth sweep examples/open_question.toml`, then `froth effective-temperature`): it needs 100-cycle runs of the thermal control at five temperatures, which this report's runs do not hold."
    );
}

/// The claims' rows (one line each, in the order of the returned verdicts) into `o`.
fn claims(c: &Ctx, o: &mut String) -> Vec<(String, Option<bool>)> {
    let s = c.s;
    let groups = c.groups;
    let mut verdicts: Vec<(String, Option<bool>)> = Vec::new();
    let big = s.ratios[3];
    let [a0, a1, a2] = s.angles;
    // 1. Shapes round alike.
    {
        let mut cells = Vec::new();
        let mut ok = Some(true);
        for &a in &s.angles {
            let e = g_stat(c.ell(a), rate);
            let r = g_stat(c.sheared(CavityShape::Rectangle, big, false, a), rate);
            let zz = z(e, r);
            cells.push(format!(
                "{a}°: ellipse {} vs rectangle {} /MCS (z = {})",
                sci(e),
                sci(r),
                zz.map_or("—".into(), |v| format!("{v:.1}"))
            ));
            ok = match (ok, zz) {
                (Some(o), Some(v)) => Some(o && v.abs() <= Z_DIFFERENT),
                _ => None,
            };
        }
        let _ = writeln!(o, "| 1 | rectangular and elliptical cavities round alike after a transient (Fig. 2) | rates {} | {} |", cells.join("; "), record(&mut verdicts, "1", ok));
    }
    // 2. Close to exponential.
    {
        let mut cells = Vec::new();
        let mut ok = Some(true);
        let mut any = false;
        for &a in &s.angles {
            let g = c.ell(a);
            let r2 = g_stat(g, |x| x.analysis.r2);
            let d = g_stat(g, drop);
            cells.push(format!("{a}°: R² {} (ln e drop {})", pm(r2, 2), pm(d, 2)));
            if let (Some(r2), Some(d)) = (r2, d) {
                if d.mean > ROUNDS_LOG_DROP {
                    any = true;
                    ok = ok.map(|o| o && r2.mean >= 0.8);
                }
            }
        }
        let ok = if any { ok } else { Some(false) };
        let _ = writeln!(o, "| 2 | the relaxation is close to exponential (straight in ln e) | mean R² of the per-run fits, where the cavity rounds: {} (rule: R² ≥ 0.8 wherever it rounds, and it must round somewhere) | {} |", cells.join("; "), record(&mut verdicts, "2", ok));
    }
    // 3. Larger angles faster.
    {
        let r: Vec<Option<GroupStats>> = s.angles.iter().map(|&a| g_stat(c.ell(a), rate)).collect();
        let zz = z(r[2], r[0]);
        let ok = match (r[0], r[1], r[2], zz) {
            (Some(x), Some(y), Some(w), Some(zz)) => {
                Some(x.mean < y.mean && y.mean < w.mean && zz > Z_DIFFERENT)
            }
            _ => None,
        };
        let _ = writeln!(o, "| 3 | larger angles round faster (Figs. 2, 3) | rates {a0}° {}, {a1}° {}, {a2}° {} /MCS; z({a2}° vs {a0}°) = {} | {} |", sci(r[0]), sci(r[1]), sci(r[2]), zz.map_or("—".into(), |v| format!("{v:.1}")), record(&mut verdicts, "3", ok));
    }
    // 4. Larger bubbles faster.
    {
        let mut cells = Vec::new();
        let mut ok = Some(true);
        for &a in &s.angles {
            let small = g_stat(c.ell(a), rate);
            let large = g_stat(c.sheared(CavityShape::Ellipse, big, true, a), rate);
            let zz = z(large, small);
            cells.push(format!(
                "{a}°: {} sites {} vs {} sites {} (z = {})",
                s.area_small,
                sci(small),
                s.area_large,
                sci(large),
                zz.map_or("—".into(), |v| format!("{v:.1}"))
            ));
            ok = match (ok, zz) {
                (Some(o), Some(v)) => Some(o && v > Z_DIFFERENT),
                _ => None,
            };
        }
        let _ = writeln!(o, "| 4 | larger bubbles round faster, in MCS (Fig. 3) | rates /MCS: {} (rule: larger bubbles faster by > {Z_DIFFERENT} SE at every angle) | {} |", cells.join("; "), record(&mut verdicts, "4", ok));
    }
    // 5. Smaller cavities faster; small ones saturate.
    for held in [false, true] {
        let size = |r: f64| c.size(r, held);
        let (id_a, id_b, variant) = if held {
            (
                "5a held",
                "5b held",
                " — variant: the cavity held at its initial area (λ_cavity = λ_bubble)",
            )
        } else {
            ("5a", "5b", " — the study's free cavity (λ_cavity = 0)")
        };
        {
            let rates: Vec<Option<GroupStats>> =
                s.ratios.iter().map(|&r| g_stat(size(r), rate)).collect();
            let taus: Vec<Option<GroupStats>> =
                s.ratios.iter().map(|&r| g_stat(size(r), tau)).collect();
            // The smallest cavity with at least two replicates to compare (small ones can vanish).
            let first = (0..rates.len())
                .find(|&i| rates[i].is_some_and(|g| g.n > 1))
                .unwrap_or(0);
            let zz = z(rates[first], rates[3]);
            let z_tau = z(taus[3], taus[first]);
            let ok = zz.map(|v| {
                v > Z_DIFFERENT
                    && rates
                        .windows(2)
                        .all(|w| z(w[1], w[0]).is_none_or(|v| v <= Z_DIFFERENT))
            });
            let cells: Vec<String> = s
                .ratios
                .iter()
                .zip(rates.iter().zip(&taus))
                .map(|(r, (ra, ta))| {
                    format!("ratio {r}: rate {}, τ_c {} MCS", sci(*ra), pm(*ta, 0))
                })
                .collect();
            let _ = writeln!(o, "| {id_a} | smaller cavities round faster (Figs. 4, 5){variant} | {}; z(ratio {} vs {}) = {}; the same comparison of τ_c over the runs that have one (a selection: runs whose e did not decay drop out) gives z = {} (rule, on rates: the smallest cavity with two replicates or more faster than the largest by > {Z_DIFFERENT} SE, and no cavity significantly faster than the next smaller one) | {} |", cells.join("; "), s.ratios[first], s.ratios[3], zz.map_or("—".into(), |v| format!("{v:.1}")), z_tau.map_or("—".into(), |v| format!("{v:.1}")), record(&mut verdicts, id_a, ok));
            // (runs, runs whose fit window was closed by saturation or the noise floor) per ratio.
            let saturated = |r: f64| {
                size(r).map(|g| {
                    let k = g
                        .runs
                        .iter()
                        .filter(|x| {
                            matches!(
                                x.summary.analysis.relaxation_half_cycle.ended_by,
                                Some(crate::fit::EndRule::Saturation)
                                    | Some(crate::fit::EndRule::NoiseFloor)
                            )
                        })
                        .count();
                    (g.runs.len(), k)
                })
            };
            let sat: Vec<String> = s
                .ratios
                .iter()
                .map(|&r| {
                    let (n, k) = saturated(r).unwrap_or((0, 0));
                    format!("ratio {r}: {k}/{n}")
                })
                .collect();
            let frac = |r: f64| saturated(r).map(|(n, k)| k as f64 / n.max(1) as f64);
            let ok = match (frac(s.ratios[0]), frac(s.ratios[3])) {
                (Some(x), Some(y)) => Some(x >= 0.5 && x > y),
                _ => None,
            };
            let gone: Vec<String> = s
                .ratios
                .iter()
                .map(|&r| {
                    let g = size(r);
                    let (n, k) = g.map_or((0, 0), |g| (g.runs.len() + g.vanished, g.vanished));
                    format!("ratio {r}: {k}/{n}")
                })
                .collect();
            let _ = writeln!(o, "| {id_b} | the relaxation of small cavities slows down and saturates (Fig. 4){variant} | runs whose fit window was closed by saturation or the noise floor: {} (rule: at least half of the smallest cavity's runs, more than the largest's); runs whose cavity disappeared altogether (the bubbles absorbed it; such runs enter no fit or mean): {} | {} |", sat.join(", "), gone.join(", "), record(&mut verdicts, id_b, ok));
        }
    }
    let size = |r: f64| c.size(r, false);
    // 6. Half vs integer cycles.
    {
        let mut cells = Vec::new();
        let mut ok = Some(true);
        let mut compared = 0;
        for &r in &s.ratios {
            let g = size(r);
            let h = g_stat(g, |x| x.analysis.relaxation_half_cycle.rate_per_mcs);
            let i = g_stat(g, |x| x.analysis.relaxation_integer_cycle.rate_per_mcs);
            let zz = z(h, i);
            cells.push(format!(
                "ratio {r}: {} vs {} (z = {})",
                sci(h),
                sci(i),
                zz.map_or("—".into(), |v| format!("{v:.1}"))
            ));
            compared += usize::from(zz.is_some());
            if let Some(v) = zz {
                ok = ok.map(|o| o && v.abs() <= Z_DIFFERENT);
            }
        }
        // Points without two replicates to compare are left out; two compared points at least.
        let ok = if compared >= 2 { ok } else { None };
        let _ = writeln!(o, "| 6 | fits on half-cycle and on integer-cycle points agree (Fig. 5) | rates /MCS, half vs integer: {} (both fits use the same runs, so agreement is expected and the test is weak) | {} |", cells.join("; "), record(&mut verdicts, "6", ok));
    }
    // 7. COM wanders more when small; no significant diffusion.
    {
        let mx: Vec<Option<GroupStats>> = s
            .ratios
            .iter()
            .map(|&r| {
                g_stat(size(r), |x| {
                    x.analysis.msd.map(|m| m.max_squared_displacement)
                })
            })
            .collect();
        let zz = z(mx[0], mx[3]);
        let ok = zz.map(|v| v > Z_DIFFERENT);
        let cells: Vec<String> = s
            .ratios
            .iter()
            .zip(&mx)
            .map(|(r, m)| format!("ratio {r}: {}", pm(*m, 1)))
            .collect();
        let _ = writeln!(o, "| 7a | the smaller the cavity, the more its centre of mass moves (Fig. 6) | largest (R_CM − R₀)² along the run, sites²: {}; z(ratio {} vs {}) = {} | {} |", cells.join("; "), s.ratios[0], s.ratios[3], zz.map_or("—".into(), |v| format!("{v:.1}")), record(&mut verdicts, "7a", ok));
        let mut cells = Vec::new();
        let mut ok = Some(true);
        let mut groups_d: Vec<(String, Option<&Group>)> = s
            .ratios
            .iter()
            .map(|&r| (format!("ratio {r}, {a0}°"), size(r)))
            .collect();
        groups_d.extend(
            [a1, a2]
                .iter()
                .map(|&a| (format!("ratio {big}, {a}°"), c.ell(a))),
        );
        for (label, g) in groups_d {
            let d = g_stat(g, |x| x.analysis.msd.map(|m| m.slope));
            let sig = d.map(|d| d.n > 1 && d.mean / d.stderr > Z_DIFFERENT);
            cells.push(format!(
                "{label}: {} sites²/MCS{}",
                sci(d),
                if sig == Some(true) {
                    " (significant)"
                } else {
                    ""
                }
            ));
            ok = match (ok, sig) {
                (Some(o), Some(v)) => Some(o && !v),
                _ => None,
            };
        }
        let _ = writeln!(o, "| 7b | no significant diffusion of the cavity, at any size or angle (Figs. 7, 8) | slope of (R_CM − R₀)² against MCS: {} (rule: no slope above 0 by > {Z_DIFFERENT} SE) | {} |", cells.join("; "), record(&mut verdicts, "7b", ok));
    }
    // 8. Controls.
    {
        let base =
            |p: &Point| p.shape == CavityShape::Ellipse && p.ratio == big && !p.large_bubbles;
        let t = c.t;
        let thermal = g_stat(
            c.get(|p| base(p) && p.angle == 0.0 && p.temperature == t),
            drop,
        );
        let neither = g_stat(
            c.get(|p| base(p) && p.angle == 0.0 && p.temperature == 0.0),
            drop,
        );
        let both = g_stat(c.ell(a2), drop);
        let mut cells = vec![
            format!("thermal only (T = {t}): {}", pm(thermal, 3)),
            format!("neither: {}", pm(neither, 3)),
        ];
        let mut ok = thermal.map(|x| x.mean <= ROUNDS_LOG_DROP);
        for &a in &s.shear_only_angles {
            let d = g_stat(
                c.get(|p| base(p) && p.angle == a && p.temperature == 0.0),
                drop,
            );
            cells.push(format!("shear only {a}°: {}", pm(d, 3)));
            ok = match (ok, d) {
                (Some(o), Some(d)) => Some(o && d.mean <= ROUNDS_LOG_DROP),
                _ => None,
            };
        }
        cells.push(format!("both ({a2}°, T = {t}): {}", pm(both, 3)));
        let ok = match (ok, both) {
            (Some(o), Some(b)) => Some(o && b.mean > ROUNDS_LOG_DROP),
            _ => None,
        };
        let _ = writeln!(o, "| 8 | neither temperature nor shear alone rounds the cavity; both together do (Summary) | ln e drop after the transient: {} (rule: controls ≤ {ROUNDS_LOG_DROP}, combined > {ROUNDS_LOG_DROP}) | {} |", cells.join("; "), record(&mut verdicts, "8", ok));
    }
    // 9. Bubbles stay whole.
    {
        let runs: Vec<&Summary> = groups
            .iter()
            .flat_map(|g| g.runs.iter().map(|r| &r.summary))
            .collect();
        let frag = runs
            .iter()
            .map(|r| r.bubbles_fragmented_final)
            .max()
            .unwrap_or(0);
        let fragmented_runs = runs
            .iter()
            .filter(|r| r.bubbles_fragmented_final > 0)
            .count();
        let areas = GroupStats::of(groups.iter().flat_map(|g| {
            let target = f64::from(if g.point.large_bubbles {
                s.area_large
            } else {
                s.area_small
            });
            g.runs
                .iter()
                .map(move |r| r.summary.analysis.mean_bubble_area_final / target)
        }));
        let _ = writeln!(o, "| 9 | bubbles stay whole, areas near target (model requirement) | {} runs; runs ending with a fragmented bubble: {fragmented_runs}, at most {frag} bubble(s); mean bubble area / target area at the end {} | {} |", runs.len(), pm(areas, 3), record(&mut verdicts, "9", Some(fragmented_runs * 20 <= runs.len())));
    }
    verdicts
}

/// The claims' verdicts for `groups` run at the defaults `base` (at a neighbour, say).
pub fn verdicts(groups: &[Group], s: &Scale, base: &Config) -> Vec<(String, Option<bool>)> {
    let c = Ctx {
        groups,
        s,
        t: base.protocol.temperature,
    };
    claims(&c, &mut String::new())
}

/// ln e lost during the transient (from MCS 0 to the end of the first `skip` cycles).
fn transient_drop(r: &super::data::RunData, end_mcs: f64) -> Option<f64> {
    let first = r.half.first()?;
    let end = r.half.iter().find(|p| p.0 >= end_mcs)?;
    (first.1 > 0.0 && end.1 > 0.0).then(|| first.1.ln() - end.1.ln())
}

fn z_text(z: Option<f64>) -> String {
    z.map_or("—".into(), |v| format!("{v:.1}"))
}

/// The default run's rounding beside both controls, at every angle.
fn controls_table(o: &mut String, c: &Ctx) {
    let big = c.s.ratios[3];
    let t = c.t;
    let base = |p: &Point| p.shape == CavityShape::Ellipse && p.ratio == big && !p.large_bubbles;
    let thermal = g_stat(
        c.get(|p| base(p) && p.angle == 0.0 && p.temperature == t),
        drop,
    );
    let _ = writeln!(
        o,
        "\n## Shear and temperature against either alone\n\nThe ln e drop after the transient (mean ± SE over seeds) of the elliptical cavity of ratio {big} at the defaults (T = {t}), beside the thermal-only control (same T, no shear) and the shear-only control (T = 0, same angle). The separation is shear + temperature minus the larger control over their combined standard error; together they *beat both* when it exceeds {Z_DIFFERENT} and the cavity rounds (drop > {ROUNDS_LOG_DROP}).\n\n| angle | shear + temperature | thermal only | shear only | separation (SE) | beats both |\n|---|---|---|---|---|---|"
    );
    for &a in &c.s.angles {
        let both = g_stat(c.ell(a), drop);
        let shear = g_stat(
            c.get(|p| base(p) && p.angle == a && p.temperature == 0.0),
            drop,
        );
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
fn diagnosis(
    o: &mut String,
    c: &Ctx,
    finals: &[(String, Robust)],
    flips: &[(String, Vec<String>)],
) {
    let s = c.s;
    let big = s.ratios[3];
    let bad: Vec<&(String, Robust)> = finals
        .iter()
        .filter(|(_, r)| matches!(r, Robust::Fragile | Robust::DoesNot(_)))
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
    let skip_mcs = c
        .groups
        .iter()
        .flat_map(|g| g.runs.first())
        .next()
        .map_or(800.0, |r| {
            let per_cycle = r.summary.mcs as f64 / r.summary.cycles.max(1) as f64;
            per_cycle * 1.0
        });
    for (id, r) in bad {
        let why = match id.as_str() {
            "1" => {
                let mut rate_diff = Vec::new();
                let mut trans_diff = Vec::new();
                let mut cells = Vec::new();
                for &a in &s.angles {
                    let e = c.ell(a);
                    let q = c.sheared(CavityShape::Rectangle, big, false, a);
                    let zr = z(g_stat(e, rate), g_stat(q, rate));
                    let te = e.and_then(|g| {
                        GroupStats::of(g.runs.iter().filter_map(|r| transient_drop(r, skip_mcs)))
                    });
                    let tq = q.and_then(|g| {
                        GroupStats::of(g.runs.iter().filter_map(|r| transient_drop(r, skip_mcs)))
                    });
                    let zt = z(te, tq);
                    if zr.is_some_and(|v| v.abs() > Z_DIFFERENT) {
                        rate_diff.push(format!("{a}°"));
                    }
                    if zt.is_some_and(|v| v.abs() > Z_DIFFERENT) {
                        trans_diff.push(format!("{a}°"));
                    }
                    cells.push(format!(
                        "{a}°: rate z = {}, transient ln e drop ellipse {} vs rectangle {} (z = {})",
                        z_text(zr),
                        pm(te, 3),
                        pm(tq, 3),
                        z_text(zt)
                    ));
                }
                format!(
                    "the shapes differ in the rate after the transient at {} and in the transient itself at {}. {}.",
                    if rate_diff.is_empty() { "no angle".into() } else { rate_diff.join(", ") },
                    if trans_diff.is_empty() { "no angle".into() } else { trans_diff.join(", ") },
                    cells.join("; ")
                )
            }
            "2" => {
                let cells: Vec<String> = s
                    .angles
                    .iter()
                    .map(|&a| {
                        let g = c.ell(a);
                        let sat = g.map_or(0, |g| {
                            g.runs
                                .iter()
                                .filter(|x| {
                                    matches!(
                                        x.summary.analysis.relaxation_half_cycle.ended_by,
                                        Some(crate::fit::EndRule::Saturation)
                                            | Some(crate::fit::EndRule::NoiseFloor)
                                    )
                                })
                                .count()
                        });
                        format!(
                            "{a}°: R² {}, ln e drop {}, fit windows closed early (saturation or noise floor) in {sat} of {} runs",
                            pm(g_stat(g, |x| x.analysis.r2), 2),
                            pm(g_stat(g, drop), 3),
                            g.map_or(0, |g| g.runs.len())
                        )
                    })
                    .collect();
                let low: Vec<String> = s
                    .angles
                    .iter()
                    .filter(|&&a| {
                        let g = c.ell(a);
                        g_stat(g, drop).is_some_and(|d| d.mean > ROUNDS_LOG_DROP)
                            && g_stat(g, |x| x.analysis.r2).is_some_and(|r| r.mean < 0.8)
                    })
                    .map(|a| format!("{a}°"))
                    .collect();
                let rounds = s
                    .angles
                    .iter()
                    .any(|&a| g_stat(c.ell(a), drop).is_some_and(|d| d.mean > ROUNDS_LOG_DROP));
                format!(
                    "{}. {}.",
                    if !rounds {
                        "the cavity rounds (drop > the threshold) at no angle, so there is no decay to call exponential".to_string()
                    } else if low.is_empty() {
                        "R² is at least 0.8 wherever the cavity rounds".to_string()
                    } else {
                        format!(
                            "where the cavity rounds, R² falls below 0.8 at {}",
                            low.join(", ")
                        )
                    },
                    cells.join("; ")
                )
            }
            "4" => {
                let cells: Vec<String> = s
                    .angles
                    .iter()
                    .map(|&a| {
                        let small = c.ell(a);
                        let large = c.sheared(CavityShape::Ellipse, big, true, a);
                        format!(
                            "{a}°: ln e drop {} sites {} vs {} sites {}; T1 pairs per sub-step {} vs {}",
                            s.area_small,
                            pm(g_stat(small, drop), 3),
                            s.area_large,
                            pm(g_stat(large, drop), 3),
                            pm(g_stat(small, |x| Some(x.analysis.t1_per_substep)), 1),
                            pm(g_stat(large, |x| Some(x.analysis.t1_per_substep)), 1)
                        )
                    })
                    .collect();
                let fewer = s.angles.iter().all(|&a| {
                    let t1 = |g| g_stat(g, |x: &Summary| Some(x.analysis.t1_per_substep));
                    match (
                        t1(c.ell(a)),
                        t1(c.sheared(CavityShape::Ellipse, big, true, a)),
                    ) {
                        (Some(x), Some(y)) => y.mean < x.mean,
                        _ => false,
                    }
                });
                format!(
                    "{}. {}.",
                    if fewer {
                        "at every angle the larger bubbles rearrange less (fewer T1 pairs per sub-step), and their cavity rounds no faster"
                    } else {
                        "the T1 counts do not order with bubble size at every angle"
                    },
                    cells.join("; ")
                )
            }
            "5a" | "5b" | "5a held" | "5b held" => {
                let held = id.ends_with("held");
                let cells: Vec<String> = s
                    .ratios
                    .iter()
                    .map(|&r| {
                        let g = c.size(r, held);
                        format!(
                            "ratio {r}: {} runs with a cavity, {} vanished, ln e drop {}",
                            g.map_or(0, |g| g.runs.len()),
                            g.map_or(0, |g| g.vanished),
                            pm(g_stat(g, drop), 3)
                        )
                    })
                    .collect();
                let vanished: usize = s
                    .ratios
                    .iter()
                    .map(|&r| c.size(r, held).map_or(0, |g| g.vanished))
                    .sum();
                format!(
                    "{}. {}.",
                    if vanished > 0 {
                        format!("{vanished} cavities vanished (absorbed by the bubbles) and enter no mean; the runs that remain decide the comparison")
                    } else {
                        "no cavity vanished, so the verdict stands on the measured rates and fit windows themselves".to_string()
                    },
                    cells.join("; ")
                )
            }
            "7a" | "7b" => {
                let cells: Vec<String> = s
                    .ratios
                    .iter()
                    .map(|&r| {
                        let g = c.size(r, false);
                        format!(
                            "ratio {r}: {} runs, largest (R_CM − R₀)² {}, slope {} sites²/MCS",
                            g.map_or(0, |g| g.runs.len()),
                            pm(
                                g_stat(g, |x| x.analysis.msd.map(|m| m.max_squared_displacement)),
                                1
                            ),
                            sci(g_stat(g, |x| x.analysis.msd.map(|m| m.slope)))
                        )
                    })
                    .collect();
                let sig: Vec<String> = s
                    .ratios
                    .iter()
                    .filter(|&&r| {
                        g_stat(c.size(r, false), |x| x.analysis.msd.map(|m| m.slope))
                            .is_some_and(|d| d.n > 1 && d.mean / d.stderr > Z_DIFFERENT)
                    })
                    .map(|r| format!("ratio {r}"))
                    .collect();
                format!(
                    "runs whose cavity vanished are left out; the slope of (R_CM − R₀)² is above 0 by more than {Z_DIFFERENT} SE at {} (at 9°). {}.",
                    if sig.is_empty() { "no size".to_string() } else { sig.join(", ") },
                    cells.join("; ")
                )
            }
            "3" => {
                let r: Vec<Option<GroupStats>> =
                    s.angles.iter().map(|&a| g_stat(c.ell(a), rate)).collect();
                let steps: Vec<String> = s
                    .angles
                    .windows(2)
                    .zip(r.windows(2))
                    .map(|(a, w)| format!("{}° → {}°: z = {}", a[0], a[1], z_text(z(w[1], w[0]))))
                    .collect();
                let cells: Vec<String> = s
                    .angles
                    .iter()
                    .zip(&r)
                    .map(|(a, g)| {
                        format!(
                            "{a}°: rate {} /MCS, ln e drop {}",
                            sci(*g),
                            pm(g_stat(c.ell(*a), drop), 3)
                        )
                    })
                    .collect();
                format!(
                    "the rate must grow from angle to angle and the largest beat the smallest by more than {Z_DIFFERENT} SE; measured steps {}. {}.",
                    steps.join(", "),
                    cells.join("; ")
                )
            }
            "8" => {
                let base = |p: &Point| {
                    p.shape == CavityShape::Ellipse && p.ratio == big && !p.large_bubbles
                };
                let t = c.t;
                let mut parts = Vec::new();
                let thermal = g_stat(
                    c.get(|p| base(p) && p.angle == 0.0 && p.temperature == t),
                    drop,
                );
                if thermal.is_some_and(|x| x.mean > ROUNDS_LOG_DROP) {
                    parts.push(format!("temperature alone rounds ({})", pm(thermal, 3)));
                }
                for &a in &s.shear_only_angles {
                    let d = g_stat(
                        c.get(|p| base(p) && p.angle == a && p.temperature == 0.0),
                        drop,
                    );
                    if d.is_some_and(|x| x.mean > ROUNDS_LOG_DROP) {
                        parts.push(format!("shear alone rounds at {a}° ({})", pm(d, 3)));
                    }
                }
                let both = g_stat(c.ell(s.angles[2]), drop);
                if both.is_some_and(|x| x.mean <= ROUNDS_LOG_DROP) {
                    parts.push(format!(
                        "shear and temperature together do not round at {}° ({})",
                        s.angles[2],
                        pm(both, 3)
                    ));
                }
                format!("{}; the table of shear and temperature against either alone above gives each angle.", if parts.is_empty() { "every part holds at the defaults".to_string() } else { parts.join("; ") })
            }
            _ => "the row above gives the numbers the rule was applied to.".to_string(),
        };
        let away = flips
            .iter()
            .find(|(i, _)| i == id)
            .map(|(_, v)| v.clone())
            .unwrap_or_default();
        let status = match r {
            Robust::Fragile => format!(
                "fragile: reproduces at the defaults, not at {}",
                away.join(", ")
            ),
            Robust::DoesNot(true) => format!(
                "does not reproduce at the defaults; does at {}",
                away.join(", ")
            ),
            _ => "does not reproduce".to_string(),
        };
        let _ = writeln!(o, "- **Claim {id}** ({status}): {why}");
    }
    let _ = writeln!(o);
}
