//! What is fitted: the paper's rotor with its parameters by their dotted
//! names (those of the parameter files and the FMU), or a rotor file whose
//! element fields are named `ELEMENT.FIELD` (`journal_left.viscosity`,
//! `pedestal.looseness.gap`, `pedestal.stiffness[1]`, `unbalance[0].magnitude`).
//! A set of values gives a [`Model`]: its linearised modes and its runs.

use std::sync::OnceLock;

use rotorbed_core::params::{Parameters, BOOLEAN_PARAMETERS, REAL_PARAMETERS, RPM};
use rotorbed_core::{Outputs, Simulator};
use toml_edit::{DocumentMut, Item, Value};

use super::super::modes::film_modes;
use super::super::rotor_file::{self, RotorRun};
use super::super::{csv_header, rotor_run_parameters, AnySimulator, CliError, Faults, ModelKind};
use crate::linear::WhirlingMode;
use crate::linear_model::{LinearModel, Order};
use crate::rotor::{ross, Rotor};
use crate::study::OSCILLATORY_DAMPING_RATIO;

/// Sample intervals within this fraction of their mean are one rate.
const UNIFORM: f64 = 0.01;

/// Modes up to this frequency are computed, Hz.
pub const MODES_MAX_HZ: f64 = 1500.0;

/// The rotor being fitted.
pub enum Subject {
    /// The paper's rotor over these parameters.
    Paper(Box<Parameters>),
    /// A rotor file.
    Rotor(Box<RotorFile>),
}

/// A rotor file being fitted.
pub struct RotorFile {
    /// The rotor file's TOML (a ROSS file imported first).
    pub document: DocumentMut,
    /// Its name in errors.
    pub file: String,
    /// The run's parameters (gravity, solver).
    pub run: Parameters,
}

/// One step of the path to a rotor file's field.
#[derive(Clone, Debug, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

/// A run's parameters the fit leaves alone: they set how the model is
/// solved, not what the machine is.
fn is_setting(name: &str) -> bool {
    name.starts_with("solver.") || name == "initial_speed"
}

impl Subject {
    /// The paper's rotor over the parameter file `params` (or the defaults).
    pub fn paper(params: Option<&std::path::Path>) -> Result<Self, CliError> {
        Ok(Subject::Paper(Box::new(super::super::load_parameters(params)?)))
    }

    /// The rotor file at `path` (a ROSS file is imported), with the run's
    /// parameter file `params`.
    pub fn rotor(path: &std::path::Path, params: Option<&std::path::Path>) -> Result<Self, CliError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {file}: {e}"))?;
        let text = if ross::is_ross(&text) {
            let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            ross::rotor_file(&text, &file, &ross::identifier(&stem, "rotor")).map_err(|e| e.to_string())?
        } else {
            text
        };
        // Checked whole once, so that an error later is the fitted value's.
        Rotor::from_toml(&text, &file).map_err(|e| e.to_string())?;
        let document = text.parse::<DocumentMut>().map_err(|e| format!("{file}: {e}"))?;
        Ok(Subject::Rotor(Box::new(RotorFile { document, file, run: rotor_run_parameters(params)? })))
    }

    /// Checks that each name is a parameter the fit can set, and returns
    /// its present value.
    pub fn current(&self, name: &str) -> Result<f64, CliError> {
        match self {
            Subject::Paper(p) => {
                let r = paper_parameter(name)?;
                Ok((r.get)(p))
            }
            Subject::Rotor(r) => {
                let RotorFile { document, file, .. } = r.as_ref();
                let steps = path_to(document.as_item(), name).map_err(|e| format!("free parameter `{name}`: {e}"))?;
                number_at(document.as_item(), &steps)
                    .ok_or_else(|| format!("free parameter `{name}`: {file} has no number there"))
            }
        }
    }

    /// The channels the model's runs give, by their CSV names.
    pub fn channels(&self) -> Result<Vec<String>, CliError> {
        match self {
            Subject::Paper(_) => Ok(csv_header().split(',').skip(2).map(str::to_string).collect()),
            Subject::Rotor(r) => {
                let RotorFile { document, file, run } = r.as_ref();
                let rotor = Rotor::from_toml(&document.to_string(), file).map_err(|e| e.to_string())?;
                let run = rotor_file::prepare(rotor, None, *run)?;
                Ok(run.probes.iter().flat_map(|p| [format!("{p}_x_m"), format!("{p}_y_m")]).collect())
            }
        }
    }

    /// The model with the free parameters `names` at `values`.
    pub fn model(&self, names: &[String], values: &[f64]) -> Result<Model, CliError> {
        match self {
            Subject::Paper(base) => {
                let mut p = **base;
                for (name, v) in names.iter().zip(values) {
                    (paper_parameter(name)?.set)(&mut p, *v);
                }
                p.validate().map_err(|e| e.to_string())?;
                Ok(Model::Paper(Box::new(p)))
            }
            Subject::Rotor(r) => {
                let RotorFile { document, file, run } = r.as_ref();
                let mut doc = document.clone();
                for (name, v) in names.iter().zip(values) {
                    let steps = path_to(doc.as_item(), name)?;
                    set_number(doc.as_item_mut(), &steps, *v);
                }
                let text = doc.to_string();
                let rotor = Rotor::from_toml(&text, file).map_err(|e| e.to_string())?;
                Ok(Model::Rotor(Box::new(RotorModel {
                    text,
                    rotor,
                    run: *run,
                    linear: OnceLock::new(),
                    runs: Default::default(),
                })))
            }
        }
    }
}

/// The paper rotor's parameter `name`, or why the fit cannot set it.
fn paper_parameter(name: &str) -> Result<&'static rotorbed_core::params::RealParameter, CliError> {
    if is_setting(name) {
        return Err(format!(
            "free parameter `{name}` sets how the model is solved, not the machine: it cannot be fitted"
        ));
    }
    REAL_PARAMETERS.iter().find(|r| r.name == name).ok_or_else(|| {
        let known: Vec<&str> = REAL_PARAMETERS.iter().map(|r| r.name).filter(|n| !is_setting(n)).collect();
        format!("free parameter `{name}` is not a parameter of the paper's rotor (known: {})", known.join(", "))
    })
}

/// The path to the field `name` of a rotor file: the first part is an
/// element's `name` in any array of tables, or a top-level key; each
/// further part a key; `[i]` indexes an array (of tables or of numbers).
fn path_to(root: &Item, name: &str) -> Result<Vec<Step>, CliError> {
    let mut parts = Vec::new();
    for part in name.split('.') {
        let (key, indices) = match part.find('[') {
            Some(at) => (&part[..at], &part[at..]),
            None => (part, ""),
        };
        if key.is_empty() {
            return Err(format!("`{name}`: an empty name part"));
        }
        parts.push(Step::Key(key.to_string()));
        for index in indices.split_inclusive(']') {
            let i = index
                .strip_prefix('[')
                .and_then(|s| s.strip_suffix(']'))
                .and_then(|s| s.parse::<usize>().ok())
                .ok_or_else(|| format!("`{name}`: `{index}` is not an index like [0]"))?;
            parts.push(Step::Index(i));
        }
    }
    // An element's name first (`journal_left.clearance`, or the pedestal
    // named `pedestal`), a top-level key otherwise (`unbalance[0]`).
    if let Some(Step::Key(first)) = parts.first() {
        let element = root.as_table().into_iter().flat_map(|t| t.iter()).find_map(|(key, item)| {
            let aot = item.as_array_of_tables()?;
            let i = aot.iter().position(|t| t.get("name").and_then(|n| n.as_str()) == Some(first))?;
            Some((key.to_string(), i))
        });
        match element {
            Some((key, i)) => {
                parts.splice(0..1, [Step::Key(key), Step::Index(i)]);
            }
            None if root.get(first.as_str()).is_some() => {}
            None => return Err(format!("no element or table named `{first}` in the rotor file")),
        }
    }
    let mut item = root;
    for (k, step) in parts.iter().enumerate() {
        let next = match step {
            Step::Key(key) => item.get(key.as_str()),
            Step::Index(i) => item.get(*i),
        };
        item = next.ok_or_else(|| {
            let at: Vec<String> = parts[..=k]
                .iter()
                .map(|s| match s {
                    Step::Key(key) => key.clone(),
                    Step::Index(i) => format!("[{i}]"),
                })
                .collect();
            format!("the rotor file has no `{}` (from `{name}`)", at.join("."))
        })?;
    }
    if number_at(root, &parts).is_none() {
        return Err(format!("`{name}` is not a number in the rotor file"));
    }
    Ok(parts)
}

fn item_at<'a>(root: &'a Item, steps: &[Step]) -> Option<&'a Item> {
    steps.iter().try_fold(root, |item, s| match s {
        Step::Key(k) => item.get(k.as_str()),
        Step::Index(i) => item.get(*i),
    })
}

fn number_at(root: &Item, steps: &[Step]) -> Option<f64> {
    match item_at(root, steps)?.as_value()? {
        Value::Float(f) => Some(*f.value()),
        Value::Integer(i) => Some(*i.value() as f64),
        _ => None,
    }
}

fn set_number(root: &mut Item, steps: &[Step], v: f64) {
    let mut item = root;
    for s in steps {
        item = match s {
            Step::Key(k) => item.get_mut(k.as_str()),
            Step::Index(i) => item.get_mut(*i),
        }
        .expect("path_to checked the path");
    }
    *item = toml_edit::value(v);
}

/// A run of the model: the sample times (s), speeds (rpm) and rotor angle
/// (rad), and each channel's samples under its CSV name (`disc2_y_m`).
#[derive(Clone, Debug, Default)]
pub struct Trace {
    /// Sample times, s.
    pub time: Vec<f64>,
    /// Speeds, rpm.
    pub speed_rpm: Vec<f64>,
    /// Rotor angle, rad.
    pub angle: Vec<f64>,
    /// Channels: name and samples.
    pub channels: Vec<(String, Vec<f64>)>,
}

impl Trace {
    /// The samples of channel `name`.
    pub fn channel(&self, name: &str) -> Result<&[f64], CliError> {
        self.channels.iter().find(|(n, _)| n == name).map(|(_, v)| v.as_slice()).ok_or_else(|| {
            let known: Vec<&str> = self.channels.iter().map(|(n, _)| n.as_str()).collect();
            format!("the model has no channel `{name}` (known: {})", known.join(", "))
        })
    }
}

/// How a run is driven: settled at `speeds[0]` for `settle_s` from the
/// static equilibrium there, then sample 0 at `times[0]` and each next one
/// after a step to `times[k]` at `speeds[k]` (rpm).
pub struct Drive<'a> {
    /// Settling before the first sample, s.
    pub settle_s: f64,
    /// Sample times, s, increasing.
    pub times: &'a [f64],
    /// Speed of each sample's interval, rpm.
    pub speeds: &'a [f64],
    /// Faults on (`None`: as the model has them).
    pub faults: Option<Faults>,
}

/// A rotor file's model with its values set.
pub struct RotorModel {
    /// The rotor file's text with the values.
    pub text: String,
    rotor: Rotor,
    run: Parameters,
    linear: OnceLock<LinearModel>,
    runs: std::sync::Mutex<Vec<(Option<Faults>, std::sync::Arc<RotorRun>)>>,
}

/// The model at one set of values.
pub enum Model {
    /// The paper rotor with these parameters.
    Paper(Box<Parameters>),
    /// A rotor file with these fields.
    Rotor(Box<RotorModel>),
}

impl Model {
    /// The damped modes at `rpm` (up to [`MODES_MAX_HZ`]) of the rotor on
    /// its films linearised at the static equilibrium, faults off.
    pub fn modes(&self, rpm: f64) -> Result<Vec<WhirlingMode>, CliError> {
        let speed = rpm * RPM;
        match self {
            Model::Paper(p) => {
                let mut p = **p;
                Faults::None.apply(&mut p);
                p.initial_speed = speed;
                Ok(film_modes(&Simulator::new(p).map_err(|e| e.to_string())?, MODES_MAX_HZ))
            }
            Model::Rotor(m) => {
                let linear = m.linear.get_or_init(|| LinearModel::new(&m.rotor, Order::Reduced));
                let matrices = linear.linearized(speed, m.run.gravity)?;
                Ok(linear.modes(&matrices, speed, MODES_MAX_HZ, OSCILLATORY_DAMPING_RATIO))
            }
        }
    }

    /// Runs the model as `drive` says, in the reduced model.
    pub fn run(&self, drive: &Drive) -> Result<Trace, CliError> {
        let (times, speeds) = (drive.times, drive.speeds);
        if times.len() < 2 || times.len() != speeds.len() {
            return Err("a run needs at least two samples, each with its speed".into());
        }
        // A record sampled at a steady rate (to its file's rounding of the
        // times) is stepped at that rate exactly: the step operator is
        // prepared once for a step length, not at every rounding of it.
        let mean = (times[times.len() - 1] - times[0]) / (times.len() - 1) as f64;
        let uniform = times.windows(2).all(|w| ((w[1] - w[0]) - mean).abs() <= UNIFORM * mean);
        let interval = |k: usize| if uniform { mean } else { times[k] - times[k - 1] };
        let dt0 = interval(1);
        let settle = (drive.settle_s / dt0).round() as usize;
        let mut trace = Trace {
            time: times.to_vec(),
            speed_rpm: speeds.to_vec(),
            angle: Vec::with_capacity(times.len()),
            channels: Vec::new(),
        };
        let at = |k: usize, e: String| format!("at {:.4} s ({} rpm): {e}", times[k], speeds[k]);
        match self {
            Model::Paper(p) => {
                let mut p = **p;
                if let Some(f) = drive.faults {
                    f.apply(&mut p);
                }
                p.initial_speed = speeds[0] * RPM;
                let mut sim = AnySimulator::new(ModelKind::Reduced, p)?;
                for _ in 0..settle {
                    sim.step(dt0, speeds[0] * RPM).map_err(|e| at(0, e))?;
                }
                let header = csv_header();
                let names: Vec<String> = header.split(',').skip(2).map(str::to_string).collect();
                let mut columns = vec![Vec::with_capacity(times.len()); names.len()];
                for k in 0..times.len() {
                    if k > 0 {
                        sim.step(interval(k), speeds[k] * RPM).map_err(|e| at(k, e))?;
                    }
                    let o: Outputs = sim.outputs();
                    for (c, v) in columns.iter_mut().zip(o.values()) {
                        c.push(v);
                    }
                    trace.angle.push(o.rotor_angle);
                }
                trace.channels = names.into_iter().zip(columns).collect();
            }
            Model::Rotor(m) => {
                let run = m.run_for(drive.faults)?;
                let mut sim = run.simulator(speeds[0])?;
                for _ in 0..settle {
                    sim.step(dt0, speeds[0] * RPM).map_err(|e| at(0, e.to_string()))?;
                }
                let mut columns = vec![Vec::with_capacity(times.len()); 2 * run.probes.len()];
                for k in 0..times.len() {
                    if k > 0 {
                        sim.step(interval(k), speeds[k] * RPM).map_err(|e| at(k, e.to_string()))?;
                    }
                    let r = sim.readings();
                    for (i, p) in r.probes.iter().enumerate() {
                        columns[2 * i].push(p[0]);
                        columns[2 * i + 1].push(p[1]);
                    }
                    trace.angle.push(sim.angle_and_torque().0);
                }
                let names = run.probes.iter().flat_map(|p| [format!("{p}_x_m"), format!("{p}_y_m")]);
                trace.channels = names.zip(columns).collect();
            }
        }
        Ok(trace)
    }

    /// The parameter file (paper) or the rotor file (rotor) of these values.
    pub fn file_text(&self, header: &str) -> String {
        match self {
            Model::Paper(p) => {
                let d = Parameters::default();
                let mut out = String::from(header);
                for r in REAL_PARAMETERS.iter().filter(|r| (r.get)(p).to_bits() != (r.get)(&d).to_bits()) {
                    out.push_str(&format!("{} = {:e}\n", r.name, (r.get)(p)));
                }
                for b in BOOLEAN_PARAMETERS.iter().filter(|b| (b.get)(p) != (b.get)(&d)) {
                    out.push_str(&format!("{} = {}\n", b.name, (b.get)(p)));
                }
                out
            }
            Model::Rotor(m) => format!("{header}{}", m.text),
        }
    }
}

impl RotorModel {
    /// The rotor's time-domain model with `faults`, built once.
    fn run_for(&self, faults: Option<Faults>) -> Result<std::sync::Arc<RotorRun>, CliError> {
        let mut runs = self.runs.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, r)) = runs.iter().find(|(f, _)| *f == faults) {
            return Ok(r.clone());
        }
        let run = std::sync::Arc::new(rotor_file::prepare(self.rotor.clone(), faults, self.run)?);
        runs.push((faults, run.clone()));
        Ok(run)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper_file() -> Subject {
        let text = include_str!("../../../rotors/paper.toml");
        Subject::Rotor(Box::new(RotorFile {
            document: text.parse().unwrap(),
            file: "rotors/paper.toml".into(),
            run: Parameters::default(),
        }))
    }

    #[test]
    fn a_rotor_files_fields_are_named_by_element_table_and_index() {
        let s = paper_file();
        assert_eq!(s.current("journal_left.viscosity").unwrap(), 0.04);
        assert_eq!(s.current("pedestal.looseness.gap").unwrap(), 10e-6);
        assert_eq!(s.current("pedestal.stiffness[1]").unwrap(), 1e9);
        assert_eq!(s.current("unbalance[2].magnitude").unwrap(), 78e-6);
        assert_eq!(s.current("rub.clearance").unwrap(), 200e-6);
        let m = s.model(&["journal_right.clearance".into(), "pedestal.damping[0]".into()], &[2.5e-4, 1e3]).unwrap();
        let Model::Rotor(m) = m else { panic!("a rotor file's model") };
        let film = m.rotor.bearings.iter().find(|b| b.name == "journal_right").unwrap();
        let crate::rotor::BearingLaw::Film(f) = &film.law else { panic!("a film") };
        assert_eq!(f.clearance, 2.5e-4);
        assert_eq!(m.rotor.pedestals[0].damping[0], 1e3);
    }

    #[test]
    fn the_fitted_parameter_file_reads_back_as_the_fitted_parameters() {
        let mut base = Parameters::default();
        base.rub.enabled = false;
        base.gravity = 9.7;
        let s = Subject::Paper(Box::new(base));
        let names = ["bearing.viscosity".to_string(), "rayleigh.xi1".to_string()];
        let model = s.model(&names, &[0.0512345678901, 0.0123]).unwrap();
        let text = model.file_text("# fitted\n");
        let Model::Paper(p) = model else { panic!("the paper's model") };
        let read = super::super::super::parameters_from_toml(&text, Parameters::default()).unwrap();
        assert_eq!(read, *p, "{text}");
    }

    #[test]
    fn a_name_the_file_does_not_have_is_refused_naming_it() {
        let s = paper_file();
        let e = s.current("journal_middle.viscosity").unwrap_err();
        assert!(e.contains("journal_middle"), "{e}");
        let e = s.current("journal_left.colour").unwrap_err();
        assert!(e.contains("journal_left.colour") || e.contains("colour"), "{e}");
        let e = s.current("journal_left.type").unwrap_err();
        assert!(e.contains("not a number"), "{e}");
        let e = s.current("pedestal.stiffness[x]").unwrap_err();
        assert!(e.contains("[x]"), "{e}");
        let e = Subject::paper(None).unwrap().current("solver.time_step").unwrap_err();
        assert!(e.contains("solver.time_step"), "{e}");
        let e = Subject::paper(None).unwrap().current("bearing.colour").unwrap_err();
        assert!(e.contains("bearing.colour"), "{e}");
    }
}
