//! A run directory's files and the catalogue of what they show.

use std::path::{Path, PathBuf};

use serde_json::{json, Value};

use super::chart::{hex, Chart, Figure};
use super::types::CellTypeKey;
use crate::config::Config;
use crate::error::{FrothError, Result};
use crate::experiment::diffusion::MsdPoint;
use crate::experiment::foam::{foam_rows, snapshot_lattices};
use crate::experiment::output::{is_complete, read_summary, read_whole_rows};
use crate::experiment::{Row, Summary};
use crate::io::npy::Labels;

/// What a run directory holds, read once.
#[derive(Debug, Clone)]
pub struct RunFiles {
    pub root: PathBuf,
    pub config: Config,
    /// The whole rows of `timeseries.csv` (a run still going may have more to come).
    pub rows: Vec<Row>,
    /// `summary.json`, once the run has finished.
    pub summary: Option<Summary>,
    pub complete: bool,
    /// `msd.csv`'s points (none without it).
    pub msd: Vec<MsdPoint>,
    /// The MCS of each snapshot lattice, in order.
    pub snapshot_mcs: Vec<u64>,
    /// A typed run's types and the type of each cell (`cell_types.npy`); none for the study's
    /// bubbles and cavity, or before the file is written.
    pub types: Option<CellTypeKey>,
}

impl RunFiles {
    /// Reads the run in `root`: bad input when it is not one (no `config.toml`).
    pub fn read(root: &Path) -> Result<Self> {
        let config_path = root.join("config.toml");
        if !config_path.is_file() {
            return Err(FrothError::Input {
                path: root.to_path_buf(),
                message: "not a froth run directory (no config.toml)".into(),
            });
        }
        let config = Config::from_file(&config_path)?;
        let rows = if root.join(crate::experiment::output::TIMESERIES).is_file() {
            read_whole_rows(root)?
        } else {
            Vec::new()
        };
        let snapshot_mcs = if root.join("snapshots").is_dir() {
            crate::experiment::foam::snapshot_times(root)?
        } else {
            Vec::new()
        };
        let types = CellTypeKey::read(root, &config)?;
        Ok(Self {
            root: root.to_path_buf(),
            types,
            config,
            rows,
            summary: read_summary(root).ok(),
            complete: is_complete(root),
            msd: read_msd(root)?,
            snapshot_mcs,
        })
    }
}

/// The run's `msd.csv` (none without it).
fn read_msd(root: &Path) -> Result<Vec<MsdPoint>> {
    let path = root.join("msd.csv");
    if !path.is_file() {
        return Ok(Vec::new());
    }
    let bytes = std::fs::read(&path)
        .map_err(|e| FrothError::io(format!("cannot read {}", path.display()), e))?;
    csv::Reader::from_reader(bytes.as_slice())
        .deserialize()
        .collect::<std::result::Result<_, _>>()
        .map_err(|e| FrothError::Input {
            path,
            message: format!("unreadable row: {e}"),
        })
}

/// A way to colour the foam's snapshots.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Colouring {
    /// Each bubble its own colour.
    Bubble,
    /// Bulk bubbles by their number of sides.
    Sides,
    /// Each bubble by its area over its target (or the mean area).
    Area,
    /// Each cell by its type (a typed run): the medium blue, type k palette colour k.
    Type,
}

impl Colouring {
    pub fn key(self) -> &'static str {
        match self {
            Colouring::Bubble => "bubble",
            Colouring::Sides => "sides",
            Colouring::Area => "area",
            Colouring::Type => "type",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Colouring::Bubble => "by bubble",
            Colouring::Sides => "by number of sides",
            Colouring::Area => "by area / target",
            Colouring::Type => "by cell type",
        }
    }
}

/// The colourings of a foam's snapshots (or a live simulation's frames).
pub const FOAM_COLOURINGS: [Colouring; 3] = [Colouring::Bubble, Colouring::Sides, Colouring::Area];

/// The colourings of a typed run's snapshots (or frames): by type first, then the foam's.
pub const TYPED_COLOURINGS: [Colouring; 4] = [
    Colouring::Type,
    Colouring::Bubble,
    Colouring::Sides,
    Colouring::Area,
];

/// The colourings a run's pictures offer: [`TYPED_COLOURINGS`] with a type key, else
/// [`FOAM_COLOURINGS`].
pub fn colourings(types: Option<&CellTypeKey>) -> Vec<Colouring> {
    match types {
        Some(_) => TYPED_COLOURINGS.to_vec(),
        None => FOAM_COLOURINGS.to_vec(),
    }
}

/// What a figure is.
#[derive(Debug, Clone)]
pub enum Content {
    /// Panels of charts.
    Chart(Figure),
    /// Pictures of the snapshots in a colouring (the viewer's player shows them so).
    Pictures(Colouring),
}

/// One figure of the catalogue: `name` is the stem of the files `froth plot` writes.
#[derive(Debug, Clone)]
pub struct Entry {
    pub name: &'static str,
    pub title: String,
    pub content: Content,
}

/// Everything a run directory shows.
#[derive(Debug, Clone, Default)]
pub struct Catalogue {
    pub figures: Vec<Entry>,
    pub colourings: Vec<Colouring>,
    /// A typed run's types, for its `type` colouring and legend.
    pub types: Option<CellTypeKey>,
    /// Why figures a reader might look for are not there.
    pub notes: Vec<String>,
}

fn charts(name: &'static str, title: &str, figure: Figure) -> Entry {
    let panels = figure
        .panels
        .into_iter()
        .map(Chart::with_axes_from_data)
        .collect();
    Entry {
        name,
        title: title.into(),
        content: Content::Chart(Figure { panels, ..figure }),
    }
}

/// The figures of a run's rows alone (a live simulation's so far): its timeseries, its cell
/// types' measurements when it declares types, and, once it was sheared, its rheology.
pub fn of_rows(config: &Config, rows: &[Row], summary: Option<&Summary>) -> Catalogue {
    let mut c = Catalogue::default();
    if rows.is_empty() {
        c.notes
            .push("no timeseries rows yet: nothing to plot".into());
        return c;
    }
    c.figures.push(charts(
        "timeseries",
        "Timeseries",
        super::timeseries::timeseries_figure(config, rows, summary),
    ));
    if let Some(types) = crate::experiment::TypeColumns::of(config) {
        c.figures.push(charts(
            "types",
            "Cell types",
            super::type_figure::types_figure(&types, rows),
        ));
    }
    if config.aggregate.is_some() {
        c.notes.push(
            "the medium surrounds an [aggregate]: no cavity panels (the aggregate's shape is in the types figure)"
                .into(),
        );
    } else if super::timeseries::is_wet(rows) {
        c.notes.push(
            "the medium is a wet foam's liquid, in pieces: no cavity panels (its fraction, Plateau borders and Z instead)"
                .into(),
        );
    } else if !rows.iter().any(|r| r.eccentricity.is_finite()) {
        c.notes.push(if config.cavity.area_ratio == 0.0 {
            "this run has no cavity (cavity.area_ratio = 0): no eccentricity panels".into()
        } else {
            "the cavity has no site left: no eccentricity panels".into()
        });
    }
    if super::mechanics::sheared(rows) {
        c.figures.push(charts(
            "rheology",
            "Rheology",
            super::mechanics::rheology_figure(
                rows,
                summary,
                // A stage protocol's timeseries has the strain against MCS already.
                config.protocol.kind != crate::config::ProtocolKind::Stages,
            ),
        ));
    }
    c
}

/// The catalogue of the run in `files`. The foam's statistics are measured on its snapshot
/// lattices (read from disk here).
pub fn of_run(files: &RunFiles) -> Result<Catalogue> {
    let snapshots = if files.snapshot_mcs.len() >= 2 {
        snapshot_lattices(&files.root)?
    } else {
        Vec::new()
    };
    of_run_with(files, &snapshots)
}

/// [`of_run`] with the run's snapshot lattices already read (every one of them, in order), for
/// a caller that needs them too.
pub fn of_run_with(files: &RunFiles, snapshots: &[(u64, Labels)]) -> Result<Catalogue> {
    let mut c = of_rows(&files.config, &files.rows, files.summary.as_ref());
    if let Some(types) =
        crate::experiment::TypeColumns::of(&files.config).filter(|t| t.force_law().is_some())
    {
        let fields = crate::experiment::flow::read_flow(&files.root).ok();
        let y = files
            .config
            .obstacles
            .first()
            .and_then(|o| o.center.map(|c| c[1]))
            .unwrap_or(files.config.foam.lattice_size().1 as f64 / 2.0);
        c.figures.push(charts(
            "flow",
            "Flow round the obstacle",
            super::flow::flow_figure(&types, &files.rows, fields.as_deref(), y),
        ));
    }
    if files.msd.len() >= 2 {
        c.figures.push(charts(
            "diffusion",
            "Bubble diffusion",
            super::mechanics::diffusion_figure(&files.msd, files.summary.as_ref()),
        ));
    }
    match files.snapshot_mcs.len() {
        0 => c
            .notes
            .push("this run has no lattice snapshots: no foam statistics and no pictures".into()),
        1 => c
            .notes
            .push("this run has one snapshot: the foam's statistics over time need two".into()),
        _ => {
            let cell_types = files.types.as_ref().map(|t| t.cells.as_slice());
            let foam = foam_rows(&files.config, snapshots, cell_types)?;
            c.figures.push(charts(
                "foam",
                "Foam statistics",
                super::foam::foam_figure(&files.config, snapshots, &foam, cell_types)?,
            ));
        }
    }
    if !files.snapshot_mcs.is_empty() {
        if files.types.is_some() {
            c.figures.push(Entry {
                name: "cell_types",
                title: "Cells by type".into(),
                content: Content::Pictures(Colouring::Type),
            });
        } else if !files.config.types.cells.is_empty() {
            c.notes.push(format!(
                "this typed run has no {}: its pictures cannot be coloured by type",
                crate::io::cell_types::FILE_NAME
            ));
        }
        c.figures.push(Entry {
            name: "sides",
            title: "Bubbles by number of sides".into(),
            content: Content::Pictures(Colouring::Sides),
        });
        c.colourings = colourings(files.types.as_ref());
        c.types = files.types.clone();
    }
    Ok(c)
}

/// A number for JSON: NaN and infinities are `null`.
fn number(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

/// A chart as the viewer's page draws it.
pub fn chart_json(chart: &Chart) -> Value {
    let series: Vec<Value> = chart
        .series
        .iter()
        .map(|s| {
            let errors = s.points.iter().any(|p| p.2.is_finite() && p.2 > 0.0);
            json!({
                "label": s.label,
                "colour": hex(s.color),
                "style": s.style.name(),
                "filled": s.filled,
                "x": s.points.iter().map(|p| number(p.0)).collect::<Vec<_>>(),
                "y": s.points.iter().map(|p| number(p.1)).collect::<Vec<_>>(),
                "err": if errors {
                    Value::Array(s.points.iter().map(|p| number(p.2)).collect())
                } else {
                    Value::Null
                },
            })
        })
        .collect();
    let empty = match (&chart.empty, chart.has_data()) {
        (Some(why), false) => json!(why),
        _ => Value::Null,
    };
    json!({
        "title": chart.title,
        "x_label": chart.x_label,
        "y_label": chart.y_label,
        "log_x": chart.log_x,
        "log_y": chart.log_y,
        "x_is_mcs": chart.x_is_mcs,
        "empty": empty,
        "series": series,
    })
}

impl Catalogue {
    /// The names of its figures, in order (the stems of `froth plot`'s files).
    pub fn names(&self) -> Vec<&'static str> {
        self.figures.iter().map(|f| f.name).collect()
    }

    /// The catalogue as the viewer's page reads it (`docs/view.md`, "The catalogue").
    pub fn to_json(&self) -> Value {
        let figures: Vec<Value> = self
            .figures
            .iter()
            .map(|f| match &f.content {
                Content::Chart(fig) => json!({
                    "name": f.name,
                    "title": f.title,
                    "kind": "chart",
                    "panels": fig.panels.iter().map(chart_json).collect::<Vec<_>>(),
                }),
                Content::Pictures(colouring) => json!({
                    "name": f.name,
                    "title": f.title,
                    "kind": "pictures",
                    "colouring": colouring.key(),
                }),
            })
            .collect();
        json!({
            "figures": figures,
            "colourings": self.colourings.iter().map(|c| json!({ "key": c.key(), "label": c.label() })).collect::<Vec<_>>(),
            "types": self.types.as_ref().map_or(Value::Null, CellTypeKey::to_json),
            "notes": self.notes,
        })
    }
}
