//! Figure 1: one shear cycle of the foam, as panels at the four positions and an animated GIF.

use std::path::Path;

use super::figures::stem;
use crate::config::Config;
use crate::error::Result;
use crate::experiment::Experiment;
use crate::io::image::render_rgb;
use crate::plot::foam::{write_gif, write_panels, Rgb};

fn frame(sim: &crate::Simulation, scale: usize) -> Rgb {
    let (width, height, pixels) = render_rgb(&sim.grid, &sim.cells, scale);
    Rgb {
        width,
        height,
        pixels,
    }
}

/// Runs the first cycle of `config` and writes the panels (start, then the end of each
/// sub-step: +θ, 0, −θ, 0), the GIF and a CSV of e along the cycle into `dir`.
pub fn draw(config: &Config, dir: &Path, scale: usize) -> Result<()> {
    let mut exp = Experiment::new(config)?;
    let theta = config.protocol.max_angle_deg;
    let mut panels = vec![("start, 0°".to_string(), frame(&exp.sim, scale))];
    let mut frames = vec![frame(&exp.sim, scale)];
    let every = (config.protocol.hot_mcs + config.protocol.cold_mcs)
        .div_ceil(10)
        .max(1);
    for (k, name) in [
        format!("+{theta}°"),
        "0°".into(),
        format!("−{theta}°"),
        "0°, cycle done".into(),
    ]
    .into_iter()
    .enumerate()
    {
        exp.step_observed(every, &mut |sim, _| frames.push(frame(sim, scale)));
        panels.push((
            format!("sub-step {}: {name}", k + 1),
            frame(&exp.sim, scale),
        ));
    }
    let stem_path = dir.join(stem(1));
    write_panels(&panels, &stem_path)?;
    write_gif(&frames, 12, &stem_path.with_extension("gif"))?;
    let mut csv = String::from("substep,mcs,shear_angle_deg,eccentricity,t1\n");
    for r in &exp.rows {
        csv.push_str(&format!(
            "{},{},{},{},{}\n",
            r.substep, r.mcs, r.shear_angle_deg, r.eccentricity, r.t1
        ));
    }
    crate::io::write_atomic(&stem_path.with_extension("csv"), csv.as_bytes())
}
