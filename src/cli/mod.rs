//! The `rotorbed` command line: shared pieces of its subcommands.

/// Prints a line to stdout, ignoring a closed pipe (`rotorbed … | head`).
macro_rules! say {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout().lock(), $($t)*);
    }};
}

pub mod campbell;
pub mod export_ross;
pub mod fit;
pub mod fmu;
pub mod import_ross;
pub mod modes;
pub mod monitor_plots;
pub mod monitoring;
pub mod report;
pub mod rotor;
pub mod rotor_file;
pub mod runup;
pub mod simulate;
pub mod sweep;
pub mod validate;

use std::path::Path;

use rotorbed_core::params::{Parameters, BOOLEAN_PARAMETERS, REAL_PARAMETERS};
use rotorbed_core::{Outputs, Simulator};

use crate::full::FullSimulator;
use crate::reduction::Reduction;

/// An error for people: one line, naming what is wrong.
pub type CliError = String;

/// Which faults are on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Faults {
    /// Healthy rotor: no rub, sound pedestal.
    None,
    /// Loose pedestal only.
    Looseness,
    /// Rub only.
    Rub,
    /// Both faults (the paper's coupled case).
    Both,
}

impl Faults {
    /// Switches the faults of `p` accordingly.
    pub fn apply(self, p: &mut Parameters) {
        p.looseness.enabled = matches!(self, Faults::Looseness | Faults::Both);
        p.rub.enabled = matches!(self, Faults::Rub | Faults::Both);
    }
}

/// Which model to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ModelKind {
    /// The full-order model: 25 nodes, 102 coordinates.
    Full,
    /// The core's Craig-Bampton reduction: 26 coordinates.
    Reduced,
}

impl ModelKind {
    /// `"full"` or `"reduced"`.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Full => "full",
            ModelKind::Reduced => "reduced",
        }
    }
}

/// The options every time-domain run takes.
#[derive(Debug, Clone, clap::Args)]
pub struct RunOptions {
    /// Faults switched on (overrides `rub.enabled` and `looseness.enabled`
    /// of the parameter file). Without it the parameters decide; the
    /// defaults have both faults on.
    #[arg(long, value_enum)]
    pub faults: Option<Faults>,
    /// Model: the core's reduced model (26 coordinates, fast) or the
    /// full-order one (102 coordinates).
    #[arg(long, value_enum, default_value = "reduced")]
    pub model: ModelKind,
    /// Parameter file (TOML) over the defaults: dotted keys
    /// (`bearing.clearance = 3e-4`) or tables (`[bearing]`). An unknown key
    /// or a value out of range is an error.
    #[arg(long, value_name = "FILE.toml")]
    pub params: Option<std::path::PathBuf>,
}

/// Parameters from a TOML file: keys are the dotted parameter names
/// (`bearing.clearance = 3e-4`), either dotted or as tables (`[bearing]`,
/// `clearance = 3e-4`). An unknown key, a value of the wrong type or an
/// invalid value is an error that names it.
pub fn parameters_from_toml(text: &str, mut p: Parameters) -> Result<Parameters, CliError> {
    let table: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| format!("parameter file: {}", e.message().trim().replace('\n', "; ")))?;
    let mut flat = Vec::new();
    flatten("", &table, &mut flat);
    for (key, value) in flat {
        if let Some(real) = REAL_PARAMETERS.iter().find(|r| r.name == key) {
            let v = match value {
                toml::Value::Float(f) => f,
                toml::Value::Integer(i) => i as f64,
                other => return Err(format!("parameter `{key}` must be a number, got {}", other.type_str())),
            };
            (real.set)(&mut p, v);
        } else if let Some(flag) = BOOLEAN_PARAMETERS.iter().find(|b| b.name == key) {
            let toml::Value::Boolean(v) = value else {
                return Err(format!("parameter `{key}` must be true or false, got {}", value.type_str()));
            };
            (flag.set)(&mut p, v);
        } else {
            return Err(format!("unknown parameter `{key}` in the parameter file"));
        }
    }
    p.validate().map_err(|e| e.to_string())?;
    Ok(p)
}

fn flatten(prefix: &str, table: &toml::Table, out: &mut Vec<(String, toml::Value)>) {
    for (k, v) in table {
        let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        match v {
            toml::Value::Table(t) => flatten(&key, t, out),
            other => out.push((key, other.clone())),
        }
    }
}

/// The CSV header of a record of every output: `time_s,speed_rpm,` then
/// each output's name with `_` for `.` and its unit without dots
/// (`disc1_x_m`, …, `rub_normal_force_N`, `rub_contact`, `rotor_angle_rad`,
/// `drive_torque_Nm`).
pub fn csv_header() -> String {
    let columns = Outputs::NAMES.iter().zip(Outputs::UNITS).map(|(name, unit)| {
        let name = name.replace('.', "_");
        if unit == "1" {
            name
        } else {
            format!("{name}_{}", unit.replace('.', ""))
        }
    });
    ["time_s".to_string(), "speed_rpm".to_string()].into_iter().chain(columns).collect::<Vec<_>>().join(",")
}

/// One CSV row in the order of [`csv_header`] (`rub_contact` as 0 or 1).
pub fn csv_row(time: f64, speed_rpm: f64, o: &Outputs) -> String {
    let mut row = format!("{time:.6},{speed_rpm}");
    for (name, v) in Outputs::NAMES.iter().zip(o.values()) {
        if *name == "rub.contact" {
            row.push_str(&format!(",{}", v as u8));
        } else {
            row.push_str(&format!(",{v:e}"));
        }
    }
    row
}

/// Reads the parameter file, if any, over the defaults.
pub fn load_parameters(path: Option<&Path>) -> Result<Parameters, CliError> {
    match path {
        None => Ok(Parameters::default()),
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            parameters_from_toml(&text, Parameters::default())
        }
    }
}

/// The run's parameters for a rotor read from a file: the parameter file
/// may set what is not the rotor's (gravity, the initial speed, the
/// solver); a parameter that describes the paper's rotor (a bearing, the
/// rub, the pedestal, the unbalance, the Rayleigh ratios) is refused, since
/// the rotor file holds that rotor's own.
pub fn rotor_run_parameters(path: Option<&Path>) -> Result<Parameters, CliError> {
    let p = load_parameters(path)?;
    let d = Parameters::default();
    let run = |name: &str| name == "gravity" || name == "initial_speed" || name.starts_with("solver.");
    for r in REAL_PARAMETERS.iter().filter(|r| !run(r.name)) {
        if (r.get)(&p).to_bits() != (r.get)(&d).to_bits() {
            return Err(format!(
                "parameter `{}` describes the paper's rotor: with --rotor, set it in the rotor file (docs/rotor-file.md)",
                r.name
            ));
        }
    }
    for b in BOOLEAN_PARAMETERS.iter() {
        if (b.get)(&p) != (b.get)(&d) {
            return Err(format!(
                "parameter `{}` describes the paper's rotor: with --rotor, set it in the rotor file",
                b.name
            ));
        }
    }
    Ok(p)
}

/// Either model behind one interface.
pub enum AnySimulator {
    /// The core's reduced model.
    Reduced(Box<Simulator>),
    /// The full-order model (boxed: it is large).
    Full(Box<FullSimulator>),
}

impl AnySimulator {
    /// Builds the chosen model with `params`.
    pub fn new(kind: ModelKind, params: Parameters) -> Result<Self, CliError> {
        Ok(match kind {
            ModelKind::Reduced => AnySimulator::Reduced(Box::new(Simulator::new(params).map_err(|e| e.to_string())?)),
            ModelKind::Full => {
                let model = crate::full::rotor_model();
                AnySimulator::Full(Box::new(FullSimulator::with_model(params, model).map_err(|e| e.to_string())?))
            }
        })
    }

    /// The chosen model with `params`, continuing from `state` of the
    /// reduced core (carried into the full model by [`Reduction::lift_state`]).
    pub fn from_reduced_state(
        kind: ModelKind,
        params: Parameters,
        state: &rotorbed_core::State,
        reduction: &Reduction,
    ) -> Result<Self, CliError> {
        let mut sim = Self::new(kind, params)?;
        match &mut sim {
            AnySimulator::Reduced(s) => s.set_state(*state),
            AnySimulator::Full(s) => s.set_state(reduction.lift_state(state)),
        }
        Ok(sim)
    }

    /// [`Simulator::step`].
    pub fn step(&mut self, interval: f64, speed: f64) -> Result<(), CliError> {
        match self {
            AnySimulator::Reduced(s) => s.step(interval, speed),
            AnySimulator::Full(s) => s.step(interval, speed),
        }
        .map_err(|e| e.to_string())
    }

    /// [`Simulator::outputs`].
    pub fn outputs(&self) -> Outputs {
        match self {
            AnySimulator::Reduced(s) => s.outputs(),
            AnySimulator::Full(s) => s.outputs(),
        }
    }

    /// [`Simulator::readings`].
    pub fn readings(&self) -> rotorbed_core::Readings {
        match self {
            AnySimulator::Reduced(s) => s.readings(),
            AnySimulator::Full(s) => s.readings(),
        }
    }

    /// [`Simulator::monitor`] over `window` revolutions, with the run's
    /// alarms ([`monitoring::settings`]).
    pub fn monitor(&self, window: usize) -> Result<monitoring::RunMonitor, CliError> {
        match self {
            AnySimulator::Reduced(s) => monitoring::monitor_of(s, window),
            AnySimulator::Full(s) => monitoring::monitor_of(s, window),
        }
    }

    /// [`Simulator::step_monitored`].
    pub fn step_monitored(
        &mut self,
        interval: f64,
        speed: f64,
        monitor: &mut monitoring::RunMonitor,
    ) -> Result<(), CliError> {
        match self {
            AnySimulator::Reduced(s) => s.step_monitored(interval, speed, monitor),
            AnySimulator::Full(s) => s.step_monitored(interval, speed, monitor),
        }
        .map_err(|e| e.to_string())
    }
}

/// Runs `f` on a thread with a stack big enough for the full-order model's
/// temporaries (its matrices are 83 kB each).
pub fn with_big_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(f)
        .expect("spawn a worker thread")
        .join()
        .unwrap_or_else(|e| std::panic::resume_unwind(e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_keys_dotted_or_nested_set_the_named_parameters() {
        let p = parameters_from_toml(
            "unbalance = 2e-4\n[bearing]\nclearance = 2.5e-4\n[rub]\nenabled = false\n",
            Parameters::default(),
        )
        .unwrap();
        assert_eq!(p.unbalance, 2e-4);
        assert_eq!(p.bearing.clearance, 2.5e-4);
        assert!(!p.rub.enabled);
        let q = parameters_from_toml("\"looseness.gap\" = 5e-6", Parameters::default()).unwrap();
        assert_eq!(q.looseness.gap, 5e-6);
    }

    #[test]
    fn toml_errors_name_the_problem() {
        let err = parameters_from_toml("bearing.clerance = 1e-4", Parameters::default()).unwrap_err();
        assert!(err.contains("bearing.clerance"), "{err}");
        let err = parameters_from_toml("bearing.clearance = -1e-4", Parameters::default()).unwrap_err();
        assert!(err.contains("bearing.clearance"), "{err}");
        let err = parameters_from_toml("rub.enabled = 3", Parameters::default()).unwrap_err();
        assert!(err.contains("rub.enabled"), "{err}");
        let err = parameters_from_toml("unbalance = \"x\"", Parameters::default()).unwrap_err();
        assert!(err.contains("unbalance"), "{err}");
    }
}
