//! Dense versus reduced quadratic eigensolvers on the Friswell rotor (12 wanted modes).

use criterion::{criterion_group, criterion_main, Criterion};
use faer::Mat;
use rotordyn::assembly::RotorSystem;
use rotordyn::linalg::eig::dense_quadratic_eigen;
use rotordyn::linalg::reduced::{default_basis_size, lowest_quadratic_eigen, ReducedBasis};
use rotordyn::model::examples;

fn bench(c: &mut Criterion) {
    let speed = 800.0;
    for elements in [60, 120] {
        let sys = RotorSystem::assemble(&examples::friswell_5_9_1(elements)).unwrap();
        let n = sys.n();
        let mats = sys.matrices_at(speed);
        let d = Mat::from_fn(n, n, |i, j| mats.c[(i, j)] + speed * mats.g[(i, j)]);
        let ks = [sys.matrices_at(0.0).k, mats.k.clone()];
        let size = default_basis_size(12, n);
        c.bench_function(&format!("basis n={n}"), |b| {
            b.iter(|| ReducedBasis::new(&mats.m, &ks, size).unwrap())
        });
        let basis = ReducedBasis::new(&mats.m, &ks, size).unwrap();
        c.bench_function(&format!("reduced n={n}"), |b| {
            b.iter(|| lowest_quadratic_eigen(&mats.m, &d, &mats.k, 12, &basis).unwrap())
        });
        let mut g = c.benchmark_group("dense");
        g.sample_size(10);
        g.bench_function(format!("dense n={n}"), |b| {
            b.iter(|| dense_quadratic_eigen(&mats.m, &d, &mats.k).unwrap())
        });
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
