use rotordyn::{analysis, assembly::RotorSystem, model::Model};
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let mut m = Model::from_file(&path).unwrap();
    if std::env::var("LAT").is_ok() {
        m.dofs.torsion = false;
        m.dofs.axial = false;
    }
    if std::env::var("TOR").is_ok() {
        m.dofs.lateral = false;
        m.dofs.axial = false;
        m.bearings.clear();
    }
    let sys = RotorSystem::assemble(&m).unwrap();
    let t = std::time::Instant::now();
    let s: f64 = std::env::args()
        .nth(2)
        .map(|x| x.parse().unwrap())
        .unwrap_or(418.879);
    let r = analysis::modal(&sys, s, &Default::default()).unwrap();
    println!("n={} modes={} {:?}", sys.n(), r.modes.len(), t.elapsed());
}
