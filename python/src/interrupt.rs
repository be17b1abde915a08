//! Long calls run without the GIL, in slices: between two slices the GIL is taken back to
//! check for signals (Ctrl-C raises KeyboardInterrupt within a slice's time) and to update a
//! progress bar. A slice ends only between two MCS, so an interrupted engine is consistent.

use std::time::{Duration, Instant};

use pyo3::prelude::*;

/// The longest a slice runs before Python gets the GIL back.
pub const SLICE: Duration = Duration::from_millis(50);

/// Calls `work(deadline)` without the GIL until it returns `Some`; between calls, checks
/// signals and calls `between`. `work` must return by `deadline` (or soon after its MCS).
pub fn in_slices<T: Send>(
    py: Python<'_>,
    mut work: impl FnMut(Instant) -> Option<T> + Send,
    mut between: impl FnMut() -> PyResult<()>,
) -> PyResult<T> {
    loop {
        let deadline = Instant::now() + SLICE;
        if let Some(done) = py.detach(|| work(deadline)) {
            return Ok(done);
        }
        py.check_signals()?;
        between()?;
    }
}

/// An optional progress bar drawn by `froth._progress` (tqdm when installed, else a line of
/// text); `None` when the call was not asked for one.
pub struct Bar<'py>(Option<Bound<'py, PyAny>>);

impl<'py> Bar<'py> {
    pub fn new(py: Python<'py>, show: bool, total: u64, unit: &str) -> PyResult<Self> {
        if !show {
            return Ok(Self(None));
        }
        let module = py.import("froth._progress")?;
        Ok(Self(Some(module.call_method1("bar", (total, unit))?)))
    }

    pub fn update(&self, done: u64) -> PyResult<()> {
        if let Some(b) = &self.0 {
            b.call_method1("update_to", (done,))?;
        }
        Ok(())
    }

    pub fn close(&self) -> PyResult<()> {
        if let Some(b) = &self.0 {
            b.call_method0("close")?;
        }
        Ok(())
    }
}
