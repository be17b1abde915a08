//! One measurement of the running experiment: a row of `timeseries.csv`.

use serde::{Deserialize, Serialize};

use super::types::TypeColumns;
use crate::engine::Simulation;
use crate::measure::stress::wall_stress;
use crate::measure::texture::{elastic_strain, texture_of, Sym2};
use crate::measure::topology::{topology, Topology};
use crate::measure::{cell_shape, changed_pairs, foam_health};
use crate::measure::{cell_stats, CellStats};
use crate::protocol::Phase;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    pub mcs: u64,
    /// Cycles elapsed, in quarters (sub-steps completed / 4); 0 in a coarsening run.
    pub cycle: f64,
    /// Sub-steps completed since MCS 0 (a coarsening run: measurements of its schedule).
    pub substep: u64,
    pub phase: Phase,
    pub shear_angle_deg: f64,
    /// Temperature of the protocol's hot phase.
    pub temperature: f64,
    pub cavity_area: u64,
    pub eccentricity: f64,
    pub cavity_orientation_deg: f64,
    pub cavity_x: f64,
    pub cavity_y: f64,
    /// H recomputed from scratch.
    pub energy: f64,
    pub bubbles_alive: usize,
    pub bubbles_fragmented: usize,
    pub mean_bubble_area: f64,
    /// Accepted / attempted copies since the previous row.
    pub acceptance: f64,
    /// Bubble pairs that lost or gained a shared wall since the previous row (first
    /// neighbours, cavity excluded; see `measure::t1`). Runs older than this column read 0.
    #[serde(default)]
    pub t1: u64,
    /// Shear strain γ = tan θ of the rows' slide, cumulative: steady shear takes it past any
    /// angle. Runs older than this column read 0.
    #[serde(default)]
    pub strain: f64,
    /// The texture M = ⟨ℓ⊗ℓ⟩ over links between neighbouring bubbles' centres, sites²
    /// (`measure::texture`); NaN without links. Older runs read NaN.
    #[serde(default = "nan")]
    pub texture_xx: f64,
    #[serde(default = "nan")]
    pub texture_xy: f64,
    #[serde(default = "nan")]
    pub texture_yy: f64,
    /// The statistical elastic strain U = ½(ln M − ln M₀), M₀ the texture at MCS 0.
    #[serde(default = "nan")]
    pub elastic_xx: f64,
    #[serde(default = "nan")]
    pub elastic_xy: f64,
    #[serde(default = "nan")]
    pub elastic_yy: f64,
    /// The wall network's stress (1/A) Σ w ℓ⊗ℓ/|ℓ| over wall chords, in units of the line
    /// tension per site (`measure::stress`).
    #[serde(default = "nan")]
    pub stress_xx: f64,
    #[serde(default = "nan")]
    pub stress_xy: f64,
    #[serde(default = "nan")]
    pub stress_yy: f64,
    /// A wet foam's columns (`experiment::wet`): written only in a run with liquid
    /// (`foam.liquid_fraction` > 0 or `types.medium.lambda_area` > 0), so every other run's
    /// file is as it was; absent (None) elsewhere and in older runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub liquid_fraction: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub borders: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub border_area_mean: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub border_area_max: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub films: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub separated_pairs: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z: Option<f64>,
    /// A typed run's type columns (`experiment::types::TypeColumns`), in their order; empty
    /// without declared types. Written after the columns above, under names that hold a dot.
    #[serde(skip)]
    pub types: Vec<f64>,
}

fn nan() -> f64 {
    f64::NAN
}

/// The lattice's cell statistics and topology as a measurement found them, for what else is
/// measured then (the bubble tracks).
pub struct Census {
    pub stats: Vec<CellStats>,
    pub topology: Topology,
}

/// Tracks what must stay continuous between measurements (the cavity's unwrapped centre) and
/// the counters rows are differences of.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Recorder {
    pub cavity_reference: Option<(f64, f64)>,
    last_attempts: u64,
    last_accepted: u64,
    /// Bubble contacts at the previous row, for the `t1` count.
    #[serde(default)]
    contacts: Vec<(u32, u32)>,
    /// The texture at MCS 0, against which the elastic strain is reckoned (absent in
    /// checkpoints older than it: their runs go on with NaN strain).
    #[serde(default)]
    texture_reference: Option<[f64; 3]>,
    /// The aggregate's unwrapped centre at the previous row, in a typed run (absent in the
    /// checkpoints of runs without types, which are unchanged).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    aggregate_reference: Option<(f64, f64)>,
    /// A flow run's sums by box and block (`experiment::flow`; absent in every other run's
    /// checkpoint, which is unchanged).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flow: Option<super::flow::FlowAccumulator>,
}

impl Recorder {
    /// Moves the unwrapping references with a slide of the rows (`shifts[y]` sites along x).
    pub fn follow_slide(&mut self, shifts: &[i64]) {
        for reference in [&mut self.cavity_reference, &mut self.aggregate_reference] {
            if let Some((x, y)) = reference.as_mut() {
                let row = (y.round().max(0.0) as usize).min(shifts.len().saturating_sub(1));
                *x += shifts[row] as f64;
            }
        }
    }

    /// The type columns' values now (a typed run's), the aggregate unwrapped around its
    /// previous centre.
    pub fn measure_types(&mut self, sim: &Simulation, types: &TypeColumns) -> Vec<f64> {
        let (values, centre) = types.measure(&sim.grid, &sim.cells, self.aggregate_reference);
        if centre.is_some() {
            self.aggregate_reference = centre;
        }
        values
    }

    /// Measures the simulation; checks the tracked energy against a full recomputation.
    pub fn measure(
        &mut self,
        sim: &mut Simulation,
        substep: u64,
        phase: Phase,
        strain: f64,
        temperature: f64,
        cavity_weight: f64,
    ) -> (Row, Census) {
        let (tracked, stale) = (sim.energy(), sim.energy_is_stale());
        let energy = sim.correct_energy();
        debug_assert!(
            stale || (tracked - energy).abs() <= 1e-6 * (1.0 + energy.abs()),
            "tracked energy {tracked} drifted from recomputed {energy}"
        );
        let shape = cell_shape(&sim.grid, 0, self.cavity_reference);
        if let Some(s) = &shape {
            self.cavity_reference = Some((s.x, s.y));
        }
        let health = foam_health(&sim.grid, &sim.cells, sim.frozen_kinds);
        let census = Census {
            stats: cell_stats(&sim.grid, &sim.cells),
            topology: topology(&sim.grid, &sim.cells),
        };
        let contacts = census.topology.contact_pairs();
        let (lost, gained) = if substep == 0 && phase == Phase::Start {
            (0, 0)
        } else {
            changed_pairs(&self.contacts, &contacts)
        };
        self.contacts = contacts;
        let m = texture_of(&sim.grid, &sim.cells, &census.stats, &census.topology).map(|t| t.m);
        if substep == 0 && phase == Phase::Start {
            self.texture_reference = m.map(|m| [m.xx, m.xy, m.yy]);
        }
        let u = match (m, self.texture_reference) {
            (Some(m), Some([xx, xy, yy])) => elastic_strain(&m, &Sym2 { xx, xy, yy }),
            _ => None,
        };
        let stress = wall_stress(&sim.grid, &sim.cells, cavity_weight).sigma;
        let nan3 = Sym2 {
            xx: f64::NAN,
            xy: f64::NAN,
            yy: f64::NAN,
        };
        let (m, u) = (m.unwrap_or(nan3), u.unwrap_or(nan3));
        let (da, dc) = (
            sim.stats.attempts - self.last_attempts,
            sim.stats.accepted - self.last_accepted,
        );
        self.last_attempts = sim.stats.attempts;
        self.last_accepted = sim.stats.accepted;
        let row = Row {
            mcs: sim.mcs,
            cycle: substep as f64 / 4.0,
            substep,
            phase,
            shear_angle_deg: strain.atan().to_degrees(),
            temperature,
            cavity_area: shape.map_or(0, |s| s.area),
            eccentricity: shape.map_or(f64::NAN, |s| s.eccentricity),
            cavity_orientation_deg: shape.map_or(f64::NAN, |s| s.orientation_deg),
            cavity_x: shape.map_or(f64::NAN, |s| s.x),
            cavity_y: shape.map_or(f64::NAN, |s| s.y),
            energy,
            bubbles_alive: health.bubbles_alive,
            bubbles_fragmented: health.bubbles_fragmented,
            mean_bubble_area: health.mean_bubble_area,
            acceptance: if da > 0 { dc as f64 / da as f64 } else { 0.0 },
            t1: (lost + gained) as u64,
            strain,
            texture_xx: m.xx,
            texture_xy: m.xy,
            texture_yy: m.yy,
            elastic_xx: u.xx,
            elastic_xy: u.xy,
            elastic_yy: u.yy,
            stress_xx: stress.xx,
            stress_xy: stress.xy,
            stress_yy: stress.yy,
            liquid_fraction: None,
            borders: None,
            border_area_mean: None,
            border_area_max: None,
            films: None,
            separated_pairs: None,
            z: None,
            types: Vec::new(),
        };
        (row, census)
    }
}
