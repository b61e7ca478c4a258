//! Shift-invert Krylov–Schur (12 lowest modes) on the lateral block of uniform shafts and
//! the Friswell rotor, against the dense solver where that is affordable.

use criterion::{criterion_group, criterion_main, Criterion};
use faer::Mat;
use rotordyn::assembly::{DofGroup, RotorSystem};
use rotordyn::linalg::eig::{dense_quadratic_eigen, submatrix};
use rotordyn::linalg::krylov::{lowest_quadratic_krylov, KrylovOptions};
use rotordyn::linalg::reduced::BandSystem;
use rotordyn::model::examples;

fn bench(c: &mut Criterion) {
    let speed = 800.0;
    let mut g = c.benchmark_group("krylov");
    g.sample_size(10);
    for elements in [20, 60, 250, 1000] {
        let sys = RotorSystem::assemble(&examples::friswell_5_9_1(elements)).unwrap();
        let idx = sys.dofs.group_indices(DofGroup::Lateral);
        let sm = sys.block_matrices_at(speed, &idx);
        let nb = idx.len();
        let d = Mat::from_fn(nb, nb, |i, j| sm.c[(i, j)] + speed * sm.g[(i, j)]);
        let band = BandSystem::from_dense(&sm.m, &d, &sm.k).unwrap();
        g.bench_function(format!("krylov lateral n={nb}"), |b| {
            b.iter(|| lowest_quadratic_krylov(&band, &KrylovOptions::lowest(12)).unwrap())
        });
        if nb <= 250 {
            let (m, k) = (submatrix(&sm.m, &(0..nb).collect::<Vec<_>>()), sm.k.clone());
            g.bench_function(format!("dense lateral n={nb}"), |b| {
                b.iter(|| dense_quadratic_eigen(&m, &d, &k).unwrap())
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
