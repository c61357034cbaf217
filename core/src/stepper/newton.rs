//! Simplified Newton–Raphson on the condensed nonlinear problem of a
//! Newmark step,
//!
//! ```text
//!   g(q) = q − q₀ − S f(q, w(q)) = 0,   w(q) = a₁ (q − q_n) + w_p,
//! ```
//!
//! (module [`super`] derives it): `S = PᵀJ⁻¹P` is the step's compliance on
//! the `NL` nonlinear coordinates and `q₀` their position under the linear
//! forces alone. The Jacobian `I − S T`, `T = ∂f/∂q + a₁ ∂f/∂w`, is formed
//! and factorised once, at the predictor, and reused while the iteration
//! contracts (the chord method: its rate is the change of `T` over the
//! iteration, a few parts in 10⁵ for a step's motion); only where the
//! residual does not halve is the Jacobian refreshed at the current point,
//! with the backtracking line search on `|g|` that contact kinks need.
//!
//! Convergence is declared as in the reference algorithm, when the Newton
//! increment `δ` is below [`NEWTON_TOLERANCE`] in every coordinate; the
//! force is then taken at `q − δ` to first order, `f − T δ`, without a
//! further evaluation, and `q = q₀ + S f` is set from it (consistent with
//! the linear part exactly). From the Newmark predictor a step typically
//! takes two evaluations of the load (one with its tangents) and one
//! `NL × NL` factorisation.

use nalgebra::{SMatrix, SVector};

use super::{NewmarkError, NonlinearLoad, StepStats, MULTIPLIER_MAX_PASSES, NEWTON_MAX_ITERATIONS, NEWTON_TOLERANCE};
use crate::linalg::Lu;

/// The condensed problem of one step.
pub struct Condensed<'a, const NL: usize> {
    /// `S`, the compliance of the nonlinear coordinates, m/N.
    pub compliance: &'a SMatrix<f64, NL, NL>,
    /// `q₀`, m.
    pub linear: SVector<f64, NL>,
    /// `q_n`, the positions at the start of the step, m.
    pub start: SVector<f64, NL>,
    /// `w_p`, the velocities at `q = q_n`, m/s.
    pub velocity: SVector<f64, NL>,
    /// `a₁`, 1/s.
    pub a1: f64,
    /// Speed, rad/s.
    pub speed: f64,
}

/// `S T`, skipping the zeros of the (block-sparse) tangent `T`.
fn product<const NL: usize>(s: &SMatrix<f64, NL, NL>, t: &SMatrix<f64, NL, NL>) -> SMatrix<f64, NL, NL> {
    let mut out = SMatrix::<f64, NL, NL>::zeros();
    for j in 0..NL {
        for k in 0..NL {
            let tkj = t[(k, j)];
            if tkj != 0.0 {
                for i in 0..NL {
                    out[(i, j)] += s[(i, k)] * tkj;
                }
            }
        }
    }
    out
}

impl<const NL: usize> Condensed<'_, NL> {
    fn velocity_of(&self, q: &SVector<f64, NL>) -> SVector<f64, NL> {
        (q - self.start) * self.a1 + self.velocity
    }

    fn residual(&self, q: &SVector<f64, NL>, f: &SVector<f64, NL>) -> SVector<f64, NL> {
        q - self.linear - self.compliance * f
    }

    /// The converged nonlinear forces from the predictor `q` (updated in
    /// place to the converged positions), with the multiplier passes of
    /// the load (`lambda` warm-started and updated).
    pub fn solve<L: NonlinearLoad<NL>>(
        &self,
        load: &L,
        q: &mut SVector<f64, NL>,
        lambda: &mut f64,
        stats: &mut StepStats,
    ) -> Result<SVector<f64, NL>, NewmarkError> {
        loop {
            stats.multiplier_passes += 1;
            let (force, jacobian) = self.newton(load, q, *lambda, stats)?;
            let compliance = || jacobian.inverse() * self.compliance;
            match load.update_multiplier(q, *lambda, stats.multiplier_passes, compliance) {
                None => return Ok(force),
                Some(_) if stats.multiplier_passes >= MULTIPLIER_MAX_PASSES => {
                    return Err(NewmarkError::MultiplierDiverged)
                }
                Some(new) => *lambda = new,
            }
        }
    }

    /// One Newton solve at fixed `lambda`: the force and the factorised
    /// Jacobian last used.
    #[inline(never)]
    fn newton<L: NonlinearLoad<NL>>(
        &self,
        load: &L,
        q: &mut SVector<f64, NL>,
        lambda: f64,
        stats: &mut StepStats,
    ) -> Result<(SVector<f64, NL>, Lu<NL>), NewmarkError> {
        let tangent_at = |q: &SVector<f64, NL>| load.step_tangent(q, &self.velocity_of(q), self.speed, lambda, self.a1);
        let force_at = |q: &SVector<f64, NL>| load.force(q, &self.velocity_of(q), self.speed, lambda);
        let factorise = |t: &SMatrix<f64, NL, NL>| {
            Lu::new(SMatrix::<f64, NL, NL>::identity() - product(self.compliance, t))
                .ok_or(NewmarkError::NewtonDiverged)
        };
        let (mut f, mut t) = tangent_at(q);
        let mut jacobian = factorise(&t)?;
        let mut g = self.residual(q, &f);
        for _ in 0..NEWTON_MAX_ITERATIONS {
            stats.newton_iterations += 1;
            let delta = jacobian.solve(&g);
            if !delta.iter().all(|v| v.is_finite()) {
                return Err(NewmarkError::NotFinite);
            }
            if delta.amax() <= NEWTON_TOLERANCE {
                // f(q − δ) to first order; q then consistent with it.
                let force = f - t * delta;
                *q = self.linear + self.compliance * force;
                return Ok((force, jacobian));
            }
            let mut trial = *q - delta;
            let mut f_trial = force_at(&trial);
            let mut g_trial = self.residual(&trial, &f_trial);
            if g_trial.norm() <= 0.5 * g.norm() {
                // Contracting: keep the Jacobian.
                (*q, f, g) = (trial, f_trial, g_trial);
                continue;
            }
            // Not contracting: a full Newton step from q, with a line search
            // on |g| (contact laws have kinks where a full step can cycle).
            t = tangent_at(q).1;
            jacobian = factorise(&t)?;
            let delta = jacobian.solve(&g);
            if !delta.iter().all(|v| v.is_finite()) {
                return Err(NewmarkError::NotFinite);
            }
            let mut step = 1.0;
            (trial, f_trial) = (*q - delta, force_at(&(*q - delta)));
            g_trial = self.residual(&trial, &f_trial);
            while g_trial.norm() > g.norm() && step > 1.0 / 64.0 {
                step *= 0.5;
                trial = *q - delta * step;
                f_trial = force_at(&trial);
                g_trial = self.residual(&trial, &f_trial);
            }
            *q = trial;
            (f, t) = tangent_at(q);
            jacobian = factorise(&t)?;
            g = self.residual(q, &f);
        }
        Err(NewmarkError::NewtonDiverged)
    }
}
