//! Grid expansion and config overrides by dotted key (`protocol.max_angle_deg`).

use std::path::Path;

use crate::config::{render_toml, Config};
use crate::error::{FrothError, Result};

/// Every combination of the axes' values, the first axis outermost.
pub fn expand_grid(axes: &[(String, Vec<toml::Value>)]) -> Vec<Vec<(String, toml::Value)>> {
    let mut points: Vec<Vec<(String, toml::Value)>> = vec![Vec::new()];
    for (key, values) in axes {
        let mut next = Vec::with_capacity(points.len() * values.len());
        for p in &points {
            for v in values {
                let mut q = p.clone();
                q.push((key.clone(), v.clone()));
                next.push(q);
            }
        }
        points = next;
    }
    points
}

/// A value as it reads in TOML (strings quoted), for names and tables.
pub fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// `base` with each `(dotted key, value)` replaced, validated as a config. `file` names the
/// sweep file in errors, `section` the table the keys come from (`set`, `grid`) and `label`
/// the grid point whose values fail validation.
pub fn apply_overrides(
    base: &Config,
    overrides: &[(String, toml::Value)],
    file: &str,
    section: &str,
    label: &str,
    base_dir: Option<&Path>,
) -> Result<Config> {
    let context = section;
    let mut table: toml::Table = toml::from_str(&render_toml(base)).map_err(|e| {
        FrothError::config(file, "base", format!("cannot re-read the base config: {e}"))
    })?;
    for (key, value) in overrides {
        if key == "seed" {
            return Err(FrothError::config(
                file,
                &format!("{context}.seed"),
                "the seed is not a sweep key: set the sweep's top-level `seed` and `replicates`",
            ));
        }
        let parts: Vec<&str> = key.split('.').collect();
        let (last, sections) = parts.split_last().expect("split gives at least one part");
        let mut t = &mut table;
        for s in sections {
            t = match t.get_mut(*s) {
                Some(toml::Value::Table(inner)) => inner,
                _ => {
                    return Err(FrothError::config(
                        file,
                        &format!("{context}.{key}"),
                        format!(
                        "no such config key (`{s}` is not a config section; see `froth config`)"
                    ),
                    ))
                }
            };
        }
        let Some(old) = t.get(*last) else {
            return Err(FrothError::config(
                file,
                &format!("{context}.{key}"),
                "no such config key (see `froth config` for every key)",
            ));
        };
        let new = match (old, value) {
            (toml::Value::Float(_), toml::Value::Integer(i)) => toml::Value::Float(*i as f64),
            (toml::Value::Table(_), toml::Value::Table(_)) if sections.is_empty() => {
                return Err(FrothError::config(
                    file,
                    &format!("{context}.{key}"),
                    "is a config section, not a key",
                ))
            }
            _ => value.clone(),
        };
        t.insert(last.to_string(), new);
    }
    let text = toml::to_string(&table).map_err(|e| {
        FrothError::config(
            file,
            context,
            format!("cannot write the overridden config: {e}"),
        )
    })?;
    Config::from_toml_str(&text, &format!("{file} ({label})"), base_dir)
}
