//! Errors of the library. Bad input (configs, lattice files, foams that cannot be built) is
//! distinguished from failures of the machine (I/O) so the binary can map it to exit code 2.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum FrothError {
    /// A configuration value that is missing, unknown, mistyped or out of range.
    #[error("{file}: key `{key}`: {message}")]
    Config {
        file: String,
        key: String,
        message: String,
    },
    /// An input file (lattice, run directory) that cannot be used.
    #[error("{}: {message}", path.display())]
    Input { path: PathBuf, message: String },
    /// The initial foam cannot be built as configured.
    #[error("initial foam: {0}")]
    Init(String),
    /// Another process holds the run directory's lock.
    #[error("{}: another froth process works on this run ({holder}); left untouched", path.display())]
    Busy { path: PathBuf, holder: String },
    /// The machine failed us: disk full, permission denied…
    #[error("{context}: {source}")]
    Io {
        context: String,
        #[source]
        source: std::io::Error,
    },
}

impl FrothError {
    /// True when the user can fix this by changing their input.
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, FrothError::Io { .. } | FrothError::Busy { .. })
    }

    pub fn io(context: impl Into<String>, source: std::io::Error) -> Self {
        FrothError::Io {
            context: context.into(),
            source,
        }
    }

    pub fn config(file: &str, key: &str, message: impl Into<String>) -> Self {
        FrothError::Config {
            file: file.to_string(),
            key: key.to_string(),
            message: message.into(),
        }
    }
}

pub type Result<T> = std::result::Result<T, FrothError>;
