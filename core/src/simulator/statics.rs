//! The state a run starts from: the rotor at rest in its static
//! equilibrium, with the acceleration the equations of motion give there.

use nalgebra::{SMatrix, SVector};

use super::load::{nonlinear, BearingForce};
use super::pairs::{self, mul_add, Pairs, C};
use super::{BuildError, Model};
use crate::layout::{BearingLaw, CasingCentre, MAX_NONLINEAR_PAIRS, MAX_PEDESTALS, MAX_RUBS};
use crate::linalg::{Cholesky, Lu};
use crate::state::State;
use crate::stepper::{Kinematics, NonlinearLoad};

/// Iteration limit of the static-equilibrium solver (trial steps, taken
/// or refused).
const STATIC_MAX_ITERATIONS: u32 = 400;

/// Largest growth of the residual a static step may make and be taken.
const GROWTH_TAKEN: f64 = 2.0;

/// Displacements of the shaft's pairs and the pedestals, m.
#[derive(Clone, Copy, Debug)]
struct Position<const H: usize> {
    shaft: [C; H],
    pedestals: [[f64; 2]; MAX_PEDESTALS],
}

impl<const H: usize> Position<H> {
    const ZERO: Self = Self { shaft: [C::ZERO; H], pedestals: [[0.0; 2]; MAX_PEDESTALS] };

    fn nonlinear<const NL: usize>(&self, pairs: Pairs) -> SVector<f64, NL> {
        let mut q = SVector::<f64, NL>::zeros();
        for a in 0..pairs.p {
            (q[2 * a], q[2 * a + 1]) = (self.shaft[a].re, self.shaft[a].im);
        }
        for j in 0..pairs.q {
            let p = pairs.pedestal(j);
            (q[p], q[p + 1]) = (self.pedestals[j][0], self.pedestals[j][1]);
        }
        q
    }

    fn norm2(&self, pairs: Pairs) -> f64 {
        self.shaft.iter().map(|z| z.norm2()).sum::<f64>()
            + self.pedestals[..pairs.q].iter().flatten().map(|p| p * p).sum::<f64>()
    }

    fn finite(&self) -> bool {
        self.shaft.iter().all(|z| z.re.is_finite() && z.im.is_finite())
            && self.pedestals.iter().flatten().all(|p| p.is_finite())
    }
}

impl<const H: usize> Model<H> {
    /// Centres each casing once, on the healthy rotor's equilibrium (or
    /// where the layout puts it), adds the faults, and makes `state` the
    /// rotor at rest in its static equilibrium at the initial speed (in
    /// place: no state is copied out of a `Result`; on error `state` is
    /// left unspecified).
    #[cold] // once per build; out of line, its temporaries out of callers' frames
    #[inline(never)]
    pub(super) fn place_at_rest<const N: usize, const NL: usize>(
        &mut self,
        state: &mut State<N>,
    ) -> Result<(), BuildError> {
        let params = self.params;
        let mut start = Position::ZERO;
        let mut centres = [[0.0; 2]; MAX_RUBS];
        for (r, site) in self.layout.rubs.clone().iter().enumerate() {
            centres[r] = match site.centre {
                CasingCentre::Auto(speed) => {
                    start = self.static_equilibrium::<NL>(speed, start).ok_or(BuildError::NoEquilibrium(speed))?;
                    let node = start.shaft[site.pair as usize];
                    [node.re, node.im]
                }
                CasingCentre::Fixed(centre) => centre,
            };
        }
        self.add_faults(&centres[..self.layout.rubs.len()]);
        let speed = params.initial_speed;
        *state = State::at_rest(speed);
        // Start from the healthy equilibrium: the discs are then inside their casings.
        let u = self.static_equilibrium::<NL>(speed, start).ok_or(BuildError::NoEquilibrium(speed))?;
        state.kinematics.displacement = pairs::assemble(&u.shaft, &u.pedestals[..self.pairs.q], self.pairs);
        // The equilibrium holds the first rub (if touching) with the penalty law.
        if let Some(site) = self.load.rubs.first() {
            state.contact_force = site.rub.contact(site.position(&state.kinematics.displacement), 0.0).normal_force;
        }
        state.kinematics.acceleration = self.acceleration::<N, NL>(&state.kinematics, speed)?;
        Ok(())
    }

    /// Acceleration that satisfies the equations of motion at `k`, at
    /// constant `speed`, rotor angle 0 and `λ = 0` (the start of a run):
    /// `M_h z̈ = F − (C_h − iΩG_h) ż − K_h z` on the shaft, likewise on
    /// each pedestal.
    #[cold]
    #[inline(never)]
    fn acceleration<const N: usize, const NL: usize>(
        &self,
        k: &Kinematics<N>,
        speed: f64,
    ) -> Result<SVector<f64, N>, BuildError> {
        let (u, v) = (&k.displacement, &k.velocity);
        let pairs = self.pairs;
        let f: SVector<f64, NL> = self.load.force(&nonlinear(u), &nonlinear(v), speed, 0.0);
        let ext = self.external_load::<N>(0.0, speed, 0.0);
        let (z, zd) = (pairs::shaft::<N, H>(u, pairs), pairs::shaft::<N, H>(v, pairs));
        let mut rhs = pairs::shaft::<N, H>(&ext, pairs);
        for a in 0..pairs.p {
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
        let mut pedestals = [[0.0; 2]; MAX_PEDESTALS];
        for (j, p) in self.layout.pedestals.iter().enumerate() {
            let (pu, pv, pe) =
                (pairs::pedestal(u, pairs, j), pairs::pedestal(v, pairs, j), pairs::pedestal(&ext, pairs, j));
            let q = pairs.pedestal(j);
            let stiffness = [p.stiffness_x, 0.0];
            pedestals[j] =
                core::array::from_fn(|c| (pe[c] + f[q + c] - p.damping[c] * pv[c] - stiffness[c] * pu[c]) / p.mass);
        }
        let shaft = core::array::from_fn(|i| C::new(re[i], im[i]));
        Ok(pairs::assemble::<N, H>(&shaft, &pedestals[..pairs.q], pairs))
    }

    /// The residual `K u − W − P f(u, 0)` of the static equilibrium and the
    /// tangent `∂f/∂q` of the nonlinear load at `u`.
    #[cold]
    #[inline(never)]
    fn static_residual<const NL: usize>(&self, u: &Position<H>, speed: f64) -> (Position<H>, SMatrix<f64, NL, NL>) {
        let pairs = self.pairs;
        let q = u.nonlinear::<NL>(pairs);
        let mut t = SMatrix::<f64, NL, NL>::zeros();
        let f = self.load.step_tangent(&q, &SVector::zeros(), speed, 0.0, 0.0, &mut t);
        let g = self.params.gravity;
        let mut shaft: [C; H] = core::array::from_fn(|i| C::new(0.0, -g * self.rotor.weight_per_g[i]));
        mul_add(&self.rotor.stiffness.data.0, &u.shaft, &mut shaft);
        for a in 0..pairs.p {
            shaft[a] = shaft[a].sub(C::new(f[2 * a], f[2 * a + 1]));
        }
        let mut pedestals = [[0.0; 2]; MAX_PEDESTALS];
        for (j, ped) in self.layout.pedestals.iter().enumerate() {
            let p = pairs.pedestal(j);
            let weight = [0.0, -ped.mass * g];
            let stiffness = [ped.stiffness_x, 0.0];
            pedestals[j] = core::array::from_fn(|c| stiffness[c] * u.pedestals[j][c] - weight[c] - f[p + c]);
        }
        (Position { shaft, pedestals }, t)
    }

    /// The stiffness that holds the nonlinear coordinates in the static
    /// solver's Newton matrix: the stiffest bearing wall (1e9 N/m without
    /// a film).
    fn holding_stiffness(&self) -> f64 {
        let walls = self.layout.bearings.iter().filter_map(|b| match b.law {
            BearingLaw::Film(f) => Some(f.wall_stiffness),
            BearingLaw::Linear { .. } => None,
        });
        walls.fold(None, |m: Option<f64>, w| Some(m.map_or(w, |m| m.max(w)))).unwrap_or(1e9)
    }

    /// Solves `(K − P T Pᵀ + μM) Δ = R` for the Newton step of the static
    /// solver, condensed on the nonlinear coordinates: with `A = K + μM +
    /// k_s PPᵀ` (the nonlinear coordinates held by springs `k_s` as stiff as
    /// the bearing wall, so that `A` is positive definite however small `μ`
    /// gets) and `T' = T + k_s I`, Woodbury's identity gives
    /// `Δ = A⁻¹R + A⁻¹P (I − T' S_A)⁻¹ T' PᵀA⁻¹R`, `S_A = PᵀA⁻¹P`.
    #[cold]
    #[inline(never)]
    fn static_newton_step<const NL: usize>(
        &self,
        r: &Position<H>,
        t: &SMatrix<f64, NL, NL>,
        mu: f64,
    ) -> Option<Position<H>> {
        let pairs = self.pairs;
        let ks = self.holding_stiffness();
        let (m, k) = (&self.rotor.mass, &self.rotor.stiffness);
        let a = Cholesky::new(core::array::from_fn(|j| {
            core::array::from_fn(|i| k[(i, j)] + mu * m[(i, j)] + if i == j && i < pairs.p { ks } else { 0.0 })
        }))?;
        let mut ap = [[1.0; 2]; MAX_PEDESTALS];
        for (j, p) in self.layout.pedestals.iter().enumerate() {
            let stiffness = [p.stiffness_x, 0.0];
            ap[j] = core::array::from_fn(|c| stiffness[c] + mu * p.mass + ks);
        }
        // A⁻¹R
        let (mut re, mut im) = (r.shaft.map(|z| z.re), r.shaft.map(|z| z.im));
        a.solve(&mut re);
        a.solve(&mut im);
        let mut delta = Position {
            shaft: core::array::from_fn(|i| C::new(re[i], im[i])),
            pedestals: core::array::from_fn(|j| core::array::from_fn(|c| r.pedestals[j][c] / ap[j][c])),
        };
        // Z = A⁻¹P: one real column per nonlinear pair, the same in x and y.
        let mut z = [[0.0; H]; MAX_NONLINEAR_PAIRS];
        for (b, col) in z.iter_mut().enumerate().take(pairs.p) {
            *col = core::array::from_fn(|i| if i == b { 1.0 } else { 0.0 });
            a.solve(col);
        }
        let q = 2 * pairs.p;
        // S_A = PᵀZ: block-diagonal in x and y, the pedestals apart.
        let s_a = |i: usize, j: usize| {
            if i >= q || j >= q {
                if i == j {
                    1.0 / ap[(i - q) / 2][(i - q) % 2]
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
        let w = delta.nonlinear::<NL>(pairs);
        let capacitance = SMatrix::<f64, NL, NL>::from_fn(|i, j| {
            let ts: f64 = (0..NL).map(|k| tp(i, k) * s_a(k, j)).sum();
            if i == j {
                1.0 - ts
            } else {
                -ts
            }
        });
        let rhs = SVector::<f64, NL>::from_fn(|i, _| (0..NL).map(|k| tp(i, k) * w[k]).sum());
        let y = Lu::new(capacitance)?.solve(&rhs);
        for (b, col) in z.iter().enumerate().take(pairs.p) {
            let yb = C::new(y[2 * b], y[2 * b + 1]);
            for (d, &zi) in delta.shaft.iter_mut().zip(col) {
                *d = d.add(yb.scale(zi));
            }
        }
        for j in 0..pairs.q {
            for c in 0..2 {
                delta.pedestals[j][c] += y[q + 2 * j + c] / ap[j][c];
            }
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
    fn static_equilibrium<const NL: usize>(&self, speed: f64, start: Position<H>) -> Option<Position<H>> {
        let drop = -self.resting_clearance() * sign(self.params.gravity);
        let resting = Position { shaft: [C::new(0.0, drop); H], ..Position::ZERO };
        let centred = Position::ZERO;
        self.settle::<NL>(speed, start)
            .or_else(|| self.settle::<NL>(speed, resting))
            .or_else(|| self.settle::<NL>(speed, centred))
    }

    /// How far the shaft lies from the centre when it rests on its bearing
    /// walls: the smallest film clearance (0 with no film).
    fn resting_clearance(&self) -> f64 {
        let films = self.layout.bearings.iter().filter_map(|b| match b.law {
            BearingLaw::Film(f) => Some(f.clearance),
            BearingLaw::Linear { .. } => None,
        });
        films.fold(None, |m: Option<f64>, c| Some(m.map_or(c, |m| m.min(c)))).unwrap_or(0.0)
    }

    /// The iteration of [`Self::static_equilibrium`] from `start`.
    #[cold]
    #[inline(never)]
    fn settle<const NL: usize>(&self, speed: f64, start: Position<H>) -> Option<Position<H>> {
        let pairs = self.pairs;
        let mut u = start;
        let (mut r, mut t) = self.static_residual::<NL>(&u, speed);
        // Forces balanced to 1e-10 of the weight (the paper shaft's is ~28 N).
        let g = self.params.gravity;
        let weight2 = self.rotor.weight_per_g.iter().map(|w| (g * w) * (g * w)).sum::<f64>()
            + self.layout.pedestals.iter().map(|p| (p.mass * g) * (p.mass * g)).sum::<f64>();
        let balance = 1e-10 * libm::sqrt(weight2).max(1.0);
        // ... or to rounding, where the internal forces dwarf the weight (a
        // light rotor, or a stiff wall): 1e-15 (≈ 5 ulp) of |K| |u| + |T| |q|.
        let pedestal_stiffness = self.layout.pedestals.iter().map(|p| p.stiffness_x.max(0.0)).fold(0.0, f64::max);
        let k_norm = (0..H)
            .map(|i| (0..H).map(|j| libm::fabs(self.rotor.stiffness[(i, j)])).sum::<f64>())
            .fold(pedestal_stiffness, f64::max);
        let rounding = |u: &Position<H>, t: &SMatrix<f64, NL, NL>| {
            1e-15 * (k_norm * libm::sqrt(u.norm2(pairs)) + t.amax() * u.nonlinear::<NL>(pairs).norm())
        };
        // μ starts as a 1 ms pseudo time step on the mass.
        let mut mu = 1e6;
        for _ in 0..STATIC_MAX_ITERATIONS {
            let norm = libm::sqrt(r.norm2(pairs));
            if norm <= balance.max(rounding(&u, &t)) {
                return u.finite().then_some(u);
            }
            let delta = self.static_newton_step::<NL>(&r, &t, mu)?;
            let trial = Position {
                shaft: core::array::from_fn(|i| u.shaft[i].sub(delta.shaft[i])),
                pedestals: core::array::from_fn(|j| {
                    core::array::from_fn(|c| u.pedestals[j][c] - delta.pedestals[j][c])
                }),
            };
            let trial = self.round_the_wall(&u, trial);
            let (r_trial, t_trial) = self.static_residual::<NL>(&trial, speed);
            let ratio = libm::sqrt(r_trial.norm2(pairs)) / norm;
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
        for b in &self.load.bearings {
            let BearingForce::Film(film) = b.law else { continue };
            let c = film.clearance;
            let pair = b.journal / 2;
            // The journal relative to its housing: a pedestal's, or the ground.
            let pedestal = b.housing.map(|x| (x - self.load.pedestal_base) / 2);
            let base = |p: &Position<H>| match pedestal {
                Some(j) => C::new(p.pedestals[j][0], p.pedestals[j][1]),
                None => C::ZERO,
            };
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
