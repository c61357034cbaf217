//! The simulator a user drives: parameters in, `step(interval, speed)`,
//! named outputs out, the whole state as a plain value.
//!
//! * `model`: the linear rotor model and what the parameters fix;
//! * `pairs`: the shaft's coordinates as complex pairs;
//! * `lean`: the simulator's own step;
//! * `laws`: the force laws of the parameters;
//! * `load`: the nonlinear load and the coordinates it acts on;
//! * `statics`: the static equilibrium a run starts from;
//! * `contact`: the impact law of the rigid casing;
//! * `outputs`: the named outputs;
//! * `reference`: the reference implementation of a step;
//! * here: the simulator and the stepping loop shared by every algorithm.

use core::f64::consts::TAU;

use crate::layout::Layout;
use crate::params::Parameters;
use crate::reduced::{N_DOF, N_NONLINEAR, N_PAIRS};
use crate::state::State;
use crate::stepper::{Kinematics, LinearDynamics, NewmarkError, NonlinearLoad, StepStats};

mod contact;
mod error;
mod laws;
mod lean;
mod load;
mod model;
mod monitoring;
mod outputs;
mod pairs;
mod reference;
mod statics;

pub use error::{BuildError, StepError};
use lean::Lean;
pub use load::RotorLoad;
pub(crate) use model::Model;
pub use model::RotorModel;
use outputs::SpinImpulse;
pub use outputs::{Outputs, Readings};
pub use reference::Reference;

/// Shaft pairs of the general simulator ([`GeneralSimulator`]).
pub const GENERAL_PAIRS: usize = 32;

/// The simulator any rotor of up to [`GENERAL_PAIRS`] shaft pairs and the
/// layout's capacities runs in, padded (`rotorbed simulate --rotor` and the
/// FMU of a rotor file): `H = 32`, `P = MAX_BEARINGS + MAX_RUBS`,
/// `Q = MAX_PEDESTALS`. A size of the harness and the FMU, which run any
/// rotor without a rebuild; the firmware is compiled for its rotor's own.
pub type GeneralSimulator = Simulator<
    { 2 * (GENERAL_PAIRS + crate::layout::MAX_PEDESTALS) },
    GENERAL_PAIRS,
    { 2 * (crate::layout::MAX_NONLINEAR_PAIRS + crate::layout::MAX_PEDESTALS) },
>;

/// The faulted rotor, ready to step: by default the core's reduced model
/// of the paper's rotor (`N = N_DOF` coordinates, `H = N_PAIRS` shaft
/// pairs, `NL = N_NONLINEAR` nonlinear coordinates); any [`RotorModel`] of
/// `H` pairs steps the same way with its [`Layout`] of `Q` pedestals and
/// `P` nonlinear shaft pairs, `N = 2(H + Q)`, `NL = 2(P + Q)`.
#[derive(Clone, Debug)]
pub struct Simulator<const N: usize = N_DOF, const H: usize = N_PAIRS, const NL: usize = N_NONLINEAR> {
    model: Model<H>,
    engine: Lean<H, NL>,
    state: State<N>,
    last_stats: StepStats,
    /// The layout is the paper rotor's of the parameters (rebuilt with
    /// them), not one given.
    paper: bool,
}

/// One internal step as the stepping algorithm sees it: its length, the
/// speed and angular acceleration of the rotor in it, and the rotor angle
/// at its end.
#[derive(Clone, Copy, Debug)]
pub(crate) struct InternalStep {
    /// Step length h, s.
    pub h: f64,
    /// Speed at the end of the step, rad/s.
    pub speed: f64,
    /// Angular acceleration during the step, rad/s².
    pub accel: f64,
    /// Rotor angle φ at the end of the step, rad (unwrapped).
    pub angle: f64,
    /// `(cos φ, sin φ)`: the unbalances' direction at the end of the step,
    /// for the loads and the drive torque alike (one `sincos` a step).
    pub direction: [f64; 2],
}

/// A stepping algorithm: the Newmark–Newton solve of one internal step.
pub(crate) trait Engine<const N: usize, const H: usize, const NL: usize> {
    /// Advances `k` in place to the end of `step`, with the rub multiplier
    /// `lambda` warm-started and updated in place (on error both are left
    /// unspecified: the caller restores them).
    fn advance(
        &mut self,
        model: &Model<H>,
        k: &mut Kinematics<N>,
        step: &InternalStep,
        lambda: &mut f64,
    ) -> Result<StepStats, NewmarkError>;
}

impl Simulator<N_DOF> {
    /// Builds the simulator of the core's reduced model and places the rotor
    /// at rest in its static equilibrium at `params.initial_speed`.
    pub fn new(params: Parameters) -> Result<Self, BuildError> {
        Self::with_model(params, RotorModel::reduced())
    }

    /// [`Simulator::new`] in place, into `slot` (left `None` on error):
    /// nothing the size of a simulator passes through the stack, which a
    /// microcontroller's RAM would feel (the value returned by `new` is
    /// moved through its callers' frames).
    pub fn new_in(slot: &mut Option<Self>, params: Parameters) -> Result<&mut Self, BuildError> {
        let sim = Self::shell_in(slot, RotorModel::reduced());
        if let Err(e) = sim.rebuild_paper(params) {
            *slot = None;
            return Err(e);
        }
        Ok(slot.as_mut().expect("just built"))
    }
}

impl<const N: usize, const H: usize, const NL: usize> Simulator<N, H, NL> {
    /// Builds the simulator of the paper rotor's `model` (kept by reference:
    /// the core's own is a table in flash) with the layout of `params`
    /// ([`Layout::paper`]) and places the rotor at rest in its static
    /// equilibrium at `params.initial_speed`.
    pub fn with_model(params: Parameters, model: &'static RotorModel<H>) -> Result<Self, BuildError> {
        let mut sim = Self::shell(model);
        sim.rebuild_paper(params)?;
        Ok(sim)
    }

    /// Builds the simulator of any rotor: its shaft `model` and its
    /// `layout`, with the run's values of `params` (gravity, initial speed,
    /// Rayleigh ratios, solver; its paper-rotor values are not used), at
    /// rest in its static equilibrium at `params.initial_speed`.
    /// Every value of the layout is checked ([`Layout::validate`]), and
    /// every index it holds against the model's sizes.
    pub fn with_layout(params: Parameters, model: &'static RotorModel<H>, layout: Layout) -> Result<Self, BuildError> {
        layout.validate()?;
        if !layout.indices_fit(H) {
            return Err(BuildError::Layout);
        }
        let mut sim = Self::shell(model);
        sim.paper = false;
        sim.rebuild_with(params, layout)?;
        Ok(sim)
    }

    /// [`Simulator::with_layout`] in place, into `slot` (left `None` on
    /// error), as [`Simulator::new_in`] builds the paper rotor's: nothing
    /// the size of a simulator passes through the stack.
    pub fn with_layout_in<'s>(
        slot: &'s mut Option<Self>,
        params: Parameters,
        model: &'static RotorModel<H>,
        layout: Layout,
    ) -> Result<&'s mut Self, BuildError> {
        let sim = Self::shell_in(slot, model);
        if let Err(e) = sim.rebuild_with_layout(params, layout) {
            *slot = None;
            return Err(e);
        }
        Ok(slot.as_mut().expect("just built"))
    }

    /// Rebuilds this simulator in place for `params` and `layout` (the
    /// same model), as [`Simulator::with_layout`] would build it; on error
    /// it is left as it was. For a caller that has the layout at hand (a
    /// firmware that builds it from code), which spares the copy of the
    /// present one that [`Simulator::rebuild`] makes.
    pub fn rebuild_with_layout(&mut self, params: Parameters, layout: Layout) -> Result<(), BuildError> {
        layout.validate()?;
        if !layout.indices_fit(H) {
            return Err(BuildError::Layout);
        }
        self.rebuild_with(params, layout)?;
        self.paper = false;
        Ok(())
    }

    /// Storage for a simulator of `model`, all zeros: what
    /// [`Simulator::rebuild`] fills in place. Built at run time, mostly by
    /// memsets: a constant simulator would be a copy of its bytes in flash.
    const fn shell(model: &'static RotorModel<H>) -> Self {
        Self {
            model: Model::shell(model),
            engine: Lean::new(),
            state: State::at_rest(0.0),
            last_stats: StepStats { steps: 0, newton_iterations: 0, multiplier_passes: 0, jacobians: 0 },
            paper: true,
        }
    }

    /// [`Simulator::shell`] put into `slot`, in a frame of its own (any
    /// temporary it takes is gone before the simulator is built).
    #[inline(never)]
    fn shell_in<'s>(slot: &'s mut Option<Self>, model: &'static RotorModel<H>) -> &'s mut Self {
        slot.insert(Self::shell(model))
    }

    /// Rebuilds this simulator in place for `params` (the same model), as
    /// [`Simulator::with_model`] would build it; on error it is left as it
    /// was. A simulator kept in one place (a microcontroller's RAM) is
    /// rebuilt without moving it.
    pub fn rebuild(&mut self, params: Parameters) -> Result<(), BuildError> {
        let layout = if self.paper { Layout::paper(&params, self.model.rotor) } else { self.model.layout() };
        self.rebuild_with(params, layout)
    }

    /// Rebuilds this simulator in place for `params` with the paper rotor's
    /// layout of them ([`Layout::paper`]), kept from then on: what
    /// [`Simulator::rebuild`] does for [`Simulator::new`]'s and
    /// [`Simulator::with_model`]'s, without the code that copies another
    /// layout (a firmware of the paper rotor links none). On error it is
    /// left as it was.
    pub fn rebuild_paper(&mut self, params: Parameters) -> Result<(), BuildError> {
        self.rebuild_with(params, Layout::paper(&params, self.model.rotor))?;
        self.paper = true;
        Ok(())
    }

    /// [`Simulator::rebuild`] with `layout`.
    #[cold]
    #[inline(never)]
    fn rebuild_with(&mut self, params: Parameters, layout: Layout) -> Result<(), BuildError> {
        const { assert!(N >= 2 * H && N.is_multiple_of(2) && NL <= N, "a model of H pairs has 2(H + Q) coordinates") };
        params.validate()?;
        let (p, q) = (layout.nonlinear_pairs as usize, layout.pedestals.len());
        if N != 2 * (H + q) || NL != 2 * (p + q) || p > H {
            return Err(BuildError::Layout);
        }
        // Built aside, in place, and moved in once whole: on error `self`
        // is untouched.
        let mut model = Model::shell(self.model.rotor);
        model.make_healthy(params, layout)?;
        let mut state = State::at_rest(0.0);
        model.place_at_rest::<N, NL>(&mut state)?;
        state.drive_torque = SpinImpulse::new(&model, &state).at_start();
        start_is_finite(&state, params.initial_speed)?;
        self.model = model;
        self.state = state;
        self.engine.reset();
        self.last_stats = StepStats::default();
        Ok(())
    }

    /// The parameters the simulator was built with.
    pub fn parameters(&self) -> &Parameters {
        &self.model.params
    }

    /// The linear matrices of all coordinates, assembled (for linear
    /// analyses).
    pub fn dynamics(&self) -> LinearDynamics<N> {
        self.model.dense_dynamics()
    }

    /// The weight of the shaft, discs and pedestal on every coordinate, N
    /// (the static load; gravity in `−y`).
    pub fn weight(&self) -> nalgebra::SVector<f64, N> {
        self.model.weight()
    }

    /// The equations of motion linearised about the present state: the
    /// tangents of the oil films, the pedestal support and (if touching) the
    /// rub added to the linear stiffness (`K − ∂f/∂q`) and damping
    /// (`C − ∂f/∂q̇`). At a static equilibrium these are the matrices of the
    /// rotor's small vibrations, for modes and Campbell diagrams.
    pub fn linearized(&self) -> LinearDynamics<N> {
        let k = &self.state.kinematics;
        let (q, w) = (load::nonlinear::<N, NL>(&k.displacement), load::nonlinear::<N, NL>(&k.velocity));
        let f = self.model.load.evaluate(&q, &w, self.state.speed, self.state.multiplier);
        let mut lin = self.model.dense_dynamics();
        for i in 0..NL {
            for j in 0..NL {
                lin.stiffness[(i, j)] -= f.d_position[(i, j)];
                lin.damping[(i, j)] -= f.d_velocity[(i, j)];
            }
        }
        lin
    }

    /// The first rub's casing centre `[x, y]`, m (`[0, 0]` with no rub
    /// in force).
    pub fn casing_centre(&self) -> [f64; 2] {
        self.model.load.rubs.first().map_or([0.0; 2], |r| r.centre)
    }

    /// The layout the simulator was built with.
    pub fn layout(&self) -> Layout {
        self.model.layout()
    }

    /// The whole state.
    pub fn state(&self) -> State<N> {
        self.state
    }

    /// Continues from `state` (taken earlier from a simulator with the same
    /// parameters): the run then continues bit for bit.
    pub fn set_state(&mut self, state: State<N>) {
        self.state = state;
    }

    /// Counters of the last call of [`Simulator::step`], summed over its
    /// internal steps.
    pub fn last_step_stats(&self) -> StepStats {
        self.last_stats
    }

    /// Advances the simulation by `interval` seconds while the speed goes
    /// linearly from its present value to `speed` (rad/s), in equal internal
    /// steps no longer than `solver.time_step`. On error the state is left
    /// as it was.
    pub fn step(&mut self, interval: f64, speed: f64) -> Result<(), StepError> {
        let Self { model, engine, state, last_stats, .. } = self;
        drive::<N, H, NL>(model, engine, state, last_stats, interval, speed, None)
    }

    /// [`Simulator::step`] after a jump of the speed to `start_speed` at the
    /// step's start (the displacements and velocities stay): the speed goes
    /// linearly from `start_speed` to `end_speed` (rad/s). The jump's
    /// angular impulse `I_p ΔΩ` counts in the step's mean drive torque
    /// (the `drive.torque` output), so that over any sequence of steps
    /// `Σ T̄ h = I_p ΔΩ + ∫ (drag + rub + unbalance) dt`.
    pub fn step_from(&mut self, interval: f64, start_speed: f64, end_speed: f64) -> Result<(), StepError> {
        self.jump_then(interval, start_speed, |sim| sim.step(interval, end_speed))
    }

    /// Jumps the speed to `start_speed`, then takes `step` (of `interval`
    /// s), counting the jump's angular impulse in the drive torque; on an
    /// error the state is left as it was.
    fn jump_then(
        &mut self,
        interval: f64,
        start_speed: f64,
        step: impl FnOnce(&mut Self) -> Result<(), StepError>,
    ) -> Result<(), StepError> {
        if !start_speed.is_finite() {
            return Err(StepError::InvalidSpeed(start_speed));
        }
        let before = self.state;
        self.state.speed = start_speed;
        let result = step(self);
        match result {
            Ok(()) => {
                self.state.drive_torque += self.model.rotor.polar_inertia * (start_speed - before.speed) / interval;
            }
            Err(_) => self.state = before,
        }
        result
    }
}

/// The error of a start that is not finite: extreme parameters can leave
/// the accelerations, and with them the drive torque, infinite or NaN.
fn start_is_finite<const N: usize>(state: &State<N>, speed: f64) -> Result<(), BuildError> {
    let k = &state.kinematics;
    let finite = |v: &nalgebra::SVector<f64, N>| v.iter().all(|x| x.is_finite());
    if finite(&k.displacement) && finite(&k.velocity) && finite(&k.acceleration) && state.drive_torque.is_finite() {
        Ok(())
    } else {
        Err(BuildError::NotFinite(speed))
    }
}

/// What [`drive`] calls after each internal step: the model, the state,
/// the step's length (s) and the angle it turned (rad).
type Observer<'a, const N: usize, const H: usize> = dyn FnMut(&Model<H>, &State<N>, f64, f64) + 'a;

/// [`Simulator::step`] with the stepping algorithm `engine`: splits the
/// interval into equal internal steps, ramps the speed linearly, applies the
/// impact law after each step and commits the state only if every step
/// succeeded. `observe` (if any) sees the state after each internal step,
/// with the step's length and the angle it turned.
fn drive<const N: usize, const H: usize, const NL: usize>(
    model: &Model<H>,
    engine: &mut impl Engine<N, H, NL>,
    state: &mut State<N>,
    last_stats: &mut StepStats,
    interval: f64,
    speed: f64,
    // (dyn: one copy of the step's code for `step` and `step_monitored`,
    // 1.4 KB less of a firmware's flash, at the same instructions a step
    // as generic code measured on the Cortex-M7; none: no call at all)
    mut observe: Option<&mut Observer<'_, N, H>>,
) -> Result<(), StepError> {
    if !(interval.is_finite() && interval > 0.0) {
        return Err(StepError::InvalidInterval(interval));
    }
    if !speed.is_finite() {
        return Err(StepError::InvalidSpeed(speed));
    }
    // An interval within 1e-9 of a multiple of h is that multiple (so that
    // 1 ms at h = 62.5 µs is 16 steps, not 17 for a rounding error).
    let ratio = interval / model.params.solver.time_step;
    let nearest = libm::round(ratio);
    let steps = if nearest >= 1.0 && libm::fabs(ratio - nearest) <= 1e-9 * ratio { nearest } else { libm::ceil(ratio) };
    // (`ratio` is finite and positive here, so `steps` is not NaN.)
    if steps > u32::MAX as f64 {
        return Err(StepError::IntervalTooLong(interval));
    }
    let steps = (steps as u32).max(1);
    let h = interval / steps as f64;
    let start = *state;
    let (speed0, accel) = (start.speed, (speed - start.speed) / interval);
    let mut spin = SpinImpulse::new(model, &start);
    *last_stats = StepStats::default();
    for k in 1..=steps {
        let speed_k = speed0 + (speed - speed0) * (k as f64 / steps as f64);
        let phi = state.rotor_angle + 0.5 * h * (state.speed + speed_k);
        let (sin, cos) = libm::sincos(phi);
        let step = InternalStep { h, speed: speed_k, accel, angle: phi, direction: [cos, sin] };
        let time = state.time + h;
        match engine.advance(model, &mut state.kinematics, &step, &mut state.multiplier) {
            Ok(stats) => last_stats.accumulate(stats),
            Err(cause) => {
                *state = start;
                return Err(StepError::Solver { time, cause });
            }
        }
        state.contact_force = spin.close_step::<N, H, NL>(model, &mut state.kinematics, &step, state.multiplier);
        let turned = phi - state.rotor_angle;
        state.rotor_angle = phi.rem_euclid_tau();
        state.speed = speed_k;
        state.time = start.time + interval * (k as f64 / steps as f64);
        if let Some(observe) = observe.as_mut() {
            observe(model, state, h, turned);
        }
    }
    // Land exactly on the requested speed.
    state.speed = speed;
    state.drive_torque = spin.mean(interval, speed - speed0, model.rotor.polar_inertia);
    Ok(())
}

/// Wrapping of an angle to `[0, 2π)`.
trait WrapTau {
    fn rem_euclid_tau(self) -> f64;
}

impl WrapTau for f64 {
    fn rem_euclid_tau(self) -> f64 {
        // (the monitor's wrap: the same numbers as through libm's fmod)
        crate::monitor::wrap(self, TAU)
    }
}
