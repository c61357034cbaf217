//! The simulator's own step: Newmark–Newton on the isotropic shaft's
//! complex coordinates, with the step operator inverted exactly at every
//! speed from one eigen-decomposition per step length.
//!
//! ## The step operator at any speed
//! With Newmark's relations the step is `J z = b + P F` (the stepper's
//! module docs), and on the shaft's complex pairs (module `model`)
//!
//! ```text
//!   J(s) = A − i s G_h,   A = a₀M_h + a₁C_h + K_h,   s = a₁Ω + Ω̇,
//! ```
//!
//! where `A` (symmetric positive definite) depends on the step length
//! alone and the speed enters only through the scalar `s`. The symmetric
//! pencil `(A, G_h)` has real eigenvectors `V` with `VᵀAV = I`,
//! `VᵀG_hV = Λ` ([`crate::linalg::Pencil`]), so
//!
//! ```text
//!   J(s)⁻¹ = V D(s) Vᵀ,   D(s) = diag(1 / (1 − i s λ_k)),
//! ```
//!
//! exact for every speed and angular acceleration: a run-up costs what a
//! constant speed does, and nothing depends on the history of the speed
//! (a restored state continues bit for bit). The pedestal's pair is
//! uncoupled in `J` (a diagonal). Per step:
//!
//! 1. `b = F_ext + M_h(x + αy) + βK_h y − iΩ G_h y` from the Newmark
//!    combinations `x`, `y` of the state: three one-plane products;
//! 2. `β = Vᵀb`, `q₀ = V_P D β` on the nonlinear pairs, `S = V_P D V_Pᵀ`
//!    (kept while `s` does not change);
//! 3. the condensed Newton of [`crate::stepper::Condensed`] for the
//!    nonlinear forces `F`;
//! 4. `z = V D (β + V_Pᵀ F)` and Newmark's velocity and acceleration.

use nalgebra::SVector;

use super::model::Model;
use super::pairs::{self, mul_add, C, NL_PAIRS, PEDESTAL_PAIR};
use super::{Engine, InternalStep};
use crate::linalg::Pencil;
use crate::reduced::N_NONLINEAR;
use crate::stepper::{Condensed, Kinematics, NewmarkError, StepStats};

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
    fn new(model: &Model<H>, h: f64) -> Result<Self, NewmarkError> {
        let coefficients = model.scheme.coefficients(h);
        let [a0, a1, ..] = coefficients;
        let [alpha, beta] = model.rayleigh;
        let (m, k) = (&model.rotor.mass, &model.rotor.stiffness);
        let (cm, ck) = (a0 + a1 * alpha, 1.0 + a1 * beta);
        let a: [[f64; H]; H] = core::array::from_fn(|j| core::array::from_fn(|i| cm * m[(i, j)] + ck * k[(i, j)]));
        let pencil = Pencil::new(&a, &model.rotor.gyroscopic.data.0).ok_or(NewmarkError::SingularOperator)?;
        let p = &model.pedestal;
        let pedestal = p.stiffness.map(|k| a0 * p.mass + a1 * p.damping + k);
        if !pedestal.iter().all(|j| *j > 0.0 && j.is_finite()) {
            return Err(NewmarkError::SingularOperator);
        }
        let mut op = Self {
            h: h.to_bits(),
            coefficients,
            pencil,
            pedestal,
            s: f64::NAN.to_bits(),
            d: [C::ZERO; H],
            compliance: NlMatrix::zeros(),
        };
        op.set_speed(0.0);
        Ok(op)
    }

    /// `D(s)` and `S(s)`.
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
            for b in 0..NL_PAIRS {
                let mut sab = C::ZERO;
                for (v, d) in vt.iter().zip(&self.d) {
                    sab = sab.add(d.scale(v[a] * v[b]));
                }
                // Complex compliance as a real 2 × 2 block.
                let (i, j) = (2 * a, 2 * b);
                compliance[(i, j)] = sab.re;
                compliance[(i, j + 1)] = -sab.im;
                compliance[(i + 1, j)] = sab.im;
                compliance[(i + 1, j + 1)] = sab.re;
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
#[derive(Clone, Debug, Default)]
pub(crate) struct Lean<const H: usize> {
    operator: Option<Operator<H>>,
}

impl<const H: usize> Lean<H> {
    fn operator(&mut self, model: &Model<H>, h: f64) -> Result<&mut Operator<H>, NewmarkError> {
        if !matches!(&self.operator, Some(op) if op.h == h.to_bits()) {
            self.operator = Some(Operator::new(model, h)?);
        }
        Ok(self.operator.as_mut().expect("operator just built"))
    }
}

/// The first `NL` entries of a model-layout vector.
fn nonlinear<const N: usize>(v: &SVector<f64, N>) -> NlVector {
    v.fixed_rows::<N_NONLINEAR>(0).into_owned()
}

impl<const N: usize, const H: usize> Engine<N, H> for Lean<H> {
    fn advance(
        &mut self,
        model: &Model<H>,
        k: &Kinematics<N>,
        step: &InternalStep,
        lambda: &mut f64,
    ) -> Result<(Kinematics<N>, StepStats), NewmarkError> {
        let InternalStep { h, speed, accel, angle } = *step;
        let op = self.operator(model, h)?;
        let [a0, a1, a2, a3, a4, a5] = op.coefficients;
        op.set_speed(a1 * speed + accel);
        let (u, v, acc) = (&k.displacement, &k.velocity, &k.acceleration);

        // 1. b = F_ext + M_h(x + αy) + βK_h y − iΩ G_h y on the shaft.
        let (z, zd, zdd) = (pairs::shaft::<N, H>(u), pairs::shaft::<N, H>(v), pairs::shaft::<N, H>(acc));
        let [alpha, beta] = model.rayleigh;
        let (mut xm, mut yk, mut yg) = ([C::ZERO; H], [C::ZERO; H], [C::ZERO; H]);
        for i in 0..H {
            let x = z[i].scale(a0).add(zd[i].scale(a2)).add(zdd[i].scale(a3));
            let y = z[i].scale(a1).add(zd[i].scale(a4)).add(zdd[i].scale(a5));
            xm[i] = x.add(y.scale(alpha));
            yk[i] = y.scale(beta);
            yg[i] = y.scale_i(-speed);
        }
        let ext = model.external_load::<N>(angle, speed, accel);
        let mut b = pairs::shaft::<N, H>(&ext);
        mul_add(&model.rotor.mass.data.0, &xm, &mut b);
        mul_add(&model.rotor.stiffness.data.0, &yk, &mut b);
        mul_add(&model.rotor.gyroscopic.data.0, &yg, &mut b);
        // The pedestal: mass, damper, linear support, weight.
        let ped = &model.pedestal;
        let (pu, pv, pa) = (pairs::pedestal(u), pairs::pedestal(v), pairs::pedestal(acc));
        let pe = pairs::pedestal(&ext);
        let bp: [f64; 2] = core::array::from_fn(|c| {
            pe[c]
                + ped.mass * (a0 * pu[c] + a2 * pv[c] + a3 * pa[c])
                + ped.damping * (a1 * pu[c] + a4 * pv[c] + a5 * pa[c])
        });

        // 2. β = Vᵀb and the linear positions of the nonlinear coordinates.
        let vt = &op.pencil.vt;
        let eigen: [C; H] = core::array::from_fn(|k| {
            let mut sum = C::ZERO;
            for (bi, &vi) in b.iter().zip(&vt[k]) {
                sum = sum.add(bi.scale(vi));
            }
            sum
        });
        let mut linear = NlVector::zeros();
        for (k, (e, d)) in eigen.iter().zip(&op.d).enumerate() {
            let eta = d.mul(*e);
            for a in 0..NL_PAIRS {
                linear[2 * a] += vt[k][a] * eta.re;
                linear[2 * a + 1] += vt[k][a] * eta.im;
            }
        }
        let q = 2 * PEDESTAL_PAIR;
        for c in 0..2 {
            linear[q + c] = bp[c] / op.pedestal[c];
        }

        // 3. The nonlinear forces.
        let condensed = Condensed {
            compliance: &op.compliance,
            linear,
            start: nonlinear(u),
            velocity: nonlinear(&(v * -a4 - acc * a5)),
            a1,
            speed,
        };
        let mut stats = StepStats { steps: 1, ..StepStats::default() };
        let mut positions = nonlinear(&(u + v * h + acc * (0.5 * h * h)));
        let force = condensed.solve(&model.load, &mut positions, lambda, &mut stats)?;

        // 4. z = V D (β + V_Pᵀ F), the pedestal, Newmark's update.
        let mut shaft = [C::ZERO; H];
        for (k, (e, d)) in eigen.iter().zip(&op.d).enumerate() {
            let mut g = *e;
            for a in 0..NL_PAIRS {
                g = g.add(C::new(force[2 * a], force[2 * a + 1]).scale(vt[k][a]));
            }
            let eta = d.mul(g);
            for (zi, &vi) in shaft.iter_mut().zip(&vt[k]) {
                *zi = zi.add(eta.scale(vi));
            }
        }
        let displacement: SVector<f64, N> =
            pairs::assemble(&shaft, core::array::from_fn(|c| (bp[c] + force[q + c]) / op.pedestal[c]));
        let du = displacement - u;
        let next = Kinematics {
            displacement,
            velocity: du * a1 - v * a4 - acc * a5,
            acceleration: du * a0 - v * a2 - acc * a3,
        };
        if !next.displacement.iter().chain(next.velocity.iter()).all(|v| v.is_finite()) {
            return Err(NewmarkError::NotFinite);
        }
        Ok((next, stats))
    }
}
