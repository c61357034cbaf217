//! The reference implementation of a step: the dense Newmark–Newton
//! algorithm of [`crate::stepper`] (the `N × N` step operator `J`
//! factorised for every `(h, Ω, Ω̇)`, full Newton–Raphson with a line
//! search in every iteration), kept to test and benchmark the simulator's
//! own step against.

use super::{drive, Engine, InternalStep, Model, Simulator, StepError};
use crate::reduced::{N_DOF, N_NONLINEAR, N_PAIRS};
use crate::stepper::{Kinematics, LinearDynamics, NewmarkError, StepOperator, StepStats};

/// The reference stepper of a simulator: its model's matrices assembled
/// densely, and the operator of the last `(h, Ω, Ω̇)`. It drives a
/// [`Simulator`] through the same interval splitting, loads and impact law
/// as the simulator's own [`Simulator::step`].
#[derive(Clone, Debug)]
pub struct Reference<const N: usize = N_DOF, const H: usize = N_PAIRS, const NL: usize = N_NONLINEAR> {
    dynamics: LinearDynamics<N>,
    operator: Option<StepOperator<N, NL>>,
}

impl<const N: usize, const H: usize, const NL: usize> Reference<N, H, NL> {
    /// The reference stepper of `sim`'s model.
    pub fn new(sim: &Simulator<N, H, NL>) -> Self {
        Self { dynamics: sim.model.dense_dynamics(), operator: None }
    }

    /// [`Simulator::step`] with the reference algorithm.
    pub fn step(&mut self, sim: &mut Simulator<N, H, NL>, interval: f64, speed: f64) -> Result<(), StepError> {
        let Simulator { model, state, last_stats, .. } = sim;
        drive::<N, H, NL>(model, self, state, last_stats, interval, speed, None)
    }
}

impl<const N: usize, const H: usize, const NL: usize> Engine<N, H, NL> for Reference<N, H, NL> {
    fn advance(
        &mut self,
        model: &Model<H>,
        k: &mut Kinematics<N>,
        step: &InternalStep,
        lambda: &mut f64,
    ) -> Result<StepStats, NewmarkError> {
        let InternalStep { h, speed, accel, angle, .. } = *step;
        if !matches!(&self.operator, Some(op) if op.is_for(h, speed, accel)) {
            self.operator = Some(StepOperator::new(&self.dynamics, model.scheme, h, speed, accel)?);
        }
        let operator = self.operator.as_ref().expect("operator just built");
        let f_ext = model.external_load(angle, speed, accel);
        let (next, stats) = model.scheme.step(&self.dynamics, operator, &model.load, k, &f_ext, h, speed, lambda)?;
        *k = next;
        Ok(stats)
    }
}
