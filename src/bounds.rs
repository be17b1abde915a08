//! Every bound on an input, defined once. The config's checks (a file and `--set` alike), the
//! Python API and `froth view --live` take a value through the same named bound, so a bad
//! value gets the same words wherever it comes in: "must be ALLOWED, got VALUE", after what
//! names the input there (`FILE: key `protocol.temperature`: ` for a config or `--set`,
//! `temperature: ` for a Python argument or a live control).
//!
//! What each bound means:
//! - [`TEMPERATURE`]: the fluctuation temperature of MCS, finite and ≥ 0 (0 accepts exactly
//!   the copies with ΔH ≤ 0): `protocol.temperature`, `foam.relax_temperature`, a stage's
//!   `temperature`, `Simulation.run_mcs(temperature=)`, the live `temperature` control.
//! - [`SHEAR_ANGLE`]: an instantaneous shear angle set by hand, open (−45°, 45°): a stage's
//!   `slide` `to_deg`, `Simulation.slide_to` / `slide_by` (the angle slid to) and the live
//!   `angle` control. A stage's `by_deg` is a step from a strain only known when it runs,
//!   bounded by [`SLIDE_STEP`], (−90°, 90°). The rows can slide to any finite strain (x is periodic; strains go
//!   anywhere through `to_strain`, `shear` and `Simulation.shear_to`); an *angle* is bounded
//!   where the study's cycles are, below 45° (a strain below 1: rows displaced by less than
//!   the lattice's height).
//! - [`SHEAR_AMPLITUDE`]: the amplitude θ of the study's cycles 0 → +θ → 0 → −θ → 0,
//!   [0°, 45°) (`protocol.max_angle_deg`), so that every angle a cycle passes is a
//!   [`SHEAR_ANGLE`].
//! - Energies, stiffnesses, areas, seconds, fit parameters, counts and seeds: the constants
//!   below, each with its users.

use std::fmt;

/// The largest shear angle, degrees (excluded): of a slide by hand and of the cycles' amplitude.
pub const MAX_SHEAR_DEG: f64 = 45.0;

/// One end of a [`Real`] range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum End {
    /// The end is allowed.
    Closed(f64),
    /// The end is not allowed.
    Open(f64),
    /// No bound on this side (the value must still be finite).
    Unbounded,
}

/// The allowed values of a real-valued input: always finite, between two ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Real {
    /// What the value is: "a finite number", "an angle", "a fraction"…
    what: &'static str,
    lo: End,
    hi: End,
    /// The unit, after the range (" degrees"), or "".
    unit: &'static str,
    /// What it means, after the unit (" (the SD of log size)"), or "".
    note: &'static str,
}

/// A value refused by a bound: `must be ALLOWED, got VALUE`.
#[derive(Debug, Clone, PartialEq)]
pub struct OutOfRange {
    pub allowed: String,
    pub got: String,
}

impl fmt::Display for OutOfRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "must be {}, got {}", self.allowed, self.got)
    }
}

impl std::error::Error for OutOfRange {}

impl OutOfRange {
    /// The refusal as a config error: `FILE: key `KEY`: must be …, got …`.
    pub fn at_key(self, file: &str, key: &str) -> crate::FrothError {
        crate::FrothError::config(file, key, self.to_string())
    }
}

impl Real {
    /// Any finite value.
    pub const fn finite(what: &'static str) -> Self {
        Self {
            what,
            lo: End::Unbounded,
            hi: End::Unbounded,
            unit: "",
            note: "",
        }
    }

    /// A finite number ≥ `min`.
    pub const fn at_least(min: f64) -> Self {
        Self::finite("a finite number").lo(End::Closed(min))
    }

    /// The lower end.
    pub const fn lo(self, lo: End) -> Self {
        Self { lo, ..self }
    }

    /// The upper end.
    pub const fn hi(self, hi: End) -> Self {
        Self { hi, ..self }
    }

    pub const fn unit(self, unit: &'static str) -> Self {
        Self { unit, ..self }
    }

    pub const fn note(self, note: &'static str) -> Self {
        Self { note, ..self }
    }

    pub fn contains(&self, v: f64) -> bool {
        let lo = match self.lo {
            End::Closed(a) => v >= a,
            End::Open(a) => v > a,
            End::Unbounded => true,
        };
        let hi = match self.hi {
            End::Closed(b) => v <= b,
            End::Open(b) => v < b,
            End::Unbounded => true,
        };
        v.is_finite() && lo && hi
    }

    /// What is allowed, in words: "a finite number ≥ 0", "an angle in [0, 45) degrees",
    /// "an angle strictly between -45 and 45 degrees".
    pub fn allowed(&self) -> String {
        let range = match (self.lo, self.hi) {
            (End::Unbounded, End::Unbounded) => String::new(),
            (End::Closed(a), End::Unbounded) => format!(" ≥ {a}"),
            (End::Open(a), End::Unbounded) => format!(" > {a}"),
            (End::Unbounded, End::Closed(b)) => format!(" ≤ {b}"),
            (End::Unbounded, End::Open(b)) => format!(" < {b}"),
            (End::Open(a), End::Open(b)) => format!(" strictly between {a} and {b}"),
            (End::Closed(a) | End::Open(a), End::Closed(b) | End::Open(b)) => {
                let open = if matches!(self.lo, End::Closed(_)) {
                    '['
                } else {
                    '('
                };
                let close = if matches!(self.hi, End::Closed(_)) {
                    ']'
                } else {
                    ')'
                };
                format!(" in {open}{a}, {b}{close}")
            }
        };
        format!("{}{range}{}{}", self.what, self.unit, self.note)
    }

    /// `v` if allowed.
    pub fn check(&self, v: f64) -> Result<f64, OutOfRange> {
        if self.contains(v) {
            Ok(v)
        } else {
            Err(OutOfRange {
                allowed: self.allowed(),
                got: shown(v),
            })
        }
    }
}

/// `v` as a message shows it: in full where that is short, else in scientific notation
/// (Rust writes 1e300 with all its 301 digits).
fn shown(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && a.is_finite() && !(1e-6..1e16).contains(&a) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

/// The allowed values of an integer input: `lo..=hi`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Int {
    pub lo: u64,
    pub hi: u64,
}

impl Int {
    pub const fn new(lo: u64, hi: u64) -> Self {
        Self { lo, hi }
    }

    pub fn contains(&self, v: u64) -> bool {
        (self.lo..=self.hi).contains(&v)
    }

    /// "an integer in 1..=100000".
    pub fn allowed(&self) -> String {
        format!("an integer in {}..={}", self.lo, self.hi)
    }

    /// `v` if allowed.
    pub fn check(&self, v: u64) -> Result<u64, OutOfRange> {
        self.refuse_unless(self.contains(v), v)
    }

    /// `v` (any integer, as TOML or Python gives it) if allowed.
    pub fn check_wide(&self, v: i128) -> Result<u64, OutOfRange> {
        let ok = (self.lo as i128..=self.hi as i128).contains(&v);
        self.refuse_unless(ok, v).map(|v| v as u64)
    }

    /// The refusal of `got` (any value, shown as given) by this bound.
    pub fn refuse(&self, got: impl fmt::Display) -> OutOfRange {
        OutOfRange {
            allowed: self.allowed(),
            got: got.to_string(),
        }
    }

    fn refuse_unless<T: fmt::Display>(&self, ok: bool, v: T) -> Result<T, OutOfRange> {
        if ok {
            Ok(v)
        } else {
            Err(self.refuse(&v))
        }
    }
}

/// The fluctuation temperature of MCS: `protocol.temperature`, `foam.relax_temperature`, a
/// stage's `temperature`, Python's `run_mcs(temperature=)`, the live `temperature` control.
pub const TEMPERATURE: Real = Real::at_least(0.0);

/// An instantaneous shear angle set by hand, degrees: a stage's slide `to_deg`, Python's `slide_to` / `slide_by` (the angle slid to), the live `angle` control.
pub const SHEAR_ANGLE: Real = Real::finite("an angle")
    .lo(End::Open(-MAX_SHEAR_DEG))
    .hi(End::Open(MAX_SHEAR_DEG))
    .unit(" degrees");

/// A slide by an angle, degrees: a stage's slide `by_deg`. It is a step from wherever the
/// strain stands (a stage protocol's strain is unbounded), so it is bounded only where tan is.
pub const SLIDE_STEP: Real = Real::finite("an angle")
    .lo(End::Open(-90.0))
    .hi(End::Open(90.0))
    .unit(" degrees");

/// The amplitude of the study's shear cycles, degrees: `protocol.max_angle_deg`.
pub const SHEAR_AMPLITUDE: Real = Real::finite("an angle")
    .lo(End::Closed(0.0))
    .hi(End::Open(MAX_SHEAR_DEG))
    .unit(" degrees");

/// A shear strain set by hand (x is periodic: any finite strain): Python's `shear_to`.
pub const STRAIN: Real = Real::finite("a finite number");

/// An angle of orientation, degrees: `cavity.angle_deg`.
pub const ORIENTATION: Real = Real::finite("a finite angle in degrees");

/// Boundary energies per neighbour pair: `model.j_bubble_bubble`, `j_bubble_cavity`, `j_wall`.
pub const COUPLING: Real = Real::at_least(0.0);

/// Area stiffness λ: `model.lambda_bubble`, `model.lambda_cavity`.
pub const STIFFNESS: Real = Real::at_least(0.0);

/// A contact energy J between two cell types (or a type and the medium), per neighbour
/// pair: each entry of `types.contact` (any finite number: a negative J is an adhesion
/// that favours contact).
pub const CONTACT: Real = Real::finite("a finite number");

/// A cell type's wall energy per site–wall pair: `types.cells[i].j_wall`, `types.medium.j_wall`.
pub const WALL_ENERGY: Real = Real::finite("a finite number");

/// A cell type's target area, sites: `types.cells[i].target_area`.
pub const TARGET_AREA: Real = Real::finite("a number of sites")
    .lo(End::Open(0.0))
    .hi(End::Closed(1e9));

/// A cell type's target perimeter, in neighbour pairs: `types.cells[i].target_perimeter`.
pub const TARGET_PERIMETER: Real = Real::finite("a number of neighbour pairs")
    .lo(End::Closed(0.0))
    .hi(End::Closed(1e9));

/// A component of a cell type's external force, energy per site of displacement:
/// `types.cells[i].force`.
pub const FORCE: Real = Real::finite("a finite number");

/// Cavity area over bubble area: `cavity.area_ratio` (at most half the foam besides, checked
/// with the foam).
pub const AREA_RATIO: Real = Real::at_least(0.0);

/// Major over minor axis: `cavity.aspect`, `aggregate.aspect`.
pub const ASPECT: Real = Real::at_least(1.0);

/// The share of the start's cells a type gets: each entry of `types.fractions`.
pub const FRACTION: Real = Real::finite("a fraction")
    .lo(End::Closed(0.0))
    .hi(End::Closed(1.0));

/// A position in the lattice, sites: each coordinate of `obstacles[i].center`.
pub const POSITION: Real = Real::finite("a finite number of sites");

/// An obstacle disc's radius, sites: `obstacles[i].radius`.
pub const OBSTACLE_RADIUS: Real = Real::finite("a number of sites")
    .lo(End::Open(0.0))
    .hi(End::Closed(65536.0));

/// The share of the free sites (all but frozen ones) the liquid of a wet foam takes:
/// `foam.liquid_fraction` (docs/wet_foams.md). Below 1: some bubble must be left.
pub const LIQUID_FRACTION: Real = Real::finite("a fraction")
    .lo(End::Closed(0.0))
    .hi(End::Open(1.0));

/// Log-normal spread of seeded sizes: `foam.dispersity`.
/// The default of `foam.relax_area_tolerance`: the study's 5 %.
pub const DEFAULT_RELAX_AREA_TOLERANCE: f64 = 0.05;

/// How far a healed cell's area may sit from its target at MCS 0: `foam.relax_area_tolerance`.
pub const RELAX_AREA_TOLERANCE: Real = Real::finite("a number")
    .lo(End::Open(0.0))
    .hi(End::Closed(1.0))
    .note(" (a fraction of the target)");

pub const DISPERSITY: Real = Real::finite("a number")
    .lo(End::Closed(0.0))
    .hi(End::Closed(2.0))
    .note(" (the SD of log size)");

/// Wall-clock seconds: `output.checkpoint_seconds`, `output.checkpoint_inside_seconds`, the
/// command line's `--grace`.
pub const SECONDS: Real = Real::at_least(0.0);

/// A speed limit, MCS per second (0: none): `froth view --max-mcs-per-second`.
pub const MCS_PER_SECOND: Real = Real::at_least(0.0).note(" (0: no limit)");

/// The share of wall time checkpoints may take: `output.checkpoint_budget`.
pub const CHECKPOINT_BUDGET: Real = Real::finite("a fraction")
    .lo(End::Open(0.0))
    .hi(End::Closed(1.0));

/// Cycles of the fit's transient and smoothing: `analysis.fit_skip_cycles`, `fit_smooth_cycles`.
pub const FIT_CYCLES: Real = Real::finite("a number of cycles")
    .lo(End::Closed(0.0))
    .hi(End::Closed(1e6));

/// The eccentricity the fit stops above: `analysis.fit_noise_floor`.
pub const NOISE_FLOOR: Real = Real::finite("an eccentricity")
    .lo(End::Closed(0.0))
    .hi(End::Open(1.0));

/// A margin in ln e: `analysis.fit_saturation_margin`.
pub const LOG_MARGIN: Real = Real::at_least(0.0).note(" (in ln e)");

/// Cells of a start's aggregate: `aggregate.cells`.
pub const AGGREGATE_CELLS: Int = Int::new(1, 1 << 24);

/// A side of an obstacle rectangle, sites: each entry of `obstacles[i].size`.
pub const OBSTACLE_SIDE: Int = Int::new(1, 1 << 16);

/// A base seed: the config's `seed` from Python, the `seed=` arguments, a sweep's `seed`.
pub const SEED: Int = Int::new(0, u64::MAX);

/// A number of MCS run by hand: Python's `run_mcs(n)`.
pub const MCS: Int = Int::new(0, u64::MAX);

/// Bubbles along one side of a generated foam: `foam.bubbles_x`, `foam.bubbles_y`.
pub const BUBBLES_PER_SIDE: Int = Int::new(1, 100_000);

/// Target area of a bubble, sites: `foam.bubble_area`.
pub const BUBBLE_AREA: Int = Int::new(4, 1_000_000);

/// A side of a Voronoi start's lattice, sites: `foam.width`, `foam.height`.
pub const LATTICE_SIDE: Int = Int::new(8, 1 << 16);

/// A 3D lattice's depth, sites: `foam.depth` when not 0 (0 is a 2D run).
pub const DEPTH: Int = Int::new(2, 1 << 16);

/// The most sites a 3D lattice may have: 2^30 (its ids alone take 4 GiB; with the ghost
/// layers, the skip sampler's tables and the outputs a run needs about three times that).
pub const MAX_SITES_3D: u64 = 1 << 30;

/// Neighbour shells: `model.neighbor_order`, `model.copy_order`.
pub const NEIGHBOR_ORDER: Int = Int::new(1, crate::lattice::MAX_ORDER as u64);

/// MCS healing a seeded foam: `foam.relax_mcs`.
pub const RELAX_MCS: Int = Int::new(0, 1_000_000);

/// Shear cycles: `protocol.cycles`.
pub const CYCLES: Int = Int::new(1, 10_000_000);

/// MCS of a cycle's hot or cold phase: `protocol.hot_mcs`, `protocol.cold_mcs`.
pub const PHASE_MCS: Int = Int::new(0, 100_000_000);

/// Equal steps of a slide: `protocol.incremental`.
pub const INCREMENTS: Int = Int::new(1, 10_000);

/// A coarsening run's length: `protocol.mcs`.
pub const RUN_MCS: Int = Int::new(1, 1_000_000_000_000);

/// Timed MCS of a `froth bench` workload: `--mcs`.
pub const BENCH_MCS: Int = Int::new(1, 1_000_000_000);

/// Runs per `froth bench` workload: `--repeat`.
pub const BENCH_REPEAT: Int = Int::new(1, 1000);

/// Threads of the stripe sampler (0: every core): `engine.threads`, `froth bench --threads`.
pub const THREADS: Int = Int::new(0, 1024);

/// Pixels per site of a foam picture: `output.png_scale`, Python's `foam_png(scale=)`.
pub const PNG_SCALE: Int = Int::new(1, 32);

/// The most pixels a foam picture may have (16384 × 16384, 768 MiB of RGB: a 4096² lattice at
/// the default 4 pixels a site): `output.png_scale` times the lattice, Python's
/// `foam_png(scale=)`.
pub const PICTURE_PIXELS: u64 = 1 << 28;

/// Why a `width` × `height` lattice cannot be drawn at `scale` pixels a site, if it cannot.
pub fn picture_too_large(width: usize, height: usize, scale: usize) -> Option<String> {
    let (pw, ph) = (width as u64 * scale as u64, height as u64 * scale as u64);
    (pw.saturating_mul(ph) > PICTURE_PIXELS).then(|| {
        format!(
            "{scale} pixels a site make a {width}×{height} lattice a {pw}×{ph} picture, above the {PICTURE_PIXELS} pixels allowed (16384 × 16384); use a smaller scale"
        )
    })
}

/// Runs at once: Python's `sweep(jobs=)`, `--jobs` of `froth sweep`, `paper` and `calibrate`.
pub const JOBS: Int = Int::new(1, 4096);

/// The most runs a sweep may hold (grid points × replicates): each is a config in memory and
/// a run directory on disk.
pub const SWEEP_RUNS: u64 = 1_000_000;

/// Replicates of each point of a sweep: a sweep file's `replicates`.
pub const REPLICATES: Int = Int::new(1, 10_000);

/// The side of a flow field's boxes, sites: `flow.box`.
pub const FLOW_BOX: Int = Int::new(1, 1 << 16);

/// Blocks of time a flow's averages are split into for their errors: `flow.blocks`.
pub const FLOW_BLOCKS: Int = Int::new(2, 10_000);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_shape_of_range_reads_as_it_checks() {
        assert_eq!(TEMPERATURE.allowed(), "a finite number ≥ 0");
        assert_eq!(
            SHEAR_ANGLE.allowed(),
            "an angle strictly between -45 and 45 degrees"
        );
        assert_eq!(SHEAR_AMPLITUDE.allowed(), "an angle in [0, 45) degrees");
        assert_eq!(CHECKPOINT_BUDGET.allowed(), "a fraction in (0, 1]");
        assert_eq!(
            DISPERSITY.allowed(),
            "a number in [0, 2] (the SD of log size)"
        );
        assert_eq!(STRAIN.allowed(), "a finite number");
        assert_eq!(BUBBLE_AREA.allowed(), "an integer in 4..=1000000");
        for (v, ok) in [(-45.0, false), (-44.9, true), (0.0, true), (45.0, false)] {
            assert_eq!(SHEAR_ANGLE.contains(v), ok, "{v}");
        }
        for (v, ok) in [(-0.1, false), (0.0, true), (44.9, true), (45.0, false)] {
            assert_eq!(SHEAR_AMPLITUDE.contains(v), ok, "{v}");
        }
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(!TEMPERATURE.contains(v) && !STRAIN.contains(v));
        }
        assert!(TEMPERATURE.contains(0.0) && !TEMPERATURE.contains(-1e-12));
        assert_eq!(
            TEMPERATURE.check(-1.0).unwrap_err().to_string(),
            "must be a finite number ≥ 0, got -1"
        );
        assert_eq!(
            BUBBLE_AREA.check_wide(-3).unwrap_err().to_string(),
            "must be an integer in 4..=1000000, got -3"
        );
        assert_eq!(BUBBLE_AREA.check(4), Ok(4));
        assert_eq!(SEED.check_wide(u64::MAX as i128), Ok(u64::MAX));
        // Very large and very small values in scientific notation, not in 300 digits.
        for (v, got) in [(-1e300, "-1e300"), (-1e-300, "-1e-300"), (-2.5, "-2.5")] {
            assert_eq!(
                TEMPERATURE.check(v).unwrap_err().to_string(),
                format!("must be a finite number ≥ 0, got {got}")
            );
        }
    }

    #[test]
    fn every_angle_of_a_cycle_is_an_allowed_hand_angle() {
        for k in 0..=449 {
            let theta = k as f64 * 0.1;
            assert!(SHEAR_AMPLITUDE.contains(theta));
            assert!(SHEAR_ANGLE.contains(theta) && SHEAR_ANGLE.contains(-theta));
        }
    }
}
