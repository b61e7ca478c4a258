//! Friswell et al. (2010) example 5.9.1 against the published frequencies (REFERENCES §2).

use rotordyn::analysis::{campbell, modal, CampbellOptions, ModalOptions, Whirl};
use rotordyn::assembly::RotorSystem;
use rotordyn::model::{examples, Model};
use rotordyn::units::rpm_to_rad_s;

fn lateral(model: &Model, speed: f64, n: usize) -> Vec<(f64, Whirl)> {
    let sys = RotorSystem::assemble(model).unwrap();
    let r = modal(&sys, &ModalOptions::default().at(speed)).unwrap();
    r.flexible()
        .filter(|m| m.kind == rotordyn::analysis::ModeKind::Lateral)
        .take(n)
        .map(|m| (m.natural_frequency_rad_s, m.whirl))
        .collect()
}

/// The book prints 4 significant digits; 0.1 % is the bar and well above rounding
/// (≤ 0.006 % at 86.66).
const TOL: f64 = 1e-3;

#[test]
fn standstill_frequencies() {
    let f = lateral(&examples::friswell_5_9_1(6), 0.0, 6);
    let want = [86.66, 86.66, 274.31, 274.31, 716.79, 716.79];
    for (got, want) in f.iter().zip(want) {
        assert!((got.0 / want - 1.0).abs() < TOL, "{} vs {want}", got.0);
    }
}

#[test]
fn frequencies_and_whirl_at_4000_rpm() {
    let f = lateral(&examples::friswell_5_9_1(6), rpm_to_rad_s(4000.0), 6);
    let want = [
        (85.39, Whirl::Backward),
        (87.80, Whirl::Forward),
        (251.78, Whirl::Backward),
        (294.71, Whirl::Forward),
        (600.18, Whirl::Backward),
        (827.08, Whirl::Forward),
    ];
    for (got, want) in f.iter().zip(want) {
        assert!(
            (got.0 / want.0 - 1.0).abs() < TOL,
            "{} vs {}",
            got.0,
            want.0
        );
        assert_eq!(got.1, want.1, "whirl of the mode at {}", want.0);
    }
}

#[test]
fn native_example_file_equals_builtin() {
    let from_file = Model::from_toml_str(examples::FRISWELL_TOML, "friswell_5_9_1.toml").unwrap();
    let a = lateral(&from_file, 300.0, 6);
    let b = lateral(&examples::friswell_5_9_1(6), 300.0, 6);
    for (x, y) in a.iter().zip(&b) {
        assert!((x.0 - y.0).abs() < 1e-9 * y.0);
    }
}

#[test]
fn campbell_tracks_and_first_critical_speed() {
    let model = examples::friswell_5_9_1(6);
    let sys = RotorSystem::assemble(&model).unwrap();
    let speeds = rotordyn::units::linspace(0.0, rpm_to_rad_s(4000.0), 21);
    let opts = CampbellOptions {
        n_modes: 6,
        ..Default::default()
    };
    let c = campbell(&sys, &opts.over(&speeds), &|_| {}).unwrap();
    // Every track ends on a distinct mode of a direct modal solve at the last speed.
    let direct = modal(&sys, &ModalOptions::default().at(rpm_to_rad_s(4000.0))).unwrap();
    let mut ends: Vec<f64> = c
        .modes
        .iter()
        .map(|m| *m.natural_frequency_rad_s.last().unwrap())
        .collect();
    ends.sort_by(f64::total_cmp);
    ends.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
    assert_eq!(ends.len(), 6, "tracks must not merge: {ends:?}");
    for a in &ends {
        assert!(
            direct
                .flexible()
                .any(|m| (m.natural_frequency_rad_s - a).abs() < 1e-9 * a),
            "{a}"
        );
    }
    // Each lateral track keeps one whirl direction at every speed above zero.
    for m in c
        .modes
        .iter()
        .filter(|m| m.kind == rotordyn::analysis::ModeKind::Lateral)
    {
        assert!(
            m.whirl_at[1..].iter().all(|w| *w == m.whirl),
            "{:?}",
            m.whirl_at
        );
    }
    // A forward critical speed at 1X: the forward frequency there equals the speed.
    let first_fwd = c
        .critical_speeds
        .iter()
        .find(|cs| cs.whirl == Whirl::Forward && cs.order == 1.0)
        .expect("a forward 1X critical speed below 4000 rpm");
    let w = first_fwd.speed_rad_s;
    let at = lateral(&model, w, 2);
    let fwd = at.iter().find(|m| m.1 == Whirl::Forward).unwrap();
    assert!((fwd.0 - w).abs() < 1e-6 * w, "{} vs {w}", fwd.0);
}
