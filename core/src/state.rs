//! The whole simulator state as a plain `Copy` value, and its byte form.
//!
//! Everything a step reads that can change during a run lives here, so a
//! restored copy continues bit for bit; the rest (matrices, cached step
//! operators) is rebuilt deterministically from the parameters.

use crate::reduced::{N_DOF, N_MODES};
use crate::stepper::Kinematics;
use nalgebra::SVector;

/// The dynamic state of a run of a model with `N` coordinates (by default
/// the core's reduced model, the only one with a byte form).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State<const N: usize = N_DOF> {
    /// Displacements (m, or modal units), velocities and accelerations of
    /// the model's coordinates.
    pub kinematics: Kinematics<N>,
    /// Rotor angle φ, rad, in `[0, 2π)`.
    pub rotor_angle: f64,
    /// Speed Ω at the end of the last step, rad/s.
    pub speed: f64,
    /// Simulation time, s.
    pub time: f64,
    /// Augmented-Lagrange multiplier of the rub, N (warm start of the next step).
    pub multiplier: f64,
    /// Normal force of the rub in the equations of motion at the end of the
    /// last step, N (the `rub.normal_force` output).
    pub contact_force: f64,
    /// Mean torque the drive supplied over the last step, N·m (the
    /// `drive.torque` output; docs/model.md, "Drive torque").
    pub drive_torque: f64,
}

/// Why bytes are not a state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StateError {
    /// Wrong number of bytes (expected, found).
    Length(usize, usize),
    /// The header names another format or another model size.
    Header,
    /// A value is NaN or infinite.
    NotFinite,
}

impl core::fmt::Display for StateError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            StateError::Length(e, g) => write!(f, "a state is {e} bytes, got {g}"),
            StateError::Header => write!(f, "the bytes are not a state of this model (header mismatch)"),
            StateError::NotFinite => write!(f, "the state holds a NaN or infinite value"),
        }
    }
}

const MAGIC: [u8; 4] = *b"RBS3";
const N_SCALARS: usize = 3 * N_DOF + 6;

impl<const N: usize> State<N> {
    /// At rest at `u = 0`, angle 0, speed `speed`.
    pub const fn at_rest(speed: f64) -> Self {
        Self {
            kinematics: Kinematics::zero(),
            rotor_angle: 0.0,
            speed,
            time: 0.0,
            multiplier: 0.0,
            contact_force: 0.0,
            drive_torque: 0.0,
        }
    }
}

impl State<N_DOF> {
    /// Size of [`State::to_bytes`]: an 8-byte header, then every number as
    /// a little-endian IEEE-754 double.
    pub const BYTES: usize = 8 + 8 * N_SCALARS;

    fn scalars(&self) -> [f64; N_SCALARS] {
        let k = &self.kinematics;
        let mut out = [0.0; N_SCALARS];
        let vectors = [&k.displacement, &k.velocity, &k.acceleration];
        for (v, vector) in vectors.iter().enumerate() {
            out[v * N_DOF..(v + 1) * N_DOF].copy_from_slice(vector.as_slice());
        }
        out[3 * N_DOF..].copy_from_slice(&[
            self.rotor_angle,
            self.speed,
            self.time,
            self.multiplier,
            self.contact_force,
            self.drive_torque,
        ]);
        out
    }

    /// The state as bytes (no pointers, no padding: portable between
    /// processes and machines).
    pub fn to_bytes(&self) -> [u8; Self::BYTES] {
        let mut out = [0u8; Self::BYTES];
        out[..4].copy_from_slice(&MAGIC);
        out[4..8].copy_from_slice(&(N_MODES as u32).to_le_bytes());
        for (i, v) in self.scalars().iter().enumerate() {
            out[8 + 8 * i..16 + 8 * i].copy_from_slice(&v.to_le_bytes());
        }
        out
    }

    /// The state back from [`State::to_bytes`].
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, StateError> {
        if bytes.len() != Self::BYTES {
            return Err(StateError::Length(Self::BYTES, bytes.len()));
        }
        if bytes[..4] != MAGIC || bytes[4..8] != (N_MODES as u32).to_le_bytes() {
            return Err(StateError::Header);
        }
        let mut s = [0.0; N_SCALARS];
        for (i, v) in s.iter_mut().enumerate() {
            let mut b = [0u8; 8];
            b.copy_from_slice(&bytes[8 + 8 * i..16 + 8 * i]);
            *v = f64::from_le_bytes(b);
        }
        if !s.iter().all(|v| v.is_finite()) {
            return Err(StateError::NotFinite);
        }
        let vector = |v: usize| SVector::<f64, N_DOF>::from_column_slice(&s[v * N_DOF..(v + 1) * N_DOF]);
        let [rotor_angle, speed, time, multiplier, contact_force, drive_torque] =
            [0, 1, 2, 3, 4, 5].map(|i| s[3 * N_DOF + i]);
        Ok(Self {
            kinematics: Kinematics { displacement: vector(0), velocity: vector(1), acceleration: vector(2) },
            rotor_angle,
            speed,
            time,
            multiplier,
            contact_force,
            drive_torque,
        })
    }
}
