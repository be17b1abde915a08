//! Claim 1: rectangular and elliptical cavities round alike after a transient (Fig. 2).

use super::{g_stat, pm, rate, sci, z, z_text, Claim, Compared, Ctx};
use crate::config::CavityShape;
use crate::paper::data::RunData;
use crate::regime::thresholds::Z_DIFFERENT;
use crate::sweep::GroupStats;

pub struct ShapesAlike;

/// Per angle: the ellipse's rate (`a`) against the rectangle's (`b`).
fn rates(c: &Ctx) -> Vec<Compared> {
    c.s.angles
        .iter()
        .map(|&a| {
            let e = g_stat(c.ell(a), rate);
            let r = g_stat(
                c.sheared(CavityShape::Rectangle, c.s.largest_ratio(), false, a),
                rate,
            );
            Compared::new(a, e, r)
        })
        .collect()
}

/// ln e lost during the transient (from MCS 0 to `end_mcs`).
fn transient_drop(r: &RunData, end_mcs: f64) -> Option<f64> {
    let first = r.half.first()?;
    let end = r.half.iter().find(|p| p.0 >= end_mcs)?;
    (first.1 > 0.0 && end.1 > 0.0).then(|| first.1.ln() - end.1.ln())
}

impl Claim for ShapesAlike {
    fn id(&self) -> &'static str {
        "1"
    }
    fn statement(&self) -> String {
        "rectangular and elliptical cavities round alike after a transient (Fig. 2)".into()
    }
    fn measured(&self, c: &Ctx) -> String {
        let cells: Vec<String> = rates(c)
            .into_iter()
            .map(|x| {
                format!(
                    "{}°: ellipse {} vs rectangle {} /MCS (z = {})",
                    x.at,
                    sci(x.a),
                    sci(x.b),
                    z_text(x.z)
                )
            })
            .collect();
        format!("rates {}", cells.join("; "))
    }
    fn verdict(&self, c: &Ctx) -> Option<bool> {
        super::every(
            rates(c)
                .into_iter()
                .map(|x| x.z.map(|v| v.abs() <= Z_DIFFERENT)),
        )
    }
    fn diagnosis(&self, c: &Ctx) -> String {
        // The transient is the first cycle.
        let skip_mcs = c
            .groups
            .iter()
            .flat_map(|g| g.runs.first())
            .next()
            .map_or(800.0, |r| {
                r.summary.mcs as f64 / r.summary.cycles.max(1) as f64
            });
        let transient = |g: Option<&crate::paper::data::Group>| {
            g.and_then(|g| {
                GroupStats::of(g.runs.iter().filter_map(|r| transient_drop(r, skip_mcs)))
            })
        };
        let mut rate_diff = Vec::new();
        let mut trans_diff = Vec::new();
        let mut cells = Vec::new();
        for Compared { at: a, z: zr, .. } in rates(c) {
            let te = transient(c.ell(a));
            let tq = transient(c.sheared(CavityShape::Rectangle, c.s.largest_ratio(), false, a));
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
            super::listed(&rate_diff, "no angle"),
            super::listed(&trans_diff, "no angle"),
            cells.join("; ")
        )
    }
}
