//! Time per speed of a Campbell sweep (bench/disk): Friswell 5.9.1 with its first disk rigid,
//! then flexible (6 ring elements, n = 0…3). `cargo run --release --example disk_campbell_timing`.

use rotordyn::analysis::campbell::{campbell, CampbellOptions};
use rotordyn::assembly::RotorSystem;
use rotordyn::elements::flexible_disk::DiskGeometry;
use rotordyn::model::examples::friswell_5_9_1;
use rotordyn::model::flexible_disk::FlexibleDisk;

fn main() {
    let rigid = friswell_5_9_1(6);
    let mut flex = rigid.clone();
    let d = flex.disks.remove(0);
    let steel = flex.shaft[0].material.clone();
    flex.flexible_disks.push(FlexibleDisk {
        node: d.node,
        geometry: DiskGeometry {
            profile: vec![(0.025, 0.07), (0.14, 0.07)],
            e: steel.e,
            nu: steel.poisson(),
            rho: steel.rho,
            shear_coefficient: 5.0 / 6.0,
            elements: 6,
            rim_pull: 0.0,
        },
        nodal_diameters: vec![0, 1, 2, 3],
        tag: "disk 1".into(),
    });
    let speeds: Vec<f64> = (0..=20).map(|i| i as f64 * 50.0).collect();
    let opts = CampbellOptions {
        n_modes: 8,
        orders: vec![1.0],
        refine: false,
        ..Default::default()
    };
    for (name, m) in [("rigid disk", &rigid), ("flexible disk", &flex)] {
        let sys = RotorSystem::assemble(m).unwrap();
        let t = std::time::Instant::now();
        let r = campbell(&sys, &opts.over(&speeds), &|_| {}).unwrap();
        let dt = t.elapsed().as_secs_f64();
        println!(
            "{name}: {} DOFs, {} speeds, {:.2} ms per speed, first critical {:?} rad/s",
            sys.n(),
            speeds.len(),
            1e3 * dt / speeds.len() as f64,
            r.critical_speeds.first().map(|c| c.speed_rad_s)
        );
    }
}
