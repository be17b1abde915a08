//! Second moments of a set of unit-square sites: area, centre, eccentricity, orientation.

/// Shape of a set of sites, each a unit square centred on its (unwrapped) coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    pub area: u64,
    pub x: f64,
    pub y: f64,
    /// Eigenvalues of the second-moment tensor per site, `l1 ≥ l2`.
    pub l1: f64,
    pub l2: f64,
    /// 1 − sqrt(l2 / l1) = 1 − minor/major axis.
    pub eccentricity: f64,
    /// Angle of the major axis from +x, degrees in (−90, 90].
    pub orientation_deg: f64,
}

/// Accumulates unwrapped site centres.
#[derive(Debug, Clone, Copy, Default)]
pub struct MomentAccumulator {
    n: u64,
    sx: f64,
    sy: f64,
    sxx: f64,
    syy: f64,
    sxy: f64,
}

impl MomentAccumulator {
    #[inline]
    pub fn add(&mut self, x: f64, y: f64) {
        self.n += 1;
        self.sx += x;
        self.sy += y;
        self.sxx += x * x;
        self.syy += y * y;
        self.sxy += x * y;
    }

    pub fn count(&self) -> u64 {
        self.n
    }

    /// The shape, or `None` for an empty set. Coordinates should be given relative to a nearby
    /// reference point to keep the sums well conditioned.
    pub fn shape(&self) -> Option<Shape> {
        if self.n == 0 {
            return None;
        }
        let n = self.n as f64;
        let (mx, my) = (self.sx / n, self.sy / n);
        // A unit square adds 1/12 to each diagonal moment besides its centre's.
        let ixx = self.sxx / n - mx * mx + 1.0 / 12.0;
        let iyy = self.syy / n - my * my + 1.0 / 12.0;
        let ixy = self.sxy / n - mx * my;
        let (l1, l2, angle) = eigen_sym(ixx, iyy, ixy);
        let eccentricity = if l1 > 0.0 {
            1.0 - (l2.max(0.0) / l1).sqrt()
        } else {
            0.0
        };
        Some(Shape {
            area: self.n,
            x: mx,
            y: my,
            l1,
            l2,
            eccentricity,
            orientation_deg: angle.to_degrees(),
        })
    }
}

/// Eigenvalues `l1 ≥ l2` of [[a, c], [c, b]] and the angle of the first eigenvector.
fn eigen_sym(a: f64, b: f64, c: f64) -> (f64, f64, f64) {
    let mean = 0.5 * (a + b);
    let r = (0.25 * (a - b) * (a - b) + c * c).sqrt();
    let angle = 0.5 * (2.0 * c).atan2(a - b);
    (mean + r, mean - r, angle)
}

/// Shape of explicit site coordinates (integers, not wrapped).
pub fn shape_of_sites(sites: impl IntoIterator<Item = (i64, i64)>) -> Option<Shape> {
    let mut acc = MomentAccumulator::default();
    for (x, y) in sites {
        acc.add(x as f64, y as f64);
    }
    acc.shape()
}
