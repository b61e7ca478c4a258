//! Campbell diagram, one engine for every rotor form. A rotor with blade stages: tracking
//! through the veering of the brsb example (continuity, labels, adaptive subdivision) and
//! critical speeds (refined crossings checked by independent modal solves, and against the
//! plain rotor's with light blades). A finite-element rotor: the subdivision it gains, and
//! the option checks.

use rotordyn::analysis::campbell::{
    campbell, BladeCrossing, BladeTrack, CampbellOptions, CampbellResult, CriticalSpeed, Track,
};
use rotordyn::analysis::modal::{modal, Frame, ModalOptions};
use rotordyn::analysis::ModeKind;
use rotordyn::assembly::bladed::BladedSystem;
use rotordyn::assembly::{Rotor, RotorSystem};
use rotordyn::model::{examples, Model};
use rotordyn::units::{linspace, rpm_to_rad_s};

fn brsb() -> BladedSystem {
    BladedSystem::from_lumped(examples::brsb().lumped.as_ref().unwrap()).unwrap()
}

fn run(sys: &BladedSystem, speeds: &[f64], opts: &CampbellOptions) -> CampbellResult {
    campbell(sys, &opts.over(speeds), &|_| {}).unwrap()
}

/// The blade view of a track of a bladed rotor.
fn bt(t: &Track) -> &BladeTrack {
    t.blades.as_ref().expect("a bladed track")
}

/// The blade view of a crossing of a bladed rotor.
fn bx(c: &CriticalSpeed) -> &BladeCrossing {
    c.blades.as_ref().expect("a bladed crossing")
}

fn opts(n: usize, orders: &[f64]) -> CampbellOptions {
    CampbellOptions {
        n_modes: n,
        orders: orders.to_vec(),
        ..Default::default()
    }
}

/// Asserts that the tracks of `coarse` (a grid whose speeds are all in `fine`'s) have at
/// each of its speeds the frequency of the same track of `fine`.
fn same_tracks_at_the_coarse_speeds(fine: &CampbellResult, coarse: &CampbellResult) {
    for (t, (a, b)) in fine.modes.iter().zip(&coarse.modes).enumerate() {
        for (i, &w) in coarse.speeds_rad_s.iter().enumerate() {
            let j = fine
                .speeds_rad_s
                .iter()
                .position(|&x| (x - w).abs() < 1e-9 * w.max(1.0))
                .unwrap();
            let (x, y) = (a.damped_frequency_rad_s[j], b.damped_frequency_rad_s[i]);
            // The same modal solve at the same speed: equal unless the tracks differ.
            assert!((x - y).abs() <= 1e-9 * x, "track {t} at {w}: {x} vs {y}");
        }
    }
}

#[test]
fn tracks_stay_continuous_and_keep_their_labels_through_the_brsb_veering() {
    let sys = brsb();
    let speeds = linspace(0.0, rpm_to_rad_s(12000.0), 61);
    let c = run(&sys, &speeds, &opts(12, &[1.0]));
    let dw = speeds[1] - speeds[0];
    for (t, tr) in c.modes.iter().enumerate() {
        for i in 1..speeds.len() {
            let (a, b) = (
                tr.damped_frequency_rad_s[i - 1],
                tr.damped_frequency_rad_s[i],
            );
            // In one frame the uncoupled families change with slopes within ±(1 + s): blade
            // stiffening s = dω/dΩ < 1 here (measured ≤ 0.6), rotor modes seen from the other
            // frame ±1 (the lumped rotor has no gyroscopics); veering branches interpolate
            // between them. 2ΔΩ (6.7 Hz per 200 rpm) is far below the jumps of a swap at the
            // veering (≈ 47 Hz) or of a frame change (Ω ≈ 133 Hz at 8000 rpm).
            assert!(
                (b - a).abs() <= 2.0 * dw,
                "track {t} jumps {a} → {b} rad/s at {} rad/s",
                speeds[i]
            );
            // Labels change only gradually: a nodal diameter stays, and a mode goes from
            // blade to lateral (or back) only through `coupled`.
            if let (Some(x), Some(y)) =
                (bt(tr).nodal_diameter_at[i - 1], bt(tr).nodal_diameter_at[i])
            {
                assert_eq!(x, y, "track {t} nodal diameter flips at {}", speeds[i]);
            }
            let (ka, kb) = (bt(tr).kind_at[i - 1], bt(tr).kind_at[i]);
            let direct = matches!(
                (ka, kb),
                (ModeKind::Blade, ModeKind::Lateral) | (ModeKind::Lateral, ModeKind::Blade)
            );
            assert!(!direct, "track {t}: {ka:?} → {kb:?} at {}", speeds[i]);
        }
        assert!(tr.min_mac > 0.8, "track {t}: min MAC {}", tr.min_mac);
    }
    // The veering: two 1-ND forward branches, compared in the rotating frame, never cross
    // and exchange their character (blade-dominated ↔ rotor-dominated).
    let nd1: Vec<usize> = (0..c.modes.len())
        .filter(|&t| {
            bt(&c.modes[t]).nodal_diameter_at.contains(&Some(1))
                && c.modes[t].whirl == rotordyn::analysis::Whirl::Forward
                && bt(&c.modes[t]).blade_energy_fraction[0] > 1e-3
        })
        .collect();
    assert_eq!(nd1.len(), 2, "{nd1:?}");
    let (lo, hi) = (nd1[0], nd1[1]);
    let rot = |t: usize, i: usize| bt(&c.modes[t]).rotating_frequency_rad_s[i].unwrap();
    let gap = (0..speeds.len())
        .map(|i| rot(hi, i) - rot(lo, i))
        .fold(f64::INFINITY, f64::min);
    assert!(gap > 0.0, "branches cross: {gap}");
    let be = |t: usize, i: usize| bt(&c.modes[t]).blade_energy_fraction[i];
    let last = speeds.len() - 1;
    println!(
        "veering: min gap {:.2} Hz; blade energy lower {:.3} → {:.3}, upper {:.3} → {:.3}",
        gap / std::f64::consts::TAU,
        be(lo, 0),
        be(lo, last),
        be(hi, 0),
        be(hi, last)
    );
    assert!(be(lo, 0) > 0.9 && be(lo, last) < 0.2);
    assert!(be(hi, 0) < 0.1 && be(hi, last) > 0.8);
}

#[test]
fn subdivision_recovers_the_fine_grid_tracks_from_a_coarse_grid() {
    let sys = brsb();
    let fine = linspace(0.0, rpm_to_rad_s(12000.0), 61);
    let coarse = linspace(0.0, rpm_to_rad_s(12000.0), 4);
    let f = run(&sys, &fine, &opts(12, &[1.0]));
    let c = run(&sys, &coarse, &opts(12, &[1.0]));
    assert!(!c.subdivision_speeds_rad_s.is_empty());
    same_tracks_at_the_coarse_speeds(&f, &c);
    // Without subdivision the 4000 rpm steps across the veering are ambiguous.
    let none = CampbellOptions {
        max_subdivisions: Some(0),
        ..opts(12, &[1.0])
    };
    let n = run(&sys, &coarse, &none);
    let worst = n.modes.iter().map(|t| t.min_mac).fold(1.0, f64::min);
    assert!(worst < 0.8, "{worst}");
    assert!(n.notes.iter().any(|s| s.contains("ambiguous")));
}

#[test]
fn critical_speeds_are_modal_solutions_on_the_order_lines() {
    let sys = brsb();
    let speeds = linspace(0.0, rpm_to_rad_s(12000.0), 61);
    let c = run(&sys, &speeds, &opts(12, &[1.0, 4.0]));
    assert!(c.critical_speeds.len() >= 6, "{}", c.critical_speeds.len());
    // Both frames occur: rotor modes on 1× and 4× (inertial), blade modes on 4× (rotating).
    assert!(c
        .critical_speeds
        .iter()
        .any(|x| x.frame() == Frame::Inertial));
    assert!(c
        .critical_speeds
        .iter()
        .any(|x| x.frame() == Frame::Rotating));
    let mo = ModalOptions {
        n_modes: Some(20),
        ..Default::default()
    };
    for cs in &c.critical_speeds {
        assert!(bx(cs).converged, "{cs:?}");
        let kw = cs.order * cs.speed_rad_s;
        // An independent modal solve at the reported speed has a mode whose frequency in the
        // crossing's frame is k·Ω to the refinement tolerance (relative 1e-9) plus the
        // round-off of two eigensolutions (1e-12).
        let r = modal(&sys, &mo.at(cs.speed_rad_s)).unwrap();
        let best = r
            .flexible()
            .filter_map(|m| m.frequency_in(cs.frame()))
            .map(|f| (f - kw).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(best <= (1e-9 + 1e-12) * kw, "{cs:?}: closest {best:e}");
        // Engine order rule on four blades: reported for rotating-frame crossings only.
        assert_eq!(
            bx(cs).engine_order_match.is_some(),
            cs.frame() == Frame::Rotating && bx(cs).nodal_diameter.is_some()
        );
    }
    // The grid does not decide the crossing: another grid finds the same speeds.
    let other = linspace(0.0, rpm_to_rad_s(12000.0), 37);
    let d = run(&sys, &other, &opts(12, &[1.0, 4.0]));
    assert_eq!(c.critical_speeds.len(), d.critical_speeds.len());
    for (a, b) in c.critical_speeds.iter().zip(&d.critical_speeds) {
        assert_eq!(a.frame(), b.frame());
        // Both within 1e-9 of k·Ω on the same smooth branch: speeds agree to ~1e-9 / |1 − slope/k|.
        assert!(
            (a.speed_rad_s - b.speed_rad_s).abs() <= 1e-7 * a.speed_rad_s,
            "{} vs {}",
            a.speed_rad_s,
            b.speed_rad_s
        );
    }
    // The 1× critical speeds of the first bending pair (151 Hz at rest) are near 9040 rpm.
    let first: Vec<_> = c
        .critical_speeds
        .iter()
        .filter(|x| x.order == 1.0 && x.frame() == Frame::Inertial && x.kind == ModeKind::Lateral)
        .collect();
    assert!(first.len() >= 2);
    for x in &first[..2] {
        assert!((x.speed_rpm - 9038.0).abs() < 5.0, "{}", x.speed_rpm);
    }
}

/// Friswell 5.9.1 with 24 light blades on disk 2 (density `rho`).
fn friswell_with_blades(rho: f64) -> Model {
    let text = format!(
        "{}\n[[blades]]\nnode = 4\ncount = 24\nlength = 0.1\nroot_radius = 0.175\n\
         width_root = 0.01\nthickness_root = 0.03\nE = 211e9\nG = 81.2e9\nrho = {rho}\n\
         elements = 4\n",
        examples::FRISWELL_TOML
    );
    Model::from_toml_str(&text, "friswell+blades").unwrap()
}

#[test]
fn light_blades_leave_the_plain_rotor_critical_speeds() {
    let model = friswell_with_blades(7810.0e-4);
    let rotor = RotorSystem::assemble(&model).unwrap();
    let speeds = linspace(0.0, rpm_to_rad_s(8000.0), 41);
    let build = |s: f64| BladedSystem::from_model(&model, &rotor, s);
    let bladed = Rotor::assemble(&model).unwrap();
    let b = campbell(&bladed, &opts(6, &[1.0]).over(&speeds), &|_| {}).unwrap();
    let mut plain_model = model.clone();
    plain_model.blades.clear();
    let plain = RotorSystem::assemble(&plain_model).unwrap();
    let p = campbell(
        &plain,
        &CampbellOptions {
            speeds_rad_s: speeds.clone(),
            n_modes: 6,
            ..Default::default()
        },
        &|_| {},
    )
    .unwrap();
    // First-order perturbation: the blades add mass δm and polar inertia δJ = Σ S2 at the
    // disk, which shift ω by at most ½ δm/m_disk or ½ δJ/Ip_disk relative (the disk's share
    // of the modal kinetic energy is ≤ 1); the tolerance is twice that, for the blades'
    // coupling terms (S1, P(N)) of the same order. Blade stiffness does not enter: their
    // own modes are far above (≈ 84 kHz).
    let sys0 = build(0.0).unwrap();
    let m_blades: f64 = sys0.stages[0].blades.iter().map(|b| b.mass).sum();
    let j_blades: f64 = sys0.stages[0].blades.iter().map(|b| b.s2).sum();
    let tol = (m_blades / model.disks[1].mass).max(j_blades / model.disks[1].ip);
    let inertial: Vec<_> = b
        .critical_speeds
        .iter()
        .filter(|x| x.frame() == Frame::Inertial)
        .collect();
    assert_eq!(inertial.len(), p.critical_speeds.len());
    assert!(!p.critical_speeds.is_empty());
    let mut worst = 0.0f64;
    for (x, y) in inertial.iter().zip(&p.critical_speeds) {
        let d = (x.speed_rad_s - y.speed_rad_s).abs() / y.speed_rad_s;
        worst = worst.max(d);
        assert!(
            d <= tol,
            "{} vs {} rad/s (tol {tol:e})",
            x.speed_rad_s,
            y.speed_rad_s
        );
    }
    println!(
        "light blades: {} critical speeds, worst relative difference {worst:e} (bound {tol:e})",
        inertial.len()
    );
}

#[test]
fn bad_orders_and_thresholds_are_errors() {
    let sys = brsb();
    let s = [0.0, 100.0];
    for o in [0.0, -1.0, f64::NAN] {
        assert!(campbell(&sys, &opts(4, &[o]).over(&s), &|_| {}).is_err());
    }
    let bad = CampbellOptions {
        mac_threshold: 1.5,
        ..opts(4, &[1.0])
    };
    assert!(campbell(&sys, &bad.over(&s), &|_| {}).is_err());
}

fn friswell() -> RotorSystem {
    RotorSystem::assemble(&examples::friswell_5_9_1(6)).unwrap()
}

fn fe_opts(speeds: Vec<f64>) -> CampbellOptions {
    CampbellOptions {
        speeds_rad_s: speeds,
        n_modes: 6,
        ..Default::default()
    }
}

#[test]
fn finite_element_subdivision_is_opt_in_and_recovers_the_fine_grid_tracks() {
    let sys = friswell();
    let top = rpm_to_rad_s(8000.0);
    let fine = linspace(0.0, top, 41);
    let coarse = linspace(0.0, top, 3);
    // Default: no subdivision (today's tracker), the same result as asking for none.
    let d = campbell(&sys, &fe_opts(coarse.clone()), &|_| {}).unwrap();
    let zero = CampbellOptions {
        max_subdivisions: Some(0),
        ..fe_opts(coarse.clone())
    };
    let z = campbell(&sys, &zero, &|_| {}).unwrap();
    assert!(d.subdivision_speeds_rad_s.is_empty() && d.notes.is_empty());
    assert_eq!(
        serde_json::to_string(&d).unwrap(),
        serde_json::to_string(&z).unwrap()
    );
    // Asked for, the coarse steps (4000 rpm) are halved where the subspace MAC is below 0.8,
    // and the tracks at the grid speeds are those of the fine grid tracked without it.
    let sub = CampbellOptions {
        max_subdivisions: Some(5),
        ..fe_opts(coarse.clone())
    };
    let s = campbell(&sys, &sub, &|_| {}).unwrap();
    let f = campbell(&sys, &fe_opts(fine.clone()), &|_| {}).unwrap();
    assert!(!s.subdivision_speeds_rad_s.is_empty(), "{:?}", s.notes);
    assert!(s.notes.iter().any(|n| n.contains("extra speeds")));
    same_tracks_at_the_coarse_speeds(&f, &s);
}

#[test]
fn finite_element_options_are_checked_with_the_option_named() {
    let sys = friswell();
    let speeds = vec![0.0, 100.0];
    let err = |o: CampbellOptions| campbell(&sys, &o, &|_| {}).unwrap_err().to_string();
    for o in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = err(CampbellOptions {
            orders: vec![1.0, o],
            ..fe_opts(speeds.clone())
        });
        assert!(
            e.contains(&format!("order {o}")) && e.contains("positive"),
            "{e}"
        );
    }
    let e = err(CampbellOptions {
        mac_threshold: 1.5,
        ..fe_opts(speeds.clone())
    });
    assert!(
        e.contains("mac_threshold = 1.5") && e.contains("0 ≤ MAC < 1"),
        "{e}"
    );
    let e = err(fe_opts(vec![0.0, f64::NAN]));
    assert!(e.contains("speed NaN") && e.contains("finite"), "{e}");
    let e = err(fe_opts(vec![100.0, 50.0]));
    assert!(e.contains("speed 50 rad/s after 100 rad/s"), "{e}");
    let e = err(fe_opts(vec![]));
    assert!(e.contains("no speeds"), "{e}");
}

#[test]
fn json_keeps_each_forms_fields_and_adds_only_those_with_a_value() {
    let key_set = |v: &serde_json::Value| -> Vec<String> {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    let sys = friswell();
    let fe = campbell(
        &sys,
        &fe_opts(linspace(0.0, rpm_to_rad_s(4000.0), 11)),
        &|_| {},
    )
    .unwrap();
    let v = serde_json::to_value(&fe).unwrap();
    // Exactly the fields of the finite-element result before the engines were merged.
    assert_eq!(
        key_set(&v),
        [
            "critical_speeds",
            "disk_critical_speeds",
            "modes",
            "speeds_rad_s"
        ]
    );
    assert_eq!(
        key_set(&v["modes"][0]),
        [
            "damped_frequency_rad_s",
            "kind",
            "log_dec",
            "min_mac",
            "natural_frequency_rad_s",
            "whirl",
            "whirl_at"
        ]
    );
    assert_eq!(
        key_set(&v["critical_speeds"][0]),
        [
            "kind",
            "log_dec",
            "mode",
            "order",
            "speed_rad_s",
            "speed_rpm",
            "whirl"
        ]
    );
    let b = run(
        &brsb(),
        &linspace(0.0, rpm_to_rad_s(12000.0), 13),
        &opts(6, &[1.0, 4.0]),
    );
    let v = serde_json::to_value(&b).unwrap();
    // The bladed result's fields (no disk critical speeds: none to report).
    assert_eq!(
        key_set(&v),
        [
            "critical_speeds",
            "methods",
            "modes",
            "notes",
            "speeds_rad_s",
            "subdivision_speeds_rad_s"
        ]
    );
    let track = key_set(&v["modes"][0]);
    for k in [
        "kind",
        "nodal_diameter",
        "couples_with",
        "whirl",
        "frame",
        "damped_frequency_rad_s",
        "natural_frequency_rad_s",
        "log_dec",
        "frame_at",
        "inertial_frequency_rad_s",
        "rotating_frequency_rad_s",
        "kind_at",
        "nodal_diameter_at",
        "blade_energy_fraction",
        "min_mac",
    ] {
        assert!(track.contains(&k.to_string()), "{k} missing: {track:?}");
    }
    let cs = key_set(&v["critical_speeds"][0]);
    for k in [
        "order",
        "frame",
        "speed_rad_s",
        "speed_rpm",
        "frequency_rad_s",
        "mode",
        "kind",
        "nodal_diameter",
        "whirl",
        "log_dec",
        "residual_rad_s",
        "converged",
    ] {
        assert!(cs.contains(&k.to_string()), "{k} missing: {cs:?}");
    }
}

#[test]
fn api684_marks_heavily_damped_and_unexcitable_crossings_of_the_compressor() {
    use rotordyn::analysis::api684::peaks;
    use rotordyn::analysis::campbell::{NotCritical, API684_MIN_AF};
    use rotordyn::analysis::unbalance::{unbalance_response, Probe, Unbalance, UnbalanceOptions};
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../");
    let model = Model::from_file(format!("{root}tests/data/ross/compressor.toml")).unwrap();
    let sys = RotorSystem::assemble(&model).unwrap();
    let top = rpm_to_rad_s(12000.0);
    let o = CampbellOptions {
        speeds_rad_s: linspace(0.0, top, 50),
        n_modes: 8,
        orders: vec![1.0, 2.0, 3.0],
        ..Default::default()
    };
    let c = campbell(&sys, &o, &|_| {}).unwrap();
    let af = |ld: f64| {
        let zeta = ld / (4.0 * std::f64::consts::PI.powi(2) + ld * ld).sqrt();
        1.0 / (2.0 * zeta)
    };
    let mut seen = (0, 0, 0);
    for k in &c.critical_speeds {
        match k.not_critical {
            Some(NotCritical::NotExcitedByUnbalance) => {
                assert!(
                    matches!(k.kind, ModeKind::Torsional | ModeKind::Axial),
                    "{k:?}"
                );
                seen.0 += 1;
            }
            Some(NotCritical::HeavilyDamped) => {
                assert!(af(k.log_dec) < API684_MIN_AF, "{k:?}");
                seen.1 += 1;
            }
            None => {
                assert!(
                    k.kind == ModeKind::Lateral && af(k.log_dec) >= API684_MIN_AF,
                    "{k:?}"
                );
                seen.2 += 1;
            }
        }
    }
    // The torsional mode (3341 rad/s) crosses 3X near 10 600 rpm; the near-overdamped modes
    // of the seals cross 1X at low speed (log dec of thousands); one lightly damped forward
    // bending mode crosses 1X near 9 960 rpm.
    assert!(seen.0 >= 1 && seen.1 >= 2 && seen.2 >= 1, "{seen:?}");
    // The table lists the marked crossings apart, with the reason, and the SVG apart too.
    let table = rotordyn::output::campbell_out::campbell_table(&c);
    let (_, crit) = table.split_once("Critical speeds (").unwrap();
    let (listed, marked) = crit
        .split_once("not critical speeds (API 684")
        .expect("a section of the crossings that are not critical speeds");
    assert!(
        !listed.contains("torsional") && marked.contains("torsional"),
        "{table}"
    );
    assert!(marked.contains("not excited by unbalance") && marked.contains("heavily damped"));
    let svg = rotordyn::output::campbell_out::campbell_svg(
        &c,
        &o.orders,
        rotordyn::output::campbell_out::SpeedAxis::Rpm,
    );
    assert!(svg.contains(">not critical (API 684)</text>"));
    // Independent check by the forced response (ROSS's unbalance case: 1e-4 kg·m at node
    // 29, probe there): its resonances of half-power amplification factor ≥ 2.5 are the
    // unmarked forward 1X crossings and no others. A peak is matched to a crossing within 5 %:
    // an unbalance force (∝ Ω²) peaks above the natural frequency (by 1/√(1−2ζ²), 1 % at
    // ζ = 0.1) and the bearing and seal coefficients change with speed, which moves this
    // rotor's peak 2.8 % above its crossing; the grid step is 0.2 %.
    let speeds = linspace(0.0, top, 601);
    let r = unbalance_response(
        &sys,
        &UnbalanceOptions {
            unbalances: vec![Unbalance {
                node: 29,
                magnitude_kg_m: 1e-4,
                phase_deg: 0.0,
            }],
            speeds: speeds.clone(),
            probes: vec![Probe {
                node: 29,
                angle_deg: 0.0,
            }],
            shape_speed: None,
        },
    )
    .unwrap();
    let p = peaks(&speeds, &r.probes[0].amplitude_m_0pk).unwrap();
    let resonances: Vec<f64> = p
        .iter()
        .filter(|q| q.amplification_factor.is_some_and(|a| a >= API684_MIN_AF))
        .map(|q| q.speed_rad_s)
        .collect();
    let forward_1x: Vec<_> = c
        .critical_speeds
        .iter()
        .filter(|k| k.order == 1.0 && k.whirl == rotordyn::analysis::Whirl::Forward)
        .collect();
    for k in &forward_1x {
        println!(
            "1X forward {:.1} rad/s δ {:.3} {:?}",
            k.speed_rad_s, k.log_dec, k.not_critical
        );
        let hit = resonances
            .iter()
            .any(|w| (w - k.speed_rad_s).abs() <= 0.05 * k.speed_rad_s);
        assert_eq!(
            hit,
            k.not_critical.is_none(),
            "{k:?}: resonances {resonances:?}"
        );
    }
    for w in &resonances {
        let listed = forward_1x
            .iter()
            .filter(|k| k.not_critical.is_none())
            .any(|k| (w - k.speed_rad_s).abs() <= 0.05 * k.speed_rad_s);
        assert!(listed, "resonance at {w} rad/s is no listed critical speed");
    }
    assert!(!resonances.is_empty());
}
