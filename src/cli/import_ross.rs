//! `rotorbed import-ross FILE --out NAME.toml`: the rotor file of a rotor
//! ROSS saved (`Rotor.save`), with ROSS's node numbers and tags, to edit:
//! swap a linear bearing for the nonlinear film, add a rub, looseness and
//! unbalance (docs/ross.md). `--rotor` reads a ROSS file through the same
//! translation, so the written file runs as the ROSS file does.

use std::path::PathBuf;

use super::CliError;
use crate::rotor::{ross, Rotor};

/// Options of `rotorbed import-ross`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// The rotor ROSS saved (TOML).
    pub file: PathBuf,
    /// The rotor file to write; its stem is the rotor's name.
    #[arg(long)]
    pub out: PathBuf,
}

/// `rotorbed import-ross`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let file = args.file.display().to_string();
    let text = std::fs::read_to_string(&args.file).map_err(|e| format!("{file}: cannot be read: {e}"))?;
    if !ross::is_ross(&text) {
        return Err(format!("{file}: is not a rotor ROSS saved (it has no `ross_version` and no ShaftElement table)"));
    }
    let stem = args.out.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let imported = ross::rotor_file(&text, &file, &ross::identifier(&stem, "rotor")).map_err(|e| e.to_string())?;
    // What is written reads as a rotor file.
    let rotor = Rotor::from_toml(&imported, &args.out.display().to_string()).map_err(|e| e.to_string())?;
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    std::fs::write(&args.out, imported).map_err(|e| format!("{}: {e}", args.out.display()))?;
    say!(
        "wrote {}: rotor \"{}\", {} elements, {} discs, {} bearings (linear, ROSS's coefficients), {} probes",
        args.out.display(),
        rotor.name,
        rotor.elements.len(),
        rotor.discs.len(),
        rotor.bearings.len(),
        rotor.probes.len()
    );
    Ok(())
}
