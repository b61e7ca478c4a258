//! Lowest frequencies per nodal diameter of a bore-clamped flexible disk at rest (for
//! bench/disk): `cargo run --release --example disk_frequencies -- E nu rho elements r1:h1 r2:h2 …`.
//! Prints one JSON object: frequencies (Hz) per n = 0…3 and the solve time.

use rotordyn::analysis::disk_modal::rotating_frequencies;
use rotordyn::elements::flexible_disk::DiskGeometry;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 6 {
        eprintln!("usage: disk_frequencies E nu rho elements r:h r:h [r:h …]");
        std::process::exit(2);
    }
    let num = |s: &str| -> f64 {
        s.parse().unwrap_or_else(|_| {
            eprintln!("not a number: {s}");
            std::process::exit(2)
        })
    };
    let profile: Vec<(f64, f64)> = args[4..]
        .iter()
        .map(|p| {
            let (r, h) = p.split_once(':').unwrap_or_else(|| {
                eprintln!("profile point must be r:h, got {p}");
                std::process::exit(2)
            });
            (num(r), num(h))
        })
        .collect();
    let geo = DiskGeometry {
        profile,
        e: num(&args[0]),
        nu: num(&args[1]),
        rho: num(&args[2]),
        shear_coefficient: 5.0 / 6.0,
        elements: num(&args[3]) as usize,
        rim_pull: 0.0,
    };
    let t = std::time::Instant::now();
    let mut out = Vec::new();
    for n in 0..4 {
        let w = rotating_frequencies(&geo, n, 0.0, 2).unwrap_or_else(|e| {
            eprintln!("{e}");
            std::process::exit(1)
        });
        let hz: Vec<String> = w
            .iter()
            .map(|w| format!("{:.6}", w / (2.0 * std::f64::consts::PI)))
            .collect();
        out.push(format!("\"{n}\": [{}]", hz.join(", ")));
    }
    println!(
        "{{\"frequencies_hz\": {{{}}}, \"seconds\": {:.6}}}",
        out.join(", "),
        t.elapsed().as_secs_f64()
    );
}
