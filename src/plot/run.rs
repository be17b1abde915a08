//! `froth plot DIR`: the figures the catalogue (`catalogue`) lists for a run directory, from
//! its files alone, each chart figure as SVG + PNG + CSV of the plotted numbers, the pictures
//! as PNG panels and a GIF; for a sweep's directory, its `groups` figure.
//!
//! - `timeseries`: ln e with the summary's fit, the cavity's track, its area (a run with a
//!   cavity), the energy, T1s and the shear angle, strain and stress, or acceptance by kind;
//! - `rheology` (sheared runs) and `diffusion` (`msd.csv`): see `catalogue::mechanics`;
//! - `foam` (two snapshots or more): see `catalogue::foam`;
//! - `cell_types` (a typed run): the first, middle and last snapshots coloured by cell type, with
//!   a key naming the types, and `cell_types.gif` through every snapshot;
//! - `sides`: the first, middle and last snapshots coloured by number of sides, with a key,
//!   and `sides.gif` through every snapshot.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use super::chart::Figure;
use super::foam::{write_gif, write_panels, Rgb};
use super::{ensure_font, FAMILY};
use crate::catalogue::foam::three;
use crate::catalogue::sweep::{is_sweep, of_sweep, Groups};
use crate::catalogue::types::CellTypeKey;
use crate::catalogue::{run, Colouring, Content, RunFiles};
use crate::cells::kind;
use crate::config::Config;
use crate::error::{FrothError, Result};
use crate::experiment::foam::{snapshot_lattices, topology_of};
use crate::io::image::render_rgb_with;
use crate::io::npy::Labels;
use crate::io::write_atomic;
use crate::lattice::Grid;

/// Writes the figures of the run (or sweep) in `root` into `out`; returns the files written.
pub fn plot_run(root: &Path, out: &Path) -> Result<Vec<PathBuf>> {
    if root.join("config.toml").is_file() {
        let config = Config::from_file(&root.join("config.toml"))?;
        if config.is_3d() {
            return super::solid_run::plot_run3(root, &config, out);
        }
    }
    if !root.join("config.toml").is_file() && !is_sweep(root) {
        return Err(FrothError::Input {
            path: root.to_path_buf(),
            message: "not a froth run directory (no config.toml) nor a sweep's (no groups.csv)"
                .into(),
        });
    }
    // A run's snapshot lattices are read once, for its foam figure and its pictures alike.
    let (catalogue, read) = if root.join("config.toml").is_file() {
        let files = RunFiles::read(root)?;
        let snapshots = if files.snapshot_mcs.is_empty() {
            Vec::new()
        } else {
            snapshot_lattices(root)?
        };
        (
            run::of_run_with(&files, &snapshots)?,
            Some((files, snapshots)),
        )
    } else {
        (of_sweep(&Groups::read(root)?), None)
    };
    std::fs::create_dir_all(out)
        .map_err(|e| FrothError::io(format!("cannot create {}", out.display()), e))?;
    let mut files = Vec::new();
    let mut figure = |name: &str, fig: &Figure| -> Result<()> {
        let stem = out.join(name);
        fig.write(&stem)?;
        write_atomic(&stem.with_extension("csv"), &fig.csv()?)?;
        for ext in ["svg", "png", "csv"] {
            files.push(stem.with_extension(ext));
        }
        Ok(())
    };
    let mut pictures = Vec::new();
    for entry in &catalogue.figures {
        match &entry.content {
            Content::Chart(fig) => figure(entry.name, fig)?,
            Content::Pictures(colouring) => pictures.push((entry.name, *colouring)),
        }
    }
    if let Some((run_files, _)) = &read {
        // The flow's fields on their boxes, when the run wrote them.
        if let Ok(fields) = crate::experiment::flow::read_flow(root) {
            let stem = out.join("flow_fields");
            super::flow::write_flow_fields(&run_files.config, &fields, &stem)?;
            files.extend(["svg", "png"].map(|e| stem.with_extension(e)));
        }
    }
    if let Some((run_files, snapshots)) = &read {
        for (name, colouring) in pictures {
            match colouring {
                Colouring::Sides => {
                    let config = &run_files.config;
                    let types = run_files.types.as_ref().map(|t| t.cells.as_slice());
                    let draw = |labels: &Labels, scale| sides_picture(config, types, labels, scale);
                    let key = ("Sides", &side_key as &dyn Fn(usize) -> Result<Rgb>);
                    files.extend(snapshot_pictures(snapshots, out, name, &draw, key)?);
                }
                Colouring::Type => {
                    if let Some(types) = &run_files.types {
                        let config = &run_files.config;
                        let draw =
                            |labels: &Labels, scale| type_picture(config, types, labels, scale);
                        let key = |height| type_key(types, height);
                        let key = ("Types", &key as &dyn Fn(usize) -> Result<Rgb>);
                        files.extend(snapshot_pictures(snapshots, out, name, &draw, key)?);
                    }
                }
                // The player's other colourings have no picture file of their own.
                Colouring::Bubble | Colouring::Area => {}
            }
        }
    }
    Ok(files)
}

/// Colours by number of sides: blues below six, a pale neutral at six, reds above (Paul Tol's
/// colour-blind-safe BuRd scheme); bubbles on a wall or the cavity are grey, the cavity dark.
const SIDE_COLOURS: [(&str, [u8; 3]); 7] = [
    ("≤ 3", [33, 102, 172]),
    ("4", [67, 147, 195]),
    ("5", [146, 197, 222]),
    ("6", [247, 247, 247]),
    ("7", [244, 165, 130]),
    ("8", [214, 96, 77]),
    ("≥ 9", [178, 24, 43]),
];
const BOUNDARY_GREY: [u8; 3] = [190, 190, 190];
const CAVITY_DARK: [u8; 3] = [70, 70, 80];

/// The colour of a bulk bubble with `n` sides in the side pictures.
pub fn side_colour(n: u32) -> [u8; 3] {
    SIDE_COLOURS[(n.clamp(3, 9) - 3) as usize].1
}

/// The foam of `labels` coloured by number of sides, `scale` pixels per site (walls between
/// cells drawn dark when `scale` > 1).
pub fn sides_picture(
    config: &Config,
    cell_types: Option<&[u8]>,
    labels: &Labels,
    scale: usize,
) -> Result<Rgb> {
    let (grid, cells, t) = topology_of(config, labels, cell_types)?;
    let bulk: std::collections::HashSet<u32> = t.bulk().into_iter().collect();
    let (width, height, pixels) = render_rgb_with(&grid, scale, &|id| {
        if !kind::is_cell(cells.kind(id)) {
            CAVITY_DARK
        } else if bulk.contains(&id) {
            side_colour(t.sides(id))
        } else {
            BOUNDARY_GREY
        }
    });
    Ok(Rgb {
        width,
        height,
        pixels,
    })
}

/// The foam of `labels` coloured by cell type (`types`: the run's `cell_types.npy`), `scale`
/// pixels per site (walls between cells drawn dark when `scale` > 1).
pub fn type_picture(
    config: &Config,
    types: &CellTypeKey,
    labels: &Labels,
    scale: usize,
) -> Result<Rgb> {
    let top = labels.ids.iter().copied().max().unwrap_or(0);
    types.type_of(top)?;
    let colours = types.colours();
    let mut grid = Grid::new(
        labels.width,
        labels.height,
        1,
        config.model.boundary_y,
        u32::MAX,
        0,
    );
    for y in 0..labels.height {
        grid.row_mut(y)
            .copy_from_slice(&labels.ids[y * labels.width..(y + 1) * labels.width]);
    }
    grid.refresh_ghosts();
    let (width, height, pixels) = render_rgb_with(&grid, scale, &|id| colours[id as usize]);
    Ok(Rgb {
        width,
        height,
        pixels,
    })
}

/// The key of the side colours, as a picture `height` pixels tall.
fn side_key(height: usize) -> Result<Rgb> {
    let mut entries: Vec<(String, [u8; 3])> = SIDE_COLOURS
        .iter()
        .map(|(l, c)| (format!("{l} sides"), *c))
        .collect();
    entries.push(("on a wall or cavity".into(), BOUNDARY_GREY));
    entries.push(("cavity / medium".into(), CAVITY_DARK));
    key_picture(&entries, height)
}

/// The key of the type colours (each type's name, the medium first), `height` pixels tall.
fn type_key(types: &CellTypeKey, height: usize) -> Result<Rgb> {
    key_picture(&types.legend(), height)
}

/// A key of coloured swatches, each with its label, as a picture at least `height` pixels tall.
fn key_picture(entries: &[(String, [u8; 3])], height: usize) -> Result<Rgb> {
    ensure_font();
    let (w, h) = (180usize, height.max(entries.len() * 26 + 20));
    let mut buf = vec![255u8; w * h * 3];
    {
        let root = super::raster::PngBackend::with_buffer(&mut buf, (w as u32, h as u32))
            .into_drawing_area();
        let fail = |e: &dyn std::fmt::Debug| {
            FrothError::io(
                "cannot draw the key",
                std::io::Error::other(format!("{e:?}")),
            )
        };
        for (k, (label, [r, g, b])) in entries.iter().enumerate() {
            let y = 10 + 26 * k as i32;
            root.draw(&Rectangle::new(
                [(8, y), (30, y + 18)],
                RGBColor(*r, *g, *b).filled(),
            ))
            .map_err(|e| fail(&e))?;
            root.draw(&Rectangle::new(
                [(8, y), (30, y + 18)],
                BLACK.stroke_width(1),
            ))
            .map_err(|e| fail(&e))?;
            root.draw(&Text::new(label.as_str(), (36, y + 2), (FAMILY, 13)))
                .map_err(|e| fail(&e))?;
        }
        root.present().map_err(|e| fail(&e))?;
    }
    Ok(Rgb {
        width: w,
        height: h,
        pixels: buf,
    })
}

/// Sites across the window that pictures of a large lattice show.
const WINDOW: usize = 300;

/// The lower left `side` × `side` pixels of `rgb` (the lattice's y = 0 is the picture's
/// bottom row).
fn lower_left(rgb: &Rgb, side: usize) -> Rgb {
    let (w, h) = (side.min(rgb.width), side.min(rgb.height));
    let mut pixels = Vec::with_capacity(w * h * 3);
    for row in rgb.height - h..rgb.height {
        let start = row * rgb.width * 3;
        pixels.extend_from_slice(&rgb.pixels[start..start + w * 3]);
    }
    Rgb {
        width: w,
        height: h,
        pixels,
    }
}

/// A labelled lattice drawn at a scale, in pixels per site.
type Draw<'a> = dyn Fn(&Labels, usize) -> Result<Rgb> + 'a;

/// `<name>.{png,svg}` (three snapshots drawn by `draw`, and the key `key` draws to their
/// height under `key_title`) and `<name>.gif` (every snapshot, or an evenly spaced 200 of them).
fn snapshot_pictures(
    snapshots: &[(u64, Labels)],
    out: &Path,
    name: &str,
    draw: &Draw<'_>,
    (key_title, key): (&str, &dyn Fn(usize) -> Result<Rgb>),
) -> Result<Vec<PathBuf>> {
    let longest = snapshots
        .iter()
        .map(|(_, l)| l.width.max(l.height))
        .max()
        .unwrap_or(1);
    // Two pixels a site or more draws the walls; a lattice over 600 sites wide is shown by a
    // window of WINDOW × WINDOW sites at its lower left corner, two pixels a site.
    let (scale, window) = if longest > 600 {
        (2, Some(WINDOW))
    } else {
        ((600 / longest).clamp(1, 4), None)
    };
    let picture = |labels: &Labels| -> Result<Rgb> {
        let full = draw(labels, scale)?;
        Ok(match window {
            Some(w) => lower_left(&full, w * scale),
            None => full,
        })
    };
    let mut panels = Vec::new();
    for i in three(snapshots.len()) {
        let (mcs, labels) = &snapshots[i];
        let title = match window {
            Some(w) => format!("MCS {mcs} ({w}² of {}×{})", labels.width, labels.height),
            None => format!("MCS {mcs}"),
        };
        panels.push((title, picture(labels)?));
    }
    let key_height = panels.iter().map(|(_, p)| p.height).max().unwrap_or(0);
    panels.push((key_title.into(), key(key_height)?));
    let stem = out.join(name);
    write_panels(&panels, &stem)?;
    let every = snapshots.len().div_ceil(200).max(1);
    let frames = snapshots
        .iter()
        .step_by(every)
        .map(|(_, l)| picture(l))
        .collect::<Result<Vec<_>>>()?;
    let gif = stem.with_extension("gif");
    write_gif(&frames, 25, &gif)?;
    Ok(vec![
        stem.with_extension("png"),
        stem.with_extension("svg"),
        gif,
    ])
}
