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
    // The key as the user wrote it, under its table (`set.x`) unless it came bare (`--set x`).
    let named = |key: &str| {
        if context.is_empty() {
            key.to_string()
        } else {
            format!("{context}.{key}")
        }
    };
    let mut table: toml::Table = toml::from_str(&render_toml(base)).map_err(|e| {
        FrothError::config(file, "base", format!("cannot re-read the base config: {e}"))
    })?;
    // The rendering holds only the keys of the base's protocol kind; an override may switch
    // the kind, so every protocol key is offered, and those of the other kind dropped below.
    let all_protocol = toml::Value::try_from(&base.protocol).map_err(|e| {
        FrothError::config(
            file,
            "base",
            format!("cannot re-read the base protocol: {e}"),
        )
    })?;
    if let (Some(toml::Value::Table(p)), toml::Value::Table(all)) =
        (table.get_mut("protocol"), all_protocol)
    {
        for (k, v) in all {
            p.entry(k).or_insert(v);
        }
    }
    // The config.toml of a run leaves out a healing tolerance at its default (the study's
    // files stay as they were): it is offered all the same.
    if let Some(toml::Value::Table(f)) = table.get_mut("foam") {
        f.entry("relax_area_tolerance")
            .or_insert(toml::Value::Float(base.foam.relax_area_tolerance));
        // So is a dry foam's liquid fraction, 0.
        f.entry("liquid_fraction")
            .or_insert(toml::Value::Float(base.foam.liquid_fraction));
        // And a 2D run's depth, 0 (`foam.depth = D` makes a 3D run).
        f.entry("depth")
            .or_insert(toml::Value::Integer(base.foam.depth as i64));
    }
    // A 2D run's config.toml has no x or z boundary: offered, and dropped again below when no
    // override set them.
    let mut offered_boundaries = Vec::new();
    if let Some(toml::Value::Table(m)) = table.get_mut("model") {
        for key in ["boundary_x", "boundary_z"] {
            if !m.contains_key(key) {
                m.insert(key.into(), toml::Value::String("periodic".into()));
                offered_boundaries.push(key);
            }
        }
    }
    // A config without cell types renders no `[types]`: it is offered too, so that types can
    // be declared by override (`types.cells` with `types.contact`), and dropped again below
    // when no override touched it.
    let offered_types = !table.contains_key("types");
    if offered_types {
        let types = toml::Value::try_from(&base.types).map_err(|e| {
            FrothError::config(file, "base", format!("cannot re-read the base types: {e}"))
        })?;
        table.insert("types".into(), types);
    }
    // The medium's area stiffness is left out of a typed run's config.toml at 0: offered too.
    if let Some(toml::Value::Table(medium)) =
        table.get_mut("types").and_then(|t| t.get_mut("medium"))
    {
        medium
            .entry("lambda_area")
            .or_insert(toml::Value::Float(base.types.medium.lambda_area));
    }
    for (key, value) in overrides {
        if key == "seed" {
            return Err(FrothError::config(
                file,
                &named("seed"),
                "the seed is not a sweep key: set the sweep's top-level `seed` and `replicates`",
            ));
        }
        let parts: Vec<&str> = key.split('.').collect();
        let (last, sections) = parts.split_last().expect("split gives at least one part");
        let mut t = &mut table;
        let mut walk = sections.iter().enumerate();
        while let Some((depth, s)) = walk.next() {
            let sections: Vec<&str> = t
                .iter()
                .filter(|(_, v)| v.is_table())
                .map(|(k, _)| k.as_str())
                .collect();
            let message = match crate::config::suggest::nearest(s, sections) {
                Some(n) => format!("no such config key: `{s}` is not a config section; did you mean `{n}`? (see `froth config`)"),
                None => format!("no such config key (`{s}` is not a config section; see `froth config`)"),
            };
            // An entry of a list of tables by its index: `obstacles[0].radius`.
            if let Some((list, i)) = s
                .strip_suffix(']')
                .and_then(|r| r.split_once('['))
                .and_then(|(n, i)| Some((n, i.parse::<usize>().ok()?)))
            {
                t = match t.get_mut(list) {
                    Some(toml::Value::Array(items)) => {
                        let n = items.len();
                        match items.get_mut(i) {
                            Some(toml::Value::Table(inner)) => inner,
                            _ => {
                                return Err(FrothError::config(
                                    file,
                                    &named(key),
                                    format!("`{list}` has {n} entries: no entry {i}"),
                                ))
                            }
                        }
                    }
                    _ => return Err(FrothError::config(file, &named(key), message)),
                };
                continue;
            }
            t = match t.get_mut(*s) {
                Some(toml::Value::Table(inner)) => inner,
                // A list of named tables (`types.cells`) is entered by name: `types.cells.A.lambda_area`.
                Some(toml::Value::Array(items)) if walk.len() > 0 => {
                    let (_, name) = walk.next().expect("walk has one more part");
                    named_table(items, name).map_err(|names| {
                        let list = parts[..=depth].join(".");
                        let message = if names.is_empty() {
                            format!("no entry of `{list}` is named `{name}`: it has none")
                        } else {
                            format!(
                                "no entry of `{list}` is named `{name}`; its names: {}",
                                names.join(", ")
                            )
                        };
                        FrothError::config(file, &named(key), message)
                    })?
                }
                _ => return Err(FrothError::config(file, &named(key), message)),
            };
        }
        let Some(old) = t.get(*last) else {
            let hint = crate::config::suggest::did_you_mean(key, t.keys().map(String::as_str));
            return Err(FrothError::config(
                file,
                &named(key),
                format!("no such config key{hint} (see `froth config` for every key)"),
            ));
        };
        let new = match (old, value) {
            (toml::Value::Float(_), toml::Value::Integer(i)) => toml::Value::Float(*i as f64),
            (toml::Value::Table(_), toml::Value::Table(_)) if sections.is_empty() => {
                return Err(FrothError::config(
                    file,
                    &named(key),
                    "is a config section, not a key",
                ))
            }
            _ => value.clone(),
        };
        t.insert(last.to_string(), new);
    }
    if offered_types && !overrides.iter().any(|(k, _)| k.starts_with("types.")) {
        table.remove("types");
    }
    if let Some(toml::Value::Table(m)) = table.get_mut("model") {
        for key in offered_boundaries {
            if !overrides.iter().any(|(k, _)| k == &format!("model.{key}")) {
                m.remove(key);
            }
        }
    }
    if let Some(toml::Value::Table(p)) = table.get_mut("protocol") {
        let foreign = crate::config::ProtocolKind::written(p).foreign_keys();
        // A foreign key the sweep set itself stays, to be refused by name.
        let set = |k: &str| overrides.iter().any(|(o, _)| o == &format!("protocol.{k}"));
        p.retain(|k, _| !foreign.iter().any(|(f, _)| *f == k) || set(k));
    }
    let text = toml::to_string(&table).map_err(|e| {
        FrothError::config(
            file,
            context,
            format!("cannot write the overridden config: {e}"),
        )
    })?;
    let source = if label.is_empty() {
        file.to_string()
    } else {
        format!("{file} ({label})")
    };
    Config::from_toml_str(&text, &source, base_dir).map_err(|e| match e {
        // Line numbers point into the config rebuilt here, not into anything the user wrote.
        FrothError::Config { file, key, message } => {
            let message = match message.rfind(" (line ") {
                Some(i) if message.ends_with(')') => message[..i].to_string(),
                _ => message,
            };
            FrothError::Config { file, key, message }
        }
        other => other,
    })
}

/// The table of `items` whose `name` is `name`; else the names there are, quoted.
fn named_table<'a>(
    items: &'a mut [toml::Value],
    name: &str,
) -> std::result::Result<&'a mut toml::Table, Vec<String>> {
    let names: Vec<String> = items
        .iter()
        .filter_map(|v| v.get("name").and_then(toml::Value::as_str))
        .map(|n| format!("`{n}`"))
        .collect();
    items
        .iter_mut()
        .filter_map(toml::Value::as_table_mut)
        .find(|t| t.get("name").and_then(toml::Value::as_str) == Some(name))
        .ok_or(names)
}

/// Parses one `--set KEY=VALUE`: the value is read as TOML (`9.0`, `20`, `"voronoi"`,
/// `[1, 2]`), and a bare word that is not TOML as a string (`foam.init=voronoi`).
pub fn parse_assignment(arg: &str) -> Result<(String, toml::Value)> {
    let bad = |m: String| FrothError::config("--set", arg, m);
    let Some((key, value)) = arg.split_once('=') else {
        return Err(bad(
            "expected KEY=VALUE with a dotted config key, e.g. --set protocol.temperature=1.5"
                .into(),
        ));
    };
    let (key, value) = (key.trim(), value.trim());
    if key.is_empty() || key.split('.').any(str::is_empty) {
        return Err(bad(format!(
            "`{key}` is not a dotted config key (e.g. protocol.temperature; see `froth config`)"
        )));
    }
    if value.is_empty() {
        return Err(bad(format!("no value after `{key}=`")));
    }
    let parsed = toml::from_str::<toml::Table>(&format!("v = {value}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(value.to_string()));
    Ok((key.to_string(), parsed))
}
