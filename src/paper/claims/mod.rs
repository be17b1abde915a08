//! The study's claims, each one definition: what the study says, what is measured, the rule
//! that turns the measure into a verdict and, where it does not reproduce, the measured
//! reason. `reproduction.md` (`super::report`) lays them out; the verdicts at the neighbours of
//! the defaults are the same rules applied to other runs, with no markdown in between.
//!
//! One file per claim (or per pair of claims that share their runs): `shapes` (1),
//! `exponential` (2), `angles` (3), `bubbles` (4), `sizes` (5a, 5b, free and held cavity),
//! `cycles` (6), `centre` (7a, 7b), `controls` (8), `whole` (9).

mod angles;
mod bubbles;
mod centre;
mod controls;
mod cycles;
mod exponential;
mod shapes;
mod sizes;
mod whole;

use super::data::{stat, Group, RunData};
use super::plan::{Point, Scale};
use crate::config::{CavityShape, Config};
use crate::experiment::Summary;
use crate::fit::EndRule;
use crate::regime::thresholds::Z_DIFFERENT;
use crate::sweep::GroupStats;

/// One claim of the study.
pub trait Claim {
    /// Its number in the report ("1", "5a held").
    fn id(&self) -> &'static str;
    /// What the study says (the table's second column).
    fn statement(&self) -> String;
    /// What the runs measured, with the rule applied to it (the third column, one line).
    fn measured(&self, c: &Ctx) -> String;
    /// The rule's verdict: `None` where the runs lack the data.
    fn verdict(&self, c: &Ctx) -> Option<bool>;
    /// Why it does not reproduce, from the same runs (the closing list of failures).
    fn diagnosis(&self, _c: &Ctx) -> String {
        "the row above gives the numbers the rule was applied to.".to_string()
    }
}

/// Every claim, in the report's order.
pub fn all() -> Vec<Box<dyn Claim>> {
    vec![
        Box::new(shapes::ShapesAlike),
        Box::new(exponential::Exponential),
        Box::new(angles::LargerAnglesFaster),
        Box::new(bubbles::LargerBubblesFaster),
        Box::new(sizes::SmallerFaster { held: false }),
        Box::new(sizes::SmallSaturate { held: false }),
        Box::new(sizes::SmallerFaster { held: true }),
        Box::new(sizes::SmallSaturate { held: true }),
        Box::new(cycles::HalfAndIntegerAgree),
        Box::new(centre::SmallerWanders),
        Box::new(centre::NoDiffusion),
        Box::new(controls::NeitherAlone),
        Box::new(whole::BubblesWhole),
    ]
}

/// The runs a claim is judged on: the groups of one set of defaults.
pub struct Ctx<'a> {
    pub groups: &'a [Group],
    pub s: &'a Scale,
    /// The default temperature of the sheared runs.
    pub t: f64,
}

impl<'a> Ctx<'a> {
    pub fn new(groups: &'a [Group], s: &'a Scale, base: &Config) -> Self {
        Self {
            groups,
            s,
            t: base.protocol.temperature,
        }
    }
    /// The first group with runs whose point passes `f` (the held-cavity variant never).
    pub fn get(&self, f: impl Fn(&Point) -> bool) -> Option<&'a Group> {
        self.groups
            .iter()
            .find(|g| !g.point.hold_cavity && f(&g.point) && !g.runs.is_empty())
    }
    /// The elliptical cavity of `ratio` at the smallest angle, free or held at its area.
    pub fn size(&self, ratio: f64, held: bool) -> Option<&'a Group> {
        let (t, a) = (self.t, self.s.smallest_angle());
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
    /// A sheared point at the default temperature.
    pub fn sheared(
        &self,
        shape: CavityShape,
        ratio: f64,
        large: bool,
        angle: f64,
    ) -> Option<&'a Group> {
        let t = self.t;
        self.get(|p| {
            p.shape == shape
                && p.ratio == ratio
                && p.large_bubbles == large
                && p.angle == angle
                && p.temperature == t
        })
    }
    /// The largest elliptical cavity among small bubbles at `angle` and `temperature`: the
    /// defaults (θ, T), the thermal-only control (0°, T), the shear-only one (θ, 0), neither
    /// (0°, 0) and the calibration scan.
    pub fn ellipse(&self, angle: f64, temperature: f64) -> Option<&'a Group> {
        let big = self.s.largest_ratio();
        self.get(|p| {
            p.shape == CavityShape::Ellipse
                && p.ratio == big
                && !p.large_bubbles
                && p.angle == angle
                && p.temperature == temperature
        })
    }
    /// The defaults at `angle`: the largest elliptical cavity, small bubbles, default T.
    pub fn ell(&self, angle: f64) -> Option<&'a Group> {
        self.ellipse(angle, self.t)
    }
}

/// Two means compared at one angle or size `at`: each, and their difference over the
/// combined standard error.
#[derive(Debug, Clone, Copy)]
pub struct Compared {
    pub at: f64,
    pub a: Option<GroupStats>,
    pub b: Option<GroupStats>,
    pub z: Option<f64>,
}

impl Compared {
    pub fn new(at: f64, a: Option<GroupStats>, b: Option<GroupStats>) -> Self {
        Self {
            at,
            a,
            b,
            z: z(a, b),
        }
    }
}

/// Mean ± SE (n) with `digits` decimals; "—" without data.
pub fn pm(g: Option<GroupStats>, digits: usize) -> String {
    match g {
        Some(g) if g.n > 1 => format!(
            "{:.*} ± {:.*} (n={})",
            digits, g.mean, digits, g.stderr, g.n
        ),
        Some(g) => format!("{:.*} (n=1)", digits, g.mean),
        None => "—".into(),
    }
}

/// Mean ± SE (n) in scientific notation; "—" without data.
pub fn sci(g: Option<GroupStats>) -> String {
    match g {
        Some(g) if g.n > 1 => format!("{:.3e} ± {:.1e} (n={})", g.mean, g.stderr, g.n),
        Some(g) => format!("{:.3e} (n=1)", g.mean),
        None => "—".into(),
    }
}

/// (a − b) over their combined standard error, where it can be formed.
pub fn z(a: Option<GroupStats>, b: Option<GroupStats>) -> Option<f64> {
    let (a, b) = (a?, b?);
    let se = (a.stderr.powi(2) + b.stderr.powi(2)).sqrt();
    (se.is_finite() && se > 0.0).then(|| (a.mean - b.mean) / se)
}

pub fn z_text(z: Option<f64>) -> String {
    z.map_or("—".into(), |v| format!("{v:.1}"))
}

/// Whether a mean is above 0 by more than [`Z_DIFFERENT`] standard errors (two runs at least).
pub fn above_zero(d: &GroupStats) -> bool {
    d.n > 1 && d.mean / d.stderr > Z_DIFFERENT
}

/// `v` joined with ", ", or `none` when empty.
pub fn listed(v: &[String], none: &str) -> String {
    if v.is_empty() {
        none.to_string()
    } else {
        v.join(", ")
    }
}

/// Every verdict together: `None` if any lacks data, else whether all hold.
pub fn every(v: impl IntoIterator<Item = Option<bool>>) -> Option<bool> {
    v.into_iter().try_fold(true, |all, x| x.map(|x| all && x))
}

pub fn rate(s: &Summary) -> Option<f64> {
    s.analysis.relaxation_half_cycle.rate_per_mcs
}

pub fn tau(s: &Summary) -> Option<f64> {
    s.analysis.tau_mcs
}

pub fn drop(s: &Summary) -> Option<f64> {
    s.analysis.log_e_drop
}

pub fn r2(s: &Summary) -> Option<f64> {
    s.analysis.r2
}

pub fn t1(s: &Summary) -> Option<f64> {
    Some(s.analysis.t1_per_substep)
}

pub fn msd_slope(s: &Summary) -> Option<f64> {
    s.analysis.msd.map(|m| m.slope)
}

pub fn g_stat(g: Option<&Group>, f: impl Fn(&Summary) -> Option<f64>) -> Option<GroupStats> {
    g.and_then(|g| stat(g, f))
}

/// Whether the run's fit window was closed early, by saturation or the noise floor.
pub fn closed_early(r: &RunData) -> bool {
    matches!(
        r.summary.analysis.relaxation_half_cycle.ended_by,
        Some(EndRule::Saturation) | Some(EndRule::NoiseFloor)
    )
}
