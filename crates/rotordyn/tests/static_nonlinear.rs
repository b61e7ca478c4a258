//! Nonlinear static equilibrium (ball bearings and other nonlinear elements) in the static
//! analysis and at the start of a gravity transient, against a Hertz law inverted by bisection.

use std::f64::consts::PI;

use rotordyn::analysis::static_load::{static_analysis, StaticOptions, STANDARD_GRAVITY};
use rotordyn::analysis::transient::{run, SignalSpec, TransientOptions};
use rotordyn::assembly::nonlinear_build::build_nonlinear;
use rotordyn::assembly::{Dof, Rotor, RotorSystem};
use rotordyn::integrate::{FeOptions, FeTransient, SpeedProfile};
use rotordyn::model::Model;

const K_HERTZ: f64 = 1e10;
const CLEARANCE: f64 = 5e-6;
const N_BALLS: usize = 8;

/// A symmetric rotor (uniform shaft, central disk) on two identical ball bearings, with an
/// optional linear bearing of stiffness `k_lin` beside each.
fn rotor(k_lin: Option<f64>, extra: &str) -> Model {
    let mut text = format!(
        r#"
[dofs]
torsion = false
axial = false
[materials.steel]
E = 211e9
G = 81.2e9
rho = 7810.0
[[shaft]]
length = 0.4
od = 0.04
material = "steel"
elements = 4
[[disk]]
node = 2
mass = 10.0
Id = 0.02
Ip = 0.04
[[ball_bearing]]
node = 0
n_balls = {N_BALLS}
k_hertz = {K_HERTZ:e}
clearance = {CLEARANCE:e}
r_inner = 0.02
r_outer = 0.03
damping = 300.0
tag = "bb left"
[[ball_bearing]]
node = 4
n_balls = {N_BALLS}
k_hertz = {K_HERTZ:e}
clearance = {CLEARANCE:e}
r_inner = 0.02
r_outer = 0.03
damping = 300.0
tag = "bb right"
{extra}
"#
    );
    if let Some(k) = k_lin {
        for node in [0, 4] {
            text.push_str(&format!("[[bearing]]\nnode = {node}\nkxx = {k:e}\n"));
        }
    }
    Model::from_toml_str(&text, "ball.toml").unwrap()
}

/// Vertical force of one ball bearing at a downward journal displacement d (cage angle 0),
/// written out from the Hertz law: Σ k_h (d |sin θ_j| − c)^{3/2} |sin θ_j| over the lower balls.
fn hertz_load(d: f64) -> f64 {
    (0..N_BALLS)
        .map(|j| {
            let s = (2.0 * PI * j as f64 / N_BALLS as f64).sin();
            let delta = -d * s - CLEARANCE;
            if s < 0.0 && delta > 0.0 {
                K_HERTZ * delta.powf(1.5) * (-s)
            } else {
                0.0
            }
        })
        .sum()
}

/// Displacement d with hertz_load(d) = w, by bisection.
fn invert_hertz(w: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1e-2);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if hertz_load(mid) < w {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn static_ball_bearings_match_hertz_law_inverted_by_bisection() {
    let model = rotor(None, "");
    let sys = RotorSystem::assemble(&model).unwrap();
    let r = static_analysis(&model, &sys, &StaticOptions::default()).unwrap();
    // Symmetric and statically determinate: each bearing carries half the weight.
    let half = 0.5 * r.total_weight_n;
    let d = invert_hertz(half);
    for node in [0, 4] {
        let y = r.nodes[node].y_m;
        assert!((y + d).abs() < 1e-9 * d, "node {node}: y {y:e} vs −{d:e}");
        assert!(r.nodes[node].x_m.abs() < 1e-12 * d);
    }
    assert_eq!(r.nonlinear_elements.len(), 2);
    for f in &r.nonlinear_forces {
        assert_eq!(f.dofs.len(), 2);
        assert!((f.force[1] - half).abs() < 1e-9 * half, "{f:?}");
    }
    let newton = r.newton.unwrap();
    eprintln!(
        "ball bearings: W/2 = {half:.3} N, sag at the bearings {:.4} µm (bisection {:.4} µm), \
         {} load step(s), {} Newton iterations",
        -r.nodes[0].y_m * 1e6,
        d * 1e6,
        newton.load_steps,
        newton.iterations
    );
}

#[test]
fn static_ball_bearings_with_linear_spring_share_the_load() {
    let k = 1e5;
    let model = rotor(Some(k), "");
    let sys = RotorSystem::assemble(&model).unwrap();
    let r = static_analysis(&model, &sys, &StaticOptions::default()).unwrap();
    let half = 0.5 * r.total_weight_n;
    // Bisection on the bearing-node equation k d + Hertz(d) = W/2.
    let (mut lo, mut hi) = (0.0, 1e-2);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if k * mid + hertz_load(mid) < half {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let d = 0.5 * (lo + hi);
    let y = r.nodes[0].y_m;
    assert!((y + d).abs() < 1e-9 * d, "{y:e} vs −{d:e}");
    // The linear spring's reaction and the ball load add up to the weight.
    let spring: f64 = r.bearing_reactions.iter().map(|b| b.fy_n).sum();
    let balls: f64 = r.nonlinear_forces.iter().map(|f| f.force[1]).sum();
    assert!((spring + balls - r.total_weight_n).abs() < 1e-9 * r.total_weight_n);
    // Without the ball bearings the spring alone sags W/(2k).
    let lin = static_analysis(
        &model,
        &sys,
        &StaticOptions {
            nonlinear: false,
            ..Default::default()
        },
    )
    .unwrap();
    assert!((lin.nodes[0].y_m + half / k).abs() < 1e-9 * half / k);
    assert!(!lin.warnings.is_empty());
    eprintln!(
        "ball bearings + {k:e} N/m: sag {:.4} µm (linear spring alone {:.1} µm)",
        -y * 1e6,
        -lin.nodes[0].y_m * 1e6
    );
}

#[test]
fn static_analysis_equals_transient_static_start() {
    for k_lin in [None, Some(1e5)] {
        let model = rotor(k_lin, "");
        let sys = RotorSystem::assemble(&model).unwrap();
        let st = static_analysis(&model, &sys, &StaticOptions::default()).unwrap();
        let nl = build_nonlinear(&model, &sys).unwrap();
        let opts = FeOptions {
            speed: SpeedProfile::Constant(0.0),
            gravity: Some([0.0, -STANDARD_GRAVITY]),
            ..Default::default()
        };
        let mut fe = FeTransient::new(&sys, &opts, nl).unwrap();
        let q = fe.static_equilibrium(0.0, &vec![0.0; sys.n()]).unwrap();
        let scale = st.nodes.iter().map(|n| n.y_m.abs()).fold(0.0, f64::max);
        for n in &st.nodes {
            let (x, y) = (
                q[sys.dofs.get(n.node, Dof::X).unwrap()],
                q[sys.dofs.get(n.node, Dof::Y).unwrap()],
            );
            assert!((x - n.x_m).abs() < 1e-9 * scale);
            assert!((y - n.y_m).abs() < 1e-9 * scale, "{y:e} vs {:e}", n.y_m);
        }
    }
}

#[test]
fn gravity_transient_on_ball_bearings_starts_at_the_static_equilibrium() {
    let model = rotor(None, "");
    let sys = RotorSystem::assemble(&model).unwrap();
    let st = static_analysis(&model, &sys, &StaticOptions::default()).unwrap();
    let rotor = Rotor::assemble(&model).unwrap();
    let opts = TransientOptions {
        speed: SpeedProfile::Constant(10.0),
        duration: 0.02,
        samples_per_rev: 4096,
        gravity: true,
        nodes: vec![0, 2],
        signals: vec![SignalSpec::Forces],
        ..Default::default()
    };
    let r = run(&rotor, &opts, &|_| {}).unwrap();
    let res = &r.result;
    let cols = res.dofs.len();
    let sag0 = st.nodes[0].y_m;
    let sag2 = st.nodes[2].y_m;
    // Row 0 is the start: exactly the static sag.
    assert!((res.q[1] - sag0).abs() < 1e-9 * sag0.abs());
    assert!((res.q[3] - sag2).abs() < 1e-9 * sag2.abs());
    // A release from rest at the wrong place would reach ~√(2 g sag); an equilibrium start
    // only follows the slow ball-passage ripple.
    let v_drop = (2.0 * STANDARD_GRAVITY * sag2.abs()).sqrt();
    let (mut vmax, mut dev) = (0.0f64, 0.0f64);
    for k in 0..res.times.len() {
        for c in 0..cols {
            vmax = vmax.max(res.v[k * cols + c].abs());
        }
        dev = dev.max((res.q[k * cols + 3] - sag2).abs() / sag2.abs());
    }
    assert!(
        vmax < 1e-2 * v_drop,
        "max velocity {vmax:e} vs drop {v_drop:e}"
    );
    assert!(dev < 0.05, "disk sag deviates {dev:e} relative");
    // Ball-load channels at the start: each bearing carries W/2, the bottom ball (θ = 270°)
    // k_h (d − c)^{3/2} with d the bisection sag.
    let half = 0.5 * st.total_weight_n;
    let d = invert_hertz(half);
    let get = |name: &str| {
        r.signals
            .iter()
            .find(|s| s.label == name)
            .unwrap_or_else(|| panic!("no channel {name}"))
            .values[0]
    };
    let f = get("bb left (node 0) F");
    assert!((f - half).abs() < 1e-8 * half, "{f} vs {half}");
    assert!((get("bb left (node 0) Fy") + half).abs() < 1e-8 * half);
    let bottom = K_HERTZ * (d - CLEARANCE).powf(1.5);
    let top = get("bb right (node 4) max_ball_load");
    assert!((top - bottom).abs() < 1e-7 * bottom, "{top} vs {bottom}");
    eprintln!("ball loads at the start: bearing {f:.3} N, bottom ball {top:.3} N");
    eprintln!(
        "gravity transient on ball bearings: disk sag {:.4} µm, max |v| {vmax:.3e} m/s \
         (drop {v_drop:.3e}), max relative deviation {dev:.2e}",
        -sag2 * 1e6
    );
}

#[test]
fn static_on_one_ball_bearing_fails_naming_load_step_and_dof() {
    // One ball bearing cannot hold the rotor against tilting.
    let text = r#"
[dofs]
torsion = false
axial = false
[materials.steel]
E = 211e9
G = 81.2e9
rho = 7810.0
[[shaft]]
length = 0.4
od = 0.04
material = "steel"
elements = 2
[[ball_bearing]]
node = 0
n_balls = 8
k_hertz = 1e10
r_inner = 0.02
r_outer = 0.03
tag = "only"
"#;
    let model = Model::from_toml_str(text, "one.toml").unwrap();
    let sys = RotorSystem::assemble(&model).unwrap();
    let e = static_analysis(&model, &sys, &StaticOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("load step"), "{e}");
    assert!(e.contains("node"), "{e}");
    eprintln!("{e}");
}
