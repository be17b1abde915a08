//! froth: a fast, reproducible simulator of two-dimensional liquid foams with the extended
//! large-Q Potts model (Cellular Potts Model).
//!
//! The library is organised by concept: [`lattice`] (storage and stencils), [`hamiltonian`]
//! (one energy term per file), [`engine`] (Metropolis dynamics), [`init`] (initial foams),
//! [`shear`] (the shear protocol), [`measure`] (pure functions of the lattice), [`experiment`]
//! (the study's protocol and its run directory), [`io`] and [`config`].

pub mod bench;
pub mod bounds;
pub mod cells;
pub mod config;
pub mod engine;
pub mod error;
pub mod experiment;
pub mod fit;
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
