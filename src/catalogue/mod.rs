//! The one catalogue of what a run directory shows: which figures it gets, which colourings its
//! snapshots offer and which summary columns stand for it in a list, decided from what the
//! directory holds (its protocol, its timeseries columns, snapshots, `msd.csv`, `summary.json`)
//! and from nothing else. `froth plot` draws the figures to files, `froth view` sends the same
//! figures to its page; a figure added here appears in both.
//!
//! - [`chart`]: charts as data, the one palette, log axes chosen by the data.
//! - [`run`]: a run directory's files, read once, and its [`Catalogue`].
//! - [`timeseries`], [`type_figure`], [`mechanics`], [`foam`], [`flow`]: the figures.
//! - [`types`]: a typed run's types, a colour and a name each, for its pictures.
//! - [`columns`]: what kind of run it is and the columns that stand for it in a list.
//! - [`sweep`]: a sweep directory's `groups.csv` and its figure.
//! - [`solid`]: a 3D run's catalogue (its coarsening figure and analysis).

pub mod chart;
pub mod columns;
pub mod flow;
pub mod foam;
pub mod mechanics;
pub mod run;
pub mod solid;
pub mod sweep;
pub mod timeseries;
pub mod type_figure;
pub mod types;

pub use columns::{Column, RunKind};
pub use run::{Catalogue, Colouring, Content, Entry, RunFiles};

/// The catalogue of `dir`: a run directory's, or a sweep directory's (it holds `groups.csv`
/// and no `config.toml`).
pub fn of_dir(dir: &std::path::Path) -> crate::error::Result<Catalogue> {
    if !dir.join("config.toml").is_file() && sweep::is_sweep(dir) {
        return Ok(sweep::of_sweep(&sweep::Groups::read(dir)?));
    }
    if let Some(config) = solid::config_3d(dir) {
        return Ok(solid::of_run3(dir, &config)?.0);
    }
    run::of_run(&RunFiles::read(dir)?)
}
