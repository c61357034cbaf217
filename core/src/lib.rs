//! # rotorbed-core
//!
//! A faulted flexible rotor on journal bearings, with bearing-pedestal
//! looseness and disc-casing rub, as a `#![no_std]`,
//! heap-free simulator after the paper *Response Characteristics of Looseness-Rubbing
//! Coupling Fault in Rotor-Sliding Bearing System* (docs/model.md says
//! what was fixed in its formulas and what was chosen where it is silent).
//!
//! ## Coordinates and sign conventions (SI units throughout)
//! * `z` along the shaft, `x` horizontal, `y` vertical up; gravity in `-y`.
//! * The shaft spins about `+z` at speed `Ω` (rad/s), turning `x` towards `y`.
//! * Each shaft node carries 4 DOF `[x, y, θx, θy]`: translations (m) and
//!   small rotations of the cross-section about the `x` and `y` axes (rad).
//!   With this right-handed convention a slope of the centre line gives
//!   `θy ≈ dx/dz` and `θx ≈ -dy/dz` (exactly so without shear strain).
//! * Node 26 is the right bearing's pedestal with 2 DOF `[x, y]`; its `y` is
//!   the lift of the pedestal from its seat.
//!
//! ## Layout
//! * [`geometry`]: the rotor of Table 1 of the paper, nodes, DOF map.
//! * [`elements`]: the Timoshenko [`elements::ShaftElement`] (solid or
//!   hollow, uniform or tapered) and the rigid [`elements::DiscElement`].
//! * [`assembly`]: scatters element matrices into any global matrix.
//! * [`forces`]: oil film, looseness, rub, unbalance, gravity.
//! * [`stepper`]: the generic Newmark-β / Newton-Raphson integrator (the
//!   reference step) and the simplified Newton of the condensed problem.
//! * [`linalg`]: LU, Cholesky, the symmetric pencil that inverts the step
//!   operator at every speed.
//! * [`layout`]: where any rotor's bearings, pedestals, rubs, unbalances
//!   and probes act in its model's coordinates ([`Layout::paper`] is the
//!   paper rotor's).
//! * [`reduced`]: the committed Craig-Bampton reduction of the full model.
//! * [`params`], [`simulator`], [`state`]: the public API; the
//!   simulator's own step is in `simulator::lean` (docs/performance.md).
//! * [`monitor`]: what a machinery monitor reports (1X, ½X, 2X, 3X
//!   vectors, direct, Smax, gap, whirl, fault fractions, alarms), once a
//!   revolution where the rotor runs.
//! * [`cases`]: the settled motions the cost measurements start from.
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

pub mod assembly;
pub mod cases;
pub mod elements;
pub mod forces;
pub mod geometry;
pub mod image;
pub mod layout;
pub mod linalg;
pub mod monitor;
pub mod params;
pub mod reduced;
pub mod simulator;
pub mod state;
pub mod stepper;

pub use layout::Layout;
pub use params::{ParamError, Parameters};
pub use simulator::{GeneralSimulator, Outputs, Readings, Reference, RotorModel, Simulator, StepError};
pub use state::State;
