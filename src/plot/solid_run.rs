//! `froth plot` on a 3D run (`foam.depth > 0`, docs/3d.md): every snapshot's slices
//! (`slices_<mcs>.png`/`.svg`) and its animation through depth (`depth_<mcs>.gif`), and the
//! catalogue's figures (`catalogue::solid`: `coarsening3d`) with `analysis3d.json`, the
//! numbers behind them.

use std::path::{Path, PathBuf};

use super::slices::{write_depth_gif, write_slices};
use crate::catalogue::solid::of_run3;
use crate::catalogue::Content;
use crate::config::Config;
use crate::error::{FrothError, Result};
use crate::experiment::foam::snapshot_times;
use crate::io::npy::read_labels3;
use crate::io::{json_bytes, write_atomic};
use crate::lattice::Labels3;

/// Hundredths of a second per frame of the depth animations.
const DEPTH_FRAME_CS: u16 = 8;

/// Writes the 3D run's pictures, figures and analysis into `out`; returns the files written.
pub fn plot_run3(root: &Path, config: &Config, out: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out)
        .map_err(|e| FrothError::io(format!("cannot create {}", out.display()), e))?;
    let shape = config.box3();
    let snaps = root.join("snapshots");
    let times = if snaps.is_dir() {
        snapshot_times(root)?
    } else {
        Vec::new()
    };
    let mut files = Vec::new();
    for &mcs in &times {
        let path = snaps.join(format!("lattice_{mcs}.npy"));
        let data = read_labels3(&path)?;
        let labels = Labels3::new(shape, &data.ids).ok_or_else(|| FrothError::Input {
            path: path.clone(),
            message: format!(
                "shape ({}, {}, {}) is not the config's (D, H, W) = ({}, {}, {})",
                data.depth, data.height, data.width, shape.depth, shape.height, shape.width
            ),
        })?;
        let stem = out.join(format!("slices_{mcs}"));
        write_slices(labels, &stem)?;
        files.extend(["png", "svg"].map(|e| stem.with_extension(e)));
        let gif = out.join(format!("depth_{mcs}.gif"));
        write_depth_gif(labels, DEPTH_FRAME_CS, &gif)?;
        files.push(gif);
    }
    let (catalogue, analysis) = of_run3(root, config)?;
    for entry in &catalogue.figures {
        if let Content::Chart(fig) = &entry.content {
            let stem = out.join(entry.name);
            fig.write(&stem)?;
            write_atomic(&stem.with_extension("csv"), &fig.csv()?)?;
            files.extend(["svg", "png", "csv"].map(|e| stem.with_extension(e)));
        }
    }
    if let Some(analysis) = analysis {
        let path = out.join("analysis3d.json");
        write_atomic(&path, &json_bytes(&analysis)?)?;
        files.push(path);
    }
    Ok(files)
}
