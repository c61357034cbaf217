//! Every loop of a step has a bound, so no input can hang the simulator
//! (docs/reliability.md lists them):
//!
//! * internal steps per call: `⌈interval / solver.time_step⌉ ≤ 2³²`, else
//!   `StepError::IntervalTooLong` before any work;
//! * augmented-Lagrange passes per internal step: `MULTIPLIER_MAX_PASSES`;
//! * Newton iterations per pass: `NEWTON_MAX_ITERATIONS`, each with at most
//!   6 halvings of its line search (7 load evaluations);
//! * the static equilibrium of a build: 400 iterations, at most twice.
//!
//! Here the Newton and multiplier limits are driven by loads built to
//! defeat them, and the load evaluations are counted.

use nalgebra::{SMatrix, SVector};
use rotorbed_core::stepper::{
    Kinematics, LinearDynamics, Newmark, NewmarkError, NonlinearForce, NonlinearLoad, StepOperator,
    MULTIPLIER_MAX_PASSES, NEWTON_MAX_ITERATIONS,
};
use rotorbed_core::{Parameters, Simulator, StepError};
use std::cell::Cell;

/// A unit mass on a unit spring, all of it nonlinear coordinate.
fn oscillator() -> LinearDynamics<1> {
    let one = SMatrix::<f64, 1, 1>::identity();
    LinearDynamics { mass: one, damping: one * 0.0, gyroscopic: one * 0.0, stiffness: one }
}

/// A relay `f = −F sign(q)` whose tangent claims to be zero: Newton's
/// method then iterates `q ← q₀ + S f(q)`, which flips between `q₀ ± S F`
/// for ever (the line search accepts each flip: the residual keeps its
/// size). Counts its evaluations.
struct Relay {
    evaluations: Cell<u32>,
    multiplier_updates: Cell<u32>,
    /// Ask for another multiplier pass every time.
    restless: bool,
}

impl NonlinearLoad<1> for Relay {
    fn evaluate(&self, q: &SVector<f64, 1>, _w: &SVector<f64, 1>, _speed: f64, _lambda: f64) -> NonlinearForce<1> {
        self.evaluations.set(self.evaluations.get() + 1);
        let force = if self.restless { -1e3 * q[0] } else { -1e3 * q[0].signum() };
        NonlinearForce {
            force: SVector::from([force]),
            d_position: SMatrix::from([[if self.restless { -1e3 } else { 0.0 }]]),
            d_velocity: SMatrix::zeros(),
        }
    }

    fn update_multiplier(
        &self,
        _q: &SVector<f64, 1>,
        lambda: f64,
        _pass: u32,
        _compliance: impl FnOnce() -> SMatrix<f64, 1, 1>,
    ) -> Option<f64> {
        self.multiplier_updates.set(self.multiplier_updates.get() + 1);
        self.restless.then_some(lambda + 1.0)
    }
}

fn step(load: &Relay) -> Result<(), NewmarkError> {
    let (h, scheme) = (1e-3, Newmark::AVERAGE_ACCELERATION);
    let dynamics = oscillator();
    let operator = StepOperator::<1, 1>::new(&dynamics, scheme, h, 0.0, 0.0)?;
    let mut lambda = 0.0;
    let start = Kinematics { displacement: SVector::from([1e-9]), ..Kinematics::zero() };
    scheme.step(&dynamics, &operator, load, &start, &SVector::zeros(), h, 0.0, &mut lambda).map(|_| ())
}

#[test]
fn newton_gives_up_after_its_iteration_limit() {
    let relay = Relay { evaluations: Cell::new(0), multiplier_updates: Cell::new(0), restless: false };
    assert_eq!(step(&relay), Err(NewmarkError::NewtonDiverged));
    // One evaluation at the predictor, then at most 1 + 6 per iteration.
    let bound = 1 + 7 * NEWTON_MAX_ITERATIONS;
    let n = relay.evaluations.get();
    println!("relay: {n} load evaluations before NewtonDiverged (bound {bound})");
    assert!(n <= bound && n > NEWTON_MAX_ITERATIONS, "{n} evaluations");
}

#[test]
fn the_multiplier_loop_gives_up_after_its_pass_limit() {
    let load = Relay { evaluations: Cell::new(0), multiplier_updates: Cell::new(0), restless: true };
    assert_eq!(step(&load), Err(NewmarkError::MultiplierDiverged));
    assert_eq!(load.multiplier_updates.get(), MULTIPLIER_MAX_PASSES);
}

/// An interval of more than 2³² internal steps is refused before any work,
/// and the state is untouched.
#[test]
fn an_interval_of_more_than_2_pow_32_internal_steps_is_refused() {
    let mut sim = Simulator::new(Parameters::default()).unwrap();
    let before = sim.state();
    let interval = 5e-5 * 2f64.powi(33);
    assert!(matches!(sim.step(interval, 100.0), Err(StepError::IntervalTooLong(_))));
    assert_eq!(sim.state(), before);
}
