//! `froth run`: start or resume one experiment, with a progress bar; signals stop it at a checkpoint.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use froth::experiment::{self, Hooks, Outcome, Progress};
use froth::{Config, Result};

use super::signals::{interrupted_code, STOP};

pub(super) fn default_run_dir(seed: u64) -> PathBuf {
    PathBuf::from("runs").join(format!("{}-seed{seed}", froth::io::clock::utc_stamp()))
}

/// Starts `cfg` in `out`, or resumes the run in `out` when `cfg` is `None`.
pub(super) fn run(cfg: Option<&Config>, out: &Path) -> Result<i32> {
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
        Outcome::Interrupted {
            substeps_done,
            mcs_into_substep,
        } => {
            let inside = if mcs_into_substep > 0 {
                format!(" and {mcs_into_substep} MCS into the next")
            } else {
                String::new()
            };
            eprintln!(
                "interrupted after {substeps_done} of the run's sub-steps{inside}; checkpoint written. Continue with:\n  froth run --resume {}",
                out.display()
            );
            Ok(interrupted_code())
        }
    }
}
