//! `rotorbed export-ross FILE --out NAME.toml`: a rotor written as ROSS
//! saves one, for ROSS's `Rotor.load` (its linear rotor: films as
//! coefficients linearised about the static equilibrium over a speed
//! table; `crate::rotor::ross_save`).

use std::path::PathBuf;

use rotorbed_core::params::RPM;
use rotorbed_core::reduced::rayleigh_coefficients;

use super::CliError;
use crate::full::FullShaft;
use crate::linear_model::{LinearModel, Order};
use crate::rotor::{ross_save, BearingLaw, Damping, Rotor};

/// Options of `rotorbed export-ross`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// The rotor file (or a rotor ROSS saved).
    pub file: PathBuf,
    /// The ROSS file to write.
    #[arg(long)]
    pub out: PathBuf,
    /// The speeds of the bearings' tables, rpm, ascending (one speed: the
    /// coefficients constant; a film carries no load at rest, so its
    /// table starts above 0). A rotor whose bearings are all constant
    /// linear ones is written with its constants.
    #[arg(long, value_delimiter = ',', default_value = "500,1000,1500,2000,3000,4000,5000,6000,7000,8000,9000,10000")]
    pub speeds_rpm: Vec<f64>,
    /// The run's parameters (gravity, for the films' static equilibrium).
    #[arg(long)]
    pub params: Option<PathBuf>,
}

/// `rotorbed export-ross`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let rotor = Rotor::from_file(&args.file).map_err(|e| e.to_string())?;
    let gravity = super::rotor_run_parameters(args.params.as_deref())?.gravity;
    if args.speeds_rpm.is_empty() || args.speeds_rpm.windows(2).any(|w| w[1] <= w[0]) {
        return Err(format!("--speeds-rpm {:?} must be one speed or more, ascending", args.speeds_rpm));
    }
    if let Some(s) = args.speeds_rpm.iter().find(|s| !(s.is_finite() && s.abs() <= 1e6)) {
        return Err(format!("--speeds-rpm: {s} is not a speed in rpm"));
    }
    let constant =
        rotor.bearings.iter().all(|b| matches!(&b.law, BearingLaw::Linear { table, .. } if table.len() == 1));
    let speeds: Vec<f64> = if constant { vec![0.0] } else { args.speeds_rpm.iter().map(|s| s * RPM).collect() };
    let model = LinearModel::new(&rotor, Order::Full);
    let mut tables = vec![Vec::new(); rotor.bearings.len()];
    for &speed in &speeds {
        let at = model
            .bearing_coefficients(speed, gravity)
            .map_err(|e| format!("{}: at {} rpm: {e}", args.file.display(), speed / RPM))?;
        for (table, c) in tables.iter_mut().zip(at) {
            table.push(c);
        }
    }
    let alpha_beta = match rotor.damping {
        Damping::Coefficients { alpha, beta } => [alpha, beta],
        Damping::Rayleigh { xi, .. } => {
            let [w1, w2] = FullShaft::of(&rotor).rayleigh_omega();
            let (a, b) = rayleigh_coefficients(xi[0], xi[1], w1, w2);
            [a, b]
        }
    };
    let text = ross_save::ross_file(&rotor, alpha_beta, &tables)?;
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    std::fs::write(&args.out, text).map_err(|e| format!("{}: {e}", args.out.display()))?;
    let loose = rotor.pedestals.iter().filter(|p| p.looseness.is_some_and(|l| l.enabled)).count();
    let dropped: Vec<String> =
        [("rubs", rotor.rubs.len()), ("unbalances", rotor.unbalances.len()), ("loose bolts", loose)]
            .iter()
            .filter(|(_, n)| *n > 0)
            .map(|(what, n)| format!("{n} {what}"))
            .collect();
    say!(
        "wrote {}: {} elements, {} disks, {} bearings ({} speeds), {} pedestals as point masses on supports{}",
        args.out.display(),
        rotor.elements.len(),
        rotor.discs.len(),
        rotor.bearings.len(),
        speeds.len(),
        rotor.pedestals.len(),
        if dropped.is_empty() {
            String::new()
        } else {
            format!("; not in ROSS's linear rotor: {}", dropped.join(", "))
        }
    );
    Ok(())
}
