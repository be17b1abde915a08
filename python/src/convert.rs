//! Values between froth and Python: TOML config values both ways, JSON (summaries) to
//! Python, and measured rows to columns named as in `timeseries.csv`.

use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use pyo3::IntoPyObjectExt;
use serde::Serialize;

use crate::bad_argument;

/// A Python value as a TOML value for config key `key`: bool, int, float, str, and lists and
/// dicts of those (a stage list, `foam.init = {from_npy = ...}`).
pub fn to_toml(value: &Bound<'_, PyAny>, key: &str) -> PyResult<toml::Value> {
    nested_to_toml(value, key, 0)
}

/// How deep lists and dicts may nest in a config value: a config's deepest (a stage's table
/// in the list of stages) is three; a list that holds itself would otherwise recurse until
/// the stack overflows.
const MAX_NESTING: usize = 32;

fn nested_to_toml(value: &Bound<'_, PyAny>, key: &str, depth: usize) -> PyResult<toml::Value> {
    if depth > MAX_NESTING {
        return Err(bad_argument(format!(
            "config key `{}`: lists and dicts nest deeper than {MAX_NESTING} levels (or hold themselves)",
            key.split(['.', '[']).take(2).collect::<Vec<_>>().join(".")
        )));
    }
    if value.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(value.extract()?));
    }
    // The seed takes any u64, beyond TOML's integers: carried as its digits, and only an int.
    if key == "seed" {
        if let Ok(seed) = value.extract::<u64>() {
            return Ok(toml::Value::String(seed.to_string()));
        }
        if !value.is_instance_of::<PyInt>() {
            return Err(crate::py_err(
                froth::bounds::SEED.refuse(value).at_key("config", "seed"),
            ));
        }
    }
    if value.is_instance_of::<PyInt>() {
        return value
            .extract::<i64>()
            .map(toml::Value::Integer)
            .map_err(|_| {
                bad_argument(format!(
                    "config key `{key}`: the integer {value} does not fit in 64 bits"
                ))
            });
    }
    if value.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(value.extract()?));
    }
    if value.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(value.extract()?));
    }
    if let Ok(dict) = value.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in dict.iter() {
            let name: String = k.extract().map_err(|_| {
                bad_argument(format!("config key `{key}`: table keys must be strings"))
            })?;
            let inner = nested_to_toml(&v, &format!("{key}.{name}"), depth + 1)?;
            table.insert(name, inner);
        }
        return Ok(toml::Value::Table(table));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let items = value
            .try_iter()?
            .enumerate()
            .map(|(i, v)| nested_to_toml(&v?, &format!("{key}[{i}]"), depth + 1))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(toml::Value::Array(items));
    }
    // numpy scalars and other numbers: an exact integer stays one, anything else is a float.
    if let Ok(i) = value.extract::<i64>() {
        return Ok(toml::Value::Integer(i));
    }
    if let Ok(f) = value.extract::<f64>() {
        return Ok(toml::Value::Float(f));
    }
    let kind = value.get_type().name()?;
    Err(bad_argument(format!(
        "config key `{key}`: cannot be a {kind}; allowed: bool, int, float, str, and lists or dicts of them"
    )))
}

/// A TOML value as Python: tables become dicts, arrays lists, datetimes strings.
pub fn from_toml(py: Python<'_>, value: &toml::Value) -> PyResult<Py<PyAny>> {
    Ok(match value {
        toml::Value::String(s) => s.into_py_any(py)?,
        toml::Value::Integer(i) => i.into_py_any(py)?,
        toml::Value::Float(f) => f.into_py_any(py)?,
        toml::Value::Boolean(b) => b.into_py_any(py)?,
        toml::Value::Datetime(d) => d.to_string().into_py_any(py)?,
        toml::Value::Array(items) => {
            let list = PyList::empty(py);
            for v in items {
                list.append(from_toml(py, v)?)?;
            }
            list.into_any().unbind()
        }
        toml::Value::Table(t) => {
            let dict = PyDict::new(py);
            for (k, v) in t {
                dict.set_item(k, from_toml(py, v)?)?;
            }
            dict.into_any().unbind()
        }
    })
}

/// A JSON value as Python (a summary, a meta record); NaN is written as null by froth and
/// comes back as None.
pub fn from_json(py: Python<'_>, value: &serde_json::Value) -> PyResult<Py<PyAny>> {
    Ok(match value {
        serde_json::Value::Null => py.None(),
        serde_json::Value::Bool(b) => b.into_py_any(py)?,
        serde_json::Value::Number(n) => match (n.as_i64(), n.as_u64(), n.as_f64()) {
            (Some(i), _, _) => i.into_py_any(py)?,
            (None, Some(u), _) => u.into_py_any(py)?,
            (_, _, f) => f.unwrap_or(f64::NAN).into_py_any(py)?,
        },
        serde_json::Value::String(s) => s.into_py_any(py)?,
        serde_json::Value::Array(items) => {
            let list = PyList::empty(py);
            for v in items {
                list.append(from_json(py, v)?)?;
            }
            list.into_any().unbind()
        }
        serde_json::Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, v) in map {
                dict.set_item(k, from_json(py, v)?)?;
            }
            dict.into_any().unbind()
        }
    })
}

/// Anything serialisable (a summary) as a Python dict.
pub fn to_python<T: Serialize>(py: Python<'_>, value: &T) -> PyResult<Py<PyAny>> {
    let json = serde_json::to_value(value)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    from_json(py, &json)
}

/// Records written as CSV (as `timeseries.csv` writes them): the header and the cells.
fn csv_cells<T: Serialize>(records: &[T]) -> PyResult<(Vec<String>, Vec<Vec<String>>)> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in records {
        w.serialize(r)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    split_csv(&bytes)
}

/// The header and the cells of CSV `bytes`.
fn split_csv(bytes: &[u8]) -> PyResult<(Vec<String>, Vec<Vec<String>>)> {
    let mut r = csv::Reader::from_reader(bytes);
    let header = r
        .headers()
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?
        .iter()
        .map(str::to_string)
        .collect();
    let rows = r
        .records()
        .map(|rec| rec.map(|rec| rec.iter().map(str::to_string).collect()))
        .collect::<Result<Vec<Vec<String>>, _>>()
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    Ok((header, rows))
}

/// Records as a dict of columns named as in the CSV froth writes of them: integer columns as
/// int64 arrays, numeric ones as float64 arrays (NaN where empty), text as lists of str.
pub fn columns<'py, T: Serialize>(
    py: Python<'py>,
    records: &[T],
    names: Option<&[&str]>,
) -> PyResult<Bound<'py, PyDict>> {
    let (header, rows) = if records.is_empty() {
        let names = names.unwrap_or(&[]);
        (names.iter().map(|s| s.to_string()).collect(), Vec::new())
    } else {
        csv_cells(records)?
    };
    cells_to_columns(py, header, rows)
}

/// The columns of CSV `bytes` with a header line (as [`columns`] makes them); no bytes, no
/// columns.
pub fn columns_of_csv<'py>(py: Python<'py>, bytes: &[u8]) -> PyResult<Bound<'py, PyDict>> {
    if bytes.is_empty() {
        return Ok(PyDict::new(py));
    }
    let (header, rows) = split_csv(bytes)?;
    cells_to_columns(py, header, rows)
}

fn cells_to_columns<'py>(
    py: Python<'py>,
    header: Vec<String>,
    rows: Vec<Vec<String>>,
) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (j, name) in header.iter().enumerate() {
        let cells: Vec<&str> = rows.iter().map(|r| r[j].as_str()).collect();
        let ints: Option<Vec<i64>> = cells.iter().map(|c| c.parse().ok()).collect();
        let floats: Option<Vec<f64>> = cells
            .iter()
            .map(|c| {
                if c.is_empty() {
                    Some(f64::NAN)
                } else {
                    c.parse().ok()
                }
            })
            .collect();
        let column = match (ints, floats) {
            (Some(v), _) if !cells.is_empty() => PyArray1::from_vec(py, v).into_any(),
            (_, Some(v)) => PyArray1::from_vec(py, v).into_any(),
            _ => PyList::new(py, cells)?.into_any(),
        };
        dict.set_item(name, column)?;
    }
    Ok(dict)
}

/// One record as a dict of scalars, named as in its CSV.
pub fn record<'py, T: Serialize>(py: Python<'py>, record: &T) -> PyResult<Bound<'py, PyDict>> {
    let cols = columns(py, std::slice::from_ref(record), None)?;
    let dict = PyDict::new(py);
    for (k, v) in cols.iter() {
        let scalar = if let Ok(a) = v.cast::<PyArray1<i64>>() {
            a.readonly().as_slice()?[0].into_py_any(py)?
        } else if let Ok(a) = v.cast::<PyArray1<f64>>() {
            a.readonly().as_slice()?[0].into_py_any(py)?
        } else {
            v.get_item(0)?.unbind()
        };
        dict.set_item(k, scalar)?;
    }
    Ok(dict)
}
