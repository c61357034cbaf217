//! Newmark-β integration of
//!
//! ```text
//!   M ü + (C + Ω G) u̇ + (K + Ω̇ G) u = f_ext(t) + P f_nl(Pᵀu, Pᵀu̇)
//! ```
//!
//! where the nonlinear forces `f_nl` act on only `NL` of the `N` coordinates
//! (by convention the first `NL`: `P = [I; 0]`), for any dense linear
//! model. It is the reference step ([`crate::simulator::Reference`]); the
//! simulator's own step solves the same equations on the isotropic shaft's
//! complex coordinates (docs/performance.md) with the Newton iteration of
//! [`super::Condensed`].
//!
//! ## Why the step is cheap
//! With Newmark's relations, `ü_{n+1} = a₀(u − u_n) − a₂ u̇_n − a₃ ü_n` and
//! `u̇_{n+1} = a₁(u − u_n) − a₄ u̇_n − a₅ ü_n`, the step is the algebraic
//! equation `J u = b + P f_nl(q, w)` with the *linear* step operator
//! `J = a₀ M + a₁ (C + Ω G) + K + Ω̇ G` (`a₀ = 1/(βh²)`, `a₁ = γ/(βh)`).
//! So `u = J⁻¹b + Z f_nl` with `Z = J⁻¹P`, and projecting on the nonlinear
//! coordinates `q = Pᵀu` leaves an `NL`-dimensional problem
//!
//! ```text
//!   g(q) = q − q₀ − S f_nl(q, w(q)) = 0,   q₀ = PᵀJ⁻¹b,  S = PᵀJ⁻¹P,
//! ```
//!
//! which Newton–Raphson solves with the `NL × NL` Jacobian
//! `I − S (∂f/∂q + a₁ ∂f/∂w)`. `J` is factorised, and `Z` computed, once
//! for a given `(h, Ω, Ω̇)` and kept in a [`StepOperator`]; a step then costs
//! two `N × N` products, one `N × N` triangular solve and a few `NL × NL`
//! solves, with no refactorisation of the whole system per Newton iteration. The exact residual is used, so the
//! converged step is the full Newton–Newmark solution.
//!
//! ## Augmented Lagrange
//! A nonlinear load may hold one multiplier `λ` (the rub's) that must be
//! driven until its constraint is met; after each Newton solve the load is
//! shown the converged state and the step's compliance `∂q/∂f_nl =
//! (∂g/∂q)⁻¹ S` and may ask for another pass with a new `λ`.

use nalgebra::{SMatrix, SVector};

use crate::linalg::{mul_add, Lu};

/// Newmark parameters β and γ (average acceleration: β = 1/4, γ = 1/2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Newmark {
    /// β.
    pub beta: f64,
    /// γ.
    pub gamma: f64,
}

impl Newmark {
    /// The trapezoidal rule: unconditionally stable, no numerical damping,
    /// second order.
    pub const AVERAGE_ACCELERATION: Self = Self { beta: 0.25, gamma: 0.5 };

    /// `[a₀, a₁, a₂, a₃, a₄, a₅]` of the step `h` (module docs).
    pub fn coefficients(&self, h: f64) -> [f64; 6] {
        let (b, g) = (self.beta, self.gamma);
        [1.0 / (b * h * h), g / (b * h), 1.0 / (b * h), 1.0 / (2.0 * b) - 1.0, g / b - 1.0, h * (g / (2.0 * b) - 1.0)]
    }
}

/// The speed-independent linear matrices of the model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearDynamics<const N: usize> {
    /// Mass `M`.
    pub mass: SMatrix<f64, N, N>,
    /// Damping `C` (Rayleigh damping of the shaft plus discrete dampers).
    pub damping: SMatrix<f64, N, N>,
    /// Gyroscopic `G` (multiplied by `Ω` on `u̇` and by `Ω̇` on `u`).
    pub gyroscopic: SMatrix<f64, N, N>,
    /// Stiffness `K` (linear part).
    pub stiffness: SMatrix<f64, N, N>,
}

/// Displacement, velocity and acceleration of all coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics<const N: usize> {
    /// `u`.
    pub displacement: SVector<f64, N>,
    /// `u̇`.
    pub velocity: SVector<f64, N>,
    /// `ü`.
    pub acceleration: SVector<f64, N>,
}

impl<const N: usize> Kinematics<N> {
    /// At rest at `u = 0`.
    pub const fn zero() -> Self {
        const fn zeros<const N: usize>() -> SVector<f64, N> {
            SVector::from_array_storage(nalgebra::ArrayStorage([[0.0; N]; 1]))
        }
        Self { displacement: zeros(), velocity: zeros(), acceleration: zeros() }
    }
}

/// The nonlinear forces on the first `NL` coordinates, with their tangents.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NonlinearForce<const NL: usize> {
    /// `f_nl`.
    pub force: SVector<f64, NL>,
    /// `∂f_nl/∂q`.
    pub d_position: SMatrix<f64, NL, NL>,
    /// `∂f_nl/∂q̇`.
    pub d_velocity: SMatrix<f64, NL, NL>,
}

/// What the stepper needs to know of a model's loads.
pub trait NonlinearLoad<const NL: usize> {
    /// Nonlinear forces at positions `q`, velocities `w`, speed `speed`
    /// (rad/s) and augmented-Lagrange multiplier `lambda`.
    fn evaluate(&self, q: &SVector<f64, NL>, w: &SVector<f64, NL>, speed: f64, lambda: f64) -> NonlinearForce<NL>;

    /// The force of [`NonlinearLoad::evaluate`] alone (bit for bit), for
    /// loads that can skip their tangents.
    fn force(&self, q: &SVector<f64, NL>, w: &SVector<f64, NL>, speed: f64, lambda: f64) -> SVector<f64, NL> {
        self.evaluate(q, w, speed, lambda).force
    }

    /// The force and, written into `tangent`, its derivative along a
    /// Newmark step, in which the velocities follow the positions as
    /// `w = c q + const`: `T = ∂f/∂q + c ∂f/∂q̇` (the force bit for bit that
    /// of [`NonlinearLoad::evaluate`]).
    fn step_tangent(
        &self,
        q: &SVector<f64, NL>,
        w: &SVector<f64, NL>,
        speed: f64,
        lambda: f64,
        c: f64,
        tangent: &mut SMatrix<f64, NL, NL>,
    ) -> SVector<f64, NL> {
        let f = self.evaluate(q, w, speed, lambda);
        *tangent = f.d_position + f.d_velocity * c;
        f.force
    }

    /// Given the converged positions `q` of pass `pass` (1, 2, …) for
    /// multiplier `lambda` and the step's compliance `∂q/∂f_nl` (computed
    /// only if asked for), return `Some(new λ)` when the constraint is not
    /// yet met, `None` when it is. Loads without a multiplier keep the
    /// default, `None`.
    fn update_multiplier(
        &self,
        q: &SVector<f64, NL>,
        lambda: f64,
        pass: u32,
        compliance: impl FnOnce() -> SMatrix<f64, NL, NL>,
    ) -> Option<f64> {
        let _ = (q, lambda, pass, compliance);
        None
    }
}

/// The factorised step operator `J` and the speed-dependent damping for one
/// `(h, Ω, Ω̇)`, with `Z = J⁻¹P` (the response of all coordinates to unit
/// forces on the nonlinear ones) and `S = PᵀZ`.
#[derive(Clone, Copy, Debug)]
pub struct StepOperator<const N: usize, const NL: usize> {
    key: [u64; 3],
    damping: SMatrix<f64, N, N>,
    lu: Lu<N>,
    z: SMatrix<f64, N, NL>,
    s: SMatrix<f64, NL, NL>,
}

/// Why a step failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NewmarkError {
    /// The step operator `J` is singular.
    SingularOperator,
    /// Newton–Raphson did not converge within the iteration limit.
    NewtonDiverged,
    /// The augmented-Lagrange loop did not meet its tolerance.
    MultiplierDiverged,
    /// A non-finite number appeared.
    NotFinite,
}

/// Counters of one step, or summed over several.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StepStats {
    /// Internal steps counted.
    pub steps: u32,
    /// Newton iterations, summed over augmented-Lagrange passes.
    pub newton_iterations: u32,
    /// Augmented-Lagrange passes (1 when the first solve already met the
    /// tolerance or no contact is active).
    pub multiplier_passes: u32,
    /// Newton Jacobians formed and factorised, summed over passes.
    pub jacobians: u32,
}

impl StepStats {
    /// Adds the counters of another step.
    pub fn accumulate(&mut self, other: StepStats) {
        self.steps += other.steps;
        self.newton_iterations += other.newton_iterations;
        self.multiplier_passes += other.multiplier_passes;
        self.jacobians += other.jacobians;
    }
}

/// Newton stops when every increment is below this, m (1 pm: ~3e-9 of the
/// bearing clearance).
pub const NEWTON_TOLERANCE: f64 = 1e-12;
/// Newton iteration limit per pass.
pub const NEWTON_MAX_ITERATIONS: u32 = 40;
/// Augmented-Lagrange pass limit per step.
pub const MULTIPLIER_MAX_PASSES: u32 = 20;

impl<const N: usize, const NL: usize> StepOperator<N, NL> {
    /// Builds `J = a₀M + a₁(C + ΩG) + K + Ω̇G` and factorises it.
    pub fn new(
        dynamics: &LinearDynamics<N>,
        scheme: Newmark,
        h: f64,
        speed: f64,
        accel: f64,
    ) -> Result<Self, NewmarkError> {
        let [a0, a1, ..] = scheme.coefficients(h);
        let damping = dynamics.damping + dynamics.gyroscopic * speed;
        let operator = dynamics.mass * a0 + damping * a1 + dynamics.stiffness + dynamics.gyroscopic * accel;
        let lu = Lu::new(operator).ok_or(NewmarkError::SingularOperator)?;
        let mut z = SMatrix::<f64, N, NL>::zeros();
        for j in 0..NL {
            let mut e = SVector::<f64, N>::zeros();
            e[j] = 1.0;
            z.set_column(j, &lu.solve(&e));
        }
        if !z.iter().all(|v| v.is_finite()) {
            return Err(NewmarkError::SingularOperator);
        }
        let s = z.fixed_rows::<NL>(0).into_owned();
        Ok(Self { key: Self::key_of(h, speed, accel), damping, lu, z, s })
    }

    fn key_of(h: f64, speed: f64, accel: f64) -> [u64; 3] {
        [h.to_bits(), speed.to_bits(), accel.to_bits()]
    }

    /// Whether this operator was built for exactly `(h, Ω, Ω̇)`.
    pub fn is_for(&self, h: f64, speed: f64, accel: f64) -> bool {
        self.key == Self::key_of(h, speed, accel)
    }
}

impl Newmark {
    /// Advances `state` by one step `h` to speed `speed` (rad/s) with
    /// angular acceleration `accel` (rad/s²) and external load `f_ext`
    /// (evaluated at the end of the step). `lambda` is the multiplier,
    /// warm-started from the previous step and updated in place.
    #[allow(clippy::too_many_arguments)]
    pub fn step<const N: usize, const NL: usize, L: NonlinearLoad<NL>>(
        &self,
        dynamics: &LinearDynamics<N>,
        operator: &StepOperator<N, NL>,
        load: &L,
        state: &Kinematics<N>,
        f_ext: &SVector<f64, N>,
        h: f64,
        speed: f64,
        lambda: &mut f64,
    ) -> Result<(Kinematics<N>, StepStats), NewmarkError> {
        let [a0, a1, a2, a3, a4, a5] = self.coefficients(h);
        let (u_n, v_n, acc_n) = (&state.displacement, &state.velocity, &state.acceleration);
        let mut b = *f_ext;
        mul_add(&dynamics.mass, &(u_n * a0 + v_n * a2 + acc_n * a3), &mut b);
        mul_add(&operator.damping, &(u_n * a1 + v_n * a4 + acc_n * a5), &mut b);
        let u0 = operator.lu.solve(&b);
        let s = operator.s;
        let q0: SVector<f64, NL> = u0.fixed_rows::<NL>(0).into_owned();
        let q_n: SVector<f64, NL> = u_n.fixed_rows::<NL>(0).into_owned();
        let w_pred: SVector<f64, NL> = (v_n * -a4 - acc_n * a5).fixed_rows::<NL>(0).into_owned();
        let velocity_of = |q: &SVector<f64, NL>| (q - q_n) * a1 + w_pred;

        // Start from the Newmark predictor with unchanged acceleration.
        let mut q: SVector<f64, NL> = (u_n + v_n * h + acc_n * (0.5 * h * h)).fixed_rows::<NL>(0).into_owned();
        let mut stats = StepStats { steps: 1, ..StepStats::default() };
        let force = loop {
            stats.multiplier_passes += 1;
            let (force, jacobian) = self.newton(load, &s, &q0, &mut q, &velocity_of, a1, speed, *lambda, &mut stats)?;
            let compliance = || Lu::new(jacobian).map_or(SMatrix::zeros(), |j| j.inverse() * s);
            match load.update_multiplier(&q, *lambda, stats.multiplier_passes, compliance) {
                None => break force,
                Some(_) if stats.multiplier_passes >= MULTIPLIER_MAX_PASSES => {
                    return Err(NewmarkError::MultiplierDiverged)
                }
                Some(new) => *lambda = new,
            }
        };

        let mut displacement = u0;
        mul_add(&operator.z, &force, &mut displacement);
        let du = displacement - u_n;
        let next = Kinematics {
            displacement,
            velocity: du * a1 - v_n * a4 - acc_n * a5,
            acceleration: du * a0 - v_n * a2 - acc_n * a3,
        };
        if !next.displacement.iter().chain(next.velocity.iter()).all(|v| v.is_finite()) {
            return Err(NewmarkError::NotFinite);
        }
        Ok((next, stats))
    }

    /// Newton–Raphson on `g(q) = q − q₀ − S f(q, w(q))`, with a backtracking
    /// line search on `|g|` (contact laws have kinks where a full Newton step
    /// can cycle). Returns the force of the last evaluation (so that
    /// `q₀ + S f` is the consistent update) and the Jacobian `∂g/∂q` there.
    #[allow(clippy::too_many_arguments)]
    fn newton<const NL: usize, L: NonlinearLoad<NL>>(
        &self,
        load: &L,
        s: &SMatrix<f64, NL, NL>,
        q0: &SVector<f64, NL>,
        q: &mut SVector<f64, NL>,
        velocity_of: &impl Fn(&SVector<f64, NL>) -> SVector<f64, NL>,
        a1: f64,
        speed: f64,
        lambda: f64,
        stats: &mut StepStats,
    ) -> Result<(SVector<f64, NL>, SMatrix<f64, NL, NL>), NewmarkError> {
        let eval = |q: &SVector<f64, NL>| {
            let f = load.evaluate(q, &velocity_of(q), speed, lambda);
            let residual = q - q0 - s * f.force;
            (f, residual)
        };
        let (mut f, mut residual) = eval(q);
        for _ in 0..NEWTON_MAX_ITERATIONS {
            stats.newton_iterations += 1;
            stats.jacobians += 1;
            let jacobian = SMatrix::<f64, NL, NL>::identity() - s * (f.d_position + f.d_velocity * a1);
            let delta = Lu::new(jacobian).ok_or(NewmarkError::NewtonDiverged)?.solve(&residual);
            if !delta.iter().all(|v| v.is_finite()) {
                return Err(NewmarkError::NotFinite);
            }
            let mut t = 1.0;
            let (mut trial, mut next) = (*q - delta, eval(&(*q - delta)));
            while next.1.norm() > residual.norm() && t > 1.0 / 64.0 {
                t *= 0.5;
                trial = *q - delta * t;
                next = eval(&trial);
            }
            *q = trial;
            (f, residual) = next;
            // Converged when the full Newton step is below the tolerance (not
            // the step the line search shortened).
            if delta.amax() <= NEWTON_TOLERANCE {
                // The fixed-point update with the last force is consistent
                // with the linear part exactly.
                *q = q0 + s * f.force;
                return Ok((f.force, jacobian));
            }
        }
        Err(NewmarkError::NewtonDiverged)
    }
}
