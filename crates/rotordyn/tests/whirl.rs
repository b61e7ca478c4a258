//! Whirl labels: an exactly repeated pair at speed is one forward and one backward mode, a
//! repeated pair at standstill and a torsional mode carry no whirl.

use rotordyn::analysis::modal::{modal, ModalOptions, ModeKind, Whirl};
use rotordyn::analysis::whirl::is_repeated;
use rotordyn::assembly::{Rotor, RotorSystem};
use rotordyn::model::examples;
use rotordyn::units::rpm_to_rad_s;

use faer::c64;

/// Consecutive mode pairs whose eigenvalues are one repeated pair.
fn repeated<T>(modes: &[T], lam: impl Fn(&T) -> (c64, bool)) -> Vec<usize> {
    (0..modes.len().saturating_sub(1))
        .filter(|&i| {
            let ((a, ra), (b, rb)) = (lam(&modes[i]), lam(&modes[i + 1]));
            !ra && !rb && is_repeated(a, b)
        })
        .collect()
}

#[test]
fn a_repeated_pair_of_the_lumped_rotor_at_speed_is_one_forward_and_one_backward_mode() {
    // The case: `rotordyn example brsb`, modal at 3000 rpm, modes 7 and 8 at
    // 3647.68 rad/s were both labelled forward.
    let rotor = Rotor::assemble(&examples::brsb()).unwrap();
    let w = rpm_to_rad_s(3000.0);
    let sys = rotor.bladed_at(w).unwrap().unwrap();
    let r = modal(&sys, &ModalOptions::default().at(w)).unwrap();
    let pairs = repeated(&r.modes, |m| {
        (c64::new(m.eigenvalue_re, m.eigenvalue_im), m.rigid_body)
    });
    assert!(
        !pairs.is_empty(),
        "the example has a repeated pair at 3000 rpm"
    );
    for i in pairs {
        let (a, b) = (&r.modes[i], &r.modes[i + 1]);
        if a.kind == ModeKind::Torsional || a.whirl == Whirl::None {
            continue;
        }
        let mut w = [a.whirl, b.whirl];
        w.sort_by_key(|w| *w as u8);
        assert_eq!(
            w,
            [Whirl::Forward, Whirl::Backward],
            "pair at {} rad/s",
            a.natural_frequency_rad_s
        );
    }
}

#[test]
fn at_standstill_a_repeated_pair_has_no_whirl_and_torsion_never_has() {
    // Friswell 5.9.1 on isotropic bearings: at 0 rpm every bending frequency is a repeated
    // pair (x and y planes alike).
    let sys = RotorSystem::assemble(&examples::friswell_5_9_1(6)).unwrap();
    let r = modal(
        &sys,
        &ModalOptions {
            n_modes: Some(12),
            ..Default::default()
        }
        .at(0.0),
    )
    .unwrap();
    let pairs = repeated(&r.modes, |m| {
        (c64::new(m.eigenvalue_re, m.eigenvalue_im), m.rigid_body)
    });
    assert!(
        pairs.len() >= 2,
        "isotropic rotor at rest has repeated pairs"
    );
    for i in pairs {
        assert_eq!(r.modes[i].whirl, Whirl::None);
        assert_eq!(r.modes[i + 1].whirl, Whirl::None);
    }
    for m in &r.modes {
        if matches!(m.kind, ModeKind::Torsional | ModeKind::Axial) {
            assert_eq!(m.whirl, Whirl::None, "{:?} mode", m.kind);
        }
    }
    // At speed the gyroscopic split separates the pairs: forward and backward as before.
    let r = modal(
        &sys,
        &ModalOptions {
            n_modes: Some(4),
            ..Default::default()
        }
        .at(rpm_to_rad_s(4000.0)),
    )
    .unwrap();
    let w: Vec<Whirl> = r.flexible().map(|m| m.whirl).collect();
    assert!(
        w.contains(&Whirl::Forward) && w.contains(&Whirl::Backward),
        "{w:?}"
    );
}
