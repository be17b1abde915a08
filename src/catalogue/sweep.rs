//! A sweep directory (`froth sweep`'s output: `groups.csv`, `sweep.csv`, a run directory per
//! grid point and replicate) and its figure: every quantity of `groups.csv` that has a value,
//! its mean ± standard error against the first grid key, one series per combination of the
//! others.

use std::path::Path;

use super::chart::{chart, series, Figure, Series, Style};
use super::run::{Catalogue, Content, Entry};
use crate::error::{FrothError, Result};

/// `groups.csv`, read.
#[derive(Debug, Clone)]
pub struct Groups {
    /// The grid keys, in the file's order (the columns between `point` and `runs_complete`).
    pub keys: Vec<String>,
    /// The quantities with a `_mean` and a `_se` column, those with any value first kept.
    pub quantities: Vec<String>,
    pub header: Vec<String>,
    /// The rows, every field as written.
    pub rows: Vec<Vec<String>>,
}

/// Whether `dir` is a sweep's output directory.
pub fn is_sweep(dir: &Path) -> bool {
    dir.join("groups.csv").is_file()
}

impl Groups {
    pub fn read(dir: &Path) -> Result<Self> {
        let path = dir.join("groups.csv");
        let bytes = std::fs::read(&path)
            .map_err(|e| FrothError::io(format!("cannot read {}", path.display()), e))?;
        let bad = |message: String| FrothError::Input {
            path: path.clone(),
            message,
        };
        let mut reader = csv::Reader::from_reader(bytes.as_slice());
        let header: Vec<String> = reader
            .headers()
            .map_err(|e| bad(format!("unreadable header: {e}")))?
            .iter()
            .map(String::from)
            .collect();
        let end = header
            .iter()
            .position(|h| h == "runs_complete")
            .filter(|_| header.first().is_some_and(|h| h == "point"))
            .ok_or_else(|| bad("not a sweep's groups.csv (its header must run point, the grid keys, runs_complete, …)".into()))?;
        let keys = header[1..end].to_vec();
        let rows: Vec<Vec<String>> = reader
            .records()
            .map(|r| r.map(|r| r.iter().map(String::from).collect()))
            .collect::<std::result::Result<_, _>>()
            .map_err(|e| bad(format!("unreadable row: {e}")))?;
        let mut groups = Self {
            keys,
            quantities: Vec::new(),
            header,
            rows,
        };
        groups.quantities = groups
            .header
            .iter()
            .filter_map(|h| h.strip_suffix("_mean"))
            .filter(|q| groups.column(&format!("{q}_se")).is_some())
            .filter(|q| {
                groups
                    .values(&format!("{q}_mean"))
                    .iter()
                    .any(|v| v.is_finite())
            })
            .map(String::from)
            .collect();
        Ok(groups)
    }

    /// The index of column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// Column `name` as numbers (NaN where empty or not a number).
    pub fn values(&self, name: &str) -> Vec<f64> {
        let Some(i) = self.column(name) else {
            return vec![f64::NAN; self.rows.len()];
        };
        self.rows
            .iter()
            .map(|r| r.get(i).and_then(|v| v.parse().ok()).unwrap_or(f64::NAN))
            .collect()
    }

    /// The first grid key whose values are all numbers: the x of the figure.
    fn x_key(&self) -> Option<&String> {
        self.keys
            .iter()
            .find(|k| self.values(k).iter().all(|v| v.is_finite()))
    }
}

/// Quantities that are a standard error of another (plotted as its bars, not alone).
fn is_error(q: &str) -> bool {
    q.contains("stderr") || q.ends_with("_se")
}

/// The sweep's catalogue: the `groups` figure.
pub fn of_sweep(groups: &Groups) -> Catalogue {
    let mut c = Catalogue::default();
    let Some(x_key) = groups.x_key() else {
        c.notes
            .push("no grid key takes numbers only: nothing to plot against".into());
        return c;
    };
    let x = groups.values(x_key);
    // One series per combination of the other keys' values, in order of appearance.
    let others: Vec<usize> = groups
        .keys
        .iter()
        .filter(|k| *k != x_key)
        .filter_map(|k| groups.column(k))
        .collect();
    let label_of = |row: &[String]| -> String {
        others
            .iter()
            .map(|&i| {
                format!(
                    "{} = {}",
                    groups.header[i].rsplit('.').next().unwrap_or(""),
                    row[i]
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut labels: Vec<String> = Vec::new();
    for row in &groups.rows {
        let l = label_of(row);
        if !labels.contains(&l) {
            labels.push(l);
        }
    }
    let mut panels = Vec::new();
    for q in groups.quantities.iter().filter(|q| !is_error(q)) {
        let mean = groups.values(&format!("{q}_mean"));
        let se = groups.values(&format!("{q}_se"));
        let series_of: Vec<Series> = labels
            .iter()
            .enumerate()
            .map(|(k, label)| {
                let mut points: Vec<(f64, f64, f64)> = groups
                    .rows
                    .iter()
                    .enumerate()
                    .filter(|(_, row)| &label_of(row) == label)
                    .map(|(i, _)| (x[i], mean[i], se[i]))
                    .collect();
                points.sort_by(|a, b| a.0.total_cmp(&b.0));
                series(label, points, Style::LineMarkers, k)
            })
            .collect();
        let mut panel = chart(q, x_key, &format!("{q} (mean ± SE)"), series_of);
        if labels.len() == 1 {
            panel.series[0].label = String::new();
        }
        panels.push(panel.with_axes_from_data());
    }
    c.figures.push(Entry {
        name: "groups",
        title: format!("Means ± standard error against {x_key}"),
        content: Content::Chart(Figure {
            panels,
            columns: 4,
            panel_size: (480, 360),
        }),
    });
    c
}
