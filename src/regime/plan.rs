//! The runs of the regime map: stage 1, the coarse map (a sweep file, `examples/regime/map.toml`
//! for the full scale), and stage 2, the seeds added where the choice depends on them.

use std::fmt::Write;

use super::criterion::{Criterion, Shortfall};
use super::table::{start_name, Cell, MapPoint};
use crate::config::{Arrangement, InitSource};
use crate::error::Result;
use crate::sweep::{RunSpec, SweepSpec};

/// What the map covers and how many seeds it spends.
#[derive(Debug, Clone, PartialEq)]
pub struct Scale {
    pub name: &'static str,
    /// `[set]` keys of the coarse sweep besides the cycles (foam size, sub-step lengths).
    pub set: Vec<(&'static str, String)>,
    pub cycles: u64,
    pub starts: Vec<Arrangement>,
    pub lambdas: Vec<f64>,
    pub temperatures: Vec<f64>,
    /// Shear angles, 0 (no shear) first.
    pub angles: Vec<f64>,
    /// Seeds per point in stage 1.
    pub coarse_seeds: usize,
    /// Candidates per angle that stage 2 brings up to `criterion.min_runs` seeds.
    pub refine_top: usize,
    /// Temperatures added halfway between map columns around the best candidate at the
    /// smallest angle (the "finer where the window lies").
    pub refine_midpoints: bool,
    pub criterion: Criterion,
}

/// Base seed of stage 2 (stage 1 uses the sweep file's, 1).
pub const REFINE_SEED: u64 = 2;

impl Scale {
    /// The study's foam (20×20 bubbles of 63 sites), 40 cycles; T 0–6 in steps of 0.5.
    pub fn full() -> Self {
        Self {
            name: "full",
            set: Vec::new(),
            cycles: 40,
            starts: vec![Arrangement::Hexagonal, Arrangement::Voronoi],
            lambdas: vec![0.25, 0.5, 1.0, 2.0, 4.0],
            temperatures: (0..=12).map(|i| f64::from(i) * 0.5).collect(),
            angles: vec![0.0, 9.0, 18.0, 27.0],
            coarse_seeds: 2,
            refine_top: 5,
            refine_midpoints: true,
            criterion: Criterion::full(),
        }
    }

    /// A small foam and few cycles: a check that the pipeline works, not physics.
    pub fn quick() -> Self {
        Self {
            name: "quick",
            set: vec![
                ("foam.bubbles_x", "10".into()),
                ("foam.bubbles_y", "10".into()),
                ("foam.bubble_area", "36".into()),
                ("cavity.area_ratio", "6.0".into()),
                ("protocol.hot_mcs", "40".into()),
                ("protocol.cold_mcs", "40".into()),
            ],
            cycles: 6,
            starts: vec![Arrangement::Hexagonal, Arrangement::Voronoi],
            lambdas: vec![0.5, 2.0],
            temperatures: vec![0.0, 2.0, 4.0],
            angles: vec![0.0, 9.0, 27.0],
            coarse_seeds: 2,
            refine_top: 1,
            refine_midpoints: true,
            criterion: Criterion {
                min_runs: 3,
                ..Criterion::full()
            },
        }
    }

    /// The shear angles (no 0).
    pub fn sheared_angles(&self) -> Vec<f64> {
        self.angles.iter().copied().filter(|&a| a > 0.0).collect()
    }

    /// Stage 1 as a sweep file; for the full scale it is `examples/regime/map.toml`.
    pub fn coarse_sweep_toml(&self) -> String {
        let list = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut t = String::new();
        let _ = writeln!(
            t,
            "# The regime map behind `froth calibrate{}` (stage 1): every (start, λ, T, angle), {} cycles,\n\
             # {} seeds. `froth calibrate` runs it, adds seeds where the choice of the defaults depends\n\
             # on them (stage 2), decides and draws the maps; `froth sweep` runs this stage alone.",
            if self.name == "full" { "" } else { " --quick" },
            self.cycles,
            self.coarse_seeds
        );
        let _ = writeln!(t, "replicates = {}\nseed = 1\n\n[set]", self.coarse_seeds);
        let _ = writeln!(t, "\"protocol.cycles\" = {}", self.cycles);
        let _ = writeln!(t, "\"output.snapshot_every\" = 0");
        for (k, v) in &self.set {
            let _ = writeln!(t, "\"{k}\" = {v}");
        }
        let starts: Vec<String> = self
            .starts
            .iter()
            .map(|s| format!("\"{}\"", start_name(*s)))
            .collect();
        let _ = writeln!(t, "\n[grid]\n\"foam.init\" = [{}]", starts.join(", "));
        let _ = writeln!(t, "\"model.lambda_bubble\" = [{}]", list(&self.lambdas));
        let _ = writeln!(
            t,
            "\"protocol.temperature\" = [{}]",
            list(&self.temperatures)
        );
        let _ = writeln!(t, "\"protocol.max_angle_deg\" = [{}]", list(&self.angles));
        t
    }

    /// Stage 1's runs.
    pub fn coarse_runs(&self) -> Result<Vec<RunSpec>> {
        SweepSpec::from_toml_str(&self.coarse_sweep_toml(), "regime map (stage 1)", None)?.runs()
    }

    /// A stable index of `p` among every point stage 2 could add (temperatures in quarter steps,
    /// angles in whole degrees), from which its seeds derive.
    fn point_index(&self, p: MapPoint) -> usize {
        let s = self.starts.iter().position(|&a| a == p.start).unwrap_or(0);
        let l = self
            .lambdas
            .iter()
            .position(|&x| x == p.lambda)
            .unwrap_or(0);
        let t = (p.temperature * 4.0).round() as usize;
        let a = p.angle.round() as usize;
        ((s * 16 + l) * 128 + t) * 91 + a
    }

    /// Stage 2: the runs that bring each of `points` to the criterion's seed count, beyond the
    /// `have` runs it already has (in stage 1); each run's seed derives from [`REFINE_SEED`] and
    /// the point's stable index.
    pub fn refine_runs(&self, points: &[(MapPoint, usize)]) -> Result<Vec<RunSpec>> {
        let base = self.coarse_runs()?[0].config.clone();
        let mut runs = Vec::new();
        for (p, have) in points {
            let k = self.point_index(*p);
            for r in *have..self.criterion.min_runs {
                let index = k * 100 + r;
                let mut config = base.clone();
                config.foam.init = InitSource::Generated(p.start);
                config.model.lambda_bubble = p.lambda;
                config.protocol.temperature = p.temperature;
                config.protocol.max_angle_deg = p.angle;
                config.seed = crate::sweep::run_seed(REFINE_SEED, index);
                config.validate("regime map (stage 2)")?;
                runs.push(RunSpec {
                    name: format!(
                        "{}-l{}-T{}-a{}-r{r:02}",
                        start_name(p.start),
                        p.lambda,
                        p.temperature,
                        p.angle
                    ),
                    index: runs.len(),
                    point: runs.len(),
                    replicate: r,
                    params: vec![("point".into(), label(*p))],
                    config,
                });
            }
        }
        Ok(runs)
    }
}

/// A point as the tables name it.
pub fn label(p: MapPoint) -> String {
    format!(
        "{} λ {} T {} θ {}°",
        start_name(p.start),
        p.lambda,
        p.temperature,
        p.angle
    )
}

/// The (start, T, λ) candidates at `angle` that stage 2 refines: those whose stage-1 means
/// already pass every rule but the seed count and the separation (which two seeds cannot
/// settle), ranked by the gap between shear + temperature and the larger control; the best
/// `top`.
pub fn refine_candidates(
    cells: &[Cell],
    crit: &Criterion,
    angle: f64,
    top: usize,
) -> Vec<(Arrangement, f64, f64)> {
    let mut c: Vec<_> = super::criterion::candidates(cells, crit, angle)
        .into_iter()
        .filter(|c| {
            c.shortfalls.iter().all(|s| {
                matches!(
                    s,
                    Shortfall::TooFewRuns { .. } | Shortfall::SeparationTooSmall { .. }
                )
            })
        })
        .collect();
    let gap = |c: &super::criterion::Candidate| c.both - c.thermal.max(c.shear);
    c.sort_by(|a, b| gap(b).total_cmp(&gap(a)));
    c.into_iter()
        .take(top)
        .map(|c| (c.start, c.temperature, c.lambda))
        .collect()
}
