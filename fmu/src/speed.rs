//! The speed input of both rotor models (the paper rotor's and any rotor
//! file's): its variable, and one communication step of a core simulator
//! driven by it. The speed starts the step at the input's value (a jump
//! from the speed reached, which `drive.torque` counts) and ends it at
//! `speed + rate·h`, the core's linear ramp (`rate` 0: held). A step that
//! fails, or ends with an output that is not finite, leaves the simulator
//! as it was.

use rotorbed_core::monitor::Monitor;
use rotorbed_core::{Simulator, StepError};

use crate::model::{Kind, Model, StepFailure, Variable};

/// The input: shaft speed, rad/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs {
    /// Shaft speed Ω, rad/s.
    pub speed: f64,
}

/// The variable `speed` (rad/s, displayed in rpm) of value reference `vr`.
pub fn speed_input<M: Model<Inputs = Inputs>>(vr: u32) -> Variable<M> {
    Variable {
        name: "speed",
        value_reference: vr,
        description: "Shaft speed from the communication point it is set for (held over the step, or ramped with \
                      its derivative)",
        kind: Kind::RealInput {
            unit: "rad/s",
            display_unit: Some("rpm"),
            get: Box::new(|u: &Inputs| u.speed),
            set: Box::new(|u: &mut Inputs, x| u.speed = x),
        },
    }
}

/// Steps `sim` by `h` s from `speed` (rad/s) at `rate` (rad/s²) with
/// `step` (`Simulator::step_from` or its monitored form, given the
/// simulator, `h`, the start and the end speed); `finite(sim)` says
/// whether its outputs after the step are finite.
pub fn speed_step<const N: usize, const H: usize, const NL: usize>(
    sim: &mut Simulator<N, H, NL>,
    h: f64,
    speed: f64,
    rate: f64,
    finite: impl Fn(&Simulator<N, H, NL>) -> bool,
    step: impl FnOnce(&mut Simulator<N, H, NL>, f64, f64, f64) -> Result<(), StepError>,
) -> Result<(), StepFailure> {
    let end = speed + rate * h;
    if !end.is_finite() {
        return Err(StepFailure::Error(format!(
            "the speed {speed} rad/s with derivative {rate} rad/s² reaches {end} rad/s at the end of the step"
        )));
    }
    let before = sim.state();
    match step(sim, h, speed, end) {
        Ok(()) if finite(sim) => Ok(()),
        Ok(()) => {
            sim.set_state(before);
            Err(StepFailure::Discard("the solver's result is not finite".into()))
        }
        Err(e) => {
            sim.set_state(before);
            Err(match e {
                StepError::Solver { .. } => StepFailure::Discard(e.to_string()),
                _ => StepFailure::Error(e.to_string()),
            })
        }
    }
}

/// [`speed_step`] with `monitor` sampling every internal step
/// (`Simulator::step_from_monitored`); on a failure the monitor too is as
/// it was.
pub fn monitored_speed_step<const N: usize, const H: usize, const NL: usize, const C: usize, const R: usize>(
    sim: &mut Simulator<N, H, NL>,
    monitor: &mut Monitor<C, R>,
    h: f64,
    speed: f64,
    rate: f64,
    finite: impl Fn(&Simulator<N, H, NL>) -> bool,
) -> Result<(), StepFailure> {
    let before = Box::new(monitor.clone());
    let result = speed_step(sim, h, speed, rate, finite, |s, h, a, b| s.step_from_monitored(h, a, b, monitor));
    if result.is_err() {
        *monitor = *before;
    }
    result
}
