//! # rotorbed-drive
//!
//! The drive of a rotor test bed: a permanent-magnet DC motor whose speed a
//! PI controller makes follow a set-point profile, against a load torque
//! that a co-simulation master feeds in from the driven machine (the
//! rotorbed FMU's `drive.torque`). `#![no_std]`, heap-free, SI units;
//! nothing of FMI here (the FMU is a thin layer over [`Drive`]).
//!
//! ## Equations (docs/drive.md)
//!
//! ```text
//!   J ω̇  = k i − T_L(t) − b ω                    (motor shaft)
//!   L i̇  = V − R i − k ω                         (armature; L = 0: i = (V − kω)/R)
//!   V    = sat(K_p e + K_i z),  e = ω_ref(t) − ω   (PI speed controller)
//!   ż    = e, except while saturated and e drives further into the limit
//!   θ̇    = ω
//! ```
//!
//! `k` is the torque constant and the back-EMF constant alike (N·m/A = V·s/rad
//! in SI). `sat` limits `|V|` to the supply voltage; the integrator stops
//! while the limit holds and the error pushes further (conditional
//! integration, the usual anti-windup). `ω_ref(t)` goes linearly from
//! `setpoint.initial` to `setpoint.final` over `setpoint.ramp_time` from
//! `setpoint.start_time` (a step if the ramp time is 0).
//!
//! ## Integration
//!
//! Classical Runge–Kutta (RK4) in equal internal steps no longer than
//! `solver.time_step`, an internal step split where the set-point profile
//! has a kink. The load torque over a communication step is
//! `T_L + Ṫ_L (t − t_c)` (its value and rate at the step's start, as FMI 2.0
//! passes an input and its derivative). RK4 keeps every linear invariant of
//! the equations exactly, so the shaft's angular-momentum balance over a
//! step, `J Δω = ∫ k i dt − ∫ T_L dt − b Δθ`, holds to rounding whatever the
//! step size, the voltage limit or the controller do: the outputs
//! [`Outputs::torque_mean`] (`∫ k i dt / h`) and `angle` let a master check it.
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

pub mod params;

use core::fmt;

pub use params::{ParamError, Parameters};

/// Why a step was refused or failed; the drive's state is unchanged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepError {
    /// The interval is not a positive finite number of seconds.
    InvalidInterval(f64),
    /// The load torque (N·m) or its rate (N·m/s) is not finite.
    InvalidLoad(f64),
    /// The interval would need more than `u32::MAX` internal steps.
    IntervalTooLong(f64),
    /// The state left the finite numbers at this time (s).
    NotFinite(f64),
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::InvalidInterval(h) => write!(f, "communication interval {h} s is not a positive finite number"),
            StepError::InvalidLoad(v) => write!(f, "load torque or its rate {v} is not finite"),
            StepError::IntervalTooLong(h) => write!(f, "interval {h} s needs more than 2^32 internal steps"),
            StepError::NotFinite(t) => write!(f, "the drive's state is not finite at t = {t} s"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for StepError {}

/// The drive's dynamic state (a plain value: copy it to save it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// Time, s.
    pub time: f64,
    /// Motor speed ω, rad/s.
    pub speed: f64,
    /// Armature current i, A.
    pub current: f64,
    /// Controller integral z = ∫ e dt, rad.
    pub integral: f64,
    /// Shaft angle θ = ∫ ω dt, rad (not wrapped).
    pub angle: f64,
    /// Mean electromagnetic torque `∫ k i dt / h` over the last step, N·m.
    pub torque_mean: f64,
}

impl State {
    /// Number of bytes of [`State::to_bytes`].
    pub const BYTES: usize = 8 + 6 * 8;
    const MAGIC: [u8; 8] = *b"RBDRIVE1";

    fn scalars(&self) -> [f64; 6] {
        [self.time, self.speed, self.current, self.integral, self.angle, self.torque_mean]
    }

    /// The state as portable bytes: a header, then little-endian doubles.
    pub fn to_bytes(&self) -> [u8; Self::BYTES] {
        let mut out = [0u8; Self::BYTES];
        out[..8].copy_from_slice(&Self::MAGIC);
        for (k, v) in self.scalars().iter().enumerate() {
            out[8 + 8 * k..16 + 8 * k].copy_from_slice(&v.to_le_bytes());
        }
        out
    }

    /// The state from bytes of [`State::to_bytes`]; `None` if they are not
    /// such bytes (length, header, or a value that is not finite).
    pub fn from_bytes(bytes: &[u8]) -> Option<Self> {
        if bytes.len() != Self::BYTES || bytes[..8] != Self::MAGIC {
            return None;
        }
        let v = |k: usize| {
            let mut b = [0u8; 8];
            b.copy_from_slice(&bytes[8 + 8 * k..16 + 8 * k]);
            f64::from_le_bytes(b)
        };
        let s = State { time: v(0), speed: v(1), current: v(2), integral: v(3), angle: v(4), torque_mean: v(5) };
        s.scalars().iter().all(|x| x.is_finite()).then_some(s)
    }
}

/// The outputs at the present state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outputs {
    /// Motor speed ω, rad/s.
    pub speed: f64,
    /// Shaft angle θ, rad (not wrapped).
    pub angle: f64,
    /// Armature current i, A.
    pub current: f64,
    /// Terminal voltage V (after the supply limit), V.
    pub voltage: f64,
    /// Electromagnetic torque k i, N·m.
    pub torque: f64,
    /// Mean electromagnetic torque over the last communication step, N·m.
    pub torque_mean: f64,
    /// Speed set-point ω_ref, rad/s.
    pub speed_setpoint: f64,
    /// Whether the controller asks for more than the supply voltage.
    pub voltage_limited: bool,
}

/// Derivative of `[ω, i, z, θ, Q]` (`Q = ∫ k i dt`) and the algebraic parts.
struct Rates {
    dx: [f64; 5],
    voltage: f64,
    current: f64,
    limited: bool,
}

/// The drive: parameters and state, ready to step.
#[derive(Clone, Debug)]
pub struct Drive {
    params: Parameters,
    state: State,
}

impl Drive {
    /// Builds the drive at `t = 0` in the steady state of its set-point
    /// `ω_ref(0)` without load: `i = bω/k`, `V = R i + kω`, and the integral
    /// that holds that voltage (zero when `K_i = 0`).
    pub fn new(params: Parameters) -> Result<Self, ParamError> {
        params.validate()?;
        let p = &params;
        let speed = p.setpoint(0.0);
        let current = p.friction * speed / p.motor_constant;
        let voltage = p.resistance * current + p.motor_constant * speed;
        let integral = if p.ki > 0.0 { voltage / p.ki } else { 0.0 };
        let state = State { time: 0.0, speed, current, integral, angle: 0.0, torque_mean: p.motor_constant * current };
        Ok(Self { params, state })
    }

    /// The parameters the drive was built with.
    pub fn parameters(&self) -> &Parameters {
        &self.params
    }

    /// The whole state.
    pub fn state(&self) -> State {
        self.state
    }

    /// Continues from `state` (taken from a drive with the same parameters).
    pub fn set_state(&mut self, state: State) {
        self.state = state;
    }

    /// Controller, terminal voltage and derivatives at time `t` on the
    /// set-point piece that holds at `piece` (s), state `x` = `[ω, i, z, θ, Q]`,
    /// load torque `load` (N·m).
    fn rates(&self, piece: f64, t: f64, x: &[f64; 5], load: f64) -> Rates {
        let p = &self.params;
        let [w, i, z, _, _] = *x;
        let e = p.setpoint_on(piece, t) - w;
        let demand = p.kp * e + p.ki * z;
        let limit = p.supply_voltage;
        let voltage = demand.clamp(-limit, limit);
        let limited = demand.abs() > limit;
        // Conditional integration: hold z while the limit holds and e pushes into it.
        let dz = if limited && e * demand > 0.0 { 0.0 } else { e };
        let (current, di) = if p.inductance > 0.0 {
            (i, (voltage - p.resistance * i - p.motor_constant * w) / p.inductance)
        } else {
            ((voltage - p.motor_constant * w) / p.resistance, 0.0)
        };
        let torque = p.motor_constant * current;
        let dw = (torque - load - p.friction * w) / p.inertia;
        Rates { dx: [dw, di, dz, w, torque], voltage, current, limited }
    }

    /// One RK4 step of length `h` from `(t, x)` under the load `load_at(t)`,
    /// N·m, on the set-point piece of the step's midpoint (the step never
    /// straddles a kink).
    fn rk4(&self, t: f64, x: &[f64; 5], h: f64, load_at: &dyn Fn(f64) -> f64) -> [f64; 5] {
        let add = |a: &[f64; 5], k: &[f64; 5], s: f64| -> [f64; 5] { core::array::from_fn(|j| a[j] + s * k[j]) };
        let mid = t + 0.5 * h;
        let k1 = self.rates(mid, t, x, load_at(t)).dx;
        let k2 = self.rates(mid, mid, &add(x, &k1, 0.5 * h), load_at(mid)).dx;
        let k3 = self.rates(mid, mid, &add(x, &k2, 0.5 * h), load_at(mid)).dx;
        let k4 = self.rates(mid, t + h, &add(x, &k3, h), load_at(t + h)).dx;
        core::array::from_fn(|j| x[j] + h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]))
    }

    /// Advances by `interval` seconds under the load torque
    /// `T_L = load_torque + load_torque_rate (t − t_c)` (N·m, N·m/s; `t_c` the
    /// present time), in equal internal RK4 steps no longer than
    /// `solver.time_step`, each split at a kink of the set-point profile. On
    /// error the state is left as it was.
    pub fn step(&mut self, interval: f64, load_torque: f64, load_torque_rate: f64) -> Result<(), StepError> {
        if !(interval.is_finite() && interval > 0.0) {
            return Err(StepError::InvalidInterval(interval));
        }
        for v in [load_torque, load_torque_rate] {
            if !v.is_finite() {
                return Err(StepError::InvalidLoad(v));
            }
        }
        let n = libm::ceil(interval / self.params.time_step);
        if n > u32::MAX as f64 {
            return Err(StepError::IntervalTooLong(interval));
        }
        let n = (n as u32).max(1);
        let s0 = self.state;
        let t0 = s0.time;
        let load_at = |t: f64| load_torque + load_torque_rate * (t - t0);
        let mut x = [s0.speed, s0.current, s0.integral, s0.angle, 0.0];
        let h = interval / n as f64;
        let kinks = self.params.setpoint_kinks();
        for k in 0..n {
            let (ta, tb) = (t0 + h * k as f64, if k + 1 == n { t0 + interval } else { t0 + h * (k + 1) as f64 });
            let mut t = ta;
            for &kink in &kinks {
                if kink > t && kink < tb {
                    x = self.rk4(t, &x, kink - t, &load_at);
                    t = kink;
                }
            }
            x = self.rk4(t, &x, tb - t, &load_at);
        }
        let t1 = t0 + interval;
        let current = if self.params.inductance > 0.0 { x[1] } else { self.rates(t1, t1, &x, load_at(t1)).current };
        let next = State { time: t1, speed: x[0], current, integral: x[2], angle: x[3], torque_mean: x[4] / interval };
        if !next.scalars().iter().all(|v| v.is_finite()) {
            return Err(StepError::NotFinite(t1));
        }
        self.state = next;
        Ok(())
    }

    /// The outputs at the present state.
    pub fn outputs(&self) -> Outputs {
        let s = &self.state;
        let x = [s.speed, s.current, s.integral, s.angle, 0.0];
        let r = self.rates(s.time, s.time, &x, 0.0);
        Outputs {
            speed: s.speed,
            angle: s.angle,
            current: r.current,
            voltage: r.voltage,
            torque: self.params.motor_constant * r.current,
            torque_mean: s.torque_mean,
            speed_setpoint: self.params.setpoint(s.time),
            voltage_limited: r.limited,
        }
    }
}
