//! The forces that act on the rotor besides its own elastic, inertial and
//! gyroscopic ones. Each module is a force law, in SI units, free of any
//! knowledge of the model's DOF layout.
pub mod drive_torque;
pub mod looseness;
pub mod oil_film;
pub mod rub;
pub mod unbalance;

/// A planar force with its tangents, as Newton–Raphson needs them: row `i`
/// is the force component, column `j` the coordinate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceTangent {
    /// Force, N.
    pub force: [f64; 2],
    /// `∂F_i/∂x_j`, N/m.
    pub d_position: [[f64; 2]; 2],
    /// `∂F_i/∂ẋ_j`, N·s/m.
    pub d_velocity: [[f64; 2]; 2],
}

impl ForceTangent {
    /// No force, no tangent.
    pub const ZERO: Self = Self { force: [0.0; 2], d_position: [[0.0; 2]; 2], d_velocity: [[0.0; 2]; 2] };
}
