//! `rotorbed modes`: damped natural frequencies, damping ratios and whirl
//! directions, on linear supports or on the oil film linearised at the
//! static equilibrium.

use std::path::PathBuf;

use nalgebra::DMatrix;
use rotorbed_core::params::RPM;
use rotorbed_core::Simulator;

use super::{load_parameters, rotor_run_parameters, with_big_stack, CliError, Faults, ModelKind};
use crate::full::{FullShaft, FullSimulator};
use crate::linear::{whirling_modes, WhirlingMode};
use crate::linear_model::{LinearModel, Order};
use crate::reduction::{Reduction, N_MODES};
use crate::rotor::Rotor;
use crate::study::{LinearRotor, OSCILLATORY_DAMPING_RATIO};

/// Options of `rotorbed modes`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// Model: `full` (25 nodes, 102 coordinates) or `reduced` (the core's 26).
    #[arg(long, value_enum, default_value = "reduced")]
    pub model: ModelKind,
    /// Shaft speed, rpm (gyroscopic coupling, and the oil film's operating point).
    #[arg(long)]
    pub speed_rpm: f64,
    /// Stand the shaft on isotropic linear springs of this stiffness, N/m, at
    /// nodes 1 and 25 (no oil film, no pedestal). Without it the rotor stands
    /// on the oil films linearised at the static equilibrium at this speed,
    /// with the pedestal, faults off.
    #[arg(long)]
    pub supports: Option<f64>,
    /// List modes below this frequency, Hz.
    #[arg(long, default_value_t = 1500.0)]
    pub max_hz: f64,
    /// Parameter file (TOML, dotted names as in the FMU) for the oil-film case.
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Rotor file (TOML, docs/rotor-file.md); without it the paper's rotor
    /// of the core. With it, `--params` may set `gravity` only: the rotor's
    /// own values are in its file.
    #[arg(long, value_name = "FILE.toml")]
    pub rotor: Option<PathBuf>,
}

/// The modes the arguments ask for, ascending in frequency.
pub fn compute(args: &Args) -> Result<Vec<WhirlingMode>, CliError> {
    if !args.speed_rpm.is_finite() {
        return Err(format!("--speed-rpm {} is not a finite number", args.speed_rpm));
    }
    if !(args.max_hz.is_finite() && args.max_hz > 0.0) {
        return Err(format!("--max-hz {} must be a positive number", args.max_hz));
    }
    let speed = args.speed_rpm * RPM;
    if let Some(path) = &args.rotor {
        let rotor = Rotor::from_file(path).map_err(|e| e.to_string())?;
        let order = match args.model {
            ModelKind::Full => Order::Full,
            ModelKind::Reduced => Order::Reduced,
        };
        let model = LinearModel::new(&rotor, order);
        let matrices = match args.supports {
            Some(k) if !(k.is_finite() && k > 0.0) => {
                return Err(format!("--supports {k} must be a positive stiffness in N/m"))
            }
            Some(k) => model.on_supports(k),
            None => model.linearized(speed, rotor_run_parameters(args.params.as_deref())?.gravity)?,
        };
        return Ok(model.modes(&matrices, speed, args.max_hz, OSCILLATORY_DAMPING_RATIO));
    }
    if let Some(k) = args.supports {
        if !(k.is_finite() && k > 0.0) {
            return Err(format!("--supports {k} must be a positive stiffness in N/m"));
        }
        let shaft = FullShaft::new();
        let rotor = match args.model {
            ModelKind::Full => LinearRotor::full(&shaft, k),
            ModelKind::Reduced => LinearRotor::reduced(&shaft, &Reduction::new(&shaft, N_MODES), k),
        };
        let nodes: Vec<(usize, usize)> = rotor.x_of.iter().map(|&x| (x, x + 1)).collect();
        return Ok(whirling_modes(
            &rotor.m,
            &rotor.c,
            &rotor.g,
            &rotor.k,
            speed,
            &nodes,
            args.max_hz,
            OSCILLATORY_DAMPING_RATIO,
        ));
    }
    let mut p = load_parameters(args.params.as_deref())?;
    Faults::None.apply(&mut p);
    p.initial_speed = speed;
    let max_hz = args.max_hz;
    match args.model {
        ModelKind::Reduced => Ok(film_modes(&Simulator::new(p).map_err(|e| e.to_string())?, max_hz)),
        ModelKind::Full => with_big_stack(move || {
            let sim = Box::new(FullSimulator::with_model(p, crate::full::rotor_model()).map_err(|e| e.to_string())?);
            Ok(film_modes(&sim, max_hz))
        }),
    }
}

/// Modes of the rotor linearised about the simulator's present (static) state.
pub fn film_modes<const N: usize, const H: usize>(sim: &Simulator<N, H>, max_hz: f64) -> Vec<WhirlingMode> {
    let lin = sim.linearized();
    let dm = |a: &nalgebra::SMatrix<f64, N, N>| DMatrix::from_column_slice(N, N, a.as_slice());
    // Journals and node 19: the first six coordinates, as (x, y) pairs.
    let nodes = [(0, 1), (2, 3), (4, 5)];
    let speed = sim.state().speed;
    whirling_modes(
        &dm(&lin.mass),
        &dm(&lin.damping),
        &dm(&lin.gyroscopic),
        &dm(&lin.stiffness),
        speed,
        &nodes,
        max_hz,
        OSCILLATORY_DAMPING_RATIO,
    )
}

/// `rotorbed modes`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let modes = compute(args)?;
    let model = args.model.name();
    if args.json {
        let list: Vec<serde_json::Value> = modes
            .iter()
            .map(|m| {
                serde_json::json!({"frequency_hz": m.frequency_hz, "damping_ratio": m.damping_ratio, "whirl": m.whirl.name()})
            })
            .collect();
        let out =
            serde_json::json!({"model": model, "speed_rpm": args.speed_rpm, "supports": args.supports, "modes": list});
        say!("{out}");
    } else {
        let on = match args.supports {
            Some(k) => format!("linear supports of {k:e} N/m"),
            None => "oil films linearised at the static equilibrium".into(),
        };
        say!("{model} model at {} rpm on {on}:", args.speed_rpm);
        say!("{:>12}  {:>13}  whirl", "freq (Hz)", "damping ratio");
        for m in &modes {
            say!("{:>12.3}  {:>13.5}  {}", m.frequency_hz, m.damping_ratio, m.whirl.name());
        }
    }
    Ok(())
}
