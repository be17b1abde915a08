//! The criterion that picks the default (T, λ) from the map: a pure function of the table, so
//! the choice is tested on small synthetic tables and stated in the report as it is computed.
//!
//! A candidate is a (start, T > 0, λ) at an angle θ, with three cells: shear + temperature
//! (T, θ), the thermal-only control (T, no shear) and the shear-only control (T = 0, θ). It
//! qualifies when
//! 1. each of the three cells has at least `min_runs` runs with a surviving cavity;
//! 2. neither control rounds: the mean ln e drop of each is ≤ `rounds_log_drop`;
//! 3. shear + temperature rounds: its mean ln e drop is > `rounds_log_drop`;
//! 4. no run of the three ended with a fragmented bubble or failed to start;
//! 5. in each of the three, mean bubble area / target is within `area_tolerance` of 1;
//! 6. the separation — shear + temperature minus the larger control, in combined standard
//!    errors — is > `min_separation`.
//!
//! Of the qualifying candidates the largest separation wins; ties (equal to 1e-9, or both
//! infinite) go to the smaller T (the study wants a temperature as small as will do), then to
//! the larger λ (stiffer areas), then to the hexagonal start. The angles are tried from the
//! smallest: the first angle with a qualifying candidate gives the defaults, and every angle
//! before it is reported with its best candidate and the rules it breaks.

use super::table::{find, start_name, Cell, MapPoint};
use crate::config::Arrangement;

/// The thresholds of the rules above.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Criterion {
    pub min_runs: usize,
    pub rounds_log_drop: f64,
    pub area_tolerance: f64,
    pub min_separation: f64,
}

impl Criterion {
    /// The full map's: the report's thresholds, 6 seeds.
    pub fn full() -> Self {
        Self {
            min_runs: 6,
            rounds_log_drop: super::thresholds::ROUNDS_LOG_DROP,
            area_tolerance: 0.03,
            min_separation: super::thresholds::Z_DIFFERENT,
        }
    }
}

/// Why a candidate does not qualify.
#[derive(Debug, Clone, PartialEq)]
pub enum Shortfall {
    TooFewRuns { cell: &'static str, runs: usize },
    ThermalRounds { drop: f64 },
    ShearRounds { drop: f64 },
    DoesNotRound { drop: f64 },
    Fragmented { cell: &'static str, runs: usize },
    FailedStart { cell: &'static str, runs: usize },
    AreaOff { cell: &'static str, ratio: f64 },
    SeparationTooSmall { z: f64 },
}

impl std::fmt::Display for Shortfall {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::TooFewRuns { cell, runs } => {
                write!(f, "{cell}: only {runs} run(s) with a cavity")
            }
            Self::ThermalRounds { drop } => {
                write!(f, "the thermal-only control rounds (ln e drop {drop:.3})")
            }
            Self::ShearRounds { drop } => {
                write!(f, "the shear-only control rounds (ln e drop {drop:.3})")
            }
            Self::DoesNotRound { drop } => {
                write!(
                    f,
                    "shear + temperature does not round (ln e drop {drop:.3})"
                )
            }
            Self::Fragmented { cell, runs } => {
                write!(f, "{cell}: {runs} run(s) end with a fragmented bubble")
            }
            Self::FailedStart { cell, runs } => {
                write!(
                    f,
                    "{cell}: {runs} run(s) could not start (initial foam rejected)"
                )
            }
            Self::AreaOff { cell, ratio } => {
                write!(f, "{cell}: mean bubble area / target {ratio:.3}")
            }
            Self::SeparationTooSmall { z } => write!(f, "separation only {z:.1} SE"),
        }
    }
}

/// One candidate, measured and judged.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    pub start: Arrangement,
    pub temperature: f64,
    pub lambda: f64,
    pub angle: f64,
    /// Mean ln e drop of shear + temperature, thermal only, shear only (NaN where missing).
    pub both: f64,
    pub thermal: f64,
    pub shear: f64,
    /// (shear + temperature − larger control) / combined SE; NaN where it cannot be formed.
    pub separation: f64,
    pub shortfalls: Vec<Shortfall>,
}

impl Candidate {
    pub fn qualifies(&self) -> bool {
        self.shortfalls.is_empty()
    }

    pub fn label(&self) -> String {
        format!(
            "{} start, T = {}, λ = {}, {}°",
            start_name(self.start),
            self.temperature,
            self.lambda,
            self.angle
        )
    }
}

/// The decision at one angle.
#[derive(Debug, Clone, PartialEq)]
pub struct AngleDecision {
    pub angle: f64,
    /// The winner, if any candidate qualifies.
    pub chosen: Option<Candidate>,
    /// When none does: the candidate of largest separation (then fewest shortfalls).
    pub best_failing: Option<Candidate>,
    /// Every candidate, best first.
    pub candidates: Vec<Candidate>,
}

/// The whole decision: every angle tried, and the pick.
#[derive(Debug, Clone, PartialEq)]
pub struct Decision {
    pub angles: Vec<AngleDecision>,
}

impl Decision {
    /// The chosen candidate at the smallest angle that has one.
    pub fn pick(&self) -> Option<&Candidate> {
        self.angles.iter().find_map(|a| a.chosen.as_ref())
    }
}

fn mean(c: Option<&Cell>) -> f64 {
    c.and_then(|c| c.drop).map_or(f64::NAN, |g| g.mean)
}

/// Judges the candidate (start, T, λ) at `angle`.
pub fn judge(
    cells: &[Cell],
    crit: &Criterion,
    start: Arrangement,
    temperature: f64,
    lambda: f64,
    angle: f64,
) -> Candidate {
    let p = MapPoint {
        start,
        lambda,
        temperature,
        angle,
    };
    let both = find(cells, p);
    let thermal = find(cells, p.with(temperature, 0.0));
    let shear = find(cells, p.with(0.0, angle));
    let mut shortfalls = Vec::new();
    let named = [
        ("shear + temperature", both),
        ("thermal only", thermal),
        ("shear only", shear),
    ];
    for (name, c) in named {
        let runs = c.and_then(|c| c.drop).map_or(0, |g| g.n);
        if runs < crit.min_runs {
            shortfalls.push(Shortfall::TooFewRuns { cell: name, runs });
        }
    }
    let (m_both, m_thermal, m_shear) = (mean(both), mean(thermal), mean(shear));
    if m_thermal > crit.rounds_log_drop {
        shortfalls.push(Shortfall::ThermalRounds { drop: m_thermal });
    }
    if m_shear > crit.rounds_log_drop {
        shortfalls.push(Shortfall::ShearRounds { drop: m_shear });
    }
    if m_both <= crit.rounds_log_drop {
        shortfalls.push(Shortfall::DoesNotRound { drop: m_both });
    }
    for (name, c) in named {
        let Some(c) = c else { continue };
        if c.fragmented_runs > 0 {
            shortfalls.push(Shortfall::Fragmented {
                cell: name,
                runs: c.fragmented_runs,
            });
        }
        if c.failed_runs > 0 {
            shortfalls.push(Shortfall::FailedStart {
                cell: name,
                runs: c.failed_runs,
            });
        }
        if let Some(a) = c.area_mean {
            if (a.mean - 1.0).abs() > crit.area_tolerance {
                shortfalls.push(Shortfall::AreaOff {
                    cell: name,
                    ratio: a.mean,
                });
            }
        }
    }
    let separation = separation(both, thermal, shear);
    if separation.is_nan() || separation <= crit.min_separation {
        shortfalls.push(Shortfall::SeparationTooSmall { z: separation });
    }
    Candidate {
        start,
        temperature,
        lambda,
        angle,
        both: m_both,
        thermal: m_thermal,
        shear: m_shear,
        separation,
        shortfalls,
    }
}

/// (shear + temperature − the larger-mean control) / their combined standard error. A zero
/// combined error gives ±∞ (or 0 for equal means); a missing cell or a single run, NaN.
pub fn separation(both: Option<&Cell>, thermal: Option<&Cell>, shear: Option<&Cell>) -> f64 {
    let g = |c: Option<&Cell>| c.and_then(|c| c.drop);
    let (Some(b), Some(t), Some(s)) = (g(both), g(thermal), g(shear)) else {
        return f64::NAN;
    };
    let ctrl = if t.mean >= s.mean { t } else { s };
    let se = (b.stderr.powi(2) + ctrl.stderr.powi(2)).sqrt();
    let diff = b.mean - ctrl.mean;
    if se.is_nan() {
        f64::NAN
    } else if se == 0.0 {
        if diff == 0.0 {
            0.0
        } else {
            diff.signum() * f64::INFINITY
        }
    } else {
        diff / se
    }
}

/// Orders candidates best first: larger separation (NaN last), then the tie rules.
fn better(a: &Candidate, b: &Candidate) -> std::cmp::Ordering {
    use std::cmp::Ordering::*;
    let key = |c: &Candidate| {
        if c.separation.is_nan() {
            f64::NEG_INFINITY
        } else {
            c.separation
        }
    };
    let (x, y) = (key(a), key(b));
    let tie = x == y || (x - y).abs() <= 1e-9;
    if !tie {
        return y.partial_cmp(&x).unwrap_or(Equal);
    }
    a.temperature
        .total_cmp(&b.temperature)
        .then(b.lambda.total_cmp(&a.lambda))
        .then((a.start != Arrangement::Hexagonal).cmp(&(b.start != Arrangement::Hexagonal)))
}

/// Every candidate the table can form at `angle`: each (start, T > 0, λ) of a cell there.
pub fn candidates(cells: &[Cell], crit: &Criterion, angle: f64) -> Vec<Candidate> {
    let mut keys: Vec<(Arrangement, f64, f64)> = Vec::new();
    for c in cells {
        let p = c.point;
        if p.angle == angle && p.temperature > 0.0 {
            let k = (p.start, p.temperature, p.lambda);
            if !keys.contains(&k) {
                keys.push(k);
            }
        }
    }
    let mut v: Vec<Candidate> = keys
        .into_iter()
        .map(|(s, t, l)| judge(cells, crit, s, t, l, angle))
        .collect();
    v.sort_by(better);
    v
}

/// Applies the criterion at each angle, smallest first.
pub fn decide(cells: &[Cell], crit: &Criterion, angles: &[f64]) -> Decision {
    let mut sorted = angles.to_vec();
    sorted.sort_by(f64::total_cmp);
    let angles = sorted
        .into_iter()
        .map(|angle| {
            let all = candidates(cells, crit, angle);
            let chosen = all.iter().find(|c| c.qualifies()).cloned();
            let best_failing = if chosen.is_none() {
                all.iter()
                    .filter(|c| !c.separation.is_nan())
                    .min_by(|a, b| better(a, b).then(a.shortfalls.len().cmp(&b.shortfalls.len())))
                    .or(all.first())
                    .cloned()
            } else {
                None
            };
            AngleDecision {
                angle,
                chosen,
                best_failing,
                candidates: all,
            }
        })
        .collect();
    Decision { angles }
}

/// `regime_candidates.csv`: every candidate at every angle, as judged, best first per angle.
pub fn csv(d: &Decision) -> crate::error::Result<Vec<u8>> {
    // NaN (no data) is an empty field; an infinite separation (zero errors) is written out.
    let num = |x: f64| {
        if x.is_nan() {
            String::new()
        } else {
            format!("{x}")
        }
    };
    let header = [
        "angle_deg",
        "rank",
        "start",
        "temperature",
        "lambda",
        "drop_shear_and_temperature",
        "drop_thermal_only",
        "drop_shear_only",
        "separation_se",
        "qualifies",
        "chosen",
        "shortfalls",
    ];
    let mut rows = Vec::new();
    for a in &d.angles {
        for (rank, c) in a.candidates.iter().enumerate() {
            let chosen = a.chosen.as_ref() == Some(c);
            rows.push(vec![
                format!("{}", a.angle),
                (rank + 1).to_string(),
                start_name(c.start).to_string(),
                format!("{}", c.temperature),
                format!("{}", c.lambda),
                num(c.both),
                num(c.thermal),
                num(c.shear),
                num(c.separation),
                c.qualifies().to_string(),
                chosen.to_string(),
                c.shortfalls
                    .iter()
                    .map(|s| s.to_string())
                    .collect::<Vec<_>>()
                    .join("; "),
            ]);
        }
    }
    crate::io::csv_records(&header, &rows)
}
