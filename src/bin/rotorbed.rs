//! `rotorbed`: the faulted-rotor test bed from the shell.

use clap::{Parser, Subcommand};
use rotorbed::cli::{campbell, export_ross, fit, fmu, import_ross, modes, rotor, runup, simulate, sweep, validate};

/// A dual-disc flexible rotor on two short journal bearings, with pedestal
/// looseness and disc-casing rub: natural frequencies, Campbell diagram,
/// simulations with the pictures rotor engineers read, speed sweeps, run-ups, and the
/// validation of the reduced core against the full-order model.
#[derive(Parser)]
#[command(name = "rotorbed", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Damped natural frequencies (Hz), damping ratios and whirl directions.
    Modes(modes::Args),
    /// Campbell diagram up to 12000 rpm (PNG + CSV) with the critical speeds.
    Campbell(campbell::Args),
    /// Time simulation at one speed: CSV of every output and PNGs of
    /// waveform, orbit, spectrum and Poincaré map.
    Simulate(simulate::Args),
    /// Steady states over a speed grid: waterfall, 1/2X, 1X, 2X peaks,
    /// frequency bands, bifurcation diagram.
    Sweep(sweep::Args),
    /// A linear run-up: CSV of every output, waterfall of short-time spectra,
    /// 1/2X, 1X, 2X order tracks, frequency bands.
    Runup(runup::Args),
    /// Reduced core against the full-order model; non-zero exit on a miss.
    Validate(validate::Args),
    /// Checks a rotor file, prints what it describes and its models' sizes,
    /// and draws it (PNG).
    Rotor(rotor::Args),
    /// Writes the Co-Simulation FMU (FMI 2.0 or 3.0) of a rotor file.
    Fmu(fmu::Args),
    /// Writes the rotor file of a rotor ROSS saved (ross-rotordynamics'
    /// Rotor.save), with ROSS's node numbers and tags.
    ImportRoss(import_ross::Args),
    /// Writes a rotor as ROSS saves one, for ROSS's Rotor.load (films as
    /// linear coefficients linearised over a speed table).
    ExportRoss(export_ross::Args),
    /// Fits the rotor's unknowns (bounds in the observations file) to
    /// observed features and measured records: best values, residuals,
    /// sensitivity, the fitted file.
    Fit(fit::Args),
    /// The residuals of a fit's observations at given values (what a Dask
    /// worker of `fit --scheduler` runs).
    #[command(hide = true)]
    FitResiduals(fit::ResidualsArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Modes(a) => modes::run(a),
        Command::Campbell(a) => campbell::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::Runup(a) => runup::run(a),
        Command::Validate(a) => validate::run(a),
        Command::Rotor(a) => rotor::run(a),
        Command::Fmu(a) => fmu::run(a),
        Command::ImportRoss(a) => import_ross::run(a),
        Command::ExportRoss(a) => export_ross::run(a),
        Command::Fit(a) => fit::run(a),
        Command::FitResiduals(a) => fit::run_residuals(a),
    };
    if let Err(e) = result {
        eprintln!("rotorbed: {e}");
        std::process::exit(2);
    }
}
