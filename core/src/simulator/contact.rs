//! The impact law of the rigid casing, applied at the end of every step in
//! which the contact carries load (docs/model.md).

use nalgebra::SVector;

use super::load::nonlinear;
use super::pairs::Pairs;
use super::Model;
use crate::stepper::{Kinematics, NonlinearLoad};

impl<const H: usize> Model<H> {
    /// The rub at the end of a step; returns its normal force in the
    /// equations of motion there, N.
    ///
    /// With the penalty law (`ζ = ∞`) the contact is a spring and the step
    /// is left as it is. With the augmented-Lagrange law the casing is rigid
    /// (penetration below `ζ`), and the trapezoidal rule alone would let the
    /// disc rebound off it with a restitution set by where the impact fell
    /// within the step, and carry the step's impact force into the next
    /// step's acceleration. So while the contact carries load at the end of
    /// a step:
    /// 1. the impulse `Π` of [`crate::forces::rub::Rub::impulse`] on the
    ///    rub's node stops the disc's normal motion (velocity-level contact, plastic
    ///    impact), changing every coordinate's velocity by `Δv = M⁻¹E Π`;
    /// 2. the acceleration kept for the next step is that of the equations
    ///    of motion without the rub force, at the new velocity:
    ///    `Δa = M⁻¹([I; 0] Δf_nl − (C + ΩG) Δv)`, with `Δf_nl` the change of
    ///    the nonlinear forces (rub removed, films at the new velocity).
    ///
    /// On the shaft's complex pairs (module `model`) `M⁻¹E Π = m_r Π` with
    /// `m_r` the column of `M_h⁻¹` at the rub's node `r` (node 19 of the
    /// paper's rotor), and `M⁻¹(C + ΩG)M⁻¹E Π = (M_h⁻¹C_hM_h⁻¹e_r −
    /// iΩ M_h⁻¹G_hM_h⁻¹e_r) Π`. Only the first rub may be rigid
    /// ([`crate::layout::Layout::rub_tolerance`]); the others are springs.
    ///
    /// The step delivered `h F_n / 2` of the contact force (the trapezoidal
    /// rule's share of the end of the step) and the impulse's normal part
    /// `P`, so the mean normal force over the step is `F_n/2 + P/h`.
    #[inline(never)]
    pub(crate) fn close_contact<const N: usize, const NL: usize>(
        &self,
        k: &mut Kinematics<N>,
        h: f64,
        speed: f64,
        lambda: f64,
    ) -> f64 {
        let Some(site) = self.load.rubs.first() else { return 0.0 };
        let pairs = Pairs::of::<N, H, NL>();
        let node = |v: &SVector<f64, N>| [v[site.at], v[site.at + 1]];
        let position = site.position(&k.displacement);
        let lambda_0 = if self.load.rub_tolerance.is_finite() { lambda } else { 0.0 };
        let touching = site.rub.contact(position, lambda_0).normal_force;
        if self.load.rub_tolerance.is_infinite() || touching <= 0.0 {
            return touching;
        }
        let impact = &self.impact;
        let r = site.at / 2;
        let mr = impact.mobility[r];
        let m = mr[r];
        let (impulse, p) = site.rub.impulse(position, node(&k.velocity), speed, &[[m, 0.0], [0.0, m]]);
        let q = nonlinear::<N, NL>(&k.displacement);
        let before = self.load.force(&q, &nonlinear(&k.velocity), speed, lambda);
        for (i, &mi) in mr.iter().enumerate() {
            let j = 2 * pairs.model(i);
            k.velocity[j] += mi * impulse[0];
            k.velocity[j + 1] += mi * impulse[1];
        }
        let mut free = self.load.clone();
        free.rubs.clear();
        let df = free.force(&q, &nonlinear(&k.velocity), speed, 0.0) - before;
        let [px, py] = impulse;
        for i in 0..H {
            let j = 2 * pairs.model(i);
            let (mut ax, mut ay) = (0.0, 0.0);
            for (a, col) in impact.mobility.iter().enumerate().take(pairs.p) {
                ax += col[i] * df[2 * a];
                ay += col[i] * df[2 * a + 1];
            }
            // −(c − iΩ g) Π, with Π = px + i py.
            let (cd, cg) = (impact.damping[i], speed * impact.gyroscopic[i]);
            k.acceleration[j] += ax - (cd * px + cg * py);
            k.acceleration[j + 1] += ay - (cd * py - cg * px);
        }
        for (jp, ped) in self.layout.pedestals.iter().enumerate() {
            let q = pairs.pedestal(jp);
            for c in 0..2 {
                k.acceleration[q + c] += df[q + c] / ped.mass;
            }
        }
        0.5 * touching + p / h
    }
}
