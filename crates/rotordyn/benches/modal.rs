//! Modal analysis and Campbell diagrams on the Friswell rotor and ROSS's compressor example
//! (the model files ROSS saved, tests/data/ross). Side-by-side with ROSS: bench/compare.py.

use criterion::{criterion_group, criterion_main, Criterion};
use rotordyn::analysis::{campbell, modal, CampbellOptions, ModalOptions};
use rotordyn::assembly::RotorSystem;
use rotordyn::model::Model;

fn load(file: &str) -> RotorSystem {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/ross")
        .join(file);
    RotorSystem::assemble(&Model::from_file(path).unwrap()).unwrap()
}

fn bench(c: &mut Criterion) {
    for (name, file, top) in [
        ("friswell", "friswell_5_9_1.toml", 1000.0),
        ("compressor", "compressor.toml", 1200.0),
    ] {
        let sys = load(file);
        let mut g = c.benchmark_group(name);
        g.sample_size(10);
        g.bench_function("modal 4000 rpm, 12 modes", |b| {
            b.iter(|| {
                modal(
                    &sys,
                    &ModalOptions {
                        n_modes: Some(12),
                        ..Default::default()
                    }
                    .at(418.879),
                )
                .unwrap()
            })
        });
        let speeds = rotordyn::units::linspace(0.0, top, 50);
        let opts = CampbellOptions {
            n_modes: 6,
            ..Default::default()
        };
        g.bench_function("campbell 50 speeds", |b| {
            b.iter(|| campbell(&sys, &opts.over(&speeds), &|_| {}).unwrap())
        });
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
