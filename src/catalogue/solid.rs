//! A 3D run's catalogue (`foam.depth > 0`, docs/3d.md): the `coarsening3d` figure — N and ⟨V⟩
//! against MCS with the growth exponent's line, ⟨F⟩ and μ2, p(F) at the first, middle and last
//! snapshots, the growth law between the last two snapshots with Glazier's line — and the
//! numbers behind it (`analysis3d.json`), from the run's `cells_<mcs>.csv` tables (and the
//! last pair's first lattice, for the MacPherson–Srolovitz fit). Its snapshots offer one
//! colouring, by bubble (the player shows slices).
//!
//! Bubbles are the cells whose `type` in `cells_<mcs>.csv` is a cell type (not 0, the medium or
//! cavity): frozen types, which the table does not mark, count as bubbles here.

use std::path::Path;

use serde_json::json;

use super::chart::{chart, series, Figure, Style};
use super::run::{Catalogue, Colouring, Content, Entry};
use crate::cells::kind;
use crate::config::Config;
use crate::error::{FrothError, Result};
use crate::experiment::foam::snapshot_times;
use crate::io::npy::read_labels3;
use crate::lattice::{Box3, Labels3};
use crate::measure::solid::{face_distribution, SolidCell};
use crate::measure::solid_growth::{
    cell_geometry, glazier_fit, growth_exponent, growth_rates, macpherson_srolovitz_fit,
    rate_by_faces,
};

/// The config of the run in `root` when it is a 3D run.
pub fn config_3d(root: &Path) -> Option<Config> {
    let path = root.join("config.toml");
    if !path.is_file() {
        return None;
    }
    Config::from_file(&path).ok().filter(|c| c.is_3d())
}

/// The catalogue of a 3D run, and its analysis (None with fewer than two cells tables).
pub fn of_run3(root: &Path, config: &Config) -> Result<(Catalogue, Option<serde_json::Value>)> {
    let snaps = root.join("snapshots");
    let times = if snaps.is_dir() {
        snapshot_times(root)?
    } else {
        Vec::new()
    };
    let tables: Vec<(u64, Vec<SolidCell>)> = times
        .iter()
        .filter(|&&m| snaps.join(format!("cells_{m}.csv")).is_file())
        .map(|&m| Ok((m, read_cells(&snaps.join(format!("cells_{m}.csv")))?)))
        .collect::<Result<_>>()?;
    let mut c = Catalogue {
        colourings: vec![Colouring::Bubble],
        ..Catalogue::default()
    };
    c.notes.push(
        "A 3D run: the player shows one slice of each snapshot (plane and depth below it); froth plot draws slices_<mcs>.png and depth_<mcs>.gif."
            .into(),
    );
    if tables.len() < 2 {
        c.notes
            .push("The coarsening figure needs two snapshots' cells tables.".into());
        return Ok((c, None));
    }
    let (fig, analysis) = coarsening_figure(root, config.box3(), &tables)?;
    let panels = fig
        .panels
        .into_iter()
        .map(|p| p.with_axes_from_data())
        .collect();
    c.figures.push(Entry {
        name: "coarsening3d",
        title: "3D coarsening: bubbles, volume, faces, growth law".into(),
        content: Content::Chart(Figure { panels, ..fig }),
    });
    Ok((c, Some(analysis)))
}

fn read_cells(path: &Path) -> Result<Vec<SolidCell>> {
    let bad = |m: String| FrothError::Input {
        path: path.to_path_buf(),
        message: m,
    };
    let mut reader = csv::Reader::from_path(path).map_err(|e| bad(format!("cannot read: {e}")))?;
    reader
        .deserialize()
        .map(|r| r.map_err(|e| bad(format!("not a 3D cells table: {e}"))))
        .collect()
}

/// Which ids are bubbles, by the tables' `type` column.
fn bubbles_of(cells: &[SolidCell]) -> Vec<bool> {
    let n = cells.iter().map(|c| c.id as usize + 1).max().unwrap_or(0);
    let mut is = vec![false; n];
    for c in cells {
        is[c.id as usize] = kind::is_cell(c.kind) && c.volume > 0;
    }
    is
}

/// ⟨F⟩ and μ2 over the bubbles of a table.
fn faces_moments(cells: &[SolidCell], is: &[bool]) -> (f64, f64, usize) {
    let f: Vec<f64> = cells
        .iter()
        .filter(|c| is[c.id as usize])
        .map(|c| c.faces as f64)
        .collect();
    let n = f.len() as f64;
    let m = f.iter().sum::<f64>() / n;
    (
        m,
        f.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n,
        f.len(),
    )
}

fn coarsening_figure(
    root: &Path,
    shape: Box3,
    tables: &[(u64, Vec<SolidCell>)],
) -> Result<(Figure, serde_json::Value)> {
    let mut n_pts = Vec::new();
    let mut v_pts = Vec::new();
    let mut f_pts = Vec::new();
    let mut m2_pts = Vec::new();
    let mut per_snapshot = Vec::new();
    for (mcs, cells) in tables {
        let is = bubbles_of(cells);
        let (fm, m2, n) = faces_moments(cells, &is);
        let v = cells
            .iter()
            .filter(|c| is[c.id as usize])
            .map(|c| c.volume as f64)
            .sum::<f64>()
            / n as f64;
        let t = *mcs as f64;
        n_pts.push((t, n as f64, f64::NAN));
        v_pts.push((t, v, f64::NAN));
        f_pts.push((t, fm, f64::NAN));
        m2_pts.push((t, m2, f64::NAN));
        per_snapshot.push(
            json!({"mcs": mcs, "bubbles": n, "volume_mean": v, "faces_mean": fm, "faces_m2": m2}),
        );
    }
    // The growth exponent over the later half of the snapshots (t > 0).
    let late: Vec<&(f64, f64, f64)> = v_pts.iter().skip(v_pts.len() / 2).collect();
    let alpha = growth_exponent(
        &late.iter().map(|p| p.0).collect::<Vec<_>>(),
        &late.iter().map(|p| p.1).collect::<Vec<_>>(),
    );
    let mut v_series = vec![series("⟨V⟩", v_pts.clone(), Style::LineMarkers, 0)];
    if let Some(a) = alpha {
        let line: Vec<(f64, f64, f64)> = late
            .iter()
            .map(|p| (p.0, (a.intercept + a.slope * p.0.ln()).exp(), f64::NAN))
            .collect();
        v_series.push(series(
            &format!("t^α, α = {:.3} ± {:.3}", a.slope, a.slope_stderr),
            line,
            Style::Line,
            1,
        ));
    }
    let mut n_chart = chart(
        "Bubbles N(t)",
        "MCS",
        "N",
        vec![series("N", n_pts, Style::LineMarkers, 0)],
    );
    n_chart.log_x = true;
    n_chart.log_y = true;
    let mut v_chart = chart("Mean volume ⟨V⟩(t)", "MCS", "sites", v_series);
    v_chart.log_x = true;
    v_chart.log_y = true;
    let mut f_chart = chart(
        "Faces ⟨F⟩ and μ2",
        "MCS",
        "F",
        vec![
            series("⟨F⟩", f_pts, Style::LineMarkers, 0),
            series("μ2", m2_pts, Style::LineMarkers, 2),
        ],
    );
    f_chart.log_x = true;
    // p(F) at the first, middle and last snapshots.
    let picks = [0, tables.len() / 2, tables.len() - 1];
    let pf: Vec<_> = picks
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let (mcs, cells) = &tables[i];
            let p = face_distribution(cells, &bubbles_of(cells));
            let pts = p
                .iter()
                .enumerate()
                .filter(|(_, v)| **v > 0.0)
                .map(|(f, v)| (f as f64, *v, f64::NAN))
                .collect();
            series(&format!("MCS {mcs}"), pts, Style::LineMarkers, k)
        })
        .collect();
    let mut pf_chart = chart("Face distribution", "faces F", "p(F)", pf);
    pf_chart.pinned_axes = true;
    // The growth law between each pair of consecutive snapshots; drawn for the last pair.
    let mut fits = Vec::new();
    for w in tables.windows(2) {
        let ((m1, c1), (m2, c2)) = (&w[0], &w[1]);
        let rates = growth_rates(c1, c2, &bubbles_of(c1), (*m2 - *m1) as f64);
        if let Some(g) = glazier_fit(&rates) {
            fits.push(json!({"from": m1, "to": m2, "glazier": g}));
        }
    }
    let ((m1, c1), (m2, c2)) = (&tables[tables.len() - 2], &tables[tables.len() - 1]);
    let rates = growth_rates(c1, c2, &bubbles_of(c1), (*m2 - *m1) as f64);
    let by_f: Vec<(f64, f64, f64)> = rate_by_faces(&rates)
        .iter()
        .map(|&(f, m, se, _)| (f as f64, m, se))
        .collect();
    let glazier = glazier_fit(&rates);
    let mut law = vec![series("mean rate at F", by_f.clone(), Style::Markers, 0)];
    if let Some(g) = glazier {
        let (lo, hi) = (
            by_f.first().map_or(0.0, |p| p.0),
            by_f.last().map_or(0.0, |p| p.0),
        );
        law.push(series(
            &format!(
                "k(F − F₀), k = {:.4} ± {:.4}, F₀ = {:.2} ± {:.2}",
                g.k, g.k_stderr, g.f0, g.f0_stderr
            ),
            vec![
                (lo, g.k * (lo - g.f0), f64::NAN),
                (hi, g.k * (hi - g.f0), f64::NAN),
            ],
            Style::Line,
            1,
        ));
    }
    let law_chart = chart(
        &format!("Growth law, MCS {m1} → {m2}"),
        "faces F",
        "dV^(2/3)/dt (sites^(2/3)/MCS)",
        law,
    );
    // MacPherson–Srolovitz on the same pair, from the first snapshot's lattice.
    let data = read_labels3(&root.join("snapshots").join(format!("lattice_{m1}.npy")))?;
    let ms = Labels3::new(shape, &data.ids)
        .and_then(|l| macpherson_srolovitz_fit(&rates, &cell_geometry(l)));
    let last = &tables[tables.len() - 1].1;
    let analysis = json!({
        "snapshots": per_snapshot,
        "growth_exponent": alpha.map(|a| json!({"alpha": a.slope, "alpha_stderr": a.slope_stderr, "r2": a.r2, "n": a.n, "from_mcs": late.first().map(|p| p.0)})),
        "glazier_by_interval": fits,
        "last_interval": {"from": m1, "to": m2, "glazier": glazier, "macpherson_srolovitz": ms,
            "rate_by_faces": rate_by_faces(&rates).iter().map(|&(f, m, se, n)| json!({"faces": f, "rate": m, "stderr": se, "bubbles": n})).collect::<Vec<_>>()},
        "p_faces_last": face_distribution(last, &bubbles_of(last)),
    });
    Ok((
        Figure {
            panels: vec![n_chart, v_chart, f_chart, pf_chart, law_chart],
            columns: 3,
            panel_size: (420, 320),
        },
        analysis,
    ))
}
