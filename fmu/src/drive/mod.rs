//! The drive of the drive-train demonstration (the `rotorbed-drive` crate:
//! a DC motor with a PI speed controller) as a [`Model`] of the FMI shell:
//! its parameter table, its outputs and its state bytes. No FMI here.
//!
//! Value references: 1 the input `load_torque`, 2–8 the real outputs, 9
//! `voltage_limited`, 100 + i the drive's `REAL_PARAMETERS[i]` (0 is the
//! shell's `time`).

use std::sync::OnceLock;

use rotorbed_drive::params::{REAL_PARAMETERS, RPM};
use rotorbed_drive::{Outputs, Parameters, State, StepError};

use crate::model::{DisplayUnit, Experiment, Kind, Model, ModelInfo, ReferenceExperiment, StepFailure, Variable};

/// Value reference of the input `load_torque`, N·m.
pub const VR_LOAD_TORQUE: u32 = 1;
/// Value reference of the Boolean output `voltage_limited`.
pub const VR_VOLTAGE_LIMITED: u32 = 9;
/// First value reference of the parameters.
pub const VR_REAL_PARAMETERS: u32 = 100;

/// A real output: name, unit, description, how to read it from the drive's
/// [`Outputs`]. Its value reference is 2 + its index.
pub struct RealOutput {
    /// FMI name.
    pub name: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// For people.
    pub description: &'static str,
    /// Read from the drive.
    pub get: fn(&Outputs) -> f64,
}

macro_rules! out {
    ($name:literal, $unit:literal, $desc:literal, $field:ident) => {
        RealOutput { name: $name, unit: $unit, description: $desc, get: |o: &Outputs| o.$field }
    };
}

/// The real outputs, in the order of their value references (2, 3, …).
pub const REAL_OUTPUTS: [RealOutput; 7] = [
    out!("speed", "rad/s", "Motor speed (the speed the driven shaft follows)", speed),
    out!("angle", "rad", "Shaft angle, integral of the speed (not wrapped)", angle),
    out!("current", "A", "Armature current", current),
    out!("voltage", "V", "Terminal voltage, after the supply limit", voltage),
    out!("torque", "N.m", "Electromagnetic torque k i at the communication point", torque),
    out!(
        "torque_mean",
        "N.m",
        "Mean electromagnetic torque over the last communication step (J dw = torque_mean h - load h - b d(angle))",
        torque_mean
    ),
    out!("speed_setpoint", "rad/s", "Speed set-point of the controller", speed_setpoint),
];

/// The input: the load torque of the driven machine, N·m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs {
    /// Load torque `T_L`, N·m (against positive speed).
    pub load_torque: f64,
}

/// The drive and its outputs at the present state.
pub struct Drive {
    drive: rotorbed_drive::Drive,
    outputs: Outputs,
}

impl Drive {
    /// The outputs at the present state.
    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }
}

fn variables() -> Vec<Variable<Drive>> {
    let mut v = vec![Variable {
        name: "load_torque",
        value_reference: VR_LOAD_TORQUE,
        description: "Load torque of the driven machine from the communication point it is set for (held over the \
                      step, or ramped with its derivative)",
        kind: Kind::RealInput {
            unit: "N.m",
            display_unit: None,
            get: Box::new(|u: &Inputs| u.load_torque),
            set: Box::new(|u: &mut Inputs, x| u.load_torque = x),
        },
    }];
    macro_rules! real_outputs {
        ($($i:literal)*) => {$(
            v.push(Variable {
                name: REAL_OUTPUTS[$i].name,
                value_reference: 2 + $i,
                description: REAL_OUTPUTS[$i].description,
                kind: Kind::RealOutput { unit: REAL_OUTPUTS[$i].unit, get: Box::new(|m: &Drive| (REAL_OUTPUTS[$i].get)(&m.outputs)) },
            });
        )*};
    }
    real_outputs!(0 1 2 3 4 5 6);
    v.push(Variable {
        name: "voltage_limited",
        value_reference: VR_VOLTAGE_LIMITED,
        description: "The controller asks for more than the supply voltage",
        kind: Kind::BooleanOutput { get: Box::new(|m: &Drive| m.outputs.voltage_limited) },
    });
    for (i, p) in REAL_PARAMETERS.iter().enumerate() {
        v.push(Variable {
            name: p.name,
            value_reference: VR_REAL_PARAMETERS + i as u32,
            description: p.description,
            kind: Kind::RealParameter { unit: p.unit, get: Box::new(p.get), set: Box::new(p.set) },
        });
    }
    v
}

impl Model for Drive {
    type Parameters = Parameters;
    type Inputs = Inputs;
    /// Its variables are written in the code.
    type Definition = ();

    const INFO: ModelInfo = ModelInfo {
        name: "rotorbed_drive",
        identifier: "rotorbed_drive",
        description: "DC motor with a PI speed controller following a set-point ramp; input: load torque, output: \
                      speed",
        version: env!("CARGO_PKG_VERSION"),
        experiment: Experiment { start: 0.0, stop: 10.0, step: 1e-3 },
        reference: ReferenceExperiment {
            description: "The default set-point ramp (0 to 10000 rpm in 10 s) against a constant load of 0.01 N.m \
                          for 1 s in communication steps of 1 ms",
            stop: 1.0,
            step: 1e-3,
            inputs: &[("load_torque", 0.01)],
        },
        display_units: &[DisplayUnit { unit: "rad/s", name: "rpm", factor: 1.0 / RPM }],
        direct_feedthrough: false,
        documentation: include_str!("documentation.html"),
    };

    fn define(_resources: Option<&std::path::Path>) -> Result<&'static (), String> {
        Ok(&())
    }

    fn state_bytes(_: &()) -> usize {
        State::BYTES
    }

    fn variables(_: &'static ()) -> &'static [Variable<Self>] {
        static VARIABLES: OnceLock<Vec<Variable<Drive>>> = OnceLock::new();
        VARIABLES.get_or_init(variables)
    }

    fn default_parameters(_: &()) -> Parameters {
        Parameters::default()
    }

    fn default_inputs() -> Inputs {
        Inputs { load_torque: 0.0 }
    }

    /// The drive in the steady state of its set-point at t = 0, without load.
    fn new(_: &'static (), parameters: &Parameters) -> Result<Self, String> {
        let drive = rotorbed_drive::Drive::new(*parameters).map_err(|e| e.to_string())?;
        let outputs = drive.outputs();
        Ok(Self { drive, outputs })
    }

    /// The load is `inputs.load_torque + rates.load_torque (t − t_c)` over
    /// the step (the drive's own input form).
    fn step(&mut self, h: f64, inputs: &Inputs, rates: &Inputs) -> Result<(), StepFailure> {
        match self.drive.step(h, inputs.load_torque, rates.load_torque) {
            Ok(()) => {
                self.outputs = self.drive.outputs();
                Ok(())
            }
            Err(e @ StepError::NotFinite(_)) => Err(StepFailure::Discard(e.to_string())),
            Err(e) => Err(StepFailure::Error(e.to_string())),
        }
    }

    fn state(&self) -> Vec<u8> {
        self.drive.state().to_bytes().to_vec()
    }

    fn set_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        let s = State::from_bytes(bytes).ok_or_else(|| {
            format!(
                "serialized FMU state: not a drive state ({} bytes with its header and finite values)",
                State::BYTES
            )
        })?;
        self.drive.set_state(s);
        self.outputs = self.drive.outputs();
        Ok(())
    }
}
