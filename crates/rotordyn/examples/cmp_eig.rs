use faer::Mat;
use rotordyn::{assembly::RotorSystem, linalg::eig::*, model::Model};
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let m = Model::from_file(&path).unwrap();
    let sys = RotorSystem::assemble(&m).unwrap();
    let mats = sys.matrices_at(0.0);
    let n = sys.n();
    let d = Mat::from_fn(n, n, |i, j| mats.c[(i, j)]);
    let a = dense_quadratic_eigen(&mats.m, &d, &mats.k).unwrap();
    let b = block_quadratic_eigen(&mats.m, &d, &mats.k).unwrap();
    let f = |v: &Vec<faer::c64>| {
        let mut s: Vec<f64> = v.iter().filter(|l| l.im > 1.0).map(|l| l.norm()).collect();
        s.sort_by(f64::total_cmp);
        s
    };
    let (x, y) = (f(&a.values), f(&b.values));
    for i in 0..12 {
        println!("{:.6} {:.6}", x[i], y[i]);
    }
}
