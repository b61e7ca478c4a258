//! Campbell diagrams (50 speeds) of bladed rotors: the lumped brsb example (Coleman, 4
//! blades) and a 24-blade stage on disk 2 of the Friswell 5.9.1 rotor (Coleman, FE rotor
//! rebuilt at each speed); Floquet modal solutions at one speed on the full and the truncated
//! modal basis. Results: docs/benchmarks.md.

use criterion::{criterion_group, criterion_main, Criterion};
use rotordyn::analysis::campbell::{campbell, CampbellOptions};
use rotordyn::analysis::floquet::{monodromy, FloquetOptions};
use rotordyn::analysis::modal::{modal, MethodChoice, ModalOptions};
use rotordyn::assembly::bladed::BladedSystem;
use rotordyn::assembly::Rotor;
use rotordyn::elements::blade::{BladeGeometry, Direction};
use rotordyn::model::blades::{BladeRow, BladeSet};
use rotordyn::model::examples;

/// Friswell 5.9.1 (6 elements) with 24 in-plane steel blades (4 elements each) on disk 2.
fn friswell_24() -> rotordyn::model::Model {
    let mut model = examples::friswell_5_9_1(6);
    let disk = &model.disks[1];
    let n = 24;
    model.blades.push(BladeSet {
        node: disk.node,
        row: BladeRow {
            tag: "24 blades".into(),
            angles: (0..n)
                .map(|i| std::f64::consts::TAU * i as f64 / n as f64)
                .collect(),
            geometry: BladeGeometry::uniform(0.1, 0.175, 0.01, 0.03, 2.11e11, 8.12e10, 7810.0, 4),
            direction: Direction::InPlane,
            stagger: None,
            alpha: 0.0,
            beta: 1e-5,
            e_factors: vec![1.0; n],
            mass_factors: vec![1.0; n],
        },
    });
    model
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("bladed");
    g.sample_size(10);
    let brsb = examples::brsb();
    let sys = BladedSystem::from_lumped(brsb.lumped.as_ref().unwrap()).unwrap();
    let speeds = rotordyn::units::linspace(0.0, rotordyn::units::rpm_to_rad_s(6000.0), 50);
    let opts = CampbellOptions {
        n_modes: 8,
        ..Default::default()
    };
    g.bench_function("brsb campbell 50 speeds", |b| {
        b.iter(|| campbell(&sys, &opts.over(&speeds), &|_| {}).unwrap())
    });
    let model = friswell_24();
    let rotor = Rotor::assemble(&model).unwrap();
    let speeds = rotordyn::units::linspace(0.0, rotordyn::units::rpm_to_rad_s(10000.0), 50);
    g.bench_function("friswell + 24 blades campbell 50 speeds", |b| {
        b.iter(|| campbell(&rotor, &opts.over(&speeds), &|_| {}).unwrap())
    });
    // Floquet (forced; Coleman applies to both) at one speed, 10 modes.
    let floquet = |reduce: bool| ModalOptions {
        n_modes: Some(10),
        method: MethodChoice::Floquet,
        floquet: FloquetOptions {
            reduce,
            ..Default::default()
        },
        ..Default::default()
    };
    let w = rotordyn::units::rpm_to_rad_s(6000.0);
    g.bench_function("brsb floquet 6000 rpm full basis", |b| {
        b.iter(|| modal(&sys, &floquet(false).at(w)).unwrap())
    });
    g.bench_function("brsb floquet 6000 rpm reduced basis", |b| {
        b.iter(|| modal(&sys, &floquet(true).at(w)).unwrap())
    });
    let big = rotor.bladed_at(w).unwrap().expect("blade rows");
    g.bench_function("friswell + 24 blades floquet 6000 rpm reduced basis", |b| {
        b.iter(|| modal(&big, &floquet(true).at(w)).unwrap())
    });
    // The full basis (all coordinates) needs too many steps to time whole: 16 steps give
    // its cost per step.
    let per_step = FloquetOptions {
        reduce: false,
        steps: Some(16),
        ..Default::default()
    };
    g.bench_function("friswell + 24 blades monodromy full basis 16 steps", |b| {
        b.iter(|| monodromy(&big, w, &per_step).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
