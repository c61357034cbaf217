//! The simulator's own step: Newmark–Newton on the isotropic shaft's
//! complex coordinates, with the step operator inverted exactly at every
//! speed from one eigen-decomposition per step length.
//!
//! ## The step operator at any speed
//! With Newmark's relations the step is `J z = b + P F` (the stepper's
//! module docs), and on the shaft's complex pairs (module `model`)
//!
//! ```text
//!   J(s) = A − i s G_h,   A = c_M M_h + c_K K_h,   c_M = a₀ + a₁α,  c_K = 1 + a₁β,
//!   b = F_ext + M_h x + (C_h − iΩG_h) y,   s = a₁Ω + Ω̇,
//! ```
//!
//! with Newmark's combinations `x = a₀z + a₂ż + a₃z̈`, `y = a₁z + a₄ż + a₅z̈`
//! of the state. `A` (symmetric positive definite) depends on the step
//! length alone and the speed enters only through the scalar `s`. The
//! symmetric pencil `(A, G_h)` has real eigenvectors `V` with `VᵀAV = I`,
//! `VᵀG_hV = Λ` ([`crate::linalg::Pencil`]), so
//!
//! ```text
//!   J(s)⁻¹ = V D(s) Vᵀ,   D(s) = diag(1 / (1 − i s λ_k)),
//! ```
//!
//! exact for every speed and angular acceleration: a run-up costs what a
//! constant speed does, and nothing depends on the history of the speed
//! (a restored state continues bit for bit). Each pedestal's pair is
//! uncoupled in `J` (a diagonal).
//!
//! ## The right-hand side in the eigen-coordinates
//! The step needs `b` only as `e = Vᵀb`. With `C_h = αM_h + βK_h` and
//! `K_h = (A − c_M M_h)/c_K`, `C_h = α' M_h + (β/c_K) A` with
//! `α' = α − β c_M/c_K`, and `VᵀG_h = Λ VᵀA`, so
//!
//! ```text
//!   e = (VᵀM_h)(x + α' y) + (β/c_K − iΩΛ)(VᵀA) y + Vᵀ F_ext:
//! ```
//!
//! two one-plane products with the matrices `VᵀM_h` and `VᵀA` kept with the
//! operator, where `b` itself would take three and `Vᵀb` a fourth.
//!
//! A shaft whose elements have their own damping `C_e` (module `model`)
//! has `C_h = αM_h + βK_h + C_e` and `A = c_M M_h + c_K K_h + a₁C_e`, still
//! symmetric positive definite; the same algebra leaves one more term,
//!
//! ```text
//!   e += (1 − a₁β/c_K) Vᵀ(C_e y),
//! ```
//!
//! two more one-plane products, made only for such a shaft (the paper's
//! has none, and its step is unchanged bit for bit). Per step:
//!
//! 1. `e` as above (the weight's and the unbalance's part from vectors kept
//!    with the operator);
//! 2. `q₀ = V_P D e` on the nonlinear pairs, `S = V_P D V_Pᵀ` (kept while
//!    `s` does not change);
//! 3. the condensed Newton of [`crate::stepper::Condensed`] for the
//!    nonlinear forces `F`;
//! 4. `z = V D (e + V_Pᵀ F)` and Newmark's velocity and acceleration.

use nalgebra::{SMatrix, SVector};

use super::load::nonlinear;
use super::model::{rotate, Model};
use super::pairs::{Pairs, C};
use super::{Engine, InternalStep};
use crate::forces::unbalance::unbalance_force_along;
use crate::layout::{MAX_PEDESTALS, MAX_UNBALANCES};
use crate::linalg::Pencil;
use crate::stepper::{Condensed, Kinematics, NewmarkError, NewtonWork, StepStats};

/// The step operator of one step length `h`, and its speed-dependent
/// diagonal and compliance for one `s`.
#[derive(Clone, Copy, Debug)]
struct Operator<const H: usize, const NL: usize> {
    /// Bits of the `h` it was built for.
    h: u64,
    /// Newmark's `a₀ … a₅` for `h`.
    coefficients: [f64; 6],
    /// `V` (as `Vᵀ`) and `Λ` of the pencil `(A, G_h)`.
    pencil: Pencil<H>,
    /// `VᵀM_h`, rows, kg (modal units).
    vm: [[f64; H]; H],
    /// `VᵀA`, rows.
    va: [[f64; H]; H],
    /// `α'` and `β/c_K`.
    damping: [f64; 2],
    /// `g Vᵀw`: the shaft's weight in the eigen-coordinates, N.
    weight: [f64; H],
    /// `Vᵀ` of unit forces on each group of unbalances' nodes.
    unbalance: [[f64; H]; MAX_UNBALANCES],
    /// Each pedestal's (diagonal) step operator, x and y, N/m.
    pedestal: [[f64; 2]; MAX_PEDESTALS],
    /// Bits of the `s` that `d` and `compliance` are for.
    s: u64,
    /// `D(s)`.
    d: [C; H],
    /// `S = PᵀJ⁻¹P`, m/N.
    compliance: SMatrix<f64, NL, NL>,
    /// `1 − a₁β/c_K`, the factor of the elements' own damping `C_e`, or
    /// `None`: the shaft has none.
    element_damping: Option<f64>,
}

impl<const H: usize, const NL: usize> Operator<H, NL> {
    /// No operator yet (`h` is no step length).
    ///
    /// Built field by field where it is called at run time: its arrays of
    /// zeros become memsets, not a copy of a constant in flash.
    const fn empty() -> Self {
        Self {
            h: f64::NAN.to_bits(),
            coefficients: [0.0; 6],
            pencil: Pencil::EMPTY,
            vm: [[0.0; H]; H],
            va: [[0.0; H]; H],
            damping: [0.0; 2],
            weight: [0.0; H],
            unbalance: [[0.0; H]; MAX_UNBALANCES],
            pedestal: [[0.0; 2]; MAX_PEDESTALS],
            s: f64::NAN.to_bits(),
            d: [C::ZERO; H],
            compliance: SMatrix::from_array_storage(nalgebra::ArrayStorage([[0.0; NL]; NL])),
            element_damping: None,
        }
    }

    /// Makes this the operator of step length `h`, in place.
    // Rare (a new step length): cold, and out of line so that its
    // temporaries stay out of the step's frame.
    #[cold]
    #[inline(never)]
    fn prepare(&mut self, model: &Model<H>, h: f64) -> Result<(), NewmarkError> {
        self.h = f64::NAN.to_bits();
        self.s = f64::NAN.to_bits();
        let coefficients = model.scheme.coefficients(h);
        let [a0, a1, ..] = coefficients;
        let [alpha, beta] = model.rayleigh;
        let (m, k, ce) = (&model.rotor.mass, &model.rotor.stiffness, &model.rotor.element_damping);
        let (cm, ck) = (a0 + a1 * alpha, 1.0 + a1 * beta);
        let mut a: [[f64; H]; H] = core::array::from_fn(|j| core::array::from_fn(|i| cm * m[(i, j)] + ck * k[(i, j)]));
        let own = model.rotor.has_element_damping();
        if own {
            a.iter_mut().flatten().zip(ce.iter()).for_each(|(a, c)| *a += a1 * c);
        }
        if !self.pencil.assign(&a, &model.rotor.gyroscopic.data.0) {
            return Err(NewmarkError::SingularOperator);
        }
        let vt = &self.pencil.vt;
        let g = model.params.gravity;
        for (kk, v) in vt.iter().enumerate() {
            // Rows of VᵀM_h and VᵀA: vᵀM_h, vᵀA (both symmetric).
            self.vm[kk] = super::model::mul(m, v);
            self.va[kk] = core::array::from_fn(|j| (0..H).map(|i| v[i] * a[j][i]).sum());
            self.weight[kk] = g * (0..H).map(|i| v[i] * model.rotor.weight_per_g[i]).sum::<f64>();
            for (u, group) in self.unbalance.iter_mut().zip(&model.layout.unbalances) {
                u[kk] = group.coordinates.iter().map(|&n| v[model.pairs.shaft(n as usize / 2)]).sum();
            }
        }
        self.damping = [alpha - beta * cm / ck, beta / ck];
        self.element_damping = own.then(|| 1.0 - a1 * beta / ck);
        for (j, p) in model.layout.pedestals.iter().enumerate() {
            let stiffness = [p.stiffness_x, 0.0];
            let pedestal: [f64; 2] = core::array::from_fn(|c| a0 * p.mass + a1 * p.damping[c] + stiffness[c]);
            if !pedestal.iter().all(|j| *j > 0.0 && j.is_finite()) {
                return Err(NewmarkError::SingularOperator);
            }
            self.pedestal[j] = pedestal;
        }
        (self.coefficients, self.h) = (coefficients, h.to_bits());
        Ok(())
    }

    /// `D(s)` and `S(s)` for the nonlinear shaft pairs and pedestals of `pairs`.
    #[inline(never)]
    fn set_speed(&mut self, s: f64, pairs: Pairs) {
        if s.to_bits() == self.s {
            return;
        }
        self.s = s.to_bits();
        let vt = &self.pencil.vt;
        for (d, &lambda) in self.d.iter_mut().zip(&self.pencil.lambda) {
            // 1/(1 − i t) = (1 + i t)/(1 + t²)
            let t = s * lambda;
            let n = 1.0 / (1.0 + t * t);
            *d = C::new(n, t * n);
        }
        let mut compliance = SMatrix::<f64, NL, NL>::zeros();
        for a in 0..pairs.p {
            for b in a..pairs.p {
                let mut sab = C::ZERO;
                for (v, d) in vt.iter().zip(&self.d) {
                    sab = sab.add(d.scale(v[a] * v[b]));
                }
                // Complex compliance as a real 2 × 2 block; J⁻¹ = V D Vᵀ is
                // (complex) symmetric, so block (b, a) is block (a, b).
                for (p, q) in [(a, b), (b, a)] {
                    let (i, j) = (2 * p, 2 * q);
                    compliance[(i, j)] = sab.re;
                    compliance[(i, j + 1)] = -sab.im;
                    compliance[(i + 1, j)] = sab.im;
                    compliance[(i + 1, j + 1)] = sab.re;
                }
            }
        }
        for j in 0..pairs.q {
            let q = pairs.pedestal(j);
            compliance[(q, q)] = 1.0 / self.pedestal[j][0];
            compliance[(q + 1, q + 1)] = 1.0 / self.pedestal[j][1];
        }
        self.compliance = compliance;
    }
}

/// `e += c Vᵀ(C_e y)`: the elements' own damping in the right-hand side
/// (module docs; `c = 1 − a₁β/c_K`).
// Out of line and cold: a rotor without it (the paper's) steps with none
// of its code or temporaries in the step's frame or path.
#[cold]
#[inline(never)]
fn add_element_damping<const H: usize>(
    eigen: &mut [C; H],
    element_damping: &SMatrix<f64, H, H>,
    vt: &[[f64; H]; H],
    y: &[C; H],
    c: f64,
) {
    let cy: [C; H] =
        core::array::from_fn(|i| (0..H).fold(C::ZERO, |sum, j| sum.add(y[j].scale(element_damping[(i, j)]))));
    for (e, v) in eigen.iter_mut().zip(vt) {
        let projected = (0..H).fold(C::ZERO, |sum, j| sum.add(cy[j].scale(v[j])));
        *e = e.add(projected.scale(c));
    }
}

/// The simulator's stepping algorithm, with its operator cached for the
/// last step length and speed (a pure function of them and the parameters).
#[derive(Clone, Debug)]
pub(crate) struct Lean<const H: usize, const NL: usize> {
    operator: Operator<H, NL>,
    /// The Newton iteration's scratch (no state: written before read).
    work: NewtonWork<NL>,
}

impl<const H: usize, const NL: usize> Lean<H, NL> {
    /// No operator built yet (at run time: memsets and two stores, no
    /// constant the size of the engine in flash).
    pub(crate) const fn new() -> Self {
        Self { operator: Operator::empty(), work: NewtonWork::NEW }
    }

    /// Forgets the operator (it is built again at the next step).
    pub(crate) fn reset(&mut self) {
        self.operator.h = f64::NAN.to_bits();
        self.operator.s = f64::NAN.to_bits();
    }
}

impl<const N: usize, const H: usize, const NL: usize> Engine<N, H, NL> for Lean<H, NL> {
    #[inline(never)]
    fn advance(
        &mut self,
        model: &Model<H>,
        k: &mut Kinematics<N>,
        step: &InternalStep,
        lambda: &mut f64,
    ) -> Result<StepStats, NewmarkError> {
        let InternalStep { h, speed, accel, direction, .. } = *step;
        let (op, work) = (&mut self.operator, &mut self.work);
        if op.h != h.to_bits() {
            op.prepare(model, h)?;
        }
        let [a0, a1, a2, a3, a4, a5] = op.coefficients;
        let pairs = Pairs::of::<N, H, NL>();
        op.set_speed(a1 * speed + accel, pairs);

        // 1. e = (VᵀM_h)(x + α'y) + (β/c_K − iΩΛ)(VᵀA)y + Vᵀ F_ext
        //    (+ (1 − a₁β/c_K) Vᵀ(C_e y)), with
        //    Newmark's x = a₀z + a₂ż + a₃z̈, y = a₁z + a₄ż + a₅z̈.
        let [alpha, beta] = op.damping;
        let combine = |i: usize, c: [f64; 3]| {
            let p = 2 * pairs.model(i);
            let at = |o: usize| c[0] * k.displacement[p + o] + c[1] * k.velocity[p + o] + c[2] * k.acceleration[p + o];
            C::new(at(0), at(1))
        };
        let (mut y, mut xm) = ([C::ZERO; H], [C::ZERO; H]);
        for i in 0..H {
            y[i] = combine(i, [a1, a4, a5]);
            xm[i] = combine(i, [a0, a2, a3]).add(y[i].scale(alpha));
        }
        // Each group's unbalance force (half a disc's, on each of its nodes).
        let mut unbalance = [[0.0; 2]; MAX_UNBALANCES];
        for (u, group) in unbalance.iter_mut().zip(&model.layout.unbalances) {
            *u = unbalance_force_along(group.magnitude, rotate(direction, group.phase), speed, accel);
        }
        let groups = model.layout.unbalances.len();
        let vt = &op.pencil.vt;
        let mut eigen = [C::ZERO; H];
        for (kk, e) in eigen.iter_mut().enumerate() {
            let (mut em, mut ea) = (C::ZERO, C::ZERO);
            for j in 0..H {
                em = em.add(xm[j].scale(op.vm[kk][j]));
                ea = ea.add(y[j].scale(op.va[kk][j]));
            }
            let mut force = C::new(0.0, op.weight[kk]);
            if groups > 0 {
                let (u, [ux, uy]) = (op.unbalance[0][kk], unbalance[0]);
                force = C::new(u * ux, op.weight[kk] + u * uy);
                for g in 1..groups {
                    let (u, [ux, uy]) = (op.unbalance[g][kk], unbalance[g]);
                    force = C::new(force.re + u * ux, force.im + u * uy);
                }
            }
            *e = em.add(ea.mul(C::new(beta, -speed * op.pencil.lambda[kk]))).add(force);
        }
        if let Some(c) = op.element_damping {
            add_element_damping(&mut eigen, &model.rotor.element_damping, vt, &y, c);
        }
        // 2. The linear positions of the nonlinear coordinates: q₀ = V_P D e
        //    on the shaft, the pedestal's own.
        let mut linear = SVector::<f64, NL>::zeros();
        for (kk, e) in eigen.iter().enumerate() {
            let eta = op.d[kk].mul(*e);
            for a in 0..pairs.p {
                linear[2 * a] += vt[kk][a] * eta.re;
                linear[2 * a + 1] += vt[kk][a] * eta.im;
            }
        }
        // The pedestals: mass, damper, weight (the supports are in J).
        let mut bp = [[0.0; 2]; MAX_PEDESTALS];
        for (j, ped) in model.layout.pedestals.iter().enumerate().take(pairs.q) {
            let (q, weight) = (pairs.pedestal(j), model.pedestal_weight(j));
            bp[j] = core::array::from_fn(|c| {
                let (u, v, a) = (k.displacement[q + c], k.velocity[q + c], k.acceleration[q + c]);
                weight[c] + ped.mass * (a0 * u + a2 * v + a3 * a) + ped.damping[c] * (a1 * u + a4 * v + a5 * a)
            });
            for c in 0..2 {
                linear[q + c] = bp[j][c] / op.pedestal[j][c];
            }
        }

        // 3. The nonlinear forces, from Newmark's predictor.
        let mut velocity = SVector::<f64, NL>::zeros();
        let mut positions = SVector::<f64, NL>::zeros();
        for i in 0..NL {
            let (u, v, a) = (k.displacement[i], k.velocity[i], k.acceleration[i]);
            velocity[i] = -a4 * v - a5 * a;
            positions[i] = u + h * v + (0.5 * h * h) * a;
        }
        let start = nonlinear(&k.displacement);
        let condensed =
            Condensed { compliance: &op.compliance, linear: &linear, start: &start, velocity: &velocity, a1, speed };
        let mut stats = StepStats { steps: 1, ..StepStats::default() };
        let force = condensed.solve(&model.load, &mut positions, lambda, &mut stats, work)?;

        // 4. z = V D (e + V_Pᵀ F), the pedestal, then Newmark's update in place.
        let mut eta = [C::ZERO; H];
        for (kk, e) in eta.iter_mut().enumerate() {
            let mut g = eigen[kk];
            for a in 0..pairs.p {
                g = g.add(C::new(force[2 * a], force[2 * a + 1]).scale(vt[kk][a]));
            }
            *e = op.d[kk].mul(g);
        }
        let mut shaft = [C::ZERO; H];
        for (i, z) in shaft.iter_mut().enumerate() {
            for (e, v) in eta.iter().zip(vt) {
                *z = z.add(e.scale(v[i]));
            }
        }
        let update = |k: &mut Kinematics<N>, i: usize, u: f64| {
            let du = u - k.displacement[i];
            let (v, a) = (k.velocity[i], k.acceleration[i]);
            k.displacement[i] = u;
            k.velocity[i] = du * a1 - v * a4 - a * a5;
            k.acceleration[i] = du * a0 - v * a2 - a * a3;
        };
        for (i, z) in shaft.iter().enumerate() {
            let p = 2 * pairs.model(i);
            update(k, p, z.re);
            update(k, p + 1, z.im);
        }
        for j in 0..pairs.q {
            let q = pairs.pedestal(j);
            for c in 0..2 {
                update(k, q + c, (bp[j][c] + force[q + c]) / op.pedestal[j][c]);
            }
        }
        if !k.displacement.as_slice().iter().chain(k.velocity.as_slice()).all(|v| v.is_finite()) {
            return Err(NewmarkError::NotFinite);
        }
        Ok(stats)
    }
}
