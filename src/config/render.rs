//! The configuration as commented TOML: `froth config` prints the defaults this way and every
//! run directory keeps its resolved config this way, re-runnable as is.

use std::fmt::Write;

use super::{Config, InitSource, ProtocolConfig, ProtocolKind, Targets};
use crate::io::names::variant_name;
use crate::io::toml_float as float;

fn string(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

pub fn render_toml(c: &Config) -> String {
    let mut s = String::new();
    let init = match &c.foam.init {
        InitSource::Generated(a) => string(variant_name(a)),
        InitSource::FromNpy { from_npy } => {
            format!(
                "{{ from_npy = {} }}",
                string(&from_npy.display().to_string())
            )
        }
        InitSource::FromPng {
            from_png,
            cavity_rgb: [r, g, b],
        } => format!(
            "{{ from_png = {}, cavity_rgb = [{r}, {g}, {b}] }}",
            string(&from_png.display().to_string())
        ),
    };
    let targets = match &c.foam.targets {
        Targets::Rule(rule) => string(variant_name(rule)),
        Targets::FromNpy { from_npy } => format!(
            "{{ from_npy = {} }}",
            string(&from_npy.display().to_string())
        ),
    };
    let m = &c.model;
    let f = &c.foam;
    let cav = &c.cavity;
    let p = &c.protocol;
    let o = &c.output;
    let a = &c.analysis;
    // `write!` into a String cannot fail.
    let _ = write!(
        s,
        r#"# froth run configuration. Every value is explicit; `froth run THIS_FILE` repeats the run.

# Base seed of the random stream (Xoshiro256++). Same config + seed = same run, bit for bit.
seed = {seed}

[model]
# Beyond the bottom and top rows: "walls" (frozen sites, never copied) or "periodic".
# x is always periodic (rows slide under shear).
boundary_y = {boundary}
{boundary3}# Neighbour shells of the boundary energy: 1 = 4 sites, 2 = 8, 3 = 12, 4 = 20, 5 = 24 (dx²+dy² ≤ 8).
neighbor_order = {neighbor_order}
# Neighbour shells a copy source is drawn from (1 = the 4 first neighbours).
copy_order = {copy_order}
# Boundary energy per unlike neighbour pair, by cell types.
j_bubble_bubble = {jbb}
j_bubble_cavity = {jbc}
# Every site–wall neighbour pair costs this.
j_wall = {jw}
# Area stiffness λ in λ·(A − A_target)². The cavity's is 0: its area is fixed implicitly.
# The default λ, temperature and start were chosen by `froth calibrate` (docs/regime.md).
lambda_bubble = {lb}
lambda_cavity = {lc}
# Refuse any copy that would break a bubble in two (judged on the 8 sites around the copy, as
# CPM codes do) or add a site touching its bubble only at a corner; the cavity may still split.
# Off, the plain Potts model: at T = 0 a bubble can pinch off a piece now and then.
connectivity = {conn}

[foam]
# "hexagonal", "voronoi" (disordered), {{ from_npy = "labels.npy" }}: an integer [y, x] array,
# 0 = cavity/medium, 1.. = bubbles, or {{ from_png = "foam.png", cavity_rgb = [255, 255, 255] }}:
# one flat colour per bubble, cavity_rgb the cavity's (relative paths: from this file's folder).
init = {init}
bubbles_x = {bx}
bubbles_y = {by}
# Target area of every bubble, in lattice sites (the study: 63 or 99).
bubble_area = {ba}
# A Voronoi start of `bubbles` seeds on a width × height lattice (0: bubbles_x × bubbles_y
# seeds on a lattice sized for them), sizes spread log-normally by `dispersity` (SD of log
# size; 0 = monodisperse; pair it with targets = "as_seeded" to keep the sizes).
width = {fw}
height = {fh}
bubbles = {fb}
dispersity = {fd}
# Target areas: "uniform" (every bubble bubble_area), "as_seeded" (each bubble the area it
# starts with), or {{ from_npy = "targets.npy" }}: a 1-D array, entry id the target of bubble id.
targets = {targets}
# The seeded foam is healed by relax_mcs MCS at relax_temperature then relax_mcs MCS at T = 0,
# the cavity held fixed, before MCS 0.
relax_mcs = {rm}
relax_temperature = {rt}
{rtol}
[cavity]
# "ellipse" or "rectangle", centred in the lattice.
shape = {shape}
# Cavity area / bubble area (the study: 1, 6, 24, 35); 0 = no cavity.
area_ratio = {ar}
# Major / minor axis, ≥ 1.
aspect = {aspect}
# Angle of the major axis from +x, degrees.
angle_deg = {angle}

{protocol}
[output]
# Extra timeseries rows every this many MCS inside a sub-step (0 = one row per sub-step).
measure_every = {me}
# Snapshots (lattice .npy, cells .csv, foam .png) every this many cycles; 0 = start and end only.
snapshot_every = {se}
# Pixels per lattice site in foam PNGs.
png_scale = {ps}
# Write a checkpoint every this many sub-steps (0 = only at the start); `froth run --resume DIR`
# continues a killed run from it, bit for bit.
checkpoint_every = {ce}
# A due checkpoint waits until this many wall-clock seconds have passed since the previous one
# (0 = never waits), and while more than `checkpoint_budget` (0 < f ≤ 1) of the run's wall
# time has gone into checkpoints, so that sub-steps of milliseconds are not slowed by them.
# Where checkpoints fall plays no part in the trajectory; a signal always writes one.
checkpoint_seconds = {cs}
checkpoint_budget = {cb}
# A sub-step still going this many seconds after the last checkpoint (a long coarsening
# interval, a long hold) is checkpointed where it stands; 0 = only between sub-steps.
checkpoint_inside_seconds = {cis}
# Write every bubble's centre — unwrapped across the periodic edges and through the slides —
# with its affine displacement, area, sides and whether it touches a wall or the cavity, at
# every measurement: tracks.csv (mcs, id, x, y, affine_x, area, sides, boundary).
tracks = {tracks}

[engine]
# How copy attempts are drawn: "naive" (every attempt draws a site and a copy neighbour; the
# reference), "skip" (draws only unlike pairs and skips the no-op attempts in between: the same
# Markov chain, faster where few pairs are unlike), "auto" (skip at T = 0 and while at most
# 19 % of the copy pairs are unlike, naive otherwise: the faster of the two) or "stripes"
# (alternate horizontal stripes of ≥ 32 rows updated in parallel: the same equilibrium, a
# different update order, identical results for any thread count; for large lattices).
sampler = {sampler}
# Threads of the "stripes" sampler (0 = every core); the other samplers use one.
threads = {threads}

[analysis]
# The relaxation fit of summary.json: least squares of ln(e) against MCS over a window that
# opens after fit_skip_cycles (the transient of the rasterised cavity and bubble areas) and
# closes before the smoothed e falls below fit_noise_floor, or where the smoothed ln(e) comes
# within fit_saturation_margin of its minimum (saturation), whichever is first. e is smoothed
# by a running median over fit_smooth_cycles cycles. Refit an old run with `froth fit DIR`.
fit_skip_cycles = {fsk}
fit_noise_floor = {fnf}
fit_saturation_margin = {fsm}
fit_smooth_cycles = {fsc}
# "half_cycle" (every half cycle, the lattice back at zero shear) or "integer_cycle".
fit_points = {fp}
# Bubble diffusion (summary.json's bubble_diffusion, msd.csv), from tracks.csv: the mean
# squared non-affine displacement of the bubbles present at every measurement used, less the
# foam's mean drift; D = slope / 4 with its standard error over bubbles. msd_points: "auto"
# (shear cycles: the measurements at zero strain; otherwise all), "all" or "zero_strain";
# from msd_from_mcs on; msd_exclude_boundary leaves out bubbles that ever touch a wall or the
# cavity.
msd_points = {mp}
msd_from_mcs = {mf}
msd_exclude_boundary = {mx}
"#,
        seed = c.seed,
        boundary = string(variant_name(&m.boundary_y)),
        boundary3 = boundaries_3d(c),
        neighbor_order = m.neighbor_order,
        copy_order = m.copy_order,
        jbb = float(m.j_bubble_bubble),
        jbc = float(m.j_bubble_cavity),
        jw = float(m.j_wall),
        lb = float(m.lambda_bubble),
        lc = float(m.lambda_cavity),
        conn = m.connectivity,
        init = init,
        bx = f.bubbles_x,
        by = f.bubbles_y,
        ba = f.bubble_area,
        fw = f.width,
        fh = f.height,
        fb = f.bubbles,
        fd = float(f.dispersity),
        rm = f.relax_mcs,
        rt = float(f.relax_temperature),
        rtol = if f.relax_area_tolerance == crate::bounds::DEFAULT_RELAX_AREA_TOLERANCE {
            String::new()
        } else {
            format!(
                "# A healed cell's area may sit this far from its target at MCS 0 (a fraction).\nrelax_area_tolerance = {}\n",
                float(f.relax_area_tolerance)
            )
        } + &depth_3d(c)
            + &if f.liquid_fraction == 0.0 {
                // Written only when set, so a dry run's config.toml is what it was before the key.
                String::new()
            } else {
                format!(
                "# A wet foam: this share of the free sites is liquid (the medium) at the start, in the\n# Plateau borders first, then along the films (docs/wet_foams.md).\nliquid_fraction = {}\n",
                float(f.liquid_fraction)
            )
            },
        shape = string(variant_name(&cav.shape)),
        ar = float(cav.area_ratio),
        aspect = float(cav.aspect),
        angle = float(cav.angle_deg),
        protocol = protocol_section(p),
        me = o.measure_every,
        se = o.snapshot_every,
        ps = o.png_scale,
        ce = o.checkpoint_every,
        cs = float(o.checkpoint_seconds),
        cb = float(o.checkpoint_budget),
        cis = float(o.checkpoint_inside_seconds),
        tracks = o.tracks,
        sampler = string(variant_name(&c.engine.sampler)),
        threads = c.engine.threads,
        fsk = float(a.fit_skip_cycles),
        fnf = float(a.fit_noise_floor),
        fsm = float(a.fit_saturation_margin),
        fsc = float(a.fit_smooth_cycles),
        fp = string(variant_name(&a.fit_points)),
        mp = string(variant_name(&a.msd_points)),
        mf = a.msd_from_mcs,
        mx = a.msd_exclude_boundary,
    );
    if !c.types.cells.is_empty() {
        s.push_str(&types_section(&c.types));
    }
    s.push_str(&starts_section(c));
    s.push_str(&super::flow::section(c));
    s
}

/// `model.boundary_x` and `model.boundary_z`, written in 3D runs only (a 2D run's
/// config.toml is what it was before 3D).
fn boundaries_3d(c: &Config) -> String {
    if !c.is_3d() {
        return String::new();
    }
    let b = |v: Option<crate::lattice::BoundaryY>| {
        string(variant_name(
            &v.unwrap_or(crate::lattice::BoundaryY::Periodic),
        ))
    };
    format!(
        "# 3D: beyond the x faces and the z faces, \"walls\" or \"periodic\" (docs/3d.md).\nboundary_x = {}\nboundary_z = {}\n",
        b(c.model.boundary_x),
        b(c.model.boundary_z)
    )
}

/// `foam.depth`, written in 3D runs only.
fn depth_3d(c: &Config) -> String {
    if !c.is_3d() {
        return String::new();
    }
    format!(
        "# A 3D run of width × height × depth sites (0 = a 2D run; docs/3d.md).\ndepth = {}\n",
        c.foam.depth
    )
}

/// A TOML key: bare when it can be, quoted otherwise.
fn key(name: &str) -> String {
    let bare = !name.is_empty()
        && name
            .chars()
            .all(|ch| ch.is_ascii_alphanumeric() || ch == '_' || ch == '-');
    if bare {
        name.to_string()
    } else {
        string(name)
    }
}

fn path(p: &std::path::Path) -> String {
    string(&p.display().to_string())
}

/// `[aggregate]` and `[[obstacles]]`, written only when given (a study run's config.toml
/// stays as it was).
fn starts_section(c: &Config) -> String {
    let mut s = String::new();
    if let Some(a) = &c.aggregate {
        let _ = write!(
            s,
            "
[aggregate]
# cells cells seeded in an ellipse of cells × foam.bubble_area sites centred in the lattice (the
# foam's arrangement inside it), the medium around; aspect = major / minor, angle_deg from +x.
cells = {}
aspect = {}
angle_deg = {}
",
            a.cells,
            float(a.aspect),
            float(a.angle_deg)
        );
    }
    for o in &c.obstacles {
        let _ = write!(
            s,
            "
[[obstacles]]
# A frozen cell of `type` placed once the foam is made: shape \"disc\" (center, radius),
# \"rectangle\" (center, size = [w, h]) or \"npy\" (from_npy, a mask of the lattice's shape).
type = {}
shape = {}
",
            string(&o.kind),
            string(variant_name(&o.shape))
        );
        if let Some([x, y]) = o.center {
            let _ = writeln!(s, "center = [{}, {}]", float(x), float(y));
        }
        if let Some(r) = o.radius {
            let _ = writeln!(s, "radius = {}", float(r));
        }
        if let Some([w, h]) = o.size {
            let _ = writeln!(s, "size = [{w}, {h}]");
        }
        if let Some(p) = &o.from_npy {
            let _ = writeln!(s, "from_npy = {}", path(p));
        }
    }
    s
}

/// What `froth config` prints after the defaults: `[types]`, which a config without cell types
/// does not hold, as a commented example of every key (two types in a medium with Graner &
/// Glazier's differential-adhesion hierarchy). Removing the leading `# ` of its lines declares
/// those types.
pub fn types_reference() -> String {
    let example = super::TypesConfig {
        cells: ["A", "B"]
            .map(|name| super::CellType {
                name: name.into(),
                ..super::CellType::default()
            })
            .to_vec(),
        contact: vec![
            vec![0.0, 16.0, 16.0],
            vec![16.0, 2.0, 11.0],
            vec![16.0, 11.0, 14.0],
        ],
        start: "A".into(),
        ..super::TypesConfig::default()
    };
    let mut s = String::from(
        "
# [types]: cell types of your own instead of the study's bubbles and cavity
# (docs/cell_types.md); a config without them has no such table. To declare types, remove the
# leading \"# \" of the lines below (an example: types A and B in a medium, every key at its
# default but the contact matrix). With types declared, [model]'s j_bubble_bubble,
# j_bubble_cavity, j_wall, lambda_bubble, lambda_cavity and connectivity stay at their
# defaults (J is in `contact`, λ and `connected` per type).
",
    );
    for line in types_section(&example).lines() {
        if line.is_empty() {
            s.push_str("#\n");
        } else {
            let _ = writeln!(s, "# {line}");
        }
    }
    s
}

/// The `[types]` table, written only when cell types are declared (the study's preset is
/// `[model]`'s keys, and its config.toml stays as it was).
fn types_section(t: &super::TypesConfig) -> String {
    let pair = |v: [f64; 2]| format!("[{}, {}]", float(v[0]), float(v[1]));
    let mut s = String::from(
        r#"
[types]
# Cell types (docs/cell_types.md). contact: the symmetric J per unlike neighbour pair over
# [medium, the types in order]; start: the type the start's cells get.
"#,
    );
    let rows: Vec<String> = t
        .contact
        .iter()
        .map(|row| {
            let v: Vec<String> = row.iter().map(|&x| float(x)).collect();
            format!("[{}]", v.join(", "))
        })
        .collect();
    let _ = writeln!(s, "contact = [{}]", rows.join(", "));
    let _ = writeln!(s, "start = {}", string(&t.start));
    if !t.fractions.is_empty() {
        let shares: Vec<String> = t
            .fractions
            .iter()
            .map(|(name, &f)| format!("{} = {}", key(name), float(f)))
            .collect();
        let _ = writeln!(
            s,
            "# The start's cells shared among the types by these fractions (seeded shuffle).\nfractions = {{ {} }}",
            shares.join(", ")
        );
    }
    if let Some(p) = &t.from_npy {
        let _ = writeln!(
            s,
            "# The start's cells typed from this per-site array of type indices (0 = the medium).\nfrom_npy = {}",
            path(p)
        );
    }
    let aggregate: Vec<String> = t.aggregate.iter().map(String::as_str).map(string).collect();
    let _ = writeln!(
        s,
        "# The types whose union is measured as one shape (the aggregate.* columns); [] = every type not frozen.\naggregate = [{}]",
        aggregate.join(", ")
    );
    let m = &t.medium;
    let _ = write!(
        s,
        "
[types.medium]
# One cell, the space around the others: no area or perimeter constraint.
name = {}
j_wall = {}
frozen = {}
force = {}
",
        string(&m.name),
        float(m.j_wall),
        m.frozen,
        pair(m.force)
    );
    if m.lambda_area != 0.0 {
        // Written only when set, so a typed run's config.toml is what it was before the key.
        let _ = writeln!(
            s,
            "# λ_L·(A − A_start)²: the medium's own area constraint, its target its start area (a wet foam's liquid, docs/wet_foams.md).\nlambda_area = {}",
            float(m.lambda_area)
        );
    }
    for cell in &t.cells {
        let _ = write!(
            s,
            "
[[types.cells]]
name = {}
# λ·(A − target_area)²; without target_area, foam.bubble_area (or foam.targets' per-cell rule).
lambda_area = {}
",
            string(&cell.name),
            float(cell.lambda_area)
        );
        if let Some(a) = cell.target_area {
            let _ = writeln!(s, "target_area = {}", float(a));
        }
        let _ = write!(
            s,
            "# λ_P·(P − target_perimeter)², P the unlike pairs of the cell's sites on the energy's stencil.
lambda_perimeter = {}
target_perimeter = {}
# Kept in one piece; frozen: never changes, never copies (an obstacle).
connected = {}
frozen = {}
# (Fx, Fy): a copy that extends the cell along F lowers H (CompuCell3D's pixel-based external potential, F = −λ).
force = {}
# J of each site–wall pair.
j_wall = {}
",
            float(cell.lambda_perimeter),
            float(cell.target_perimeter),
            cell.connected,
            cell.frozen,
            pair(cell.force),
            float(cell.j_wall)
        );
    }
    s
}

/// The `[protocol]` table: only the keys of its kind (the other kind's are refused on reading).
fn protocol_section(p: &ProtocolConfig) -> String {
    match p.kind {
        ProtocolKind::Cycles => format!(
            r#"[protocol]
# "cycles" (the study: shear cycles with hot and cold relaxation), "coarsening" (no shear,
# one temperature, measurements spread over the run; its keys: mcs, measurements, spacing,
# first_mcs, stop_bubbles) or "stages" (a protocol written as stages: slide, hold, shear,
# oscillate, measure, snapshot, repeat; `froth config --kind stages` shows them).
kind = "cycles"
# A cycle is 4 sub-steps, 0 → +θ → 0 → −θ → 0; rows slide linearly from the bottom
# (moving, displacement height·tanθ) to the top (fixed). θ must be in [0, 45). 0 = thermal control.
max_angle_deg = {theta}
cycles = {cycles}
# After each slide: hot_mcs MCS at `temperature`, then cold_mcs MCS at T = 0.
hot_mcs = {hot}
cold_mcs = {cold}
# Fluctuation temperature of the hot phase; 0 = shear-only control (default: docs/regime.md).
temperature = {temp}
# Apply each slide in this many equal steps, the MCS split between them (1 = the study).
incremental = {inc}
"#,
            theta = float(p.max_angle_deg),
            cycles = p.cycles,
            hot = p.hot_mcs,
            cold = p.cold_mcs,
            temp = float(p.temperature),
            inc = p.incremental,
        ),
        ProtocolKind::Coarsening => format!(
            r#"[protocol]
# "coarsening": the foam left alone at one temperature, no shear (docs/coarsening.md);
# "cycles" (the study's shear cycles; its keys: max_angle_deg, cycles, hot_mcs, cold_mcs,
# incremental) or "stages" (a protocol written as stages; `froth config --kind stages`).
kind = "coarsening"
# Every MCS at this temperature (0 accepts exactly the copies with ΔH ≤ 0).
temperature = {temp}
# The run's length in MCS.
mcs = {mcs}
# Measurements (timeseries rows; snapshots every output.snapshot_every of them) after MCS 0,
# the last at `mcs`: spaced "even" (equal intervals) or "geometric" (equal ratios from
# first_mcs to mcs, for a process spanning decades; times that round alike are merged).
measurements = {n}
spacing = {spacing}
first_mcs = {first}
# Stop at the first measurement with at most this many bubbles left (0 = run to `mcs`).
stop_bubbles = {stop}
"#,
            temp = float(p.temperature),
            mcs = p.mcs,
            n = p.measurements,
            spacing = string(variant_name(&p.spacing)),
            first = p.first_mcs,
            stop = p.stop_bubbles,
        ),
        ProtocolKind::Stages => format!(
            r#"[protocol]
# "stages": the stages below, run in order (docs/protocols.md); or "cycles" (the study's shear
# cycles) or "coarsening".
kind = "stages"
# The temperature of every stage that gives none.
temperature = {temp}
# Stop at the first measurement with at most this many bubbles left (0 = never).
stop_bubbles = {stop}
# Each stage is {{ do = "...", its keys }}:
#   slide      one of to_deg, by_deg (angles, strain = tan θ), to_strain, by_strain; steps = 1
#              equal increments of strain; mcs = 0 MCS after each increment; temperature;
#              measure_every
#   hold       mcs, temperature, measure_every
#   shear      steady shear: rate (strain added before every MCS; x is periodic, so the strain
#              is unbounded), mcs, temperature, measure_every
#   oscillate  strain γ₀ + amplitude·sin(2π t / period_mcs) before MCS t of the stage (γ₀ its
#              starting strain); mcs or periods; temperature, measure_every
#   measure    a timeseries row (and bubble tracks) now
#   snapshot   the lattice, cells and picture now (output.snapshot_every is not used)
#   repeat     times, stages = [ ... ]: those stages over and over
# measure_every = k: a row every k MCS of the stage, its last MCS included (0 = none);
# snapshot_every = n: a snapshot at every n-th of those rows (slide, hold, shear, oscillate).
# The strain γ = tan θ: the bottom row is displaced by height·γ, the top row stays.
{stages}"#,
            temp = float(p.temperature),
            stop = p.stop_bubbles,
            stages = crate::protocol::render_stages(&p.stages),
        ),
    }
}
