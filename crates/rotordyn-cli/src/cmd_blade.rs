//! `rotordyn blade`: natural frequencies of a clamped rotating tapered blade against speed.

use anyhow::{bail, Context, Result};
use rotordyn::analysis::blade_alone::{blade_fan, blade_fan_staggered};
use rotordyn::elements::blade::{BladeGeometry, Direction};
use rotordyn::output::blade_out::{fan_csv, fan_svg, fan_table};
use rotordyn::units;

use crate::io::write;
use crate::OutputArgs;

/// Arguments of `rotordyn blade`.
#[derive(clap::Args, Clone)]
pub struct BladeArgs {
    /// Blade length (root to tip), m (at most 1000).
    #[arg(long, value_parser = crate::parse::length_m)]
    pub length: f64,
    /// Radius of the blade root (disk radius), m.
    #[arg(long, default_value_t = 0.0, value_parser = crate::parse::length_or_zero_m)]
    pub root_radius: f64,
    /// Width in the plane of rotation, m: B0 or B0:B1 (root:tip).
    #[arg(long, value_name = "B0[:B1]")]
    pub width: String,
    /// Thickness along the spin axis, m: H0 or H0:H1 (root:tip).
    #[arg(long, value_name = "H0[:H1]")]
    pub thickness: String,
    /// Young's modulus, Pa.
    #[arg(long = "E", value_name = "PA", value_parser = crate::parse::material)]
    pub e: f64,
    /// Shear modulus, Pa (default E/2.6, i.e. Poisson's ratio 0.3).
    #[arg(long = "G", value_name = "PA", value_parser = crate::parse::material)]
    pub g: Option<f64>,
    /// Density, kg/m³.
    #[arg(long, value_parser = crate::parse::material)]
    pub rho: f64,
    /// Number of blade beam elements, 1 to 500.
    #[arg(long, default_value_t = 20, value_parser = crate::parse::count_in::<1, 500>)]
    pub elements: usize,
    /// Bending direction: in-plane (plane of rotation, depth = width) or out-of-plane
    /// (flapwise, depth = thickness).
    #[arg(long, default_value = "in-plane")]
    pub direction: String,
    /// Stagger angle β in degrees (chord from the plane of rotation towards the spin axis):
    /// the blade bends in both directions, coupled; replaces --direction.
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub stagger: Option<f64>,
    /// Speeds FROM:TO:COUNT, e.g. 0:10000rpm:21 (bare numbers are rpm).
    #[arg(long)]
    pub speeds: String,
    /// Number of modes, 1 to 100.
    #[arg(long, default_value_t = 3, value_parser = crate::parse::count_in::<1, 100>)]
    pub modes: usize,
    /// Leave out shear deformation (Euler–Bernoulli with --no-rotary-inertia).
    #[arg(long)]
    pub no_shear: bool,
    /// Leave out the sections' rotary inertia.
    #[arg(long)]
    pub no_rotary_inertia: bool,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// Parses `A` or `A:B` (root:tip) into (root, tip).
fn root_tip(flag: &str, text: &str) -> Result<(f64, f64)> {
    let parse = |s: &str| -> Result<f64> {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v > 0.0 && *v <= crate::parse::MAX_LENGTH_M)
            .with_context(|| {
                format!(
                    "--{flag} '{text}': '{s}' is not a length in m above 0 and at most {}",
                    crate::parse::MAX_LENGTH_M
                )
            })
    };
    match text.split(':').collect::<Vec<_>>().as_slice() {
        [a] => {
            let a = parse(a)?;
            Ok((a, a))
        }
        [a, b] => Ok((parse(a)?, parse(b)?)),
        _ => bail!("--{flag} '{text}': expected ROOT or ROOT:TIP in m"),
    }
}

/// Runs `rotordyn blade`.
pub fn run(a: &BladeArgs) -> Result<()> {
    let dir = match a.direction.as_str() {
        "in-plane" | "inplane" | "chordwise" => Direction::InPlane,
        "out-of-plane" | "outofplane" | "flapwise" => Direction::OutOfPlane,
        other => bail!("--direction '{other}': expected in-plane or out-of-plane"),
    };
    let (b0, b1) = root_tip("width", &a.width)?;
    let (h0, h1) = root_tip("thickness", &a.thickness)?;
    let geo = BladeGeometry {
        length: a.length,
        root_radius: a.root_radius,
        width_root: b0,
        width_tip: b1,
        thickness_root: h0,
        thickness_tip: h1,
        e: a.e,
        g: a.g.unwrap_or(a.e / 2.6),
        rho: a.rho,
        elements: a.elements,
        shear: !a.no_shear,
        rotary_inertia: !a.no_rotary_inertia,
    };
    let speeds = units::parse_speed_range(&a.speeds).context("--speeds")?;
    let fan = match a.stagger {
        None => blade_fan(&geo, dir, &speeds, a.modes)?,
        Some(deg) => {
            if !(deg.is_finite() && (-180.0..=180.0).contains(&deg)) {
                bail!("--stagger {deg}: expected an angle in degrees from -180 to 180");
            }
            blade_fan_staggered(&geo, deg.to_radians(), &speeds, a.modes)?
        }
    };
    if a.output.json {
        outln!("{}", serde_json::to_string_pretty(&fan)?);
    } else {
        out!("{}", fan_table(&fan));
    }
    if let Some(out) = &a.output.out {
        std::fs::create_dir_all(out)
            .with_context(|| format!("{}: cannot create directory", out.display()))?;
        write(out, "blade_fan.csv", &fan_csv(&fan))?;
        write(out, "blade_fan.svg", &fan_svg(&fan))?;
    }
    Ok(())
}
