//! The `[protocol]` table of a run config: which kind of protocol a run is and the values
//! each kind reads (`presets` turns it into a program).

use serde::{Deserialize, Serialize};

use super::stage::Stage;

/// Which experiment a run is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ProtocolKind {
    /// The study's shear cycles: slide, hot MCS, cold MCS, four times a cycle.
    #[default]
    Cycles,
    /// A foam left alone at one temperature, measured at `measurements` times up to `mcs`.
    Coarsening,
    /// The stages of `stages`, as written (see `protocol::stage`).
    Stages,
}

/// How a coarsening run's measurement times are spread over its MCS.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Spacing {
    /// Equal intervals of MCS.
    Even,
    /// Equal ratios from `first_mcs` to `mcs`: coarsening spans decades.
    #[default]
    Geometric,
}

/// The keys that belong to one protocol kind only (a config giving one for the other kind is
/// refused rather than silently ignored).
const CYCLES_ONLY_KEYS: &[&str] = &[
    "max_angle_deg",
    "cycles",
    "hot_mcs",
    "cold_mcs",
    "incremental",
];
const COARSENING_ONLY_KEYS: &[&str] = &[
    "mcs",
    "measurements",
    "spacing",
    "first_mcs",
    "stop_bubbles",
];
const STAGES_ONLY_KEYS: &[&str] = &["stages", "stop_bubbles"];

impl ProtocolKind {
    /// The kind a written `[protocol]` table asks for (its `kind`, "cycles" when absent or not
    /// a kind; serde reports the latter).
    pub fn written(protocol: &toml::Table) -> Self {
        protocol
            .get("kind")
            .and_then(|v| v.as_str())
            .and_then(crate::io::names::from_variant_name)
            .unwrap_or(Self::Cycles)
    }

    pub const ALL: [Self; 3] = [Self::Cycles, Self::Coarsening, Self::Stages];

    /// The kind's name in a config (`kind = "cycles"`), as serde spells it.
    pub fn name(self) -> &'static str {
        crate::io::names::variant_name(&self)
    }

    /// The `[protocol]` keys of this kind (besides `kind` and `temperature`, which all have).
    pub fn own_keys(self) -> &'static [&'static str] {
        match self {
            Self::Cycles => CYCLES_ONLY_KEYS,
            Self::Coarsening => COARSENING_ONLY_KEYS,
            Self::Stages => STAGES_ONLY_KEYS,
        }
    }

    /// The keys other kinds have and this one does not, each with a kind it belongs to.
    pub fn foreign_keys(self) -> Vec<(&'static str, Self)> {
        let mut keys = Vec::new();
        for other in Self::ALL.into_iter().filter(|&k| k != self) {
            for &key in other.own_keys() {
                if !self.own_keys().contains(&key) && !keys.iter().any(|(k, _)| *k == key) {
                    keys.push((key, other));
                }
            }
        }
        keys
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ProtocolConfig {
    /// "cycles" (the study) or "coarsening".
    pub kind: ProtocolKind,
    /// Maximal shear angle θ (0 = thermal control, no shear).
    pub max_angle_deg: f64,
    pub cycles: u64,
    /// MCS at `temperature` after each slide.
    pub hot_mcs: u64,
    /// MCS at T = 0 after the hot ones.
    pub cold_mcs: u64,
    /// Fluctuation temperature of the hot phase (0 = shear-only control).
    pub temperature: f64,
    /// Each slide is applied in this many equal steps, the MCS split between them.
    pub incremental: u64,
    /// Coarsening: the run's length in MCS.
    pub mcs: u64,
    /// Coarsening: measurements after MCS 0, the last at `mcs`.
    pub measurements: u64,
    pub spacing: Spacing,
    /// Coarsening, geometric spacing: the first measurement's MCS.
    pub first_mcs: u64,
    /// Coarsening and stages: stop at the first measurement with at most this many bubbles
    /// (0 = never).
    pub stop_bubbles: usize,
    /// Stages: the protocol as written (`protocol::stage`).
    #[serde(
        serialize_with = "serialize_stages",
        deserialize_with = "deserialize_stages"
    )]
    pub stages: Vec<Stage>,
}

fn serialize_stages<S: serde::Serializer>(
    stages: &[Stage],
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    // As the TOML array `render_stages` writes, parsed back to a value.
    let text = crate::protocol::render_stages(stages);
    let table: toml::Table = toml::from_str(&text).map_err(serde::ser::Error::custom)?;
    table["stages"].serialize(s)
}

fn deserialize_stages<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<Vec<Stage>, D::Error> {
    let value = toml::Value::deserialize(d)?;
    // `from_toml_str` checks the stages first with errors naming the file; this is the rest.
    crate::protocol::parse_stages(&value, "config").map_err(serde::de::Error::custom)
}

impl Default for ProtocolConfig {
    fn default() -> Self {
        Self {
            kind: ProtocolKind::Cycles,
            max_angle_deg: 9.0,
            cycles: 20,
            hot_mcs: 100,
            cold_mcs: 100,
            // Chosen with λ by `froth calibrate` (docs/regime.md).
            temperature: 0.5,
            incremental: 1,
            mcs: 10_000,
            measurements: 30,
            spacing: Spacing::Geometric,
            first_mcs: 10,
            stop_bubbles: 0,
            stages: Vec::new(),
        }
    }
}
