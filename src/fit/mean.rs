//! A sample's mean and its standard error: what every statistical claim in froth is stated in.

use serde::Serialize;

/// A mean and its standard error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeanSe {
    pub mean: f64,
    /// The sample SD / √n (NaN with fewer than two values).
    pub se: f64,
}

/// The mean of `values` (NaN without any) and its SE, SD/√n with the n − 1 SD.
pub fn mean_se(values: &[f64]) -> MeanSe {
    let n = values.len() as f64;
    if values.is_empty() {
        return MeanSe {
            mean: f64::NAN,
            se: f64::NAN,
        };
    }
    let mean = values.iter().sum::<f64>() / n;
    let se = if values.len() < 2 {
        f64::NAN
    } else {
        (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt()
    };
    MeanSe { mean, se }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_standard_error_of_a_known_sample() {
        // 2, 4, 4, 4, 5, 5, 7, 9: mean 5, sample variance 32/7.
        let m = mean_se(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!(m.mean, 5.0);
        assert!((m.se - (32.0f64 / 7.0 / 8.0).sqrt()).abs() < 1e-15);
        assert!(mean_se(&[3.0]).se.is_nan());
        assert!(mean_se(&[]).mean.is_nan());
    }
}
