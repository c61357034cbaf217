//! Time integration: Newmark-β with Newton–Raphson on the nonlinear forces,
//! generic over the model size.
mod newmark;
mod newton;

pub use newmark::{
    Kinematics, LinearDynamics, Newmark, NewmarkError, NonlinearForce, NonlinearLoad, StepOperator, StepStats,
    MULTIPLIER_MAX_PASSES, NEWTON_MAX_ITERATIONS, NEWTON_TOLERANCE,
};
pub use newton::{Condensed, NewtonWork};
