//! `rotorbed fmu --rotor FILE --out NAME.fmu [--fmi 3]`: the Co-Simulation
//! FMU of a rotor file. No Rust is compiled: the FMU's binaries are the
//! prebuilt ones of any rotor (`rotorbed_rotor`, built by `cargo xtask
//! fmu`), which read the rotor's model image from the FMU's `resources/`
//! when they are instantiated. This command writes that image, the model
//! description and documentation named from the file's probes, bearings,
//! pedestals and rubs, and the reference results the model computes.

use std::path::{Path, PathBuf};

use rotorbed_fmu::description::{self, Version};
use rotorbed_fmu::model::Model;
use rotorbed_fmu::package;
use rotorbed_fmu::rotor_file::{Definition, RotorFile, IMAGE_FILE, ROTOR_FILE};

use super::CliError;
use crate::core_model::{image, ImageSizes};
use crate::rotor::Rotor;

/// Options of `rotorbed fmu`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// The rotor file (TOML, docs/rotor-file.md).
    #[arg(long)]
    pub rotor: PathBuf,
    /// The FMU to write.
    #[arg(long)]
    pub out: PathBuf,
    /// FMI version: 2 (FMI 2.0, binaries/linux64, win64) or 3 (FMI 3.0,
    /// binaries/x86_64-linux, x86_64-windows).
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(2..=3))]
    pub fmi: u8,
    /// The run's parameters (gravity, initial_speed, solver.*) as the FMU's
    /// start values, as for `simulate --rotor`.
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// Folder of the prebuilt binaries (`<platform>/rotorbed_rotor.so|dll`);
    /// by default `fmu/binaries` beside the folder of this executable
    /// (`target/fmu/binaries` of a build, where `cargo xtask fmu` puts them).
    #[arg(long)]
    pub binaries: Option<PathBuf>,
}

/// The default folder of the prebuilt binaries.
fn default_binaries() -> Option<PathBuf> {
    let exe = std::env::current_exe().ok()?;
    Some(exe.parent()?.parent()?.join("fmu").join("binaries"))
}

/// The FMU's entries for `rotor` (its file's text `text`).
pub fn entries(rotor: &Rotor, text: &str, args: &Args) -> Result<Vec<(String, Vec<u8>)>, CliError> {
    let run = super::rotor_run_parameters(args.params.as_deref())?;
    let bytes = image(rotor, &run, ImageSizes::Padded)?;
    let def: &'static Definition = Box::leak(Box::new(Definition::from_image(bytes.clone())?));
    let version = if args.fmi == 3 { Version::Fmi3 } else { Version::Fmi2 };
    // The model is built as an importer builds it: a rotor whose start
    // values do not give a static equilibrium is refused here.
    let reference = package::reference::<RotorFile>(def).map_err(|e| format!("{}: {e}", args.rotor.display()))?;
    let mut entries = vec![
        ("modelDescription.xml".to_string(), description::xml::<RotorFile>(def, version).into_bytes()),
        ("documentation/index.html".to_string(), description::documentation::<RotorFile>(def, version).into_bytes()),
        (format!("resources/{IMAGE_FILE}"), bytes),
        (format!("resources/{ROTOR_FILE}"), text.as_bytes().to_vec()),
    ];
    let folder = args.binaries.clone().or_else(default_binaries).ok_or("cannot locate the prebuilt binaries")?;
    let id = RotorFile::INFO.identifier;
    let platforms: [(&str, &str); 2] = match version {
        Version::Fmi2 => [("linux64", "so"), ("win64", "dll")],
        Version::Fmi3 => [("x86_64-linux", "so"), ("x86_64-windows", "dll")],
    };
    for (platform, ext) in platforms {
        let path = folder.join(platform).join(format!("{id}.{ext}"));
        let binary = std::fs::read(&path).map_err(|e| {
            format!(
                "the prebuilt binary {} is missing ({e}): `cargo xtask fmu` builds it (or give --binaries)",
                path.display()
            )
        })?;
        entries.push((format!("binaries/{platform}/{id}.{ext}"), binary));
    }
    entries.extend(reference.entries(id));
    Ok(entries)
}

/// `rotorbed fmu`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let text = std::fs::read_to_string(&args.rotor).map_err(|e| format!("{}: {e}", args.rotor.display()))?;
    let rotor = Rotor::from_file(&args.rotor).map_err(|e| e.to_string())?;
    let bytes = package::zip(&entries(&rotor, &text, args)?)?;
    write(&args.out, &bytes)?;
    say!("wrote {} (FMI {}.0, rotor \"{}\")", args.out.display(), args.fmi, rotor.name);
    Ok(())
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    std::fs::write(path, bytes).map_err(|e| format!("{}: {e}", path.display()))
}
