//! `cell_types.npy`, a typed run's record of its cells' types: a 1-D uint8 array whose entry
//! `id` is the type index of cell `id` (0 the medium, 1.. the declared types in order; cell id
//! 0 is the medium). Cells never change type, so one file serves every snapshot.

use std::path::Path;

use npyz::WriterBuilder;

use crate::cells::kind;
use crate::error::{FrothError, Result};

/// The file's name in a run directory.
pub const FILE_NAME: &str = "cell_types.npy";

/// Encodes the type index of every cell, by id, as `.npy` bytes (uint8, 1-D).
pub fn encode_cell_types(types: &[u8]) -> Result<Vec<u8>> {
    let mut buf = Vec::new();
    let map = |e| FrothError::io("cannot encode npy", e);
    let mut w = npyz::WriteOptions::<u8>::new()
        .default_dtype()
        .shape(&[types.len() as u64])
        .writer(&mut buf)
        .begin_nd()
        .map_err(map)?;
    w.extend(types.iter().copied()).map_err(map)?;
    w.finish().map_err(map)?;
    Ok(buf)
}

/// Decodes a `cell_types.npy` whose run declares `n_types` types besides the medium; the
/// error says what is wrong with it.
pub fn decode_cell_types(bytes: &[u8], n_types: usize) -> std::result::Result<Vec<u8>, String> {
    let npy = npyz::NpyFile::new(bytes).map_err(|e| {
        let e = e.to_string();
        format!(
            "not a valid .npy file: {}",
            e.lines().next().unwrap_or_default()
        )
    })?;
    let shape = npy.shape().to_vec();
    if shape.len() != 1 || shape[0] == 0 {
        return Err(format!(
            "expected a 1-D array with an entry per cell id (entry id = the type of cell id), got shape {shape:?}"
        ));
    }
    let dtype = npy.dtype();
    let types: Vec<u8> = match npy.try_data::<u8>() {
        Ok(r) => r
            .collect::<std::io::Result<_>>()
            .map_err(|e| format!("truncated or unreadable data: {e}"))?,
        Err(_) => return Err(format!("dtype {} is not uint8", dtype.descr())),
    };
    if types.len() as u64 != shape[0] {
        return Err(format!(
            "holds {} values, the shape {shape:?} needs {}",
            types.len(),
            shape[0]
        ));
    }
    if types[0] != kind::MEDIUM {
        return Err(format!(
            "entry 0 (cell id 0, the medium) is type {}, not 0",
            types[0]
        ));
    }
    if let Some((id, &t)) = types
        .iter()
        .enumerate()
        .find(|(_, &t)| t as usize > n_types)
    {
        return Err(format!(
            "cell {id} has type {t}, but the run declares types 0..={n_types} (0 the medium)"
        ));
    }
    Ok(types)
}

/// Reads the `cell_types.npy` at `path` (see [`decode_cell_types`]).
pub fn read_cell_types(path: &Path, n_types: usize) -> Result<Vec<u8>> {
    let bad = |message: String| FrothError::Input {
        path: path.to_path_buf(),
        message,
    };
    let bytes = std::fs::read(path).map_err(|e| bad(format!("cannot read: {e}")))?;
    decode_cell_types(&bytes, n_types).map_err(bad)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn types_round_trip_and_bad_files_say_why() {
        let types = [0u8, 1, 2, 2, 1, 3];
        let bytes = encode_cell_types(&types).unwrap();
        assert_eq!(decode_cell_types(&bytes, 3).unwrap(), types);
        let too_many = decode_cell_types(&bytes, 2).unwrap_err();
        assert!(too_many.contains("cell 5 has type 3"), "{too_many}");
        let medium = decode_cell_types(&encode_cell_types(&[1, 1]).unwrap(), 2).unwrap_err();
        assert!(medium.contains("entry 0"), "{medium}");
        let labels = crate::io::npy::encode_labels(&[0, 1, 1, 0], 2, 2).unwrap();
        let shape = decode_cell_types(&labels, 2).unwrap_err();
        assert!(shape.contains("1-D"), "{shape}");
        let wide = crate::io::npy::encode_values(&[0.0, 1.0]).unwrap();
        assert!(decode_cell_types(&wide, 2).unwrap_err().contains("uint8"));
        assert!(decode_cell_types(b"garbage", 2)
            .unwrap_err()
            .starts_with("not a valid .npy"));
    }
}
