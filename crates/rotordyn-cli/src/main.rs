//! `rotordyn`: command line over the rotordyn library.

/// `print!` through [`io::emit`] (no panic when stdout is a closed pipe).
macro_rules! out {
    ($($t:tt)*) => {
        $crate::io::emit(&format!($($t)*))
    };
}

/// `println!` through [`io::emit`].
macro_rules! outln {
    () => {
        $crate::io::emit("\n")
    };
    ($($t:tt)*) => {
        $crate::io::emit(&format!("{}\n", format_args!($($t)*)))
    };
}

mod cmd_blade;
mod cmd_demo;
mod cmd_hb;
mod cmd_stability;
mod cmd_static;
mod cmd_sweep;
mod cmd_transient;
mod cmd_unbalance;
mod commands;
mod io;
mod parse;
mod profile;
mod run_record;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Rotordynamics of shafts, disks, bearings and blades.
#[derive(Parser)]
#[command(name = "rotordyn", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Output switches shared by the analyses.
#[derive(clap::Args, Clone)]
pub struct OutputArgs {
    /// Print machine-readable JSON on stdout instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Write CSV files and SVG plots into this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

#[derive(Subcommand)]
enum Command {
    /// Run the built-in example (the seed paper's bladed rotor with squeeze-film dampers):
    /// coupled modes, Campbell diagram and a transient orbit.
    Demo {
        /// Directory for the plots and CSV files.
        #[arg(long, value_name = "DIR", default_value = "rotordyn-demo")]
        out: PathBuf,
    },
    /// Write a built-in example model file (friswell, brsb, fan: a flexible fan disk,
    /// compressor: ROSS's compressor in ROSS's file format, sfd: a rotor on squeeze-film
    /// dampers, duffing: the Duffing oscillator, period-doubling: a Helmholtz–Duffing
    /// oscillator with two period doublings).
    Example {
        /// Example name: friswell, brsb, fan, compressor, sfd, duffing, period-doubling.
        name: String,
        /// Output file (default: stdout).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Read and validate a model file (native or ROSS) and print a summary.
    Check {
        /// Model file.
        model: PathBuf,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Complex modes at one speed.
    Modal {
        /// Model file (native or ROSS).
        model: PathBuf,
        /// Rotor speed (rpm by default; suffixes rpm, rad/s, hz).
        #[arg(long, default_value = "0")]
        speed: String,
        /// Number of modes to report (after rigid-body modes), 1 to 500.
        #[arg(long, default_value_t = 12, value_parser = parse::count_in::<1, 500>)]
        modes: usize,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// Campbell diagram with mode tracking and critical speeds.
    Campbell {
        /// Model file (native or ROSS).
        model: PathBuf,
        /// Speeds FROM:TO:COUNT, e.g. 0:6000rpm:61 (a unit on TO alone applies to FROM).
        #[arg(long)]
        speeds: String,
        /// Number of mode tracks, 1 to 200.
        #[arg(long, default_value_t = 8, value_parser = parse::count_in::<1, 200>)]
        modes: usize,
        /// Excitation orders for critical speeds, comma separated (e.g. 1,2,0.5): each in
        /// (0, 1000], none repeated, at most 32.
        #[arg(long, default_value = "1", value_delimiter = ',')]
        orders: Vec<f64>,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// Natural frequencies of a clamped rotating tapered blade against speed (fan plot).
    Blade(cmd_blade::BladeArgs),
    /// Static deflection, bearing reactions and bending moment under gravity and loads.
    Static(cmd_static::StaticArgs),
    /// Level I stability: log decrement of the first forward mode against cross-coupling.
    Stability(cmd_stability::StabilityArgs),
    /// Time integration at constant speed or over a run-up: orbits, spectra, Poincaré,
    /// waterfall and tracked 1× response.
    Transient(cmd_transient::TransientArgs),
    /// Nonlinear response against speed: Poincaré samples, bifurcation diagram, period-n /
    /// quasi-periodic / chaotic classification and largest Lyapunov exponent per speed.
    Sweep(cmd_sweep::SweepArgs),
    /// Merge the points of sharded `sweep` runs in DIR into its CSV and SVG files.
    Merge {
        /// The --out directory of the sweep shards.
        dir: PathBuf,
        /// Print the per-speed classification as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Periodic responses by harmonic balance over a speed range, through folds, with
    /// Floquet stability and bifurcations (finite-element rotors with nonlinear elements).
    Hb(cmd_hb::HbArgs),
    #[command(flatten)]
    Forced(cmd_unbalance::Forced),
    /// Undamped critical speed map: critical speeds against bearing stiffness.
    Ucs {
        /// Model file (native or ROSS).
        model: PathBuf,
        /// Stiffness range FROM:TO:COUNT in N/m, log spaced.
        #[arg(long, default_value = "1e6:1e10:41")]
        stiffness: String,
        /// Number of critical speeds per stiffness, 1 to 100.
        #[arg(long, default_value_t = 4, value_parser = parse::count_in::<1, 100>)]
        modes: usize,
        /// `synchronous`: forward critical speeds (Ω = ω); `standstill`: natural frequencies
        /// at speed 0 (ROSS's default map). Both drop the seals.
        #[arg(long, default_value = "synchronous")]
        map: String,
        #[command(flatten)]
        output: OutputArgs,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    run_record::handle_interrupt();
    let result = match cli.command {
        Command::Demo { out } => cmd_demo::run(&out),
        Command::Example { name, output } => commands::example(&name, output.as_deref()),
        Command::Check { model, json } => commands::check(&model, json),
        Command::Modal {
            model,
            speed,
            modes,
            output,
        } => commands::modal(&model, &speed, modes, &output),
        Command::Campbell {
            model,
            speeds,
            modes,
            orders,
            output,
        } => commands::campbell(&model, &speeds, modes, &orders, &output),
        Command::Blade(args) => cmd_blade::run(&args),
        Command::Static(args) => cmd_static::run(&args),
        Command::Stability(args) => cmd_stability::run(&args),
        Command::Transient(args) => cmd_transient::run(&args),
        Command::Sweep(args) => cmd_sweep::run(&args),
        Command::Merge { dir, json } => cmd_sweep::merge(&dir, json),
        Command::Hb(args) => cmd_hb::run(&args),
        Command::Forced(c) => c.run(),
        Command::Ucs {
            model,
            stiffness,
            modes,
            map,
            output,
        } => commands::ucs(&model, &stiffness, modes, &map, &output),
    };
    match result {
        Ok(()) => {
            run_record::finish(None);
            ExitCode::SUCCESS
        }
        Err(e) => {
            // The cause chain, leaving out causes the message above already quotes (the
            // library's I/O error prints its source, which anyhow would print again).
            let mut msg = e.to_string();
            for cause in e.chain().skip(1) {
                let c = cause.to_string();
                if !msg.contains(&c) {
                    msg.push_str(": ");
                    msg.push_str(&c);
                }
            }
            run_record::finish(Some(&msg));
            eprintln!("error: {msg}");
            ExitCode::FAILURE
        }
    }
}
