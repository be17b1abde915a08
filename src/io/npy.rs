//! Labelled lattices as numpy arrays: uint32 `[y, x]`, y = 0 the bottom row; per-site
//! integer arrays and masks of the same shape; 1-D per-cell values.

use std::path::Path;

use npyz::WriterBuilder;

use crate::error::{FrothError, Result};

/// `values` as the `.npy` bytes of a C-order array of `shape`, in numpy's default dtype for `T`.
fn encode<T: npyz::AutoSerialize + Copy>(values: &[T], shape: &[u64]) -> Result<Vec<u8>> {
    let mut buf = Vec::new();
    let map = |e| FrothError::io("cannot encode npy", e);
    let mut w = npyz::WriteOptions::<T>::new()
        .default_dtype()
        .shape(shape)
        .writer(&mut buf)
        .begin_nd()
        .map_err(map)?;
    w.extend(values.iter().copied()).map_err(map)?;
    w.finish().map_err(map)?;
    Ok(buf)
}

/// Encodes a row-major `[height][width]` label field as `.npy` bytes.
pub fn encode_labels(labels: &[u32], width: usize, height: usize) -> Result<Vec<u8>> {
    encode(labels, &[height as u64, width as u64])
}

/// Encodes a 3D label field in [`crate::lattice::Box3::index`] order (x fastest) as a uint32
/// `.npy` array of shape (D, H, W): numpy reads it as `[z, y, x]`.
pub fn encode_labels3(
    labels: &[u32],
    width: usize,
    height: usize,
    depth: usize,
) -> Result<Vec<u8>> {
    encode(labels, &[depth as u64, height as u64, width as u64])
}

/// A 3D label field read from a file, in [`crate::lattice::Box3::index`] order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Labels3Data {
    pub width: usize,
    pub height: usize,
    pub depth: usize,
    pub ids: Vec<u32>,
}

/// Reads a 3-D integer array (D, H, W), `[z, y, x]`, of any dtype labels accept, C or
/// Fortran order.
pub fn read_labels3(path: &Path) -> Result<Labels3Data> {
    let bytes = std::fs::read(path).map_err(|e| bad(path, format!("cannot read: {e}")))?;
    decode_labels3(&bytes).map_err(|m| bad(path, m))
}

/// Decodes `.npy` bytes holding a 3D label field; the error says what is wrong with it.
pub fn decode_labels3(bytes: &[u8]) -> std::result::Result<Labels3Data, String> {
    let npy = npyz::NpyFile::new(bytes).map_err(not_npy)?;
    let shape = npy.shape().to_vec();
    if shape.len() != 3 {
        let hint = if shape.len() == 2 {
            " (a 2-D [y, x] array is a 2D foam: a 2D run reads it, foam.depth = 0)"
        } else {
            ""
        };
        return Err(format!(
            "expected a 3-D array [z, y, x] of shape (D, H, W), got {} dimension(s) {:?}{hint}",
            shape.len(),
            shape
        ));
    }
    let (d, h, w) = (shape[0] as usize, shape[1] as usize, shape[2] as usize);
    if d == 0 || h == 0 || w == 0 {
        return Err(format!("the array is empty (shape {shape:?})"));
    }
    let n = d
        .checked_mul(h)
        .and_then(|v| v.checked_mul(w))
        .ok_or_else(|| format!("shape {shape:?} is too large"))?;
    let order = npy.order();
    let dtype = npy.dtype();
    let values = read_any_integer(npy)
        .ok_or_else(|| {
            format!(
                "dtype {} is not an integer type; allowed: uint8/16/32/64, int32/64",
                dtype.descr()
            )
        })?
        .map_err(|e| format!("truncated or unreadable data: {e}"))?;
    if values.len() != n {
        return Err(format!(
            "holds {} values, the shape {shape:?} needs {n}",
            values.len()
        ));
    }
    check_labels(&values)?;
    let mut ids = vec![0u32; n];
    match order {
        npyz::Order::C => ids
            .iter_mut()
            .zip(&values)
            .for_each(|(o, &v)| *o = v as u32),
        npyz::Order::Fortran => {
            for z in 0..d {
                for y in 0..h {
                    for x in 0..w {
                        ids[(z * h + y) * w + x] = values[z + d * (y + h * x)] as u32;
                    }
                }
            }
        }
    }
    Ok(Labels3Data {
        width: w,
        height: h,
        depth: d,
        ids,
    })
}

/// Encodes a 1-D float64 array (per-bubble values, e.g. target areas) as `.npy` bytes.
pub fn encode_values(values: &[f64]) -> Result<Vec<u8>> {
    encode(values, &[values.len() as u64])
}

/// A label field read from a file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Labels {
    pub width: usize,
    pub height: usize,
    pub ids: Vec<u32>,
}

fn bad(path: &Path, message: impl Into<String>) -> FrothError {
    FrothError::Input {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// npyz's reason a file is no `.npy`, in one line: for a header it cannot parse it goes on to
/// quote the header over several lines, whatever bytes it holds, after a ` --> ` position.
fn not_npy(e: std::io::Error) -> String {
    let e = e.to_string();
    let reason = e.lines().next().unwrap_or_default();
    let reason = reason.split(" --> ").next().unwrap_or_default();
    format!(
        "not a valid .npy file: {}",
        reason.trim_end_matches([' ', ':'])
    )
}

/// Reads a 2-D integer array (any unsigned or signed integer dtype with non-negative values
/// below 2^32), C or Fortran order.
pub fn read_labels(path: &Path) -> Result<Labels> {
    let bytes = std::fs::read(path).map_err(|e| bad(path, format!("cannot read: {e}")))?;
    decode_labels(&bytes).map_err(|m| bad(path, m))
}

/// Labels are cell ids from 0 to the site count. Cell tables are indexed by label, so a label
/// far above the sites (a lattice of 1000 sites holding a cell 4 000 000 000) would ask for
/// gigabytes of them; a lattice holds at most as many cells as sites, so every dense
/// numbering fits.
fn check_labels(values: &[i128]) -> std::result::Result<(), String> {
    let most = values.len().min(u32::MAX as usize - 1) as i128;
    match values.iter().enumerate().find(|(_, &v)| !(0..=most).contains(&v)) {
        Some((i, v)) => Err(format!(
            "label {v} at flat index {i} is outside 0..={most}, the lattice's site count (0 = cavity/medium, 1.. = bubbles; number the cells densely)"
        )),
        None => Ok(()),
    }
}

/// Decodes `.npy` bytes into labels; the error says what is wrong with the file.
pub fn decode_labels(bytes: &[u8]) -> std::result::Result<Labels, String> {
    let grid = decode_integer_grid(bytes, false)?;
    check_labels(&grid.values)?;
    Ok(Labels {
        width: grid.width,
        height: grid.height,
        ids: grid.values.iter().map(|&v| v as u32).collect(),
    })
}

/// A 2-D integer array `[y, x]` (y = 0 the bottom row), row-major whatever the file's
/// order, its values widened: per-site type indices, obstacle masks.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct IntegerGrid {
    pub width: usize,
    pub height: usize,
    pub values: Vec<i128>,
}

/// Reads a 2-D array of any integer dtype that labels accept (values not checked).
pub fn read_integer_grid(path: &Path) -> Result<IntegerGrid> {
    let bytes = std::fs::read(path).map_err(|e| bad(path, format!("cannot read: {e}")))?;
    decode_integer_grid(&bytes, false).map_err(|m| bad(path, m))
}

/// Reads a 2-D mask: a boolean array, or any integer dtype that labels accept (non-zero =
/// in the mask).
pub fn read_mask(path: &Path) -> Result<IntegerGrid> {
    let bytes = std::fs::read(path).map_err(|e| bad(path, format!("cannot read: {e}")))?;
    decode_integer_grid(&bytes, true).map_err(|m| bad(path, m))
}

/// Decodes `.npy` bytes holding a 2-D integer array (booleans too, as 0 and 1, when
/// `booleans`), C or Fortran order.
pub fn decode_integer_grid(
    bytes: &[u8],
    booleans: bool,
) -> std::result::Result<IntegerGrid, String> {
    let npy = npyz::NpyFile::new(bytes).map_err(not_npy)?;
    let shape = npy.shape().to_vec();
    if shape.len() != 2 {
        // A 3-D array is a 3D foam: say which key reads it.
        let hint = if shape.len() == 3 {
            " (a (D, H, W) array is a 3D foam: a 3D run reads it, foam.depth = D)"
        } else {
            ""
        };
        return Err(format!(
            "expected a 2-D array [y, x], got {} dimension(s) {:?}{hint}",
            shape.len(),
            shape
        ));
    }
    let (h, w) = (shape[0] as usize, shape[1] as usize);
    if h == 0 || w == 0 {
        return Err(format!("the array is empty (shape {shape:?})"));
    }
    let order = npy.order();
    let dtype = npy.dtype();
    let n = h.checked_mul(w).ok_or("array too large")?;
    let values = if booleans {
        match npy.try_data::<bool>() {
            Ok(r) => Some(r.map(|v| v.map(i128::from)).collect()),
            Err(npy) => read_any_integer(npy),
        }
    } else {
        read_any_integer(npy)
    };
    let values = values.ok_or_else(|| {
        let allowed = if booleans {
            "bool, uint8/16/32/64, int32/64"
        } else {
            "uint8/16/32/64, int32/64"
        };
        format!(
            "dtype {} is not an integer type; allowed: {allowed}",
            dtype.descr()
        )
    })?;
    let values = values.map_err(|e| format!("truncated or unreadable data: {e}"))?;
    if values.len() != n {
        return Err(format!(
            "holds {} values, the shape {shape:?} needs {n}",
            values.len()
        ));
    }
    let values = match order {
        npyz::Order::C => values,
        npyz::Order::Fortran => {
            let mut out = vec![0i128; n];
            for x in 0..w {
                for y in 0..h {
                    out[y * w + x] = values[x * h + y];
                }
            }
            out
        }
    };
    Ok(IntegerGrid {
        width: w,
        height: h,
        values,
    })
}

type Widened = std::io::Result<Vec<i128>>;

/// Reads the data as the first integer type that matches its dtype, widened to i128.
fn read_any_integer(npy: npyz::NpyFile<&[u8]>) -> Option<Widened> {
    fn attempt<T: npyz::Deserialize + Into<i128>>(
        npy: npyz::NpyFile<&[u8]>,
    ) -> std::result::Result<Widened, npyz::NpyFile<&[u8]>> {
        npy.try_data::<T>()
            .map(|r| r.map(|v| v.map(Into::into)).collect())
    }
    let npy = match attempt::<u32>(npy) {
        Ok(v) => return Some(v),
        Err(n) => n,
    };
    let npy = match attempt::<i64>(npy) {
        Ok(v) => return Some(v),
        Err(n) => n,
    };
    let npy = match attempt::<i32>(npy) {
        Ok(v) => return Some(v),
        Err(n) => n,
    };
    let npy = match attempt::<u64>(npy) {
        Ok(v) => return Some(v),
        Err(n) => n,
    };
    let npy = match attempt::<u16>(npy) {
        Ok(v) => return Some(v),
        Err(n) => n,
    };
    attempt::<u8>(npy).ok()
}

/// Reads a 1-D numeric array (float64, float32 or any integer dtype that labels accept) as
/// f64: per-bubble target areas.
pub fn read_values(path: &Path) -> Result<Vec<f64>> {
    let bytes = std::fs::read(path).map_err(|e| bad(path, format!("cannot read: {e}")))?;
    decode_values(&bytes).map_err(|m| bad(path, m))
}

/// Decodes `.npy` bytes holding a 1-D numeric array.
pub fn decode_values(bytes: &[u8]) -> std::result::Result<Vec<f64>, String> {
    let npy = npyz::NpyFile::new(bytes).map_err(not_npy)?;
    let shape = npy.shape().to_vec();
    if shape.len() != 1 {
        return Err(format!(
            "expected a 1-D array (entry id = the target of bubble id), got shape {shape:?}"
        ));
    }
    let n = shape[0] as usize;
    let dtype = npy.dtype();
    let values: std::io::Result<Vec<f64>> = match npy.try_data::<f64>() {
        Ok(r) => r.collect(),
        Err(npy) => match npy.try_data::<f32>() {
            Ok(r) => r.map(|v| v.map(f64::from)).collect(),
            Err(npy) => match read_any_integer(npy) {
                Some(v) => v.map(|v| v.into_iter().map(|x| x as f64).collect()),
                None => {
                    return Err(format!(
                        "dtype {} is not numeric; allowed: float64, float32, integers",
                        dtype.descr()
                    ))
                }
            },
        },
    };
    let values = values.map_err(|e| format!("truncated or unreadable data: {e}"))?;
    if values.len() != n {
        return Err(format!(
            "holds {} values, the shape {shape:?} needs {n}",
            values.len()
        ));
    }
    Ok(values)
}
