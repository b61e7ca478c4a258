//! Order tracking of run-ups and coast-downs through a critical speed: the tracked 1×
//! response tends to the steady unbalance response at first order in the sweep rate, and the
//! peak lags the sweep (above the critical speed on a run-up, below on a coast-down).

use rotordyn::analysis::transient::{
    run_with, summarize, Method, PostOptions, TransientOptions, TransientPost,
};
use rotordyn::analysis::unbalance::{unbalance_response, Probe, Unbalance, UnbalanceOptions};
use rotordyn::assembly::{Rotor, RotorSystem};
use rotordyn::integrate::StepControl;
use rotordyn::integrate::{SdirkOptions, SpeedProfile};
use rotordyn::model::Model;
use rotordyn::units::{rad_s_to_rpm, rpm_to_rad_s};

mod models;

/// Friswell's rotor with 2e4 N·s/m on both bearings, lateral DOFs only (no drive needed).
fn rotor() -> (Model, RotorSystem) {
    let text = models::friswell_damped_text(2e4) + "\n[dofs]\ntorsion = false\naxial = false\n";
    let m = Model::from_toml_str(&text, "friswell_damped.toml").unwrap();
    let s = RotorSystem::assemble(&m).unwrap();
    (m, s)
}

const UNB: Unbalance = Unbalance {
    node: 2,
    magnitude_kg_m: 1e-4,
    phase_deg: 0.0,
};

/// Linear sweep `from` → `to` rpm over `secs` s, node 4 recorded; SDIRK tight enough that
/// its error (2e-5 relative on the tracked peak against DOPRI5 at rtol 1e-10) is negligible
/// beside the sweep's effect (1e-2).
fn sweep(sys: &RotorSystem, from: f64, to: f64, secs: f64) -> TransientPost {
    let opts = TransientOptions {
        speed: SpeedProfile::Linear {
            from: rpm_to_rad_s(from),
            to: rpm_to_rad_s(to),
            duration: secs,
        },
        duration: secs,
        method: Method::Sdirk(SdirkOptions {
            step: StepControl {
                rtol: 1e-7,
                atol: 1e-11,
                atol_v: 1e-8,
                ..Default::default()
            },
            ..Default::default()
        }),
        unbalances: vec![UNB],
        nodes: vec![4],
        ..Default::default()
    };
    let rotor = Rotor::Fe {
        model: Box::new(rotor().0),
        sys: sys.clone(),
    };
    let run = run_with(&rotor, vec![], &opts, &|_| {}).unwrap();
    summarize(&run, &PostOptions::default()).unwrap()
}

/// Largest relative gap |r − r_steady| / |r_steady| of the tracked complex 1× amplitude
/// r = A e^{iφ} of x from the steady response at the same speeds, over the windows whose
/// speed lies in one of `bands` (rpm). (The amplitude alone is a poor measure: the first-order
/// correction of a slow sweep is mostly a phase lag.)
fn gap(sys: &RotorSystem, post: &TransientPost, bands: &[(f64, f64)]) -> f64 {
    let (tx, _) = post.signals[0].order_track.as_ref().unwrap();
    let keep: Vec<usize> = (0..tx.speeds_rad_s.len())
        .filter(|&k| {
            let r = rad_s_to_rpm(tx.speeds_rad_s[k]);
            bands.iter().any(|&(lo, hi)| r > lo && r < hi)
        })
        .collect();
    let steady = unbalance_response(
        sys,
        &UnbalanceOptions {
            unbalances: vec![UNB],
            speeds: keep.iter().map(|&k| tx.speeds_rad_s[k]).collect(),
            probes: vec![Probe {
                node: 4,
                angle_deg: 0.0,
            }],
            shape_speed: None,
        },
    )
    .unwrap();
    let p = &steady.probes[0];
    keep.iter()
        .enumerate()
        .map(|(i, &k)| {
            let (a, ph) = (tx.amplitude_m_0pk[k], tx.phase_deg[k].to_radians());
            let (b, pb) = (p.amplitude_m_0pk[i], p.phase_deg[i].to_radians());
            (a * ph.cos() - b * pb.cos()).hypot(a * ph.sin() - b * pb.sin()) / b
        })
        .fold(0.0, f64::max)
}

#[test]
fn tracked_response_tends_to_the_steady_response_at_first_order_in_the_sweep_rate() {
    let (_, sys) = rotor();
    // Steady peak (the first critical speed with this damping), on a 1-rpm grid.
    let grid: Vec<f64> = (900..=1150).map(|r| rpm_to_rad_s(r as f64)).collect();
    let st = unbalance_response(
        &sys,
        &UnbalanceOptions {
            unbalances: vec![UNB],
            speeds: grid.clone(),
            probes: vec![Probe {
                node: 4,
                angle_deg: 0.0,
            }],
            shape_speed: None,
        },
    )
    .unwrap();
    let a = &st.probes[0].amplitude_m_0pk;
    let k = (0..a.len()).max_by(|&i, &j| a[i].total_cmp(&a[j])).unwrap();
    let critical = rad_s_to_rpm(grid[k]);
    // Away from the start (its transient) and the resonance (where the lag is largest)
    // the gap is O(Ω̇): halving the rate halves it (measured ratios 1.92–2.26 with the
    // second-order term: accepted 2 ± 0.5). At 60 rpm/s it is about 1 % (bound 2 %).
    let bands = [(550.0, 750.0), (1250.0, 1480.0)];
    let mut shifts = vec![];
    for (from, to) in [(300.0, 1500.0), (1500.0, 300.0)] {
        let fast = sweep(&sys, from, to, 10.0);
        let slow = sweep(&sys, from, to, 20.0);
        let bands: Vec<(f64, f64)> = if from < to {
            bands.to_vec()
        } else {
            // A coast-down starts at the top: skip its first 100 rpm instead.
            vec![(320.0, 750.0), (1250.0, 1400.0)]
        };
        for b in &bands {
            let (f, s) = (gap(&sys, &fast, &[*b]), gap(&sys, &slow, &[*b]));
            eprintln!("  band {b:?}: {f:.3e} / {s:.3e} = {:.2}", f / s);
        }
        let (ef, es) = (gap(&sys, &fast, &bands), gap(&sys, &slow, &bands));
        let ratio = ef / es;
        eprintln!("{from} → {to} rpm: gap {ef:.3e} (10 s), {es:.3e} (20 s), ratio {ratio:.2}");
        assert!(es < 0.02, "slow sweep {es}");
        assert!((1.5..2.5).contains(&ratio), "ratio {ratio}");
        let peak = |p: &TransientPost| p.summary.channels[0].tracked_1x.unwrap().x.speed_rpm;
        shifts.push((peak(&fast) - critical, peak(&slow) - critical));
    }
    eprintln!("critical {critical} rpm; peak shifts (10 s, 20 s): {shifts:?}");
    // The peak lags the sweep, less at the slower rate.
    let (up, down) = (shifts[0], shifts[1]);
    assert!(up.0 > up.1 && up.1 > 0.0, "run-up shifts {up:?}");
    assert!(
        down.0 < down.1 && down.1 < 0.0,
        "coast-down shifts {down:?}"
    );
}
