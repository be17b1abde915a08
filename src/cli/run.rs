//! `froth run`: start or resume one experiment, with a progress bar; signals stop it at a checkpoint.

use std::io::IsTerminal;
use std::path::Path;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use froth::experiment::{self, Hooks, Outcome, Progress};
use froth::{Config, Result};

use super::console::errln;
use super::signals::{interrupted_code, STOP};

/// Starts `cfg` in a new directory under `runs/` ([`froth::experiment::output::claim_run_dir`]);
/// a run that cannot start takes its empty directory away again.
pub(super) fn run_in_default_dir(cfg: &Config) -> Result<i32> {
    let out = froth::experiment::output::claim_run_dir(Path::new("runs"), cfg.seed)?;
    let result = run(Some(cfg), &out);
    if result.is_err() {
        // Only an empty directory goes: nothing the run wrote is removed.
        let _ = std::fs::remove_dir(&out);
    }
    result
}

/// Starts `cfg` in `out`, or resumes the run in `out` when `cfg` is `None`.
pub(super) fn run(cfg: Option<&Config>, out: &Path) -> Result<i32> {
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    // A resumed run's kind is in its directory (an unreadable config is reported below).
    let kind = match cfg {
        Some(c) => Some(c.protocol.kind),
        None => Config::from_file(&out.join("config.toml"))
            .ok()
            .map(|c| c.protocol.kind),
    };
    // Shear cycles count cycles; the other kinds count measurements.
    let coarsening = kind.is_some_and(|k| k != froth::config::ProtocolKind::Cycles);
    let unit = if coarsening { "measurement" } else { "cycle" };
    bar.set_style(
        ProgressStyle::with_template(&format!("{{bar:30}} {unit} {{msg}} [{{elapsed_precise}}]"))
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut on_progress = |p: &Progress| {
        bar.set_length(p.substeps_total);
        bar.set_position(p.substep);
        bar.set_message(if coarsening {
            format!(
                "{}/{}  MCS {}  {} bubbles  {:.0} MCS/s  {:.2e} attempts/s",
                p.substep,
                p.substeps_total,
                p.mcs,
                p.bubbles,
                p.mcs_per_second,
                p.attempts_per_second
            )
        } else {
            format!(
                "{}/{}  e = {:.4}  {:.0} MCS/s  {:.2e} attempts/s",
                p.cycle, p.cycles, p.eccentricity, p.mcs_per_second, p.attempts_per_second
            )
        });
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
            let what = if kind == Some(froth::config::ProtocolKind::Stages) {
                format!(
                    "{} MCS, strain {:.4} at the end, {shape}",
                    summary.mcs, summary.strain_final
                )
            } else if coarsening {
                format!(
                    "{} MCS, {} bubbles left",
                    summary.mcs, summary.bubbles_alive_final
                )
            } else {
                format!("{} cycles, {shape}", summary.cycles)
            };
            errln!("done: {what}; results in {}", out.display());
            Ok(0)
        }
        Outcome::Complete3(summary) => {
            errln!(
                "done: a 3D run of {} MCS, {} bubbles left (from {}), strain {:.4} at the end; results in {}",
                summary.mcs,
                summary.bubbles_final,
                summary.bubbles_initial,
                summary.strain_final,
                out.display()
            );
            Ok(0)
        }
        Outcome::AlreadyComplete => {
            errln!(
                "{} is already complete; nothing to do (remove it to run it again)",
                out.display()
            );
            Ok(0)
        }
        Outcome::Interrupted {
            substeps_done,
            mcs_into_substep,
        } => {
            let inside = if mcs_into_substep > 0 {
                format!(" and {mcs_into_substep} MCS into the step then running")
            } else {
                String::new()
            };
            errln!(
                "interrupted after {substeps_done} of the run's measurements{inside}; checkpoint written. Continue with:\n  froth run --resume {}",
                out.display()
            );
            Ok(interrupted_code())
        }
    }
}
