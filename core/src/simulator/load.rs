//! The nonlinear load of the rotor and where it acts: both oil films (the
//! right one between journal and pedestal), the rub at node 19 and the
//! pedestal's vertical support, on the first eight coordinates
//! ([`crate::reduced`] lists them).

use nalgebra::{SMatrix, SVector};

use crate::forces::looseness::Looseness;
use crate::forces::oil_film::ShortBearing;
use crate::forces::rub::Rub;
use crate::forces::ForceTangent;
use crate::reduced::{LEFT_JOURNAL, N_NONLINEAR, PEDESTAL, RIGHT_JOURNAL, RUB_NODE};
use crate::stepper::{NonlinearForce, NonlinearLoad};

pub(crate) type NlVector = SVector<f64, N_NONLINEAR>;

/// The nonlinear coordinates' entries of a model-layout vector (they come
/// first: journals, node 19, pedestal).
pub(super) fn nonlinear<const N: usize>(v: &SVector<f64, N>) -> NlVector {
    v.fixed_rows::<N_NONLINEAR>(0).into_owned()
}
pub(crate) type NlMatrix = SMatrix<f64, N_NONLINEAR, N_NONLINEAR>;

/// The nonlinear forces of the rotor on its first eight coordinates: both
/// oil films (the right one between journal and pedestal), the rub at
/// node 19 and the pedestal's vertical support.
#[derive(Clone, Copy, Debug)]
pub struct RotorLoad {
    pub(crate) bearing: ShortBearing,
    pub(crate) rub: Option<Rub>,
    pub(crate) rub_tolerance: f64,
    pub(crate) casing_centre: [f64; 2],
    pub(crate) support: Looseness,
}

fn pair(v: &NlVector, i: usize) -> [f64; 2] {
    [v[i], v[i + 1]]
}

impl RotorLoad {
    /// Node 19's position relative to the casing centre, m, from `u` in the
    /// model's layout (the nonlinear coordinates first).
    #[inline]
    pub(super) fn rub_position<const N: usize>(&self, u: &SVector<f64, N>) -> [f64; 2] {
        [u[RUB_NODE] - self.casing_centre[0], u[RUB_NODE + 1] - self.casing_centre[1]]
    }
}

/// The planar laws of the load at one state: each film and the rub as a
/// force with (optionally) its tangents, the support as force and slope.
struct Laws {
    left: ForceTangent,
    /// The right film, journal relative to the pedestal.
    right: ForceTangent,
    rub: ForceTangent,
    /// Vertical support of the pedestal: force, N, and slope, N/m.
    support: (f64, f64),
}

impl RotorLoad {
    /// The laws at positions `q`, velocities `w`; without their tangents
    /// (left zero) unless `tangents`.
    #[inline(always)]
    fn laws(&self, q: &NlVector, w: &NlVector, speed: f64, lambda: f64, tangents: bool) -> Laws {
        let film = |x: [f64; 2], v: [f64; 2]| {
            if tangents {
                self.bearing.force_and_tangent(x, v, speed)
            } else {
                ForceTangent { force: self.bearing.force(x, v, speed), ..ForceTangent::ZERO }
            }
        };
        let left = film(pair(q, LEFT_JOURNAL), pair(w, LEFT_JOURNAL));
        let (j, p) = (RIGHT_JOURNAL, PEDESTAL);
        let right = film([q[j] - q[p], q[j + 1] - q[p + 1]], [w[j] - w[p], w[j + 1] - w[p + 1]]);
        let rub = match &self.rub {
            Some(rub) => {
                let x = self.rub_position(q);
                let v = pair(w, RUB_NODE);
                if tangents {
                    rub.force(x, v, speed, lambda).tangent
                } else {
                    ForceTangent { force: rub.force_only(x, v, speed, lambda), ..ForceTangent::ZERO }
                }
            }
            None => ForceTangent::ZERO,
        };
        Laws { left, right, rub, support: self.support.force(q[PEDESTAL + 1]) }
    }

    /// The nonlinear forces of `laws` on the eight coordinates: the right
    /// film acts equally and oppositely on journal and pedestal.
    fn forces(laws: &Laws) -> NlVector {
        let mut f = NlVector::zeros();
        let (j, p) = (RIGHT_JOURNAL, PEDESTAL);
        for k in 0..2 {
            f[LEFT_JOURNAL + k] += laws.left.force[k];
            f[j + k] += laws.right.force[k];
            f[p + k] -= laws.right.force[k];
            f[RUB_NODE + k] += laws.rub.force[k];
        }
        f[p + 1] += laws.support.0;
        f
    }

    /// Scatters the 2 × 2 tangents `part(law)` of `laws` into an 8 × 8
    /// matrix (the support's slope too, when `support`).
    fn tangent(laws: &Laws, part: impl Fn(&ForceTangent) -> [[f64; 2]; 2], support: bool) -> NlMatrix {
        let mut t = NlMatrix::zeros();
        Self::tangent_into(laws, part, support, &mut t);
        t
    }

    /// [`RotorLoad::tangent`] into `t`.
    fn tangent_into(laws: &Laws, part: impl Fn(&ForceTangent) -> [[f64; 2]; 2], support: bool, t: &mut NlMatrix) {
        // (Through the storage: nalgebra's element iterator behind `fill`
        // costs ten instructions an entry.)
        t.data.0 = [[0.0; N_NONLINEAR]; N_NONLINEAR];
        let mut add = |m: [[f64; 2]; 2], i: usize, j: usize, sign: f64| {
            for a in 0..2 {
                for b in 0..2 {
                    t[(i + a, j + b)] += sign * m[a][b];
                }
            }
        };
        let (j, p) = (RIGHT_JOURNAL, PEDESTAL);
        add(part(&laws.left), LEFT_JOURNAL, LEFT_JOURNAL, 1.0);
        let right = part(&laws.right);
        add(right, j, j, 1.0);
        add(right, j, p, -1.0);
        add(right, p, j, -1.0);
        add(right, p, p, 1.0);
        add(part(&laws.rub), RUB_NODE, RUB_NODE, 1.0);
        if support {
            t[(p + 1, p + 1)] += laws.support.1;
        }
    }
}

impl NonlinearLoad<N_NONLINEAR> for RotorLoad {
    fn evaluate(&self, q: &NlVector, w: &NlVector, speed: f64, lambda: f64) -> NonlinearForce<N_NONLINEAR> {
        let laws = self.laws(q, w, speed, lambda, true);
        NonlinearForce {
            force: Self::forces(&laws),
            d_position: Self::tangent(&laws, |t| t.d_position, true),
            d_velocity: Self::tangent(&laws, |t| t.d_velocity, false),
        }
    }

    fn force(&self, q: &NlVector, w: &NlVector, speed: f64, lambda: f64) -> NlVector {
        Self::forces(&self.laws(q, w, speed, lambda, false))
    }

    fn step_tangent(
        &self,
        q: &NlVector,
        w: &NlVector,
        speed: f64,
        lambda: f64,
        c: f64,
        tangent: &mut NlMatrix,
    ) -> NlVector {
        let laws = self.laws(q, w, speed, lambda, true);
        let combined = |t: &ForceTangent| {
            let (p, v) = (t.d_position, t.d_velocity);
            [[p[0][0] + c * v[0][0], p[0][1] + c * v[0][1]], [p[1][0] + c * v[1][0], p[1][1] + c * v[1][1]]]
        };
        Self::tangent_into(&laws, combined, true, tangent);
        Self::forces(&laws)
    }

    /// Augmented-Lagrange update of the rub multiplier. The paper's
    /// `λ += k_r δ` cuts the penetration per pass only by `k_r/(k_r + k_eff)`
    /// (`k_eff ~ m/(βh²) ≫ k_r`). Here the update stiffness is the contact's
    /// true one in this step, `1/(nᵀ C n)` with `C = ∂q/∂f` the step's
    /// compliance at node 19 (the Schur complement of the step's Jacobian,
    /// contact spring included): a Newton step on `δ(λ) = 0`, so the pass
    /// after one update meets the tolerance `ζ` (a loaded step takes two
    /// passes; measured at most 2 at 3000, 4500 and 8000 rpm).
    fn update_multiplier(
        &self,
        q: &NlVector,
        lambda: f64,
        pass: u32,
        compliance: impl FnOnce() -> NlMatrix,
    ) -> Option<f64> {
        let rub = self.rub.as_ref()?;
        if self.rub_tolerance.is_infinite() {
            return None;
        }
        let r = rub.contact(self.rub_position(q), lambda);
        if r.normal_force <= 0.0 {
            return (lambda != 0.0).then_some(0.0);
        }
        // A loaded contact always takes one update in a step, even inside
        // the tolerance: the update is a Newton step on δ(λ) that lands at
        // |δ| ~ 1e-11 m, so the casing stays rigid. Else a light touch would
        // be a 2e7 N/m spring and a firmer one a rigid wall, and a contact
        // that persists would creep to ζ and snap back, a jump of ζ in a step
        // that the motion feels as a train of small impacts.
        if libm::fabs(r.penetration) < self.rub_tolerance && pass > 1 {
            return None;
        }
        // dδ/dλ = −nᵀ C n (the friction part of ∂f/∂λ turns δ only weakly
        // and changes the rate of convergence, not the converged λ).
        let n = r.normal;
        let compliance = compliance();
        let c = |a: usize, b: usize| compliance[(RUB_NODE + a, RUB_NODE + b)];
        let ncn = n[0] * (c(0, 0) * n[0] + c(0, 1) * n[1]) + n[1] * (c(1, 0) * n[0] + c(1, 1) * n[1]);
        let stiffness = if ncn > 0.0 { 1.0 / ncn } else { rub.stiffness };
        let next = libm::fmax(0.0, lambda + stiffness * r.penetration);
        (next != lambda).then_some(next)
    }
}
