//! The torsional drive (`[[drive]]`) and the run-up inertial torque on the torsion DOFs:
//! torsional natural frequency of a disk on a shaft and a drive spring in series (closed
//! form), the drive twist of a steady run-up −J Ω̇ / k_d (the motor torque J Ω̇; J = e_rzᵀ M
//! e_rz), with blades (J includes their polar inertia n S2) and on a Craig–Bampton model, and
//! the errors on bad input and on a run-up of a rotor that is free in torsion.

use rotordyn::analysis::modal::{modal, ModalOptions, ModeKind};
use rotordyn::analysis::transient::{run_with, Method, TransientOptions};
use rotordyn::assembly::bladed::BladedSystem;
use rotordyn::assembly::{Dof, Rotor, RotorSystem};
use rotordyn::integrate::bladed::BladedTransient;
use rotordyn::integrate::{
    hht, required_dofs, CraigBampton, FeOptions, FeTransient, HhtOptions, OutputSpec,
    SecondOrderSystem, SpeedProfile, StepControl,
};
use rotordyn::model::Model;

const G: f64 = 81.2e9;
const RHO: f64 = 7810.0;
const LENGTH: f64 = 0.5;
const OD: f64 = 0.02;
const ELEMENTS: usize = 4;
const IP_DISK: f64 = 1.0;

/// Polar second moment of area of the shaft, m⁴.
fn jp() -> f64 {
    std::f64::consts::PI * OD.powi(4) / 32.0
}

/// A thin steel shaft (nodes 0..4) with a disk (Ip = 1 kg·m²) at node 0 and `extra` tables;
/// `lateral` adds the bending DOFs and two bearings (nodes 1 and 4).
fn rotor(lateral: bool, extra: &str) -> String {
    let bearings = if lateral {
        "[[bearing]]\nnode = 1\nkxx = 1e6\ncxx = 100.0\n\n[[bearing]]\nnode = 4\nkxx = 1e6\ncxx = 100.0\n"
    } else {
        ""
    };
    format!(
        r#"name = "drive test"
[dofs]
lateral = {lateral}
torsion = true
axial = false

[damping]
beta = 1e-5

[materials.steel]
E = 211e9
G = {G}
rho = {RHO}

[[shaft]]
length = {LENGTH}
od = {OD}
material = "steel"
elements = {ELEMENTS}

[[disk]]
node = 0
mass = 10.0
Id = 0.5
Ip = {IP_DISK}
tag = "disk"

{bearings}
{extra}
"#
    )
}

fn drive(k: f64, c: f64) -> String {
    format!("[[drive]]\nnode = {ELEMENTS}\nstiffness = {k}\ndamping = {c}\ntag = \"motor\"\n")
}

fn model(text: &str) -> Model {
    Model::from_toml_str(text, "drive.toml").unwrap()
}

fn err(text: &str) -> String {
    Model::from_toml_str(text, "drive.toml")
        .expect_err("the model must be refused")
        .to_string()
}

#[test]
fn torsional_frequency_of_a_disk_on_a_shaft_and_a_drive_in_series() {
    let kd = 1000.0;
    // Undamped (no shaft β either): |λ| is then the undamped natural frequency exactly.
    let m = model(&rotor(false, &drive(kd, 0.0)).replace("beta = 1e-5", "beta = 0.0"));
    let sys = RotorSystem::assemble(&m).unwrap();
    let ks = G * jp() / LENGTH;
    let k_eq = 1.0 / (1.0 / ks + 1.0 / kd);
    let res = modal(&sys, &ModalOptions::default().at(0.0)).unwrap();
    let w = res
        .modes
        .iter()
        .filter(|m| m.kind == ModeKind::Torsional)
        .map(|m| m.natural_frequency_rad_s)
        .fold(f64::INFINITY, f64::min);
    // The shaft's polar inertia J_s = ρ I_p L (6e-5 of the disk's) is the only difference from
    // the massless-shaft closed form. The mode's twist falls monotonically from the disk to
    // the drive, so in Rayleigh's quotient the shaft adds between 0 and J_s to Ip: ω lies in
    // [√(k_eq/(Ip + J_s)), √(k_eq/Ip)]; 1e-10 relative slack for the eigensolver.
    let js = RHO * jp() * LENGTH;
    let (lo, hi) = ((k_eq / (IP_DISK + js)).sqrt(), (k_eq / IP_DISK).sqrt());
    println!(
        "ω = {w:.10} rad/s, closed form √(k_eq/Ip) = {hi:.10}: relative {:.3e} (J_s/Ip = {:.3e})",
        (w - hi) / hi,
        js / IP_DISK
    );
    assert!(
        w >= lo * (1.0 - 1e-10) && w <= hi * (1.0 + 1e-10),
        "{w} not in [{lo}, {hi}]"
    );
    // Sharper: the continuous shaft θ(z) = cos βz + B sin βz (β = ω √(ρ/G), z from the disk)
    // with the disk's −Ip ω² θ(0) = GJ θ'(0) and the drive's GJ θ'(L) = −k_d θ(L), solved by
    // bisection. Four linear elements differ from it by ~(βh)²/12 of the shaft's share
    // J_s/Ip (~1e-10, βh ≈ 1e-3), the eigensolver by round-off: bound 1e-9.
    let gj = G * jp();
    let residual = |w: f64| {
        let beta = w * (RHO / G).sqrt();
        let b = -w * w * IP_DISK / (gj * beta);
        let (s, c) = (beta * LENGTH).sin_cos();
        gj * beta * (-s + b * c) + kd * (c + b * s)
    };
    let (mut a, mut b) = (lo * (1.0 - 1e-3), hi * (1.0 + 1e-9));
    assert!(residual(a) * residual(b) < 0.0, "no root bracketed");
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if residual(a) * residual(m) <= 0.0 {
            b = m;
        } else {
            a = m;
        }
    }
    let exact = 0.5 * (a + b);
    println!(
        "continuous-shaft frequency {exact:.12} rad/s: FE off by {:.2e} relative",
        (w - exact) / exact
    );
    assert!(((w - exact) / exact).abs() < 1e-9);
    // Without the drive the rotor is free in torsion: a rigid mode at zero frequency.
    let free = RotorSystem::assemble(&model(&rotor(false, ""))).unwrap();
    let res = modal(&free, &ModalOptions::default().at(0.0)).unwrap();
    assert!(res.modes.iter().any(|m| m.rigid_body));
}

/// Linear run-up at Ω̇ = 100 rad/s² from rest over 2 s.
const ACCEL: f64 = 100.0;
fn run_up() -> SpeedProfile {
    SpeedProfile::Linear {
        from: 0.0,
        to: 2.0 * ACCEL,
        duration: 2.0,
    }
}

fn hht_opts() -> HhtOptions {
    HhtOptions {
        alpha: -0.1,
        step: StepControl {
            rtol: 1e-8,
            atol: 1e-12,
            atol_v: 1e-9,
            ..Default::default()
        },
        ..Default::default()
    }
}

/// Integrates `s` from rest to `t_end` and returns the final state.
fn final_state(s: &mut impl SecondOrderSystem, t_end: f64) -> Vec<f64> {
    let n = s.dim();
    let z = vec![0.0; n];
    let spec = OutputSpec {
        times: vec![t_end],
        dofs: None,
    };
    let r = hht(s, 0.0, &z, &z, &spec, &hht_opts()).unwrap();
    r.q_row(r.len() - 1).to_vec()
}

/// Drive stiffness and damping of the run-up tests: the rigid torsional mode at
/// √(718/1) ≈ 27 rad/s with ζ ≈ 0.5 decays as e^(−13 t), to below 1e-10 by t = 1.9 s.
const KD: f64 = 1000.0;
const CD: f64 = 30.0;

#[test]
fn steady_run_up_twists_the_drive_by_the_motor_torque_over_its_stiffness() {
    let m = model(&rotor(true, &drive(KD, CD)));
    let sys = RotorSystem::assemble(&m).unwrap();
    // J = e_rzᵀ M e_rz is the disk's Ip plus the shaft's ρ I_p L (the consistent torsion mass
    // ρ I_p l/6 [2 1; 1 2] of each element sums to ρ I_p l): round-off only.
    let j = sys.spin_inertia();
    let j_closed = IP_DISK + RHO * jp() * LENGTH;
    assert!((j - j_closed).abs() < 1e-13 * j_closed, "{j} vs {j_closed}");
    let opts = FeOptions {
        speed: run_up(),
        ..Default::default()
    };
    let mut fe = FeTransient::new(&sys, &opts, vec![]).unwrap();
    let q = final_state(&mut fe, 1.9);
    let (rz_drive, rz_disk) = (
        sys.dofs.get(ELEMENTS, Dof::Rz).unwrap(),
        sys.dofs.get(0, Dof::Rz).unwrap(),
    );
    let want = -j_closed * ACCEL / KD;
    // Closed form of the shaft twist under the torque (Ip + ρ I_p z) Ω̇ it carries at a
    // distance z from the disk: ∫ T / GJ dz (linear elements with consistent loads are
    // nodally exact for this static problem).
    let shaft = -ACCEL * (IP_DISK * LENGTH + RHO * jp() * LENGTH * LENGTH / 2.0) / (G * jp());
    let (e_drive, e_disk) = (
        (q[rz_drive] - want) / want,
        (q[rz_disk] - want - shaft) / (want + shaft),
    );
    println!(
        "drive twist {:.10e} vs −J Ω̇/k_d = {want:.10e}: relative {e_drive:.2e}; disk twist \
         {:.10e} vs {:.10e}: {e_disk:.2e}",
        q[rz_drive],
        q[rz_disk],
        want + shaft
    );
    // The transient has decayed below 1e-10 (see KD, CD); the integrator's local error
    // control at rtol 1e-8 leaves ~1e-8: 1e-6 bounds both with a margin of 100.
    assert!(e_drive.abs() < 1e-6 && e_disk.abs() < 1e-6);
    // No lateral motion: nothing couples the torsion to bending on a straight rotor.
    let lat = (0..sys.n())
        .filter(|&i| !matches!(sys.dofs.describe(i), Some((_, Dof::Rz))))
        .map(|i| q[i].abs())
        .fold(0.0, f64::max);
    assert!(lat < 1e-15, "lateral {lat:e}");
}

#[test]
fn the_reduced_model_keeps_the_torque_balance() {
    // With the drive's rz retained the rigid spin e_rz lies in the Craig–Bampton basis (the
    // shaft's constraint mode of a unit twist is a unit twist), so the projected torque
    // balance k_d φ_d = −J Ω̇ holds exactly: the same 1e-6 as the full model.
    let m = model(&rotor(true, &drive(KD, CD)));
    let sys = RotorSystem::assemble(&m).unwrap();
    let opts = FeOptions {
        speed: run_up(),
        ..Default::default()
    };
    let rz = sys.dofs.get(ELEMENTS, Dof::Rz).unwrap();
    let mut keep = required_dofs(&sys, &opts, &[]).unwrap();
    keep.push(rz);
    let cb = CraigBampton::new(&sys, &keep, 4).unwrap();
    let mut fe = cb.transient(&sys, &opts, vec![]).unwrap();
    let p = final_state(&mut fe, 1.9);
    let q = cb.expand(&p);
    let want = -sys.spin_inertia() * ACCEL / KD;
    let e = (q[rz] - want) / want;
    println!(
        "reduced ({} coordinates): drive twist {:.10e} vs {want:.10e}: relative {e:.2e}",
        cb.dim(),
        q[rz]
    );
    assert!(e.abs() < 1e-6);
}

/// Four in-plane titanium blades (untapered, 0.1 m from radius 0.175 m) on the disk.
const BLADES: &str = "[[blades]]\nnode = 0\ncount = 4\nlength = 0.1\nroot_radius = 0.175\n\
    width_root = 0.01\nthickness_root = 0.03\nE = 110e9\nnu = 0.34\nrho = 4430.0\n\
    elements = 4\nbeta = 1e-6\n";

#[test]
fn bladed_run_up_twist_includes_the_blades_polar_inertia() {
    let m = model(&rotor(true, &format!("{}\n{BLADES}", drive(KD, CD))));
    let sys = RotorSystem::assemble(&m).unwrap();
    let bsys = BladedSystem::from_model(&m, &sys, 0.0).unwrap();
    // S2 = ρA ((R + l)³ − R³)/3 of an untapered blade (Gauss quadrature of a quadratic:
    // round-off).
    let rho_a = 4430.0 * 0.01 * 0.03;
    let s2_closed = rho_a * (0.275f64.powi(3) - 0.175f64.powi(3)) / 3.0;
    let s2: f64 = bsys.stages[0].blades.iter().map(|b| b.s2).sum();
    assert!(
        (s2 - 4.0 * s2_closed).abs() < 1e-12 * s2,
        "{s2} vs {}",
        4.0 * s2_closed
    );
    let j = sys.spin_inertia() + s2;
    let rz = sys.dofs.get(ELEMENTS, Dof::Rz).unwrap();
    let mut bt = BladedTransient::new(bsys, run_up(), vec![]).unwrap();
    let q = final_state(&mut bt, 1.9);
    let want = -j * ACCEL / KD;
    let e = (q[rz] - want) / want;
    println!(
        "bladed: drive twist {:.10e} vs −(J_rotor + n S2) Ω̇/k_d = {want:.10e}: relative {e:.2e} \
         (n S2 / J = {:.3e})",
        q[rz],
        s2 / j
    );
    // Quasi-static: the blades bend by ~1e-6 m under −Ω̇ P(rN), which changes their polar
    // inertia by O(u/R)² ~ 1e-11, and centrifugal stiffening (Ω²/ω_blade² ≤ 2e-3) changes that
    // deflection so slowly that its angular momentum ∫ρA r u̇ adds < 1e-10 of J Ω̇. The
    // transient and the integrator leave ≤ 1e-6 as for the plain rotor; with the stiff blade
    // modes (~5000 rad/s) in the step control we allow ten times that. 1e-5 is 2700 times
    // below the blades' share n S2/J, so the test fails if it is left out.
    assert!(e.abs() < 1e-5);
}

#[test]
fn bad_drive_tables_are_refused_with_field_and_value() {
    let e = err(&rotor(
        false,
        "[[drive]]\nnode = 9\nstiffness = 1e3\ntag = \"motor\"\n",
    ));
    assert!(
        e.contains("drive 0 'motor'") && e.contains("node = 9") && e.contains("0..4"),
        "{e}"
    );
    let e = err(&rotor(false, "[[drive]]\nnode = 4\nstiffness = -5.0\n"));
    assert!(
        e.contains("drive 0") && e.contains("stiffness = -5") && e.contains("positive"),
        "{e}"
    );
    let e = err(&rotor(
        false,
        "[[drive]]\nnode = 4\nstiffness = 1e3\ndamping = -1.0\n",
    ));
    assert!(
        e.contains("damping = -1") && e.contains("zero or a positive"),
        "{e}"
    );
    let e = err(&rotor(false, "[[drive]]\nnode = -1\nstiffness = 1e3\n"));
    assert!(e.contains("node = -1"), "{e}");
    let e = err(&rotor(
        false,
        "[[drive]]\nnode = 4\nstiffness = 1e3\nspeed = 3\n",
    ));
    assert!(e.contains("speed"), "{e}");
    let off = rotor(false, &drive(KD, CD)).replace("torsion = true", "torsion = false");
    let e = err(&off.replace("lateral = false", "lateral = true"));
    assert!(
        e.contains("drive 0 'motor'") && e.contains("[dofs] torsion = false") && e.contains("rz"),
        "{e}"
    );
    // A model built in code is refused by the assembly too, not with a panic.
    let mut m = model(&rotor(true, ""));
    m.dofs.torsion = false;
    m.drives.push(rotordyn::model::Drive {
        node: 4,
        stiffness: 1e3,
        damping: 0.0,
        tag: "motor".into(),
    });
    let e = RotorSystem::assemble(&m).unwrap_err().to_string();
    assert!(e.contains("drive 'motor'") && e.contains("torsion"), "{e}");
}

#[test]
fn a_run_up_of_a_rotor_free_in_torsion_is_refused() {
    let m = model(&rotor(true, ""));
    let sys = RotorSystem::assemble(&m).unwrap();
    let opts = FeOptions {
        speed: run_up(),
        ..Default::default()
    };
    let e = FeTransient::new(&sys, &opts, vec![])
        .unwrap_err()
        .to_string();
    println!("{e}");
    assert!(
        e.contains("speed = 0 → 200 rad/s")
            && e.contains("[[drive]]")
            && e.contains("[dofs] torsion = false"),
        "{e}"
    );
    // The same from the analysis layer (what the CLI calls), FE and bladed.
    let t = TransientOptions {
        speed: run_up(),
        duration: 0.1,
        method: Method::Hht(hht_opts()),
        ..Default::default()
    };
    let e = run_with(&Rotor::assemble(&m).unwrap(), vec![], &t, &|_| {}).unwrap_err();
    assert!(e.to_string().contains("[[drive]]"), "{e}");
    let mb = model(&rotor(true, BLADES));
    let e = run_with(&Rotor::assemble(&mb).unwrap(), vec![], &t, &|_| {}).unwrap_err();
    assert!(e.to_string().contains("[[drive]]"), "{e}");
    // At constant speed, or with torsion off, no drive is needed.
    let constant = FeOptions {
        speed: SpeedProfile::Constant(100.0),
        ..Default::default()
    };
    assert!(FeTransient::new(&sys, &constant, vec![]).is_ok());
    let mut off = m.clone();
    off.dofs.torsion = false;
    let sys_off = RotorSystem::assemble(&off).unwrap();
    assert!(FeTransient::new(&sys_off, &opts, vec![]).is_ok());
}
