//! `rotordyn demo`: the seed paper's blade–rotor–bearing system with squeeze-film dampers and
//! blade-tip rub, run through the same commands a user would type.

use std::path::Path;

use anyhow::{Context, Result};
use clap::Parser;
use rotordyn::model::examples;

use crate::cmd_transient::{self, TransientArgs};
use crate::io::out_dir;
use crate::{commands, OutputArgs};

/// The arguments of the demo's transient, parsed as the command line would.
#[derive(Parser)]
struct DemoTransient {
    #[command(flatten)]
    args: TransientArgs,
}

/// Writes the built-in BRSB model into `out` and runs on it: the coupled modes at 6000 rpm,
/// a Campbell diagram to 12 000 rpm (blade and coupled modes, critical speeds) and a
/// transient at 3000 rpm (SFD orbits, blade-tip rub), all files into `out`.
pub fn run(out: &Path) -> Result<()> {
    out_dir(out)?;
    let model = out.join("brsb.toml");
    rotordyn::output::atomic::write(&model, examples::BRSB_TOML.as_bytes())
        .with_context(|| format!("{}: cannot write the demo model", model.display()))?;
    let files = OutputArgs {
        json: false,
        out: Some(out.to_path_buf()),
    };
    outln!("The seed paper's blade–rotor–bearing system: 4 tapered blades, two squeeze-film");
    outln!(
        "dampers, blade-tip/casing rub (model written to {}).\n",
        model.display()
    );
    outln!("== rotordyn modal brsb.toml --speed 6000rpm\n");
    commands::modal(&model, "6000rpm", 8, &files)?;
    outln!("\n== rotordyn campbell brsb.toml --speeds 0:12000rpm:25\n");
    commands::campbell(&model, "0:12000rpm:25", 8, &[1.0], &files)?;
    outln!("\n== rotordyn transient brsb.toml --speed 3000rpm --revs 40\n");
    let m = model.display().to_string();
    let o = out.display().to_string();
    let t = DemoTransient::try_parse_from([
        "transient",
        &m,
        "--speed",
        "3000rpm",
        "--revs",
        "40",
        "--out",
        &o,
    ])
    .context("the demo's transient arguments")?;
    cmd_transient::run(&t.args)?;
    outln!(
        "\nModel, mode shapes, Campbell diagram, orbits, spectra and CSV files written to {}",
        out.display()
    );
    Ok(())
}
