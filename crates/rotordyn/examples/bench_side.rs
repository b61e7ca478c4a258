//! Timings of the cases `bench/ross/bench_ross.py` times in ROSS, on the same model files:
//! modal at 4000 rpm and a 50-speed Campbell diagram. Prints JSON (best of `--repeat`).
//!
//! `cargo run --release -p rotordyn --example bench_side -- [--repeat N]`

use rotordyn::analysis::{campbell, modal, CampbellOptions, ModalOptions};
use rotordyn::assembly::RotorSystem;
use rotordyn::model::Model;
use std::time::Instant;

fn best<F: FnMut()>(repeat: usize, mut f: F) -> f64 {
    (0..repeat)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let repeat = args
        .iter()
        .position(|a| a == "--repeat")
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/ross");
    let mut out = Vec::new();
    for (name, file, hi) in [
        ("friswell", "friswell_5_9_1.toml", 1000.0),
        ("compressor", "compressor.toml", 1200.0),
    ] {
        let model = Model::from_file(root.join(file)).expect("model");
        let sys = RotorSystem::assemble(&model).expect("assemble");
        let t_modal = best(repeat, || {
            modal(
                &sys,
                &ModalOptions {
                    n_modes: Some(12),
                    ..Default::default()
                }
                .at(418.879_020_478_639_06),
            )
            .expect("modal");
        });
        let speeds = rotordyn::units::linspace(0.0, hi, 50);
        let opts = CampbellOptions {
            n_modes: 6,
            ..Default::default()
        };
        let t_campbell = best(repeat, || {
            campbell(&sys, &opts.over(&speeds), &|_| {}).expect("campbell");
        });
        let plain = CampbellOptions {
            refine: false,
            ..opts.clone()
        };
        let t_campbell_grid = best(repeat, || {
            campbell(&sys, &plain.over(&speeds), &|_| {}).expect("campbell");
        });
        out.push(serde_json::json!({
            "model": name, "dofs": sys.n(),
            "modal_4000rpm_s": t_modal,
            "campbell_50_s": t_campbell,
            "campbell_50_no_refine_s": t_campbell_grid,
            // bench_ross.py case unbalance_500: 1e-4 kg·m at node 29, 0–1200 rad/s, probe node 29.
            "unbalance_500_s": (name == "compressor").then(|| {
                use rotordyn::analysis::unbalance::{unbalance_response, Probe, Unbalance, UnbalanceOptions};
                let o = UnbalanceOptions {
                    unbalances: vec![Unbalance { node: 29, magnitude_kg_m: 1e-4, phase_deg: 0.0 }],
                    speeds: rotordyn::units::linspace(0.0, 1200.0, 500),
                    probes: vec![Probe { node: 29, angle_deg: 0.0 }],
                    shape_speed: None,
                };
                best(repeat, || { unbalance_response(&sys, &o).expect("unbalance"); })
            }),
        }));
    }
    println!("{}", serde_json::to_string_pretty(&out).unwrap());
}
