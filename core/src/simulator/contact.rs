//! The impact law of the rigid casing, applied at the end of every step in
//! which the contact carries load (docs/model.md).

use nalgebra::SVector;

use super::load::{nonlinear, RotorLoad};
use super::pairs::{model_pair, PEDESTAL_PAIR};
use super::Model;
use crate::reduced::RUB_NODE;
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
    /// 1. the impulse `Π` of [`crate::forces::rub::Rub::impulse`] on node 19
    ///    stops the disc's normal motion (velocity-level contact, plastic
    ///    impact), changing every coordinate's velocity by `Δv = M⁻¹E Π`;
    /// 2. the acceleration kept for the next step is that of the equations
    ///    of motion without the rub force, at the new velocity:
    ///    `Δa = M⁻¹([I; 0] Δf_nl − (C + ΩG) Δv)`, with `Δf_nl` the change of
    ///    the nonlinear forces (rub removed, films at the new velocity).
    ///
    /// On the shaft's complex pairs (module `model`) `M⁻¹E Π = m₁₉ Π` with
    /// `m₁₉` the column of `M_h⁻¹` at node 19, and `M⁻¹(C + ΩG)M⁻¹E Π =
    /// (M_h⁻¹C_hM_h⁻¹e₁₉ − iΩ M_h⁻¹G_hM_h⁻¹e₁₉) Π`.
    ///
    /// The step delivered `h F_n / 2` of the contact force (the trapezoidal
    /// rule's share of the end of the step) and the impulse's normal part
    /// `P`, so the mean normal force over the step is `F_n/2 + P/h`.
    pub(crate) fn close_contact<const N: usize>(&self, k: &mut Kinematics<N>, h: f64, speed: f64, lambda: f64) -> f64 {
        let Some(rub) = self.load.rub.as_ref() else { return 0.0 };
        let node = |v: &SVector<f64, N>| [v[RUB_NODE], v[RUB_NODE + 1]];
        let position = self.load.rub_position(&k.displacement);
        let touching = rub.contact(position, lambda).normal_force;
        if self.load.rub_tolerance.is_infinite() || touching <= 0.0 {
            return touching;
        }
        let impact = &self.impact;
        let m19 = impact.mobility[RUB_NODE / 2];
        let m = m19[RUB_NODE / 2];
        let (impulse, p) = rub.impulse(position, node(&k.velocity), speed, &[[m, 0.0], [0.0, m]]);
        let q = nonlinear(&k.displacement);
        let before = self.load.force(&q, &nonlinear(&k.velocity), speed, lambda);
        for (i, &mi) in m19.iter().enumerate() {
            let j = 2 * model_pair(i);
            k.velocity[j] += mi * impulse[0];
            k.velocity[j + 1] += mi * impulse[1];
        }
        let free = RotorLoad { rub: None, ..self.load };
        let df = free.force(&q, &nonlinear(&k.velocity), speed, 0.0) - before;
        let [px, py] = impulse;
        for i in 0..H {
            let j = 2 * model_pair(i);
            let (mut ax, mut ay) = (0.0, 0.0);
            for (a, col) in impact.mobility.iter().enumerate() {
                ax += col[i] * df[2 * a];
                ay += col[i] * df[2 * a + 1];
            }
            // −(c − iΩ g) Π, with Π = px + i py.
            let (cd, cg) = (impact.damping[i], speed * impact.gyroscopic[i]);
            k.acceleration[j] += ax - (cd * px + cg * py);
            k.acceleration[j + 1] += ay - (cd * py - cg * px);
        }
        let q = 2 * PEDESTAL_PAIR;
        for c in 0..2 {
            k.acceleration[q + c] += df[q + c] / self.pedestal.mass;
        }
        0.5 * touching + p / h
    }
}
