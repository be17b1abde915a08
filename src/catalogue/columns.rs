//! What kind of run a directory holds and the summary columns that stand for it in a list
//! (the viewer's run list): the study's T, θ, τ, R², e; a coarsening run's N, its growth
//! exponent and μ₂; a sheared stage run's strain, modulus, yield strain and plateau stress;
//! a typed run's heterotypic boundary and aggregate eccentricity; a sweep's grid keys before
//! them.

use std::io::{Read, Seek, SeekFrom};
use std::path::Path;

use serde_json::{json, Value};

use crate::config::{Config, ProtocolKind};
use crate::experiment::output::{is_complete, read_summary, TIMESERIES};
use crate::experiment::Summary;
use crate::protocol::Stage;

/// What a run is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunKind {
    /// The study's shear cycles.
    Study,
    /// A foam left alone to coarsen.
    Coarsening,
    /// A stage protocol that shears (steady, oscillatory or slides).
    Rheology,
    /// A stage protocol that only holds.
    Stages,
    /// A run of declared cell types (cell sorting, an aggregate rounding up), whatever its
    /// protocol.
    Types,
    /// A 3D run (`foam.depth > 0`), whatever its protocol.
    Solid,
}

fn shears(stages: &[Stage]) -> bool {
    stages.iter().any(|s| match s {
        Stage::Slide { .. } | Stage::Shear { .. } | Stage::Oscillate { .. } => true,
        Stage::Repeat { stages, .. } => shears(stages),
        Stage::Hold { .. } | Stage::Measure | Stage::Snapshot => false,
    })
}

impl RunKind {
    pub fn of(config: &Config) -> Self {
        if config.is_3d() {
            return RunKind::Solid;
        }
        if !config.types.cells.is_empty() {
            return RunKind::Types;
        }
        match config.protocol.kind {
            ProtocolKind::Cycles => RunKind::Study,
            ProtocolKind::Coarsening => RunKind::Coarsening,
            ProtocolKind::Stages if shears(&config.protocol.stages) => RunKind::Rheology,
            ProtocolKind::Stages => RunKind::Stages,
        }
    }

    pub fn key(self) -> &'static str {
        match self {
            RunKind::Study => "study",
            RunKind::Coarsening => "coarsening",
            RunKind::Rheology => "rheology",
            RunKind::Stages => "stages",
            RunKind::Types => "types",
            RunKind::Solid => "3d",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            RunKind::Study => "study (shear cycles)",
            RunKind::Coarsening => "coarsening",
            RunKind::Rheology => "sheared (rheology)",
            RunKind::Stages => "stage protocol",
            RunKind::Types => "cell types",
            RunKind::Solid => "3D foam",
        }
    }
}

/// One column of a run's line in a list.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub key: String,
    /// The header.
    pub label: String,
    /// The header's tooltip: what the value is.
    pub title: String,
    /// What the list sorts by: a number, a string, or null for no value.
    pub value: Value,
    /// As shown ("–" for no value).
    pub text: String,
}

impl Column {
    pub fn to_json(&self) -> Value {
        json!({
            "key": self.key, "label": self.label, "title": self.title,
            "value": self.value, "text": self.text,
        })
    }
}

/// `v` to about `digits` significant digits, as a list shows it.
pub fn short(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    if v.fract() == 0.0 && v.abs() < 1e9 {
        return format!("{}", v as i64);
    }
    let e = v.abs().log10().floor() as i32;
    if !(-3..6).contains(&e) {
        return format!("{:.*e}", digits.saturating_sub(1), v);
    }
    let decimals = (digits as i32 - 1 - e).clamp(0, 9) as usize;
    let text = format!("{v:.decimals$}");
    // 0.500 reads as 0.5; significant zeros of a measurement are not known here.
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

fn numeric(key: &str, label: &str, title: &str, v: Option<f64>, digits: usize) -> Column {
    let v = v.filter(|x| x.is_finite());
    Column {
        key: key.into(),
        label: label.into(),
        title: title.into(),
        value: v.map_or(Value::Null, |x| json!(x)),
        text: v.map_or("–".into(), |x| short(x, digits)),
    }
}

/// A value with its standard error, sorted by the value.
fn with_error(key: &str, label: &str, title: &str, v: Option<f64>, se: Option<f64>) -> Column {
    let mut c = numeric(key, label, title, v, 3);
    if let (Some(_), Some(e)) = (v, se.filter(|e| e.is_finite())) {
        c.text = format!("{} ± {}", c.text, short(e, 2));
    }
    c
}

/// The first and last whole rows of a `timeseries.csv` that may still be growing, by header
/// name, read from its first 64 KiB and its last 64 KiB however long it is.
pub fn first_and_last_rows(path: &Path) -> Option<(Row, Row)> {
    let mut file = std::fs::File::open(path).ok()?;
    let mut head = vec![0u8; 65536];
    let n = file.read(&mut head).ok()?;
    head.truncate(n);
    let head = String::from_utf8_lossy(&head);
    let mut lines = head.split('\n');
    let header = lines.next()?;
    let first_line = lines.next().filter(|_| head.matches('\n').count() >= 2)?;
    let len = file.metadata().ok()?.len();
    file.seek(SeekFrom::Start(len.saturating_sub(65536))).ok()?;
    let mut tail = Vec::new();
    file.read_to_end(&mut tail).ok()?;
    let tail = std::str::from_utf8(&tail).ok()?;
    // Only whole lines: the last may still be being written.
    let whole = &tail[..tail.rfind('\n')?];
    let last_line = whole.rsplit('\n').next()?;
    if last_line == header {
        return None;
    }
    let names: Vec<&str> = header.split(',').collect();
    let parse = |line: &str| -> Option<Row> {
        let fields: Vec<&str> = line.split(',').collect();
        (fields.len() == names.len()).then(|| {
            names
                .iter()
                .zip(fields)
                .map(|(k, v)| (k.to_string(), v.parse::<f64>().ok()))
                .collect()
        })
    };
    Some((parse(first_line)?, parse(last_line)?))
}

/// A row of the timeseries by column name (a number where the field parses as one).
pub type Row = std::collections::BTreeMap<String, Option<f64>>;

/// What the list needs of a run directory, read cheaply: its config, its summary once
/// finished, its first and last rows.
pub struct Brief {
    pub config: Option<Config>,
    /// The config's TOML, for a sweep's grid keys.
    pub table: toml::Table,
    pub seed: Option<u64>,
    pub summary: Option<Summary>,
    pub complete: bool,
    pub rows: Option<(Row, Row)>,
}

impl Brief {
    pub fn read(root: &Path) -> Self {
        let text = std::fs::read_to_string(root.join("config.toml")).unwrap_or_default();
        let (seed, rest) = crate::config::split_seed(&text);
        Self {
            config: Config::from_file(&root.join("config.toml")).ok(),
            table: rest.parse().unwrap_or_default(),
            seed,
            summary: read_summary(root).ok(),
            complete: is_complete(root),
            rows: first_and_last_rows(&root.join(TIMESERIES)),
        }
    }

    fn last(&self, key: &str) -> Option<f64> {
        self.rows.as_ref()?.1.get(key).copied().flatten()
    }

    fn first(&self, key: &str) -> Option<f64> {
        self.rows.as_ref()?.0.get(key).copied().flatten()
    }

    /// The value at a dotted config key (`protocol.temperature`), as TOML has it.
    pub fn config_value(&self, key: &str) -> Option<&toml::Value> {
        let mut parts = key.split('.');
        let mut v = self.table.get(parts.next()?)?;
        for p in parts {
            v = v.as_table()?.get(p)?;
        }
        Some(v)
    }
}

/// The columns of a run of `kind`, `keys` (a sweep's grid keys) first.
pub fn columns(kind: RunKind, brief: &Brief, keys: &[String]) -> Vec<Column> {
    let mut out: Vec<Column> = keys
        .iter()
        .map(|key| {
            let label = key.rsplit('.').next().unwrap_or(key);
            match brief.config_value(key) {
                Some(toml::Value::Integer(i)) => numeric(key, label, key, Some(*i as f64), 6),
                Some(toml::Value::Float(f)) => numeric(key, label, key, Some(*f), 4),
                Some(other) => {
                    let text = other.as_str().map_or(other.to_string(), str::to_string);
                    Column {
                        key: key.clone(),
                        label: label.into(),
                        title: key.clone(),
                        value: json!(text),
                        text,
                    }
                }
                None if key == "seed" => numeric(key, label, key, brief.seed.map(|s| s as f64), 6),
                None => numeric(key, label, key, None, 4),
            }
        })
        .collect();
    let s = brief.summary.as_ref();
    let c = brief.config.as_ref();
    let final_or_last = |from_summary: Option<f64>, row_key: &str| {
        if brief.complete && from_summary.is_some() {
            from_summary
        } else {
            brief.last(row_key)
        }
    };
    // A run at one protocol temperature: how far it got, and at what T.
    let mcs_and_temperature = || {
        [
            numeric(
                "mcs",
                "MCS",
                "MCS reached",
                final_or_last(s.map(|s| s.mcs as f64), "mcs"),
                6,
            ),
            numeric(
                "temperature",
                "T",
                "protocol temperature",
                c.map(|c| c.protocol.temperature),
                3,
            ),
        ]
    };
    match kind {
        RunKind::Study => {
            let p = c.map(|c| &c.protocol);
            out.push(numeric(
                "temperature",
                "T",
                "hot-phase temperature",
                p.map(|p| p.temperature),
                3,
            ));
            out.push(numeric(
                "max_angle_deg",
                "θ",
                "maximum shear angle, degrees",
                p.map(|p| p.max_angle_deg),
                3,
            ));
            out.push(numeric(
                "tau_cycles",
                "τ (cyc)",
                "relaxation time of ln e, cycles",
                s.and_then(|s| s.analysis.tau_cycles),
                3,
            ));
            out.push(numeric(
                "r2",
                "R²",
                "R² of the relaxation fit",
                s.and_then(|s| s.analysis.r2),
                3,
            ));
            out.push(numeric(
                "eccentricity_final",
                "e final",
                "the cavity's eccentricity at the end (the last row while running)",
                final_or_last(s.map(|s| s.eccentricity_final), "eccentricity"),
                4,
            ));
        }
        RunKind::Coarsening => {
            let foam = s.and_then(|s| s.foam.as_ref());
            let first = foam
                .map(|f| f.bubbles_initial as f64)
                .or(brief.first("bubbles_alive"));
            let last = if brief.complete {
                foam.map(|f| f.bubbles_final as f64)
            } else {
                None
            }
            .or(brief.last("bubbles_alive"));
            let mut n = numeric(
                "bubbles",
                "N",
                "bubbles at the first → last measurement",
                last,
                6,
            );
            if let (Some(a), Some(b)) = (first, last) {
                n.text = format!("{} → {}", short(a, 6), short(b, 6));
            }
            out.push(n);
            let g = foam.and_then(|f| f.growth_mean_area.as_ref());
            out.push(with_error(
                "area_exponent",
                "Ā exponent",
                "α of the mean bubble area Ā ∝ tᵅ over the late snapshots (± standard error)",
                g.map(|g| g.alpha),
                g.map(|g| g.alpha_stderr),
            ));
            out.push(numeric(
                "mu2_final",
                "μ₂",
                "second moment of p(n) at the last snapshot",
                foam.and_then(|f| f.mu2_final),
                3,
            ));
        }
        RunKind::Solid => {
            // A 3D run's summary is not the 2D one: the columns come from its timeseries.
            let (first, last) = (brief.first("bubbles"), brief.last("bubbles"));
            let mut n = numeric(
                "bubbles",
                "N",
                "bubbles at the first → last measurement",
                last,
                6,
            );
            if let (Some(a), Some(b)) = (first, last) {
                n.text = format!("{} → {}", short(a, 6), short(b, 6));
            }
            out.push(n);
            out.push(numeric(
                "volume_mean",
                "⟨V⟩",
                "mean bubble volume (sites) at the last measurement",
                brief.last("volume_mean"),
                4,
            ));
            out.push(numeric(
                "faces_mean",
                "⟨F⟩",
                "mean number of faces at the last measurement",
                brief.last("faces_mean"),
                4,
            ));
            out.push(numeric(
                "faces_m2",
                "μ₂",
                "second moment of p(F) at the last measurement",
                brief.last("faces_m2"),
                3,
            ));
        }
        RunKind::Rheology => {
            let r = s.and_then(|s| s.rheology.as_ref());
            out.push(numeric(
                "strain_final",
                "γ reached",
                "the strain at the end (the last row while running)",
                final_or_last(s.map(|s| s.strain_final), "strain"),
                3,
            ));
            out.push(with_error(
                "modulus",
                "G",
                "elastic modulus of the stress–strain curve (± standard error)",
                r.and_then(|r| r.modulus),
                r.and_then(|r| r.modulus_stderr),
            ));
            out.push(with_error(
                "yield_strain",
                "yield γ",
                "yield strain, where the elastic line meets the plateau",
                r.and_then(|r| r.yield_strain),
                r.and_then(|r| r.yield_strain_stderr),
            ));
            out.push(with_error(
                "plateau_stress",
                "plateau σ",
                "the plastic plateau's shear stress (± standard error)",
                r.and_then(|r| r.plateau_stress),
                r.and_then(|r| r.plateau_stress_stderr),
            ));
        }
        RunKind::Types => {
            let t = s.and_then(|s| s.types.as_ref());
            out.extend(mcs_and_temperature());
            out.push(numeric(
                "boundary_hetero_final",
                "hetero boundary",
                "the heterotypic boundary at the end: first-neighbour site pairs between cells of two different types, the medium left out (the last row while running)",
                final_or_last(t.and_then(|t| t.get("boundary.hetero")), "boundary.hetero"),
                6,
            ));
            out.push(numeric(
                "aggregate_eccentricity_final",
                "aggregate e",
                "the eccentricity of the union of types.aggregate's types at the end (the last row while running)",
                final_or_last(
                    t.and_then(|t| t.get("aggregate.eccentricity")),
                    "aggregate.eccentricity",
                ),
                4,
            ));
        }
        RunKind::Stages => {
            out.extend(mcs_and_temperature());
            out.push(numeric(
                "energy_final",
                "H final",
                "energy at the end (the last row while running)",
                final_or_last(s.map(|s| s.energy_final), "energy"),
                4,
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_numbers() {
        assert_eq!(short(2.71234, 3), "2.71");
        assert_eq!(short(1234.7, 3), "1235");
        assert_eq!(short(0.012345, 3), "0.0123");
        assert_eq!(short(2.5e-5, 3), "2.50e-5");
        assert_eq!(short(0.5, 3), "0.5");
        assert_eq!(short(4096.0, 6), "4096", "counts as integers");
        assert_eq!(short(f64::NAN, 3), "–");
        assert_eq!(short(0.0, 3), "0");
    }
}
