//! The wet-foam experiments of docs/wet_foams.md, read from the run directories of two sweeps:
//!
//! ```sh
//! froth sweep examples/wet_foams/rigidity.toml --out runs/wet_rigidity --jobs 1
//! cargo run --release --example wet_foams -- rigidity runs/wet_rigidity docs/figures/wet_foams
//! froth sweep examples/wet_foams/coarsening_sweep.toml --out runs/wet_coarsening --jobs 1
//! cargo run --release --example wet_foams -- coarsening runs/wet_coarsening docs/figures/wet_foams
//! ```
//!
//! `rigidity` groups the runs by the liquid fraction asked for (`foam.liquid_fraction`) and
//! reports, mean ± standard error over the seeds: the coordination number Z (the `z` column,
//! averaged over each run's relaxed rows: the `hold` rows of the second half of the hold), the
//! measured liquid fraction, the shear modulus G (the slope of the stress against the strain
//! over 0 < γ ≤ 0.2, intercept free: see [`modulus`]) beside `summary.json`'s `rheology`
//! modulus and plateau stress; it calls G lost where its mean over the seeds is within 2 SE
//! (over the seeds) of 0. `coarsening` reports the
//! growth exponent of ⟨A⟩ (`summary.json`'s `foam.growth_mean_area`, its late window), and the
//! side and area distributions pooled over the snapshots of that window, from the snapshots'
//! lattices (every bubble: in a wet foam nearly every bubble touches the liquid, so the
//! bulk-only statistics of `foam.csv` have almost no bubble left; a bubble's n is the number of
//! bubbles it shares a film with, its Z). Each prints its table (markdown) and writes its figure
//! (`rigidity.png` / `coarsening.png`, with `.svg`) and the table as CSV into the output folder.
//! The figures use froth's own charts (its palette, legends placed clear of the data).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use froth::catalogue::chart::{chart, series, Chart, Figure, Series, Style};
use froth::measure::topology::side_stats;

type Res<T> = Result<T, String>;

/// The complete runs of a sweep directory, in name order.
fn runs(sweep: &Path) -> Res<Vec<PathBuf>> {
    let dir = sweep.join("runs");
    let mut out: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map_err(|e| format!("cannot read {}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            std::fs::read_to_string(p.join("meta.json"))
                .ok()
                .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
                .is_some_and(|m| m["complete"] == serde_json::Value::Bool(true))
        })
        .collect();
    out.sort();
    if out.is_empty() {
        return Err(format!("no complete run under {}", dir.display()));
    }
    Ok(out)
}

/// The liquid fraction a run asked for (its resolved config's `foam.liquid_fraction`, 0 when
/// absent).
fn phi_requested(run: &Path) -> Res<f64> {
    let path = run.join("config.toml");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    // The seed, a u64, is past TOML's integers: froth reads it apart.
    let (_, rest) = froth::config::split_seed(&text);
    let value: toml::Table =
        toml::from_str(&rest).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(value
        .get("foam")
        .and_then(|f| f.get("liquid_fraction"))
        .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
        .unwrap_or(0.0))
}

fn summary(run: &Path) -> Res<serde_json::Value> {
    let path = run.join("summary.json");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// A CSV file as its header and rows of fields.
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn read(path: &Path) -> Res<Self> {
        let mut r = csv::Reader::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let header = r
            .headers()
            .map_err(|e| format!("{}: {e}", path.display()))?
            .iter()
            .map(String::from)
            .collect();
        let rows = r
            .records()
            .map(|rec| rec.map(|rec| rec.iter().map(String::from).collect()))
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(Self { header, rows })
    }

    fn col(&self, name: &str) -> Res<usize> {
        self.header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| format!("no column {name}"))
    }

    fn num(&self, row: &[String], i: usize) -> f64 {
        row.get(i).and_then(|v| v.parse().ok()).unwrap_or(f64::NAN)
    }
}

/// Mean and standard error of the mean of the finite values (SE NaN for one value).
fn mean_se(v: &[f64]) -> (f64, f64) {
    let v: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    let m = froth::fit::mean_se(&v);
    (m.mean, m.se)
}

fn pm(m: f64, se: f64, digits: usize) -> String {
    if se.is_finite() {
        format!("{m:.digits$} ± {se:.digits$}")
    } else {
        format!("{m:.digits$}")
    }
}

/// Runs grouped by the liquid fraction asked for, in increasing order.
fn by_phi(runs: &[PathBuf]) -> Res<BTreeMap<u64, Vec<PathBuf>>> {
    let mut groups: BTreeMap<u64, Vec<PathBuf>> = BTreeMap::new();
    for r in runs {
        // Keyed in units of 1e-6, so the map orders the groups by φ.
        let key = (phi_requested(r)? * 1e6).round() as u64;
        groups.entry(key).or_default().push(r.clone());
    }
    Ok(groups)
}

/// A vertical reference line at `x` across `(lo, hi)`.
fn vertical(label: &str, x: f64, lo: f64, hi: f64, color: usize) -> Series {
    series(
        label,
        vec![(x, lo, f64::NAN), (x, hi, f64::NAN)],
        Style::Line,
        color,
    )
}

/// A horizontal reference line at `y` across `(lo, hi)`.
fn horizontal(label: &str, y: f64, lo: f64, hi: f64, color: usize) -> Series {
    series(
        label,
        vec![(lo, y, f64::NAN), (hi, y, f64::NAN)],
        Style::Line,
        color,
    )
}

fn span(points: &[(f64, f64, f64)]) -> (f64, f64) {
    let lo = points
        .iter()
        .map(|p| p.1 - if p.2.is_finite() { p.2 } else { 0.0 })
        .fold(f64::INFINITY, f64::min);
    let hi = points
        .iter()
        .map(|p| p.1 + if p.2.is_finite() { p.2 } else { 0.0 })
        .fold(f64::NEG_INFINITY, f64::max);
    (lo, hi)
}

/// Bolton & Weaire's rigidity loss of a disordered 2D foam, PRL 65, 3449 (1990).
const BOLTON_WEAIRE_PHI_C: f64 = 0.16;

struct RigidityRow {
    phi: f64,
    seeds: usize,
    phi_measured: (f64, f64),
    z: (f64, f64),
    borders: (f64, f64),
    modulus: (f64, f64),
    modulus_fit_se: f64,
    /// summary.json's rheology modulus (through the origin over γ ≤ 5 % of the range).
    rheology_modulus: (f64, f64),
    plateau: (f64, f64),
    lost: bool,
}

/// The strain window of the modulus fit.
const MODULUS_STRAIN: f64 = 0.2;

/// The modulus of one run: the slope of σ = −σxy against γ, intercept free, over the shear rows
/// with 0 < γ ≤ [`MODULUS_STRAIN`] (γ from the last row before shear), with the fit's standard
/// error. The free intercept takes the stress that appears as soon as the strain moves — the
/// viscous part, rate × a viscosity, which a fluid shows too — so a foam that has lost its
/// rigidity gives a slope near 0, where a fit through the origin would not.
fn modulus(t: &Table) -> Res<(f64, f64)> {
    let (phase, strain, stress) = (t.col("phase")?, t.col("strain")?, t.col("stress_xy")?);
    let start = t
        .rows
        .iter()
        .position(|r| r[phase] == "shear")
        .ok_or("no shear rows")?;
    let g0 = t.num(&t.rows[start.saturating_sub(1)], strain);
    let (x, y): (Vec<f64>, Vec<f64>) = t.rows[start..]
        .iter()
        .filter(|r| r[phase] == "shear")
        .map(|r| (t.num(r, strain) - g0, -t.num(r, stress)))
        .filter(|&(g, s)| g > 0.0 && g <= MODULUS_STRAIN + 1e-9 && s.is_finite())
        .unzip();
    let fit = froth::fit::linear_fit(&x, &y).ok_or("too few shear rows for the modulus")?;
    Ok((fit.slope, fit.slope_stderr))
}

fn rigidity(sweep: &Path, out: &Path) -> Res<()> {
    let groups = by_phi(&runs(sweep)?)?;
    let mut rows = Vec::new();
    for (key, members) in &groups {
        let (mut z, mut phi_m, mut borders, mut g, mut g_se, mut g_rh, mut plateau) =
            (vec![], vec![], vec![], vec![], vec![], vec![], vec![]);
        for run in members {
            let t = Table::read(&run.join("timeseries.csv"))?;
            let (mcs, phase) = (t.col("mcs")?, t.col("phase")?);
            let hold: Vec<&Vec<String>> = t.rows.iter().filter(|r| r[phase] == "hold").collect();
            let end = hold.iter().map(|r| t.num(r, mcs)).fold(0.0, f64::max);
            // Relaxed: the second half of the hold.
            let relaxed: Vec<&Vec<String>> = hold
                .into_iter()
                .filter(|r| t.num(r, mcs) > 0.5 * end)
                .collect();
            // A dry run has no wet columns: no liquid, no border, and Z from its tracks.
            let avg = |name: &str| -> Option<f64> {
                let i = t.col(name).ok()?;
                Some(mean_se(&relaxed.iter().map(|r| t.num(r, i)).collect::<Vec<_>>()).0)
            };
            let relaxed_mcs: Vec<f64> = relaxed.iter().map(|r| t.num(r, mcs)).collect();
            z.push(match avg("z") {
                Some(v) => v,
                None => dry_z(run, &relaxed_mcs)?,
            });
            phi_m.push(avg("liquid_fraction").unwrap_or(0.0));
            borders.push(avg("borders").unwrap_or(0.0));
            let (slope, slope_se) = modulus(&t)?;
            g.push(slope);
            g_se.push(slope_se);
            let rh = &summary(run)?["rheology"];
            g_rh.push(rh["modulus"].as_f64().unwrap_or(f64::NAN));
            plateau.push(rh["plateau_stress"].as_f64().unwrap_or(f64::NAN));
        }
        let modulus = mean_se(&g);
        // One seed: the fit's own error stands in for the spread over seeds.
        let se = if modulus.1.is_finite() {
            modulus.1
        } else {
            g_se[0]
        };
        rows.push(RigidityRow {
            phi: *key as f64 * 1e-6,
            seeds: members.len(),
            phi_measured: mean_se(&phi_m),
            z: mean_se(&z),
            borders: mean_se(&borders),
            modulus,
            modulus_fit_se: mean_se(&g_se).0,
            rheology_modulus: mean_se(&g_rh),
            plateau: mean_se(&plateau),
            lost: modulus.0 < 2.0 * se,
        });
    }
    println!("| φ asked | seeds | φ measured | Plateau borders | Z | G (slope, 0 < γ ≤ 0.2) | its fit SE (mean) | G lost (mean < 2 SE) | rheology's G | σ at the end (rheology's plateau) |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let mut csv_rows = Vec::new();
    for r in &rows {
        println!(
            "| {:.2} | {} | {} | {} | {} | {} | {:.4} | {} | {} | {} |",
            r.phi,
            r.seeds,
            pm(r.phi_measured.0, r.phi_measured.1, 4),
            pm(r.borders.0, r.borders.1, 1),
            pm(r.z.0, r.z.1, 3),
            pm(r.modulus.0, r.modulus.1, 4),
            r.modulus_fit_se,
            if r.lost { "yes" } else { "no" },
            pm(r.rheology_modulus.0, r.rheology_modulus.1, 4),
            pm(r.plateau.0, r.plateau.1, 4),
        );
        csv_rows.push(
            [
                r.phi,
                r.seeds as f64,
                r.phi_measured.0,
                r.phi_measured.1,
                r.borders.0,
                r.borders.1,
                r.z.0,
                r.z.1,
                r.modulus.0,
                r.modulus.1,
                r.modulus_fit_se,
                r.rheology_modulus.0,
                r.rheology_modulus.1,
                r.plateau.0,
                r.plateau.1,
                f64::from(u8::from(r.lost)),
            ]
            .iter()
            .map(|v| froth::io::csv_number(Some(*v)))
            .collect(),
        );
    }
    // Where Z crosses 4, by linear interpolation between the neighbouring φ.
    let crossing = rows.windows(2).find_map(|w| {
        let (a, b) = (&w[0], &w[1]);
        (a.z.0 >= 4.0 && b.z.0 < 4.0)
            .then(|| a.phi + (a.z.0 - 4.0) / (a.z.0 - b.z.0) * (b.phi - a.phi))
    });
    let first_lost = rows.iter().find(|r| r.lost).map(|r| r.phi);
    let last_rigid = rows
        .iter()
        .filter(|r| first_lost.is_none_or(|f| r.phi < f))
        .map(|r| r.phi)
        .fold(f64::NAN, f64::max);
    println!();
    match first_lost {
        Some(f) => println!("G lost first at φ = {f:.2}; last rigid φ below it: {last_rigid:.2}"),
        None => println!("G never lost over the φ swept"),
    }
    match crossing {
        Some(c) => println!("Z crosses 4 at φ ≈ {c:.3} (linear interpolation)"),
        None => println!("Z does not cross 4 over the φ swept"),
    }

    let x_hi = rows.iter().map(|r| r.phi).fold(0.0, f64::max);
    let pts = |f: &dyn Fn(&RigidityRow) -> (f64, f64)| -> Vec<(f64, f64, f64)> {
        rows.iter()
            .map(|r| {
                let (m, s) = f(r);
                (r.phi, m, s)
            })
            .collect()
    };
    let z_pts = pts(&|r| r.z);
    let (z_lo, z_hi) = span(&z_pts);
    let mut z_chart = chart(
        "Coordination number Z (films per bubble) against φ",
        "liquid fraction φ (asked)",
        "Z, relaxed rows (mean ± SE over seeds)",
        vec![
            series("Z", z_pts, Style::LineMarkers, 0),
            horizontal("Z = 4 (isostatic)", 4.0, 0.0, x_hi, 9),
            vertical(
                "Bolton & Weaire φc = 0.16",
                BOLTON_WEAIRE_PHI_C,
                z_lo.min(4.0),
                z_hi,
                1,
            ),
        ],
    );
    z_chart.pinned_axes = true;
    let g_pts = pts(&|r| r.modulus);
    let (g_lo, g_hi) = span(&g_pts);
    let mut g_chart = chart(
        "Shear modulus G against φ",
        "liquid fraction φ (asked)",
        "G: slope of σ over 0 < γ ≤ 0.2 (mean ± SE over seeds)",
        vec![
            series("G", g_pts, Style::LineMarkers, 2),
            horizontal("G = 0", 0.0, 0.0, x_hi, 7),
            vertical(
                "Bolton & Weaire φc = 0.16",
                BOLTON_WEAIRE_PHI_C,
                g_lo.min(0.0),
                g_hi,
                1,
            ),
        ],
    );
    g_chart.pinned_axes = true;
    let mut phi_chart = chart(
        "Liquid fraction measured against asked",
        "liquid fraction φ (asked)",
        "φ measured, relaxed rows",
        vec![
            series("measured", pts(&|r| r.phi_measured), Style::Markers, 3),
            series(
                "measured = asked",
                vec![(0.0, 0.0, f64::NAN), (x_hi, x_hi, f64::NAN)],
                Style::Line,
                9,
            ),
        ],
    );
    phi_chart.pinned_axes = true;
    let mut p_chart = chart(
        "Stress at the end of the shear (γ 0.2–0.4) against φ",
        "liquid fraction φ (asked)",
        "rheology's plateau σ (mean ± SE over seeds)",
        vec![
            series("σ, γ 0.2–0.4", pts(&|r| r.plateau), Style::LineMarkers, 4),
            horizontal("σ = 0", 0.0, 0.0, x_hi, 7),
        ],
    );
    p_chart.pinned_axes = true;
    write_figure(
        out,
        "rigidity",
        vec![z_chart, g_chart, phi_chart, p_chart],
        &[
            "phi",
            "seeds",
            "phi_measured",
            "phi_measured_se",
            "borders",
            "borders_se",
            "z",
            "z_se",
            "modulus",
            "modulus_se",
            "modulus_fit_se",
            "rheology_modulus",
            "rheology_modulus_se",
            "plateau_stress",
            "plateau_stress_se",
            "lost",
        ],
        &csv_rows,
    )
}

/// Z of a dry run at the measurements `at`: the mean side count of the bubbles touching no
/// wall (`tracks.csv`'s sides, boundary = false), averaged over the measurements. With no
/// liquid that is the `z` column's definition: every film of every bubble off the walls.
fn dry_z(run: &Path, at: &[f64]) -> Res<f64> {
    let t = Table::read(&run.join("tracks.csv"))?;
    let (mcs, sides, boundary) = (t.col("mcs")?, t.col("sides")?, t.col("boundary")?);
    let mut per_time = Vec::new();
    for &m in at {
        let rows: Vec<f64> = t
            .rows
            .iter()
            .filter(|r| t.num(r, mcs) == m && r[boundary] == "false")
            .map(|r| t.num(r, sides))
            .collect();
        per_time.push(mean_se(&rows).0);
    }
    Ok(mean_se(&per_time).0)
}

fn write_figure(
    out: &Path,
    stem: &str,
    panels: Vec<Chart>,
    header: &[&str],
    rows: &[Vec<String>],
) -> Res<()> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let figure = Figure {
        panels,
        columns: 2,
        panel_size: (640, 440),
    };
    figure
        .write(&out.join(stem))
        .map_err(|e| format!("{stem}: {e}"))?;
    let bytes = froth::io::csv_records(header, rows).map_err(|e| e.to_string())?;
    let path = out.join(format!("{stem}.csv"));
    std::fs::write(&path, bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    eprintln!("wrote {}.png, .svg and .csv", out.join(stem).display());
    Ok(())
}

/// What one coarsening run gives.
struct CoarseningRun {
    /// (MCS, ⟨A⟩) at every snapshot.
    mean_area: Vec<(f64, f64)>,
    alpha: f64,
    alpha_se: f64,
    window: (f64, f64),
    bubbles: (f64, f64),
    /// Side counts and A/⟨A⟩ of every bubble at every snapshot of the late window.
    sides: Vec<u32>,
    relative_areas: Vec<f64>,
    /// μ₂ and ⟨A²⟩/⟨A⟩² at the first and the last snapshot of the late window: unchanged if
    /// the growth is self-similar.
    mu2_ends: (f64, f64),
    moment_ends: (f64, f64),
    /// The measured liquid fraction: first row, min and max over the rows.
    phi_first: f64,
    phi_range: (f64, f64),
    /// Z over the late window's rows.
    z_late: f64,
}

fn coarsening_run(run: &Path) -> Res<CoarseningRun> {
    let s = summary(run)?;
    let growth = &s["foam"]["growth_mean_area"];
    let (from, to) = (
        growth["from"].as_f64().unwrap_or(f64::NAN),
        growth["to"].as_f64().unwrap_or(f64::NAN),
    );
    let foam = Table::read(&run.join("foam.csv"))?;
    let (mcs, area, n) = (
        foam.col("mcs")?,
        foam.col("mean_area")?,
        foam.col("bubbles")?,
    );
    let mean_area: Vec<(f64, f64)> = foam
        .rows
        .iter()
        .map(|r| (foam.num(r, mcs), foam.num(r, area)))
        .collect();
    let bubbles = (
        foam.rows.first().map_or(f64::NAN, |r| foam.num(r, n)),
        foam.rows.last().map_or(f64::NAN, |r| foam.num(r, n)),
    );
    let (mut sides, mut relative_areas) = (Vec::new(), Vec::new());
    let mut per_snapshot: Vec<(f64, f64)> = Vec::new();
    for r in &foam.rows {
        let t = foam.num(r, mcs);
        // Only the late window (a NaN window, no growth fit, takes no snapshot).
        if t < from || from.is_nan() {
            continue;
        }
        let live = films_and_areas(&run.join("snapshots").join(format!("lattice_{t}.npy")))?;
        let mean = live.iter().map(|c| c.0).sum::<f64>() / live.len() as f64;
        let n_here: Vec<u32> = live.iter().map(|c| c.1).collect();
        per_snapshot.push((
            side_stats(&n_here).map_or(f64::NAN, |s| s.mu2),
            live.iter().map(|c| c.0 * c.0).sum::<f64>() / live.len() as f64 / (mean * mean),
        ));
        for (area, n) in live {
            sides.push(n);
            relative_areas.push(area / mean);
        }
    }
    // A dry run has no wet columns: φ = 0 throughout, and Z is ⟨n⟩ (no wall, no liquid).
    let ts = Table::read(&run.join("timeseries.csv"))?;
    let tm = ts.col("mcs")?;
    let phis: Vec<f64> = match ts.col("liquid_fraction") {
        Ok(phi) => ts.rows.iter().map(|r| ts.num(r, phi)).collect(),
        Err(_) => vec![0.0],
    };
    let z_late = match ts.col("z") {
        Ok(z) => {
            mean_se(
                &ts.rows
                    .iter()
                    .filter(|r| ts.num(r, tm) >= from)
                    .map(|r| ts.num(r, z))
                    .collect::<Vec<_>>(),
            )
            .0
        }
        Err(_) => sides.iter().map(|&n| f64::from(n)).sum::<f64>() / sides.len() as f64,
    };
    Ok(CoarseningRun {
        mean_area,
        alpha: growth["alpha"].as_f64().unwrap_or(f64::NAN),
        alpha_se: growth["alpha_stderr"].as_f64().unwrap_or(f64::NAN),
        window: (from, to),
        bubbles,
        sides,
        relative_areas,
        mu2_ends: (
            per_snapshot.first().map_or(f64::NAN, |p| p.0),
            per_snapshot.last().map_or(f64::NAN, |p| p.0),
        ),
        moment_ends: (
            per_snapshot.first().map_or(f64::NAN, |p| p.1),
            per_snapshot.last().map_or(f64::NAN, |p| p.1),
        ),
        phi_first: phis.first().copied().unwrap_or(f64::NAN),
        phi_range: (
            phis.iter().copied().fold(f64::INFINITY, f64::min),
            phis.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ),
        z_late,
    })
}

/// Every bubble's area and film count (the distinct bubbles it shares a first-neighbour site
/// pair with) in a snapshot's lattice, periodic both ways (the coarsening runs are), the liquid
/// (id 0) left out. The cells table's `sides` would count the liquid as one more neighbour.
fn films_and_areas(path: &Path) -> Res<Vec<(f64, u32)>> {
    let labels =
        froth::io::npy::read_labels(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let (w, h, ids) = (labels.width, labels.height, &labels.ids);
    let n = ids.iter().copied().max().unwrap_or(0) as usize + 1;
    let mut area = vec![0u64; n];
    let mut pairs: Vec<(u32, u32)> = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let a = ids[y * w + x];
            area[a as usize] += 1;
            // Right and up neighbours: each unordered site pair once.
            for b in [ids[y * w + (x + 1) % w], ids[((y + 1) % h) * w + x]] {
                if a != b && a != 0 && b != 0 {
                    pairs.push((a.min(b), a.max(b)));
                }
            }
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    let mut films = vec![0u32; n];
    for (a, b) in pairs {
        films[a as usize] += 1;
        films[b as usize] += 1;
    }
    Ok((1..n)
        .filter(|&i| area[i] > 0)
        .map(|i| (area[i] as f64, films[i]))
        .collect())
}

/// Bins of A/⟨A⟩, width 0.25 up to 4, then one bin for the rest.
const AREA_BIN: f64 = 0.25;
const AREA_BINS: usize = 16;

fn coarsening(sweep: &Path, out: &Path) -> Res<()> {
    let groups = by_phi(&runs(sweep)?)?;
    let mut area_series = Vec::new();
    let mut side_series = Vec::new();
    let mut size_series = Vec::new();
    let mut alpha_points = Vec::new();
    let mut csv_rows = Vec::new();
    println!("| φ asked | seeds | φ measured: start, range over the run | bubbles, start → end | late window (MCS) | ⟨A⟩ ∝ t^α: α | Z (late) | ⟨n⟩ | μ₂ | μ₂ first → last late snapshot | p(6) | ⟨A²⟩/⟨A⟩² | ⟨A²⟩/⟨A⟩² first → last |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (k, (key, members)) in groups.iter().enumerate() {
        let phi = *key as f64 * 1e-6;
        let runs: Vec<CoarseningRun> = members
            .iter()
            .map(|r| coarsening_run(r))
            .collect::<Res<_>>()?;
        let alphas: Vec<f64> = runs.iter().map(|r| r.alpha).collect();
        let (mut alpha, mut alpha_se) = mean_se(&alphas);
        if !alpha_se.is_finite() {
            (alpha, alpha_se) = (runs[0].alpha, runs[0].alpha_se);
        }
        let sides: Vec<u32> = runs.iter().flat_map(|r| r.sides.iter().copied()).collect();
        let rel: Vec<f64> = runs
            .iter()
            .flat_map(|r| r.relative_areas.iter().copied())
            .collect();
        let stats = side_stats(&sides).ok_or("no bubble in the late window")?;
        let p6 = stats.p.iter().find(|p| p.0 == 6).map_or(0.0, |p| p.1);
        let moment = rel.iter().map(|a| a * a).sum::<f64>() / rel.len() as f64;
        let label = format!("φ = {phi:.2}");
        // The mean area of the first seed (every seed has the same measurement times).
        area_series.push(series(
            &label,
            runs[0]
                .mean_area
                .iter()
                .filter(|p| p.0 > 0.0)
                .map(|&(t, a)| (t, a, f64::NAN))
                .collect(),
            Style::LineMarkers,
            k,
        ));
        side_series.push(series(
            &label,
            stats
                .p
                .iter()
                .map(|&(n, p)| (f64::from(n), p, f64::NAN))
                .collect(),
            Style::LineMarkers,
            k,
        ));
        let mut hist = [0usize; AREA_BINS + 1];
        for a in &rel {
            hist[((a / AREA_BIN) as usize).min(AREA_BINS)] += 1;
        }
        size_series.push(series(
            &label,
            hist.iter()
                .enumerate()
                .take(AREA_BINS)
                .filter(|(_, &c)| c > 0)
                .map(|(i, &c)| {
                    (
                        (i as f64 + 0.5) * AREA_BIN,
                        c as f64 / rel.len() as f64 / AREA_BIN,
                        f64::NAN,
                    )
                })
                .collect(),
            Style::LineMarkers,
            k,
        ));
        alpha_points.push((phi, alpha, alpha_se));
        let phi_first = mean_se(&runs.iter().map(|r| r.phi_first).collect::<Vec<_>>()).0;
        let lo = runs
            .iter()
            .map(|r| r.phi_range.0)
            .fold(f64::INFINITY, f64::min);
        let hi = runs
            .iter()
            .map(|r| r.phi_range.1)
            .fold(f64::NEG_INFINITY, f64::max);
        let z = mean_se(&runs.iter().map(|r| r.z_late).collect::<Vec<_>>());
        let window = (
            runs.iter()
                .map(|r| r.window.0)
                .fold(f64::INFINITY, f64::min),
            runs.iter().map(|r| r.window.1).fold(0.0, f64::max),
        );
        println!(
            "| {phi:.2} | {} | {phi_first:.4}, {lo:.4}–{hi:.4} | {} → {} | {:.0}–{:.0} | {} | {} | {:.3} | {:.2} | {} | {:.3} | {:.2} | {} |",
            runs.len(),
            runs[0].bubbles.0,
            runs.iter()
                .map(|r| format!("{}", r.bubbles.1))
                .collect::<Vec<_>>()
                .join(", "),
            window.0,
            window.1,
            pm(alpha, alpha_se, 3),
            pm(z.0, z.1, 2),
            stats.mean,
            stats.mu2,
            runs.iter()
                .map(|r| format!("{:.2} → {:.2}", r.mu2_ends.0, r.mu2_ends.1))
                .collect::<Vec<_>>()
                .join(", "),
            p6,
            moment,
            runs.iter()
                .map(|r| format!("{:.2} → {:.2}", r.moment_ends.0, r.moment_ends.1))
                .collect::<Vec<_>>()
                .join(", "),
        );
        csv_rows.push(
            [
                phi,
                runs.len() as f64,
                phi_first,
                lo,
                hi,
                alpha,
                alpha_se,
                z.0,
                stats.mean,
                stats.mu2,
                p6,
                moment,
            ]
            .iter()
            .map(|v| froth::io::csv_number(Some(*v)))
            .collect(),
        );
    }
    let colours = groups.len();
    let mut a_chart = chart(
        "Mean bubble area against time",
        "MCS",
        "mean bubble area (sites), first seed",
        area_series,
    );
    a_chart.log_x = true;
    a_chart.log_y = true;
    a_chart.pinned_axes = true;
    let mut n_chart = chart(
        "Side distribution p(n), late window",
        "n: bubbles sharing a film",
        "p(n), pooled over snapshots and seeds",
        side_series,
    );
    n_chart.pinned_axes = true;
    let mut s_chart = chart(
        "Area distribution, late window",
        "A / mean A",
        "probability density (bins of 0.25)",
        size_series,
    );
    s_chart.log_y = true;
    s_chart.pinned_axes = true;
    let x_hi = alpha_points.iter().map(|p| p.0).fold(0.0, f64::max);
    let mut alpha_chart = chart(
        "Growth exponent α (mean area ∝ t^α) against φ",
        "liquid fraction φ (asked)",
        "α (mean ± SE over seeds)",
        vec![
            series("α", alpha_points, Style::LineMarkers, colours),
            horizontal("α = 1: von Neumann (dry)", 1.0, 0.0, x_hi, 9),
            horizontal(
                "α = 2/3: diffusion-limited ripening (Marqusee)",
                2.0 / 3.0,
                0.0,
                x_hi,
                colours + 1,
            ),
        ],
    );
    alpha_chart.pinned_axes = true;
    write_figure(
        out,
        "coarsening",
        vec![a_chart, alpha_chart, n_chart, s_chart],
        &[
            "phi",
            "seeds",
            "phi_measured_start",
            "phi_measured_min",
            "phi_measured_max",
            "alpha",
            "alpha_se",
            "z_late",
            "mean_sides",
            "mu2",
            "p6",
            "area_moment_ratio",
        ],
        &csv_rows,
    )
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.as_slice() {
        [what, sweep, out] if what == "rigidity" => rigidity(Path::new(sweep), Path::new(out)),
        [what, sweep, out] if what == "coarsening" => coarsening(Path::new(sweep), Path::new(out)),
        _ => Err("usage: wet_foams (rigidity | coarsening) SWEEP_DIR OUT_DIR".into()),
    };
    if let Err(e) = result {
        eprintln!("wet_foams: {e}");
        std::process::exit(2);
    }
}
