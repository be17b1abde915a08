//! froth: a fast, reproducible simulator of two-dimensional liquid foams with the extended
//! large-Q Potts model (Cellular Potts Model).
//!
//! # Module map
//!
//! The modules stand on floors, to be read bottom to top: a module names only modules on
//! floors below its own, never one beside or above it, so each floor is read knowing only the
//! floors under it (`tests/module_graph.rs` reads this map and checks every path of `src/`
//! against it).
//!
//! Floor 1, foundations:
//! - [`error`]: the library's errors, bad input told apart from failures of the machine.
//! - [`rng`]: seed derivation, every random stream a pure function of the seed and its index.
//! - [`stop`]: requests to stop a running experiment early, at a point it can resume from.
//! - [`cells`]: the cell table, type, area and target area of every cell id.
//! - [`lattice`]: the square and cubic lattices, id storage with boundary layers, neighbour
//!   stencils.
//! - [`fit`]: least-squares fits, lines, exponential relaxation, mean squared displacement.
//!
//! Floor 2, on the lattice:
//! - [`hamiltonian`]: the extended large-Q Potts energy, one term per file.
//! - [`shear`]: the shear of the lattice, rows sliding by a linear displacement profile.
//! - [`measure`]: measurements, pure functions of the lattice and cell table.
//! - [`io`]: files in and out, atomic writes, numpy label fields, pictures, tables, TOML floats.
//! - [`geometry`]: shapes the config checks and the initial foam both build, the stencil's
//!   pad, cavity outlines, obstacle shapes, hexagonal lattice sizes.
//! - [`bounds`]: the allowed range of every input, one definition each, with its message,
//!   used by the config, `--set`, the Python API and `froth view --live` alike.
//!
//! Floor 3, what runs:
//! - [`engine`]: Metropolis dynamics, the samplers over one Markov chain.
//! - [`protocol`]: what a run does over time, as data, stages, programs, the presets and
//!   phases, and the `[protocol]` table that names them.
//!
//! Floor 4, the run config:
//! - [`config`]: the run configuration, defaults, parsing, validation, TOML rendering.
//!
//! Floor 5, the initial foam:
//! - [`init`]: the initial foam, seeded bubbles around a cavity or a user's labelled lattice.
//!
//! Floor 6, the experiment:
//! - [`experiment`]: the driver over a program, measured into a run directory, resumable.
//!
//! Floor 7, what a run shows:
//! - [`catalogue`]: the one catalogue of a run directory's figures, colourings and summary
//!   columns, chosen by what it holds; `plot` and `view` both read it.
//!
//! Floor 8, tools over runs:
//! - [`plot`]: figures, charts, foam panels, the GIF of a shear cycle.
//! - [`sweep`]: parameter sweeps, grid × seeds in parallel, shards, aggregation.
//! - [`bench`]: `froth bench`, fixed workloads timed on the engine.
//! - [`view`]: `froth view`, the web server that plays a run or steers a live one.
//!
//! Floor 9, the regime map:
//! - [`regime`]: `froth calibrate`, the regime map, its criterion, heat maps and report.
//!
//! Floor 10, the study:
//! - [`paper`]: `froth paper`, every run behind the study's figures and its report.
//!
//! Floor 11, the binary:
//! - `cli` (`src/main.rs`, `src/cli`): the command line, arguments into settings, then the
//!   library.

pub mod bench;
pub mod bounds;
pub mod catalogue;
pub mod cells;
pub mod config;
pub mod engine;
pub mod error;
pub mod experiment;
pub mod fit;
pub mod geometry;
pub mod hamiltonian;
pub mod init;
pub mod io;
pub mod lattice;
pub mod measure;
pub mod paper;
pub mod plot;
pub mod protocol;
pub mod regime;
pub mod rng;
pub mod shear;
pub mod stop;
pub mod sweep;
pub mod view;

pub use config::Config;
pub use engine::Simulation;
pub use error::{FrothError, Result};
pub use stop::Stop;
