//! Signal processing of time histories against signals whose spectra and once-per-revolution
//! samples are known in closed form.

use std::f64::consts::PI;

use rotordyn::analysis::signal::{
    harmonic_fit, peaks, poincare_period, spectrum, waterfall, PoincareSamples, Window,
};

fn tone(n: usize, dt: f64, parts: &[(f64, f64, f64)], mean: f64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            mean + parts
                .iter()
                .map(|&(a, f, p)| a * (2.0 * PI * f * t + p).cos())
                .sum::<f64>()
        })
        .collect()
}

#[test]
fn bin_centred_tone_reads_its_exact_zero_to_peak_amplitude() {
    // 1024 samples at 1024 Hz: 1 Hz bins, 50 Hz on a bin. With the periodic Hann window a
    // bin-centred tone occupies only bins k and k ± 1 (and its image N − k ± 1), so the
    // bin reads A·(N/4)/(N/2)·2 = A exactly: round-off only (1e-12 relative).
    let (n, dt, a) = (1024, 1.0 / 1024.0, 2.5e-5);
    let x = tone(n, dt, &[(a, 50.0, 0.7)], 1e-4);
    for w in [Window::Hann, Window::Rectangular] {
        let s = spectrum(&x, dt, w).unwrap();
        assert!((s.resolution_hz - 1.0).abs() < 1e-12);
        assert!((s.frequencies_hz[50] - 50.0).abs() < 1e-12);
        assert!((s.amplitude_0pk[50] / a - 1.0).abs() < 1e-12, "{w:?}");
        assert!((s.mean - 1e-4).abs() < 1e-15);
        let p = peaks(&s, 5, 1e-3);
        assert_eq!(p.len(), 1, "{w:?}: {p:?}");
        assert!((p[0].frequency_hz - 50.0).abs() < 1e-9);
        assert!((p[0].amplitude_0pk / a - 1.0).abs() < 1e-9);
    }
}

#[test]
fn off_bin_tone_within_the_scalloping_loss_and_refined_by_interpolation() {
    // Raw bin amplitude: between the Hann scalloping loss at half a bin, sinc(½)/(1 − ¼) =
    // 0.8488, and 1. The interpolated peak uses the exact long-record main-lobe shape; what
    // it neglects is the image tone's leakage (~100 bins away, Hann ∝ 1/(πd³): 3e-7) and the
    // Dirichlet-vs-sinc difference (πδ/N)²/6 ≤ 4e-7 for N = 1024 (measured: 7e-8 of A,
    // 5e-7 of a bin), so 1e-6 of A and 1e-5 of a bin.
    let (n, dt, a) = (1024, 1.0 / 1024.0, 1.0);
    let floor = Window::Hann.scalloping(0.5);
    assert!((floor - 0.848826).abs() < 1e-6);
    for delta in [0.1, 0.25, 0.37, 0.5, 0.63, 0.9] {
        let f = 50.0 + delta;
        let s = spectrum(&tone(n, dt, &[(a, f, 0.3)], 0.0), dt, Window::Hann).unwrap();
        let raw = s.amplitude_0pk[50].max(s.amplitude_0pk[51]);
        assert!(
            raw >= floor * (1.0 - 1e-3) && raw <= 1.0 + 1e-9,
            "δ={delta}: {raw}"
        );
        let p = peaks(&s, 3, 1e-3);
        assert_eq!(p.len(), 1, "δ={delta}: {p:?}");
        assert!(
            (p[0].frequency_hz - f).abs() < 1e-5,
            "δ={delta}: {:?}",
            p[0]
        );
        assert!(
            (p[0].amplitude_0pk - a).abs() < 1e-6,
            "δ={delta}: {:?}",
            p[0]
        );
    }
}

#[test]
fn two_tones_are_separated() {
    // 50 Hz (1.0) and 73.6 Hz (0.3), 24 bins apart: each peak is refined as a single tone;
    // the other's Hann leakage at 24 bins is ~ 1/(π·24³) ≈ 2e-5 of the larger amplitude,
    // i.e. up to 1e-4 of the smaller one's bins, which shifts the neighbour ratio and the
    // refined peak by that order: 1e-3 of a bin and 2e-4 in amplitude.
    let (n, dt) = (1024, 1.0 / 1024.0);
    let x = tone(n, dt, &[(1.0, 50.0, 0.0), (0.3, 73.6, 1.0)], 0.5);
    let s = spectrum(&x, dt, Window::Hann).unwrap();
    let p = peaks(&s, 5, 0.01);
    assert_eq!(p.len(), 2, "{p:?}");
    assert!((p[0].frequency_hz - 50.0).abs() < 1e-3 && (p[0].amplitude_0pk - 1.0).abs() < 2e-4);
    assert!((p[1].frequency_hz - 73.6).abs() < 1e-3 && (p[1].amplitude_0pk - 0.3).abs() < 2e-4);
}

/// Forward circular orbit of radius `a` at speed `w` plus a half-speed part of radius `b`,
/// sampled `per_rev` times per revolution over `revs` revolutions.
fn orbit(
    a: f64,
    b: f64,
    w: f64,
    per_rev: f64,
    revs: f64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let dt = 2.0 * PI / w / per_rev;
    let n = (revs * per_rev) as usize;
    let t: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
    let angle: Vec<f64> = t.iter().map(|t| w * t).collect();
    let x = t
        .iter()
        .map(|t| a * (w * t + 0.4).cos() + b * (0.5 * w * t + 0.2).cos())
        .collect();
    let y = t
        .iter()
        .map(|t| a * (w * t + 0.4).sin() + b * (0.5 * w * t + 0.2).sin())
        .collect();
    (t, angle, x, y)
}

#[test]
fn poincare_of_a_synchronous_orbit_is_one_point() {
    // 37.3 samples per revolution (not a whole number: samples never fall on the crossings).
    // Cubic Lagrange interpolation error ≤ (9/16)/4! · (Ωh)⁴ · A = 0.0234 · (2π/37.3)⁴ · A
    // = 1.9e-5 A; the tolerance is 3e-5 A.
    let a = 1e-4;
    let (t, angle, x, y) = orbit(a, 0.0, 400.0, 37.3, 60.0);
    let p = PoincareSamples::sample(&t, &angle, &[&x, &y], 0.0).unwrap();
    assert_eq!(p.len(), 60);
    let tol = 3e-5 * a;
    for k in 0..p.len() {
        assert!((p.values[0][k] - a * 0.4f64.cos()).abs() < tol);
        assert!((p.values[1][k] - a * 0.4f64.sin()).abs() < tol);
        // Samples are one period apart.
        assert!((p.times_s[k] - k as f64 * 2.0 * PI / 400.0).abs() < 1e-12);
    }
    assert_eq!(poincare_period(&p.values, 2.0 * tol, 8), Some(1));
}

#[test]
fn poincare_of_a_period_two_orbit_is_two_points() {
    // x + iy = A e^{i(η + 0.4)} + B e^{i(η/2 + 0.2)}: at η = 2πk the half-speed part flips sign
    // every revolution: two points A e^{0.4i} ± B e^{0.2i}. Interpolation error as above with
    // the largest amplitude: (A + B)·1.9e-5.
    let (a, b) = (1e-4, 3e-5);
    let (t, angle, x, y) = orbit(a, b, 400.0, 37.3, 60.0);
    let p = PoincareSamples::sample(&t, &angle, &[&x, &y], 0.0).unwrap();
    let tol = 3e-5 * (a + b);
    for k in 0..p.len() {
        let s = if k % 2 == 0 { 1.0 } else { -1.0 };
        assert!((p.values[0][k] - (a * 0.4f64.cos() + s * b * 0.2f64.cos())).abs() < tol);
        assert!((p.values[1][k] - (a * 0.4f64.sin() + s * b * 0.2f64.sin())).abs() < tol);
    }
    assert_eq!(poincare_period(&p.values, 2.0 * tol, 8), Some(2));
    // A quasi-periodic orbit (irrational speed ratio) repeats with no short period.
    let dt = t[1];
    let xq: Vec<f64> = t
        .iter()
        .map(|t| a * (400.0 * t).cos() + b * (400.0 * 0.5f64.sqrt() * t).cos())
        .collect();
    let q = PoincareSamples::sample(&t, &angle, &[&xq], 0.0).unwrap();
    assert!(dt > 0.0 && poincare_period(&q.values, 2.0 * tol, 8).is_none());
}

#[test]
fn synchronous_fit_reads_the_linear_amplitude_and_phase() {
    // Least squares on [1, cos η, sin η] over a whole record: exact for a tone plus constant,
    // the half-speed part is orthogonal over whole pairs of revolutions (60 revolutions), and
    // the fit leaves only round-off (1e-9 relative).
    let (a, b) = (1e-4, 3e-5);
    let (_, angle, x, _) = orbit(a, b, 400.0, 40.0, 60.0);
    let h = harmonic_fit(&angle, &x).unwrap();
    assert!((h.amplitude_0pk / a - 1.0).abs() < 1e-9, "{h:?}");
    assert!((h.phase_rad - 0.4).abs() < 1e-9);
}

#[test]
fn waterfall_of_a_chirp_follows_the_chirp() {
    // f(t) = 20 + 10 t Hz over 10 s at 1 kHz; segments of 256 samples (3.9 Hz bins) sweep
    // 2.6 Hz (0.66 bin) each. A linear chirp under a symmetric window has a magnitude
    // spectrum symmetric about the centre frequency f(t_c), and the interpolation formula is
    // odd about a symmetric lobe, so the refined peak sits at f(t_c) up to the image tone's
    // leakage (≥ 10 bins away at 20 Hz: 1/(π·10³) = 3e-4 of the amplitude) and the lobe
    // being wider than a pure tone's (measured 0.006 bin): 0.05 bin.
    let (fs, dur) = (1000.0, 10.0);
    let n = (fs * dur) as usize;
    let t: Vec<f64> = (0..n).map(|i| i as f64 / fs).collect();
    let x: Vec<f64> = t
        .iter()
        .map(|t| 2e-5 * (2.0 * PI * (20.0 * t + 5.0 * t * t)).sin())
        .collect();
    let speed: Vec<f64> = t.iter().map(|t| 2.0 * PI * (20.0 + 10.0 * t)).collect();
    let w = waterfall(&t, &x, &speed, 256, 0.5, Window::Hann).unwrap();
    assert!(w.times_s.len() > 70, "{}", w.times_s.len());
    let df = w.resolution_hz;
    assert!((df - 1000.0 / 256.0).abs() < 1e-9);
    for (i, row) in w.amplitude_0pk.iter().enumerate() {
        let fc = 20.0 + 10.0 * w.times_s[i];
        // The mean speed over a segment of a linear ramp is the speed at its centre.
        assert!((w.speeds_rad_s[i] / (2.0 * PI) - fc).abs() < 1e-6);
        let s = rotordyn::analysis::signal::Spectrum {
            frequencies_hz: w.frequencies_hz.clone(),
            amplitude_0pk: row.clone(),
            mean: 0.0,
            resolution_hz: df,
            window: w.window,
        };
        let p = peaks(&s, 1, 0.0);
        assert!(
            (p[0].frequency_hz - fc).abs() < 0.05 * df,
            "segment {i}: {:?} vs {fc}",
            p[0]
        );
        // The sweep spreads the tone: its peak reads no less than a tone a third of a bin off
        // (the sweep's half-width), W(⅓) = 0.935, and no more than A (measured 0.997 A).
        let r = p[0].amplitude_0pk / 2e-5;
        assert!(
            r > Window::Hann.scalloping(1.0 / 3.0) && r < 1.0 + 1e-6,
            "segment {i}: {r}"
        );
    }
}

#[test]
fn bad_records_are_errors() {
    assert!(spectrum(&[1.0, 2.0], 0.1, Window::Hann).is_err());
    assert!(spectrum(&[1.0; 16], 0.0, Window::Hann).is_err());
    assert!(spectrum(&[1.0, f64::NAN, 0.0, 1.0], 0.1, Window::Hann).is_err());
    let t = [0.0, 0.1, 0.2, 0.3, 0.4];
    assert!(waterfall(&t, &[0.0; 5], &[0.0; 5], 8, 0.5, Window::Hann).is_err());
    assert!(waterfall(&t, &[0.0; 5], &[0.0; 5], 4, 1.0, Window::Hann).is_err());
    assert!(PoincareSamples::sample(&t, &[0.0; 4], &[], 0.0).is_err());
}
