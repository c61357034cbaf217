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
//! (a restored state continues bit for bit). The pedestal's pair is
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
//! operator, where `b` itself would take three and `Vᵀb` a fourth. Per step:
//!
//! 1. `e` as above (the weight's and the unbalance's part from vectors kept
//!    with the operator);
//! 2. `q₀ = V_P D e` on the nonlinear pairs, `S = V_P D V_Pᵀ` (kept while
//!    `s` does not change);
//! 3. the condensed Newton of [`crate::stepper::Condensed`] for the
//!    nonlinear forces `F`;
//! 4. `z = V D (e + V_Pᵀ F)` and Newmark's velocity and acceleration.

use nalgebra::SVector;

use super::load::nonlinear;
use super::model::Model;
use super::pairs::{self, C, NL_PAIRS, PEDESTAL_PAIR};
use super::{Engine, InternalStep};
use crate::linalg::Pencil;
use crate::reduced::N_NONLINEAR;
use crate::stepper::{Condensed, Kinematics, NewmarkError, NewtonWork, StepStats};

type NlMatrix = nalgebra::SMatrix<f64, N_NONLINEAR, N_NONLINEAR>;
type NlVector = SVector<f64, N_NONLINEAR>;

/// The step operator of one step length `h`, and its speed-dependent
/// diagonal and compliance for one `s`.
#[derive(Clone, Copy, Debug)]
struct Operator<const H: usize> {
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
    /// `Vᵀ` of unit forces on the four disc nodes (half the unbalance on each).
    unbalance: [f64; H],
    /// The pedestal's (diagonal) step operator, x and y, N/m.
    pedestal: [f64; 2],
    /// Bits of the `s` that `d` and `compliance` are for.
    s: u64,
    /// `D(s)`.
    d: [C; H],
    /// `S = PᵀJ⁻¹P`, m/N.
    compliance: NlMatrix,
}

impl<const H: usize> Operator<H> {
    /// No operator yet (`h` is no step length).
    const EMPTY: Self = Self {
        h: f64::NAN.to_bits(),
        coefficients: [0.0; 6],
        pencil: Pencil::EMPTY,
        vm: [[0.0; H]; H],
        va: [[0.0; H]; H],
        damping: [0.0; 2],
        weight: [0.0; H],
        unbalance: [0.0; H],
        pedestal: [0.0; 2],
        s: f64::NAN.to_bits(),
        d: [C::ZERO; H],
        compliance: NlMatrix::from_array_storage(nalgebra::ArrayStorage([[0.0; N_NONLINEAR]; N_NONLINEAR])),
    };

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
        let (m, k) = (&model.rotor.mass, &model.rotor.stiffness);
        let (cm, ck) = (a0 + a1 * alpha, 1.0 + a1 * beta);
        let a: [[f64; H]; H] = core::array::from_fn(|j| core::array::from_fn(|i| cm * m[(i, j)] + ck * k[(i, j)]));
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
            self.unbalance[kk] = model.disc_nodes.iter().map(|&n| v[pairs::shaft_pair(n / 2)]).sum();
        }
        self.damping = [alpha - beta * cm / ck, beta / ck];
        let p = &model.pedestal;
        let pedestal = p.stiffness.map(|k| a0 * p.mass + a1 * p.damping + k);
        if !pedestal.iter().all(|j| *j > 0.0 && j.is_finite()) {
            return Err(NewmarkError::SingularOperator);
        }
        (self.coefficients, self.pedestal, self.h) = (coefficients, pedestal, h.to_bits());
        Ok(())
    }

    /// `D(s)` and `S(s)`.
    #[inline(never)]
    fn set_speed(&mut self, s: f64) {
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
        let mut compliance = NlMatrix::zeros();
        for a in 0..NL_PAIRS {
            for b in a..NL_PAIRS {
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
        let q = 2 * PEDESTAL_PAIR;
        compliance[(q, q)] = 1.0 / self.pedestal[0];
        compliance[(q + 1, q + 1)] = 1.0 / self.pedestal[1];
        self.compliance = compliance;
    }
}

/// The simulator's stepping algorithm, with its operator cached for the
/// last step length and speed (a pure function of them and the parameters).
#[derive(Clone, Debug)]
pub(crate) struct Lean<const H: usize> {
    operator: Operator<H>,
    /// The Newton iteration's scratch (no state: written before read).
    work: NewtonWork<N_NONLINEAR>,
}

impl<const H: usize> Lean<H> {
    /// No operator built yet.
    pub(crate) const NEW: Self = Self { operator: Operator::EMPTY, work: NewtonWork::NEW };

    /// Forgets the operator (it is built again at the next step).
    pub(crate) fn reset(&mut self) {
        self.operator.h = f64::NAN.to_bits();
        self.operator.s = f64::NAN.to_bits();
    }
}

impl<const N: usize, const H: usize> Engine<N, H> for Lean<H> {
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
        op.set_speed(a1 * speed + accel);

        // 1. e = (VᵀM_h)(x + α'y) + (β/c_K − iΩΛ)(VᵀA)y + Vᵀ F_ext, with
        //    Newmark's x = a₀z + a₂ż + a₃z̈, y = a₁z + a₄ż + a₅z̈.
        let [alpha, beta] = op.damping;
        let combine = |i: usize, c: [f64; 3]| {
            let p = 2 * pairs::model_pair(i);
            let at = |o: usize| c[0] * k.displacement[p + o] + c[1] * k.velocity[p + o] + c[2] * k.acceleration[p + o];
            C::new(at(0), at(1))
        };
        let (mut y, mut xm) = ([C::ZERO; H], [C::ZERO; H]);
        for i in 0..H {
            y[i] = combine(i, [a1, a4, a5]);
            xm[i] = combine(i, [a0, a2, a3]).add(y[i].scale(alpha));
        }
        let q = 2 * PEDESTAL_PAIR;
        let [ux, uy] = model.unbalance(direction, speed, accel);
        let vt = &op.pencil.vt;
        let mut eigen = [C::ZERO; H];
        for (kk, e) in eigen.iter_mut().enumerate() {
            let (mut em, mut ea) = (C::ZERO, C::ZERO);
            for j in 0..H {
                em = em.add(xm[j].scale(op.vm[kk][j]));
                ea = ea.add(y[j].scale(op.va[kk][j]));
            }
            let force = C::new(op.unbalance[kk] * ux, op.weight[kk] + op.unbalance[kk] * uy);
            *e = em.add(ea.mul(C::new(beta, -speed * op.pencil.lambda[kk]))).add(force);
        }
        // 2. The linear positions of the nonlinear coordinates: q₀ = V_P D e
        //    on the shaft, the pedestal's own.
        let mut linear = NlVector::zeros();
        for (kk, e) in eigen.iter().enumerate() {
            let eta = op.d[kk].mul(*e);
            for a in 0..NL_PAIRS {
                linear[2 * a] += vt[kk][a] * eta.re;
                linear[2 * a + 1] += vt[kk][a] * eta.im;
            }
        }
        // The pedestal: mass, damper, weight (its support is in J).
        let (ped, weight) = (&model.pedestal, model.pedestal_weight());
        let bp: [f64; 2] = core::array::from_fn(|c| {
            let (u, v, a) = (k.displacement[q + c], k.velocity[q + c], k.acceleration[q + c]);
            weight[c] + ped.mass * (a0 * u + a2 * v + a3 * a) + ped.damping * (a1 * u + a4 * v + a5 * a)
        });
        for c in 0..2 {
            linear[q + c] = bp[c] / op.pedestal[c];
        }

        // 3. The nonlinear forces, from Newmark's predictor.
        let mut velocity = NlVector::zeros();
        let mut positions = NlVector::zeros();
        for i in 0..N_NONLINEAR {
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
            for a in 0..NL_PAIRS {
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
            let p = 2 * pairs::model_pair(i);
            update(k, p, z.re);
            update(k, p + 1, z.im);
        }
        for c in 0..2 {
            update(k, q + c, (bp[c] + force[q + c]) / op.pedestal[c]);
        }
        if !k.displacement.as_slice().iter().chain(k.velocity.as_slice()).all(|v| v.is_finite()) {
            return Err(NewmarkError::NotFinite);
        }
        Ok(stats)
    }
}
