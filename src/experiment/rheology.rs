//! The stress–strain curve of steady shear, from the rows measured while the strain rose
//! (phase `shear`): the elastic modulus, the plastic plateau and the yield strain between
//! them, with the T1 rate on the plateau. `summary.json`'s `rheology`.
//!
//! The shear stress along the applied strain is σ = −σxy: the protocol's strain γ moves the
//! bottom row by +height·γ against the top, a displacement gradient ∂uₓ/∂y = −γ, so the wall
//! stress's xy component is negative where the foam resists a positive γ.
//!
//! Rules, applied to the shear rows in order of strain (γ measured from the start of the
//! first shear stage):
//! - modulus G: the least-squares slope of σ against γ through the origin over the rows with
//!   γ ≤ `ELASTIC_SHARE` of the sheared range (at least 3 rows), with its standard error;
//! - plateau σ_p: the mean of σ over the second half of the sheared range, with a standard
//!   error from 4 consecutive blocks (the rows are correlated);
//! - yield strain γ_y = σ_p / G, where the elastic line meets the plateau (the intersection
//!   rule), its error propagated from both;
//! - T1 rate on the plateau: T1 events per MCS over the same rows.

use serde::{Deserialize, Serialize};

use super::Row;
use crate::protocol::Phase;

/// The share of the sheared strain range the elastic fit uses.
pub const ELASTIC_SHARE: f64 = 0.05;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rheology {
    /// Rows measured during steady shear.
    pub rows: usize,
    /// The strain range sheared.
    pub strain_sheared: f64,
    pub modulus: Option<f64>,
    pub modulus_stderr: Option<f64>,
    pub plateau_stress: Option<f64>,
    pub plateau_stress_stderr: Option<f64>,
    pub yield_strain: Option<f64>,
    pub yield_strain_stderr: Option<f64>,
    /// The largest σ and the strain it was reached at.
    pub peak_stress: f64,
    pub strain_at_peak: f64,
    /// T1 events per MCS on the plateau.
    pub t1_per_mcs_plateau: Option<f64>,
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// The stress–strain analysis of `rows`; `None` without at least 6 steady-shear rows.
pub fn rheology(rows: &[Row]) -> Option<Rheology> {
    let start = rows.iter().position(|r| r.phase == Phase::Shear)?;
    // γ and σ from the row before shear began.
    let origin = &rows[start.saturating_sub(1)];
    let shear: Vec<&Row> = rows[start..]
        .iter()
        .filter(|r| r.phase == Phase::Shear && r.stress_xy.is_finite())
        .collect();
    if shear.len() < 6 {
        return None;
    }
    let sign = if shear.last()?.strain >= origin.strain {
        1.0
    } else {
        -1.0
    };
    // Strain and stress along the direction sheared.
    let g: Vec<f64> = shear
        .iter()
        .map(|r| sign * (r.strain - origin.strain))
        .collect();
    let s: Vec<f64> = shear
        .iter()
        .map(|r| -sign * (r.stress_xy - origin.stress_xy))
        .collect();
    let range = g.iter().copied().fold(0.0, f64::max);
    let (peak_at, peak) =
        s.iter().enumerate().fold(
            (0, f64::NEG_INFINITY),
            |b, (i, &v)| if v > b.1 { (i, v) } else { b },
        );
    // Elastic: through the origin, σ = G γ.
    let mut elastic: Vec<usize> = (0..g.len())
        .filter(|&i| g[i] <= ELASTIC_SHARE * range)
        .collect();
    if elastic.len() < 3 {
        elastic = (0..3.min(g.len())).collect();
    }
    let sgg: f64 = elastic.iter().map(|&i| g[i] * g[i]).sum();
    let modulus = (sgg > 0.0).then(|| elastic.iter().map(|&i| g[i] * s[i]).sum::<f64>() / sgg);
    let modulus_stderr = modulus.and_then(|m| {
        let n = elastic.len();
        (n >= 2).then(|| {
            let rss: f64 = elastic.iter().map(|&i| (s[i] - m * g[i]).powi(2)).sum();
            (rss / (n - 1) as f64 / sgg).sqrt()
        })
    });
    // Plateau: the second half of the range, in 4 blocks.
    let late: Vec<usize> = (0..g.len()).filter(|&i| g[i] >= 0.5 * range).collect();
    let (plateau, plateau_se) = if late.len() >= 8 {
        let values: Vec<f64> = late.iter().map(|&i| s[i]).collect();
        let block = values.len() / 4;
        let means: Vec<f64> = (0..4)
            .map(|b| mean(&values[b * block..(b + 1) * block]))
            .collect();
        let m = mean(&values);
        let sd = (means
            .iter()
            .map(|v| (v - mean(&means)).powi(2))
            .sum::<f64>()
            / 3.0)
            .sqrt();
        (Some(m), Some(sd / 2.0))
    } else {
        (None, None)
    };
    let yield_strain = match (plateau, modulus) {
        (Some(p), Some(m)) if m > 0.0 => Some(p / m),
        _ => None,
    };
    let yield_strain_stderr = match (yield_strain, plateau, plateau_se, modulus, modulus_stderr) {
        (Some(y), Some(p), Some(pe), Some(m), Some(me)) if p != 0.0 => {
            Some(y.abs() * ((pe / p).powi(2) + (me / m).powi(2)).sqrt())
        }
        _ => None,
    };
    let t1_per_mcs_plateau = (late.len() >= 2).then(|| {
        let first = late[0];
        let rows_late = &shear[first + 1..];
        let t1: u64 = rows_late.iter().map(|r| r.t1).sum();
        let mcs = shear.last().map_or(0, |r| r.mcs) - shear[first].mcs;
        t1 as f64 / mcs.max(1) as f64
    });
    Some(Rheology {
        rows: shear.len(),
        strain_sheared: range,
        modulus,
        modulus_stderr,
        plateau_stress: plateau,
        plateau_stress_stderr: plateau_se,
        yield_strain,
        yield_strain_stderr,
        peak_stress: peak,
        strain_at_peak: g[peak_at],
        t1_per_mcs_plateau,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(mcs: u64, strain: f64, stress_xy: f64, phase: Phase) -> Row {
        let csv = "mcs,cycle,substep,phase,shear_angle_deg,temperature,cavity_area,eccentricity,cavity_orientation_deg,cavity_x,cavity_y,energy,bubbles_alive,bubbles_fragmented,mean_bubble_area,acceptance,t1\n0,0,0,hold,0,0,0,NaN,NaN,NaN,NaN,0,1,0,1,0,2\n";
        let mut r: Row = csv::Reader::from_reader(csv.as_bytes())
            .deserialize()
            .next()
            .unwrap()
            .unwrap();
        r.mcs = mcs;
        r.strain = strain;
        r.stress_xy = stress_xy;
        r.phase = phase;
        r
    }

    /// An elastic–perfectly plastic curve σ = min(Gγ, σ_p) gives back G, σ_p and γ_y = σ_p/G.
    #[test]
    fn an_elastic_plastic_curve_gives_its_modulus_plateau_and_yield_strain() {
        let (g, sp) = (0.2, 0.03);
        let mut rows = vec![row(0, 0.0, 0.0, Phase::Start)];
        for k in 1..=200u64 {
            let gamma = 0.01 * k as f64;
            // The wall stress's xy component is −σ for a positive strain.
            rows.push(row(k * 10, gamma, -(g * gamma).min(sp), Phase::Shear));
        }
        let r = rheology(&rows).unwrap();
        assert_eq!(r.rows, 200);
        assert!((r.modulus.unwrap() - g).abs() < 1e-12);
        assert!((r.plateau_stress.unwrap() - sp).abs() < 1e-12);
        assert!((r.yield_strain.unwrap() - sp / g).abs() < 1e-9);
        assert!((r.peak_stress - sp).abs() < 1e-12);
        assert!(
            (r.t1_per_mcs_plateau.unwrap() - 0.2).abs() < 0.01,
            "2 T1s per 10 MCS"
        );
        // Sheared the other way, the same numbers.
        for r in rows.iter_mut() {
            r.strain = -r.strain;
            r.stress_xy = -r.stress_xy;
        }
        let back = rheology(&rows).unwrap();
        assert!((back.yield_strain.unwrap() - sp / g).abs() < 1e-9);
        assert!(rheology(&rows[..5]).is_none());
    }
}
