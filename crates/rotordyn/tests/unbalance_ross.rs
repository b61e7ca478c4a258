//! Unbalance response against ROSS 2.3.0 `run_unbalance_response` on the same model files
//! (`bench/ross/unbalance_reference.py`, data in tests/data/ross).

use faer::c64;
use rotordyn::analysis::ucs::synchronous_critical_speeds;
use rotordyn::analysis::unbalance::{unbalance_vectors, Unbalance};
use rotordyn::assembly::{Dof, RotorSystem};
use rotordyn::model::{Coefficient, Model};
use serde_json::Value;

mod common;
use common::{floats, ross_data as data};

/// Our response and ROSS's at each reference node: (speed index, node, ours, ROSS) for x and y.
fn compare(model: &Model, reference: &Value) -> Vec<(usize, usize, c64, c64)> {
    let sys = RotorSystem::assemble(model).unwrap();
    let u = &reference["unbalance"];
    let ub = Unbalance {
        node: u["node"].as_u64().unwrap() as usize,
        magnitude_kg_m: u["magnitude_kg_m"].as_f64().unwrap(),
        phase_deg: u["phase_rad"].as_f64().unwrap().to_degrees(),
    };
    let speeds = floats(&reference["speeds_rad_s"]);
    let xs = unbalance_vectors(&sys, &[ub], &speeds, &|_| {}).unwrap();
    let mut out = vec![];
    for n in reference["nodes"].as_array().unwrap() {
        let node = n["node"].as_u64().unwrap() as usize;
        let (xr, xi, yr, yi) = (
            floats(&n["x_re"]),
            floats(&n["x_im"]),
            floats(&n["y_re"]),
            floats(&n["y_im"]),
        );
        let (dx, dy) = (
            sys.dofs.get(node, Dof::X).unwrap(),
            sys.dofs.get(node, Dof::Y).unwrap(),
        );
        for s in 0..speeds.len() {
            out.push((s, node, xs[s][dx], c64::new(xr[s], xi[s])));
            out.push((s, node, xs[s][dy], c64::new(yr[s], yi[s])));
        }
    }
    out
}

fn reference(name: &str) -> Value {
    serde_json::from_str(&std::fs::read_to_string(data(name)).unwrap()).unwrap()
}

#[test]
fn friswell_matches_ross_away_from_criticals() {
    let r = reference("friswell_unbalance.json");
    let model = Model::from_file(data("friswell_5_9_1.toml")).unwrap();
    let sys = RotorSystem::assemble(&model).unwrap();
    let crit: Vec<f64> = synchronous_critical_speeds(&sys)
        .unwrap()
        .into_iter()
        .map(|c| c.0)
        .collect();
    let speeds = floats(&r["speeds_rad_s"]);
    let mut worst = 0.0f64;
    let mut compared = 0;
    for (s, node, ours, ross) in compare(&model, &r) {
        // Undamped: the response is unbounded at the critical speeds, where the comparison
        // measures only the 1e-5 difference of the natural frequencies. Stay 3 % away.
        if crit.iter().any(|c| (speeds[s] / c - 1.0).abs() < 0.03) || speeds[s] == 0.0 {
            continue;
        }
        // Nodes of the deflection (tiny amplitudes) are compared against the largest at
        // that speed.
        let scale = ross.norm().max(1e-3 * max_at(&r, s));
        let e = (ours - ross).norm() / scale;
        // Same matrices, same linear system: the observed gap is ~1e-11 (solver round-off
        // over condition numbers ~1e4 here); 1e-8 keeps a margin and is far tighter than
        // the 1e-4.
        worst = worst.max(e);
        compared += 1;
        assert!(
            e < 1e-8,
            "speed {} node {node}: {ours} vs ROSS {ross}",
            speeds[s]
        );
    }
    assert!(compared > 400, "only {compared} values compared");
    eprintln!("friswell: worst relative difference {worst:.2e}");
}

fn max_at(r: &Value, s: usize) -> f64 {
    r["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| {
            let f = |k: &str| n[k][s].as_f64().unwrap();
            c64::new(f("x_re"), f("x_im"))
                .norm()
                .max(c64::new(f("y_re"), f("y_im")).norm())
        })
        .fold(0.0, f64::max)
}

#[test]
fn compressor_matches_ross_with_ross_coefficients() {
    let r = reference("compressor_unbalance.json");
    let mut model = Model::from_file(data("compressor.toml")).unwrap();
    let speeds = floats(&r["speeds_rad_s"]);
    // Tables at exactly the reference speeds holding ROSS's evaluated coefficients: linear
    // interpolation at a table point returns the point, so both codes see the same bearings.
    let order: Vec<&str> = r["coefficient_order"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(order[0], "kxx");
    for (tag, rows) in r["bearings"].as_object().unwrap() {
        let b = model
            .bearings
            .iter_mut()
            .find(|b| &b.tag == tag)
            .unwrap_or_else(|| panic!("bearing {tag}"));
        let rows: Vec<Vec<f64>> = rows.as_array().unwrap().iter().map(floats).collect();
        let col = |k: usize| Coefficient::Table(rows.iter().map(|r| r[k]).collect());
        b.speeds = speeds.clone();
        b.k = [col(0), col(1), col(2), col(3)];
        b.c = [col(4), col(5), col(6), col(7)];
        b.m = [col(8), col(9), col(10), col(11)];
    }
    let mut worst = 0.0f64;
    for (s, node, ours, ross) in compare(&model, &r) {
        if speeds[s] == 0.0 {
            assert_eq!(ours.norm(), 0.0);
            continue;
        }
        let e = (ours - ross).norm() / ross.norm();
        // As above: observed ~1e-11 at every speed including the damped peak.
        worst = worst.max(e);
        assert!(
            e < 1e-8,
            "speed {} node {node}: {ours} vs ROSS {ross} ({e:.1e})",
            speeds[s]
        );
    }
    eprintln!("compressor: worst relative difference {worst:.2e}");
}
