//! The fits recover known constants from synthetic data, within stated standard errors.

use froth::fit::{linear_fit, relaxation_fit, squared_displacement};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// A standard normal deviate (Box–Muller).
fn normal(rng: &mut Xoshiro256PlusPlus) -> f64 {
    let (u, v): (f64, f64) = (rng.random::<f64>().max(1e-300), rng.random());
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

#[test]
fn exact_lines_are_recovered_exactly() {
    let x: Vec<f64> = (0..10).map(f64::from).collect();
    let y: Vec<f64> = x.iter().map(|v| 3.0 - 0.5 * v).collect();
    let f = linear_fit(&x, &y).unwrap();
    assert!((f.slope + 0.5).abs() < 1e-12 && (f.intercept - 3.0).abs() < 1e-12);
    assert!(f.slope_stderr < 1e-12 && (f.r2 - 1.0).abs() < 1e-12);
    assert!(
        linear_fit(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]).is_none(),
        "no spread in x"
    );
    assert!(
        linear_fit(&[1.0, 2.0], &[1.0, 2.0]).is_none(),
        "too few points"
    );
}

#[test]
fn noisy_exponentials_give_tau_within_3_standard_errors_over_seeds() {
    let tau = 5000.0;
    let mut pulls = Vec::new();
    for seed in 0..12 {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let t: Vec<f64> = (0..60).map(|i| 400.0 * i as f64).collect();
        // 5 % multiplicative noise on e.
        let e: Vec<f64> = t
            .iter()
            .map(|&ti| 0.5 * (-ti / tau).exp() * (1.0 + 0.05 * normal(&mut rng)))
            .collect();
        let f = relaxation_fit(&t, &e).unwrap();
        let pull = (f.tau - tau) / f.tau_stderr;
        assert!(
            pull.abs() < 3.0,
            "seed {seed}: τ = {} ± {}",
            f.tau,
            f.tau_stderr
        );
        assert!(f.r2 > 0.9);
        pulls.push(pull);
    }
    // The stated errors are honest: the pulls' spread is about 1.
    let rms = (pulls.iter().map(|p| p * p).sum::<f64>() / pulls.len() as f64).sqrt();
    assert!((0.4..2.0).contains(&rms), "rms pull {rms}");
}

#[test]
fn bad_fits_are_reported() {
    let t: Vec<f64> = (0..20).map(f64::from).collect();
    let growing: Vec<f64> = t.iter().map(|v| 0.1 * (v / 10.0).exp()).collect();
    assert!(
        relaxation_fit(&t, &growing).is_none(),
        "e that grows has no relaxation time"
    );
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    let flat: Vec<f64> = t.iter().map(|_| 0.3 + 0.05 * rng.random::<f64>()).collect();
    if let Some(f) = relaxation_fit(&t, &flat) {
        assert!(
            f.r2 < 0.5 && f.tau_stderr > 0.2 * f.tau,
            "pure noise gives a poor fit: {f:?}"
        );
    }
}

#[test]
fn random_walk_msd_gives_its_diffusion_coefficient() {
    // 2-D walk with Gaussian steps of variance 2·D·dt per axis: MSD = 4·D·t.
    let (d, dt, steps, walkers): (f64, f64, usize, usize) = (0.25, 1.0, 200, 400);
    let mut mean = vec![0.0; steps + 1];
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(42);
    for _ in 0..walkers {
        let mut p = (0.0, 0.0);
        let mut track = vec![p];
        for _ in 0..steps {
            let s = (2.0 * d * dt).sqrt();
            p = (p.0 + s * normal(&mut rng), p.1 + s * normal(&mut rng));
            track.push(p);
        }
        for (m, v) in mean.iter_mut().zip(squared_displacement(&track)) {
            *m += v / walkers as f64;
        }
    }
    let t: Vec<f64> = (0..=steps).map(|i| i as f64 * dt).collect();
    let f = linear_fit(&t, &mean).unwrap();
    let measured = f.slope / 4.0;
    // Ensemble error of the MSD slope over 400 walkers is ~ 5 %.
    assert!(
        (measured - d).abs() < 0.1 * d,
        "D = {measured}, expected {d}"
    );
}

fn window_rules() -> froth::fit::WindowRules {
    froth::fit::WindowRules {
        skip: 800.0,
        noise_floor: 0.03,
        saturation_margin: 0.1,
        smooth: 1600.0,
        min_points: 6,
    }
}

#[test]
fn the_window_skips_the_transient_and_stops_at_saturation() {
    use froth::fit::{choose_window, EndRule};
    // e relaxes to a plateau of 0.1 (a small cavity that saturates), after a transient jump.
    let tau = 3000.0;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(9);
    let t: Vec<f64> = (0..80).map(|i| 400.0 * i as f64).collect();
    let e: Vec<f64> = t
        .iter()
        .map(|&ti| {
            let clean = if ti < 800.0 {
                0.5
            } else {
                0.35 * (-(ti - 800.0) / tau).exp() + 0.1
            };
            clean * (1.0 + 0.02 * normal(&mut rng))
        })
        .collect();
    let w = choose_window(&t, &e, &window_rules()).unwrap();
    assert_eq!(t[w.start], 800.0, "the transient is skipped");
    assert_eq!(w.ended_by, EndRule::Saturation);
    // The plateau starts about where 0.35·exp(−t/τ) falls to a tenth of the plateau.
    assert!(
        (4000.0..16000.0).contains(&t[w.end - 1]),
        "window ends at {}",
        t[w.end - 1]
    );
}

#[test]
fn the_window_stops_at_the_noise_floor_and_the_fit_in_it_finds_tau() {
    use froth::fit::{choose_window, EndRule};
    let tau = 4000.0;
    for seed in 0..6 {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let t: Vec<f64> = (0..100).map(|i| 400.0 * i as f64).collect();
        // Exponential to e ≈ 0.004 at the end, read with an additive noise of 0.01: below
        // ~0.03 the readings are noise.
        let e: Vec<f64> = t
            .iter()
            .map(|&ti| (0.5 * (-ti / tau).exp() + 0.01 * normal(&mut rng).abs()).max(1e-4))
            .collect();
        let w = choose_window(&t, &e, &window_rules()).unwrap();
        assert_eq!(w.ended_by, EndRule::NoiseFloor, "seed {seed}");
        let f = relaxation_fit(&t[w.start..w.end], &e[w.start..w.end]).unwrap();
        // The additive noise biases the last points up a little: 10 % and 4 stated errors.
        assert!(
            (f.tau - tau).abs() < 0.1 * tau + 4.0 * f.tau_stderr,
            "seed {seed}: τ = {} ± {}",
            f.tau,
            f.tau_stderr
        );
    }
}

#[test]
fn a_flat_series_gets_the_full_window() {
    use froth::fit::{choose_window, EndRule};
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(4);
    let t: Vec<f64> = (0..40).map(|i| 400.0 * i as f64).collect();
    let e: Vec<f64> = t
        .iter()
        .map(|_| 0.45 * (1.0 + 0.02 * normal(&mut rng)))
        .collect();
    let w = choose_window(&t, &e, &window_rules()).unwrap();
    assert_eq!((w.start, w.end), (2, 40));
    assert!(matches!(
        w.ended_by,
        EndRule::Full | EndRule::Saturation | EndRule::End
    ));
}

#[test]
fn a_slow_noisy_decay_is_fitted_whole_not_cut_at_a_dip() {
    use froth::fit::{choose_window, EndRule};
    // ln e falls by 0.1 in total, with 4 % noise: well within twice the saturation margin, so
    // an early dip must not close the window.
    for seed in 0..6 {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(100 + seed);
        let t: Vec<f64> = (0..41).map(|i| 400.0 * i as f64).collect();
        let e: Vec<f64> = t
            .iter()
            .map(|&ti| 0.45 * (-ti / 160_000.0).exp() * (1.0 + 0.04 * normal(&mut rng)))
            .collect();
        let w = choose_window(&t, &e, &window_rules()).unwrap();
        assert_eq!(
            (w.start, w.end, w.ended_by),
            (2, 41, EndRule::Full),
            "seed {seed}"
        );
    }
}
