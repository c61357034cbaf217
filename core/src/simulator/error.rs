//! Why a simulator could not be built or a step failed.

use core::fmt;

use crate::layout::LayoutError;
use crate::params::ParamError;
use crate::stepper::NewmarkError;

/// Why a step was refused or failed. The simulator's state is unchanged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepError {
    /// The interval is not a positive finite number of seconds.
    InvalidInterval(f64),
    /// The speed is not finite.
    InvalidSpeed(f64),
    /// The interval would need more than `u32::MAX` internal steps.
    IntervalTooLong(f64),
    /// The solver failed at this time (s).
    Solver {
        /// Simulation time of the failed internal step, s.
        time: f64,
        /// What failed.
        cause: NewmarkError,
    },
    /// The monitor is not this rotor's.
    Monitor(crate::monitor::MonitorError),
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::InvalidInterval(h) => write!(f, "communication interval {h} s is not a positive finite number"),
            StepError::InvalidSpeed(w) => write!(f, "speed {w} rad/s is not finite"),
            StepError::IntervalTooLong(h) => write!(f, "interval {h} s needs more than 2^32 internal steps"),
            StepError::Solver { time, cause } => write!(f, "solver failed at t = {time} s: {cause:?}"),
            StepError::Monitor(e) => write!(f, "monitor: {e}"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for StepError {}

/// Why a simulator could not be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BuildError {
    /// A parameter is out of range.
    Parameter(ParamError),
    /// No static equilibrium was found at this speed (rad/s): parameters far
    /// from the default rotor's (a bearing of 3 µm clearance and 70 mm length
    /// on a 1.4 mm journal, a disc pressed into a casing not centred on it).
    NoEquilibrium(f64),
    /// The mass matrix is singular.
    SingularMass,
    /// The layout does not fit the model's sizes (`N = 2(H + Q)`,
    /// `NL = 2(P + Q)`) or the layout's capacities.
    Layout,
    /// The initial state (the static equilibrium at this speed, rad/s) or
    /// its drive torque is not finite: parameters far outside the physical
    /// (a pedestal mass of 5e-324 kg, an unbalance of 1e308 kg·m).
    NotFinite(f64),
    /// A value of one of the layout's elements is out of range.
    Element(LayoutError),
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BuildError::Parameter(e) => e.fmt(f),
            BuildError::NoEquilibrium(w) => write!(
                f,
                "no static equilibrium found at speed {w} rad/s: the solver balanced the weight on the oil films, \
                 bearing walls, casing and pedestal support from none of its starts (check the bearing, rub and \
                 looseness parameters)"
            ),
            BuildError::SingularMass => write!(f, "the mass matrix is singular"),
            BuildError::Layout => {
                write!(f, "the rotor's layout (its bearings, rubs and pedestals) does not fit the model's sizes")
            }
            BuildError::Element(e) => e.fmt(f),
            BuildError::NotFinite(w) => write!(
                f,
                "the initial state (the static equilibrium at {w} rad/s) or its drive torque is not finite with these \
                 parameters"
            ),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for BuildError {}

impl From<LayoutError> for BuildError {
    fn from(e: LayoutError) -> Self {
        BuildError::Element(e)
    }
}

impl From<ParamError> for BuildError {
    fn from(e: ParamError) -> Self {
        BuildError::Parameter(e)
    }
}
