//! Flexible disks on a shaft: the stiff-disk limit is the rigid disk, harmonics n ≥ 2 do not
//! see the shaft, labels (kind `disk`, nodal diameters, wave direction), and the model format.

use faer::Mat;
use rotordyn::analysis::modal::{modal, ModalOptions, ModeKind, Whirl};
use rotordyn::assembly::RotorSystem;
use rotordyn::elements::flexible_disk::{block_matrices, rotating_frame, DiskGeometry, Prestress};
use rotordyn::linalg::eig::dense_quadratic_eigen;
use rotordyn::model::examples::friswell_5_9_1;
use rotordyn::model::flexible_disk::FlexibleDisk;
use rotordyn::model::{Bearing, Model};

/// Friswell 5.9.1 with its first disk (OD 280, bore 50, width 70 mm) as a flexible disk of
/// Young's modulus `e` (the shaft's steel otherwise) keeping harmonics `nd`.
fn with_flexible_disk(e: f64, nd: &[usize]) -> Model {
    let mut m = friswell_5_9_1(6);
    let d = m.disks.remove(0);
    let steel = &m.shaft[0].material;
    m.flexible_disks.push(FlexibleDisk {
        node: d.node,
        geometry: DiskGeometry {
            profile: vec![(0.025, 0.07), (0.14, 0.07)],
            e,
            nu: steel.poisson(),
            rho: steel.rho,
            shear_coefficient: 5.0 / 6.0,
            elements: 6,
            rim_pull: 0.0,
        },
        nodal_diameters: nd.to_vec(),
        tag: "flexible disk 1".into(),
    });
    m
}

fn lowest(model: &Model, speed: f64, count: usize) -> Vec<f64> {
    let sys = RotorSystem::assemble(model).unwrap();
    let r = modal(
        &sys,
        &ModalOptions {
            n_modes: Some(count),
            ..Default::default()
        }
        .at(speed),
    )
    .unwrap();
    r.flexible().map(|m| m.natural_frequency_rad_s).collect()
}

#[test]
fn stiff_flexible_disk_is_the_rigid_disk() {
    // The geometry's closed-form m, Id, Ip equal Disk::from_geometry's (same solid of
    // revolution), and the ring elements' rigid motion reproduces them exactly (element
    // test); the disk's own flexibility shifts the shaft modes by O((ω/ω_disk)²) ∝ 1/E.
    // With E ×10 and ×100 the shift must fall ~10× (1/E), and the Richardson limit
    // E → ∞, f∞ = (10 f₁₀₀ − f₁₀)/9, must equal the rigid-disk model to 1e-6, at rest and at
    // 4000 rpm (gyroscopic Ip through the fixed-frame n = 1 terms). Stiffer disks are not
    // used: beyond ×1e3 the first-order eigensolver's rounding (~1e-5 at ×1e3, from
    // disk frequencies 1e5 above the shaft's) exceeds the physical shift.
    let rigid = friswell_5_9_1(6);
    let steel_e = rigid.shaft[0].material.e;
    let geo = with_flexible_disk(steel_e, &[0, 1]).flexible_disks[0]
        .geometry
        .clone();
    let d = &rigid.disks[0];
    assert!((geo.mass() - d.mass).abs() < 1e-12 * d.mass);
    assert!((geo.diametral_inertia() - d.id).abs() < 1e-12 * d.id);
    assert!((geo.polar_inertia() - d.ip).abs() < 1e-12 * d.ip);
    for speed in [0.0, 4000.0 * std::f64::consts::PI / 30.0] {
        let want = lowest(&rigid, speed, 8);
        let f10 = lowest(&with_flexible_disk(steel_e * 10.0, &[0, 1, 2]), speed, 8);
        let f100 = lowest(&with_flexible_disk(steel_e * 100.0, &[0, 1, 2]), speed, 8);
        let rel = |f: &[f64]| -> f64 {
            want.iter()
                .zip(f)
                .map(|(w, g)| ((g - w) / w).abs())
                .fold(0.0, f64::max)
        };
        let lim: Vec<f64> = f10
            .iter()
            .zip(&f100)
            .map(|(a, b)| (10.0 * b - a) / 9.0)
            .collect();
        let (e10, e100, elim) = (rel(&f10), rel(&f100), rel(&lim));
        println!("Ω = {speed:.1} rad/s: rigid {want:?}\n  max relative shift E×10 {e10:.3e}, ×100 {e100:.3e}, limit {elim:.3e}");
        assert!(
            e10 / e100 > 5.0 && e10 / e100 < 20.0,
            "not 1/E: {e10} {e100}"
        );
        assert!(elim < 1e-6, "limit {elim}");
    }
}

#[test]
fn higher_harmonics_do_not_see_the_shaft() {
    // An axisymmetric disk's n ≥ 2 harmonics carry no net force or moment to the bore: their
    // frequencies must not change when the shaft's bearings are changed a hundredfold
    // (to 1e-9, eigensolver rounding), they are labelled `disk` with their nodal diameters,
    // and at speed they split into a forward and a backward wave 2nΩ apart (± nΩ about the
    // rotating-frame frequency, the Coriolis split of a flat plate being ~(h/a)² small).
    let speed = 3000.0 * std::f64::consts::PI / 30.0;
    let soft = with_flexible_disk(211e9, &[2, 3]);
    let mut stiff = soft.clone();
    stiff.bearings = vec![
        Bearing::isotropic(0, 1e8, 0.0, "b1"),
        Bearing::isotropic(6, 1e8, 0.0, "b2"),
    ];
    let disk_modes = |m: &Model| {
        let sys = RotorSystem::assemble(m).unwrap();
        let r = modal(
            &sys,
            &ModalOptions {
                n_modes: Some(60),
                ..Default::default()
            }
            .at(speed),
        )
        .unwrap();
        let mut v: Vec<(f64, Option<usize>, Whirl)> = r
            .flexible()
            .filter(|m| m.kind == ModeKind::Disk)
            .map(|m| (m.natural_frequency_rad_s, m.nodal_diameters, m.whirl))
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v
    };
    let (a, b) = (disk_modes(&soft), disk_modes(&stiff));
    println!("disk modes at 3000 rpm: {:?}", &a[..a.len().min(8)]);
    assert!(
        a.len() >= 4 && a.len() == b.len(),
        "{} vs {}",
        a.len(),
        b.len()
    );
    for (x, y) in a.iter().zip(&b) {
        assert!((x.0 - y.0).abs() < 1e-9 * x.0, "{x:?} vs {y:?}");
        assert!(x.1 == Some(2) || x.1 == Some(3), "{x:?}");
    }
    // The disk alone, clamped at the bore, in its rotating frame: each system disk mode of
    // n = 2 is a rotating-frame frequency shifted by ∓2Ω, backward below, forward above.
    let geo = &soft.flexible_disks[0].geometry;
    let blk = block_matrices(geo, FlexibleDisk::fields(2), &Prestress::centrifugal(geo));
    let f = rotating_frame(&blk);
    let idx: Vec<usize> = (0..f.len()).filter(|i| i % f.block_len >= 3).collect();
    let sub = |m: &Mat<f64>| Mat::from_fn(idx.len(), idx.len(), |i, j| m[(idx[i], idx[j])]);
    let d = Mat::from_fn(idx.len(), idx.len(), |i, j| speed * f.g[(idx[i], idx[j])]);
    let rot = dense_quadratic_eigen(&sub(&f.m), &d, &sub(&f.k_at(speed))).unwrap();
    let wr: Vec<f64> = rot.values.iter().map(|v| v.im.abs()).collect();
    for m in a.iter().filter(|m| m.1 == Some(2)).take(4) {
        let shift = match m.2 {
            Whirl::Backward => -2.0 * speed,
            Whirl::Forward => 2.0 * speed,
            _ => panic!("n = 2 mode without a direction: {m:?}"),
        };
        let best = wr
            .iter()
            .map(|w| (w + shift - m.0).abs())
            .fold(f64::INFINITY, f64::min);
        // Same matrices through the assembly and the clamp: eigensolver rounding, 1e-8.
        assert!(
            best < 1e-8 * m.0,
            "{m:?}: nearest rotating partner off by {best}"
        );
    }
}

#[test]
fn flexible_disk_reads_from_the_model_file_and_rejects_bad_input() {
    let base = r#"
[materials.steel]
E = 211e9
G = 81.2e9
rho = 7810
[[shaft]]
length = 0.25
od = 0.05
material = "steel"
[[shaft]]
length = 0.25
od = 0.05
material = "steel"
[[bearing]]
node = 0
kxx = 1e6
kyy = 1e6
[[bearing]]
node = 2
kxx = 1e6
kyy = 1e6
"#;
    let good = format!(
        "{base}[[flexible_disk]]\nnode = 1\nmaterial = \"steel\"\nbore_radius = 0.025\nrim_radius = 0.15\nprofile = [[0.025, 0.04], [0.05, 0.01], [0.15, 0.008]]\nelements = 6\nnodal_diameters = [0, 1, 2]\n"
    );
    let m = Model::from_toml_str(&good, "good.toml").unwrap();
    assert_eq!(m.flexible_disks.len(), 1);
    assert_eq!(m.flexible_disks[0].nodal_diameters, vec![0, 1, 2]);
    let sys = RotorSystem::assemble(&m).unwrap();
    let extra: usize = m.flexible_disks[0].extra_dofs();
    assert_eq!(
        sys.dofs.flexible.iter().map(|r| r.len).sum::<usize>(),
        extra
    );
    for (bad, field) in [
        ("rim_radius = 0.15", "rim_radius = 0.02"),
        ("elements = 6", "elements = 1"),
        ("nodal_diameters = [0, 1, 2]", "nodal_diameters = []"),
        ("node = 1\nmaterial", "node = 9\nmaterial"),
        ("[0.05, 0.01]", "[0.05, -0.01]"),
        ("material = \"steel\"\nbore", "material = \"brass\"\nbore"),
    ] {
        let text = good.replacen(bad, field, 1);
        let err = Model::from_toml_str(&text, "bad.toml")
            .unwrap_err()
            .to_string();
        println!("{err}");
        assert!(err.contains("flexible disk 0"), "{err}");
    }
}

#[test]
fn campbell_lists_the_disk_critical_speed() {
    // A thin disk (h/a = 0.02) on the shaft: the Campbell result lists the speed where its
    // n = 2 backward wave stands still, equal to the disk-alone value (same matrices through
    // the assembly: 1e-9), and only when the sweep reaches it. Near it the lowest disk mode's
    // fixed-frame frequency must be small (below 10 % of its value at rest) — the wave
    // really slows down to zero.
    use rotordyn::analysis::campbell::{campbell, CampbellOptions};
    use rotordyn::analysis::disk_modal::critical_speed;
    let mut m = with_flexible_disk(211e9, &[2]);
    m.flexible_disks[0].geometry.profile = vec![(0.025, 0.004), (0.2, 0.004)];
    let geo = m.flexible_disks[0].geometry.clone();
    let wc = critical_speed(&geo, 2).unwrap().unwrap();
    let sys = RotorSystem::assemble(&m).unwrap();
    let opts = CampbellOptions {
        n_modes: 6,
        orders: vec![1.0],
        refine: false,
        ..Default::default()
    };
    let speeds: Vec<f64> = (0..=12).map(|i| i as f64 * 0.1 * wc).collect();
    let r = campbell(&sys, &opts.over(&speeds), &|_| {}).unwrap();
    assert_eq!(
        r.disk_critical_speeds.len(),
        1,
        "{:?}",
        r.disk_critical_speeds
    );
    let c = &r.disk_critical_speeds[0];
    assert_eq!(c.nodal_diameters, 2);
    assert!(
        (c.speed_rad_s - wc).abs() < 1e-9 * wc,
        "{} vs {wc}",
        c.speed_rad_s
    );
    let short = campbell(&sys, &opts.over(&speeds[..5]), &|_| {}).unwrap();
    assert!(short.disk_critical_speeds.is_empty());
    let lowest_disk = |w: f64| {
        modal(
            &sys,
            &ModalOptions {
                n_modes: Some(20),
                ..Default::default()
            }
            .at(w),
        )
        .unwrap()
        .flexible()
        .filter(|m| m.kind == ModeKind::Disk)
        .map(|m| m.natural_frequency_rad_s)
        .fold(f64::INFINITY, f64::min)
    };
    let (at_rest, near) = (lowest_disk(0.0), lowest_disk(0.99 * wc));
    println!("Ω_c = {wc:.1} rad/s; lowest disk mode {at_rest:.1} at rest, {near:.1} at 0.99 Ω_c");
    assert!(near < 0.1 * at_rest);
}

#[test]
fn flexible_disk_built_in_rust_is_validated() {
    // Models built in code skip the file parser; Model::validate must still name the disk,
    // the field and the value instead of panicking in the mesh.
    type Spoil = fn(&mut FlexibleDisk);
    let cases: [(Spoil, &str); 4] = [
        (|d| d.geometry.profile.truncate(1), "profile"),
        (|d| d.geometry.elements = 0, "elements"),
        (|d| d.nodal_diameters = vec![3, 2], "nodal_diameters"),
        (|d| d.geometry.nu = 0.7, "nu"),
    ];
    for (spoil, field) in cases {
        let mut m = with_flexible_disk(211e9, &[0, 1]);
        spoil(&mut m.flexible_disks[0]);
        let err = m.validate("code").unwrap_err().to_string();
        println!("{err}");
        assert!(
            err.contains("flexible disk 0") && err.contains(field),
            "{err}"
        );
    }
}

/// The fan disk's speed-dependent stiffness Ω²K₂ (prestress and spin softening) is in the
/// forced response: dropping it moves the 3000 rpm unbalance response near the forward
/// critical speed by far more than the tolerances of the tests that compare `unbalance`,
/// `transient` and `hb` on this rotor (1e-3, 1e-4; tests/cli_flexible_disk.rs), so those
/// agreements would fail if one of the three left K₂ out.
#[test]
fn spin_stiffness_moves_the_unbalance_response() {
    use rotordyn::analysis::unbalance::{unbalance_response, Probe, UnbalanceOptions};
    use rotordyn::assembly::LazyDense;
    use rotordyn::linalg::band::BandMatrix;
    use rotordyn::model::examples::FAN_DISK_TOML;
    use rotordyn::model::loads::Unbalance;
    let model = Model::from_toml_str(FAN_DISK_TOML, "fan_disk.toml").unwrap();
    let mut sys = RotorSystem::assemble(&model).unwrap();
    let opts = UnbalanceOptions {
        unbalances: vec![Unbalance {
            node: 4,
            magnitude_kg_m: 1e-4,
            phase_deg: 0.0,
        }],
        speeds: vec![3000.0 * std::f64::consts::PI / 30.0],
        probes: vec![Probe {
            node: 4,
            angle_deg: 0.0,
        }],
        shape_speed: None,
    };
    let with = unbalance_response(&sys, &opts).unwrap().probes[0].amplitude_m_0pk[0];
    let n = sys.n();
    sys.k2 = LazyDense::new(BandMatrix::zeros(n, 0, 0));
    let without = unbalance_response(&sys, &opts).unwrap().probes[0].amplitude_m_0pk[0];
    let change = (with / without - 1.0).abs();
    eprintln!("K2 effect at 3000 rpm: {with:e} m with, {without:e} m without ({change:e})");
    assert!(
        change > 1e-2,
        "Ω²K₂ changes the response by only {change:e}"
    );
}

/// Radial shapes of the disk modes: the fan disk's n = 2 family at rest has, mode by mode,
/// 0, 1, 2, … nodal circles (sign changes of w(r) between bore and rim; Leissa's (n, s)
/// ordering), the bore of an n ≥ 2 harmonic does not move, and every disk mode gets a plot.
#[test]
fn disk_mode_radial_shapes_have_increasing_nodal_circles() {
    use rotordyn::model::examples::FAN_DISK_TOML;
    use rotordyn::output::disk_plots::{disk_mode_svg, radial_deflection};
    let model = Model::from_toml_str(FAN_DISK_TOML, "fan_disk.toml").unwrap();
    let sys = RotorSystem::assemble(&model).unwrap();
    let opts = ModalOptions {
        n_modes: Some(60),
        ..Default::default()
    };
    let r = modal(&sys, &opts.at(0.0)).unwrap();
    let range = *sys.dofs.flexible.iter().find(|f| f.n == 2).unwrap();
    let mut circles = Vec::new();
    for m in r.flexible().filter(|m| m.nodal_diameters == Some(2)) {
        let (radii, blocks) = radial_deflection(&m.shape, &sys.dofs, &model, &range).unwrap();
        assert_eq!(radii.len(), blocks[0].len());
        // The block carrying the mode (a standing wave at rest: cos or sin alone).
        let b = blocks
            .iter()
            .max_by(|a, b| {
                let e = |v: &Vec<faer::c64>| v.iter().map(|x| x.norm_sqr()).sum::<f64>();
                e(a).total_cmp(&e(b))
            })
            .unwrap();
        assert!(b[0].norm() == 0.0, "an n = 2 bore moved: {}", b[0]);
        let big = b.iter().fold(0.0f64, |a, v| a.max(v.norm()));
        let big_v = *b.iter().find(|v| v.norm() == big).unwrap();
        let rot = big_v.conj() / big;
        // Sign changes of the real shape, ignoring values below 1e-6 of the largest (the
        // clamped bore region).
        let vals: Vec<f64> = b
            .iter()
            .map(|v| (v * rot).re)
            .filter(|v| v.abs() > 1e-6 * big)
            .collect();
        circles.push(vals.windows(2).filter(|w| w[0] * w[1] < 0.0).count());
        assert!(disk_mode_svg("test", &m.shape, &sys.dofs, &model).is_some());
    }
    // Repeated pairs (cos and sin) at rest: each count appears twice.
    assert!(
        circles.len() >= 4,
        "only {} n = 2 modes among the lowest 60",
        circles.len()
    );
    let mut expect = Vec::new();
    for s in 0..circles.len() / 2 {
        expect.extend([s, s]);
    }
    assert_eq!(
        circles[..expect.len()],
        expect[..],
        "nodal circles per n = 2 mode"
    );
}
