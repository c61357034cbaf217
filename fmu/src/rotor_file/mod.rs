//! Any rotor as a [`Model`] of the FMI shell: one binary for every rotor,
//! which reads its rotor's model image (`rotorbed_core::image`, written by
//! `rotorbed fmu --rotor FILE`) from the FMU's `resources/` when it is
//! instantiated, and names its variables from it. No physics here: the
//! core's [`GeneralSimulator`] steps the rotor, its layout's table
//! ([`ELEMENT_FIELDS`]) names and ranges the element parameters.
//!
//! ## Variables
//! Value references in this order, from 1: the input `speed`; each probe's
//! `NAME.x` and `NAME.y` (the directions it reads); each rub's
//! `NAME.normal_force`; `rotor_angle`, `drive.torque`; each rub's
//! `NAME.contact`; the run's parameters (gravity, initial speed, Rayleigh
//! ratios, solver); then each bearing's, pedestal's, rub's and unbalance
//! group's values (`NAME.clearance`, `NAME.loose`, …) where it has them.
//!
//! What the image fixes (the shaft's reduced matrices, where each element
//! sits, a linear bearing's coefficient table, a rigid or compliant casing)
//! is not a parameter: change the rotor file and write the FMU again.

use std::path::Path;
use std::sync::Mutex;

use rotorbed_core::image::{Image, Named};
use rotorbed_core::layout::{ElementKind, Layout, ELEMENT_FIELDS, ELEMENT_SWITCHES};
use rotorbed_core::params::{Parameters, REAL_PARAMETERS, RPM};
use rotorbed_core::simulator::{BuildError, GENERAL_PAIRS};
use rotorbed_core::{GeneralSimulator, Readings, RotorModel, State};

use crate::model::{DisplayUnit, Experiment, Kind, Model, ModelInfo, ReferenceExperiment, StepFailure, Variable};
use crate::monitor::{self, MonitorParameters, MonitorReadings, Names, RotorMonitor};
pub use crate::speed::Inputs;
use crate::speed::{monitored_speed_step, speed_input};

/// The image's file in the FMU's `resources/`.
pub const IMAGE_FILE: &str = "model.img";
/// The rotor file it was written from, for people, in `resources/`.
pub const ROTOR_FILE: &str = "rotor.toml";

/// The run's parameters an FMU of a rotor file offers (the rest of the
/// core's parameters describe the paper's rotor).
const RUN_PARAMETERS: [&str; 7] = [
    "gravity",
    "initial_speed",
    "rayleigh.xi1",
    "rayleigh.xi2",
    "solver.time_step",
    "solver.newmark_beta",
    "solver.newmark_gamma",
];

/// Bytes of the simulator's part of the state.
const SIMULATOR_STATE_BYTES: usize =
    State::<{ 2 * (GENERAL_PAIRS + rotorbed_core::layout::MAX_PEDESTALS) }>::byte_len();

/// The parameters: the run's and the layout's values.
#[derive(Clone, Debug, PartialEq)]
pub struct RotorParameters {
    /// Gravity, initial speed, Rayleigh ratios, solver.
    pub run: Parameters,
    /// The elements' values.
    pub layout: Layout,
    /// The monitor's window and alarms.
    pub monitor: MonitorParameters,
}

/// A rotor read from an image: its shaft, its start values, its variables.
pub struct Definition {
    /// The rotor's name.
    pub name: String,
    /// The image's bytes.
    pub image: Vec<u8>,
    shaft: &'static RotorModel<GENERAL_PAIRS>,
    start: RotorParameters,
    variables: Vec<Variable<RotorFile>>,
    /// Each element parameter's FMI name, by (kind, index, field).
    element_names: Vec<(ElementKind, usize, &'static str, &'static str)>,
}

/// The rotor: the core's simulator, its monitor, and what they read at
/// the present state.
pub struct RotorFile {
    def: &'static Definition,
    sim: Box<GeneralSimulator>,
    readings: Readings,
    monitor: Box<RotorMonitor>,
    monitoring: MonitorReadings,
}

impl RotorFile {
    /// Reads the outputs again (`changed`: the monitor was set, not stepped).
    fn read(&mut self, changed: bool) {
        self.readings = self.sim.readings();
        self.monitoring.refresh(&self.monitor, changed);
    }
}

/// A name for the life of the process (a definition's tables are).
fn leak(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

impl Definition {
    /// The definition of an image's bytes; the error says what is wrong.
    pub fn from_image(bytes: Vec<u8>) -> Result<Self, String> {
        let image = Image::decode(&bytes).map_err(|e| format!("{IMAGE_FILE}: {e}"))?;
        let mut shaft = Box::new(RotorModel::<GENERAL_PAIRS>::ZERO);
        image.shaft_into(&mut shaft).map_err(|e| format!("{IMAGE_FILE}: {e}"))?;
        let mut variables = Vec::new();
        let mut vr = 0u32;
        let mut next = || {
            vr += 1;
            vr
        };
        variables.push(speed_input(next()));
        let names = image.names;
        for i in 0..image.layout.probes.len() {
            let probe = names.of(Named::Probe, i);
            for (k, axis) in ["x", "y"].into_iter().enumerate().filter(|&(k, _)| image.directions(i)[k]) {
                variables.push(Variable {
                    name: leak(format!("{probe}.{axis}")),
                    value_reference: next(),
                    description: leak(format!("Probe {probe}, {} displacement", ["horizontal", "vertical"][k])),
                    kind: Kind::RealOutput { unit: "m", get: Box::new(move |m: &RotorFile| m.readings.probes[i][k]) },
                });
            }
        }
        let rubs = image.layout.rubs.len();
        for r in 0..rubs {
            let rub = names.of(Named::Element(ElementKind::Rub), r);
            variables.push(Variable {
                name: leak(format!("{rub}.normal_force")),
                value_reference: next(),
                description: leak(format!("Rub {rub}: normal force on the rotor")),
                kind: Kind::RealOutput { unit: "N", get: Box::new(move |m: &RotorFile| m.readings.rub_force[r]) },
            });
        }
        variables.push(Variable {
            name: "rotor_angle",
            value_reference: next(),
            description: "Rotor angle, wrapped to [0, 2 pi)",
            kind: Kind::RealOutput { unit: "rad", get: Box::new(|m: &RotorFile| m.sim.state().rotor_angle) },
        });
        variables.push(Variable {
            name: "drive.torque",
            value_reference: next(),
            description: "Mean torque the drive supplied over the last communication step (speed jumps at its start \
                          included)",
            kind: Kind::RealOutput { unit: "N.m", get: Box::new(|m: &RotorFile| m.sim.state().drive_torque) },
        });
        for r in 0..rubs {
            let rub = names.of(Named::Element(ElementKind::Rub), r);
            variables.push(Variable {
                name: leak(format!("{rub}.contact")),
                value_reference: next(),
                description: leak(format!("Rub {rub}: the rotor touches the casing")),
                kind: Kind::BooleanOutput { get: Box::new(move |m: &RotorFile| m.readings.rub_contact[r]) },
            });
        }
        for p in REAL_PARAMETERS.iter().filter(|p| RUN_PARAMETERS.contains(&p.name)) {
            let (get, set) = (p.get, p.set);
            variables.push(Variable {
                name: p.name,
                value_reference: next(),
                description: p.description,
                kind: Kind::RealParameter {
                    unit: p.unit,
                    get: Box::new(move |q: &RotorParameters| get(&q.run)),
                    set: Box::new(move |q: &mut RotorParameters, v| set(&mut q.run, v)),
                },
            });
        }
        let mut element_names = Vec::new();
        let layout = image.layout.clone();
        let layout = &layout;
        for kind in [ElementKind::Bearing, ElementKind::Pedestal, ElementKind::Rub, ElementKind::Unbalance] {
            for i in 0..layout.count(kind) {
                let element = names.of(Named::Element(kind), i);
                // (A padded pedestal has no name: no bearing sits on it.)
                if element.is_empty() {
                    continue;
                }
                for f in ELEMENT_FIELDS.iter().filter(|f| f.element == kind && (f.get)(layout, i).is_some()) {
                    let name = leak(format!("{element}.{}", f.name));
                    element_names.push((kind, i, f.name, name));
                    let (get, set) = (f.get, f.set);
                    variables.push(Variable {
                        name,
                        value_reference: next(),
                        description: leak(format!("{} {element}: {}", kind.name(), f.description)),
                        kind: Kind::RealParameter {
                            unit: f.unit,
                            get: Box::new(move |q: &RotorParameters| get(&q.layout, i).unwrap_or(f64::NAN)),
                            set: Box::new(move |q: &mut RotorParameters, v| set(&mut q.layout, i, v)),
                        },
                    });
                }
                for s in ELEMENT_SWITCHES.iter().filter(|s| s.element == kind) {
                    let (get, set) = (s.get, s.set);
                    variables.push(Variable {
                        name: leak(format!("{element}.{}", s.name)),
                        value_reference: next(),
                        description: leak(format!("{} {element}: {}", kind.name(), s.description)),
                        kind: Kind::BooleanParameter {
                            get: Box::new(move |q: &RotorParameters| get(&q.layout, i)),
                            set: Box::new(move |q: &mut RotorParameters, v| set(&mut q.layout, i, v)),
                        },
                    });
                }
            }
        }
        // The monitor's outputs and parameters.
        let mut journals = Vec::new();
        for (i, b) in layout.bearings.iter().enumerate() {
            if let rotorbed_core::layout::BearingLaw::Film(_) = b.law {
                journals.push(names.of(Named::Element(ElementKind::Bearing), i).to_string());
            }
        }
        let monitor_names = Names {
            probes: (0..layout.probes.len())
                .map(|i| (names.of(Named::Probe, i).to_string(), image.directions(i)))
                .collect(),
            journals,
            rubs: (0..rubs).map(|r| names.of(Named::Element(ElementKind::Rub), r).to_string()).collect(),
            pedestals: (0..layout.pedestals.len())
                .map(|q| names.of(Named::Element(ElementKind::Pedestal), q).to_string())
                .collect(),
        };
        variables.extend(monitor::outputs::<RotorFile>(&monitor_names, &mut next, |m| &m.monitoring));
        variables.extend(monitor::parameters::<RotorFile>(&mut next, |q| &q.monitor, |q| &mut q.monitor));
        let mut seen = std::collections::HashSet::new();
        if let Some(v) = variables.iter().find(|v| !seen.insert(v.name)) {
            return Err(format!(
                "{IMAGE_FILE}: two variables would be named `{}`: rename a probe, bearing, pedestal or rub",
                v.name
            ));
        }
        let start =
            RotorParameters { run: image.parameters, layout: image.layout, monitor: MonitorParameters::default() };
        let name = names.rotor.to_string();
        Ok(Self { name, shaft: Box::leak(shaft), start, variables, element_names, image: bytes })
    }

    /// The FMI name of element parameter `field` of the `index`th element
    /// of `kind`.
    fn element_name(&self, kind: ElementKind, index: usize, field: &str) -> Option<&'static str> {
        self.element_names.iter().find(|e| e.0 == kind && e.1 == index && e.2 == field).map(|e| e.3)
    }
}

/// The definitions this process has read, one per image.
static DEFINITIONS: Mutex<Vec<&'static Definition>> = Mutex::new(Vec::new());

impl Model for RotorFile {
    type Parameters = RotorParameters;
    type Inputs = Inputs;
    type Definition = Definition;

    const INFO: ModelInfo = ModelInfo {
        name: "rotorbed_rotor",
        identifier: "rotorbed_rotor",
        description: "A flexible rotor read from its rotor file: bearings, pedestals with looseness, rubs; input: \
                      shaft speed",
        version: env!("CARGO_PKG_VERSION"),
        experiment: Experiment { start: 0.0, stop: 10.0, step: 1e-3 },
        reference: ReferenceExperiment {
            description: "Every fault of the rotor file at its start value: the rotor, at rest in its static \
                          equilibrium at the initial speed, driven at 3000 rpm from t = 0 for 0.5 s in communication \
                          steps of 1 ms",
            stop: 0.5,
            step: 1e-3,
            inputs: &[("speed", 3000.0 * RPM)],
        },
        display_units: &[DisplayUnit { unit: "rad/s", name: "rpm", factor: 1.0 / RPM }],
        direct_feedthrough: false,
        documentation: include_str!("documentation.html"),
    };

    /// Reads `resources/model.img`; a process keeps one definition per
    /// image it reads.
    fn define(resources: Option<&Path>) -> Result<&'static Definition, String> {
        let folder = resources.ok_or("the FMU's resources folder was not given: it holds the rotor's model.img")?;
        let path = folder.join(IMAGE_FILE);
        let bytes =
            std::fs::read(&path).map_err(|e| format!("reading the rotor's model image {}: {e}", path.display()))?;
        let mut known = DEFINITIONS.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(d) = known.iter().find(|d| d.image == bytes) {
            return Ok(d);
        }
        let def: &'static Definition = Box::leak(Box::new(Definition::from_image(bytes)?));
        known.push(def);
        Ok(def)
    }

    fn name(def: &Definition) -> String {
        format!("rotorbed_rotor: {}", def.name)
    }

    /// The simulator's state, then the monitor's.
    fn state_bytes(_: &Definition) -> usize {
        SIMULATOR_STATE_BYTES + monitor::state_bytes()
    }

    fn variables(def: &'static Definition) -> &'static [Variable<Self>] {
        &def.variables
    }

    fn default_parameters(def: &Definition) -> RotorParameters {
        def.start.clone()
    }

    fn default_inputs() -> Inputs {
        Inputs { speed: 0.0 }
    }

    /// The rotor at rest in its static equilibrium at `initial_speed`; an
    /// error names the parameter that is wrong.
    fn new(def: &'static Definition, p: &RotorParameters) -> Result<Self, String> {
        let sim = GeneralSimulator::with_layout(p.run, def.shaft, p.layout.clone()).map_err(|e| match e {
            BuildError::Element(l) => match def.element_name(l.element, l.index, l.field) {
                Some(name) => format!("parameter `{name}` = {}: must be {}", l.value, l.requirement),
                None => e.to_string(),
            },
            BuildError::Parameter(q) => format!("parameter `{}` = {}: must be {}", q.name, q.value, q.requirement),
            _ => e.to_string(),
        })?;
        // The ISO levels' cap: the smallest diametral clearance of a film.
        let clearance = p
            .layout
            .bearings
            .iter()
            .filter_map(|b| match b.law {
                rotorbed_core::layout::BearingLaw::Film(f) => Some(2.0 * f.clearance),
                _ => None,
            })
            .fold(f64::INFINITY, f64::min);
        let (window, settings) = p.monitor.settings(clearance)?;
        let monitor = Box::new(sim.monitor(window, settings).map_err(|e| format!("monitor: {e}"))?);
        let mut m = Self {
            def,
            sim: Box::new(sim),
            readings: Readings::default(),
            monitor,
            monitoring: MonitorReadings::default(),
        };
        m.read(true);
        Ok(m)
    }

    /// As the paper rotor's FMU ([`crate::speed`]).
    fn step(&mut self, h: f64, inputs: &Inputs, rates: &Inputs) -> Result<(), StepFailure> {
        let finite = |sim: &GeneralSimulator| {
            let r = sim.readings();
            r.probes.iter().flatten().chain(&r.rub_force).all(|x| x.is_finite()) && sim.state().drive_torque.is_finite()
        };
        let result = monitored_speed_step(&mut self.sim, &mut self.monitor, h, inputs.speed, rates.speed, finite);
        self.read(false);
        result
    }

    fn state(&self) -> Vec<u8> {
        let mut out = vec![0; Self::state_bytes(self.def)];
        let (sim, monitor) = out.split_at_mut(SIMULATOR_STATE_BYTES);
        let _ = self.sim.state().write_bytes(sim);
        let _ = self.monitor.write_bytes(monitor);
        out
    }

    fn set_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        if bytes.len() != Self::state_bytes(self.def) {
            return Err(format!(
                "serialized FMU state: {} bytes where this rotor's state has {}",
                bytes.len(),
                Self::state_bytes(self.def)
            ));
        }
        let (sim, monitor) = bytes.split_at(SIMULATOR_STATE_BYTES);
        let s = State::read_bytes(sim).map_err(|e| format!("serialized FMU state: {e}"))?;
        let mut m = (*self.monitor).clone();
        m.read_bytes(monitor).map_err(|e| format!("serialized FMU state: {e}"))?;
        self.sim.set_state(s);
        *self.monitor = m;
        self.read(true);
        Ok(())
    }
}
