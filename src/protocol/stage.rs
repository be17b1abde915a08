//! The stages a `kind = "stages"` protocol is written in, as the run config gives them:
//!
//! ```toml
//! [protocol]
//! kind = "stages"
//! stages = [
//!   { do = "slide", to_deg = 20.0, steps = 10, mcs = 50 },
//!   { do = "hold", mcs = 2000, temperature = 0.0, measure_every = 100 },
//!   { do = "repeat", times = 5, stages = [ { do = "shear", rate = 0.001, mcs = 100 }, { do = "measure" } ] },
//! ]
//! ```
//!
//! Parsed by hand from the TOML value so that every error names the stage (counted from 1,
//! nested ones as `stages[2].stages[1]`) and the key, with the keys that stage allows.

use std::fmt::Write;

use crate::error::{FrothError, Result};
use crate::io::toml_float as float;

/// Where a slide goes: an absolute or relative angle (degrees, tan of it the strain) or strain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SlideTarget {
    ToDeg(f64),
    ByDeg(f64),
    ToStrain(f64),
    ByStrain(f64),
}

impl SlideTarget {
    /// The strain the slide ends at, starting from strain `from`.
    pub fn strain_from(self, from: f64) -> f64 {
        match self {
            Self::ToDeg(a) => a.to_radians().tan(),
            Self::ByDeg(a) => (from.atan() + a.to_radians()).tan(),
            Self::ToStrain(g) => g,
            Self::ByStrain(g) => from + g,
        }
    }

    fn key_value(self) -> (&'static str, f64) {
        match self {
            Self::ToDeg(v) => ("to_deg", v),
            Self::ByDeg(v) => ("by_deg", v),
            Self::ToStrain(v) => ("to_strain", v),
            Self::ByStrain(v) => ("by_strain", v),
        }
    }
}

/// One stage as written. `temperature: None` takes `protocol.temperature`; `measure_every`
/// (0: never) adds a measurement every that many MCS of the stage, its last MCS included.
#[derive(Debug, Clone, PartialEq)]
pub enum Stage {
    /// The rows slide to `target` in `steps` equal increments of strain, `mcs` MCS at
    /// `temperature` after each.
    Slide {
        target: SlideTarget,
        steps: u64,
        mcs: u64,
        temperature: Option<f64>,
        measure_every: u64,
        /// A snapshot at every this many of the stage's own rows (0: none).
        snapshot_every: u64,
    },
    /// `mcs` MCS at `temperature`, no shear.
    Hold {
        mcs: u64,
        temperature: Option<f64>,
        measure_every: u64,
        /// A snapshot at every this many of the stage's own rows (0: none).
        snapshot_every: u64,
    },
    /// Steady shear: before each of `mcs` MCS the strain grows by `rate`.
    Shear {
        rate: f64,
        mcs: u64,
        temperature: Option<f64>,
        measure_every: u64,
        /// A snapshot at every this many of the stage's own rows (0: none).
        snapshot_every: u64,
    },
    /// Oscillatory shear: before MCS t (from 1) the strain is γ₀ + amplitude·sin(2π t / period),
    /// γ₀ the strain the stage starts at.
    Oscillate {
        amplitude: f64,
        period_mcs: u64,
        mcs: u64,
        temperature: Option<f64>,
        measure_every: u64,
        /// A snapshot at every this many of the stage's own rows (0: none).
        snapshot_every: u64,
    },
    /// A timeseries row (and a bubble-track record) now.
    Measure,
    /// A snapshot (lattice, cells, picture) now.
    Snapshot,
    /// `stages` run `times` times over.
    Repeat { times: u64, stages: Vec<Stage> },
}

/// The names a stage's `do` may take.
pub const STAGE_KINDS: &str =
    "\"slide\", \"hold\", \"shear\", \"oscillate\", \"measure\", \"snapshot\", \"repeat\"";

const MOST_MCS: u64 = 1_000_000_000_000;
const MOST_DEPTH: usize = 8;

/// Reads `protocol.stages` (the TOML array); `file` names the config in errors.
pub fn parse_stages(value: &toml::Value, file: &str) -> Result<Vec<Stage>> {
    parse_list(value, "protocol.stages", file, 0)
}

fn parse_list(value: &toml::Value, path: &str, file: &str, depth: usize) -> Result<Vec<Stage>> {
    let toml::Value::Array(items) = value else {
        return Err(FrothError::config(
            file,
            path,
            format!("must be an array of stage tables {{ do = ... }}, do one of {STAGE_KINDS}"),
        ));
    };
    if items.is_empty() {
        return Err(FrothError::config(
            file,
            path,
            "holds no stage; give at least one",
        ));
    }
    items
        .iter()
        .enumerate()
        .map(|(i, item)| parse_stage(item, &format!("{path}[{}]", i + 1), file, depth))
        .collect()
}

/// A stage's table, its keys checked off as they are read.
struct Fields<'a> {
    table: &'a toml::Table,
    path: &'a str,
    file: &'a str,
    kind: &'a str,
    allowed: &'static [&'static str],
}

impl Fields<'_> {
    fn error(&self, key: &str, message: impl std::fmt::Display) -> FrothError {
        FrothError::config(
            self.file,
            &format!("{}.{key}", self.path),
            format!("({} stage) {message}", self.kind),
        )
    }

    fn has(&self, key: &str) -> bool {
        self.table.contains_key(key)
    }

    fn float(&self, key: &str) -> Result<Option<f64>> {
        match self.table.get(key) {
            None => Ok(None),
            Some(toml::Value::Float(v)) if v.is_finite() => Ok(Some(*v)),
            Some(toml::Value::Integer(v)) => Ok(Some(*v as f64)),
            Some(other) => Err(self.error(key, format!("must be a finite number, got {other}"))),
        }
    }

    fn int(&self, key: &str, lo: u64, hi: u64, default: Option<u64>) -> Result<u64> {
        match (self.table.get(key), default) {
            (None, Some(d)) => Ok(d),
            (None, None) => Err(self.error(key, "is missing")),
            (Some(toml::Value::Integer(v)), _)
                if (lo as i128..=hi as i128).contains(&(*v as i128)) =>
            {
                Ok(*v as u64)
            }
            (Some(other), _) => Err(self.error(key, crate::bounds::Int::new(lo, hi).refuse(other))),
        }
    }

    fn temperature(&self) -> Result<Option<f64>> {
        let t = self.float("temperature")?;
        t.map(|v| crate::bounds::TEMPERATURE.check(v))
            .transpose()
            .map_err(|e| self.error("temperature", e))
    }

    fn measure_every(&self, mcs: u64) -> Result<u64> {
        self.int("measure_every", 0, mcs, Some(0))
    }

    /// `snapshot_every`: counts the rows `measure_every` makes, so it needs them.
    fn snapshot_every(&self, measure_every: u64) -> Result<u64> {
        let every = self.int("snapshot_every", 0, MOST_MCS, Some(0))?;
        if every > 0 && measure_every == 0 {
            return Err(self.error(
                "snapshot_every",
                "counts the stage's rows: give measure_every too (a row every that many MCS)",
            ));
        }
        Ok(every)
    }

    fn check_keys(&self) -> Result<()> {
        for key in self.table.keys() {
            if key != "do" && !self.allowed.contains(&key.as_str()) {
                let allowed = if self.allowed.is_empty() {
                    "none besides `do`".to_string()
                } else {
                    self.allowed.join(", ")
                };
                return Err(self.error(
                    key,
                    format!("is not a key of this stage; allowed: {allowed}"),
                ));
            }
        }
        Ok(())
    }
}

fn parse_stage(value: &toml::Value, path: &str, file: &str, depth: usize) -> Result<Stage> {
    let toml::Value::Table(table) = value else {
        return Err(FrothError::config(
            file,
            path,
            format!("must be a table {{ do = ... }}, do one of {STAGE_KINDS}; got {value}"),
        ));
    };
    let kind = match table.get("do") {
        Some(toml::Value::String(s)) => s.as_str(),
        Some(other) => {
            return Err(FrothError::config(
                file,
                &format!("{path}.do"),
                format!("must be one of {STAGE_KINDS}, got {other}"),
            ))
        }
        None => {
            return Err(FrothError::config(
                file,
                &format!("{path}.do"),
                format!("is missing: say what the stage does, one of {STAGE_KINDS}"),
            ))
        }
    };
    let allowed: &'static [&'static str] = match kind {
        "slide" => &[
            "to_deg",
            "by_deg",
            "to_strain",
            "by_strain",
            "steps",
            "mcs",
            "temperature",
            "measure_every",
            "snapshot_every",
        ],
        "hold" => &["mcs", "temperature", "measure_every", "snapshot_every"],
        "shear" => &[
            "rate",
            "mcs",
            "temperature",
            "measure_every",
            "snapshot_every",
        ],
        "oscillate" => &[
            "amplitude",
            "period_mcs",
            "mcs",
            "periods",
            "temperature",
            "measure_every",
            "snapshot_every",
        ],
        "measure" | "snapshot" => &[],
        "repeat" => &["times", "stages"],
        other => {
            return Err(FrothError::config(
                file,
                &format!("{path}.do"),
                format!("unknown stage \"{other}\"; allowed: {STAGE_KINDS}"),
            ))
        }
    };
    let f = Fields {
        table,
        path,
        file,
        kind,
        allowed,
    };
    f.check_keys()?;
    Ok(match kind {
        "slide" => parse_slide(&f)?,
        "hold" => {
            let mcs = f.int("mcs", 1, MOST_MCS, None)?;
            let measure_every = f.measure_every(mcs)?;
            Stage::Hold {
                mcs,
                temperature: f.temperature()?,
                measure_every,
                snapshot_every: f.snapshot_every(measure_every)?,
            }
        }
        "shear" => {
            let mcs = f.int("mcs", 1, MOST_MCS, None)?;
            let rate = f
                .float("rate")?
                .ok_or_else(|| f.error("rate", "is missing: the strain added before every MCS"))?;
            if rate == 0.0 || rate.abs() > 1.0 {
                return Err(f.error(
                    "rate",
                    format!("must be a strain per MCS with 0 < |rate| ≤ 1, got {rate}"),
                ));
            }
            let measure_every = f.measure_every(mcs)?;
            Stage::Shear {
                rate,
                mcs,
                temperature: f.temperature()?,
                measure_every,
                snapshot_every: f.snapshot_every(measure_every)?,
            }
        }
        "oscillate" => parse_oscillate(&f)?,
        "measure" => Stage::Measure,
        "snapshot" => Stage::Snapshot,
        _ => {
            if depth + 1 >= MOST_DEPTH {
                return Err(f.error("stages", format!("repeats nest at most {MOST_DEPTH} deep")));
            }
            let times = f.int("times", 1, 1_000_000_000, None)?;
            let inner = table
                .get("stages")
                .ok_or_else(|| f.error("stages", "is missing: the stages to repeat"))?;
            Stage::Repeat {
                times,
                stages: parse_list(inner, &format!("{path}.stages"), file, depth + 1)?,
            }
        }
    })
}

fn parse_slide(f: &Fields) -> Result<Stage> {
    let given: Vec<&str> = ["to_deg", "by_deg", "to_strain", "by_strain"]
        .into_iter()
        .filter(|k| f.has(k))
        .collect();
    if given.len() != 1 {
        return Err(f.error(
            given.get(1).copied().unwrap_or("to_deg"),
            "give exactly one of to_deg, by_deg (angles in degrees, strain = tan), to_strain, by_strain",
        ));
    }
    let key = given[0];
    let v = f.float(key)?.unwrap_or(0.0);
    let target = match key {
        "to_deg" => {
            crate::bounds::SHEAR_ANGLE
                .check(v)
                .map_err(|e| f.error(key, e))?;
            SlideTarget::ToDeg(v)
        }
        "by_deg" => {
            crate::bounds::SLIDE_STEP
                .check(v)
                .map_err(|e| f.error(key, e))?;
            SlideTarget::ByDeg(v)
        }
        _ => {
            if v.abs() > 1e6 {
                return Err(f.error(key, format!("must be a strain within ±1e6, got {v}")));
            }
            if key == "to_strain" {
                SlideTarget::ToStrain(v)
            } else {
                SlideTarget::ByStrain(v)
            }
        }
    };
    let mcs = f.int("mcs", 0, MOST_MCS, Some(0))?;
    let steps = f.int("steps", 1, 1_000_000, Some(1))?;
    let measure_every = f.measure_every(mcs.saturating_mul(steps))?;
    Ok(Stage::Slide {
        target,
        steps,
        mcs,
        temperature: f.temperature()?,
        measure_every,
        snapshot_every: f.snapshot_every(measure_every)?,
    })
}

fn parse_oscillate(f: &Fields) -> Result<Stage> {
    let amplitude = f
        .float("amplitude")?
        .ok_or_else(|| f.error("amplitude", "is missing: the strain amplitude"))?;
    if !(amplitude > 0.0 && amplitude <= 1e3) {
        return Err(f.error(
            "amplitude",
            format!("must be a strain in (0, 1000], got {amplitude}"),
        ));
    }
    let period_mcs = f.int("period_mcs", 2, MOST_MCS, None)?;
    let mcs = match (f.has("mcs"), f.has("periods")) {
        (true, false) => f.int("mcs", 1, MOST_MCS, None)?,
        (false, true) => f
            .int("periods", 1, MOST_MCS / period_mcs, None)?
            .saturating_mul(period_mcs),
        _ => {
            return Err(f.error(
                "mcs",
                "give exactly one of mcs (the stage's length) or periods (whole periods)",
            ))
        }
    };
    let measure_every = f.measure_every(mcs)?;
    Ok(Stage::Oscillate {
        amplitude,
        period_mcs,
        mcs,
        temperature: f.temperature()?,
        measure_every,
        snapshot_every: f.snapshot_every(measure_every)?,
    })
}

/// The stages as a TOML array, one stage a line (nested repeats indented), parsing back to
/// the same stages.
pub fn render_stages(stages: &[Stage]) -> String {
    let mut s = String::from("stages = [\n");
    render_list(&mut s, stages, 1);
    s.push_str("]\n");
    s
}

fn render_list(s: &mut String, stages: &[Stage], indent: usize) {
    for stage in stages {
        let pad = "  ".repeat(indent);
        let _ = write!(s, "{pad}{{ do = ");
        let mut keys: Vec<(&str, String)> = Vec::new();
        let run = |mcs: u64,
                   t: Option<f64>,
                   (every, snapshots): (u64, u64),
                   keys: &mut Vec<(&str, String)>| {
            keys.push(("mcs", mcs.to_string()));
            if let Some(t) = t {
                keys.push(("temperature", float(t)));
            }
            if every > 0 {
                keys.push(("measure_every", every.to_string()));
            }
            if snapshots > 0 {
                keys.push(("snapshot_every", snapshots.to_string()));
            }
        };
        let name = match stage {
            Stage::Slide {
                target,
                steps,
                mcs,
                temperature,
                measure_every,
                snapshot_every,
            } => {
                let (k, v) = target.key_value();
                keys.push((k, float(v)));
                keys.push(("steps", steps.to_string()));
                run(
                    *mcs,
                    *temperature,
                    (*measure_every, *snapshot_every),
                    &mut keys,
                );
                "slide"
            }
            Stage::Hold {
                mcs,
                temperature,
                measure_every,
                snapshot_every,
            } => {
                run(
                    *mcs,
                    *temperature,
                    (*measure_every, *snapshot_every),
                    &mut keys,
                );
                "hold"
            }
            Stage::Shear {
                rate,
                mcs,
                temperature,
                measure_every,
                snapshot_every,
            } => {
                keys.push(("rate", float(*rate)));
                run(
                    *mcs,
                    *temperature,
                    (*measure_every, *snapshot_every),
                    &mut keys,
                );
                "shear"
            }
            Stage::Oscillate {
                amplitude,
                period_mcs,
                mcs,
                temperature,
                measure_every,
                snapshot_every,
            } => {
                keys.push(("amplitude", float(*amplitude)));
                keys.push(("period_mcs", period_mcs.to_string()));
                run(
                    *mcs,
                    *temperature,
                    (*measure_every, *snapshot_every),
                    &mut keys,
                );
                "oscillate"
            }
            Stage::Measure => "measure",
            Stage::Snapshot => "snapshot",
            Stage::Repeat { times, stages } => {
                let _ = writeln!(s, "\"repeat\", times = {times}, stages = [");
                render_list(s, stages, indent + 1);
                let _ = writeln!(s, "{pad}] }},");
                continue;
            }
        };
        let _ = write!(s, "\"{name}\"");
        for (k, v) in keys {
            let _ = write!(s, ", {k} = {v}");
        }
        s.push_str(" },\n");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Vec<Stage>> {
        let v: toml::Table = toml::from_str(text).unwrap();
        parse_stages(&v["stages"], "test.toml")
    }

    #[test]
    fn stages_render_and_parse_back_to_the_same() {
        let stages = parse(
            r#"stages = [
              { do = "slide", to_deg = 9, steps = 3, mcs = 10, temperature = 0.5 },
              { do = "repeat", times = 4, stages = [
                { do = "shear", rate = -0.002, mcs = 50, measure_every = 10 },
                { do = "oscillate", amplitude = 0.1, period_mcs = 20, periods = 3 },
                { do = "measure" }, { do = "snapshot" } ] },
              { do = "hold", mcs = 7 },
              { do = "slide", by_strain = 0.25 },
            ]"#,
        )
        .unwrap();
        assert_eq!(stages.len(), 4);
        let Stage::Repeat {
            times: 4,
            stages: inner,
        } = &stages[1]
        else {
            panic!("{:?}", stages[1]);
        };
        assert!(matches!(inner[1], Stage::Oscillate { mcs: 60, .. }));
        let again = parse(&render_stages(&stages)).unwrap();
        assert_eq!(again, stages);
    }

    #[test]
    fn errors_name_the_stage_and_the_key() {
        let cases = [
            (
                r#"stages = [{ do = "hold", mcs = 5 }, { do = "slide", to_dg = 3 }]"#,
                "protocol.stages[2].to_dg",
            ),
            (r#"stages = [{ do = "slid" }]"#, "protocol.stages[1].do"),
            (r#"stages = [{ mcs = 3 }]"#, "protocol.stages[1].do"),
            (
                r#"stages = [{ do = "slide", to_deg = 90 }]"#,
                "protocol.stages[1].to_deg",
            ),
            (
                r#"stages = [{ do = "slide", to_deg = 9, by_deg = 1 }]"#,
                "protocol.stages[1].by_deg",
            ),
            (
                r#"stages = [{ do = "hold", mcs = 0 }]"#,
                "protocol.stages[1].mcs",
            ),
            (
                r#"stages = [{ do = "hold", mcs = 5, measure_every = 6 }]"#,
                "protocol.stages[1].measure_every",
            ),
            (
                r#"stages = [{ do = "hold", mcs = 5, temperature = -1 }]"#,
                "protocol.stages[1].temperature",
            ),
            (
                r#"stages = [{ do = "shear", rate = 0, mcs = 5 }]"#,
                "protocol.stages[1].rate",
            ),
            (
                r#"stages = [{ do = "oscillate", amplitude = 0.1, period_mcs = 10 }]"#,
                "protocol.stages[1].mcs",
            ),
            (
                r#"stages = [{ do = "repeat", times = 2, stages = [{ do = "measure", mcs = 1 }] }]"#,
                "protocol.stages[1].stages[1].mcs",
            ),
            (
                r#"stages = [{ do = "repeat", times = 0, stages = [{ do = "measure" }] }]"#,
                "protocol.stages[1].times",
            ),
            (r#"stages = []"#, "protocol.stages"),
            (r#"stages = [3]"#, "protocol.stages[1]"),
        ];
        for (text, key) in cases {
            match parse(text) {
                Err(FrothError::Config {
                    key: k, message, ..
                }) => {
                    assert_eq!(k, key, "{text}: {message}");
                    assert!(!message.contains('\n'), "{message}");
                }
                other => panic!("{text}: {other:?}"),
            }
        }
    }

    #[test]
    fn slide_targets_are_reached_from_any_strain() {
        assert!((SlideTarget::ToDeg(45.0).strain_from(3.0) - 1.0).abs() < 1e-12);
        assert!((SlideTarget::ByDeg(45.0).strain_from(0.0) - 1.0).abs() < 1e-12);
        assert!((SlideTarget::ByDeg(-9.0).strain_from(9f64.to_radians().tan())).abs() < 1e-12);
        assert_eq!(SlideTarget::ByStrain(0.5).strain_from(2.0), 2.5);
        assert_eq!(SlideTarget::ToStrain(-0.5).strain_from(2.0), -0.5);
    }
}
