//! Files in and out: atomic writes, numpy label fields, foam pictures, tables.

pub mod atomic;
pub mod image;
pub mod npy;
pub mod png_labels;

pub use atomic::write_atomic;

use serde::Serialize;

use crate::error::{FrothError, Result};

/// Serialises rows as CSV bytes with a header line.
pub fn csv_bytes<T: Serialize>(rows: &[T]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r)
            .map_err(|e| FrothError::io("cannot encode csv", std::io::Error::other(e)))?;
    }
    w.into_inner()
        .map_err(|e| FrothError::io("cannot encode csv", std::io::Error::other(e.to_string())))
}

/// Pretty JSON bytes with a final newline.
pub fn json_bytes<T: Serialize>(value: &T) -> Result<Vec<u8>> {
    let mut v = serde_json::to_vec_pretty(value)
        .map_err(|e| FrothError::io("cannot encode json", std::io::Error::other(e)))?;
    v.push(b'\n');
    Ok(v)
}
