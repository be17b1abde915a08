//! `froth bench`: fixed workloads timed on the engine, one line of results each.

use std::path::Path;
use std::time::Instant;

use serde::Serialize;

use crate::config::{BoundaryY, Config, EngineConfig, InitSource};
use crate::engine::{MoveStats, Sampler};
use crate::error::Result;
use crate::experiment::Experiment;
use crate::init;
use crate::io::npy::{decode_labels, read_labels, Labels};

/// The workloads of `froth bench`.
pub const WORKLOADS: [&str; 9] = [
    "peer-foam",
    "cell-sorting",
    "study-63",
    "study-99",
    "large",
    "coarsening",
    "dry",
    "wet",
    "foam-3d",
];

/// The `foam-3d` workload (docs/3d.md, "Speed"): a dry 3D foam coarsening at T = 0.5 on
/// 64³ periodic sites, 26 energy neighbours (order 3), 6 copy neighbours; 2048 Voronoi cells
/// of 128 sites healed, then 20 MCS of warm-up before the timed MCS.
pub const FOAM_3D_SIDE: usize = 64;
pub const FOAM_3D_CELLS: usize = 2048;
pub const FOAM_3D_TEMPERATURE: f64 = 0.5;

/// The `foam-3d` workload's config (see [`FOAM_3D_SIDE`]); `auto` runs naive in 3D.
pub fn foam_3d_workload_config(engine: &EngineConfig) -> Config {
    let mut c = Config {
        engine: engine.clone(),
        ..Config::default()
    };
    c.model.boundary_y = BoundaryY::Periodic;
    c.model.neighbor_order = 3;
    c.model.lambda_bubble = 0.0;
    c.cavity.area_ratio = 0.0;
    c.foam.width = FOAM_3D_SIDE;
    c.foam.height = FOAM_3D_SIDE;
    c.foam.depth = FOAM_3D_SIDE;
    c.foam.bubbles = FOAM_3D_CELLS;
    c.foam.bubble_area = 128;
    c.foam.relax_mcs = 2;
    c.protocol.kind = crate::config::ProtocolKind::Coarsening;
    c.protocol.temperature = FOAM_3D_TEMPERATURE;
    c
}

/// The `dry` and `wet` workloads' foam: 56 × 56 hexagonal bubbles of 63 sites (about 2 × 10⁵
/// sites), periodic, no cavity; `wet` with liquid fraction [`WET_LIQUID_FRACTION`]
/// (docs/wet_foams.md, "Speed"). The energies are a wet foam's, J_bl just above J_bb / 2 so that
/// the liquid stays in the borders (J_bl = J_bb gathers it into pools), scaled by
/// [`WET_ENERGY_SCALE`] to integers so that both keep the integer path: J_bb = 49, J_bl = 25,
/// λ = 98 for the bubbles and the liquid, T = 98 — the model of J_bb = 1, J_bl ≈ 0.51, λ = 2,
/// T = 2.
pub const WET_SIDE_BUBBLES: usize = 56;
pub const WET_LIQUID_FRACTION: f64 = 0.1;
pub const WET_ENERGY_SCALE: f64 = 49.0;

/// The `dry` (φ = 0) or `wet` (φ = [`WET_LIQUID_FRACTION`]) workload's config.
pub fn wet_workload_config(engine: &EngineConfig, phi: f64) -> Config {
    let mut c = Config {
        engine: engine.clone(),
        ..study_workload_config()
    };
    c.model.boundary_y = BoundaryY::Periodic;
    c.model.j_bubble_bubble = WET_ENERGY_SCALE;
    c.model.j_bubble_cavity = (WET_ENERGY_SCALE + 1.0) / 2.0;
    c.model.lambda_bubble = 2.0 * WET_ENERGY_SCALE;
    c.model.lambda_cavity = 2.0 * WET_ENERGY_SCALE;
    c.protocol.temperature = 2.0 * WET_ENERGY_SCALE;
    c.foam.relax_temperature = 2.0 * WET_ENERGY_SCALE;
    c.cavity.area_ratio = 0.0;
    c.foam.bubbles_x = WET_SIDE_BUBBLES;
    c.foam.bubbles_y = WET_SIDE_BUBBLES;
    c.foam.liquid_fraction = phi;
    c
}

/// The `coarsening` workload's foam: 2048² sites, periodic, dry (λ = 0), T = 0, every bubble
/// kept whole; 8192 Voronoi bubbles coarsened (untimed, always by the skip sampler, so that
/// every sampler is timed from the same lattice) until ⟨A⟩ ≥ 1000 sites.
pub const COARSENING_SIDE: usize = 2048;
pub const COARSENING_START_BUBBLES: usize = 8192;
pub const COARSENING_LATE_AREA: f64 = 1000.0;

/// One workload's figures.
#[derive(Debug, Clone, Serialize)]
pub struct BenchResult {
    pub workload: String,
    pub sampler: Sampler,
    pub sites: usize,
    pub threads: usize,
    pub mcs: u64,
    pub seconds: f64,
    pub mcs_per_second: f64,
    /// Copy attempts per second (one MCS = one attempt per site); with several runs, the
    /// median run's (and `seconds`, `mcs_per_second` are that run's).
    pub attempts_per_second: f64,
    /// Runs of the workload these figures summarise (`froth bench --repeat`).
    pub runs: usize,
    /// The fastest and the slowest run's attempts per second.
    pub best_attempts_per_second: f64,
    pub worst_attempts_per_second: f64,
    /// Peak resident memory of the process so far, bytes (Linux; 0 elsewhere).
    pub peak_rss_bytes: u64,
    /// Resident memory of the process when the timed MCS ended, its simulation still held (the
    /// state the engine runs on, without the start-up's temporaries), bytes (Linux; 0
    /// elsewhere).
    #[serde(default)]
    pub rss_bytes: u64,
    /// Instruction-set level the inner loops ran at.
    pub cpu_level: &'static str,
    /// The timed MCS' copy attempts, those that evaluated a ΔH (unlike pairs) and those
    /// accepted: where the time per attempt goes (the median run's).
    pub moves: MoveStats,
    /// `moves.evaluated / moves.attempts` and `moves.accepted / moves.attempts`.
    pub evaluated_fraction: f64,
    pub acceptance: f64,
}

/// The peers' start state, built into the binary (`assets/peers/init_labels.npy`): uint32
/// `[y, x]`, 168×168, periodic; 0 = a cavity disk of 3024 sites, 1..400 = bubbles.
pub const PEER_LABELS_NPY: &[u8] = include_bytes!("../assets/peers/init_labels.npy");

/// The peers' start state: the built-in one, or the `.npy` file at `path`.
pub fn peer_labels(path: Option<&Path>) -> Result<Labels> {
    match path {
        Some(p) => read_labels(p),
        None => decode_labels(PEER_LABELS_NPY).map_err(|m| {
            crate::error::FrothError::Init(format!("the built-in peer start state: {m}"))
        }),
    }
}

/// The peers' work on their start state (see [`peer_labels`]): periodic, J = 1, λ = 1,
/// T = 1, Moore neighbours for energy and copy. Build its simulation with
/// [`init::prepare_labels`].
pub fn peer_config() -> Config {
    let mut c = Config::default();
    c.model.boundary_y = BoundaryY::Periodic;
    c.model.neighbor_order = 2;
    c.model.copy_order = 2;
    c.model.j_bubble_bubble = 1.0;
    c.model.j_bubble_cavity = 1.0;
    c.model.lambda_bubble = 1.0;
    c.model.lambda_cavity = 0.0;
    c.foam.bubble_area = 63;
    c.protocol.temperature = 1.0;
    c
}

/// The `cell-sorting` workload's contact matrix J over [medium, A, B], per unlike neighbour
/// pair: Graner & Glazier's differential-adhesion hierarchy (PRL 69, 2013 (1992)), J(A,A) = 2
/// < J(A,B) = 11 < J(B,B) = 14 < J(·,M) = 16. Its surface tensions γ(A,B) = 11 − (2 + 14)/2 =
/// 3 > 0 (the types sort), γ(B,M) = 16 − 14/2 = 9 and γ(A,M) = 16 − 2/2 = 15 > γ(A,B) +
/// γ(B,M) (B engulfs A: the cohesive A cells gather inside, the B cells face the medium).
pub const CELL_SORTING_CONTACT: [[f64; 3]; 3] =
    [[0.0, 16.0, 16.0], [16.0, 2.0, 11.0], [16.0, 11.0, 14.0]];

/// The `cell-sorting` workload's temperature (see docs/cell_types.md, "Beside glazier").
pub const CELL_SORTING_TEMPERATURE: f64 = 6.0;

/// Cells 1..=this of the peers' start are type A, the rest B: how glazier 0.3.0 types a
/// labelled start with `initial.fractions = {"A": 0.5, "B": 0.5}` (in label order).
pub const CELL_SORTING_LAST_A: u32 = 200;

/// The type indices of A and B in [`cell_sorting_config`] (0 is the medium).
pub const TYPE_A: u8 = 1;
pub const TYPE_B: u8 = 2;

/// The cell-sorting model on the peers' start state: types A and B in the cavity's medium,
/// [`CELL_SORTING_CONTACT`], λ = 1 and target 63 for both, no connectivity rule, periodic,
/// Moore neighbours (order 2) for energy and copy, at [`CELL_SORTING_TEMPERATURE`]. Every cell
/// of the start is A until [`cell_sorting_simulation`] types it.
pub fn cell_sorting_config() -> Config {
    use crate::config::CellType;
    let mut c = Config::default();
    c.model.boundary_y = BoundaryY::Periodic;
    c.model.neighbor_order = 2;
    c.model.copy_order = 2;
    c.foam.bubble_area = 63;
    c.protocol.temperature = CELL_SORTING_TEMPERATURE;
    let cell = |name: &str| CellType {
        name: name.into(),
        lambda_area: 1.0,
        target_area: Some(63.0),
        ..CellType::default()
    };
    c.types.cells = vec![cell("A"), cell("B")];
    c.types.contact = CELL_SORTING_CONTACT.iter().map(|r| r.to_vec()).collect();
    c.types.start = "A".into();
    c
}

/// The cell-sorting simulation on `labels` (the peers' start: [`peer_labels`]), cells
/// 1..=[`CELL_SORTING_LAST_A`] type A and the others B, its dynamics seeded from `cfg.seed`.
pub fn cell_sorting_simulation(cfg: &Config, labels: &Labels) -> Result<crate::Simulation> {
    cfg.validate("the cell-sorting workload")?;
    let mut sim = init::prepare_labels(cfg, labels)?;
    for id in CELL_SORTING_LAST_A + 1..sim.cells.len() as u32 {
        sim.cells.set_kind(id, TYPE_B);
    }
    sim.resync_energy();
    Ok(sim)
}

/// A `/proc/self/status` memory line (`VmHWM`, `VmRSS`) in bytes; 0 where there is none.
fn status_bytes(field: &str) -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with(field))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<u64>().ok())
        })
        .map_or(0, |kb| kb * 1024)
}

fn peak_rss_bytes() -> u64 {
    status_bytes("VmHWM:")
}

fn result(workload: &str, engine: &EngineConfig, timed: Timed) -> BenchResult {
    let Timed {
        sites,
        mcs,
        seconds,
        moves,
        rss: rss_bytes,
    } = timed;
    let s = seconds.max(1e-9);
    let per_attempt = |n: u64| n as f64 / moves.attempts.max(1) as f64;
    let rate = mcs as f64 * sites as f64 / s;
    let threads = match (engine.sampler, engine.threads) {
        (Sampler::Stripes, 0) => std::thread::available_parallelism().map_or(1, |n| n.get()),
        (Sampler::Stripes, n) => n,
        _ => 1,
    };
    BenchResult {
        workload: workload.to_string(),
        sampler: engine.sampler,
        sites,
        threads,
        mcs,
        seconds,
        mcs_per_second: mcs as f64 / s,
        attempts_per_second: rate,
        runs: 1,
        best_attempts_per_second: rate,
        worst_attempts_per_second: rate,
        peak_rss_bytes: peak_rss_bytes(),
        rss_bytes,
        cpu_level: crate::engine::cpu::level().name(),
        evaluated_fraction: per_attempt(moves.evaluated),
        acceptance: per_attempt(moves.accepted),
        moves,
    }
}

/// One result for several runs of a workload: the median run's figures (the upper median of
/// an even count), with the best and worst attempts per second and the peak memory of all.
/// `runs` must not be empty.
pub fn summarise(mut runs: Vec<BenchResult>) -> BenchResult {
    runs.sort_by(|a, b| a.attempts_per_second.total_cmp(&b.attempts_per_second));
    let n = runs.len();
    let (worst, best) = (runs[0].attempts_per_second, runs[n - 1].attempts_per_second);
    let peak = runs.iter().map(|r| r.peak_rss_bytes).max().unwrap_or(0);
    let mut median = runs.swap_remove(n / 2);
    median.runs = n;
    median.best_attempts_per_second = best;
    median.worst_attempts_per_second = worst;
    median.peak_rss_bytes = peak;
    median
}

/// Checks a workload name before anything runs.
pub fn check_workload(name: &str) -> Result<()> {
    if WORKLOADS.contains(&name) {
        Ok(())
    } else {
        Err(unknown_workload(name))
    }
}

fn unknown_workload(name: &str) -> crate::error::FrothError {
    crate::error::FrothError::config(
        "command line",
        "--workload",
        format!(
            "unknown workload `{name}`; allowed: {}",
            WORKLOADS.join(", ")
        ),
    )
}

/// The study's foam as the benchmarks have always timed it (hexagonal start, T = 2, λ = 2:
/// the defaults before the regime map chose others), pinned so that figures in
/// docs/performance.md stay comparable whatever the defaults become.
pub fn study_workload_config() -> Config {
    let mut c = Config::default();
    c.foam.init = InitSource::Generated(crate::config::Arrangement::Hexagonal);
    c.protocol.temperature = 2.0;
    c.model.lambda_bubble = 2.0;
    c
}

/// The `coarsening` workload's config (see [`COARSENING_SIDE`]).
pub fn coarsening_workload_config(engine: &EngineConfig) -> Config {
    let mut c = Config {
        engine: engine.clone(),
        ..Config::default()
    };
    c.model.boundary_y = BoundaryY::Periodic;
    c.model.lambda_bubble = 0.0;
    c.model.connectivity = engine.sampler != Sampler::Stripes;
    c.cavity.area_ratio = 0.0;
    c.foam.width = COARSENING_SIDE;
    c.foam.height = COARSENING_SIDE;
    c.foam.bubbles = COARSENING_START_BUBBLES;
    c.foam.relax_mcs = 0;
    c.protocol.kind = crate::config::ProtocolKind::Coarsening;
    c.protocol.temperature = 0.0;
    c
}

/// ⟨A⟩ over the live bubbles.
fn mean_bubble_area(sim: &crate::Simulation) -> f64 {
    let ids = sim.cells.cell_ids();
    let (n, total) = ids
        .map(|id| sim.cells.area(id))
        .filter(|&a| a > 0)
        .fold((0u64, 0i64), |(n, t), a| (n + 1, t + a));
    total as f64 / n.max(1) as f64
}

/// A workload's timed part: its sites and MCS, the seconds, the moves made and the resident
/// memory at its end.
struct Timed {
    sites: usize,
    mcs: u64,
    seconds: f64,
    moves: MoveStats,
    rss: u64,
}

/// `run` on `sim` (of `sites` sites) timed: the MCS it ran (its value), the seconds, the moves
/// made (`stats` reads the counters) and the resident memory after, `sim` still held.
fn timed<S>(
    sim: &mut S,
    sites: usize,
    stats: fn(&S) -> MoveStats,
    run: impl FnOnce(&mut S) -> u64,
) -> Timed {
    let before = stats(sim);
    let t = Instant::now();
    let mcs = run(sim);
    let seconds = t.elapsed().as_secs_f64();
    Timed {
        sites,
        mcs,
        seconds,
        moves: stats(sim).since(before),
        rss: status_bytes("VmRSS:"),
    }
}

/// [`timed`] for `mcs` MCS of a 2D simulation at `temperature`.
fn timed_mcs(sim: &mut crate::Simulation, mcs: u64, temperature: f64) -> Timed {
    let sites = sim.grid.sites();
    timed(
        sim,
        sites,
        |s| s.stats,
        |s| {
            s.run_mcs(mcs, temperature);
            mcs
        },
    )
}

/// Runs one workload for `mcs` timed MCS (after its warm-up) with the given engine.
/// `peer_labels` is the peer-foam and cell-sorting workloads' start state ([`peer_labels`]).
pub fn run_workload(
    name: &str,
    mcs: u64,
    peer_labels: &Labels,
    engine: &EngineConfig,
) -> Result<BenchResult> {
    // Each arm reads the resident memory while its simulation still exists.
    let timing = match name {
        "peer-foam" => {
            let mut cfg = peer_config();
            cfg.engine = engine.clone();
            let mut sim = init::prepare_labels(&cfg, peer_labels)?;
            sim.run_mcs(1000, 1.0);
            timed_mcs(&mut sim, mcs, 1.0)
        }
        "cell-sorting" => {
            let cfg = Config {
                engine: engine.clone(),
                ..cell_sorting_config()
            };
            let mut sim = cell_sorting_simulation(&cfg, peer_labels)?;
            sim.run_mcs(1000, CELL_SORTING_TEMPERATURE);
            timed_mcs(&mut sim, mcs, CELL_SORTING_TEMPERATURE)
        }
        "study-63" | "study-99" => {
            let mut cfg = Config {
                engine: engine.clone(),
                ..study_workload_config()
            };
            cfg.foam.bubble_area = if name == "study-63" { 63 } else { 99 };
            let per_cycle = cfg.mcs_per_cycle();
            cfg.protocol.cycles = mcs.div_ceil(per_cycle).max(1);
            let mut exp = Experiment::new(&cfg)?;
            let sites = exp.sim.grid.sites();
            timed(
                &mut exp,
                sites,
                |e| e.sim.stats,
                |e| {
                    while !e.finished() {
                        e.step();
                    }
                    e.sim.mcs
                },
            )
        }
        "large" => {
            let mut cfg = Config {
                engine: engine.clone(),
                ..study_workload_config()
            };
            cfg.model.boundary_y = BoundaryY::Periodic;
            cfg.cavity.area_ratio = 0.0;
            // 4096 × 4096 sites of 63-site hexagons: 8.53 × 7.39 sites per bubble.
            cfg.foam.bubbles_x = 480;
            cfg.foam.bubbles_y = 554;
            cfg.foam.relax_mcs = 5;
            let mut sim = init::prepare(&cfg)?;
            timed_mcs(&mut sim, mcs, cfg.protocol.temperature)
        }
        "dry" | "wet" => {
            let phi = if name == "wet" {
                WET_LIQUID_FRACTION
            } else {
                0.0
            };
            let cfg = wet_workload_config(engine, phi);
            let mut sim = init::prepare(&cfg)?;
            sim.run_mcs(100, cfg.protocol.temperature);
            timed_mcs(&mut sim, mcs, cfg.protocol.temperature)
        }
        "coarsening" => {
            let cfg = coarsening_workload_config(engine);
            let mut sim = init::prepare(&cfg)?;
            sim.sampler = Sampler::Skip;
            while mean_bubble_area(&sim) < COARSENING_LATE_AREA {
                sim.run_mcs(20, 0.0);
            }
            sim.sampler = engine.sampler;
            timed_mcs(&mut sim, mcs, 0.0)
        }
        "foam-3d" => {
            let cfg = foam_3d_workload_config(engine);
            cfg.validate("the foam-3d workload")?;
            let mut sim = init::solid::prepare3(&cfg)?;
            sim.run_mcs(20, FOAM_3D_TEMPERATURE);
            let sites = sim.grid.sites();
            timed(
                &mut sim,
                sites,
                |s| s.stats,
                |s| {
                    s.run_mcs(mcs, FOAM_3D_TEMPERATURE);
                    mcs
                },
            )
        }
        other => return Err(unknown_workload(other)),
    };
    Ok(result(name, engine, timing))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(rate: f64, peak: u64) -> BenchResult {
        let timing = Timed {
            sites: 100,
            mcs: 10,
            seconds: 1000.0 / rate,
            moves: MoveStats::default(),
            rss: 0,
        };
        let mut r = result("peer-foam", &EngineConfig::default(), timing);
        r.peak_rss_bytes = peak;
        r
    }

    #[test]
    fn summary_is_the_median_run_with_best_worst_and_peak_of_all() {
        let s = summarise(vec![run(3.0, 5), run(1.0, 9), run(2.0, 7)]);
        assert_eq!((s.runs, s.peak_rss_bytes), (3, 9));
        assert!((s.attempts_per_second - 2.0).abs() < 1e-9);
        assert!((s.best_attempts_per_second - 3.0).abs() < 1e-9);
        assert!((s.worst_attempts_per_second - 1.0).abs() < 1e-9);
        // An even count reports the upper median.
        let s = summarise(vec![run(4.0, 1), run(1.0, 1), run(3.0, 1), run(2.0, 1)]);
        assert!((s.attempts_per_second - 3.0).abs() < 1e-9);
    }
}
