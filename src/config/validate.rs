//! Range checks of every key, and readable messages for TOML syntax and type errors. The
//! bounds themselves live in [`crate::bounds`], shared with the Python API and live mode.

use super::Config;
use crate::bounds::{self, Int, Real};
use crate::error::{FrothError, Result};

fn check(ok: bool, file: &str, key: &str, message: impl FnOnce() -> String) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(FrothError::config(file, key, message()))
    }
}

pub(super) fn real_in(file: &str, key: &str, v: f64, bound: Real) -> Result<()> {
    bound.check(v).map(drop).map_err(|e| e.at_key(file, key))
}

pub(super) fn int_in(file: &str, key: &str, v: u64, bound: Int) -> Result<()> {
    bound.check(v).map(drop).map_err(|e| e.at_key(file, key))
}

pub(super) fn validate(c: &Config, file: &str) -> Result<()> {
    let m = &c.model;
    for (key, order) in [
        ("model.neighbor_order", m.neighbor_order),
        ("model.copy_order", m.copy_order),
    ] {
        int_in(file, key, order as u64, bounds::NEIGHBOR_ORDER)?;
    }
    for (key, v, bound) in [
        ("model.j_bubble_bubble", m.j_bubble_bubble, bounds::COUPLING),
        ("model.j_bubble_cavity", m.j_bubble_cavity, bounds::COUPLING),
        ("model.j_wall", m.j_wall, bounds::COUPLING),
        ("model.lambda_bubble", m.lambda_bubble, bounds::STIFFNESS),
        ("model.lambda_cavity", m.lambda_cavity, bounds::STIFFNESS),
    ] {
        real_in(file, key, v, bound)?;
    }

    if !c.is_3d() {
        validate_foam(c, file)?;
    }

    let p = &c.protocol;
    real_in(
        file,
        "protocol.temperature",
        p.temperature,
        bounds::TEMPERATURE,
    )?;
    match p.kind {
        super::ProtocolKind::Cycles => {
            real_in(
                file,
                "protocol.max_angle_deg",
                p.max_angle_deg,
                bounds::SHEAR_AMPLITUDE,
            )?;
            int_in(file, "protocol.cycles", p.cycles, bounds::CYCLES)?;
            int_in(file, "protocol.hot_mcs", p.hot_mcs, bounds::PHASE_MCS)?;
            int_in(file, "protocol.cold_mcs", p.cold_mcs, bounds::PHASE_MCS)?;
            check(p.hot_mcs + p.cold_mcs > 0, file, "protocol.hot_mcs", || {
                "hot_mcs + cold_mcs must be at least 1".into()
            })?;
            int_in(
                file,
                "protocol.incremental",
                p.incremental,
                bounds::INCREMENTS,
            )?;
        }
        super::ProtocolKind::Coarsening => {
            int_in(file, "protocol.mcs", p.mcs, bounds::RUN_MCS)?;
            int_in(
                file,
                "protocol.measurements",
                p.measurements,
                Int::new(1, p.mcs.min(100_000)),
            )?;
            if p.spacing == super::Spacing::Geometric {
                int_in(file, "protocol.first_mcs", p.first_mcs, Int::new(1, p.mcs))?;
            }
            check_stop_bubbles(c, file)?;
        }
        super::ProtocolKind::Stages => {
            check(!p.stages.is_empty(), file, "protocol.stages", || {
                "a kind = \"stages\" protocol needs its stages, e.g. stages = [ { do = \"hold\", mcs = 100 }, { do = \"measure\" } ] (see `froth config --kind stages`)".into()
            })?;
            check_stop_bubbles(c, file)?;
        }
    }

    if matches!(c.foam.init, super::InitSource::Generated(_)) && !c.is_3d() {
        check_fits(c, file)?;
    }

    int_in(
        file,
        "engine.threads",
        c.engine.threads as u64,
        bounds::THREADS,
    )?;
    check(
        !(c.model.connectivity && c.engine.sampler == crate::engine::Sampler::Stripes),
        file,
        "model.connectivity",
        || {
            "is honoured by the sequential samplers only; use engine.sampler = \"auto\", \"skip\" or \"naive\"".into()
        },
    )?;

    let o = &c.output;
    int_in(
        file,
        "output.png_scale",
        o.png_scale as u64,
        bounds::PNG_SCALE,
    )?;
    real_in(
        file,
        "output.checkpoint_seconds",
        o.checkpoint_seconds,
        bounds::SECONDS,
    )?;
    real_in(
        file,
        "output.checkpoint_inside_seconds",
        o.checkpoint_inside_seconds,
        bounds::SECONDS,
    )?;
    real_in(
        file,
        "output.checkpoint_budget",
        o.checkpoint_budget,
        bounds::CHECKPOINT_BUDGET,
    )?;

    let a = &c.analysis;
    for (key, v, bound) in [
        (
            "analysis.fit_skip_cycles",
            a.fit_skip_cycles,
            bounds::FIT_CYCLES,
        ),
        (
            "analysis.fit_noise_floor",
            a.fit_noise_floor,
            bounds::NOISE_FLOOR,
        ),
        (
            "analysis.fit_saturation_margin",
            a.fit_saturation_margin,
            bounds::LOG_MARGIN,
        ),
        (
            "analysis.fit_smooth_cycles",
            a.fit_smooth_cycles,
            bounds::FIT_CYCLES,
        ),
    ] {
        real_in(file, key, v, bound)?;
    }
    Ok(())
}

/// The 2D foam's and cavity's keys (a 3D run's are `config::solid`'s).
fn validate_foam(c: &Config, file: &str) -> Result<()> {
    let f = &c.foam;
    for (key, v, bound) in [
        (
            "foam.bubbles_x",
            f.bubbles_x as u64,
            bounds::BUBBLES_PER_SIDE,
        ),
        (
            "foam.bubbles_y",
            f.bubbles_y as u64,
            bounds::BUBBLES_PER_SIDE,
        ),
        (
            "foam.bubble_area",
            f.bubble_area as u64,
            bounds::BUBBLE_AREA,
        ),
    ] {
        int_in(file, key, v, bound)?;
    }
    check(
        (f.bubbles_x as u64) * (f.bubbles_y as u64) * (f.bubble_area as u64) <= 1 << 30,
        file,
        "foam.bubbles_x",
        || "bubbles_x × bubbles_y × bubble_area must be at most 2^30 lattice sites".into(),
    )?;
    let voronoi = c.foam.init == super::InitSource::Generated(super::Arrangement::Voronoi);
    for (key, set) in [
        ("foam.width", f.width > 0 || f.height > 0),
        ("foam.bubbles", f.bubbles > 0),
        ("foam.dispersity", f.dispersity != 0.0),
    ] {
        check(!set || voronoi, file, key, || {
            "applies to a Voronoi start only (init = \"voronoi\"); a hexagonal foam is bubbles_x × bubbles_y, a file's foam is the file's".into()
        })?;
    }
    if f.width > 0 || f.height > 0 {
        int_in(file, "foam.width", f.width as u64, bounds::LATTICE_SIDE)?;
        int_in(file, "foam.height", f.height as u64, bounds::LATTICE_SIDE)?;
        check(
            (f.width as u64) * (f.height as u64) <= 1 << 30,
            file,
            "foam.width",
            || "width × height must be at most 2^30 lattice sites".into(),
        )?;
    }
    let (w, h) = f.lattice_size();
    let most = w * h / 4;
    check(f.bubbles <= most, file, "foam.bubbles", || {
        format!(
            "{} bubbles cannot fit a {w}×{h} lattice: at most {most} (4 sites a bubble)",
            f.bubbles
        )
    })?;
    check_seeding_and_healing(file, f)?;

    let cav = &c.cavity;
    real_in(
        file,
        "cavity.area_ratio",
        cav.area_ratio,
        bounds::AREA_RATIO,
    )?;
    check(
        cav.area_ratio <= 0.5 * f.seed_count() as f64,
        file,
        "cavity.area_ratio",
        || {
            format!(
                "the cavity must leave at least half the foam to bubbles: at most {} for {} bubbles, got {}",
                0.5 * f.seed_count() as f64,
                f.seed_count(),
                cav.area_ratio
            )
        },
    )?;
    real_in(file, "cavity.aspect", cav.aspect, bounds::ASPECT)?;
    real_in(file, "cavity.angle_deg", cav.angle_deg, bounds::ORIENTATION)?;

    Ok(())
}

fn check_stop_bubbles(c: &Config, file: &str) -> Result<()> {
    let p = &c.protocol;
    check(
        p.stop_bubbles < c.foam.seed_count(),
        file,
        "protocol.stop_bubbles",
        || {
            format!(
                "must be below the {} bubbles the foam starts with (0 = never stop early), got {}",
                c.foam.seed_count(),
                p.stop_bubbles
            )
        },
    )
}

/// Refuses, in the `[protocol]` table as written, a key that belongs to the other protocol
/// kind: it would be ignored, and a run that silently ignores a setting is not the one asked for.
pub(super) fn check_protocol_keys(protocol: Option<&toml::Table>, file: &str) -> Result<()> {
    let Some(protocol) = protocol else {
        return Ok(());
    };
    let kind = super::ProtocolKind::written(protocol);
    match kind
        .foreign_keys()
        .into_iter()
        .find(|(k, _)| protocol.contains_key(*k))
    {
        Some((key, other)) => Err(FrothError::config(
            file,
            &format!("protocol.{key}"),
            format!(
                "belongs to kind = \"{}\", not to this kind = \"{}\" run; the keys of \"{}\" are temperature, {}",
                other.name(),
                kind.name(),
                kind.name(),
                kind.own_keys().join(", ")
            ),
        )),
        None => Ok(()),
    }
}

/// Turns a TOML deserialisation error into one line naming the file, the key and the problem.
pub(super) fn describe_toml_error(e: &toml::de::Error, text: &str, file: &str) -> FrothError {
    let mut key = String::from("(document)");
    let mut line_no = None;
    if let Some(span) = e.span() {
        let start = span.start.min(text.len());
        let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
        let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
        let line = &text[line_start..line_end];
        line_no = Some(text[..start].matches('\n').count() + 1);
        let section = text[..line_start]
            .lines()
            .rev()
            .map(str::trim)
            .find(|l| l.starts_with('[') && l.ends_with(']'))
            .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
        let trimmed = line.trim();
        let name = if trimmed.starts_with('[') {
            Some(
                trimmed
                    .trim_matches(|c| c == '[' || c == ']')
                    .trim()
                    .to_string(),
            )
        } else {
            trimmed
                .split_once('=')
                .map(|(k, _)| k.trim().trim_matches('"').to_string())
        };
        key = match (section, name) {
            (_, Some(n)) if trimmed.starts_with('[') => n,
            (Some(s), Some(n)) => format!("{s}.{n}"),
            (None, Some(n)) => n,
            (Some(s), None) => s,
            (None, None) => key,
        };
    }
    let mut message = e.message().trim().to_string();
    for rust_type in ["u64", "usize", "u32"] {
        message = message.replace(
            &format!("expected {rust_type}"),
            "expected a non-negative integer",
        );
    }
    let mut message = super::suggest::in_words(&message, &key);
    if let Some(n) = line_no {
        message = format!("{message} (line {n})");
    }
    FrothError::config(file, &key, message)
}

/// The generated lattice must exceed the stencil, and the cavity must fit inside it.
fn check_fits(c: &Config, file: &str) -> Result<()> {
    let f = &c.foam;
    let (w, h) = f.lattice_size();
    let pad = crate::geometry::stencil_pad(c.model.neighbor_order, c.model.copy_order);
    for (key, side, n) in [
        ("foam.bubbles_x", w, f.bubbles_x),
        ("foam.bubbles_y", h, f.bubbles_y),
    ] {
        check(side > 2 * pad + 1, file, key, || {
            format!(
                "{n} bubbles of {} sites make a lattice side of {side} sites; the stencil of neighbour order {} / copy order {} needs more than {}",
                f.bubble_area,
                c.model.neighbor_order,
                c.model.copy_order,
                2 * pad + 1
            )
        })?;
    }
    if let Some(m) = bounds::picture_too_large(w, h, c.output.png_scale as usize) {
        return Err(FrothError::config(file, "output.png_scale", m));
    }
    let cav = &c.cavity;
    if cav.area_ratio > 0.0 {
        let outline = crate::geometry::CavityOutline::new(
            cav.shape,
            cav.area_ratio * f.bubble_area as f64,
            cav.aspect,
            cav.angle_deg,
            w,
            h,
        );
        let (hx, hy) = outline.half_extents();
        check(
            2.0 * hx <= w as f64 - 4.0 && 2.0 * hy <= h as f64 - 4.0,
            file,
            "cavity.area_ratio",
            || {
                format!(
                    "a cavity of {} bubble areas with aspect {} spans {:.0}×{:.0} sites and does not fit the {w}×{h} lattice of {}×{} bubbles (2 sites of margin each side); lower area_ratio or aspect, or add bubbles",
                    cav.area_ratio, cav.aspect, 2.0 * hx, 2.0 * hy, f.bubbles_x, f.bubbles_y
                )
            },
        )?;
    }
    Ok(())
}

/// The keys of a seeded start's size spread and of its healing, in 2D and in 3D.
pub(super) fn check_seeding_and_healing(file: &str, f: &super::FoamConfig) -> Result<()> {
    real_in(file, "foam.dispersity", f.dispersity, bounds::DISPERSITY)?;
    int_in(file, "foam.relax_mcs", f.relax_mcs, bounds::RELAX_MCS)?;
    real_in(
        file,
        "foam.relax_temperature",
        f.relax_temperature,
        bounds::TEMPERATURE,
    )?;
    real_in(
        file,
        "foam.relax_area_tolerance",
        f.relax_area_tolerance,
        bounds::RELAX_AREA_TOLERANCE,
    )?;
    Ok(())
}
