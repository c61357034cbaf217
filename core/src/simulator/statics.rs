//! The state a run starts from: the rotor at rest in its static
//! equilibrium, with the acceleration the equations of motion give there.

use nalgebra::{SMatrix, SVector};

use super::load::NlVector;
use super::pairs::{self, mul_add, C, NL_PAIRS, PEDESTAL_PAIR};
use super::{BuildError, Model};
use crate::linalg::{Cholesky, Lu};
use crate::reduced::{N_NONLINEAR, RUB_NODE};
use crate::state::State;
use crate::stepper::{Kinematics, NonlinearLoad};

/// Iteration limit of the static-equilibrium solver.
const STATIC_MAX_ITERATIONS: u32 = 400;

type NlMatrix = SMatrix<f64, N_NONLINEAR, N_NONLINEAR>;

/// Displacements of the shaft's pairs and the pedestal, m.
#[derive(Clone, Copy, Debug)]
struct Position<const H: usize> {
    shaft: [C; H],
    pedestal: [f64; 2],
}

impl<const H: usize> Position<H> {
    fn nonlinear(&self) -> NlVector {
        let mut q = NlVector::zeros();
        for a in 0..NL_PAIRS {
            (q[2 * a], q[2 * a + 1]) = (self.shaft[a].re, self.shaft[a].im);
        }
        let p = 2 * PEDESTAL_PAIR;
        (q[p], q[p + 1]) = (self.pedestal[0], self.pedestal[1]);
        q
    }

    fn norm2(&self) -> f64 {
        self.shaft.iter().map(|z| z.norm2()).sum::<f64>() + self.pedestal.iter().map(|p| p * p).sum::<f64>()
    }
}

impl<const H: usize> Model<H> {
    /// Centres the casing once, on the healthy rotor's equilibrium (or where
    /// the parameters put it), adds the faults, and returns the rotor at
    /// rest in its static equilibrium at the initial speed.
    #[cold] // once per build; out of line, its temporaries out of callers' frames
    #[inline(never)]
    pub(super) fn place_at_rest<const N: usize>(&mut self) -> Result<State<N>, BuildError> {
        let params = self.params;
        let mut start = Position { shaft: [C::ZERO; H], pedestal: [0.0; 2] };
        let centre = if params.rub.casing_auto {
            let speed = params.rub.casing_reference_speed;
            start = self.static_equilibrium(speed, start).ok_or(BuildError::NoEquilibrium(speed))?;
            let node = start.shaft[RUB_NODE / 2];
            [node.re, node.im]
        } else {
            params.rub.casing_centre
        };
        self.add_faults(centre);
        let speed = params.initial_speed;
        let mut state = State::at_rest(speed);
        // Start from the healthy equilibrium: the disc is then inside the casing.
        let u = self.static_equilibrium(speed, start).ok_or(BuildError::NoEquilibrium(speed))?;
        state.kinematics.displacement = pairs::assemble(&u.shaft, u.pedestal);
        // The equilibrium holds the rub (if touching) with the penalty law.
        if let Some(rub) = &self.load.rub {
            let node = u.shaft[RUB_NODE / 2];
            state.contact_force = rub.contact([node.re - centre[0], node.im - centre[1]], 0.0).normal_force;
        }
        state.kinematics.acceleration = self.acceleration(&state.kinematics, speed)?;
        Ok(state)
    }

    /// Acceleration that satisfies the equations of motion at `k`, at
    /// constant `speed`, rotor angle 0 and `λ = 0` (the start of a run):
    /// `M_h z̈ = F − (C_h − iΩG_h) ż − K_h z` on the shaft, likewise on the
    /// pedestal.
    #[cold]
    #[inline(never)]
    fn acceleration<const N: usize>(&self, k: &Kinematics<N>, speed: f64) -> Result<SVector<f64, N>, BuildError> {
        let (u, v) = (&k.displacement, &k.velocity);
        let nonlinear = |x: &SVector<f64, N>| -> NlVector { x.fixed_rows::<N_NONLINEAR>(0).into_owned() };
        let f = self.load.force(&nonlinear(u), &nonlinear(v), speed, 0.0);
        let ext = self.external_load::<N>(0.0, speed, 0.0);
        let (z, zd) = (pairs::shaft::<N, H>(u), pairs::shaft::<N, H>(v));
        let mut rhs = pairs::shaft::<N, H>(&ext);
        for a in 0..NL_PAIRS {
            rhs[a] = rhs[a].add(C::new(f[2 * a], f[2 * a + 1]));
        }
        let zd_re = zd.map(|z| z.re);
        let zd_im = zd.map(|z| z.im);
        let (c_re, c_im) = (self.damping_times(&zd_re), self.damping_times(&zd_im));
        let minus_z = z.map(|z| z.scale(-1.0));
        mul_add(&self.rotor.stiffness.data.0, &minus_z, &mut rhs);
        let omega_zd = zd.map(|z| z.scale(speed));
        // −(C_h − iΩG_h) ż = −C_h ż + iΩ G_h ż
        let mut g = [C::ZERO; H];
        mul_add(&self.rotor.gyroscopic.data.0, &omega_zd, &mut g);
        for i in 0..H {
            rhs[i] = rhs[i].sub(C::new(c_re[i], c_im[i])).add(g[i].scale_i(1.0));
        }
        let mass = self.mass_inverse()?;
        let (mut re, mut im) = (rhs.map(|z| z.re), rhs.map(|z| z.im));
        mass.solve(&mut re);
        mass.solve(&mut im);
        let p = &self.pedestal;
        let (pu, pv, pe) = (pairs::pedestal(u), pairs::pedestal(v), pairs::pedestal(&ext));
        let q = 2 * PEDESTAL_PAIR;
        let pedestal: [f64; 2] =
            core::array::from_fn(|c| (pe[c] + f[q + c] - p.damping * pv[c] - p.stiffness[c] * pu[c]) / p.mass);
        Ok(pairs::assemble::<N, H>(&core::array::from_fn(|i| C::new(re[i], im[i])), pedestal))
    }

    /// The residual `K u − W − P f(u, 0)` of the static equilibrium and the
    /// tangent `∂f/∂q` of the nonlinear load at `u`.
    #[cold]
    #[inline(never)]
    fn static_residual(&self, u: &Position<H>, speed: f64) -> (Position<H>, NlMatrix) {
        let q = u.nonlinear();
        let mut t = NlMatrix::zeros();
        let f = self.load.step_tangent(&q, &NlVector::zeros(), speed, 0.0, 0.0, &mut t);
        let g = self.params.gravity;
        let mut shaft: [C; H] = core::array::from_fn(|i| C::new(0.0, -g * self.rotor.weight_per_g[i]));
        mul_add(&self.rotor.stiffness.data.0, &u.shaft, &mut shaft);
        for a in 0..NL_PAIRS {
            shaft[a] = shaft[a].sub(C::new(f[2 * a], f[2 * a + 1]));
        }
        let p = 2 * PEDESTAL_PAIR;
        let weight = [0.0, -self.pedestal.mass * g];
        let pedestal = core::array::from_fn(|c| self.pedestal.stiffness[c] * u.pedestal[c] - weight[c] - f[p + c]);
        (Position { shaft, pedestal }, t)
    }

    /// Solves `(K − P T Pᵀ + μM) Δ = R` for the Newton step of the static
    /// solver, condensed on the nonlinear coordinates: with `A = K + μM +
    /// k_s PPᵀ` (the nonlinear coordinates held by springs `k_s` as stiff as
    /// the bearing wall, so that `A` is positive definite however small `μ`
    /// gets) and `T' = T + k_s I`, Woodbury's identity gives
    /// `Δ = A⁻¹R + A⁻¹P (I − T' S_A)⁻¹ T' PᵀA⁻¹R`, `S_A = PᵀA⁻¹P`.
    #[cold]
    #[inline(never)]
    fn static_newton_step(&self, r: &Position<H>, t: &NlMatrix, mu: f64) -> Option<Position<H>> {
        let ks = self.params.bearing.wall_stiffness;
        let (m, k) = (&self.rotor.mass, &self.rotor.stiffness);
        let a = Cholesky::new(core::array::from_fn(|j| {
            core::array::from_fn(|i| k[(i, j)] + mu * m[(i, j)] + if i == j && i < NL_PAIRS { ks } else { 0.0 })
        }))?;
        let p = &self.pedestal;
        let ap: [f64; 2] = core::array::from_fn(|c| p.stiffness[c] + mu * p.mass + ks);
        // A⁻¹R
        let (mut re, mut im) = (r.shaft.map(|z| z.re), r.shaft.map(|z| z.im));
        a.solve(&mut re);
        a.solve(&mut im);
        let mut delta = Position {
            shaft: core::array::from_fn(|i| C::new(re[i], im[i])),
            pedestal: core::array::from_fn(|c| r.pedestal[c] / ap[c]),
        };
        // Z = A⁻¹P: one real column per nonlinear pair, the same in x and y.
        let z: [[f64; H]; NL_PAIRS] = core::array::from_fn(|b| {
            let mut col = core::array::from_fn(|i| if i == b { 1.0 } else { 0.0 });
            a.solve(&mut col);
            col
        });
        let q = 2 * PEDESTAL_PAIR;
        // S_A = PᵀZ: block-diagonal in x and y, the pedestal apart.
        let s_a = |i: usize, j: usize| {
            if i >= q || j >= q {
                if i == j {
                    1.0 / ap[i - q]
                } else {
                    0.0
                }
            } else if i % 2 == j % 2 {
                z[j / 2][i / 2]
            } else {
                0.0
            }
        };
        let tp = |i: usize, j: usize| t[(i, j)] + if i == j { ks } else { 0.0 };
        let w = delta.nonlinear();
        let capacitance = NlMatrix::from_fn(|i, j| {
            let ts: f64 = (0..N_NONLINEAR).map(|k| tp(i, k) * s_a(k, j)).sum();
            if i == j {
                1.0 - ts
            } else {
                -ts
            }
        });
        let rhs = NlVector::from_fn(|i, _| (0..N_NONLINEAR).map(|k| tp(i, k) * w[k]).sum());
        let y = Lu::new(capacitance)?.solve(&rhs);
        for (b, col) in z.iter().enumerate() {
            let yb = C::new(y[2 * b], y[2 * b + 1]);
            for (d, &zi) in delta.shaft.iter_mut().zip(col) {
                *d = d.add(yb.scale(zi));
            }
        }
        for c in 0..2 {
            delta.pedestal[c] += y[q + c] / ap[c];
        }
        Some(delta)
    }

    /// Static equilibrium `K u = f_weight + f_nl(u, 0)` at `speed` with the
    /// load as currently configured, by Newton's method with pseudo-transient
    /// continuation: `(K_T + μ M) Δ = −R` with `μ` shrinking as the residual
    /// falls (the shaft floats freely until the film or the wall holds it,
    /// so `K_T` alone is singular at first). Converged when the forces
    /// balance to 1e-10 of the weight.
    #[cold]
    #[inline(never)]
    fn static_equilibrium(&self, speed: f64, start: Position<H>) -> Option<Position<H>> {
        let mut u = start;
        let (mut r, mut t) = self.static_residual(&u, speed);
        // Forces balanced to 1e-10 of the weight (the shaft's is ~28 N).
        let g = self.params.gravity;
        let weight2 = self.rotor.weight_per_g.iter().map(|w| (g * w) * (g * w)).sum::<f64>()
            + (self.pedestal.mass * g) * (self.pedestal.mass * g);
        let tolerance = 1e-10 * libm::sqrt(weight2).max(1.0);
        // μ starts as a 1 ms pseudo time step on the mass.
        let mut mu = 1e6;
        for _ in 0..STATIC_MAX_ITERATIONS {
            let norm = libm::sqrt(r.norm2());
            if norm <= tolerance {
                let finite = u.shaft.iter().all(|z| z.re.is_finite() && z.im.is_finite())
                    && u.pedestal.iter().all(|p| p.is_finite());
                return finite.then_some(u);
            }
            let delta = self.static_newton_step(&r, &t, mu)?;
            let trial = Position {
                shaft: core::array::from_fn(|i| u.shaft[i].sub(delta.shaft[i])),
                pedestal: core::array::from_fn(|c| u.pedestal[c] - delta.pedestal[c]),
            };
            let (r_trial, t_trial) = self.static_residual(&trial, speed);
            let ratio = libm::sqrt(r_trial.norm2()) / norm;
            // Switched evolution relaxation: μ follows the residual (at most
            // 5× smaller or 10× larger a step), so the pseudo time step grows
            // as the residual falls; while the shaft still falls freely the
            // residual stays at its weight and μ stays.
            if !ratio.is_finite() {
                return None;
            }
            mu *= ratio.clamp(0.2, 10.0);
            (u, r, t) = (trial, r_trial, t_trial);
        }
        None
    }
}
