//! `froth run`: start or resume one experiment, with a progress bar and Ctrl-C handling.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use froth::experiment::{self, Hooks, Outcome, Progress};
use froth::{Config, Result};

pub(super) fn default_run_dir(seed: u64) -> PathBuf {
    PathBuf::from("runs").join(format!("{}-seed{seed}", utc_stamp()))
}

/// `YYYYmmdd-HHMMSS` in UTC, from the system clock.
pub(super) fn utc_stamp() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() as i64);
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil-from-days (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}{m:02}{d:02}-{:02}{:02}{:02}",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// Set by Ctrl-C: the run finishes its sub-step, writes a checkpoint and stops.
pub(super) static STOP: AtomicBool = AtomicBool::new(false);

/// Exit code of a run stopped by Ctrl-C (128 + SIGINT, as shells expect).
pub const INTERRUPTED: i32 = 130;

/// Starts `cfg` in `out`, or resumes the run in `out` when `cfg` is `None`.
pub(super) fn run(cfg: Option<&Config>, out: &Path) -> Result<i32> {
    // A second handler cannot be installed in one process; the first stays valid.
    let _ = ctrlc::set_handler(|| STOP.store(true, Ordering::SeqCst));
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:30} cycle {msg} [{elapsed_precise}]")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut on_progress = |p: &Progress| {
        bar.set_length(p.cycles * 4);
        bar.set_position(p.substep);
        bar.set_message(format!(
            "{}/{}  e = {:.4}  {:.0} MCS/s  {:.2e} attempts/s",
            p.cycle, p.cycles, p.eccentricity, p.mcs_per_second, p.attempts_per_second
        ));
    };
    let hooks = Hooks {
        on_progress: &mut on_progress,
        stop: &STOP,
    };
    let result = match cfg {
        Some(cfg) => experiment::run(cfg, out, hooks),
        None => experiment::resume(out, hooks),
    };
    bar.finish_and_clear();
    match result? {
        Outcome::Complete(summary) => {
            let shape = if summary.eccentricity_initial.is_nan() {
                "no cavity".to_string()
            } else {
                format!(
                    "e {:.4} → {:.4}",
                    summary.eccentricity_initial, summary.eccentricity_final
                )
            };
            eprintln!(
                "done: {} cycles, {shape}; results in {}",
                summary.cycles,
                out.display()
            );
            Ok(0)
        }
        Outcome::AlreadyComplete => {
            eprintln!("{} is already complete; nothing to do", out.display());
            Ok(0)
        }
        Outcome::Interrupted { substeps_done } => {
            eprintln!(
                "interrupted after {} of the run's sub-steps; checkpoint written. Continue with:\n  froth run --resume {}",
                substeps_done,
                out.display()
            );
            Ok(INTERRUPTED)
        }
    }
}
