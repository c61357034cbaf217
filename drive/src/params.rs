//! Parameters of the drive, their defaults, names and checks.
//!
//! [`REAL_PARAMETERS`] lists every parameter once, with its dotted name (the
//! FMU's variable name), unit and meaning.

use core::fmt;

/// rpm to rad/s.
pub const RPM: f64 = core::f64::consts::PI / 30.0;

/// Everything that defines the drive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Parameters {
    /// Inertia J of the motor's rotor (and coupling), kg·m².
    pub inertia: f64,
    /// Viscous friction b of the motor's bearings, N·m·s/rad.
    pub friction: f64,
    /// Armature resistance R, Ω.
    pub resistance: f64,
    /// Armature inductance L, H (0: the current follows the voltage at once).
    pub inductance: f64,
    /// Torque and back-EMF constant k, N·m/A = V·s/rad.
    pub motor_constant: f64,
    /// Proportional gain K_p of the speed controller, V·s/rad.
    pub kp: f64,
    /// Integral gain K_i of the speed controller, V/rad.
    pub ki: f64,
    /// Supply voltage: the limit of |V|, V (`∞`: no limit).
    pub supply_voltage: f64,
    /// Set-point before the ramp, rad/s.
    pub setpoint_initial: f64,
    /// Set-point after the ramp, rad/s.
    pub setpoint_final: f64,
    /// Start of the ramp, s.
    pub setpoint_start: f64,
    /// Duration of the ramp, s (0: a step).
    pub setpoint_ramp_time: f64,
    /// Longest internal RK4 step, s.
    pub time_step: f64,
}

/// Closed-loop time constant the default gains are tuned for, s.
pub const DEFAULT_CLOSED_LOOP_TIME_CONSTANT: f64 = 0.02;

impl Default for Parameters {
    /// A 48 V motor of k = 0.02 N·m/A for a run-up to 10000 rpm in 10 s, with
    /// an inertia three times the rotorbed shaft's (5.0e-4 kg·m²); gains by
    /// [`Parameters::tune_by_cancellation`] for a 20 ms closed loop.
    fn default() -> Self {
        let mut p = Self {
            inertia: 1.5e-3,
            friction: 1e-5,
            resistance: 0.5,
            inductance: 5e-4,
            motor_constant: 0.02,
            kp: 0.0,
            ki: 0.0,
            supply_voltage: 48.0,
            setpoint_initial: 0.0,
            setpoint_final: 10000.0 * RPM,
            setpoint_start: 0.0,
            setpoint_ramp_time: 10.0,
            time_step: 1e-5,
        };
        p.tune_by_cancellation(DEFAULT_CLOSED_LOOP_TIME_CONSTANT);
        p
    }
}

impl Parameters {
    /// Sets `K_p`, `K_i` so that the PI zero cancels the mechanical pole of
    /// the motor with `L = 0` and no voltage limit. Then the plant is
    /// `ω/V = (k/R)/(J s + b')`, `b' = b + k²/R`, the controller
    /// `K_p (1 + K_i/(K_p s))` with `K_p/K_i = J/b'`, the open loop
    /// `k K_p/(R J s)`, and the closed loop from the set-point the first-order
    /// lag `1/(τ s + 1)` of time constant `τ`:
    ///
    /// ```text
    ///   K_p = R J / (k τ),    K_i = R b' / (k τ).
    /// ```
    ///
    /// With `L > 0` the electrical pole `R/L` adds to this (far faster for the
    /// defaults: 1 ms against 20 ms).
    pub fn tune_by_cancellation(&mut self, tau: f64) {
        let b_eff = self.friction + self.motor_constant * self.motor_constant / self.resistance;
        self.kp = self.resistance * self.inertia / (self.motor_constant * tau);
        self.ki = self.resistance * b_eff / (self.motor_constant * tau);
    }

    /// The set-point `ω_ref(t)`, rad/s (right-continuous at a step).
    pub fn setpoint(&self, t: f64) -> f64 {
        self.setpoint_on(t, t)
    }

    /// The set-point at `t` on the piece of the profile (before, on or after
    /// the ramp) that holds at `piece`, s: the profile continued smoothly,
    /// so that an integrator step that ends on a kink or a step of the
    /// profile sees the piece it lies on.
    pub fn setpoint_on(&self, piece: f64, t: f64) -> f64 {
        let (a, b) = (self.setpoint_initial, self.setpoint_final);
        let s = piece - self.setpoint_start;
        if s < 0.0 {
            a
        } else if s >= self.setpoint_ramp_time {
            b
        } else {
            a + (b - a) * ((t - self.setpoint_start) / self.setpoint_ramp_time)
        }
    }

    /// The times where the set-point profile has a kink, s.
    pub fn setpoint_kinks(&self) -> [f64; 2] {
        [self.setpoint_start, self.setpoint_start + self.setpoint_ramp_time]
    }

    /// The value of the named parameter.
    pub fn real(&self, name: &str) -> Option<f64> {
        REAL_PARAMETERS.iter().find(|p| p.name == name).map(|p| (p.get)(self))
    }

    /// Sets the named parameter without checking it ([`Self::validate`]
    /// checks); `false` when there is no such parameter.
    pub fn set_real(&mut self, name: &str, value: f64) -> bool {
        REAL_PARAMETERS.iter().find(|p| p.name == name).map(|p| (p.set)(self, value)).is_some()
    }

    /// Checks every value; the first bad one is named in the error.
    pub fn validate(&self) -> Result<(), ParamError> {
        for p in REAL_PARAMETERS.iter() {
            let value = (p.get)(self);
            if !(p.valid)(value) {
                return Err(ParamError { name: p.name, value, requirement: p.requirement });
            }
        }
        Ok(())
    }
}

/// A parameter value that makes the drive meaningless.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamError {
    /// Dotted name of the parameter.
    pub name: &'static str,
    /// The value refused.
    pub value: f64,
    /// What it must be.
    pub requirement: &'static str,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter `{}` = {} is invalid: it must be {}", self.name, self.value, self.requirement)
    }
}

#[cfg(feature = "std")]
impl std::error::Error for ParamError {}

/// A real parameter: name, unit, meaning, what a valid value is, access.
#[derive(Clone, Copy)]
pub struct RealParameter {
    /// Dotted name.
    pub name: &'static str,
    /// SI unit (FMI unit name).
    pub unit: &'static str,
    /// One line for people.
    pub description: &'static str,
    /// What a valid value is, for people.
    pub requirement: &'static str,
    /// Whether a value is valid.
    pub valid: fn(f64) -> bool,
    /// Reads the value.
    pub get: fn(&Parameters) -> f64,
    /// Writes the value (unchecked).
    pub set: fn(&mut Parameters, f64),
}

fn positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}
fn non_negative(v: f64) -> bool {
    v.is_finite() && v >= 0.0
}
fn positive_or_infinite(v: f64) -> bool {
    v > 0.0 && !v.is_nan()
}
fn finite(v: f64) -> bool {
    v.is_finite()
}

macro_rules! param {
    ($name:literal, $unit:literal, $valid:ident, $req:literal, $desc:literal, $field:ident) => {
        RealParameter {
            name: $name,
            unit: $unit,
            description: $desc,
            requirement: $req,
            valid: $valid,
            get: |p: &Parameters| p.$field,
            set: |p: &mut Parameters, v: f64| p.$field = v,
        }
    };
}

/// All parameters, in the order of their FMI value references.
pub const REAL_PARAMETERS: [RealParameter; 13] = [
    param!("motor.inertia", "kg.m2", positive, "finite and positive", "Inertia J of the motor's rotor", inertia),
    param!("motor.friction", "N.m.s/rad", non_negative, "finite and not negative", "Viscous friction b", friction),
    param!("motor.resistance", "Ohm", positive, "finite and positive", "Armature resistance R", resistance),
    param!(
        "motor.inductance",
        "H",
        non_negative,
        "finite and not negative",
        "Armature inductance L (0: current follows the voltage at once)",
        inductance
    ),
    param!(
        "motor.constant",
        "N.m/A",
        positive,
        "finite and positive",
        "Torque constant k (= back-EMF constant, V.s/rad)",
        motor_constant
    ),
    param!("controller.kp", "V.s/rad", non_negative, "finite and not negative", "PI proportional gain Kp", kp),
    param!("controller.ki", "V/rad", non_negative, "finite and not negative", "PI integral gain Ki", ki),
    param!(
        "supply.voltage",
        "V",
        positive_or_infinite,
        "positive (infinity allowed)",
        "Limit of the terminal voltage |V| (inf: none)",
        supply_voltage
    ),
    param!("setpoint.initial", "rad/s", finite, "finite", "Speed set-point before the ramp", setpoint_initial),
    param!("setpoint.final", "rad/s", finite, "finite", "Speed set-point after the ramp", setpoint_final),
    param!("setpoint.start_time", "s", finite, "finite", "Start of the set-point ramp", setpoint_start),
    param!(
        "setpoint.ramp_time",
        "s",
        non_negative,
        "finite and not negative",
        "Duration of the set-point ramp (0: a step)",
        setpoint_ramp_time
    ),
    param!("solver.time_step", "s", positive, "finite and positive", "Longest internal RK4 step", time_step),
];
