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
/// Scalars beside the kinematics.
const EXTRA: usize = 6;
const N_SCALARS: usize = 3 * N_DOF + EXTRA;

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

    /// Size of the byte form of a state of `N` coordinates: an 8-byte
    /// header, then every number as a little-endian IEEE-754 double.
    pub const fn byte_len() -> usize {
        8 + 8 * (3 * N + EXTRA)
    }

    /// The header's size code: the number of modes of the core's reduced
    /// model (the paper rotor's state keeps its form), else `2¹⁶ + N`.
    const fn size_code() -> u32 {
        if N == N_DOF {
            N_MODES as u32
        } else {
            0x1_0000 + N as u32
        }
    }

    /// The `i`th number of the byte form.
    fn scalar(&self, i: usize) -> f64 {
        let k = &self.kinematics;
        match i / N {
            0 => k.displacement[i],
            1 => k.velocity[i - N],
            2 => k.acceleration[i - 2 * N],
            _ => [self.rotor_angle, self.speed, self.time, self.multiplier, self.contact_force, self.drive_torque]
                [i - 3 * N],
        }
    }

    /// Writes the byte form into `out` ([`State::byte_len`] bytes; no
    /// pointers, no padding: portable between processes and machines).
    pub fn write_bytes(&self, out: &mut [u8]) -> Result<(), StateError> {
        if out.len() != Self::byte_len() {
            return Err(StateError::Length(Self::byte_len(), out.len()));
        }
        out[..4].copy_from_slice(&MAGIC);
        out[4..8].copy_from_slice(&Self::size_code().to_le_bytes());
        for (i, chunk) in out[8..].chunks_exact_mut(8).enumerate() {
            chunk.copy_from_slice(&self.scalar(i).to_le_bytes());
        }
        Ok(())
    }

    /// The state back from its byte form ([`State::write_bytes`]).
    pub fn read_bytes(bytes: &[u8]) -> Result<Self, StateError> {
        if bytes.len() != Self::byte_len() {
            return Err(StateError::Length(Self::byte_len(), bytes.len()));
        }
        if bytes[..4] != MAGIC || bytes[4..8] != Self::size_code().to_le_bytes() {
            return Err(StateError::Header);
        }
        let value = |i: usize| {
            let mut b = [0u8; 8];
            b.copy_from_slice(&bytes[8 + 8 * i..16 + 8 * i]);
            f64::from_le_bytes(b)
        };
        if !(0..3 * N + EXTRA).all(|i| value(i).is_finite()) {
            return Err(StateError::NotFinite);
        }
        let vector = |v: usize| SVector::<f64, N>::from_fn(|i, _| value(v * N + i));
        let [rotor_angle, speed, time, multiplier, contact_force, drive_torque] =
            [0, 1, 2, 3, 4, 5].map(|i| value(3 * N + i));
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

impl State<N_DOF> {
    /// Size of [`State::to_bytes`] ([`State::byte_len`] of the core's
    /// reduced model).
    pub const BYTES: usize = 8 + 8 * N_SCALARS;

    /// The state as bytes ([`State::write_bytes`]).
    pub fn to_bytes(&self) -> [u8; Self::BYTES] {
        let mut out = [0u8; Self::BYTES];
        let _ = self.write_bytes(&mut out);
        out
    }

    /// The state back from [`State::to_bytes`].
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, StateError> {
        Self::read_bytes(bytes)
    }
}
