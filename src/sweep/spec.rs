//! The sweep file:
//!
//! ```toml
//! base = "base.toml"     # optional: a run config (relative to this file); default: the defaults
//! replicates = 6         # seeds per grid point
//! seed = 1               # base seed; run i gets rng::derive_seed(seed, 1000 + i)
//! [set]                  # keys fixed for every run
//! "protocol.cycles" = 10
//! [grid]                 # one array per swept key; the sweep is every combination
//! "protocol.max_angle_deg" = [9.0, 18.0, 27.0]
//! "cavity.shape" = ["ellipse", "rectangle"]
//! ```
//!
//! Keys are the run config's, dotted (`section.key`) or as nested tables.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::grid::{apply_overrides, expand_grid, value_text};
use super::{plan, RunSpec};
use crate::config::{render_toml, Config};
use crate::error::{FrothError, Result};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    base: Option<PathBuf>,
    replicates: Option<i64>,
    seed: Option<i64>,
    #[serde(default)]
    set: toml::Table,
    #[serde(default)]
    grid: toml::Table,
}

/// A parsed, checked sweep file.
#[derive(Debug, Clone)]
pub struct SweepSpec {
    pub file: String,
    pub base: Config,
    pub base_dir: Option<PathBuf>,
    pub replicates: usize,
    pub seed: u64,
    pub set: Vec<(String, toml::Value)>,
    pub axes: Vec<(String, Vec<toml::Value>)>,
}

/// Flattens nested tables into dotted keys, stopping at values that are not config sections.
fn flatten(
    prefix: &str,
    table: &toml::Table,
    sections: &toml::Table,
    out: &mut Vec<(String, toml::Value)>,
) {
    for (k, v) in table {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match (v, sections.get(k)) {
            (toml::Value::Table(inner), Some(toml::Value::Table(section))) => {
                flatten(&key, inner, section, out)
            }
            _ => out.push((key, v.clone())),
        }
    }
}

impl SweepSpec {
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| FrothError::Input {
            path: path.to_path_buf(),
            message: format!("cannot read sweep file: {e}"),
        })?;
        let dir = crate::config::containing_dir(path);
        Self::from_toml_str(&text, &path.display().to_string(), dir.as_deref())
    }

    /// Parses sweep text; `file` names it in errors, `dir` resolves a relative `base`.
    pub fn from_toml_str(text: &str, file: &str, dir: Option<&Path>) -> Result<Self> {
        let raw: Raw = toml::from_str(text)
            .map_err(|e| FrothError::config(file, "(document)", e.message().trim().to_string()))?;
        let (base, base_dir) = match &raw.base {
            Some(p) => {
                let p = match dir {
                    Some(d) if p.is_relative() => d.join(p),
                    _ => p.clone(),
                };
                let base_dir = p.parent().map(Path::to_path_buf);
                (Config::from_file(&p)?, base_dir)
            }
            None => (Config::default(), dir.map(Path::to_path_buf)),
        };
        let replicates = crate::bounds::REPLICATES
            .check_wide(raw.replicates.unwrap_or(1).into())
            .map_err(|e| e.at_key(file, "replicates"))?;
        let seed = match raw.seed {
            Some(s) => crate::bounds::SEED
                .check_wide(s.into())
                .map_err(|e| e.at_key(file, "seed"))?,
            None => base.seed,
        };
        let sections: toml::Table = toml::from_str(&render_toml(&Config::default()))
            .map_err(|e| FrothError::config(file, "base", e.to_string()))?;
        let mut set = Vec::new();
        flatten("", &raw.set, &sections, &mut set);
        let mut flat_grid = Vec::new();
        flatten("", &raw.grid, &sections, &mut flat_grid);
        let mut axes = Vec::new();
        for (key, v) in flat_grid {
            match v {
                toml::Value::Array(values) if !values.is_empty() => axes.push((key, values)),
                _ => {
                    return Err(FrothError::config(
                        file,
                        &format!("grid.{key}"),
                        "a grid key takes a non-empty array of values, e.g. [9.0, 18.0, 27.0]",
                    ))
                }
            }
        }
        // Checked before the grid is expanded: each run is a validated config in memory.
        let points = axes
            .iter()
            .fold(1u64, |n, (_, values)| n.saturating_mul(values.len() as u64));
        let total = points.saturating_mul(replicates);
        if total > crate::bounds::SWEEP_RUNS {
            return Err(FrothError::config(
                file,
                "grid",
                format!(
                    "{points} grid points × {replicates} replicates make {total} runs, above the {} a sweep may hold; split it into several sweep files",
                    crate::bounds::SWEEP_RUNS
                ),
            ));
        }
        let spec = Self {
            file: file.to_string(),
            base,
            base_dir,
            replicates: replicates as usize,
            seed,
            set,
            axes,
        };
        spec.runs()?;
        Ok(spec)
    }

    /// Every run of the sweep, each config validated.
    pub fn runs(&self) -> Result<Vec<RunSpec>> {
        let base = self.base_with_set()?;
        let mut points = Vec::new();
        for (i, point) in expand_grid(&self.axes).into_iter().enumerate() {
            let config = apply_overrides(
                &base,
                &point,
                &self.file,
                "grid",
                &format!("grid point {i}"),
                self.base_dir.as_deref(),
            )?;
            let params = point
                .iter()
                .map(|(k, v)| (k.clone(), value_text(v)))
                .collect();
            points.push((params, config));
        }
        Ok(plan(points, self.replicates, self.seed))
    }

    /// Adds `--set` assignments from the command line: fixed for every run, after (so over)
    /// the file's `[set]`; a key the grid sweeps is refused, as is any key or value the config
    /// does not allow (named as `--set KEY`).
    pub fn add_command_line_sets(&mut self, sets: &[(String, toml::Value)]) -> Result<()> {
        for (key, _) in sets {
            if self.axes.iter().any(|(k, _)| k == key) {
                return Err(FrothError::config(
                    "--set",
                    key,
                    format!(
                        "is swept by the grid of {}; a key is either set or swept",
                        self.file
                    ),
                ));
            }
        }
        // Checked over the file's own `[set]` (which may switch the protocol's kind).
        apply_overrides(
            &self.base_with_set()?,
            sets,
            "--set",
            "",
            "",
            self.base_dir.as_deref(),
        )?;
        self.set.extend(sets.iter().cloned());
        self.runs()?;
        Ok(())
    }

    /// The base config with the `[set]` keys (and any `--set` added so far) applied.
    fn base_with_set(&self) -> Result<Config> {
        apply_overrides(
            &self.base,
            &self.set,
            &self.file,
            "set",
            "set",
            self.base_dir.as_deref(),
        )
    }

    /// The swept keys, in column order.
    pub fn keys(&self) -> Vec<String> {
        self.axes.iter().map(|(k, _)| k.clone()).collect()
    }
}
