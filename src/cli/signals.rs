//! Signals that ask a run to stop where it can continue: SIGINT (Ctrl-C), SIGTERM (`kill`,
//! `scancel`, a batch system's time limit) and SIGHUP (a closed terminal). The first finishes
//! the current sub-step — or, once the grace period has passed, the current MCS — writes a
//! checkpoint and exits with 128 + the signal's number; a second signal cuts the grace period
//! short; a third exits at once (the last checkpoint stays valid).

use std::sync::atomic::{AtomicI32, Ordering};
use std::sync::Once;
use std::time::Duration;

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
use signal_hook::iterator::Signals;

use froth::Stop;

use super::console::errln;

/// What every running experiment of this process watches.
pub static STOP: Stop = Stop::new();

/// The first signal received (0: none).
static SIGNAL: AtomicI32 = AtomicI32::new(0);

/// Seconds a sub-step may take to finish after the first signal before the run stops at the
/// end of its MCS instead.
pub const DEFAULT_GRACE_SECONDS: f64 = 10.0;

/// Starts listening (once per process); `grace` as above.
pub fn install(grace: Duration) {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let Ok(mut signals) = Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
            errln!("warning: cannot install signal handlers; a signal will end froth without a checkpoint");
            return;
        };
        std::thread::spawn(move || {
            let mut received = 0;
            for signal in signals.forever() {
                received += 1;
                let name = signal_name(signal);
                match received {
                    1 => {
                        SIGNAL.store(signal, Ordering::SeqCst);
                        STOP.request();
                        errln!(
                            "\n{name}: finishing the sub-step (the MCS after {:.0} s), then writing a checkpoint",
                            grace.as_secs_f64()
                        );
                        std::thread::spawn(move || {
                            std::thread::sleep(grace);
                            STOP.request_now();
                        });
                    }
                    2 => {
                        STOP.request_now();
                        errln!("\n{name} again: stopping at the end of this MCS");
                    }
                    _ => {
                        errln!("\n{name} a third time: exiting now; the last checkpoint stays");
                        std::process::exit(128 + SIGNAL.load(Ordering::SeqCst));
                    }
                }
            }
        });
    });
}

/// The exit code of a run stopped by a signal: 128 + the signal's number (130 for SIGINT,
/// 143 for SIGTERM, 129 for SIGHUP), as shells and batch systems expect.
pub fn interrupted_code() -> i32 {
    128 + match SIGNAL.load(Ordering::SeqCst) {
        0 => SIGINT,
        s => s,
    }
}

fn signal_name(signal: i32) -> &'static str {
    match signal {
        SIGINT => "SIGINT",
        SIGTERM => "SIGTERM",
        SIGHUP => "SIGHUP",
        _ => "signal",
    }
}
