//! The state a run starts from: the rotor at rest in its static
//! equilibrium, with the acceleration the equations of motion give there.

use nalgebra::{SMatrix, SVector};

use super::load::{nonlinear, NlVector};
use super::pairs::{self, mul_add, C, NL_PAIRS, PEDESTAL_PAIR};
use super::{BuildError, Model};
use crate::linalg::{Cholesky, Lu};
use crate::reduced::{N_NONLINEAR, RUB_NODE};
use crate::state::State;
use crate::stepper::{Kinematics, NonlinearLoad};

/// Iteration limit of the static-equilibrium solver (trial steps, taken
/// or refused).
const STATIC_MAX_ITERATIONS: u32 = 400;

/// Largest growth of the residual a static step may make and be taken.
const GROWTH_TAKEN: f64 = 2.0;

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
    /// continuation: `(K_T + μ M) Δ = −R` (the shaft floats freely until the
    /// film or the wall holds it, so `K_T` alone is singular at first).
    ///
    /// * A trial step that at most doubles the residual is taken and `μ`
    ///   shrinks with the residual, at least twofold: through a free fall
    ///   (the residual stays the weight) the pseudo time step grows
    ///   geometrically, however light the rotor or wide the clearance. A
    ///   step that grows the residual more (a stiff wall or film overshot)
    ///   is refused and tried again with `μ` ten times larger.
    /// * A journal on its bearing wall is moved round the wall, not along
    ///   its tangent ([`Self::round_the_wall`]).
    /// * Converged when the forces balance to 1e-10 of the weight, or to
    ///   the rounding of the internal forces where these dwarf the weight
    ///   (a light rotor, a stiff wall).
    ///
    /// From `start`; where that fails, from the shaft lying on the bearing
    /// walls on the side gravity pulls it to (what suits a rotor at rest or
    /// slow: from an equilibrium at speed, where the film holds the journals
    /// off to the side, a journal slides down a stiff wall only in short
    /// steps), then from the centred shaft (what suits a film so stiff that
    /// it holds the journals near the centre). At most
    /// `3 × STATIC_MAX_ITERATIONS` trial steps in all.
    #[cold]
    #[inline(never)]
    fn static_equilibrium(&self, speed: f64, start: Position<H>) -> Option<Position<H>> {
        let drop = -self.params.bearing.clearance * sign(self.params.gravity);
        let resting = Position { shaft: [C::new(0.0, drop); H], pedestal: [0.0; 2] };
        let centred = Position { shaft: [C::ZERO; H], pedestal: [0.0; 2] };
        self.settle(speed, start).or_else(|| self.settle(speed, resting)).or_else(|| self.settle(speed, centred))
    }

    /// The iteration of [`Self::static_equilibrium`] from `start`.
    #[cold]
    #[inline(never)]
    fn settle(&self, speed: f64, start: Position<H>) -> Option<Position<H>> {
        let mut u = start;
        let (mut r, mut t) = self.static_residual(&u, speed);
        // Forces balanced to 1e-10 of the weight (the shaft's is ~28 N).
        let g = self.params.gravity;
        let weight2 = self.rotor.weight_per_g.iter().map(|w| (g * w) * (g * w)).sum::<f64>()
            + (self.pedestal.mass * g) * (self.pedestal.mass * g);
        let balance = 1e-10 * libm::sqrt(weight2).max(1.0);
        // ... or to rounding, where the internal forces dwarf the weight (a
        // light rotor, or a stiff wall): 1e-15 (≈ 5 ulp) of |K| |u| + |T| |q|.
        let k_norm = (0..H)
            .map(|i| (0..H).map(|j| libm::fabs(self.rotor.stiffness[(i, j)])).sum::<f64>())
            .fold(self.pedestal.stiffness[0].max(self.pedestal.stiffness[1]), f64::max);
        let rounding =
            |u: &Position<H>, t: &NlMatrix| 1e-15 * (k_norm * libm::sqrt(u.norm2()) + t.amax() * u.nonlinear().norm());
        // μ starts as a 1 ms pseudo time step on the mass.
        let mut mu = 1e6;
        for _ in 0..STATIC_MAX_ITERATIONS {
            let norm = libm::sqrt(r.norm2());
            if norm <= balance.max(rounding(&u, &t)) {
                let finite = u.shaft.iter().all(|z| z.re.is_finite() && z.im.is_finite())
                    && u.pedestal.iter().all(|p| p.is_finite());
                return finite.then_some(u);
            }
            let delta = self.static_newton_step(&r, &t, mu)?;
            let trial = Position {
                shaft: core::array::from_fn(|i| u.shaft[i].sub(delta.shaft[i])),
                pedestal: core::array::from_fn(|c| u.pedestal[c] - delta.pedestal[c]),
            };
            let trial = self.round_the_wall(&u, trial);
            let (r_trial, t_trial) = self.static_residual(&trial, speed);
            let ratio = libm::sqrt(r_trial.norm2()) / norm;
            if ratio <= GROWTH_TAKEN {
                mu *= (0.5 * ratio).clamp(0.1, 1.0);
                (u, r, t) = (trial, r_trial, t_trial);
            } else {
                mu *= 10.0;
                if !mu.is_finite() {
                    return None;
                }
            }
        }
        None
    }
}

impl<const H: usize> Model<H> {
    /// `trial`, a Newton step from `u`, with each journal that lies on its
    /// bearing wall at `u` moved round the wall rather than along its
    /// tangent: the step's radial part as it is, its tangential part turned
    /// onto the circle. Along the tangent line the journal would sink into
    /// the wall by the square of the step over twice the clearance, which a
    /// stiff wall answers with a force that refuses all but tiny steps; the
    /// two moves differ by that square only, so near the equilibrium the
    /// iteration converges as Newton's does.
    fn round_the_wall(&self, u: &Position<H>, mut trial: Position<H>) -> Position<H> {
        let c = self.params.bearing.clearance;
        // Left journal: shaft pair 0; right: pair 1, relative to the pedestal.
        for (pair, on_pedestal) in [(0, false), (1, true)] {
            let base = |p: &Position<H>| if on_pedestal { C::new(p.pedestal[0], p.pedestal[1]) } else { C::ZERO };
            let (from, to) = (u.shaft[pair].sub(base(u)), trial.shaft[pair].sub(base(&trial)));
            let (r0, r1) = (libm::sqrt(from.norm2()), libm::sqrt(to.norm2()));
            if r0 < c || r1 == 0.0 {
                continue;
            }
            let d = to.sub(from);
            let radius = r0 + (d.re * from.re + d.im * from.im) / r0;
            trial.shaft[pair] = base(&trial).add(to.scale(radius / r1));
        }
        trial
    }
}

/// `1`, `−1` or `0` by the sign of `x`.
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}
