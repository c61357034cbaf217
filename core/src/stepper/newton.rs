//! Simplified Newton–Raphson on the condensed nonlinear problem of a
//! Newmark step,
//!
//! ```text
//!   g(q) = q − q₀ − S f(q, w(q)) = 0,   w(q) = a₁ (q − q_n) + w_p,
//! ```
//!
//! (derived in the docs of the Newmark stepper): `S = PᵀJ⁻¹P` is the step's
//! compliance on the `NL` nonlinear coordinates and `q₀` their position
//! under the linear forces alone. The Jacobian `I − S T`,
//! `T = ∂f/∂q + a₁ ∂f/∂w`, is formed and factorised once, at the predictor,
//! and reused while the iteration contracts fast (the chord method: its
//! rate is the change of `T` over the iteration, a few parts in 10⁵ for a
//! step's smooth motion). Where a step shrinks the residual less than
//! tenfold (a kink of a contact law crossed) the Jacobian is refreshed where
//! the iteration has got to; where the residual grows, a full Newton step
//! from the last point with the backtracking line search on `|g|` that
//! contact kinks need.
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

/// The chord iteration keeps its Jacobian while each step shrinks the
/// residual at least this much (a fresh Jacobian converges quadratically).
const CHORD_CONTRACTION: f64 = 0.1;

/// The Newton iteration's matrices, kept in one place.
struct Work<const NL: usize> {
    /// `T` of the last evaluation with tangents.
    tangent: SMatrix<f64, NL, NL>,
    /// `I − S T`, factorised.
    jacobian: Lu<NL>,
}

impl<const NL: usize> Condensed<'_, NL> {
    fn velocity_of(&self, q: &SVector<f64, NL>) -> SVector<f64, NL> {
        let mut w = self.velocity;
        for i in 0..NL {
            w[i] += self.a1 * (q[i] - self.start[i]);
        }
        w
    }

    /// `g = q − q₀ − S f`.
    fn residual(&self, q: &SVector<f64, NL>, f: &SVector<f64, NL>) -> SVector<f64, NL> {
        let mut g = q - self.linear;
        let s = &self.compliance.data.0;
        for (col, &fj) in s.iter().zip(&f.data.0[0]) {
            for (gi, sij) in g.iter_mut().zip(col) {
                *gi -= sij * fj;
            }
        }
        g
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
        let mut work = Work { tangent: SMatrix::zeros(), jacobian: Lu::identity() };
        loop {
            stats.multiplier_passes += 1;
            let force = self.newton(load, q, *lambda, stats, &mut work)?;
            let compliance = || work.jacobian.inverse() * self.compliance;
            match load.update_multiplier(q, *lambda, stats.multiplier_passes, compliance) {
                None => return Ok(force),
                Some(_) if stats.multiplier_passes >= MULTIPLIER_MAX_PASSES => {
                    return Err(NewmarkError::MultiplierDiverged)
                }
                Some(new) => *lambda = new,
            }
        }
    }

    /// The load and its tangent at `q` (into `work`), the Jacobian
    /// `I − S T` factorised (into `work`); the force.
    fn linearise<L: NonlinearLoad<NL>>(
        &self,
        load: &L,
        q: &SVector<f64, NL>,
        lambda: f64,
        work: &mut Work<NL>,
    ) -> Result<SVector<f64, NL>, NewmarkError> {
        let f = load.step_tangent(q, &self.velocity_of(q), self.speed, lambda, self.a1, &mut work.tangent);
        let (s, t) = (&self.compliance.data.0, &work.tangent.data.0);
        let factorised = work.jacobian.refactor(|m| {
            *m = SMatrix::identity();
            // − S T, skipping the zeros of the (block-sparse) tangent.
            for (mj, tj) in m.data.0.iter_mut().zip(t) {
                for (sk, &tkj) in s.iter().zip(tj) {
                    if tkj != 0.0 {
                        for (mij, sik) in mj.iter_mut().zip(sk) {
                            *mij -= sik * tkj;
                        }
                    }
                }
            }
        });
        if factorised {
            Ok(f)
        } else {
            Err(NewmarkError::NewtonDiverged)
        }
    }

    /// One Newton solve at fixed `lambda`: the force; `work` keeps the
    /// factorised Jacobian last used.
    #[inline(never)]
    fn newton<L: NonlinearLoad<NL>>(
        &self,
        load: &L,
        q: &mut SVector<f64, NL>,
        lambda: f64,
        stats: &mut StepStats,
        work: &mut Work<NL>,
    ) -> Result<SVector<f64, NL>, NewmarkError> {
        let force_at = |q: &SVector<f64, NL>| load.force(q, &self.velocity_of(q), self.speed, lambda);
        let finite =
            |d: &SVector<f64, NL>| if d.iter().all(|v| v.is_finite()) { Ok(()) } else { Err(NewmarkError::NotFinite) };
        let mut f = self.linearise(load, q, lambda, work)?;
        let mut g = self.residual(q, &f);
        for _ in 0..NEWTON_MAX_ITERATIONS {
            stats.newton_iterations += 1;
            let mut delta = g;
            work.jacobian.solve_in_place(&mut delta);
            finite(&delta)?;
            if delta.amax() <= NEWTON_TOLERANCE {
                // f(q − δ) to first order; q then consistent with it.
                let force = f - work.tangent * delta;
                *q = self.linear + self.compliance * force;
                return Ok(force);
            }
            let mut trial = *q - delta;
            let mut f_trial = force_at(&trial);
            let mut g_trial = self.residual(&trial, &f_trial);
            let (r2, r2_trial) = (g.norm_squared(), g_trial.norm_squared());
            if r2_trial <= CHORD_CONTRACTION * CHORD_CONTRACTION * r2 {
                // Contracting fast: keep the Jacobian.
                (*q, f, g) = (trial, f_trial, g_trial);
                continue;
            }
            if r2_trial < r2 {
                // Converging, but the tangent has changed (a kink crossed):
                // a fresh Jacobian where the iteration has got to.
                *q = trial;
                f = self.linearise(load, q, lambda, work)?;
                g = self.residual(q, &f);
                continue;
            }
            // Diverging: a full Newton step from q, with a line search on
            // |g| (contact laws have kinks where a full step can cycle).
            self.linearise(load, q, lambda, work)?;
            let mut delta = g;
            work.jacobian.solve_in_place(&mut delta);
            finite(&delta)?;
            let mut step = 1.0;
            trial = *q - delta;
            f_trial = force_at(&trial);
            g_trial = self.residual(&trial, &f_trial);
            while g_trial.norm() > g.norm() && step > 1.0 / 64.0 {
                step *= 0.5;
                trial = *q - delta * step;
                f_trial = force_at(&trial);
                g_trial = self.residual(&trial, &f_trial);
            }
            *q = trial;
            f = self.linearise(load, q, lambda, work)?;
            g = self.residual(q, &f);
        }
        Err(NewmarkError::NewtonDiverged)
    }
}
