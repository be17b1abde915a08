//! Rasterised cavity shapes, centred in the lattice.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CavityShape {
    Ellipse,
    Rectangle,
}

/// A cavity outline in lattice units: sites whose centre `(x + ½, y + ½)` lies inside belong to it.
#[derive(Debug, Clone, Copy)]
pub struct CavityOutline {
    pub shape: CavityShape,
    pub cx: f64,
    pub cy: f64,
    /// Major and minor extents: semi-axes for an ellipse, full sides for a rectangle.
    pub major: f64,
    pub minor: f64,
    pub angle_rad: f64,
    /// Integer-aligned rectangle: `x0..x0+nx`, `y0..y0+ny` (exact w×h sites).
    pub aligned: Option<(usize, usize, usize, usize)>,
}

impl CavityOutline {
    /// A cavity of `area` sites, `aspect` = major/minor, centred in a `width × height` lattice.
    pub fn new(
        shape: CavityShape,
        area: f64,
        aspect: f64,
        angle_deg: f64,
        width: usize,
        height: usize,
    ) -> Self {
        let (cx, cy) = (width as f64 / 2.0, height as f64 / 2.0);
        let angle_rad = angle_deg.to_radians();
        match shape {
            CavityShape::Ellipse => {
                let major = (area * aspect / std::f64::consts::PI).sqrt();
                Self {
                    shape,
                    cx,
                    cy,
                    major,
                    minor: major / aspect,
                    angle_rad,
                    aligned: None,
                }
            }
            CavityShape::Rectangle => {
                let major = (area * aspect).sqrt();
                let minor = major / aspect;
                let quarter_turns = angle_deg / 90.0;
                let aligned = if (quarter_turns - quarter_turns.round()).abs() < 1e-12 {
                    let long = major.round().max(1.0) as usize;
                    let short = (area / long as f64).round().max(1.0) as usize;
                    let (nx, ny) = if (quarter_turns.round() as i64).rem_euclid(2) == 0 {
                        (long, short)
                    } else {
                        (short, long)
                    };
                    let x0 = width.saturating_sub(nx) / 2;
                    let y0 = height.saturating_sub(ny) / 2;
                    Some((x0, nx, y0, ny))
                } else {
                    None
                };
                Self {
                    shape,
                    cx,
                    cy,
                    major,
                    minor,
                    angle_rad,
                    aligned,
                }
            }
        }
    }

    /// Normalised radius of a point: < 1 inside, 1 on the outline.
    pub fn radius(&self, px: f64, py: f64) -> f64 {
        let (dx, dy) = (px - self.cx, py - self.cy);
        let (s, c) = self.angle_rad.sin_cos();
        let u = dx * c + dy * s;
        let v = -dx * s + dy * c;
        match self.shape {
            CavityShape::Ellipse => ((u / self.major).powi(2) + (v / self.minor).powi(2)).sqrt(),
            CavityShape::Rectangle => (2.0 * u.abs() / self.major).max(2.0 * v.abs() / self.minor),
        }
    }

    /// Whether site `(x, y)` belongs to the cavity.
    pub fn contains(&self, x: usize, y: usize) -> bool {
        if let Some((x0, nx, y0, ny)) = self.aligned {
            return (x0..x0 + nx).contains(&x) && (y0..y0 + ny).contains(&y);
        }
        self.radius(x as f64 + 0.5, y as f64 + 0.5) <= 1.0
    }

    /// Half-extents of the bounding box along x and y.
    pub fn half_extents(&self) -> (f64, f64) {
        if let Some((_, nx, _, ny)) = self.aligned {
            return (nx as f64 / 2.0, ny as f64 / 2.0);
        }
        let (s, c) = self.angle_rad.sin_cos();
        match self.shape {
            CavityShape::Ellipse => (
                ((self.major * c).powi(2) + (self.minor * s).powi(2)).sqrt(),
                ((self.major * s).powi(2) + (self.minor * c).powi(2)).sqrt(),
            ),
            CavityShape::Rectangle => (
                0.5 * (self.major * c.abs() + self.minor * s.abs()),
                0.5 * (self.major * s.abs() + self.minor * c.abs()),
            ),
        }
    }
}

/// The cavity mask of a `width × height` lattice, row-major `[y][x]`.
pub fn rasterise(outline: &CavityOutline, width: usize, height: usize) -> Vec<bool> {
    let mut mask = vec![false; width * height];
    for y in 0..height {
        for x in 0..width {
            mask[y * width + x] = outline.contains(x, y);
        }
    }
    mask
}
