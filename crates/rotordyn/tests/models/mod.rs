//! Test models shared by several integration tests, built from Friswell's example 5.9.1.
#![allow(dead_code)]

use rotordyn::model::examples;
use rotordyn::model::Model;

/// Friswell's rotor text with `c` N·s/m of damping on both bearings.
pub fn friswell_damped_text(c: f64) -> String {
    examples::FRISWELL_TOML
        .lines()
        .map(|l| {
            if l.trim_start().starts_with("kxx") {
                format!("{l}\ncxx = {c:e}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Friswell's rotor with `n` staggered blades (β = 30°, three elements) of Young's modulus
/// `e` (G = e/2.6) on disk 2 (node 4).
pub fn friswell_bladed(n: usize, e: f64) -> Model {
    let text = examples::FRISWELL_TOML.to_string()
        + &format!(
            r#"
[[blades]]
node = 4
count = {n}
length = 0.1
root_radius = 0.175
width_root = 0.03
thickness_root = 0.01
stagger = 30.0
E = {e:e}
G = {g:e}
rho = 7810.0
elements = 3
"#,
            g = e / 2.6
        );
    Model::from_toml_str(&text, "bladed.toml").unwrap()
}
