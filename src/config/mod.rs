//! The run configuration: every physical and protocol constant, with defaults, parsing,
//! validation and a commented TOML rendering that parses back to the same values.

mod flow;
mod render;
mod solid;
mod starts;
pub mod suggest;
mod types;
mod validate;
mod wet;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

pub use crate::engine::Sampler;
use crate::error::{FrothError, Result};
pub use crate::geometry::CavityShape;
pub use crate::lattice::BoundaryY;
pub use crate::protocol::{ProtocolConfig, ProtocolKind, Spacing};

pub use flow::FlowConfig;
pub use render::{render_toml, types_reference};
pub use solid::spheroid_axes;
pub use starts::{obstacle_sites, AggregateConfig, ObstacleConfig, ObstacleShape};
pub use types::{CellType, CellTypes, MediumType, TypesConfig};

/// The study's default: 20×20 bubbles of 63 sites (a Voronoi foam), a 35-bubble elliptical
/// cavity, 9° shear, T = 0.5 and λ = 1 as the regime map's criterion chose them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    /// Base seed of the random stream; a run is a pure function of its config and seed.
    pub seed: u64,
    pub model: ModelConfig,
    pub foam: FoamConfig,
    pub cavity: CavityConfig,
    pub protocol: ProtocolConfig,
    pub output: OutputConfig,
    pub engine: EngineConfig,
    pub analysis: AnalysisConfig,
    /// Named cell types and their contact matrix; empty: the study's bubbles and cavity.
    pub types: TypesConfig,
    /// A start of cells in an ellipse, the medium around them (instead of a foam filling the
    /// lattice around a cavity).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub aggregate: Option<AggregateConfig>,
    /// Frozen cells placed in the lattice once the foam is made.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<ObstacleConfig>,
    /// Fields on a grid of boxes and the obstacles' drag, averaged over the steady state.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flow: Option<FlowConfig>,
}

/// How the dynamics is computed, never what it is: every sampler has the same equilibrium.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EngineConfig {
    pub sampler: Sampler,
    /// Threads of the stripe sampler (0 = every core).
    pub threads: usize,
}

impl Default for EngineConfig {
    fn default() -> Self {
        Self {
            sampler: Sampler::default(),
            threads: 1,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelConfig {
    pub boundary_y: BoundaryY,
    /// Neighbour shells of the boundary energy (5: dx²+dy² ≤ 8, 24 neighbours).
    pub neighbor_order: usize,
    /// Neighbour shells a copy source is drawn from (1: the 4 first neighbours).
    pub copy_order: usize,
    pub j_bubble_bubble: f64,
    pub j_bubble_cavity: f64,
    /// Cost of every site–wall neighbour pair.
    pub j_wall: f64,
    pub lambda_bubble: f64,
    /// 0 by default: the cavity area is fixed implicitly by the bubbles' constraints.
    pub lambda_cavity: f64,
    /// Refuse copies that would break a bubble in two (off: the plain Potts model).
    pub connectivity: bool,
    /// 3D only: what lies beyond the x faces (none: periodic, as in 2D).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub boundary_x: Option<BoundaryY>,
    /// 3D only: what lies beyond the z faces (none: periodic).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub boundary_z: Option<BoundaryY>,
}

/// Where the initial foam comes from.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum InitSource {
    Generated(Arrangement),
    FromNpy {
        from_npy: PathBuf,
    },
    /// One flat colour per bubble; pixels of `cavity_rgb` are the cavity/medium.
    FromPng {
        from_png: PathBuf,
        cavity_rgb: [u8; 3],
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Arrangement {
    /// Bubble seeds on a triangular lattice: hexagonal bubbles.
    Hexagonal,
    /// Random seeds with a minimum distance: a disordered Voronoi foam.
    Voronoi,
    /// 3D only: a body-centred cubic packing (Kelvin-like truncated octahedra).
    Bcc,
    /// 3D only: a simple cubic packing.
    Cubic,
}

impl FoamConfig {
    /// The generated lattice's width and height: as given, or sized for bubbles_x × bubbles_y
    /// hexagons of bubble_area sites.
    pub fn lattice_size(&self) -> (usize, usize) {
        if self.width > 0 {
            (self.width, self.height)
        } else {
            crate::geometry::hexagonal_dimensions(
                self.bubbles_x,
                self.bubbles_y,
                f64::from(self.bubble_area),
            )
        }
    }

    /// Bubbles seeded before the cavity takes its place.
    pub fn seed_count(&self) -> usize {
        if self.depth > 0 {
            return self.cells_3d();
        }
        if self.bubbles > 0 {
            self.bubbles
        } else {
            self.bubbles_x * self.bubbles_y
        }
    }
}

/// Where each bubble's target area comes from.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Targets {
    Rule(TargetRule),
    /// A 1-D array, entry `id` the target of bubble `id` (entry 0, the cavity/medium, unused).
    FromNpy {
        from_npy: PathBuf,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TargetRule {
    /// Every bubble `bubble_area`.
    Uniform,
    /// Each bubble the area it starts with (a polydisperse foam keeps its sizes).
    AsSeeded,
}

impl Default for Targets {
    fn default() -> Self {
        Targets::Rule(TargetRule::Uniform)
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FoamConfig {
    pub init: InitSource,
    /// Target areas: "uniform" (`bubble_area`), "as_seeded", or { from_npy = "targets.npy" }.
    pub targets: Targets,
    pub bubbles_x: usize,
    pub bubbles_y: usize,
    pub bubble_area: u32,
    /// Lattice width and height of a Voronoi start (0, 0: sized for bubbles_x × bubbles_y).
    pub width: usize,
    pub height: usize,
    /// Seeds of a Voronoi start (0: bubbles_x × bubbles_y).
    pub bubbles: usize,
    /// Relative spread (log-normal SD) of a Voronoi start's seeded sizes; 0 = monodisperse.
    pub dispersity: f64,
    /// MCS at `relax_temperature` (cavity frozen) to heal the seeded foam, then as many at T = 0.
    pub relax_mcs: u64,
    pub relax_temperature: f64,
    /// Largest relative deviation of a healed cell's area from its target accepted at MCS 0.
    /// Strong contact energies compress cells below their targets at equilibrium (cell
    /// sorting's J = 16 with the medium): such a start raises it. Written only when changed, so
    /// the study's config.toml stays as it was.
    #[serde(skip_serializing_if = "is_default_area_tolerance")]
    pub relax_area_tolerance: f64,
    /// The share of the free sites that is liquid (the medium, id 0) at the start: a wet foam
    /// (docs/wet_foams.md). 0, the default, is the dry foam; written only when set, so every
    /// dry run's config.toml stays as it was.
    #[serde(skip_serializing_if = "is_zero")]
    pub liquid_fraction: f64,
    /// Sites along z: 0 (the default) is a 2D run; at least 2 is a 3D run of width × height
    /// × depth sites (docs/3d.md).
    #[serde(skip_serializing_if = "is_zero_usize")]
    pub depth: usize,
}

fn is_zero_usize(v: &usize) -> bool {
    *v == 0
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

fn is_default_area_tolerance(t: &f64) -> bool {
    *t == crate::bounds::DEFAULT_RELAX_AREA_TOLERANCE
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CavityConfig {
    pub shape: CavityShape,
    /// Cavity area / bubble area; 0 = no cavity.
    pub area_ratio: f64,
    /// Major / minor axis.
    pub aspect: f64,
    /// Angle of the major axis from +x, degrees.
    pub angle_deg: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputConfig {
    /// Extra timeseries rows every this many MCS inside sub-steps (0 = one row per sub-step).
    pub measure_every: u64,
    /// Snapshots every this many cycles (0 = only at start and end).
    pub snapshot_every: u64,
    /// Pixels per lattice site in foam PNGs.
    pub png_scale: u32,
    /// A checkpoint every this many sub-steps (0 = only at the start), for `--resume`.
    pub checkpoint_every: u64,
    /// Wall-clock seconds a due checkpoint waits after the previous one (0 = none).
    pub checkpoint_seconds: f64,
    /// Largest fraction of the run's wall time spent writing checkpoints: a due checkpoint
    /// is put off while more has been spent (1 = never put off).
    pub checkpoint_budget: f64,
    /// A sub-step still going this many wall-clock seconds after the last checkpoint is
    /// checkpointed where it stands (0 = only between sub-steps).
    pub checkpoint_inside_seconds: f64,
    /// Write every bubble's unwrapped centre at every measurement (`tracks.csv`).
    pub tracks: bool,
}

/// Which lattice positions the default relaxation fit uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FitPoints {
    /// Every half cycle: the lattice back at zero shear.
    HalfCycle,
    /// Whole cycles only.
    IntegerCycle,
}

/// Which measurements the bubbles' mean squared displacement uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MsdPoints {
    /// Shear cycles: zero strain; every other protocol: all.
    Auto,
    All,
    /// Only those at zero shear strain (the lattice back where it started).
    ZeroStrain,
}

/// How `summary.json`'s relaxation time and diffusion slope are fitted (see `fit::window`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AnalysisConfig {
    /// Cycles left out at the start: the transient while the rasterised cavity and the bubble
    /// areas settle.
    pub fit_skip_cycles: f64,
    /// The fit window ends before the smoothed e first falls below this.
    pub fit_noise_floor: f64,
    /// The window ends where the smoothed log(e) comes within this of its minimum (saturation).
    pub fit_saturation_margin: f64,
    /// Width of the running median that smooths e for the two rules above, in cycles.
    pub fit_smooth_cycles: f64,
    /// The points of the default fit (`tau_mcs`, `tau_cycles`, `tau_stderr_mcs`, `r2`).
    pub fit_points: FitPoints,
    /// Bubble diffusion (from `tracks.csv`): the measurements it uses, the first MCS, and
    /// whether bubbles touching a wall or the cavity are left out.
    pub msd_points: MsdPoints,
    pub msd_from_mcs: u64,
    pub msd_exclude_boundary: bool,
}

impl Default for AnalysisConfig {
    fn default() -> Self {
        Self {
            fit_skip_cycles: 1.0,
            fit_noise_floor: 0.03,
            fit_saturation_margin: 0.1,
            fit_smooth_cycles: 2.0,
            fit_points: FitPoints::HalfCycle,
            msd_points: MsdPoints::Auto,
            msd_from_mcs: 0,
            msd_exclude_boundary: true,
        }
    }
}

impl Default for Config {
    fn default() -> Self {
        Self {
            seed: 1,
            model: ModelConfig::default(),
            foam: FoamConfig::default(),
            cavity: CavityConfig::default(),
            protocol: ProtocolConfig::default(),
            output: OutputConfig::default(),
            engine: EngineConfig::default(),
            analysis: AnalysisConfig::default(),
            types: TypesConfig::default(),
            aggregate: None,
            obstacles: Vec::new(),
            flow: None,
        }
    }
}

impl Default for ModelConfig {
    fn default() -> Self {
        Self {
            boundary_y: BoundaryY::Walls,
            neighbor_order: 5,
            copy_order: 1,
            j_bubble_bubble: 1.0,
            j_bubble_cavity: 1.0,
            j_wall: 1.0,
            // Chosen with T by `froth calibrate` (docs/regime.md).
            lambda_bubble: 1.0,
            lambda_cavity: 0.0,
            connectivity: false,
            boundary_x: None,
            boundary_z: None,
        }
    }
}

impl Default for FoamConfig {
    fn default() -> Self {
        Self {
            // The disordered start: the regime map finds the study's 9° window only there.
            init: InitSource::Generated(Arrangement::Voronoi),
            targets: Targets::default(),
            bubbles_x: 20,
            bubbles_y: 20,
            bubble_area: 63,
            width: 0,
            height: 0,
            bubbles: 0,
            dispersity: 0.0,
            relax_mcs: 20,
            relax_temperature: 2.0,
            relax_area_tolerance: crate::bounds::DEFAULT_RELAX_AREA_TOLERANCE,
            liquid_fraction: 0.0,
            depth: 0,
        }
    }
}

impl Default for CavityConfig {
    fn default() -> Self {
        Self {
            shape: CavityShape::Ellipse,
            area_ratio: 35.0,
            aspect: 2.0,
            angle_deg: 0.0,
        }
    }
}

impl Default for OutputConfig {
    fn default() -> Self {
        Self {
            measure_every: 0,
            snapshot_every: 1,
            png_scale: 4,
            checkpoint_every: 4,
            checkpoint_seconds: 2.0,
            checkpoint_budget: 0.05,
            checkpoint_inside_seconds: 60.0,
            tracks: true,
        }
    }
}

impl<'de> Deserialize<'de> for InitSource {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = InitSource;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(
                    r#""hexagonal", "voronoi", { from_npy = "labels.npy" } or { from_png = "foam.png", cavity_rgb = [255, 255, 255] }"#,
                )
            }
            fn visit_str<E: serde::de::Error>(
                self,
                s: &str,
            ) -> std::result::Result<Self::Value, E> {
                crate::io::names::from_variant_name(s)
                    .map(InitSource::Generated)
                    .ok_or_else(|| E::custom(format!(
                        "unknown arrangement `{s}`; allowed: \"hexagonal\", \"voronoi\", \"bcc\" or \"cubic\" (3D) or {{ from_npy = \"labels.npy\" }}"
                    )))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> std::result::Result<Self::Value, A::Error> {
                let mut npy: Option<PathBuf> = None;
                let mut png: Option<PathBuf> = None;
                let mut cavity_rgb: Option<[u8; 3]> = None;
                while let Some(key) = map.next_key::<String>()? {
                    match key.as_str() {
                        "from_npy" => npy = Some(map.next_value()?),
                        "from_png" => png = Some(map.next_value()?),
                        "cavity_rgb" => cavity_rgb = Some(map.next_value()?),
                        _ => {
                            return Err(serde::de::Error::custom(format!(
                                "unknown field `{key}`, expected `from_npy`, or `from_png` with `cavity_rgb`"
                            )))
                        }
                    }
                }
                match (npy, png) {
                    (Some(from_npy), None) if cavity_rgb.is_none() => {
                        Ok(InitSource::FromNpy { from_npy })
                    }
                    (None, Some(from_png)) => Ok(InitSource::FromPng {
                        from_png,
                        cavity_rgb: cavity_rgb.unwrap_or([255, 255, 255]),
                    }),
                    (Some(_), None) => Err(serde::de::Error::custom(
                        "`cavity_rgb` goes with `from_png`, not `from_npy` (in a .npy, label 0 is the cavity)",
                    )),
                    (Some(_), Some(_)) => Err(serde::de::Error::custom(
                        "give either `from_npy` or `from_png`, not both",
                    )),
                    (None, None) => Err(serde::de::Error::custom(
                        "missing field `from_npy` or `from_png`",
                    )),
                }
            }
        }
        d.deserialize_any(V)
    }
}

impl<'de> Deserialize<'de> for Targets {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Targets;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(r#""uniform", "as_seeded" or { from_npy = "targets.npy" }"#)
            }
            fn visit_str<E: serde::de::Error>(
                self,
                s: &str,
            ) -> std::result::Result<Self::Value, E> {
                crate::io::names::from_variant_name(s)
                    .map(Targets::Rule)
                    .ok_or_else(|| E::custom(format!(
                        "unknown target rule `{s}`; allowed: \"uniform\", \"as_seeded\" or {{ from_npy = \"targets.npy\" }}"
                    )))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> std::result::Result<Self::Value, A::Error> {
                let mut npy: Option<PathBuf> = None;
                while let Some(key) = map.next_key::<String>()? {
                    match key.as_str() {
                        "from_npy" => npy = Some(map.next_value()?),
                        _ => {
                            return Err(serde::de::Error::custom(format!(
                                "unknown field `{key}`, expected `from_npy`"
                            )))
                        }
                    }
                }
                npy.map(|from_npy| Targets::FromNpy { from_npy })
                    .ok_or_else(|| serde::de::Error::custom("missing field `from_npy`"))
            }
        }
        d.deserialize_any(V)
    }
}

/// The top-level `seed` of a config's text, and the text without it: a seed above i64::MAX
/// is a valid u64 (sweeps derive such seeds) but no TOML integer, so the rest is parsed apart.
pub fn split_seed(text: &str) -> (Option<u64>, String) {
    let mut seed = None;
    let mut rest = String::with_capacity(text.len());
    let mut top = true;
    for line in text.lines() {
        let t = line.trim_start();
        top &= !t.starts_with('[');
        let value = t
            .strip_prefix("seed")
            .map(str::trim_start)
            .and_then(|v| v.strip_prefix('='));
        match value {
            Some(v) if top && seed.is_none() => seed = v.trim().parse::<u64>().ok(),
            _ => {
                rest.push_str(line);
                rest.push('\n');
            }
        }
    }
    (seed, rest)
}

/// The absolute folder holding `path`, against which relative paths inside it are resolved.
pub fn containing_dir(path: &Path) -> Option<PathBuf> {
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty());
    std::fs::canonicalize(parent.unwrap_or(Path::new("."))).ok()
}

impl Config {
    /// Whether `text` (a rendered config, `file` naming it in errors) holds this config's
    /// values, however its comments read (they change with froth's version).
    pub fn same_values_as(&self, text: &str, file: &str) -> bool {
        text == render_toml(self) || Self::from_toml_str(text, file, None).is_ok_and(|c| &c == self)
    }

    /// Parses TOML text; `file` names the source in error messages. Relative `from_npy`
    /// paths are resolved against `base_dir`.
    pub fn from_toml_str(text: &str, file: &str, base_dir: Option<&Path>) -> Result<Self> {
        // Only the [protocol] table as written (not the whole document: a seed above i64::MAX
        // is a valid u64 but no TOML value).
        #[derive(Deserialize)]
        struct Written {
            protocol: Option<toml::Table>,
        }
        let written: Written =
            toml::from_str(text).map_err(|e| validate::describe_toml_error(&e, text, file))?;
        // Stages first: their errors name the stage, which serde's cannot.
        if let Some(stages) = written.protocol.as_ref().and_then(|p| p.get("stages")) {
            crate::protocol::parse_stages(stages, file)?;
        }
        let mut config: Config =
            toml::from_str(text).map_err(|e| validate::describe_toml_error(&e, text, file))?;
        validate::check_protocol_keys(written.protocol.as_ref(), file)?;
        let path = match &mut config.foam.init {
            InitSource::FromNpy { from_npy } => Some(from_npy),
            InitSource::FromPng { from_png, .. } => Some(from_png),
            InitSource::Generated(_) => None,
        };
        if let (Some(path), Some(base)) = (path, base_dir) {
            if path.is_relative() {
                *path = base.join(&*path);
            }
        }
        if let (Targets::FromNpy { from_npy }, Some(base)) = (&mut config.foam.targets, base_dir) {
            if from_npy.is_relative() {
                *from_npy = base.join(&*from_npy);
            }
        }
        if let Some(base) = base_dir {
            let obstacles = config.obstacles.iter_mut().map(|o| &mut o.from_npy);
            for path in std::iter::once(&mut config.types.from_npy)
                .chain(obstacles)
                .flatten()
            {
                if path.is_relative() {
                    *path = base.join(&*path);
                }
            }
        }
        config.validate(file)?;
        Ok(config)
    }

    pub fn from_file(path: &Path) -> Result<Self> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| FrothError::Input {
            path: path.to_path_buf(),
            message: format!("cannot read config: {e}"),
        })?;
        Self::from_toml_str(&text, &file, containing_dir(path).as_deref())
    }

    /// The defaults with `protocol.kind = kind`; a stage protocol gets an example
    /// ([`crate::protocol::presets::example_stages`]).
    pub fn for_kind(kind: ProtocolKind) -> Self {
        let mut c = Self::default();
        c.protocol.kind = kind;
        if kind == ProtocolKind::Stages {
            c.protocol.stages = crate::protocol::presets::example_stages();
        }
        c
    }

    /// Checks every value against its allowed range.
    pub fn validate(&self, file: &str) -> Result<()> {
        if !self.is_3d() {
            solid::refuse_3d_keys(self, file)?;
        }
        validate::validate(self, file)?;
        types::validate(self, file)?;
        if self.is_3d() {
            return solid::validate(self, file);
        }
        starts::validate(self, file)?;
        wet::validate(self, file)?;
        flow::validate(self, file)
    }

    /// MCS in one shear cycle.
    pub fn mcs_per_cycle(&self) -> u64 {
        4 * (self.protocol.hot_mcs + self.protocol.cold_mcs)
    }
}
