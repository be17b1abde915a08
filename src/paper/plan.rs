//! The runs behind the study's figures: which grid points, at which scale.

use crate::config::{CavityShape, Config};

/// Size and length of everything `froth paper` runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Scale {
    pub name: &'static str,
    pub bubbles: usize,
    /// The study's 63- and 99-site bubbles (or smaller ones in the same ratio for `--quick`).
    pub area_small: u32,
    pub area_large: u32,
    pub cycles: u64,
    pub hot_mcs: u64,
    pub cold_mcs: u64,
    pub replicates: usize,
    pub ratios: [f64; 4],
    pub angles: [f64; 3],
    /// Angles of the shear-only control (T = 0), up to the study's 30°.
    pub shear_only_angles: [f64; 4],
    /// Temperatures of the calibration scan (the default's is added).
    pub calibration_temperatures: Vec<f64>,
    /// Seeds per point at each neighbour of the defaults in the regime map (robustness).
    pub neighbour_replicates: usize,
    /// The regime map's temperature step and stiffness values: a neighbour is one step away.
    pub temperature_step: f64,
    pub lambdas: Vec<f64>,
}

impl Scale {
    /// The study: 20×20 bubbles of 63 and 99 sites, 100 + 100 MCS per sub-step; 40 cycles and
    /// 12 seeds per point, since at 20 cycles × 6 seeds two full runs on different streams
    /// disagreed on three of the report's verdicts.
    pub fn full() -> Self {
        Self {
            name: "full",
            bubbles: 20,
            area_small: 63,
            area_large: 99,
            cycles: 40,
            hot_mcs: 100,
            cold_mcs: 100,
            replicates: 12,
            ratios: [1.0, 6.0, 24.0, 35.0],
            angles: [9.0, 18.0, 27.0],
            shear_only_angles: [9.0, 18.0, 27.0, 30.0],
            calibration_temperatures: vec![0.5, 1.0, 2.5],
            neighbour_replicates: 4,
            temperature_step: 0.5,
            lambdas: vec![0.25, 0.5, 1.0, 2.0, 4.0],
        }
    }

    /// Everything, smaller and shorter: a check that the pipeline works, not physics.
    pub fn quick() -> Self {
        Self {
            name: "quick",
            bubbles: 12,
            area_small: 36,
            area_large: 56,
            cycles: 6,
            hot_mcs: 40,
            cold_mcs: 40,
            replicates: 2,
            ratios: [1.0, 6.0, 24.0, 35.0],
            angles: [9.0, 18.0, 27.0],
            shear_only_angles: [9.0, 18.0, 27.0, 30.0],
            calibration_temperatures: vec![1.0],
            neighbour_replicates: 2,
            temperature_step: 0.5,
            lambdas: vec![0.25, 0.5, 1.0, 2.0, 4.0],
        }
    }

    /// The largest cavity (the study's 35 bubble areas): the one run at every angle, with
    /// both bubble sizes, in the controls and in the calibration.
    pub fn largest_ratio(&self) -> f64 {
        self.ratios[3]
    }

    /// The smallest cavity of the size scan.
    pub fn smallest_ratio(&self) -> f64 {
        self.ratios[0]
    }

    /// The smallest angle: the size scan's.
    pub fn smallest_angle(&self) -> f64 {
        self.angles[0]
    }

    /// The largest angle: the controls' and the calibration's.
    pub fn largest_angle(&self) -> f64 {
        self.angles[2]
    }
}

/// One grid point of the paper's runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    pub shape: CavityShape,
    pub ratio: f64,
    pub large_bubbles: bool,
    pub angle: f64,
    pub temperature: f64,
    /// The variant that holds the cavity at its initial area (λ_cavity = λ_bubble) instead of
    /// the study's free cavity (λ_cavity = 0).
    pub hold_cavity: bool,
}

impl Point {
    pub fn label(&self) -> String {
        let shape = match self.shape {
            CavityShape::Ellipse => "ellipse",
            CavityShape::Rectangle => "rectangle",
        };
        format!(
            "{shape} ratio {} bubbles {} θ {}° T {}{}",
            self.ratio,
            if self.large_bubbles { "large" } else { "small" },
            self.angle,
            self.temperature,
            if self.hold_cavity { " held cavity" } else { "" }
        )
    }

    pub fn config(&self, scale: &Scale, base: &Config) -> Config {
        let mut c = base.clone();
        c.foam.bubbles_x = scale.bubbles;
        c.foam.bubbles_y = scale.bubbles;
        c.foam.bubble_area = if self.large_bubbles {
            scale.area_large
        } else {
            scale.area_small
        };
        c.cavity.shape = self.shape;
        c.cavity.area_ratio = self.ratio;
        c.protocol.max_angle_deg = self.angle;
        c.protocol.temperature = self.temperature;
        c.protocol.cycles = scale.cycles;
        c.protocol.hot_mcs = scale.hot_mcs;
        c.protocol.cold_mcs = scale.cold_mcs;
        c.output.snapshot_every = 0;
        if self.hold_cavity {
            c.model.lambda_cavity = c.model.lambda_bubble;
        }
        c
    }
}

/// Every point the figures need, each once: the default temperature `t` for the sheared runs.
pub fn points(scale: &Scale, t: f64) -> Vec<Point> {
    let big_ratio = scale.largest_ratio();
    let p = |shape, ratio, large_bubbles, angle, temperature| Point {
        shape,
        ratio,
        large_bubbles,
        angle,
        temperature,
        hold_cavity: false,
    };
    let mut v = Vec::new();
    for &a in &scale.angles {
        v.push(p(CavityShape::Ellipse, big_ratio, false, a, t));
        v.push(p(CavityShape::Rectangle, big_ratio, false, a, t));
        v.push(p(CavityShape::Ellipse, big_ratio, true, a, t));
    }
    for &r in &scale.ratios[..3] {
        v.push(p(CavityShape::Ellipse, r, false, scale.smallest_angle(), t));
    }
    // Controls: thermal only, shear only (T = 0), neither.
    v.push(p(CavityShape::Ellipse, big_ratio, false, 0.0, t));
    for &a in &scale.shear_only_angles {
        v.push(p(CavityShape::Ellipse, big_ratio, false, a, 0.0));
    }
    v.push(p(CavityShape::Ellipse, big_ratio, false, 0.0, 0.0));
    // Claims 5a and 5b again with the cavity held at its initial area.
    for &r in &scale.ratios {
        v.push(Point {
            hold_cavity: true,
            ..p(CavityShape::Ellipse, r, false, scale.smallest_angle(), t)
        });
    }
    // Calibration: the rounding against temperature, without and with shear.
    for &temp in &scale.calibration_temperatures {
        v.push(p(CavityShape::Ellipse, big_ratio, false, 0.0, temp));
        v.push(p(
            CavityShape::Ellipse,
            big_ratio,
            false,
            scale.smallest_angle(),
            temp,
        ));
        v.push(p(
            CavityShape::Ellipse,
            big_ratio,
            false,
            scale.largest_angle(),
            temp,
        ));
    }
    let mut unique: Vec<Point> = Vec::new();
    for q in v {
        if !unique.contains(&q) {
            unique.push(q);
        }
    }
    unique
}

/// The points the claims need (every point but the calibration scan; the held-cavity variant
/// last): what is run at each neighbour of the defaults to test the verdicts' robustness.
pub fn claim_points(scale: &Scale, t: f64) -> Vec<Point> {
    let calibration = |p: &Point| p.temperature != t && p.temperature != 0.0;
    points(scale, t)
        .into_iter()
        .filter(|p| !calibration(p))
        .collect()
}

/// The neighbours of (t, λ) in the regime map: one temperature step and one stiffness step
/// each way, where they exist (half a step down in T where a whole one would reach 0), as
/// (label, T, λ).
pub fn neighbours(scale: &Scale, t: f64, lambda: f64) -> Vec<(String, f64, f64)> {
    let mut v = Vec::new();
    // Below, a full step would reach T = 0 (the shear-only control): half a step then.
    let below = if t - scale.temperature_step > 0.0 {
        t - scale.temperature_step
    } else {
        t / 2.0
    };
    for tn in [below, t + scale.temperature_step] {
        if tn > 0.0 {
            v.push((format!("T {tn}"), tn, lambda));
        }
    }
    if let Some(i) = scale.lambdas.iter().position(|&l| l == lambda) {
        if i > 0 {
            let l = scale.lambdas[i - 1];
            v.push((format!("λ {l}"), t, l));
        }
        if let Some(&l) = scale.lambdas.get(i + 1) {
            v.push((format!("λ {l}"), t, l));
        }
    }
    v
}
