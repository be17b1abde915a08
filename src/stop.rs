//! Requests to stop a running experiment early, at a point where it can checkpoint and later
//! continue byte-identically: at the end of the current sub-step (the gentle stop), or at the end
//! of the current Monte Carlo step (the urgent one, for when a sub-step is too long to wait for).
//! A signal handler, a grace-period timer or a test sets them; the protocol loop reads them.

use std::sync::atomic::{AtomicBool, Ordering};

/// Shared, lock-free stop requests; `const`-constructible for statics.
#[derive(Debug, Default)]
pub struct Stop {
    substep: AtomicBool,
    mcs: AtomicBool,
}

impl Stop {
    pub const fn new() -> Self {
        Self {
            substep: AtomicBool::new(false),
            mcs: AtomicBool::new(false),
        }
    }

    /// Finish the current sub-step, checkpoint and return.
    pub fn request(&self) {
        self.substep.store(true, Ordering::SeqCst);
    }

    /// Finish the current MCS (inside a sub-step if need be), checkpoint and return.
    pub fn request_now(&self) {
        self.substep.store(true, Ordering::SeqCst);
        self.mcs.store(true, Ordering::SeqCst);
    }

    /// Whether any stop was asked for.
    pub fn requested(&self) -> bool {
        self.substep.load(Ordering::SeqCst)
    }

    /// Whether the run must stop at the next MCS boundary.
    pub fn urgent(&self) -> bool {
        self.mcs.load(Ordering::SeqCst)
    }
}
