//! `froth.Simulation`: a foam in memory, run by its protocol (`substep`, `cycle`, `run`, as
//! `froth run` does, byte for byte) or by hand (`run_mcs`, `slide_to`, `measure`), read as
//! numpy arrays, and saved as a run directory the CLI continues and `froth fit` reads.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use froth::bounds;
use froth::config::{Config, ProtocolKind};
use froth::experiment::output::{read_tracks, snapshot_files};
use froth::experiment::TrackPoint;
use froth::experiment::{self, checkpoint, Advance, Experiment, Logs, RunDir, Summary};
use froth::io::image::foam_png;
use froth::measure::{cell_shape, cell_stats};

use crate::config::{config_from, PyConfig};
use crate::convert::{columns, columns_of_csv, record, to_python};
use crate::interrupt::{in_slices, Bar};
use crate::{bad_argument, py_err, real, unsigned};

/// A snapshot's files, named as in `snapshots/`.
type SnapshotFiles = Vec<(String, Vec<u8>)>;

/// A foam simulation in memory.
///
/// `Simulation(config, seed)` builds the initial foam of `config` (a `Config`, a dict of keys,
/// a TOML path or None for the default) and measures it at MCS 0. Its protocol runs with
/// `substep()`, `cycle()` and `run()`, exactly as `froth run` runs it; `run_mcs`, `slide_to`
/// and `measure` act by hand, outside the protocol. `save(dir)` writes a run directory.
#[pyclass(name = "Simulation", module = "froth")]
#[derive(Clone)]
pub struct PySimulation {
    exp: Experiment,
    /// Snapshots the protocol asked for, kept for `save`.
    snapshots: Vec<SnapshotFiles>,
    /// Every track point measured, for `save` and `tracks`.
    tracks: Vec<TrackPoint>,
    /// Seconds spent running MCS, as `meta.json` records them.
    seconds: f64,
    /// The temperature of the last `run_mcs`, given to rows measured by hand.
    temperature: f64,
}

/// How far a protocol call runs.
#[derive(Clone, Copy)]
enum Until {
    /// The next measurement.
    Measurement,
    /// This many measurements done in all.
    Measurements(u64),
    End,
}

impl PySimulation {
    fn from_experiment(exp: Experiment, snapshots: Vec<SnapshotFiles>, seconds: f64) -> Self {
        let temperature = exp.config.protocol.temperature;
        let mut s = Self {
            exp,
            snapshots,
            tracks: Vec::new(),
            seconds,
            temperature,
        };
        s.tracks.extend(s.exp.take_tracks());
        s
    }

    /// Runs the protocol to `until`, as `froth run` does: the same steps, measurements and
    /// snapshots; Ctrl-C stops it between two MCS (the protocol continues from there).
    fn advance(&mut self, py: Python<'_>, until: Until, progress: bool) -> PyResult<()> {
        let total = self.exp.total_substeps();
        let bar = Bar::new(py, progress, total, "measurements")?;
        bar.update(self.exp.substeps_done())?;
        let done = AtomicU64::new(self.exp.substeps_done());
        let start = Instant::now();
        let Self {
            exp,
            snapshots,
            tracks,
            ..
        } = self;
        let target = match until {
            Until::Measurement => exp.substeps_done() + 1,
            Until::Measurements(n) => n,
            Until::End => u64::MAX,
        };
        let result = in_slices(
            py,
            |deadline| loop {
                if exp.finished() || exp.substeps_done() >= target {
                    return Some(Ok(()));
                }
                let pause = || Instant::now() >= deadline;
                let advance = exp.advance(0, &mut |_, _| {}, &pause);
                tracks.extend(exp.take_tracks());
                done.store(exp.substeps_done(), Ordering::Relaxed);
                if exp.snapshot_after(advance) {
                    match snapshot_files(exp) {
                        Ok(files) => snapshots.push(files),
                        Err(e) => return Some(Err(e)),
                    }
                }
                if advance == Advance::Paused {
                    return None;
                }
            },
            || bar.update(done.load(Ordering::Relaxed)),
        );
        self.seconds += start.elapsed().as_secs_f64();
        bar.update(self.exp.substeps_done())?;
        bar.close()?;
        result?.map_err(py_err)
    }

    /// The foam's PNG at `scale` pixels a site, for `foam_png` and Jupyter alike; a picture
    /// over the bound is refused before it is drawn.
    fn picture<'py>(&self, py: Python<'py>, scale: usize) -> PyResult<Bound<'py, PyBytes>> {
        let grid = &self.exp.sim.grid;
        if let Some(m) = bounds::picture_too_large(grid.width(), grid.height(), scale) {
            return Err(crate::bad_argument(format!("scale: {m}")));
        }
        let bytes = foam_png(&self.exp.sim.grid, &self.exp.sim.cells, scale).map_err(py_err)?;
        Ok(PyBytes::new(py, &bytes))
    }

    fn last_row<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.exp.rows.last().map(|r| record(py, r)).transpose()
    }

    fn summary_now(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        match Summary::from_rows(&self.exp.config, &self.exp.rows) {
            Some(s) => to_python(py, &s),
            None => Ok(py.None()),
        }
    }
}

/// Writes the run directory of `sim` at `dir`, built beside it and renamed into place, so a
/// failure leaves nothing half-written.
fn save_run(sim: &PySimulation, dir: &Path) -> froth::Result<()> {
    if dir.exists() && std::fs::read_dir(dir).is_ok_and(|mut d| d.next().is_some()) {
        return Err(froth::FrothError::Input {
            path: dir.to_path_buf(),
            message: "holds files already: save into a new or empty directory".into(),
        });
    }
    let name = dir
        .file_name()
        .map_or_else(|| "run".to_string(), |n| n.to_string_lossy().into_owned());
    let parent = dir
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent)
        .map_err(|e| froth::FrothError::io(format!("cannot create {}", parent.display()), e))?;
    let partial = parent.join(format!(".{name}.partial-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&partial);
    let written = write_run(sim, &partial).and_then(|()| {
        if dir.exists() {
            // An empty directory the user made: rename(2) replaces it.
            std::fs::remove_dir(dir).map_err(|e| {
                froth::FrothError::io(format!("cannot replace {}", dir.display()), e)
            })?;
        }
        std::fs::rename(&partial, dir)
            .map_err(|e| froth::FrothError::io(format!("cannot create {}", dir.display()), e))
    });
    if written.is_err() {
        let _ = std::fs::remove_dir_all(&partial);
    }
    written
}

fn write_run(sim: &PySimulation, root: &Path) -> froth::Result<()> {
    let exp = &sim.exp;
    let dir = RunDir::create(root)?;
    dir.write_config(&exp.config)?;
    dir.write_cell_types(exp)?;
    for files in &sim.snapshots {
        dir.write_snapshot_files(files)?;
    }
    let mut logs = Logs::write(root, &exp.config, &exp.rows, &sim.tracks)?;
    if exp.finished() {
        experiment::finish(&dir, exp, &mut logs, sim.seconds)?;
    } else {
        // No snapshot of the state saved: the directory holds the protocol's snapshots only,
        // as a stopped `froth run` does (the foam table of the finished run reads them all).
        logs.sync()?;
        checkpoint::save(root, exp, &logs, sim.seconds)?;
    }
    Ok(())
}

/// The snapshot files in `root/snapshots` up to MCS `mcs`, grouped by MCS.
fn read_snapshots(root: &Path, mcs: u64) -> froth::Result<Vec<SnapshotFiles>> {
    let dir = root.join("snapshots");
    let mut by_mcs: std::collections::BTreeMap<u64, SnapshotFiles> = Default::default();
    let entries = std::fs::read_dir(&dir)
        .map_err(|e| froth::FrothError::io(format!("cannot read {}", dir.display()), e))?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(at) = name
            .rsplit_once('_')
            .and_then(|(_, rest)| rest.split('.').next())
            .and_then(|n| n.parse::<u64>().ok())
        else {
            continue;
        };
        if at <= mcs {
            let bytes = std::fs::read(entry.path())
                .map_err(|e| froth::FrothError::io(format!("cannot read {name}"), e))?;
            by_mcs.entry(at).or_default().push((name, bytes));
        }
    }
    Ok(by_mcs.into_values().collect())
}

#[pymethods]
impl PySimulation {
    #[new]
    #[pyo3(signature = (config = None, seed = None))]
    fn py_new(
        py: Python<'_>,
        config: Option<&Bound<'_, PyAny>>,
        seed: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let mut cfg = config_from(config)?.inner;
        if let Some(s) = seed.filter(|s| !s.is_none()) {
            cfg.seed = unsigned(s, "seed", bounds::SEED)?;
        }
        if cfg.is_3d() {
            // A bad 3D config gets the message `froth run` gives it; a good one is refused
            // because a Simulation steps a 2D foam.
            py.detach(|| froth::init::solid::prepare3(&cfg))
                .map_err(py_err)?;
            return Err(bad_argument(format!(
                "foam.depth = {}: a Simulation steps 2D foams only; run a 3D config with froth.run(config, out=...) (or `froth run`) and read it with froth.open_run: its lattices are [z, y, x] arrays",
                cfg.foam.depth
            )));
        }
        let exp = py.detach(|| Experiment::new(&cfg)).map_err(py_err)?;
        let first = snapshot_files(&exp).map_err(py_err)?;
        Ok(Self::from_experiment(exp, vec![first], 0.0))
    }

    /// Continues the run saved in `dir` (by `save`, or a `froth run` that was stopped) from its
    /// checkpoint, as `froth run --resume` would; the directory itself is left as resume
    /// leaves it (rows past the checkpoint cut back).
    #[staticmethod]
    fn load(py: Python<'_>, dir: PathBuf) -> PyResult<Self> {
        let opened = RunDir::open(&dir).map_err(py_err)?;
        if opened.is_complete() {
            return Err(bad_argument(format!(
                "{}: the run is complete, so there is no state to continue; read it with froth.open_run",
                dir.display()
            )));
        }
        let ck = dir.join(checkpoint::FILE_NAME);
        if !ck.is_file() {
            return Err(bad_argument(format!(
                "{}: no checkpoint (the run stopped before its first); resume it with `froth run --resume`",
                dir.display()
            )));
        }
        let config = Config::from_file(&dir.join("config.toml")).map_err(py_err)?;
        let resumed = py
            .detach(|| checkpoint::load(&ck, &config))
            .map_err(py_err)?;
        let mcs = resumed.experiment.sim.mcs;
        let snapshots = read_snapshots(&dir, mcs).map_err(py_err)?;
        let mut sim =
            Self::from_experiment(resumed.experiment, snapshots, resumed.dynamics_seconds);
        if sim.exp.config.output.tracks {
            sim.tracks = read_tracks(&dir).map_err(py_err)?;
        }
        drop(resumed.logs);
        drop(opened);
        Ok(sim)
    }

    /// An independent copy of the whole state (lattice, random stream, protocol position,
    /// rows, snapshots): it goes on exactly as this one would, to branch a trajectory.
    fn copy(&self) -> Self {
        self.clone()
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.clone()
    }

    /// Runs `n` Monte Carlo steps by hand at `temperature` (default: `protocol.temperature`),
    /// one MCS at a time as the protocol runs them, so `run_mcs(a); run_mcs(b)` is
    /// `run_mcs(a + b)`. The protocol's position does not move. Ctrl-C stops between two MCS.
    #[pyo3(signature = (n, temperature = None, progress = false))]
    fn run_mcs(
        &mut self,
        py: Python<'_>,
        n: &Bound<'_, PyAny>,
        temperature: Option<f64>,
        progress: bool,
    ) -> PyResult<()> {
        let n = unsigned(n, "n", bounds::MCS)?;
        let t = real(
            temperature.unwrap_or(self.exp.config.protocol.temperature),
            "temperature",
            bounds::TEMPERATURE,
        )?;
        self.temperature = t;
        let bar = Bar::new(py, progress, n, "MCS")?;
        let done = AtomicU64::new(0);
        let start = Instant::now();
        let sim = &mut self.exp.sim;
        let result = in_slices(
            py,
            |deadline| {
                let mut k = done.load(Ordering::Relaxed);
                while k < n {
                    sim.run_mcs(1, t);
                    k += 1;
                    if Instant::now() >= deadline {
                        break;
                    }
                }
                done.store(k, Ordering::Relaxed);
                (k == n).then_some(())
            },
            || bar.update(done.load(Ordering::Relaxed)),
        );
        self.seconds += start.elapsed().as_secs_f64();
        bar.update(done.load(Ordering::Relaxed))?;
        bar.close()?;
        result
    }

    /// Slides the rows by hand so that the lattice is sheared to `angle_deg` (strain tan θ),
    /// as the study's slides do; the energy and sampler follow. The angle is strictly between
    /// -45 and 45 degrees, as a stage's `to_deg` and `froth view --live`'s angle are
    /// (`shear_to` takes any strain).
    fn slide_to(&mut self, angle_deg: f64) -> PyResult<()> {
        let a = real(angle_deg, "angle_deg", bounds::SHEAR_ANGLE)?;
        self.exp.slide_to_strain(a.to_radians().tan());
        Ok(())
    }

    /// Slides the rows by hand by `angle_deg` more than the current angle.
    fn slide_by(&mut self, angle_deg: f64) -> PyResult<()> {
        let to = self.exp.shear.angle_deg() + angle_deg;
        let a = real(
            to,
            "the angle slid to (current + angle_deg)",
            bounds::SHEAR_ANGLE,
        )?;
        self.exp.slide_to_strain(a.to_radians().tan());
        Ok(())
    }

    /// Slides the rows by hand to the shear strain `strain` (x is periodic: any finite strain).
    fn shear_to(&mut self, strain: f64) -> PyResult<()> {
        let strain = real(strain, "strain", bounds::STRAIN)?;
        self.exp.slide_to_strain(strain);
        Ok(())
    }

    /// Measures a row now (phase "manual", at the last `run_mcs` temperature) and returns it;
    /// it joins `rows` and the saved `timeseries.csv`.
    fn measure<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let row = self.exp.measure_now(self.temperature);
        record(py, row)
    }

    /// Runs the protocol to its next measurement (the study: one sub-step — a slide and its
    /// hot and cold MCS) and returns that row, or None when the protocol is done.
    #[pyo3(signature = (progress = false))]
    fn substep<'py>(
        &mut self,
        py: Python<'py>,
        progress: bool,
    ) -> PyResult<Option<Bound<'py, PyDict>>> {
        if self.exp.finished() {
            return Ok(None);
        }
        self.advance(py, Until::Measurement, progress)?;
        self.last_row(py)
    }

    /// Runs the study's protocol to the end of the current shear cycle (four sub-steps) and
    /// returns its last row (None when done); only for `protocol.kind = "cycles"`.
    #[pyo3(signature = (progress = false))]
    fn cycle<'py>(
        &mut self,
        py: Python<'py>,
        progress: bool,
    ) -> PyResult<Option<Bound<'py, PyDict>>> {
        if self.exp.config.protocol.kind != ProtocolKind::Cycles {
            return Err(bad_argument(format!(
                "cycle(): the protocol is {:?}, and only \"cycles\" has shear cycles; use substep() or run()",
                self.exp.config.protocol.kind.name()
            )));
        }
        if self.exp.finished() {
            return Ok(None);
        }
        let next = (self.exp.substeps_done() / 4 + 1) * 4;
        self.advance(py, Until::Measurements(next), progress)?;
        self.last_row(py)
    }

    /// Runs the protocol to its end and returns the summary of its rows (τ fit, eccentricity,
    /// T1s...), as `summary.json` holds it.
    #[pyo3(signature = (progress = false))]
    fn run(&mut self, py: Python<'_>, progress: bool) -> PyResult<Py<PyAny>> {
        self.advance(py, Until::End, progress)?;
        self.summary_now(py)
    }

    /// Writes a run directory at `dir` (new or empty): `config.toml`, `timeseries.csv`,
    /// `tracks.csv`, the protocol's snapshots; when the protocol is done also `summary.json`,
    /// `meta.json` and the rest, exactly as `froth run` leaves them; otherwise a checkpoint
    /// (the state saved is in it, not in a snapshot), so that `froth run --resume DIR` or
    /// `Simulation.load(DIR)` continues as the protocol would have. Returns `dir`.
    fn save(&self, py: Python<'_>, dir: PathBuf) -> PyResult<PathBuf> {
        py.detach(|| save_run(self, &dir)).map_err(py_err)?;
        Ok(dir)
    }

    /// The lattice as a new numpy uint32 array `[y, x]` (y = 0 the bottom row; 0 the cavity or
    /// medium, bubbles 1..): a copy, yours to keep and change.
    #[getter]
    fn lattice<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<u32>>> {
        let g = &self.exp.sim.grid;
        let a = Array2::from_shape_vec((g.height(), g.width()), g.interior())
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
        Ok(PyArray2::from_owned_array(py, a))
    }

    /// The type of every site as a new numpy uint8 array `[y, x]`, as `lattice` is laid out:
    /// 0 the medium (the cavity), 1.. the config's `[[types.cells]]` in order (the study's
    /// preset: 1 the bubbles); `type_names[k]` names type k.
    fn types<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<u8>>> {
        let (g, cells) = (&self.exp.sim.grid, &self.exp.sim.cells);
        let kinds: Vec<u8> = g.interior().iter().map(|&id| cells.kind(id)).collect();
        let a = Array2::from_shape_vec((g.height(), g.width()), kinds)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
        Ok(PyArray2::from_owned_array(py, a))
    }

    /// The type of every cell as a new numpy uint8 array: entry `id` is cell `id`'s type (0 for
    /// id 0, the medium), as a typed run's `cell_types.npy` holds it.
    fn cell_types<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u8>> {
        PyArray1::from_slice(py, self.exp.sim.cells.kinds())
    }

    /// The names of the types by index: the medium, then the config's types in order (the
    /// study's preset: `["cavity", "bubble"]`).
    #[getter]
    fn type_names(&self) -> Vec<String> {
        self.exp.config.cell_types().names
    }

    /// The foam as a PNG image (the picture a snapshot's `foam_<MCS>.png` holds), each site
    /// `scale` pixels wide; returns the PNG file's bytes.
    #[pyo3(signature = (scale = None))]
    fn foam_png<'py>(
        &self,
        py: Python<'py>,
        scale: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyBytes>> {
        let scale = match scale {
            Some(s) if !s.is_none() => unsigned(s, "scale", bounds::PNG_SCALE)?,
            _ => 2,
        };
        self.picture(py, scale as usize)
    }

    /// Jupyter shows a simulation as its foam.
    fn _repr_png_<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        self.picture(py, 2)
    }

    /// Every cell present, as numpy columns: id, type (0 cavity/medium, 1 bubble, 2 wall),
    /// area, perimeter, sides, x, y (centre) and target (area).
    #[getter]
    fn cells<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (grid, cells) = (&self.exp.sim.grid, &self.exp.sim.cells);
        let stats = cell_stats(grid, cells);
        let dict = columns(
            py,
            &stats,
            Some(&["id", "type", "area", "perimeter", "sides", "x", "y"]),
        )?;
        let targets: Vec<f64> = stats.iter().map(|s| cells.target(s.id)).collect();
        dict.set_item("target", numpy::PyArray1::from_vec(py, targets))?;
        Ok(dict)
    }

    /// The cavity's shape now: area, centre x and y, eccentricity (1 − minor/major axis),
    /// orientation_deg, and the second moments l1 ≥ l2; None without a cavity.
    #[getter]
    fn cavity<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let reference = self.exp.recorder.cavity_reference;
        let Some(s) = cell_shape(&self.exp.sim.grid, 0, reference) else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("area", s.area)?;
        d.set_item("x", s.x)?;
        d.set_item("y", s.y)?;
        d.set_item("eccentricity", s.eccentricity)?;
        d.set_item("orientation_deg", s.orientation_deg)?;
        d.set_item("l1", s.l1)?;
        d.set_item("l2", s.l2)?;
        Ok(Some(d))
    }

    /// Every row measured, as numpy columns named as in `timeseries.csv` (a typed run's type
    /// columns, `boundary.A.B`, `sorting.A`, …, included).
    #[getter]
    fn rows<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let types = froth::experiment::TypeColumns::of(&self.exp.config);
        let bytes = froth::experiment::types::timeseries_csv(&self.exp.rows, types.as_ref(), true)
            .map_err(py_err)?;
        columns_of_csv(py, &bytes)
    }

    /// `rows` as a pandas DataFrame.
    #[getter]
    fn timeseries<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas").map_err(|_| {
            pyo3::exceptions::PyImportError::new_err(
                "timeseries needs pandas (pip install pandas); rows gives the same columns as numpy arrays",
            )
        })?;
        pandas.call_method1("DataFrame", (self.rows(py)?,))
    }

    /// The bubbles' track points so far, as numpy columns named as in `tracks.csv`.
    #[getter]
    fn tracks<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let names = [
            "mcs", "id", "x", "y", "affine_x", "area", "sides", "boundary",
        ];
        columns(py, &self.tracks, Some(&names))
    }

    /// The summary of the rows so far (as `summary.json` holds it, less what needs the run
    /// directory).
    #[getter]
    fn summary(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.summary_now(py)
    }

    /// Monte Carlo steps run.
    #[getter]
    fn mcs(&self) -> u64 {
        self.exp.sim.mcs
    }

    /// The total energy H now (recounted if a slide left it stale).
    #[getter]
    fn energy(&mut self) -> f64 {
        self.exp.sim.correct_energy()
    }

    /// Accepted copies / attempted copies since MCS 0.
    #[getter]
    fn acceptance(&self) -> f64 {
        let s = self.exp.sim.stats;
        if s.attempts == 0 {
            0.0
        } else {
            s.accepted as f64 / s.attempts as f64
        }
    }

    /// Copy attempts since MCS 0.
    #[getter]
    fn attempts(&self) -> u64 {
        self.exp.sim.stats.attempts
    }

    /// The shear strain γ the rows are slid to.
    #[getter]
    fn strain(&self) -> f64 {
        self.exp.shear.gamma()
    }

    /// The shear angle θ = atan γ, degrees.
    #[getter]
    fn angle_deg(&self) -> f64 {
        self.exp.shear.angle_deg()
    }

    /// T1s (neighbour swaps) counted by the last measurement since the one before.
    #[getter]
    fn t1(&self) -> u64 {
        self.exp.rows.last().map_or(0, |r| r.t1)
    }

    /// Lattice width and height, sites.
    #[getter]
    fn shape(&self) -> (usize, usize) {
        (self.exp.sim.grid.height(), self.exp.sim.grid.width())
    }

    /// Measurements the protocol has made, and of the whole protocol.
    #[getter]
    fn progress(&self) -> (u64, u64) {
        (self.exp.substeps_done(), self.exp.total_substeps())
    }

    /// Whether the protocol has run to its end.
    #[getter]
    fn finished(&self) -> bool {
        self.exp.finished()
    }

    /// A copy of the config (with its seed).
    #[getter]
    fn config(&self) -> PyConfig {
        PyConfig::new_inner(self.exp.config.clone(), None)
    }

    #[getter]
    fn seed(&self) -> u64 {
        self.exp.config.seed
    }

    fn __repr__(&self) -> String {
        let (done, total) = (self.exp.substeps_done(), self.exp.total_substeps());
        format!(
            "froth.Simulation({}×{} sites, MCS {}, protocol {:?} at {done}/{total} measurements, seed {})",
            self.exp.sim.grid.width(),
            self.exp.sim.grid.height(),
            self.exp.sim.mcs,
            self.exp.config.protocol.kind.name(),
            self.exp.config.seed
        )
    }
}
