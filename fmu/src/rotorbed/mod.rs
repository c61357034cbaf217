//! The faulted rotor as a [`Model`] of the FMI shell: the core's
//! [`Simulator`], its parameter table, its outputs and its state bytes. No
//! FMI here.
//!
//! Value references: 1 the input `speed`, 2–13 the first twelve real
//! outputs, 14 `rub.contact`, 15 `drive.torque`, 100 + i the core's
//! `REAL_PARAMETERS[i]`, 200 + i its `BOOLEAN_PARAMETERS[i]`, from 300 the
//! monitor's outputs and from 500 its parameters ([`crate::monitor`]); 0
//! is the shell's `time`.

use std::sync::OnceLock;

use rotorbed_core::params::{BOOLEAN_PARAMETERS, REAL_PARAMETERS, RPM};
use rotorbed_core::{Outputs, Parameters, Simulator, State};

use crate::model::{DisplayUnit, Experiment, Kind, Model, ModelInfo, ReferenceExperiment, StepFailure, Variable};
use crate::monitor::{self, MonitorParameters, MonitorReadings, Names, RotorMonitor};
pub use crate::speed::Inputs;
use crate::speed::{monitored_speed_step, speed_input};

/// Value reference of the input `speed`, rad/s.
pub const VR_SPEED: u32 = 1;
/// Value reference of the Boolean output `rub.contact`.
pub const VR_RUB_CONTACT: u32 = 14;
/// First value reference of the Real parameters.
pub const VR_REAL_PARAMETERS: u32 = 100;
/// First value reference of the Boolean parameters.
pub const VR_BOOLEAN_PARAMETERS: u32 = 200;
/// First value reference of the monitor's outputs.
pub const VR_MONITOR_OUTPUTS: u32 = 300;
/// First value reference of the monitor's parameters.
pub const VR_MONITOR_PARAMETERS: u32 = 500;

/// The parameters: the core's, and the monitor's.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RotorbedParameters {
    /// The rotor's, the faults', the run's.
    pub core: Parameters,
    /// The monitor's window and alarms.
    pub monitor: MonitorParameters,
}

/// A real output: name, value reference, unit, description, and how to
/// read it from the core's [`Outputs`].
pub struct RealOutput {
    /// FMI name.
    pub name: &'static str,
    /// Value reference.
    pub value_reference: u32,
    /// Unit.
    pub unit: &'static str,
    /// For people.
    pub description: &'static str,
    /// Read from the core.
    pub get: fn(&Outputs) -> f64,
}

macro_rules! out {
    ($name:literal, $vr:literal, $unit:literal, $desc:literal, $field:ident) => {
        RealOutput { name: $name, value_reference: $vr, unit: $unit, description: $desc, get: |o: &Outputs| o.$field }
    };
}

/// The real outputs of the core's `Outputs`, in its order (value
/// references 2–13, then 15: `drive.torque` came after `rub.contact`).
pub const REAL_OUTPUTS: [RealOutput; 13] = [
    out!("disc1.x", 2, "m", "Disc 1 centre, horizontal displacement", disc1_x),
    out!("disc1.y", 3, "m", "Disc 1 centre, vertical displacement", disc1_y),
    out!("disc2.x", 4, "m", "Disc 2 centre, horizontal displacement", disc2_x),
    out!("disc2.y", 5, "m", "Disc 2 centre, vertical displacement", disc2_y),
    out!("journal_left.x", 6, "m", "Left journal (node 1), horizontal", journal_left_x),
    out!("journal_left.y", 7, "m", "Left journal (node 1), vertical", journal_left_y),
    out!("journal_right.x", 8, "m", "Right journal (node 25, absolute), horizontal", journal_right_x),
    out!("journal_right.y", 9, "m", "Right journal (node 25, absolute), vertical", journal_right_y),
    out!("pedestal.x", 10, "m", "Right pedestal (node 26), horizontal", pedestal_x),
    out!("pedestal.y", 11, "m", "Right pedestal (node 26), lift from its seat", pedestal_y),
    out!("rub.normal_force", 12, "N", "Rub normal force at disc 2", rub_normal_force),
    out!("rotor_angle", 13, "rad", "Rotor angle, wrapped to [0, 2 pi)", rotor_angle),
    out!(
        "drive.torque",
        15,
        "N.m",
        "Mean torque the drive supplied over the last communication step (speed jumps at its start included)",
        drive_torque
    ),
];

/// Name of the Boolean output.
pub const RUB_CONTACT_NAME: &str = "rub.contact";

/// The rotor: the core's simulator, its monitor, and their outputs at the
/// present state.
pub struct Rotorbed {
    sim: Box<Simulator>,
    outputs: Outputs,
    monitor: Box<RotorMonitor>,
    monitoring: MonitorReadings,
}

impl Rotorbed {
    /// The outputs at the present state.
    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }

    /// Reads the outputs again (`changed`: the monitor was set, not stepped).
    fn read(&mut self, changed: bool) {
        self.outputs = self.sim.outputs();
        self.monitoring.refresh(&self.monitor, changed);
    }
}

fn variables() -> Vec<Variable<Rotorbed>> {
    let mut v = vec![speed_input(VR_SPEED)];
    // Output i reads field i of the core's outputs: the table's getters are
    // plain functions, so each output reads through its index.
    macro_rules! real_outputs {
        ($($i:literal)*) => {$(
            v.push(Variable {
                name: REAL_OUTPUTS[$i].name,
                value_reference: REAL_OUTPUTS[$i].value_reference,
                description: REAL_OUTPUTS[$i].description,
                kind: Kind::RealOutput { unit: REAL_OUTPUTS[$i].unit, get: Box::new(|m: &Rotorbed| (REAL_OUTPUTS[$i].get)(&m.outputs)) },
            });
        )*};
    }
    real_outputs!(0 1 2 3 4 5 6 7 8 9 10 11 12);
    v.push(Variable {
        name: RUB_CONTACT_NAME,
        value_reference: VR_RUB_CONTACT,
        description: "Disc 2 touches the casing",
        kind: Kind::BooleanOutput { get: Box::new(|m: &Rotorbed| m.outputs.rub_contact) },
    });
    for (i, p) in REAL_PARAMETERS.iter().enumerate() {
        v.push(Variable {
            name: p.name,
            value_reference: VR_REAL_PARAMETERS + i as u32,
            description: p.description,
            kind: Kind::RealParameter {
                unit: p.unit,
                get: Box::new(move |q: &RotorbedParameters| (p.get)(&q.core)),
                set: Box::new(move |q: &mut RotorbedParameters, x| (p.set)(&mut q.core, x)),
            },
        });
    }
    for (i, p) in BOOLEAN_PARAMETERS.iter().enumerate() {
        v.push(Variable {
            name: p.name,
            value_reference: VR_BOOLEAN_PARAMETERS + i as u32,
            description: p.description,
            kind: Kind::BooleanParameter {
                get: Box::new(move |q: &RotorbedParameters| (p.get)(&q.core)),
                set: Box::new(move |q: &mut RotorbedParameters, x| (p.set)(&mut q.core, x)),
            },
        });
    }
    let names = Names {
        probes: ["disc1", "disc2", "journal_left", "journal_right", "pedestal"].map(|p| (p.into(), [true; 2])).into(),
        journals: vec!["bearing_left".into(), "bearing_right".into()],
        rubs: vec!["rub".into()],
        pedestals: vec!["pedestal".into()],
    };
    let mut vr = VR_MONITOR_OUTPUTS - 1;
    v.extend(monitor::outputs::<Rotorbed>(
        &names,
        &mut || {
            vr += 1;
            vr
        },
        |m| &m.monitoring,
    ));
    let mut vr = VR_MONITOR_PARAMETERS - 1;
    v.extend(monitor::parameters::<Rotorbed>(
        &mut || {
            vr += 1;
            vr
        },
        |q| &q.monitor,
        |q| &mut q.monitor,
    ));
    v
}

impl Model for Rotorbed {
    type Parameters = RotorbedParameters;
    type Inputs = Inputs;
    /// Its variables are written in the code.
    type Definition = ();

    const INFO: ModelInfo = ModelInfo {
        name: "rotorbed",
        identifier: "rotorbed",
        description: "Dual-disc flexible rotor on two short journal bearings with pedestal looseness and disc-casing \
                      rub; input: shaft speed",
        version: env!("CARGO_PKG_VERSION"),
        experiment: Experiment { start: 0.0, stop: 10.0, step: 1e-3 },
        reference: ReferenceExperiment {
            description: "Both faults at their defaults: the rotor, at rest in its static equilibrium, driven at \
                          3000 rpm from t = 0 for 1 s in communication steps of 1 ms",
            stop: 1.0,
            step: 1e-3,
            inputs: &[("speed", 3000.0 * RPM)],
        },
        display_units: &[DisplayUnit { unit: "rad/s", name: "rpm", factor: 1.0 / RPM }],
        direct_feedthrough: false,
        documentation: include_str!("documentation.html"),
    };

    fn define(_resources: Option<&std::path::Path>) -> Result<&'static (), String> {
        Ok(&())
    }

    /// The simulator's state, then the monitor's.
    fn state_bytes(_: &()) -> usize {
        State::BYTES + monitor::state_bytes()
    }

    fn variables(_: &'static ()) -> &'static [Variable<Self>] {
        static VARIABLES: OnceLock<Vec<Variable<Rotorbed>>> = OnceLock::new();
        VARIABLES.get_or_init(variables)
    }

    fn default_parameters(_: &()) -> RotorbedParameters {
        RotorbedParameters::default()
    }

    fn default_inputs() -> Inputs {
        Inputs { speed: 0.0 }
    }

    /// The rotor at rest in its static equilibrium at `initial_speed`; every
    /// parameter is checked, also those an option leaves unused.
    fn new(_: &'static (), parameters: &RotorbedParameters) -> Result<Self, String> {
        let sim = Box::new(Simulator::new(parameters.core).map_err(|e| e.to_string())?);
        // The ISO levels' cap: the diametral clearance of the films.
        let (window, settings) = parameters.monitor.settings(2.0 * parameters.core.bearing.clearance)?;
        let monitor = Box::new(sim.monitor(window, settings).map_err(|e| format!("monitor: {e}"))?);
        let mut m = Self { outputs: sim.outputs(), sim, monitor, monitoring: MonitorReadings::default() };
        m.read(true);
        Ok(m)
    }

    /// The speed starts the step at `inputs.speed` (a jump from the speed
    /// reached, which `drive.torque` counts) and ends it at
    /// `inputs.speed + rates.speed·h`: the core's linear ramp, so the
    /// angular acceleration is `rates.speed` over the step (0: held).
    fn step(&mut self, h: f64, inputs: &Inputs, rates: &Inputs) -> Result<(), StepFailure> {
        let finite = |sim: &Simulator| sim.outputs().values().iter().all(|x| x.is_finite());
        let result = monitored_speed_step(&mut self.sim, &mut self.monitor, h, inputs.speed, rates.speed, finite);
        self.read(false);
        result
    }

    fn state(&self) -> Vec<u8> {
        let mut out = self.sim.state().to_bytes().to_vec();
        let at = out.len();
        out.resize(at + monitor::state_bytes(), 0);
        let _ = self.monitor.write_bytes(&mut out[at..]);
        out
    }

    fn set_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        if bytes.len() != Self::state_bytes(&()) {
            return Err(format!(
                "serialized FMU state: {} bytes where the rotor's state has {}",
                bytes.len(),
                Self::state_bytes(&())
            ));
        }
        let (sim, saved) = bytes.split_at(State::BYTES);
        let s = State::from_bytes(sim).map_err(|e| format!("serialized FMU state: {e}"))?;
        let mut m = (*self.monitor).clone();
        m.read_bytes(saved).map_err(|e| format!("serialized FMU state: {e}"))?;
        self.sim.set_state(s);
        *self.monitor = m;
        self.read(true);
        Ok(())
    }
}
