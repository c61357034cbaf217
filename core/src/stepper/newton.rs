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
//! rate is the change of `T` over the iteration, small for a step's smooth
//! motion). Where a step shrinks the residual less than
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
    pub linear: &'a SVector<f64, NL>,
    /// `q_n`, the positions at the start of the step, m.
    pub start: &'a SVector<f64, NL>,
    /// `w_p`, the velocities at `q = q_n`, m/s.
    pub velocity: &'a SVector<f64, NL>,
    /// `a₁`, 1/s.
    pub a1: f64,
    /// Speed, rad/s.
    pub speed: f64,
}

/// The chord iteration keeps its Jacobian while each step shrinks the
/// residual at least this much (a fresh Jacobian converges quadratically).
const CHORD_CONTRACTION: f64 = 0.1;

/// A point of the iteration: positions, force there, residual.
#[derive(Clone, Copy, Debug)]
struct Point<const NL: usize> {
    q: SVector<f64, NL>,
    f: SVector<f64, NL>,
    g: SVector<f64, NL>,
}

/// The Newton iteration's scratch: every part is written before it is
/// read, so one kept with the caller (not cleared per step) changes
/// nothing but the cost.
#[derive(Clone, Copy, Debug)]
pub struct NewtonWork<const NL: usize> {
    /// `T` of the last evaluation with tangents.
    tangent: SMatrix<f64, NL, NL>,
    /// `I − S T`, factorised.
    jacobian: Lu<NL>,
    /// The present point of the iteration and a trial (the two swap).
    points: [Point<NL>; 2],
}

impl<const NL: usize> NewtonWork<NL> {
    /// Fresh scratch (a constant: it can be placed without a temporary).
    pub const NEW: Self = {
        let zero = SVector::from_array_storage(nalgebra::ArrayStorage([[0.0; NL]; 1]));
        let point = Point { q: zero, f: zero, g: zero };
        Self {
            tangent: SMatrix::from_array_storage(nalgebra::ArrayStorage([[0.0; NL]; NL])),
            jacobian: Lu::STORAGE,
            points: [point; 2],
        }
    };
}

type Work<const NL: usize> = NewtonWork<NL>;

impl<const NL: usize> Condensed<'_, NL> {
    /// `w(q) = w_p + a₁ (q − q_n)`.
    fn velocity_of(&self, q: &SVector<f64, NL>) -> SVector<f64, NL> {
        SVector::from_fn(|i, _| self.velocity[i] + self.a1 * (q[i] - self.start[i]))
    }

    /// `g = q − q₀ − S f`, each entry accumulated in the order of `f`.
    fn residual_into(&self, x: &mut Point<NL>) {
        let s = &self.compliance.data.0;
        for i in 0..NL {
            let mut gi = x.q[i] - self.linear[i];
            for j in 0..NL {
                gi -= s[j][i] * x.f[j];
            }
            x.g[i] = gi;
        }
    }

    /// The point at `q` with the force alone.
    fn point<L: NonlinearLoad<NL>>(&self, load: &L, q: SVector<f64, NL>, lambda: f64, x: &mut Point<NL>) {
        x.q = q;
        x.f = load.force(&q, &self.velocity_of(&q), self.speed, lambda);
        self.residual_into(x);
    }

    /// The converged nonlinear forces from the predictor `q` (updated in
    /// place to the converged positions), with the multiplier passes of
    /// the load (`lambda` warm-started and updated), in the scratch `work`.
    pub fn solve<L: NonlinearLoad<NL>>(
        &self,
        load: &L,
        q: &mut SVector<f64, NL>,
        lambda: &mut f64,
        stats: &mut StepStats,
        work: &mut NewtonWork<NL>,
    ) -> Result<SVector<f64, NL>, NewmarkError> {
        loop {
            stats.multiplier_passes += 1;
            let force = self.newton(load, q, *lambda, stats, work)?;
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

    /// The load and its tangent at the point `at` of `work` (its force and
    /// residual, the tangent) and the Jacobian `I − S T` factorised, all
    /// into `work`.
    fn linearise_at<L: NonlinearLoad<NL>>(
        &self,
        load: &L,
        lambda: f64,
        at: usize,
        work: &mut Work<NL>,
        stats: &mut StepStats,
    ) -> Result<(), NewmarkError> {
        stats.jacobians += 1;
        let x = &mut work.points[at];
        x.f = load.step_tangent(&x.q, &self.velocity_of(&x.q), self.speed, lambda, self.a1, &mut work.tangent);
        self.residual_into(x);
        let (s, t) = (&self.compliance.data.0, &work.tangent.data.0);
        let factorised = work.jacobian.refactor(|m| {
            // Column j: e_j − S T_j, skipping the zeros of the block-sparse T.
            for (j, (mj, tj)) in m.data.0.iter_mut().zip(t).enumerate() {
                let mut col = [0.0; NL];
                col[j] = 1.0;
                for (sk, &tkj) in s.iter().zip(tj) {
                    if tkj != 0.0 {
                        for i in 0..NL {
                            col[i] -= sk[i] * tkj;
                        }
                    }
                }
                *mj = col;
            }
        });
        if factorised {
            Ok(())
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
        let finite = |d: &SVector<f64, NL>| {
            if d.as_slice().iter().all(|v| v.is_finite()) {
                Ok(())
            } else {
                Err(NewmarkError::NotFinite)
            }
        };
        let (mut at, mut trial) = (0, 1);
        work.points[at].q = *q;
        self.linearise_at(load, lambda, at, work, stats)?;
        for _ in 0..NEWTON_MAX_ITERATIONS {
            stats.newton_iterations += 1;
            let mut delta = work.points[at].g;
            work.jacobian.solve_in_place(&mut delta);
            finite(&delta)?;
            if delta.as_slice().iter().all(|d| libm::fabs(*d) <= NEWTON_TOLERANCE) {
                // f(q − δ) to first order; q then consistent with it.
                let force = work.points[at].f - work.tangent * delta;
                *q = self.linear + self.compliance * force;
                return Ok(force);
            }
            let q_trial = work.points[at].q - delta;
            self.point(load, q_trial, lambda, &mut work.points[trial]);
            let (r2, r2_trial) = (work.points[at].g.norm_squared(), work.points[trial].g.norm_squared());
            if r2_trial <= CHORD_CONTRACTION * CHORD_CONTRACTION * r2 {
                // Contracting fast: keep the Jacobian.
                (at, trial) = (trial, at);
                continue;
            }
            if r2_trial < r2 {
                // Converging, but the tangent has changed (a kink crossed):
                // a fresh Jacobian where the iteration has got to.
                (at, trial) = (trial, at);
                self.linearise_at(load, lambda, at, work, stats)?;
                continue;
            }
            // Diverging: a full Newton step from q, with a line search on
            // |g| (contact laws have kinks where a full step can cycle).
            self.linearise_at(load, lambda, at, work, stats)?;
            let mut delta = work.points[at].g;
            work.jacobian.solve_in_place(&mut delta);
            finite(&delta)?;
            let mut step = 1.0;
            let start = work.points[at].q;
            self.point(load, start - delta, lambda, &mut work.points[trial]);
            while work.points[trial].g.norm() > work.points[at].g.norm() && step > 1.0 / 64.0 {
                step *= 0.5;
                self.point(load, start - delta * step, lambda, &mut work.points[trial]);
            }
            (at, trial) = (trial, at);
            self.linearise_at(load, lambda, at, work, stats)?;
        }
        Err(NewmarkError::NewtonDiverged)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stepper::NonlinearForce;

    /// `f = −k q³ − c w` on one coordinate, or (kinked) `−k₁q` below `q = a`
    /// and `−k₁a − k₂(q − a)` above: a smooth and a piecewise-linear law.
    struct Spring {
        kinked: bool,
    }

    impl NonlinearLoad<1> for Spring {
        fn evaluate(&self, q: &SVector<f64, 1>, w: &SVector<f64, 1>, _: f64, _: f64) -> NonlinearForce<1> {
            let (q, w) = (q[0], w[0]);
            let (f, k) = if self.kinked {
                let (k1, k2, a) = (1e6, 1e9, 1e-5);
                if q < a {
                    (-k1 * q, -k1)
                } else {
                    (-k1 * a - k2 * (q - a), -k2)
                }
            } else {
                (-1e12 * q * q * q, -3e12 * q * q)
            };
            let c = 20.0;
            NonlinearForce {
                force: SVector::from([f - c * w]),
                d_position: SMatrix::from([[k]]),
                d_velocity: SMatrix::from([[-c]]),
            }
        }
    }

    /// The root of `g(q) = q − q₀ − s f(q, w(q))` by bisection.
    fn bisect(p: &Condensed<1>, load: &Spring) -> f64 {
        let g = |q: f64| {
            let q = SVector::from([q]);
            (q - p.linear - p.compliance * load.force(&q, &p.velocity_of(&q), 0.0, 0.0))[0]
        };
        let (mut lo, mut hi) = (-1e-3, 1e-3);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if (g(mid) > 0.0) == (g(hi) > 0.0) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// From a far predictor, across the kink of the piecewise-linear law
    /// (chord steps, a refreshed Jacobian, the line search) and on the smooth
    /// one, the iteration ends at the root bisection finds (to 1 pm), and its
    /// force is the law's there.
    #[test]
    fn converges_to_the_root_of_smooth_and_kinked_laws() {
        let s = SMatrix::from([[2e-8]]);
        for (kinked, q0, start) in [(false, 4e-4, 0.0), (true, 5e-4, 0.0), (true, 5e-4, 3e-4), (true, -2e-4, 1e-4)] {
            let load = Spring { kinked };
            let (linear, start_q, velocity) = (SVector::from([q0]), SVector::from([0.0]), SVector::from([0.0]));
            let p = Condensed {
                compliance: &s,
                linear: &linear,
                start: &start_q,
                velocity: &velocity,
                a1: 3.2e4,
                speed: 0.0,
            };
            let mut q = SVector::from([start]);
            let (mut lambda, mut stats, mut work) = (0.0, StepStats::default(), NewtonWork::NEW);
            let f = p.solve(&load, &mut q, &mut lambda, &mut stats, &mut work).unwrap();
            let root = bisect(&p, &load);
            assert!((q[0] - root).abs() < 1e-12, "kinked {kinked}: {} vs {root}", q[0]);
            // The force to the position's tolerance times the law's stiffness.
            let r = SVector::from([root]);
            let mut t = SMatrix::zeros();
            let exact = load.step_tangent(&r, &p.velocity_of(&r), 0.0, 0.0, p.a1, &mut t)[0];
            assert!((f[0] - exact).abs() < 1e-12 * t[(0, 0)].abs(), "force {} vs {exact}", f[0]);
            assert!(stats.newton_iterations < 20);
        }
    }
}
